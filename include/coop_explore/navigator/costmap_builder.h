#ifndef COOP_EXPLORE_NAVIGATOR_COSTMAP_BUILDER_H_
#define COOP_EXPLORE_NAVIGATOR_COSTMAP_BUILDER_H_

#include <string>
#include <vector>

#include <Eigen/Core>

#include "coop_explore/common/costmap.h"
#include "coop_explore/common/grid.h"

namespace coop_explore {

// How an occupancy grid becomes a Costmap (common/costmap.h).
struct CostmapOptions {
  // A known cell whose centre is within this distance of an occupied cell's centre is lethal
  // (kBlocked). Default: half the width of a Pioneer 3-AT (0.505 m) ...
  double inscribed_radius_m = 0.2525;
  // ... plus this margin: the default makes the lethal radius the Pioneer 3-AT's circumscribed
  // radius (0.40 m), so the robot can turn in place anywhere on a path and passes doors centred
  // (the operator needs a few cm of clearance on each side).
  double lethal_margin_m = 0.15;
  // Beyond the lethal radius the penalty falls linearly from max_band_penalty to 0 over this band.
  double penalty_band_m = 0.6;
  // Penalty just outside the lethal radius (kPenaltyScale = 100 doubles a cell's step cost).
  int max_band_penalty = 300;
  // Values of the input grid >= this are occupied, values in [0, this) free, < 0 unknown.
  int occupied_threshold = 50;
  // Incremental updates recompute square tiles of this many cells around the changed cells ...
  int tile_size_cells = 64;
  // ... unless more than this fraction of the tiles changed, then the whole grid is rebuilt.
  double full_rebuild_fraction = 0.3;

  double lethalRadius() const { return inscribed_radius_m + lethal_margin_m; }
  std::vector<std::string> Validate() const;
};

// Builds costmaps from successive maps of one robot, recomputing only what changed. A new grid
// may differ from the previous one in size and origin (the mapper's map grows); when the
// resolution is equal and the origins differ by whole cells, the previous costmap is re-used for
// the unchanged cells, otherwise everything is rebuilt. The result equals BuildCostmap(grid)
// exactly (tested). Not thread-safe.
class CostmapBuilder {
 public:
  struct UpdateStats {
    bool full_rebuild = false;
    int changed_cells = 0;
    int recomputed_tiles = 0;
  };

  explicit CostmapBuilder(const CostmapOptions& options);
  CostmapBuilder(const CostmapBuilder&) = delete;
  CostmapBuilder& operator=(const CostmapBuilder&) = delete;

  // Replaces the costmap by one of `grid`. Precondition: grid.cells.size() == geometry.size() and
  // resolution > 0 (the conversions check this before).
  const Costmap& update(const OccupancyGrid& grid, UpdateStats* stats = nullptr);
  const Costmap& costmap() const { return costmap_; }
  bool empty() const { return costmap_.geometry.size() == 0; }
  const CostmapOptions& options() const { return options_; }

 private:
  const CostmapOptions options_;
  Costmap costmap_;
};

// One-shot build of a costmap (no previous state).
Costmap BuildCostmap(const OccupancyGrid& grid, const CostmapOptions& options);

// Occupied cells whose centre is within `radius_m` of one of `positions` become free: a robot
// stands or stood there (a teammate's start pose, its latest reported position), so what the map
// shows there is that robot's body as a laser saw it, not a wall. Without this, a robot that has
// not moved since the start keeps its teammates' start-time bodies in its map and is boxed in.
// Returns the number of cells cleared.
int ClearRobotBodies(const std::vector<Eigen::Vector2d>& positions, double radius_m, int occupied_threshold,
                     OccupancyGrid* grid);

// Every cell whose centre is within `radius_m` of one of `positions` becomes occupied: a teammate
// parked there for good (FINISHED, FAILED) is an obstacle to plan around, and the unknown cells
// under it, which no laser will ever see, are no frontier.
void MarkRobotBodies(const std::vector<Eigen::Vector2d>& positions, double radius_m,
                     OccupancyGrid* grid);

}  // namespace coop_explore

#endif  // COOP_EXPLORE_NAVIGATOR_COSTMAP_BUILDER_H_
