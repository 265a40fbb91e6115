// The navigator node (one per robot, namespace robot_<id>): map -> costmap, goal handling
// (move_base action, move_base_simple/goal, explore action), path following through `cmd`,
// `state` for the team. Thin adapter around coop_explore::Navigation, CostmapBuilder and the
// strategies' ExplorationLoop.
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <actionlib/server/simple_action_server.h>
#include <geometry_msgs/PoseStamped.h>
#include <move_base_msgs/MoveBaseAction.h>
#include <pluginlib/class_loader.hpp>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>
#include <std_srvs/SetBool.h>
#include <std_srvs/Trigger.h>
#include <tf2_geometry_msgs/tf2_geometry_msgs.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include "conversions.h"
#include "coop_explore/ExploreAction.h"
#include "coop_explore/common/ros/clock_timer.h"
#include "coop_explore/common/ros/node_runner.h"
#include "coop_explore/common/ros/sim_progress.h"
#include "coop_explore/common/pose2d.h"
#include "coop_explore/navigator/costmap_builder.h"
#include "coop_explore/navigator/navigation.h"
#include "coop_explore/navigator/navigator_options.h"
#include "coop_explore/navigator/strategies/exploration_loop.h"
#include "topics.h"

namespace coop_explore {
namespace nav {
namespace {

constexpr double kWarnPeriodS = 5.0;
// How often a robot with nothing to do checks whether it stands in its teammates' way.
constexpr double kParkingCheckS = 5.0;
using MoveBaseServer = actionlib::SimpleActionServer<move_base_msgs::MoveBaseAction>;
using ExploreServer = actionlib::SimpleActionServer<coop_explore::ExploreAction>;

// Reads one parameter of the visited list from the private namespace, keeping the default when
// absent; records the names so unknown ones can be reported.
struct RosParamReader {
  const ros::NodeHandle& pnh;
  std::set<std::string>* names;
  std::vector<std::string>* errors;
  template <typename T>
  void operator()(const char* name, T& field) {
    names->insert(name);
    if (!pnh.hasParam(name)) return;
    if (!pnh.getParam(name, field)) errors->push_back(std::string(name) + " has the wrong type");
  }
};

struct Config {
  int robot_id = 0;
  NavigatorOptions node;
  ExplorationLoopOptions loop;
  StrategyOptions strategy;
  std::vector<Eigen::Vector2d> robot_starts;  // map frame, from `starts`
  std::vector<int> departure_rank;            // per robot id, DepartureOrder of robot_starts
};

// All parameters, validated; nullopt (after logging every problem) if the node must not start.
std::optional<Config> LoadConfig(const ros::NodeHandle& pnh) {
  Config c;
  std::set<std::string> names{"robot_id", "strategy", "starts"};
  std::vector<std::string> errors;
  if (!pnh.getParam("robot_id", c.robot_id) || c.robot_id < 0)
    errors.push_back("robot_id (int >= 0) is required");
  pnh.param<std::string>("strategy", c.node.strategy, c.node.strategy);
  std::string starts;
  if (pnh.getParam("starts", starts) && !starts.empty()) {
    std::string error;
    const std::optional<std::vector<Pose2D>> poses = ParseStartPoses(starts, &error);
    if (!poses)
      errors.push_back("starts: " + error);
    else
      for (const Pose2D& pose : *poses) c.robot_starts.push_back(pose.translation());
  }
  VisitParameters(c.node, RosParamReader{pnh, &names, &errors});
  VisitParameters(c.loop, RosParamReader{pnh, &names, &errors});
  VisitParameters(c.strategy, RosParamReader{pnh, &names, &errors});
  c.loop.robot_id = c.robot_id;
  c.departure_rank = DepartureOrder(c.robot_starts, c.node.navigation.departure_clearance_m);
  c.loop.robot_body_radius_m = c.node.teammate_body_radius_m;
  if (c.node.base_frame.empty()) c.node.base_frame = "robot_" + std::to_string(c.robot_id) + "/base_link";
  for (const std::string& s : c.node.Validate()) errors.push_back(s);
  for (const std::string& s : c.loop.Validate()) errors.push_back("exploration: " + s);
  for (const std::string& s : c.strategy.Validate()) errors.push_back("strategy options: " + s);
  std::vector<std::string> all;
  pnh.getParamNames(all);
  const std::string prefix = pnh.getNamespace() + "/";
  for (const std::string& full : all) {
    if (full.rfind(prefix, 0) != 0) continue;
    const std::string name = full.substr(prefix.size());
    if (name.find('/') == std::string::npos && !names.count(name))
      ROS_WARN("navigator %d: parameter ~%s is not used by the navigator", c.robot_id, name.c_str());
  }
  if (!errors.empty()) {
    for (const std::string& e : errors) ROS_FATAL("navigator %d: bad parameter: %s", c.robot_id, e.c_str());
    return std::nullopt;
  }
  return c;
}

class NavigatorNode {
 public:
  NavigatorNode(ros::NodeHandle nh, ros::NodeHandle pnh, const Config& config)
      : nh_(nh),
        pnh_(pnh),
        config_(config),
        options_(config.node),
        costmap_builder_(config.node.costmap),
        navigation_(config.node.navigation),
        // On the node's own queue, no thread of its own (nothing here waits for tf), as the
        // operator's: a team in one process saves a thread wakeup per tf message.
        tf_listener_(tf_buffer_, nh_, /*spin_thread=*/false),
        move_base_server_(nh_, topics::kMoveBase, false),
        explore_server_(nh_, topics::kExplore, false),
        progress_(nh_, pnh_.getNamespace()) {
    cmd_pub_ = nh_.advertise<coop_explore::Command>(topics::kCommand, 1);
    plan_pub_ = nh_.advertise<nav_msgs::Path>(topics::kPlan, 1, /*latch=*/true);
    state_pub_ = nh_.advertise<coop_explore::RobotState>(topics::kState, 5);
    frontier_pub_ = nh_.advertise<visualization_msgs::MarkerArray>(topics::kFrontiers, 1, true);
    marker_pub_ = nh_.advertise<visualization_msgs::MarkerArray>(topics::kMarkers, 1, true);
    // No Nagle delay (up to 40 ms wall per small message, sim time in lockstep).
    const ros::TransportHints hints = ros::TransportHints().tcpNoDelay();
    map_sub_ = nh_.subscribe(topics::kMap, 2, &NavigatorNode::OnMap, this, hints);
    team_sub_ = nh_.subscribe(topics::kTeamStates, 50, &NavigatorNode::OnTeamState, this, hints);
    simple_goal_sub_ = nh_.subscribe(topics::kSimpleGoal, 1, &NavigatorNode::OnSimpleGoal, this);
    stop_srv_ = pnh_.advertiseService(topics::kStop, &NavigatorNode::OnStop, this);
    pause_srv_ = pnh_.advertiseService(topics::kPause, &NavigatorNode::OnPause, this);
    move_base_server_.registerGoalCallback([this] { OnMoveBaseGoal(); });
    move_base_server_.registerPreemptCallback([this] { OnMoveBasePreempt(); });
    explore_server_.registerGoalCallback([this] { OnExploreGoal(); });
    explore_server_.registerPreemptCallback([this] { OnExplorePreempt(); });
    move_base_server_.start();
    explore_server_.start();
    // ClockTimers: ros::Timer polls every 1 ms of wall time under sim time.
    control_timer_.emplace(nh_, ros::Duration(1.0 / options_.control_rate_hz),
                           [this](const ros::TimerEvent& e) { OnControl(e); });
    state_timer_.emplace(nh_, ros::Duration(1.0 / options_.state_rate_hz),
                         [this](const ros::TimerEvent& e) { OnStateTimer(e); });
    if (options_.explore_on_start) {
      std::string reason;
      if (!StartExploring(options_.strategy, 0.0, &reason))
        ROS_ERROR("navigator %d: cannot start exploring: %s", config_.robot_id, reason.c_str());
    }
    ROS_INFO("navigator %d: frames %s -> %s, strategy %s", config_.robot_id,
             options_.map_frame.c_str(), options_.base_frame.c_str(), options_.strategy.c_str());
  }

