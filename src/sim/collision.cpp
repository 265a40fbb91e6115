#include "coop_explore/sim/collision.h"

#include <algorithm>
#include <cmath>

namespace coop_explore {
namespace sim {
namespace {

// The cell range covered by the axis-aligned box of the footprint (may exceed the grid).
struct CellBox {
  int x0, y0, x1, y1;
};

CellBox BoundingCells(const GridGeometry& g, const Pose2D& pose, const Footprint& f,
                      double* extent_x, double* extent_y) {
  const double c = std::abs(std::cos(pose.theta)), s = std::abs(std::sin(pose.theta));
  const double hx = 0.5 * f.length_m, hy = 0.5 * f.width_m;
  *extent_x = hx * c + hy * s;
  *extent_y = hx * s + hy * c;
  const double r = g.resolution_m;
  return {static_cast<int>(std::floor((pose.x - *extent_x - g.origin.x()) / r)),
          static_cast<int>(std::floor((pose.y - *extent_y - g.origin.y()) / r)),
          static_cast<int>(std::floor((pose.x + *extent_x - g.origin.x()) / r)),
          static_cast<int>(std::floor((pose.y + *extent_y - g.origin.y()) / r))};
}

// Calls hit(cell) for the occupied cells the footprint at `pose` overlaps (exact, separating
// axes), in index order, until it returns true; returns whether it did. `box`, `ex`, `ey`:
// BoundingCells of the footprint (the caller has them).
template <typename Hit>
bool ForEachHitCell(const OccupancyGrid& grid, const Pose2D& pose, const Footprint& footprint, const CellBox& box,
                    double ex, double ey, const Hit& hit) {
  const GridGeometry& g = grid.geometry;
  const double c = std::cos(pose.theta), s = std::sin(pose.theta);
  const double h = 0.5 * g.resolution_m;
  const double cell_on_axes = h * (std::abs(c) + std::abs(s));  // square projected on robot axes
  const double hx = 0.5 * footprint.length_m + cell_on_axes;
  const double hy = 0.5 * footprint.width_m + cell_on_axes;
  const double rx = ex + h, ry = ey + h;
  for (int cy = std::max(0, box.y0); cy <= std::min(g.height - 1, box.y1); ++cy) {
    const int8_t* row = &grid.cells[static_cast<size_t>(cy) * g.width];
    const double wy = g.origin.y() + (cy + 0.5) * g.resolution_m - pose.y;
    if (std::abs(wy) >= ry) continue;
    for (int cx = std::max(0, box.x0); cx <= std::min(g.width - 1, box.x1); ++cx) {
      if (row[cx] == kFree) continue;
      const double wx = g.origin.x() + (cx + 0.5) * g.resolution_m - pose.x;
      if (std::abs(wx) >= rx) continue;
      const double lx = c * wx + s * wy, ly = -s * wx + c * wy;
      if (std::abs(lx) < hx && std::abs(ly) < hy && hit(cy * g.width + cx)) return true;
    }
  }
  return false;
}

}  // namespace

bool FootprintHitsGrid(const OccupancyGrid& grid, const Pose2D& pose, const Footprint& footprint) {
  const GridGeometry& g = grid.geometry;
  double ex, ey;
  const CellBox box = BoundingCells(g, pose, footprint, &ex, &ey);
  if (box.x0 < 0 || box.y0 < 0 || box.x1 >= g.width || box.y1 >= g.height) return true;
  return ForEachHitCell(grid, pose, footprint, box, ex, ey, [](int) { return true; });
}

std::vector<int> FootprintHitCells(const OccupancyGrid& grid, const Pose2D& pose, const Footprint& footprint) {
  double ex, ey;
  const CellBox box = BoundingCells(grid.geometry, pose, footprint, &ex, &ey);
  std::vector<int> cells;
  ForEachHitCell(grid, pose, footprint, box, ex, ey, [&cells](int cell) {
    cells.push_back(cell);
    return false;
  });
  return cells;
}

bool FootprintsOverlap(const Pose2D& a, const Footprint& fa, const Pose2D& b, const Footprint& fb) {
  const Eigen::Vector2d d(b.x - a.x, b.y - a.y);
  if (d.norm() >= fa.halfDiagonal() + fb.halfDiagonal()) return false;
  const Eigen::Vector2d axes[4] = {{std::cos(a.theta), std::sin(a.theta)},
                                   {-std::sin(a.theta), std::cos(a.theta)},
                                   {std::cos(b.theta), std::sin(b.theta)},
                                   {-std::sin(b.theta), std::cos(b.theta)}};
  for (const Eigen::Vector2d& axis : axes) {
    const double ra = 0.5 * fa.length_m * std::abs(axis.dot(axes[0])) +
                      0.5 * fa.width_m * std::abs(axis.dot(axes[1]));
    const double rb = 0.5 * fb.length_m * std::abs(axis.dot(axes[2])) +
                      0.5 * fb.width_m * std::abs(axis.dot(axes[3]));
    if (std::abs(axis.dot(d)) >= ra + rb) return false;
  }
  return true;
}

void FootprintCells(const GridGeometry& g, const Pose2D& pose, const Footprint& footprint,
                    std::vector<int>* cells) {
  double ex, ey;
  const CellBox box = BoundingCells(g, pose, footprint, &ex, &ey);
  const double c = std::cos(pose.theta), s = std::sin(pose.theta);
  const double hx = 0.5 * footprint.length_m, hy = 0.5 * footprint.width_m;
  for (int cy = std::max(0, box.y0); cy <= std::min(g.height - 1, box.y1); ++cy) {
    const double wy = g.origin.y() + (cy + 0.5) * g.resolution_m - pose.y;
    for (int cx = std::max(0, box.x0); cx <= std::min(g.width - 1, box.x1); ++cx) {
      const double wx = g.origin.x() + (cx + 0.5) * g.resolution_m - pose.x;
      const double lx = c * wx + s * wy, ly = -s * wx + c * wy;
      if (std::abs(lx) <= hx && std::abs(ly) <= hy) cells->push_back(g.index(cx, cy));
    }
  }
}

}  // namespace sim
}  // namespace coop_explore
