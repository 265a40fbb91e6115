// gateway: carries a robot's keyframes and state to the team channel and the team's to the robot,
// through the radio model (simulation; off by default = perfect links).
#include <map>
#include <memory>
#include <optional>
#include <queue>
#include <set>

#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>

#include "coop_explore/LinkStatistics.h"
#include "coop_explore/LocalizedScan.h"
#include "coop_explore/RobotState.h"
#include "coop_explore/TeamSync.h"
#include "coop_explore/common/ros/clock_timer.h"
#include "coop_explore/common/ros/node_runner.h"
#include "coop_explore/gateway/gateway_options.h"
#include "coop_explore/gateway/radio_model.h"
#include "coop_explore/gateway/team_channel.h"
#include "conversions.h"
#include "gateway_topics.h"

namespace coop_explore {
namespace gateway {
namespace {

constexpr size_t kMaxAnnouncedHoles = 200;

struct LinkCounters {
  uint64_t delivered = 0, dropped = 0, delayed = 0, bytes = 0;
  ros::Time last_heard;
};

class GatewayNode {
 public:
  GatewayNode(ros::NodeHandle nh, const GatewayOptions& options)
      : options_(options),
        radio_(options.radio, options.seed),
        sequencer_(options.team_size, options.max_buffered_per_sender),
        latest_(options.team_size),
        links_(options.team_size),
        positions_(options.team_size) {
    keyframes_in_ = nh.advertise<coop_explore::LocalizedScan>(topics::kKeyframesIn, 100);
    team_states_ = nh.advertise<coop_explore::RobotState>(topics::kTeamStatesLocal, 20);
    link_statistics_ = nh.advertise<coop_explore::LinkStatistics>(topics::kLinkStatistics, 20);
    team_keyframes_ = nh.advertise<coop_explore::LocalizedScan>(topics::kTeamKeyframes, 200);
    team_states_out_ = nh.advertise<coop_explore::RobotState>(topics::kTeamStates, 20);
    team_sync_ = nh.advertise<coop_explore::TeamSync>(topics::kTeamSync, 50);
    const ros::TransportHints hints = ros::TransportHints().tcpNoDelay();
    subs_.push_back(nh.subscribe(topics::kKeyframesOut, 200, &GatewayNode::OnLocalKeyframe, this, hints));
    subs_.push_back(nh.subscribe(topics::kState, 20, &GatewayNode::OnLocalState, this, hints));
    subs_.push_back(nh.subscribe(topics::kTeamKeyframes, 1000, &GatewayNode::OnTeamKeyframe, this, hints));
    subs_.push_back(nh.subscribe(topics::kTeamStates, 100, &GatewayNode::OnTeamState, this, hints));
    subs_.push_back(nh.subscribe(topics::kTeamSync, 200, &GatewayNode::OnTeamSync, this, hints));
    if (options_.radio.enabled) {
      subs_.push_back(nh.subscribe(topics::kSimMap, 1, &GatewayNode::OnSimMap, this));
      for (uint32_t j = 0; j < options_.team_size; ++j) {
        subs_.push_back(nh.subscribe<nav_msgs::Odometry>(
            topics::GroundTruth(j), 5,
            [this, j](const nav_msgs::Odometry::ConstPtr& msg) { OnGroundTruth(j, *msg); }));
      }
      delivery_timer_.emplace(nh, ros::Duration(0.01), [this](const ros::TimerEvent&) {
        DeliverDue();
      });
    }
    // ClockTimers: ros::Timer polls every 1 ms of wall time under sim time.
    sync_timer_.emplace(nh, ros::Duration(options_.sync_period_s),
                        [this](const ros::TimerEvent&) { OnSyncTimer(); });
    statistics_timer_.emplace(nh, ros::Duration(options_.statistics_period_s),
                              [this](const ros::TimerEvent&) { PublishStatistics(); });
  }

 private:
  using Action = std::function<void()>;
  struct Pending {
    double at_s;
    uint64_t order;
    Action action;
    bool operator>(const Pending& o) const {
      return at_s != o.at_s ? at_s > o.at_s : order > o.order;
    }
  };

  // ---- local side ----
  void OnLocalKeyframe(const coop_explore::LocalizedScan::ConstPtr& msg) {
    std::string reason;
    if (msg->robot_id != options_.robot_id) {
      ROS_WARN_THROTTLE(5.0, "gateway %u: dropped a local keyframe of robot %u (not ours)",
                        options_.robot_id, msg->robot_id);
      return;
    }
    if (!CheckKeyframe(*msg, options_.team_size, &reason)) {
      ROS_WARN_THROTTLE(5.0, "gateway %u: dropped a local keyframe: %s", options_.robot_id,
                        reason.c_str());
      return;
    }
    if (!history_.emplace(msg->seq, msg).second) {
      ROS_WARN_THROTTLE(5.0, "gateway %u: dropped a second local keyframe with seq %u",
                        options_.robot_id, msg->seq);
      return;
    }
    own_holes_.erase(msg->seq);
    if (msg->seq > own_next_seq_) {
      ROS_WARN_THROTTLE(5.0, "gateway %u: our mapper's keyframes %u..%u never reached the "
                        "gateway; the team will skip them", options_.robot_id, own_next_seq_,
                        msg->seq - 1);
      for (uint32_t seq = own_next_seq_; seq < msg->seq; ++seq) own_holes_.insert(seq);
    }
    own_next_seq_ = std::max(own_next_seq_, msg->seq + 1);
    team_keyframes_.publish(msg);
  }

