#include "coop_explore/mapper/grid_builder.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "test_helpers.h"

namespace coop_explore {
namespace mapper {
namespace {

class GridBuilderTest : public ::testing::Test {
 protected:
  int8_t At(const OccupancyGrid& grid, const Eigen::Vector2d& p) const {
    const int i = grid.geometry.worldToIndex(p);
    return i < 0 ? kUnknown : grid.cells[static_cast<size_t>(i)];
  }
  GridBuilderOptions options_;  // 0.05 m
  const Pose2D laser_{0.2, 0.0, 0.0};
};

TEST_F(GridBuilderTest, MarksWallsOccupiedSpaceFreeAndTheRestUnknown) {
  GridBuilder builder(options_);
  const testing::World room = testing::Room();
  for (const Pose2D& pose : {Pose2D{5, 4, 0}, Pose2D{5, 4, M_PI}, Pose2D{4, 2, M_PI / 2}, Pose2D{8, 6, -M_PI / 2}})
    builder.Add(testing::SimulateScan(room, pose, laser_), laser_, pose);
  const OccupancyGrid grid = builder.ToOccupancyGrid();
  for (const auto& v : grid.cells) ASSERT_TRUE(v == kFree || v == kOccupied || v == kUnknown);
  EXPECT_EQ(At(grid, {9.99, 4.0}), kOccupied);   // east wall, just inside x = 10
  EXPECT_EQ(At(grid, {0.01, 4.0}), kOccupied);   // west wall
  EXPECT_EQ(At(grid, {5.0, 7.99}), kOccupied);   // north wall
  EXPECT_EQ(At(grid, {7.0, 4.0}), kFree);
  EXPECT_EQ(At(grid, {2.0, 4.0}), kFree);
  EXPECT_EQ(At(grid, {2.5, 5.7}), kUnknown);     // inside a box
  EXPECT_EQ(At(grid, {5.0, 9.0}), kUnknown);     // behind the north wall
  // Every occupied cell lies within one cell of a wall of the scene; free cells lie inside.
  int occupied = 0, wrong = 0;
  for (int i = 0; i < grid.geometry.size(); ++i) {
    const Eigen::Vector2d c = grid.geometry.indexToWorld(i);
    // Cells within one cell of a wall may be either (the metric of the benchmark).
    const double margin = options_.resolution_m;
    const bool inside = c.x() > -margin && c.x() < 10 + margin && c.y() > -margin && c.y() < 8 + margin;
    if (grid.cells[static_cast<size_t>(i)] == kFree && !inside) {
      ++wrong;
      ADD_FAILURE() << "free outside " << c.transpose();
    }
    if (grid.cells[static_cast<size_t>(i)] == kOccupied) {
      ++occupied;
      double best = 1e9;
      for (const auto& s : room) {
        const Eigen::Vector2d e = s.b - s.a;
        const double t = std::clamp((c - s.a).dot(e) / e.squaredNorm(), 0.0, 1.0);
        best = std::min(best, (s.a + t * e - c).norm());
      }
      if (best > 1.5 * options_.resolution_m) {
        ++wrong;
        ADD_FAILURE() << "occupied off walls " << c.transpose();
      }
    }
  }
  EXPECT_GT(occupied, 400);
  EXPECT_EQ(wrong, 0);
}

TEST_F(GridBuilderTest, RemovingAScanAtItsPoseUndoesItExactlyAcrossGrowth) {
  GridBuilder builder(options_);
  const testing::World loop = testing::Loop();
  const Pose2D a{1.5, 1.5, 0.0}, b{18.5, 12.5, M_PI};
  const Scan sa = testing::SimulateScan(loop, a, laser_), sb = testing::SimulateScan(loop, b, laser_);
  builder.Add(sa, laser_, a);
  const OccupancyGrid only_a = builder.ToOccupancyGrid();
  builder.Add(sb, laser_, b);  // grows the grid
  builder.Remove(sb, laser_, b);
  const OccupancyGrid again = builder.ToOccupancyGrid();
  // The geometry may have grown; compare cell by cell in world coordinates.
  int compared = 0;
  for (int i = 0; i < only_a.geometry.size(); ++i) {
    const Eigen::Vector2d c = only_a.geometry.indexToWorld(i);
    const int j = again.geometry.worldToIndex(c);
    ASSERT_GE(j, 0);
    ASSERT_EQ(only_a.cells[static_cast<size_t>(i)], again.cells[static_cast<size_t>(j)]);
    ++compared;
  }
  EXPECT_GT(compared, 1000);
  int hits = 0, misses = 0;
  builder.Counts({18.0, 12.0}, &hits, &misses);  // seen only by b
  EXPECT_EQ(hits + misses, 0);
}

TEST_F(GridBuilderTest, NoReturnBeamsClearFreeSpaceWithoutEndpoints) {
  GridBuilderOptions options = options_;
  options.max_free_range_m = 4.0;
  GridBuilder builder(options);
  Scan scan;
  scan.layout = testing::PioneerLaser();
  scan.ranges.assign(721, std::numeric_limits<float>::infinity());
  builder.Add(scan, Pose2D{}, Pose2D{});
  const OccupancyGrid grid = builder.ToOccupancyGrid();
  for (auto v : grid.cells) EXPECT_NE(v, kOccupied);
  EXPECT_EQ(At(grid, {3.9, 0.0}), kFree);
  EXPECT_EQ(At(grid, {-1.0, 0.0}), kUnknown);  // behind the laser
}

TEST_F(GridBuilderTest, TheFootprintUnderTheKeyframePoseIsFreeUnlessTheScanEndsThere) {
  const testing::World room = testing::Room();
  const Pose2D pose{5, 4, 0};  // laser 0.2 m ahead of base_link, looking along +x
  Scan scan = testing::SimulateScan(room, pose, laser_);
  scan.layout.range_min_m = 0.01;
  scan.ranges[360] = 0.03f;  // straight ahead: something 0.23 m in front of base_link
  GridBuilderOptions off = options_;
  off.footprint_free_radius_m = 0.0;
  GridBuilder without(off), with(options_);
  without.Add(scan, laser_, pose);
  with.Add(scan, laser_, pose);
  const OccupancyGrid a = without.ToOccupancyGrid(), b = with.ToOccupancyGrid();
  // Behind the laser no beam passes: unknown without the footprint, free with it.
  for (const Eigen::Vector2d& p : {Eigen::Vector2d(5.0, 4.0), Eigen::Vector2d(4.82, 4.0),
                                  Eigen::Vector2d(5.0, 3.82), Eigen::Vector2d(4.9, 4.15)}) {
    EXPECT_EQ(At(a, p), kUnknown) << p.transpose();
    EXPECT_EQ(At(b, p), kFree) << p.transpose();
  }
  EXPECT_EQ(At(b, {4.7, 4.0}), kUnknown);  // beyond the radius
  int hits = 0, misses = 0;
  with.Counts({5.23, 4.0}, &hits, &misses);  // the scan's own return inside the footprint wins
  EXPECT_EQ(hits, 1);
  EXPECT_EQ(misses, 0);
  // Removal takes the footprint away too.
  with.Remove(scan, laser_, pose);
  with.Counts({4.9, 4.0}, &hits, &misses);
  EXPECT_EQ(hits + misses, 0);
}

TEST_F(GridBuilderTest, ReturnsMarkedAsNotObstaclesClearUpToThemWithoutAHit) {
  const testing::World room = testing::Room();
  const Pose2D pose{5, 4, 0};
  const Scan scan = testing::SimulateScan(room, pose, laser_);
  std::vector<bool> moving(scan.ranges.size(), false);
  for (int k = 340; k <= 380; ++k) moving[static_cast<size_t>(k)] = true;  // the beams around +x
  GridBuilder builder(options_);
  builder.Add(scan, laser_, pose, moving);
  const OccupancyGrid grid = builder.ToOccupancyGrid();
  EXPECT_EQ(At(grid, {9.5, 4.0}), kFree);      // the ray up to the return
  int hits = 0, misses = 0;
  builder.Counts({9.99, 4.0}, &hits, &misses);  // the return itself: no hit, no miss
  EXPECT_EQ(hits, 0);
  builder.Counts({9.99, 2.0}, &hits, &misses);  // unmarked returns still are walls
  EXPECT_GE(hits, 1);
  builder.Remove(scan, laser_, pose, moving);
  builder.Counts({9.5, 4.0}, &hits, &misses);
  EXPECT_EQ(hits + misses, 0);
  builder.Counts({9.99, 2.0}, &hits, &misses);
  EXPECT_EQ(hits + misses, 0);
}

}  // namespace
}  // namespace mapper
}  // namespace coop_explore
