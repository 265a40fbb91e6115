#include "coop_explore/navigator/navigation.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <sstream>

#include "coop_explore/common/wavefront.h"

namespace coop_explore {

std::vector<std::string> NavigationOptions::Validate() const {
  std::vector<std::string> p;
  if (!(replan_period_s > 0.0)) p.push_back("replan_period_s must be > 0");
  if (!(blocked_check_distance_m >= 0.0)) p.push_back("blocked_check_distance_m must be >= 0");
  if (!(progress_timeout_s > 0.0)) p.push_back("progress_timeout_s must be > 0");
  if (!(min_progress_m > 0.0)) p.push_back("min_progress_m must be > 0");
  if (!(recovery_duration_s >= 0.0)) p.push_back("recovery_duration_s must be >= 0");
  if (!(recovery_backoff_fraction >= 0.0 && recovery_backoff_fraction <= 1.0))
    p.push_back("recovery_backoff_fraction must be in [0, 1]");
  if (max_recoveries < 0) p.push_back("max_recoveries must be >= 0");
  if (!(recovery_half_width_m >= 0.0 && recovery_half_width_m < 2.0))
    p.push_back("recovery_half_width_m must be in [0, 2)");
  if (narrow_penalty < 1 || narrow_penalty > kMaxPenalty)
    p.push_back("narrow_penalty must be in [1, " + std::to_string(kMaxPenalty) + "]");
  if (!(narrow_lookahead_m >= 0.0)) p.push_back("narrow_lookahead_m must be >= 0");
  if (!(yield_after_s > 0.0)) p.push_back("yield_after_s must be > 0");
  if (!(yield_radius_m >= 0.0)) p.push_back("yield_radius_m must be >= 0");
  if (!(yield_clearance_m >= 0.0)) p.push_back("yield_clearance_m must be >= 0");
  if (!(yield_search_m > 0.0 && yield_search_m <= 50.0)) p.push_back("yield_search_m must be in (0, 50]");
  if (!(yield_max_s >= 0.0)) p.push_back("yield_max_s must be >= 0");
  if (max_yields < 0) p.push_back("max_yields must be >= 0");
  if (!(yield_stall_s > 0.0)) p.push_back("yield_stall_s must be > 0");
  if (!(give_way_hold_s >= 0.0)) p.push_back("give_way_hold_s must be >= 0");
  if (!(departure_clearance_m >= 0.0)) p.push_back("departure_clearance_m must be >= 0");
  if (!(departure_max_wait_s >= 0.0)) p.push_back("departure_max_wait_s must be >= 0");
  for (const std::string& s : planner.Validate()) p.push_back("planner: " + s);
  for (const std::string& s : follower.Validate()) p.push_back("follower: " + s);
  for (const std::string& s : parking.Validate()) p.push_back(s);
  return p;
}

const char* ToString(NavigationStatus status) {
  switch (status) {
    case NavigationStatus::kIdle: return "idle";
    case NavigationStatus::kActive: return "active";
    case NavigationStatus::kRecovering: return "recovering";
    case NavigationStatus::kSucceeded: return "succeeded";
    case NavigationStatus::kAborted: return "aborted";
  }
  return "unknown";
}

Navigation::Navigation(const NavigationOptions& options)
    : options_(options), planner_(options.planner), follower_(options.follower) {}

Plan Navigation::start(const NavigationGoal& goal, const Costmap& costmap, const Pose2D& pose,
                       const std::vector<Eigen::Vector2d>& other_robots, double now_s) {
  Plan plan;
  if (!pose.isFinite() || (goal.yaw_rad && !std::isfinite(*goal.yaw_rad))) {
    plan.status = PlanStatus::kInvalidGoal;
    plan.reason = "goal or robot pose is not finite";
  } else {
    plan = planner_.plan(costmap, pose.translation(), goal.position, other_robots, plan_around_);
  }
  if (!plan.ok()) {
    cancel();
    return plan;
  }
  const bool replacing = active_;
  goal_ = goal;
  planned_goal_ = plan.goal;
  turn_on_the_spot_ = goal.yaw_rad.has_value() &&
                      (plan.goal - pose.translation()).norm() <= options_.follower.goal_tolerance_m;
  follower_.setPath(plan.points, goal.yaw_rad);
  followed_segment_ = 0;
  active_ = true;
  last_plan_s_ = now_s;
  best_remaining_m_ = plan.length_m;
  // A new goal does not make a stuck robot less stuck: one that replaces a goal followed until
  // now, where the robot has not moved min_progress_m since its last progress, keeps the progress
  // clock and the recovery, yield and wait counts. The exploration loop switches between nearby
  // cells of a frontier every few seconds; with a fresh count each time, five robots converged
  // on the last frontiers of the hospital demo waited for each other for 300 s, none of them
  // ever aborting (so never blacklisting) its target.
  const bool stalled = replacing && last_update_s_ && now_s - *last_update_s_ <= kReplacedWithinS &&
                       (pose.translation() - progress_position_).norm() < options_.min_progress_m;
  if (!stalled) {
    last_progress_s_ = now_s;
    progress_position_ = pose.translation();
    recoveries_ = 0;
    yields_ = 0;
    waits_ = 0;
    waited_for_.clear();
    yield_to_.clear();
    gave_right_of_way_ = false;
    joinRightOfWay();
  }
  recovery_start_s_.reset();
  yield_start_s_.reset();
  return plan;
}

bool Navigation::park(const Costmap& costmap, const Pose2D& pose, const std::vector<Eigen::Vector2d>& other_robots,
                      const std::vector<Eigen::Vector2d>& taken, double now_s) {
  if (costmap.geometry.size() == 0 || !pose.isFinite()) return false;
  const std::optional<Eigen::Vector2d> place = FindParkingPlace(
      costmap, planner_.carvedPenalty(costmap, pose.translation(), {}), pose.translation(), taken,
      options_.follower.goal_tolerance_m, options_.parking);
  if (!place) return false;
  NavigationGoal goal;
  goal.position = *place;
  return start(goal, costmap, pose, other_robots, now_s).ok();
}

void Navigation::cancel() {
  active_ = false;
  follower_.clear();
  recovery_start_s_.reset();
  yield_start_s_.reset();
  hold_since_s_.reset();
}

namespace {

// A teammate behind the robot closer than this (centre to centre: two robot lengths) stops the
// recovery's back-off and the operator's escape (stop mode).
constexpr double kBackOffClearanceM = 1.3;
// Positions of one teammate from two lists (its state's pose in both) are this close.
constexpr double kSameRobotM = 0.05;
// A yielding teammate that stayed this close to where it was is stuck: one askew in a door moved
// up to 0.4 m to and fro in 15 s trying to get out (navigator_door in CI), one on its way moves
// metres.
constexpr double kStillM = 0.5;

bool AnyWithin(const std::vector<Eigen::Vector2d>& robots, const Eigen::Vector2d& position, double radius) {
  for (const Eigen::Vector2d& robot : robots)
    if ((robot - position).squaredNorm() <= radius * radius) return true;
  return false;
}

bool TeammateBehind(const Pose2D& pose, const std::vector<Eigen::Vector2d>& robots) {
  const Eigen::Vector2d heading(std::cos(pose.theta), std::sin(pose.theta));
  for (const Eigen::Vector2d& robot : robots) {
    const Eigen::Vector2d to = robot - pose.translation();
    if (to.dot(heading) < 0.0 && to.norm() < kBackOffClearanceM) return true;
  }
  return false;
}

// Whether the ground a straight move of `distance_m` backwards (direction -1) or ahead (+1)
// would cover is known free in the map: the laser looks ahead only, so the costmap (the team's
// map) is all the robot knows of what is behind it. Checked along the centre line and the two
// sides of the body, over the move plus `extent_m` beyond the centre.
bool KnownFreeAlong(const Costmap& costmap, const Pose2D& pose, double direction, double distance_m,
                    double extent_m, double half_width_m) {
  const GridGeometry& g = costmap.geometry;
  const double step = 0.5 * g.resolution_m;
  for (double x = 0.0; x <= distance_m + extent_m; x += step)
    for (const double y : {-half_width_m, 0.0, half_width_m}) {
      const int cell = g.worldToIndex(pose * Eigen::Vector2d(direction * x, y));
      if (cell < 0 || !costmap.isFree(cell)) return false;
    }
  return true;
}

// How far the first half of a recovery backs off (or drives ahead).
double BackOffM(const NavigationOptions& o) {
  return o.recovery_backoff_fraction * o.follower.max_linear_velocity_mps * 0.5 * o.recovery_duration_s;
}

// A recovery's straight move is given up when it has not got the robot this far along it [m]
// in this long [s]: at the back-off speed (0.3 x 0.75 m/s, reached at 0.3 m/s^2) a Pioneer would
// be 0.25 m along, and slowed to a tenth near walls still 0.03 m.
constexpr double kRefusedAfterS = 1.5;
constexpr double kRefusedMoveM = 0.02;

// Straight back at the recovery speed (the caller checks canBackOff).
MotionCommand BackingOff(const NavigationOptions& o) {
  MotionCommand command;
  command.velocity = -o.recovery_backoff_fraction;
  return command;
}

constexpr const char* kYieldBackOffReason = "yielding to a teammate: backing off (the refuge is out of reach)";
constexpr const char* kYieldStraightOutReason =
    "yielding to a teammate: straight out of the narrow passage before turning";
constexpr const char* kYieldHoldReason = "yielding to a teammate: holding (it is in front, within yield_clearance_m)";

double DistanceToPolyline(const std::vector<Eigen::Vector2d>& line, const Eigen::Vector2d& p) {
  double best = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < line.size(); ++i) {
    const Eigen::Vector2d a = line[i], b = i + 1 < line.size() ? line[i + 1] : line[i];
    best = std::min(best, (a + SegmentFraction(a, b, p) * (b - a) - p).norm());
  }
  return best;
}

}  // namespace