  void OnLocalState(const coop_explore::RobotState::ConstPtr& msg) {
    std::string reason;
    if (msg->robot_id != options_.robot_id || !CheckState(*msg, options_.team_size, &reason)) {
      ROS_WARN_THROTTLE(5.0, "gateway %u: dropped a local state of robot %u %s",
                        options_.robot_id, msg->robot_id, reason.c_str());
      return;
    }
    team_states_out_.publish(msg);
  }

  // ---- team side ----
  // The radio decides whether a message of `bytes` from `from` reaches us; runs `deliver` then.
  void Receive(uint32_t from, size_t bytes, Action deliver) {
    const double now_s = ros::Time::now().toSec();
    const RadioDecision d =
        radio_.Decide(from, options_.robot_id, positions_[from], positions_[options_.robot_id],
                      bytes, now_s);
    LinkCounters& link = links_[from];
    if (d.outcome != RadioOutcome::kDelivered) {
      ++link.dropped;
      if (d.outcome == RadioOutcome::kNoGroundTruth) {
        ROS_WARN_THROTTLE(5.0, "gateway %u: no ground truth pose yet; radio drops messages",
                          options_.robot_id);
      }
      return;
    }
    ++link.delivered;
    link.bytes += bytes;
    if (d.delayed) ++link.delayed;
    if (!options_.radio.enabled || d.deliver_at_s <= now_s) {
      link.last_heard = ros::Time::now();
      deliver();
      return;
    }
    pending_.push(Pending{d.deliver_at_s, order_++, [this, from, deliver]() {
                            links_[from].last_heard = ros::Time::now();
                            deliver();
                          }});
  }

  void DeliverDue() {
    const double now_s = ros::Time::now().toSec();
    while (!pending_.empty() && pending_.top().at_s <= now_s) {
      Action action = pending_.top().action;
      pending_.pop();
      action();
    }
  }

  void OnTeamKeyframe(const coop_explore::LocalizedScan::ConstPtr& msg) {
    if (msg->robot_id == options_.robot_id) return;  // our own, never echoed back
    std::string reason;
    if (!CheckKeyframe(*msg, options_.team_size, &reason)) {
      ROS_WARN_THROTTLE(5.0, "gateway %u: dropped a team keyframe: %s", options_.robot_id,
                        reason.c_str());
      return;
    }
    Receive(msg->robot_id, ros::serialization::serializationLength(*msg), [this, msg]() {
      std::vector<coop_explore::LocalizedScan::ConstPtr> ready;
      const OfferResult r = sequencer_.Offer(msg->robot_id, msg->seq, msg, &ready);
      if (r == OfferResult::kTooFarAhead) {
        ROS_WARN_THROTTLE(5.0, "gateway %u: keyframe %u of robot %u is too far ahead; "
                          "it will be back-filled", options_.robot_id, msg->seq, msg->robot_id);
      }
      for (const auto& k : ready) keyframes_in_.publish(k);
    });
  }

  void OnTeamState(const coop_explore::RobotState::ConstPtr& msg) {
    if (msg->robot_id == options_.robot_id) return;
    std::string reason;
    if (!CheckState(*msg, options_.team_size, &reason)) {
      ROS_WARN_THROTTLE(5.0, "gateway %u: dropped a team state: %s", options_.robot_id,
                        reason.c_str());
      return;
    }
    Receive(msg->robot_id, ros::serialization::serializationLength(*msg), [this, msg]() {
      const double age_s = (ros::Time::now() - msg->header.stamp).toSec();
      if (age_s > options_.state_max_age_s) return;
      if (latest_.Offer(msg->robot_id, msg->header.stamp.toSec())) team_states_.publish(msg);
    });
  }

  void OnTeamSync(const coop_explore::TeamSync::ConstPtr& msg) {
    if (msg->robot_id == options_.robot_id || msg->robot_id >= options_.team_size) return;
    if (msg->type == coop_explore::TeamSync::REQUEST && msg->peer != options_.robot_id) return;
    if (msg->type != coop_explore::TeamSync::REQUEST &&
        msg->type != coop_explore::TeamSync::ANNOUNCE) {
      ROS_WARN_THROTTLE(5.0, "gateway %u: team sync of unknown type %u", options_.robot_id,
                        msg->type);
      return;
    }
    Receive(msg->robot_id, ros::serialization::serializationLength(*msg), [this, msg]() {
      if (msg->type == coop_explore::TeamSync::ANNOUNCE) {
        sequencer_.Announce(msg->robot_id, msg->next_seq);
        std::vector<coop_explore::LocalizedScan::ConstPtr> ready;
        for (const uint32_t seq : msg->seqs) {
          if (seq < msg->next_seq) sequencer_.Skip(msg->robot_id, seq, &ready);
        }
        for (const auto& k : ready) keyframes_in_.publish(k);
        return;
      }
      size_t resent = 0;
      for (const uint32_t seq : msg->seqs) {
        if (resent >= options_.max_backfill_per_request) break;
        const auto it = history_.find(seq);
        if (it == history_.end()) continue;
        team_keyframes_.publish(it->second);
        ++resent;
      }
    });
  }

