cmake_minimum_required(VERSION 3.16)
project(coop_explore)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
add_compile_options(-Wall -Wextra -Wno-unused-parameter)
# Math functions never set errno here: sin, cos and friends become pure, so the compiler hoists
# them out of loops over points (Pose2D * point inside a loop: one sincos per pose, not per point).
# Results are bit-identical; only errno (which nothing reads) is left alone.
add_compile_options(-fno-math-errno)

set(COOP_CATKIN_COMPONENTS
  roscpp rospy std_msgs std_srvs geometry_msgs sensor_msgs nav_msgs visualization_msgs
  actionlib actionlib_msgs move_base_msgs tf2 tf2_ros tf2_msgs tf2_geometry_msgs pluginlib nodelet)
find_package(catkin REQUIRED COMPONENTS ${COOP_CATKIN_COMPONENTS} message_generation)

find_package(Eigen3 REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(Ceres REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(OpenSSL REQUIRED)
find_package(ZLIB REQUIRED)
find_package(mrpt-maps REQUIRED)
find_package(mrpt-slam REQUIRED)

# Interfaces: every file in msg/, srv/, action/ is generated, so a module adds one by adding a file.
file(GLOB COOP_MSG_FILES RELATIVE ${PROJECT_SOURCE_DIR}/msg ${PROJECT_SOURCE_DIR}/msg/*.msg)
file(GLOB COOP_SRV_FILES RELATIVE ${PROJECT_SOURCE_DIR}/srv ${PROJECT_SOURCE_DIR}/srv/*.srv)
file(GLOB COOP_ACTION_FILES RELATIVE ${PROJECT_SOURCE_DIR}/action ${PROJECT_SOURCE_DIR}/action/*.action)
add_message_files(FILES ${COOP_MSG_FILES})
add_service_files(FILES ${COOP_SRV_FILES})
add_action_files(FILES ${COOP_ACTION_FILES})
generate_messages(DEPENDENCIES std_msgs geometry_msgs sensor_msgs nav_msgs actionlib_msgs)

catkin_package(
  INCLUDE_DIRS include
  CATKIN_DEPENDS ${COOP_CATKIN_COMPONENTS} message_runtime)

include_directories(include ${catkin_INCLUDE_DIRS})
include(cmake/coop_explore.cmake)

# Modules build in this order; a subset (-DCOOP_MODULES="common;sim") builds only those.
# (strategies live in src/navigator/strategies/ but build before the navigator that loads them.)
set(COOP_MODULES "common;sim;mapper;strategies;navigator;operator;gateway;evaluator" CACHE STRING
  "Modules of src/ to build")
foreach(module ${COOP_MODULES})
  set(module_file ${PROJECT_SOURCE_DIR}/src/${module}/module.cmake)
  if(module STREQUAL "strategies")
    set(module_file ${PROJECT_SOURCE_DIR}/src/navigator/strategies/module.cmake)
  endif()
  if(EXISTS ${module_file})
    include(${module_file})
  endif()
endforeach()

# Python tools and nodes (shebang #!/usr/bin/python3). Installed, but given no devel-space relay:
# rosrun finds them in scripts/, and a relay would make every name ambiguous.
file(GLOB COOP_PYTHON_TOOLS ${PROJECT_SOURCE_DIR}/scripts/*.py ${PROJECT_SOURCE_DIR}/scripts/experiment)
install(PROGRAMS ${COOP_PYTHON_TOOLS} DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY scripts/coop_eval DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

install(DIRECTORY launch config worlds DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(FILES strategy_plugins.xml nodelet_plugins.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
