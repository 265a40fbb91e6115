#include "coop_explore/navigator/path_follower.h"

#include <algorithm>
#include <cmath>

namespace coop_explore {

std::vector<std::string> FollowerOptions::Validate() const {
  std::vector<std::string> p;
  if (!(max_linear_velocity_mps > 0.0)) p.push_back("max_linear_velocity_mps must be > 0");
  if (!(max_angular_velocity_rps > 0.0)) p.push_back("max_angular_velocity_rps must be > 0");
  if (!(cruise_velocity_fraction > 0.0 && cruise_velocity_fraction <= 1.0))
    p.push_back("cruise_velocity_fraction must be in (0, 1]");
  if (!(lookahead_m > 0.0)) p.push_back("lookahead_m must be > 0");
  if (!(turn_gain_per_s > 0.0)) p.push_back("turn_gain_per_s must be > 0");
  if (!(turn_in_place_angle_rad > 0.0 && turn_in_place_angle_rad <= M_PI))
    p.push_back("turn_in_place_angle_rad must be in (0, pi]");
  if (!(slowdown_distance_m >= 0.0)) p.push_back("slowdown_distance_m must be >= 0");
  if (!(min_velocity_fraction > 0.0 && min_velocity_fraction <= cruise_velocity_fraction))
    p.push_back("min_velocity_fraction must be in (0, cruise_velocity_fraction]");
  if (!(goal_tolerance_m > 0.0)) p.push_back("goal_tolerance_m must be > 0");
  if (!(yaw_tolerance_rad > 0.0 && yaw_tolerance_rad < M_PI)) p.push_back("yaw_tolerance_rad must be in (0, pi)");
  if (!(final_approach_distance_m >= 0.0)) p.push_back("final_approach_distance_m must be >= 0");
  if (!(projection_window_m > 0.0)) p.push_back("projection_window_m must be > 0");
  if (!(narrow_turn_in_place_angle_rad > 0.0 && narrow_turn_in_place_angle_rad <= M_PI))
    p.push_back("narrow_turn_in_place_angle_rad must be in (0, pi]");
  if (!(narrow_velocity_fraction > 0.0 && narrow_velocity_fraction <= 1.0))
    p.push_back("narrow_velocity_fraction must be in (0, 1]");
  if (!(narrow_lookahead_m > 0.0)) p.push_back("narrow_lookahead_m must be > 0");
  return p;
}

PathFollower::PathFollower(const FollowerOptions& options) : options_(options) {}

double PathFollower::approachVelocityFraction(double goal_distance_m) const {
  const double cruise = options_.cruise_velocity_fraction, low = options_.min_velocity_fraction;
  if (!(options_.slowdown_distance_m > 0.0)) return cruise;
  // Constant deceleration: the squared speed falls linearly with the distance.
  const double into_ramp = std::clamp((goal_distance_m - options_.goal_tolerance_m) / options_.slowdown_distance_m, 0.0, 1.0);
  return std::sqrt(low * low + (cruise * cruise - low * low) * into_ramp);
}

void PathFollower::setPath(const std::vector<Eigen::Vector2d>& path, std::optional<double> goal_yaw_rad) {
  path_ = path;
  goal_yaw_rad_ = goal_yaw_rad;
  arc_.assign(path_.size(), 0.0);
  for (size_t i = 1; i < path_.size(); ++i) arc_[i] = arc_[i - 1] + (path_[i] - path_[i - 1]).norm();
  segment_ = 0;
  s_ = 0.0;
  turning_to_yaw_ = false;
}

FollowerOutput PathFollower::update(const Pose2D& pose, bool narrow) {
  FollowerOutput out;
  if (path_.empty()) {
    out.reached = true;
    return out;
  }
  const Eigen::Vector2d p = pose.translation();
  // Project on the segments from the current one up to projection_window_m further on.
  double best_d2 = (p - path_[segment_]).squaredNorm(), best_s = arc_[segment_];
  size_t best_segment = segment_;
  for (size_t i = segment_; i + 1 < path_.size() && arc_[i] <= s_ + options_.projection_window_m; ++i) {
    const Eigen::Vector2d a = path_[i], ab = path_[i + 1] - a;
    const double len2 = ab.squaredNorm();
    const double t = SegmentFraction(a, path_[i + 1], p);
    const double d2 = (p - (a + t * ab)).squaredNorm();
    if (d2 < best_d2) {
      best_d2 = d2;
      best_s = arc_[i] + t * std::sqrt(len2);
      best_segment = i;
    }
  }
  if (best_s >= s_) {
    s_ = best_s;
    segment_ = best_segment;
  }
  out.segment = segment_;
  out.cross_track_m = std::sqrt(best_d2);
  const double total = arc_.back();
  out.remaining_m = std::max(0.0, total - s_);

  const Eigen::Vector2d goal = path_.back();
  const double goal_distance = (goal - p).norm();
  const double max_w = options_.max_angular_velocity_rps;
  auto turn_towards = [&](double error_rad) {
    return std::clamp(options_.turn_gain_per_s * error_rad / max_w, -1.0, 1.0);
  };
  const bool at_goal = goal_distance <= options_.goal_tolerance_m &&
                       out.remaining_m <= options_.goal_tolerance_m + options_.lookahead_m;
  if (at_goal || turning_to_yaw_) {
    turning_to_yaw_ = true;  // there: only the heading is left, turned in place
    out.carrot = goal;
    if (!goal_yaw_rad_) {
      out.reached = true;
      return out;
    }
    const double error = NormalizeAngle(*goal_yaw_rad_ - pose.theta);
    if (std::abs(error) > options_.yaw_tolerance_rad) {
      // Turn in place at least fast enough to finish (a minimum turn fraction avoids crawling).
      double turn = turn_towards(error);
      if (std::abs(turn) < 0.2) turn = std::copysign(0.2, error);
      out.command.turn = turn;
      out.command.stop_at_obstacles = true;
      return out;
    }
    // Reached: position and heading at once. A robot that entered the tolerance moving, sideways,
    // may have coasted out of it while it turned: it drives back in and turns again.
    if (goal_distance <= options_.goal_tolerance_m) {
      out.reached = true;
      return out;
    }
    turning_to_yaw_ = false;
  }

  // The carrot: lookahead_m further along the path (the goal at the end).
  const double lookahead = narrow ? std::min(options_.lookahead_m, options_.narrow_lookahead_m) : options_.lookahead_m;
  const double carrot_s = std::min(total, s_ + lookahead);
  size_t k = segment_;
  while (k + 1 < path_.size() && arc_[k + 1] < carrot_s) ++k;
  if (k + 1 < path_.size()) {
    const double seg = arc_[k + 1] - arc_[k];
    const double t = seg > 0.0 ? (carrot_s - arc_[k]) / seg : 0.0;
    out.carrot = path_[k] + t * (path_[k + 1] - path_[k]);
  } else {
    out.carrot = goal;
  }
  // Near the end of the path the carrot may fall behind the robot's projection point: aim at the
  // goal itself then.
  if ((out.carrot - p).norm() < 0.5 * options_.goal_tolerance_m) out.carrot = goal;
  const Eigen::Vector2d to_carrot = out.carrot - p;
  const double error = NormalizeAngle(std::atan2(to_carrot.y(), to_carrot.x()) - pose.theta);
  out.command.turn = turn_towards(error);
  const double turn_in_place = narrow ? options_.narrow_turn_in_place_angle_rad : options_.turn_in_place_angle_rad;
  const double alignment = 1.0 - std::abs(error) / turn_in_place;
  if (alignment > 0.0) {
    const double cruise = narrow ? std::min(options_.cruise_velocity_fraction, options_.narrow_velocity_fraction)
                                 : options_.cruise_velocity_fraction;
    const double v = alignment * std::min(cruise, approachVelocityFraction(goal_distance));
    out.command.velocity = std::max(v, options_.min_velocity_fraction);
  }
  // Final approach and narrow passages: no avoidance detours (they would push the robot askew
  // into the door jamb); the operator still stops before any contact.
  // (Turning in place in a passage stays in avoid mode: the operator may find a way to turn.)
  out.command.stop_at_obstacles = (narrow && out.command.velocity > 0.0) ||
                                  goal_distance <= options_.final_approach_distance_m;
  return out;
}

}  // namespace coop_explore