 private:
  enum class Mode { kIdle, kNavigating, kExploring };
  enum class GoalSource { kNone, kAction, kTopic };

  // ---- inputs ----
  void OnMap(const nav_msgs::OccupancyGrid::ConstPtr& msg) {
    if (!msg->header.frame_id.empty() && msg->header.frame_id != options_.map_frame) {
      ROS_WARN_THROTTLE(kWarnPeriodS, "navigator %d: dropped a map in frame '%s' (expected '%s')", config_.robot_id,
                        msg->header.frame_id.c_str(), options_.map_frame.c_str());
      return;
    }
    std::string reason;
    const std::optional<OccupancyGrid> grid = FromOccupancyGridMsg(*msg, &reason);
    if (!grid) {
      ROS_WARN_THROTTLE(kWarnPeriodS, "navigator %d: dropped a map: %s", config_.robot_id, reason.c_str());
      return;
    }
    // Robots' bodies seen by the teammates' lasers (at the starts, where they are now; this
    // robot's own too) are no walls.
    OccupancyGrid cleaned = *grid;
    if (options_.teammate_body_radius_m > 0.0) {
      std::vector<Eigen::Vector2d> bodies = config_.robot_starts;
      for (const Eigen::Vector2d& p : OtherRobots(ros::Time::now().toSec())) bodies.push_back(p);
      ros::Time stamp;
      if (const std::optional<Pose2D> pose = LookupPose(&stamp)) bodies.push_back(pose->translation());
      ClearRobotBodies(bodies, options_.teammate_body_radius_m, options_.costmap.occupied_threshold, &cleaned);
      MarkRobotBodies(ParkedTeammates(ros::Time::now().toSec()), options_.teammate_body_radius_m,
                      &cleaned);
    }
    CostmapBuilder::UpdateStats stats;
    costmap_builder_.update(cleaned, &stats);
    costmap_changed_ = costmap_changed_ || stats.changed_cells > 0;
    if (!map_received_)
      ROS_INFO("navigator %d: first map: %dx%d cells of %.3f m", config_.robot_id, grid->geometry.width,
               grid->geometry.height, grid->geometry.resolution_m);
    map_received_ = true;
    ROS_DEBUG("navigator %d: costmap %dx%d, %d cells changed, %d tiles, full %d", config_.robot_id, grid->geometry.width,
              grid->geometry.height, stats.changed_cells, stats.recomputed_tiles, stats.full_rebuild);
  }

