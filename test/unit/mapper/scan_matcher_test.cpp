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

TEST_F(ScanMatcherTest, DistanceFieldMatchesABruteForceUpToTheClamp) {
  // Random points, some on the field's edge (a small margin): every cell's distance is the
  // Euclidean distance between cell centres to the nearest point's cell, clamped.
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0.0, 4.0);
  std::vector<Eigen::Vector2d> points;
  for (int i = 0; i < 60; ++i) points.emplace_back(u(rng), 0.5 * u(rng));
  const LikelihoodField field(options_.matcher, points, 0.12);
  const GridGeometry& g = field.geometry();
  const double res = g.resolution_m, max_d = options_.matcher.field_max_distance_m;
  for (int y = 0; y < g.height; ++y)
    for (int x = 0; x < g.width; ++x) {
      double best = 1e9;
      for (const auto& p : points) {
        const Eigen::Vector2i c = g.worldToCell(p);
        best = std::min(best, std::hypot(c.x() - x, c.y() - y) * res);
      }
      ASSERT_NEAR(field.distance(x, y), std::min(best, max_d), 1e-6) << x << ", " << y;
      const double d = std::min(best, max_d);
      const double sigma = options_.matcher.score_sigma_m;
      ASSERT_NEAR(field.score(x, y), d >= max_d ? 0.0 : std::exp(-d * d / (2 * sigma * sigma)), 1e-6);
    }
}

TEST_F(ScanMatcherTest, BlockScoresBoundTheirBlocks) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0.0, 3.0);
  std::vector<Eigen::Vector2d> points;
  for (int i = 0; i < 40; ++i) points.emplace_back(u(rng), u(rng));
  const LikelihoodField field(options_.matcher, points, 0.3);
  const GridGeometry& g = field.geometry();
  const int k = options_.matcher.coarse_cells;
  const auto block_max = [&](int x0, int y0, int size) {
    float m = 0.0f;
    for (int y = y0; y < std::min(y0 + size, g.height); ++y)
      for (int x = x0; x < std::min(x0 + size, g.width); ++x) m = std::max(m, field.score(x, y));
    return m;
  };
  for (int y = 0; y < g.height; ++y)
    for (int x = 0; x < g.width; ++x) {
      ASSERT_EQ(field.coarseScore(x, y), block_max(x, y, k)) << x << ", " << y;
      ASSERT_EQ(field.blockScore(x, y), block_max(x, y, k * k)) << x << ", " << y;
    }
}

TEST_F(ScanMatcherTest, TheSearchFindsTheBestScoreOfAnExhaustiveSearch) {
  // With the refinements off the match is the search's discrete optimum: on random scenes it
  // scores as high as the best of every pose of the search's lattice.
  options_.matcher.refine_iterations = 0;
  options_.matcher.point_refine_iterations = 0;
  options_.matcher.min_inliers = 3;
  options_.matcher.degeneracy_min_eigenvalue = 0.0;
  const ScanMatcher matcher(options_.matcher);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-3.0, 3.0), small(-0.2, 0.2);
  for (int scene = 0; scene < 20; ++scene) {
    std::vector<Eigen::Vector2d> map_points, scan;
    for (int i = 0; i < 80; ++i) {
      // Points on a few random lines (so that normals exist) and some clutter.
      const Eigen::Vector2d a(u(rng), u(rng)), b(u(rng), u(rng));
      for (int j = 0; j < 5; ++j) map_points.push_back(a + (b - a) * (j / 40.0));
    }
    const Pose2D truth{small(rng), small(rng), small(rng)};
    for (size_t i = 0; i < map_points.size(); i += 2)
      scan.push_back(truth.inverse() * map_points[i] + Eigen::Vector2d(small(rng), small(rng)) * 0.1);
    const LikelihoodField field(options_.matcher, map_points, 1.0);
    const SearchWindow window{0.5, 0.2};
    const Pose2D prior{0.0, 0.0, 0.0};
    const MatchResult m = matcher.Match(field, scan, prior, window);
    const GridGeometry& g = field.geometry();
    const auto score_at = [&](const Pose2D& pose) {
      double s = 0.0;
      for (const auto& p : scan) {
        const Eigen::Vector2i c = g.worldToCell(pose * p);
        if (g.contains(c.x(), c.y())) s += field.score(c.x(), c.y());
      }
      return static_cast<float>(s / static_cast<double>(scan.size()));
    };
    double max_range = 0.0;
    for (const auto& p : scan) max_range = std::max(max_range, p.norm());
    const double res = g.resolution_m;
    const double step = std::clamp(res / max_range, options_.matcher.min_angular_step_rad,
                                   options_.matcher.max_angular_step_rad);
    const int n_angles = static_cast<int>(std::ceil(window.angular_rad / step));
    const int w = static_cast<int>(std::ceil(window.linear_m / res));
    float best = -1.0f;
    for (int a = -n_angles; a <= n_angles; ++a)
      for (int x = -w; x <= w; ++x)
        for (int y = -w; y <= w; ++y)
          best = std::max(best, score_at({x * res, y * res, a * step}));
    ASSERT_TRUE(m.success) << m.failure;
    // The match's pose is on the lattice: its cells are those of the best lattice pose.
    EXPECT_FLOAT_EQ(score_at(m.pose), best) << "scene " << scene;
    // A minimum score below the best prunes but finds the same pose; above it, the match fails.
    SearchWindow pruned = window;
    pruned.min_score = best - 0.05;
    const MatchResult p = matcher.Match(field, scan, prior, pruned);
    ASSERT_TRUE(p.success) << p.failure;
    EXPECT_EQ(p.pose.x, m.pose.x);
    EXPECT_EQ(p.pose.y, m.pose.y);
    EXPECT_EQ(p.pose.theta, m.pose.theta);
    pruned.min_score = best + 0.01;
    const MatchResult none = matcher.Match(field, scan, prior, pruned);
    EXPECT_FALSE(none.success);
    EXPECT_THAT(none.failure, ::testing::HasSubstr("scores above"));
  }
}

}  // namespace
}  // namespace mapper
}  // namespace coop_explore
