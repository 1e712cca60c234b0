#!/usr/bin/env bash
# Fuzzes every file parser of the core with libFuzzer (clang-14, libfuzzer-14-dev): the map YAML, the map image,
# the roadmap, the marker map, the transitions file, the transition cache's files, the parts of a sharded estimate
# and the nodes' parameters (fuzz/*.cpp). Each target starts from the shipped files as
# its seed corpus and must, for every input, return or throw an error naming the file; a crash, a sanitizer report
# (ASan, UBSan), an unclear error, a hang past --timeout or memory past 2 GiB is a finding, kept under
# <build>/artifacts/. Deterministic: libFuzzer's -seed is fixed. docs/fuzzing.md has the figures and the commands.
# Usage: scripts/fuzz_parsers.sh [--runs N] [--timeout S] [--junit FILE] [--build-dir DIR]
#   --runs N       inputs per target (default 20000, the figures in docs/fuzzing.md; scripts/run_tests.sh runs 3000)
#   --timeout S    one input longer than this is a hang (default 10 s)
#   --junit FILE   also write one JUnit test case per target (for scripts/count_test_results.py)
#   --build-dir D  where the clang build, the corpora and the artifacts go (default <workspace>/build/fuzz)
set -euo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
export PATH=/usr/bin:/bin:/usr/sbin:/sbin:$PATH
runs=20000
timeout=10
junit=""
build=${UAV_MDP_NAV_WS:-$here/.ws}/build/fuzz
while [ $# -gt 0 ]; do
  case "$1" in
    --runs) runs=${2:?--runs needs a number}; shift ;;
    --timeout) timeout=${2:?--timeout needs seconds}; shift ;;
    --junit) junit=${2:?--junit needs a file}; shift ;;
    --build-dir) build=${2:?--build-dir needs a directory}; shift ;;
    *) echo "fuzz_parsers: unknown argument $1 (usage: fuzz_parsers.sh [--runs N] [--timeout S] [--junit FILE]" \
            "[--build-dir DIR])" >&2
       exit 2 ;;
  esac
  shift
done
case "$runs" in '' | *[!0-9]*) echo "fuzz_parsers: --runs must be a positive integer, not '$runs'" >&2; exit 2 ;; esac

targets=(fuzz_map_yaml fuzz_map_image fuzz_roadmap fuzz_marker_map fuzz_transitions fuzz_cache_files
         fuzz_transitions_parts fuzz_params)
results=()  # "target|runs|failure message or empty|seconds"

write_junit() {
  [ -n "$junit" ] || return 0
  mkdir -p "$(dirname "$junit")"
  local failures=0 body="" entry name count failure seconds message
  for entry in "${results[@]}"; do
    IFS='|' read -r name count failure seconds <<< "$entry"
    body+="  <testcase classname=\"fuzz_parsers\" name=\"$name\" time=\"$seconds\">"
    if [ -n "$failure" ]; then
      failures=$((failures + 1))
      message=$(printf '%s' "$failure" | sed -e 's/&/\&amp;/g' -e 's/</\&lt;/g' -e 's/"/\&quot;/g')
      body+="<failure message=\"$message\"/>"
    fi
    body+="</testcase>"$'\n'
  done
  printf '<?xml version="1.0" encoding="UTF-8"?>\n<testsuite name="fuzz_parsers" tests="%d" failures="%d">\n%s</testsuite>\n' \
    "${#results[@]}" "$failures" "$body" > "$junit"
}

fail_all() {  # the build or the seeds failed: every target fails with this message
  local target
  results=()
  for target in "${targets[@]}"; do results+=("$target|0|$1|0"); done
  write_junit
  echo "fuzz_parsers: $1" >&2
  exit 1
}

# ---------------------------------------------------------------- build (clang, ccache as in setup.sh)
mkdir -p "$build"
export CCACHE_BASEDIR="$here"
if ! { CXX=clang++-14 cmake -S "$here/fuzz" -B "$build/cmake" -DCMAKE_CXX_COMPILER_LAUNCHER=ccache \
         > "$build/cmake.log" 2>&1 &&
       cmake --build "$build/cmake" -j "$(nproc)" > "$build/build.log" 2>&1; }; then
  tail -20 "$build/build.log" "$build/cmake.log" 2>/dev/null >&2 || true
  fail_all "the fuzz targets did not build (log: $build/build.log)"
fi

# ---------------------------------------------------------------- seed corpora from the shipped files
seeds=$build/seeds
rm -rf "$seeds"
for target in "${targets[@]}"; do mkdir -p "$seeds/$target"; done
# Seeds up to 16 KB only: libFuzzer mutates small inputs far faster, and the large maps add no new structure.
small() { [ "$(stat -c %s "$1")" -le 16384 ]; }
for yaml in "$here"/maps/*.yaml; do
  name=$(basename "$yaml" .yaml)
  case "$name" in
    *_markers) small "$yaml" && cp "$yaml" "$seeds/fuzz_marker_map/" ;;
    *_roadmap) small "$yaml" && cp "$yaml" "$seeds/fuzz_roadmap/" ;;
    # The map target's image is map.pgm beside the fuzzed YAML.
    *) sed -e 's/^image:.*/image: map.pgm/' "$yaml" > "$seeds/fuzz_map_yaml/$name.yaml" ;;
  esac
