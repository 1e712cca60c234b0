#!/usr/bin/env bash
# The fault and load suite (docs/fault_suite.md): every file parser under libFuzzer (scripts/fuzz_parsers.sh), the
# fault and load rostests, and with --long one mission rostest run many times in a row, counting its flakes.
# Ends with "fault_suite: N passed, M failed" and a non-zero status when anything failed.
# Usage: scripts/fault_suite.sh [--short | --long] [--repeats N] [--repeat-test FILE] [--port P] [--log-dir DIR]
#                               [--no-fuzz] [--no-fault-tests]
#   --short            3,000 fuzz inputs per parser and the fault rostests once (the default)
#   --long             20,000 fuzz inputs per parser (the figures), the rostests, and --repeats runs of --repeat-test
#   --repeats N        how often --long runs the repeated rostest (default 50)
#   --repeat-test F    the repeated rostest, in test/rostest/ or a path (default mission_goal_frames.test, the
#                      shortest mission rostest)
#   --port P           the ROS master port of the rostests (default 11467; one rostest at a time)
#   --log-dir DIR      logs and the summary (default <workspace>/log/fault_suite)
#   --no-fuzz          skip the fuzzing
#   --no-fault-tests   skip the fault rostests (with --long: the repeats only)
# Needs the built workspace (scripts/setup.sh; UAV_MDP_NAV_WS as there).
set -o pipefail  # not -u: ROS setup scripts read unset variables
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
export PATH=/usr/bin:/bin:/usr/sbin:/sbin:$PATH
ws=${UAV_MDP_NAV_WS:-$here/.ws}
mode=short
repeats=50
repeat_test=mission_goal_frames.test
port=11467
fuzz=1
fault_rostests=1
logs=$ws/log/fault_suite
while [ $# -gt 0 ]; do
  case "$1" in
    --short) mode=short ;;
    --long) mode=long ;;
    --repeats) repeats=${2:?--repeats needs a number}; shift ;;
    --repeat-test) repeat_test=${2:?--repeat-test needs a .test file}; shift ;;
    --port) port=${2:?--port needs a number}; shift ;;
    --log-dir) logs=${2:?--log-dir needs a directory}; shift ;;
    --no-fuzz) fuzz=0 ;;
    --no-fault-tests) fault_rostests=0 ;;
    *) echo "fault_suite: unknown argument $1 (usage: fault_suite.sh [--short | --long] [--repeats N]" \
            "[--repeat-test FILE] [--port P] [--log-dir DIR] [--no-fuzz] [--no-fault-tests])" >&2
       exit 2 ;;
  esac
  shift
done
case "$repeats" in '' | *[!0-9]*) echo "fault_suite: --repeats must be a non-negative integer, not '$repeats'" >&2; exit 2 ;; esac
case "$port" in '' | *[!0-9]*) echo "fault_suite: --port must be a port number, not '$port'" >&2; exit 2 ;; esac

# The fault rostests: a node lost, faults injected into the sim and the mission, floods of commands and images,
# sim time jumping back.
fault_tests=(mission_node_loss.test sim_faults.test mission_faults.test load_floods.test clock_jump.test)

mkdir -p "$logs"
summary=$logs/summary.txt
: > "$summary"
passed=0
failed=0
note() { echo "fault_suite: $*" | tee -a "$summary"; }

# ---------------------------------------------------------------- fuzz
if [ "$fuzz" -eq 1 ]; then
  runs=3000
  [ "$mode" = long ] && runs=20000
  if bash "$here/scripts/fuzz_parsers.sh" --runs "$runs" --junit "$logs/fuzz_parsers.xml" > "$logs/fuzz.log" 2>&1; then
    passed=$((passed + 1))
  else
    failed=$((failed + 1))
  fi
  grep '^fuzz_parsers:' "$logs/fuzz.log" | sed 's/^/fault_suite: /' | tee -a "$summary"
fi

# ---------------------------------------------------------------- rostests
# shellcheck disable=SC1091
# The devel space, as colcon test runs the rostests: rostest finds the test nodes in the package's source.
devel=$ws/build/uav_mdp_nav/devel/setup.bash
source "$devel" || { note "cannot source $devel (build first: scripts/setup.sh)"; exit 1; }
export ROS_MASTER_URI=http://localhost:$port
export ROS_LOG_DIR=$logs/ros ROS_HOME=$logs/ros_home

run_rostest() {  # <file in test/rostest, or a path> <log>: the rostest's status (its result XML under $logs/results)
  local file=$1
  case "$file" in */*) ;; *) file=$here/test/rostest/$file ;; esac
  timeout 1800 rostest --results-base-dir "$logs/results" "$file" > "$2" 2>&1
}

[ "$fault_rostests" -eq 1 ] || fault_tests=()
for test in "${fault_tests[@]}"; do
  start=$(date +%s)
  if run_rostest "$test" "$logs/${test%.test}.log"; then
    passed=$((passed + 1))
    note "$test passed in $(( $(date +%s) - start )) s"
  else
    failed=$((failed + 1))
    note "$test FAILED in $(( $(date +%s) - start )) s (log: $logs/${test%.test}.log)"
  fi
done

# ---------------------------------------------------------------- repeats
if [ "$mode" = long ] && [ "$repeats" -gt 0 ]; then
  flakes=0
  durations=()
  for run in $(seq 1 "$repeats"); do
    start=$(date +%s)
    log=$logs/repeat_$(basename "${repeat_test%.test}")_$run.log
    if run_rostest "$repeat_test" "$log"; then
      rm -f "$log"  # the passing runs' logs: only the failures are kept
    else
      flakes=$((flakes + 1))
      note "$repeat_test run $run of $repeats FAILED (log: $log)"
    fi
    durations+=($(( $(date +%s) - start )))
    echo "fault_suite: $repeat_test run $run of $repeats: $((run - flakes)) passed so far (${durations[-1]} s)"
  done
  sorted=$(printf '%s\n' "${durations[@]}" | sort -n)
  note "$repeat_test: $repeats runs, $((repeats - flakes)) passed, $flakes flakes (run time s: min" \
       "$(echo "$sorted" | head -1), median $(echo "$sorted" | sed -n "$(( (repeats + 1) / 2 ))p"), max" \
       "$(echo "$sorted" | tail -1))"
  if [ "$flakes" -eq 0 ]; then passed=$((passed + 1)); else failed=$((failed + 1)); fi
fi

note "$passed passed, $failed failed (summary: $summary)"
[ "$failed" -eq 0 ]
