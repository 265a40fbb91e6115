#include "coop_explore/operator/teammate_tracker.h"

#include <cmath>

#include <gtest/gtest.h>

namespace coop_explore {
namespace op {
namespace {

TEST(TeammateTrackerTest, ExtrapolatesAlongTheVelocityOfTheWindow) {
  TeammateTracker tracker{TeammateTrackerOptions{}};
  // Robot 2 drives along +x at 0.5 m/s: states every 0.25 s over 1 s.
  for (int k = 0; k <= 4; ++k) EXPECT_TRUE(tracker.Add(2, Pose2D{0.125 * k, 1.0, 0.0}, 10.0 + 0.25 * k));
  const std::vector<TeammateBody> bodies = tracker.Bodies(11.2, Pose2D{});
  ASSERT_EQ(bodies.size(), 1u);
  EXPECT_EQ(bodies[0].robot_id, 2);
  EXPECT_TRUE(bodies[0].has_velocity);
  EXPECT_NEAR(bodies[0].velocity.x(), 0.5, 1e-9);
  EXPECT_NEAR(bodies[0].velocity.y(), 0.0, 1e-9);
  EXPECT_NEAR(bodies[0].pose.x, 0.5 + 0.5 * 0.2, 1e-9);  // 0.2 s past the newest state
  EXPECT_NEAR(bodies[0].pose.y, 1.0, 1e-9);
}

TEST(TeammateTrackerTest, HandsTheBodiesOutInTheFrameAsked) {
  TeammateTracker tracker{TeammateTrackerOptions{}};
  tracker.Add(1, Pose2D{1.0, 0.0, 0.0}, 0.0);
  tracker.Add(1, Pose2D{1.5, 0.0, 0.0}, 1.0);
  // odom <- map: map's origin at (2, 3) in odom, turned by 90 degrees.
  const Pose2D odom_from_map{2.0, 3.0, M_PI / 2.0};
  const std::vector<TeammateBody> bodies = tracker.Bodies(1.0, odom_from_map);
  ASSERT_EQ(bodies.size(), 1u);
  EXPECT_NEAR(bodies[0].pose.x, 2.0, 1e-9);
  EXPECT_NEAR(bodies[0].pose.y, 4.5, 1e-9);
  EXPECT_NEAR(bodies[0].pose.theta, M_PI / 2.0, 1e-9);
  EXPECT_NEAR(bodies[0].velocity.x(), 0.0, 1e-9);
  EXPECT_NEAR(bodies[0].velocity.y(), 0.5, 1e-9);
}

TEST(TeammateTrackerTest, NoVelocityFromAShortSpanAndClampedSpeeds) {
  TeammateTracker tracker{TeammateTrackerOptions{}};
  tracker.Add(1, Pose2D{0.0, 0.0, 0.0}, 0.0);
  tracker.Add(1, Pose2D{0.1, 0.0, 0.0}, 0.25);  // 0.25 s < min_velocity_span_s
  std::vector<TeammateBody> bodies = tracker.Bodies(0.5, Pose2D{});
  ASSERT_EQ(bodies.size(), 1u);
  EXPECT_FALSE(bodies[0].has_velocity);
  EXPECT_NEAR(bodies[0].pose.x, 0.1, 1e-12);  // not extrapolated
  tracker.Add(1, Pose2D{3.0, 0.0, 0.0}, 0.5);  // a jump: 6 m/s
  bodies = tracker.Bodies(0.5, Pose2D{});
  ASSERT_EQ(bodies.size(), 1u);
  EXPECT_NEAR(bodies[0].velocity.norm(), TeammateTrackerOptions{}.max_speed_mps, 1e-9);
}

TEST(TeammateTrackerTest, ForgetsSilentRobotsAndDropsOldOrBadStates) {
  TeammateTracker tracker{TeammateTrackerOptions{}};
  EXPECT_TRUE(tracker.Add(1, Pose2D{1.0, 0.0, 0.0}, 5.0));
  EXPECT_FALSE(tracker.Add(1, Pose2D{9.0, 9.0, 0.0}, 4.0));  // older than the newest
  EXPECT_FALSE(tracker.Add(1, Pose2D{9.0, 9.0, 0.0}, 5.0));  // a duplicate
  EXPECT_FALSE(tracker.Add(1, Pose2D{NAN, 0.0, 0.0}, 6.0));
  EXPECT_TRUE(tracker.Add(3, Pose2D{2.0, 0.0, 0.0}, 5.9));
  std::vector<TeammateBody> bodies = tracker.Bodies(6.5, Pose2D{});  // robot 1 is 1.5 s silent
  ASSERT_EQ(bodies.size(), 1u);
  EXPECT_EQ(bodies[0].robot_id, 3);
  bodies = tracker.Bodies(5.5, Pose2D{});
  ASSERT_EQ(bodies.size(), 2u);
  EXPECT_NEAR(bodies[0].pose.x, 1.0, 1e-12);  // the dropped states changed nothing
  tracker.Reset();
  EXPECT_TRUE(tracker.Bodies(5.5, Pose2D{}).empty());
}

TEST(TeammateTrackerOptionsTest, ValidateListsEveryProblem) {
  TeammateTrackerOptions o;
  EXPECT_TRUE(o.Validate().empty());
  o.timeout_s = 0.0;
  o.velocity_window_s = -1.0;
  o.min_velocity_span_s = 2.0;
  o.max_speed_mps = NAN;
  EXPECT_EQ(o.Validate().size(), 4u);
}

}  // namespace
}  // namespace op
}  // namespace coop_explore
