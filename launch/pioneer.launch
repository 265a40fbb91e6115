<!-- One real Pioneer (3-AT / 3-DX) of a team: its own roscore runs this. The robot's operator,
     mapper, navigator and gateway (launch/robot.launch, namespace robot_<robot_id>), the wifi_relay
     that carries /team/* to the other robots over UDP, the base driver and the laser driver with
     their topics remapped to the contract (odom, cmd_vel, base_scan). See docs/pioneer.md.

       roslaunch coop_explore pioneer.launch robot_id:=1 robots:=3 \
         starts:="0 0 0; 1 0 0; 2 0 0" strategy:=minpos base:=rosaria laser:=urg_node \
         peers:="0@192.168.1.10:11911, 2@192.168.1.12:11911" key_file:=/etc/coop_explore/team.key

     base:=sim stands in the simulator for the drivers (test the launch without hardware). -->
<launch>
  <arg name="robot_id"/>
  <arg name="robots"/>                                   <!-- team size -->
  <arg name="starts"/>                                   <!-- the team's start poses in map, "x y yaw; ..." -->
  <arg name="strategy" default="nearest_frontier"/>
  <arg name="explore" default="false"/>                  <!-- true: start exploring at once -->
  <arg name="seed" default="0"/>
  <!-- Base driver: rosaria (RosAria, ARIA library) | p2os (p2os_driver) | sim | none -->
  <arg name="base" default="rosaria"/>
  <arg name="base_port" default="/dev/ttyUSB0"/>         <!-- serial port of the Pioneer controller -->
  <!-- Laser driver: urg_node (Hokuyo) | sick_tim | lms1xx | none; and the topic it publishes. -->
  <arg name="laser" default="urg_node"/>
  <arg name="laser_topic" default="scan"/>
  <arg name="laser_port" default="/dev/ttyACM0"/>        <!-- urg_node serial port -->
  <arg name="laser_ip" default="192.168.0.1"/>           <!-- sick_tim / lms1xx address -->
  <arg name="laser_pose" default="0.16 0 0.3 0 0 0"/>    <!-- base_link -> laser: x y z yaw pitch roll -->
  <!-- Team channel over WiFi. -->
  <arg name="peers"/>                                    <!-- "id@host:port, ..." of the other robots -->
  <arg name="key_file" default=""/>                      <!-- team key (openssl rand -hex 32 > team.key) -->
  <arg name="allow_open" default="false"/>               <!-- run the relay unauthenticated -->
  <arg name="relay_port" default="11911"/>
  <arg name="relay_bind" default="0.0.0.0"/>
  <arg name="test_loss_rate" default="0.0"/>             <!-- TEST ONLY datagram loss -->
  <!-- base:=sim only: the world the simulator stands in for. -->
  <arg name="world" default="hospital"/>
  <arg name="output" default="screen"/>
  <!-- true: the robot's four nodes as nodelets of one process (team_manager for this robot): their
       scans, maps and commands pass in-process, a lighter load on the robot's computer. -->
  <arg name="single_process" default="false"/>

  <arg name="ns" value="robot_$(arg robot_id)"/>

  <!-- The simulator as the base and laser driver: it publishes robot_i/odom, base_scan, tf and
       takes robot_i/cmd_vel for the whole team (only this robot's nodes run here). -->
  <include if="$(eval base == 'sim')" file="$(find coop_explore)/launch/simulator.launch">
    <arg name="world" value="$(arg world)"/>
    <arg name="robots" value="$(arg robots)"/>
    <arg name="starts" value="$(arg starts)"/>
    <arg name="speed" value="1"/>
    <arg name="seed" value="$(arg seed)"/>
    <arg name="output" value="$(arg output)"/>
  </include>

  <!-- The robot's own nodes (contract topics inside robot_<id>). -->
  <include file="$(find coop_explore)/launch/robot.launch">
    <arg name="robot_id" value="$(arg robot_id)"/>
    <arg name="robots" value="$(arg robots)"/>
    <arg name="world" value=""/>
    <arg name="starts" value="$(arg starts)"/>
    <arg name="strategy" value="$(arg strategy)"/>
    <arg name="explore" value="$(arg explore)"/>
    <arg name="seed" value="$(arg seed)"/>
    <arg name="output" value="$(arg output)"/>
    <arg name="single_process" value="$(arg single_process)"/>
  </include>
  <node if="$(arg single_process)" pkg="coop_explore" type="team_manager" name="$(arg ns)_nodes"
        output="$(arg output)" required="true">
    <param name="first_robot" value="$(arg robot_id)"/>
    <param name="robots" value="1"/>
  </node>

  <group ns="$(arg ns)">
    <!-- RosAria: odometry on ~pose, velocity on ~cmd_vel; frames set to the contract's. -->
    <node if="$(eval base == 'rosaria')" pkg="rosaria" type="RosAria" name="rosaria"
          output="$(arg output)" required="true">
      <param name="port" value="$(arg base_port)"/>
      <param name="odom_frame" value="$(arg ns)/odom"/>
      <param name="base_link_frame" value="$(arg ns)/base_link"/>
      <param name="bumpers_frame" value="$(arg ns)/bumpers"/>
      <param name="sonar_frame" value="$(arg ns)/sonar"/>
      <remap from="rosaria/pose" to="odom"/>
      <remap from="rosaria/cmd_vel" to="cmd_vel"/>
    </node>
    <!-- p2os_driver: odometry on pose, velocity on cmd_vel; the motors start disabled and are
         enabled by a latched cmd_motor_state = 1. -->
    <group if="$(eval base == 'p2os')">
      <node pkg="p2os_driver" type="p2os_driver" name="p2os" output="$(arg output)" required="true">
        <param name="port" value="$(arg base_port)"/>
        <param name="odom_frame_id" value="$(arg ns)/odom"/>
        <param name="base_link_frame_id" value="$(arg ns)/base_link"/>
        <remap from="pose" to="odom"/>
      </node>
      <node pkg="rostopic" type="rostopic" name="enable_motors"
            args="pub -l cmd_motor_state p2os_msgs/MotorState 1"/>
    </group>

    <!-- Laser drivers, publishing on laser_topic, remapped to base_scan, frame robot_i/laser. -->
    <node if="$(eval laser == 'urg_node')" pkg="urg_node" type="urg_node" name="laser"
          output="$(arg output)" required="true">
      <param name="serial_port" value="$(arg laser_port)"/>
      <param name="frame_id" value="$(arg ns)/laser"/>
      <remap from="$(arg laser_topic)" to="base_scan"/>
    </node>
    <node if="$(eval laser == 'sick_tim')" pkg="sick_tim" type="sick_tim551_2050001" name="laser"
          output="$(arg output)" required="true">
      <param name="hostname" value="$(arg laser_ip)"/>
      <param name="frame_id" value="$(arg ns)/laser"/>
      <remap from="$(arg laser_topic)" to="base_scan"/>
    </node>
    <node if="$(eval laser == 'lms1xx')" pkg="lms1xx" type="LMS1xx_node" name="laser"
          output="$(arg output)" required="true">
      <param name="host" value="$(arg laser_ip)"/>
      <param name="frame_id" value="$(arg ns)/laser"/>
      <remap from="$(arg laser_topic)" to="base_scan"/>
    </node>
    <node if="$(eval base != 'sim' and laser != 'none')" pkg="tf2_ros"
          type="static_transform_publisher" name="laser_mount"
          args="$(arg laser_pose) $(arg ns)/base_link $(arg ns)/laser"/>
  </group>

  <!-- The team channel between this robot's master and the others'. -->
  <node pkg="coop_explore" type="wifi_relay" name="wifi_relay" output="$(arg output)" required="true">
    <rosparam file="$(find coop_explore)/config/wifi_relay.yaml" command="load"/>
    <param name="robot_id" value="$(arg robot_id)"/>
    <param name="team_size" value="$(arg robots)"/>
    <param name="peers" value="$(arg peers)"/>
    <param name="key_file" value="$(arg key_file)"/>
    <param name="allow_open" value="$(arg allow_open)"/>
    <param name="port" value="$(arg relay_port)"/>
    <param name="bind_address" value="$(arg relay_bind)"/>
    <param name="test_loss_rate" value="$(arg test_loss_rate)"/>
  </node>
</launch>
