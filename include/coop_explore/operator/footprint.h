#ifndef COOP_EXPLORE_OPERATOR_FOOTPRINT_H_
#define COOP_EXPLORE_OPERATOR_FOOTPRINT_H_

#include <array>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "coop_explore/common/pose2d.h"

namespace coop_explore {
namespace op {

// The robot's outline: a rectangle aligned with base_link, `length_m` along x and `width_m` along
// y, its centre at (center_x_m, 0) in base_link. Defaults: Pioneer 3-AT, centred on base_link.
struct Footprint {
  double length_m = 0.626;
  double width_m = 0.505;
  double center_x_m = 0.0;

  // Every problem of the values (empty when valid).
  std::vector<std::string> Validate() const;
  // The largest distance from base_link's origin to a point of the rectangle.
  double OuterRadius() const;
};

// The distance from `point` to the footprint of a robot whose base_link is at `pose` (point and
// pose in the same frame); 0 when the point lies inside or on the rectangle.
double DistanceToFootprint(const Footprint& footprint, const Pose2D& pose,
                           const Eigen::Vector2d& point);

// The same distance for many points against one placement of the footprint: the pose's sine and
// cosine once, not per point (the operator's brute-force checks test hundreds of points per pose).
class PlacedFootprint {
 public:
  PlacedFootprint(const Footprint& footprint, const Pose2D& pose);
  double distanceTo(const Eigen::Vector2d& point) const;
  // distanceTo(point) < limit, exactly, mostly without the hypot: the squared distance decides
  // unless it is within a relative 1e-9 of limit^2 (far above the rounding of either).
  bool closerThan(const Eigen::Vector2d& point, double limit) const;

 private:
  // The point's distance beyond the rectangle along its x and y (0 inside).
  Eigen::Vector2d Gap(const Eigen::Vector2d& point) const;

  const Footprint& footprint_;
  Pose2D pose_;
  double cos_, sin_;
};

// The four corners of the footprint at `pose`, counter-clockwise starting front-left.
std::array<Eigen::Vector2d, 4> FootprintCorners(const Footprint& footprint, const Pose2D& pose);

}  // namespace op
}  // namespace coop_explore

#endif  // COOP_EXPLORE_OPERATOR_FOOTPRINT_H_
