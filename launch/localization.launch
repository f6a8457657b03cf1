<launch>
  <!-- The scan-matching node (docs/localization.md): localises on /map (mode localize) or
       builds /map from the scans (mode mapping), and publishes map -> odom. Included by
       sim.launch and navigation.launch; on its own for a robot that brings everything else. -->
  <arg name="mode" default="localize" doc="localize: on the known /map; mapping: builds /map"/>
  <arg name="x" default="0.0" doc="initial x in the map frame [m]"/>
  <arg name="y" default="0.0" doc="initial y [m]"/>
  <arg name="theta" default="0.0" doc="initial heading [rad]"/>
  <arg name="scan_topic" default="scan" doc="the laser scan to match"/>
  <arg name="odom_topic" default="odom"
       doc="the base's odometry topic (unused by the node, which follows tf odom -> base_frame; kept so every launch file passes the same arguments)"/>
  <arg name="base_frame" default="base_link" doc="the base's frame"/>
  <arg name="odom_frame" default="odom" doc="the odometry frame"/>

  <node pkg="diff_drive_nav" type="localizer" name="localizer" output="screen">
    <rosparam command="load" file="$(find diff_drive_nav)/config/localizer.yaml"/>
    <param name="mode" value="$(arg mode)"/>
    <param name="x" value="$(arg x)"/>
    <param name="y" value="$(arg y)"/>
    <param name="theta" value="$(arg theta)"/>
    <param name="scan_topic" value="$(arg scan_topic)"/>
    <param name="base_frame" value="$(arg base_frame)"/>
    <param name="odom_frame" value="$(arg odom_frame)"/>
  </node>
</launch>
