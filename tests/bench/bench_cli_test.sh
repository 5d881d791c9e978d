#!/usr/bin/env bash
# autochair-bench: suite dispatch, the JSON report's shape, and bad arguments.
set -uo pipefail
bin=${1:?usage: bench_cli_test.sh path/to/autochair-bench}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

# To a file first: grep -q quits at the first match, and a writer then dies of SIGPIPE.
"$bin" --help > "$work/help.txt"
grep -q 'runtime' "$work/help.txt" || fail "--help does not list the runtime suite"
"$bin" runtime --ticks 20000 --repetitions 3 --seed 4 --json "$work/out.json" > "$work/table" \
  || fail "runtime suite failed"
grep -q 'ticks_per_s' "$work/table" || fail "table lacks ticks_per_s"
python3 - "$work/out.json" <<'PY' || fail "JSON report has the wrong shape"
import json, sys
r = json.load(open(sys.argv[1]))
assert set(r) == {"suite", "metrics", "cases"}, r
assert r["suite"] == "runtime"
assert r["metrics"]["ticks_per_s"] > 0
assert isinstance(r["cases"], list)
PY
"$bin" sim --seconds 3 --seed 2 --json "$work/sim.json" > /dev/null || fail "sim suite failed"
python3 - "$work/sim.json" <<'PY' || fail "sim report lacks its metrics"
import json, sys
m = json.load(open(sys.argv[1]))["metrics"]
for k in ("realtime_factor", "camera_frame_ms_median", "camera_frame_ms_p99"):
    assert m[k] > 0, k
assert m["frames"] >= 29, m
PY
"$bin" perception --world apartment --frames 5 --json "$work/perception.json" > /dev/null \
  || fail "perception suite failed"
python3 - "$work/perception.json" <<'PY' || fail "perception report lacks its metrics"
import json, sys
m = json.load(open(sys.argv[1]))["metrics"]
for k in ("median_ms", "p99_ms", "reference_median_ms", "speedup_vs_reference", "fullres_median_ms",
          "octomap_median_ms", "obstacle_recall", "obstacle_precision", "dropoff_recall",
          "ground_false_obstacle_rate"):
    assert k in m, k
assert 0 < m["obstacle_recall"] <= 1 and m["failed_frames"] == 0, m
PY
maps_dir="$(cd "$(dirname "$0")/../../.." && pwd)/shared/data/maps"
if [ -f "$maps_dir/freiburg-079.yaml" ]; then
  "$bin" plan --map "$maps_dir/freiburg-079.yaml" --pairs 5 --seed 3 --json "$work/plan.json" \
    > /dev/null || fail "plan suite failed"
  python3 - "$work/plan.json" <<'PY' || fail "plan report lacks its metrics"
import json, sys
m = json.load(open(sys.argv[1]))["metrics"]
for k in ("pairs", "feasible_pairs", "success_rate", "median_ms", "p95_ms", "max_ms",
          "reference_median_ms", "speedup_vs_reference", "length_ratio_mean", "min_clearance_m"):
    assert k in m, k
assert m["pairs"] == 5 and 0 <= m["success_rate"] <= 1, m
PY
else
  echo "skipping the plan suite: no shared maps at $maps_dir"
fi
"$bin" server --seconds 1 --seed 5 --json "$work/server.json" > /dev/null || fail "server suite failed"
python3 - "$work/server.json" <<'PY' || fail "server report lacks its metrics"
import json, sys
r = json.load(open(sys.argv[1]))
m = r["metrics"]
assert set(m) == {"livez_rps", "status_p99_ms", "ws_clients", "ws_latency_p99_ms", "rss_mb"}, m
assert 0 <= m["ws_clients"] <= 50 and m["rss_mb"] > 0, m
phases = {c["phase"]: c for c in r["cases"]}
assert set(phases) == {"livez", "status", "ws", "memory"}, phases
# The bench lifts the rate limiter: every answer is a 200.
assert phases["livez"]["non_200"] == 0 and phases["status"]["non_200"] == 0, phases
PY
"$bin" server --seconds 0 2>/dev/null && fail "server suite accepted --seconds 0"
"$bin" plan --pairs 5 2>/dev/null && fail "plan without --map accepted"
"$bin" plan --map /nonexistent/map.yaml 2>/dev/null && fail "missing map accepted"
"$bin" sim --world no-such-world 2>/dev/null && fail "unknown world accepted"
"$bin" nosuch 2>/dev/null && fail "unknown suite accepted"
"$bin" runtime --bogus 1 2>/dev/null && fail "unknown option accepted"
"$bin" runtime --ticks abc 2>/dev/null && fail "bad number accepted"
echo '{"runtime": {"control_hz": 0}}' > "$work/bad.json"
"$bin" runtime --config "$work/bad.json" 2>/dev/null && fail "bad config accepted"
"$bin" runtime --ticks 1000 --repetitions 1 --json /nonexistent/dir/out.json >/dev/null 2>&1 \
  && fail "unwritable --json accepted"

if [ $failures -ne 0 ]; then echo "$failures check(s) failed"; exit 1; fi
echo "autochair-bench command-line checks passed"
