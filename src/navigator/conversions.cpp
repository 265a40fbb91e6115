#include "conversions.h"

#include <cmath>

#include <algorithm>

namespace coop_explore {
namespace nav {

static_assert(coop_explore::RobotState::IDLE == robot_status::kIdle &&
                  coop_explore::RobotState::NAVIGATING == robot_status::kNavigating &&
                  coop_explore::RobotState::EXPLORING == robot_status::kExploring &&
                  coop_explore::RobotState::WAITING == robot_status::kWaiting &&
                  coop_explore::RobotState::FINISHED == robot_status::kFinished &&
                  coop_explore::RobotState::FAILED == robot_status::kFailed,
              "RobotState constants and robot_status disagree");

namespace {

bool Finite(double v) { return std::isfinite(v); }

double YawOf(const geometry_msgs::Quaternion& q) {
  return std::atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z));
}

}  // namespace

std::optional<OccupancyGrid> FromOccupancyGridMsg(const nav_msgs::OccupancyGrid& msg, std::string* reason) {
  const nav_msgs::MapMetaData& info = msg.info;
  if (!Finite(info.resolution) || info.resolution <= 0.0f) {
    *reason = "map resolution is not a positive number";
    return std::nullopt;
  }
  if (static_cast<size_t>(info.width) * info.height != msg.data.size()) {
    *reason = "map data has " + std::to_string(msg.data.size()) + " cells, width * height = " +
              std::to_string(static_cast<size_t>(info.width) * info.height);
    return std::nullopt;
  }
  if (info.width > 20000 || info.height > 20000) {
    *reason = "map larger than 20000 x 20000 cells";
    return std::nullopt;
  }
  const geometry_msgs::Pose& o = info.origin;
  if (!Finite(o.position.x) || !Finite(o.position.y) || !Finite(o.orientation.z) || !Finite(o.orientation.w)) {
    *reason = "map origin is not finite";
    return std::nullopt;
  }
  const double norm = std::hypot(std::hypot(o.orientation.x, o.orientation.y), std::hypot(o.orientation.z, o.orientation.w));
  if (norm > 0.0 && std::abs(YawOf(o.orientation)) > 1e-6) {
    *reason = "rotated map origins are not supported";
    return std::nullopt;
  }
  GridGeometry g;
  g.resolution_m = info.resolution;
  g.origin = {o.position.x, o.position.y};
  g.width = static_cast<int>(info.width);
  g.height = static_cast<int>(info.height);
  OccupancyGrid grid(g, kUnknown);
  for (size_t i = 0; i < msg.data.size(); ++i) {
    const int8_t v = msg.data[i];
    if (v < -1 || v > 100) {
      *reason = "map value " + std::to_string(v) + " outside -1..100 at cell " + std::to_string(i);
      return std::nullopt;
    }
    grid.cells[i] = v;
  }
  return grid;
}

std::optional<NavigationGoal> FromGoalPose(const geometry_msgs::Pose& pose, std::string* reason) {
  if (!Finite(pose.position.x) || !Finite(pose.position.y)) {
    *reason = "goal position is not finite";
    return std::nullopt;
  }
  const geometry_msgs::Quaternion& q = pose.orientation;
  if (!Finite(q.x) || !Finite(q.y) || !Finite(q.z) || !Finite(q.w)) {
    *reason = "goal orientation is not finite";
    return std::nullopt;
  }
  NavigationGoal goal;
  goal.position = {pose.position.x, pose.position.y};
  if (q.x != 0.0 || q.y != 0.0 || q.z != 0.0 || q.w != 0.0) goal.yaw_rad = YawOf(q);
  return goal;
}

std::optional<TeamMemberState> FromRobotStateMsg(const coop_explore::RobotState& msg, std::string* reason) {
  TeamMemberState s;
  s.robot_id = static_cast<int>(msg.robot_id);
  s.pose = {msg.pose.x, msg.pose.y, msg.pose.theta};
  if (!s.pose.isFinite()) {
    *reason = "pose of robot " + std::to_string(msg.robot_id) + " is not finite";
    return std::nullopt;
  }
  s.has_target = msg.has_target;
  s.target = {msg.target.x, msg.target.y};
  if (s.has_target && (!Finite(s.target.x()) || !Finite(s.target.y()))) {
    *reason = "target of robot " + std::to_string(msg.robot_id) + " is not finite";
    return std::nullopt;
  }
  if (msg.status > coop_explore::RobotState::FAILED) {
    *reason = "unknown status " + std::to_string(msg.status);
    return std::nullopt;
  }
  s.status = msg.status;
  s.yielding = msg.yielding;
  s.waives_right_of_way = msg.waives_right_of_way;
  s.stamp_s = msg.header.stamp.toSec();
  return s;
}