bool Navigation::rightOfWayWithin(const Eigen::Vector2d& position, double radius) const {
  return AnyWithin(with_right_of_way_, position, radius);
}

void Navigation::followYieldTo(const std::vector<Eigen::Vector2d>& other_robots) {
  // States come at 4 Hz: a teammate moves a few centimetres from one to the next.
  constexpr double kFollowM = 0.5;
  std::vector<Eigen::Vector2d> followed;
  for (const Eigen::Vector2d& p : yield_to_) {
    const Eigen::Vector2d* nearest = nullptr;
    for (const Eigen::Vector2d& q : other_robots)
      if ((q - p).norm() <= kFollowM && (!nearest || (q - p).norm() < (*nearest - p).norm())) nearest = &q;
    if (nearest) followed.push_back(*nearest);
  }
  yield_to_ = std::move(followed);
  joinRightOfWay();
}

void Navigation::joinRightOfWay() {
  with_right_of_way_ = right_of_way_;
  with_right_of_way_.insert(with_right_of_way_.end(), yield_to_.begin(), yield_to_.end());
}

void StillnessTracker::update(int id, const Eigen::Vector2d& position, double stamp_s) {
  if (!position.allFinite() || !std::isfinite(stamp_s)) return;
  auto it = anchors_.find(id);
  if (it == anchors_.end()) {
    anchors_[id] = Anchor{position, stamp_s, stamp_s};
    return;
  }
  Anchor& a = it->second;
  if (stamp_s < a.last_s) return;
  a.last_s = stamp_s;
  if ((position - a.position).norm() > radius_m_) a = Anchor{position, stamp_s, stamp_s};
}

