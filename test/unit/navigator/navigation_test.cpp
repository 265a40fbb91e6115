#include "coop_explore/navigator/navigation.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "coop_explore/navigator/costmap_builder.h"
#include "test_helpers.h"

namespace coop_explore {
namespace {

using testing::FillBox;
using testing::TwoRooms;
using testing::Unicycle;

constexpr double kDt = 0.1;

class NavigationTest : public ::testing::Test {
 protected:
  // Runs the navigation loop on a unicycle until it ends or `max_s` passes.
  NavigationStep Drive(Navigation* nav, Unicycle* robot, const Costmap& costmap, double max_s,
                       bool robot_moves = true, double* min_clearance = nullptr) {
    NavigationStep step;
    for (; now_ < max_s; now_ += kDt) {
      step = nav->update(now_, robot->pose, costmap, false, {});
      if (step.status == NavigationStatus::kSucceeded || step.status == NavigationStatus::kAborted)
        return step;
      if (step.status == NavigationStatus::kRecovering) saw_recovery_ = true;
      if (robot_moves) robot->step(step.command, kDt);
      if (min_clearance && static_cast<int>(now_ / kDt) % 5 == 0)
        *min_clearance = std::min(*min_clearance, testing::ClearanceTo(grid_, robot->pose.translation()));
    }
    return step;
  }

  // The recovery's commands (velocity, reason) of a robot held at `pose` from now_ until its first
  // recovery is over; with `straight_moves` it carries out the recovery's straight moves (only
  // those: it stays at `pose` until the recovery, and does not turn).
  std::vector<std::pair<double, std::string>> RecoveryCommands(Navigation* nav, Pose2D pose,
                                                               const Costmap& costmap,
                                                               bool straight_moves = false,
                                                               std::vector<Pose2D>* poses = nullptr) {
    std::vector<std::pair<double, std::string>> seen;
    for (; now_ < options_.progress_timeout_s + options_.recovery_duration_s; now_ += kDt) {
      const NavigationStep step = nav->update(now_, pose, costmap, false, {});
      if (step.status == NavigationStatus::kRecovering && step.reason.rfind("recovery:", 0) == 0) {
        seen.emplace_back(step.command.velocity, step.reason);
        if (poses) poses->push_back(pose);
        if (straight_moves) {
          const double along = step.command.velocity * options_.follower.max_linear_velocity_mps * kDt;
          pose.x += along * std::cos(pose.theta);
          pose.y += along * std::sin(pose.theta);
        }
      }
    }
    return seen;
  }

  // Starts `nav` towards (2.0, 1.5) from `pose` with `teammate` (going to `its_target`) of right
  // of way, the robot held at `pose` until it yields.
  void StartYielding(Navigation* nav, const Costmap& costmap, const Pose2D& pose,
                     const Eigen::Vector2d& teammate, const Eigen::Vector2d& its_target) {
    NavigationGoal goal;
    goal.position = {2.0, 1.5};
    ASSERT_TRUE(nav->start(goal, costmap, pose, {}, now_).ok());
    nav->setRightOfWay({teammate}, {its_target});
    for (; now_ < options_.yield_after_s + 0.5; now_ += kDt) nav->update(now_, pose, costmap, false, {teammate});
    ASSERT_TRUE(nav->yielding());
  }