coop_explore::Command ToCommandMsg(const MotionCommand& command) {
  coop_explore::Command msg;
  msg.velocity = static_cast<float>(std::clamp(command.velocity, -1.0, 1.0));
  msg.turn = static_cast<float>(std::clamp(command.turn, -1.0, 1.0));
  msg.mode = command.stop_at_obstacles ? coop_explore::Command::MODE_STOP : coop_explore::Command::MODE_AVOID;
  return msg;
}

geometry_msgs::Pose ToPoseMsg(const Pose2D& pose) {
  geometry_msgs::Pose msg;
  msg.position.x = pose.x;
  msg.position.y = pose.y;
  msg.orientation.z = std::sin(0.5 * pose.theta);
  msg.orientation.w = std::cos(0.5 * pose.theta);
  return msg;
}

Pose2D PoseFromMsg(const geometry_msgs::Pose& pose) {
  return {pose.position.x, pose.position.y, YawOf(pose.orientation)};
}

nav_msgs::Path ToPathMsg(const std::vector<Eigen::Vector2d>& points, const std::string& frame) {
  nav_msgs::Path path;
  path.header.frame_id = frame;
  path.poses.reserve(points.size());
  for (size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector2d d = i + 1 < points.size() ? points[i + 1] - points[i]
                              : i > 0              ? points[i] - points[i - 1]
                                                   : Eigen::Vector2d(1.0, 0.0);
    geometry_msgs::PoseStamped p;
    p.header.frame_id = frame;
    p.pose = ToPoseMsg({points[i].x(), points[i].y(), std::atan2(d.y(), d.x())});
    path.poses.push_back(p);
  }
  return path;
}

visualization_msgs::MarkerArray ToFrontierMarkers(const std::vector<Frontier>& frontiers,
                                                  const GridGeometry& geometry, const std::string& frame) {
  visualization_msgs::MarkerArray array;
  visualization_msgs::Marker clear;
  clear.header.frame_id = frame;
  clear.ns = "frontiers";
  clear.action = visualization_msgs::Marker::DELETEALL;
  array.markers.push_back(clear);
  for (size_t f = 0; f < frontiers.size(); ++f) {
    visualization_msgs::Marker m;
    m.header.frame_id = frame;
    m.ns = "frontiers";
    m.id = static_cast<int>(f);
    m.type = visualization_msgs::Marker::POINTS;
    m.action = visualization_msgs::Marker::ADD;
    m.pose.orientation.w = 1.0;
    m.scale.x = m.scale.y = geometry.resolution_m;
    m.color.r = f == 0 ? 1.0f : 0.2f;
    m.color.g = 0.6f;
    m.color.b = f == 0 ? 0.0f : 1.0f;
    m.color.a = 1.0f;
    for (int cell : frontiers[f].cells) {
      if (cell < 0 || cell >= geometry.size()) continue;
      const Eigen::Vector2d c = geometry.indexToWorld(cell);
      geometry_msgs::Point p;
      p.x = c.x();
      p.y = c.y();
      m.points.push_back(p);
    }
    array.markers.push_back(m);
  }
  return array;
}

visualization_msgs::MarkerArray ToGoalMarkers(bool show, const Eigen::Vector2d& goal,
                                              const Eigen::Vector2d& carrot, const std::string& frame) {
  visualization_msgs::MarkerArray array;
  for (int id = 0; id < 2; ++id) {
    visualization_msgs::Marker m;
    m.header.frame_id = frame;
    m.ns = "navigator";
    m.id = id;
    m.type = visualization_msgs::Marker::SPHERE;
    m.action = show ? visualization_msgs::Marker::ADD : visualization_msgs::Marker::DELETE;
    const Eigen::Vector2d& p = id == 0 ? goal : carrot;
    m.pose.position.x = p.x();
    m.pose.position.y = p.y();
    m.pose.orientation.w = 1.0;
    m.scale.x = m.scale.y = m.scale.z = id == 0 ? 0.3 : 0.15;
    m.color.r = id == 0 ? 0.0f : 1.0f;
    m.color.g = id == 0 ? 1.0f : 0.5f;
    m.color.a = 0.9f;
    array.markers.push_back(m);
  }
  return array;
}

}  // namespace nav
}  // namespace coop_explore
