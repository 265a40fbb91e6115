#ifndef COOP_EXPLORE_NAVIGATOR_NAVIGATION_H_
#define COOP_EXPLORE_NAVIGATOR_NAVIGATION_H_

#include <map>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "coop_explore/common/costmap.h"
#include "coop_explore/common/pose2d.h"
#include "coop_explore/navigator/parking.h"
#include "coop_explore/navigator/path_follower.h"
#include "coop_explore/navigator/planner.h"

namespace coop_explore {

struct NavigationOptions {
  // Replan at this period while a goal is active (also at once when the path ahead is blocked).
  double replan_period_s = 2.0;
  // After each costmap update the path this far ahead of the robot is checked for blocked cells.
  double blocked_check_distance_m = 3.0;
  // No progress (the remaining path did not shrink by min_progress_m) for progress_timeout_s
  // starts a recovery (back off, or drive ahead where it cannot, and on while the robot's cell
  // is narrow: between door jambs it cannot turn; turn to the path; replan);
  // after max_recoveries the goal is aborted with a reason.
  double progress_timeout_s = 15.0;
  double min_progress_m = 0.3;
  double recovery_duration_s = 4.0;
  double recovery_backoff_fraction = 0.3;  // speed during the first half of a recovery
  int max_recoveries = 2;
  // The back-off only goes over ground the map knows as free, for this half width of the body
  // (the Pioneer 3-AT's) and the planner's robot_clearance_radius_m behind its centre: the laser
  // looks ahead only. Otherwise (or with a teammate right behind) the recovery drives ahead over
  // ground the map knows as free (the same extent ahead), and where it cannot, only turns.
  double recovery_half_width_m = 0.2525;
  // Right of way between teammates (the one that leaves the start first goes first: the node's
  // setRightOfWay): a robot without progress for yield_after_s while a teammate with right of way
  // is within yield_radius_m on its way ahead (e.g. the two meet in a door; not one behind it on
  // the same way, nor one beside the way) yields: it drives to a refuge within yield_search_m (off its own path ahead, at least
  // yield_clearance_m from those teammates, not in a narrow passage) and waits there until they are
  // farther than yield_radius_m from its way ahead (the path it had, from where it stopped, up to
  // yield_search_m), at most yield_max_s, then replans to its goal; at most max_yields
  // times per goal that the teammates did not clear the way (a teammate parked next to the way
  // must not hold it forever). A robot without
  // progress for progress_timeout_s with any teammate on its way ahead within yield_radius_m is queued, not
  // stuck: the progress clock restarts (max_yields times per goal) before recoveries begin; not
  // for one with right of way (after max_yields, it is waiting for this robot to clear the way).
  // A teammate without right of way that yields (setYieldingTeammates), but stood still in the
  // way (within 0.5 m of where it was) for a whole wait, is stuck there (askew in a door, with
  // nowhere to go) waiting for this robot, which waits for it: this robot then yields to it, once
  // per goal, and gives it right of way for the rest of the goal (waivesRightOfWay() while it
  // yields, so that the stuck one stops yielding to it). A queue that does not move is no such
  // deadlock: the one ahead is not yielding.
  double yield_after_s = 3.0;
  double yield_radius_m = 2.0;
  double yield_clearance_m = 1.5;
  double yield_search_m = 4.0;
  double yield_max_s = 30.0;
  int max_yields = 3;
  // On the way to its refuge it does not drive forward while one of those teammates is in front
  // of it within yield_clearance_m (it turns on the spot only): its way may cross theirs.
  // A yielding robot that gets no min_progress_m closer to its refuge for yield_stall_s (a
  // teammate beside it blocks the turn, or there is no refuge) is standing in the way: it backs
  // straight off (as a recovery does, over ground known free with no teammate behind) for half
  // of recovery_duration_s and looks for a refuge again from there; where it cannot back off it
  // looks again from where it is (navigator_door in CI: two robots side by side yielding at a
  // door stood still for the whole yield_max_s, blocking the one in the door).
  double yield_stall_s = 5.0;
  // A robot does not drive closer than two robot lengths (1.3 m) along its way to a teammate
  // that gives way to it (one not in setPlanAround's list): that one needs room to turn. This
  // hold and the yielding robot's above last at most give_way_hold_s per encounter (it ends when
  // no hold was wanted for as long): where the two can pass side by side (a corridor), a hold
  // that lasts blocks the passing, and robots packed at the start held each other for 400-700 s.
  double give_way_hold_s = 10.0;
  // Robots packed together (at the team's start) leave in turn, in DepartureOrder: until its
  // first goal is under way, a robot holds while a teammate that leaves before it is within
  // departure_clearance_m, at most departure_max_wait_s. Robots 1 m apart can each turn in place
  // (circumscribed radius 0.40 m); once two of them have moved to 0.8 m they cannot, and every
  // turn swings a corner into the other. 0: off.
  double departure_clearance_m = 1.5;
  double departure_max_wait_s = 30.0;
  // The robot is in a narrow passage (the follower aligns before driving, slowly) when a cell of
  // the path within narrow_lookahead_m ahead, or the robot's own cell, has at least this penalty.
  // Default: with the default costmap, 0.56 m from an obstacle (e.g. in a 1 m door).
  int narrow_penalty = 220;
  double narrow_lookahead_m = 1.5;
  PlannerOptions planner;
  FollowerOptions follower;
  ParkingOptions parking;

