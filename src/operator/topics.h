#ifndef COOP_EXPLORE_SRC_OPERATOR_TOPICS_H_
#define COOP_EXPLORE_SRC_OPERATOR_TOPICS_H_

// Topic names of the operator node, relative to its namespace robot_<id> (DESIGN.md).
namespace coop_explore {
namespace op {
namespace topics {

constexpr char kCommand[] = "cmd";             // coop_explore/Command, from the navigator
constexpr char kScan[] = "base_scan";          // sensor_msgs/LaserScan
constexpr char kCmdVel[] = "cmd_vel";          // geometry_msgs/Twist, to the base
constexpr char kStuck[] = "stuck";             // std_msgs/Bool, latched, on change
constexpr char kTeamStates[] = "team_states";  // coop_explore/RobotState, the team's (gateway)
constexpr char kMarkers[] = "operator_markers";  // visualization_msgs/MarkerArray

}  // namespace topics
}  // namespace op
}  // namespace coop_explore

#endif  // COOP_EXPLORE_SRC_OPERATOR_TOPICS_H_