double StillnessTracker::stillFor(int id, double now_s) const {
  auto it = anchors_.find(id);
  return it == anchors_.end() ? 0.0 : std::max(0.0, now_s - it->second.since_s);
}

std::vector<int> DepartureOrder(const std::vector<Eigen::Vector2d>& starts, double radius_m) {
  const size_t n = starts.size();
  // In micrometres: equal spacings give equal crowding, whatever the rounding of the sums.
  std::vector<int64_t> crowding(n, 0);
  for (size_t i = 0; i < n; ++i) {
    double sum = 0.0;
    for (size_t j = 0; j < n; ++j)
      if (i != j) sum += std::max(0.0, radius_m - (starts[i] - starts[j]).norm());
    crowding[i] = std::llround(sum * 1e6);
  }
  std::vector<int> by_rank(n);
  for (size_t i = 0; i < n; ++i) by_rank[i] = static_cast<int>(i);
  std::stable_sort(by_rank.begin(), by_rank.end(), [&](int a, int b) {
    return crowding[static_cast<size_t>(a)] < crowding[static_cast<size_t>(b)];
  });
  std::vector<int> rank(n);
  for (size_t r = 0; r < n; ++r) rank[static_cast<size_t>(by_rank[r])] = static_cast<int>(r);
  return rank;
}

std::vector<Eigen::Vector2d> Navigation::wayAhead(const Pose2D& pose, double length_m) const {
  std::vector<Eigen::Vector2d> ahead = {pose.translation()};
  const std::vector<Eigen::Vector2d>& path = follower_.path();
  double travelled = 0.0;
  for (size_t i = followed_segment_; i < path.size() && travelled <= length_m; ++i) {
    if (i > followed_segment_) travelled += (path[i] - path[i - 1]).norm();
    ahead.push_back(path[i]);
  }
  return ahead;
}

bool Navigation::rightOfWayAhead(const Pose2D& pose) const { return teammateAhead(pose, with_right_of_way_); }

bool Navigation::holdWithin(bool wanted, double now_s) {
  if (!wanted) {
    // The encounter is over once no hold was wanted for give_way_hold_s: a replan or a teammate's
    // pose update drops the wish for a cycle or two, and a clock that restarted then would hold
    // for ever (hospital: a robot held, followed for a cycle and held again, 90-107 s).
    if (hold_since_s_ && now_s - hold_wanted_s_ > options_.give_way_hold_s) hold_since_s_.reset();
    return false;
  }
  hold_wanted_s_ = now_s;
  if (!hold_since_s_) hold_since_s_ = now_s;
  return now_s - *hold_since_s_ < options_.give_way_hold_s;
}

bool Navigation::rightOfWayInFront(const Pose2D& pose, double radius) const {
  const Eigen::Vector2d heading(std::cos(pose.theta), std::sin(pose.theta));
  for (const Eigen::Vector2d& robot : with_right_of_way_) {
    const Eigen::Vector2d to = robot - pose.translation();
    if (to.squaredNorm() <= radius * radius && to.dot(heading) > 0.0) return true;
  }
  return false;
}