  std::vector<std::string> Validate() const;
};

struct NavigationGoal {
  Eigen::Vector2d position = Eigen::Vector2d::Zero();  // map frame
  std::optional<double> yaw_rad;                       // none: any final heading
};

// The order in which robots packed together leave their starts: the least crowded first, where
// a robot's crowding is the sum, over the other starts within `radius_m`, of how much closer than
// radius_m they are (ties: the lower id first). A robot among others (in a corner behind them, in
// the middle of a row) has its way out blocked by them; one at the edge of the group has not.
// Returns each robot's rank (0 leaves first); a strict order, so nobody waits in a circle.
std::vector<int> DepartureOrder(const std::vector<Eigen::Vector2d>& starts, double radius_m);

// How long each teammate has stayed within radius_m of one place, from its states (by stamp):
// a teammate that stands still for long is not getting out of anyone's way (stuck, or yielding
// with nowhere to go), so plans go around it whatever its right of way.
class StillnessTracker {
 public:
  explicit StillnessTracker(double radius_m = 0.3) : radius_m_(radius_m) {}
  // A state of teammate `id`; older stamps than the last one are ignored.
  void update(int id, const Eigen::Vector2d& position, double stamp_s);
  // How long (to now_s) it has stayed within radius_m of where it settled; 0 if never heard.
  double stillFor(int id, double now_s) const;

 private:
  struct Anchor {
    Eigen::Vector2d position;
    double since_s;
    double last_s;
  };
  double radius_m_;
  std::map<int, Anchor> anchors_;
};

enum class NavigationStatus { kIdle, kActive, kRecovering, kSucceeded, kAborted };
const char* ToString(NavigationStatus status);

struct NavigationStep {
  NavigationStatus status = NavigationStatus::kIdle;
  MotionCommand command;     // zero unless kActive / kRecovering
  std::string reason;        // why kAborted; what the recovery is doing
  bool path_changed = false; // a new plan was made in this step
  Eigen::Vector2d carrot = Eigen::Vector2d::Zero();
};

// Goal handling on top of the planner and the follower, ROS-free: validates and plans a goal,
// follows the path, replans periodically and when blocked, watches progress, recovers, aborts
// with a reason. Time is the caller's clock (sim time). Not thread-safe.
class Navigation {
 public:
  explicit Navigation(const NavigationOptions& options);

