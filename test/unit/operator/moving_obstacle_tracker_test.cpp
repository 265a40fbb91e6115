#include "coop_explore/operator/moving_obstacle_tracker.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

namespace coop_explore {
namespace op {
namespace {

// The visible side of a robot-sized box (0.5 m) facing -x, as hits 0.05 m apart in beam order, at
// `centre`; the first `static_cells` of them not flagged moving.
std::vector<LocalMap::Hit> Side(const Eigen::Vector2d& centre, int static_cells = 0) {
  std::vector<LocalMap::Hit> hits;
  for (int k = -5; k <= 5; ++k) hits.push_back({centre + Eigen::Vector2d(0.0, 0.05 * k), k + 5 >= static_cells});
  return hits;
}

void Append(const std::vector<LocalMap::Hit>& more, std::vector<LocalMap::Hit>* hits) {
  hits->insert(hits->end(), more.begin(), more.end());
}

TEST(MovingObstacleTracker, EstimatesTheVelocityOfAMovingBox) {
  MovingObstacleTracker tracker{MovingObstacleTrackerOptions()};
  const Eigen::Vector2d velocity(-0.6, 0.2);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> jitter(-0.025, 0.025);  // the cells' quantisation
  for (int k = 0; k < 10; ++k) {
    const double t = 50.0 + 0.1 * k;
    std::vector<LocalMap::Hit> cells = Side(Eigen::Vector2d(3.0, 1.0) + velocity * (0.1 * k));
    for (LocalMap::Hit& c : cells) c.centre += Eigen::Vector2d(jitter(rng), jitter(rng));
    const std::vector<MovingObstacle>& obstacles = tracker.Update(cells, t);
    ASSERT_EQ(obstacles.size(), 1u) << k;
    EXPECT_EQ(obstacles[0].has_velocity, k >= 3) << k;  // 0.3 s of history >= min_history_s
    if (k >= 5) EXPECT_LT((obstacles[0].velocity - velocity).norm(), 0.1) << k;
  }
}

TEST(MovingObstacleTracker, KeepsTwoObstaclesApartAndAStillOneAtRest) {
  MovingObstacleTracker tracker{MovingObstacleTrackerOptions()};
  for (int k = 0; k < 8; ++k) {
    std::vector<LocalMap::Hit> hits = Side(Eigen::Vector2d(2.0 + 0.05 * k, 0.0));  // 0.5 m/s
    Append(Side(Eigen::Vector2d(-2.0, 1.0)), &hits);                          // still
    Append(Side(Eigen::Vector2d(0.0, 3.0), 8), &hits);  // a wall: 3 of 11 cells moving, no obstacle
    tracker.Update(hits, 0.1 * k);
  }
  const std::vector<MovingObstacle>& obstacles = tracker.obstacles();
  ASSERT_EQ(obstacles.size(), 2u);
  for (const MovingObstacle& o : obstacles) {
    ASSERT_TRUE(o.has_velocity);
    EXPECT_EQ(o.cells.size(), 11u);
    if (o.centroid.x() > 0.0)
      EXPECT_NEAR((o.velocity - Eigen::Vector2d(0.5, 0.0)).norm(), 0.0, 1e-6);
    else
      EXPECT_NEAR(o.velocity.norm(), 0.0, 1e-9);
  }
}

TEST(MovingObstacleTracker, ClampsTheSpeedAndRestartsAJumpingTrack) {
  MovingObstacleTrackerOptions options;
  MovingObstacleTracker tracker(options);
  // 3 m/s: each scan the box is 0.3 m on, inside the gate once extrapolated, so it stays one track.
  for (int k = 0; k < 6; ++k) tracker.Update(Side(Eigen::Vector2d(0.3 * k, 0.0)), 0.1 * k);
  ASSERT_EQ(tracker.obstacles().size(), 1u);
  EXPECT_NEAR(tracker.obstacles()[0].velocity.norm(), options.max_speed_mps, 1e-9);
  // A jump far beyond the gate is a new obstacle: no velocity yet.
  tracker.Update(Side(Eigen::Vector2d(10.0, 5.0)), 0.6);
  ASSERT_EQ(tracker.obstacles().size(), 1u);
  EXPECT_FALSE(tracker.obstacles()[0].has_velocity);
}

TEST(MovingObstacleTracker, TimeGoingBackwardsResets) {
  MovingObstacleTracker tracker{MovingObstacleTrackerOptions()};
  for (int k = 0; k < 6; ++k) tracker.Update(Side(Eigen::Vector2d(0.05 * k, 0.0)), 10.0 + 0.1 * k);
  ASSERT_TRUE(tracker.obstacles()[0].has_velocity);
  tracker.Update(Side(Eigen::Vector2d(0.3, 0.0)), 1.0);
  EXPECT_FALSE(tracker.obstacles()[0].has_velocity);
  EXPECT_TRUE(tracker.Update({}, 1.1).empty());
}

TEST(MovingObstacleTracker, RejectsBadOptions) {
  MovingObstacleTrackerOptions options;
  EXPECT_TRUE(options.Validate().empty());
  options.min_history_s = 2.0 * options.history_s;
  options.max_speed_mps = 0.0;
  EXPECT_EQ(options.Validate().size(), 2u);
}

}  // namespace
}  // namespace op
}  // namespace coop_explore