bool Navigation::teammateAhead(const Pose2D& pose, const std::vector<Eigen::Vector2d>& robots) const {
  return teammateAhead(pose, robots, options_.yield_radius_m);
}

bool Navigation::teammateAhead(const Pose2D& pose, const std::vector<Eigen::Vector2d>& robots,
                               double radius) const {
  return !teammatesAhead(pose, robots, radius).empty();
}

std::vector<Eigen::Vector2d> Navigation::teammatesAhead(const Pose2D& pose, const std::vector<Eigen::Vector2d>& robots,
                                                        double radius) const {
  // The way ahead, `radius` of it (the heading where there is no path). A teammate counts
  // where its body is on that way (within team_clearance_radius_m, the reach of another robot's
  // footprint): teammates behind follow the same way, and one beside the way (at a door the
  // robot is about to take, a teammate waiting next to it) is not in its way.
  std::vector<Eigen::Vector2d> ahead = wayAhead(pose, radius);
  if (PathLength(ahead) < 1e-6)
    ahead.push_back(pose.translation() + radius * Eigen::Vector2d(std::cos(pose.theta), std::sin(pose.theta)));
  Eigen::Vector2d direction = ahead.back() - pose.translation();
  for (const Eigen::Vector2d& p : ahead)
    if ((p - pose.translation()).norm() >= 0.5) {
      direction = p - pose.translation();
      break;
    }
  if (direction.norm() < 1e-6) direction = Eigen::Vector2d(std::cos(pose.theta), std::sin(pose.theta));
  const double r2 = radius * radius;
  std::vector<Eigen::Vector2d> found;
  for (const Eigen::Vector2d& robot : robots) {
    const Eigen::Vector2d to = robot - pose.translation();
    if (to.squaredNorm() <= r2 && to.dot(direction) > 0.0 &&
        DistanceToPolyline(ahead, robot) <= options_.planner.team_clearance_radius_m)
      found.push_back(robot);
  }
  return found;
}

bool Navigation::rightOfWayOnTheWay() const {
  for (const Eigen::Vector2d& robot : with_right_of_way_)
    if (DistanceToPolyline(yield_ahead_, robot) <= options_.yield_radius_m) return true;
  return false;
}

void Navigation::startYield(double now_s, const Pose2D& pose, const Costmap& costmap,
                            const std::vector<Eigen::Vector2d>& other_robots) {
  yield_start_s_ = now_s;
  hold_since_s_.reset();
  // The way ahead: where the teammates with right of way come from, and what they must clear.
  yield_ahead_ = wayAhead(pose, options_.yield_search_m);
  findRefuge(now_s, pose, costmap, other_robots);
}

void Navigation::findRefuge(double now_s, const Pose2D& pose, const Costmap& costmap,
                            const std::vector<Eigen::Vector2d>& other_robots) {
  yield_progress_s_ = now_s;
  yield_best_remaining_m_ = std::numeric_limits<double>::infinity();
  yield_backoff_until_s_.reset();
  const GridGeometry& g = costmap.geometry;
  const int start = g.worldToIndex(pose.translation());
  const std::vector<Eigen::Vector2d>& ahead = yield_ahead_;
  follower_.clear();
  if (start < 0) return;
  // The ways of the teammates with right of way to their targets, as far as a refuge could be.
  std::vector<std::vector<Eigen::Vector2d>> their_ways;
  for (size_t i = 0; i < right_of_way_.size() && i < right_of_way_targets_.size(); ++i) {
    if (!right_of_way_targets_[i].allFinite()) continue;
    // Its way as if this robot were not there (it is about to leave it).
    const Plan way = planner_.plan(costmap, right_of_way_[i], right_of_way_targets_[i]);
    if (!way.ok()) continue;
    std::vector<Eigen::Vector2d> near;
    for (const Eigen::Vector2d& p : way.points) {
      near.push_back(p);
      if ((p - pose.translation()).norm() > 2.0 * options_.yield_search_m) break;
    }
    their_ways.push_back(std::move(near));
  }
  // One stuck in this robot's way (its target unknown here) comes this way once it is free: past
  // the robot, straight on (a refuge behind the robot on its line would be in the way again).
  for (const Eigen::Vector2d& robot : yield_to_) {
    const Eigen::Vector2d on = pose.translation() - robot;
    if (on.norm() < 1e-6) continue;
    their_ways.push_back({robot, pose.translation(), pose.translation() + options_.yield_search_m * on.normalized()});
  }
  const std::vector<uint16_t> penalty =
      planner_.carvedPenalty(costmap, pose.translation(), other_robots, plan_around_);
  WavefrontOptions wave_options;
  // Penalties at most triple a step near walls: the search reaches about yield_search_m.
  wave_options.max_cost = static_cast<uint32_t>(3.0 * options_.yield_search_m / g.resolution_m * kStraightStep);
  const WavefrontResult wave = ComputeWavefront(g, penalty, {{start, 0, 0}}, wave_options);
  // The nearest (by travel) cell at least yield_clearance_m off the way ahead and off the ways of
  // the teammates with right of way; where there is none (a corridor), being off them by up to
  // that much is worth twice the driving.
  constexpr double kOffPathWeight = 2.0;
  const double wanted_off = options_.yield_clearance_m;
  int best_cell = -1;
  double best_score = std::numeric_limits<double>::infinity();
  for (const int cell : wave.order) {
    if (penalty[static_cast<size_t>(cell)] >= options_.narrow_penalty) continue;
    const Eigen::Vector2d p = g.indexToWorld(cell);
    if ((p - pose.translation()).norm() > options_.yield_search_m ||
        rightOfWayWithin(p, options_.yield_clearance_m))
      continue;
    double off = std::min(wanted_off, DistanceToPolyline(ahead, p));
    for (const std::vector<Eigen::Vector2d>& way : their_ways) off = std::min(off, DistanceToPolyline(way, p));
    const double travel_m = wave.cost[static_cast<size_t>(cell)] * g.resolution_m / kStraightStep;
    const double score = travel_m + (off < wanted_off ? 1e3 + kOffPathWeight * (wanted_off - off) : 0.0);
    if (score < best_score) {
      best_score = score;
      best_cell = cell;
    }
  }
  if (best_cell < 0) return;
  std::vector<Eigen::Vector2d> refuge;
  for (const int cell : ExtractPath(wave, best_cell)) refuge.push_back(g.indexToWorld(cell));
  follower_.setPath(refuge, std::nullopt);
  followed_segment_ = 0;
}

