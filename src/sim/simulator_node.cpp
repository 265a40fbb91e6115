// The simulator node: one process simulates the whole team (see DESIGN.md for the interface).
// Reads its parameters, loads the world, builds the core Simulator and hands it to SimulatorNode,
// which owns the ROS side: topics, tf, services and the paced step loop.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include <geometry_msgs/TransformStamped.h>
#include <ros/callback_queue.h>
#include <ros/master.h>
#include <ros/network.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Clock.h>
#include <std_msgs/Bool.h>
#include <std_msgs/String.h>
#include <std_srvs/Empty.h>
#include <tf2_msgs/TFMessage.h>
#include <tf2_ros/static_transform_broadcaster.h>
#include <tf2_ros/transform_broadcaster.h>
#include <xmlrpcpp/XmlRpcClient.h>

#include "conversions.h"
#include "coop_explore/SimProgress.h"
#include "coop_explore/StepSimulation.h"
#include "coop_explore/common/ros/sim_progress.h"
#include "coop_explore/sim/progress_sync.h"
#include "coop_explore/sim/simulator.h"
#include "node_constants.h"

namespace coop_explore {
namespace sim {
namespace {

// Whether the ROS node `name` still runs: the master knows it and it answers on its XML-RPC API
// (a killed node stays registered with the master, but nobody answers). The API is served by its
// own thread, so a node busy in a long callback answers too.
bool NodeRuns(const std::string& name) {
  XmlRpc::XmlRpcValue args, result, payload;
  args[0] = ros::this_node::getName();
  args[1] = name;
  if (!ros::master::execute("lookupNode", args, result, payload, false) ||
      payload.getType() != XmlRpc::XmlRpcValue::TypeString)
    return false;
  std::string host;
  uint32_t port = 0;
  if (!ros::network::splitURI(static_cast<std::string>(payload), host, port)) return false;
  XmlRpc::XmlRpcClient client(host.c_str(), static_cast<int>(port), "/");
  XmlRpc::XmlRpcValue request, response;
  request[0] = ros::this_node::getName();
  const bool answered = client.execute("getPid", request, response);
  client.close();
  return answered && response.getType() == XmlRpc::XmlRpcValue::TypeArray && response.size() > 0 &&
         response[0].getType() == XmlRpc::XmlRpcValue::TypeInt && static_cast<int>(response[0]) == 1;
}

// Everything the node reads from its private parameters.
struct NodeOptions {
  std::string world;       // a name of worlds_dir, or a path to a world / map_server YAML
  std::string worlds_dir;  // where world names are looked up
  std::string starts;      // "x y yaw; ..." overriding the world's start poses
  int robots = 0;          // the first N start poses; 0 = all
  double speed = 1.0;      // real-time factor (a cap in lockstep); 0 = no pacing
  int seed = -1;           // < 0: the world's seed (or 1)
  std::string robot_model;            // "" = the world's model
  double watchdog_timeout_s = -1.0;   // < 0: the model's
  double laser_range_noise_std_m = -1.0;  // < 0: the world's
  double odometry_noise_scale = 1.0;  // multiplies every odometry noise parameter
  bool start_paused = false;
  // Lockstep: the clock waits for the nodes' progress on /sim/progress (ProgressSync).
  bool lockstep = false;
  ProgressSyncOptions sync;
  // Lockstep: the clock holds at its start until this many nodes joined (0 = does not wait), for
  // at most lockstep_join_timeout_s of wall time; otherwise it runs free until the first joins.
  int lockstep_participants = 0;
  double lockstep_join_timeout_s = 120.0;
  // /clock is published every this much sim time (whole steps), and whenever the loop waits.
  // 0.01: a node's timer fires only when a /clock message passes its time, so the period adds
  // up to itself to every reaction of the nodes, which a robot on hardware does not have
  // (operator_head_on: contacts in 4 of 40 runs at 0.05, 2 in 39 at 0.01). The CPU it costs
  // is within the runs' spread (demo runs, config/simulator.yaml).
  double clock_period_s = 0.01;
  SimulatorOptions sim;

