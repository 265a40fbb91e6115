// A robot that has driven past a door jamb on its left turns right on the spot: its rear corner
// swings into the jamb, which the laser (180 deg, ahead) saw while passing it and no longer sees.
// In the simulator core without ROS, deterministic per trial (issue 4: hospital runs' rear-corner
// contacts). The local map freed the jamb's corner cell with the last beams along the jamb's end
// face just after it left the laser's view; nothing marked it again, and the turn took the
// corner into it.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <deque>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "coop_explore/operator/operator.h"
#include "coop_explore/operator/parameters.h"
#include "coop_explore/sim/simulator.h"
#include "coop_explore/sim/world.h"

namespace coop_explore {
namespace op {
namespace {

constexpr double kWallY = 1.0;     // the wall's lower face; 3 cells thick
constexpr double kJambX = 3.0;     // the wall ends here (the door gap beyond)
constexpr double kStartY = 0.715;  // the robot's left side 3 cm below the wall when it stops
constexpr double kStopX = 3.27;    // the rear edge 4 cm past the jamb, its corner beside it

// 8 m x 4 m, walled round; the wall along y = 1 from the left border to x = 3.
sim::World JambWorld(double start_x, double heading) {
  sim::World world;
  GridGeometry& g = world.grid.geometry;
  g.resolution_m = 0.05;
  g.width = 160;
  g.height = 80;
  g.origin = Eigen::Vector2d(-2.0, -2.0);
  world.grid.cells.assign(static_cast<size_t>(g.size()), kFree);
  for (int cy = 0; cy < g.height; ++cy)
    for (int cx = 0; cx < g.width; ++cx) {
      const Eigen::Vector2d c = g.cellToWorld(cx, cy);
      const bool border = cx == 0 || cy == 0 || cx == g.width - 1 || cy == g.height - 1;
      if (border || (c.y() > kWallY && c.y() < kWallY + 0.15 && c.x() < kJambX))
        world.grid.at(cx, cy) = kOccupied;
    }
  sim::RobotSpec spec;
  spec.start = Pose2D{start_x, kStartY, heading};
  world.robots.push_back(spec);
  return world;
}

struct JambRun {
  bool jamb_seen = false;  // the jamb's corner cell was occupied in the local map while passing
  uint32_t contacts = 0;
  double turned_rad = 0.0;
};

// The robot starts with its laser just before the jamb and drives straight on at 0.05 m/s
// (commanded directly, the operator only maps), stops at kStopX and is then asked by the operator
// to turn right on the spot (avoid mode) for 10 s. The operator's commands reach the simulator 1
// to 10 steps later, as in head_on_in_simulator_test.
JambRun RunPastJamb(double start_x, double heading) {
  const sim::World world = JambWorld(start_x, heading);
  EXPECT_EQ(sim::CheckStartPoses(world), "");
  sim::SimulatorOptions sim_options;
  sim_options.seed = 7;
  sim::Simulator simulator(world, sim_options);
  const OperatorParameters params;
  Operator op(params.core);
  std::mt19937 delays(1);
  std::uniform_int_distribution<int> delay_steps(1, 10);
  std::deque<std::pair<uint64_t, sim::Velocity>> pending;
  std::vector<float> ranges;
  JambRun run;
  bool turning = false;
  double turn_start_theta = 0.0, turn_end_s = 0.0;
  while (!turning || simulator.time_s() < turn_end_s) {
    simulator.Step();
    const uint64_t now = simulator.stepCount();
    const sim::RobotStatus& status = simulator.status(0);
    if (!turning) {
      const bool go = status.true_pose.x < kStopX;
      simulator.SetCommand(0, {go ? 0.05 : 0.0, 0.0});
      if (!go && status.velocity.linear_mps == 0.0) {
        turning = true;
        turn_start_theta = status.true_pose.theta;
        turn_end_s = simulator.time_s() + 10.0;
      }
    }
    while (!pending.empty() && pending.front().first <= now) {
      simulator.SetCommand(0, pending.front().second);
      pending.pop_front();
    }
    run.contacts = status.collisions;
    if (run.contacts > 0 || simulator.time_s() > 60.0) break;
    for (const int i : simulator.ScansDue()) {
      simulator.Scan(i, &ranges);
      const sim::LaserModel& laser = simulator.spec(i).laser;
      const LaserScan2D scan{laser.angleMin(), laser.angleIncrement(), laser.min_range_m,
                             laser.max_range_m, ranges};
      const Pose2D odom = status.odom_pose;
      const double stamp = simulator.time_s();
      op.AddScan(scan, odom * laser.mount, odom.translation(), stamp);
      const Eigen::Vector2d corner =
          odom * status.true_pose.inverse() * Eigen::Vector2d(kJambX - 0.025, kWallY + 0.025);
      const Eigen::Vector2i cell = op.localMap().geometry().worldToCell(corner);
      if (!turning && op.localMap().isOccupied(cell.x(), cell.y())) run.jamb_seen = true;
      if (!turning) continue;
      const int delay = delay_steps(delays);
      const OperatorDecision decision =
          op.Step(odom, DesiredMotion{0.0, -0.5, false}, stamp + 0.01 * delay,
                  0.01 * delay + params.node.command_latency_s);
      pending.push_back({now + static_cast<uint64_t>(delay),
                         {decision.command.linear_mps, decision.command.angular_rps}});
    }
  }
  run.turned_rad = std::abs(NormalizeAngle(simulator.status(0).true_pose.theta - turn_start_theta));
  return run;
}

// 7 placements (headings and start points a few millimetres apart: which cells the last beams
// free depends on them). Before an occupied cell that beams passed only off its middle stayed
// occupied, all 7 touched the jamb half a second into the turn. Now the robot turns clear of it.
// Not covered: from x = 2.820 at heading 0.015, from 2.824 at 0.015, 0.02 and 0.025 they still
// touch. There a beam crosses the middle of the map's cell holding the jamb's corner (it lies half
// in the door gap, or the beam runs along the jamb's face next to its returns). Keeping cells next
// to returns fixed two of them but made walls grow by the range noise
// (AWallDoesNotGrowByTheRangeNoise).
TEST(JambInSimulatorTest, RearCornerDoesNotTurnIntoAJambSeenWhilePassing) {
  const std::vector<std::pair<double, double>> placements = {
      {0.015, 2.812}, {0.015, 2.816}, {0.02, 2.812}, {0.02, 2.816},
      {0.02, 2.820},  {0.025, 2.816}, {0.025, 2.820}};
  for (const auto& [heading, start_x] : placements) {
    const JambRun run = RunPastJamb(start_x, heading);
    const std::string trial =
        "heading " + std::to_string(heading) + ", start x " + std::to_string(start_x);
    EXPECT_TRUE(run.jamb_seen) << trial;
    EXPECT_EQ(run.contacts, 0u) << trial;
    EXPECT_GT(run.turned_rad, 0.5) << trial;  // it turned (off the jamb), not only stood still
  }
}

}  // namespace
}  // namespace op
}  // namespace coop_explore
