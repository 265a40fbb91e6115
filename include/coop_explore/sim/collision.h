#ifndef COOP_EXPLORE_SIM_COLLISION_H_
#define COOP_EXPLORE_SIM_COLLISION_H_

#include <vector>

#include "coop_explore/common/grid.h"
#include "coop_explore/common/pose2d.h"

namespace coop_explore {
namespace sim {

// A rectangle centred on base_link (length along x, width along y).
struct Footprint {
  double length_m = 0.626;
  double width_m = 0.505;
  double halfDiagonal() const { return 0.5 * std::hypot(length_m, width_m); }
};

// True if the footprint at `pose` overlaps (with positive area) an occupied cell of `grid`, or
// reaches outside the grid. Cells are squares; the test is exact (separating axes).
bool FootprintHitsGrid(const OccupancyGrid& grid, const Pose2D& pose, const Footprint& footprint);

// The occupied cells (indices) the footprint at `pose` overlaps as FootprintHitsGrid tests it
// (cells outside the grid are not listed): where a contact touched.
std::vector<int> FootprintHitCells(const OccupancyGrid& grid, const Pose2D& pose, const Footprint& footprint);

// True if the two footprints overlap (separating axes on the two rectangles).
bool FootprintsOverlap(const Pose2D& a, const Footprint& fa, const Pose2D& b, const Footprint& fb);

// The grid cells whose centres lie inside the footprint at `pose` (for drawing robots into the
// laser's grid); cells outside the grid are skipped. Appends indices to *cells.
void FootprintCells(const GridGeometry& geometry, const Pose2D& pose, const Footprint& footprint,
                    std::vector<int>* cells);

}  // namespace sim
}  // namespace coop_explore

#endif  // COOP_EXPLORE_SIM_COLLISION_H_
