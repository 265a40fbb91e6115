// The operator node (one per robot, namespace robot_<id>): local obstacle avoidance between the
// navigator's `cmd` and the base's `cmd_vel`. Thin adapter around op::Operator.
#include <deque>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <geometry_msgs/Twist.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>
#include <sensor_msgs/LaserScan.h>
#include <std_msgs/Bool.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>
#include <tf2_msgs/TFMessage.h>
#include <visualization_msgs/MarkerArray.h>

#include "conversions.h"
#include "coop_explore/Command.h"
#include "coop_explore/RobotState.h"
#include "coop_explore/common/ros/clock_timer.h"
#include "coop_explore/common/ros/node_runner.h"
#include "coop_explore/common/ros/sim_progress.h"
#include "coop_explore/operator/operator.h"
#include "coop_explore/operator/parameters.h"
#include "topics.h"

namespace coop_explore {
namespace op {
namespace {

constexpr double kWarnPeriodS = 5.0;
// Scans waiting for their tf: at most this many. They are retried on every tf message; the
// timer (wall clock) is only the fallback for a tf that came in before its scan was queued.
constexpr size_t kPendingScans = 5;
constexpr double kPendingRetryS = 0.05;

struct Frames {
  std::string map;  // the team's frame of the shared states
  std::string odom;
  std::string base;
};

class OperatorNode {
 public:
  OperatorNode(ros::NodeHandle nh, const std::string& name, const OperatorParameters& params,
               const Frames& frames, std::unique_ptr<Operator> core, int robot_id)
      : nh_(nh),
        params_(params),
        frames_(frames),
        robot_id_(robot_id),
        core_(std::move(core)),
        teammates_(params.core.teammates),
        // The listener fills the buffer from the node's own callback queue (no thread of its
        // own), so a tf message is in the buffer before OnTf below sees the same message.
        listener_(buffer_, nh_, /*spin_thread=*/false),
        progress_(nh_, name) {
    cmd_vel_pub_ = nh_.advertise<geometry_msgs::Twist>(topics::kCmdVel, 1);
    stuck_pub_ = nh_.advertise<std_msgs::Bool>(topics::kStuck, 1, /*latch=*/true);
    if (params_.node.publish_markers)
      marker_pub_ = nh_.advertise<visualization_msgs::MarkerArray>(topics::kMarkers, 1);
    // No Nagle delay (up to 40 ms wall per small message, sim time in lockstep).
    cmd_sub_ = nh_.subscribe(topics::kCommand, 5, &OperatorNode::OnCommand, this,
                             ros::TransportHints().tcpNoDelay());
    scan_sub_ = nh_.subscribe(topics::kScan, 5, &OperatorNode::OnScanMessage, this,
                              ros::TransportHints().tcpNoDelay());
    if (params_.node.use_team_states)
      team_sub_ = nh_.subscribe(topics::kTeamStates, 50, &OperatorNode::OnTeamState, this,
                                ros::TransportHints().tcpNoDelay());
    tf_sub_ = nh_.subscribe("/tf", 50, &OperatorNode::OnTf, this, ros::TransportHints().tcpNoDelay());
    tf_static_sub_ = nh_.subscribe("/tf_static", 50, &OperatorNode::OnTf, this);
    pending_timer_ = nh_.createWallTimer(ros::WallDuration(kPendingRetryS),
                                         [this](const ros::WallTimerEvent&) { ProcessPending(); });
    // A ClockTimer: ros::Timer polls every 1 ms of wall time under sim time.
    watchdog_.emplace(nh_, ros::Duration(0.5 * params_.node.scan_timeout_s),
                      [this](const ros::TimerEvent& e) { OnWatchdog(e); });
    PublishStuck(false);
  }

 private:
  void OnCommand(const coop_explore::Command::ConstPtr& msg) {
    std::string reason;
    const std::optional<DesiredMotion> desired = FromCommand(*msg, &reason);
    if (!desired) {
      ROS_WARN_THROTTLE(kWarnPeriodS, "operator %d: dropped a cmd: %s", robot_id_, reason.c_str());
      return;
    }
    desired_ = *desired;
    last_command_time_ = ros::Time::now();
    have_command_ = true;
  }

