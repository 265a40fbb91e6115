#include "coop_explore/common/beam_directions.h"

#include <cmath>

#include <gtest/gtest.h>

#include "coop_explore/common/pose2d.h"

namespace coop_explore {
namespace {

TEST(BeamDirections, AreTheBeamsUnitVectors) {
  const double angle_min = -M_PI / 2, increment = M_PI / 720;
  const auto directions = BeamDirections(angle_min, increment, 721);
  ASSERT_EQ(directions->size(), 721u);
  for (size_t k = 0; k < directions->size(); k += 60) {
    const double a = angle_min + k * increment;
    EXPECT_NEAR((*directions)[k].x(), std::cos(a), 1e-15);
    EXPECT_NEAR((*directions)[k].y(), std::sin(a), 1e-15);
  }
  EXPECT_NEAR((*directions)[360].x(), 1.0, 1e-15);  // straight ahead
  EXPECT_NEAR((*directions)[720].y(), 1.0, 1e-12);  // the last beam: left
}

TEST(BeamDirections, KeepsOneTableForOneLayoutAndMakesANewOneForAnother) {
  const auto a = BeamDirections(-1.0, 0.01, 201);
  EXPECT_EQ(BeamDirections(-1.0, 0.01, 201), a);  // the same table, not recomputed
  const auto b = BeamDirections(-1.0, 0.02, 101);
  EXPECT_NE(b, a);
  EXPECT_NEAR((*b)[100].x(), std::cos(1.0), 1e-15);
  EXPECT_NEAR((*a)[200].x(), std::cos(1.0), 1e-15);  // a table handed out stays valid
  EXPECT_EQ(BeamDirections(-1.0, 0.02, 3)->size(), 3u);
  EXPECT_TRUE(BeamDirections(0.0, 0.1, 0)->empty());
}

TEST(BeamDirections, RotatedIntoAnotherFrameMatchTheAnglesSum) {
  const auto directions = BeamDirections(-M_PI / 2, M_PI / 180, 181);
  const double theta = 2.3;
  const Eigen::Matrix2d rotation = Pose2D{0.0, 0.0, theta}.rotation();
  for (size_t k = 0; k < directions->size(); k += 30) {
    const double a = theta - M_PI / 2 + k * M_PI / 180;
    const Eigen::Vector2d d = rotation * (*directions)[k];
    EXPECT_NEAR(d.x(), std::cos(a), 1e-14);
    EXPECT_NEAR(d.y(), std::sin(a), 1e-14);
  }
}

}  // namespace
}  // namespace coop_explore