  void OnTeamState(const coop_explore::RobotState::ConstPtr& msg) {
    if (static_cast<int>(msg->robot_id) == config_.robot_id) return;
    std::string reason;
    const std::optional<TeamMemberState> state = FromRobotStateMsg(*msg, &reason);
    if (!state) {
      ROS_WARN_THROTTLE(kWarnPeriodS, "navigator %d: dropped a team state: %s", config_.robot_id, reason.c_str());
      return;
    }
    auto it = team_.find(state->robot_id);
    if (it == team_.end() || it->second.stamp_s <= state->stamp_s) team_[state->robot_id] = *state;
    stillness_.update(state->robot_id, state->pose.translation(), state->stamp_s);
  }

  std::vector<TeamMemberState> TeamList() const {
    std::vector<TeamMemberState> list;
    for (const auto& entry : team_) list.push_back(entry.second);
    return list;
  }

  // A teammate that is done (FINISHED, FAILED) stays where it is: an obstacle, not traffic.
  static bool Parked(const TeamMemberState& s) {
    return s.status == robot_status::kFinished || s.status == robot_status::kFailed;
  }

  // Positions of the other robots on the move heard from recently (carved out of the costmap
  // and avoided when planning).
  std::vector<Eigen::Vector2d> OtherRobots(double now_s) const {
    return TeammatePositions(now_s, [](int, const TeamMemberState& s) { return !Parked(s); });
  }

  // What the navigation needs to know of the team, in one pass over the teammates heard from
  // recently and on the move, where one not heard from yet counts at its start pose (at start-up
  // the states arrive after the first goals): the ones that go before it, i.e. leave the start
  // before it (DepartureOrder of the starts; without starts, the lower ids) and have right of
  // way unless they waive it, with their targets; the ones its plans go around (right of
  // way, still at their starts, or standing still for stationary_teammate_s: none of them gets
  // out of its way); the ones yielding.
  //
  // One order for leaving and for right of way: with right of way by id, robot 0 packed at the
  // back of the start group (the hospital's 2 x 2 + 1 block in a 2 m corridor) had the others,
  // ahead of it and holding for each other, yield to it with nowhere to go.
  void SetTeamForNavigation(double now_s) {
    std::vector<Eigen::Vector2d> robots, targets, plan_around, depart_first, yielding;
    constexpr double kAtStartM = 0.3;
    const std::vector<int>& rank = config_.departure_rank;
    const size_t self = static_cast<size_t>(config_.robot_id);
    const auto goes_first = [&](int id) {
      if (self < rank.size() && id >= 0 && static_cast<size_t>(id) < rank.size())
        return rank[static_cast<size_t>(id)] < rank[self];
      return id < config_.robot_id;
    };
    const auto at_start = [&](int id, const Eigen::Vector2d& p) {
      return id >= 0 && static_cast<size_t>(id) < config_.robot_starts.size() &&
             (p - config_.robot_starts[static_cast<size_t>(id)]).norm() <= kAtStartM;
    };
    for (const auto& [id, state] : team_) {
      if (Parked(state) || std::abs(now_s - state.stamp_s) > options_.team_state_timeout_s) continue;
      const Eigen::Vector2d p = state.pose.translation();
      const bool first = goes_first(id);
      // One that yields to a teammate stuck in its way waives its right of way meanwhile: the
      // stuck one, yielding to it until then, goes.
      if (first && !state.waives_right_of_way) {
        robots.push_back(p);
        targets.push_back(state.has_target ? state.target : Eigen::Vector2d::Constant(std::nan("")));
      }
      if (first) depart_first.push_back(p);
      if (state.yielding) yielding.push_back(p);
      const bool stationary = options_.stationary_teammate_s > 0.0 &&
                              stillness_.stillFor(id, now_s) >= options_.stationary_teammate_s;
      if (first || at_start(id, p) || stationary) plan_around.push_back(p);
    }
    for (int id = 0; id < static_cast<int>(config_.robot_starts.size()); ++id) {
      if (id == config_.robot_id || team_.count(id)) continue;
      const Eigen::Vector2d& start = config_.robot_starts[static_cast<size_t>(id)];
      plan_around.push_back(start);
      if (goes_first(id)) depart_first.push_back(start);
    }
    navigation_.setRightOfWay(std::move(robots), std::move(targets));
    navigation_.setYieldingTeammates(std::move(yielding));
    navigation_.setPlanAround(std::move(plan_around));
    navigation_.setDepartFirst(std::move(depart_first));
  }