bool Navigation::canBackOff(const Costmap& costmap, const Pose2D& pose,
                            const std::vector<Eigen::Vector2d>& other_robots) const {
  return !TeammateBehind(pose, other_robots) &&
         KnownFreeAlong(costmap, pose, -1.0, BackOffM(options_), options_.planner.robot_clearance_radius_m,
                        options_.recovery_half_width_m);
}

bool Navigation::canDriveAhead(const Costmap& costmap, const Pose2D& pose) const {
  return KnownFreeAlong(costmap, pose, 1.0, BackOffM(options_), options_.planner.robot_clearance_radius_m,
                        options_.recovery_half_width_m);
}

bool Navigation::yieldStep(double now_s, const Pose2D& pose, const Costmap& costmap,
                           const std::vector<Eigen::Vector2d>& other_robots, NavigationStep* step) {
  if (!rightOfWayOnTheWay() || now_s - *yield_start_s_ >= options_.yield_max_s) return false;
  step->status = NavigationStatus::kRecovering;
  step->reason = "yielding to a teammate";
  if (yield_backoff_until_s_) {
    if (now_s < *yield_backoff_until_s_ && canBackOff(costmap, pose, other_robots)) {
      step->command = BackingOff(options_);
      step->reason = kYieldBackOffReason;
      return true;
    }
    findRefuge(now_s, pose, costmap, other_robots);
    step->path_changed = true;
  }
  bool at_refuge = false;
  if (follower_.hasPath()) {
    const FollowerOutput out = follower_.update(pose, narrowAhead(costmap, pose));
    followed_segment_ = out.segment;
    step->carrot = out.carrot;
    at_refuge = out.reached;
    if (!out.reached) step->command = out.command;
    // Between the jambs of a door a rectangular body cannot turn on the spot (as for the
    // recovery below): it drives straight out first, away from the teammates it gives way to,
    // and turns towards the refuge where there is room (navigator_door: a yielding robot askew in
    // the door turned on the spot towards its refuge, wedged, and held the door for 90 s).
    if (!out.reached && step->command.velocity == 0.0 && step->command.turn != 0.0 &&
        narrowAt(costmap, pose.translation())) {
      const bool back = rightOfWayInFront(pose, options_.yield_radius_m);
      if (back ? canBackOff(costmap, pose, other_robots) : canDriveAhead(costmap, pose)) {
        step->command = MotionCommand();
        step->command.velocity = (back ? -1.0 : 1.0) * options_.recovery_backoff_fraction;
        step->reason = kYieldStraightOutReason;
        yield_progress_s_ = now_s;  // getting out of the door is progress: no stall back-off into it
      }
    }
    // A robot that gives way never drives at a teammate it gives way to: the way to its refuge
    // may cross that one's way, and two robots that each dodge the other with 0.3 m/s^2 of
    // braking touch (navigator_door: a yielding robot drove nose first into the side of the
    // one coming out of the door, 0.75 m apart). It turns on the spot instead, and if that gets
    // it no closer to the refuge, the stall below backs it off.
    if (holdWithin(step->command.velocity > 0.0 && rightOfWayInFront(pose, options_.yield_clearance_m), now_s)) {
      step->command.velocity = 0.0;
      step->reason = kYieldHoldReason;
    }
    if (out.remaining_m < yield_best_remaining_m_ - options_.min_progress_m) {
      yield_best_remaining_m_ = out.remaining_m;
      yield_progress_s_ = now_s;
    }
  }
  if (at_refuge || now_s - yield_progress_s_ <= options_.yield_stall_s) return true;
  // Stalled on the way to the refuge, or no refuge: standing in the way helps nobody. Where it
  // cannot back off, a refuge from here again (the teammates have moved meanwhile).
  step->path_changed = true;
  if (!canBackOff(costmap, pose, other_robots)) {
    findRefuge(now_s, pose, costmap, other_robots);
    return true;
  }
  yield_backoff_until_s_ = now_s + 0.5 * options_.recovery_duration_s;
  follower_.clear();  // out of reach from here: looked for again after the back-off
  step->command = BackingOff(options_);
  step->reason = kYieldBackOffReason;
  return true;
}

