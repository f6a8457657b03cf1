#!/usr/bin/env bash
# two_machines.sh WORKSPACE: the robot and the workstation as two machines, each in a Linux
# network namespace of its own, joined by a veth pair; ROS_MASTER_URI and ROS_IP as on two real
# machines (README, "Robot and workstation"). Needs root (ip netns); exits 77 (skipped) with the
# reason when namespaces cannot be made. Run by scripts/test.
#
#   robot       10.213.1.1 (roscore, robot.launch + the fake motor board on a socat pty,
#               test/two_machines.py: the checks)
#   workstation 10.213.2.1 (map, planner, trajectory generator, controller, simulator)
#
# Each machine's address sits on its loopback and is routed over the veth link (10.213.0.1/30 -
# 10.213.0.2/30): cutting the link (ip link set ... down) then cuts only what crosses it, and
# each machine keeps talking to itself, as a real machine does when its cable is pulled. The
# addresses exist only inside the two namespaces; nothing outside them is touched. Both
# namespaces, and every process in them, are removed on exit, failure included.
set -uo pipefail
here=$(cd "$(dirname "$0")" && pwd)
workspace=$(cd "$1" && pwd)

skip() { echo "two_machines: skipped: $*"; exit 77; }
[ "$(id -u)" = 0 ] || skip "network namespaces need root (ip netns add); run scripts/test as root to test robot and workstation across a link"
command -v ip >/dev/null || skip "no ip command (iproute2)"
command -v socat >/dev/null || skip "no socat (scripts/install-deps installs it)"

tag=$$
robot_ns=ddn_robot_$tag
ws_ns=ddn_ws_$tag
robot_veth=ddnr$tag
ws_veth=ddnw$tag
robot_ip=10.213.1.1
ws_ip=10.213.2.1
port=11411  # each namespace has its own ports: no clash with a roscore outside
master=http://$robot_ip:$port
run_dir=$(mktemp -d)

stop_namespace() {
  local ns=$1 pids
  ip netns list 2>/dev/null | grep -qw "$ns" || return 0
  pids=$(ip netns pids "$ns" 2>/dev/null)
  [ -n "$pids" ] && kill -INT $pids 2>/dev/null
  for _ in $(seq 50); do
    [ -z "$(ip netns pids "$ns" 2>/dev/null)" ] && break
    sleep 0.1
  done
  pids=$(ip netns pids "$ns" 2>/dev/null)
  [ -n "$pids" ] && kill -KILL $pids 2>/dev/null
  ip netns del "$ns"
}
cleanup() {
  stop_namespace "$ws_ns"
  stop_namespace "$robot_ns"
  rm -rf "$run_dir"
}
trap cleanup EXIT
trap 'exit 1' INT TERM

if ! error=$(ip netns add "$robot_ns" 2>&1); then
  skip "cannot make a network namespace: $error"
fi
ip netns add "$ws_ns" || exit 1
in_robot() { ip netns exec "$robot_ns" "$@"; }
in_ws() { ip netns exec "$ws_ns" "$@"; }
set -e
ip link add "$robot_veth" type veth peer name "$ws_veth"
ip link set "$robot_veth" netns "$robot_ns"
ip link set "$ws_veth" netns "$ws_ns"
in_robot ip link set lo up
in_robot ip addr add "$robot_ip/32" dev lo
in_robot ip addr add 10.213.0.1/30 dev "$robot_veth"
in_robot ip link set "$robot_veth" up
in_ws ip link set lo up
in_ws ip addr add "$ws_ip/32" dev lo
in_ws ip addr add 10.213.0.2/30 dev "$ws_veth"
in_ws ip link set "$ws_veth" up
in_robot ip route add "$ws_ip/32" via 10.213.0.2 dev "$robot_veth"
in_ws ip route add "$robot_ip/32" via 10.213.0.1 dev "$ws_veth"
set +e

# machine NAMESPACE ADDRESS COMMAND...: COMMAND on that machine, with the workspace sourced.
machine() {
  local ns=$1 address=$2
  shift 2
  ip netns exec "$ns" env ROS_MASTER_URI="$master" ROS_IP="$address" ROS_HOME="$ROS_HOME" \
    bash -c 'set +u; source "$0/devel/setup.bash"; exec "$@"' "$workspace" "$@"
}

machine "$robot_ns" "$robot_ip" roscore -p "$port" >"$run_dir/roscore.log" 2>&1 &
machine "$robot_ns" "$robot_ip" roslaunch --wait "$here/two_machines_robot.launch" \
  link_dir:="$run_dir/link" >"$run_dir/robot.log" 2>&1 &
machine "$ws_ns" "$ws_ip" roslaunch --wait "$here/two_machines_workstation.launch" \
  >"$run_dir/workstation.log" 2>&1 &

# Cutting the link on the robot's side; restoring it brings back the route it took down.
link_down="ip link set dev $robot_veth down"
link_up="ip link set dev $robot_veth up && ip route replace $ws_ip/32 via 10.213.0.2 dev $robot_veth"
machine "$robot_ns" "$robot_ip" timeout 240 /usr/bin/python3 "$here/two_machines.py" \
  --link-down "$link_down" --link-up "$link_up" 2>&1 | tee "$run_dir/test.log"
status=${PIPESTATUS[0]}
if [ "$status" -ne 0 ]; then
  echo "---- robot (last lines)"; tail -n 25 "$run_dir/robot.log"
  echo "---- workstation (last lines)"; tail -n 25 "$run_dir/workstation.log"
  echo "two_machines: FAILED (status $status): $(grep FAILED "$run_dir/test.log" | head -n 1)"
  exit 1
fi
echo "two_machines: goal across the link, stop on a cut link, goal after it came back: passed"
