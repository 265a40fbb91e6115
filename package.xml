<?xml version="1.0"?>
<package format="3">
  <name>coop_explore</name>
  <version>0.1.0</version>
  <description>
    Cooperative multi-robot exploration for Pioneer robots with a horizontal laser: operator,
    pose-graph SLAM mapper, navigator with six exploration strategies, team gateway and WiFi relay,
    an MRPT-based multi-robot simulator and an experiment runner reproducing Kasperski et al. 2013.
  </description>
  <maintainer email="dev@coop-explore.invalid">coop_explore developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>

  <depend>roscpp</depend>
  <depend>rospy</depend>
  <depend>std_msgs</depend>
  <depend>std_srvs</depend>
  <depend>geometry_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>visualization_msgs</depend>
  <depend>actionlib</depend>
  <depend>actionlib_msgs</depend>
  <depend>move_base_msgs</depend>
  <depend>tf2</depend>
  <depend>tf2_ros</depend>
  <depend>tf2_msgs</depend>
  <depend>tf2_geometry_msgs</depend>
  <depend>pluginlib</depend>
  <depend>nodelet</depend>
  <depend>eigen</depend>
  <depend>libopencv-dev</depend>
  <depend>libceres-dev</depend>
  <depend>libmrpt-dev</depend>
  <depend>yaml-cpp</depend>
  <depend>libssl-dev</depend>
  <depend>zlib</depend>

  <build_depend>message_generation</build_depend>
  <exec_depend>message_runtime</exec_depend>

  <test_depend>rostest</test_depend>
  <test_depend>gtest</test_depend>

  <export>
    <coop_explore plugin="${prefix}/strategy_plugins.xml"/>
    <nodelet plugin="${prefix}/nodelet_plugins.xml"/>
  </export>
</package>
