#ifndef COOP_EXPLORE_NAVIGATOR_PATH_FOLLOWER_H_
#define COOP_EXPLORE_NAVIGATOR_PATH_FOLLOWER_H_

#include <algorithm>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "coop_explore/common/pose2d.h"

namespace coop_explore {

struct FollowerOptions {
  // Robot limits (Pioneer 3-AT defaults); commands are fractions of these.
  double max_linear_velocity_mps = 0.75;
  double max_angular_velocity_rps = M_PI / 2.0;
  // Cruise speed as a fraction of max_linear_velocity_mps.
  double cruise_velocity_fraction = 1.0;
  // The carrot lies this far ahead of the robot's projection on the path.
  double lookahead_m = 0.8;
  // Angular velocity per radian of heading error towards the carrot (1/s).
  double turn_gain_per_s = 2.0;
  // Heading errors larger than this are turned in place (no forward motion).
  double turn_in_place_angle_rad = 0.6;
  // Forward speed ramps down from the cruise speed to min_velocity_fraction over this distance
  // before the goal tolerance, at constant deceleration: the robot reaches the tolerance at the
  // minimum speed and stops within centimetres of where the goal is reached (a ramp it cannot
  // brake along lets it coast on 0.1-0.25 m, out of the tolerance when it entered it sideways or
  // turns to the goal heading). The deceleration is (cruise^2 - min^2) x max_linear_velocity_mps^2
  // / (2 slowdown_distance_m): 0.275 m/s^2 by default, within the Pioneer's 0.3 m/s^2.
  double slowdown_distance_m = 1.0;
  double min_velocity_fraction = 0.15;
  // The goal is reached within this distance, and (if the goal has a heading) this heading error.
  double goal_tolerance_m = 0.3;
  double yaw_tolerance_rad = 0.2;
  // Within this distance of the goal the operator is asked to stop at obstacles, not avoid them.
  double final_approach_distance_m = 0.8;
  // The projection on the path advances at most this far along it per update (no shortcuts
  // to a later part of the path that passes close by).
  double projection_window_m = 2.0;
  // In narrow passages (doors; the caller says when) heading errors above this are turned in
  // place, and the speed is at most narrow_velocity_fraction: a robot entering a door askew
  // cannot pass it.
  double narrow_turn_in_place_angle_rad = 0.15;
  double narrow_velocity_fraction = 0.5;
  // ... and the carrot is this close (tight tracking: a door leaves a few cm each side).
  double narrow_lookahead_m = 0.35;

  std::vector<std::string> Validate() const;
};

// Where `p` projects on the segment a-b, as the fraction of the way from a to b in [0, 1] (0 for a
// degenerate segment).
inline double SegmentFraction(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& p) {
  const Eigen::Vector2d ab = b - a;
  const double len2 = ab.squaredNorm();
  return len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
}

// The velocity request to the operator: fractions of the limits in [-1, 1] and the mode.
struct MotionCommand {
  double velocity = 0.0;
  double turn = 0.0;
  bool stop_at_obstacles = false;  // Command MODE_STOP, else MODE_AVOID
};

struct FollowerOutput {
  MotionCommand command;
  bool reached = false;        // position and heading within tolerance: command is zero
  Eigen::Vector2d carrot = Eigen::Vector2d::Zero();
  double remaining_m = 0.0;    // path length from the robot's projection to the goal
  double cross_track_m = 0.0;  // distance from the robot to its projection on the path
  size_t segment = 0;          // index of the path segment the robot is projected on
};

// A carrot-point path follower: projects the robot on the path (monotonically forward), takes the
// point `lookahead_m` further along as the carrot and turns the heading error to it into a
// command; at the end it turns to the goal heading if one is given.
class PathFollower {
 public:
  explicit PathFollower(const FollowerOptions& options);

  // A new path (map frame, at least one point), resetting the progress along it.
  void setPath(const std::vector<Eigen::Vector2d>& path, std::optional<double> goal_yaw_rad);
  void clear() { path_.clear(); }
  bool hasPath() const { return !path_.empty(); }
  const std::vector<Eigen::Vector2d>& path() const { return path_; }

  // One cycle; `narrow`: the robot is in or about to enter a narrow passage.
  FollowerOutput update(const Pose2D& pose, bool narrow = false);

  const FollowerOptions& options() const { return options_; }

  // The forward speed fraction allowed at `goal_distance_m` from the goal by the slowdown ramp
  // (cruise_velocity_fraction beyond it).
  double approachVelocityFraction(double goal_distance_m) const;

 private:
  const FollowerOptions options_;
  std::vector<Eigen::Vector2d> path_;
  std::vector<double> arc_;  // arc length at each point
  std::optional<double> goal_yaw_rad_;
  size_t segment_ = 0;
  double s_ = 0.0;           // arc length of the projection
  bool turning_to_yaw_ = false;
};

}  // namespace coop_explore

#endif  // COOP_EXPLORE_NAVIGATOR_PATH_FOLLOWER_H_