  std::vector<std::string> Validate() const {
    std::vector<std::string> problems = sim.Validate();
    if (world.empty()) problems.push_back("~world is required (a name of worlds/ or a YAML path)");
    if (robots < 0) problems.push_back("~robots must be >= 0 (0 = all)");
    if (!(std::isfinite(speed) && speed >= 0.0)) problems.push_back("~speed must be >= 0");
    if (!robot_model.empty() && !RobotModel::Preset(robot_model))
      problems.push_back("~robot_model '" + robot_model + "' is unknown (pioneer3at, pioneer3dx)");
    if (!(odometry_noise_scale >= 0.0)) problems.push_back("~odometry_noise_scale must be >= 0");
    for (const std::string& p : sync.Validate()) problems.push_back(p);
    if (lockstep_participants < 0) problems.push_back("~lockstep_participants must be >= 0");
    if (!(std::isfinite(lockstep_join_timeout_s) && lockstep_join_timeout_s > 0.0))
      problems.push_back("~lockstep_join_timeout_s must be > 0");
    if (!(std::isfinite(clock_period_s) && clock_period_s >= sim.step_s - 1e-9 &&
          clock_period_s <= 0.1 + 1e-9))
      problems.push_back("~clock_period_s must be in [step_s, 0.1] s");
    if (lockstep && sim.odom_rate_hz > 0.0 && sync.lag_s < 1.0 / sim.odom_rate_hz - 1e-9)
      problems.push_back("~lockstep_lag_s (" + std::to_string(sync.lag_s) +
                         " s) must be >= the odometry period 1/odom_rate_hz (" +
                         std::to_string(1.0 / sim.odom_rate_hz) +
                         " s): a scan waits that long for its tf, so the nodes would stall");
    return problems;
  }
};

NodeOptions ReadOptions(const ros::NodeHandle& pnh) {
  NodeOptions o;
  const std::set<std::string> known(kSimulatorParams.begin(), kSimulatorParams.end());
  std::vector<std::string> names;
  pnh.getParamNames(names);
  const std::string prefix = pnh.getNamespace() + "/";
  for (const std::string& name : names)
    if (name.rfind(prefix, 0) == 0 && !known.count(name.substr(prefix.size())))
      ROS_WARN("simulator: unknown parameter %s is ignored", name.c_str());
  pnh.param("world", o.world, o.world);
  pnh.param("worlds_dir", o.worlds_dir, o.worlds_dir);
  pnh.param("starts", o.starts, o.starts);
  pnh.param("robots", o.robots, o.robots);
  pnh.param("speed", o.speed, o.speed);
  pnh.param("seed", o.seed, o.seed);
  pnh.param("robot_model", o.robot_model, o.robot_model);
  pnh.param("watchdog_timeout_s", o.watchdog_timeout_s, o.watchdog_timeout_s);
  pnh.param("laser_range_noise_std_m", o.laser_range_noise_std_m, o.laser_range_noise_std_m);
  pnh.param("odometry_noise_scale", o.odometry_noise_scale, o.odometry_noise_scale);
  pnh.param("start_paused", o.start_paused, o.start_paused);
  pnh.param("lockstep", o.lockstep, o.lockstep);
  pnh.param("lockstep_lag_s", o.sync.lag_s, o.sync.lag_s);
  pnh.param("lockstep_timeout_s", o.sync.timeout_s, o.sync.timeout_s);
  pnh.param("lockstep_live_timeout_s", o.sync.live_timeout_s, o.sync.live_timeout_s);
  pnh.param("lockstep_participants", o.lockstep_participants, o.lockstep_participants);
  pnh.param("lockstep_join_timeout_s", o.lockstep_join_timeout_s, o.lockstep_join_timeout_s);
  pnh.param("clock_period_s", o.clock_period_s, o.clock_period_s);
  pnh.param("step_s", o.sim.step_s, o.sim.step_s);
  pnh.param("odom_rate_hz", o.sim.odom_rate_hz, o.sim.odom_rate_hz);
  pnh.param("collision_substep_cells", o.sim.collision_substep_cells,
            o.sim.collision_substep_cells);
  pnh.param("contact_release_m", o.sim.contact_release_m, o.sim.contact_release_m);
  return o;
}

std::string WorldPath(const NodeOptions& o) {
  const bool is_name = o.world.find('/') == std::string::npos &&
                       o.world.find(".yaml") == std::string::npos;
  if (is_name && !o.worlds_dir.empty()) return o.worlds_dir + "/" + o.world + ".yaml";
  return o.world;
}

// Loads the world and applies the node's overrides; "" or the reason it cannot start.
std::string BuildWorld(NodeOptions* o, World* world) {
  const std::string path = WorldPath(*o);
  WorldResult loaded = LoadWorld(path);
  if (!loaded.world) return loaded.error;
  *world = std::move(*loaded.world);
  std::optional<std::vector<Pose2D>> starts;
  if (!o->starts.empty()) {
    std::string error;
    starts = ParseStartPoses(o->starts, &error);
    if (!starts) return "~starts: " + error;
  }
  const auto override_model = [&](RobotModel* model, LaserModel* laser, OdometryNoise* noise) {
    if (!o->robot_model.empty()) *model = *RobotModel::Preset(o->robot_model);
    if (o->watchdog_timeout_s >= 0.0) model->watchdog_timeout_s = o->watchdog_timeout_s;
    if (o->laser_range_noise_std_m >= 0.0) laser->range_noise_std_m = o->laser_range_noise_std_m;
    noise->translation_std_m_per_sqrt_m *= o->odometry_noise_scale;
    noise->rotation_std_rad_per_sqrt_rad *= o->odometry_noise_scale;
    noise->rotation_std_rad_per_sqrt_m *= o->odometry_noise_scale;
  };
  override_model(&world->default_model, &world->default_laser, &world->default_odometry_noise);
  for (RobotSpec& spec : world->robots)
    override_model(&spec.model, &spec.laser, &spec.odometry_noise);
  const std::string problem = ApplyStarts(world, starts, o->robots);
  if (!problem.empty()) return problem;
  for (const RobotSpec& spec : world->robots) {
    for (const std::string& p : spec.model.Validate()) return spec.name + ": robot: " + p;
    for (const std::string& p : spec.laser.Validate()) return spec.name + ": laser: " + p;
  }
  o->sim.seed = o->seed >= 0 ? static_cast<uint64_t>(o->seed) : world->seed.value_or(1);
  for (const RobotSpec& spec : world->robots)
    if (o->lockstep && o->sync.lag_s >= spec.model.watchdog_timeout_s)
      return "~lockstep_lag_s (" + std::to_string(o->sync.lag_s) + " s) must be below " +
             spec.name + "'s watchdog_timeout_s (" +
             std::to_string(spec.model.watchdog_timeout_s) +
             " s), or robots brake while the clock waits for their operators";
  return "";
}

class SimulatorNode {
 public:
  SimulatorNode(std::unique_ptr<Simulator> sim, const NodeOptions& options)
      : sim_(std::move(sim)),
        speed_(options.speed),
        paused_(options.start_paused),
        step_ns_(static_cast<uint64_t>(std::llround(sim_->options().step_s * 1e9))),
        lockstep_(options.lockstep),
        sync_(options.sync),
        participants_(options.lockstep ? options.lockstep_participants : 0),
        join_timeout_s_(options.lockstep_join_timeout_s),
        clock_every_steps_(static_cast<uint64_t>(
            std::max(1LL, std::llround(options.clock_period_s / sim_->options().step_s)))) {
    clock_pub_ = nh_.advertise<rosgraph_msgs::Clock>(kClockTopic, 10);
    map_pub_ = nh_.advertise<nav_msgs::OccupancyGrid>(kMapTopic, 1, true);
    starts_pub_ = nh_.advertise<std_msgs::String>(kStartPosesTopic, 1, true);
    const int n = sim_->robotCount();
    std::vector<Pose2D> starts;
    std::vector<geometry_msgs::TransformStamped> mounts;
    for (int i = 0; i < n; ++i) {
      ros::NodeHandle robot_nh(nh_, RobotNamespace(i));
      Publishers p;
      p.scan = robot_nh.advertise<sensor_msgs::LaserScan>(kScanTopic, 5);
      p.odom = robot_nh.advertise<nav_msgs::Odometry>(kOdomTopic, 20);
      p.ground_truth = robot_nh.advertise<nav_msgs::Odometry>(kGroundTruthTopic, 20);
      p.collision = robot_nh.advertise<std_msgs::Bool>(kCollisionTopic, 10);
      FillScanInfo(sim_->spec(i).laser, LaserFrame(i), &p.scan_msg);
      publishers_.push_back(p);
      cmd_subs_.push_back(robot_nh.subscribe<geometry_msgs::Twist>(
          kCmdVelTopic, 10,
          [this, i](const geometry_msgs::Twist::ConstPtr& msg) { OnCommand(i, *msg); },
          ros::VoidConstPtr(), ros::TransportHints().tcpNoDelay()));
      starts.push_back(sim_->spec(i).start);
      geometry_msgs::TransformStamped mount;
      mount.header.frame_id = BaseFrame(i);
      mount.child_frame_id = LaserFrame(i);
      mount.transform = ToTransform(sim_->spec(i).laser.mount);
      mounts.push_back(mount);
    }
    static_tf_.sendTransform(mounts);
    map_pub_.publish(ToOccupancyGrid(sim_->world().grid, kWorldFrame));
    std_msgs::String starts_msg;
    starts_msg.data = FormatStartPoses(starts);
    starts_pub_.publish(starts_msg);
    nh_.setParam(kStartPosesParam, starts_msg.data);
    services_.push_back(nh_.advertiseService(kPauseService, &SimulatorNode::OnPause, this));
    services_.push_back(nh_.advertiseService(kResumeService, &SimulatorNode::OnResume, this));
    services_.push_back(nh_.advertiseService(kResetService, &SimulatorNode::OnReset, this));
    services_.push_back(nh_.advertiseService(kStepService, &SimulatorNode::OnStep, this));
    if (lockstep_)
      progress_sub_ = nh_.subscribe(SimProgressReporter::kTopic, 200, &SimulatorNode::OnProgress, this,
                                    ros::TransportHints().tcpNoDelay());
    ROS_INFO("simulator: %d robots in %s, step %.3f s, speed %g%s, %s, seed %llu, starts \"%s\"",
             n, sim_->world().source.c_str(), sim_->options().step_s, speed_,
             speed_ == 0.0 ? " (no pacing)" : "",
             lockstep_ ? ("lockstep with the nodes (lag " + std::to_string(options.sync.lag_s) +
                          " s, timeout " + std::to_string(options.sync.timeout_s) + " s wall)")
                             .c_str()
                       : "no lockstep",
             static_cast<unsigned long long>(sim_->options().seed), starts_msg.data.c_str());
  }

