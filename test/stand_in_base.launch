<launch>
  <!-- A base with its own driver, for navigation.launch's tests: the simulator in ideal mode (it
       integrates cmd_vel and publishes odometry like a foreign driver) under other names:
       cmd_vel on /base/cmd_vel, odometry on /base/odom, the laser on /base/scan, the base frame
       base_footprint, and its map -> odom as the external localisation. Twice the wall clock
       (the .test file sets /use_sim_time). -->
  <node pkg="diff_drive_nav" type="simulator" name="simulator" output="screen">
    <rosparam command="load" file="$(find diff_drive_nav)/config/simulator.yaml"/>
    <param name="mode" value="ideal"/>
    <param name="x" value="1.0"/>
    <param name="y" value="1.0"/>
    <param name="theta" value="0.0"/>
    <param name="real_time_factor" value="2.0"/>
    <param name="base_frame" value="base_footprint"/>
    <!-- The laser at the base frame's origin, its scans in that frame: no tf of its own. -->
    <param name="laser_frame" value="base_footprint"/>
    <param name="laser_x" value="0.0"/>
    <remap from="cmd_vel" to="base/cmd_vel"/>
    <remap from="odom" to="base/odom"/>
    <remap from="scan" to="base/scan"/>
    <remap from="joint_states" to="base/joint_states"/>
    <remap from="wheel_states" to="base/wheel_states"/>
  </node>
</launch>
