<launch>
  <!-- The navigation stack alone, for a base that has its own driver (CONTRACT.md): map,
       localisation, planner, trajectory generator, controller. No simulator, no motor_driver,
       no robot description: the base publishes its odometry (odom -> base_frame on tf, and
       odom_topic), its laser scan and its model, and takes cmd_vel_topic. -->
  <arg name="map" default="$(find diff_drive_nav)/maps/default.yaml"
       doc="map_server YAML of the map (with localization:=mapping the node builds /map instead)"/>
  <arg name="localization" default="external"
       doc="external: map -> odom comes from elsewhere (a localisation of the base's own, a
            motion-capture system, a simulator); localize | mapping: the scan-matching node
            `localizer` (launch/localization.launch, docs/localization.md)"/>
  <arg name="cmd_vel_topic" default="cmd_vel" doc="where the base takes its velocity commands"/>
  <arg name="odom_topic" default="odom"
       doc="the base's odometry topic (the localisation and bag:=true use it; the stack itself
            follows tf odom -> base_frame)"/>
  <arg name="scan_topic" default="scan" doc="the base's laser scan (obstacle stop, localisation)"/>
  <arg name="base_frame" default="base_link" doc="the base's frame: base_link or base_footprint"/>
  <arg name="odom_frame" default="odom" doc="the base's odometry frame"/>
  <arg name="x" default="0.0" doc="initial x in the map frame for the localisation [m]"/>
  <arg name="y" default="0.0" doc="initial y [m]"/>
  <arg name="theta" default="0.0" doc="initial heading [rad]"/>
  <arg name="controller_mode" default="tracking" doc="tracking | point_to_point | lyapunov"/>
  <arg name="rviz" default="false" doc="start rviz with the package's view"/>
  <arg name="params_overlay" default=""
       doc="YAML file loaded after every default, to override any node's parameters"/>
  <arg name="bag" default="false" doc="record the navigation topics with rosbag (launch/bag.launch)"/>
  <arg name="bag_file" default="" doc="with bag: the bag file (default: ~/.ros/diff_drive_nav_DATE.bag)"/>
  <arg name="respawn" default="true"
       doc="restart a navigation or map node that dies, 1 s later (not the localizer)"/>

  <rosparam command="load" file="$(find diff_drive_nav)/config/robot.yaml"/>

  <node unless="$(eval localization == 'mapping')" pkg="diff_drive_nav" type="map_publisher"
        name="map_publisher" respawn="$(arg respawn)" respawn_delay="1.0">
    <rosparam command="load" file="$(find diff_drive_nav)/config/map_publisher.yaml"/>
    <param name="map_file" value="$(arg map)"/>
  </node>

  <!-- Localisation (map -> odom). external: nothing to start. localize, mapping: the
       scan-matching node (launch/localization.launch). -->
  <include unless="$(eval localization == 'external')"
           file="$(find diff_drive_nav)/launch/localization.launch">
    <arg name="mode" value="$(arg localization)"/>
    <arg name="x" value="$(arg x)"/>
    <arg name="y" value="$(arg y)"/>
    <arg name="theta" value="$(arg theta)"/>
    <arg name="scan_topic" value="$(arg scan_topic)"/>
    <arg name="odom_topic" value="$(arg odom_topic)"/>
    <arg name="base_frame" value="$(arg base_frame)"/>
    <arg name="odom_frame" value="$(arg odom_frame)"/>
  </include>

  <node pkg="diff_drive_nav" type="prm_planner" name="prm_planner" output="screen" respawn="$(arg respawn)" respawn_delay="1.0">
    <rosparam command="load" file="$(find diff_drive_nav)/config/prm_planner.yaml"/>
    <!-- mapping: the map grows; unknown cells are admissible (optimistic), else
         the edge of what the laser has seen reads as a wall. -->
    <param if="$(eval localization == 'mapping')" name="allow_unknown" value="true"/>
    <param name="robot_frame" value="$(arg base_frame)"/>
    <!-- /move_base_simple/goal is the move_base server's (as in sim.launch). -->
    <remap from="move_base_simple/goal" to="prm_planner/goal"/>
  </node>
  <!-- The move_base-compatible action server (docs/move_base.md). -->
  <node pkg="diff_drive_nav" type="move_base" name="move_base" output="screen" respawn="$(arg respawn)" respawn_delay="1.0">
    <rosparam command="load" file="$(find diff_drive_nav)/config/move_base.yaml"/>
    <param name="robot_frame" value="$(arg base_frame)"/>
  </node>
  <node pkg="diff_drive_nav" type="trajectory_generator" name="trajectory_generator"
        output="screen" respawn="$(arg respawn)" respawn_delay="1.0">
    <rosparam command="load" file="$(find diff_drive_nav)/config/trajectory_generator.yaml"/>
    <param name="robot_frame" value="$(arg base_frame)"/>
  </node>
  <node pkg="diff_drive_nav" type="controller" name="controller" output="screen" respawn="$(arg respawn)" respawn_delay="1.0">
    <rosparam command="load" file="$(find diff_drive_nav)/config/controller.yaml"/>
    <param name="mode" value="$(arg controller_mode)"/>
    <param name="base_frame" value="$(arg base_frame)"/>
    <param name="odom_frame" value="$(arg odom_frame)"/>
    <remap from="cmd_vel" to="$(arg cmd_vel_topic)"/>
    <remap from="scan" to="$(arg scan_topic)"/>
  </node>

  <include if="$(arg rviz)" file="$(find diff_drive_nav)/launch/rviz.launch"/>
  <include if="$(arg bag)" file="$(find diff_drive_nav)/launch/bag.launch">
    <arg name="bag_file" value="$(arg bag_file)"/>
    <arg name="cmd_vel_topic" value="$(arg cmd_vel_topic)"/>
    <arg name="odom_topic" value="$(arg odom_topic)"/>
    <arg name="scan_topic" value="$(arg scan_topic)"/>
  </include>

  <!-- Last, so that it wins: an overlay YAML of parameters in their node namespaces. -->
  <rosparam if="$(eval params_overlay != '')" command="load" file="$(arg params_overlay)"/>
</launch>
