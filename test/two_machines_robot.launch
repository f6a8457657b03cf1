<launch>
  <!-- The "robot" machine of test/two_machines.sh: robot.launch (motor_driver with the serial
       backend, robot_state_publisher) against the fake motor board on a socat pty pair. The
       board holds the physical wheels (its DC motor models); the workstation's simulator
       follows their true angles (fake_motor_board/wheels). -->
  <arg name="link_dir" doc="folder of the pty pair's links"/>
  <include file="$(find diff_drive_nav)/launch/robot.launch">
    <arg name="port" value="$(arg link_dir)/driver"/>
  </include>
  <node pkg="diff_drive_nav" type="fake_motor_board.py" name="fake_motor_board" output="screen">
    <param name="driver_port" value="$(arg link_dir)/driver"/>
    <param name="board_port" value="$(arg link_dir)/board"/>
  </node>
</launch>
