#!/usr/bin/env bash
# Drives the built autochaird as a technician would: help, config checks, bad input of every
# kind (each must exit non-zero with one clear line and leave the disk as it was), then a real
# start that answers /livez and stops within 1 s of SIGTERM.
set -uo pipefail
bin=${1:?usage: cli_test.sh path/to/autochaird}
work=$(mktemp -d)
trap 'kill $pid 2>/dev/null; rm -rf "$work"' EXIT
pid=
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

# expect_error CODE PATTERN ARGS...: exits with CODE, prints exactly one line matching PATTERN.
expect_error() {
  local code=$1 pattern=$2
  shift 2
  local out rc
  out=$("$bin" "$@" 2>&1 >/dev/null)
  rc=$?
  [ "$rc" -eq "$code" ] || fail "autochaird $*: exit $rc, expected $code ($out)"
  [ "$(printf '%s\n' "$out" | wc -l)" -eq 1 ] || fail "autochaird $*: expected one line, got: $out"
  [[ "$out" =~ $pattern ]] || fail "autochaird $*: '$out' does not match '$pattern'"
}

free_port() { python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1",0)); print(s.getsockname()[1])'; }

# Output goes to a file before grep -q reads it: grep quits at the first match, and with
# pipefail a writer still writing then dies of SIGPIPE and fails the check.
"$bin" --help > "$work/help.txt"
grep -q -- '--data-dir' "$work/help.txt" || fail "--help does not list --data-dir"

# The effective config is valid JSON and a valid config.
"$bin" --print-config > "$work/effective.json" || fail "--print-config failed"
python3 -m json.tool "$work/effective.json" >/dev/null || fail "--print-config is not JSON"
"$bin" --check-config "$work/effective.json" > "$work/check.txt"
grep -q ': ok' "$work/check.txt" || fail "--check-config rejects --print-config"
"$bin" --print-config --port 9123 > "$work/port.json"
grep -q '"port": 9123' "$work/port.json" || fail "--port not in --print-config"

# Bad input: each names the problem and where.
echo '{"runtime": {"control_hz": 500}}' > "$work/range.json"
echo '{"runtime": {"contrl_hz": 5}}' > "$work/unknown.json"
echo '{"runtime": ' > "$work/malformed.json"
expect_error 2 "range.json: runtime.control_hz: 500 is outside \[1, 100\]" --check-config "$work/range.json"
expect_error 2 "unknown.json: runtime.contrl_hz: unknown key" --check-config "$work/unknown.json"
expect_error 2 "malformed.json: not valid JSON" --config "$work/malformed.json"
expect_error 2 "cannot read config '$work/missing.json'" --config "$work/missing.json"
expect_error 2 "unrecognised option|unrecognized option" --no-such-flag
expect_error 2 "command line: server.http.port: 70000 is outside" --port 70000

# An unwritable data folder: clear error, nothing created.
touch "$work/a-file"
expect_error 1 "data folder '$work/a-file/data' cannot be created" --port 0 --data-dir "$work/a-file/data"
expect_error 1 "data folder '/proc/self' is not writable" --port 0 --data-dir /proc/self

# A port in use: clear error, and the data folder is not created.
port=$(free_port)
python3 -c "import socket,time; s=socket.socket(); s.bind(('0.0.0.0',$port)); s.listen(); time.sleep(30)" &
blocker=$!
sleep 0.5
expect_error 1 "cannot listen on 0.0.0.0:$port: Address already in use" --port "$port" --data-dir "$work/never"
[ ! -e "$work/never" ] || fail "a port in use still created the data folder"
kill $blocker

# A real start: prints the URL, answers /livez, creates the database, stops on SIGTERM < 1 s.
port=$(free_port)
"$bin" --port "$port" --data-dir "$work/data" > "$work/stdout" 2> "$work/stderr" &
pid=$!
for _ in $(seq 50); do
  curl -fsS "http://127.0.0.1:$port/livez" > "$work/livez" 2>/dev/null && break
  sleep 0.1
done
[ "$(cat "$work/livez" 2>/dev/null)" = "ok" ] || fail "/livez did not answer ok"
grep -q "http://localhost:$port" "$work/stdout" || fail "the URL was not printed"
[ -f "$work/data/autochair.db" ] || fail "no database in the data folder"
code=$(curl -s -o /dev/null -w '%{http_code}' "http://127.0.0.1:$port/nope")
[ "$code" = 404 ] || fail "unknown route gave $code"
start=$(date +%s%N)
kill -TERM $pid
wait $pid
rc=$?
took_ms=$(( ($(date +%s%N) - start) / 1000000 ))
[ $rc -eq 0 ] || fail "exit code $rc after SIGTERM"
[ $took_ms -lt 1000 ] || fail "took $took_ms ms to stop after SIGTERM"
pid=
grep -qE '^[0-9T:.-]+Z info http: listening on' "$work/stderr" || fail "log lines lack level/module: $(head -3 "$work/stderr")"

# A second start on the same data folder reuses the database.
port=$(free_port)
"$bin" --port "$port" --data-dir "$work/data" > /dev/null 2>&1 &
pid=$!
for _ in $(seq 50); do curl -fsS "http://127.0.0.1:$port/livez" >/dev/null 2>&1 && break; sleep 0.1; done
curl -fsS "http://127.0.0.1:$port/livez" >/dev/null || fail "second start did not come up"
kill -INT $pid; wait $pid || fail "SIGINT exit code $?"
pid=

# --record writes a TUM-layout folder that the replay camera plays back.
port=$(free_port)
"$bin" --port "$port" --data-dir "$work/data" --record "$work/rec" > /dev/null 2>&1 &
pid=$!
sleep 2
kill -TERM $pid; wait $pid || fail "recording run exit code $?"
pid=
frames=$(grep -vc '^#' "$work/rec/frames.txt" 2>/dev/null || echo 0)
[ "$frames" -ge 5 ] || fail "--record wrote $frames frames in 2 s"
[ -f "$work/rec/camera.json" ] || fail "--record wrote no camera.json"
first_depth=$(grep -v '^#' "$work/rec/frames.txt" | head -1 | awk '{print $3}')
[ -f "$work/rec/$first_depth" ] || fail "--record: $first_depth missing"
expect_error 1 "recording folder '$work/rec' exists and is not empty" --port 0 --data-dir "$work/data" --record "$work/rec"
printf '{"devices": {"camera": "replay", "replay_dir": "%s"}}' "$work/rec" > "$work/replay.json"
"$bin" --check-config "$work/replay.json" > /dev/null || fail "replay config rejected"
port=$(free_port)
"$bin" --config "$work/replay.json" --port "$port" --data-dir "$work/data" > /dev/null 2> "$work/replay.err" &
pid=$!
for _ in $(seq 50); do curl -fsS "http://127.0.0.1:$port/livez" >/dev/null 2>&1 && break; sleep 0.1; done
curl -fsS "http://127.0.0.1:$port/livez" >/dev/null || fail "replay start did not come up: $(cat "$work/replay.err")"
kill -TERM $pid; wait $pid || fail "replay run exit code $?"
pid=
expect_error 1 "no-such-world" --port 0 --data-dir "$work/data2" --world no-such-world
[ ! -e "$work/data2" ] || fail "a bad world still created the data folder"

if [ $failures -ne 0 ]; then echo "$failures check(s) failed"; exit 1; fi
echo "autochaird command-line checks passed"
