cmake_minimum_required(VERSION 3.10)
project(diff_drive_nav)

if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
add_compile_options(-Wall -Wextra)

find_package(catkin REQUIRED COMPONENTS
  actionlib
  actionlib_msgs
  diagnostic_msgs
  diagnostic_updater
  dynamic_reconfigure
  geometry_msgs
  message_generation
  move_base_msgs
  nav_msgs
  roscpp
  rosgraph_msgs
  sensor_msgs
  std_msgs
  std_srvs
  tf2
  tf2_geometry_msgs
  tf2_ros
  visualization_msgs
)
find_package(Eigen3 REQUIRED)
find_package(urdfdom REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(ompl REQUIRED)
find_package(PNG REQUIRED)
find_package(SDL REQUIRED)
find_package(SDL_image REQUIRED)

# The Python module diff_drive_nav.mission (setup.py), used by demo_mission and the end-to-end
# tests.
catkin_python_setup()

add_message_files(FILES
  ControllerState.msg
  NavigationProgress.msg
  Trajectory.msg
  WheelCmd.msg
)
# the move_base server (issue 15): NavigationProgress.msg, prm_planner's ~plan_path, the
# waypoint action
add_service_files(FILES PlanPath.srv)
add_action_files(FILES FollowWaypoints.action)
# The localisation node's ~state and ~save_map (issue 16).
add_message_files(FILES LocalizationState.msg)
add_service_files(FILES SaveMap.srv)
generate_messages(DEPENDENCIES actionlib_msgs geometry_msgs nav_msgs std_msgs)
# Live tuning (issue 18): the controller's gains, tolerances and speed limits.
generate_dynamic_reconfigure_options(cfg/Controller.cfg cfg/Planner.cfg)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES ${PROJECT_NAME}_core ${PROJECT_NAME}_io ${PROJECT_NAME}_planning ${PROJECT_NAME}_ros
  CATKIN_DEPENDS
    actionlib
    actionlib_msgs
    diagnostic_msgs
    diagnostic_updater
    dynamic_reconfigure
    geometry_msgs
    message_runtime
    move_base_msgs
    nav_msgs
    roscpp
    rosgraph_msgs
    sensor_msgs
    std_msgs
    std_srvs
    tf2
    tf2_geometry_msgs
    tf2_ros
    visualization_msgs
  DEPENDS EIGEN3
)

include_directories(include)
include_directories(SYSTEM ${catkin_INCLUDE_DIRS} ${EIGEN3_INCLUDE_DIR})

# ---------------------------------------------------------------------------------------------
# Core: the ROS-free numerical library (Eigen only). Nothing under src/core or
# include/diff_drive_nav/core includes a ROS header.
add_library(${PROJECT_NAME}_core
  src/core/angles.cpp
  src/core/command_mux.cpp
  src/core/control_laws.cpp
  src/core/corner_check.cpp
  src/core/cubic_spline.cpp
  src/core/dc_motor.cpp
  src/core/diff_drive_simulation.cpp
  src/core/distance_field.cpp
  src/core/driver_health.cpp
  src/core/exploration.cpp
  src/core/footprint.cpp
  src/core/inflation.cpp
  src/core/kinematics.cpp
  src/core/laser_scanner.cpp
  src/core/localizer.cpp
  src/core/log_odds_map.cpp
  src/core/message_age.cpp
  src/core/motion_controller.cpp
  src/core/motion_limits.cpp
  src/core/navigation_goal.cpp
  src/core/node_health.cpp
  src/core/obstacle_guard.cpp
  src/core/obstacle_layer.cpp
  src/core/obstacles.cpp
  src/core/occupancy_grid.cpp
  src/core/pi_controller.cpp
  src/core/robot_params.cpp
  src/core/scan_matcher.cpp
  src/core/serial_protocol.cpp
  src/core/spline_reference.cpp
  src/core/spline_trajectory.cpp
  src/core/step_pacer.cpp
  src/core/teleop_keys.cpp
  src/core/time_allocation.cpp
  src/core/twist_limiter.cpp
  src/core/wheel_encoder.cpp
  src/core/wheel_odometry.cpp
  src/core/wheel_speed_controller.cpp
)

