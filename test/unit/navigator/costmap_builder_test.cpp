#include "coop_explore/navigator/costmap_builder.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "test_helpers.h"

namespace coop_explore {
namespace {

using testing::FillBox;
using testing::MakeGrid;
using testing::RandomGrid;

// The expected penalty from a brute-force distance to every occupied cell centre.
uint16_t ExpectedPenalty(const OccupancyGrid& grid, int cell, const CostmapOptions& o, bool* ambiguous) {
  *ambiguous = false;
  if (grid.cells[static_cast<size_t>(cell)] == kUnknown) return kBlocked;
  double d = std::numeric_limits<double>::infinity();
  const Eigen::Vector2d p = grid.geometry.indexToWorld(cell);
  for (int j = 0; j < grid.geometry.size(); ++j)
    if (grid.cells[static_cast<size_t>(j)] >= o.occupied_threshold)
      d = std::min(d, (grid.geometry.indexToWorld(j) - p).norm());
  const double lethal = o.inscribed_radius_m + o.lethal_margin_m;
  if (std::abs(d - lethal) < 1e-4) *ambiguous = true;
  if (d <= lethal) return kBlocked;
  const double beyond = d - lethal;
  if (beyond >= o.penalty_band_m) return 0;
  return static_cast<uint16_t>(std::lround(o.max_band_penalty * (1.0 - beyond / o.penalty_band_m)));
}

TEST(CostmapBuilder, InflationMatchesBruteForceDistance) {
  std::mt19937 rng(3);
  CostmapOptions options;
  options.inscribed_radius_m = 0.2525;
  options.penalty_band_m = 0.3;
  for (int trial = 0; trial < 6; ++trial) {
    const OccupancyGrid grid = RandomGrid(rng, 30 + 7 * trial, 25 + 5 * trial, 0.02, 0.1);
    const Costmap costmap = BuildCostmap(grid, options);
    ASSERT_EQ(costmap.penalty.size(), grid.cells.size());
    for (int i = 0; i < grid.geometry.size(); ++i) {
      bool ambiguous = false;
      const uint16_t expected = ExpectedPenalty(grid, i, options, &ambiguous);
      if (ambiguous) continue;
      const uint16_t got = costmap.penalty[static_cast<size_t>(i)];
      if (expected == kBlocked || got == kBlocked)
        ASSERT_EQ(got, expected) << "cell " << i << " trial " << trial;
      else
        ASSERT_NEAR(got, expected, 1) << "cell " << i << " trial " << trial;
    }
  }
}

TEST(CostmapBuilder, UnknownIsBlockedButDistinctFromObstacles) {
  OccupancyGrid grid = MakeGrid(40, 40, 0.05);
  FillBox(&grid, 0.0, 0.0, 0.5, 2.0, kUnknown);
  grid.at(30, 30) = kOccupied;
  const Costmap costmap = BuildCostmap(grid, CostmapOptions{});
  const int unknown = grid.geometry.index(2, 2), obstacle = grid.geometry.index(30, 30);
  const int inflated = grid.geometry.index(32, 30), free_cell = grid.geometry.index(20, 5);
  EXPECT_FALSE(costmap.isPassable(unknown));
  EXPECT_TRUE(costmap.isUnknown(unknown));
  EXPECT_FALSE(costmap.isPassable(obstacle));
  EXPECT_FALSE(costmap.isUnknown(obstacle));
  EXPECT_FALSE(costmap.isPassable(inflated));  // 0.1 m from the obstacle < 0.4025 m
  EXPECT_TRUE(costmap.isFree(inflated));
  EXPECT_TRUE(costmap.isPassable(free_cell));
  // Unknown space is no obstacle: free cells next to it carry no penalty.
  EXPECT_EQ(costmap.penalty[static_cast<size_t>(grid.geometry.index(12, 2))], 0);
}

TEST(CostmapBuilder, PenaltyDecaysWithDistanceFromObstacles) {
  OccupancyGrid grid = MakeGrid(60, 10, 0.05);
  for (int y = 0; y < 10; ++y) grid.at(0, y) = kOccupied;
  const Costmap costmap = BuildCostmap(grid, CostmapOptions{});
  uint16_t previous = kBlocked;
  bool saw_band = false;
  for (int x = 1; x < 60; ++x) {
    const uint16_t p = costmap.penalty[static_cast<size_t>(grid.geometry.index(x, 5))];
    EXPECT_LE(p, previous) << x;
    saw_band |= p > 0 && p != kBlocked;
    previous = p;
  }
  EXPECT_TRUE(saw_band);
  EXPECT_EQ(previous, 0);
}

// The incremental builder must give exactly the full rebuild, also when the map grows.
TEST(CostmapBuilder, IncrementalUpdatesEqualFullRebuild) {
  std::mt19937 rng(11);
  CostmapOptions options;
  options.tile_size_cells = 16;
  CostmapBuilder builder(options);
  OccupancyGrid grid = MakeGrid(240, 180, 0.05, kUnknown);
  std::uniform_int_distribution<int> coin(0, 9);
  int incremental_updates = 0;
  for (int step = 0; step < 40; ++step) {
    if (step % 10 == 9) {
      // Grow by a few cells on the left/bottom (origin moves) and on the right.
      const int gx = 3 + coin(rng), gy = 2 + coin(rng), extra = coin(rng);
      OccupancyGrid bigger = MakeGrid(grid.geometry.width + gx + extra, grid.geometry.height + gy, 0.05,
                                      kUnknown, grid.geometry.origin - Eigen::Vector2d(gx, gy) * 0.05);
      for (int y = 0; y < grid.geometry.height; ++y)
        for (int x = 0; x < grid.geometry.width; ++x) bigger.at(x + gx, y + gy) = grid.at(x, y);
      grid = bigger;
    }
    // A "scan": a small patch of cells becomes known.
    std::uniform_int_distribution<int> px(0, grid.geometry.width - 12), py(0, grid.geometry.height - 12);
    const int x0 = px(rng), y0 = py(rng);
    for (int y = y0; y < y0 + 12; ++y)
      for (int x = x0; x < x0 + 12; ++x) grid.at(x, y) = coin(rng) == 0 ? kOccupied : kFree;
    CostmapBuilder::UpdateStats stats;
    const Costmap& incremental = builder.update(grid, &stats);
    if (!stats.full_rebuild) ++incremental_updates;
    const Costmap full = BuildCostmap(grid, options);
    ASSERT_TRUE(incremental.geometry == full.geometry) << step;
    ASSERT_EQ(incremental.occupancy, full.occupancy) << step;
    ASSERT_EQ(incremental.penalty, full.penalty) << step;
  }
  EXPECT_GT(incremental_updates, 30);  // the test exercises the incremental path
}

TEST(CostmapBuilder, UnchangedMapIsNotRecomputed) {
  CostmapBuilder builder(CostmapOptions{});
  OccupancyGrid grid = MakeGrid(50, 50, 0.05);
  grid.at(10, 10) = kOccupied;
  builder.update(grid);
  CostmapBuilder::UpdateStats stats;
  builder.update(grid, &stats);
  EXPECT_EQ(stats.changed_cells, 0);
  EXPECT_EQ(stats.recomputed_tiles, 0);
  EXPECT_FALSE(stats.full_rebuild);
}

TEST(CostmapOptions, ValidateListsEveryProblem) {
  EXPECT_TRUE(CostmapOptions{}.Validate().empty());
  CostmapOptions bad;
  bad.inscribed_radius_m = -1.0;
  bad.penalty_band_m = std::nan("");
  bad.max_band_penalty = 5000;
  bad.tile_size_cells = 1;
  bad.lethal_margin_m = -0.1;
  EXPECT_EQ(bad.Validate().size(), 5u);
}

// A teammate's body in the map (a ring of occupied cells around its start) is cleared; a wall
// farther than the radius stays.
TEST(ClearRobotBodies, ClearsOnlyCellsWithinTheRadiusOfTheRobots) {
  OccupancyGrid grid = testing::MakeGrid(80, 80, 0.05);
  const Eigen::Vector2d teammate(2.0, 2.0);
  int ring = 0;
  for (int i = 0; i < grid.geometry.size(); ++i) {
    const double d = (grid.geometry.indexToWorld(i) - teammate).norm();
    if (d >= 0.25 && d <= 0.40) {
      grid.cells[static_cast<size_t>(i)] = kOccupied;
      ++ring;
    }
  }
  testing::FillBox(&grid, 2.6, 0.0, 2.7, 4.0, kOccupied);  // a wall 0.6 m away
  const OccupancyGrid before = grid;
  EXPECT_EQ(ClearRobotBodies({teammate, {std::nan(""), 0.0}}, 0.45, 50, &grid), ring);
  for (int i = 0; i < grid.geometry.size(); ++i) {
    const double d = (grid.geometry.indexToWorld(i) - teammate).norm();
    if (d <= 0.45)
      EXPECT_NE(grid.cells[static_cast<size_t>(i)], kOccupied);
    else
      EXPECT_EQ(grid.cells[static_cast<size_t>(i)], before.cells[static_cast<size_t>(i)]);
  }
}

// A parked teammate in a 1 m corridor with unknown space under its rear: its disk becomes
// occupied (free and unknown cells alike), so the corridor is closed and no frontier cell is
// left under it; everything outside the disk is untouched.
TEST(MarkRobotBodies, MarksTheWholeDiskOccupied) {
  OccupancyGrid grid = testing::MakeGrid(80, 40, 0.05);
  testing::FillBox(&grid, 0.0, 0.0, 4.0, 0.5, kOccupied);  // corridor walls
  testing::FillBox(&grid, 0.0, 1.5, 4.0, 2.0, kOccupied);
  const Eigen::Vector2d parked(2.0, 1.0);
  testing::FillBox(&grid, 1.7, 0.8, 2.0, 1.2, kUnknown);  // never seen: under its body
  const OccupancyGrid before = grid;
  MarkRobotBodies({parked, {std::nan(""), 1.0}}, 0.45, &grid);
  for (int i = 0; i < grid.geometry.size(); ++i) {
    const double d = (grid.geometry.indexToWorld(i) - parked).norm();
    if (d <= 0.45)
      EXPECT_EQ(grid.cells[static_cast<size_t>(i)], kOccupied) << i;
    else
      EXPECT_EQ(grid.cells[static_cast<size_t>(i)], before.cells[static_cast<size_t>(i)]) << i;
  }
  // Across the corridor at the robot at most a cell is left free next to each wall (the
  // costmap's inflation closes it).
  for (double y = 0.575; y < 1.45; y += 0.05)
    EXPECT_EQ(grid.cells[static_cast<size_t>(grid.geometry.worldToIndex({2.0, y}))], kOccupied)
        << y;
}

}  // namespace
}  // namespace coop_explore
