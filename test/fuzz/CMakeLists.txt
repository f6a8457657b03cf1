# The libFuzzer harnesses (scripts/fuzz builds and runs them): a project of its own, built with
# clang and -fsanitize=fuzzer,address,undefined, separate from the package's gcc build. The
# sources under test are compiled here again with the sanitizers; system libraries (yaml-cpp,
# urdfdom, SDL_image, roscpp_serialization) are used as installed.
#   cmake -S test/fuzz -B BUILD -DCMAKE_CXX_COMPILER=clang++ -DMESSAGE_INCLUDE_DIR=<devel>/include
# MESSAGE_INCLUDE_DIR holds the generated diff_drive_nav/Trajectory.h (the devel space of a
# normal build).
cmake_minimum_required(VERSION 3.12)  # list(TRANSFORM)
project(diff_drive_nav_fuzz CXX)

if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "the fuzz harnesses need clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
endif()
if(NOT MESSAGE_INCLUDE_DIR OR NOT EXISTS "${MESSAGE_INCLUDE_DIR}/diff_drive_nav/Trajectory.h")
  message(FATAL_ERROR "MESSAGE_INCLUDE_DIR must hold diff_drive_nav/Trajectory.h")
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()

get_filename_component(package_dir "${CMAKE_CURRENT_SOURCE_DIR}/../.." ABSOLUTE)

find_package(Eigen3 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(tinyxml2 CONFIG REQUIRED)
find_package(urdfdom REQUIRED)
find_package(SDL REQUIRED)
find_package(SDL_image REQUIRED)
find_package(Threads REQUIRED)
find_library(ROSTIME_LIBRARY rostime REQUIRED)
find_library(ROSCPP_SERIALIZATION_LIBRARY roscpp_serialization REQUIRED)
find_library(CONSOLE_BRIDGE_LIBRARY console_bridge REQUIRED)

# UB aborts (a report that only prints would not fail the run); the code under test gets the
# coverage instrumentation without libFuzzer's main.
set(sanitizers -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
add_compile_options(${sanitizers} -g -Wall -Wextra)

set(sources_under_test
  src/core/angles.cpp
  src/core/cubic_spline.cpp
  src/core/occupancy_grid.cpp
  src/core/robot_params.cpp
  src/core/serial_protocol.cpp
  src/core/spline_trajectory.cpp
  src/core/validation.cpp
  src/io/map_loader.cpp
  src/io/robot_description.cpp
  src/io/serial_motor_backend.cpp
  src/io/serial_port.cpp
  src/ros/trajectory_conversions.cpp
)
list(TRANSFORM sources_under_test PREPEND "${package_dir}/")
add_library(code_under_test STATIC ${sources_under_test})
target_compile_options(code_under_test PRIVATE -fsanitize=fuzzer-no-link)
target_include_directories(code_under_test PUBLIC ${package_dir}/include)
target_include_directories(code_under_test SYSTEM PUBLIC ${EIGEN3_INCLUDE_DIR} ${MESSAGE_INCLUDE_DIR}
  ${YAML_CPP_INCLUDE_DIR} ${urdfdom_INCLUDE_DIRS} ${SDL_INCLUDE_DIR} ${SDL_IMAGE_INCLUDE_DIRS})
target_link_libraries(code_under_test PUBLIC ${YAML_CPP_LIBRARIES} ${urdfdom_LIBRARIES} tinyxml2::tinyxml2
  ${SDL_IMAGE_LIBRARIES} ${SDL_LIBRARY} ${ROSTIME_LIBRARY} ${ROSCPP_SERIALIZATION_LIBRARY}
  ${CONSOLE_BRIDGE_LIBRARY} Threads::Threads)

# One executable per harness: fuzz_<name> from fuzz_<name>.cpp, its seeds in <name>/.
set(FUZZ_HARNESSES map_yaml moving_ai serial_protocol serial_backend trajectory_msg
  robot_description)
foreach(name ${FUZZ_HARNESSES})
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(fuzz_${name} code_under_test -fsanitize=fuzzer ${sanitizers})
endforeach()
# The list scripts/fuzz runs, so a harness added here is run without editing the script.
file(WRITE ${CMAKE_BINARY_DIR}/harnesses.txt "${FUZZ_HARNESSES}\n")
