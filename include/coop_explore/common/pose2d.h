#ifndef COOP_EXPLORE_COMMON_POSE2D_H_
#define COOP_EXPLORE_COMMON_POSE2D_H_

#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace coop_explore {

// Wraps an angle to [-pi, pi).
inline double NormalizeAngle(double angle_rad) {
  angle_rad = std::fmod(angle_rad + M_PI, 2.0 * M_PI);
  if (angle_rad < 0.0) angle_rad += 2.0 * M_PI;
  return angle_rad - M_PI;
}

// A rigid 2D transform / pose: position in metres, heading in radians (REP-103).
struct Pose2D {
  double x = 0.0;
  double y = 0.0;
  double theta = 0.0;

  Eigen::Vector2d translation() const { return {x, y}; }
  // The heading as a rotation matrix, its sine and cosine computed once: for many points or
  // directions (a scan's beams) turned into the parent frame.
  Eigen::Matrix2d rotation() const {
    const double c = std::cos(theta), s = std::sin(theta);
    Eigen::Matrix2d r;
    r << c, -s, s, c;
    return r;
  }

  // this * other: `other` expressed in this pose's frame, returned in the parent frame.
  Pose2D operator*(const Pose2D& other) const {
    const double c = std::cos(theta), s = std::sin(theta);
    return {x + c * other.x - s * other.y, y + s * other.x + c * other.y,
            NormalizeAngle(theta + other.theta)};
  }
  Eigen::Vector2d operator*(const Eigen::Vector2d& point) const {
    const double c = std::cos(theta), s = std::sin(theta);
    return {x + c * point.x() - s * point.y(), y + s * point.x() + c * point.y()};
  }
  Pose2D inverse() const {
    const double c = std::cos(theta), s = std::sin(theta);
    return {-c * x - s * y, s * x - c * y, NormalizeAngle(-theta)};
  }
  bool isFinite() const { return std::isfinite(x) && std::isfinite(y) && std::isfinite(theta); }
};

// The relative motion from `from` to `to`, in `from`'s frame.
inline Pose2D Between(const Pose2D& from, const Pose2D& to) { return from.inverse() * to; }

// Parses start poses "x y yaw; x y yaw; ..." (metres, radians). On a malformed string returns
// nullopt and sets *error to what is wrong and where.
std::optional<std::vector<Pose2D>> ParseStartPoses(const std::string& text, std::string* error);

// The inverse of ParseStartPoses.
std::string FormatStartPoses(const std::vector<Pose2D>& poses);

}  // namespace coop_explore

#endif  // COOP_EXPLORE_COMMON_POSE2D_H_
