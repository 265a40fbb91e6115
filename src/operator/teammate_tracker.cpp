#include "coop_explore/operator/teammate_tracker.h"

#include <algorithm>
#include <cmath>

namespace coop_explore {
namespace op {

std::vector<std::string> TeammateTrackerOptions::Validate() const {
  std::vector<std::string> problems;
  if (!(timeout_s > 0.0 && timeout_s <= 60.0)) problems.push_back("teammate_timeout_s must be in (0, 60]");
  if (!(velocity_window_s > 0.0 && velocity_window_s <= 10.0))
    problems.push_back("teammate_velocity_window_s must be in (0, 10]");
  if (!(min_velocity_span_s > 0.0 && min_velocity_span_s <= velocity_window_s))
    problems.push_back("teammate_min_velocity_span_s must be in (0, teammate_velocity_window_s]");
  if (!(max_speed_mps > 0.0 && max_speed_mps <= 20.0))
    problems.push_back("teammate_max_speed_mps must be in (0, 20]");
  return problems;
}

TeammateTracker::TeammateTracker(const TeammateTrackerOptions& options) : options_(options) {}

void TeammateTracker::Reset() { states_.clear(); }

bool TeammateTracker::Add(int robot_id, const Pose2D& pose_map, double stamp_s) {
  if (!pose_map.isFinite() || !std::isfinite(stamp_s)) return false;
  std::deque<Sample>& samples = states_[robot_id];
  if (!samples.empty() && stamp_s <= samples.back().stamp_s) return false;
  samples.push_back({pose_map, stamp_s});
  while (samples.size() > 1 && stamp_s - samples.front().stamp_s > options_.velocity_window_s)
    samples.pop_front();
  return true;
}

std::vector<TeammateBody> TeammateTracker::Bodies(double now_s, const Pose2D& frame_from_map) const {
  std::vector<TeammateBody> bodies;
  for (const auto& [id, samples] : states_) {
    const Sample& newest = samples.back();
    const double age = now_s - newest.stamp_s;
    if (age > options_.timeout_s) continue;
    TeammateBody body;
    body.robot_id = id;
    Eigen::Vector2d velocity = Eigen::Vector2d::Zero();
    const Sample& oldest = samples.front();
    const double span = newest.stamp_s - oldest.stamp_s;
    if (span >= options_.min_velocity_span_s) {
      velocity = (newest.pose.translation() - oldest.pose.translation()) / span;
      const double speed = velocity.norm();
      if (speed > options_.max_speed_mps) velocity *= options_.max_speed_mps / speed;
      body.has_velocity = true;
    }
    // A state from the future (clocks a little apart) is where the robot is now.
    const double ahead = std::clamp(age, 0.0, options_.timeout_s);
    const Pose2D now_map{newest.pose.x + velocity.x() * ahead, newest.pose.y + velocity.y() * ahead,
                         newest.pose.theta};
    body.pose = frame_from_map * now_map;
    body.velocity = Pose2D{0.0, 0.0, frame_from_map.theta} * velocity;
    bodies.push_back(body);
  }
  return bodies;
}

}  // namespace op
}  // namespace coop_explore
