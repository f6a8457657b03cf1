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
  <arg name="move_base" default="true"
       doc="with autonomy: the move_base server (actions move_base and move_base/follow_waypoints) takes /move_base_simple/goal; false: prm_planner takes it directly"/>
  <!-- Localisation (docs/localization.md). -->
  <arg name="localization" default="truth"
       doc="truth: the simulator publishes map -> odom; localize: the localizer matches /scan on the known map; mapping: the localizer builds /map from nothing (the simulator's world is then on /sim_world); external: as mapping, but no localizer (a SLAM system of your own provides map -> odom and /map)"/>
  <arg name="localizer_x" default="$(arg x)" doc="the localizer's initial x [m] (default: the true x)"/>
  <arg name="localizer_y" default="$(arg y)" doc="the localizer's initial y [m]"/>
  <arg name="localizer_theta" default="$(arg theta)" doc="the localizer's initial heading [rad]"/>
  <arg name="encoder_noise" default=""
       doc="simulated odometry noise: random-walk error of the encoders [rad per sqrt(rad)] (empty: config/simulator.yaml)"/>
  <arg name="wheel_radius_error" default="0.0"
       doc="the true wheel radius is robot.yaml's times (1 + this): an odometry calibration error"/>
  <arg name="wheel_separation_error" default="0.0"
       doc="the true wheel separation is robot.yaml's times (1 + this)"/>
  <arg name="bag" default="false" doc="record the navigation topics with rosbag (launch/bag.launch)"/>
  <!-- Exploration. -->
  <arg name="explore" default="false"
       doc="with localization:=mapping: the explorer drives to frontiers until none is left, returns to the start and saves the map (localizer/save_map)"/>
  <arg name="explore_map_file" default=""
       doc="with explore: the map's file name without extension (empty: the localizer's map_file_base)"/>
  <arg name="bag_file" default="" doc="with bag: the bag file (default: ~/.ros/diff_drive_nav_DATE.bag)"/>
  <!-- A node that dies is started again (1 s later); each one gets back what it
       needs from latched topics and parameters. Not the simulator (it is the world: a restart
       would move the robot back to its start) nor the localizer (its pose estimate is lost). -->
  <arg name="respawn" default="true"
       doc="restart a navigation, driver or map node that dies (false: a test sees it stay dead)"/>

  <param name="/use_sim_time" value="$(arg use_sim_time)"/>
  <rosparam command="load" file="$(find diff_drive_nav)/config/robot.yaml"/>

  <node if="$(arg map_publisher)" pkg="diff_drive_nav" type="map_publisher" name="map_publisher" respawn="$(arg respawn)" respawn_delay="1.0">
    <rosparam command="load" file="$(find diff_drive_nav)/config/map_publisher.yaml"/>
    <param name="map_file" value="$(arg map)"/>
    <!-- mapping, external: the true world is for the simulator only; /map is the localizer's
       (or the external SLAM system's). -->
    <remap if="$(eval localization in ('mapping', 'external'))" from="map" to="sim_world"/>
    <remap if="$(eval localization in ('mapping', 'external'))" from="map_metadata" to="sim_world_metadata"/>
    <remap if="$(eval localization in ('mapping', 'external'))" from="static_map" to="sim_world_static_map"/>
  </node>

  <node pkg="diff_drive_nav" type="simulator" name="simulator" output="screen">
    <rosparam command="load" file="$(find diff_drive_nav)/config/simulator.yaml"/>
    <param name="mode" value="$(arg sim_mode)"/>
    <param name="x" value="$(arg x)"/>
    <param name="y" value="$(arg y)"/>
    <param name="theta" value="$(arg theta)"/>
    <param name="real_time_factor" value="$(arg real_time_factor)"/>
    <param name="publish_map_to_odom" value="$(eval localization == 'truth')"/>
    <param if="$(eval encoder_noise != '')" name="encoder_noise" value="$(arg encoder_noise)"/>
    <param name="wheel_radius_error" value="$(arg wheel_radius_error)"/>
    <param name="wheel_separation_error" value="$(arg wheel_separation_error)"/>
    <remap if="$(eval localization in ('mapping', 'external'))" from="map" to="sim_world"/>
  </node>

  <include if="$(eval localization not in ('truth', 'external'))"
           file="$(find diff_drive_nav)/launch/localization.launch">
    <arg name="mode" value="$(arg localization)"/>
    <arg name="x" value="$(arg localizer_x)"/>
    <arg name="y" value="$(arg localizer_y)"/>
    <arg name="theta" value="$(arg localizer_theta)"/>
  </include>

  <node if="$(eval sim_mode == 'motors')" pkg="diff_drive_nav" type="motor_driver"
        name="motor_driver" output="screen" respawn="$(arg respawn)" respawn_delay="1.0">
    <rosparam command="load" file="$(find diff_drive_nav)/config/motor_driver.yaml"/>
    <param name="backend" value="sim"/>
  </node>

  <include file="$(find diff_drive_nav)/launch/description.launch">
    <arg name="respawn" value="$(arg respawn)"/>
  </include>

  <!-- autonomy: a goal on /move_base_simple/goal (rviz "2D Nav Goal") -> prm_planner (/plan
       from the robot's pose) -> trajectory_generator (/trajectory) -> controller (/cmd_vel). -->
  <group if="$(arg autonomy)">
    <node pkg="diff_drive_nav" type="prm_planner" name="prm_planner" respawn="$(arg respawn)" respawn_delay="1.0" output="screen">
      <rosparam command="load" file="$(find diff_drive_nav)/config/prm_planner.yaml"/>
      <!-- mapping, external: the map grows; unknown cells are admissible
           (optimistic), else the edge of what the laser has seen reads as a wall. -->
      <param if="$(eval localization in ('mapping', 'external'))" name="allow_unknown"
             value="true"/>
      <!-- With the move_base server, /move_base_simple/goal is its goal: the planner listens
           on prm_planner/goal instead, so no goal is planned twice. -->
      <remap if="$(arg move_base)" from="move_base_simple/goal" to="prm_planner/goal"/>
    </node>
    <!-- move_base: the move_base-compatible server; named move_base so that its
         names are those of move_base (move_base/goal, move_base/current_goal, ...). -->
    <node if="$(arg move_base)" pkg="diff_drive_nav" type="move_base" name="move_base"
          output="screen" respawn="$(arg respawn)" respawn_delay="1.0">
      <rosparam command="load" file="$(find diff_drive_nav)/config/move_base.yaml"/>
    </node>
    <node pkg="diff_drive_nav" type="trajectory_generator" name="trajectory_generator" respawn="$(arg respawn)" respawn_delay="1.0"
          output="screen">
      <rosparam command="load" file="$(find diff_drive_nav)/config/trajectory_generator.yaml"/>
    </node>
    <node pkg="diff_drive_nav" type="controller" name="controller" respawn="$(arg respawn)" respawn_delay="1.0" output="screen">
      <rosparam command="load" file="$(find diff_drive_nav)/config/controller.yaml"/>
      <param name="mode" value="$(arg controller_mode)"/>
      <remap if="$(arg teleop)" from="cmd_vel" to="controller/cmd_vel"/>
    </node>
  </group>

  <!-- teleop: a person drives through teleop/cmd_vel; cmd_mux gives it priority over the
       controller and hands back after ~teleop_timeout of silence. -->
  <group if="$(arg teleop)">
    <node pkg="diff_drive_nav" type="cmd_mux" name="cmd_mux" respawn="$(arg respawn)" respawn_delay="1.0" output="screen">
      <rosparam command="load" file="$(find diff_drive_nav)/config/cmd_mux.yaml"/>
    </node>
    <node if="$(arg teleop_keyboard)" pkg="diff_drive_nav" type="teleop_keyboard"
          name="teleop_keyboard" output="screen">
      <rosparam command="load" file="$(find diff_drive_nav)/config/teleop_keyboard.yaml"/>
    </node>
  </group>

  <!-- explore:=true: frontier exploration through the move_base action. -->
  <node if="$(eval explore and autonomy and move_base)" pkg="diff_drive_nav" type="explorer"
        name="explorer" output="screen">
    <rosparam command="load" file="$(find diff_drive_nav)/config/explorer.yaml"/>
    <param name="map_file" value="$(arg explore_map_file)"/>
  </node>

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
