#include "coop_explore/sim/simulator.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "coop_explore/common/random.h"

namespace coop_explore {
namespace sim {
namespace {

int PeriodSteps(double rate_hz, double step_s) {
  return std::max(1, static_cast<int>(std::lround(1.0 / (rate_hz * step_s))));
}

}  // namespace

std::vector<std::string> SimulatorOptions::Validate() const {
  std::vector<std::string> problems;
  if (!(std::isfinite(step_s) && step_s > 0.0 && step_s <= 1.0))
    problems.push_back("step_s must be in (0, 1] s (is " + std::to_string(step_s) + ")");
  if (!(std::isfinite(odom_rate_hz) && odom_rate_hz > 0.0))
    problems.push_back("odom_rate_hz must be > 0 (is " + std::to_string(odom_rate_hz) + ")");
  if (!(std::isfinite(contact_release_m) && contact_release_m >= 0.0))
    problems.push_back("contact_release_m must be >= 0 (is " + std::to_string(contact_release_m) +
                       ")");
  if (!(collision_substep_cells > 0.0 && collision_substep_cells < 1.0))
    problems.push_back("collision_substep_cells must be in (0, 1) (is " +
                       std::to_string(collision_substep_cells) + ")");
  return problems;
}

Simulator::Simulator(const World& world, const SimulatorOptions& options)
    : world_(world),
      options_(options),
      laser_(std::make_unique<LaserSimulator>(world.grid)),
      odom_period_steps_(PeriodSteps(options.odom_rate_hz, options.step_s)),
      max_substep_m_(options.collision_substep_cells * world.grid.geometry.resolution_m) {
  const int n = static_cast<int>(world_.robots.size());
  robots_.reserve(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) {
    const RobotSpec& spec = world_.robots[static_cast<size_t>(i)];
    const std::string prefix = "robot_" + std::to_string(i);
    Robot robot{Footprint{spec.model.length_m, spec.model.width_m},
                Velocity{},
                0,
                false,
                PeriodSteps(spec.laser.rate_hz, options_.step_s),
                0,
                RobotStatus{},
                Odometry(spec.odometry_noise),
                MakeRandomStream(options_.seed, prefix + "/odometry")};
    // Spread the robots' scans over the laser period so that one step does not carry them all.
    robot.laser_phase = (i * robot.laser_period_steps) / std::max(1, n);
    robot.status.true_pose = spec.start;
    robots_.push_back(std::move(robot));
  }
}

bool Simulator::SetCommand(int robot, const Velocity& command) {
  if (robot < 0 || robot >= robotCount()) return false;
  Robot& r = robots_[static_cast<size_t>(robot)];
  r.command = ClampCommand(command, world_.robots[static_cast<size_t>(robot)].model);
  r.command_step = step_count_;
  r.has_command = true;
  return true;
}

bool Simulator::Blocked(int robot, const Pose2D& pose, double inflate_m) const {
  const Robot& self = robots_[static_cast<size_t>(robot)];
  const Footprint footprint{self.footprint.length_m + 2.0 * inflate_m,
                            self.footprint.width_m + 2.0 * inflate_m};
  if (FootprintHitsGrid(world_.grid, pose, footprint)) return true;
  for (int j = 0; j < robotCount(); ++j) {
    if (j == robot) continue;
    const Robot& other = robots_[static_cast<size_t>(j)];
    if (FootprintsOverlap(pose, footprint, other.status.true_pose, other.footprint))
      return true;
  }
  return false;
}

Eigen::Vector2d Simulator::ContactPoint(int robot, const Pose2D& touching) const {
  const Robot& self = robots_[static_cast<size_t>(robot)];
  const std::vector<int> cells = FootprintHitCells(world_.grid, touching, self.footprint);
  if (!cells.empty()) {
    Eigen::Vector2d sum = Eigen::Vector2d::Zero();
    for (const int cell : cells) sum += world_.grid.geometry.indexToWorld(cell);
    return touching.inverse() * Eigen::Vector2d(sum / static_cast<double>(cells.size()));
  }
  for (int j = 0; j < robotCount(); ++j) {
    const Robot& other = robots_[static_cast<size_t>(j)];
    if (j != robot && FootprintsOverlap(touching, self.footprint, other.status.true_pose, other.footprint))
      return touching.inverse() * other.status.true_pose.translation();
  }
  return Eigen::Vector2d::Constant(std::numeric_limits<double>::quiet_NaN());  // past the grid's edge
}

void Simulator::MoveRobot(int i, std::vector<int>* new_contacts) {
  Robot& r = robots_[static_cast<size_t>(i)];
  const RobotModel& model = world_.robots[static_cast<size_t>(i)].model;
  const double dt = options_.step_s;
  const double since_command_s = (step_count_ - r.command_step) * dt;
  const Velocity target =
      (r.has_command && since_command_s < model.watchdog_timeout_s) ? r.command : Velocity{};
  r.status.velocity = Accelerate(r.status.velocity, target, model, dt);
  const Velocity& v = r.status.velocity;
  if (v.linear_mps == 0.0 && v.angular_rps == 0.0) return;

  // Sub-steps small enough that no footprint corner moves more than max_substep_m_: the
  // footprint sweeps every cell it passes, so it cannot tunnel through a one-cell wall.
  const double corner_travel =
      std::abs(v.linear_mps) * dt + std::abs(v.angular_rps) * dt * r.footprint.halfDiagonal();
  const int substeps = std::max(1, static_cast<int>(std::ceil(corner_travel / max_substep_m_)));
  const double sub_dt = dt / substeps;
  const Pose2D before = r.status.true_pose;
  Pose2D pose = before;
  bool blocked = false;
  Pose2D touching;  // the first blocked pose
  for (int k = 0; k < substeps; ++k) {
    const Pose2D next = Integrate(pose, v, sub_dt);
    if (Blocked(i, next)) {
      // Close in on the contact: bisect the free fraction of this sub-step.
      double lo = 0.0, hi = sub_dt;
      for (int b = 0; b < 6; ++b) {
        const double mid = 0.5 * (lo + hi);
        if (Blocked(i, Integrate(pose, v, mid)))
          hi = mid;
        else
          lo = mid;
      }
      touching = Integrate(pose, v, hi);
      if (lo > 0.0) pose = Integrate(pose, v, lo);
      blocked = true;
      break;
    }
    pose = next;
  }
  r.status.true_pose = pose;
  r.odometry.Update(before, pose, &r.odom_rng);
  r.status.odom_pose = r.odometry.pose();
  if (blocked) {
    const Velocity drove = v;  // v is the status' velocity, zeroed here
    r.status.velocity = Velocity{};
    if (!r.status.in_contact) {
      r.status.in_contact = true;
      ++r.status.collisions;
      r.status.contact_velocity = drove;
      r.status.contact_point = ContactPoint(i, touching);
      new_contacts->push_back(i);
    }
  } else if (r.status.in_contact && !Blocked(i, pose, options_.contact_release_m)) {
    r.status.in_contact = false;  // moved clear of the obstacle: the contact is over
  }
}

std::vector<int> Simulator::Step() {
  std::vector<int> new_contacts;
  for (int i = 0; i < robotCount(); ++i) MoveRobot(i, &new_contacts);
  ++step_count_;
  return new_contacts;
}

std::vector<int> Simulator::ScansDue() const {
  std::vector<int> due;
  for (int i = 0; i < robotCount(); ++i) {
    const Robot& r = robots_[static_cast<size_t>(i)];
    if (static_cast<int>(step_count_ % static_cast<uint64_t>(r.laser_period_steps)) ==
        r.laser_phase)
      due.push_back(i);
  }
  return due;
}

void Simulator::Scan(int robot, std::vector<float>* ranges) {
  if (robot < 0 || robot >= robotCount()) throw std::out_of_range("Simulator::Scan: robot id");
  others_.clear();
  for (int j = 0; j < robotCount(); ++j)
    if (j != robot)
      others_.emplace_back(robots_[static_cast<size_t>(j)].status.true_pose,
                           robots_[static_cast<size_t>(j)].footprint);
  // One stream per scan, named by robot and step: a scan's noise does not depend on which
  // earlier scans were computed (the node skips scans nobody listens to).
  std::mt19937_64 rng = MakeRandomStream(
      options_.seed, "robot_" + std::to_string(robot) + "/laser/" + std::to_string(step_count_));
  const Robot& r = robots_[static_cast<size_t>(robot)];
  laser_->Scan(r.status.true_pose, world_.robots[static_cast<size_t>(robot)].laser, others_, &rng,
               ranges);
}

void Simulator::Reset() {
  for (int i = 0; i < robotCount(); ++i) {
    Robot& r = robots_[static_cast<size_t>(i)];
    r.status = RobotStatus{};
    r.status.true_pose = world_.robots[static_cast<size_t>(i)].start;
    r.odometry.Reset();
    r.command = Velocity{};
    r.has_command = false;
  }
}

}  // namespace sim
}  // namespace coop_explore
