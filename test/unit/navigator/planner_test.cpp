#include "coop_explore/navigator/planner.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "coop_explore/navigator/costmap_builder.h"
#include "test_helpers.h"

namespace coop_explore {
namespace {

using testing::FillBox;
using testing::MakeGrid;
using testing::Room;
using testing::TwoRooms;

// Step cost into `to` under the wavefront's cost model, kUnreached if the move is not allowed.
uint32_t StepCost(const GridGeometry& g, const std::vector<uint16_t>& penalty, int from, int to) {
  const int dx = g.cellX(to) - g.cellX(from), dy = g.cellY(to) - g.cellY(from);
  if (std::abs(dx) > 1 || std::abs(dy) > 1 || (dx == 0 && dy == 0)) return kUnreached;
  if (penalty[static_cast<size_t>(to)] == kBlocked) return kUnreached;
  if (dx != 0 && dy != 0 &&
      (penalty[static_cast<size_t>(g.index(g.cellX(from) + dx, g.cellY(from)))] == kBlocked ||
       penalty[static_cast<size_t>(g.index(g.cellX(from), g.cellY(from) + dy))] == kBlocked))
    return kUnreached;
  const uint32_t length = (dx != 0 && dy != 0) ? kDiagonalStep : kStraightStep;
  const uint32_t p = std::min<uint32_t>(penalty[static_cast<size_t>(to)], kMaxPenalty);
  return (length * (kPenaltyScale + p) + kPenaltyScale / 2) / kPenaltyScale;
}

// Brute force: relax every edge of the grid until nothing changes (Bellman-Ford).
std::vector<uint32_t> AllCostsByRelaxation(const GridGeometry& g, const std::vector<uint16_t>& penalty,
                                           int source) {
  std::vector<uint32_t> cost(static_cast<size_t>(g.size()), kUnreached);
  cost[static_cast<size_t>(source)] = 0;
  for (bool changed = true; changed;) {
    changed = false;
    for (int c = 0; c < g.size(); ++c) {
      if (cost[static_cast<size_t>(c)] == kUnreached) continue;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const int nx = g.cellX(c) + dx, ny = g.cellY(c) + dy;
          if (!g.contains(nx, ny)) continue;
          const uint32_t step = StepCost(g, penalty, c, g.index(nx, ny));
          if (step == kUnreached) continue;
          uint32_t& n = cost[static_cast<size_t>(g.index(nx, ny))];
          if (cost[static_cast<size_t>(c)] + step < n) {
            n = cost[static_cast<size_t>(c)] + step;
            changed = true;
          }
        }
    }
  }
  return cost;
}

TEST(Planner, PathsAreOptimalAgainstBruteForceOnRandomGrids) {
  std::mt19937 rng(5);
  CostmapOptions costmap_options;
  costmap_options.inscribed_radius_m = 0.05;
  costmap_options.lethal_margin_m = 0.0;
  costmap_options.penalty_band_m = 0.15;
  PlannerOptions options;
  options.robot_clearance_radius_m = 0.0;  // only the start cell is carved
  options.goal_search_radius_m = 0.0;
  Planner planner(options);
  int planned = 0, unreachable = 0;
  for (int trial = 0; trial < 25; ++trial) {
    const OccupancyGrid grid = testing::RandomGrid(rng, 20 + trial, 18 + trial / 2, 0.06, 0.05);
    const Costmap costmap = BuildCostmap(grid, costmap_options);
    const GridGeometry& g = costmap.geometry;
    std::uniform_int_distribution<int> cell(0, g.size() - 1);
    int start = cell(rng), goal = cell(rng);
    for (int k = 0; k < 100 && !costmap.isPassable(start); ++k) start = cell(rng);
    for (int k = 0; k < 100 && !costmap.isPassable(goal); ++k) goal = cell(rng);
    const std::vector<uint16_t> penalty = planner.carvedPenalty(costmap, g.indexToWorld(start), {});
    const std::vector<uint32_t> truth = AllCostsByRelaxation(g, penalty, start);
    const Plan plan = planner.plan(costmap, g.indexToWorld(start), g.indexToWorld(goal));
    if (truth[static_cast<size_t>(goal)] == kUnreached) {
      EXPECT_EQ(plan.status, PlanStatus::kUnreachable) << trial;
      ++unreachable;
      continue;
    }
    ASSERT_TRUE(plan.ok()) << plan.reason;
    ++planned;
    EXPECT_EQ(plan.cost, truth[static_cast<size_t>(goal)]) << trial;
    // The path is a chain of allowed moves whose costs add up to the optimum.
    ASSERT_FALSE(plan.points.empty());
    EXPECT_EQ(g.worldToIndex(plan.points.front()), start);
    EXPECT_EQ(g.worldToIndex(plan.points.back()), goal);
    uint64_t sum = 0;
    for (size_t i = 1; i < plan.points.size(); ++i) {
      const uint32_t step = StepCost(g, penalty, g.worldToIndex(plan.points[i - 1]),
                                     g.worldToIndex(plan.points[i]));
      ASSERT_NE(step, kUnreached) << "illegal move at " << i;
      sum += step;
    }
    EXPECT_EQ(sum, plan.cost);
  }
  EXPECT_GT(planned, 15);
}

TEST(Planner, StraightLineInFreeSpaceIsNearlyEuclidean) {
  const Costmap costmap = BuildCostmap(Room(10.0, 6.0, 0.05), CostmapOptions{});
  const Plan plan = Planner(PlannerOptions{}).plan(costmap, {1.5, 3.0}, {8.5, 4.0});
  ASSERT_TRUE(plan.ok()) << plan.reason;
  const double euclid = (Eigen::Vector2d(8.5, 4.0) - Eigen::Vector2d(1.5, 3.0)).norm();
  EXPECT_GE(plan.length_m, euclid - 0.08);
  EXPECT_LE(plan.length_m, 1.09 * euclid);
  EXPECT_FALSE(plan.goal_moved);
}

TEST(Planner, GoesThroughTheDoorKeepingClearOfWalls) {
  const OccupancyGrid grid = TwoRooms(0.05, 1.0, 1.5);
  const CostmapOptions options;
  const Costmap costmap = BuildCostmap(grid, options);
  const Plan plan = Planner(PlannerOptions{}).plan(costmap, {2.0, 4.5}, {8.0, 4.5});
  ASSERT_TRUE(plan.ok()) << plan.reason;
  bool through_door = false;
  for (const Eigen::Vector2d& p : plan.points) {
    EXPECT_GT(testing::ClearanceTo(grid, p), options.lethalRadius());
    if (std::abs(p.x() - 5.0) < 0.05) {
      through_door = true;
      EXPECT_NEAR(p.y(), 1.5, 0.15);  // the penalty band centres it in the door
    }
  }
  EXPECT_TRUE(through_door);
}

TEST(Planner, GoalInObstacleMovesToNearestReachableFreeCell) {
  OccupancyGrid grid = Room(6.0, 6.0, 0.05);
  FillBox(&grid, 2.9, 2.9, 3.1, 3.1, kOccupied);  // a pillar
  const Costmap costmap = BuildCostmap(grid, CostmapOptions{});
  const Plan plan = Planner(PlannerOptions{}).plan(costmap, {1.0, 3.0}, {3.0, 3.0});
  ASSERT_TRUE(plan.ok()) << plan.reason;
  EXPECT_TRUE(plan.goal_moved);
  // Brute force: the nearest passable cell (the room is connected, so it is reachable).
  double nearest = 1e9;
  for (int i = 0; i < costmap.geometry.size(); ++i)
    if (costmap.isPassable(i)) nearest = std::min(nearest, (costmap.geometry.indexToWorld(i) - Eigen::Vector2d(3.0, 3.0)).norm());
  EXPECT_NEAR((plan.goal - Eigen::Vector2d(3.0, 3.0)).norm(), nearest, 1e-9);
  EXPECT_GT(nearest, CostmapOptions{}.lethalRadius());
  EXPECT_TRUE(costmap.isPassable(costmap.geometry.worldToIndex(plan.goal)));
}

TEST(Planner, GoalInUnknownSpaceMovesToKnownFreeOrIsRefused) {
  OccupancyGrid grid = Room(8.0, 4.0, 0.05);
  FillBox(&grid, 5.0, 0.0, 8.0, 4.0, kUnknown);
  const Costmap costmap = BuildCostmap(grid, CostmapOptions{});
  Planner planner(PlannerOptions{});
  const Plan near = planner.plan(costmap, {1.0, 2.0}, {5.5, 2.0});
  ASSERT_TRUE(near.ok()) << near.reason;
  EXPECT_TRUE(near.goal_moved);
  EXPECT_TRUE(costmap.isFree(costmap.geometry.worldToIndex(near.goal)));
  EXPECT_LT(near.goal.x(), 5.0);
  const Plan far = planner.plan(costmap, {1.0, 2.0}, {7.5, 2.0});
  EXPECT_EQ(far.status, PlanStatus::kGoalBlocked);
  EXPECT_NE(far.reason.find("unknown"), std::string::npos) << far.reason;
}

TEST(Planner, DisconnectedGoalIsUnreachable) {
  OccupancyGrid grid = Room(10.0, 6.0, 0.05);
  FillBox(&grid, 4.95, 0.0, 5.05, 6.0, kOccupied);  // no door
  const Costmap costmap = BuildCostmap(grid, CostmapOptions{});
  const Plan plan = Planner(PlannerOptions{}).plan(costmap, {2.0, 3.0}, {8.0, 3.0});
  EXPECT_EQ(plan.status, PlanStatus::kUnreachable);
  EXPECT_NE(plan.reason.find("not connected"), std::string::npos) << plan.reason;
}

TEST(Planner, RefusesNonFiniteAndOutsideGoals) {
  const Costmap costmap = BuildCostmap(Room(4.0, 4.0, 0.05), CostmapOptions{});
  Planner planner(PlannerOptions{});
  EXPECT_EQ(planner.plan(costmap, {1, 1}, {std::nan(""), 1}).status, PlanStatus::kInvalidGoal);
  EXPECT_EQ(planner.plan(costmap, {1, 1}, {1, INFINITY}).status, PlanStatus::kInvalidGoal);
  EXPECT_EQ(planner.plan(costmap, {1, 1}, {9, 1}).status, PlanStatus::kGoalOutsideMap);
  EXPECT_EQ(planner.plan(costmap, {-1, 1}, {2, 2}).status, PlanStatus::kStartOutsideMap);
  EXPECT_EQ(planner.plan(Costmap{}, {1, 1}, {2, 2}).status, PlanStatus::kEmptyCostmap);
}

TEST(Planner, StartNextToAWallIsNotBlockedByTheRobotsOwnFootprint) {
  const Costmap costmap = BuildCostmap(Room(4.0, 4.0, 0.05), CostmapOptions{});
  const Eigen::Vector2d start(0.2, 2.0);  // inside the lethal band of the left wall
  ASSERT_FALSE(costmap.isPassable(costmap.geometry.worldToIndex(start)));
  const Plan plan = Planner(PlannerOptions{}).plan(costmap, start, {3.0, 2.0});
  ASSERT_TRUE(plan.ok()) << plan.reason;
}

TEST(Planner, AnotherRobotSeenInTheDoorIsNoPermanentObstacle) {
  OccupancyGrid grid = TwoRooms(0.05, 1.2, 3.0);
  FillBox(&grid, 4.85, 2.85, 5.15, 3.15, kOccupied);  // the other robot, mapped as an obstacle
  const Costmap costmap = BuildCostmap(grid, CostmapOptions{});
  Planner planner(PlannerOptions{});
  EXPECT_EQ(planner.plan(costmap, {2.0, 3.0}, {8.0, 3.0}).status, PlanStatus::kUnreachable);
  const Plan plan = planner.plan(costmap, {2.0, 3.0}, {8.0, 3.0}, {{5.0, 3.0}});
  EXPECT_TRUE(plan.ok()) << plan.reason;
}

// The distance from `p` to the nearest point of `plan`.
double ClosestApproach(const Plan& plan, const Eigen::Vector2d& p) {
  double best = 1e9;
  for (const Eigen::Vector2d& q : plan.points) best = std::min(best, (q - p).norm());
  return best;
}

// A teammate on the straight line to the goal in an open room: the path goes around it, outside
// the teammate's penalty disk where there is room, at a bounded detour.
TEST(Planner, GoesAroundATeammateWhereThereIsRoom) {
  const Costmap costmap = BuildCostmap(Room(8.0, 6.0, 0.05), CostmapOptions{});
  const Eigen::Vector2d start(1.5, 3.0), goal(6.5, 3.0), teammate(4.0, 3.0);
  PlannerOptions options;
  const Plan plan = Planner(options).plan(costmap, start, goal, {teammate}, {teammate});
  ASSERT_TRUE(plan.ok()) << plan.reason;
  EXPECT_GE(ClosestApproach(plan, teammate), options.teammate_penalty_radius_m - 0.05);
  // Not avoided (a teammate that gives way): straight through it.
  const Plan through = Planner(options).plan(costmap, start, goal, {teammate});
  ASSERT_TRUE(through.ok()) << through.reason;
  EXPECT_LT(ClosestApproach(through, teammate), 0.1);
  // Around a disk of radius r: at most the straight length + (pi - 2) r, plus grid slack.
  EXPECT_LE(plan.length_m, 5.0 + (M_PI - 2.0) * options.teammate_penalty_radius_m + 0.5);
  // Off: straight through the teammate (the operator's laser would have to avoid it).
  options.teammate_penalty = 0;
  const Plan blind = Planner(options).plan(costmap, start, goal, {teammate}, {teammate});
  ASSERT_TRUE(blind.ok()) << blind.reason;
  EXPECT_LT(ClosestApproach(blind, teammate), 0.1);
}

// In a door there is no way around: the penalty makes the path dearer, not impossible.
TEST(Planner, ATeammateInTheOnlyDoorRaisesThePathCostButDoesNotBlockIt) {
  const Costmap costmap = BuildCostmap(TwoRooms(0.05, 1.2, 3.0), CostmapOptions{});
  Planner planner(PlannerOptions{});
  const Plan free_door = planner.plan(costmap, {2.0, 3.0}, {8.0, 3.0});
  const Plan occupied_door = planner.plan(costmap, {2.0, 3.0}, {8.0, 3.0}, {{5.0, 3.0}}, {{5.0, 3.0}});
  ASSERT_TRUE(free_door.ok() && occupied_door.ok()) << occupied_door.reason;
  EXPECT_GT(occupied_door.cost, free_door.cost);
  EXPECT_LE(occupied_door.length_m, free_door.length_m + 0.3);
}

TEST(Planner, ValidateRefusesABadTeammatePenalty) {
  PlannerOptions options;
  options.teammate_penalty = kMaxPenalty + 1;
  EXPECT_FALSE(options.Validate().empty());
  options = PlannerOptions{};
  options.teammate_penalty_radius_m = -1.0;
  EXPECT_FALSE(options.Validate().empty());
}

}  // namespace
}  // namespace coop_explore