  // Starts a goal: on a refused plan (NaN, outside the map, blocked / unreachable without a
  // reachable cell nearby) the previous goal is kept cancelled and the plan's reason returned.
  // A goal that replaces one followed until now (within a second) while the robot has not moved
  // min_progress_m since its last progress carries the stall over: the progress clock and the
  // recovery, yield and wait counts go on, so switching goals does not keep a stuck robot from
  // aborting.
  Plan start(const NavigationGoal& goal, const Costmap& costmap, const Pose2D& pose,
             const std::vector<Eigen::Vector2d>& other_robots, double now_s);
  void cancel();
  // For a robot with nothing to do (e.g. FINISHED): starts a goal to FindParkingPlace
  // (options().parking, on this robot's planner penalty; `taken`: the places to keep away from,
  // the teammates' positions and targets) and returns true, or returns false and leaves the
  // navigation as it is (the robot is out of the way already, parking is off, no place is within
  // reach, or the plan is refused). `other_robots` as for start().
  bool park(const Costmap& costmap, const Pose2D& pose, const std::vector<Eigen::Vector2d>& other_robots,
            const std::vector<Eigen::Vector2d>& taken, double now_s);
  // The positions (map frame) of the teammates this robot gives way to, for the following
  // update() calls; `targets` (empty, or one per robot, NaN where it has none): where they go.
  // A refuge keeps yield_clearance_m off their planned ways to those targets too (where there is
  // room): a robot that waits where its teammate comes out of a door blocks it again.
  void setRightOfWay(std::vector<Eigen::Vector2d> robots, std::vector<Eigen::Vector2d> targets = {}) {
    right_of_way_ = std::move(robots);
    right_of_way_targets_ = std::move(targets);
    joinRightOfWay();
  }
  bool yielding() const { return yield_start_s_.has_value(); }
  // The positions (map frame) of the teammates that are yielding (RobotState::yielding), for the
  // following update() calls.
  void setYieldingTeammates(std::vector<Eigen::Vector2d> robots) { yielding_teammates_ = std::move(robots); }
  // Yielding to a teammate stuck in its way, which has no right of way over it: the teammates
  // should ignore this robot's right of way meanwhile (RobotState::waives_right_of_way), or the
  // stuck one goes on yielding to it.
  bool waivesRightOfWay() const { return yielding() && !yield_to_.empty(); }
  // The positions (map frame) of the teammates that will not get out of this robot's way (those
  // with right of way, those still waiting to leave their starts): plans go around them where
  // there is room (PlannerOptions::teammate_penalty). Teammates that give way to this robot are
  // not avoided: they yield.
  void setPlanAround(std::vector<Eigen::Vector2d> robots) { plan_around_ = std::move(robots); }
  // The positions (map frame) of the teammates that leave before this robot (DepartureOrder),
  // for the following update() calls.
  void setDepartFirst(std::vector<Eigen::Vector2d> robots) { depart_first_ = std::move(robots); }
  // The next goal's departure waits for those teammates to move off (see departure_clearance_m);
  // the state after construction. A goal that only turns the robot on the spot is not held and
  // leaves the hold for the next one.
  void holdDeparture() {
    departure_pending_ = true;
    departure_since_s_.reset();
  }
  // One control cycle. `costmap_changed`: the costmap was updated since the previous call.
  NavigationStep update(double now_s, const Pose2D& pose, const Costmap& costmap, bool costmap_changed,
                        const std::vector<Eigen::Vector2d>& other_robots);

  bool active() const { return active_; }
  const NavigationGoal& goal() const { return goal_; }
  // The goal actually planned to (moved off obstacles / unknown space if needed).
  const Eigen::Vector2d& plannedGoal() const { return planned_goal_; }
  const std::vector<Eigen::Vector2d>& path() const { return follower_.path(); }
  const NavigationOptions& options() const { return options_; }

 private:
  bool pathBlockedAhead(const Costmap& costmap, const Pose2D& pose,
                        const std::vector<Eigen::Vector2d>& other_robots) const;
  NavigationStep abort(const std::string& reason);
  bool narrowAhead(const Costmap& costmap, const Pose2D& pose) const;
  // Whether the cell at `p` has at least narrow_penalty (a door, a narrow passage; off the map: no).
  bool narrowAt(const Costmap& costmap, const Eigen::Vector2d& p) const;
  // Whether a teammate with right of way is within `radius` of `position`.
  bool rightOfWayWithin(const Eigen::Vector2d& position, double radius) const;
  // Those of `robots` within `radius`, in front, and within team_clearance_radius_m of the way
  // ahead (the next `radius` of the path).
  std::vector<Eigen::Vector2d> teammatesAhead(const Pose2D& pose, const std::vector<Eigen::Vector2d>& robots,
                                              double radius) const;
  // The teammates this robot yields to without their right of way (yield_to_), followed to
  // their positions in `other_robots` (lost ones are dropped).
  void followYieldTo(const std::vector<Eigen::Vector2d>& other_robots);
  // with_right_of_way_ = right_of_way_ followed by yield_to_.
  void joinRightOfWay();
  // The robot's position and the path from the segment it follows, until length_m of it.
  std::vector<Eigen::Vector2d> wayAhead(const Pose2D& pose, double length_m) const;
  // Whether a teammate with right of way is within yield_radius_m and on the way ahead.
  bool rightOfWayAhead(const Pose2D& pose) const;
  // Whether a teammate with right of way is within `radius` and in front of the robot (on the
  // side its heading points to), wherever its way goes.
  bool rightOfWayInFront(const Pose2D& pose, double radius) const;
  // Whether one of `robots` is within yield_radius_m, in front, and within
  // team_clearance_radius_m of the way ahead (the next yield_radius_m of the path).
  bool teammateAhead(const Pose2D& pose, const std::vector<Eigen::Vector2d>& robots) const;
  // The same within `radius` (of distance and of the way ahead).
  bool teammateAhead(const Pose2D& pose, const std::vector<Eigen::Vector2d>& robots, double radius) const;
  // Whether a teammate with right of way is still within yield_radius_m of the way ahead.
  bool rightOfWayOnTheWay() const;
  // Starts yielding: the path to the refuge (empty: wait where the robot is).
  void startYield(double now_s, const Pose2D& pose, const Costmap& costmap,
                  const std::vector<Eigen::Vector2d>& other_robots);
  // Looks for a refuge from `pose` for the yield under way (startYield's search; the way ahead
  // and the yield's start stay).
  void findRefuge(double now_s, const Pose2D& pose, const Costmap& costmap,
                  const std::vector<Eigen::Vector2d>& other_robots);
  // One cycle of a yield under way; false when the yield is over.
  bool yieldStep(double now_s, const Pose2D& pose, const Costmap& costmap,
                 const std::vector<Eigen::Vector2d>& other_robots, NavigationStep* step);
  // Whether a straight back-off of half a recovery is possible: no teammate right behind, the
  // ground it covers known free.
  bool canBackOff(const Costmap& costmap, const Pose2D& pose,
                  const std::vector<Eigen::Vector2d>& other_robots) const;
  // Whether the same straight move ahead covers ground known free (the laser sees teammates there).
  bool canDriveAhead(const Costmap& costmap, const Pose2D& pose) const;

