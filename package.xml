<?xml version="1.0"?>
<package format="3">
  <name>diff_drive_nav</name>
  <version>0.1.0</version>
  <description>
    Navigation for a differential-drive robot: a probabilistic roadmap planner (OMPL) on an
    occupancy map, a time-parameterised C2 cubic spline over the plan, a nonlinear trajectory
    tracking controller publishing cmd_vel, a motor driver with per-wheel PI loops (simulated or
    over a serial line) and a kinematic simulator that closes the loop.
  </description>
  <maintainer email="maintainers@diff-drive-nav.org">diff_drive_nav maintainers</maintainer>
  <license>BSD</license>

  <buildtool_depend>catkin</buildtool_depend>

  <build_depend>message_generation</build_depend>
  <exec_depend>message_runtime</exec_depend>

  <depend>eigen</depend>
  <depend>yaml-cpp</depend>
  <depend>tinyxml2</depend>
  <depend>urdfdom</depend>
  <depend>ompl</depend>
  <depend>sdl</depend>
  <depend>sdl-image</depend>
  <depend>libpng-dev</depend>
  <depend>rosgraph_msgs</depend>
  <depend>roscpp</depend>
  <depend>std_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>visualization_msgs</depend>
  <depend>tf2</depend>
  <depend>tf2_ros</depend>
  <depend>tf2_geometry_msgs</depend>
  <!-- the move_base server -->
  <depend>actionlib</depend>
  <depend>actionlib_msgs</depend>
  <depend>move_base_msgs</depend>
  <depend>std_srvs</depend>
  <!-- /diagnostics -->
  <depend>diagnostic_msgs</depend>
  <depend>diagnostic_updater</depend>
  <!-- live tuning of the controller -->
  <depend>dynamic_reconfigure</depend>

  <exec_depend>robot_state_publisher</exec_depend>
  <exec_depend>rviz</exec_depend>
  <!-- bag:=true (launch/bag.launch) and scripts/replay. -->
  <exec_depend>rosbag</exec_depend>

  <test_depend>rostest</test_depend>
  <test_depend>rosunit</test_depend>
  <test_depend>gtest</test_depend>
  <!-- Tests of deployment (test/two_machines.py) and localisation watch /tf. -->
  <test_depend>tf2_msgs</test_depend>
  <!-- move_base_faults.py kills the controller; test_bag.py stops the recorder. -->
  <test_depend>rosnode</test_depend>
  <!-- test_bag.py reads the recorder's bus statistics (the ROS slave API) before it stops it. -->
  <test_depend>rosgraph</test_depend>
</package>
