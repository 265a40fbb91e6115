// The mapper node of one robot (namespace robot_<id>): a thin ROS adapter around mapper::Mapper.
#include <deque>
#include <memory>
#include <optional>
#include <sstream>

#include <coop_explore/LocalizedScan.h>
#include <coop_explore/MapperStatus.h>
#include <nav_msgs/GetMap.h>
#include <nav_msgs/OccupancyGrid.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>
#include <sensor_msgs/LaserScan.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_broadcaster.h>
#include <tf2_ros/transform_listener.h>
#include <visualization_msgs/MarkerArray.h>

#include "conversions.h"
#include "coop_explore/common/ros/clock_timer.h"
#include "coop_explore/common/ros/node_runner.h"
#include "coop_explore/common/ros/sim_progress.h"
#include "coop_explore/mapper/mapper.h"
#include "coop_explore/mapper/mapper_options_io.h"
#include "node_constants.h"

namespace coop_explore {
namespace mapper {
namespace {

constexpr double kWarnPeriodS = 5.0;

class MapperNode {
 public:
  MapperNode(ros::NodeHandle nh, const std::string& name, const MapperOptions& options,
             const MapperNodeOptions& node_options, int robot_id, std::vector<Pose2D> starts,
             std::unique_ptr<Mapper> mapper)
      : nh_(nh),
        options_(options),
        node_options_(node_options),
        robot_id_(robot_id),
        starts_(std::move(starts)),
        odom_frame_(OdomFrame(robot_id)),
        base_frame_(BaseFrame(robot_id)),
        mapper_(std::move(mapper)),
        // On the node's own queue, no thread of its own: nothing here waits for tf (scans wait in
        // pending_scans_), and a team in one process saves a thread wakeup per tf message.
        tf_listener_(tf_buffer_, nh_, /*spin_thread=*/false),
        progress_(nh_, name) {
    map_pub_ = nh_.advertise<nav_msgs::OccupancyGrid>(kMapTopic, 1, true);
    // Latched: a gateway that subscribes late still gets the last keyframe (it dedups by seq and
    // announces the seqs it never got as holes).
    keyframes_pub_ = nh_.advertise<coop_explore::LocalizedScan>(kKeyframesOutTopic, 100, /*latch=*/true);
    graph_pub_ = nh_.advertise<visualization_msgs::MarkerArray>(kGraphTopic, 1, true);
    status_pub_ = nh_.advertise<coop_explore::MapperStatus>(kStatusTopic, 10, true);
    // No Nagle delay (up to 40 ms wall per message, sim time in lockstep).
    const ros::TransportHints hints = ros::TransportHints().tcpNoDelay();
    scan_sub_ = nh_.subscribe(kScanTopic, 20, &MapperNode::OnScan, this, hints);
    keyframes_sub_ = nh_.subscribe(kKeyframesInTopic, 500, &MapperNode::OnKeyframe, this, hints);
    get_map_srv_ = nh_.advertiseService(kGetMapService, &MapperNode::OnGetMap, this);
    // ClockTimers: ros::Timer polls every 1 ms of wall time under sim time.
    tf_timer_.emplace(nh_, ros::Duration(node_options_.tf_publish_period_s),
                      [this](const ros::TimerEvent& e) { OnTfTimer(e); });
    map_timer_.emplace(nh_, map_check_period_, [this](const ros::TimerEvent& e) { OnMapTimer(e); });
    status_timer_.emplace(nh_, ros::Duration(node_options_.status_period_s),
                          [this](const ros::TimerEvent& e) { OnStatusTimer(e); });
    PublishStatus();
    ROS_INFO("mapper of robot %d: team of %zu, keyframes every %.2f m / %.2f rad, map at %.3f m",
             robot_id_, starts_.size(), options_.keyframes.min_travel_distance_m,
             options_.keyframes.min_travel_heading_rad, options_.grid.resolution_m);
  }

