#ifndef COOP_EXPLORE_SRC_SIM_NODE_CONSTANTS_H_
#define COOP_EXPLORE_SRC_SIM_NODE_CONSTANTS_H_

#include <array>
#include <string>

namespace coop_explore {
namespace sim {

// Per robot, relative to the namespace robot_<i> (DESIGN.md).
constexpr char kScanTopic[] = "base_scan";
constexpr char kOdomTopic[] = "odom";
constexpr char kGroundTruthTopic[] = "base_pose_ground_truth";
constexpr char kCmdVelTopic[] = "cmd_vel";
constexpr char kCollisionTopic[] = "collision";

// Simulator globals.
constexpr char kClockTopic[] = "/clock";
constexpr char kMapTopic[] = "/sim/map";
constexpr char kStartPosesTopic[] = "/sim/start_poses";
constexpr char kStartPosesParam[] = "/sim/starts";
constexpr char kPauseService[] = "/sim/pause";
constexpr char kResumeService[] = "/sim/resume";
constexpr char kResetService[] = "/sim/reset";
constexpr char kStepService[] = "/sim/step";

constexpr char kWorldFrame[] = "world";

// Every private parameter the simulator node reads (anything else is reported as unknown).
constexpr std::array<const char*, 22> kSimulatorParams = {
    "world", "worlds_dir", "starts", "robots", "speed", "seed", "robot_model",
    "watchdog_timeout_s", "laser_range_noise_std_m", "odometry_noise_scale", "start_paused",
    "lockstep", "lockstep_lag_s", "lockstep_timeout_s", "lockstep_live_timeout_s", "lockstep_participants",
    "lockstep_join_timeout_s", "clock_period_s", "step_s",
    "odom_rate_hz", "collision_substep_cells", "contact_release_m"};

inline std::string RobotNamespace(int i) { return "robot_" + std::to_string(i); }
inline std::string OdomFrame(int i) { return RobotNamespace(i) + "/odom"; }
inline std::string BaseFrame(int i) { return RobotNamespace(i) + "/base_link"; }
inline std::string LaserFrame(int i) { return RobotNamespace(i) + "/laser"; }

}  // namespace sim
}  // namespace coop_explore

#endif  // COOP_EXPLORE_SRC_SIM_NODE_CONSTANTS_H_
