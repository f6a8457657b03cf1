cmake_minimum_required(VERSION 3.10)
project(diff_drive_nav)

if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
add_compile_options(-Wall -Wextra)

# The ROS packages the package builds on and runs with: found here, exported as CATKIN_DEPENDS by
# catkin_package() below (with message_generation / message_runtime).
set(ROS_DEPENDS
  actionlib
  actionlib_msgs
  diagnostic_msgs
  diagnostic_updater
  dynamic_reconfigure
  geometry_msgs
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
# (ROS_DEPENDS is sorted; message_generation / message_runtime stand after it.)
#catkin_lint: ignore_once unsorted_list
find_package(catkin REQUIRED COMPONENTS ${ROS_DEPENDS} message_generation)
find_package(Eigen3 REQUIRED)
find_package(tinyxml2 CONFIG REQUIRED)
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
# the move_base server: NavigationProgress.msg, prm_planner's ~plan_path, the
# waypoint action
add_service_files(FILES PlanPath.srv)
add_action_files(FILES FollowWaypoints.action)
# The localisation node's ~state and ~save_map.
add_message_files(FILES LocalizationState.msg)
add_service_files(FILES SaveMap.srv)
generate_messages(DEPENDENCIES actionlib_msgs geometry_msgs nav_msgs std_msgs)
# Live tuning: the controller's gains, tolerances and speed limits.
generate_dynamic_reconfigure_options(cfg/Controller.cfg cfg/Planner.cfg)

#catkin_lint: ignore_once unsorted_list
catkin_package(
  INCLUDE_DIRS include
  LIBRARIES ${PROJECT_NAME}_core ${PROJECT_NAME}_io ${PROJECT_NAME}_planning ${PROJECT_NAME}_ros
  CATKIN_DEPENDS ${ROS_DEPENDS} message_runtime
  DEPENDS EIGEN3
)

include_directories(include)
include_directories(SYSTEM ${catkin_INCLUDE_DIRS} ${EIGEN3_INCLUDE_DIR})

# ---------------------------------------------------------------------------------------------
# Core: the ROS-free numerical library (Eigen only). Nothing under src/core or
# include/diff_drive_nav/core includes a ROS header.
add_library(${PROJECT_NAME}_core
  src/core/angles.cpp
  src/core/braking.cpp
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
  src/core/lockstep_gate.cpp
  src/core/log_odds_map.cpp
  src/core/message_age.cpp
  src/core/motion_controller.cpp
  src/core/motion_limits.cpp
  src/core/motor_driver_params.cpp
  src/core/navigation_goal.cpp
  src/core/node_health.cpp
  src/core/obstacle_guard.cpp
  src/core/obstacle_layer.cpp
  src/core/obstacle_scene.cpp
  src/core/obstacles.cpp
  src/core/occupancy_grid.cpp
  src/core/pi_controller.cpp
  src/core/pose_history.cpp
  src/core/robot_params.cpp
  src/core/scan_matcher.cpp
  src/core/serial_protocol.cpp
  src/core/simulator_params.cpp
  src/core/spline_reference.cpp
  src/core/spline_trajectory.cpp
  src/core/step_pacer.cpp
  src/core/teleop_keys.cpp
  src/core/time_allocation.cpp
  src/core/trajectory_generator_params.cpp
  src/core/twist_limiter.cpp
  src/core/validation.cpp
  src/core/wheel_encoder.cpp
  src/core/wheel_odometry.cpp
  src/core/wheel_speed_controller.cpp
  src/core/wheel_turn_spread.cpp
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
target_link_libraries(${PROJECT_NAME}_io ${PROJECT_NAME}_core ${urdfdom_LIBRARIES} tinyxml2::tinyxml2
  ${YAML_CPP_LIBRARIES} ${SDL_IMAGE_LIBRARIES} ${SDL_LIBRARY} ${PNG_LIBRARIES})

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
  src/ros/map_publisher_node.cpp
  src/ros/obstacle_markers.cpp
  src/ros/parameters.cpp
  src/ros/trajectory_conversions.cpp
)
# map_publisher's node class is here (not in its executable) because test_planner_node runs it
# in its own process.
target_link_libraries(${PROJECT_NAME}_ros ${PROJECT_NAME}_core ${PROJECT_NAME}_io ${catkin_LIBRARIES})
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

# Command-line tools and benchmarks (no node of the graph):
#   add_tool(NAME [INSTALL] SOURCES files... LIBRARIES libraries...)
# builds target ${PROJECT_NAME}_NAME with the output name NAME. INSTALL: a user's tool, installed
# (plan_map). Without it a benchmark (bench/: measures, asserts nothing), a developer tool run
# from the build tree and not installed, which finds the package's files through
# PACKAGE_SOURCE_DIR.
function(add_tool name)
  cmake_parse_arguments(tool "INSTALL" "" "SOURCES;LIBRARIES" ${ARGN})
  set(target ${PROJECT_NAME}_${name})
  add_executable(${target} ${tool_SOURCES})
  set_target_properties(${target} PROPERTIES OUTPUT_NAME ${name} PREFIX "")
  target_link_libraries(${target} ${tool_LIBRARIES})
  if(tool_INSTALL)
    install(TARGETS ${target} RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
  else()
    target_compile_definitions(${target} PRIVATE PACKAGE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  endif()
endfunction()

# simulator and motor_driver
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
# Benchmarks are developer tools run from the build tree (add_tool without INSTALL).
#catkin_lint: ignore uninstalled_target
# bench_driver: wheel step response and odometry drift. Run: bench_driver
add_tool(bench_driver SOURCES bench/bench_driver.cpp LIBRARIES ${PROJECT_NAME}_core)

# map_publisher (its node class is in the _ros library) and prm_planner
add_node(map_publisher src/nodes/map_publisher_main.cpp)
target_link_libraries(${PROJECT_NAME}_map_publisher ${PROJECT_NAME}_io)
add_node(prm_planner src/nodes/prm_planner_main.cpp src/ros/prm_planner_node.cpp)
add_dependencies(${PROJECT_NAME}_prm_planner ${PROJECT_NAME}_gencfg)
target_link_libraries(${PROJECT_NAME}_prm_planner ${PROJECT_NAME}_planning)
# plan_map: the planner on a map file, no roscore (rosrun diff_drive_nav plan_map).
add_tool(plan_map INSTALL SOURCES src/tools/plan_map.cpp
  LIBRARIES ${PROJECT_NAME}_planning ${PROJECT_NAME}_io)
# bench_planner: PRM vs Anya's optimum and a grid A* on AR0500SR; with --suite every map against
# grid A* and OMPL's stock PRM. Run: bench_planner <the shared/benchmark folder> [--suite];
# scripts/bench runs it.
add_tool(bench_planner SOURCES bench/bench_planner.cpp bench/planner_suite.cpp
  LIBRARIES ${PROJECT_NAME}_planning ${PROJECT_NAME}_io ${OMPL_LIBRARIES})
target_include_directories(${PROJECT_NAME}_bench_planner SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
# bench_map_update: the roadmap following a map revealed by a laser (updateMap) against a
# full rebuild of each map, in the same run. Run: bench_map_update <the shared/benchmark folder>.
add_tool(bench_map_update SOURCES bench/bench_map_update.cpp
  LIBRARIES ${PROJECT_NAME}_planning ${PROJECT_NAME}_io ${PROJECT_NAME}_core)

# trajectory_generator
add_node(trajectory_generator src/nodes/trajectory_generator_main.cpp
  src/ros/trajectory_generator_node.cpp)
# bench_trajectory: solve times and total time vs path_length / v_max.
add_tool(bench_trajectory SOURCES bench/bench_trajectory.cpp
  LIBRARIES ${PROJECT_NAME}_planning ${PROJECT_NAME}_io ${PROJECT_NAME}_core)
# bench_handover: how often a hand-over from a moving reference keeps its acceleration.
# Run: bench_handover MAP.yaml...
add_tool(bench_handover SOURCES bench/bench_handover.cpp
  LIBRARIES ${PROJECT_NAME}_planning ${PROJECT_NAME}_io ${PROJECT_NAME}_core)

# controller
add_node(controller src/nodes/controller_main.cpp src/ros/controller_node.cpp
  src/ros/controller_reconfigure.cpp)
add_dependencies(${PROJECT_NAME}_controller ${PROJECT_NAME}_gencfg)
# bench_controller: the controller's figures.
add_tool(bench_controller SOURCES bench/bench_controller.cpp LIBRARIES ${PROJECT_NAME}_core)
# bench_obstacles: the obstacle stop's figures (stopping distance, time lost).
add_tool(bench_obstacles SOURCES bench/bench_obstacles.cpp LIBRARIES ${PROJECT_NAME}_core)

# teleop_keyboard and cmd_mux
add_node(teleop_keyboard src/nodes/teleop_keyboard_main.cpp src/ros/teleop_keyboard_node.cpp)
target_link_libraries(${PROJECT_NAME}_teleop_keyboard ${PROJECT_NAME}_io)
add_node(cmd_mux src/nodes/cmd_mux_main.cpp src/ros/cmd_mux_node.cpp)

# move_base: the move_base-compatible navigation server
add_node(move_base src/nodes/move_base_main.cpp src/ros/move_base_node.cpp)
# localizer: scan matching, localisation and mapping; save_map: map_saver's CLI.
add_node(localizer src/nodes/localizer_main.cpp src/ros/localizer_node.cpp)
target_link_libraries(${PROJECT_NAME}_localizer ${PROJECT_NAME}_io)
add_node(save_map src/tools/save_map.cpp)
target_link_libraries(${PROJECT_NAME}_save_map ${PROJECT_NAME}_io)
# explorer: frontier exploration through the move_base action.
add_node(explorer src/nodes/explorer_main.cpp src/ros/explorer_node.cpp)
# bench_scan_matcher: the matcher's time and accuracy per scan.
add_tool(bench_scan_matcher SOURCES bench/bench_scan_matcher.cpp LIBRARIES ${PROJECT_NAME}_io)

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
# diagnostics_status: /diagnostics in a terminal.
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

  # add_unit_test(NAME SOURCES files... LIBRARIES libraries...): a gtest executable without
  # roscore: the test sources plus the shared gtest main, with yaml-cpp and PACKAGE_SOURCE_DIR
  # for the tests that read the package's files (config/, maps/, urdf/).
  function(add_unit_test name)
    cmake_parse_arguments(test "" "" "SOURCES;LIBRARIES" ${ARGN})
    catkin_add_gtest(${name} test/gtest_main.cpp ${test_SOURCES})
    if(TARGET ${name})
      target_include_directories(${name} SYSTEM PRIVATE ${YAML_CPP_INCLUDE_DIR})
      target_link_libraries(${name} ${test_LIBRARIES} ${YAML_CPP_LIBRARIES})
      target_compile_definitions(${name} PRIVATE PACKAGE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    endif()
  endfunction()
  # add_node_test(NAME LAUNCH SOURCES files... [LIBRARIES libraries...] [DEPENDS targets...]): a
  # gtest run by rostest on LAUNCH (its own roscore), linked to roscpp and the libraries, built
  # after the nodes it starts.
  function(add_node_test name launch)
    cmake_parse_arguments(test "" "" "SOURCES;LIBRARIES;DEPENDS" ${ARGN})
    add_rostest_gtest(${name} ${launch} ${test_SOURCES})
    if(TARGET ${name})
      target_link_libraries(${name} ${test_LIBRARIES} ${catkin_LIBRARIES})
      if(test_DEPENDS)
        add_dependencies(${name} ${test_DEPENDS})
      endif()
    endif()
  endfunction()

  # add_graph_rostest(LAUNCH... [ARGS arguments...]): rostests of the whole graph (sim.launch and
  # the like), each built after every node (NODE_TARGETS); ARGS are passed to every LAUNCH.
  function(add_graph_rostest)
    cmake_parse_arguments(test "" "" "ARGS" ${ARGN})
    foreach(launch ${test_UNPARSED_ARGUMENTS})
      add_rostest(${launch} ARGS ${test_ARGS} DEPENDENCIES ${NODE_TARGETS})
    endforeach()
  endfunction()

  # Unit tests of the ROS-free libraries: no roscore.
  add_unit_test(test_core
    SOURCES
      test/test_angles.cpp
      test/test_kinematics.cpp
      test/test_message_age.cpp
      test/test_occupancy_grid.cpp
      test/test_robot_params.cpp
      test/test_validation.cpp
    LIBRARIES ${PROJECT_NAME}_core)

  add_unit_test(test_io
    SOURCES
      test/test_robot_description.cpp
      test/test_serial_backend_receive.cpp
    LIBRARIES ${PROJECT_NAME}_io)

  # Integration tests through the real topics, each with its own roscore.
  add_node_test(test_description_tf test/description.test SOURCES test/test_description_tf.cpp)

  # Tests of the simulator and motor driver
  add_unit_test(test_driver
    SOURCES
      test/test_dc_motor.cpp
      test/test_diff_drive_simulation.cpp
      test/test_lockstep_gate.cpp
      test/test_motion_limits.cpp
      test/test_pi_controller.cpp
      test/test_pose_history.cpp
      test/test_serial_protocol.cpp
      test/test_step_pacer.cpp
      test/test_wheel_odometry.cpp
      test/test_wheel_speed_controller.cpp
      test/test_wheel_turn_spread.cpp
    LIBRARIES ${PROJECT_NAME}_core)

  add_node_test(test_simulator_driver test/simulator_driver.test
    SOURCES test/test_simulator_driver.cpp
    LIBRARIES ${PROJECT_NAME}_ros
    DEPENDS ${PROJECT_NAME}_simulator ${PROJECT_NAME}_motor_driver)
  # Tests of obstacle sensing and the stop for unplanned obstacles
  add_unit_test(test_obstacles
    SOURCES
      test/test_laser_scanner.cpp
      test/test_obstacle_guard.cpp
      test/test_obstacle_scene.cpp
    LIBRARIES ${PROJECT_NAME}_core)
  add_unit_test(test_obstacles_ros
    SOURCES
      test/test_obstacle_markers.cpp
    LIBRARIES ${PROJECT_NAME}_ros)
  add_unit_test(test_laser_mount
    SOURCES
      test/test_laser_mount.cpp
    LIBRARIES ${PROJECT_NAME}_io)
  add_node_test(test_obstacle_stop test/obstacle_stop.test
    SOURCES test/test_obstacle_stop.cpp
    LIBRARIES ${PROJECT_NAME}_ros
    DEPENDS ${PROJECT_NAME}_controller ${PROJECT_NAME}_simulator ${PROJECT_NAME}_motor_driver
      ${PROJECT_NAME}_map_publisher)
  add_rostest(test/obstacle_detour.test DEPENDENCIES test_obstacle_stop ${NODE_TARGETS})

  add_node_test(test_simulator_ideal test/simulator_ideal.test
    SOURCES test/test_simulator_ideal.cpp
    LIBRARIES ${PROJECT_NAME}_ros
    DEPENDS ${PROJECT_NAME}_simulator)

  # The serial backend against a fake board over a socat pty pair (socat, python3-serial).
  add_rostest(test/serial_backend.test DEPENDENCIES ${PROJECT_NAME}_motor_driver)

  # Tests of the maps and the PRM planner
  add_unit_test(test_maps
    SOURCES
      test/test_map_loader.cpp
    LIBRARIES ${PROJECT_NAME}_io)
  target_compile_definitions(test_maps PRIVATE BENCHMARK_DIR="${benchmark_dir}")
  add_unit_test(test_planning
    SOURCES
      test/test_any_angle.cpp
      test/test_inflation.cpp
      test/test_path_shortcut.cpp
      test/test_planner_config.cpp
      test/test_prm_map_update.cpp
      test/test_prm_planner.cpp
      test/test_roadmap.cpp
      test/test_supercover_line.cpp
    LIBRARIES ${PROJECT_NAME}_planning ${PROJECT_NAME}_io)
  add_node_test(test_planner_node test/planner.test
    SOURCES test/test_planner_node.cpp
    LIBRARIES ${PROJECT_NAME}_io ${PROJECT_NAME}_ros
    DEPENDS ${PROJECT_NAME}_map_publisher ${PROJECT_NAME}_prm_planner)
  add_rostest(test/planner_turtlebot3.test ARGS benchmark_dir:=${benchmark_dir}
    DEPENDENCIES test_planner_node)

  # Tests of the trajectory generator
  add_unit_test(test_trajectory
    SOURCES
      test/test_braking.cpp
      test/test_corner_check.cpp
      test/test_cubic_spline.cpp
      test/test_spline_trajectory.cpp
      test/test_time_allocation.cpp
      test/test_trajectory_generator_params.cpp
    LIBRARIES ${PROJECT_NAME}_core)
  add_unit_test(test_trajectory_ros
    SOURCES
      test/test_trajectory_conversions.cpp
      test/test_conversions.cpp
    LIBRARIES ${PROJECT_NAME}_ros)
  add_node_test(test_trajectory_generator_node test/trajectory_generator.test
    SOURCES test/test_trajectory_generator_node.cpp
    LIBRARIES ${PROJECT_NAME}_ros
    DEPENDS ${PROJECT_NAME}_trajectory_generator)
  target_compile_definitions(test_trajectory_generator_node PRIVATE
    TRAJECTORY_GENERATOR_EXECUTABLE="$<TARGET_FILE:${PROJECT_NAME}_trajectory_generator>")

  # Tests of the controller
  add_unit_test(test_controller_core
    SOURCES
      test/test_control_laws.cpp
      test/test_controller_config.cpp
      test/test_motion_controller.cpp
      test/test_spline_reference.cpp
    LIBRARIES ${PROJECT_NAME}_core)
  add_node_test(test_controller_goals test/controller.test
    SOURCES test/test_controller_goals.cpp
    LIBRARIES ${PROJECT_NAME}_ros
    DEPENDS ${PROJECT_NAME}_controller ${PROJECT_NAME}_simulator ${PROJECT_NAME}_motor_driver)
  target_compile_definitions(test_controller_goals PRIVATE
    CONTROLLER_EXECUTABLE="$<TARGET_FILE:${PROJECT_NAME}_controller>")
  add_rostest(test/controller_stall.test DEPENDENCIES test_controller_goals
    ${PROJECT_NAME}_controller ${PROJECT_NAME}_simulator ${PROJECT_NAME}_motor_driver)
  add_node_test(test_controller_pose test/controller_pose.test
    SOURCES test/test_controller_pose.cpp
    LIBRARIES ${PROJECT_NAME}_ros
    DEPENDS ${PROJECT_NAME}_controller)

  # Tests of teleoperation
  add_unit_test(test_teleop
    SOURCES
      test/test_command_mux.cpp
      test/test_teleop_config.cpp
      test/test_teleop_keys.cpp
    LIBRARIES ${PROJECT_NAME}_core)

  add_node_test(test_cmd_mux_node test/cmd_mux.test
    SOURCES test/test_cmd_mux_node.cpp
    LIBRARIES ${PROJECT_NAME}_core
    DEPENDS ${PROJECT_NAME}_cmd_mux)

  # teleop_keyboard in a real terminal: needs tmux (scripts/install-deps installs it).
  add_rostest(test/teleop_keyboard.test DEPENDENCIES ${PROJECT_NAME}_teleop_keyboard)

  # Tests of the move_base server: its ROS-free parts, then the real action clients
  # on sim.launch.
  add_unit_test(test_move_base_core
    SOURCES
      test/test_navigation_goal.cpp
      test/test_obstacle_layer.cpp
    LIBRARIES ${PROJECT_NAME}_core)
  add_graph_rostest(test/move_base.test test/move_base_recovery.test test/move_base_forget.test
    test/move_base_faults.test test/move_base_untaken_plan.test)
  add_node_test(test_move_base_actions test/move_base_actions.test
    SOURCES test/test_move_base_actions.cpp
    DEPENDS ${NODE_TARGETS} ${PROJECT_NAME}_generate_messages_cpp)

  # End-to-end tests: the whole sim.launch driven through /move_base_simple/goal
  # (test/end_to_end.py on the Python module diff_drive_nav.mission).
  add_graph_rostest(test/end_to_end_default.test)
  add_graph_rostest(test/end_to_end_turtlebot3.test test/end_to_end_willow.test
    ARGS benchmark_dir:=${benchmark_dir})

  # Hardening: hostile /map messages against every node that reads /map.
  add_graph_rostest(test/bad_maps.test)
  # Hardening: each node killed mid-goal, respawned by sim.launch.
  add_graph_rostest(test/node_kill_command_path.test test/node_kill_others.test
    test/node_kill_localizer.test)
  # Hardening: 10^4 goals per second on both goal inputs of move_base.
  add_node_test(test_goal_flood test/goal_flood.test
    SOURCES test/test_goal_flood.cpp
    DEPENDS ${NODE_TARGETS})
  # Deployment: navigation.launch on a stand-in base under other names.
  add_graph_rostest(test/navigation.test)
  # Tests of localisation and mapping: the scan matcher, the localiser's states, the
  # log-odds map and the map files on synthetic scans.
  add_unit_test(test_localization
    SOURCES
      test/test_localizer.cpp
      test/test_localizer_config.cpp
      test/test_scan_matcher.cpp
    LIBRARIES ${PROJECT_NAME}_io)
  add_graph_rostest(test/localization_localize.test test/localization_mapping.test)
  add_rostest(test/localizer_inputs.test DEPENDENCIES ${PROJECT_NAME}_localizer)

  # Motion through unknown terrain and exploration: the ROS-free parts.
  add_unit_test(test_exploration
    SOURCES
      test/test_exploration.cpp
    LIBRARIES ${PROJECT_NAME}_core)
  # A goal through unknown terrain (localization:=mapping).
  add_graph_rostest(test/unknown_terrain.test)
  # A complete exploration of the default map, then a goal on the saved map (about 150 s of
  # simulated time at real_time_factor 1; 2.8-6.5 min of wall clock at a load average of 7-61
  # on 2 cores, two runs side by side): in the suite since the matching grid closes a wall seen
  # from one side max_residual deep, so that the mapping localizer's whole-cell offsets are
  # pulled back instead of kept; 18 runs in a row passed, one with little margin (an offset
  # made while a room was first mapped is kept: no loop closure), then one of two failed at the
  # start: the planner had no /map for 20 s and the explorer blacklisted every frontier whose
  # goal was aborted for it; the explorer now sends no goal before the planner has a map
  # (docs/exploration.md, "Where this stops").
  add_graph_rostest(test/exploration.test)
  # bag:=true of sim.launch and navigation.launch records the navigation topics.
  add_graph_rostest(test/bag_sim.test test/bag_navigation.test)
  # /diagnostics of the motor driver: the verdicts (no roscore), and on the serial link.
  add_unit_test(test_health
    SOURCES
      test/test_driver_health.cpp
      test/test_node_health.cpp
    LIBRARIES ${PROJECT_NAME}_core)
  add_rostest(test/diagnostics_driver.test DEPENDENCIES ${PROJECT_NAME}_motor_driver)
  # /diagnostics of the controller and the planner.
  add_rostest(test/diagnostics_nodes.test DEPENDENCIES ${PROJECT_NAME}_controller
    ${PROJECT_NAME}_prm_planner ${PROJECT_NAME}_map_publisher ${PROJECT_NAME}_generate_messages_py)
  # Live tuning of the controller (dynamic_reconfigure).
  add_graph_rostest(test/controller_reconfigure.test)
  add_rostest(test/planner_reconfigure.test DEPENDENCIES ${PROJECT_NAME}_prm_planner
    ${PROJECT_NAME}_map_publisher)
  # The simulator's mode wheels (the world behind a motor board in test/two_machines.sh).
  add_rostest(test/simulator_wheels.test DEPENDENCIES ${PROJECT_NAME}_simulator)

  # The simulator's and the motor driver's parameters (ROS-free).
  add_unit_test(test_node_params
    SOURCES
      test/test_node_params.cpp
    LIBRARIES ${PROJECT_NAME}_core)
endif()
