<launch>
  <!-- What runs on the real robot (CONTRACT.md): motor_driver with the serial backend talking to
       the motor-controller board (docs/serial_protocol.md), and robot_state_publisher. -->
  <arg name="port" default="/dev/ttyUSB0" doc="serial device of the motor board"/>
  <arg name="baud" default="115200" doc="line speed [bit/s]"/>
  <arg name="respawn" default="true"
       doc="restart motor_driver or robot_state_publisher when it dies, 1 s later"/>

  <rosparam command="load" file="$(find diff_drive_nav)/config/robot.yaml"/>

  <node pkg="diff_drive_nav" type="motor_driver" name="motor_driver" output="screen"
        respawn="$(arg respawn)" respawn_delay="1.0">
    <rosparam command="load" file="$(find diff_drive_nav)/config/motor_driver.yaml"/>
    <param name="backend" value="serial"/>
    <param name="port" value="$(arg port)"/>
    <param name="baud" value="$(arg baud)"/>
  </node>

  <include file="$(find diff_drive_nav)/launch/description.launch">
    <arg name="respawn" value="$(arg respawn)"/>
  </include>
</launch>
