#!/usr/bin/env bash
# The README's test command: installs what is missing, builds, runs every gtest and rostest, and ends with
# "tests: N passed, M failed". Exit status is non-zero when any test failed or did not run.
set -o pipefail  # not -u: ROS and colcon setup scripts read unset variables
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
export PATH=/usr/bin:/bin:/usr/sbin:/sbin:$PATH  # Debian's python3 (with rospy, catkin_pkg) before any pyenv one
bash "$here/scripts/setup.sh" || { echo "tests: 0 passed, 1 failed (setup or build failed)"; exit 1; }

ws=${UAV_MDP_NAV_WS:-$here/.ws}
cd "$ws"
results=$ws/build/uav_mdp_nav/test_results
rm -rf "$results"
# shellcheck disable=SC1091
source "$ws/install/setup.bash" || { echo "tests: 0 passed, 1 failed (cannot source the workspace)"; exit 1; }
# ROS logs of the test nodes stay inside the workspace.
export ROS_LOG_DIR=$ws/log/ros ROS_HOME=$ws/log/ros_home
colcon test --event-handlers console_direct+ --return-code-on-test-failure \
  --ctest-args --output-on-failure > "$ws/log/test_output.txt" 2>&1
colcon_status=$?
echo "run_tests: full log in $ws/log/test_output.txt"
# catkin_make and catkin_make install in a workspace of their own, then the install-space test on that install space
# (about 2 minutes: ccache holds the objects colcon just compiled; docs/install.md).
bash "$here/scripts/check_catkin_make.sh" --junit "$results/uav_mdp_nav/check_catkin_make.xml" \
  > "$ws/log/check_catkin_make.txt" 2>&1
echo "run_tests: catkin_make check log in $ws/log/check_catkin_make.txt"
# Every file parser under libFuzzer, 3,000 inputs each (a few minutes; the figures in docs/fuzzing.md are the
# script's default 20,000).
bash "$here/scripts/fuzz_parsers.sh" --runs 3000 --junit "$results/uav_mdp_nav/fuzz_parsers.xml" \
  > "$ws/log/fuzz_parsers.txt" 2>&1
echo "run_tests: fuzz log in $ws/log/fuzz_parsers.txt"
/usr/bin/python3 "$here/scripts/count_test_results.py" "$results" "$colcon_status"
