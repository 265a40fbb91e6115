#ifndef COOP_EXPLORE_COMMON_ROS_CLOCK_TIMER_H_
#define COOP_EXPLORE_COMMON_ROS_CLOCK_TIMER_H_

// A periodic timer on ROS time that does not poll (ROS side). Under /use_sim_time, roscpp's
// ros::Timer thread (TimerManager) wakes every 1 ms of wall time whether the clock moved or not:
// about 0.025 cores per node on the 2-core machine, 0.5 cores for a 5-robot team of 20 nodes,
// paid in wall time, so it is what limits a fast simulation. A ClockTimer is driven by /clock
// instead: a subscription on the node's callback queue, which fires the callback when a /clock
// message reaches its next expected time. On wall time (real robots) it is a plain ros::Timer.
//
// The schedule is ros::Timer's (common/periodic_schedule.h): the first call one period after
// creation, then every period. The TimerEvent has the same fields (current_real is the /clock
// time that fired it). A process polls as soon as any
// ros::Timer exists in it (actionlib servers make one unless actionlib_status_frequency is 0),
// so a node gains only when all its timers are ClockTimers. Not thread-safe: use it from the
// node's spinner thread (ros::spin).

#include <cstdint>
#include <functional>
#include <utility>

#include <ros/ros.h>
#include <rosgraph_msgs/Clock.h>

#include "coop_explore/common/periodic_schedule.h"

namespace coop_explore {

class ClockTimer {
 public:
  using Callback = std::function<void(const ros::TimerEvent&)>;

  // Precondition: period > 0.
  ClockTimer(ros::NodeHandle nh, const ros::Duration& period, Callback callback)
      : callback_(std::move(callback)),
        schedule_(period.toNSec(), static_cast<int64_t>(ros::Time::now().toNSec())) {
    if (ros::Time::isSystemTime()) {
      timer_ = nh.createTimer(period, callback_);
      return;
    }
    // /clock is global; tcpNoDelay: a small message, often the one the lockstep waits on.
    clock_sub_ = nh.subscribe<rosgraph_msgs::Clock>(
        "/clock", 10, [this](const rosgraph_msgs::Clock::ConstPtr& msg) { OnClock(msg->clock); },
        ros::VoidConstPtr(), ros::TransportHints().tcpNoDelay());
  }
  // Neither copied nor moved: the subscription's callback holds `this`.
  ClockTimer(const ClockTimer&) = delete;
  ClockTimer& operator=(const ClockTimer&) = delete;

 private:
  void OnClock(const ros::Time& now) {
    schedule_.Advance(static_cast<int64_t>(now.toNSec()), [this](const PeriodicSchedule::Tick& t) {
      ros::TimerEvent event;
      event.last_expected.fromNSec(static_cast<uint64_t>(t.last_expected_ns));
      event.last_real.fromNSec(static_cast<uint64_t>(t.last_real_ns));
      event.current_expected.fromNSec(static_cast<uint64_t>(t.current_expected_ns));
      event.current_real.fromNSec(static_cast<uint64_t>(t.current_real_ns));
      callback_(event);
    });
  }

  Callback callback_;
  PeriodicSchedule schedule_;
  ros::Timer timer_;  // on wall time
  ros::Subscriber clock_sub_;
};

}  // namespace coop_explore

#endif  // COOP_EXPLORE_COMMON_ROS_CLOCK_TIMER_H_
