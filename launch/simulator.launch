<!-- The MRPT-based multi-robot simulator alone (one process for the whole team).
     world:  a name of worlds/ (hospital, moon, parking) or a path to a world YAML / map_server YAML
     robots: how many robots (the first N start poses; 0 = all of the world's)
     starts: "x y yaw; x y yaw; ..." in world, overriding the world's start poses (required for a
             bare map_server YAML)
     speed:  real-time factor (1 = real time); with lockstep a cap (0 = as fast as the nodes keep up)
     lockstep: the clock waits for the robot nodes' progress on /sim/progress (default: speed 0);
             sets /sim/lockstep, which makes the operators, mappers and navigators report it
     lockstep_participants: with lockstep, the clock holds at 0 until this many nodes joined
             (0 = does not wait)
     seed:   the run's seed (-1 = the world's) -->
<launch>
  <arg name="world" default="hospital"/>
  <arg name="robots" default="0"/>
  <arg name="starts" default=""/>
  <arg name="speed" default="1"/>
  <arg name="lockstep" default="$(eval float(arg('speed')) == 0)"/>
  <arg name="lockstep_participants" default="0"/>
  <arg name="seed" default="-1"/>
  <arg name="start_paused" default="false"/>
  <arg name="output" default="screen"/>

  <param name="/use_sim_time" value="true"/>
  <param name="/sim/lockstep" value="$(arg lockstep)"/>
  <node pkg="coop_explore" type="simulator" name="simulator" output="$(arg output)" required="true">
    <rosparam command="load" file="$(find coop_explore)/config/simulator.yaml"/>
    <param name="worlds_dir" value="$(find coop_explore)/worlds"/>
    <param name="world" value="$(arg world)"/>
    <param name="robots" value="$(arg robots)"/>
    <param name="starts" value="$(arg starts)"/>
    <param name="speed" value="$(arg speed)"/>
    <param name="lockstep" value="$(arg lockstep)"/>
    <param name="lockstep_participants" value="$(arg lockstep_participants)"/>
    <param name="seed" value="$(arg seed)"/>
    <param name="start_paused" value="$(arg start_paused)"/>
  </node>
</launch>