NavigationStep Navigation::abort(const std::string& reason) {
  cancel();
  NavigationStep step;
  step.status = NavigationStatus::kAborted;
  step.reason = reason;
  return step;
}

bool Navigation::pathBlockedAhead(const Costmap& costmap, const Pose2D& pose,
                                  const std::vector<Eigen::Vector2d>& other_robots) const {
  const std::vector<Eigen::Vector2d>& path = follower_.path();
  const double r2 = options_.planner.robot_clearance_radius_m * options_.planner.robot_clearance_radius_m;
  double travelled = 0.0;
  for (size_t i = followed_segment_; i < path.size(); ++i) {
    if (i > followed_segment_) travelled += (path[i] - path[i - 1]).norm();
    if (travelled > options_.blocked_check_distance_m) break;
    const int cell = costmap.geometry.worldToIndex(path[i]);
    if (cell < 0) return true;
    if (costmap.isPassable(cell)) continue;
    // Blocked cells next to a robot are carved by the planner: not a blockage.
    bool near_robot = (path[i] - pose.translation()).squaredNorm() <= r2;
    const double t2 = options_.planner.team_clearance_radius_m * options_.planner.team_clearance_radius_m;
    for (const Eigen::Vector2d& robot : other_robots)
      near_robot |= !costmap.isUnknown(cell) && (path[i] - robot).squaredNorm() <= t2;
    if (!near_robot) return true;
  }
  return false;
}

bool Navigation::narrowAt(const Costmap& costmap, const Eigen::Vector2d& p) const {
  const int cell = costmap.geometry.worldToIndex(p);
  // Blocked (inflated) cells count too: the robot is squeezing by.
  return cell >= 0 && costmap.penalty[static_cast<size_t>(cell)] >= options_.narrow_penalty;
}

bool Navigation::narrowAhead(const Costmap& costmap, const Pose2D& pose) const {
  if (narrowAt(costmap, pose.translation())) return true;
  const std::vector<Eigen::Vector2d>& path = follower_.path();
  double travelled = 0.0;
  for (size_t i = followed_segment_; i < path.size(); ++i) {
    if (i > followed_segment_) travelled += (path[i] - path[i - 1]).norm();
    if (travelled > options_.narrow_lookahead_m) break;
    if (narrowAt(costmap, path[i])) return true;
  }
  return false;
}

