#ifndef COOP_EXPLORE_COMMON_PERIODIC_SCHEDULE_H_
#define COOP_EXPLORE_COMMON_PERIODIC_SCHEDULE_H_

// The schedule of a periodic timer driven by a clock that arrives in ticks (ROS-free; times in
// integer nanoseconds). It is roscpp's ros::Timer schedule: the first expected time one period
// after the start, then every period; a timer more than one period behind restarts from the
// current time; a clock that goes back (a simulator reset) restarts it one period after the new
// time. Used by ClockTimer (common/ros/clock_timer.h).

#include <cstdint>

namespace coop_explore {

class PeriodicSchedule {
 public:
  struct Tick {
    int64_t last_expected_ns = 0, last_real_ns = 0;
    int64_t current_expected_ns = 0, current_real_ns = 0;
  };

  // Precondition: period_ns > 0.
  PeriodicSchedule(int64_t period_ns, int64_t start_ns)
      : period_ns_(period_ns), last_clock_ns_(start_ns), next_expected_ns_(start_ns + period_ns) {}

  // The clock reached `now_ns`: calls fire(const Tick&) once for every expected time it reached.
  template <typename Fire>
  void Advance(int64_t now_ns, Fire&& fire) {
    if (now_ns < last_clock_ns_ || now_ns < last_expected_ns_) {  // the clock went back
      last_expected_ns_ = now_ns;
      next_expected_ns_ = now_ns + period_ns_;
    }
    last_clock_ns_ = now_ns;
    while (next_expected_ns_ <= now_ns) {
      Tick tick;
      tick.last_expected_ns = last_expected_ns_;
      tick.last_real_ns = last_real_ns_;
      tick.current_expected_ns = next_expected_ns_;
      tick.current_real_ns = now_ns;
      last_real_ns_ = now_ns;
      last_expected_ns_ = next_expected_ns_;
      next_expected_ns_ += period_ns_;
      if (next_expected_ns_ + period_ns_ < now_ns) next_expected_ns_ = now_ns;  // far behind
      fire(tick);
    }
  }

  int64_t nextExpected() const { return next_expected_ns_; }

 private:
  const int64_t period_ns_;
  int64_t last_clock_ns_;
  int64_t last_expected_ns_ = 0, last_real_ns_ = 0;
  int64_t next_expected_ns_;
};

}  // namespace coop_explore

#endif  // COOP_EXPLORE_COMMON_PERIODIC_SCHEDULE_H_
