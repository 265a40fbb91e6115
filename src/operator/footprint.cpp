#include "coop_explore/operator/footprint.h"

#include <algorithm>
#include <cmath>

namespace coop_explore {
namespace op {

std::vector<std::string> Footprint::Validate() const {
  std::vector<std::string> problems;
  if (!(length_m > 0.0)) problems.push_back("footprint_length_m must be > 0");
  if (!(width_m > 0.0)) problems.push_back("footprint_width_m must be > 0");
  if (!std::isfinite(center_x_m)) problems.push_back("footprint_center_x_m must be finite");
  return problems;
}

double Footprint::OuterRadius() const {
  return std::hypot(std::abs(center_x_m) + 0.5 * length_m, 0.5 * width_m);
}

double DistanceToFootprint(const Footprint& footprint, const Pose2D& pose,
                           const Eigen::Vector2d& point) {
  return PlacedFootprint(footprint, pose).distanceTo(point);
}

PlacedFootprint::PlacedFootprint(const Footprint& footprint, const Pose2D& pose)
    : footprint_(footprint), pose_(pose), cos_(std::cos(pose.theta)), sin_(std::sin(pose.theta)) {}

Eigen::Vector2d PlacedFootprint::Gap(const Eigen::Vector2d& point) const {
  const double c = cos_, s = sin_;
  const double wx = point.x() - pose_.x, wy = point.y() - pose_.y;
  const double lx = c * wx + s * wy - footprint_.center_x_m;  // in the rectangle's frame
  const double ly = -s * wx + c * wy;
  return {std::max(std::abs(lx) - 0.5 * footprint_.length_m, 0.0),
          std::max(std::abs(ly) - 0.5 * footprint_.width_m, 0.0)};
}

double PlacedFootprint::distanceTo(const Eigen::Vector2d& point) const {
  const Eigen::Vector2d gap = Gap(point);
  return std::hypot(gap.x(), gap.y());
}

bool PlacedFootprint::closerThan(const Eigen::Vector2d& point, double limit) const {
  const Eigen::Vector2d gap = Gap(point);
  if (limit > 0.0) {
    const double squared = gap.x() * gap.x() + gap.y() * gap.y(), limit_squared = limit * limit;
    if (squared < limit_squared * (1.0 - 1e-9)) return true;
    if (squared > limit_squared * (1.0 + 1e-9)) return false;
  }
  return std::hypot(gap.x(), gap.y()) < limit;  // near the limit, not positive, NaN
}

std::array<Eigen::Vector2d, 4> FootprintCorners(const Footprint& footprint, const Pose2D& pose) {
  const double hx = 0.5 * footprint.length_m, hy = 0.5 * footprint.width_m;
  const double cx = footprint.center_x_m;
  return {pose * Eigen::Vector2d(cx + hx, hy), pose * Eigen::Vector2d(cx - hx, hy),
          pose * Eigen::Vector2d(cx - hx, -hy), pose * Eigen::Vector2d(cx + hx, -hy)};
}

}  // namespace op
}  // namespace coop_explore
