#include "coop_explore/operator/operator.h"

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <limits>
#include <mutex>
#include <utility>

#include "coop_explore/common/unicycle.h"

namespace coop_explore {
namespace op {
namespace {

constexpr double kEpsilon = 1e-9;
constexpr double kMovingRequest = 0.02;  // |velocity| or |turn| above this asks the robot to move
const DesiredMotion kEscapeRequest{-0.5, 0.0, false};  // back off slowly
// Where backing off is blocked, the escape drives ahead on an arc turning at most this fraction
// of the turn limit (turning radius >= 1.9 m for a Pioneer: the rear hardly swings out).
constexpr double kEscapeAheadMaxTurn = 0.25;
constexpr double kEscapeSafetyBoost = 3.0;
constexpr double kEscapeMinSlowFraction = 0.2;  // the escape backs off at a walking pace at least

void RequireRange(double value, double lo, double hi, const char* name,
                  std::vector<std::string>* problems) {
  if (!(value >= lo && value <= hi))
    problems->push_back(std::string(name) + " must be in [" + std::to_string(lo) + ", " +
                        std::to_string(hi) + "]");
}

double Clamp1(double x) { return std::isfinite(x) ? std::clamp(x, -1.0, 1.0) : 0.0; }

}  // namespace

std::vector<std::string> OperatorOptions::Validate() const {
  std::vector<std::string> problems = local_map.Validate();
  for (const std::string& p : moving.Validate()) problems.push_back(p);
  for (const std::string& p : teammates.Validate()) problems.push_back(p);
  ArcTableOptions table = arcs;
  table.obstacle_radius_m = 0.0;  // derived below, checked here
  for (const std::string& p : table.Validate()) problems.push_back(p);
  RequireRange(safety_margin_m, 0.0, 0.5, "safety_margin_m", &problems);
  RequireRange(selection_margin_m, 0.0, 0.5, "selection_margin_m", &problems);
  RequireRange(max_linear_acceleration_mps2, 1e-3, 100.0, "max_linear_acceleration_mps2", &problems);
  RequireRange(max_angular_acceleration_rps2, 1e-3, 100.0, "max_angular_acceleration_rps2", &problems);
  RequireRange(control_period_s, 1e-3, 10.0, "control_period_s", &problems);
  RequireRange(reaction_time_s, 0.0, 10.0, "reaction_time_s", &problems);
  RequireRange(braking_distance_factor, 1.0, 10.0, "braking_distance_factor", &problems);
  RequireRange(slow_clearance_m, 0.0, 10.0, "slow_clearance_m", &problems);
  RequireRange(min_slow_fraction, 0.01, 1.0, "min_slow_fraction", &problems);
  RequireRange(weight_closeness, 1e-6, 1e6, "weight_closeness", &problems);
  RequireRange(weight_safety, 0.0, 1e6, "weight_safety", &problems);
  RequireRange(weight_continuity, 0.0, 1e6, "weight_continuity", &problems);
  RequireRange(weight_keep_right, 0.0, 1e6, "weight_keep_right", &problems);
  RequireRange(weight_keep_right_oncoming, 0.0, 1e6, "weight_keep_right_oncoming", &problems);
  RequireRange(moving_obstacle_margin_m, 0.0, 1.0, "moving_obstacle_margin_m", &problems);
  RequireRange(moving_obstacle_prediction_s, 0.0, 5.0, "moving_obstacle_prediction_s", &problems);
  RequireRange(moving_obstacle_assumed_speed_mps, 0.0, 5.0, "moving_obstacle_assumed_speed_mps", &problems);
  RequireRange(moving_obstacle_min_speed_mps, 0.0, 5.0, "moving_obstacle_min_speed_mps", &problems);
  RequireRange(teammate_margin_m, 0.0, 1.0, "teammate_margin_m", &problems);
  RequireRange(stuck_time_s, 0.1, 1e4, "stuck_time_s", &problems);
  RequireRange(progress_distance_m, 1e-3, 10.0, "progress_distance_m", &problems);
  RequireRange(progress_angle_rad, 1e-3, M_PI, "progress_angle_rad", &problems);
  RequireRange(escape_time_s, 0.0, 1e3, "escape_time_s", &problems);
  // The map must cover the table's reach around the robot, wherever it is inside the window.
  if (problems.empty()) {
    const double covered = 0.5 * local_map.size_m - local_map.recenter_distance_m;
    const double needed = arcs.lookahead_distance_m + arcs.footprint.OuterRadius();
    if (covered < needed)
      problems.push_back("local_map_size_m / 2 - local_map_recenter_distance_m (" +
                         std::to_string(covered) + " m) must cover lookahead_distance_m plus the " +
                         "footprint's outer radius (" + std::to_string(needed) + " m)");
  }
  return problems;
}

namespace {

// The options of the keep and the select table.
std::pair<ArcTableOptions, ArcTableOptions> TableOptions(const OperatorOptions& options) {
  ArcTableOptions keep = options.arcs;
  keep.obstacle_radius_m =
      0.5 * std::sqrt(2.0) * options.local_map.resolution_m + options.safety_margin_m;
  ArcTableOptions select = keep;
  select.obstacle_radius_m += options.selection_margin_m;
  return {keep, select};
}

bool SameTable(const ArcTableOptions& a, const ArcTableOptions& b) {
  return a.footprint.length_m == b.footprint.length_m && a.footprint.width_m == b.footprint.width_m &&
         a.footprint.center_x_m == b.footprint.center_x_m &&
         a.max_linear_velocity_mps == b.max_linear_velocity_mps &&
         a.max_angular_velocity_rps == b.max_angular_velocity_rps && a.arc_count == b.arc_count &&
         a.lookahead_distance_m == b.lookahead_distance_m && a.lookahead_angle_rad == b.lookahead_angle_rad &&
         a.obstacle_radius_m == b.obstacle_radius_m && a.table_resolution_m == b.table_resolution_m &&
         a.sample_step_m == b.sample_step_m;
}

}  // namespace

OperatorTables BuildOperatorTables(const OperatorOptions& options) {
  const auto [keep, select] = TableOptions(options);
  return {std::make_shared<const ArcTable>(keep), std::make_shared<const ArcTable>(select)};
}

OperatorTables SharedOperatorTables(const OperatorOptions& options) {
  struct Built {
    ArcTableOptions keep, select;
    std::weak_ptr<const ArcTable> keep_table, select_table;
  };
  static std::mutex mutex;
  static std::vector<Built> built;
  const auto [keep, select] = TableOptions(options);
  const std::lock_guard<std::mutex> lock(mutex);
  for (const Built& b : built) {
    if (!SameTable(b.keep, keep) || !SameTable(b.select, select)) continue;
    OperatorTables tables{b.keep_table.lock(), b.select_table.lock()};
    if (tables.keep && tables.select) return tables;
  }
  OperatorTables tables = BuildOperatorTables(options);
  built.push_back({keep, select, tables.keep, tables.select});
  return tables;
}

Operator::Operator(const OperatorOptions& options) : Operator(options, BuildOperatorTables(options)) {}

Operator::Operator(const OperatorOptions& options, OperatorTables tables)
    : options_(options),
      table_(std::move(tables.keep)),
      select_table_(std::move(tables.select)),
      local_map_(options.local_map),
      tracker_(options.moving) {
  assert(table_->options().arc_count == options.arcs.arc_count &&
         table_->options().lookahead_distance_m == options.arcs.lookahead_distance_m &&
         table_->options().max_linear_velocity_mps == options.arcs.max_linear_velocity_mps &&
         table_->options().footprint.length_m == options.arcs.footprint.length_m &&
         std::abs(select_table_->options().obstacle_radius_m - table_->options().obstacle_radius_m -
                  options.selection_margin_m) < 1e-9);
  BuildNoCloserSweeps();
}

ScanInsertResult Operator::AddScan(const LaserScan2D& scan, const Pose2D& sensor_pose,
                                   const Eigen::Vector2d& robot_position, double stamp_s) {
  local_map_.Follow(robot_position);
  const ScanInsertResult result = local_map_.Insert(scan, sensor_pose);
  tracker_.Update(local_map_.LatestHits(), stamp_s);
  latest_scan_ = scan;
  latest_sensor_pose_ = sensor_pose;
  have_scan_ = true;
  return result;
}

bool Operator::OutOfLaserView(const Eigen::Vector2d& point) const {
  if (!have_scan_ || latest_scan_.ranges.empty() || latest_scan_.angle_increment_rad == 0.0) return true;
  const Eigen::Vector2d q = latest_sensor_pose_.inverse() * point;
  const double beam = std::round((std::atan2(q.y(), q.x()) - latest_scan_.angle_min_rad) /
                                 latest_scan_.angle_increment_rad);
  if (beam < 0.0 || beam >= static_cast<double>(latest_scan_.ranges.size())) return true;
  // An invalid beam says nothing; a beam that ended before the point (the teammate hidden behind
  // something) leaves it to what hides it: that is nearer.
  const double range = latest_scan_.ranges[static_cast<size_t>(beam)];
  return std::isnan(range) || range < latest_scan_.range_min_m;
}

void Operator::AppendTeammateOutline(const Pose2D& pose, double grow_m, double spacing_m,
                                     bool hidden_only, std::vector<Eigen::Vector2d>* points) const {
  Footprint grown = options_.arcs.footprint;
  grown.length_m += 2.0 * grow_m;
  grown.width_m += 2.0 * grow_m;
  const std::array<Eigen::Vector2d, 4> corners = FootprintCorners(grown, pose);
  for (size_t k = 0; k < corners.size(); ++k) {
    const Eigen::Vector2d& a = corners[k];
    const Eigen::Vector2d& b = corners[(k + 1) % corners.size()];
    const int steps = std::max(1, static_cast<int>(std::ceil((b - a).norm() / spacing_m)));
    for (int i = 0; i < steps; ++i) {
      const Eigen::Vector2d p = a + (b - a) * (static_cast<double>(i) / steps);
      if (!hidden_only || OutOfLaserView(p)) points->push_back(p);
    }
  }
}

double Operator::ElapsedSinceLastStep(double now_s) const {
  if (last_step_s_ < 0.0) return options_.control_period_s;
  return std::clamp(now_s - last_step_s_, 0.0, 2.0 * options_.control_period_s);
}

bool Operator::ReachableScales(const Arc& arc, double dt_s, double* lo, double* hi) const {
  *lo = 0.0;
  *hi = 1.0;
  const auto clip = [&](double rate, double centre, double half) {
    if (rate == 0.0) return centre - half <= kEpsilon && centre + half >= -kEpsilon;
    double a = (centre - half) / rate, b = (centre + half) / rate;
    if (a > b) std::swap(a, b);
    *lo = std::max(*lo, a);
    *hi = std::min(*hi, b);
    return true;
  };
  if (!clip(arc.linear_mps, last_command_.linear_mps, options_.max_linear_acceleration_mps2 * dt_s))
    return false;
  if (!clip(arc.angular_rps, last_command_.angular_rps,
            options_.max_angular_acceleration_rps2 * dt_s))
    return false;
  if (*hi < *lo) {
    if (*lo - *hi > kEpsilon) return false;
    *hi = *lo;
  }
  return true;
}

double Operator::SafeScale(const Arc& arc, double free_time_s) const {
  if (free_time_s <= 0.0) return 0.0;
  double alpha = std::numeric_limits<double>::infinity();  // deceleration in scale per second
  if (arc.linear_mps != 0.0)
    alpha = std::min(alpha, options_.max_linear_acceleration_mps2 / std::abs(arc.linear_mps));
  if (arc.angular_rps != 0.0)
    alpha = std::min(alpha, options_.max_angular_acceleration_rps2 / std::abs(arc.angular_rps));
  // Largest s with f * (s * T + s^2 / (2 alpha)) <= free_time.
  // The next command will be as late as this one: the latency adds to the reaction time.
  const double f = options_.braking_distance_factor, T = options_.reaction_time_s + latency_s_;
  const double a = f / (2.0 * alpha), b = f * T;
  const double s = (-b + std::sqrt(b * b + 4.0 * a * free_time_s)) / (2.0 * a);
  return std::clamp(s, 0.0, 1.0);
}

OperatorDecision Operator::BrakeAlongLastArc(double dt_s) const {
  OperatorDecision d;
  d.braking = true;
  if (last_arc_ < 0 || last_scale_ <= 0.0) return d;
  const Arc& arc = table_->arcs()[static_cast<size_t>(last_arc_)];
  double step = std::numeric_limits<double>::infinity();
  if (arc.linear_mps != 0.0)
    step = std::min(step, options_.max_linear_acceleration_mps2 * dt_s / std::abs(arc.linear_mps));
  if (arc.angular_rps != 0.0)
    step = std::min(step, options_.max_angular_acceleration_rps2 * dt_s / std::abs(arc.angular_rps));
  d.scale = std::max(0.0, last_scale_ - step);
  d.arc = d.scale > 0.0 ? last_arc_ : -1;
  d.command = {d.scale * arc.linear_mps, d.scale * arc.angular_rps};
  return d;
}

void Operator::UpdateStuck(const Pose2D& robot_pose, const DesiredMotion& desired, double now_s) {
  const bool trying = !desired.stop_at_obstacles &&
                      (std::abs(desired.velocity) > kMovingRequest || std::abs(desired.turn) > kMovingRequest);
  const auto set_anchor = [&] {
    progress_anchor_ = robot_pose;
    progress_anchor_s_ = now_s;
  };
  if (!trying) {
    stuck_ = false;
    escape_until_s_ = -1.0;
    set_anchor();
    return;
  }
  if (progress_anchor_s_ < 0.0) set_anchor();
  if (escape_until_s_ >= 0.0 && now_s >= escape_until_s_) {  // the escape is over
    escape_until_s_ = -1.0;
    set_anchor();
  }
  const bool escaping = escape_until_s_ >= 0.0;
  const bool moved =
      (robot_pose.translation() - progress_anchor_.translation()).norm() >= options_.progress_distance_m ||
      std::abs(NormalizeAngle(robot_pose.theta - progress_anchor_.theta)) >= options_.progress_angle_rad;
  if (moved) {
    set_anchor();
    if (!escaping) stuck_ = false;
  } else if (!escaping && now_s - progress_anchor_s_ >= options_.stuck_time_s) {
    stuck_ = true;
    escape_until_s_ = now_s + options_.escape_time_s;
    set_anchor();
  }
}

void Operator::BuildNoCloserSweeps() {
  // Brute force over a short horizon: these are the few cells right at the footprint.
  constexpr double kHorizonS = 0.6, kStepM = 0.005;
  const Footprint& fp = options_.arcs.footprint;
  for (const Arc& arc : table_->arcs()) {
    NoCloserSweep sweep;
    const double horizon = std::min(kHorizonS, arc.horizon_s);
    sweep.dt = kStepM / (std::abs(arc.linear_mps) + std::abs(arc.angular_rps) * fp.OuterRadius());
    for (double t = sweep.dt; t <= horizon + 1e-9; t += sweep.dt)
      sweep.samples.push_back({t, PlacedFootprint(fp, IntegrateUnicycle(Pose2D(), arc.linear_mps, arc.angular_rps, t))});
    no_closer_sweeps_.push_back(std::move(sweep));
  }
}

void Operator::NoCloserTimes(const std::vector<std::pair<Eigen::Vector2d, double>>& points,
                             std::vector<double>* free_time_s) const {
  constexpr double kSlack = 1e-4;
  const std::vector<Arc>& arcs = table_->arcs();
  free_time_s->resize(arcs.size());
  for (size_t a = 0; a < arcs.size(); ++a) {
    const NoCloserSweep& sweep = no_closer_sweeps_[a];
    double free = arcs[a].horizon_s;
    for (const NoCloserSweep::Sample& sample : sweep.samples) {
      for (const auto& [q, start_distance] : points)
        if (sample.placed.closerThan(q, start_distance - kSlack)) {
          free = sample.t - sweep.dt;
          break;
        }
      if (free != arcs[a].horizon_s) break;
    }
    (*free_time_s)[a] = free;
  }
}

void Operator::LimitReversingToSeenGround(const Pose2D& robot_pose, const Pose2D& to_robot, double reach) {
  const Footprint& fp = options_.arcs.footprint;
  // The robot stands on free ground, seen or not.
  const double cell = local_map_.geometry().resolution_m;
  const double outer = fp.OuterRadius();
  const PlacedFootprint placed(fp, robot_pose);
  for (double dx = -outer; dx <= outer; dx += 0.5 * cell)
    for (double dy = -outer; dy <= outer; dy += 0.5 * cell) {
      const Eigen::Vector2d p = robot_pose * Eigen::Vector2d(dx, dy);
      if (placed.distanceTo(p) <= 0.0) local_map_.MarkFreeIfUnknown(p);
    }
  for (const Eigen::Vector2d& centre : local_map_.UnknownEdgeCentres(robot_pose.translation(), std::sqrt(2.0) * reach + outer)) {
    const Eigen::Vector2d q = to_robot * centre;
    if (q.x() >= fp.center_x_m || std::abs(q.x()) > reach || std::abs(q.y()) > reach) continue;
    const double distance = DistanceToFootprint(fp, Pose2D(), q);
    if (distance <= table_->startBlockingDistance())
      unseen_touching_.push_back({q, distance});
    else
      unseen_points_.push_back(q);
  }
}

OperatorDecision Operator::Step(const Pose2D& robot_pose, const DesiredMotion& request, double now_s,
                                double prediction_s) {
  const double dt = ElapsedSinceLastStep(now_s);
  latency_s_ = std::max(0.0, prediction_s);
  UpdateStuck(robot_pose, request, now_s);
  const bool escaping = escape_until_s_ >= 0.0;
  const DesiredMotion desired =
      escaping ? kEscapeRequest
               : DesiredMotion{Clamp1(request.velocity), Clamp1(request.turn), request.stop_at_obstacles};

  // Obstacles in the frame of the robot where the command will start acting.
  const Pose2D predicted = IntegrateUnicycle(robot_pose, last_command_.linear_mps,
                                             last_command_.angular_rps, std::max(0.0, prediction_s));
  const Pose2D to_robot = predicted.inverse();
  const Footprint& fp = options_.arcs.footprint;
  const double cell_radius = 0.5 * std::sqrt(2.0) * local_map_.geometry().resolution_m;
  const double reach = table_->reach_m();
  double front_clearance = std::numeric_limits<double>::infinity();
  double rear_clearance = front_clearance;
  band_points_.clear();
  far_points_.clear();
  touching_.clear();
  // Moving cells are grown by moving_obstacle_margin_m (a ring of points around each): the
  // arcs are checked against a static world, and whatever moves there may come closer. A moving
  // obstacle with a velocity estimate also blocks where it is going: its visible cells extrapolated, one
  // point per local map cell of travel, over the command's delay plus the prediction horizon.
  // Those points constrain the arcs only, not the clearance (the robot slows down for what is
  // near, not for what may come).
  local_map_.OccupiedCentres(&obstacles_);
  if (options_.moving_obstacle_margin_m > 0.0) {
    constexpr int kRing = 8;
    // A teammate whose state shows it standing still (turning on the spot, inching in a queue)
    // flags its cells moving as it jiggles, but will not come closer: its cells get no margin.
    // Packed at the start, the margin kept robots from turning on the spot next to each other.
    const double body_reach = fp.OuterRadius() + 2.0 * cell_radius;
    const auto on_still_teammate = [&](const Eigen::Vector2d& centre) {
      for (const TeammateBody& body : teammates_)
        if (body.has_velocity && body.velocity.norm() < options_.moving_obstacle_min_speed_mps &&
            (centre - body.pose.translation()).norm() <= body_reach)
          return true;
      return false;
    };
    for (const Eigen::Vector2d& centre : local_map_.MovingCentres()) {
      if (on_still_teammate(centre)) continue;
      for (int k = 0; k < kRing; ++k) {
        const double angle = 2.0 * M_PI * k / kRing;
        obstacles_.push_back(centre + options_.moving_obstacle_margin_m *
                                          Eigen::Vector2d(std::cos(angle), std::sin(angle)));
      }
    }
  }
  const double resolution = local_map_.geometry().resolution_m;
  const double horizon_s = options_.moving_obstacle_prediction_s + latency_s_;
  // Teammates known from their states: only what the laser cannot see now (see SetTeammates).
  const double teammate_reach = table_->reach_m() + fp.OuterRadius() + options_.teammate_margin_m;
  const auto near = [&](const TeammateBody& body, double travel_m) {
    return (body.pose.translation() - predicted.translation()).norm() <= teammate_reach + travel_m;
  };
  for (const TeammateBody& body : teammates_)
    if (near(body, 0.0)) AppendTeammateOutline(body.pose, options_.teammate_margin_m, resolution, true, &obstacles_);
  const size_t predicted_begin = obstacles_.size();
  // Calls add(shift) for the shifts along `velocity` over the horizon, one every `spacing_m`.
  const auto along_velocity = [&](const Eigen::Vector2d& velocity, double spacing_m, const auto& add) {
    const int steps = static_cast<int>(std::ceil(velocity.norm() * horizon_s / spacing_m));
    for (int k = 1; k <= steps; ++k) add(Eigen::Vector2d(velocity * (horizon_s * k / steps)));
  };
  bool oncoming = false;  // something moves towards the robot from ahead, within the table's reach
  const auto ahead_within_reach = [&](const Eigen::Vector2d& position) {
    const Eigen::Vector2d q = to_robot * position;
    return q.x() > 0.0 && q.norm() < table_->reach_m();
  };
  const auto approaches_from_ahead = [&](const Eigen::Vector2d& position, const Eigen::Vector2d& velocity) {
    const Eigen::Vector2d q = to_robot * position;
    const Eigen::Vector2d v = to_robot * (position + velocity) - q;  // rotated only
    return ahead_within_reach(position) && -v.dot(q.normalized()) >= options_.moving_obstacle_min_speed_mps;
  };
  // A teammate on the move blocks where it goes, with its outline (the state tells its velocity
  // before the laser's tracker has one), one copy every two cells of travel.
  for (const TeammateBody& body : teammates_) {
    const double speed = body.velocity.norm();
    if (!body.has_velocity || speed < options_.moving_obstacle_min_speed_mps || horizon_s <= 0.0) continue;
    if (!near(body, speed * horizon_s)) continue;
    oncoming |= approaches_from_ahead(body.pose.translation(), body.velocity);
    along_velocity(body.velocity, 2.0 * resolution, [&](const Eigen::Vector2d& shift) {
      AppendTeammateOutline(Pose2D{body.pose.x + shift.x(), body.pose.y + shift.y(), body.pose.theta},
                            options_.teammate_margin_m, resolution, false, &obstacles_);
    });
  }
  for (const MovingObstacle& obstacle : tracker_.obstacles()) {
    // A moving obstacle ahead whose track is too young for a velocity counts as oncoming: the
    // first dodge of two robots meeting head-on falls in that time, and with the weak rule one
    // of them dodged to its left, into the other (operator_head_on: 2 contacts in 10 runs).
    Eigen::Vector2d velocity = obstacle.velocity;
    if (!obstacle.has_velocity) {
      if (!ahead_within_reach(obstacle.centroid)) continue;
      oncoming = true;
      // Until then the worst case: it comes straight at the robot. A track gets its velocity
      // 0.25 s after the other robot entered the local map, 2.4 m ahead at the window's edge; two
      // Pioneers closing at full speed need 2 m to stop, so braking only then was too late
      // (operator_head_on: front corners touching).
      const Eigen::Vector2d towards = predicted.translation() - obstacle.centroid;
      if (options_.moving_obstacle_assumed_speed_mps <= 0.0 || towards.norm() < 1e-6) continue;
      velocity = options_.moving_obstacle_assumed_speed_mps * towards.normalized();
    } else {
      if (velocity.norm() < options_.moving_obstacle_min_speed_mps) continue;
      oncoming |= approaches_from_ahead(obstacle.centroid, velocity);
    }
    if (horizon_s <= 0.0) continue;
    along_velocity(velocity, resolution, [&](const Eigen::Vector2d& shift) {
      for (const Eigen::Vector2d& centre : obstacle.cells) obstacles_.push_back(centre + shift);
    });
  }
  for (size_t i = 0; i < obstacles_.size(); ++i) {
    const Eigen::Vector2d q = to_robot * obstacles_[i];
    if (std::abs(q.x()) > reach || std::abs(q.y()) > reach) continue;
    const double distance = DistanceToFootprint(fp, Pose2D(), q);
    const double clearance = std::max(0.0, distance - cell_radius);
    if (i < predicted_begin) {  // predictions have no clearance
      double& side = q.x() >= fp.center_x_m ? front_clearance : rear_clearance;
      side = std::min(side, clearance);
    }
    // Cells already within the keep growth would block every arc from the start: for them the
    // rule is "no closer than now" (touching_). Cells within the selection growth are judged with
    // the keep growth only, else the robot could not start again next to a wall.
    if (distance <= table_->startBlockingDistance()) {
      touching_.push_back({q, distance});
      continue;
    }
    (distance <= select_table_->startBlockingDistance() ? band_points_ : far_points_).push_back(q);
  }
  // The escape is the operator's own idea, not the navigator's request: with
  // escape_over_seen_ground_only it backs off only over ground the laser has seen (the laser
  // looks ahead only; the start corner's wall is unseen).
  unseen_points_.clear();
  unseen_touching_.clear();
  if ((escaping && options_.escape_over_seen_ground_only) || options_.reverse_over_seen_ground_only)
    LimitReversingToSeenGround(robot_pose, to_robot, reach);
  // Keep over all points is the smaller of keep over each part: the band's lookups once, not twice.
  table_->FreeTimes(far_points_, &free_time_s_);
  select_table_->FreeTimes(far_points_, &select_free_s_);
  table_->FreeTimes(band_points_, &band_free_s_);
  for (size_t a = 0; a < select_free_s_.size(); ++a) {
    select_free_s_[a] = std::min(select_free_s_[a], band_free_s_[a]);
    free_time_s_[a] = std::min(free_time_s_[a], band_free_s_[a]);
  }
  if (!touching_.empty()) {
    NoCloserTimes(touching_, &band_free_s_);
    for (size_t a = 0; a < select_free_s_.size(); ++a) {
      select_free_s_[a] = std::min(select_free_s_[a], band_free_s_[a]);
      free_time_s_[a] = std::min(free_time_s_[a], band_free_s_[a]);
    }
  }
  const std::vector<Arc>& arcs = table_->arcs();
  if (!unseen_points_.empty() || !unseen_touching_.empty()) {
    table_->FreeTimes(unseen_points_, &unseen_free_s_);
    if (!unseen_touching_.empty()) {
      NoCloserTimes(unseen_touching_, &band_free_s_);
      for (size_t a = 0; a < unseen_free_s_.size(); ++a) unseen_free_s_[a] = std::min(unseen_free_s_[a], band_free_s_[a]);
    }
    for (size_t a = 0; a < arcs.size(); ++a)
      if (arcs[a].linear_mps < 0.0) {
        free_time_s_[a] = std::min(free_time_s_[a], unseen_free_s_[a]);
        select_free_s_[a] = std::min(select_free_s_[a], unseen_free_s_[a]);
      }
  }

  // The fastest an arc may be driven: stopping in time (hard), slowed near obstacles (soft: it
  // never asks for more than the deceleration limit, `floor` is the slowest reachable scale).
  const auto top_scale = [&](int a, double floor) {
    const Arc& arc = arcs[static_cast<size_t>(a)];
    const double free = a == last_arc_ ? free_time_s_[static_cast<size_t>(a)] : select_free_s_[static_cast<size_t>(a)];
    const double safe = SafeScale(arc, free);
    // Near obstacles the linear speed shrinks with the clearance on the side it drives to, the
    // turn rate (which swings the corners) with the clearance all round: other robots move too.
    double slow = 1.0;
    if (options_.slow_clearance_m > 0.0) {
      const double lowest =
          escaping ? std::max(options_.min_slow_fraction, kEscapeMinSlowFraction) : options_.min_slow_fraction;
      const auto fraction = [&](double clearance) {
        return std::clamp(clearance / options_.slow_clearance_m, lowest, 1.0);
      };
      if (arc.velocity != 0.0)
        slow = std::min(slow, fraction(arc.velocity > 0.0 ? front_clearance : rear_clearance) /
                                  std::abs(arc.velocity));
      if (arc.turn != 0.0)
        slow = std::min(slow, fraction(std::min(front_clearance, rear_clearance)) / std::abs(arc.turn));
      slow = std::max(slow, floor);
    }
    return std::min(safe, slow);
  };
  Eigen::Vector2d wanted(desired.velocity, desired.turn);
  double weight_safety = options_.weight_safety * (escaping ? kEscapeSafetyBoost : 1.0);
  if (desired.stop_at_obstacles) {
    // Stop mode: the target is the requested direction itself, as fast as it is safe (zero when
    // it is blocked); other arcs serve only to get there within the acceleration limits.
    const int a = table_->NearestArc(desired.velocity, desired.turn);
    const Eigen::Vector2d direction(arcs[static_cast<size_t>(a)].velocity, arcs[static_cast<size_t>(a)].turn);
    const double ideal = std::clamp(direction.dot(wanted) / direction.squaredNorm(), 0.0, 1.0);
    wanted = std::min(ideal, top_scale(a, 0.0)) * direction;
    weight_safety = 0.0;
  }
  // The arc that best trades closeness to `wanted`, unused lookahead and continuity (arc -1: none
  // is admissible).
  const auto select = [&](const Eigen::Vector2d& want, double safety_weight) {
    OperatorDecision best;
    double best_cost = std::numeric_limits<double>::infinity();
    for (int a = 0; a < static_cast<int>(arcs.size()); ++a) {
      const Arc& arc = arcs[static_cast<size_t>(a)];
      double lo, hi;
      if (!ReachableScales(arc, dt, &lo, &hi)) continue;
      const double top = top_scale(a, lo);
      // ... must be reachable within the acceleration limits (braking included).
      if (top < lo - kEpsilon) continue;
      // Arcs are compared where they lead (the target scale), not by how far this one step gets:
      // the acceleration window favours no direction then.
      const Eigen::Vector2d direction(arc.velocity, arc.turn);
      const double ideal = std::clamp(direction.dot(want) / direction.squaredNorm(), 0.0, 1.0);
      const double target = std::min(ideal, top);
      const double scale = std::clamp(target, lo, std::max(lo, std::min(hi, top)));
      const double used = std::min(1.0, select_free_s_[static_cast<size_t>(a)] / arc.horizon_s);
      double cost = options_.weight_closeness * (target * direction - want).squaredNorm() +
                    safety_weight * target * (1.0 - used);
      // Two robots dodging each other mirror-wise (one left, one right) stay in each other's way;
      // a common rule (pass on the right) makes both dodge to their right.
      if (!desired.stop_at_obstacles)
        cost += (oncoming ? std::max(options_.weight_keep_right, options_.weight_keep_right_oncoming)
                          : options_.weight_keep_right) *
                target * std::max(0.0, target * arc.turn - desired.turn);
      if (last_arc_ >= 0 && last_scale_ > 0.0)
        cost += options_.weight_continuity *
                std::abs(NormalizeAngle(arc.direction_rad - arcs[static_cast<size_t>(last_arc_)].direction_rad)) /
                M_PI;
      if (cost < best_cost) {
        best_cost = cost;
        best.arc = a;
        best.scale = scale;
      }
    }
    return best;
  };
  OperatorDecision best = select(wanted, weight_safety);
  if (escaping && (best.arc < 0 || best.scale <= 0.0)) {
    // Backing off is blocked (a wall or a teammate behind, unseen ground): the escape takes the
    // freest nearly straight arc ahead, at the escape's pace. Otherwise a robot that cannot turn
    // where it stands and cannot back off never gets out: the front robot of a queue in the
    // hospital demo, to turn towards its path with the next robot against its side, stood still
    // for 790 s.
    const Eigen::Vector2d requested(Clamp1(request.velocity), Clamp1(request.turn));
    int freest = -1;
    double freest_cm = 0.0, freest_towards = -std::numeric_limits<double>::infinity();
    for (int a = 0; a < static_cast<int>(arcs.size()); ++a) {
      const Arc& arc = arcs[static_cast<size_t>(a)];
      // Ahead and nearly straight only: such a footprint sweeps ground the laser sees. A
      // sharper arc swings the rear out over ground it has not seen (repeated wall contacts
      // in hospital runs when any arc that drives could escape).
      if (arc.linear_mps <= 0.0 || std::abs(arc.turn) > kEscapeAheadMaxTurn) continue;
      // Free distance (cm), ties to the arc nearest to the request.
      const double free_cm = std::floor(100.0 * select_free_s_[static_cast<size_t>(a)] * arc.linear_mps);
      if (free_cm < 1.0) continue;
      const double towards = Eigen::Vector2d(arc.velocity, arc.turn).normalized().dot(requested);
      if (free_cm > freest_cm || (free_cm == freest_cm && towards > freest_towards)) {
        freest = a;
        freest_cm = free_cm;
        freest_towards = towards;
      }
    }
    if (freest >= 0) {
      const Arc& arc = arcs[static_cast<size_t>(freest)];
      const Eigen::Vector2d direction(arc.velocity, arc.turn);
      best = select(std::abs(kEscapeRequest.velocity) / direction.norm() * direction, weight_safety);
    }
  }
  OperatorDecision decision;
  if (best.arc >= 0) {
    decision = best;
    const Arc& arc = arcs[static_cast<size_t>(best.arc)];
    decision.command = {best.scale * arc.linear_mps, best.scale * arc.angular_rps};
    decision.free_time_s = free_time_s_[static_cast<size_t>(best.arc)];
    if (best.scale <= 0.0) decision.arc = -1;
  } else {
    decision = BrakeAlongLastArc(dt);
    if (decision.arc >= 0) decision.free_time_s = free_time_s_[static_cast<size_t>(decision.arc)];
  }
  decision.clearance_m = std::min(front_clearance, rear_clearance);
  decision.escaping = escaping;
  decision.stuck = stuck_;
  Commit(decision, now_s);
  return decision;
}

OperatorDecision Operator::Brake(double now_s) {
  OperatorDecision decision = BrakeAlongLastArc(ElapsedSinceLastStep(now_s));
  decision.stuck = stuck_;
  decision.escaping = escape_until_s_ >= 0.0;
  Commit(decision, now_s);
  return decision;
}

void Operator::Commit(const OperatorDecision& decision, double now_s) {
  last_command_ = decision.command;
  last_arc_ = decision.arc;
  last_scale_ = decision.arc >= 0 ? decision.scale : 0.0;
  last_step_s_ = now_s;
}

void Operator::Reset() {
  local_map_.Clear();
  tracker_.Reset();
  teammates_.clear();
  have_scan_ = false;
  last_command_ = {};
  last_arc_ = -1;
  last_scale_ = 0.0;
  last_step_s_ = -1.0;
  stuck_ = false;
  escape_until_s_ = -1.0;
  progress_anchor_s_ = -1.0;
}

}  // namespace op
}  // namespace coop_explore