  // Positions of the parked teammates (a parked robot keeps publishing its state).
  std::vector<Eigen::Vector2d> ParkedTeammates(double now_s) const {
    return TeammatePositions(now_s, [](int, const TeamMemberState& s) { return Parked(s); });
  }

  // Positions of the teammates heard from within team_state_timeout_s that `keep(id, state)`.
  template <typename Keep>
  std::vector<Eigen::Vector2d> TeammatePositions(double now_s, Keep keep) const {
    std::vector<Eigen::Vector2d> robots;
    for (const auto& [id, state] : team_)
      if (std::abs(now_s - state.stamp_s) <= options_.team_state_timeout_s && keep(id, state))
        robots.push_back(state.pose.translation());
    return robots;
  }

  // The robot pose in the map frame from tf, nullopt (with a throttled warning) if unavailable.
  std::optional<Pose2D> LookupPose(ros::Time* stamp) {
    try {
      const geometry_msgs::TransformStamped t =
          tf_buffer_.lookupTransform(options_.map_frame, options_.base_frame, ros::Time(0));
      const double age = (ros::Time::now() - t.header.stamp).toSec();
      if (age > options_.pose_timeout_s && !t.header.stamp.isZero()) {
        ROS_WARN_THROTTLE(kWarnPeriodS, "navigator %d: pose %s -> %s is %.2f s old", config_.robot_id, options_.map_frame.c_str(),
                          options_.base_frame.c_str(), age);
        return std::nullopt;
      }
      *stamp = t.header.stamp;
      geometry_msgs::Pose p;
      p.position.x = t.transform.translation.x;
      p.position.y = t.transform.translation.y;
      p.orientation = t.transform.rotation;
      const Pose2D pose = PoseFromMsg(p);
      if (!pose.isFinite()) return std::nullopt;
      return pose;
    } catch (const tf2::TransformException& e) {
      ROS_WARN_THROTTLE(kWarnPeriodS, "navigator %d: no pose %s -> %s: %s", config_.robot_id, options_.map_frame.c_str(),
                        options_.base_frame.c_str(), e.what());
      return std::nullopt;
    }
  }

  // ---- goals ----
  // A goal pose in any frame, transformed to the map frame.
  std::optional<NavigationGoal> GoalInMap(const geometry_msgs::PoseStamped& goal, std::string* reason) {
    geometry_msgs::PoseStamped in_map = goal;
    if (!goal.header.frame_id.empty() && goal.header.frame_id != options_.map_frame) {
      try {
        in_map = tf_buffer_.transform(goal, options_.map_frame, ros::Duration(0.2));
      } catch (const tf2::TransformException& e) {
        *reason = "cannot transform the goal from '" + goal.header.frame_id + "': " + e.what();
        return std::nullopt;
      }
    }
    return FromGoalPose(in_map.pose, reason);
  }

  // Starts navigating to a goal; false with a reason if it is refused.
  bool StartGoal(const NavigationGoal& goal, std::string* reason) {
    ros::Time stamp;
    const std::optional<Pose2D> pose = LookupPose(&stamp);
    if (!pose) {
      *reason = "the robot pose is not available";
      return false;
    }
    const double now = ros::Time::now().toSec();
    SetTeamForNavigation(now);
    const Plan plan = navigation_.start(goal, costmap_builder_.costmap(), *pose, OtherRobots(now), now);
    if (!plan.ok()) {
      *reason = std::string(ToString(plan.status)) + ": " + plan.reason;
      return false;
    }
    if (plan.goal_moved)
      ROS_INFO("navigator %d: goal (%.2f, %.2f) moved to (%.2f, %.2f), the nearest reachable free cell", config_.robot_id,
               goal.position.x(), goal.position.y(), plan.goal.x(), plan.goal.y());
    PublishPlan();
    return true;
  }

  void EndNavigationGoal(bool succeeded, const std::string& reason) {
    if (goal_source_ == GoalSource::kAction && move_base_server_.isActive()) {
      if (succeeded)
        move_base_server_.setSucceeded(move_base_msgs::MoveBaseResult(), reason);
      else
        move_base_server_.setAborted(move_base_msgs::MoveBaseResult(), reason);
    }
    goal_source_ = GoalSource::kNone;
    mode_ = Mode::kIdle;
    SetStatus(succeeded ? coop_explore::RobotState::IDLE : coop_explore::RobotState::FAILED, reason);
    if (!succeeded) ROS_WARN("navigator %d: goal aborted: %s", config_.robot_id, reason.c_str());
    navigation_.cancel();
    PublishPlan();
  }