  void Run() {
    ros::CallbackQueue* queue = ros::getGlobalCallbackQueue();
    ResetPacing();
    const ros::WallTime join_deadline = ros::WallTime::now() + ros::WallDuration(join_timeout_s_);
    while (ros::ok()) {
      queue->callAvailable(ros::WallDuration(0.0));
      if (participants_ > 0 && !WaitForJoins(join_deadline, queue)) {
        ResetPacing();
        continue;
      }
      if (paused_) {
        PublishClock();
        queue->callAvailable(ros::WallDuration(0.01));
        ResetPacing();
        continue;
      }
      if (!WaitForProgress(queue)) continue;  // paused while waiting
      StepOnce();
      Pace();
    }
  }

 private:
  struct Publishers {
    ros::Publisher scan, odom, ground_truth, collision;
    sensor_msgs::LaserScan scan_msg;
  };

  void OnCommand(int robot, const geometry_msgs::Twist& msg) {
    std::string reason;
    const auto velocity = FromTwist(msg, &reason);
    if (!velocity) {
      ROS_WARN_THROTTLE(1.0, "simulator: robot_%d: dropped %s", robot, reason.c_str());
      return;
    }
    sim_->SetCommand(robot, *velocity);
  }

  void OnProgress(const coop_explore::SimProgress::ConstPtr& msg) {
    if (msg->node.empty()) {
      ROS_WARN_THROTTLE(5.0, "simulator: dropped a progress report without a node name");
      return;
    }
    if (!msg->process.empty()) processes_[msg->node] = msg->process;
    switch (sync_.Report(msg->node, static_cast<int64_t>(msg->until.toNSec()))) {
      case ProgressSync::ReportOutcome::kJoined:
        ROS_INFO("simulator: lockstep: %s joins (done until %.3f s)", msg->node.c_str(),
                 msg->until.toSec());
        break;
      case ProgressSync::ReportOutcome::kRejoined:
        ROS_WARN("simulator: lockstep: %s is back (done until %.3f s, clock %.3f s)",
                 msg->node.c_str(), msg->until.toSec(), sim_->time_s());
        break;
      case ProgressSync::ReportOutcome::kUpdated:
        break;
    }
  }

