// team_manager: runs robot nodes as nodelets in one process (launch/sim_team.launch
// single_process:=true). For every robot id in [first_robot, first_robot + robots) and every name in
// `nodes` it loads the nodelet coop_explore/<Name> as /robot_<id>/<name>, with the parameters
// the launch file set in that namespace, exactly as the node's executable would read them.
// In-process, the team's messages are passed without TCP and /clock and /tf arrive once per
// process instead of once per node: the simulated team runs several times faster than as 20
// processes. A nodelet that refuses to start (bad parameters) ends the process with exit code 1.
// The loader's ROS API (~load_nodelet, ~unload_nodelet, ~list) is up, so more nodelets can join,
// and ~num_worker_threads sets the thread pool (0, the default: two per core).
#include <algorithm>
#include <cctype>
#include <string>
#include <thread>
#include <vector>

#include <nodelet/loader.h>
#include <ros/ros.h>

namespace {

// The robot nodes a team_manager loads (each has a nodelet in nodelet_plugins.xml).
const std::vector<std::string> kRobotNodes = {"operator", "mapper", "navigator", "gateway"};

// "navigator" -> "coop_explore/Navigator" (nodelet_plugins.xml).
std::string NodeletType(const std::string& node) {
  std::string type = node;
  if (!type.empty()) type[0] = static_cast<char>(std::toupper(static_cast<unsigned char>(type[0])));
  return "coop_explore/" + type;
}

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "team_manager");
  ros::NodeHandle pnh("~");
  int first_robot = 0, robots = 0;
  pnh.param("first_robot", first_robot, 0);
  pnh.param("robots", robots, 0);
  std::vector<std::string> nodes;
  if (!pnh.getParam("nodes", nodes)) nodes = kRobotNodes;
  std::vector<std::string> problems;
  if (first_robot < 0) problems.push_back("~first_robot must be >= 0");
  if (robots < 1) problems.push_back("~robots must be >= 1");
  for (const std::string& node : nodes)
    if (std::find(kRobotNodes.begin(), kRobotNodes.end(), node) == kRobotNodes.end())
      problems.push_back("~nodes: unknown node '" + node + "' (operator, mapper, navigator, gateway)");
  if (!problems.empty()) {
    for (const std::string& p : problems) ROS_FATAL("team_manager: %s", p.c_str());
    return 1;
  }

  // Two threads per core, not nodelet's one: in lockstep the clock waits for the slowest node,
  // and with one thread per core a long callback (a scan match, a strategy decision) holds a
  // thread while the operators' short ones queue behind it. Hospital demo, 2 cores, two runs
  // each: 4 threads 8.8x and 10.1x real time (13-14 % of the cores idle), 2 threads 7.8x and
  // 8.1x (17-18 % idle).
  int threads = 0;
  pnh.param("num_worker_threads", threads, 0);
  if (threads < 0) {
    ROS_FATAL("team_manager: ~num_worker_threads must be >= 0 (0 = two per core)");
    return 1;
  }
  if (threads == 0)
    pnh.setParam("num_worker_threads", 2 * static_cast<int>(std::max(1u, std::thread::hardware_concurrency())));
  nodelet::Loader loader(pnh);
  for (int id = first_robot; id < first_robot + robots; ++id)
    for (const std::string& node : nodes) {
      const std::string name = "/robot_" + std::to_string(id) + "/" + node;
      if (!loader.load(name, NodeletType(node), nodelet::M_string(), nodelet::V_string())) {
        ROS_FATAL("team_manager: %s (%s) did not start: ending the team", name.c_str(),
                  NodeletType(node).c_str());
        return 1;
      }
    }
  ROS_INFO("team_manager: robots %d..%d, %zu nodes each, running", first_robot,
           first_robot + robots - 1, nodes.size());
  ros::spin();
  return 0;
}