  void InterruptExploration(const std::string& why) {
    if (mode_ != Mode::kExploring) return;
    if (explore_server_.isActive()) explore_server_.setAborted(ExploreResultMsg(coop_explore::RobotState::FAILED, why), why);
    exploration_.reset();
    navigation_.cancel();
    mode_ = Mode::kIdle;
  }

  void BeginNavigationGoal(const NavigationGoal& goal, GoalSource source) {
    InterruptExploration("interrupted by a navigation goal");
    if (goal_source_ == GoalSource::kAction && source == GoalSource::kTopic && move_base_server_.isActive())
      move_base_server_.setAborted(move_base_msgs::MoveBaseResult(), "replaced by a move_base_simple goal");
    std::string reason;
    if (!StartGoal(goal, &reason)) {
      goal_source_ = source;
      EndNavigationGoal(false, "goal refused: " + reason);
      return;
    }
    goal_source_ = source;
    mode_ = Mode::kNavigating;
    SetStatus(coop_explore::RobotState::NAVIGATING, "");
  }

  void OnMoveBaseGoal() {
    const move_base_msgs::MoveBaseGoal::ConstPtr goal = move_base_server_.acceptNewGoal();
    if (move_base_server_.isPreemptRequested()) {  // cancelled right away
      OnMoveBasePreempt();
      return;
    }
    std::string reason;
    const std::optional<NavigationGoal> nav_goal = GoalInMap(goal->target_pose, &reason);
    if (!nav_goal) {
      goal_source_ = GoalSource::kAction;
      EndNavigationGoal(false, "goal refused: " + reason);
      return;
    }
    BeginNavigationGoal(*nav_goal, GoalSource::kAction);
  }

  void OnMoveBasePreempt() {
    if (goal_source_ == GoalSource::kAction) {
      navigation_.cancel();
      goal_source_ = GoalSource::kNone;
      mode_ = Mode::kIdle;
      SetStatus(coop_explore::RobotState::IDLE, "");
      PublishPlan();
    }
    if (move_base_server_.isActive()) move_base_server_.setPreempted();
  }

  void OnSimpleGoal(const geometry_msgs::PoseStamped::ConstPtr& msg) {
    std::string reason;
    const std::optional<NavigationGoal> goal = GoalInMap(*msg, &reason);
    if (!goal) {
      ROS_WARN_THROTTLE(kWarnPeriodS, "navigator %d: dropped a move_base_simple goal: %s", config_.robot_id, reason.c_str());
      return;
    }
    BeginNavigationGoal(*goal, GoalSource::kTopic);
  }

  // ---- exploration ----
  std::unique_ptr<ExplorationStrategy> MakeStrategy(const std::string& name, std::string* reason) {
    std::unique_ptr<ExplorationStrategy> strategy = CreateStrategy(name);
    if (!strategy) {
      try {
        if (!plugin_loader_)
          plugin_loader_ = std::make_unique<pluginlib::ClassLoader<ExplorationStrategy>>(
              "coop_explore", "coop_explore::ExplorationStrategy");
        strategy.reset(plugin_loader_->createUnmanagedInstance(name));
      } catch (const pluginlib::PluginlibException& e) {
        *reason = "unknown strategy '" + name + "': " + e.what();
        return nullptr;
      }
    }
    strategy->configure(config_.strategy);
    return strategy;
  }

  bool StartExploring(const std::string& strategy_name, double timeout_s, std::string* reason) {
    std::unique_ptr<ExplorationStrategy> strategy = MakeStrategy(strategy_name, reason);
    if (!strategy) return false;
    if (goal_source_ != GoalSource::kNone) EndNavigationGoal(false, "interrupted by exploration");
    navigation_.cancel();
    navigation_.holdDeparture();
    exploration_ = std::make_unique<ExplorationLoop>(config_.loop, std::move(strategy));
    explore_start_s_ = ros::Time::now().toSec();
    explore_timeout_s_ = timeout_s;
    next_exploration_s_ = 0.0;
    exploration_target_.reset();
    mode_ = Mode::kExploring;
    SetStatus(coop_explore::RobotState::EXPLORING, "");
    ROS_INFO("navigator %d: exploring with strategy %s", config_.robot_id, strategy_name.c_str());
    return true;
  }

  coop_explore::ExploreResult ExploreResultMsg(uint8_t status, const std::string& reason) const {
    coop_explore::ExploreResult r;
    r.status = status;
    r.reason = reason;
    r.duration_s = ros::Time::now().toSec() - explore_start_s_;
    return r;
  }

  void EndExploration(uint8_t status, const std::string& reason) {
    navigation_.cancel();
    SetStatus(status, reason);
    if (explore_server_.isActive()) {
      if (status == coop_explore::RobotState::FINISHED)
        explore_server_.setSucceeded(ExploreResultMsg(status, reason), reason);
      else
        explore_server_.setAborted(ExploreResultMsg(status, reason), reason);
    }
    ROS_INFO("navigator %d: exploration ended: %s %s", config_.robot_id,
             status == coop_explore::RobotState::FINISHED ? "FINISHED" : "FAILED", reason.c_str());
    exploration_.reset();
    exploration_target_.reset();
    mode_ = Mode::kIdle;
    PublishPlan();
  }