NavigationStep Navigation::update(double now_s, const Pose2D& pose, const Costmap& costmap,
                                  bool costmap_changed, const std::vector<Eigen::Vector2d>& other_robots) {
  NavigationStep step;
  if (!active_) return step;
  if (!pose.isFinite()) return abort("robot pose is not finite");
  last_update_s_ = now_s;
  if (!yield_to_.empty()) followYieldTo(other_robots);

  if (departure_pending_ && !turn_on_the_spot_) {  // turning on the spot is not leaving
    if (!departure_since_s_) departure_since_s_ = now_s;
    if (now_s - *departure_since_s_ < options_.departure_max_wait_s &&
        AnyWithin(depart_first_, pose.translation(), options_.departure_clearance_m)) {
      step.status = NavigationStatus::kActive;
      step.command.stop_at_obstacles = true;  // zero motion, and no escape manoeuvre
      std::ostringstream why;
      why << "leaving in turn: a teammate that leaves first is within " << options_.departure_clearance_m << " m";
      step.reason = why.str();
      last_progress_s_ = now_s;
      last_plan_s_ = -std::numeric_limits<double>::infinity();  // plan afresh on leaving
      return step;
    }
    departure_pending_ = false;
  }

  if (yield_start_s_) {
    if (yieldStep(now_s, pose, costmap, other_robots, &step)) return step;
    // The way is clear (or the wait is over, or the yield stalled): back to the goal. A yield
    // that worked (the teammates passed) does not count against max_yields, which is there for
    // teammates that do not clear the way (navigator_door: a robot that had yielded three times
    // to teammates that passed met the next one face to face in the door, could not yield, and
    // both waited for each other until a recovery, 70 s).
    if (!rightOfWayOnTheWay()) --yields_;
    step = NavigationStep();
    yield_start_s_.reset();
    yield_backoff_until_s_.reset();
    hold_since_s_.reset();
    follower_.clear();
    last_plan_s_ = -std::numeric_limits<double>::infinity();
    last_progress_s_ = now_s;
    best_remaining_m_ = std::numeric_limits<double>::infinity();
  }

  const bool recovering = recovery_start_s_.has_value();
  const bool recovery_over = recovering && now_s - *recovery_start_s_ >= options_.recovery_duration_s;
  const bool blocked = costmap_changed && pathBlockedAhead(costmap, pose, other_robots);
  if ((!recovering && (blocked || now_s - last_plan_s_ >= options_.replan_period_s)) || recovery_over) {
    const Plan plan = planner_.plan(costmap, pose.translation(), goal_.position, other_robots, plan_around_);
    last_plan_s_ = now_s;
    if (plan.ok()) {
      planned_goal_ = plan.goal;
      follower_.setPath(plan.points, goal_.yaw_rad);
      followed_segment_ = 0;
      step.path_changed = true;
      if (plan.length_m > best_remaining_m_ || !std::isfinite(best_remaining_m_)) best_remaining_m_ = plan.length_m;
    } else if (blocked || follower_.path().empty()) {
      return abort(std::string(ToString(plan.status)) + ": " + plan.reason);
    } else {
      step.reason = "replanning failed, keeping the previous path: " + plan.reason;
    }
    if (recovery_over) {
      recovery_start_s_.reset();
      last_progress_s_ = now_s;
      best_remaining_m_ = plan.ok() ? plan.length_m : best_remaining_m_;
    }
  }

  const FollowerOutput out = follower_.update(pose, narrowAhead(costmap, pose));
  followed_segment_ = out.segment;
  step.carrot = out.carrot;
  if (out.reached && !recovery_start_s_) {
    cancel();
    step.status = NavigationStatus::kSucceeded;
    return step;
  }
  if (recovery_start_s_) {
    step.status = NavigationStatus::kRecovering;
    const double elapsed = now_s - *recovery_start_s_;
    // The laser does not see behind the robot: never back off into a teammate there, nor over
    // ground the map does not know as free.
    // Between the jambs of a door (its own cell narrow) a rectangular body cannot turn: turning
    // there towards the path wedges it askew, and askew it can move neither back nor ahead
    // (hospital runs: robots sat in a door for 400-740 s). The recovery drives straight on out
    // of the narrow part, for its whole length if need be, and turns only where there is room.
    const bool straight = elapsed < 0.5 * options_.recovery_duration_s || narrowAt(costmap, pose.translation());
    // The operator does not carry out a move its laser shows would touch (a wall corner the map
    // puts a cell off, the body askew beside a wall): repeating it gets nowhere (hospital runs:
    // a robot 0.4 m from a corridor wall was told to back off for 800 s and never moved). A
    // straight move that has not got the robot kRefusedMoveM along it in kRefusedAfterS is
    // given up for the rest of the recovery.
    if (recovery_direction_ != 0 && now_s - recovery_direction_since_s_ >= kRefusedAfterS &&
        recovery_direction_ * (pose.translation() - recovery_direction_from_)
                                      .dot(Eigen::Vector2d(std::cos(pose.theta), std::sin(pose.theta))) <
            kRefusedMoveM) {
      (recovery_direction_ < 0 ? recovery_back_refused_ : recovery_ahead_refused_) = true;
      recovery_direction_ = 0;
    }
    int direction = 0;
    if (straight && !recovery_back_refused_ && canBackOff(costmap, pose, other_robots)) {
      step.command = BackingOff(options_);
      step.reason = "recovery: backing off";
      direction = -1;
    } else if (straight && !recovery_ahead_refused_ && canDriveAhead(costmap, pose)) {
      // Cannot back off (a wall, a teammate or unseen ground behind): out ahead instead, where
      // the laser sees. A robot in a door that cannot turn between the jambs gets out of it
      // before it turns (hospital runs: one sat in a door from 67 s to 900 s, turning only).
      step.command.velocity = options_.recovery_backoff_fraction;
      step.reason = "recovery: driving ahead";
      direction = 1;
    } else {
      step.command.turn = out.command.turn;
      step.reason = "recovery: turning towards the path";
    }
    if (direction != recovery_direction_) {
      recovery_direction_ = direction;
      recovery_direction_since_s_ = now_s;
      recovery_direction_from_ = pose.translation();
    }
    return step;
  }

  // Teammates (without right of way) yielding, but in the way all through the last wait.
  std::vector<Eigen::Vector2d> stuck_ahead;
  if (!gave_right_of_way_ && !waited_for_.empty() && now_s - last_progress_s_ > options_.progress_timeout_s)
    for (const Eigen::Vector2d& robot : teammatesAhead(pose, other_robots, options_.yield_radius_m))
      if (AnyWithin(waited_for_, robot, kStillM) && AnyWithin(yielding_teammates_, robot, kSameRobotM))
        stuck_ahead.push_back(robot);
  if (out.remaining_m < best_remaining_m_ - options_.min_progress_m) {
    best_remaining_m_ = out.remaining_m;
    last_progress_s_ = now_s;
    progress_position_ = pose.translation();
    // Not for a shorter plan alone: a replan around the stuck one and back shortens the path
    // without a move (navigator_door in CI: the swap never came).
    if ((pose.translation() - waited_at_).norm() > options_.min_progress_m) waited_for_.clear();
  } else if (now_s - last_progress_s_ > options_.yield_after_s && yields_ < options_.max_yields &&
             rightOfWayAhead(pose)) {
    ++yields_;
    startYield(now_s, pose, costmap, other_robots);
    step.path_changed = true;  // the way to the refuge
    step.status = NavigationStatus::kRecovering;
    step.reason = "yielding to a teammate";
    return step;
  } else if (!stuck_ahead.empty() && !rightOfWayAhead(pose)) {
    // Stuck in this robot's way, yielding to it (navigator_door in CI: one askew in the door
    // could neither turn nor back out; this one waited 0.8 m in front of it until both aborted):
    // this robot gets out of its way instead.
    gave_right_of_way_ = true;
    yield_to_ = std::move(stuck_ahead);
    joinRightOfWay();
    ++yields_;
    startYield(now_s, pose, costmap, other_robots);
    step.path_changed = true;
    step.status = NavigationStatus::kRecovering;
    step.reason = "yielding to a teammate stuck in the way (it yields to this robot)";
    return step;
  } else if (now_s - last_progress_s_ > options_.progress_timeout_s && waits_ < options_.max_yields &&
             teammateAhead(pose, other_robots) && !rightOfWayAhead(pose)) {
    // Queued behind a teammate (or one that has to give way is still clearing it): waiting is
    // progress of the team; the clock restarts, max_yields times per goal. Not for a teammate
    // with right of way (this robot has yielded max_yields times): that one waits for this one
    // to clear the way, so the recovery backs off (navigator_door: two robots face to face in
    // the door waited for each other three times 15 s).
    ++waits_;
    last_progress_s_ = now_s;
    waited_for_ = teammatesAhead(pose, other_robots, options_.yield_radius_m);
    waited_at_ = pose.translation();
    step.reason = "waiting for a teammate ahead";
  } else if (now_s - last_progress_s_ > options_.progress_timeout_s) {
    std::ostringstream why;
    why << "no progress for " << options_.progress_timeout_s << " s";
    if (recoveries_ >= options_.max_recoveries) {
      why << " after " << recoveries_ << " recoveries";
      return abort(why.str());
    }
    ++recoveries_;
    recovery_start_s_ = now_s;
    recovery_direction_ = 0;
    recovery_back_refused_ = recovery_ahead_refused_ = false;
    step.status = NavigationStatus::kRecovering;
    step.reason = why.str() + ": recovery " + std::to_string(recoveries_) + " of " +
                  std::to_string(options_.max_recoveries);
    return step;
  }
  step.status = NavigationStatus::kActive;
  step.command = out.command;
  // A teammate that gives way to this robot needs room to turn out of its way: this robot does not
  // drive closer than two robot lengths to it along its way (navigator_door: the robot with right
  // of way drove up to 0.7 m of the one yielding in the door, which then could neither turn nor
  // leave, and both stood until their goals aborted). Not to those that will not move for it
  // (plan_around_: right of way, still at the start, stationary): holding would wait for
  // nothing. Holding is no progress: the queue's wait, then the recovery (which backs off),
  // follow as before.
  std::vector<Eigen::Vector2d> giving_way;
  if (step.command.velocity > 0.0)
    for (const Eigen::Vector2d& robot : other_robots)
      if (!AnyWithin(plan_around_, robot, kSameRobotM)) giving_way.push_back(robot);
  if (holdWithin(!giving_way.empty() && teammateAhead(pose, giving_way, kBackOffClearanceM), now_s)) {
    step.command.velocity = 0.0;
    step.reason = "holding: a teammate that gives way to this robot is ahead, within two robot lengths";
  }
  // With a teammate right behind, the operator must not run its escape manoeuvre (it backs off
  // blind): stop mode has none.
  if (TeammateBehind(pose, other_robots)) step.command.stop_at_obstacles = true;
  return step;
}

}  // namespace coop_explore
