<launch>
  <!-- The "workstation" machine of test/two_machines.sh: navigation.launch (map, planner,
       trajectory generator, controller), and the simulator standing in for the physical world
       around the robot: in mode wheels it moves the robot by the true wheel angles of the fake
       motor board (on the robot, across the link) and publishes the true pose (~ground_truth,
       map -> odom against the driver's /odom), /scan and collisions. -->
  <arg name="map" default="$(find diff_drive_nav)/maps/default.yaml"/>
  <arg name="x" default="1.0"/>
  <arg name="y" default="1.0"/>
  <arg name="theta" default="0.0"/>
  <!-- What a workstation runs for the robot: the navigation stack (localisation external: the
       simulator below publishes map -> odom). -->
  <include file="$(find diff_drive_nav)/launch/navigation.launch">
    <arg name="map" value="$(arg map)"/>
    <arg name="localization" value="external"/>
  </include>
  <node pkg="diff_drive_nav" type="simulator" name="simulator" output="screen">
    <rosparam command="load" file="$(find diff_drive_nav)/config/simulator.yaml"/>
    <param name="mode" value="wheels"/>
    <param name="x" value="$(arg x)"/>
    <param name="y" value="$(arg y)"/>
    <param name="theta" value="$(arg theta)"/>
    <remap from="true_wheel_states" to="fake_motor_board/wheels"/>
  </node>
</launch>