  void OnExploreGoal() {
    const coop_explore::ExploreGoal::ConstPtr goal = explore_server_.acceptNewGoal();
    if (explore_server_.isPreemptRequested()) {
      OnExplorePreempt();
      return;
    }
    const std::string name = goal->strategy.empty() ? options_.strategy : goal->strategy;
    std::string reason;
    if (!std::isfinite(goal->timeout_s) || goal->timeout_s < 0.0) {
      explore_server_.setAborted(ExploreResultMsg(coop_explore::RobotState::FAILED, "bad timeout_s"), "bad timeout_s");
      return;
    }
    if (!StartExploring(name, goal->timeout_s, &reason))
      explore_server_.setAborted(ExploreResultMsg(coop_explore::RobotState::FAILED, reason), reason);
  }

  void OnExplorePreempt() {
    if (mode_ == Mode::kExploring) {
      navigation_.cancel();
      exploration_.reset();
      mode_ = Mode::kIdle;
      SetStatus(coop_explore::RobotState::IDLE, "");
      PublishPlan();
    }
    if (explore_server_.isActive()) explore_server_.setPreempted(ExploreResultMsg(coop_explore::RobotState::IDLE, "preempted"));
  }

  // One exploration-loop update: may start, keep or stop navigation; ends the action when done.
  void UpdateExploration(double now, const Pose2D& pose) {
    if (now < next_exploration_s_ || costmap_builder_.empty()) return;
    next_exploration_s_ = now + options_.exploration_period_s;
    if (explore_timeout_s_ > 0.0 && now - explore_start_s_ > explore_timeout_s_) {
      EndExploration(coop_explore::RobotState::FAILED, "timeout after " + std::to_string(explore_timeout_s_) + " s");
      return;
    }
    const ExplorationStep step = exploration_->update(now, pose, costmap_builder_.costmap(), TeamList());
    if (step.decided) {
      frontier_count_ = step.frontier_count;
      frontier_pub_.publish(ToFrontierMarkers(step.frontiers, costmap_builder_.costmap().geometry, options_.map_frame));
    }
    switch (step.kind) {
      case ExplorationStep::Kind::kNewTarget:
      case ExplorationStep::Kind::kKeepTarget: {
        const bool same = exploration_target_ && (*exploration_target_ - step.target).norm() < 1e-6;
        if (step.kind == ExplorationStep::Kind::kKeepTarget && same) break;
        NavigationGoal goal;
        goal.position = step.target;
        goal.yaw_rad = step.heading_rad;  // a look: turn on the spot
        if (step.heading_rad) ROS_INFO("navigator %d: %s", config_.robot_id, step.reason.c_str());
        else if (step.kind == ExplorationStep::Kind::kNewTarget)
          ROS_DEBUG("navigator %d: at (%.2f, %.2f), new target (%.2f, %.2f)", config_.robot_id, pose.x, pose.y,
                    step.target.x(), step.target.y());
        exploration_target_ = step.target;
        std::string reason;
        if (!StartGoal(goal, &reason)) {
          ROS_WARN_THROTTLE(kWarnPeriodS, "navigator %d: exploration target (%.2f, %.2f) failed: %s", config_.robot_id,
                            step.target.x(), step.target.y(), reason.c_str());
          exploration_->reportTargetFailed(step.target, now);
          exploration_target_.reset();
          next_exploration_s_ = now;  // decide again at once
        }
        SetStatus(coop_explore::RobotState::EXPLORING, "");
        break;
      }
      case ExplorationStep::Kind::kWait:
        if (navigation_.active()) {
          navigation_.cancel();
          PublishPlan();
        }
        exploration_target_.reset();
        SetStatus(coop_explore::RobotState::WAITING, step.reason);
        break;
      case ExplorationStep::Kind::kFinished:
        EndExploration(coop_explore::RobotState::FINISHED, step.reason);
        break;
      case ExplorationStep::Kind::kFailed:
        EndExploration(coop_explore::RobotState::FAILED, step.reason);
        break;
    }
  }