  void OnTeamState(const coop_explore::RobotState::ConstPtr& msg) {
    if (static_cast<int>(msg->robot_id) == robot_id_) return;
    std::string reason;
    const std::optional<Pose2D> pose = FromRobotStatePose(*msg, &reason);
    if (!pose) {
      ROS_WARN_THROTTLE(kWarnPeriodS, "operator %d: dropped a team state: %s", robot_id_, reason.c_str());
      return;
    }
    teammates_.Add(static_cast<int>(msg->robot_id), *pose, msg->header.stamp.toSec());
  }

  // The teammates in odom now; none (laser only) while map -> odom is unknown.
  std::vector<TeammateBody> Teammates(const ros::Time& now) {
    std::string reason;
    std::optional<Pose2D> odom_from_map;
    try {
      odom_from_map = FromTransform(buffer_.lookupTransform(frames_.odom, frames_.map, ros::Time(0)).transform, &reason);
    } catch (const tf2::TransformException& e) {
      reason = e.what();
    }
    if (!odom_from_map) {
      ROS_DEBUG_THROTTLE(kWarnPeriodS, "operator %d: teammates ignored, no %s -> %s: %s", robot_id_, frames_.map.c_str(),
                         frames_.odom.c_str(), reason.c_str());
      return {};
    }
    return teammates_.Bodies(now.toSec(), *odom_from_map);
  }

  // Scans wait in pending_ until their tf (odom -> laser and odom -> base at the stamp) is in.
  // Not tf2_ros::MessageFilter: it registers its tf request before it queues the scan, so a
  // transform arriving in between goes unnoticed and the scan waits until the queue overflows;
  // in the simulator's lockstep that never comes (the operators stalled the clock now and then).
  void OnScanMessage(const sensor_msgs::LaserScan::ConstPtr& msg) {
    pending_.push_back(msg);
    while (pending_.size() > kPendingScans) DropPending("no tf for it yet, the queue is full");
    ProcessPending();
  }

  // A scan waiting for this transform goes at once: in the simulator's lockstep the clock waits
  // for it, and a late step acts on an older view of the obstacles around.
  void OnTf(const tf2_msgs::TFMessage::ConstPtr&) {
    if (!pending_.empty()) ProcessPending();
  }

  bool Transformable(const sensor_msgs::LaserScan& scan) const {
    return buffer_.canTransform(frames_.odom, scan.header.frame_id, scan.header.stamp) &&
           buffer_.canTransform(frames_.odom, frames_.base, scan.header.stamp);
  }

  // Handles the pending scans in order; one that waits while a newer one is transformable gets
  // no tf any more (too old for the buffer, a wrong frame): dropped.
  void ProcessPending() {
    while (!pending_.empty()) {
      const sensor_msgs::LaserScan::ConstPtr msg = pending_.front();
      if (Transformable(*msg)) {
        pending_.pop_front();
        OnScan(msg);
        continue;
      }
      bool newer_ready = false;
      for (size_t i = 1; i < pending_.size() && !newer_ready; ++i) newer_ready = Transformable(*pending_[i]);
      if (!newer_ready) return;
      DropPending("no tf for it, a newer scan has one");
    }
  }

  // Drops the oldest pending scan (a throttled warning); in lockstep its work counts as done.
  void DropPending(const char* why) {
    ROS_WARN_THROTTLE(kWarnPeriodS, "operator %d: dropped the scan at %.3f s: %s", robot_id_,
                      pending_.front()->header.stamp.toSec(), why);
    progress_.Done("scan", SimProgressReporter::NextScan(*pending_.front()));
    pending_.pop_front();
  }

