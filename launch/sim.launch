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
  <arg name="video" default="$(env HOME)/.ros/diff_drive_nav.mp4"
       doc="video file written when record:=true"/>
  <arg name="teleop" default="false"
       doc="start cmd_mux: teleop/cmd_vel overrides the controller, whose output moves to controller/cmd_vel"/>
  <arg name="teleop_keyboard" default="false"
       doc="with teleop: also run teleop_keyboard in roslaunch's terminal (else: rosrun diff_drive_nav teleop_keyboard in another terminal)"/>
  <arg name="params_overlay" default=""
       doc="YAML file loaded after every default, to override any node's parameters"/>
  <arg name="map_publisher" default="true"
       doc="start map_publisher (false: whoever launches publishes /map, e.g. a test)"/>
  <arg name="bag" default="false" doc="record the navigation topics with rosbag (launch/bag.launch)"/>
  <arg name="bag_file" default="" doc="with bag: the bag file (default: ~/.ros/diff_drive_nav_DATE.bag)"/>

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

  <!-- autonomy: a goal on /move_base_simple/goal (rviz "2D Nav Goal") -> prm_planner (/plan
       from the robot's pose) -> trajectory_generator (/trajectory) -> controller (/cmd_vel). -->
  <group if="$(arg autonomy)">
    <node pkg="diff_drive_nav" type="prm_planner" name="prm_planner" output="screen">
      <rosparam command="load" file="$(find diff_drive_nav)/config/prm_planner.yaml"/>
    </node>
    <node pkg="diff_drive_nav" type="trajectory_generator" name="trajectory_generator"
          output="screen">
      <rosparam command="load" file="$(find diff_drive_nav)/config/trajectory_generator.yaml"/>
    </node>
    <node pkg="diff_drive_nav" type="controller" name="controller" output="screen">
      <rosparam command="load" file="$(find diff_drive_nav)/config/controller.yaml"/>
      <param name="mode" value="$(arg controller_mode)"/>
      <remap if="$(arg teleop)" from="cmd_vel" to="controller/cmd_vel"/>
    </node>
  </group>

  <!-- teleop: a person drives through teleop/cmd_vel; cmd_mux gives it priority over the
       controller and hands back after ~teleop_timeout of silence. -->
  <group if="$(arg teleop)">
    <node pkg="diff_drive_nav" type="cmd_mux" name="cmd_mux" output="screen">
      <rosparam command="load" file="$(find diff_drive_nav)/config/cmd_mux.yaml"/>
    </node>
    <node if="$(arg teleop_keyboard)" pkg="diff_drive_nav" type="teleop_keyboard"
          name="teleop_keyboard" output="screen">
      <rosparam command="load" file="$(find diff_drive_nav)/config/teleop_keyboard.yaml"/>
    </node>
  </group>

  <include if="$(arg rviz)" file="$(find diff_drive_nav)/launch/rviz.launch"/>
  <!-- bag:=true: the navigation topics and the simulator's truth to a bag (scripts/replay). -->
  <include if="$(arg bag)" file="$(find diff_drive_nav)/launch/bag.launch">
    <arg name="bag_file" value="$(arg bag_file)"/>
    <arg name="cmd_vel_topic" value="$(eval 'controller/cmd_vel /cmd_vel' if teleop else 'cmd_vel')"/>
    <arg name="extra_topics" value="/simulator/ground_truth /simulator/collision /simulator/trail
         /simulator/obstacles"/>
  </include>
  <!-- record:=true records the display rviz is on ($DISPLAY) with ffmpeg until shutdown. -->
  <node if="$(arg record)" pkg="diff_drive_nav" type="record_display" name="record_display"
        args="$(arg video)" output="screen"/>

  <!-- Last, so that it wins: an overlay YAML of parameters in their node namespaces, e.g.
       "controller: {k1: 3.0}" or "max_linear_speed: 0.3". -->
  <rosparam if="$(eval params_overlay != '')" command="load" file="$(arg params_overlay)"/>
</launch>