  // ---- control cycle ----
  void OnControl(const ros::TimerEvent& event) {
    const auto progress = progress_.DoneWhenReturning(
        "control", event.current_expected + ros::Duration(1.0 / options_.control_rate_hz));
    const double now = ros::Time::now().toSec();
    ros::Time stamp;
    const std::optional<Pose2D> pose = LookupPose(&stamp);
    if (pose) {
      pose_ = pose;
      pose_stamp_ = stamp;
    }
    MotionCommand command;  // zero: stop
    command.stop_at_obstacles = true;
    if (!pose || paused_) {
      PublishCommand(command);
      return;
    }
    if (mode_ == Mode::kExploring && exploration_) UpdateExploration(now, *pose);
    ParkIfInTheWay(now, *pose);
    if (navigation_.active()) {
      const bool changed = costmap_changed_;
      costmap_changed_ = false;
      SetTeamForNavigation(now);
      const NavigationStep step = navigation_.update(now, *pose, costmap_builder_.costmap(), changed, OtherRobots(now));
      carrot_ = step.carrot;
      if (step.path_changed) PublishPlan();
      if (step.status != NavigationStatus::kAborted) LogNavigationReason(now, *pose, step.reason);
      switch (step.status) {
        case NavigationStatus::kActive:
        case NavigationStatus::kRecovering:
          command = step.command;
          break;
        case NavigationStatus::kSucceeded:
          if (mode_ == Mode::kNavigating) EndNavigationGoal(true, "goal reached");
          PublishPlan();
          break;
        case NavigationStatus::kAborted:
          if (mode_ == Mode::kNavigating) {
            EndNavigationGoal(false, step.reason);
          } else if (mode_ == Mode::kExploring && exploration_target_) {
            ROS_WARN("navigator %d: exploration target (%.2f, %.2f) aborted: %s", config_.robot_id, exploration_target_->x(),
                     exploration_target_->y(), step.reason.c_str());
            exploration_->reportTargetFailed(*exploration_target_, now);
            exploration_target_.reset();
            next_exploration_s_ = now;
            PublishPlan();
          }
          break;
        case NavigationStatus::kIdle:
          break;
      }
    }
    PublishCommand(command);
    if (mode_ == Mode::kNavigating && move_base_server_.isActive()) {
      move_base_msgs::MoveBaseFeedback feedback;
      feedback.base_position.header.frame_id = options_.map_frame;
      feedback.base_position.header.stamp = pose_stamp_;
      feedback.base_position.pose = ToPoseMsg(*pose);
      move_base_server_.publishFeedback(feedback);
    }
  }

  // A finished robot that stands in a door or a corridor drives out of its teammates' way
  // (Navigation::park), checked every kParkingCheckS, to a place away from where the teammates
  // are and go (two robots finishing together picked the same place). Not a WAITING one: it
  // shares no target while it waits, so its place would be no teammate's to avoid.
  void ParkIfInTheWay(double now_s, const Pose2D& pose) {
    if (mode_ != Mode::kIdle || status_ != coop_explore::RobotState::FINISHED || navigation_.active() ||
        costmap_builder_.empty() || now_s < next_parking_check_s_)
      return;
    next_parking_check_s_ = now_s + kParkingCheckS;
    std::vector<Eigen::Vector2d> taken;
    for (const auto& [id, state] : team_) {
      if (std::abs(now_s - state.stamp_s) > options_.team_state_timeout_s) continue;
      taken.push_back(state.pose.translation());
      if (state.has_target) taken.push_back(state.target);
    }
    SetTeamForNavigation(now_s);
    if (!navigation_.park(costmap_builder_.costmap(), pose, OtherRobots(now_s), taken, now_s)) return;
    const Eigen::Vector2d& place = navigation_.plannedGoal();
    ROS_INFO("navigator %d: at (%.2f, %.2f), finished: parking out of the way at (%.2f, %.2f)", config_.robot_id,
             pose.x, pose.y, place.x(), place.y());
    PublishPlan();
  }

  // Logs what the navigation is doing when it changes, and a reason that persists every
  // kWarnPeriodS, per robot: ROS_INFO_THROTTLE throttles per call site, and the five navigators
  // of one team_manager process share it (one line per 5 s for the whole team).
  void LogNavigationReason(double now_s, const Pose2D& pose, const std::string& reason) {
    if (reason == logged_reason_ && now_s - logged_reason_s_ < kWarnPeriodS) return;
    logged_reason_s_ = now_s;
    if (reason.empty() && logged_reason_.empty()) return;
    logged_reason_ = reason;
    const Eigen::Vector2d& goal = navigation_.plannedGoal();
    ROS_INFO("navigator %d: at (%.2f, %.2f), goal (%.2f, %.2f): %s", config_.robot_id, pose.x, pose.y, goal.x(),
             goal.y(), reason.empty() ? "following the path" : reason.c_str());
  }

  void PublishCommand(const MotionCommand& command) {
    coop_explore::Command msg = ToCommandMsg(command);
    msg.header.stamp = ros::Time::now();
    msg.header.frame_id = options_.base_frame;
    cmd_pub_.publish(msg);
  }

  void PublishPlan() {
    nav_msgs::Path path = ToPathMsg(navigation_.active() ? navigation_.path() : std::vector<Eigen::Vector2d>{},
                                    options_.map_frame);
    path.header.stamp = ros::Time::now();
    plan_pub_.publish(path);
    marker_pub_.publish(ToGoalMarkers(navigation_.active(), navigation_.plannedGoal(), carrot_, options_.map_frame));
  }

  // ---- state ----
  void SetStatus(uint8_t status, const std::string& reason) {
    status_ = status;
    status_reason_ = reason;
  }

