#!/usr/bin/env bash
# Checks that the package builds and installs with catkin_make as well as with colcon: a fresh catkin workspace
# (.ws_catkin_make/, or UAV_MDP_NAV_CATKIN_WS) whose src/uav_mdp_nav links to this repository, `catkin_make`, then
# `catkin_make install`, then the installed `plan --help` with only install/setup.bash sourced, then
# test/install/test_install_space.py on that install space (no symlinks, every launch file resolved, a short
# mission). Each step runs in a clean environment (env -i: no colcon workspace, no devel space sourced).
# Exit 0 only if every step passes. scripts/run_tests.sh runs it after colcon test (--junit); docs/install.md.
# Usage: scripts/check_catkin_make.sh [--keep] [--junit FILE]
#   --keep        leave the workspace in place after a pass too (a failed run always does; the next run removes it)
#   --junit FILE  also write the outcome as one JUnit test case (for scripts/count_test_results.py)
set -euo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
keep=false
junit=""
while [ $# -gt 0 ]; do
  case "$1" in
    --keep) keep=true ;;
    --junit) junit=${2:?--junit needs a file}; shift ;;
    *) echo "check_catkin_make: unknown argument $1 (usage: check_catkin_make.sh [--keep] [--junit FILE])" >&2
       exit 2 ;;
  esac
  shift
done

# Laid out like colcon's .ws/ (src/uav_mdp_nav links to the repository, the package's build and devel directories in
# build/uav_mdp_nav/): ccache, with the repository as its base directory as in setup.sh, then sees the same
# relative paths and reuses the objects setup.sh compiled.
ws=${UAV_MDP_NAV_CATKIN_WS:-$here/.ws_catkin_make}
log=$ws/catkin_make.log
clean_env=(env -i PATH=/usr/bin:/bin:/usr/sbin:/sbin HOME="$HOME" LANG=C.UTF-8 CCACHE_BASEDIR="$here"
  ${CCACHE_DIR:+CCACHE_DIR="$CCACHE_DIR"} ${TMPDIR:+TMPDIR="$TMPDIR"})
start=$(date +%s)
junit_written=false

write_junit() {  # write_junit FAILURE_MESSAGE ('' = passed)
  [ -n "$junit" ] || return 0
  mkdir -p "$(dirname "$junit")"
  local failure="" message
  message=$(printf '%s' "$1" | sed -e 's/&/\&amp;/g' -e 's/</\&lt;/g' -e 's/"/\&quot;/g')
  [ -z "$1" ] || failure="<failure message=\"$message\"/>"
  {
    echo '<?xml version="1.0" encoding="UTF-8"?>'
    printf '<testsuite name="check_catkin_make" tests="1" failures="%d">\n' "$([ -z "$1" ] && echo 0 || echo 1)"
    printf '  <testcase classname="check_catkin_make" name="catkin_make_install_space" time="%d">%s</testcase>\n' \
      "$(($(date +%s) - start))" "$failure"
    echo '</testsuite>'
  } > "$junit"
  junit_written=true
}
on_exit() {  # any exit without a written outcome (an unexpected error) is a failure too
  local status=$?
  [ $status = 0 ] || $junit_written || write_junit "check_catkin_make.sh stopped with status $status (log: $log)"
  if [ $status = 0 ] && ! $keep; then rm -rf "$ws"; fi  # a failed run keeps its workspace and log
}
trap on_exit EXIT
fail() {
  echo "check_catkin_make: FAILED: $1 (log: $log)" >&2
  write_junit "$1 (log: $log)"
  exit 1
}
step() {  # step DESCRIPTION COMMAND...
  echo "check_catkin_make: $1"
  local what=$1
  shift
  "${clean_env[@]}" "$@" >> "$log" 2>&1 || { tail -n 40 "$log"; fail "$what"; }
}

rm -rf "$ws"
mkdir -p "$ws/src"
ln -s "$here" "$ws/src/uav_mdp_nav"
cd "$ws"
cmake_args=(-DCMAKE_BUILD_TYPE=Release -DPYTHON_EXECUTABLE=/usr/bin/python3 -DCMAKE_CXX_COMPILER_LAUNCHER=ccache
  -DCATKIN_DEVEL_PREFIX="$ws/build/uav_mdp_nav/devel")
step "catkin_make in $ws" catkin_make "${cmake_args[@]}"
step "catkin_make install" catkin_make install "${cmake_args[@]}"
step "install/lib/uav_mdp_nav/plan --help with only install/setup.bash sourced" \
  /bin/bash -c "source '$ws/install/setup.bash' && '$ws/install/lib/uav_mdp_nav/plan' --help"
links=$(find "$ws/install" -type l | head -n 3)
[ -z "$links" ] || fail "the install space holds symlinks: $links"
step "test_install_space on $ws/install (no symlinks, the launch files, a short mission)" \
  /usr/bin/python3 "$here/test/install/test_install_space.py" --text --install-prefix "$ws/install"
write_junit ""
echo "check_catkin_make: OK in $(($(date +%s) - start)) s" \
  "(catkin_make, catkin_make install, plan --help, test_install_space)"
$keep && echo "check_catkin_make: workspace kept in $ws"
exit 0