  // Lockstep start: false while fewer than lockstep_participants nodes joined and the deadline is
  // ahead (the clock holds, republished for nodes that start late); true from then on.
  bool WaitForJoins(const ros::WallTime& deadline, ros::CallbackQueue* queue) {
    const size_t joined = sync_.ActiveCount();
    const bool late = ros::WallTime::now() >= deadline;
    if (joined >= static_cast<size_t>(participants_) || late) {
      if (late)
        ROS_WARN("simulator: lockstep: only %zu of %d nodes joined within %.0f s (wall): starting "
                 "the clock anyway", joined, participants_, join_timeout_s_);
      else
        ROS_INFO("simulator: lockstep: all %d nodes joined, the clock starts at %.3f s", participants_,
                 sim_->time_s());
      participants_ = 0;
      return true;
    }
    if ((ros::WallTime::now() - last_hold_clock_).toSec() >= 0.1) {
      clock_published_step_ = ~0ull;  // again: a node that connected since has no clock yet
      PublishClock();
      last_hold_clock_ = ros::WallTime::now();
    }
    queue->callAvailable(ros::WallDuration(0.01));
    return false;
  }

  // Lockstep: holds the clock until every active node is done with the work due before the next
  // step (less the lag); drops a node that makes no progress for lockstep_timeout_s (wall).
  // False if the simulation was paused meanwhile.
  bool WaitForProgress(ros::CallbackQueue* queue) {
    if (!lockstep_) return true;
    const int64_t next_ns = static_cast<int64_t>((sim_->stepCount() + 1) * step_ns_);
    if (sync_.MayAdvanceTo(next_ns)) return true;
    PublishClock();  // the nodes' timers due now must fire: they may be what the clock waits for
    const ros::WallTime start = ros::WallTime::now();
    // A participant runs while its process does (a nodelet's manager, or the node itself).
    const auto alive = [this](const std::string& node) {
      const auto process = processes_.find(node);
      return NodeRuns(process != processes_.end() ? process->second : node);
    };
    while (!sync_.MayAdvanceTo(next_ns) && ros::ok() && !paused_) {
      // Which kind of node the clock waits for (the last part of its name: operator, mapper,
      // ...), for the report below: what to make faster for a faster run.
      const std::vector<std::string> holding = sync_.Holding(next_ns);
      std::vector<std::string> slow;
      for (const std::string& node :
           sync_.DropSilent(next_ns, ros::WallTime::now().toSec(), alive, &slow))
        ROS_WARN("simulator: lockstep: %s made no progress for %.1f s (wall) at %.3f s (sim) and "
                 "does not answer (or not for lockstep_live_timeout_s): not waiting for it until "
                 "it reports again",
                 node.c_str(), sync_.options().timeout_s, sim_->time_s());
      for (const std::string& node : slow)
        ROS_WARN("simulator: lockstep: %s made no progress for %.1f s (wall) at %.3f s (sim) but "
                 "still runs: waiting on", node.c_str(), sync_.options().timeout_s, sim_->time_s());
      const ros::WallTime before = ros::WallTime::now();
      queue->callAvailable(ros::WallDuration(0.001));
      const double step_s = (ros::WallTime::now() - before).toSec();
      for (const std::string& node : holding) waited_for_[node.substr(node.rfind('/') + 1)] += step_s;
    }
    waited_s_ += (ros::WallTime::now() - start).toSec();
    if (sim_->time_s() >= next_wait_report_s_) {
      std::string by_kind;
      for (const auto& [kind, waited_s] : waited_for_)
        by_kind += (by_kind.empty() ? "" : ", ") + kind + " " + std::to_string(std::lround(waited_s)) + " s";
      ROS_INFO("simulator: lockstep: at %.0f s (sim) waited %.1f s (wall) for the nodes so far "
               "(held by: %s; several at once count for each), %zu nodes in step", sim_->time_s(),
               waited_s_, by_kind.c_str(), sync_.ActiveCount());
      next_wait_report_s_ = sim_->time_s() + 60.0;
    }
    return !paused_;
  }