 private:
  // A clock jump backwards (simulator reset) restarts mapping from the start poses.
  bool CheckClock() {
    const ros::Time now = ros::Time::now();
    if (!last_now_.isZero() && now + ros::Duration(node_options_.clock_jump_back_s) < last_now_) {
      ROS_WARN("mapper %d: the clock jumped back from %.3f to %.3f s: resetting the map", robot_id_,
               last_now_.toSec(), now.toSec());
      mapper_ = std::make_unique<Mapper>(options_, robot_id_, starts_);
      tf_buffer_.clear();
      pending_scans_.clear();
      last_map_revision_ = ~0ull;
      last_map_publish_ = ros::Time(0);
      last_graph_revision_ = ~0ull;
      last_now_ = now;
      PublishStatus();
      return true;
    }
    last_now_ = now;
    return false;
  }

  void OnScan(const sensor_msgs::LaserScan::ConstPtr& msg) {
    // Lockstep (simulation): done with this scan when OnScan returns, also if it still waits for
    // its tf (the tf comes with the clock's next steps; holding the clock for it stalled the run
    // whenever a scan never got one). Older scans waiting for tf are handled first, in here.
    const auto progress = progress_.DoneWhenReturning("scan", SimProgressReporter::NextScan(*msg));
    CheckClock();
    const ros::Time now = ros::Time::now();
    if (msg->header.stamp + ros::Duration(node_options_.max_scan_age_s) < now) {
      ROS_WARN_THROTTLE(kWarnPeriodS, "mapper %d: dropping a stale scan (stamp %.3f s, now %.3f s)",
                        robot_id_, msg->header.stamp.toSec(), now.toSec());
      return;
    }
    if (msg->header.stamp > now + ros::Duration(node_options_.max_scan_future_s)) {
      ROS_WARN_THROTTLE(kWarnPeriodS, "mapper %d: dropping a scan from the future (stamp %.3f s, now %.3f s)",
                        robot_id_, msg->header.stamp.toSec(), now.toSec());
      return;
    }
    if (msg->header.frame_id.empty()) {
      ROS_WARN_THROTTLE(kWarnPeriodS, "mapper %d: dropping a scan without frame_id", robot_id_);
      return;
    }
    pending_scans_.push_back(msg);
    while (pending_scans_.size() > 10) pending_scans_.pop_front();
    ProcessPendingScans();
  }

  // Scans wait (up to tf_timeout_s) for odom -> base_link at their stamp.
  void ProcessPendingScans() {
    const ros::Time now = ros::Time::now();
    while (!pending_scans_.empty()) {
      const auto msg = pending_scans_.front();
      std::string error;
      if (!tf_buffer_.canTransform(odom_frame_, base_frame_, msg->header.stamp, &error) ||
          !tf_buffer_.canTransform(base_frame_, msg->header.frame_id, ros::Time(0), &error)) {
        if (msg->header.stamp + ros::Duration(node_options_.tf_timeout_s) < now) {
          ROS_WARN_THROTTLE(kWarnPeriodS, "mapper %d: dropping a scan: no tf %s -> %s at %.3f s: %s",
                            robot_id_, odom_frame_.c_str(), msg->header.frame_id.c_str(),
                            msg->header.stamp.toSec(), error.c_str());
          pending_scans_.pop_front();
          continue;
        }
        return;  // wait for tf
      }
      pending_scans_.pop_front();
      HandleScan(*msg);
    }
  }

  void HandleScan(const sensor_msgs::LaserScan& msg) {
    std::optional<Pose2D> odom, offset;
    try {
      odom = FromTransform(tf_buffer_.lookupTransform(odom_frame_, base_frame_, msg.header.stamp).transform);
      offset = FromTransform(tf_buffer_.lookupTransform(base_frame_, msg.header.frame_id, ros::Time(0)).transform);
    } catch (const tf2::TransformException& e) {
      ROS_WARN_THROTTLE(kWarnPeriodS, "mapper %d: dropping a scan: %s", robot_id_, e.what());
      return;
    }
    if (!odom || !offset) {
      ROS_WARN_THROTTLE(kWarnPeriodS, "mapper %d: dropping a scan: non-finite tf", robot_id_);
      return;
    }
    std::string reason;
    auto scan = FromLaserScan(msg, &reason);
    if (!scan) {
      ROS_WARN_THROTTLE(kWarnPeriodS, "mapper %d: dropping a scan: %s", robot_id_, reason.c_str());
      return;
    }
    laser_frame_ = msg.header.frame_id;
    std::string problem;
    const auto keyframe = mapper_->AddOwnScan(std::move(*scan), msg.header.stamp.toSec(), *odom, *offset, &problem);
    if (!problem.empty()) {
      ROS_WARN_THROTTLE(kWarnPeriodS, "mapper %d: dropping a scan: %s", robot_id_, problem.c_str());
      return;
    }
    if (!keyframe) return;
    keyframes_pub_.publish(ToLocalizedScan(*keyframe, laser_frame_));
    PublishTf();
    PublishStatus();
  }

