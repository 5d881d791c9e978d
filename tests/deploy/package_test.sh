#!/usr/bin/env bash
# Builds the Debian package from a build folder as a technician would (cpack -G DEB) and checks
# it: the file name, the control data and maintainer scripts, the files it installs and those it
# must not, the systemd unit (and `systemd-analyze verify` when systemd-analyze exists), that
# `cmake --install` stages the same files, and that the installed binary runs: --help, its own
# example config, and under a fake service manager READY=1, WATCHDOG=1 and STOPPING=1.
set -uo pipefail
build=${1:?usage: package_test.sh BUILD_DIR SOURCE_DIR VERSION}
source=${2:?usage: package_test.sh BUILD_DIR SOURCE_DIR VERSION}
version=${3:?usage: package_test.sh BUILD_DIR SOURCE_DIR VERSION}
here=$(cd "$(dirname "$0")" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

for tool in cpack dpkg-deb dpkg python3; do
  command -v "$tool" >/dev/null || { echo "FAIL: $tool not found (deploy/setup installs it)"; exit 1; }
done
arch=$(dpkg --print-architecture)

# 1. The package, into a folder of its own (build/ keeps what `cd build && cpack` made).
if ! cpack -G DEB --config "$build/CPackConfig.cmake" -B "$work/pkg" >"$work/cpack.log" 2>&1; then
  cat "$work/cpack.log"
  echo "FAIL: cpack -G DEB failed"
  exit 1
fi
deb="$work/pkg/autochair_${version}_${arch}.deb"
if [ ! -f "$deb" ]; then
  echo "FAIL: no $(basename "$deb"); cpack made: $(cd "$work/pkg" && ls ./*.deb 2>/dev/null)"
  exit 1
fi
echo "built $(basename "$deb") ($(du -k "$deb" | cut -f1) kB)"

# 2. Control data and maintainer scripts.
dpkg-deb -f "$deb" >"$work/control"
field() { sed -n "s/^$1: //p" "$work/control"; }
[ "$(field Package)" = autochair ] || fail "Package is '$(field Package)'"
[ "$(field Version)" = "$version" ] || fail "Version is '$(field Version)', expected $version"
[ "$(field Architecture)" = "$arch" ] || fail "Architecture is '$(field Architecture)'"
depends=$(field Depends)
for dep in adduser init-system-helpers libc6 libstdc++6 libsystemd0 libsqlite3-0; do
  [[ ", $depends," == *", $dep"[\ ,]* ]] || fail "Depends lacks $dep: $depends"
done
dpkg-deb --ctrl-tarfile "$deb" | tar -t >"$work/ctrl.list"
for script in postinst prerm postrm conffiles; do
  grep -qx "./$script" "$work/ctrl.list" || fail "no $script in the control archive"
done
mkdir -p "$work/ctrl"
dpkg-deb -e "$deb" "$work/ctrl"
grep -qx /etc/autochair/autochaird.json "$work/ctrl/conffiles" ||
  fail "the example config is not a conffile: $(cat "$work/ctrl/conffiles")"
grep -q 'adduser --system' "$work/ctrl/postinst" || fail "postinst does not create the user"
for script in postinst prerm postrm; do
  [ -x "$work/ctrl/$script" ] || fail "$script is not executable"
  sh -n "$work/ctrl/$script" || fail "$script is not valid sh"
done

# 3. Files: what is installed, and nothing of the tests or the bench tool.
root="$work/root"
dpkg-deb -x "$deb" "$root"
for f in usr/bin/autochaird usr/lib/systemd/system/autochaird.service \
  etc/autochair/autochaird.json usr/share/autochair/web/index.html \
  usr/share/autochair/web/rider.html usr/share/doc/autochair/README.md; do
  [ -f "$root/$f" ] || fail "/$f is not in the package"
done
[ -x "$root/usr/bin/autochaird" ] || fail "/usr/bin/autochaird is not executable"
for m in "$source"/migrations/*.sql; do
  cmp -s "$m" "$root/usr/share/autochair/migrations/$(basename "$m")" ||
    fail "migration $(basename "$m") missing or different in /usr/share/autochair/migrations"
done
programs=$(cd "$root/usr/bin" && ls)
[ "$programs" = autochaird ] || fail "/usr/bin holds more than autochaird: $programs"
dpkg-deb -c "$deb" | awk '{print $6}' | sed 's|^\./|/|' >"$work/files"
if grep -E '_tests$|autochair-bench|/tests/|gtest' "$work/files"; then
  fail "test binaries or the bench tool are in the package"
fi

# 4. `cmake --install` into a staging root installs the same files.
stage="$work/stage"
if DESTDIR="$stage" cmake --install "$build" --prefix /usr >"$work/install.log" 2>&1; then
  (cd "$stage" && find . -type f | sed 's|^\./|/|' | sort) >"$work/staged"
  (cd "$root" && find . -type f | sed 's|^\./|/|' | sort) >"$work/packaged"
  diff "$work/staged" "$work/packaged" >"$work/diff" ||
    fail "cmake --install and the .deb differ: $(cat "$work/diff")"
else
  cat "$work/install.log"
  fail "DESTDIR=... cmake --install --prefix /usr failed"
fi

# 5. The unit.
unit="$root/usr/lib/systemd/system/autochaird.service"
key() { sed -n "s/^$1=//p" "$unit"; }
[ "$(key Type)" = notify ] || fail "unit: Type=$(key Type), expected notify"
[ -n "$(key WatchdogSec)" ] || fail "unit: no WatchdogSec"
[ "$(key Restart)" = on-failure ] || fail "unit: Restart=$(key Restart), expected on-failure"
[ "$(key User)" = autochair ] || fail "unit: User=$(key User), expected autochair"
[ "$(key StateDirectory)" = autochair ] || fail "unit: StateDirectory=$(key StateDirectory)"
[ "$(key WantedBy)" = multi-user.target ] || fail "unit: not WantedBy=multi-user.target"
exec_start=$(key ExecStart)
[[ "$exec_start" == "/usr/bin/autochaird --config /etc/autochair/autochaird.json --data-dir \${STATE_DIRECTORY}" ]] ||
  fail "unit: ExecStart=$exec_start"
if command -v systemd-analyze >/dev/null; then
  # The packaged unit with ExecStart pointing at the packaged binary (verify checks that the
  # program exists; this machine has no /usr/bin/autochaird).
  mkdir -p "$work/verify"
  sed "s|^ExecStart=/usr/bin/autochaird|ExecStart=$root/usr/bin/autochaird|" "$unit" \
    >"$work/verify/autochaird.service"
  # A misspelt key or value is only a warning ("ignoring"), exit status 0: any output fails.
  if systemd-analyze verify "$work/verify/autochaird.service" >"$work/verify.log" 2>&1 &&
    [ ! -s "$work/verify.log" ]; then
    echo "systemd-analyze verify: ok"
  else
    fail "systemd-analyze verify: $(cat "$work/verify.log")"
  fi
else
  echo "skip: systemd-analyze not installed, the unit is not verified by systemd"
fi

# 6. The installed binary: help, its example config, and a run as the unit runs it.
bin="$root/usr/bin/autochaird"
"$bin" --help >"$work/help.txt" 2>&1 || fail "autochaird --help failed: $(cat "$work/help.txt")"
grep -q -- '--config' "$work/help.txt" || fail "--help does not list --config"
config="$root/etc/autochair/autochaird.json"
"$bin" --check-config "$config" >"$work/check.txt" 2>&1 ||
  fail "the example config is refused: $(cat "$work/check.txt")"
"$bin" --print-config --config "$config" >"$work/effective.json" 2>&1 ||
  fail "--print-config --config failed: $(cat "$work/effective.json")"
python3 - "$work/effective.json" <<'EOF' || fail "the example config's data folder is not /var/lib/autochair"
import json, sys
sys.exit(json.load(open(sys.argv[1]))["server"]["data_dir"] != "/var/lib/autochair")
EOF
# As ExecStart, on a free port and a scratch state folder; the web app must come from the
# package's /usr/share/autochair/web (found beside the binary).
mkdir -p "$work/state"
if python3 "$here/notify_check.py" "$work" "$bin" --config "$config" --data-dir "$work/state" \
  --port 0 >"$work/notify.log" 2>&1; then
  cat "$work/notify.log"
  grep -q "web app: .* files from $root/usr/share/autochair/web" "$work/autochaird.log" ||
    fail "the web app was not served from the package's /usr/share/autochair/web"
else
  cat "$work/notify.log"
  fail "the installed autochaird does not speak sd_notify as the unit expects"
fi

if [ "$failures" -ne 0 ]; then
  echo "$failures check(s) failed"
  exit 1
fi
echo "package checks passed"
