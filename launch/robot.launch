<launch>
  <!-- What runs on the real robot (CONTRACT.md): motor_driver with the serial backend talking to
       the motor-controller board (docs/serial_protocol.md), and robot_state_publisher. -->
  <arg name="port" default="/dev/ttyUSB0" doc="serial device of the motor board"/>
  <arg name="baud" default="115200" doc="line speed [bit/s]"/>

  <rosparam command="load" file="$(find diff_drive_nav)/config/robot.yaml"/>

  <node pkg="diff_drive_nav" type="motor_driver" name="motor_driver" output="screen">
    <rosparam command="load" file="$(find diff_drive_nav)/config/motor_driver.yaml"/>
    <param name="backend" value="serial"/>
    <param name="port" value="$(arg port)"/>
    <param name="baud" value="$(arg baud)"/>
  </node>

  <include file="$(find diff_drive_nav)/launch/description.launch"/>
</launch>
