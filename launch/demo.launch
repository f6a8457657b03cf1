<launch>
  <!-- scripts/demo: the whole simulation on the default map with rviz, a tour of goals driven
       by demo_mission, which prints the summary and then ends the launch (required). -->
  <arg name="record" default="true" doc="record the rviz view (needs DISPLAY, e.g. Xvfb)"/>
  <arg name="video" default="$(env HOME)/.ros/diff_drive_nav_demo.mp4" doc="the video file"/>
  <arg name="summary_file" default="" doc="the summary is written here as well"/>
  <arg name="rviz" default="true" doc="start rviz"/>
  <!-- North-east room through the south-east one, the north-west room, then home. -->
  <arg name="goals" default="[[8.5, 6.5, 1.5708], [2.5, 7.0, 3.1416], [1.0, 1.0, 0.0]]"
       doc="the tour: a YAML list of [x, y, yaw] goals in the map frame"/>
  <arg name="explore" default="false"
       doc="no tour: the robot explores the map from nothing (localization:=mapping explore:=true)"/>

  <include file="$(find diff_drive_nav)/launch/sim.launch">
    <arg name="rviz" value="$(arg rviz)"/>
    <arg name="record" value="$(arg record)"/>
    <arg name="video" value="$(arg video)"/>
    <arg if="$(arg explore)" name="localization" value="mapping"/>
    <arg name="explore" value="$(arg explore)"/>
  </include>

  <node pkg="diff_drive_nav" type="demo_mission" name="demo_mission" required="true"
        output="screen">
    <rosparam param="goals" subst_value="true">$(arg goals)</rosparam>
    <param name="summary_file" value="$(arg summary_file)"/>
    <param name="explore" value="$(arg explore)"/>
    <!-- Let rviz draw the map and the recording settle before the first goal [s]. -->
    <param name="start_delay" value="4.0"/>
  </node>
</launch>
