<!-- The robot nodes as nodelets (include/coop_explore/common/ros/node_runner.h): the same code and
     parameters as the executables. Load them into a nodelet manager, e.g.
       rosrun nodelet nodelet load coop_explore/Mapper robot_0/manager __name:=mapper __ns:=robot_0
     or run a whole simulated team in one process: team_manager (launch/sim_team.launch
     single_process:=true). -->
<class_libraries>
  <library path="lib/libcoop_explore_operator_node">
    <class name="coop_explore/Operator" type="coop_explore::OperatorNodelet" base_class_type="nodelet::Nodelet">
      <description>Low-level obstacle avoidance between the navigator's cmd and the base's cmd_vel.</description>
    </class>
  </library>
  <library path="lib/libcoop_explore_mapper_node">
    <class name="coop_explore/Mapper" type="coop_explore::MapperNodelet" base_class_type="nodelet::Nodelet">
      <description>Pose-graph SLAM from the robot's own and the team's laser scans.</description>
    </class>
  </library>
  <library path="lib/libcoop_explore_navigator_node">
    <class name="coop_explore/Navigator" type="coop_explore::NavigatorNodelet" base_class_type="nodelet::Nodelet">
      <description>Costmap, planner, path following, move_base and explore actions, the strategies.</description>
    </class>
  </library>
  <library path="lib/libcoop_explore_gateway_node">
    <class name="coop_explore/Gateway" type="coop_explore::GatewayNodelet" base_class_type="nodelet::Nodelet">
      <description>Shares states and keyframes in the team (radio model in simulation).</description>
    </class>
  </library>
</class_libraries>
