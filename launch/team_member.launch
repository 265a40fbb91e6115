<!-- Robots robot_id .. robots-1: robot.launch for robot_id, then itself for robot_id + 1
     (roslaunch has no loops). Every argument is passed through unchanged. -->
<launch>
  <arg name="robot_id" default="0"/>
  <arg name="robots"/>
  <arg name="world"/>
  <arg name="starts"/>
  <arg name="strategy"/>
  <arg name="explore"/>
  <arg name="seed"/>
  <arg name="radio"/>
  <arg name="radio_range_m"/>
  <arg name="radio_wall_loss"/>
  <arg name="radio_packet_loss"/>
  <arg name="radio_latency_s"/>
  <arg name="radio_bandwidth_bytes_per_s"/>
  <arg name="required"/>
  <arg name="output"/>
  <arg name="with_operator"/>
  <arg name="with_mapper"/>
  <arg name="with_navigator"/>
  <arg name="with_gateway"/>
  <arg name="single_process" default="false"/>
  <arg name="actionlib_status_frequency" default="5.0"/>

  <include file="$(find coop_explore)/launch/robot.launch" pass_all_args="true"/>

  <include if="$(eval int(arg('robot_id')) + 1 &lt; int(arg('robots')))"
           file="$(find coop_explore)/launch/team_member.launch" pass_all_args="true">
    <arg name="robot_id" value="$(eval int(arg('robot_id')) + 1)"/>
  </include>
</launch>
