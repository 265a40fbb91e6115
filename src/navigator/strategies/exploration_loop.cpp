#include "coop_explore/navigator/strategies/exploration_loop.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <map>

namespace coop_explore {
namespace {

constexpr double kForever = std::numeric_limits<double>::infinity();
// A look faces the unseen cells once the heading is this close to their direction: a laser's
// field of view is far wider, and the follower's own yaw tolerance is tighter.
constexpr double kLookToleranceRad = 0.5;

std::string Format(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.3g", value);
  return buffer;
}

}  // namespace

std::vector<std::string> ExplorationLoopOptions::Validate() const {
  std::vector<std::string> problems;
  const auto positive = [&](const char* name, double value) {
    if (!(value > 0.0) || !std::isfinite(value))
      problems.push_back(std::string(name) + " must be > 0 (got " + Format(value) + ")");
  };
  const auto non_negative = [&](const char* name, double value) {
    if (!(value >= 0.0) || !std::isfinite(value))
      problems.push_back(std::string(name) + " must be >= 0 (got " + Format(value) + ")");
  };
  if (robot_id < 0) problems.push_back("robot_id must be >= 0 (got " + std::to_string(robot_id) + ")");
  non_negative("robot_body_radius_m", robot_body_radius_m);
  non_negative("goal_distance_m", goal_distance_m);
  positive("recheck_period_s", recheck_period_s);
  non_negative("min_decision_interval_s", min_decision_interval_s);
  positive("team_state_timeout_s", team_state_timeout_s);
  positive("blacklist_duration_s", blacklist_duration_s);
  non_negative("blacklist_radius_m", blacklist_radius_m);
  if (max_target_failures < 1)
    problems.push_back("max_target_failures must be >= 1 (got " +
                       std::to_string(max_target_failures) + ")");
  non_negative("target_reached_m", target_reached_m);
  positive("target_reached_timeout_s", target_reached_timeout_s);
  non_negative("target_change_tolerance_m", target_change_tolerance_m);
  non_negative("failure_patience_s", failure_patience_s);
  non_negative("finish_confirmation_s", finish_confirmation_s);
  non_negative("snap_radius_m", input.snap_radius_m);
  if (min_decision_interval_s > recheck_period_s)
    problems.push_back("min_decision_interval_s (" + Format(min_decision_interval_s) +
                       ") must not exceed recheck_period_s (" + Format(recheck_period_s) + ")");
  for (const std::string& p : input.frontier_search.Validate()) problems.push_back(p);
  return problems;
}

std::vector<TeamMemberState> FilterTeamStates(const std::vector<TeamMemberState>& team,
                                              int own_robot_id, double now_s, double timeout_s,
                                              bool only_exploring) {
  std::map<int, TeamMemberState> newest;
  for (const TeamMemberState& s : team) {
    if (s.robot_id < 0 || s.robot_id == own_robot_id) continue;
    if (!s.pose.isFinite() || !std::isfinite(s.stamp_s)) continue;
    if (s.has_target && !s.target.allFinite()) continue;
    if (now_s - s.stamp_s > timeout_s || s.stamp_s - now_s > timeout_s) continue;
    auto it = newest.find(s.robot_id);
    if (it == newest.end() || s.stamp_s > it->second.stamp_s) newest[s.robot_id] = s;
  }
  std::vector<TeamMemberState> fresh;
  for (const auto& [id, s] : newest) {
    if (only_exploring && s.status != robot_status::kExploring &&
        s.status != robot_status::kWaiting)
      continue;
    fresh.push_back(s);
  }
  return fresh;
}

ExplorationLoop::ExplorationLoop(const ExplorationLoopOptions& options,
                                 std::unique_ptr<ExplorationStrategy> strategy)
    : options_(options), strategy_(std::move(strategy)) {
  assert(strategy_ != nullptr);
  assert(options_.Validate().empty());
}

void ExplorationLoop::reset() {
  target_.reset();
  blacklist_.clear();
  target_frontier_.clear();
  last_decision_s_.reset();
  decide_now_ = true;
  near_target_since_s_.reset();
  failing_since_s_.reset();
  unreachable_since_s_.reset();
  final_step_.reset();
  last_step_ = ExplorationStep();
  look_.reset();
  looked_from_.clear();
}

std::vector<BlacklistedPoint> ExplorationLoop::blacklist(double now_s) const {
  std::vector<BlacklistedPoint> active;
  for (const BlacklistEntry& e : blacklist_)
    if (e.until_s > now_s) active.push_back({e.point, options_.blacklist_radius_m});
  return active;
}

void ExplorationLoop::addFailure(const Eigen::Vector2d& point, double now_s) {
  for (BlacklistEntry& e : blacklist_)
    if (e.target && (e.point - point).norm() <= options_.blacklist_radius_m) {
      // Only a retry after the entry expired counts towards permanence: failures in quick
      // succession (a teammate blocking the way) just extend the blacklisting.
      if (now_s >= e.until_s) ++e.failures;
      e.until_s = e.failures >= options_.max_target_failures ? kForever
                                                             : now_s + options_.blacklist_duration_s;
      return;
    }
  blacklist_.push_back({point,
                        options_.max_target_failures <= 1 ? kForever
                                                          : now_s + options_.blacklist_duration_s,
                        1});
}

void ExplorationLoop::blockFor(const Eigen::Vector2d& point, double now_s) {
  const double until = now_s + options_.blacklist_duration_s;
  for (BlacklistEntry& e : blacklist_)
    if (!e.target && (e.point - point).norm() <= 1e-9) {
      e.until_s = std::max(e.until_s, until);
      return;
    }
  blacklist_.push_back({point, until, 0, false});
}

void ExplorationLoop::reportTargetFailed(const Eigen::Vector2d& target, double now_s) {
  if (!target.allFinite()) return;
  if (look_ && (look_->position - target).norm() <= options_.blacklist_radius_m) {
    // The turn could not be made: the look is over, the place is not blacklisted for it.
    looked_from_.push_back(look_->position);
    look_.reset();
    decide_now_ = true;
    return;
  }
  addFailure(target, now_s);
  if (target_ && (*target_ - target).norm() <= options_.blacklist_radius_m) {
    if (options_.blacklist_failed_frontier)
      for (const Eigen::Vector2d& p : target_frontier_) blockFor(p, now_s);
    target_.reset();
  }
  near_target_since_s_.reset();
  decide_now_ = true;
}

ExplorationStep ExplorationLoop::update(double now_s, const Pose2D& pose, const Costmap& costmap,
                                        const std::vector<TeamMemberState>& team) {
  if (final_step_) {
    ExplorationStep step = *final_step_;
    step.decided = false;
    return step;
  }
  if (look_) {
    // Held until the robot has faced the cells for a recheck period (the map then shows what
    // the laser saw) or the look timed out; no decision meanwhile.
    const bool facing = std::abs(NormalizeAngle(pose.theta - look_->heading_rad)) <= kLookToleranceRad;
    if (!facing) look_->facing_since_s.reset();
    else if (!look_->facing_since_s) look_->facing_since_s = now_s;
    const bool seen = look_->facing_since_s && now_s - *look_->facing_since_s >= options_.recheck_period_s;
    if (!seen && now_s - look_->since_s < options_.target_reached_timeout_s + options_.recheck_period_s)
      return lookStep();
    looked_from_.push_back(look_->position);
    look_.reset();
    decide_now_ = true;
  }
  // A target the robot sits at while it stays chosen cannot be explored from here.
  if (target_ && (pose.translation() - *target_).norm() < options_.target_reached_m) {
    if (!near_target_since_s_) near_target_since_s_ = now_s;
    if (now_s - *near_target_since_s_ >= options_.target_reached_timeout_s) {
      addFailure(*target_, now_s);
      target_.reset();
      near_target_since_s_.reset();
      decide_now_ = true;
    }
  } else {
    near_target_since_s_.reset();
  }

  const double since = last_decision_s_ ? now_s - *last_decision_s_ : kForever;
  const bool due = decide_now_ || !target_ || since >= options_.recheck_period_s ||
                   (pose.translation() - *target_).norm() < options_.goal_distance_m;
  const bool allowed = decide_now_ || since >= options_.min_decision_interval_s;
  if (!(due && allowed)) {
    ExplorationStep step = last_step_;
    step.decided = false;
    step.frontiers.clear();
    if (step.kind == ExplorationStep::Kind::kNewTarget) step.kind = ExplorationStep::Kind::kKeepTarget;
    return step;
  }
  const std::vector<TeamMemberState> fresh =
      FilterTeamStates(team, options_.robot_id, now_s, options_.team_state_timeout_s,
                       options_.only_exploring_teammates);
  std::vector<Eigen::Vector2d> bodies;
  if (options_.robot_body_radius_m > 0.0) {
    bodies.push_back(pose.translation());
    for (const TeamMemberState& s : FilterTeamStates(team, options_.robot_id, now_s,
                                                     options_.team_state_timeout_s, false))
      bodies.push_back(s.pose.translation());
  }
  ExplorationStep step = decideNow(now_s, pose, costmap, fresh, bodies);
  last_step_ = step;
  last_step_.frontiers.clear();
  return step;
}

ExplorationStep ExplorationLoop::decideNow(double now_s, const Pose2D& pose,
                                           const Costmap& costmap,
                                           const std::vector<TeamMemberState>& fresh_team,
                                           const std::vector<Eigen::Vector2d>& bodies) {
  std::vector<BlacklistedPoint> active = blacklist(now_s);
  for (const Eigen::Vector2d& body : bodies) active.push_back({body, options_.robot_body_radius_m});
  const StrategyInput input =
      BuildStrategyInput(costmap, options_.robot_id, pose, fresh_team, now_s, strategy_->needs(),
                         options_.input, active, &workspace_);
  StrategyDecision decision = strategy_->decide(input);
  last_decision_s_ = now_s;
  decide_now_ = false;
  using Kind = StrategyDecision::Kind;
  if ((decision.kind == Kind::kWait || decision.kind == Kind::kFinished) && input.robot_cell >= 0 &&
      startLook(now_s, pose, costmap)) {
    target_.reset();
    ExplorationStep step = lookStep();
    step.kind = ExplorationStep::Kind::kNewTarget;
    step.decided = true;
    step.frontier_count = static_cast<int>(input.frontiers.size());
    step.frontiers = input.frontiers;
    return step;
  }

  ExplorationStep step;
  step.decided = true;
  step.reason = decision.reason;
  step.frontier_count = static_cast<int>(input.frontiers.size());
  step.frontiers = decision.frontiers.empty() ? input.frontiers : std::move(decision.frontiers);
  if (decision.kind != Kind::kFailed) failing_since_s_.reset();
  if (decision.kind != Kind::kFinished) unreachable_since_s_.reset();
  switch (decision.kind) {
    case Kind::kTarget:
      if (!decision.target.allFinite()) {
        step.kind = ExplorationStep::Kind::kWait;
        step.reason = "strategy '" + strategy_->name() + "' returned a non-finite target";
        target_.reset();
        break;
      }
      if (target_ && (decision.target - *target_).norm() <= options_.target_change_tolerance_m) {
        step.kind = ExplorationStep::Kind::kKeepTarget;
      } else {
        target_ = decision.target;
        target_frontier_.clear();
        if (decision.frontier_index >= 0 &&
            static_cast<size_t>(decision.frontier_index) < step.frontiers.size()) {
          // Greedy cover: each cell lies within blacklist_radius_m of a kept one.
          const GridGeometry& g = costmap.geometry;
          const double r = options_.blacklist_radius_m;
          for (const int cell : step.frontiers[static_cast<size_t>(decision.frontier_index)].cells) {
            const Eigen::Vector2d p = g.indexToWorld(cell);
            if (std::none_of(target_frontier_.begin(), target_frontier_.end(),
                             [&](const Eigen::Vector2d& q) { return (p - q).norm() <= r; }))
              target_frontier_.push_back(p);
          }
        }
        near_target_since_s_.reset();
        step.kind = ExplorationStep::Kind::kNewTarget;
      }
      step.target = *target_;
      break;
    case Kind::kWait:
      target_.reset();
      step.kind = ExplorationStep::Kind::kWait;
      break;
    case Kind::kFinished: {
      target_.reset();
      const bool temporary = std::any_of(blacklist_.begin(), blacklist_.end(), [&](const BlacklistEntry& e) {
        return e.until_s > now_s && e.until_s != kForever;
      });
      if (input.blacklisted_cell_count > 0 && temporary) {
        step.kind = ExplorationStep::Kind::kWait;
        step.reason = "only blacklisted frontiers left (" +
                      std::to_string(input.blacklisted_cell_count) +
                      " cells): waiting for the blacklist to expire";
      } else if (input.unreachable_frontier_cell_count > 0 &&
                 (!unreachable_since_s_ ||
                  now_s - *unreachable_since_s_ < options_.finish_confirmation_s)) {
        if (!unreachable_since_s_) unreachable_since_s_ = now_s;
        step.kind = ExplorationStep::Kind::kWait;
        step.reason = "no reachable frontier but " +
                      std::to_string(input.unreachable_frontier_cell_count) +
                      " unreachable frontier cells: confirming for " +
                      Format(options_.finish_confirmation_s) + " s";
      } else {
        step.kind = ExplorationStep::Kind::kFinished;
        final_step_ = step;
      }
      break;
    }
    case Kind::kFailed:
      target_.reset();
      if (!failing_since_s_) failing_since_s_ = now_s;
      if (now_s - *failing_since_s_ >= options_.failure_patience_s) {
        step.kind = ExplorationStep::Kind::kFailed;
        final_step_ = step;
      } else {
        step.kind = ExplorationStep::Kind::kWait;
        step.reason = decision.reason + " (for " + Format(now_s - *failing_since_s_) + " s)";
      }
      break;
  }
  return step;
}

bool ExplorationLoop::startLook(double now_s, const Pose2D& pose, const Costmap& costmap) {
  const double radius = options_.robot_body_radius_m;
  if (radius <= 0.0) return false;
  for (const Eigen::Vector2d& p : looked_from_)
    if ((p - pose.translation()).norm() <= radius) return false;
  const GridGeometry& g = costmap.geometry;
  const std::vector<uint8_t>& reachable = workspace_.reachable;
  if (reachable.size() != static_cast<size_t>(g.size())) return false;
  // The way to look is into the unknown: the sum of the directions from each such frontier cell
  // to its unknown neighbours. (Not towards the cells themselves: they are the seen edge, in a
  // line beside the robot when the unseen area is behind it, and their centre can lie ahead.)
  Eigen::Vector2d into_unknown = Eigen::Vector2d::Zero();
  int cells = 0;
  ForEachCellInDisk(g, pose.translation(), radius, [&](int cell) {
    if (!reachable[static_cast<size_t>(cell)] ||
        !IsFrontierCell(costmap, cell, options_.input.frontier_search.map_border_is_frontier))
      return;
    ++cells;
    into_unknown += DirectionToUnknown(costmap, cell);
  });
  if (cells == 0) return false;
  const double heading = into_unknown.norm() > 1e-9 ? std::atan2(into_unknown.y(), into_unknown.x())
                                                    : NormalizeAngle(pose.theta + M_PI);
  if (std::abs(NormalizeAngle(heading - pose.theta)) <= kLookToleranceRad) {
    // Already facing them: from here no laser will see them.
    looked_from_.push_back(pose.translation());
    return false;
  }
  look_ = Look{pose.translation(), heading, now_s, std::nullopt, cells};
  return true;
}

ExplorationStep ExplorationLoop::lookStep() const {
  ExplorationStep step;
  step.kind = ExplorationStep::Kind::kKeepTarget;
  step.target = look_->position;
  step.heading_rad = look_->heading_rad;
  step.reason = "turning to look at " + std::to_string(look_->cells) +
                " unseen frontier cells under its own body";
  return step;
}

}  // namespace coop_explore
