#!/usr/bin/env bash
# Checks that the package builds and installs with catkin_make as well as with colcon: a temporary catkin workspace
# whose src/uav_mdp_nav links to this repository, `catkin_make` then `catkin_make install`, then the installed
# `plan --help` with only install/setup.bash sourced (a clean environment: no devel space, no colcon workspace).
# With --keep the workspace stays (its path is printed); otherwise it is removed. Exit 0 only if all three pass.
# Not part of scripts/run_tests.sh (a second full build); docs/install.md. Needs the Debian packages of setup.sh.
# Usage: scripts/check_catkin_make.sh [--keep]
set -euo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
export PATH=/usr/bin:/bin:/usr/sbin:/sbin:$PATH  # Debian's python3 (with catkin_pkg) before any pyenv one
keep=false
[ "${1:-}" = --keep ] && keep=true

ws=$(mktemp -d "${TMPDIR:-/tmp}/uav_mdp_nav_catkin_make.XXXXXX")
$keep || trap 'rm -rf "$ws"' EXIT
mkdir -p "$ws/src"
ln -s "$here" "$ws/src/uav_mdp_nav"
log=$ws/catkin_make.log
# The same layout relative to the build directory as colcon's workspace (build/uav_mdp_nav, src/uav_mdp_nav), so
# ccache finds the objects scripts/setup.sh compiled.
export CCACHE_BASEDIR=$ws
start=$(date +%s)
cd "$ws"
step() {
  echo "check_catkin_make: $1"
  shift
  if ! "$@" >> "$log" 2>&1; then
    tail -n 40 "$log"
    echo "check_catkin_make: FAILED: $*  (log: $log)" >&2
    exit 1
  fi
}
cmake_args=(-DCMAKE_BUILD_TYPE=Release -DPYTHON_EXECUTABLE=/usr/bin/python3 -DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
step "catkin_make in $ws" catkin_make "${cmake_args[@]}"
step "catkin_make install" catkin_make install "${cmake_args[@]}"
step "install/lib/uav_mdp_nav/plan --help with only install/setup.bash sourced" \
  env -i PATH=/usr/bin:/bin HOME="$ws" /bin/bash -c \
  "source '$ws/install/setup.bash' && '$ws/install/lib/uav_mdp_nav/plan' --help"
if [ -n "$(find "$ws/install" -type l -print -quit)" ]; then
  echo "check_catkin_make: FAILED: the install space holds symlinks: $(find "$ws/install" -type l | head -n 3)" >&2
  exit 1
fi
echo "check_catkin_make: OK in $(($(date +%s) - start)) s (catkin_make, catkin_make install, plan --help)"
$keep && echo "check_catkin_make: workspace kept in $ws"
exit 0
