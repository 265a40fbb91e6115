#ifndef COOP_EXPLORE_COMMON_ROS_CLOCK_TIMER_H_
#define COOP_EXPLORE_COMMON_ROS_CLOCK_TIMER_H_

// A periodic timer on ROS time that does not poll (ROS side). Under /use_sim_time, roscpp's
// ros::Timer thread (TimerManager) wakes every 1 ms of wall time whether the clock moved or not:
// about 0.025 cores per node on the 2-core machine, 0.5 cores for a 5-robot team of 20 nodes,
// paid in wall time, so it is what limits a fast simulation. A ClockTimer is driven by /clock
// instead. One subscription per process (clock_timer_detail::Dispatcher, on the global callback queue) watches
// every ClockTimer's next expected time and, only when one is due, queues its callback on the
// timer's own callback queue (its node's, or its nodelet's). So a tick of /clock costs one
// callback per process, not one per timer: a simulated team in one process has some 45 timers
// at 5-20 Hz against a 100 Hz clock. On wall time (real robots) it is a plain ros::Timer.
//
// The schedule is ros::Timer's (common/periodic_schedule.h): the first call one period after
// creation, then every period, one call per expected time even when several came due at once.
// The TimerEvent has the same fields (current_real is the latest /clock time when the callback
// ran). A process polls as soon as any ros::Timer exists in it (actionlib servers make one unless
// actionlib_status_frequency is 0), so a node gains only when all its timers are ClockTimers.
// Create and destroy it on the thread of its callback queue; the global queue must be spun
// (ros::spin, or the main thread of a nodelet manager).

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <utility>
#include <vector>

#include <ros/callback_queue.h>
#include <ros/callback_queue_interface.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Clock.h>

#include "coop_explore/common/periodic_schedule.h"

namespace coop_explore {

namespace clock_timer_detail {

// What a ClockTimer shares with the dispatcher and with its queued callbacks.
struct Core {
  Core(int64_t period_ns, int64_t start_ns, std::function<void(const ros::TimerEvent&)> fire,
       ros::CallbackQueueInterface* queue)
      : callback(std::move(fire)), schedule(period_ns, start_ns), queue(queue),
        next_due_ns(schedule.nextExpected()) {}
  std::function<void(const ros::TimerEvent&)> callback;
  PeriodicSchedule schedule;            // touched only on the timer's queue
  ros::CallbackQueueInterface* queue;
  std::atomic<int64_t> next_due_ns;     // schedule.nextExpected(), for the dispatcher
  std::atomic<bool> queued{false};      // a Fire is waiting in `queue`
  std::atomic<bool> alive{true};        // false once the ClockTimer is gone
};

class Dispatcher {
 public:
  // The process's dispatcher, made (and subscribed) at the first ClockTimer; never destroyed, so
  // that no static destructor runs after ROS shut down.
  static Dispatcher& Instance() {
    static Dispatcher* const instance = new Dispatcher;
    return *instance;
  }

  void Add(const std::shared_ptr<Core>& core) {
    std::lock_guard<std::mutex> lock(mutex_);
    cores_.push_back(core);
  }
  void Remove(const Core* core) {
    std::lock_guard<std::mutex> lock(mutex_);
    for (size_t i = 0; i < cores_.size(); ++i)
      if (cores_[i].get() == core) {
        cores_[i] = cores_.back();
        cores_.pop_back();
        break;
      }
  }
  int64_t latest() const { return latest_ns_.load(); }

 private:
  // Runs one due timer on its own queue, with the latest clock (ticks that came meanwhile fire too).
  class Fire : public ros::CallbackInterface {
   public:
    explicit Fire(std::shared_ptr<Core> core) : core_(std::move(core)) {}
    CallResult call() override {
      core_->queued = false;
      if (!core_->alive) return Success;
      core_->schedule.Advance(Instance().latest(), [this](const PeriodicSchedule::Tick& t) {
        ros::TimerEvent event;
        event.last_expected.fromNSec(static_cast<uint64_t>(t.last_expected_ns));
        event.last_real.fromNSec(static_cast<uint64_t>(t.last_real_ns));
        event.current_expected.fromNSec(static_cast<uint64_t>(t.current_expected_ns));
        event.current_real.fromNSec(static_cast<uint64_t>(t.current_real_ns));
        core_->callback(event);
      });
      core_->next_due_ns = core_->schedule.nextExpected();
      return Success;
    }

   private:
    const std::shared_ptr<Core> core_;
  };

  Dispatcher() {
    // /clock is global; tcpNoDelay: a small message, often the one the lockstep waits on.
    ros::NodeHandle nh;
    sub_ = nh.subscribe<rosgraph_msgs::Clock>(
        "/clock", 10, [this](const rosgraph_msgs::Clock::ConstPtr& msg) { OnClock(msg->clock); },
        ros::VoidConstPtr(), ros::TransportHints().tcpNoDelay());
  }

  void OnClock(const ros::Time& clock) {
    const int64_t now = static_cast<int64_t>(clock.toNSec());
    // A clock that went back (a simulator reset) is news to every timer (the schedule restarts).
    const bool back = now < latest_ns_.load();
    latest_ns_ = now;
    std::lock_guard<std::mutex> lock(mutex_);
    for (const std::shared_ptr<Core>& core : cores_) {
      if ((back || core->next_due_ns.load() <= now) && !core->queued.exchange(true))
        core->queue->addCallback(boost::make_shared<Fire>(core), reinterpret_cast<uint64_t>(core.get()));
    }
  }

  std::mutex mutex_;
  std::vector<std::shared_ptr<Core>> cores_;
  std::atomic<int64_t> latest_ns_{0};
  ros::Subscriber sub_;
};

}  // namespace clock_timer_detail

class ClockTimer {
 public:
  using Callback = std::function<void(const ros::TimerEvent&)>;

  // Precondition: period > 0.
  ClockTimer(ros::NodeHandle nh, const ros::Duration& period, Callback callback) {
    if (ros::Time::isSystemTime()) {
      timer_ = nh.createTimer(period, std::move(callback));
      return;
    }
    ros::CallbackQueueInterface* queue = nh.getCallbackQueue();
    if (queue == nullptr) queue = ros::getGlobalCallbackQueue();
    core_ = std::make_shared<clock_timer_detail::Core>(
        period.toNSec(), static_cast<int64_t>(ros::Time::now().toNSec()), std::move(callback), queue);
    clock_timer_detail::Dispatcher::Instance().Add(core_);
  }
  ~ClockTimer() {
    if (!core_) return;
    core_->alive = false;
    clock_timer_detail::Dispatcher::Instance().Remove(core_.get());
    core_->queue->removeByID(reinterpret_cast<uint64_t>(core_.get()));
  }
  // Neither copied nor moved: the dispatcher holds its core.
  ClockTimer(const ClockTimer&) = delete;
  ClockTimer& operator=(const ClockTimer&) = delete;

 private:
  std::shared_ptr<clock_timer_detail::Core> core_;  // on sim time
  ros::Timer timer_;                                // on wall time
};

}  // namespace coop_explore

#endif  // COOP_EXPLORE_COMMON_ROS_CLOCK_TIMER_H_
