#include <map>
#include <random>

#include <gtest/gtest.h>

#include "coop_explore/navigator/strategies/strategy.h"
#include "test_helpers.h"

namespace coop_explore {
namespace {

using testing::At;
using testing::MakeCostmap;
using testing::Member;
using testing::PoseAt;

TEST(SnapToPassable, ReturnsTheNearestPassableCellWithinTheRadius) {
  const Costmap c = MakeCostmap({"#####",  //
                                 "#...#",  //
                                 "#####"});
  EXPECT_EQ(SnapToPassable(c, At(c, 2, 1), 0.0), c.geometry.index(2, 1));
  // On the wall below (2,1): 1 m away.
  EXPECT_EQ(SnapToPassable(c, At(c, 2, 0), 1.0), c.geometry.index(2, 1));
  EXPECT_EQ(SnapToPassable(c, At(c, 2, 0), 0.9), -1);
  EXPECT_EQ(SnapToPassable(c, {NAN, 0.0}, 5.0), -1);
  EXPECT_EQ(SnapToPassable(c, {-100.0, 0.0}, 5.0), -1);
}

TEST(BuildStrategyInput, ARobotInsideTheInflationStillDecides) {
  const Costmap c = MakeCostmap({"#######",  //
                                 "#.....?",  //
                                 "#######"}, 0.1);
  StrategyInputOptions o = testing::TestInputOptions();
  o.snap_radius_m = 0.15;
  const Eigen::Vector2d on_wall = At(c, 3, 0);  // 0.1 m below free cell (3,1)
  const StrategyInput in = BuildStrategyInput(c, 0, {on_wall.x(), on_wall.y(), 0.0}, {}, 0.0, {}, o);
  EXPECT_EQ(in.robot_cell, c.geometry.index(3, 1));
  ASSERT_EQ(in.frontiers.size(), 1u);
  o.snap_radius_m = 0.05;
  EXPECT_EQ(BuildStrategyInput(c, 0, {on_wall.x(), on_wall.y(), 0.0}, {}, 0.0, {}, o).robot_cell, -1);
}

TEST(BuildStrategyInput, ComputesOnlyTheWavesItIsAskedFor) {
  const Costmap c = MakeCostmap({"#########",  //
                                 "?.......?",  //
                                 "#########"});
  TeamMemberState m = Member(1, PoseAt(c, 6, 1));
  m.has_target = true;
  m.target = At(c, 7, 1);
  const StrategyInputOptions o = testing::TestInputOptions();
  const StrategyInput none = BuildStrategyInput(c, 0, PoseAt(c, 2, 1), {m}, 0.0, {}, o);
  EXPECT_TRUE(none.multiwave_owner.empty());
  EXPECT_TRUE(none.team_cost.empty());
  EXPECT_TRUE(none.target_cost.empty());
  ASSERT_EQ(none.frontier_cell_count, 2);
  EXPECT_EQ(none.own_cost.size(), 2u);
  const StrategyInput all =
      BuildStrategyInput(c, 0, PoseAt(c, 2, 1), {m}, 0.0, {true, true, true}, o);
  // Cells (1,1) and (7,1): robot 0 at x=2 owns the left one, robot 1 at x=6 the right one.
  ASSERT_EQ(all.multiwave_owner.size(), 2u);
  std::map<int, int> owner;
  for (int j = 0; j < 2; ++j) owner[all.cellAt(j)] = all.multiwave_owner[j];
  EXPECT_EQ(owner[c.geometry.index(1, 1)], 0);
  EXPECT_EQ(owner[c.geometry.index(7, 1)], 1);
  ASSERT_EQ(all.team_cost.size(), 1u);
  ASSERT_EQ(all.target_cost.size(), 1u);
  for (int j = 0; j < 2; ++j) {
    const int x = c.geometry.cellX(all.cellAt(j));
    EXPECT_EQ(all.own_cost[j], std::abs(x - 2) * kStraightStep);
    EXPECT_EQ(all.target_cost[0][j], std::abs(x - 7) * kStraightStep);
  }
  // Robot 1's wave (MinPos) only needs each frontier as far as robot 0 is from it: x=7 (1 m from
  // robot 1, 5 m from robot 0) is exact; x=1 (5 m from robot 1, 1 m from robot 0) is not reached,
  // the wave stopped after 2 m.
  for (int j = 0; j < 2; ++j) {
    const int x = c.geometry.cellX(all.cellAt(j));
    EXPECT_EQ(all.team_cost[0][j], x == 7 ? 1 * kStraightStep : kUnreached) << "x=" << x;
  }
}

TEST(BuildStrategyInput, EveryRobotComputesTheSameMultiWavePartition) {
  std::mt19937 rng(9);
  for (int trial = 0; trial < 20; ++trial) {
    Costmap c = testing::RandomCostmap(20, 15, 0.8, &rng);
    std::vector<int> free_cells;
    for (int i = 0; i < c.geometry.size(); ++i)
      if (c.penalty[i] != kBlocked) free_cells.push_back(i);
    std::shuffle(free_cells.begin(), free_cells.end(), rng);
    std::vector<Pose2D> poses;
    for (int r = 0; r < 3; ++r) {
      const Eigen::Vector2d p = c.geometry.indexToWorld(free_cells[r]);
      poses.push_back({p.x(), p.y(), 0.0});
    }
    // cell -> owner, as each robot sees it.
    std::vector<std::map<int, int>> views(3);
    for (int self = 0; self < 3; ++self) {
      std::vector<TeamMemberState> team;
      for (int r = 0; r < 3; ++r)
        if (r != self) team.push_back(Member(r, poses[r]));
      const StrategyInput in = BuildStrategyInput(c, self, poses[self], team, 0.0,
                                                  {true, false, false},
                                                  testing::TestInputOptions());
      for (int j = 0; j < in.frontier_cell_count; ++j)
        views[self][in.cellAt(j)] = in.multiwave_owner[j];
    }
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b)
        for (const auto& [cell, owner] : views[a])
          if (views[b].count(cell)) {
            EXPECT_EQ(views[b][cell], owner) << "trial " << trial;
          }
  }
}

TEST(BuildStrategyInput, BlacklistRemovesNearbyFrontierCells) {
  const Costmap c = MakeCostmap({"#########",  //
                                 "?.......?",  //
                                 "?.......?",  //
                                 "#########"});
  const StrategyInput in =
      BuildStrategyInput(c, 0, PoseAt(c, 3, 1), {}, 0.0, {}, testing::TestInputOptions(),
                         {{At(c, 1, 1), 0.5}, {At(c, 7, 1), 1.2}});
  // Left: (1,1) removed, (1,2) kept; right: both (7,1) and (7,2) removed.
  EXPECT_EQ(in.blacklisted_cell_count, 3);
  ASSERT_EQ(in.frontiers.size(), 1u);
  ASSERT_EQ(in.frontiers[0].cells.size(), 1u);
  EXPECT_EQ(in.frontiers[0].closest_cell, c.geometry.index(1, 2));
  EXPECT_EQ(in.frontiers[0].first, 0);
  EXPECT_EQ(in.frontier_cell_count, 1);
}

}  // namespace
}  // namespace coop_explore
