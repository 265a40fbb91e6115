// Two operators meeting head-on in the simulator core, without ROS: the scenario of
// operator_head_on.test (both asked straight on at full speed in avoid mode, 5 m apart on one line),
// deterministic per trial, so that many encounters run in seconds and a regression shows in the
// same trials every time.

#include <algorithm>
#include <cstdint>
#include <deque>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "coop_explore/operator/operator.h"
#include "coop_explore/operator/parameters.h"
#include "coop_explore/sim/simulator.h"
#include "coop_explore/sim/world.h"

namespace coop_explore {
namespace op {
namespace {

struct Encounter {
  double closest_m = 1e9;        // closest centre distance
  double first_contact_s = -1.0;  // sim time of the first contact (-1: none)
  uint32_t contacts = 0;          // both robots' contacts
  double path_m[2] = {0.0, 0.0};
};

// One trial: the simulator steps 10 ms; each robot's scan (10 Hz, the two a half period apart) goes
// through its operator, whose command reaches the simulator 1 to 10 steps later, drawn per scan
// from the trial's seed: in the simulator's lockstep the clock runs up to 0.1 s past a node that
// has not yet answered (lockstep_lag_s). The operator predicts over that delay plus
// command_latency_s, as the node does. Commands start at 1 s and last until 20 s.
Encounter RunHeadOn(const sim::World& base_world, int trial) {
  sim::World world = base_world;
  EXPECT_EQ(sim::ApplyStarts(&world, std::vector<Pose2D>{Pose2D{1.5, 3.0, 0.0}, Pose2D{6.5, 3.0, M_PI}}, 2), "");
  sim::SimulatorOptions sim_options;
  sim_options.seed = 1000 + static_cast<uint64_t>(trial);
  sim::Simulator simulator(world, sim_options);
  const OperatorParameters params;
  const OperatorTables tables = BuildOperatorTables(params.core);
  std::vector<std::unique_ptr<Operator>> operators;
  for (int i = 0; i < 2; ++i) operators.push_back(std::make_unique<Operator>(params.core, tables));
  std::mt19937 delays(static_cast<uint32_t>(trial));
  std::uniform_int_distribution<int> delay_steps(1, 10);
  struct Pending {
    uint64_t step;
    int robot;
    sim::Velocity command;
  };
  std::deque<Pending> pending;
  std::vector<float> ranges;
  Encounter result;
  Pose2D last[2] = {simulator.status(0).true_pose, simulator.status(1).true_pose};
  while (simulator.time_s() < 20.0 - 1e-9) {
    simulator.Step();
    const uint64_t now = simulator.stepCount();
    for (auto it = pending.begin(); it != pending.end();) {
      if (it->step > now) {
        ++it;
        continue;
      }
      simulator.SetCommand(it->robot, it->command);
      it = pending.erase(it);
    }
    for (const int i : simulator.ScansDue()) {
      simulator.Scan(i, &ranges);
      const sim::LaserModel& laser = simulator.spec(i).laser;
      LaserScan2D scan;
      scan.angle_min_rad = laser.angleMin();
      scan.angle_increment_rad = laser.angleIncrement();
      scan.range_min_m = laser.min_range_m;
      scan.range_max_m = laser.max_range_m;
      scan.ranges = ranges;
      const Pose2D odom = simulator.status(i).odom_pose;
      const double stamp = simulator.time_s();
      operators[i]->AddScan(scan, odom * laser.mount, odom.translation(), stamp);
      const int delay = delay_steps(delays);
      DesiredMotion desired;
      desired.velocity = stamp >= 1.0 ? 1.0 : 0.0;
      const OperatorDecision decision = operators[i]->Step(
          odom, desired, stamp + 0.01 * delay, 0.01 * delay + params.node.command_latency_s);
      pending.push_back({now + static_cast<uint64_t>(delay), i,
                         {decision.command.linear_mps, decision.command.angular_rps}});
    }
    const Pose2D a = simulator.status(0).true_pose, b = simulator.status(1).true_pose;
    result.closest_m = std::min(result.closest_m, (a.translation() - b.translation()).norm());
    for (int i = 0; i < 2; ++i) {
      const Pose2D p = simulator.status(i).true_pose;
      result.path_m[i] += (p.translation() - last[i].translation()).norm();
      last[i] = p;
    }
    result.contacts = simulator.status(0).collisions + simulator.status(1).collisions;
    if (result.contacts > 0 && result.first_contact_s < 0.0) result.first_contact_s = simulator.time_s();
  }
  return result;
}

// 30 trials. With the rules before moving_obstacle_assumed_speed_mps and weight_keep_right 0.5
// (0.1), trial 219 touched, 16 s in. Over 200 trials of this kind 8 touched, 3 of them at the first
// encounter (6 s in: front corners, the dodge came too late, or one robot dodged left and the
// other right), the others meeting again after both had stopped face to face and backed off;
// with them, none of 400.
TEST(HeadOnInSimulatorTest, TwoOperatorsPassOrStopWithoutContact) {
  const sim::WorldResult loaded = sim::LoadWorld(std::string(COOP_SOURCE_DIR) + "/test/integration/operator_world.yaml");
  ASSERT_TRUE(loaded.world) << loaded.error;
  const double width = OperatorParameters().core.arcs.footprint.width_m;
  for (int trial = 200; trial < 230; ++trial) {
    const Encounter e = RunHeadOn(*loaded.world, trial);
    EXPECT_EQ(e.contacts, 0u) << "trial " << trial << ": first contact at " << e.first_contact_s << " s";
    EXPECT_GT(e.closest_m, width) << "trial " << trial;
    EXPECT_GT(e.path_m[0], 1.0) << "trial " << trial;
    EXPECT_GT(e.path_m[1], 1.0) << "trial " << trial;
  }
}

}  // namespace
}  // namespace op
}  // namespace coop_explore
