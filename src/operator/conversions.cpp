#include "conversions.h"

#include <cmath>

#include <tf2/utils.h>

#include "coop_explore/common/unicycle.h"

namespace coop_explore {
namespace op {
namespace {
constexpr double kFractionTolerance = 1e-3;
}  // namespace

std::optional<LaserScan2D> FromLaserScan(const sensor_msgs::LaserScan& msg, std::string* reason) {
  if (msg.ranges.empty()) {
    *reason = "scan has no beams";
    return std::nullopt;
  }
  if (!std::isfinite(msg.angle_min) || !std::isfinite(msg.angle_increment) || msg.angle_increment == 0.0f) {
    *reason = "scan angle_min/angle_increment not finite or increment 0";
    return std::nullopt;
  }
  if (!std::isfinite(msg.range_min) || !std::isfinite(msg.range_max) || msg.range_min < 0.0f ||
      !(msg.range_max > msg.range_min)) {
    *reason = "scan range_min/range_max unusable (need 0 <= range_min < range_max, finite)";
    return std::nullopt;
  }
  LaserScan2D scan;
  scan.angle_min_rad = msg.angle_min;
  scan.angle_increment_rad = msg.angle_increment;
  scan.range_min_m = msg.range_min;
  scan.range_max_m = msg.range_max;
  scan.ranges = msg.ranges;
  return scan;
}

std::optional<DesiredMotion> FromCommand(const coop_explore::Command& msg, std::string* reason) {
  if (!std::isfinite(msg.velocity) || !std::isfinite(msg.turn)) {
    *reason = "command velocity/turn not finite";
    return std::nullopt;
  }
  if (std::abs(msg.velocity) > 1.0 + kFractionTolerance || std::abs(msg.turn) > 1.0 + kFractionTolerance) {
    *reason = "command velocity/turn outside [-1, 1] (they are fractions of the limits)";
    return std::nullopt;
  }
  if (msg.mode != coop_explore::Command::MODE_AVOID && msg.mode != coop_explore::Command::MODE_STOP) {
    *reason = "command mode " + std::to_string(msg.mode) + " unknown";
    return std::nullopt;
  }
  DesiredMotion desired;
  desired.velocity = std::clamp(static_cast<double>(msg.velocity), -1.0, 1.0);
  desired.turn = std::clamp(static_cast<double>(msg.turn), -1.0, 1.0);
  desired.stop_at_obstacles = msg.mode == coop_explore::Command::MODE_STOP;
  return desired;
}

std::optional<Pose2D> FromTransform(const geometry_msgs::Transform& msg, std::string* reason) {
  Pose2D pose{msg.translation.x, msg.translation.y, tf2::getYaw(msg.rotation)};
  if (!pose.isFinite()) {
    *reason = "transform not finite";
    return std::nullopt;
  }
  return pose;
}

std::optional<Pose2D> FromRobotStatePose(const coop_explore::RobotState& msg, std::string* reason) {
  const Pose2D pose{msg.pose.x, msg.pose.y, msg.pose.theta};
  if (!pose.isFinite() || !std::isfinite(msg.header.stamp.toSec())) {
    *reason = "state of robot " + std::to_string(msg.robot_id) + " is not finite";
    return std::nullopt;
  }
  return pose;
}

geometry_msgs::Twist ToTwist(const VelocityCommand& command) {
  geometry_msgs::Twist twist;
  twist.linear.x = command.linear_mps;
  twist.angular.z = command.angular_rps;
  return twist;
}

std::optional<double> FromParameterValue(XmlRpc::XmlRpcValue value) {
  switch (value.getType()) {
    case XmlRpc::XmlRpcValue::TypeBoolean: return static_cast<bool>(value) ? 1.0 : 0.0;
    case XmlRpc::XmlRpcValue::TypeInt: return static_cast<double>(static_cast<int>(value));
    case XmlRpc::XmlRpcValue::TypeDouble: return static_cast<double>(value);
    default: return std::nullopt;
  }
}

visualization_msgs::MarkerArray ToMarkers(const OperatorDecision& decision, const Operator& core,
                                          const std::string& base_frame, const ros::Time& stamp) {
  visualization_msgs::MarkerArray array;
  visualization_msgs::Marker outline;
  outline.header.frame_id = base_frame;
  outline.header.stamp = stamp;
  outline.ns = "operator";
  outline.id = 0;
  outline.type = visualization_msgs::Marker::LINE_STRIP;
  outline.pose.orientation.w = 1.0;
  outline.scale.x = 0.02;
  outline.color.a = 1.0;
  outline.color.r = decision.stuck ? 1.0f : 0.2f;
  outline.color.g = decision.stuck ? 0.2f : 0.8f;
  const auto corners = FootprintCorners(core.options().arcs.footprint, Pose2D());
  for (int i = 0; i <= 4; ++i) {
    geometry_msgs::Point p;
    p.x = corners[i % 4].x();
    p.y = corners[i % 4].y();
    outline.points.push_back(p);
  }
  array.markers.push_back(outline);

  visualization_msgs::Marker path = outline;
  path.id = 1;
  path.points.clear();
  path.color.r = decision.braking ? 1.0f : 0.2f;
  path.color.g = 0.4f;
  path.color.b = 1.0f;
  if (decision.arc >= 0) {
    const Arc& arc = core.arcTable().arcs()[static_cast<size_t>(decision.arc)];
    for (int k = 0; k <= 20; ++k) {
      const Pose2D pose =
          IntegrateUnicycle(Pose2D(), arc.linear_mps, arc.angular_rps, decision.free_time_s * k / 20.0);
      geometry_msgs::Point p;
      p.x = pose.x;
      p.y = pose.y;
      path.points.push_back(p);
    }
  } else {
    path.action = visualization_msgs::Marker::DELETE;
  }
  array.markers.push_back(path);
  return array;
}

}  // namespace op
}  // namespace coop_explore
