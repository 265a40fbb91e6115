#ifndef COOP_EXPLORE_COMMON_ROS_SIM_PROGRESS_H_
#define COOP_EXPLORE_COMMON_ROS_SIM_PROGRESS_H_

// The robot nodes' half of the simulator's lockstep (ROS side; the simulator's half is
// include/coop_explore/sim/progress_sync.h). One instance per node. Every piece of work that must
// keep up with the simulated clock is a stream, e.g. "scan" (the operator's and the mapper's
// scans), "control" (the navigator's control cycle), "map" (the mapper's map publication); after
// each piece of work the node calls Done(stream, until) with the sim time of its next work on that
// stream (a scan's stamp + scan_time, a timer's expected time + period). The node's progress, the
// minimum over its streams, goes out on /sim/progress (latched, only when it changes), and the
// simulator does not advance the clock more than its lag past the slowest node.
//
// Only in simulation: enabled when /use_sim_time and /sim/lockstep are both true (set by
// launch/simulator.launch); otherwise every call is a no-op, so real robots never publish it.
// Until its first Done() a node reports the clock at start-up + kStartupGraceS, the time by which
// it must have had its first input. Not thread-safe: call it from the node's spinner thread (or
// its nodelet's callback queue).

#include <cmath>
#include <cstdint>
#include <map>
#include <string>
#include <utility>

#include <ros/ros.h>
#include <sensor_msgs/LaserScan.h>

#include "coop_explore/SimProgress.h"

namespace coop_explore {

class SimProgressReporter {
 public:
  static constexpr const char* kTopic = "/sim/progress";
  static constexpr const char* kEnableParam = "/sim/lockstep";
  static constexpr double kStartupGraceS = 1.0;
  static constexpr uint32_t kQueueSize = 1000;

  // `nh`: the node's handle (its callback queue serves the connection callback below); `name`: the
  // node's name in the lockstep, unique in the team: its private namespace ("/robot_0/mapper"),
  // which is the node's name when it runs as a process and the nodelet's name in a manager.
  SimProgressReporter(ros::NodeHandle nh, std::string name) {
    bool sim_time = false, lockstep = false;
    ros::param::get("/use_sim_time", sim_time);
    ros::param::get(kEnableParam, lockstep);
    enabled_ = sim_time && lockstep;
    if (!enabled_) return;
    msg_.node = std::move(name);
    msg_.process = ros::this_node::getName();
    msg_.until = ros::Time::now() + ros::Duration(kStartupGraceS);
    // Nodelets in one process share one publication: its queue holds the reports of all of them
    // (a dropped report stalls the clock until the timeout), and its latch only the last one, so
    // each reporter sends its own report again to every new subscriber.
    pub_ = nh.advertise<coop_explore::SimProgress>(
        kTopic, kQueueSize, [this](const ros::SingleSubscriberPublisher& link) { link.publish(msg_); },
        ros::SubscriberStatusCallback(), ros::VoidConstPtr(), /*latch=*/true);
    pub_.publish(msg_);
    ROS_INFO("%s: lockstep with the simulator (progress on %s)", msg_.node.c_str(), kTopic);
  }
  SimProgressReporter(const SimProgressReporter&) = delete;
  SimProgressReporter& operator=(const SimProgressReporter&) = delete;

  bool enabled() const { return enabled_; }

  // Calls Done(stream, until) when it goes out of scope, so one line at the top of a callback
  // reports on every return path; Cancel() for a path that leaves the work unfinished.
  class DoneOnExit {
   public:
    DoneOnExit(SimProgressReporter* reporter, std::string stream, const ros::Time& until)
        : reporter_(reporter), stream_(std::move(stream)), until_(until) {}
    DoneOnExit(const DoneOnExit&) = delete;
    DoneOnExit& operator=(const DoneOnExit&) = delete;
    ~DoneOnExit() {
      if (reporter_) reporter_->Done(stream_, until_);
    }
    void Cancel() { reporter_ = nullptr; }

   private:
    SimProgressReporter* reporter_;
    const std::string stream_;
    const ros::Time until_;
  };
  DoneOnExit DoneWhenReturning(std::string stream, const ros::Time& until) {
    return DoneOnExit(enabled_ ? this : nullptr, std::move(stream), until);
  }

  // When the next scan of the laser that sent `scan` is due: its stamp + scan_time (the stamp
  // alone if scan_time is not set).
  static ros::Time NextScan(const sensor_msgs::LaserScan& scan) {
    const double period_s = scan.scan_time;
    if (!(std::isfinite(period_s) && period_s > 0.0 && period_s < 3600.0)) return scan.header.stamp;
    return scan.header.stamp + ros::Duration(period_s);
  }

  // `stream` has done all its work due before `until` (sim time).
  void Done(const std::string& stream, const ros::Time& until) {
    if (!enabled_) return;
    streams_[stream] = until;
    ros::Time low = until;
    for (const auto& entry : streams_)
      if (entry.second < low) low = entry.second;
    if (low == msg_.until) return;
    msg_.until = low;
    pub_.publish(msg_);
  }

 private:
  bool enabled_ = false;
  ros::Publisher pub_;
  coop_explore::SimProgress msg_;
  std::map<std::string, ros::Time> streams_;
};

}  // namespace coop_explore

#endif  // COOP_EXPLORE_COMMON_ROS_SIM_PROGRESS_H_