  void StepOnce() {
    const std::vector<int> contacts = sim_->Step();
    const ros::Time now = StepTime(sim_->stepCount(), step_ns_);
    if (sim_->stepCount() % clock_every_steps_ == 0) PublishClock();
    for (const int i : contacts) {
      std_msgs::Bool msg;
      msg.data = true;
      publishers_[static_cast<size_t>(i)].collision.publish(msg);
      // Where, how and how near a teammate: the run records keep only counts.
      const RobotStatus& robot = sim_->status(i);
      double nearest_m = std::numeric_limits<double>::infinity();
      int nearest = -1;
      for (int j = 0; j < sim_->robotCount(); ++j) {
        const double d = (sim_->status(j).true_pose.translation() - robot.true_pose.translation()).norm();
        if (j != i && d < nearest_m) {
          nearest_m = d;
          nearest = j;
        }
      }
      char teammate[64] = "";
      if (nearest >= 0)
        std::snprintf(teammate, sizeof(teammate), "; nearest teammate robot_%d %.2f m away", nearest, nearest_m);
      // Where the body touched and how it moved (the contact has stopped it): which part of
      // the robot, and whether the laser could see that spot, tell the avoidance's blind spots.
      const Eigen::Vector2d& touched = robot.contact_point;
      const sim::LaserModel& laser = sim_->spec(i).laser;
      const Eigen::Vector2d in_laser = laser.mount.inverse() * touched;
      const bool in_view = std::abs(std::atan2(in_laser.y(), in_laser.x())) <= 0.5 * laser.fov_rad;
      ROS_INFO("simulator: robot_%d collided (%u so far) at (%.2f, %.2f) heading %.2f rad%s; touched at (%.2f, %.2f) "
               "in base_link (%s the laser's view) driving %.2f m/s, %.2f rad/s",
               i, robot.collisions, robot.true_pose.x, robot.true_pose.y, robot.true_pose.theta, teammate, touched.x(),
               touched.y(), in_view ? "in" : "out of", robot.contact_velocity.linear_mps,
               robot.contact_velocity.angular_rps);
    }
    if (sim_->OdomDue()) PublishOdometry(now);
    for (const int i : sim_->ScansDue()) {
      Publishers& p = publishers_[static_cast<size_t>(i)];
      if (p.scan.getNumSubscribers() == 0) continue;  // nobody listens: save the ray casting
      p.scan_msg.header.stamp = now;
      sim_->Scan(i, &p.scan_msg.ranges);
      p.scan.publish(p.scan_msg);
    }
  }