  const NavigationOptions options_;
  Planner planner_;
  PathFollower follower_;
  bool active_ = false;
  NavigationGoal goal_;
  Eigen::Vector2d planned_goal_ = Eigen::Vector2d::Zero();
  double last_plan_s_ = 0.0;
  double best_remaining_m_ = 0.0;
  double last_progress_s_ = 0.0;
  int recoveries_ = 0;
  std::optional<double> recovery_start_s_;
  // The recovery's straight move under way (-1 back, +1 ahead, 0 none), since when and from
  // where; a straight move the robot does not carry out is given up for the rest of the recovery.
  int recovery_direction_ = 0;
  double recovery_direction_since_s_ = 0.0;
  Eigen::Vector2d recovery_direction_from_ = Eigen::Vector2d::Zero();
  bool recovery_back_refused_ = false;
  bool recovery_ahead_refused_ = false;
  size_t followed_segment_ = 0;
  std::vector<Eigen::Vector2d> right_of_way_;
  std::vector<Eigen::Vector2d> right_of_way_targets_;
  // Teammates without right of way that this robot yields to all the same (stuck in its way),
  // and right_of_way_ followed by them: whom the yield rules give way to.
  std::vector<Eigen::Vector2d> yield_to_;
  std::vector<Eigen::Vector2d> with_right_of_way_;
  bool gave_right_of_way_ = false;             // once per goal
  std::vector<Eigen::Vector2d> waited_for_;    // the teammates ahead at the last wait ...
  Eigen::Vector2d waited_at_ = Eigen::Vector2d::Zero();  // ... and where the robot was
  std::vector<Eigen::Vector2d> yielding_teammates_;
  std::optional<double> yield_start_s_;
  std::vector<Eigen::Vector2d> yield_ahead_;  // the way ahead when the yield started
  double yield_best_remaining_m_ = 0.0;       // the least distance left to the refuge so far
  double yield_progress_s_ = 0.0;             // when the robot last got closer to the refuge
  std::optional<double> yield_backoff_until_s_;  // a stalled yield backs off until then
  std::optional<double> hold_since_s_;           // holding off a teammate (give_way_hold_s) since
  double hold_wanted_s_ = 0.0;                   // ... and last wanted at
  // Whether a hold (wanted now) still holds: it starts the clock, which runs until no hold was
  // wanted for give_way_hold_s.
  bool holdWithin(bool wanted, double now_s);
  int yields_ = 0;
  int waits_ = 0;  // progress timeouts excused by a teammate ahead
  std::vector<Eigen::Vector2d> depart_first_;
  std::vector<Eigen::Vector2d> plan_around_;
  bool departure_pending_ = true;
  // The stall carried over to a goal that replaces one followed until now (see start()).
  static constexpr double kReplacedWithinS = 1.0;
  std::optional<double> last_update_s_;  // the last update() of an active goal
  Eigen::Vector2d progress_position_ = Eigen::Vector2d::Zero();  // where progress was last made
  bool turn_on_the_spot_ = false;  // the goal is within goal tolerance of where it started
  std::optional<double> departure_since_s_;  // when the departure hold began
};

}  // namespace coop_explore

#endif  // COOP_EXPLORE_NAVIGATOR_NAVIGATION_H_