  void OnScan(const sensor_msgs::LaserScan::ConstPtr& msg) {
    const auto progress = progress_.DoneWhenReturning("scan", SimProgressReporter::NextScan(*msg));
    const ros::Time now = ros::Time::now();
    if (now < last_step_time_) {  // simulated time went backwards (a reset): start over
      ROS_WARN("operator %d: time moved backwards, resetting the local map", robot_id_);
      core_->Reset();
      teammates_.Reset();
      buffer_.clear();
    }
    std::string reason;
    const std::optional<LaserScan2D> scan = FromLaserScan(*msg, &reason);
    if (!scan) {
      ROS_WARN_THROTTLE(kWarnPeriodS, "operator %d: dropped a scan: %s", robot_id_, reason.c_str());
      return;
    }
    std::optional<Pose2D> sensor, robot;
    try {
      sensor = FromTransform(
          buffer_.lookupTransform(frames_.odom, msg->header.frame_id, msg->header.stamp).transform,
          &reason);
      if (sensor)
        robot = FromTransform(
            buffer_.lookupTransform(frames_.odom, frames_.base, msg->header.stamp).transform, &reason);
    } catch (const tf2::TransformException& e) {
      reason = e.what();
    }
    if (!sensor || !robot) {
      ROS_WARN_THROTTLE(kWarnPeriodS, "operator %d: dropped a scan, no pose for it: %s", robot_id_, reason.c_str());
      return;
    }
    const ScanInsertResult inserted = core_->AddScan(*scan, *sensor, robot->translation(), msg->header.stamp.toSec());
    if (inserted.invalid > 0)
      ROS_WARN_THROTTLE(kWarnPeriodS, "operator %d: %d of %zu beams invalid (NaN, -inf, below range_min), dropped", robot_id_,
                        inserted.invalid, msg->ranges.size());
    DesiredMotion desired = desired_;
    if (!have_command_ || (now - last_command_time_).toSec() > params_.node.cmd_timeout_s) {
      if (have_command_)
        ROS_WARN_THROTTLE(kWarnPeriodS, "operator %d: no cmd for %.2f s, stopping", robot_id_,
                          (now - last_command_time_).toSec());
      desired = DesiredMotion();
    }
    const double prediction_s =
        std::max(0.0, (now - msg->header.stamp).toSec()) + params_.node.command_latency_s;
    if (params_.node.use_team_states) core_->SetTeammates(Teammates(now));
    const OperatorDecision decision = core_->Step(*robot, desired, now.toSec(), prediction_s);
    last_scan_time_ = now;
    last_step_time_ = now;
    Publish(decision, now);
  }

  void OnWatchdog(const ros::TimerEvent&) {
    const ros::Time now = ros::Time::now();
    if (last_scan_time_.isZero()) {
      if (started_.isZero()) started_ = now;
      if ((now - started_).toSec() < params_.node.scan_timeout_s) return;
    } else if ((now - last_scan_time_).toSec() <= params_.node.scan_timeout_s) {
      return;
    }
    ROS_WARN_THROTTLE(kWarnPeriodS, "operator %d: no usable scan for %.2f s, braking", robot_id_,
                      last_scan_time_.isZero() ? (now - started_).toSec() : (now - last_scan_time_).toSec());
    last_step_time_ = now;
    Publish(core_->Brake(now.toSec()), now);
  }

  void Publish(const OperatorDecision& decision, const ros::Time& now) {
    cmd_vel_pub_.publish(ToTwist(decision.command));
    LogEscapes(decision);
    PublishStuck(decision.stuck);
    if (params_.node.publish_markers && marker_pub_.getNumSubscribers() > 0)
      marker_pub_.publish(ToMarkers(decision, *core_, frames_.base, now));
  }

  // Every escape, not only the first of a stuck spell (one follows another while the robot
  // makes no progress): a run's log then shows how long a robot struggled where.
  void LogEscapes(const OperatorDecision& decision) {
    if (!decision.stuck) escapes_in_spell_ = 0;
    if (decision.escaping && !escaping_)
      ROS_WARN("operator %d: stuck, escaping (escape %d since the last progress)", robot_id_, ++escapes_in_spell_);
    escaping_ = decision.escaping;
  }

  void PublishStuck(bool stuck) {
    if (stuck_published_ && stuck == stuck_) return;
    std_msgs::Bool msg;
    msg.data = stuck;
    stuck_pub_.publish(msg);
    stuck_ = stuck;
    stuck_published_ = true;
  }

