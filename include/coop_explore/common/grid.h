#ifndef COOP_EXPLORE_COMMON_GRID_H_
#define COOP_EXPLORE_COMMON_GRID_H_

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

namespace coop_explore {

// Where a grid lies in the world: square cells of `resolution_m`, cell (0, 0) has its lower-left
// corner at `origin` (as nav_msgs/MapMetaData, without rotation). Row-major, x fastest.
struct GridGeometry {
  double resolution_m = 0.05;
  Eigen::Vector2d origin = Eigen::Vector2d::Zero();
  int width = 0;
  int height = 0;

  int size() const { return width * height; }
  bool contains(int cx, int cy) const { return cx >= 0 && cy >= 0 && cx < width && cy < height; }
  int index(int cx, int cy) const { return cy * width + cx; }
  int cellX(int index) const { return index % width; }
  int cellY(int index) const { return index / width; }
  // The cell holding a world point; may lie outside the grid (check with contains()).
  Eigen::Vector2i worldToCell(const Eigen::Vector2d& p) const {
    return {static_cast<int>(std::floor((p.x() - origin.x()) / resolution_m)),
            static_cast<int>(std::floor((p.y() - origin.y()) / resolution_m))};
  }
  // The index of the cell holding a world point, or -1 outside the grid.
  int worldToIndex(const Eigen::Vector2d& p) const {
    const Eigen::Vector2i c = worldToCell(p);
    return contains(c.x(), c.y()) ? index(c.x(), c.y()) : -1;
  }
  // The centre of a cell.
  Eigen::Vector2d cellToWorld(int cx, int cy) const {
    return {origin.x() + (cx + 0.5) * resolution_m, origin.y() + (cy + 0.5) * resolution_m};
  }
  Eigen::Vector2d indexToWorld(int index) const { return cellToWorld(cellX(index), cellY(index)); }
  bool operator==(const GridGeometry& o) const {
    return resolution_m == o.resolution_m && origin == o.origin && width == o.width &&
           height == o.height;
  }
};

// A dense grid of T over a GridGeometry.
template <typename T>
struct Grid {
  GridGeometry geometry;
  std::vector<T> cells;

  Grid() = default;
  Grid(const GridGeometry& g, T fill) : geometry(g), cells(static_cast<size_t>(g.size()), fill) {}
  T& at(int cx, int cy) { return cells[static_cast<size_t>(geometry.index(cx, cy))]; }
  const T& at(int cx, int cy) const { return cells[static_cast<size_t>(geometry.index(cx, cy))]; }
};

// Calls visit(index) for every cell of `g` whose centre is within `radius_m` of `centre`, and for
// the cell holding `centre` (if inside the grid) even when the radius is smaller than a cell.
template <typename Visit>
void ForEachCellInDisk(const GridGeometry& g, const Eigen::Vector2d& centre, double radius_m,
                       Visit visit) {
  if (!centre.allFinite() || !(radius_m >= 0.0)) return;
  const Eigen::Vector2i c = g.worldToCell(centre);
  const int r = static_cast<int>(std::ceil(radius_m / g.resolution_m));
  const double r2 = radius_m * radius_m;
  for (int y = std::max(0, c.y() - r); y <= std::min(g.height - 1, c.y() + r); ++y)
    for (int x = std::max(0, c.x() - r); x <= std::min(g.width - 1, c.x() + r); ++x)
      if ((x == c.x() && y == c.y()) || (g.cellToWorld(x, y) - centre).squaredNorm() <= r2)
        visit(g.index(x, y));
}

// Occupancy values as nav_msgs/OccupancyGrid carries them.
constexpr int8_t kFree = 0;
constexpr int8_t kOccupied = 100;
constexpr int8_t kUnknown = -1;
using OccupancyGrid = Grid<int8_t>;

}  // namespace coop_explore

#endif  // COOP_EXPLORE_COMMON_GRID_H_
