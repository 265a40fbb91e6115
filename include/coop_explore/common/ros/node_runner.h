#ifndef COOP_EXPLORE_COMMON_ROS_NODE_RUNNER_H_
#define COOP_EXPLORE_COMMON_ROS_NODE_RUNNER_H_

// One robot node, two ways to run it (ROS side), with the same code and parameters:
// - as its own process: the node's executable (RunNode, e.g. `rosrun coop_explore mapper`);
// - as a nodelet (FactoryNodelet, e.g. `coop_explore/Mapper`), loaded into a nodelet manager or
//   into the team_manager process, where the nodes of a robot or of a whole simulated team pass
//   their messages in-process instead of over TCP, and receive /clock and /tf once per process.
// A node is made by a factory from its two node handles (the namespace's and the private one); the
// factory reads and validates the parameters and returns nullptr after logging why it refuses to
// start. A nodelet's callbacks run on its own single-threaded queue (getNodeHandle()), so a node
// sees one callback at a time either way.

#include <memory>
#include <stdexcept>
#include <string>

#include <nodelet/nodelet.h>
#include <ros/ros.h>

namespace coop_explore {

using NodeFactory = std::shared_ptr<void> (*)(ros::NodeHandle nh, ros::NodeHandle pnh);

// The executables' main: init, make the node, spin. Exit code 1 when the node refuses to start.
inline int RunNode(int argc, char** argv, const char* name, NodeFactory create) {
  ros::init(argc, argv, name);
  ros::NodeHandle nh, pnh("~");
  const std::shared_ptr<void> node = create(nh, pnh);
  if (!node) return 1;
  ros::spin();
  return 0;
}

// The nodelet of a node. A node that refuses to start throws from onInit(), so the loader
// (nodelet manager or team_manager) reports the load as failed.
template <NodeFactory kCreate>
class FactoryNodelet : public nodelet::Nodelet {
 private:
  void onInit() override {
    node_ = kCreate(getNodeHandle(), getPrivateNodeHandle());
    if (!node_) throw std::runtime_error(getName() + ": refusing to start (see the errors above)");
  }
  std::shared_ptr<void> node_;
};

}  // namespace coop_explore

#endif  // COOP_EXPLORE_COMMON_ROS_NODE_RUNNER_H_
