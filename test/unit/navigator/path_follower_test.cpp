#include "coop_explore/navigator/path_follower.h"

#include <algorithm>
#include <cmath>
#include <optional>

#include <gtest/gtest.h>

namespace coop_explore {
namespace {

std::vector<Eigen::Vector2d> Line(Eigen::Vector2d from, Eigen::Vector2d to, double step = 0.05) {
  std::vector<Eigen::Vector2d> points;
  const int n = static_cast<int>(std::ceil((to - from).norm() / step));
  for (int i = 0; i <= n; ++i) points.push_back(from + (to - from) * (static_cast<double>(i) / n));
  return points;
}

class PathFollowerTest : public ::testing::Test {
 protected:
  FollowerOptions options_;
};

TEST_F(PathFollowerTest, DrivesStraightAlongAStraightPath) {
  PathFollower follower(options_);
  follower.setPath(Line({0, 0}, {5, 0}), std::nullopt);
  const FollowerOutput out = follower.update({0.0, 0.0, 0.0});
  EXPECT_FALSE(out.reached);
  EXPECT_NEAR(out.command.velocity, options_.cruise_velocity_fraction, 1e-9);
  EXPECT_NEAR(out.command.turn, 0.0, 1e-9);
  EXPECT_NEAR(out.carrot.x(), options_.lookahead_m, 1e-9);
  EXPECT_NEAR(out.remaining_m, 5.0, 1e-9);
  EXPECT_FALSE(out.command.stop_at_obstacles);
}

TEST_F(PathFollowerTest, CarrotIsLookaheadAlongTheArcNotStraightLine) {
  PathFollower follower(options_);
  std::vector<Eigen::Vector2d> path = Line({0, 0}, {0.4, 0});
  const std::vector<Eigen::Vector2d> up = Line({0.4, 0}, {0.4, 3});
  path.insert(path.end(), up.begin() + 1, up.end());
  follower.setPath(path, std::nullopt);
  const FollowerOutput out = follower.update({0.0, 0.0, 0.0});
  EXPECT_NEAR(out.carrot.x(), 0.4, 1e-9);
  EXPECT_NEAR(out.carrot.y(), options_.lookahead_m - 0.4, 1e-9);
  EXPECT_GT(out.command.turn, 0.0);  // the path bends left
}

TEST_F(PathFollowerTest, TurnsInPlaceWhenThePathIsBehind) {
  PathFollower follower(options_);
  follower.setPath(Line({0, 0}, {-5, 0}), std::nullopt);
  const FollowerOutput out = follower.update({0.0, 0.0, 0.1});
  EXPECT_EQ(out.command.velocity, 0.0);
  EXPECT_NEAR(std::abs(out.command.turn), 1.0, 1e-9);
  EXPECT_GT(out.command.turn, 0.0);  // heading 0.1 rad: turning left is shorter to pi
}

TEST_F(PathFollowerTest, TurnSignFollowsTheSideOfThePath) {
  PathFollower follower(options_);
  follower.setPath(Line({0, 0}, {5, 0}), std::nullopt);
  EXPECT_LT(follower.update({1.0, 0.5, 0.0}).command.turn, 0.0);  // path on the right
  follower.setPath(Line({0, 0}, {5, 0}), std::nullopt);
  EXPECT_GT(follower.update({1.0, -0.5, 0.0}).command.turn, 0.0);  // path on the left
}

TEST_F(PathFollowerTest, SlowsDownAndStopsAtObstaclesNearTheGoal) {
  PathFollower follower(options_);
  follower.setPath(Line({0, 0}, {5, 0}), std::nullopt);
  follower.update({2.5, 0.0, 0.0});  // the projection advances at most projection_window_m
  follower.update({4.0, 0.0, 0.0});
  const FollowerOutput out = follower.update({4.5, 0.0, 0.0});
  // 0.5 m from the goal, 0.2 m of the slowdown ramp left before the tolerance.
  const double low = options_.min_velocity_fraction, cruise = options_.cruise_velocity_fraction;
  const double into_ramp = (0.5 - options_.goal_tolerance_m) / options_.slowdown_distance_m;
  EXPECT_NEAR(out.command.velocity, std::sqrt(low * low + (cruise * cruise - low * low) * into_ramp), 1e-9);
  EXPECT_LT(out.command.velocity, cruise);
  EXPECT_TRUE(out.command.stop_at_obstacles);
  EXPECT_NEAR(out.remaining_m, 0.5, 1e-9);
}

// The Pioneer 3-AT brakes at 0.3 m/s^2 (ARIA default; config/operator.yaml).
constexpr double kPioneerDecelerationMps2 = 0.3;

TEST_F(PathFollowerTest, SlowdownRampNeverAsksForMoreDecelerationThanTheRobotHas) {
  PathFollower follower(options_);
  const double v_max = options_.max_linear_velocity_mps;
  const double far = options_.goal_tolerance_m + options_.slowdown_distance_m;
  EXPECT_NEAR(follower.approachVelocityFraction(far + 0.5), options_.cruise_velocity_fraction, 1e-9);
  EXPECT_NEAR(follower.approachVelocityFraction(options_.goal_tolerance_m), options_.min_velocity_fraction, 1e-9);
  for (double d = far + 0.2; d > options_.goal_tolerance_m; d -= 0.01) {
    const double v0 = v_max * follower.approachVelocityFraction(d);
    const double v1 = v_max * follower.approachVelocityFraction(d - 0.01);
    EXPECT_LE(v1, v0 + 1e-12) << d;
    // Braking from v0 to v1 over 0.01 m.
    EXPECT_LE((v0 * v0 - v1 * v1) / (2.0 * 0.01), kPioneerDecelerationMps2) << "at " << d << " m";
  }
}

// A robot on a straight line whose speed follows the commands with the Pioneer's deceleration
// and one control cycle of delay (the operator's), controlled at 10 Hz: where it comes to rest.
struct BrakingRobot {
  double x = 0.0, v_mps = 0.75, commanded_mps = 0.75;
  void step(double command_mps, double dt_s) {
    for (int i = 0; i < 10; ++i) {
      const double dv = std::clamp(commanded_mps - v_mps, -kPioneerDecelerationMps2 * dt_s / 10,
                                   kPioneerDecelerationMps2 * dt_s / 10);
      v_mps += dv;
      x += v_mps * dt_s / 10;
    }
    commanded_mps = command_mps;
  }
};

TEST_F(PathFollowerTest, RobotAtCruiseSpeedComesToRestWhereTheGoalIsReached) {
  // With a goal heading: the robot turns in place once within the tolerance; whatever it still
  // coasts then moves it off the goal.
  PathFollower follower(options_);
  follower.setPath(Line({0, 0}, {8, 0}), 0.0);
  BrakingRobot robot;
  std::optional<double> reached_at;
  for (int cycle = 0; cycle < 400 && !reached_at; ++cycle) {
    const FollowerOutput out = follower.update({robot.x, 0.0, 0.0});
    if (out.reached) reached_at = robot.x;
    robot.step(out.command.velocity * options_.max_linear_velocity_mps, 0.1);
  }
  ASSERT_TRUE(reached_at.has_value());
  EXPECT_GE(8.0 - *reached_at, 0.0);
  EXPECT_LE(8.0 - *reached_at, options_.goal_tolerance_m);
  for (int cycle = 0; cycle < 50; ++cycle) robot.step(0.0, 0.1);
  EXPECT_NEAR(robot.v_mps, 0.0, 1e-9);
  // It enters the tolerance at about 0.2 m/s and coasts 0.08 m; the linear ramp of 1 m the
  // follower had (0.56 m/s^2 asked for at its start) let it enter at 0.45 m/s and coast 0.34 m.
  EXPECT_LT(robot.x - *reached_at, 0.1);
  EXPECT_LT(std::abs(8.0 - robot.x), options_.goal_tolerance_m);
}

TEST_F(PathFollowerTest, ReachedWithinToleranceThenTurnsToTheGoalHeading) {
  PathFollower follower(options_);
  follower.setPath(Line({0, 0}, {5, 0}), M_PI / 2);
  follower.update({2.5, 0.0, 0.0});
  FollowerOutput out = follower.update({5.0 - 0.5 * options_.goal_tolerance_m, 0.0, 0.0});
  EXPECT_FALSE(out.reached);
  EXPECT_EQ(out.command.velocity, 0.0);
  EXPECT_GT(out.command.turn, 0.0);
  out = follower.update({5.0, 0.0, M_PI / 2 - 0.5 * options_.yaw_tolerance_rad});
  EXPECT_TRUE(out.reached);
  EXPECT_EQ(out.command.turn, 0.0);

  follower.setPath(Line({0, 0}, {5, 0}), std::nullopt);
  follower.update({2.5, 0.0, 0.0});
  EXPECT_TRUE(follower.update({5.0 - 0.5 * options_.goal_tolerance_m, 0.0, 2.0}).reached);
}

TEST_F(PathFollowerTest, GoalWithHeadingIsReachedOnlyWithPositionAndHeadingAtOnce) {
  PathFollower follower(options_);
  follower.setPath(Line({0, 0}, {5, 0}), M_PI / 2);
  follower.update({2.5, 0.0, 0.0});
  const double tol = options_.goal_tolerance_m;
  // Entered the tolerance driving along +x: turns in place towards +y.
  FollowerOutput out = follower.update({5.0 - 0.9 * tol, 0.0, 0.0});
  EXPECT_FALSE(out.reached);
  EXPECT_EQ(out.command.velocity, 0.0);
  EXPECT_GT(out.command.turn, 0.0);
  // Still turning after coasting out of the tolerance: keeps turning.
  out = follower.update({5.0 + 1.1 * tol, 0.0, 0.5});
  EXPECT_FALSE(out.reached);
  EXPECT_EQ(out.command.velocity, 0.0);
  EXPECT_GT(out.command.turn, 0.0);
  // Heading reached outside the tolerance: not reached, it heads back to the goal (facing +y,
  // the goal on its left).
  out = follower.update({5.0 + 1.1 * tol, 0.0, M_PI / 2});
  EXPECT_FALSE(out.reached);
  EXPECT_EQ(out.command.velocity, 0.0);
  EXPECT_GT(out.command.turn, 0.0);
  EXPECT_NEAR(out.carrot.x(), 5.0, 1e-9);
  // Facing the goal: drives to it, slowly.
  out = follower.update({5.0 + 1.1 * tol, 0.0, M_PI});
  EXPECT_FALSE(out.reached);
  EXPECT_GT(out.command.velocity, 0.0);
  EXPECT_NEAR(out.command.velocity, follower.approachVelocityFraction(1.1 * tol), 1e-9);
  // Back in the tolerance, then at the heading: reached.
  out = follower.update({5.0 + 0.5 * tol, 0.0, M_PI});
  EXPECT_FALSE(out.reached);
  EXPECT_LT(out.command.turn, 0.0);  // pi -> pi/2: right
  EXPECT_TRUE(follower.update({5.0 + 0.5 * tol, 0.0, M_PI / 2}).reached);
}

TEST_F(PathFollowerTest, ProjectionDoesNotShortcutToALaterPartOfAUTurn) {
  // Out along y = 0, back along y = 0.3: the robot at the start is closest to the path's end.
  std::vector<Eigen::Vector2d> path = Line({0, 0}, {4, 0});
  const std::vector<Eigen::Vector2d> side = Line({4, 0}, {4, 0.3});
  const std::vector<Eigen::Vector2d> back = Line({4, 0.3}, {0, 0.3});
  path.insert(path.end(), side.begin() + 1, side.end());
  path.insert(path.end(), back.begin() + 1, back.end());
  PathFollower follower(options_);
  follower.setPath(path, std::nullopt);
  const FollowerOutput out = follower.update({0.0, 0.28, 0.0});
  EXPECT_FALSE(out.reached);
  EXPECT_GT(out.remaining_m, 8.0);
  EXPECT_NEAR(out.carrot.y(), 0.0, 1e-9);
}

TEST_F(PathFollowerTest, InNarrowPassagesAlignsBeforeDrivingAndDrivesSlowly) {
  PathFollower follower(options_);
  follower.setPath(Line({0, 0}, {5, 0}), std::nullopt);
  // 0.3 rad off: driven (slower) in the open, turned in place in a narrow passage.
  const FollowerOutput open = follower.update({0.0, 0.0, 0.3}, /*narrow=*/false);
  EXPECT_GT(open.command.velocity, 0.0);
  const FollowerOutput narrow = follower.update({0.0, 0.0, 0.3}, /*narrow=*/true);
  EXPECT_EQ(narrow.command.velocity, 0.0);
  EXPECT_LT(narrow.command.turn, 0.0);
  const FollowerOutput aligned = follower.update({0.0, 0.0, 0.0}, /*narrow=*/true);
  EXPECT_NEAR(aligned.command.velocity, options_.narrow_velocity_fraction, 1e-9);
}

TEST(FollowerOptions, ValidateListsEveryProblem) {
  EXPECT_TRUE(FollowerOptions{}.Validate().empty());
  FollowerOptions bad;
  bad.lookahead_m = 0.0;
  bad.goal_tolerance_m = -1.0;
  bad.cruise_velocity_fraction = 2.0;
  EXPECT_EQ(bad.Validate().size(), 3u);
}

}  // namespace
}  // namespace coop_explore
