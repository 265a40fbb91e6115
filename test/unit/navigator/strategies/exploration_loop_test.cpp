#include "coop_explore/navigator/strategies/exploration_loop.h"

#include <gtest/gtest.h>

#include "test_helpers.h"

namespace coop_explore {
namespace {

using Step = ExplorationStep::Kind;
using testing::At;
using testing::MakeCostmap;
using testing::Member;
using testing::PoseAt;

const std::vector<std::string> kCorridor = {
    "##############################",  //
    "?............................?",  //
    "?............................?",  //
    "##############################"};

std::vector<std::string> Closed(std::vector<std::string> rows, int x) {
  for (auto& row : rows)
    if (row[x] == '?') row[x] = '#';
  return rows;
}

class ExplorationLoopTest : public ::testing::Test {
 protected:
  ExplorationLoopTest() {
    options_.input = testing::TestInputOptions();
  }
  std::unique_ptr<ExplorationLoop> Make(const std::string& strategy, int robot_id = 0) {
    ExplorationLoopOptions o = options_;
    o.robot_id = robot_id;
    EXPECT_TRUE(o.Validate().empty());
    return std::make_unique<ExplorationLoop>(o, testing::Configured(strategy));
  }
  ExplorationLoopOptions options_;
};

TEST_F(ExplorationLoopTest, DecidesFirstThenKeepsTheTargetUntilTheRecheck) {
  const Costmap c = MakeCostmap(kCorridor);
  auto loop = Make("nearest_frontier");
  const Pose2D pose = PoseAt(c, 14, 1);  // left frontier 13 m, right one 14 m away
  ExplorationStep s = loop->update(0.0, pose, c, {});
  ASSERT_EQ(s.kind, Step::kNewTarget);
  EXPECT_TRUE(s.decided);
  EXPECT_LT(s.target.x(), 2.0);
  EXPECT_EQ(s.frontier_count, 2);
  s = loop->update(1.0, pose, c, {});
  EXPECT_EQ(s.kind, Step::kKeepTarget);
  EXPECT_FALSE(s.decided);
  s = loop->update(2.9, pose, c, {});
  EXPECT_FALSE(s.decided);
  s = loop->update(3.0, pose, c, {});  // repetitive rechecking
  EXPECT_TRUE(s.decided);
  EXPECT_EQ(s.kind, Step::kKeepTarget);
}

TEST_F(ExplorationLoopTest, RecheckSwitchesWhenTheTargetIsNoLongerAFrontier) {
  auto loop = Make("nearest_frontier");
  const Costmap c = MakeCostmap(kCorridor);
  const Pose2D pose = PoseAt(c, 14, 1);
  ASSERT_EQ(loop->update(0.0, pose, c, {}).kind, Step::kNewTarget);
  const Costmap explored = MakeCostmap(Closed(kCorridor, 0));
  EXPECT_EQ(loop->update(1.0, pose, explored, {}).kind, Step::kKeepTarget);
  const ExplorationStep s = loop->update(3.0, pose, explored, {});
  ASSERT_EQ(s.kind, Step::kNewTarget);
  EXPECT_GT(s.target.x(), 28.0);
}

TEST_F(ExplorationLoopTest, DecidesAgainWhenCloserThanTheGoalDistance) {
  auto loop = Make("nearest_frontier");
  const Costmap c = MakeCostmap(kCorridor);
  ASSERT_EQ(loop->update(0.0, PoseAt(c, 14, 1), c, {}).kind, Step::kNewTarget);
  // 4 m from the target: not due; 2.2 m: due (once min_decision_interval_s = 1 s has passed).
  EXPECT_FALSE(loop->update(1.5, PoseAt(c, 5, 1), c, {}).decided);
  EXPECT_TRUE(loop->update(1.6, PoseAt(c, 3, 2), c, {}).decided);
  EXPECT_FALSE(loop->update(2.5, PoseAt(c, 3, 2), c, {}).decided);  // min interval
  EXPECT_TRUE(loop->update(2.6, PoseAt(c, 3, 2), c, {}).decided);
}

TEST_F(ExplorationLoopTest, FailedTargetsAreBlacklistedUntilTheyFailTooOften) {
  options_.blacklist_duration_s = 20.0;
  options_.max_target_failures = 2;
  options_.blacklist_failed_frontier = false;  // the failed places alone
  auto loop = Make("nearest_frontier");
  const Costmap c = MakeCostmap(Closed(kCorridor, 29));  // only the left frontier
  const Pose2D pose = PoseAt(c, 14, 1);
  ExplorationStep s = loop->update(0.0, pose, c, {});
  ASSERT_EQ(s.kind, Step::kNewTarget);
  const Eigen::Vector2d first = s.target;
  loop->reportTargetFailed(first, 0.5);
  EXPECT_FALSE(loop->currentTarget().has_value());
  // The next update decides at once: the other cell of the frontier, (1,2), is 1 m away, outside
  // the 0.5 m blacklist radius.
  s = loop->update(0.6, pose, c, {});
  ASSERT_EQ(s.kind, Step::kNewTarget);
  EXPECT_GT((s.target - first).norm(), 0.5);
  loop->reportTargetFailed(s.target, 0.7);
  // Every frontier cell is blacklisted for now: wait, do not finish.
  s = loop->update(0.8, pose, c, {});
  EXPECT_EQ(s.kind, Step::kWait);
  EXPECT_NE(s.reason.find("blacklist"), std::string::npos);
  // After the blacklist expires the target comes back; a second failure makes it permanent.
  s = loop->update(21.0, pose, c, {});
  ASSERT_EQ(s.kind, Step::kNewTarget);
  loop->reportTargetFailed(s.target, 21.1);
  s = loop->update(21.2, pose, c, {});
  ASSERT_EQ(s.kind, Step::kNewTarget);
  loop->reportTargetFailed(s.target, 21.3);
  s = loop->update(21.4, pose, c, {});
  EXPECT_EQ(s.kind, Step::kFinished);
  EXPECT_NE(s.reason.find("blacklisted"), std::string::npos);
}

TEST_F(ExplorationLoopTest, AFailedTargetBlocksItsWholeFrontierForAWhile) {
  options_.blacklist_duration_s = 20.0;
  auto loop = Make("nearest_frontier");
  const Costmap c = MakeCostmap(kCorridor);
  const Pose2D pose = PoseAt(c, 14, 1);  // left frontier 13 m, right one 14 m away
  ExplorationStep s = loop->update(0.0, pose, c, {});
  ASSERT_EQ(s.kind, Step::kNewTarget);
  ASSERT_LT(s.target.x(), 2.0);
  loop->reportTargetFailed(s.target, 0.5);
  // The left frontier's other cell, 1 m from the failed one (beyond the 0.5 m radius), is
  // blocked too: the robot turns to the right frontier.
  s = loop->update(0.6, pose, c, {});
  ASSERT_EQ(s.kind, Step::kNewTarget);
  EXPECT_GT(s.target.x(), 28.0);
  EXPECT_EQ(loop->blacklist(0.6).size(), 3u);  // the failed cell, and each cell of its frontier
  // Only for the blacklist duration: then the left frontier is the nearest again.
  s = loop->update(21.0, pose, c, {});
  ASSERT_EQ(s.kind, Step::kNewTarget);
  EXPECT_LT(s.target.x(), 2.0);
  // Failures there never make the rest of the frontier permanent: fail the same target more
  // often than max_target_failures, each after expiry; its other cell still comes back.
  for (int k = 0; k < 4; ++k) {
    const double t = 21.0 + 25.0 * k;
    s = loop->update(t, pose, c, {});
    if (s.target.x() > 2.0) continue;
    loop->reportTargetFailed(s.target, t + 0.1);
  }
  s = loop->update(200.0, pose, c, {});
  ASSERT_EQ(s.kind, Step::kNewTarget);
  EXPECT_LT(s.target.x(), 2.0);
}

TEST_F(ExplorationLoopTest, FailuresInQuickSuccessionDoNotBlacklistForever) {
  options_.blacklist_duration_s = 20.0;
  options_.max_target_failures = 2;
  options_.blacklist_radius_m = 1.5;  // one failure blocks the whole left frontier
  auto loop = Make("nearest_frontier");
  const Costmap c = MakeCostmap(Closed(kCorridor, 29));
  const Pose2D pose = PoseAt(c, 14, 1);
  const ExplorationStep s = loop->update(0.0, pose, c, {});
  ASSERT_EQ(s.kind, Step::kNewTarget);
  for (double t : {0.1, 0.2, 0.3}) loop->reportTargetFailed(s.target, t);
  EXPECT_EQ(loop->update(0.4, pose, c, {}).kind, Step::kWait);
  EXPECT_EQ(loop->update(21.0, pose, c, {}).kind, Step::kNewTarget);  // retried after expiry
}

TEST_F(ExplorationLoopTest, FinishesWhenNoFrontierIsLeftAndStaysFinished) {
  auto loop = Make("minpos");
  const Costmap done = MakeCostmap(Closed(Closed(kCorridor, 0), 29));
  ExplorationStep s = loop->update(0.0, PoseAt(done, 14, 1), done, {});
  EXPECT_EQ(s.kind, Step::kFinished);
  EXPECT_TRUE(s.decided);
  const Costmap c = MakeCostmap(kCorridor);
  s = loop->update(10.0, PoseAt(c, 14, 1), c, {});
  EXPECT_EQ(s.kind, Step::kFinished);
  EXPECT_FALSE(s.decided);
  loop->reset();
  EXPECT_EQ(loop->update(11.0, PoseAt(c, 14, 1), c, {}).kind, Step::kNewTarget);
}

TEST_F(ExplorationLoopTest, BoxedInItConfirmsBeforeFinishing) {
  options_.finish_confirmation_s = 15.0;
  // The robot's pocket (x=1..2) has no frontier; behind the wall (a teammate, say) there is one.
  const std::vector<std::string> rows = {"#########",  //
                                         "#..#....?",  //
                                         "#..#....?",  //
                                         "#########"};
  const Costmap c = MakeCostmap(rows);
  auto loop = Make("nearest_frontier");
  ExplorationStep s = loop->update(0.0, PoseAt(c, 1, 1), c, {});
  EXPECT_EQ(s.kind, Step::kWait);
  EXPECT_NE(s.reason.find("unreachable"), std::string::npos);
  EXPECT_EQ(loop->update(14.0, PoseAt(c, 1, 1), c, {}).kind, Step::kWait);
  // The teammate moved away: the frontier is reachable again, and the confirmation restarts.
  std::vector<std::string> open_rows = rows;
  open_rows[1][3] = '.';
  const Costmap opened = MakeCostmap(open_rows);
  EXPECT_EQ(loop->update(15.0, PoseAt(c, 1, 1), opened, {}).kind, Step::kNewTarget);
  loop->reset();
  EXPECT_EQ(loop->update(20.0, PoseAt(c, 1, 1), c, {}).kind, Step::kWait);
  EXPECT_EQ(loop->update(35.0, PoseAt(c, 1, 1), c, {}).kind, Step::kFinished);
}

TEST_F(ExplorationLoopTest, ADoorwayCellOfAnUnseenRoomIsATargetNotAFinish) {
  // Hospital, MultiWave, all five robots FINISHED at 95.8 % coverage: of a room seen through its
  // door only the doorway cells were reachable frontier cells (the rest of the room's frontier
  // lay in the jambs' inflation), fewer than min_frontier_size_m, and were dropped as a speck.
  options_.input.frontier_search = FrontierSearchOptions();  // the shipped 0.3 m
  options_.finish_confirmation_s = 0.0;
  // The doorway: one 0.1 m cell of a 1.0 m frontier.
  const Costmap c = MakeCostmap(testing::kRoomBehindDoor, 0.1);
  ExplorationStep s = Make("multiwave")->update(0.0, PoseAt(c, 1, 1), c, {});
  ASSERT_EQ(s.kind, Step::kNewTarget) << s.reason;
  EXPECT_TRUE(s.target.isApprox(At(c, 4, 2)));
}

TEST_F(ExplorationLoopTest, FailsOnlyAfterThePatience) {
  options_.failure_patience_s = 5.0;
  auto loop = Make("multiwave");
  const Costmap c = MakeCostmap(kCorridor);
  const Pose2D off_map{-50.0, -50.0, 0.0};
  ExplorationStep s = loop->update(0.0, off_map, c, {});
  EXPECT_EQ(s.kind, Step::kWait);
  s = loop->update(4.0, off_map, c, {});
  EXPECT_EQ(s.kind, Step::kWait);
  s = loop->update(5.0, off_map, c, {});
  EXPECT_EQ(s.kind, Step::kFailed);
  EXPECT_NE(s.reason.find("passable"), std::string::npos);
  // Recovering before the patience runs out resets it.
  auto other = Make("multiwave");
  other->update(0.0, off_map, c, {});
  EXPECT_EQ(other->update(4.0, PoseAt(c, 14, 1), c, {}).kind, Step::kNewTarget);
}

TEST_F(ExplorationLoopTest, StaleTeamStatesAreIgnored) {
  // The dead end of Figure 2: robot 1 in front of robot 0 locks it in, while its state is fresh.
  const Costmap c = MakeCostmap({"#####################",  //
                                 "#...................?",  //
                                 "#...................?",  //
                                 "#####################"});
  const std::vector<TeamMemberState> team = {Member(1, PoseAt(c, 4, 1), /*stamp_s=*/100.0)};
  auto fresh = Make("multiwave_wait");
  EXPECT_EQ(fresh->update(104.0, PoseAt(c, 1, 1), c, team).kind, Step::kWait);
  auto stale = Make("multiwave_wait");
  EXPECT_EQ(stale->update(105.5, PoseAt(c, 1, 1), c, team).kind, Step::kNewTarget);
  // A teammate that finished claims nothing either.
  std::vector<TeamMemberState> finished = team;
  finished[0].status = robot_status::kFinished;
  auto other = Make("multiwave_wait");
  EXPECT_EQ(other->update(100.0, PoseAt(c, 1, 1), c, finished).kind, Step::kNewTarget);
}

TEST_F(ExplorationLoopTest, WaitingRobotResumesWhenTheLockResolves) {
  const std::vector<std::string> rows = {"#####################",  //
                                         "#...................?",  //
                                         "#...................?",  //
                                         "#####################"};
  const Costmap c = MakeCostmap(rows);
  auto loop = Make("multiwave_wait");
  const Pose2D pose = PoseAt(c, 1, 1);
  EXPECT_EQ(loop->update(0.0, pose, c, {Member(1, PoseAt(c, 4, 1), 0.0)}).kind, Step::kWait);
  // Robot 1 drives off to the far end: the middle of the corridor is no closer to robot 0, but
  // the far frontier still is robot 1's. Still waiting.
  EXPECT_EQ(loop->update(1.0, pose, c, {Member(1, PoseAt(c, 18, 1), 1.0)}).kind, Step::kWait);
  // A frontier appears behind robot 0.
  std::vector<std::string> opened = rows;
  opened[2][0] = '?';
  const ExplorationStep s =
      loop->update(2.0, pose, MakeCostmap(opened), {Member(1, PoseAt(c, 18, 1), 2.0)});
  EXPECT_EQ(s.kind, Step::kNewTarget);
  EXPECT_LT(s.target.x(), 2.0);
}

TEST_F(ExplorationLoopTest, ATargetThatStaysAFrontierAfterArrivalIsBlacklisted) {
  options_.target_reached_timeout_s = 4.0;
  auto loop = Make("nearest_frontier");
  const Costmap c = MakeCostmap(kCorridor);
  const Pose2D at_left = PoseAt(c, 1, 1);
  ExplorationStep s = loop->update(0.0, at_left, c, {});
  ASSERT_EQ(s.kind, Step::kNewTarget);
  EXPECT_TRUE(s.target.isApprox(At(c, 1, 1)));
  // The loop first sees the robot on its target at t = 0.5.
  for (double t = 0.5; t <= 4.0; t += 0.5)
    EXPECT_EQ(loop->update(t, at_left, c, {}).kind, Step::kKeepTarget) << t;
  // Still chosen 4 s later: blacklisted; (1,2) is 1 m away, outside the 0.5 m radius.
  s = loop->update(4.5, at_left, c, {});
  ASSERT_EQ(s.kind, Step::kNewTarget);
  EXPECT_TRUE(s.target.isApprox(At(c, 1, 2)));
  EXPECT_EQ(loop->blacklist(4.5).size(), 1u);
}

// Frontier cells under a robot's body (its own, a teammate's of any status) are no target: no
// laser sees them while the robot stands there.
TEST_F(ExplorationLoopTest, FrontierCellsUnderARobotBodyAreNoTarget) {
  options_.robot_body_radius_m = 1.0;  // 1 m cells: the cell and its 4 neighbours
  const Costmap c = MakeCostmap(kCorridor);
  const Pose2D middle = PoseAt(c, 14, 1);
  // A teammate (done, parked) stands on the left frontier: robot 0 goes right although the left
  // one is nearer.
  auto loop = Make("nearest_frontier");
  const std::vector<TeamMemberState> parked = {
      Member(1, PoseAt(c, 1, 1), 0.0, robot_status::kFinished)};
  ExplorationStep s = loop->update(0.0, middle, c, parked);
  ASSERT_EQ(s.kind, Step::kNewTarget);
  EXPECT_GT(s.target.x(), 20.0);
  // Standing on the left frontier itself, it goes right too.
  auto standing = Make("nearest_frontier");
  s = standing->update(0.0, PoseAt(c, 1, 1), c, {});
  ASSERT_EQ(s.kind, Step::kNewTarget);
  EXPECT_GT(s.target.x(), 20.0);
  // Without the radius, the left one.
  options_.robot_body_radius_m = 0.0;
  s = Make("nearest_frontier")->update(0.0, middle, c, parked);
  ASSERT_EQ(s.kind, Step::kNewTarget);
  EXPECT_LT(s.target.x(), 2.0);
}

// The frontier behind a robot that has not moved since its start, within its body radius: no
// strategy may target it, and no laser has seen it. Rather than wait or finish, the robot turns
// on the spot to face it, once per place.
const std::vector<std::string> kBehindTheStart = {
    "####################",  //
    "??.................?",  //
    "??.................?",  //
    "??.................?",  //
    "####################"};
constexpr double kQuarterMetre = 0.25;

TEST_F(ExplorationLoopTest, ARobotThatWouldFinishLooksBehindItselfFirst) {
  options_.robot_body_radius_m = 0.5;
  const Costmap c = MakeCostmap(Closed(kBehindTheStart, 19), kQuarterMetre);
  const Pose2D start = PoseAt(c, 3, 2);  // facing +x, the frontier cells (2, 1..3) behind it
  auto loop = Make("nearest_frontier");
  ExplorationStep s = loop->update(0.0, start, c, {});
  ASSERT_EQ(s.kind, Step::kNewTarget) << s.reason;
  EXPECT_TRUE(s.target.isApprox(start.translation()));
  ASSERT_TRUE(s.heading_rad.has_value());
  EXPECT_NEAR(std::abs(*s.heading_rad), M_PI, 1e-9);
  // Turning: held, no decision, for as long as it takes (within the timeout).
  s = loop->update(1.0, start, c, {});
  EXPECT_EQ(s.kind, Step::kKeepTarget);
  EXPECT_FALSE(s.decided);
  ASSERT_TRUE(s.heading_rad.has_value());
  const Pose2D turned{start.x, start.y, 3.0};
  EXPECT_EQ(loop->update(2.0, turned, c, {}).kind, Step::kKeepTarget);
  // Facing them for a recheck period (3 s): the look is over; the map now shows them known.
  EXPECT_EQ(loop->update(4.9, turned, c, {}).kind, Step::kKeepTarget);
  const Costmap seen = MakeCostmap(Closed(Closed(kBehindTheStart, 19), 1), kQuarterMetre);
  s = loop->update(5.0, turned, seen, {});
  EXPECT_TRUE(s.decided);
  EXPECT_EQ(s.kind, Step::kFinished) << s.reason;
  EXPECT_FALSE(s.heading_rad.has_value());
}

TEST_F(ExplorationLoopTest, ALookIsMadeOncePerPlace) {
  options_.robot_body_radius_m = 0.5;
  const Costmap c = MakeCostmap(Closed(kBehindTheStart, 19), kQuarterMetre);
  const Pose2D start = PoseAt(c, 3, 2);
  // The robot never turns: the look times out (target_reached_timeout_s + recheck_period_s),
  // and the cells, still unseen, are not looked at again from here.
  auto loop = Make("nearest_frontier");
  ASSERT_TRUE(loop->update(0.0, start, c, {}).heading_rad.has_value());
  EXPECT_EQ(loop->update(12.9, start, c, {}).kind, Step::kKeepTarget);
  EXPECT_EQ(loop->update(13.0, start, c, {}).kind, Step::kFinished);
  // The turn cannot be made (the navigator refused or aborted it): no blacklisting, no new look.
  auto refused = Make("nearest_frontier");
  const ExplorationStep s = refused->update(0.0, start, c, {});
  ASSERT_TRUE(s.heading_rad.has_value());
  refused->reportTargetFailed(s.target, 0.5);
  EXPECT_TRUE(refused->blacklist(0.5).empty());
  EXPECT_EQ(refused->update(0.5, start, c, {}).kind, Step::kFinished);
  // Already facing them: no laser sees them from here, no look.
  const Pose2D facing{start.x, start.y, M_PI};
  EXPECT_EQ(Make("nearest_frontier")->update(0.0, facing, c, {}).kind, Step::kFinished);
  // Without a body radius the cells are an ordinary target.
  options_.robot_body_radius_m = 0.0;
  const ExplorationStep plain = Make("nearest_frontier")->update(0.0, start, c, {});
  EXPECT_EQ(plain.kind, Step::kNewTarget);
  EXPECT_FALSE(plain.heading_rad.has_value());
}

// The robot in a room's corner, the unseen area behind it (x < 1 m), the wall just below it: the
// frontier cells within its body radius are the seen edge, a line beside the robot running up
// from the wall, their centre ahead-left of it. The look faces the unknown (-x), not that centre
// (the CI failure of the exploration rostest at f6de3ef: the corner robot turned north and the
// pocket behind it stayed unseen).
TEST_F(ExplorationLoopTest, ALookFacesTheUnknownNotTheSeenEdge) {
  options_.robot_body_radius_m = 0.45;
  const Costmap c = MakeCostmap({"####################",  //
                                 "??????????........##",  //
                                 "??????????........##",  //
                                 "??????????........##",  //
                                 "??????????........##",  //
                                 "??????????........##",  //
                                 "####################"},
                                0.1);
  const ExplorationStep s = Make("nearest_frontier")->update(0.0, PoseAt(c, 11, 2), c, {});
  ASSERT_EQ(s.kind, Step::kNewTarget) << s.reason;
  ASSERT_TRUE(s.heading_rad.has_value());
  EXPECT_NEAR(std::abs(*s.heading_rad), M_PI, 0.05);
}

// The multiwave_wait early finish of the exploration rostest: the corner robot of the start
// triangle is in the lock (every other frontier is closer to a teammate), its own frontier lies
// behind it. It looks instead of waiting with the pocket unexplored.
TEST_F(ExplorationLoopTest, ALockedRobotLooksAtTheFrontierBehindIt) {
  options_.robot_body_radius_m = 0.5;
  const Costmap c = MakeCostmap(kBehindTheStart, kQuarterMetre);
  const Pose2D start = PoseAt(c, 3, 2);
  const std::vector<TeamMemberState> team = {Member(1, PoseAt(c, 16, 2), 0.0)};
  const ExplorationStep s = Make("multiwave_wait")->update(0.0, start, c, team);
  ASSERT_EQ(s.kind, Step::kNewTarget) << s.reason;
  ASSERT_TRUE(s.heading_rad.has_value());
  EXPECT_NEAR(std::abs(*s.heading_rad), M_PI, 1e-9);
  // Facing them already (nothing to look at from here), it waits as before.
  const Pose2D facing{start.x, start.y, M_PI};
  EXPECT_EQ(Make("multiwave_wait")->update(0.0, facing, c, team).kind, Step::kWait);
}

TEST(FilterTeamStates, DropsOwnStaleFutureInvalidAndInactiveStates) {
  const Pose2D p{1.0, 2.0, 0.0};
  std::vector<TeamMemberState> in = {
      Member(3, p, 9.0),                                  // kept
      Member(0, p, 10.0),                                 // own
      Member(1, p, 4.0),                                  // stale (6 s old)
      Member(2, p, 17.0),                                 // from the future
      Member(4, {NAN, 0.0, 0.0}, 10.0),                   // invalid pose
      Member(5, p, 10.0, robot_status::kFailed),          // inactive
      Member(6, p, 10.0, robot_status::kWaiting),         // kept
      Member(3, {5.0, 5.0, 0.0}, 9.5),                    // newer state of robot 3
  };
  const std::vector<TeamMemberState> out = FilterTeamStates(in, 0, 10.0, 5.0, true);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[0].robot_id, 3);
  EXPECT_DOUBLE_EQ(out[0].pose.x, 5.0);
  EXPECT_EQ(out[1].robot_id, 6);
  EXPECT_EQ(FilterTeamStates(in, 0, 10.0, 5.0, false).size(), 3u);  // + robot 5
}

TEST(ExplorationLoopOptions, ValidateListsEveryProblem) {
  ExplorationLoopOptions o;
  EXPECT_TRUE(o.Validate().empty());
  o.recheck_period_s = 0.0;
  o.min_decision_interval_s = 0.0;
  o.team_state_timeout_s = -1.0;
  o.max_target_failures = 0;
  o.input.frontier_search.connectivity = 5;
  EXPECT_EQ(o.Validate().size(), 4u);
}

}  // namespace
}  // namespace coop_explore
