# Sourced by scripts/build, scripts/test, scripts/demo and scripts/bench: where the catkin
# workspace lives and how it is built. The workspace sits in the ignored folder .build/ of the
# clone, with src/diff_drive_nav a symlink to the repository root, so a fresh clone builds with
# one command and nothing outside the clone is touched.

# Debian's ROS tools need Debian's python3; a python3 earlier on PATH (pyenv, venv) lacks the
# ROS modules and breaks catkin's parse_package_xml.py.
export PATH=/usr/bin:/bin:$PATH

REPO_ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
BUILD_ROOT=${DIFF_DRIVE_NAV_BUILD_ROOT:-$REPO_ROOT/.build}
# ROS logs and test output stay in the clone too.
export ROS_HOME=$BUILD_ROOT/ros_home
mkdir -p "$ROS_HOME"

# make_workspace NAME: creates $BUILD_ROOT/NAME/src/diff_drive_nav -> the repository.
make_workspace() {
  local workspace=$BUILD_ROOT/$1
  mkdir -p "$workspace/src"
  ln -sfn "$REPO_ROOT" "$workspace/src/diff_drive_nav"
  echo "$workspace"
}

# build_workspace WORKSPACE BUILD_TYPE [extra catkin_make arguments]
build_workspace() {
  local workspace=$1 build_type=$2
  shift 2
  (cd "$workspace" && catkin_make -DCMAKE_BUILD_TYPE="$build_type" \
    -DPYTHON_EXECUTABLE=/usr/bin/python3 -j"$(nproc)" "$@")
}
