# Sourced by scripts/build, scripts/test, scripts/demo and scripts/bench: where the catkin
# workspaces live and how they are built.
#
# The workspaces live OUTSIDE the package's folder, in $BUILD_ROOT: by default the folder
# <clone>_build beside the clone (e.g. ~/src/diff_drive_nav -> ~/src/diff_drive_nav_build), or
# wherever DIFF_DRIVE_NAV_BUILD_ROOT points. Each workspace's src/diff_drive_nav is a symlink to
# the clone. Inside the clone they would be found again by rosrun, which searches the whole
# package folder with `find -L`: through the symlink back to the clone it warns "File system
# loop detected", and the copies of a node in two workspaces make it ask which one to run.

# Debian's ROS tools need Debian's python3; a python3 earlier on PATH (pyenv, venv) lacks the
# ROS modules and breaks catkin's parse_package_xml.py.
export PATH=/usr/bin:/bin:$PATH

REPO_ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)

# default_build_root: <clone>_build beside the clone; when the clone's parent folder is not
# writable, a folder under ~/.cache named after the clone's path.
default_build_root() {
  local parent name
  parent=$(dirname "$REPO_ROOT")
  name=$(basename "$REPO_ROOT")
  if [ -d "$parent/${name}_build" ] || [ -w "$parent" ]; then
    echo "$parent/${name}_build"
  else
    echo "${XDG_CACHE_HOME:-$HOME/.cache}/diff_drive_nav/${name}_$(echo "$REPO_ROOT" | cksum | cut -d' ' -f1)"
  fi
}

BUILD_ROOT=${DIFF_DRIVE_NAV_BUILD_ROOT:-$(default_build_root)}
case "$(cd "$(dirname "$BUILD_ROOT")" 2>/dev/null && pwd)/$(basename "$BUILD_ROOT")/" in
  "$REPO_ROOT"/*)
    echo "workspace.sh: DIFF_DRIVE_NAV_BUILD_ROOT=$BUILD_ROOT is inside the package folder" \
      "$REPO_ROOT: rosrun would find the workspaces' binaries through it; choose a folder" \
      "outside" >&2
    return 2 2>/dev/null || exit 2 ;;
esac
if [ -d "$REPO_ROOT/.build" ]; then
  echo "workspace.sh: note: $REPO_ROOT/.build is a workspace folder of an older layout inside" \
    "the package; rosrun finds its binaries too (remove it: rm -rf .build)" >&2
fi
mkdir -p "$BUILD_ROOT"
BUILD_ROOT=$(cd "$BUILD_ROOT" && pwd)
# ROS logs and test output stay with the workspaces.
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
