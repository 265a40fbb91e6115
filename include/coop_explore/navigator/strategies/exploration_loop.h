#ifndef COOP_EXPLORE_NAVIGATOR_STRATEGIES_EXPLORATION_LOOP_H_
#define COOP_EXPLORE_NAVIGATOR_STRATEGIES_EXPLORATION_LOOP_H_

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "coop_explore/common/costmap.h"
#include "coop_explore/common/pose2d.h"
#include "coop_explore/navigator/strategies/strategy.h"

namespace coop_explore {

// The paper's exploration loop (section V: new frontier when closer than 3 m to the goal,
// repetitive rechecking every 3 s). Defaults are the paper's.
struct ExplorationLoopOptions {
  int robot_id = 0;
  // Frontier cells this close to a robot (this one, any teammate heard from recently) are under
  // its body: no laser sees them while it stands there, so they are no target (0: off); the
  // robot's own ones behind it get a look (ExplorationStep::heading_rad). The navigator sets it
  // to its teammate_body_radius_m.
  double robot_body_radius_m = 0.0;
  // Decide again when the robot is closer than this to its target.
  double goal_distance_m = 3.0;
  // Re-run the strategy this often even when far from the target (repetitive rechecking).
  double recheck_period_s = 3.0;
  // Never decide more often than this (waiting robots, targets within goal_distance_m), except
  // for the first decision and right after reportTargetFailed.
  double min_decision_interval_s = 1.0;
  // Team states older than this (by their stamp) are ignored: a silent robot stops claiming.
  double team_state_timeout_s = 5.0;
  // Only team members that are EXPLORING or WAITING take part (a FINISHED, FAILED, IDLE or
  // NAVIGATING robot claims no frontier and shares no target).
  bool only_exploring_teammates = true;
  // A failed target blocks frontier cells within blacklist_radius_m for blacklist_duration_s;
  // after max_target_failures failures at the same place, each a retry after the blacklisting
  // expired, it stays blacklisted.
  double blacklist_duration_s = 30.0;
  double blacklist_radius_m = 0.5;
  int max_target_failures = 3;
  // A target that failed (reportTargetFailed) also blocks the rest of its frontier for
  // blacklist_duration_s (never for good): a robot that could not get there, e.g. behind a
  // queue of teammates jammed in a corridor, goes elsewhere, not to the next cell of the same
  // frontier behind the same queue.
  bool blacklist_failed_frontier = true;
  // A target the robot has stayed within target_reached_m of for target_reached_timeout_s while
  // the strategy still chooses it (it stays a frontier: unobservable cells) counts as failed.
  double target_reached_m = 0.5;
  double target_reached_timeout_s = 10.0;
  // A new target closer than this to the current one keeps the current one (no replanning).
  double target_change_tolerance_m = 0.5;
  // The strategy may fail (robot on no passable cell, e.g. while the map is rebuilt) for this
  // long before the loop reports kFailed; until then it reports kWait.
  double failure_patience_s = 10.0;
  // With no reachable frontier but unreachable frontier cells in the map (the robot boxed in by
  // teammates, a passage not yet passable), the loop waits this long before kFinished; with no
  // frontier cell at all it finishes at once.
  double finish_confirmation_s = 15.0;
  StrategyInputOptions input;

  std::vector<std::string> Validate() const;
};

struct ExplorationStep {
  enum class Kind { kKeepTarget, kNewTarget, kWait, kFinished, kFailed };
  Kind kind = Kind::kWait;
  Eigen::Vector2d target = Eigen::Vector2d::Zero();  // kKeepTarget / kNewTarget
  // kKeepTarget / kNewTarget: the heading to turn to at the target. Set for a look: frontier
  // cells under the robot's own body (see robot_body_radius_m) that no laser has seen, behind
  // it; when the strategy has nothing else for the robot (it waits or would finish), the robot
  // turns on the spot to face them (target = its own position), once per place.
  std::optional<double> heading_rad;
  std::string reason;
  bool decided = false;             // whether the strategy ran in this update
  std::vector<Frontier> frontiers;  // the frontiers of the last decision (when decided)
  int frontier_count = 0;           // of the last decision
};

// Drops the robot's own state, states with non-finite poses or targets, states older than
// timeout_s at now_s (and from the future by more than timeout_s), keeps the newest per robot,
// and (only_exploring) those EXPLORING or WAITING. Sorted by robot id.
std::vector<TeamMemberState> FilterTeamStates(const std::vector<TeamMemberState>& team,
                                              int own_robot_id, double now_s, double timeout_s,
                                              bool only_exploring);

// Not thread-safe; one per robot. Owns the strategy.
class ExplorationLoop {
 public:
  // Preconditions: options.Validate() is empty, strategy is configured and not null.
  ExplorationLoop(const ExplorationLoopOptions& options,
                  std::unique_ptr<ExplorationStrategy> strategy);
  ExplorationLoop(const ExplorationLoop&) = delete;
  ExplorationLoop& operator=(const ExplorationLoop&) = delete;

