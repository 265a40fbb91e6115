#include "coop_explore/mapper/grid_builder.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "coop_explore/common/beam_directions.h"

namespace coop_explore {
namespace mapper {

std::vector<std::string> GridBuilderOptions::Validate() const {
  std::vector<std::string> p;
  if (!(resolution_m >= 0.01 && resolution_m <= 1.0)) p.push_back("resolution_m must be in [0.01, 1]");
  if (!(occupied_ratio > 0.0 && occupied_ratio <= 1.0)) p.push_back("occupied_ratio must be in (0, 1]");
  if (!(max_free_range_m > 0.0)) p.push_back("max_free_range_m must be > 0");
  if (!(grow_margin_m >= 0.0)) p.push_back("grow_margin_m must be >= 0");
  if (!(max_extent_m > 1.0)) p.push_back("max_extent_m must be > 1");
  if (!(footprint_free_radius_m >= 0.0 && footprint_free_radius_m <= 2.0))
    p.push_back("footprint_free_radius_m must be in [0, 2]");
  return p;
}

void GridBuilder::Clear() {
  width_ = height_ = 0;
  hits_.clear();
  misses_.clear();
  stamp_.clear();
  any_observed_ = false;
  ++revision_;
}

size_t GridBuilder::memoryBytes() const {
  return hits_.capacity() * sizeof(uint16_t) + misses_.capacity() * sizeof(uint16_t) +
         stamp_.capacity() * sizeof(uint32_t);
}

void GridBuilder::EnsureContains(const Eigen::Vector2i& lo, const Eigen::Vector2i& hi) {
  if (width_ > 0 && lo.x() >= min_.x() && lo.y() >= min_.y() && hi.x() < min_.x() + width_ &&
      hi.y() < min_.y() + height_)
    return;
  const int margin = static_cast<int>(std::ceil(options_.grow_margin_m / options_.resolution_m));
  Eigen::Vector2i new_min = lo - Eigen::Vector2i::Constant(margin);
  Eigen::Vector2i new_max = hi + Eigen::Vector2i::Constant(margin);
  if (width_ > 0) {
    new_min = new_min.cwiseMin(min_);
    new_max = new_max.cwiseMax(Eigen::Vector2i(min_.x() + width_ - 1, min_.y() + height_ - 1));
  }
  const int w = new_max.x() - new_min.x() + 1, h = new_max.y() - new_min.y() + 1;
  std::vector<uint16_t> hits(static_cast<size_t>(w) * h, 0), misses(hits.size(), 0);
  std::vector<uint32_t> stamp(hits.size(), 0);
  for (int y = 0; y < height_; ++y) {
    const size_t from = static_cast<size_t>(y) * width_;
    const size_t to = static_cast<size_t>(y + min_.y() - new_min.y()) * w + (min_.x() - new_min.x());
    std::copy_n(hits_.begin() + from, width_, hits.begin() + to);
    std::copy_n(misses_.begin() + from, width_, misses.begin() + to);
    std::copy_n(stamp_.begin() + from, width_, stamp.begin() + to);
  }
  hits_.swap(hits);
  misses_.swap(misses);
  stamp_.swap(stamp);
  min_ = new_min;
  width_ = w;
  height_ = h;
}

void GridBuilder::Render(const Scan& scan, const Pose2D& sensor_offset, const Pose2D& base_pose,
                         const std::vector<bool>& not_obstacle, int sign) {
  const double res = options_.resolution_m;
  const Pose2D sensor = base_pose * sensor_offset;
  const double free_range = std::min(options_.max_free_range_m, scan.layout.range_max_m);
  const double extent = options_.max_extent_m;
  auto cell_of = [&](const Eigen::Vector2d& p) {
    return Eigen::Vector2i(static_cast<int>(std::floor(std::clamp(p.x(), -extent, extent) / res)),
                           static_cast<int>(std::floor(std::clamp(p.y(), -extent, extent) / res)));
  };
  // Beam end cells (and whether they are hits), in beam order.
  struct Beam {
    Eigen::Vector2i end;
    bool hit;       // the end cell counts a hit
    bool end_free;  // the end cell counts a miss (a no-return beam)
  };
  const bool masked = not_obstacle.size() == scan.ranges.size();
  std::vector<Beam> beams;
  beams.reserve(scan.ranges.size());
  const Eigen::Vector2i origin = cell_of(sensor.translation());
  Eigen::Vector2i lo = origin, hi = origin;
  const auto directions =
      BeamDirections(scan.layout.angle_min_rad, scan.layout.angle_increment_rad, scan.ranges.size());
  const Eigen::Matrix2d rotation = sensor.rotation();
  for (size_t k = 0; k < scan.ranges.size(); ++k) {
    const float r = scan.ranges[k];
    if (std::isnan(r)) continue;
    const bool returned = std::isfinite(r) && r <= free_range;
    const double length = returned ? r : free_range;
    const Eigen::Vector2i end = cell_of(sensor.translation() + length * (rotation * (*directions)[k]));
    beams.push_back({end, returned && !(masked && not_obstacle[k]), !returned});
    lo = lo.cwiseMin(end);
    hi = hi.cwiseMax(end);
  }
  if (beams.empty()) return;
  // The footprint's cells (centre cell and those whose centres are within the radius).
  const double fr = options_.footprint_free_radius_m;
  const Eigen::Vector2i centre = cell_of(base_pose.translation());
  const int fc = static_cast<int>(std::ceil(fr / res));
  if (fr > 0.0) {
    lo = lo.cwiseMin(centre - Eigen::Vector2i::Constant(fc));
    hi = hi.cwiseMax(centre + Eigen::Vector2i::Constant(fc));
  }
  if (sign > 0) EnsureContains(lo, hi);
  if (width_ == 0) return;
  if (++pass_ == 0) {  // wrapped: forget old passes
    std::fill(stamp_.begin(), stamp_.end(), 0);
    pass_ = 1;
  }
  auto inside = [&](int gx, int gy) {
    return gx >= min_.x() && gy >= min_.y() && gx < min_.x() + width_ && gy < min_.y() + height_;
  };
  auto count = [sign](uint16_t& c) {
    if (sign > 0) {
      if (c < 0xffff) ++c;
    } else if (c > 0) {
      --c;
    }
  };
  // Hits first, so a cell a beam ends in is never also counted as a miss by this scan.
  for (const Beam& b : beams) {
    if (!b.hit || !inside(b.end.x(), b.end.y())) continue;
    const int i = LocalIndex(b.end.x(), b.end.y());
    if (stamp_[i] == pass_) continue;
    stamp_[i] = pass_;
    count(hits_[i]);
  }
  // Free cells: Bresenham from the sensor cell to the end cell, end excluded. A beam ending in
  // the previous beam's end cell (neighbours, 4 to 11 of them at 1 to 3 m) walks the same cells.
  for (size_t k = 0; k < beams.size(); ++k) {
    const Beam& b = beams[k];
    if (k > 0 && b.end == beams[k - 1].end && b.end_free == beams[k - 1].end_free) continue;
    int x = origin.x(), y = origin.y();
    const int dx = std::abs(b.end.x() - x), dy = -std::abs(b.end.y() - y);
    const int sx = x < b.end.x() ? 1 : -1, sy = y < b.end.y() ? 1 : -1;
    int err = dx + dy;
    while (x != b.end.x() || y != b.end.y()) {
      if (inside(x, y)) {
        const int i = LocalIndex(x, y);
        if (stamp_[i] != pass_) {
          stamp_[i] = pass_;
          count(misses_[i]);
        }
      }
      const int e2 = 2 * err;
      if (e2 >= dy) {
        err += dy;
        x += sx;
      }
      if (e2 <= dx) {
        err += dx;
        y += sy;
      }
    }
    if (b.end_free && inside(x, y)) {  // a no-return beam's last cell is free too
      const int i = LocalIndex(x, y);
      if (stamp_[i] != pass_) {
        stamp_[i] = pass_;
        count(misses_[i]);
      }
    }
  }
  // The footprint: free where this scan's beams did not end.
  if (fr > 0.0) {
    const double r2 = fr * fr;
    for (int y = centre.y() - fc; y <= centre.y() + fc; ++y)
      for (int x = centre.x() - fc; x <= centre.x() + fc; ++x) {
        const Eigen::Vector2d c((x + 0.5) * res, (y + 0.5) * res);
        if (!(x == centre.x() && y == centre.y()) && (c - base_pose.translation()).squaredNorm() > r2) continue;
        if (!inside(x, y)) continue;
        const int i = LocalIndex(x, y);
        if (stamp_[i] == pass_) continue;
        stamp_[i] = pass_;
        count(misses_[i]);
      }
  }
  if (sign > 0) {
    if (!any_observed_) {
      observed_min_ = lo;
      observed_max_ = hi;
      any_observed_ = true;
    } else {
      observed_min_ = observed_min_.cwiseMin(lo);
      observed_max_ = observed_max_.cwiseMax(hi);
    }
  }
  ++revision_;
}

OccupancyGrid GridBuilder::ToOccupancyGrid() const {
  OccupancyGrid out;
  out.geometry.resolution_m = options_.resolution_m;
  if (!any_observed_ || width_ == 0) return out;
  const Eigen::Vector2i lo = observed_min_.cwiseMax(min_);
  const Eigen::Vector2i hi =
      observed_max_.cwiseMin(Eigen::Vector2i(min_.x() + width_ - 1, min_.y() + height_ - 1));
  out.geometry.origin = lo.cast<double>() * options_.resolution_m;
  out.geometry.width = hi.x() - lo.x() + 1;
  out.geometry.height = hi.y() - lo.y() + 1;
  out.cells.assign(static_cast<size_t>(out.geometry.size()), kUnknown);
  const double ratio = options_.occupied_ratio;
  for (int y = 0; y < out.geometry.height; ++y) {
    const int row = LocalIndex(lo.x(), lo.y() + y);
    int8_t* dst = out.cells.data() + static_cast<size_t>(y) * out.geometry.width;
    for (int x = 0; x < out.geometry.width; ++x) {
      const int h = hits_[row + x], m = misses_[row + x];
      if (h + m == 0) continue;
      dst[x] = h >= ratio * (h + m) ? kOccupied : kFree;
    }
  }
  return out;
}

void GridBuilder::Counts(const Eigen::Vector2d& p, int* hits, int* misses) const {
  *hits = *misses = 0;
  const int gx = static_cast<int>(std::floor(p.x() / options_.resolution_m));
  const int gy = static_cast<int>(std::floor(p.y() / options_.resolution_m));
  if (width_ == 0 || gx < min_.x() || gy < min_.y() || gx >= min_.x() + width_ ||
      gy >= min_.y() + height_)
    return;
  *hits = hits_[LocalIndex(gx, gy)];
  *misses = misses_[LocalIndex(gx, gy)];
}

}  // namespace mapper
}  // namespace coop_explore