  OccupancyGrid grid_ = TwoRooms(0.05, 1.0, 1.5);
  NavigationOptions options_;
  double now_ = 0.0;
  bool saw_recovery_ = false;
};

TEST_F(NavigationTest, ReachesAGoalInTheOtherRoomThroughTheDoorWithoutTouchingWalls) {
  const Costmap costmap = BuildCostmap(grid_, CostmapOptions{});
  Navigation nav(options_);
  Unicycle robot;
  robot.pose = {2.0, 4.5, 0.0};
  NavigationGoal goal;
  goal.position = {8.0, 4.5};
  goal.yaw_rad = M_PI / 2;
  const Plan plan = nav.start(goal, costmap, robot.pose, {}, now_);
  ASSERT_TRUE(plan.ok()) << plan.reason;
  double min_clearance = 1e9;
  const NavigationStep end = Drive(&nav, &robot, costmap, 120.0, true, &min_clearance);
  ASSERT_EQ(end.status, NavigationStatus::kSucceeded) << end.reason;
  EXPECT_LE((robot.pose.translation() - goal.position).norm(), options_.follower.goal_tolerance_m);
  EXPECT_LE(std::abs(NormalizeAngle(robot.pose.theta - M_PI / 2)), options_.follower.yaw_tolerance_rad);
  // Half the Pioneer's width plus half a cell (wall cell centres vs. wall faces).
  EXPECT_GT(min_clearance, 0.2525 + 0.025);
  EXPECT_FALSE(nav.active());
  // Shortest route around the wall: start -> door corner (5, 2) -> goal, through the door's
  // 1 m width; the robot may not drive more than 1.25 x that.
  const double optimal = (Eigen::Vector2d(4.9, 2.0) - Eigen::Vector2d(2.0, 4.5)).norm() + 0.2 +
                         (Eigen::Vector2d(8.0, 4.5) - Eigen::Vector2d(5.1, 2.0)).norm();
  EXPECT_LE(robot.travelled_m, 1.25 * optimal);
}

TEST_F(NavigationTest, RefusesAnUnreachableGoalWithAReason) {
  OccupancyGrid closed = testing::Room(10.0, 6.0, 0.05);
  FillBox(&closed, 4.95, 0.0, 5.05, 6.0, kOccupied);
  const Costmap costmap = BuildCostmap(closed, CostmapOptions{});
  Navigation nav(options_);
  NavigationGoal goal;
  goal.position = {8.0, 3.0};
  const Plan plan = nav.start(goal, costmap, {2.0, 3.0, 0.0}, {}, 0.0);
  EXPECT_EQ(plan.status, PlanStatus::kUnreachable);
  EXPECT_FALSE(plan.reason.empty());
  EXPECT_FALSE(nav.active());
  goal.position = {std::nan(""), 1.0};
  EXPECT_EQ(nav.start(goal, costmap, {2.0, 3.0, 0.0}, {}, 0.0).status, PlanStatus::kInvalidGoal);
  goal.position = {2.0, 2.0};
  goal.yaw_rad = INFINITY;
  EXPECT_EQ(nav.start(goal, costmap, {2.0, 3.0, 0.0}, {}, 0.0).status, PlanStatus::kInvalidGoal);
}

TEST_F(NavigationTest, StuckRobotRecoversThenAbortsWithAReasonInBoundedTime) {
  const Costmap costmap = BuildCostmap(grid_, CostmapOptions{});
  Navigation nav(options_);
  Unicycle robot;
  robot.pose = {2.0, 4.5, 0.0};
  NavigationGoal goal;
  goal.position = {8.0, 4.5};
  ASSERT_TRUE(nav.start(goal, costmap, robot.pose, {}, now_).ok());
  const double bound = (options_.max_recoveries + 1) *
                       (options_.progress_timeout_s + options_.recovery_duration_s) + 1.0;
  const NavigationStep end = Drive(&nav, &robot, costmap, bound, /*robot_moves=*/false);
  ASSERT_EQ(end.status, NavigationStatus::kAborted);
  EXPECT_NE(end.reason.find("no progress"), std::string::npos) << end.reason;
  EXPECT_TRUE(saw_recovery_);
  EXPECT_FALSE(nav.active());
}

// The same stuck robot given a new goal nearby every 3 s (the exploration loop switching between
// cells of one frontier) aborts within the same bound: the stall carries over. A robot that made
// progress, or a goal after a pause, starts afresh.
TEST_F(NavigationTest, SwitchingGoalsDoesNotHideAStall) {
  const Costmap costmap = BuildCostmap(grid_, CostmapOptions{});
  Navigation nav(options_);
  const Pose2D pose{2.0, 4.5, 0.0};
  const double bound = (options_.max_recoveries + 1) *
                       (options_.progress_timeout_s + options_.recovery_duration_s) + 1.0;
  NavigationGoal goal;
  NavigationStep step;
  int switches = 0;
  for (; now_ < bound; now_ += kDt) {
    if (std::fmod(now_ + 1e-9, 3.0) < kDt) {
      goal.position = {8.0, switches % 2 == 0 ? 4.5 : 4.0};
      ASSERT_TRUE(nav.start(goal, costmap, pose, {}, now_).ok());
      ++switches;
    }
    step = nav.update(now_, pose, costmap, false, {});
    if (step.status == NavigationStatus::kAborted) break;
  }
  ASSERT_EQ(step.status, NavigationStatus::kAborted) << "after " << switches << " goals: " << step.reason;
  EXPECT_NE(step.reason.find("no progress"), std::string::npos) << step.reason;
  EXPECT_GT(switches, 5);
  // A goal after the abort (nothing followed until now) gets the full patience again.
  ASSERT_TRUE(nav.start(goal, costmap, pose, {}, now_).ok());
  const double fresh = now_;
  for (; now_ < fresh + options_.progress_timeout_s - 1.0; now_ += kDt) {
    step = nav.update(now_, pose, costmap, false, {});
    ASSERT_EQ(step.status, NavigationStatus::kActive) << step.reason;
  }
}

TEST_F(NavigationTest, ReplansWhenANewObstacleBlocksThePath) {
  // Two doors; the path takes the lower one, which is then closed in a new map.
  OccupancyGrid grid = TwoRooms(0.05, 1.0, 1.5);
  FillBox(&grid, 4.9, 4.0, 5.1, 5.0, kFree);
  CostmapBuilder builder{CostmapOptions{}};
  Navigation nav(options_);
  Unicycle robot;
  robot.pose = {2.0, 1.5, 0.0};
  NavigationGoal goal;
  goal.position = {8.0, 1.5};
  ASSERT_TRUE(nav.start(goal, builder.update(grid), robot.pose, {}, now_).ok());
  for (int i = 0; i < 10; ++i, now_ += kDt) robot.step(nav.update(now_, robot.pose, builder.costmap(), false, {}).command, kDt);
  FillBox(&grid, 4.9, 1.0, 5.1, 2.0, kOccupied);
  const NavigationStep step = nav.update(now_, robot.pose, builder.update(grid), true, {});
  EXPECT_TRUE(step.path_changed);
  bool uses_upper_door = false;
  for (const Eigen::Vector2d& p : nav.path()) uses_upper_door |= std::abs(p.x() - 5.0) < 0.05 && p.y() > 4.0;
  EXPECT_TRUE(uses_upper_door);
  grid_ = grid;
  const NavigationStep end = Drive(&nav, &robot, builder.costmap(), 200.0);
  EXPECT_EQ(end.status, NavigationStatus::kSucceeded) << end.reason;
}

// Two robots meet at a door: the one without right of way, making no progress, drives to a
// refuge off its path and away from the teammate, waits while the teammate is near, and then
// goes on to its goal.
TEST_F(NavigationTest, YieldsToATeammateWithRightOfWayThenResumes) {
  const Costmap costmap = BuildCostmap(grid_, CostmapOptions{});
  Navigation nav(options_);
  Unicycle robot;
  robot.pose = {6.2, 1.5, M_PI};
  NavigationGoal goal;
  goal.position = {2.0, 1.5};
  ASSERT_TRUE(nav.start(goal, costmap, robot.pose, {}, now_).ok());
  const std::vector<Eigen::Vector2d> path_ahead = nav.path();
  const Eigen::Vector2d teammate(4.3, 1.5);  // in the door's other mouth, coming this way
  nav.setRightOfWay({teammate});
  // Blocked by the teammate: no progress.
  NavigationStep step;
  for (; now_ < options_.yield_after_s + 0.5; now_ += kDt)
    step = nav.update(now_, robot.pose, costmap, false, {teammate});
  ASSERT_TRUE(nav.yielding());
  EXPECT_EQ(step.status, NavigationStatus::kRecovering);
  EXPECT_NE(step.reason.find("yielding"), std::string::npos) << step.reason;
  const double wait_end = now_ + 20.0;
  double min_clearance = 1e9;
  for (; now_ < wait_end; now_ += kDt) {
    step = nav.update(now_, robot.pose, costmap, false, {teammate});
    ASSERT_EQ(step.status, NavigationStatus::kRecovering) << step.reason;
    robot.step(step.command, kDt);
    min_clearance = std::min(min_clearance, testing::ClearanceTo(grid_, robot.pose.translation()));
  }
  EXPECT_GE((robot.pose.translation() - teammate).norm(), options_.yield_clearance_m - 0.3);
  double off_path = 1e9;
  for (const Eigen::Vector2d& p : path_ahead) off_path = std::min(off_path, (p - robot.pose.translation()).norm());
  EXPECT_GT(off_path, 0.6);  // out of the teammate's way
  EXPECT_GT(min_clearance, 0.2525);
  // The teammate has passed: on to the goal.
  nav.setRightOfWay({});
  const NavigationStep end = Drive(&nav, &robot, costmap, now_ + 120.0);
  EXPECT_EQ(end.status, NavigationStatus::kSucceeded) << end.reason;
  EXPECT_FALSE(nav.yielding());
}

// A teammate with right of way behind the robot, on the same way, is no reason to yield.
TEST_F(NavigationTest, DoesNotYieldToATeammateBehind) {
  const Costmap costmap = BuildCostmap(grid_, CostmapOptions{});
  Navigation nav(options_);
  const Pose2D pose{6.2, 1.5, M_PI};
  NavigationGoal goal;
  goal.position = {2.0, 1.5};
  ASSERT_TRUE(nav.start(goal, costmap, pose, {}, now_).ok());
  nav.setRightOfWay({{7.4, 1.6}});
  for (; now_ < 2.0 * options_.yield_after_s; now_ += kDt) nav.update(now_, pose, costmap, false, {{7.4, 1.6}});
  EXPECT_FALSE(nav.yielding());
}

// Nor is one beside the way ahead, in front but 1.2 m to the side (waiting next to a door the
// robot is about to take): only a teammate whose body is on the way blocks it. The same teammate
// on the way, 1.2 m ahead, makes it yield.
TEST_F(NavigationTest, YieldsOnlyToATeammateOnTheWayAhead) {
  const Costmap costmap = BuildCostmap(grid_, CostmapOptions{});
  const auto yields = [&](const Eigen::Vector2d& teammate) {
    Navigation nav(options_);
    const Pose2D pose{2.0, 2.0, 0.0};
    NavigationGoal goal;
    goal.position = {2.0, 4.5};
    double now = 0.0;
    EXPECT_TRUE(nav.start(goal, costmap, pose, {}, now).ok());
    nav.setRightOfWay({teammate});
    for (; now < 2.0 * options_.yield_after_s; now += kDt) nav.update(now, pose, costmap, false, {teammate});
    return nav.yielding();
  };
  EXPECT_FALSE(yields({3.2, 2.6}));  // 1.34 m away, 1.2 m beside the way north
  EXPECT_TRUE(yields({2.0, 3.2}));   // on it
}

// The recovery backs off blind (the laser looks ahead): not with a teammate right behind.
TEST_F(NavigationTest, RecoveryDoesNotBackIntoATeammateBehind) {
  const Costmap costmap = BuildCostmap(grid_, CostmapOptions{});
  Navigation nav(options_);
  const Pose2D pose{2.0, 4.5, 0.0};
  NavigationGoal goal;
  goal.position = {8.0, 4.5};
  ASSERT_TRUE(nav.start(goal, costmap, pose, {}, now_).ok());
  bool recovered = false, backed_off_alone = false;
  for (; now_ < 2.0 * (options_.progress_timeout_s + options_.recovery_duration_s); now_ += kDt) {
    const bool alone = now_ > options_.progress_timeout_s + options_.recovery_duration_s;
    const std::vector<Eigen::Vector2d> team =
        alone ? std::vector<Eigen::Vector2d>{} : std::vector<Eigen::Vector2d>{{1.2, 4.5}};
    const NavigationStep step = nav.update(now_, pose, costmap, false, team);
    if (step.status != NavigationStatus::kRecovering) continue;
    recovered = true;
    if (!alone) {
      EXPECT_GE(step.command.velocity, 0.0) << "at " << now_ << ": " << step.reason;
    }
    backed_off_alone |= alone && step.command.velocity < 0.0;
  }
  EXPECT_TRUE(recovered);
  EXPECT_TRUE(backed_off_alone);  // without the teammate it does back off
  // Driving with the teammate behind: stop mode (the operator's escape backs off blind too). A
  // fresh goal (the stuck one cancelled: its stall does not carry over).
  nav.cancel();
  ASSERT_TRUE(nav.start(goal, costmap, pose, {}, now_).ok());
  EXPECT_TRUE(nav.update(now_, pose, costmap, false, {{1.2, 4.5}}).command.stop_at_obstacles);
  EXPECT_FALSE(nav.update(now_ += kDt, pose, costmap, false, {{3.0, 4.5}}).command.stop_at_obstacles);
}

// The refuge also keeps off the way the teammate with right of way is going to take (known from
// its shared target), not only off the yielding robot's own way: waiting where the teammate comes
// out of the door would block it again.
TEST_F(NavigationTest, TheRefugeKeepsOffTheWayOfTheTeammateWithRightOfWay) {
  const Costmap costmap = BuildCostmap(grid_, CostmapOptions{});
  // The teammate goes on east past the robot's place: the nearest refuge off the robot's own way
  // (east of it) is on the teammate's.
  const Eigen::Vector2d teammate(4.3, 1.5), its_target(8.5, 1.5);
  const std::vector<Eigen::Vector2d> its_way =
      Planner(options_.planner).plan(costmap, teammate, its_target).points;
  const auto refuge_distance_to_its_way = [&](bool share_target) {
    Navigation nav(options_);
    Unicycle robot;
    robot.pose = {6.2, 1.5, M_PI};
    NavigationGoal goal;
    goal.position = {2.0, 1.5};
    double now = 0.0;
    EXPECT_TRUE(nav.start(goal, costmap, robot.pose, {}, now).ok());
    if (share_target)
      nav.setRightOfWay({teammate}, {its_target});
    else
      nav.setRightOfWay({teammate});
    // Blocked by the teammate (no progress) until it yields, then to the refuge.
    for (; now < options_.yield_after_s + 0.5; now += kDt) nav.update(now, robot.pose, costmap, false, {teammate});
    EXPECT_TRUE(nav.yielding());
    for (const double end = now + 20.0; now < end; now += kDt)
      robot.step(nav.update(now, robot.pose, costmap, false, {teammate}).command, kDt);
    EXPECT_TRUE(nav.yielding());
    double closest = 1e9;
    for (const Eigen::Vector2d& p : its_way) closest = std::min(closest, (p - robot.pose.translation()).norm());
    return closest;
  };
  const double blind = refuge_distance_to_its_way(false);
  const double informed = refuge_distance_to_its_way(true);
  EXPECT_GE(informed, options_.yield_clearance_m - 0.3) << "without the target: " << blind;
  EXPECT_LT(blind, options_.yield_clearance_m - 0.3) << "the scenario must need the target";
}

// The laser does not see behind the robot: the recovery backs off only over ground the map knows
// as free; with unknown ground behind it turns only.
TEST_F(NavigationTest, RecoveryDoesNotBackOntoUnknownGround) {
  OccupancyGrid grid = grid_;
  FillBox(&grid, 0.0, 3.5, 1.6, 5.5, kUnknown);  // behind the robot, never seen
  const Costmap costmap = BuildCostmap(grid, CostmapOptions{});
  Navigation nav(options_);
  const Pose2D pose{2.0, 4.5, 0.0};
  NavigationGoal goal;
  goal.position = {8.0, 4.5};
  ASSERT_TRUE(nav.start(goal, costmap, pose, {}, now_).ok());
  bool recovered = false;
  for (; now_ < options_.progress_timeout_s + options_.recovery_duration_s; now_ += kDt) {
    const NavigationStep step = nav.update(now_, pose, costmap, false, {});
    if (step.status != NavigationStatus::kRecovering) continue;
    recovered = true;
    EXPECT_GE(step.command.velocity, 0.0) << "at " << now_ << ": " << step.reason;
  }
  EXPECT_TRUE(recovered);
}

// A robot that cannot back off (a wall right behind it) drives ahead in the first half of the
// recovery, over ground the map knows as free, then turns: one that cannot turn where it stands
// (in a door) gets out first. With the way ahead not free either, it only turns.
TEST_F(NavigationTest, RecoveryDrivesAheadWhenItCannotBackOff) {
  const auto recovery_velocities = [&](double ahead_wall_x) {
    OccupancyGrid grid = grid_;
    FillBox(&grid, 1.1, 3.5, 1.4, 5.5, kOccupied);  // behind the robot, outside its narrow cells
    if (ahead_wall_x > 0.0) FillBox(&grid, ahead_wall_x, 3.5, ahead_wall_x + 0.3, 5.5, kOccupied);
    const Costmap costmap = BuildCostmap(grid, CostmapOptions{});
    Navigation nav(options_);
    const Pose2D pose{2.0, 4.5, 0.0};
    NavigationGoal goal;
    goal.position = {2.0, 1.5};  // behind and to the side: the path starts with a turn
    now_ = 0.0;
    EXPECT_TRUE(nav.start(goal, costmap, pose, {}, now_).ok());
    return RecoveryCommands(&nav, pose, costmap);
  };
  const auto open_ahead = recovery_velocities(-1.0);
  ASSERT_FALSE(open_ahead.empty());
  EXPECT_GT(open_ahead.front().first, 0.0) << open_ahead.front().second;
  EXPECT_EQ(open_ahead.front().second, "recovery: driving ahead");
  EXPECT_EQ(open_ahead.back().second, "recovery: turning towards the path");
  for (const auto& [velocity, reason] : open_ahead) EXPECT_GE(velocity, 0.0) << reason;
  const auto blocked_ahead = recovery_velocities(2.5);  // a wall 0.5 m ahead as well
  ASSERT_FALSE(blocked_ahead.empty());
  for (const auto& [velocity, reason] : blocked_ahead) EXPECT_EQ(velocity, 0.0) << reason;
}

// A robot just through a door (its rear between the jambs, its own cell narrow) whose path leads
// back through it cannot turn there: a rectangular body turning between the jambs wedges askew
// (hospital runs: robots sat in a door for 400-740 s). Its recovery backs off straight for the
// whole recovery, out of the door, instead of turning towards the path in the second half.
TEST_F(NavigationTest, RecoveryInADoorDrivesStraightOutBeforeItTurns) {
  const Costmap costmap = BuildCostmap(TwoRooms(0.05, 0.95, 1.5), CostmapOptions{});
  Navigation nav(options_);
  const Pose2D pose{5.15, 1.5, 0.0};  // the wall is x 4.95-5.05
  NavigationGoal goal;
  goal.position = {2.0, 1.5};  // back through the door: the path starts with a half turn
  ASSERT_TRUE(nav.start(goal, costmap, pose, {}, now_).ok());
  std::vector<Pose2D> poses;
  const auto seen = RecoveryCommands(&nav, pose, costmap, true, &poses);
  ASSERT_GT(seen.size(), 30u);
  // It backs off all the way out of the door's narrow cells, and turns only out of them.
  int backing_off = 0;
  for (size_t k = 0; k < seen.size(); ++k) {
    const int cell = costmap.geometry.worldToIndex(poses[k].translation());
    if (costmap.penalty[static_cast<size_t>(cell)] >= options_.narrow_penalty) {
      EXPECT_EQ(seen[k].second, "recovery: backing off") << "x " << poses[k].x;
      EXPECT_LT(seen[k].first, 0.0) << seen[k].second;
      ++backing_off;
    }
  }
  EXPECT_GT(backing_off, 10);
  EXPECT_LT(poses.back().x, 4.8);
}

// The operator does not carry out a move it sees would touch: a recovery's straight move that
// does not get the robot anywhere is given up, so a robot its operator holds in a door backs off,
// then drives ahead, then turns (hospital runs: told to back off for 800 s, it never moved); in
// the open, the first half's back-off gives way to driving ahead.
TEST_F(NavigationTest, RecoveryGivesUpAStraightMoveTheRobotDoesNotMake) {
  const auto reasons = [&](const Costmap& costmap, const Pose2D& pose) {
    Navigation nav(options_);
    NavigationGoal goal;
    goal.position = {2.0, 1.5};
    now_ = 0.0;
    EXPECT_TRUE(nav.start(goal, costmap, pose, {}, now_).ok());
    std::vector<std::string> changes;
    for (const auto& [velocity, reason] : RecoveryCommands(&nav, pose, costmap))
      if (changes.empty() || changes.back() != reason) changes.push_back(reason);
    return changes;
  };
  const std::vector<std::string> door = reasons(
      BuildCostmap(TwoRooms(0.05, 0.95, 1.5), CostmapOptions{}), Pose2D{5.15, 1.5, 0.0});
  EXPECT_EQ(door, (std::vector<std::string>{"recovery: backing off", "recovery: driving ahead",
                                            "recovery: turning towards the path"}));
  const std::vector<std::string> open =
      reasons(BuildCostmap(grid_, CostmapOptions{}), Pose2D{7.0, 1.5, 0.0});
  EXPECT_EQ(open, (std::vector<std::string>{"recovery: backing off", "recovery: driving ahead",
                                            "recovery: turning towards the path"}));
}

// Robots packed at the start leave in turn: a robot holds (zero motion, stop mode) while a
// teammate that leaves first is near, and sets off once it has moved away; later goals are not
// held again.
TEST_F(NavigationTest, LeavesTheStartInTurn) {
  const Costmap costmap = BuildCostmap(grid_, CostmapOptions{});
  Navigation nav(options_);
  Unicycle robot;
  robot.pose = {2.0, 4.5, 0.0};
  NavigationGoal goal;
  goal.position = {3.5, 2.0};
  ASSERT_TRUE(nav.start(goal, costmap, robot.pose, {}, now_).ok());
  Eigen::Vector2d teammate(2.0, 3.5);  // 1 m away, leaves first
  NavigationStep step;
  for (; now_ < 5.0; now_ += kDt) {
    nav.setDepartFirst({teammate});
    step = nav.update(now_, robot.pose, costmap, false, {teammate});
    ASSERT_EQ(step.status, NavigationStatus::kActive) << step.reason;
    EXPECT_EQ(step.command.velocity, 0.0);
    EXPECT_EQ(step.command.turn, 0.0);
    EXPECT_TRUE(step.command.stop_at_obstacles);
    robot.step(step.command, kDt);
  }
  EXPECT_NE(step.reason.find("in turn"), std::string::npos) << step.reason;
  teammate = {6.0, 1.5};  // it left through the door
  nav.setDepartFirst({teammate});
  const NavigationStep end = Drive(&nav, &robot, costmap, 60.0);
  EXPECT_EQ(end.status, NavigationStatus::kSucceeded) << end.reason;
  // The next goal sets off at once, even with the teammate close again.
  goal.position = {2.0, 4.5};
  ASSERT_TRUE(nav.start(goal, costmap, robot.pose, {}, now_).ok());
  nav.setDepartFirst({robot.pose.translation() + Eigen::Vector2d(0.0, -1.0)});
  step = nav.update(now_, robot.pose, costmap, false, {});
  EXPECT_GT(std::abs(step.command.velocity) + std::abs(step.command.turn), 0.0) << step.reason;
}

// Turning on the spot (a look) is not leaving: it is not held, and the next goal still is.
TEST_F(NavigationTest, ATurnOnTheSpotIsNotHeldAndKeepsTheHold) {
  const Costmap costmap = BuildCostmap(grid_, CostmapOptions{});
  Navigation nav(options_);
  Unicycle robot;
  robot.pose = {2.0, 4.5, 0.0};
  const Eigen::Vector2d teammate(2.0, 3.5);  // 1 m away, leaves first
  NavigationGoal look;
  look.position = robot.pose.translation();
  look.yaw_rad = M_PI;
  ASSERT_TRUE(nav.start(look, costmap, robot.pose, {}, now_).ok());
  nav.setDepartFirst({teammate});
  const NavigationStep turned = Drive(&nav, &robot, costmap, 20.0);
  ASSERT_EQ(turned.status, NavigationStatus::kSucceeded) << turned.reason;
  EXPECT_LT(std::abs(NormalizeAngle(robot.pose.theta - M_PI)), 0.3);
  EXPECT_LT((robot.pose.translation() - look.position).norm(), options_.follower.goal_tolerance_m);
  NavigationGoal leave;
  leave.position = {3.5, 2.0};
  ASSERT_TRUE(nav.start(leave, costmap, robot.pose, {}, now_).ok());
  nav.setDepartFirst({teammate});
  const NavigationStep held = nav.update(now_, robot.pose, costmap, false, {teammate});
  EXPECT_NE(held.reason.find("in turn"), std::string::npos) << held.reason;
  EXPECT_EQ(held.command.velocity, 0.0);
  EXPECT_EQ(held.command.turn, 0.0);
}

// A teammate that leaves first but stays near holds the departure departure_max_wait_s at most.
TEST_F(NavigationTest, TheDepartureHoldIsBounded) {
  const Costmap costmap = BuildCostmap(grid_, CostmapOptions{});
  Navigation nav(options_);
  const Pose2D pose{2.0, 4.5, 0.0};
  NavigationGoal goal;
  goal.position = {3.5, 2.0};
  ASSERT_TRUE(nav.start(goal, costmap, pose, {}, now_).ok());
  nav.setDepartFirst({{2.0, 3.5}});
  double set_off_s = -1.0;
  for (; now_ < options_.departure_max_wait_s + 2.0 && set_off_s < 0.0; now_ += kDt) {
    const NavigationStep step = nav.update(now_, pose, costmap, false, {});
    if (step.reason.find("in turn") == std::string::npos) set_off_s = now_;
  }
  EXPECT_NEAR(set_off_s, options_.departure_max_wait_s, 2 * kDt);
  // With the hold off, at once.
  options_.departure_clearance_m = 0.0;
  Navigation eager(options_);
  ASSERT_TRUE(eager.start(goal, costmap, pose, {}, 0.0).ok());
  eager.setDepartFirst({{2.0, 3.5}});
  EXPECT_EQ(eager.update(0.0, pose, costmap, false, {}).reason.find("in turn"), std::string::npos);
}

// Standing still is measured from where the teammate settled: small moves (turning on the spot,
// estimate jitter) do not restart it, a move beyond the radius does; old states are ignored.
TEST(StillnessTracker, CountsFromWhereTheTeammateSettled) {
  StillnessTracker still(0.3);
  EXPECT_EQ(still.stillFor(1, 5.0), 0.0);
  still.update(1, {2.0, 5.0}, 1.0);
  still.update(1, {2.2, 5.1}, 4.0);
  EXPECT_DOUBLE_EQ(still.stillFor(1, 11.0), 10.0);
  still.update(1, {2.4, 5.0}, 12.0);  // 0.4 m from where it settled: it moves
  EXPECT_DOUBLE_EQ(still.stillFor(1, 13.0), 1.0);
  still.update(1, {5.0, 5.0}, 11.5);  // older than the last state: ignored
  EXPECT_DOUBLE_EQ(still.stillFor(1, 13.0), 1.0);
  still.update(1, {std::nan(""), 5.0}, 14.0);
  EXPECT_DOUBLE_EQ(still.stillFor(1, 14.0), 2.0);
  EXPECT_EQ(still.stillFor(2, 14.0), 0.0);
}

// navigator_door's deadlock (a clean-clone CI run): two robots side by side 0.8 m apart at the
// mouth of a door both yielded to a teammate in the door and stood still. Their refuges are not
// the cause: each keeps off the other's body (south and north, 1.5 m).
TEST_F(NavigationTest, TheRefugesOfRobotsYieldingSideBySideKeepOffEachOther) {
  OccupancyGrid world = testing::Room(14.0, 10.0, 0.05);
  FillBox(&world, 6.95, 0.0, 7.05, 10.0, kOccupied);
  FillBox(&world, 6.9, 3.3, 7.1, 4.7, kFree);
  const Costmap costmap = BuildCostmap(world, CostmapOptions{});
  const Eigen::Vector2d in_door(7.36, 3.95), its_target(11.0, 4.0);
  const Pose2D a{8.19, 3.55, M_PI}, b{8.10, 4.35, M_PI};
  for (const auto& [self, other] : {std::make_pair(a, b), std::make_pair(b, a)}) {
    Navigation nav(options_);
    NavigationGoal goal;
    goal.position = {2.0, 4.0};
    double now = 0.0;
    ASSERT_TRUE(nav.start(goal, costmap, self, {}, now).ok());
    nav.setRightOfWay({in_door}, {its_target});
    const std::vector<Eigen::Vector2d> team = {in_door, other.translation()};
    for (; now < options_.yield_after_s + 0.5 && !nav.yielding(); now += kDt)
      nav.update(now, self, costmap, false, team);
    ASSERT_TRUE(nav.yielding());
    ASSERT_FALSE(nav.path().empty()) << "no refuge";
    double closest = 1e9;
    for (const Eigen::Vector2d& p : nav.path()) closest = std::min(closest, (p - other.translation()).norm());
    EXPECT_GT(closest, 0.6) << "from (" << self.x << ", " << self.y << "): the refuge passes through the teammate";
  }
}

// A yielding robot that cannot get to its refuge (held here: the turn blocked by a teammate
// beside it) backs straight off, then looks for a refuge again, instead of standing in the way
// for yield_max_s; with a teammate right behind it (no back-off) it looks again from there.
TEST_F(NavigationTest, AStalledYieldBacksOffAndLooksAgain) {
  const Costmap costmap = BuildCostmap(grid_, CostmapOptions{});
  const Eigen::Vector2d teammate(4.3, 1.5);  // in the door's other mouth, coming this way
  const auto run = [&](const std::vector<Eigen::Vector2d>& others, double* backoff_s, double* end_s,
                       int* refuges) {
    Navigation nav(options_);
    const Pose2D pose{6.2, 1.5, M_PI};
    NavigationGoal goal;
    goal.position = {2.0, 1.5};
    double now = 0.0;
    EXPECT_TRUE(nav.start(goal, costmap, pose, {}, now).ok());
    nav.setRightOfWay({teammate});
    std::vector<Eigen::Vector2d> team = others;
    team.push_back(teammate);
    *backoff_s = *end_s = -1.0;
    *refuges = 0;
    bool was_yielding = false;
    for (; now < 2.0 * options_.yield_max_s; now += kDt) {
      const NavigationStep step = nav.update(now, pose, costmap, false, team);
      if (was_yielding && !nav.yielding()) {
        *end_s = now;
        break;
      }
      was_yielding = nav.yielding();
      if (step.command.velocity < 0.0 && *backoff_s < 0.0) *backoff_s = now;
      *refuges += nav.yielding() && step.path_changed && !nav.path().empty();
    }
  };
  double backoff_s, end_s;
  int refuges;
  run({}, &backoff_s, &end_s, &refuges);
  const double stalled_s = options_.yield_after_s + options_.yield_stall_s;
  EXPECT_GT(backoff_s, stalled_s - 0.5);
  EXPECT_LT(backoff_s, stalled_s + 1.0);
  EXPECT_GE(refuges, 2);  // looked again after the back-off
  // Still yielding until yield_max_s: the teammate is on the way.
  EXPECT_GT(end_s, options_.yield_max_s);
  run({{7.2, 1.5}}, &backoff_s, &end_s, &refuges);  // a teammate right behind
  EXPECT_LT(backoff_s, 0.0);
  EXPECT_GE(refuges, 2);  // looked again from where it stands
  EXPECT_GT(end_s, options_.yield_max_s);
}

// The way to the refuge may cross the way of the teammate it gives way to: the yielding robot
// does not drive forward while that teammate is in front of it within yield_clearance_m (it turns
// on the spot first), and still gets to a refuge off the teammate's way (navigator_door: a
// yielding robot drove nose first into the side of the one coming out of the door).
TEST_F(NavigationTest, AYieldingRobotDoesNotDriveAtTheTeammateItGivesWayTo) {
  const Costmap costmap = BuildCostmap(grid_, CostmapOptions{});
  const Eigen::Vector2d teammate(5.6, 1.5), its_target(9.0, 1.5);  // just out of the door, going east
  Navigation nav(options_);
  Unicycle robot;
  robot.pose = {6.6, 2.0, M_PI};
  ASSERT_NO_FATAL_FAILURE(StartYielding(&nav, costmap, robot.pose, teammate, its_target));
  int at_it = 0, held = 0;
  for (const double end = now_ + 20.0; now_ < end; now_ += kDt) {
    const NavigationStep step = nav.update(now_, robot.pose, costmap, false, {teammate});
    const Eigen::Vector2d to = teammate - robot.pose.translation();
    const bool in_front = to.norm() <= options_.yield_clearance_m &&
                          to.dot(Eigen::Vector2d(std::cos(robot.pose.theta), std::sin(robot.pose.theta))) > 0.0;
    at_it += in_front && step.command.velocity > 0.0;
    held += step.reason.find("holding") != std::string::npos;
    robot.step(step.command, kDt);
  }
  EXPECT_EQ(at_it, 0);
  EXPECT_GT(held, 0);  // the scenario needs the rule
  EXPECT_TRUE(nav.yielding());
  EXPECT_GE((robot.pose.translation() - teammate).norm(), options_.yield_clearance_m - 0.3);
}

// A yielding robot askew in a door does not turn on the spot towards its refuge (the jambs
// stop a rectangular body): it drives straight out of the narrow part, away from the teammate
// it gives way to, and turns where there is room (navigator_door: one wedged so for 90 s).
TEST_F(NavigationTest, AYieldingRobotInADoorDrivesStraightOutBeforeItTurns) {
  const Costmap costmap = BuildCostmap(TwoRooms(0.05, 1.4, 1.5), CostmapOptions{});
  const auto narrow = [&](const Eigen::Vector2d& p) {
    const int cell = costmap.geometry.worldToIndex(p);
    return cell >= 0 && costmap.penalty[static_cast<size_t>(cell)] >= options_.narrow_penalty;
  };
  const Eigen::Vector2d teammate(3.9, 1.2), its_target(8.5, 1.5);  // west of the door, coming east
  Navigation nav(options_);
  Unicycle robot;
  robot.pose = {4.93, 1.77, -0.34};  // in the door (x 4.95-5.05, y 0.8-2.2), near its upper jamb
  ASSERT_TRUE(narrow(robot.pose.translation()));
  ASSERT_NO_FATAL_FAILURE(StartYielding(&nav, costmap, robot.pose, teammate, its_target));
  int turns_in_the_door = 0, straight_out = 0;
  for (const double end = now_ + 20.0; now_ < end; now_ += kDt) {
    const NavigationStep step = nav.update(now_, robot.pose, costmap, false, {teammate});
    turns_in_the_door += narrow(robot.pose.translation()) && step.command.velocity == 0.0 && step.command.turn != 0.0;
    straight_out += step.reason.find("straight out") != std::string::npos;
    robot.step(step.command, kDt);
  }
  EXPECT_EQ(turns_in_the_door, 0);
  EXPECT_GT(straight_out, 0);
  EXPECT_TRUE(nav.yielding());
  EXPECT_GE((robot.pose.translation() - teammate).norm(), options_.yield_clearance_m - 0.3);
  EXPECT_FALSE(narrow(robot.pose.translation()));
}

// A teammate that gives way to this robot, ahead on its way, gets room to turn out of it: the
// robot holds two robot lengths (1.3 m) off (navigator_door: driven up to 0.7 m of a robot
// yielding in the door, it left it no room to turn), for give_way_hold_s. Not for one it plans
// around (right of way, at its start, standing still): that one will not move for it.
TEST_F(NavigationTest, HoldsOffATeammateThatGivesWayOnItsWayAhead) {
  const Costmap costmap = BuildCostmap(grid_, CostmapOptions{});
  const Eigen::Vector2d teammate(5.0, 1.5);  // in the door
  // The closest approach within `duration_s`.
  // With `flicker`, every third update does not list the teammate (a stale state, a replan).
  // From `parked` (if given), the robot does not move.
  const auto closest = [&](bool plan_around, int* held, double duration_s = 10.0, bool flicker = false,
                           std::optional<Pose2D> parked = std::nullopt) {
    Navigation nav(options_);
    Unicycle robot;
    robot.pose = parked.value_or(Pose2D{2.5, 1.5, 0.0});
    NavigationGoal goal;
    goal.position = {8.0, 1.5};
    double now = 0.0;
    EXPECT_TRUE(nav.start(goal, costmap, robot.pose, {}, now).ok());
    if (plan_around) nav.setPlanAround({teammate});
    double nearest = 1e9;
    *held = 0;
    for (int k = 0; now < duration_s; now += kDt, ++k) {
      const std::vector<Eigen::Vector2d> team =
          flicker && k % 3 == 0 ? std::vector<Eigen::Vector2d>{} : std::vector<Eigen::Vector2d>{teammate};
      const NavigationStep step = nav.update(now, robot.pose, costmap, false, team);
      *held += step.reason.find("holding") != std::string::npos;
      if (!parked) robot.step(step.command, kDt);
      nearest = std::min(nearest, (robot.pose.translation() - teammate).norm());
    }
    return nearest;
  };
  int held = 0;
  EXPECT_GE(closest(false, &held), 1.25);
  EXPECT_GT(held, 0);
  EXPECT_LT(closest(true, &held), 1.0);  // a teammate that will not move: the robot goes on
  EXPECT_EQ(held, 0);
  // The hold is over after give_way_hold_s: where two can pass side by side it must not last.
  EXPECT_LT(closest(false, &held, 10.0 + options_.give_way_hold_s), 1.0);
  EXPECT_LE(held, std::lround(options_.give_way_hold_s / kDt) + 2);
  // A teammate missing from an update now and then does not start a new encounter: a robot
  // that does not move (held 1.2 m off) is held for give_way_hold_s in all.
  EXPECT_LE(closest(false, &held, 10.0 + options_.give_way_hold_s, true, Pose2D{3.8, 1.5, 0.0}), 1.3);
  EXPECT_GT(held, 0);
  EXPECT_LE(held, std::lround(options_.give_way_hold_s / kDt) + 2);
}

// max_yields bounds the yields that did not work (the teammate never cleared the way), not the
// ones after which it passed: a robot that met teammates with right of way one after another
// must still make way for the next one.
TEST_F(NavigationTest, OnlyYieldsThatTimedOutCountAgainstMaxYields) {
  const Costmap costmap = BuildCostmap(grid_, CostmapOptions{});
  const Eigen::Vector2d teammate(4.3, 1.5);
  const Pose2D pose{6.2, 1.5, M_PI};  // held: blocked
  NavigationGoal goal;
  goal.position = {2.0, 1.5};
  const auto yields_within = [&](Navigation* nav, double* now, double seconds) {
    for (const double end = *now + seconds; *now < end; *now += kDt) {
      nav->update(*now, pose, costmap, false, {teammate});
      if (nav->yielding()) return true;
    }
    return false;
  };
  {
    Navigation nav(options_);
    double now = 0.0;
    ASSERT_TRUE(nav.start(goal, costmap, pose, {}, now).ok());
    for (int k = 0; k < options_.max_yields + 2; ++k) {
      nav.setRightOfWay({teammate});
      ASSERT_TRUE(yields_within(&nav, &now, options_.yield_after_s + 1.0)) << "encounter " << k;
      nav.setRightOfWay({});  // it passed
      nav.update(now += kDt, pose, costmap, false, {});
      ASSERT_FALSE(nav.yielding());
    }
  }
  Navigation nav(options_);
  double now = 0.0;
  ASSERT_TRUE(nav.start(goal, costmap, pose, {}, now).ok());
  nav.setRightOfWay({teammate});  // it never passes
  for (int k = 0; k < options_.max_yields; ++k) {
    ASSERT_TRUE(yields_within(&nav, &now, options_.yield_after_s + 1.0)) << "yield " << k;
    while (nav.yielding() && now < 1000.0) nav.update(now += kDt, pose, costmap, false, {teammate});
  }
  EXPECT_FALSE(yields_within(&nav, &now, options_.yield_after_s + 1.0));
}

// A teammate without right of way that yields but stands still in the way for a whole wait (in
// CI: askew in the door, yielding to this robot, it could neither turn nor back out) is stuck:
// this robot then yields to it, waiving its right of way while it does, drives off the way and
// lets it pass. One that moved meanwhile, or one that is not yielding (a queue), is waited for
// again.
TEST_F(NavigationTest, YieldsToATeammateStuckInItsWay) {
  const Costmap costmap = BuildCostmap(grid_, CostmapOptions{});
  NavigationGoal goal;
  goal.position = {8.0, 1.5};
  const Pose2D held{3.8, 1.5, 0.0};  // 1.2 m before the teammate, blocked by it
  const Eigen::Vector2d in_door(5.0, 1.5);
  // Updates with the robot held and the teammate at `teammate(now)` until the robot yields or
  // `until_s`; returns when it yielded (-1: never) and counts the waits.
  const auto yields_at = [&](Navigation* nav, double* now, double until_s, int* waits, auto teammate) {
    for (; *now < until_s; *now += kDt) {
      const NavigationStep step = nav->update(*now, held, costmap, false, {teammate(*now)});
      *waits += step.reason == "waiting for a teammate ahead";
      if (nav->yielding()) {
        EXPECT_NE(step.reason.find("stuck in the way"), std::string::npos) << step.reason;
        return *now;
      }
    }
    return -1.0;
  };
  {
    Navigation nav(options_);
    double now = 0.0;
    ASSERT_TRUE(nav.start(goal, costmap, held, {}, now).ok());
    nav.setYieldingTeammates({in_door});
    int waits = 0;
    const double at = yields_at(&nav, &now, 3.0 * options_.progress_timeout_s, &waits,
                                [&](double) { return in_door; });
    EXPECT_EQ(waits, 1);
    EXPECT_NEAR(at, 2.0 * options_.progress_timeout_s, 1.0);
    EXPECT_TRUE(nav.waivesRightOfWay());
    // It drives off the teammate's way and waits there while the teammate stays.
    Unicycle robot;
    robot.pose = held;
    for (const double end = now + 20.0; now < end; now += kDt) {
      const NavigationStep step = nav.update(now, robot.pose, costmap, false, {in_door});
      ASSERT_EQ(step.status, NavigationStatus::kRecovering) << step.reason;
      robot.step(step.command, kDt);
    }
    EXPECT_GE((robot.pose.translation() - in_door).norm(), options_.yield_clearance_m - 0.3);
    EXPECT_GT(std::abs(robot.pose.y - 1.5), 0.6);  // off the way through the door
    // The teammate, yielding no more, comes out of the door and goes on past the robot, to the
    // left room's far end.
    nav.setYieldingTeammates({});
    Eigen::Vector2d teammate = in_door;
    for (; teammate.x() > 0.8; now += kDt) {
      teammate.x() -= 0.05;
      nav.update(now, robot.pose, costmap, false, {teammate});
    }
    EXPECT_FALSE(nav.yielding());
    EXPECT_FALSE(nav.waivesRightOfWay());
    const NavigationStep end = Drive(&nav, &robot, costmap, now + 120.0);
    EXPECT_EQ(end.status, NavigationStatus::kSucceeded) << end.reason;
  }
  {
    // The yielding teammate moved 0.6 m on during the wait: not stuck.
    Navigation nav(options_);
    double now = 0.0;
    ASSERT_TRUE(nav.start(goal, costmap, held, {}, now).ok());
    int waits = 0;
    const double at = yields_at(&nav, &now, 2.5 * options_.progress_timeout_s, &waits, [&](double t) {
      const Eigen::Vector2d p = t < 1.5 * options_.progress_timeout_s ? in_door : Eigen::Vector2d(in_door.x() + 0.6, 1.5);
      nav.setYieldingTeammates({p});
      return p;
    });
    EXPECT_EQ(at, -1.0);
    EXPECT_EQ(waits, 2);
    EXPECT_FALSE(nav.waivesRightOfWay());
  }
  {
    // One that stands still but is not yielding (the head of a queue): waited for.
    Navigation nav(options_);
    double now = 0.0;
    ASSERT_TRUE(nav.start(goal, costmap, held, {}, now).ok());
    int waits = 0;
    EXPECT_EQ(yields_at(&nav, &now, 2.5 * options_.progress_timeout_s, &waits, [&](double) { return in_door; }),
              -1.0);
    EXPECT_EQ(waits, 2);
  }
}

// From the outside in: in a corner triangle (the test worlds' starts) the robot in the corner,
// boxed in by the two others, goes last; in a row the middle one; apart, by id.
TEST(DepartureOrder, TheLeastCrowdedLeavesFirst) {
  EXPECT_EQ(DepartureOrder({{1.0, 1.0}, {1.0, 2.0}, {2.0, 1.0}}, 1.5), (std::vector<int>{2, 0, 1}));
  EXPECT_EQ(DepartureOrder({{1.0, 1.0}, {2.0, 1.0}, {3.0, 1.0}}, 1.5), (std::vector<int>{0, 2, 1}));
  EXPECT_EQ(DepartureOrder({{1.0, 1.0}, {5.0, 1.0}, {9.0, 1.0}}, 1.5), (std::vector<int>{0, 1, 2}));
  EXPECT_TRUE(DepartureOrder({}, 1.5).empty());
  // A strict order: every rank once.
  const std::vector<int> rank = DepartureOrder({{0, 0}, {1, 0}, {0, 1}, {1, 1}, {0.5, 0.5}}, 1.5);
  std::vector<int> sorted = rank;
  std::sort(sorted.begin(), sorted.end());
  EXPECT_EQ(sorted, (std::vector<int>{0, 1, 2, 3, 4}));
  EXPECT_EQ(rank[4], 4);  // the centre of the square
}

TEST(NavigationOptions, ValidateIncludesNestedOptions) {
  EXPECT_TRUE(NavigationOptions{}.Validate().empty());
  NavigationOptions bad;
  bad.replan_period_s = 0.0;
  bad.follower.lookahead_m = -1.0;
  bad.planner.goal_search_radius_m = -1.0;
  const std::vector<std::string> problems = bad.Validate();
  ASSERT_EQ(problems.size(), 3u);
  EXPECT_EQ(problems[1].rfind("planner: ", 0), 0u);
  EXPECT_EQ(problems[2].rfind("follower: ", 0), 0u);
}

}  // namespace
}  // namespace coop_explore