# IO: file formats (robot.yaml, URDF), still ROS-free.
add_library(${PROJECT_NAME}_io
  src/io/map_loader.cpp
  src/io/map_saver.cpp
  src/io/png_writer.cpp
  src/io/raw_terminal.cpp
  src/io/robot_description.cpp
  src/io/serial_motor_backend.cpp
  src/io/serial_port.cpp
)
target_include_directories(${PROJECT_NAME}_io SYSTEM PRIVATE ${urdfdom_INCLUDE_DIRS} ${YAML_CPP_INCLUDE_DIR}
  ${SDL_INCLUDE_DIR} ${SDL_IMAGE_INCLUDE_DIRS} ${PNG_INCLUDE_DIRS})
target_link_libraries(${PROJECT_NAME}_io ${PROJECT_NAME}_core ${urdfdom_LIBRARIES} ${YAML_CPP_LIBRARIES}
  ${SDL_IMAGE_LIBRARIES} ${SDL_LIBRARY} ${PNG_LIBRARIES})

# Planning: the PRM on OMPL (SPEC §2), ROS-free; OMPL stays out of its public headers.
add_library(${PROJECT_NAME}_planning
  src/planning/grid_checkers.cpp
  src/planning/path_shortcut.cpp
  src/planning/prm_planner.cpp
  src/planning/roadmap.cpp
)
target_include_directories(${PROJECT_NAME}_planning SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
target_link_libraries(${PROJECT_NAME}_planning ${PROJECT_NAME}_core ${OMPL_LIBRARIES})

# ROS glue: message conversions and parameter loading shared by the nodes.
add_library(${PROJECT_NAME}_ros
  src/ros/conversions.cpp
  src/ros/obstacle_markers.cpp
  src/ros/parameters.cpp
  src/ros/trajectory_conversions.cpp
  src/ros/trajectory_generator_node.cpp
)
target_link_libraries(${PROJECT_NAME}_ros ${PROJECT_NAME}_core ${catkin_LIBRARIES})
add_dependencies(${PROJECT_NAME}_ros ${PROJECT_NAME}_generate_messages_cpp)

# ---------------------------------------------------------------------------------------------
# Nodes: each executable is named after its node (CONTRACT.md): add_node(NAME SOURCES...)
# builds target ${PROJECT_NAME}_NAME with the output name NAME, linked to the ROS glue.
set(NODE_TARGETS)
function(add_node name)
  set(target ${PROJECT_NAME}_${name})
  add_executable(${target} ${ARGN})
  set_target_properties(${target} PROPERTIES OUTPUT_NAME ${name} PREFIX "")
  target_link_libraries(${target} ${PROJECT_NAME}_ros ${catkin_LIBRARIES})
  add_dependencies(${target} ${PROJECT_NAME}_generate_messages_cpp)
  set(NODE_TARGETS ${NODE_TARGETS} ${target} PARENT_SCOPE)
endfunction()

# simulator and motor_driver (issue: simulator and motor driver)
add_node(simulator src/nodes/simulator_main.cpp src/ros/simulator_node.cpp)
add_node(motor_driver
  src/nodes/motor_driver_main.cpp
  src/ros/motor_driver_node.cpp
  src/ros/serial_motor_backend_factory.cpp
  src/ros/sim_motor_backend.cpp
)
# The serial backend (src/io/serial_*.cpp) reads the port in a thread of its own.
find_package(Threads REQUIRED)
target_link_libraries(${PROJECT_NAME}_io Threads::Threads)
target_link_libraries(${PROJECT_NAME}_motor_driver ${PROJECT_NAME}_io)
# bench_driver: wheel step response and odometry drift (bench/; measures, asserts nothing; not
# installed). Run: bench_driver
#catkin_lint: ignore_once missing_install_target
add_executable(${PROJECT_NAME}_bench_driver bench/bench_driver.cpp)
set_target_properties(${PROJECT_NAME}_bench_driver PROPERTIES OUTPUT_NAME bench_driver PREFIX "")
target_link_libraries(${PROJECT_NAME}_bench_driver ${PROJECT_NAME}_core)

# map_publisher and prm_planner (issue: maps and the PRM planner)
add_node(map_publisher src/nodes/map_publisher_main.cpp src/ros/map_publisher_node.cpp)
target_link_libraries(${PROJECT_NAME}_map_publisher ${PROJECT_NAME}_io)
add_node(prm_planner src/nodes/prm_planner_main.cpp src/ros/prm_planner_node.cpp)
add_dependencies(${PROJECT_NAME}_prm_planner ${PROJECT_NAME}_gencfg)
target_link_libraries(${PROJECT_NAME}_prm_planner ${PROJECT_NAME}_planning)
# plan_map: the planner on a map file, no roscore (rosrun diff_drive_nav plan_map).
add_executable(${PROJECT_NAME}_plan_map src/tools/plan_map.cpp)
set_target_properties(${PROJECT_NAME}_plan_map PROPERTIES OUTPUT_NAME plan_map PREFIX "")
target_link_libraries(${PROJECT_NAME}_plan_map ${PROJECT_NAME}_planning ${PROJECT_NAME}_io)
install(TARGETS ${PROJECT_NAME}_plan_map RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
# bench_planner: PRM vs Anya's optimum and a grid A* on AR0500SR; with --suite every map against
# grid A* and OMPL's stock PRM (bench/; measures, asserts nothing; not installed).
# Run: bench_planner <the shared/benchmark folder> [--suite]; scripts/bench runs it.
#catkin_lint: ignore_once missing_install_target
add_executable(${PROJECT_NAME}_bench_planner bench/bench_planner.cpp bench/planner_suite.cpp)
set_target_properties(${PROJECT_NAME}_bench_planner PROPERTIES OUTPUT_NAME bench_planner PREFIX "")
target_include_directories(${PROJECT_NAME}_bench_planner SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
target_link_libraries(${PROJECT_NAME}_bench_planner ${PROJECT_NAME}_planning ${PROJECT_NAME}_io
  ${OMPL_LIBRARIES})

# trajectory_generator (issue: trajectory generator)
add_node(trajectory_generator src/nodes/trajectory_generator_main.cpp)
# bench_trajectory: solve times and total time vs path_length / v_max (bench/; measures, asserts
# nothing; not installed).
add_executable(${PROJECT_NAME}_bench_trajectory bench/bench_trajectory.cpp)
set_target_properties(${PROJECT_NAME}_bench_trajectory PROPERTIES OUTPUT_NAME bench_trajectory
  PREFIX "")
target_link_libraries(${PROJECT_NAME}_bench_trajectory ${PROJECT_NAME}_planning ${PROJECT_NAME}_io
  ${PROJECT_NAME}_core)
target_compile_definitions(${PROJECT_NAME}_bench_trajectory PRIVATE
  PACKAGE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# controller (issue: controller)
add_node(controller src/nodes/controller_main.cpp src/ros/controller_node.cpp
  src/ros/controller_reconfigure.cpp)
add_dependencies(${PROJECT_NAME}_controller ${PROJECT_NAME}_gencfg)
# bench_controller: the controller's figures (bench/; measures, asserts nothing; not installed).
# Benchmarks are developer tools run from the build tree; none of them is installed.
#catkin_lint: ignore uninstalled_target
add_executable(${PROJECT_NAME}_bench_controller bench/bench_controller.cpp)
set_target_properties(${PROJECT_NAME}_bench_controller PROPERTIES OUTPUT_NAME bench_controller
  PREFIX "")
target_link_libraries(${PROJECT_NAME}_bench_controller ${PROJECT_NAME}_core)
# bench_obstacles: the obstacle stop's figures (stopping distance, time lost; not installed).
add_executable(${PROJECT_NAME}_bench_obstacles bench/bench_obstacles.cpp)
set_target_properties(${PROJECT_NAME}_bench_obstacles PROPERTIES OUTPUT_NAME bench_obstacles
  PREFIX "")
target_link_libraries(${PROJECT_NAME}_bench_obstacles ${PROJECT_NAME}_core)

# teleop_keyboard and cmd_mux (issue: operating modes)
add_node(teleop_keyboard src/nodes/teleop_keyboard_main.cpp src/ros/teleop_keyboard_node.cpp)
target_link_libraries(${PROJECT_NAME}_teleop_keyboard ${PROJECT_NAME}_io)
add_node(cmd_mux src/nodes/cmd_mux_main.cpp src/ros/cmd_mux_node.cpp)

# move_base: the move_base-compatible navigation server (issue 15)
add_node(move_base src/nodes/move_base_main.cpp src/ros/move_base_node.cpp)
# localizer: scan matching, localisation and mapping (issue 16); save_map: map_saver's CLI.
add_node(localizer src/nodes/localizer_main.cpp src/ros/localizer_node.cpp)
target_link_libraries(${PROJECT_NAME}_localizer ${PROJECT_NAME}_io)
add_node(save_map src/tools/save_map.cpp)
target_link_libraries(${PROJECT_NAME}_save_map ${PROJECT_NAME}_io)
# explorer: frontier exploration through the move_base action (issue 17).
add_node(explorer src/nodes/explorer_main.cpp src/ros/explorer_node.cpp)
# bench_scan_matcher: the matcher's time and accuracy per scan (bench/; not installed).
add_executable(${PROJECT_NAME}_bench_scan_matcher bench/bench_scan_matcher.cpp)
set_target_properties(${PROJECT_NAME}_bench_scan_matcher PROPERTIES OUTPUT_NAME bench_scan_matcher
  PREFIX "")
target_link_libraries(${PROJECT_NAME}_bench_scan_matcher ${PROJECT_NAME}_io)
target_compile_definitions(${PROJECT_NAME}_bench_scan_matcher PRIVATE
  PACKAGE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# ---------------------------------------------------------------------------------------------
# The scripts under scripts/ (install-deps, build, test, demo, bench, replay) are developer tools run
# from the source tree; they build the workspace and are not part of an installed package.
#catkin_lint: ignore uninstalled_script
install(TARGETS ${PROJECT_NAME}_core ${PROJECT_NAME}_io ${PROJECT_NAME}_planning ${PROJECT_NAME}_ros ${NODE_TARGETS}
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION}
)
# Nodes written as scripts: the demo's mission runner and the screen recorder of record:=true.
catkin_install_python(PROGRAMS nodes/demo_mission
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION}
)
# diagnostics_status: /diagnostics in a terminal (issue 18).
catkin_install_python(PROGRAMS nodes/diagnostics_status
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION}
)
install(PROGRAMS nodes/record_display
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION}
)
install(DIRECTORY include/${PROJECT_NAME}/
  DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION}
)
install(DIRECTORY config launch maps rviz urdf
  DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION}
)

