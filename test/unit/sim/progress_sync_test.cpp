#include "coop_explore/sim/progress_sync.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace coop_explore {
namespace sim {
namespace {

using ::testing::ElementsAre;
using ::testing::IsEmpty;

constexpr int64_t kMs = 1000000;  // ns

class ProgressSyncTest : public ::testing::Test {
 protected:
  ProgressSyncTest() : sync_(Options()) {}
  static ProgressSyncOptions Options() {
    ProgressSyncOptions o;  // the shipped defaults, except for round numbers
    o.lag_s = 0.1;
    o.timeout_s = 2.0;
    return o;
  }
  ProgressSync sync_;
};

TEST_F(ProgressSyncTest, NoParticipantsNoLimit) {
  EXPECT_EQ(sync_.Limit(), ProgressSync::kNoLimit);
  EXPECT_TRUE(sync_.MayAdvanceTo(3600000 * kMs));
  EXPECT_THAT(sync_.Holding(3600000 * kMs), IsEmpty());
}

TEST_F(ProgressSyncTest, WaitsForTheSlowest) {
  EXPECT_EQ(sync_.Report("/robot_0/operator", 500 * kMs), ProgressSync::ReportOutcome::kJoined);
  EXPECT_EQ(sync_.Report("/robot_0/mapper", 300 * kMs), ProgressSync::ReportOutcome::kJoined);
  EXPECT_EQ(sync_.Report("/robot_1/navigator", 700 * kMs), ProgressSync::ReportOutcome::kJoined);
  // The mapper is the slowest: 300 ms + the 100 ms lag, inclusive.
  EXPECT_EQ(sync_.Limit(), 400 * kMs);
  EXPECT_TRUE(sync_.MayAdvanceTo(400 * kMs));
  EXPECT_FALSE(sync_.MayAdvanceTo(410 * kMs));
  EXPECT_THAT(sync_.Holding(410 * kMs), ElementsAre("/robot_0/mapper"));
  EXPECT_THAT(sync_.Holding(610 * kMs), ElementsAre("/robot_0/mapper", "/robot_0/operator"));
  // The mapper catches up: now the operator holds the clock.
  EXPECT_EQ(sync_.Report("/robot_0/mapper", 900 * kMs), ProgressSync::ReportOutcome::kUpdated);
  EXPECT_EQ(sync_.Limit(), 600 * kMs);
  EXPECT_THAT(sync_.Holding(610 * kMs), ElementsAre("/robot_0/operator"));
}

TEST_F(ProgressSyncTest, ZeroLagStopsExactlyAtTheSlowestUntil) {
  ProgressSyncOptions o = Options();
  o.lag_s = 0.0;
  ProgressSync sync(o);
  sync.Report("a", 250 * kMs);
  EXPECT_TRUE(sync.MayAdvanceTo(250 * kMs));
  EXPECT_FALSE(sync.MayAdvanceTo(250 * kMs + 1));
}

TEST_F(ProgressSyncTest, DropsADeadNodeAfterTheTimeoutOnly) {
  sync_.Report("alive", 1000 * kMs);
  sync_.Report("dead", 200 * kMs);
  const int64_t next = 310 * kMs;  // beyond dead's 200 + 100 ms
  // The first wait starts the dead node's clock; nobody is dropped before timeout_s.
  EXPECT_THAT(sync_.DropSilent(next, 100.0), IsEmpty());
  EXPECT_THAT(sync_.DropSilent(next, 101.9), IsEmpty());
  EXPECT_TRUE(sync_.Active("dead"));
  EXPECT_THAT(sync_.DropSilent(next, 102.0), ElementsAre("dead"));
  EXPECT_FALSE(sync_.Active("dead"));
  EXPECT_TRUE(sync_.Active("alive"));
  EXPECT_EQ(sync_.ActiveCount(), 1u);
  // Without it the clock goes on, up to the live node's limit.
  EXPECT_EQ(sync_.Limit(), 1100 * kMs);
  EXPECT_THAT(sync_.Holding(next), IsEmpty());
}

TEST_F(ProgressSyncTest, ASilentHolderThatStillRunsIsWaitedFor) {
  sync_.Report("slow", 200 * kMs);
  sync_.Report("dead", 200 * kMs);
  const int64_t next = 310 * kMs;
  const auto runs = [](const std::string& name) { return name == "slow"; };
  std::vector<std::string> slow;
  EXPECT_THAT(sync_.DropSilent(next, 100.0, runs, &slow), IsEmpty());
  EXPECT_THAT(sync_.DropSilent(next, 102.0, runs, &slow), ElementsAre("dead"));
  EXPECT_THAT(slow, ElementsAre("slow"));
  // The slow one's timeout started afresh: asked again only after another timeout_s.
  slow.clear();
  EXPECT_THAT(sync_.DropSilent(next, 103.9, runs, &slow), IsEmpty());
  EXPECT_THAT(slow, IsEmpty());
  EXPECT_THAT(sync_.DropSilent(next, 104.0, runs, &slow), IsEmpty());
  EXPECT_THAT(slow, ElementsAre("slow"));
  EXPECT_TRUE(sync_.Active("slow"));
  EXPECT_FALSE(sync_.MayAdvanceTo(next));
}

// A node that runs but makes no progress at all (a deadlock) does not hang the run for ever.
TEST(ProgressSync, ALiveHolderIsDroppedAfterTheLiveTimeout) {
  ProgressSyncOptions o;
  o.lag_s = 0.1;
  o.timeout_s = 2.0;
  o.live_timeout_s = 5.0;
  ProgressSync sync(o);
  sync.Report("stuck", 200 * kMs);
  const auto runs = [](const std::string&) { return true; };
  std::vector<std::string> slow;
  EXPECT_THAT(sync.DropSilent(310 * kMs, 100.0, runs, &slow), IsEmpty());
  EXPECT_THAT(sync.DropSilent(310 * kMs, 102.0, runs, &slow), IsEmpty());
  EXPECT_THAT(sync.DropSilent(310 * kMs, 104.0, runs, &slow), IsEmpty());
  EXPECT_THAT(slow, ElementsAre("stuck", "stuck"));
  EXPECT_THAT(sync.DropSilent(310 * kMs, 106.0, runs, &slow), ElementsAre("stuck"));
  EXPECT_FALSE(sync.Active("stuck"));
  // Progress before that restarts both clocks.
  sync.Report("stuck", 250 * kMs);
  EXPECT_TRUE(sync.Active("stuck"));
}

TEST_F(ProgressSyncTest, AHolderThatIsNotWaitedForIsNeverDropped) {
  sync_.Report("slow", 200 * kMs);
  // The clock is not trying to pass it: no wait starts however much wall time goes by.
  EXPECT_THAT(sync_.DropSilent(300 * kMs, 0.0), IsEmpty());
  EXPECT_THAT(sync_.DropSilent(300 * kMs, 1000.0), IsEmpty());
  EXPECT_TRUE(sync_.Active("slow"));
}

TEST_F(ProgressSyncTest, ProgressRestartsTheTimeout) {
  sync_.Report("slow", 200 * kMs);
  const int64_t next = 500 * kMs;
  EXPECT_THAT(sync_.DropSilent(next, 10.0), IsEmpty());
  sync_.Report("slow", 300 * kMs);  // still behind, but moving
  EXPECT_THAT(sync_.DropSilent(next, 11.5), IsEmpty());
  EXPECT_THAT(sync_.DropSilent(next, 13.0), IsEmpty());  // 1.5 s since it began holding again
  sync_.Report("slow", 300 * kMs);  // a report without progress does not count
  EXPECT_THAT(sync_.DropSilent(next, 13.5), ElementsAre("slow"));
}

TEST_F(ProgressSyncTest, ADroppedNodeRejoinsAndHoldsTheClockAgain) {
  sync_.Report("a", 5000 * kMs);
  sync_.Report("b", 200 * kMs);
  sync_.DropSilent(310 * kMs, 0.0);
  ASSERT_THAT(sync_.DropSilent(310 * kMs, 5.0), ElementsAre("b"));
  // The clock ran on to 4 s; b comes back behind it and holds the clock until it caught up.
  EXPECT_EQ(sync_.Report("b", 1000 * kMs), ProgressSync::ReportOutcome::kRejoined);
  EXPECT_TRUE(sync_.Active("b"));
  EXPECT_EQ(sync_.Limit(), 1100 * kMs);
  EXPECT_FALSE(sync_.MayAdvanceTo(4000 * kMs));
  EXPECT_THAT(sync_.Holding(4000 * kMs), ElementsAre("b"));
  // Its timeout starts afresh.
  EXPECT_THAT(sync_.DropSilent(4000 * kMs, 6.0), IsEmpty());
  EXPECT_THAT(sync_.DropSilent(4000 * kMs, 7.9), IsEmpty());
  sync_.Report("b", 4100 * kMs);
  EXPECT_EQ(sync_.Limit(), 4200 * kMs);
}

TEST_F(ProgressSyncTest, ALaterReportMayGoBackwards) {
  sync_.Report("node", 9000 * kMs);
  sync_.Report("node", 100 * kMs);  // restarted
  EXPECT_EQ(sync_.Until("node"), 100 * kMs);
  EXPECT_EQ(sync_.Limit(), 200 * kMs);
}

TEST_F(ProgressSyncTest, FarFutureReportsDoNotOverflow) {
  sync_.Report("idle", ProgressSync::kNoLimit - 1);
  EXPECT_EQ(sync_.Limit(), ProgressSync::kNoLimit);
  EXPECT_THAT(sync_.Holding(ProgressSync::kNoLimit - 1), IsEmpty());
}

TEST_F(ProgressSyncTest, ClearForgetsEveryone) {
  sync_.Report("a", 0);
  sync_.Clear();
  EXPECT_EQ(sync_.Limit(), ProgressSync::kNoLimit);
  EXPECT_FALSE(sync_.Until("a").has_value());
  EXPECT_EQ(sync_.Report("a", 0), ProgressSync::ReportOutcome::kJoined);
}

TEST(ProgressSyncOptions, ValidateListsEveryProblem) {
  EXPECT_THAT(ProgressSyncOptions().Validate(), IsEmpty());
  ProgressSyncOptions o;
  o.lag_s = -0.1;
  o.timeout_s = 0.0;
  EXPECT_EQ(o.Validate().size(), 2u);
}

}  // namespace
}  // namespace sim
}  // namespace coop_explore
