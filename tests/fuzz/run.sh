#!/usr/bin/env bash
# tests/fuzz/run.sh [SECONDS]: builds the libFuzzer targets (clang, a build tree of their own)
# and fuzzes each for SECONDS (default 30) on a copy of its seed corpus, printing each target's
# executions. Fails when a target crashes, leaks, trips a sanitizer or cannot be built; the
# input that did it is kept in <fuzz build>/artifacts/<target>/ (tests/fuzz/README.md).
#
#   AUTOCHAIR_FUZZ_BUILD_DIR  the fuzz build tree (default: ${AUTOCHAIR_BUILD_DIR:-build}/fuzz),
#                             configured on first use, reused after
#   FUZZ_TARGETS              the targets to run (default: all six)
#   FUZZ_JOBS                 targets fuzzed at once (default: the number of cores)
#   FUZZ_ARGS                 extra libFuzzer flags, e.g. "-max_len=65536"
# The source corpus is never written to: new inputs land in the temporary copy.
set -euo pipefail
seconds=${1:-30}
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
build=${AUTOCHAIR_FUZZ_BUILD_DIR:-${AUTOCHAIR_BUILD_DIR:-$root/build}/fuzz}
targets=(${FUZZ_TARGETS:-http ws_message map_import world config serial})
jobs=${FUZZ_JOBS:-$(nproc)}
lock=/tmp/autochair-build.lock  # every build on this machine goes through it

if ! command -v clang++ >/dev/null; then
  echo "tests/fuzz/run.sh: clang++ not found (deploy/setup installs clang)" >&2
  exit 1
fi

started=$(date +%s)
if [ ! -f "$build/CMakeCache.txt" ]; then
  generator=()
  command -v ninja >/dev/null && generator=(-G Ninja)
  flock "$lock" cmake -S "$root" -B "$build" "${generator[@]}" -DCMAKE_BUILD_TYPE=Release \
    -DCMAKE_CXX_COMPILER=clang++ -DAUTOCHAIR_FUZZ=ON -DAUTOCHAIR_BUILD_TESTS=OFF >/dev/null
fi
if ! flock "$lock" cmake --build "$build" --target fuzz_targets --parallel "$(nproc)" \
    >"$build/fuzz_build.log" 2>&1; then
  tail -n 40 "$build/fuzz_build.log" >&2
  echo "tests/fuzz/run.sh: building the fuzz targets failed ($build/fuzz_build.log)" >&2
  exit 1
fi
built=$(date +%s)

work=$(mktemp -d "${TMPDIR:-/tmp}/autochair-fuzz.XXXXXX")
trap 'rm -rf "$work"' EXIT

# One target: its corpus copied, its temporary files (the HTTP target's database) in its own
# folder, its crash inputs kept under the build tree.
fuzz_one() {
  local t=$1 dir=$work/$1
  mkdir -p "$dir/corpus" "$dir/tmp" "$dir/artifacts"
  cp -R "$here/corpus/$t/." "$dir/corpus/"
  local rc=0
  # shellcheck disable=SC2086  # FUZZ_ARGS is a list of flags
  TMPDIR=$dir/tmp "$build/bin/${t}_fuzz" -max_total_time="$seconds" -print_final_stats=1 \
    -artifact_prefix="$dir/artifacts/" -close_fd_mask=1 ${FUZZ_ARGS:-} "$dir/corpus" \
    >"$dir/log" 2>&1 || rc=$?
  echo "$rc" >"$dir/rc"
}

running=0
for t in "${targets[@]}"; do
  if [ ! -d "$here/corpus/$t" ]; then
    echo "tests/fuzz/run.sh: no target $t (no tests/fuzz/corpus/$t)" >&2
    exit 1
  fi
  fuzz_one "$t" &
  running=$((running + 1))
  if [ "$running" -ge "$jobs" ]; then
    wait -n || true
    running=$((running - 1))
  fi
done
wait

failed=0
printf '%-12s %12s %10s  %s\n' target executions exec/s result
for t in "${targets[@]}"; do
  dir=$work/$t
  rc=$(cat "$dir/rc" 2>/dev/null || echo 1)
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$dir/log" | tail -n 1)
  rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$dir/log" | tail -n 1)
  if [ "$rc" = 0 ]; then
    printf '%-12s %12s %10s  %s\n' "$t" "${execs:-?}" "${rate:-?}" ok
  else
    failed=1
    printf '%-12s %12s %10s  %s\n' "$t" "${execs:-?}" "${rate:-?}" "FAILED (exit $rc)"
    mkdir -p "$build/artifacts/$t"
    cp -R "$dir/artifacts/." "$build/artifacts/$t/" 2>/dev/null || true
    cp "$dir/log" "$build/artifacts/$t/log"
    echo "--- $t: the end of libFuzzer's log (whole log and the input: $build/artifacts/$t/)"
    grep -v -E '^#[0-9]+ +(NEW|REDUCE|pulse)|NEW_FUNC' "$dir/log" | tail -n 60
  fi
done
echo "build $((built - started)) s, fuzzing $(($(date +%s) - built)) s (${#targets[@]} targets," \
  "$seconds s each, $jobs at once)"
exit "$failed"
