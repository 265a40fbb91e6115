<!-- A simulated team: the simulator, per robot robot_i operator, mapper, navigator and gateway
     (launch/robot.launch, generated for robot_0 .. robot_<robots-1> by team_member.launch), the
     evaluator and, on request, rviz.
       roslaunch coop_explore sim_team.launch world:=hospital robots:=3 strategy:=minpos -->
<launch>
  <arg name="world" default="hospital"/>            <!-- name in worlds/ or a YAML path -->
  <arg name="starts" default=""/>                   <!-- "x y yaw; ..." overrides the world's -->
  <arg name="robots" default="5"/>                  <!-- 1 .. 10 (or more) -->
  <arg name="strategy" default="nearest_frontier"/>
  <arg name="seed" default="0"/>                    <!-- drives every random stream of the run -->
  <arg name="speed" default="0"/>                   <!-- sim time / wall time; 0 = as fast as the nodes keep up (lockstep) -->
  <!-- The simulator's clock waits for every operator, mapper and navigator (results do not depend
       on the machine's speed; docs/experiments.md, Speed). Off by default at speed > 0, where the
       nodes must keep up on their own, as on real robots. -->
  <arg name="lockstep" default="$(eval float(arg('speed')) == 0)"/>
  <arg name="explore" default="true"/>              <!-- start exploring at once -->
  <arg name="rviz" default="false"/>
  <!-- The gateways' radio model (off, as in the paper: every message arrives). -->
  <arg name="radio" default="false"/>
  <arg name="radio_range_m" default="0.0"/>         <!-- 0 = unlimited -->
  <arg name="radio_wall_loss" default="0.0"/>       <!-- loss probability per wall crossed -->
  <arg name="radio_packet_loss" default="0.0"/>
  <arg name="radio_latency_s" default="0.0"/>
  <arg name="radio_bandwidth_bytes_per_s" default="0.0"/>  <!-- 0 = unlimited -->
  <!-- Evaluation. -->
  <arg name="evaluate" default="true"/>
  <arg name="eval_output" default=""/>              <!-- run JSON path; "" = /eval/result only -->
  <arg name="time_limit_s" default="3600"/>         <!-- sim time; the run ends as "timeout" -->
  <arg name="run_id" default=""/>
  <!-- The simulator starts paused and the evaluator resumes it once every node is up. -->
  <arg name="start_gate" default="$(arg evaluate)"/>
  <arg name="start_gate_topics" default="[state, map, cmd_vel]"/>  <!-- per robot, must be published first -->
  <arg name="end_on_finish" default="false"/>       <!-- the launch ends when the evaluator has written the result -->
  <arg name="required" default="false"/>            <!-- any node dying ends the launch (batch runs) -->
  <arg name="output" default="log"/>
  <!-- The robots' nodes as nodelets of one team_manager process (in-process messages, /clock and
       /tf once): several times faster than 4 processes per robot. false: one process per node. -->
  <arg name="single_process" default="true"/>
  <!-- team_manager's thread pool; 0 = two per core. -->
  <arg name="worker_threads" default="0"/>
  <arg name="with_simulator" default="true"/>
  <arg name="with_operator" default="true"/>
  <arg name="with_mapper" default="true"/>
  <arg name="with_navigator" default="true"/>
  <arg name="with_gateway" default="true"/>
  <!-- Status of the navigators' action servers only at goal transitions: a periodic one is a
       ros::Timer, which polls every 1 ms of wall time under sim time (launch/robot.launch). -->
  <arg name="actionlib_status_frequency" default="0"/>

  <param name="/use_sim_time" value="true"/>

  <include if="$(arg with_simulator)" file="$(find coop_explore)/launch/simulator.launch">
    <arg name="world" value="$(arg world)"/>
    <arg name="robots" value="$(arg robots)"/>
    <arg name="starts" value="$(arg starts)"/>
    <arg name="speed" value="$(arg speed)"/>
    <arg name="lockstep" value="$(arg lockstep)"/>
    <arg name="seed" value="$(arg seed)"/>
    <arg name="start_paused" value="$(arg start_gate)"/>
    <arg name="output" value="$(arg output)"/>
  </include>

  <include file="$(find coop_explore)/launch/team_member.launch">
    <arg name="robot_id" value="0"/>
    <arg name="robots" value="$(arg robots)"/>
    <arg name="world" value="$(arg world)"/>
    <arg name="starts" value="$(arg starts)"/>
    <arg name="strategy" value="$(arg strategy)"/>
    <arg name="explore" value="$(arg explore)"/>
    <arg name="seed" value="$(arg seed)"/>
    <arg name="radio" value="$(arg radio)"/>
    <arg name="radio_range_m" value="$(arg radio_range_m)"/>
    <arg name="radio_wall_loss" value="$(arg radio_wall_loss)"/>
    <arg name="radio_packet_loss" value="$(arg radio_packet_loss)"/>
    <arg name="radio_latency_s" value="$(arg radio_latency_s)"/>
    <arg name="radio_bandwidth_bytes_per_s" value="$(arg radio_bandwidth_bytes_per_s)"/>
    <arg name="required" value="$(arg required)"/>
    <arg name="output" value="$(arg output)"/>
    <arg name="with_operator" value="$(arg with_operator)"/>
    <arg name="with_mapper" value="$(arg with_mapper)"/>
    <arg name="with_navigator" value="$(arg with_navigator)"/>
    <arg name="with_gateway" value="$(arg with_gateway)"/>
    <arg name="actionlib_status_frequency" value="$(arg actionlib_status_frequency)"/>
    <arg name="single_process" value="$(arg single_process)"/>
  </include>
  <node if="$(arg single_process)" pkg="coop_explore" type="team_manager" name="team_manager"
        required="$(arg required)" output="$(arg output)">
    <param name="robots" value="$(arg robots)"/>
    <param name="num_worker_threads" value="$(arg worker_threads)"/>
    <!-- The nodes the with_* arguments leave in. -->
    <rosparam param="nodes" subst_value="true">$(eval (['operator'] if str(arg('with_operator')).lower() in ('true', '1') else []) + (['mapper'] if str(arg('with_mapper')).lower() in ('true', '1') else []) + (['navigator'] if str(arg('with_navigator')).lower() in ('true', '1') else []) + (['gateway'] if str(arg('with_gateway')).lower() in ('true', '1') else []))</rosparam>
  </node>

  <node if="$(arg evaluate)" pkg="coop_explore" type="evaluator.py" name="evaluator"
        required="$(arg end_on_finish)" output="$(arg output)">
    <rosparam file="$(find coop_explore)/config/evaluator.yaml" command="load"/>
    <param name="robots" value="$(arg robots)"/>
    <param name="output" value="$(arg eval_output)"/>
    <param name="time_limit_s" value="$(arg time_limit_s)"/>
    <param name="shutdown_on_finish" value="$(arg end_on_finish)"/>
    <param name="start_gate" value="$(arg start_gate)"/>
    <rosparam param="start_gate_topics" subst_value="true">$(arg start_gate_topics)</rosparam>
    <rosparam subst_value="true" param="run_info">
      {world: "$(arg world)", strategy: "$(arg strategy)", robots: $(arg robots), seed: $(arg seed),
       speed: $(arg speed), lockstep: $(arg lockstep), radio: $(arg radio), run_id: "$(arg run_id)"}
    </rosparam>
  </node>

  <group if="$(arg rviz)">
    <node pkg="coop_explore" type="world_map_tf.py" name="world_map_tf"/>
    <node pkg="rviz" type="rviz" name="rviz" args="-d $(find coop_explore)/config/team.rviz"/>
  </group>
</launch>