  void OnKeyframe(const coop_explore::LocalizedScan::ConstPtr& msg) {
    CheckClock();
    std::string reason;
    auto keyframe = FromLocalizedScan(*msg, &reason);
    if (!keyframe) {
      ROS_WARN_THROTTLE(kWarnPeriodS, "mapper %d: dropping keyframe %u of robot %u: %s", robot_id_,
                        msg->seq, msg->robot_id, reason.c_str());
      return;
    }
    const AddResult result = mapper_->AddTeamKeyframe(std::move(*keyframe));
    switch (result.outcome) {
      case KeyframeOutcome::kAdded:
        PublishStatus();
        break;
      case KeyframeOutcome::kDuplicate:
        ROS_DEBUG("mapper %d: duplicate keyframe: %s", robot_id_, result.detail.c_str());
        break;
      default:
        ROS_WARN_THROTTLE(kWarnPeriodS, "mapper %d: dropping keyframe %u of robot %u (%s): %s", robot_id_,
                          msg->seq, msg->robot_id, ToString(result.outcome), result.detail.c_str());
    }
  }

  void PublishTf() {
    const ros::Time now = ros::Time::now();
    if (now.isZero()) return;  // no /clock yet
    if (now == last_tf_stamp_) return;  // tf2 would warn about a repeated stamp
    last_tf_stamp_ = now;
    tf_broadcaster_.sendTransform(ToTransformStamped(mapper_->MapToOdom(), kMapFrame, odom_frame_, now));
  }

  void OnTfTimer(const ros::TimerEvent&) {
    if (CheckClock()) return;
    PublishTf();
    ProcessPendingScans();
  }

  void OnMapTimer(const ros::TimerEvent& event) {
    const auto progress = progress_.DoneWhenReturning("map", event.current_expected + map_check_period_);
    const ros::Time now = ros::Time::now();
    if (mapper_->mapRevision() != last_map_revision_ &&
        (last_map_publish_.isZero() || now >= last_map_publish_ + ros::Duration(node_options_.map_publish_period_s) ||
         now < last_map_publish_)) {
      last_map_revision_ = mapper_->mapRevision();
      last_map_publish_ = now;
      const OccupancyGrid grid = mapper_->Map();
      if (grid.geometry.size() > 0) map_pub_.publish(ToOccupancyGridMsg(grid, kMapFrame, now));
    }
    if (mapper_->graphRevision() != last_graph_revision_ &&
        (last_graph_publish_.isZero() || now >= last_graph_publish_ + ros::Duration(node_options_.graph_publish_period_s) ||
         now < last_graph_publish_) &&
        graph_pub_.getNumSubscribers() > 0) {
      last_graph_revision_ = mapper_->graphRevision();
      last_graph_publish_ = now;
      graph_pub_.publish(ToGraphMarkers(mapper_->Nodes(), mapper_->Edges(), kMapFrame, now));
    }
  }

  void OnStatusTimer(const ros::TimerEvent&) { PublishStatus(); }

  void PublishStatus() {
    status_pub_.publish(ToStatusMsg(mapper_->Stats(), robot_id_, ros::Time::now()));
  }

  bool OnGetMap(nav_msgs::GetMap::Request&, nav_msgs::GetMap::Response& res) {
    res.map = ToOccupancyGridMsg(mapper_->Map(), kMapFrame, ros::Time::now());
    return true;
  }