  // /clock at the current step, unless it is out already.
  void PublishClock() {
    if (clock_published_step_ == sim_->stepCount()) return;
    clock_published_step_ = sim_->stepCount();
    rosgraph_msgs::Clock clock;
    clock.clock = StepTime(sim_->stepCount(), step_ns_);
    clock_pub_.publish(clock);
  }

  void PublishOdometry(const ros::Time& now) {
    tf_msgs_.clear();
    for (int i = 0; i < sim_->robotCount(); ++i) {
      const RobotStatus& s = sim_->status(i);
      Publishers& p = publishers_[static_cast<size_t>(i)];
      p.odom.publish(ToOdometry(s.odom_pose, s.velocity, now, OdomFrame(i), BaseFrame(i)));
      p.ground_truth.publish(ToOdometry(s.true_pose, s.velocity, now, kWorldFrame, BaseFrame(i)));
      geometry_msgs::TransformStamped t;
      t.header.stamp = now;
      t.header.frame_id = OdomFrame(i);
      t.child_frame_id = BaseFrame(i);
      t.transform = ToTransform(s.odom_pose);
      tf_msgs_.push_back(t);
    }
    tf_.sendTransform(tf_msgs_);
  }

  void ResetPacing() {
    pace_wall_ = ros::WallTime::now();
    pace_step_ = sim_->stepCount();
  }

