#!/usr/bin/env bash
# The rollout lanes' figures of docs/benchmarks.md in one session: bench_planning's closed-loop step rates (the lanes
# beside the scalar path and the scalar EKF path), the reference rollout benchmark (built as its README says, its
# steady clock read as the process's CPU time so that it reports CPU time like Google Benchmark), and the NumPy batch
# port. Usage: scripts/bench_lanes.sh [reference source dir, default ../shared/bench-reference]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
ws=${UAV_MDP_NAV_WS:-$root/.ws}
bench=$ws/build/uav_mdp_nav/devel/lib/uav_mdp_nav/bench_planning
reference_src=${1:-$root/../shared/bench-reference}
[[ -x $bench ]] || { echo "bench_lanes: no $bench (build the package first)" >&2; exit 1; }
[[ -f $reference_src/build.sh ]] || { echo "bench_lanes: no reference benchmark in $reference_src" >&2; exit 1; }
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT

bash "$reference_src/build.sh" "$out/reference" > /dev/null
# CLOCK_MONOTONIC (std::chrono::steady_clock) answered with CLOCK_PROCESS_CPUTIME_ID: the reference times its
# variants by wall clock, which a loaded machine stretches; its thr=1 lines are then one core's CPU time.
cat > "$out/cpu_clock.c" << 'EOF'
#define _GNU_SOURCE
#include <dlfcn.h>
#include <time.h>
int clock_gettime(clockid_t id, struct timespec* ts)
{
  static int (*real)(clockid_t, struct timespec*) = 0;
  if (!real)
    real = (int (*)(clockid_t, struct timespec*))dlsym(RTLD_NEXT, "clock_gettime");
  return real(id == CLOCK_MONOTONIC ? CLOCK_PROCESS_CPUTIME_ID : id, ts);
}
EOF
gcc -O2 -shared -fPIC "$out/cpu_clock.c" -o "$out/cpu_clock.so" -ldl

uptime
"$bench" --benchmark_filter='BM_StepsPaperRoom' --benchmark_repetitions=3 --benchmark_report_aggregates_only=true \
  2>&1 | grep -E '_median'
LD_PRELOAD="$out/cpu_clock.so" "$out/reference/mc" 1000 200 | grep -E 'SoA_SIMD_lanes +thr=1|xoshiro_boxmuller +thr=1'
/usr/bin/python3 "$root/scripts/bench_numpy_rollouts.py" --rollouts-scalar 2 --rollouts-batch 1000 --repeat 1 \
  | grep -E 'median'
uptime
