#include "coop_explore/mapper/scan_matcher.h"

#include <iostream>
#include <random>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "coop_explore/mapper/keyframe.h"
#include "coop_explore/mapper/mapper.h"
#include "test_helpers.h"

namespace coop_explore {
namespace mapper {
namespace {

using testing::IsNearPose;

class ScanMatcherTest : public ::testing::Test {
 protected:
  // Points of a scan taken at `truth`, in map, as the local map; the scan to match is taken at
  // `truth * offset` and matched from a prior that is off by `error`.
  MatchResult MatchWithError(const testing::World& world, const Pose2D& reference,
                             const Pose2D& truth, const Pose2D& error, const SearchWindow& window) {
    std::mt19937_64 rng(7);
    const Scan ref = testing::SimulateScan(world, reference, laser_, 0.01, &rng);
    std::vector<Eigen::Vector2d> map_points;
    for (const auto& p : ScanPoints(ref, laser_, 12.0, 0.0)) map_points.push_back(reference * p);
    const LikelihoodField field(options_.matcher, map_points, 1.0);
    const Scan scan = testing::SimulateScan(world, truth, laser_, 0.01, &rng);
    const auto points = ScanPoints(scan, laser_, 12.0, 0.1);
    const ScanMatcher matcher(options_.matcher);
    return matcher.Match(field, points, truth * error, window);
  }

  MapperOptions options_;  // shipped defaults
  const Pose2D laser_{0.2, 0.0, 0.0};
};

TEST_F(ScanMatcherTest, RecoversAKnownOffsetInARoom) {
  const Pose2D truth{4.0, 3.5, 0.4};
  const Pose2D error{0.17, -0.12, 0.09};
  const MatchResult m = MatchWithError(testing::Room(), {3.2, 3.0, 0.1}, truth, error, {0.3, 0.2});
  ASSERT_TRUE(m.success) << m.failure;
  EXPECT_FALSE(m.degenerate) << m.information;
  EXPECT_THAT(m.pose, IsNearPose(truth, 0.02));
  EXPECT_GT(m.score, 0.6);
}

TEST_F(ScanMatcherTest, RecoversLargerOffsetsInTheLoopClosureWindow) {
  const Pose2D truth{8.0, 1.5, M_PI};
  const Pose2D error{-0.6, 0.5, -0.25};
  const MatchResult m = MatchWithError(testing::Loop(), {9.0, 1.6, 2.8}, truth, error, {1.0, 0.35});
  ASSERT_TRUE(m.success) << m.failure;
  EXPECT_THAT(m.pose, IsNearPose(truth, 0.03));
}

TEST_F(ScanMatcherTest, PointRefinementMakesTheHeadingFinerThanTheFieldsCells) {
  // Several places in the room: the error of the match's heading and position, with and without
  // the point-to-line stage.
  const std::vector<std::pair<Pose2D, Pose2D>> cases{  // reference, truth
      {{3.2, 3.0, 0.1}, {4.0, 3.5, 0.4}},
      {{5.0, 2.0, 1.0}, {5.8, 2.4, 1.3}},
      {{1.5, 4.0, -0.5}, {2.4, 3.6, -0.2}},
      {{8.0, 4.0, 2.5}, {7.2, 4.5, 2.9}}};
  double fine_theta = 0.0, fine_xy = 0.0, coarse_theta = 0.0;
  for (const auto& [reference, truth] : cases) {
    options_.matcher.point_refine_iterations = 5;
    const MatchResult fine = MatchWithError(testing::Room(), reference, truth, {0.1, -0.08, 0.05}, {0.3, 0.2});
    options_.matcher.point_refine_iterations = 0;
    const MatchResult coarse = MatchWithError(testing::Room(), reference, truth, {0.1, -0.08, 0.05}, {0.3, 0.2});
    ASSERT_TRUE(fine.success && coarse.success);
    fine_theta = std::max(fine_theta, std::abs(NormalizeAngle(fine.pose.theta - truth.theta)));
    fine_xy = std::max(fine_xy, (fine.pose.translation() - truth.translation()).norm());
    coarse_theta = std::max(coarse_theta, std::abs(NormalizeAngle(coarse.pose.theta - truth.theta)));
  }
  EXPECT_LT(fine_theta, 0.0015);  // 1 cm range noise
  EXPECT_LT(fine_theta, 0.5 * coarse_theta);
  EXPECT_LT(fine_xy, 0.01);
  std::cout << "worst heading error " << fine_theta << " rad (field only " << coarse_theta << "), worst offset "
            << fine_xy << " m\n";
}

TEST_F(ScanMatcherTest, ReportsDegeneracyInACorridorAndKeepsThePriorAlongIt) {
  const Pose2D truth{0.3, 0.2, 0.05};
  const Pose2D error{0.2, -0.1, 0.04};  // in base_link: mostly along the corridor
  const MatchResult m = MatchWithError(testing::Corridor(), {-0.7, 0.0, 0.0}, truth, error, {0.3, 0.2});
  ASSERT_TRUE(m.success) << m.failure;
  EXPECT_TRUE(m.degenerate) << m.information;
  EXPECT_NEAR(std::abs(m.degenerate_direction.x()), 1.0, 0.05);  // along x
  const Pose2D prior = truth * error;
  EXPECT_NEAR(m.pose.x, prior.x, 0.01);       // the odometry estimate is kept along the corridor
  EXPECT_NEAR(m.pose.y, truth.y, 0.02);       // across it the match corrects
  EXPECT_NEAR(m.pose.theta, truth.theta, 0.01);
}

TEST_F(ScanMatcherTest, FailsWithAReasonWithoutAMap) {
  const LikelihoodField empty(options_.matcher, {}, 1.0);
  const ScanMatcher matcher(options_.matcher);
  const auto points = ScanPoints(testing::SimulateScan(testing::Room(), {5, 4, 0}, laser_), laser_, 12, 0.1);
  const MatchResult m = matcher.Match(empty, points, {5, 4, 0}, {0.3, 0.2});
  EXPECT_FALSE(m.success);
  EXPECT_FALSE(m.failure.empty());
}

TEST_F(ScanMatcherTest, DistanceFieldIsExactAtKnownPoints) {
  const LikelihoodField field(options_.matcher, {{0.0, 0.0}}, 0.5);
  Eigen::Vector2d grad;
  const double res = options_.matcher.field_resolution_m;
  // The point's cell centre is at (res/2, res/2); 0.1 m to its right the distance is 0.1 m.
  EXPECT_NEAR(field.interpolateDistance({res / 2 + 0.1, res / 2}, &grad), 0.1, 1e-3);
  EXPECT_NEAR(grad.x(), 1.0, 1e-2);
  EXPECT_NEAR(field.interpolateDistance({5.0, 5.0}, &grad), options_.matcher.field_max_distance_m, 1e-9);
}

}  // namespace
}  // namespace mapper
}  // namespace coop_explore