  // Called at a fixed rate with the latest costmap, the robot pose in map and all received team
  // states (stale ones are dropped here). Decides when due (see the options) and otherwise keeps
  // the target. kFinished / kFailed are final for this loop until reset().
  ExplorationStep update(double now_s, const Pose2D& pose, const Costmap& costmap,
                         const std::vector<TeamMemberState>& team);
  // The planner could not reach `target` (or the robot got stuck): blacklist it; the next
  // update decides at once.
  void reportTargetFailed(const Eigen::Vector2d& target, double now_s);
  // Forget target, blacklist and timers (a new explore goal).
  void reset();

  std::optional<Eigen::Vector2d> currentTarget() const { return target_; }
  const ExplorationStrategy& strategy() const { return *strategy_; }
  const ExplorationLoopOptions& options() const { return options_; }
  // Active blacklist entries at now_s.
  std::vector<BlacklistedPoint> blacklist(double now_s) const;

 private:
  struct BlacklistEntry {
    Eigen::Vector2d point;
    double until_s;
    int failures;
    bool target = true;  // a failed target (its failures count); else a part of its frontier
  };
  struct Look {
    Eigen::Vector2d position;
    double heading_rad;
    double since_s;
    std::optional<double> facing_since_s;
    int cells;
  };
  void addFailure(const Eigen::Vector2d& point, double now_s);
  // Blocks `point` for blacklist_duration_s without counting a failure there.
  void blockFor(const Eigen::Vector2d& point, double now_s);
  // Starts a look (see ExplorationStep::heading_rad) if the robot has unseen frontier cells
  // under its own body and has not looked from here yet. Reads the reachable cells of the
  // decision just built in workspace_.
  bool startLook(double now_s, const Pose2D& pose, const Costmap& costmap);
  ExplorationStep lookStep() const;
  // `bodies`: where robots stand (frontier cells under them are left out).
  ExplorationStep decideNow(double now_s, const Pose2D& pose, const Costmap& costmap,
                            const std::vector<TeamMemberState>& fresh_team,
                            const std::vector<Eigen::Vector2d>& bodies);

  const ExplorationLoopOptions options_;
  std::unique_ptr<ExplorationStrategy> strategy_;
  std::optional<Eigen::Vector2d> target_;
  // Points whose blacklist_radius_m discs cover the cells of target_'s frontier.
  std::vector<Eigen::Vector2d> target_frontier_;
  std::vector<BlacklistEntry> blacklist_;
  std::optional<double> last_decision_s_;
  bool decide_now_ = true;
  std::optional<double> near_target_since_s_;
  std::optional<double> failing_since_s_;
  std::optional<double> unreachable_since_s_;
  std::optional<ExplorationStep> final_step_;
  ExplorationStep last_step_;  // without frontiers
  std::optional<Look> look_;   // the look in progress
  std::vector<Eigen::Vector2d> looked_from_;  // where the robot has looked (once per place)
  StrategyWorkspace workspace_;  // wave buffers reused between decisions (and MinPos's lock hint)
};

// Calls visit(name, field) for every parameter of the options (names as in
// config/exploration.yaml; field is double&, int& or bool&), so the node reads ROS params and the
// config test reads the YAML through one list.
template <typename Visitor>
void VisitParameters(ExplorationLoopOptions& o, Visitor&& visit) {
  visit("goal_distance_m", o.goal_distance_m);
  visit("recheck_period_s", o.recheck_period_s);
  visit("min_decision_interval_s", o.min_decision_interval_s);
  visit("team_state_timeout_s", o.team_state_timeout_s);
  visit("only_exploring_teammates", o.only_exploring_teammates);
  visit("blacklist_duration_s", o.blacklist_duration_s);
  visit("blacklist_radius_m", o.blacklist_radius_m);
  visit("max_target_failures", o.max_target_failures);
  visit("blacklist_failed_frontier", o.blacklist_failed_frontier);
  visit("target_reached_m", o.target_reached_m);
  visit("target_reached_timeout_s", o.target_reached_timeout_s);
  visit("target_change_tolerance_m", o.target_change_tolerance_m);
  visit("failure_patience_s", o.failure_patience_s);
  visit("finish_confirmation_s", o.finish_confirmation_s);
  visit("snap_radius_m", o.input.snap_radius_m);
  visit("min_frontier_size_m", o.input.frontier_search.min_frontier_size_m);
  visit("map_border_is_frontier", o.input.frontier_search.map_border_is_frontier);
  visit("frontier_connectivity", o.input.frontier_search.connectivity);
}
template <typename Visitor>
void VisitParameters(StrategyOptions& o, Visitor&& visit) {
  visit("initial_utility", o.initial_utility);
  visit("utility_radius_m", o.utility_radius_m);
  visit("utility_reduction", o.utility_reduction);
  visit("global_utility_scale_m", o.global_utility_scale_m);
  visit("travel_cost_weight_per_m", o.travel_cost_weight_per_m);
}

}  // namespace coop_explore

#endif  // COOP_EXPLORE_NAVIGATOR_STRATEGIES_EXPLORATION_LOOP_H_
