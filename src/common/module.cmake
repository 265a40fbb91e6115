# common: grids, poses, the wavefront primitive, seeded random streams (ROS-free); the node runner
# (include/coop_explore/common/ros/) and the team_manager process.
coop_add_library(coop_common
  SOURCES src/common/beam_directions.cpp src/common/pose2d.cpp src/common/random.cpp
    src/common/wavefront.cpp
  LIBS Eigen3::Eigen)

coop_add_unit_test(test_common
  SOURCES test/unit/common/wavefront_test.cpp test/unit/common/wavefront_reference_test.cpp
    test/unit/common/pose2d_test.cpp test/unit/common/beam_directions_test.cpp
  LIBS coop_common)

coop_add_bench(wavefront SOURCES test/bench/wavefront_bench.cpp LIBS coop_common)

# The robot nodes as nodelets in one process (src/common/ros/team_manager_node.cpp); the nodelets
# themselves are built by each node's module (coop_add_node FACTORY).
coop_add_node(team_manager SOURCES src/common/ros/team_manager_node.cpp)
