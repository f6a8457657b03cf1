<launch>
  <!-- The "workstation" machine of test/two_machines.sh: map, planner, trajectory generator,
       controller, and the simulator standing in for the physical world around the robot: in
       mode wheels it moves the robot by the true wheel angles of the fake motor board (on the
       robot, across the link) and publishes the true pose (~ground_truth, map -> odom against
       the driver's /odom), /scan and collisions. -->
  <arg name="map" default="$(find diff_drive_nav)/maps/default.yaml"/>
  <arg name="x" default="1.0"/>
  <arg name="y" default="1.0"/>
  <arg name="theta" default="0.0"/>
  <rosparam command="load" file="$(find diff_drive_nav)/config/robot.yaml"/>

  <node pkg="diff_drive_nav" type="map_publisher" name="map_publisher">
    <rosparam command="load" file="$(find diff_drive_nav)/config/map_publisher.yaml"/>
    <param name="map_file" value="$(arg map)"/>
  </node>
  <node pkg="diff_drive_nav" type="simulator" name="simulator" output="screen">
    <rosparam command="load" file="$(find diff_drive_nav)/config/simulator.yaml"/>
    <param name="mode" value="wheels"/>
    <param name="x" value="$(arg x)"/>
    <param name="y" value="$(arg y)"/>
    <param name="theta" value="$(arg theta)"/>
    <remap from="true_wheel_states" to="fake_motor_board/wheels"/>
  </node>
  <node pkg="diff_drive_nav" type="prm_planner" name="prm_planner" output="screen">
    <rosparam command="load" file="$(find diff_drive_nav)/config/prm_planner.yaml"/>
  </node>
  <node pkg="diff_drive_nav" type="trajectory_generator" name="trajectory_generator"
        output="screen">
    <rosparam command="load" file="$(find diff_drive_nav)/config/trajectory_generator.yaml"/>
  </node>
  <node pkg="diff_drive_nav" type="controller" name="controller" output="screen">
    <rosparam command="load" file="$(find diff_drive_nav)/config/controller.yaml"/>
  </node>
</launch>
