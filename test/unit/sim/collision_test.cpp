#include "coop_explore/sim/collision.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "coop_explore/sim/simulator.h"
#include "test_helpers.h"

namespace coop_explore {
namespace sim {
namespace {

TEST(Footprint, OverlapsGridCellsExactly) {
  OccupancyGrid grid = testing::MakeBoxGrid(4.0, 4.0, 0.1, 0);
  grid.at(30, 20) = kOccupied;  // the cell [3.0, 3.1] x [2.0, 2.1]
  const Footprint f{1.0, 0.5};
  EXPECT_FALSE(FootprintHitsGrid(grid, {2.49, 2.05, 0.0}, f));  // front face at 2.99
  EXPECT_TRUE(FootprintHitsGrid(grid, {2.51, 2.05, 0.0}, f));
  // rotated by 90 deg the robot is narrow along x
  EXPECT_FALSE(FootprintHitsGrid(grid, {2.70, 2.05, M_PI / 2}, f));
  EXPECT_TRUE(FootprintHitsGrid(grid, {2.80, 2.05, M_PI / 2}, f));
  // leaving the grid is a collision
  EXPECT_TRUE(FootprintHitsGrid(grid, {0.3, 2.0, 0.0}, f));
}

TEST(Footprint, RectanglesOverlap) {
  const Footprint f{1.0, 0.5};
  EXPECT_TRUE(FootprintsOverlap({0, 0, 0}, f, {0.9, 0, 0}, f));
  EXPECT_FALSE(FootprintsOverlap({0, 0, 0}, f, {1.01, 0, 0}, f));
  EXPECT_FALSE(FootprintsOverlap({0, 0, 0}, f, {0, 0.51, 0}, f));
  // rotated 45 deg: the corner reaches 0.53 m along x
  EXPECT_TRUE(FootprintsOverlap({0, 0, 0}, f, {0.5 + 0.52, 0, M_PI / 4}, f));
  EXPECT_FALSE(FootprintsOverlap({0, 0, 0}, f, {0.5 + 0.54, 0, M_PI / 4}, f));
}

TEST(Collision, NoTunnellingThroughAOneCellWallAtMaxSpeedWithLargeSteps) {
  OccupancyGrid grid = testing::MakeBoxGrid(20.0, 6.0, 0.05, 2);
  for (int cy = 0; cy < grid.geometry.height; ++cy) grid.at(200, cy) = kOccupied;  // x in [10, 10.05]
  World world = testing::MakeWorld(grid, {{5.0, 3.0, 0.0}});
  world.robots[0].model.max_linear_acceleration_mps2 = 100.0;  // full speed in one step
  SimulatorOptions options;
  options.step_s = 0.1;
  Simulator sim(world, options);
  int contacts = 0;
  for (int k = 0; k < 200; ++k) {
    sim.SetCommand(0, {5.0, 0.0});  // clamped to 0.75 m/s
    contacts += static_cast<int>(sim.Step().size());
    ASSERT_LT(sim.status(0).true_pose.x + 0.313, 10.0 + 1e-9) << "tunnelled at step " << k;
  }
  EXPECT_NEAR(sim.status(0).true_pose.x + 0.313, 10.0, 0.01);  // stopped at the wall
  EXPECT_EQ(contacts, 1);                                     // one contact while pushing
  EXPECT_EQ(sim.status(0).collisions, 1u);
  EXPECT_TRUE(sim.status(0).in_contact);
  EXPECT_EQ(sim.status(0).velocity.linear_mps, 0.0);
  // backing off ends the contact; driving in again is a new one
  for (int k = 0; k < 10; ++k) {
    sim.SetCommand(0, {-0.5, 0.0});
    sim.Step();
  }
  EXPECT_FALSE(sim.status(0).in_contact);
  for (int k = 0; k < 50; ++k) {
    sim.SetCommand(0, {0.75, 0.0});
    sim.Step();
  }
  EXPECT_EQ(sim.status(0).collisions, 2u);
}

TEST(Collision, PushingIntoAWallWithRealisticAccelerationIsOneContact) {
  World world = testing::MakeWorld(testing::MakeBoxGrid(6.0, 6.0, 0.05, 2), {{1.0, 3.0, 0.0}});
  Simulator sim(world, SimulatorOptions());
  for (int k = 0; k < 1000; ++k) {  // 10 s backwards into the west wall (x = 0.1)
    sim.SetCommand(0, {-0.5, 0.0});
    sim.Step();
  }
  EXPECT_EQ(sim.status(0).collisions, 1u);
  EXPECT_NEAR(sim.status(0).true_pose.x - 0.313, 0.1, 0.005);
  // Touched with the rear, backing: the wall's cells overlapped, just behind the rear edge, along
  // the whole width (centred).
  EXPECT_LT(sim.status(0).contact_velocity.linear_mps, 0.0);
  EXPECT_NEAR(sim.status(0).contact_point.x(), -0.313 - 0.025, 0.03);
  EXPECT_NEAR(sim.status(0).contact_point.y(), 0.0, 0.03);
}

TEST(Collision, RotatingAgainstAWallIsBlocked) {
  OccupancyGrid grid = testing::MakeBoxGrid(6.0, 6.0, 0.05, 2);
  // a robot 0.626 long between walls 0.7 apart cannot turn across
  for (int cx = 0; cx < grid.geometry.width; ++cx) {
    grid.at(cx, 40) = kOccupied;  // y in [2.0, 2.05]
    grid.at(cx, 53) = kOccupied;  // y in [2.65, 2.7]
  }
  World world = testing::MakeWorld(grid, {{3.0, 2.35, 0.0}});
  Simulator sim(world, SimulatorOptions());
  for (int k = 0; k < 300; ++k) {
    sim.SetCommand(0, {0.0, 1.0});
    sim.Step();
  }
  EXPECT_EQ(sim.status(0).collisions, 1u);
  EXPECT_LT(std::abs(sim.status(0).true_pose.theta), 0.5);
  // Turning left on the spot, the front left and rear right corners touch first: both walls, so
  // their cells' centre is near the body's centre, and the turn is what drove into them.
  EXPECT_GT(sim.status(0).contact_velocity.angular_rps, 0.0);
  EXPECT_NEAR(sim.status(0).contact_velocity.linear_mps, 0.0, 1e-12);
  EXPECT_LT(sim.status(0).contact_point.norm(), 0.1);
  const std::vector<int> touched = FootprintHitCells(grid, Pose2D{3.0, 2.35, 0.6}, Footprint{});
  ASSERT_FALSE(touched.empty());
  for (const int cell : touched) EXPECT_EQ(grid.cells[static_cast<size_t>(cell)], kOccupied);
  EXPECT_TRUE(FootprintHitCells(grid, Pose2D{3.0, 2.35, 0.0}, Footprint{}).empty());
}

TEST(Collision, RobotsStopAtEachOther) {
  World world = testing::MakeWorld(testing::MakeBoxGrid(12.0, 6.0, 0.05, 2),
                                   {{3.0, 3.0, 0.0}, {9.0, 3.0, M_PI}});
  Simulator sim(world, SimulatorOptions());
  for (int k = 0; k < 1500; ++k) {
    sim.SetCommand(0, {0.75, 0.0});
    sim.SetCommand(1, {0.75, 0.0});
    sim.Step();
    ASSERT_FALSE(FootprintsOverlap(sim.status(0).true_pose, Footprint{},
                                   sim.status(1).true_pose, Footprint{}));
  }
  EXPECT_EQ(sim.status(0).collisions, 1u);
  EXPECT_EQ(sim.status(1).collisions, 1u);
  EXPECT_NEAR(sim.status(1).true_pose.x - sim.status(0).true_pose.x, 0.626, 0.01);
  // The other robot's centre, straight ahead, for robot 0.
  EXPECT_NEAR(sim.status(0).contact_point.x(), 0.626, 0.02);
  EXPECT_NEAR(sim.status(0).contact_point.y(), 0.0, 1e-6);
  EXPECT_GT(sim.status(0).contact_velocity.linear_mps, 0.0);
}

}  // namespace
}  // namespace sim
}  // namespace coop_explore