  void OnSyncTimer() {
    coop_explore::TeamSync announce;
    announce.type = coop_explore::TeamSync::ANNOUNCE;
    announce.robot_id = options_.robot_id;
    announce.next_seq = own_next_seq_;
    for (const uint32_t seq : own_holes_) {
      if (announce.seqs.size() >= kMaxAnnouncedHoles) break;
      announce.seqs.push_back(seq);
    }
    team_sync_.publish(announce);
    for (uint32_t j = 0; j < options_.team_size; ++j) {
      if (j == options_.robot_id) continue;
      const std::vector<uint32_t> missing = sequencer_.Missing(j, options_.max_backfill_per_request);
      if (missing.empty()) continue;
      coop_explore::TeamSync request;
      request.type = coop_explore::TeamSync::REQUEST;
      request.robot_id = options_.robot_id;
      request.peer = j;
      request.seqs = missing;
      team_sync_.publish(request);
    }
  }

  void OnGroundTruth(uint32_t robot, const nav_msgs::Odometry& msg) {
    positions_[robot] = PositionFromOdometry(msg);
  }

  void OnSimMap(const nav_msgs::OccupancyGrid::ConstPtr& msg) {
    std::string error;
    std::optional<OccupancyGrid> grid = FromOccupancyGridMsg(*msg, &error);
    if (!grid) {
      ROS_WARN_THROTTLE(5.0, "gateway %u: ignored /sim/map: %s", options_.robot_id, error.c_str());
      return;
    }
    radio_.SetWalls(std::move(*grid));
  }

  void PublishStatistics() {
    for (uint32_t j = 0; j < options_.team_size; ++j) {
      if (j == options_.robot_id) continue;
      const LinkCounters& c = links_[j];
      coop_explore::LinkStatistics s;
      s.header.stamp = ros::Time::now();
      s.from_robot = j;
      s.to_robot = options_.robot_id;
      s.delivered = c.delivered;
      s.dropped = c.dropped;
      s.delayed = c.delayed;
      s.bytes = c.bytes;
      const uint64_t total = c.delivered + c.dropped;
      s.loss_rate = total ? static_cast<double>(c.dropped) / total : 0.0;
      s.round_trip_s = 2.0 * options_.radio.latency_s;
      s.last_heard = c.last_heard;
      link_statistics_.publish(s);
    }
  }

  const GatewayOptions options_;
  RadioModel radio_;
  KeyframeSequencer<coop_explore::LocalizedScan::ConstPtr> sequencer_;
  LatestWins latest_;
  std::vector<LinkCounters> links_;
  std::vector<std::optional<Eigen::Vector2d>> positions_;
  std::map<uint32_t, coop_explore::LocalizedScan::ConstPtr> history_;  // our keyframes, by seq
  uint32_t own_next_seq_ = 0;
  std::set<uint32_t> own_holes_;  // seqs below own_next_seq_ our mapper's topic never delivered
  std::priority_queue<Pending, std::vector<Pending>, std::greater<Pending>> pending_;
  uint64_t order_ = 0;
  ros::Publisher keyframes_in_, team_states_, link_statistics_, team_keyframes_, team_states_out_,
      team_sync_;
  std::vector<ros::Subscriber> subs_;
  std::optional<ClockTimer> delivery_timer_, sync_timer_, statistics_timer_;
};

}  // namespace
}  // namespace gateway

std::shared_ptr<void> CreateGatewayNode(ros::NodeHandle nh, ros::NodeHandle pnh) {
  using namespace gateway;
  std::vector<std::string> problems;
  const GatewayOptions options = ReadGatewayOptions(*MakeRosParamReader(pnh), &problems);
  for (const std::string& p : options.Validate()) problems.push_back(p);
  if (!problems.empty()) {
    ROS_FATAL("gateway: refusing to start:%s", JoinProblems(problems).c_str());
    return nullptr;
  }
  auto node = std::make_shared<GatewayNode>(nh, options);
  ROS_INFO("gateway %u of %u: radio model %s", options.robot_id, options.team_size,
           options.radio.enabled ? "on" : "off (perfect links)");
  return node;
}

class GatewayNodelet : public FactoryNodelet<CreateGatewayNode> {};

}  // namespace coop_explore

PLUGINLIB_EXPORT_CLASS(coop_explore::GatewayNodelet, nodelet::Nodelet)