  ros::NodeHandle nh_;
  const OperatorParameters params_;
  const Frames frames_;
  const int robot_id_;
  std::unique_ptr<Operator> core_;
  TeammateTracker teammates_;
  tf2_ros::Buffer buffer_;
  tf2_ros::TransformListener listener_;
  ros::Subscriber scan_sub_, cmd_sub_, team_sub_, tf_sub_, tf_static_sub_;
  std::deque<sensor_msgs::LaserScan::ConstPtr> pending_;
  ros::WallTimer pending_timer_;
  ros::Publisher cmd_vel_pub_, stuck_pub_, marker_pub_;
  std::optional<ClockTimer> watchdog_;
  SimProgressReporter progress_;

  DesiredMotion desired_;
  bool have_command_ = false;
  ros::Time last_command_time_, last_scan_time_, last_step_time_, started_;
  bool stuck_ = false, stuck_published_ = false;
  bool escaping_ = false;     // the last decision's
  int escapes_in_spell_ = 0;  // escapes since the last progress
};

// Reads every private parameter into `params`; returns the problems (unknown names included).
std::vector<std::string> ReadParameters(const ros::NodeHandle& pnh, OperatorParameters* params) {
  static const std::vector<std::string> kNodeOnly = {"robot_id", "map_frame", "odom_frame", "base_frame"};
  std::vector<std::string> problems;
  std::vector<std::string> names;
  ros::param::getParamNames(names);
  const std::string prefix = pnh.getNamespace() + "/";
  std::map<std::string, double> values;
  for (const std::string& full : names) {
    if (full.rfind(prefix, 0) != 0) continue;
    const std::string key = full.substr(prefix.size());
    if (std::find(kNodeOnly.begin(), kNodeOnly.end(), key) != kNodeOnly.end()) continue;
    XmlRpc::XmlRpcValue value;
    if (!pnh.getParam(key, value)) continue;
    const std::optional<double> number = FromParameterValue(value);
    if (!number) {
      problems.push_back(key + " must be a number or a boolean");
      continue;
    }
    values[key] = *number;
  }
  for (const std::string& p : ApplyOperatorParameters(values, params)) problems.push_back(p);
  for (const std::string& p : params->Validate()) problems.push_back(p);
  return problems;
}

}  // namespace
}  // namespace op

std::shared_ptr<void> CreateOperatorNode(ros::NodeHandle nh, ros::NodeHandle pnh) {
  using namespace op;
  int robot_id = 0;
  if (!pnh.getParam("robot_id", robot_id)) nh.param("robot_id", robot_id, 0);
  Frames frames;
  pnh.param<std::string>("map_frame", frames.map, "map");
  pnh.param<std::string>("odom_frame", frames.odom, "robot_" + std::to_string(robot_id) + "/odom");
  pnh.param<std::string>("base_frame", frames.base, "robot_" + std::to_string(robot_id) + "/base_link");

  OperatorParameters params;
  const std::vector<std::string> problems = ReadParameters(pnh, &params);
  if (!problems.empty()) {
    for (const std::string& p : problems) ROS_FATAL("operator %d: parameter problem: %s", robot_id, p.c_str());
    ROS_FATAL("operator %d: refusing to start (%zu parameter problems)", robot_id, problems.size());
    return nullptr;
  }
  auto core = std::make_unique<Operator>(params.core, SharedOperatorTables(params.core));
  ROS_INFO("operator %d: frames %s -> %s, %zu arcs, lookup of %zu entries", robot_id,
           frames.odom.c_str(), frames.base.c_str(), core->arcTable().arcs().size(),
           core->arcTable().entryCount());
  return std::make_shared<OperatorNode>(nh, pnh.getNamespace(), params, frames, std::move(core), robot_id);
}

class OperatorNodelet : public FactoryNodelet<CreateOperatorNode> {};

}  // namespace coop_explore

PLUGINLIB_EXPORT_CLASS(coop_explore::OperatorNodelet, nodelet::Nodelet)
