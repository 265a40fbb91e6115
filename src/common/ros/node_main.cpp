// The main() of a robot node's executable, built once per node (cmake: coop_add_node FACTORY):
// COOP_NODE_NAME is the default node name, COOP_NODE_FACTORY the node's factory in namespace
// coop_explore (include/coop_explore/common/ros/node_runner.h); the node itself lives in its
// library, which is also its nodelet plugin.
#include "coop_explore/common/ros/node_runner.h"

namespace coop_explore {
std::shared_ptr<void> COOP_NODE_FACTORY(ros::NodeHandle nh, ros::NodeHandle pnh);
}  // namespace coop_explore

int main(int argc, char** argv) {
  return coop_explore::RunNode(argc, argv, COOP_NODE_NAME, &coop_explore::COOP_NODE_FACTORY);
}
