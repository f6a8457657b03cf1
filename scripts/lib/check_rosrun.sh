#!/usr/bin/env bash
# check_rosrun.sh WORKSPACE: with WORKSPACE's devel space sourced, `rosrun diff_drive_nav
# controller` resolves exactly one executable, the workspace's, and neither rospack nor rosrun
# prints anything on stderr (no "File system loop detected", no "non-unique executable" menu).
# Exit status 0 when it does; the reason on stdout otherwise.
set -uo pipefail
workspace=$1
set +u
# shellcheck disable=SC1091
source "$workspace/devel/setup.bash"
set -u
errors=$(mktemp)
trap 'rm -f "$errors"' EXIT

expected=$workspace/devel/lib/diff_drive_nav/controller
package_dir=$(rospack find diff_drive_nav 2>"$errors")
if [ -s "$errors" ]; then
  echo "rospack find diff_drive_nav printed on stderr:"; cat "$errors"; exit 1
fi
[ "$package_dir" = "$workspace/src/diff_drive_nav" ] || {
  echo "rospack find diff_drive_nav gave '$package_dir', not $workspace/src/diff_drive_nav"; exit 1; }
# --prefix echo: rosrun's own search, then `echo PATH` instead of running the node. stdin from
# /dev/null: a "pick one" menu would otherwise wait for an answer.
found=$(rosrun --prefix echo diff_drive_nav controller </dev/null 2>"$errors")
if [ -s "$errors" ]; then
  echo "rosrun diff_drive_nav controller printed on stderr:"; cat "$errors"; exit 1
fi
[ "$found" = "$expected" ] || {
  echo "rosrun diff_drive_nav controller resolved '$found', not $expected"; exit 1; }
echo "rosrun diff_drive_nav controller -> $found (no warning)"
