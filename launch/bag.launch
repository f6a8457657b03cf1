<launch>
  <!-- rosbag record of the navigation topics: what bag:=true of sim.launch and navigation.launch
       starts. The bag closes when the launch ends (or the recorder node is shut down).
       scripts/replay BAG plays it back into rviz. -->
  <arg name="bag_file" default="" doc="the bag to write; empty: bag_prefix plus the date"/>
  <arg name="bag_prefix" default="$(env HOME)/.ros/diff_drive_nav"
       doc="with an empty bag_file: rosbag record -o (PREFIX_YYYY-MM-DD-HH-MM-SS.bag)"/>
  <arg name="cmd_vel_topic" default="cmd_vel"/>
  <arg name="odom_topic" default="odom"/>
  <arg name="scan_topic" default="scan"/>
  <arg name="extra_topics" default="" doc="more topics to record, space-separated"/>
  <!-- rosbag keeps a relative name as given: the base's topics made absolute. -->
  <arg name="base_topics" value="$(eval ' '.join(t if t.startswith('/') else '/' + t
       for t in (cmd_vel_topic + ' ' + odom_topic + ' ' + scan_topic).split()))"/>
  <!-- tf, the map and what the planner, the trajectory generator and the controller made of it,
       the goals (rviz's and the move_base action's, with its feedback and results), the base's
       commands, odometry, laser and joints. -->
  <arg name="topics" value="/tf /tf_static /map /move_base_simple/goal /move_base/goal
       /move_base/feedback /move_base/result /move_base/status /move_base/current_goal
       /move_base/follow_waypoints/goal /move_base/follow_waypoints/result /plan /trajectory
       /trajectory_generator/path /prm_planner/inflated_map /prm_planner/roadmap /controller/state
       $(arg base_topics) /joint_states $(arg extra_topics)"/>
  <arg name="output" value="$(eval ('-O ' + bag_file) if bag_file else ('-o ' + bag_prefix))"/>
  <node pkg="rosbag" type="record" name="bag_recorder" output="screen"
        args="$(arg output) $(arg topics)"/>
</launch>
