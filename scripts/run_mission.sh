#!/usr/bin/env bash
# The README's main command: installs what is missing, builds, and runs the default simulated flight headless.
# Until the mission executive exists this is the waypoint job on the EKF belief (launch/localization.launch):
# rendered camera -> ArUco detector -> EKF -> switching controller flying config/localization_waypoints.yaml in
# paper_room; a bag is recorded and the final ground-truth errors are printed.
# Extra arguments go to roslaunch (e.g. seed:=7 real_time_factor:=1.0 ideal_observations:=true).
set -o pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
export PATH=/usr/bin:/bin:/usr/sbin:/sbin:$PATH
bash "$here/scripts/setup.sh" || exit 1

ws=${UAV_MDP_NAV_WS:-$here/.ws}
results=${UAV_MDP_NAV_RESULTS:-$here/results}
mkdir -p "$results"
launch_file=${UAV_MDP_NAV_LAUNCH:-localization.launch}
bag=$results/mission.bag
summary=$results/mission_summary.txt
rm -f "$summary"
# shellcheck disable=SC1091
source "$ws/install/setup.bash" || exit 1
export ROS_LOG_DIR=$ws/log/ros ROS_HOME=$ws/log/ros_home

echo "run_mission: $launch_file, flying the default waypoints on sim time (log: $ws/log/mission_output.txt)"
roslaunch uav_mdp_nav "$launch_file" real_time_factor:=2.0 record:=true bag:="$bag" summary_file:="$summary" "$@" \
  > "$ws/log/mission_output.txt" 2>&1
sed 's/\x1b\[[0-9;]*m//g' "$ws/log/mission_output.txt" | grep -E "waypoint_follower: waypoint [0-9]+ (reached|TIMED)" |
  sed 's/^.*waypoint_follower: /  /'
if [ ! -s "$summary" ]; then
  tail -n 30 "$ws/log/mission_output.txt"
  echo "run_mission: the flight did not finish (no summary written)" >&2
  exit 1
fi
cat "$summary"
echo "bag: $bag ($(rosbag info "$bag" 2>/dev/null | grep -E '^(duration|messages):' | tr -s ' ' | paste -sd ' '))"
grep -q "summary: \([0-9]*\)/\1 waypoints reached" "$summary"
