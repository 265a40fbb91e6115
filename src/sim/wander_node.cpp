// wander: the scripted driver of quick tests and the simulator benchmark. For every robot_i it
// turns each base_scan into a cmd_vel with the core Wanderer (drive ahead, turn away from
// obstacles, drift). ~work_s makes it a deliberately slow node (that much wall time per scan), to
// test the simulator's lockstep, in which it takes part like the robot nodes.
#include <memory>
#include <string>
#include <vector>

#include <geometry_msgs/Twist.h>
#include <ros/ros.h>
#include <sensor_msgs/LaserScan.h>

#include "conversions.h"
#include "coop_explore/common/random.h"
#include "coop_explore/common/ros/sim_progress.h"
#include "coop_explore/sim/wander.h"
#include "node_constants.h"

namespace coop_explore {
namespace sim {
namespace {

class WanderNode {
 public:
  WanderNode(int robots, uint64_t seed, const WanderOptions& options, double work_s)
      : work_s_(work_s), progress_(ros::NodeHandle(), ros::this_node::getName()) {
    ros::NodeHandle nh;
    for (int i = 0; i < robots; ++i) {
      ros::NodeHandle robot_nh(nh, RobotNamespace(i));
      wanderers_.push_back(
          std::make_unique<Wanderer>(options, DeriveSeed(seed, RobotNamespace(i) + "/wander")));
      cmd_pubs_.push_back(robot_nh.advertise<geometry_msgs::Twist>(kCmdVelTopic, 1));
      scan_subs_.push_back(robot_nh.subscribe<sensor_msgs::LaserScan>(
          kScanTopic, 1, [this, i](const sensor_msgs::LaserScan::ConstPtr& scan) { OnScan(i, *scan); }));
    }
  }

 private:
  void OnScan(int robot, const sensor_msgs::LaserScan& scan) {
    const auto progress = progress_.DoneWhenReturning(RobotNamespace(robot) + "/scan",
                                                      SimProgressReporter::NextScan(scan));
    if (work_s_ > 0.0) ros::WallDuration(work_s_).sleep();
    std::string reason;
    const auto laser = LaserModelOf(scan, &reason);
    if (!laser) {
      ROS_WARN_THROTTLE(1.0, "wander: robot_%d: dropped a %s", robot, reason.c_str());
      return;
    }
    const Velocity v = wanderers_[static_cast<size_t>(robot)]->Decide(*laser, scan.ranges);
    geometry_msgs::Twist twist;
    twist.linear.x = v.linear_mps;
    twist.angular.z = v.angular_rps;
    cmd_pubs_[static_cast<size_t>(robot)].publish(twist);
  }

  std::vector<std::unique_ptr<Wanderer>> wanderers_;
  std::vector<ros::Publisher> cmd_pubs_;
  std::vector<ros::Subscriber> scan_subs_;
  const double work_s_;
  SimProgressReporter progress_;
};

}  // namespace
}  // namespace sim
}  // namespace coop_explore

int main(int argc, char** argv) {
  using namespace coop_explore::sim;
  ros::init(argc, argv, "wander");
  ros::NodeHandle pnh("~");
  int robots = 5, seed = 1;
  double work_s = 0.0;
  WanderOptions options;
  pnh.param("robots", robots, robots);
  pnh.param("seed", seed, seed);
  pnh.param("cruise_speed_mps", options.cruise_speed_mps, options.cruise_speed_mps);
  pnh.param("turn_speed_rps", options.turn_speed_rps, options.turn_speed_rps);
  pnh.param("stop_distance_m", options.stop_distance_m, options.stop_distance_m);
  pnh.param("work_s", work_s, work_s);
  std::vector<std::string> problems = options.Validate();
  if (robots < 1) problems.push_back("~robots must be >= 1");
  if (seed < 0) problems.push_back("~seed must be >= 0");
  if (!(work_s >= 0.0 && work_s < 10.0)) problems.push_back("~work_s must be in [0, 10) s");
  if (!problems.empty()) {
    for (const std::string& p : problems) ROS_FATAL("wander: %s", p.c_str());
    return 1;
  }
  WanderNode node(robots, static_cast<uint64_t>(seed), options, work_s);
  ros::spin();
  return 0;
}