  // Holds the loop to `speed` x real time; never bursts to catch up after falling behind.
  void Pace() {
    if (speed_ <= 0.0) return;
    const double sim_elapsed = (sim_->stepCount() - pace_step_) * sim_->options().step_s;
    const ros::WallTime target = pace_wall_ + ros::WallDuration(sim_elapsed / speed_);
    const ros::WallTime now = ros::WallTime::now();
    if (now < target)
      (target - now).sleep();
    else if ((now - target).toSec() > 0.1)
      ResetPacing();
  }

  bool OnPause(std_srvs::Empty::Request&, std_srvs::Empty::Response&) {
    paused_ = true;
    return true;
  }
  bool OnResume(std_srvs::Empty::Request&, std_srvs::Empty::Response&) {
    paused_ = false;
    ResetPacing();
    return true;
  }
  bool OnReset(std_srvs::Empty::Request&, std_srvs::Empty::Response&) {
    sim_->Reset();  // the clock keeps running: the lockstep goes on
    ROS_INFO("simulator: reset to the start poses");
    return true;
  }
  bool OnStep(StepSimulation::Request& req, StepSimulation::Response& res) {
    if (!paused_) {
      res.success = false;
      res.message = "the simulation is running: call /sim/pause first";
    } else {
      for (uint32_t k = 0; k < req.steps && ros::ok(); ++k) StepOnce();
      PublishClock();
      res.success = true;
      res.message = "advanced " + std::to_string(req.steps) + " steps";
    }
    res.sim_time = StepTime(sim_->stepCount(), step_ns_);
    return true;
  }

  ros::NodeHandle nh_;
  std::unique_ptr<Simulator> sim_;
  const double speed_;
  bool paused_;
  const uint64_t step_ns_;
  const bool lockstep_;
  ProgressSync sync_;
  int participants_;  // still to join before the clock starts (0: not waiting)
  const double join_timeout_s_;
  ros::WallTime last_hold_clock_;
  const uint64_t clock_every_steps_;
  uint64_t clock_published_step_ = ~0ull;
  double waited_s_ = 0.0, next_wait_report_s_ = 60.0;
  std::map<std::string, double> waited_for_;  // wall s the clock waited, by kind of node holding it
  ros::Publisher clock_pub_, map_pub_, starts_pub_;
  std::vector<Publishers> publishers_;
  std::vector<ros::Subscriber> cmd_subs_;
  ros::Subscriber progress_sub_;
  std::map<std::string, std::string> processes_;  // lockstep participant -> the ROS node it runs in
  std::vector<ros::ServiceServer> services_;
  tf2_ros::TransformBroadcaster tf_;
  tf2_ros::StaticTransformBroadcaster static_tf_;
  std::vector<geometry_msgs::TransformStamped> tf_msgs_;
  ros::WallTime pace_wall_;
  uint64_t pace_step_ = 0;
};

}  // namespace
}  // namespace sim
}  // namespace coop_explore

int main(int argc, char** argv) {
  using namespace coop_explore::sim;
  ros::init(argc, argv, "simulator");
  ros::NodeHandle pnh("~");
  NodeOptions options = ReadOptions(pnh);
  std::vector<std::string> problems = options.Validate();
  World world;
  if (problems.empty()) {
    const std::string problem = BuildWorld(&options, &world);
    if (!problem.empty()) problems.push_back(problem);
  }
  if (!problems.empty()) {
    for (const std::string& p : problems) ROS_FATAL("simulator: %s", p.c_str());
    ROS_FATAL("simulator: refusing to start");
    return 1;
  }
  auto sim = std::make_unique<Simulator>(world, options.sim);
  SimulatorNode node(std::move(sim), options);
  node.Run();
  return 0;
}
