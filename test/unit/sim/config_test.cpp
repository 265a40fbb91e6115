// config/simulator.yaml, the file the launch loads, holds only parameters the node reads, and its
// values pass the same validation as at start-up.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <set>
#include <string>

#include "../../../src/sim/node_constants.h"
#include "coop_explore/sim/progress_sync.h"
#include "coop_explore/sim/simulator.h"

namespace coop_explore {
namespace sim {
namespace {

TEST(SimulatorConfig, ShippedFileHasOnlyKnownParametersWithValidValues) {
  const YAML::Node config = YAML::LoadFile(std::string(COOP_SOURCE_DIR) + "/config/simulator.yaml");
  ASSERT_TRUE(config.IsMap());
  const std::set<std::string> known(kSimulatorParams.begin(), kSimulatorParams.end());
  for (const auto& entry : config)
    EXPECT_TRUE(known.count(entry.first.as<std::string>())) << entry.first.as<std::string>();
  SimulatorOptions options;
  options.step_s = config["step_s"].as<double>();
  options.odom_rate_hz = config["odom_rate_hz"].as<double>();
  options.collision_substep_cells = config["collision_substep_cells"].as<double>();
  options.contact_release_m = config["contact_release_m"].as<double>();
  EXPECT_THAT(options.Validate(), ::testing::IsEmpty());
  // the shipped values are the documented defaults
  const SimulatorOptions defaults;
  EXPECT_EQ(options.step_s, defaults.step_s);
  EXPECT_EQ(options.odom_rate_hz, defaults.odom_rate_hz);
  ProgressSyncOptions sync;
  sync.lag_s = config["lockstep_lag_s"].as<double>();
  sync.timeout_s = config["lockstep_timeout_s"].as<double>();
  EXPECT_THAT(sync.Validate(), ::testing::IsEmpty());
  EXPECT_EQ(sync.lag_s, ProgressSyncOptions().lag_s);
  EXPECT_EQ(sync.timeout_s, ProgressSyncOptions().timeout_s);
  // a scan waits up to one odometry period for its tf: the lag must cover it
  EXPECT_GE(sync.lag_s, 1.0 / options.odom_rate_hz);
  const std::string model = config["robot_model"].as<std::string>();
  EXPECT_TRUE(model.empty() || RobotModel::Preset(model)) << model;
}

}  // namespace
}  // namespace sim
}  // namespace coop_explore
