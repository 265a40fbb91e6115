// PeriodicSchedule (common/periodic_schedule.h): the schedule of the nodes' /clock-driven timers
// (ClockTimer), which the simulator's clock drives in every run.
#include <cstdint>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "coop_explore/common/periodic_schedule.h"

namespace coop_explore {
namespace {

constexpr int64_t kMs = 1000000;

// The expected times fired while the clock ticks from `from_ms` to `to_ms` every `tick_ms`.
std::vector<int64_t> Fired(PeriodicSchedule* s, int64_t from_ms, int64_t to_ms, int64_t tick_ms,
                           std::vector<PeriodicSchedule::Tick>* ticks = nullptr) {
  std::vector<int64_t> expected_ms;
  for (int64_t t = from_ms; t <= to_ms; t += tick_ms)
    s->Advance(t * kMs, [&](const PeriodicSchedule::Tick& tick) {
      expected_ms.push_back(tick.current_expected_ns / kMs);
      if (ticks) ticks->push_back(tick);
    });
  return expected_ms;
}

TEST(PeriodicSchedule, FiresEveryPeriodFromOnePeriodAfterTheStart) {
  PeriodicSchedule s(100 * kMs, 1000 * kMs);
  EXPECT_THAT(Fired(&s, 1000, 1400, 10), ::testing::ElementsAre(1100, 1200, 1300, 1400));
}

TEST(PeriodicSchedule, ACoarseClockFiresLateButKeepsThePhase) {
  PeriodicSchedule s(100 * kMs, 1020 * kMs);  // expected 1120, 1220, ...
  std::vector<PeriodicSchedule::Tick> ticks;
  EXPECT_THAT(Fired(&s, 1050, 1400, 50, &ticks), ::testing::ElementsAre(1120, 1220, 1320));
  ASSERT_EQ(ticks.size(), 3u);
  EXPECT_EQ(ticks[0].current_real_ns, 1150 * kMs);  // the first tick at or past 1120
  EXPECT_EQ(ticks[1].last_expected_ns, 1120 * kMs);
  EXPECT_EQ(ticks[1].last_real_ns, 1150 * kMs);
}

TEST(PeriodicSchedule, ATimerFarBehindTheClockRestartsFromTheCurrentTime) {
  PeriodicSchedule s(10 * kMs, 0);
  // Tick at 50: 10 is due; the next (20) is then more than a period behind: restart at 50 (as
  // ros::Timer does), so a 10 ms timer fires twice per 50 ms clock tick, not five times.
  EXPECT_THAT(Fired(&s, 50, 50, 50), ::testing::ElementsAre(10, 50));
  EXPECT_THAT(Fired(&s, 100, 150, 50), ::testing::ElementsAre(60, 100, 110, 150));
}

TEST(PeriodicSchedule, AClockThatGoesBackRestartsOnePeriodAfterTheNewTime) {
  PeriodicSchedule s(100 * kMs, 0);
  EXPECT_THAT(Fired(&s, 0, 300, 50), ::testing::ElementsAre(100, 200, 300));
  s.Advance(20 * kMs, [](const PeriodicSchedule::Tick&) { ADD_FAILURE() << "fired at a reset"; });
  EXPECT_EQ(s.nextExpected(), 120 * kMs);
  EXPECT_THAT(Fired(&s, 50, 250, 50), ::testing::ElementsAre(120, 220));
}

TEST(PeriodicSchedule, NothingFiresWhileTheClockStands) {
  PeriodicSchedule s(100 * kMs, 0);
  int calls = 0;
  for (int i = 0; i < 5; ++i) s.Advance(99 * kMs, [&](const PeriodicSchedule::Tick&) { ++calls; });
  EXPECT_EQ(calls, 0);
  s.Advance(100 * kMs, [&](const PeriodicSchedule::Tick&) { ++calls; });
  s.Advance(100 * kMs, [&](const PeriodicSchedule::Tick&) { ++calls; });
  EXPECT_EQ(calls, 1);
}

}  // namespace
}  // namespace coop_explore
