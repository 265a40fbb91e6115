#ifndef COOP_EXPLORE_SIM_SIMULATOR_H_
#define COOP_EXPLORE_SIM_SIMULATOR_H_

#include <cstdint>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "coop_explore/sim/collision.h"
#include "coop_explore/sim/kinematics.h"
#include "coop_explore/sim/laser.h"
#include "coop_explore/sim/odometry.h"
#include "coop_explore/sim/world.h"

namespace coop_explore {
namespace sim {

struct SimulatorOptions {
  double step_s = 0.01;        // fixed simulation step
  double odom_rate_hz = 20.0;  // odom, tf and ground-truth publication rate
  uint64_t seed = 1;           // drives every random stream of the run
  // Motion per collision-check sub-step, as a fraction of the cell size (< 1: no tunnelling).
  double collision_substep_cells = 0.5;
  // A contact ends when the robot is this far clear of every obstacle (so creeping along or
  // pushing against a wall stays one contact).
  double contact_release_m = 0.02;
  std::vector<std::string> Validate() const;
};

// What one robot's state is at the current simulation time.
struct RobotStatus {
  Pose2D true_pose;   // base_link in world
  Pose2D odom_pose;   // base_link in robot_i/odom
  Velocity velocity;  // actual body velocity
  bool in_contact = false;
  uint32_t collisions = 0;
  // Of the latest contact, for the log: the velocity that drove into it, and where the body
  // touched, in base_link (the centre of the obstacle cells overlapped, or of the other robot;
  // NaN past the grid's edge).
  Velocity contact_velocity;
  Eigen::Vector2d contact_point = Eigen::Vector2d::Zero();
};

// The whole team in one world, advanced in fixed steps. Deterministic: the same world, options and
// command sequence give bit-identical trajectories and scans. Robots move one after the other
// within a step, in index order, each against the others' current poses. Not thread-safe.
class Simulator {
 public:
  Simulator(const World& world, const SimulatorOptions& options);
  Simulator(const Simulator&) = delete;
  Simulator& operator=(const Simulator&) = delete;

  // Sets robot `robot`'s velocity command (clamped to its limits) at the current time; it holds
  // until the robot's watchdog expires. Unknown ids are ignored (returns false).
  bool SetCommand(int robot, const Velocity& command);

  // Advances one step. Returns the ids of robots that came into a new contact in this step.
  std::vector<int> Step();

  // Robots whose laser is due at the current step (after Step()).
  std::vector<int> ScansDue() const;
  bool OdomDue() const { return step_count_ % odom_period_steps_ == 0; }
  // Computes robot `robot`'s scan at the current poses (with its laser noise stream).
  void Scan(int robot, std::vector<float>* ranges);

  // Back to the start poses, zero velocity, odometry at identity, contacts and counts cleared.
  // Time keeps running (clocks never go back).
  void Reset();

  int robotCount() const { return static_cast<int>(robots_.size()); }
  const RobotStatus& status(int robot) const { return robots_[robot].status; }
  const RobotSpec& spec(int robot) const { return world_.robots[robot]; }
  const World& world() const { return world_; }
  double time_s() const { return step_count_ * options_.step_s; }
  uint64_t stepCount() const { return step_count_; }
  const SimulatorOptions& options() const { return options_; }

 private:
  struct Robot {
    Footprint footprint;
    Velocity command;
    uint64_t command_step = 0;
    bool has_command = false;
    int laser_period_steps = 1;
    int laser_phase = 0;
    RobotStatus status;
    Odometry odometry;
    std::mt19937_64 odom_rng;
  };
  bool Blocked(int robot, const Pose2D& pose, double inflate_m = 0.0) const;
  void MoveRobot(int robot, std::vector<int>* new_contacts);
  // RobotStatus::contact_point for a contact at the (blocked) pose `touching`.
  Eigen::Vector2d ContactPoint(int robot, const Pose2D& touching) const;

  const World world_;
  const SimulatorOptions options_;
  std::vector<Robot> robots_;
  std::unique_ptr<LaserSimulator> laser_;
  uint64_t step_count_ = 0;
  int odom_period_steps_ = 1;
  double max_substep_m_ = 0.025;
  std::vector<std::pair<Pose2D, Footprint>> others_;
};

}  // namespace sim
}  // namespace coop_explore

#endif  // COOP_EXPLORE_SIM_SIMULATOR_H_
