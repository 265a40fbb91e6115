# mapper: multi-robot pose-graph SLAM. Core library ROS-free; mapper_node is the ROS adapter.
coop_add_library(coop_mapper
  SOURCES src/mapper/keyframe.cpp src/mapper/scan_matcher.cpp src/mapper/pose_graph.cpp
          src/mapper/grid_builder.cpp src/mapper/mapper.cpp src/mapper/mapper_options_io.cpp
  LIBS coop_common Eigen3::Eigen Ceres::ceres opencv_core opencv_imgproc yaml-cpp)

coop_add_unit_test(test_mapper
  SOURCES test/unit/mapper/keyframe_policy_test.cpp test/unit/mapper/scan_matcher_test.cpp
          test/unit/mapper/pose_graph_test.cpp test/unit/mapper/grid_builder_test.cpp
          test/unit/mapper/mapper_test.cpp test/unit/mapper/config_test.cpp
  LIBS coop_mapper)

if(EXISTS ${PROJECT_SOURCE_DIR}/src/mapper/mapper_node.cpp)
  coop_add_node(mapper FACTORY CreateMapperNode
    SOURCES src/mapper/mapper_node.cpp src/mapper/conversions.cpp
    LIBS coop_mapper)
endif()

if(EXISTS ${PROJECT_SOURCE_DIR}/test/integration/mapper_two_robots.test)
  coop_add_rostest(test/integration/mapper_two_robots.test DEPENDENCIES mapper)
endif()

if(TARGET coop_sim AND EXISTS ${PROJECT_SOURCE_DIR}/test/bench/mapper_bench.cpp)
  coop_add_bench(mapper SOURCES test/bench/mapper_bench.cpp LIBS coop_mapper coop_sim opencv_imgcodecs)
endif()
