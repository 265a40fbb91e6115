#ifndef COOP_EXPLORE_MAPPER_GRID_BUILDER_H_
#define COOP_EXPLORE_MAPPER_GRID_BUILDER_H_

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "coop_explore/common/grid.h"
#include "coop_explore/common/pose2d.h"
#include "coop_explore/mapper/keyframe.h"

namespace coop_explore {
namespace mapper {

struct GridBuilderOptions {
  double resolution_m = 0.05;
  // A cell is occupied when hits / (hits + misses) reaches this, free when seen but below it.
  double occupied_ratio = 0.3;
  // Free space is traced at most this far along a beam (a no-return beam traces this far, capped
  // by the laser's range_max).
  double max_free_range_m = 30.0;
  // The grid grows by at least this much beyond the scans that need more room.
  double grow_margin_m = 5.0;
  // Scans reaching beyond this from the map origin are clipped (protects memory on bad poses).
  double max_extent_m = 250.0;
  // The robot's own footprint at each scan's pose is known free space (no laser sees under a
  // robot): the cells within this radius of base_link count a miss for the scan, except those its
  // beams end in. The Pioneer 3-AT's half width (0.25 m); 0 = off.
  double footprint_free_radius_m = 0.25;

  std::vector<std::string> Validate() const;
};

// An occupancy grid made from scans at poses, by counting per cell the scans that ended in it
// (hits) and the scans whose rays crossed it (misses); each scan counts at most once per cell, a
// hit overriding a miss. Because counting is exact, a scan is removed by rendering it again at the
// pose it was added with: this is how poses changed by an optimisation are updated incrementally.
// The grid grows to the scans' bounds; cells are fixed to the world (cell (i, j) covers
// [i, i+1) * resolution), so growth never shifts them. Not thread-safe.
class GridBuilder {
 public:
  explicit GridBuilder(const GridBuilderOptions& options) : options_(options) {}

  // Adds (+1) or removes (-1) the scan taken by a robot at `base_pose` (base_link in map), with
  // its footprint (footprint_free_radius_m). A beam k with not_obstacle[k] set (a return from
  // something that moves: another robot) traces free space up to its return, but its end cell
  // counts no hit; an empty `not_obstacle` marks none, otherwise it has one entry per beam.
  // Removing a scan that was not added with the same pose and `not_obstacle` corrupts the counts
  // (caller's duty).
  void Add(const Scan& scan, const Pose2D& sensor_offset, const Pose2D& base_pose,
           const std::vector<bool>& not_obstacle = {}) {
    Render(scan, sensor_offset, base_pose, not_obstacle, +1);
  }
  void Remove(const Scan& scan, const Pose2D& sensor_offset, const Pose2D& base_pose,
              const std::vector<bool>& not_obstacle = {}) {
    Render(scan, sensor_offset, base_pose, not_obstacle, -1);
  }
  void Clear();

  // The map cropped to the cells ever observed (empty geometry if none): 0 / 100 / -1.
  OccupancyGrid ToOccupancyGrid() const;
  // Counts at the cell holding a world point (0, 0 outside).
  void Counts(const Eigen::Vector2d& p, int* hits, int* misses) const;
  // Increments at every change.
  uint64_t revision() const { return revision_; }
  size_t memoryBytes() const;

 private:
  void Render(const Scan& scan, const Pose2D& sensor_offset, const Pose2D& base_pose,
              const std::vector<bool>& not_obstacle, int sign);
  void EnsureContains(const Eigen::Vector2i& min_cell, const Eigen::Vector2i& max_cell);
  int LocalIndex(int gx, int gy) const { return (gy - min_.y()) * width_ + (gx - min_.x()); }

  const GridBuilderOptions options_;
  Eigen::Vector2i min_{0, 0};  // global cell of local (0, 0)
  int width_ = 0;
  int height_ = 0;
  std::vector<uint16_t> hits_;
  std::vector<uint16_t> misses_;
  std::vector<uint32_t> stamp_;  // last render pass that touched a cell
  uint32_t pass_ = 0;
  bool any_observed_ = false;
  Eigen::Vector2i observed_min_{0, 0};
  Eigen::Vector2i observed_max_{0, 0};
  uint64_t revision_ = 0;
};

}  // namespace mapper
}  // namespace coop_explore

#endif  // COOP_EXPLORE_MAPPER_GRID_BUILDER_H_