  ros::NodeHandle nh_;
  const MapperOptions options_;
  const MapperNodeOptions node_options_;
  const int robot_id_;
  const std::vector<Pose2D> starts_;
  const std::string odom_frame_, base_frame_;
  const ros::Duration map_check_period_{std::min(0.1, node_options_.map_publish_period_s)};
  std::string laser_frame_;
  std::unique_ptr<Mapper> mapper_;
  tf2_ros::Buffer tf_buffer_;
  tf2_ros::TransformListener tf_listener_;
  tf2_ros::TransformBroadcaster tf_broadcaster_;
  ros::Publisher map_pub_, keyframes_pub_, graph_pub_, status_pub_;
  ros::Subscriber scan_sub_, keyframes_sub_;
  ros::ServiceServer get_map_srv_;
  std::optional<ClockTimer> tf_timer_, map_timer_, status_timer_;
  std::deque<sensor_msgs::LaserScan::ConstPtr> pending_scans_;
  ros::Time last_now_, last_tf_stamp_, last_map_publish_, last_graph_publish_;
  uint64_t last_map_revision_ = ~0ull;
  uint64_t last_graph_revision_ = ~0ull;
  SimProgressReporter progress_;
};

// Reads robot_id, starts and the numeric options from the private namespace; lists every problem.
bool ReadParameters(const ros::NodeHandle& pnh, int* robot_id, std::vector<Pose2D>* starts,
                    MapperOptions* options, MapperNodeOptions* node_options,
                    std::vector<std::string>* problems) {
  XmlRpc::XmlRpcValue all;
  std::map<std::string, double> values;
  if (pnh.getParam("", all) && all.getType() == XmlRpc::XmlRpcValue::TypeStruct) {
    for (auto it = all.begin(); it != all.end(); ++it) {
      const std::string& name = it->first;
      if (name == "robot_id" || name == "starts") continue;
      XmlRpc::XmlRpcValue& v = it->second;
      if (v.getType() == XmlRpc::XmlRpcValue::TypeInt) {
        values[name] = static_cast<int>(v);
      } else if (v.getType() == XmlRpc::XmlRpcValue::TypeDouble) {
        values[name] = static_cast<double>(v);
      } else if (v.getType() == XmlRpc::XmlRpcValue::TypeBoolean) {
        values[name] = static_cast<bool>(v) ? 1.0 : 0.0;
      } else {
        problems->push_back("parameter '" + name + "' must be a number");
      }
    }
  }
  const auto set = SetMapperParameters(values, options, node_options);
  problems->insert(problems->end(), set.begin(), set.end());
  if (!pnh.getParam("robot_id", *robot_id)) problems->push_back("parameter 'robot_id' (int) is required");
  std::string text;
  if (!pnh.getParam("starts", text)) {
    problems->push_back("parameter 'starts' (\"x y yaw; x y yaw; ...\") is required");
  } else {
    std::string error;
    const auto parsed = ParseStartPoses(text, &error);
    if (!parsed) {
      problems->push_back("parameter 'starts': " + error);
    } else {
      *starts = *parsed;
      if (*robot_id < 0 || *robot_id >= static_cast<int>(starts->size()))
        problems->push_back("robot_id " + std::to_string(*robot_id) + " is not in the team of " +
                            std::to_string(starts->size()) + " start poses");
    }
  }
  const auto a = options->Validate(), b = node_options->Validate();
  problems->insert(problems->end(), a.begin(), a.end());
  problems->insert(problems->end(), b.begin(), b.end());
  return problems->empty();
}

}  // namespace
}  // namespace mapper

std::shared_ptr<void> CreateMapperNode(ros::NodeHandle nh, ros::NodeHandle pnh) {
  using namespace mapper;
  int robot_id = -1;
  std::vector<Pose2D> starts;
  MapperOptions options;
  MapperNodeOptions node_options;
  std::vector<std::string> problems;
  if (!ReadParameters(pnh, &robot_id, &starts, &options, &node_options, &problems)) {
    std::ostringstream text;
    for (const auto& p : problems) text << "\n  - " << p;
    ROS_FATAL("mapper: refusing to start, bad parameters:%s", text.str().c_str());
    return nullptr;
  }
  auto mapper = std::make_unique<Mapper>(options, robot_id, starts);
  return std::make_shared<MapperNode>(nh, pnh.getNamespace(), options, node_options, robot_id, starts,
                                      std::move(mapper));
}

class MapperNodelet : public FactoryNodelet<CreateMapperNode> {};

}  // namespace coop_explore

PLUGINLIB_EXPORT_CLASS(coop_explore::MapperNodelet, nodelet::Nodelet)