  void OnStateTimer(const ros::TimerEvent&) {
    if (!pose_) return;
    coop_explore::RobotState state;
    state.header.stamp = pose_stamp_;
    state.header.frame_id = options_.map_frame;
    state.robot_id = static_cast<uint32_t>(config_.robot_id);
    state.pose.x = pose_->x;
    state.pose.y = pose_->y;
    state.pose.theta = pose_->theta;
    state.status = status_;
    state.reason = status_reason_;
    state.yielding = navigation_.yielding();
    state.waives_right_of_way = navigation_.waivesRightOfWay();
    std::optional<Eigen::Vector2d> target;
    if (mode_ == Mode::kExploring && exploration_) target = exploration_->currentTarget();
    else if (navigation_.active()) target = navigation_.plannedGoal();
    state.has_target = target.has_value();
    if (target) {
      state.target.x = target->x();
      state.target.y = target->y();
    }
    state_pub_.publish(state);
    if (mode_ == Mode::kExploring && explore_server_.isActive()) {
      coop_explore::ExploreFeedback feedback;
      feedback.status = status_;
      if (target) {
        feedback.target.x = target->x();
        feedback.target.y = target->y();
      }
      feedback.frontiers = static_cast<uint32_t>(std::max(0, frontier_count_));
      explore_server_.publishFeedback(feedback);
    }
  }

  // ---- services ----
  bool OnStop(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
    if (mode_ == Mode::kNavigating) EndNavigationGoal(false, "stopped by the stop service");
    if (mode_ == Mode::kExploring) EndExploration(coop_explore::RobotState::FAILED, "stopped by the stop service");
    navigation_.cancel();
    SetStatus(coop_explore::RobotState::IDLE, "");
    PublishPlan();
    res.success = true;
    res.message = "stopped";
    return true;
  }

  bool OnPause(std_srvs::SetBool::Request& req, std_srvs::SetBool::Response& res) {
    if (paused_ && !req.data && navigation_.active()) {
      // Resume: plan afresh so the progress watch does not count the pause.
      std::string reason;
      const NavigationGoal goal = navigation_.goal();
      if (!StartGoal(goal, &reason)) ROS_WARN("navigator %d: cannot resume the goal: %s", config_.robot_id, reason.c_str());
    }
    paused_ = req.data;
    res.success = true;
    res.message = paused_ ? "paused" : "resumed";
    return true;
  }

  ros::NodeHandle nh_, pnh_;
  const Config config_;
  const NavigatorOptions options_;
  CostmapBuilder costmap_builder_;
  Navigation navigation_;
  tf2_ros::Buffer tf_buffer_;
  tf2_ros::TransformListener tf_listener_;
  // Declared before exploration_: unmanaged plugin instances must die before their loader.
  std::unique_ptr<pluginlib::ClassLoader<ExplorationStrategy>> plugin_loader_;
  std::unique_ptr<ExplorationLoop> exploration_;
  MoveBaseServer move_base_server_;
  ExploreServer explore_server_;
  ros::Publisher cmd_pub_, plan_pub_, state_pub_, frontier_pub_, marker_pub_;
  ros::Subscriber map_sub_, team_sub_, simple_goal_sub_;
  bool map_received_ = false;  // for the log
  ros::ServiceServer stop_srv_, pause_srv_;
  std::optional<ClockTimer> control_timer_, state_timer_;

  std::map<int, TeamMemberState> team_;
  StillnessTracker stillness_;  // how long each teammate has stood still (stationary_teammate_s)
  Mode mode_ = Mode::kIdle;
  GoalSource goal_source_ = GoalSource::kNone;
  bool paused_ = false;
  bool costmap_changed_ = false;
  std::optional<Pose2D> pose_;
  ros::Time pose_stamp_;
  Eigen::Vector2d carrot_ = Eigen::Vector2d::Zero();
  uint8_t status_ = coop_explore::RobotState::IDLE;
  std::string status_reason_;
  std::optional<Eigen::Vector2d> exploration_target_;
  double explore_start_s_ = 0.0, explore_timeout_s_ = 0.0, next_exploration_s_ = 0.0;
  double next_parking_check_s_ = 0.0;
  int frontier_count_ = 0;
  std::string logged_reason_;  // LogNavigationReason
  double logged_reason_s_ = -1e9;
  SimProgressReporter progress_;
};

}  // namespace
}  // namespace nav

std::shared_ptr<void> CreateNavigatorNode(ros::NodeHandle nh, ros::NodeHandle pnh) {
  const std::optional<nav::Config> config = nav::LoadConfig(pnh);
  if (!config) return nullptr;
  return std::make_shared<nav::NavigatorNode>(nh, pnh, *config);
}

class NavigatorNodelet : public FactoryNodelet<CreateNavigatorNode> {};

}  // namespace coop_explore

PLUGINLIB_EXPORT_CLASS(coop_explore::NavigatorNodelet, nodelet::Nodelet)
