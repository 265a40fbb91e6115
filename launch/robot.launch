<!-- One robot's nodes in namespace robot_<robot_id>: operator, mapper, navigator, gateway, each
     loading config/<module>.yaml and given robot_id; mapper, navigator and gateway also get the
     whole team's start poses (the same string the simulator uses: the first `robots` poses of
     `world`, or `starts`). On hardware
     leave `world` empty and give `starts`. -->
<launch>
  <arg name="robot_id"/>
  <arg name="robots"/>                              <!-- team size -->
  <arg name="world" default=""/>                    <!-- name or path; "" = use starts -->
  <arg name="starts" default=""/>                   <!-- "x y yaw; ..." overrides the world's -->
  <arg name="strategy" default="nearest_frontier"/>
  <arg name="explore" default="true"/>              <!-- start exploring at once -->
  <arg name="seed" default="0"/>
  <arg name="radio" default="false"/>               <!-- the gateway's radio model on/off -->
  <arg name="radio_range_m" default="0.0"/>
  <arg name="radio_wall_loss" default="0.0"/>
  <arg name="radio_packet_loss" default="0.0"/>
  <arg name="radio_latency_s" default="0.0"/>
  <arg name="radio_bandwidth_bytes_per_s" default="0.0"/>
  <arg name="required" default="false"/>            <!-- a dying node ends the launch -->
  <arg name="output" default="log"/>
  <!-- true: only the parameters; the nodes run as nodelets of one team_manager (sim_team.launch). -->
  <arg name="single_process" default="false"/>
  <!-- Gates, for tests and partial systems. -->
  <arg name="with_operator" default="true"/>
  <arg name="with_mapper" default="true"/>
  <arg name="with_navigator" default="true"/>
  <arg name="with_gateway" default="true"/>
  <!-- The navigator's action servers publish their status this often [Hz] (actionlib's default 5),
       and at every goal transition. 0 (sim_team.launch): only at transitions, and no ros::Timer,
       which under sim time polls every 1 ms of wall time. -->
  <arg name="actionlib_status_frequency" default="5.0"/>

  <arg name="starts_cmd" value="$(find coop_explore)/scripts/world_starts.py --world '$(arg world)' --robots $(arg robots) --starts '$(arg starts)'"/>

  <!-- Each node's parameters are set in its namespace (robot_<id>/<node>), so that the node reads
       the same ones whether it runs as its own process (below) or as a nodelet of team_manager
       (single_process:=true, launch/sim_team.launch), which then starts no process here. -->
  <arg name="as_process" value="$(eval str(arg('single_process')).lower() not in ('true', '1'))"/>
  <group ns="robot_$(arg robot_id)">
    <param name="actionlib_status_frequency" value="$(arg actionlib_status_frequency)"/>
    <group if="$(arg with_operator)" ns="operator">
      <rosparam file="$(find coop_explore)/config/operator.yaml" command="load"/>
      <!-- The operator refuses parameters it does not read, and it needs no start poses. -->
      <param name="robot_id" value="$(arg robot_id)"/>
    </group>
    <group if="$(arg with_mapper)" ns="mapper">
      <rosparam file="$(find coop_explore)/config/mapper.yaml" command="load"/>
      <param name="robot_id" value="$(arg robot_id)"/>
      <param name="starts" command="$(arg starts_cmd)"/>
    </group>
    <group if="$(arg with_navigator)" ns="navigator">
      <rosparam file="$(find coop_explore)/config/navigator.yaml" command="load"/>
      <rosparam file="$(find coop_explore)/config/exploration.yaml" command="load"/>
      <param name="robot_id" value="$(arg robot_id)"/>
      <param name="starts" command="$(arg starts_cmd)"/>
      <param name="strategy" value="$(arg strategy)"/>
      <param name="explore_on_start" value="$(arg explore)"/>
    </group>
    <group if="$(arg with_gateway)" ns="gateway">
      <rosparam file="$(find coop_explore)/config/gateway.yaml" command="load"/>
      <param name="robot_id" value="$(arg robot_id)"/>
      <param name="starts" command="$(arg starts_cmd)"/>
      <param name="seed" value="$(arg seed)"/>
      <param name="radio/enabled" value="$(arg radio)"/>
      <param name="radio/range_m" value="$(arg radio_range_m)"/>
      <param name="radio/wall_loss" value="$(arg radio_wall_loss)"/>
      <param name="radio/packet_loss" value="$(arg radio_packet_loss)"/>
      <param name="radio/latency_s" value="$(arg radio_latency_s)"/>
      <param name="radio/bandwidth_bytes_per_s" value="$(arg radio_bandwidth_bytes_per_s)"/>
    </group>
    <group if="$(arg as_process)">
      <node if="$(arg with_operator)" pkg="coop_explore" type="operator" name="operator"
            required="$(arg required)" output="$(arg output)"/>
      <node if="$(arg with_mapper)" pkg="coop_explore" type="mapper" name="mapper"
            required="$(arg required)" output="$(arg output)"/>
      <node if="$(arg with_navigator)" pkg="coop_explore" type="navigator" name="navigator"
            required="$(arg required)" output="$(arg output)"/>
      <node if="$(arg with_gateway)" pkg="coop_explore" type="gateway" name="gateway"
            required="$(arg required)" output="$(arg output)"/>
    </group>
  </group>
</launch>
