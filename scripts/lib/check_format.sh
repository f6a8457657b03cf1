#!/usr/bin/env bash
# Checks that every tracked C/C++ file is formatted as .clang-format says (clang-format
# --dry-run -Werror): names each file that is not, and exits non-zero then. Fix with
#   git ls-files -z '*.c' '*.cc' '*.cpp' '*.h' '*.hpp' | xargs -0 clang-format -i
# Usage: check_format.sh [REPOSITORY]   (default: the clone this script is in)
set -uo pipefail
repo=${1:-$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)}
cd "$repo" || exit 1
if ! command -v clang-format >/dev/null 2>&1; then
  echo "check_format: clang-format is not installed (scripts/install-deps installs it)"
  exit 1
fi
mapfile -d '' files < <(git ls-files -z '*.c' '*.cc' '*.cpp' '*.h' '*.hpp')
if [ ${#files[@]} -eq 0 ]; then
  echo "check_format: no C/C++ file tracked in $repo"
  exit 1
fi
if ! report=$(clang-format --dry-run -Werror "${files[@]}" 2>&1); then
  echo "$report" | head -n 40
  mapfile -t unformatted < <(echo "$report" | sed -n 's/^\([^:]*\):[0-9]*:[0-9]*: error: .*clang-format.*/\1/p' | sort -u)
  echo "check_format: ${#unformatted[@]} of ${#files[@]} files not formatted:" \
    "${unformatted[*]} (clang-format -i them)"
  exit 1
fi
echo "check_format: ${#files[@]} files formatted as .clang-format says ($(clang-format --version))"