done
cp "$here/fuzz/seeds/mini_roadmap.yaml" "$seeds/fuzz_roadmap/"
printf 'P5\n8 6\n255\n' > "$seeds/fuzz_map_image/binary.pgm"
head -c 48 /dev/zero | tr '\0' '\376' >> "$seeds/fuzz_map_image/binary.pgm"
printf 'P2\n4 3\n255\n0 0 254 254\n254 205 205 0\n254 254 254 254\n' > "$seeds/fuzz_map_image/ascii.pgm"
# A transitions file as plan writes it, phase tables included (the installed plan, or the devel one).
plan_bin=$(command -v plan 2>/dev/null || true)
[ -n "$plan_bin" ] || plan_bin=${UAV_MDP_NAV_WS:-$here/.ws}/build/uav_mdp_nav/devel/lib/uav_mdp_nav/plan
if ! "$plan_bin" --map "$here/maps/paper_room.yaml" --roadmap "$here/fuzz/seeds/mini_roadmap.yaml" --start 0 \
       --goal 6 --samples 8 --no-cache --quiet \
       --write-transitions "$seeds/fuzz_transitions/mini_transitions.yaml" > "$build/plan.log" 2>&1; then
  fail_all "plan could not write the transitions seed (log: $build/plan.log)"
fi
# The cache's two files and the two parts of a sharded estimate of the mini roadmap, as plan writes them, their
# phase-cell lists cut to one cell (seeds up to 16 KB; the structure is all there). The parts target reads one part
# a line: a seed of both parts reaches the checks between parts.
scratch=$build/plan_output
rm -rf "$scratch"
mini=(--map "$here/maps/paper_room.yaml" --roadmap "$here/fuzz/seeds/mini_roadmap.yaml" --samples 8 --quiet)
if ! "$plan_bin" "${mini[@]}" --start 0 --goal 6 --cache-dir "$scratch/cache" >> "$build/plan.log" 2>&1 ||
   ! "$plan_bin" "${mini[@]}" --no-cache --shard 0/2 --write-transitions "$scratch/part0.json" >> "$build/plan.log" 2>&1 ||
   ! "$plan_bin" "${mini[@]}" --no-cache --shard 1/2 --write-transitions "$scratch/part1.json" >> "$build/plan.log" 2>&1
then
  fail_all "plan could not write the cache and part seeds (log: $build/plan.log)"
fi
trim_seed() {  # <json file>: one line, each phase-cell list and the extra's lists cut to their first element
  python3 - "$1" <<'PY'
import json, sys
def first_only(value):
    if isinstance(value, list):
        return [first_only(v) for v in value[:1]]
    if isinstance(value, dict):
        return {k: first_only(v) for k, v in value.items()}
    return value
def hop(h):
    return {k: first_only(v) if k in ("turn_after", "final_align_after") else v for k, v in h.items()}
root = json.load(open(sys.argv[1]))
hops = root["hops"]
root["hops"] = {k: hop(v) for k, v in hops.items()} if isinstance(hops, dict) else [hop(h) for h in hops]
if "extra" in root:
    root["extra"] = first_only(root["extra"])
print(json.dumps(root, separators=(",", ":")))
PY
}
for file in "$scratch"/cache/*.json; do
  trim_seed "$file" > "$seeds/fuzz_cache_files/$(basename "$file")"
done
trim_seed "$scratch/part0.json" > "$seeds/fuzz_transitions_parts/part0.json"
{ cat "$seeds/fuzz_transitions_parts/part0.json"; trim_seed "$scratch/part1.json"; } \
  > "$seeds/fuzz_transitions_parts/both_parts.json"
# The nodes' parameter files, as roslaunch loads them into each node's namespace.
for yaml in "$here"/config/*.yaml; do small "$yaml" && cp "$yaml" "$seeds/fuzz_params/"; done

# ---------------------------------------------------------------- fuzz
mkdir -p "$build/artifacts"
total=0
failed=0
for target in "${targets[@]}"; do
  corpus=$build/corpus/$target
  mkdir -p "$corpus"
  log=$build/$target.log
  start=$(date +%s)
  status=0
  "$build/cmake/$target" -runs="$runs" -seed=1 -timeout="$timeout" -rss_limit_mb=2048 -max_len=32768 \
    -print_final_stats=1 -artifact_prefix="$build/artifacts/$target-" "$corpus" "$seeds/$target" \
    > "$log" 2>&1 || status=$?
  seconds=$(( $(date +%s) - start ))
  done_runs=$(sed -n 's/^Done \([0-9]*\) runs.*/\1/p' "$log" | tail -1)
  failure=""
  if [ "$status" -ne 0 ] || [ -z "$done_runs" ]; then
    # Stopped at a finding: the last status line's input count.
    done_runs=$(sed -n 's/^#\([0-9]*\).*/\1/p' "$log" | tail -1)
    artifact=$(ls -t "$build/artifacts/$target-"* 2>/dev/null | head -1 || true)
    reason=$(grep -m1 -E "^==[0-9]+==ERROR|^fuzz: |deadly signal|ALARM|out-of-memory|runtime error" "$log" || true)
    failure="finding after ${done_runs:-?} runs: ${reason:-exit $status} (input: ${artifact:-none}; log: $log)"
    failed=$((failed + 1))
  fi
  total=$((total + ${done_runs:-0}))
  results+=("$target|${done_runs:-0}|$failure|$seconds")
  echo "fuzz_parsers: $target: ${done_runs:-0} runs in ${seconds} s, ${failure:-no finding}"
done
write_junit
echo "fuzz_parsers: $total inputs over ${#targets[@]} parsers, $failed with a finding"
[ "$failed" -eq 0 ]
