#ifndef COOP_EXPLORE_SRC_OPERATOR_CONVERSIONS_H_
#define COOP_EXPLORE_SRC_OPERATOR_CONVERSIONS_H_

#include <map>
#include <optional>
#include <string>

#include <XmlRpcValue.h>
#include <geometry_msgs/Transform.h>
#include <geometry_msgs/Twist.h>
#include <sensor_msgs/LaserScan.h>
#include <visualization_msgs/MarkerArray.h>

#include "coop_explore/Command.h"
#include "coop_explore/RobotState.h"
#include "coop_explore/operator/operator.h"

// Message <-> core conversions of the operator node. Nothing here throws or aborts on bad input:
// a conversion that cannot be made returns nullopt and says why in *reason.
namespace coop_explore {
namespace op {

// The scan's geometry and ranges. Rejects a scan whose header values are unusable (non-finite or
// zero angle increment, range_max <= range_min, no beams); single bad beams are the core's job.
std::optional<LaserScan2D> FromLaserScan(const sensor_msgs::LaserScan& msg, std::string* reason);

// The navigator's request. Rejects non-finite fractions, fractions outside [-1, 1] (beyond
// rounding) and unknown modes.
std::optional<DesiredMotion> FromCommand(const coop_explore::Command& msg, std::string* reason);

// A planar pose from a transform (yaw of the rotation); nullopt if not finite.
std::optional<Pose2D> FromTransform(const geometry_msgs::Transform& msg, std::string* reason);

// A teammate's pose (base_link in map) from its shared state; nullopt if not finite.
std::optional<Pose2D> FromRobotStatePose(const coop_explore::RobotState& msg, std::string* reason);

geometry_msgs::Twist ToTwist(const VelocityCommand& command);

// A ROS parameter value as a number for ApplyOperatorParameters (bool as 0/1); nullopt for other
// types.
std::optional<double> FromParameterValue(XmlRpc::XmlRpcValue value);

// rviz markers in the base frame: the footprint, and the chosen arc swept up to its free time.
visualization_msgs::MarkerArray ToMarkers(const OperatorDecision& decision, const Operator& core,
                                          const std::string& base_frame, const ros::Time& stamp);

}  // namespace op
}  // namespace coop_explore

#endif  // COOP_EXPLORE_SRC_OPERATOR_CONVERSIONS_H_
