<launch>
  <!-- The robot model: loads the URDF as robot_description and publishes the tf of its links
       (wheels from /joint_states, the caster fixed). -->
  <arg name="model" default="$(find diff_drive_nav)/urdf/diff_drive_robot.urdf"
       doc="URDF of the robot (plain URDF, no xacro)"/>
  <arg name="publish_frequency" default="50.0" doc="tf rate of robot_state_publisher [Hz]"/>
  <arg name="respawn" default="true" doc="restart robot_state_publisher when it dies"/>

  <param name="robot_description" textfile="$(arg model)"/>
  <node pkg="robot_state_publisher" type="robot_state_publisher" name="robot_state_publisher"
        respawn="$(arg respawn)" respawn_delay="1.0">
    <param name="publish_frequency" value="$(arg publish_frequency)"/>
  </node>
</launch>
