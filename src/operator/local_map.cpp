#include "coop_explore/operator/local_map.h"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "coop_explore/common/beam_directions.h"

namespace coop_explore {
namespace op {
namespace {

// The window origin (lower-left corner) centring it on `centre`, snapped to the resolution.
Eigen::Vector2d SnappedOrigin(const Eigen::Vector2d& centre, const GridGeometry& g) {
  const double half = 0.5 * g.width * g.resolution_m;
  return {std::round((centre.x() - half) / g.resolution_m) * g.resolution_m,
          std::round((centre.y() - half) / g.resolution_m) * g.resolution_m};
}

// Cell coordinates of a point for the line iterator; far points are pulled in so that the
// conversion to int cannot overflow (the iterator clips at the window anyway).
cv::Point ToCvCell(const GridGeometry& g, const Eigen::Vector2d& p) {
  const double limit = 4.0 * (g.width + g.height);
  const double fx = std::clamp((p.x() - g.origin.x()) / g.resolution_m, -limit, limit);
  const double fy = std::clamp((p.y() - g.origin.y()) / g.resolution_m, -limit, limit);
  return {static_cast<int>(std::floor(fx)), static_cast<int>(std::floor(fy))};
}

// `grid` moved to the window `moved`, `shift` cells off: what leaves it is forgotten, what enters
// it is `fill`.
template <typename T>
Grid<T> Shifted(const Grid<T>& grid, const GridGeometry& moved, int shift_x, int shift_y, T fill) {
  const GridGeometry& g = grid.geometry;
  Grid<T> next(moved, fill);
  for (int cy = 0; cy < moved.height; ++cy) {
    const int oy = cy + shift_y;
    if (oy < 0 || oy >= g.height) continue;
    const int x0 = std::max(0, -shift_x), x1 = std::min(moved.width, g.width - shift_x);
    if (x0 >= x1) continue;
    std::copy(&grid.at(x0 + shift_x, oy), &grid.at(x0 + shift_x, oy) + (x1 - x0), &next.at(x0, cy));
  }
  return next;
}

// Whether every beam from `origin` with a direction between the unit `first` and `last` (one
// cell line's beams, in angle order) passes farther than a quarter of the cell side from the
// centre of the cell (side `resolution_m`) at `centre`: they miss the cell's core (a beam through
// a cell's middle half is evidence that the cell is free).
bool BeamsMissCore(const Eigen::Vector2d& origin, const Eigen::Vector2d& first,
                   const Eigen::Vector2d& last, const Eigen::Vector2d& centre,
                   double resolution_m) {
  const Eigen::Vector2d d = centre - origin;
  const double to_first = first.x() * d.y() - first.y() * d.x();
  const double to_last = last.x() * d.y() - last.y() * d.x();
  if (to_first * to_last <= 0.0 && d.dot(first) > 0.0) return false;  // between them
  return std::min(std::abs(to_first), std::abs(to_last)) > 0.25 * resolution_m;
}

}  // namespace

std::vector<std::string> LocalMapOptions::Validate() const {
  std::vector<std::string> problems;
  if (!(resolution_m > 0.0)) problems.push_back("local_map_resolution_m must be > 0");
  if (!(size_m > 0.0)) problems.push_back("local_map_size_m must be > 0");
  if (resolution_m > 0.0 && size_m > 0.0 &&
      (size_m / resolution_m < 10.0 || size_m / resolution_m > 4000.0))
    problems.push_back("local_map_size_m / local_map_resolution_m must be in [10, 4000] cells");
  if (!(recenter_distance_m >= 0.0) || !(recenter_distance_m < 0.25 * size_m))
    problems.push_back("local_map_recenter_distance_m must be in [0, local_map_size_m / 4)");
  if (moving_hold_scans < 0 || moving_hold_scans > 1000)
    problems.push_back("local_map_moving_hold_scans must be in [0, 1000]");
  return problems;
}

LocalMap::LocalMap(const LocalMapOptions& options) : options_(options) {
  GridGeometry g;
  g.resolution_m = options.resolution_m;
  g.width = g.height = static_cast<int>(std::lround(options.size_m / options.resolution_m));
  g.origin = SnappedOrigin(Eigen::Vector2d::Zero(), g);
  cells_ = Grid<uint8_t>(g, kUnknownCell);
  moving_until_ = Grid<uint32_t>(g, 0);
  hit_now_ = Grid<uint8_t>(g, kNotHit);
}

void LocalMap::Follow(const Eigen::Vector2d& position) {
  const GridGeometry& g = cells_.geometry;
  const Eigen::Vector2d centre = g.origin + 0.5 * g.resolution_m * Eigen::Vector2d(g.width, g.height);
  const Eigen::Vector2d off = position - centre;
  if (std::abs(off.x()) <= options_.recenter_distance_m &&
      std::abs(off.y()) <= options_.recenter_distance_m)
    return;
  GridGeometry moved = g;
  moved.origin = SnappedOrigin(position, g);
  const int shift_x = static_cast<int>(std::lround((moved.origin.x() - g.origin.x()) / g.resolution_m));
  const int shift_y = static_cast<int>(std::lround((moved.origin.y() - g.origin.y()) / g.resolution_m));
  ForgetLatestHits();  // indices of the old window
  cells_ = Shifted(cells_, moved, shift_x, shift_y, uint8_t{kUnknownCell});
  hit_now_.geometry = moved;
  moving_until_ = Shifted(moving_until_, moved, shift_x, shift_y, uint32_t{0});
}

ScanInsertResult LocalMap::Insert(const LaserScan2D& scan, const Pose2D& sensor_pose) {
  ScanInsertResult result;
  const GridGeometry& g = cells_.geometry;
  cv::Mat image(g.height, g.width, CV_8UC1, cells_.cells.data());
  const cv::Point origin_cell = ToCvCell(g, sensor_pose.translation());
  ForgetLatestHits();
  if (options_.moving_hold_scans > 0) previous_ = cells_;
  ++scans_;
  const auto directions = BeamDirections(scan.angle_min_rad, scan.angle_increment_rad, scan.ranges.size());
  const Eigen::Matrix2d rotation = sensor_pose.rotation();
  // First the cell lines, each with the directions of the first and last beam it serves
  // (consecutive beams often share one), then the freeing, which needs both.
  struct Line {
    cv::Point from, end;
    bool mark;
    Eigen::Vector2d first, last;  // the directions of its first and last beam
  };
  std::vector<Line> lines;
  lines.reserve(scan.ranges.size());
  cv::Point last_from(-1, -1), last_end(-1, -1);
  bool last_mark = false;
  for (size_t i = 0; i < scan.ranges.size(); ++i) {
    const double r = scan.ranges[i];
    const bool no_return = r >= scan.range_max_m;  // includes +inf
    if (std::isnan(r) || (!no_return && (r < scan.range_min_m || r < 0.0))) {
      ++result.invalid;
      continue;
    }
    if (no_return) {
      ++result.no_returns;
      if (!options_.clear_on_no_return) continue;
    } else {
      ++result.hits;
    }
    const double length = no_return ? scan.range_max_m : r;
    const Eigen::Vector2d direction = rotation * (*directions)[i];
    const Eigen::Vector2d end = sensor_pose.translation() + length * direction;
    cv::Point end_cell = ToCvCell(g, end);
    const bool mark = !no_return && g.contains(end_cell.x, end_cell.y);
    // The iterator walks the line clipped to the window: clipped here, a beam whose clipped
    // line is the previous beam's (neighbouring beams ending in one cell, 4 to 11 of them at
    // 1 to 3 m) frees the same cells again and is skipped.
    cv::Point from = origin_cell;
    if (!cv::clipLine(image.size(), from, end_cell)) continue;
    if (from == last_from && end_cell == last_end && mark == last_mark) {
      lines.back().last = direction;
      continue;
    }
    last_from = from;
    last_end = end_cell;
    last_mark = mark;
    if (mark) hit_cells_.push_back(g.index(end_cell.x, end_cell.y));
    lines.push_back({from, end_cell, mark, direction, direction});
  }
  for (const Line& line : lines) {
    cv::LineIterator it(image, line.from, line.end, 8);
    for (int k = 0; k < it.count; ++k, ++it) {
      const cv::Point p = it.pos();
      if (line.mark && p == line.end) break;
      // An obstacle cell stays where the beam is weak evidence against it, or it would be freed
      // for good just out of the laser's view (hospital runs: a rear corner turned into a door
      // jamb the map had seen, then freed by the last beam along the jamb's end face). The line
      // strays up to a cell off the beams: a cell they pass off its middle they may not have
      // crossed at all.
      if (**it == kOccupiedCell && BeamsMissCore(sensor_pose.translation(), line.first, line.last,
                                                 g.cellToWorld(p.x, p.y), g.resolution_m))
        continue;
      **it = kFreeCell;
    }
  }
  for (const int index : hit_cells_) hit_now_.cells[static_cast<size_t>(index)] = kHit;
  for (const int index : hit_cells_) {
    if (options_.moving_hold_scans > 0 && cells_.cells[static_cast<size_t>(index)] != kOccupiedCell)
      FlagIfMoving(index);
    cells_.cells[static_cast<size_t>(index)] = kOccupiedCell;
  }
  return result;
}

void LocalMap::FlagIfMoving(int index) {
  const GridGeometry& g = cells_.geometry;
  if (previous_.cells[static_cast<size_t>(index)] != kFreeCell) return;  // unknown: first sight
  const int cx = index % g.width, cy = index / g.width;
  // Next to a static occupied cell: a static surface seen one cell off (range noise, grazing
  // rays) -- or an obstacle that came a cell or two closer, its previous front now hidden behind
  // this return (another robot driving towards this one): that is only "appeared" (no margin,
  // evidence for the tracker). Next to moving cells only, or in free space: the obstacle moved here.
  bool beside_static = false, beside_visible_static = false;
  for (int dy = -1; dy <= 1; ++dy)
    for (int dx = -1; dx <= 1; ++dx) {
      if ((dx == 0 && dy == 0) || !g.contains(cx + dx, cy + dy)) continue;
      if (previous_.at(cx + dx, cy + dy) == kOccupiedCell && moving_until_.at(cx + dx, cy + dy) + 1 <= scans_) {
        beside_static = true;
        if (hit_now_.at(cx + dx, cy + dy) != kNotHit) beside_visible_static = true;
      }
    }
  if (!beside_visible_static) hit_now_.cells[static_cast<size_t>(index)] = kHitAppeared;
  if (beside_static) return;
  moving_until_.cells[static_cast<size_t>(index)] = scans_ + static_cast<uint32_t>(options_.moving_hold_scans);
}

void LocalMap::Clear() {
  std::fill(cells_.cells.begin(), cells_.cells.end(), kUnknownCell);
  std::fill(moving_until_.cells.begin(), moving_until_.cells.end(), 0u);
  ForgetLatestHits();
}

void LocalMap::ForgetLatestHits() {
  for (const int index : hit_cells_) hit_now_.cells[static_cast<size_t>(index)] = kNotHit;
  hit_cells_.clear();
}

std::vector<Eigen::Vector2d> LocalMap::OccupiedCentres() const {
  std::vector<Eigen::Vector2d> centres;
  OccupiedCentres(&centres);
  return centres;
}

void LocalMap::OccupiedCentres(std::vector<Eigen::Vector2d>* centres) const {
  centres->clear();
  const GridGeometry& g = cells_.geometry;
  for (int i = 0; i < g.size(); ++i)
    if (cells_.cells[static_cast<size_t>(i)] == kOccupiedCell) centres->push_back(g.indexToWorld(i));
}

std::vector<Eigen::Vector2d> LocalMap::UnknownEdgeCentres(const Eigen::Vector2d& centre, double half_side_m) const {
  std::vector<Eigen::Vector2d> centres;
  const GridGeometry& g = cells_.geometry;
  const auto known = [&](int cx, int cy) {
    return g.contains(cx, cy) && cells_.cells[static_cast<size_t>(g.index(cx, cy))] != kUnknownCell;
  };
  const Eigen::Vector2i c = g.worldToCell(centre);
  const int r = static_cast<int>(std::ceil(std::max(0.0, half_side_m) / g.resolution_m));
  for (int cy = std::max(0, c.y() - r); cy <= std::min(g.height - 1, c.y() + r); ++cy)
    for (int cx = std::max(0, c.x() - r); cx <= std::min(g.width - 1, c.x() + r); ++cx)
      if (cells_.cells[static_cast<size_t>(g.index(cx, cy))] == kUnknownCell &&
          (known(cx - 1, cy) || known(cx + 1, cy) || known(cx, cy - 1) || known(cx, cy + 1)))
        centres.push_back(g.cellToWorld(cx, cy));
  return centres;
}

std::vector<Eigen::Vector2d> LocalMap::MovingCentres() const {
  std::vector<Eigen::Vector2d> centres;
  const GridGeometry& g = cells_.geometry;
  for (int i = 0; i < g.size(); ++i)
    if (cells_.cells[static_cast<size_t>(i)] == kOccupiedCell && moving_until_.cells[static_cast<size_t>(i)] > scans_)
      centres.push_back(g.indexToWorld(i));
  return centres;
}

std::vector<LocalMap::Hit> LocalMap::LatestHits() const {
  std::vector<Hit> hits;
  int previous = -1;
  for (const int index : hit_cells_) {
    if (index == previous) continue;
    previous = index;
    hits.push_back({cells_.geometry.indexToWorld(index), moving_until_.cells[static_cast<size_t>(index)] > scans_,
                    hit_now_.cells[static_cast<size_t>(index)] == kHitAppeared});
  }
  return hits;
}

void LocalMap::MarkOccupied(const Eigen::Vector2d& point) {
  const int index = cells_.geometry.worldToIndex(point);
  if (index >= 0) cells_.cells[static_cast<size_t>(index)] = kOccupiedCell;
}

void LocalMap::MarkFreeIfUnknown(const Eigen::Vector2d& point) {
  const int index = cells_.geometry.worldToIndex(point);
  if (index >= 0 && cells_.cells[static_cast<size_t>(index)] == kUnknownCell)
    cells_.cells[static_cast<size_t>(index)] = kFreeCell;
}

}  // namespace op
}  // namespace coop_explore
