#!/usr/bin/env bash
# install_space.sh WORKSPACE: `catkin_make install` of WORKSPACE, then, in an environment that
# knows only the install space (install/setup.bash, no devel space, no source tree):
#  - every launch file of install/share/diff_drive_nav/launch loads with its default arguments
#    and with the optional parts switched on, and each of its nodes resolves to one executable
#    under install/ (test/check_launch.py);
#  - demo.launch runs from it (no rviz, no video) with one goal: the summary of demo_mission
#    (the Python node and the diff_drive_nav.mission module, installed) says it was reached.
# Run by scripts/test; exit status 0 when all of it holds.
set -uo pipefail
here=$(cd "$(dirname "$0")" && pwd)
workspace=$(cd "$1" && pwd)
source "$here/../scripts/lib/workspace.sh"

echo "install_space: catkin_make install"
log=$(mktemp)
trap 'rm -f "$log"' EXIT
if ! build_workspace "$workspace" RelWithDebInfo install >"$log" 2>&1; then
  tail -n 30 "$log"; echo "install_space: catkin_make install failed"; exit 1
fi
prefix=$workspace/install

# The rest runs with only the install space sourced: nothing of devel/ or the source tree.
env -i PATH=/usr/bin:/bin HOME="$HOME" ROS_HOME="$ROS_HOME" LANG=C.UTF-8 \
  bash -s "$prefix" "$here/check_launch.py" <<'INNER'
set -uo pipefail
prefix=$1 check=$2
set +u; source "$prefix/setup.bash"; set -u
failed=0
launch=$prefix/share/diff_drive_nav/launch
[ "$(rospack find diff_drive_nav)" = "$prefix/share/diff_drive_nav" ] || {
  echo "install_space: rospack finds diff_drive_nav at $(rospack find diff_drive_nav)"; exit 1; }
for file in "$launch"/*.launch; do
  required=()
  [ "$(basename "$file")" = replay.launch ] && required=(bag:=some.bag)  # its one required arg
  /usr/bin/python3 "$check" "$prefix" "$file" "${required[@]}" || failed=1
done
/usr/bin/python3 "$check" "$prefix" "$launch/sim.launch" rviz:=true record:=true teleop:=true \
  teleop_keyboard:=true bag:=true || failed=1
/usr/bin/python3 "$check" "$prefix" "$launch/navigation.launch" rviz:=true bag:=true || failed=1
/usr/bin/python3 "$check" "$prefix" "$launch/sim.launch" sim_mode:=ideal autonomy:=false \
  || failed=1
[ "$failed" = 0 ] || { echo "install_space: a launch file does not resolve from install/"; exit 1; }

# demo.launch from install/, one short goal, on a port of its own.
port=$((20000 + RANDOM % 20000))
summary=$(mktemp)
timeout -s INT 150 roslaunch -p "$port" diff_drive_nav demo.launch record:=false rviz:=false \
  goals:="[[2.5, 1.0, 0.0]]" summary_file:="$summary" >"$summary.log" 2>&1
status=$?
if ! grep -q "goals reached: 1 / 1" "$summary" || ! grep -q "result: success" "$summary"; then
  tail -n 30 "$summary.log"
  echo "install_space: demo.launch from install/ (roslaunch status $status) did not reach its goal: $(cat "$summary")"
  rm -f "$summary" "$summary.log"; exit 1
fi
cat "$summary"
rm -f "$summary" "$summary.log"
echo "install_space: every launch file resolves under install/, demo.launch reached its goal from it"
INNER