# ---------------------------------------------------------------------------------------------
if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)

  # The third-party maps of the project's shared/benchmark folder, beside the clone (or where
  # -Dbenchmark_dir=... points). Tests get it as the compile definition BENCHMARK_DIR (gtest)
  # or the launch argument benchmark_dir
  # (rostest: add_rostest(test/x.test ARGS benchmark_dir:=${benchmark_dir})).
  if(NOT benchmark_dir)
    get_filename_component(package_real_dir "${PROJECT_SOURCE_DIR}" REALPATH)
    set(benchmark_dir "${package_real_dir}/../shared/benchmark")
  endif()

  # Unit tests of the ROS-free libraries: no roscore.
  # A ROS-free unit test executable: the test sources plus the shared gtest main.
  catkin_add_gtest(test_core
    test/gtest_main.cpp
    test/test_angles.cpp
    test/test_kinematics.cpp
    test/test_message_age.cpp
    test/test_occupancy_grid.cpp
    test/test_robot_params.cpp
  )
  target_link_libraries(test_core ${PROJECT_NAME}_core)

  catkin_add_gtest(test_io
    test/gtest_main.cpp
    test/test_robot_description.cpp
    test/test_serial_backend_receive.cpp
  )
  target_link_libraries(test_io ${PROJECT_NAME}_io)
  target_compile_definitions(test_io PRIVATE PACKAGE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

  # Integration tests through the real topics, each with its own roscore.
  add_rostest_gtest(test_description_tf test/description.test test/test_description_tf.cpp)
  target_link_libraries(test_description_tf ${catkin_LIBRARIES})

  # Tests of the simulator and motor driver
  catkin_add_gtest(test_driver
    test/gtest_main.cpp
    test/test_dc_motor.cpp
    test/test_diff_drive_simulation.cpp
    test/test_motion_limits.cpp
    test/test_pi_controller.cpp
    test/test_serial_protocol.cpp
    test/test_step_pacer.cpp
    test/test_wheel_odometry.cpp
    test/test_wheel_speed_controller.cpp
  )
  target_link_libraries(test_driver ${PROJECT_NAME}_core)

  add_rostest_gtest(test_simulator_driver test/simulator_driver.test test/test_simulator_driver.cpp)
  target_link_libraries(test_simulator_driver ${PROJECT_NAME}_ros ${catkin_LIBRARIES})
  add_dependencies(test_simulator_driver ${PROJECT_NAME}_simulator ${PROJECT_NAME}_motor_driver)
  # Tests of obstacle sensing and the stop for unplanned obstacles
  catkin_add_gtest(test_obstacles
    test/gtest_main.cpp
    test/test_laser_scanner.cpp
    test/test_obstacle_guard.cpp
  )
  target_include_directories(test_obstacles SYSTEM PRIVATE ${YAML_CPP_INCLUDE_DIR})
  target_link_libraries(test_obstacles ${PROJECT_NAME}_core ${YAML_CPP_LIBRARIES})
  target_compile_definitions(test_obstacles PRIVATE PACKAGE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  catkin_add_gtest(test_obstacles_ros
    test/gtest_main.cpp
    test/test_obstacle_markers.cpp
  )
  target_link_libraries(test_obstacles_ros ${PROJECT_NAME}_ros)
  catkin_add_gtest(test_laser_mount
    test/gtest_main.cpp
    test/test_laser_mount.cpp
  )
  target_include_directories(test_laser_mount SYSTEM PRIVATE ${YAML_CPP_INCLUDE_DIR})
  target_link_libraries(test_laser_mount ${PROJECT_NAME}_io ${YAML_CPP_LIBRARIES})
  target_compile_definitions(test_laser_mount PRIVATE PACKAGE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_rostest_gtest(test_obstacle_stop test/obstacle_stop.test test/test_obstacle_stop.cpp)
  target_link_libraries(test_obstacle_stop ${PROJECT_NAME}_ros ${catkin_LIBRARIES})
  add_dependencies(test_obstacle_stop ${PROJECT_NAME}_controller ${PROJECT_NAME}_simulator
    ${PROJECT_NAME}_motor_driver ${PROJECT_NAME}_map_publisher)
  add_rostest(test/obstacle_detour.test DEPENDENCIES test_obstacle_stop ${NODE_TARGETS})

  add_rostest_gtest(test_simulator_ideal test/simulator_ideal.test test/test_simulator_ideal.cpp)
  target_link_libraries(test_simulator_ideal ${PROJECT_NAME}_ros ${catkin_LIBRARIES})
  add_dependencies(test_simulator_ideal ${PROJECT_NAME}_simulator)

  # The serial backend against a fake board over a socat pty pair (socat, python3-serial).
  add_rostest(test/serial_backend.test DEPENDENCIES ${PROJECT_NAME}_motor_driver)

  # Tests of the maps and the PRM planner
  catkin_add_gtest(test_maps
    test/gtest_main.cpp
    test/test_map_loader.cpp
  )
  target_link_libraries(test_maps ${PROJECT_NAME}_io)
  target_compile_definitions(test_maps PRIVATE PACKAGE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    BENCHMARK_DIR="${benchmark_dir}")
  catkin_add_gtest(test_planning
    test/gtest_main.cpp
    test/test_inflation.cpp
    test/test_path_shortcut.cpp
    test/test_planner_config.cpp
    test/test_prm_planner.cpp
    test/test_supercover_line.cpp
  )
  target_link_libraries(test_planning ${PROJECT_NAME}_planning ${PROJECT_NAME}_io ${YAML_CPP_LIBRARIES})
  target_compile_definitions(test_planning PRIVATE PACKAGE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_rostest_gtest(test_planner_node test/planner.test test/test_planner_node.cpp
    src/ros/map_publisher_node.cpp)
  target_link_libraries(test_planner_node ${PROJECT_NAME}_io ${PROJECT_NAME}_ros ${catkin_LIBRARIES})
  add_dependencies(test_planner_node ${PROJECT_NAME}_map_publisher ${PROJECT_NAME}_prm_planner)
  add_rostest(test/planner_turtlebot3.test ARGS benchmark_dir:=${benchmark_dir}
    DEPENDENCIES test_planner_node)

  # Tests of the trajectory generator
  catkin_add_gtest(test_trajectory
    test/gtest_main.cpp
    test/test_corner_check.cpp
    test/test_cubic_spline.cpp
    test/test_spline_trajectory.cpp
    test/test_time_allocation.cpp
  )
  target_link_libraries(test_trajectory ${PROJECT_NAME}_core)
  catkin_add_gtest(test_trajectory_ros
    test/gtest_main.cpp
    test/test_trajectory_conversions.cpp
    test/test_trajectory_generator_params.cpp
    test/test_conversions.cpp
  )
  target_link_libraries(test_trajectory_ros ${PROJECT_NAME}_ros)
  add_rostest_gtest(test_trajectory_generator_node test/trajectory_generator.test
    test/test_trajectory_generator_node.cpp
  )
  target_link_libraries(test_trajectory_generator_node ${PROJECT_NAME}_ros ${catkin_LIBRARIES})
  add_dependencies(test_trajectory_generator_node ${PROJECT_NAME}_trajectory_generator)
  target_compile_definitions(test_trajectory_generator_node PRIVATE
    TRAJECTORY_GENERATOR_EXECUTABLE="$<TARGET_FILE:${PROJECT_NAME}_trajectory_generator>")

  # Tests of the controller
  catkin_add_gtest(test_controller_core
    test/gtest_main.cpp
    test/test_control_laws.cpp
    test/test_controller_config.cpp
    test/test_motion_controller.cpp
    test/test_spline_reference.cpp
  )
  target_include_directories(test_controller_core SYSTEM PRIVATE ${YAML_CPP_INCLUDE_DIR})
  target_link_libraries(test_controller_core ${PROJECT_NAME}_core ${YAML_CPP_LIBRARIES})
  target_compile_definitions(test_controller_core PRIVATE PACKAGE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_rostest_gtest(test_controller_goals test/controller.test test/test_controller_goals.cpp)
  target_link_libraries(test_controller_goals ${PROJECT_NAME}_ros ${catkin_LIBRARIES})
  add_dependencies(test_controller_goals ${PROJECT_NAME}_controller ${PROJECT_NAME}_simulator
    ${PROJECT_NAME}_motor_driver)
  target_compile_definitions(test_controller_goals PRIVATE
    CONTROLLER_EXECUTABLE="$<TARGET_FILE:${PROJECT_NAME}_controller>")
  add_rostest_gtest(test_controller_pose test/controller_pose.test test/test_controller_pose.cpp)
  target_link_libraries(test_controller_pose ${PROJECT_NAME}_ros ${catkin_LIBRARIES})
  add_dependencies(test_controller_pose ${PROJECT_NAME}_controller)

  # Tests of teleoperation
  catkin_add_gtest(test_teleop
    test/gtest_main.cpp
    test/test_command_mux.cpp
    test/test_teleop_config.cpp
    test/test_teleop_keys.cpp
  )
  target_include_directories(test_teleop SYSTEM PRIVATE ${YAML_CPP_INCLUDE_DIR})
  target_link_libraries(test_teleop ${PROJECT_NAME}_core ${YAML_CPP_LIBRARIES})
  target_compile_definitions(test_teleop PRIVATE PACKAGE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

  add_rostest_gtest(test_cmd_mux_node test/cmd_mux.test test/test_cmd_mux_node.cpp)
  target_link_libraries(test_cmd_mux_node ${catkin_LIBRARIES})
  add_dependencies(test_cmd_mux_node ${PROJECT_NAME}_cmd_mux)

  # teleop_keyboard in a real terminal: needs tmux (scripts/install-deps installs it).
  add_rostest(test/teleop_keyboard.test DEPENDENCIES ${PROJECT_NAME}_teleop_keyboard)

  # Tests of the move_base server (issue 15): its ROS-free parts, then the real action clients
  # on sim.launch.
  catkin_add_gtest(test_move_base_core
    test/gtest_main.cpp
    test/test_navigation_goal.cpp
    test/test_obstacle_layer.cpp
  )
  target_include_directories(test_move_base_core SYSTEM PRIVATE ${YAML_CPP_INCLUDE_DIR})
  target_link_libraries(test_move_base_core ${PROJECT_NAME}_core ${YAML_CPP_LIBRARIES})
  target_compile_definitions(test_move_base_core PRIVATE PACKAGE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_rostest(test/move_base.test DEPENDENCIES ${NODE_TARGETS})
  add_rostest(test/move_base_recovery.test DEPENDENCIES ${NODE_TARGETS})
  add_rostest(test/move_base_forget.test DEPENDENCIES ${NODE_TARGETS})
  add_rostest(test/move_base_faults.test DEPENDENCIES ${NODE_TARGETS})
  add_rostest_gtest(test_move_base_actions test/move_base_actions.test
    test/test_move_base_actions.cpp)
  target_link_libraries(test_move_base_actions ${catkin_LIBRARIES})
  add_dependencies(test_move_base_actions ${NODE_TARGETS} ${PROJECT_NAME}_generate_messages_cpp)

  # End-to-end tests: the whole sim.launch driven through /move_base_simple/goal
  # (test/end_to_end.py on the Python module diff_drive_nav.mission).
  add_rostest(test/end_to_end_default.test DEPENDENCIES ${NODE_TARGETS})
  add_rostest(test/end_to_end_turtlebot3.test ARGS benchmark_dir:=${benchmark_dir}
    DEPENDENCIES ${NODE_TARGETS})
  add_rostest(test/end_to_end_willow.test ARGS benchmark_dir:=${benchmark_dir}
    DEPENDENCIES ${NODE_TARGETS})

  # Hardening (issue 19): hostile /map messages against every node that reads /map.
  add_rostest(test/bad_maps.test DEPENDENCIES ${NODE_TARGETS})
  # Deployment (issue 18): navigation.launch on a stand-in base under other names.
  add_rostest(test/navigation.test DEPENDENCIES ${NODE_TARGETS})
  # Tests of localisation and mapping (issue 16): the scan matcher, the localiser's states, the
  # log-odds map and the map files on synthetic scans.
  catkin_add_gtest(test_localization
    test/gtest_main.cpp
    test/test_localizer.cpp
    test/test_localizer_config.cpp
    test/test_scan_matcher.cpp
  )
  target_include_directories(test_localization SYSTEM PRIVATE ${YAML_CPP_INCLUDE_DIR})
  target_link_libraries(test_localization ${PROJECT_NAME}_io ${YAML_CPP_LIBRARIES})
  target_compile_definitions(test_localization PRIVATE PACKAGE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_rostest(test/localization_localize.test DEPENDENCIES ${NODE_TARGETS})
  add_rostest(test/localization_mapping.test DEPENDENCIES ${NODE_TARGETS})
  add_rostest(test/localizer_inputs.test DEPENDENCIES ${PROJECT_NAME}_localizer)

  # Motion through unknown terrain and exploration (issue 17): the ROS-free parts.
  catkin_add_gtest(test_exploration
    test/gtest_main.cpp
    test/test_exploration.cpp
  )
  target_include_directories(test_exploration SYSTEM PRIVATE ${YAML_CPP_INCLUDE_DIR})
  target_link_libraries(test_exploration ${PROJECT_NAME}_core ${YAML_CPP_LIBRARIES})
  target_compile_definitions(test_exploration PRIVATE PACKAGE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_rostest(test/unknown_terrain.test DEPENDENCIES ${NODE_TARGETS})
  add_rostest(test/exploration.test DEPENDENCIES ${NODE_TARGETS})
  # bag:=true of sim.launch and navigation.launch records the navigation topics.
  add_rostest(test/bag_sim.test DEPENDENCIES ${NODE_TARGETS})
  add_rostest(test/bag_navigation.test DEPENDENCIES ${NODE_TARGETS})
  # /diagnostics of the motor driver: the verdicts (no roscore), and on the serial link.
  catkin_add_gtest(test_health
    test/gtest_main.cpp
    test/test_driver_health.cpp
    test/test_node_health.cpp
  )
  target_link_libraries(test_health ${PROJECT_NAME}_core)
  add_rostest(test/diagnostics_driver.test DEPENDENCIES ${PROJECT_NAME}_motor_driver)
  # /diagnostics of the controller and the planner.
  add_rostest(test/diagnostics_nodes.test DEPENDENCIES ${PROJECT_NAME}_controller
    ${PROJECT_NAME}_prm_planner ${PROJECT_NAME}_map_publisher ${PROJECT_NAME}_generate_messages_py)
  # Live tuning of the controller (dynamic_reconfigure).
  add_rostest(test/controller_reconfigure.test DEPENDENCIES ${NODE_TARGETS})
  add_rostest(test/planner_reconfigure.test DEPENDENCIES ${PROJECT_NAME}_prm_planner
    ${PROJECT_NAME}_map_publisher)
  # The simulator's mode wheels (the world behind a motor board in test/two_machines.sh).
  add_rostest(test/simulator_wheels.test DEPENDENCIES ${PROJECT_NAME}_simulator)
endif()
