#include "coop_explore/mapper/keyframe.h"

#include <cmath>
#include <limits>

#include "coop_explore/common/beam_directions.h"

#include "coop_explore/mapper/keyframe_policy.h"

namespace coop_explore {
namespace mapper {

bool ScanLayout::sameSensor(const ScanLayout& o) const {
  return beams == o.beams && std::abs(angle_min_rad - o.angle_min_rad) < 1e-6 &&
         std::abs(angle_increment_rad - o.angle_increment_rad) < 1e-6 &&
         std::abs(range_min_m - o.range_min_m) < 1e-3 && std::abs(range_max_m - o.range_max_m) < 1e-3;
}

ScanCheck CleanScan(Scan* scan, double max_invalid_fraction) {
  ScanCheck check;
  const ScanLayout& l = scan->layout;
  check.beams = static_cast<int>(scan->ranges.size());
  if (!std::isfinite(l.angle_min_rad) || !std::isfinite(l.angle_increment_rad) ||
      l.angle_increment_rad <= 0.0) {
    check.problem = "angle_increment must be finite and positive";
    return check;
  }
  if (l.beams <= 0 || scan->ranges.empty()) {
    check.problem = "the scan has no beams";
    return check;
  }
  if (static_cast<int>(scan->ranges.size()) != l.beams) {
    check.problem = "the angles describe " + std::to_string(l.beams) + " beams but there are " +
                    std::to_string(scan->ranges.size()) + " ranges";
    return check;
  }
  if (!std::isfinite(l.range_min_m) || !std::isfinite(l.range_max_m) || l.range_min_m < 0.0 ||
      l.range_max_m <= l.range_min_m) {
    check.problem = "range_min/range_max are not 0 <= range_min < range_max";
    return check;
  }
  constexpr float kInf = std::numeric_limits<float>::infinity();
  constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
  for (float& r : scan->ranges) {
    if (r == kInf || (std::isfinite(r) && r >= l.range_max_m)) {
      r = kInf;
      ++check.no_returns;
    } else if (!std::isfinite(r) || r < l.range_min_m) {
      r = kNaN;
      ++check.invalid;
    } else {
      ++check.returns;
    }
  }
  if (check.invalid > max_invalid_fraction * check.beams) {
    check.problem = std::to_string(check.invalid) + " of " + std::to_string(check.beams) +
                    " beams are NaN, negative or below range_min";
  }
  return check;
}

std::vector<Eigen::Vector2d> ScanPoints(const Scan& scan, const Pose2D& sensor_offset,
                                        double max_range_m, double min_spacing_m) {
  std::vector<Eigen::Vector2d> points;
  points.reserve(scan.ranges.size());
  const double spacing2 = min_spacing_m * min_spacing_m;
  const auto directions =
      BeamDirections(scan.layout.angle_min_rad, scan.layout.angle_increment_rad, scan.ranges.size());
  const Eigen::Matrix2d rotation = sensor_offset.rotation();
  for (size_t k = 0; k < scan.ranges.size(); ++k) {
    const double r = scan.ranges[k];
    if (!std::isfinite(r) || r > max_range_m) continue;
    const Eigen::Vector2d p = sensor_offset.translation() + r * (rotation * (*directions)[k]);
    if (!points.empty() && spacing2 > 0.0 && (p - points.back()).squaredNorm() < spacing2) continue;
    points.push_back(p);
  }
  return points;
}

std::vector<std::string> KeyframePolicyOptions::Validate() const {
  std::vector<std::string> problems;
  if (!(min_travel_distance_m > 0.0))
    problems.push_back("min_travel_distance_m must be > 0");
  if (!(min_travel_heading_rad > 0.0 && min_travel_heading_rad <= M_PI))
    problems.push_back("min_travel_heading_rad must be in (0, pi]");
  return problems;
}

bool KeyframePolicy::IsKeyframe(const Pose2D& odom_pose) const {
  if (!last_) return true;
  const Pose2D d = Between(*last_, odom_pose);
  return std::hypot(d.x, d.y) >= options_.min_travel_distance_m ||
         std::abs(d.theta) >= options_.min_travel_heading_rad;
}

}  // namespace mapper
}  // namespace coop_explore
