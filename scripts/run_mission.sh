#!/usr/bin/env bash
# The README's main command: installs what is missing, builds, and flies the default simulated mission headless:
# launch/mission.launch on maps/paper_room (rendered camera -> ArUco detector -> EKF -> switching controller on the
# belief, flown by mission_executive along the MDP-R1 policy) from state 0 (0, 0) across the central wall to state
# 19 (0.6, 5.4), facing the north wall. A bag is recorded to results/mission.bag and the mission client's summary
# line (outcome, flight time, ground-truth final error, bag) is printed. Exit 0 only on SUCCESS.
# Extra arguments go to roslaunch (e.g. seed:=7 goal:=24 algorithm:=astar real_time_factor:=1.0
# ideal_observations:=true). Any map: map_file:=/path/m.yaml goal_xy:=x,y[,theta] [start_xy:=x,y] flies there, its
# roadmap and markers generated unless given (marker_map_file:=, roadmap_file:=; docs/own_map.md); with any of
# map_file, goal or goal_xy given, the paper_room defaults (start 0, goal 19 facing north) are not added. UAV_MDP_NAV_LAUNCH=localization.launch flies the old waypoint loop instead.
set -o pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
export PATH=/usr/bin:/bin:/usr/sbin:/sbin:$PATH
bash "$here/scripts/setup.sh" || exit 1

ws=${UAV_MDP_NAV_WS:-$here/.ws}
results=${UAV_MDP_NAV_RESULTS:-$here/results}
mkdir -p "$results"
launch_file=${UAV_MDP_NAV_LAUNCH:-mission.launch}
bag=$results/mission.bag
summary=$results/mission_summary.txt
rm -f "$summary"
# shellcheck disable=SC1091
source "$ws/install/setup.bash" || exit 1
export ROS_LOG_DIR=$ws/log/ros ROS_HOME=$ws/log/ros_home

if [ "$launch_file" != mission.launch ]; then
  echo "run_mission: $launch_file (log: $ws/log/mission_output.txt)"
  roslaunch uav_mdp_nav "$launch_file" real_time_factor:=2.0 record:=true bag:="$bag" summary_file:="$summary" "$@" \
    > "$ws/log/mission_output.txt" 2>&1
  cat "$summary" 2>/dev/null
  grep -q "summary: \([0-9]*\)/\1 waypoints reached" "$summary" 2>/dev/null
  exit $?
fi

own_mission=false
for arg in "$@"; do
  case $arg in map_file:=* | goal:=* | goal_xy:=*) own_mission=true ;; esac
done
if $own_mission; then
  mission_args=()
  echo "run_mission: mission.launch with $*, sim time at 2x (log: $ws/log/mission_output.txt)"
else
  mission_args=(start:=0 goal:=19 goal_theta:=1.5708)
  echo "run_mission: mission.launch on paper_room, state 0 -> 19 (mdp_r1), sim time at 2x (log: $ws/log/mission_output.txt)"
fi
# 300 rollouts per hop with Table I's belief error (0.08 m, 3 s), so R1 has risks to weigh (at the default 0.05 m
# every paper_room hop is p = 1.000 and R1's choice among equal routes is arbitrary). The first run estimates the
# roadmap (under a second on 2 cores), later runs read the cache.
roslaunch uav_mdp_nav mission.launch "${mission_args[@]}" algorithm:=mdp_r1 \
  samples:=300 belief_position_std_m:=0.08 belief_correlation_time_s:=3.0 real_time_factor:=2.0 record:=true bag:="$bag" summary_file:="$summary" "$@" \
  > "$ws/log/mission_output.txt" 2>&1
sed 's/\x1b\[[0-9;]*m//g' "$ws/log/mission_output.txt" |
  grep -E "^map_bundle: |mission_executive: (.* plan |hop |SUCCESS|HOLDING|localization back|[A-Z_]+ \([0-9]+\))" |
  sed 's/^.*mission_executive: /  /' | awk '!/^map_bundle: / || !seen[$0]++'
if [ ! -s "$summary" ]; then
  tail -n 30 "$ws/log/mission_output.txt"
  echo "run_mission: the mission did not finish (no summary written)" >&2
  exit 1
fi
cat "$summary"
echo "bag: $bag ($(rosbag info "$bag" 2>/dev/null | grep -E '^(duration|messages):' | tr -s ' ' | paste -sd ' '))"
grep -q "^mission: SUCCESS " "$summary"
