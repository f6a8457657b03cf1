<launch>
  <!-- Everything in simulation (CONTRACT.md): map_publisher, simulator, motor_driver (sim
       backend), robot_state_publisher, and with autonomy:=true the navigation stack. With
       autonomy:=false a person or a test drives the robot through /cmd_vel. -->
  <arg name="map" default="$(find diff_drive_nav)/maps/default.yaml"
       doc="map_server YAML of the map (default: the package's embedded map)"/>
  <arg name="rviz" default="false" doc="start rviz with the package's view"/>
  <arg name="record" default="false" doc="record the rviz view to a video (scripts/demo)"/>
  <arg name="x" default="1.0" doc="initial x in the map frame [m]"/>
  <arg name="y" default="1.0" doc="initial y in the map frame [m]"/>
  <arg name="theta" default="0.0" doc="initial heading [rad]"/>
  <arg name="controller_mode" default="tracking" doc="tracking | point_to_point | lyapunov"/>
  <arg name="autonomy" default="true"
       doc="false: only map_publisher, simulator, motor_driver and robot_state_publisher"/>
  <arg name="use_sim_time" default="false" doc="the simulator publishes /clock"/>
  <arg name="real_time_factor" default="1.0"
       doc="simulated seconds per wall second (with use_sim_time)"/>
  <arg name="sim_mode" default="motors"
       doc="motors: driver + DC motor models; ideal: the simulator integrates /cmd_vel (no driver)"/>
  <arg name="map_publisher" default="true"
       doc="start map_publisher (false: whoever launches publishes /map, e.g. a test)"/>

  <param name="/use_sim_time" value="$(arg use_sim_time)"/>
  <rosparam command="load" file="$(find diff_drive_nav)/config/robot.yaml"/>

  <node if="$(arg map_publisher)" pkg="diff_drive_nav" type="map_publisher" name="map_publisher">
    <rosparam command="load" file="$(find diff_drive_nav)/config/map_publisher.yaml"/>
    <param name="map_file" value="$(arg map)"/>
  </node>

  <node pkg="diff_drive_nav" type="simulator" name="simulator" output="screen">
    <rosparam command="load" file="$(find diff_drive_nav)/config/simulator.yaml"/>
    <param name="mode" value="$(arg sim_mode)"/>
    <param name="x" value="$(arg x)"/>
    <param name="y" value="$(arg y)"/>
    <param name="theta" value="$(arg theta)"/>
    <param name="real_time_factor" value="$(arg real_time_factor)"/>
  </node>

  <node if="$(eval sim_mode == 'motors')" pkg="diff_drive_nav" type="motor_driver"
        name="motor_driver" output="screen">
    <rosparam command="load" file="$(find diff_drive_nav)/config/motor_driver.yaml"/>
    <param name="backend" value="sim"/>
  </node>

  <include file="$(find diff_drive_nav)/launch/description.launch"/>

  <!-- autonomy: prm_planner, trajectory_generator and controller (mode $(arg controller_mode))
       go here, each inside <group if="$(arg autonomy)">. -->
  <group if="$(arg autonomy)">
  </group>

  <include if="$(arg rviz)" file="$(find diff_drive_nav)/launch/rviz.launch"/>
</launch>
