<launch>
  <!-- Plays a bag of bag:=true (launch/bag.launch) back on its own clock, into rviz with the
       package's view: scripts/replay BAG. Without rviz the launch ends with the bag. -->
  <arg name="bag" doc="the bag file (absolute path)"/>
  <arg name="rate" default="1.0" doc="playback speed factor"/>
  <arg name="loop" default="false" doc="play it again and again"/>
  <arg name="rviz" default="true" doc="start rviz with the package's view"/>
  <arg name="start" default="0.0" doc="seconds into the bag to start from"/>

  <param name="/use_sim_time" value="true"/>
  <!-- The robot model for rviz (its link poses come from the bag's /tf). -->
  <param name="robot_description" textfile="$(find diff_drive_nav)/urdf/diff_drive_robot.urdf"/>
  <arg name="loop_option" value="$(eval '--loop' if loop else '')"/>
  <node pkg="rosbag" type="play" name="bag_player" output="screen" required="$(eval not rviz)"
        args="--clock --rate $(arg rate) --start $(arg start) $(arg loop_option) $(arg bag)"/>
  <include if="$(arg rviz)" file="$(find diff_drive_nav)/launch/rviz.launch"/>
</launch>
