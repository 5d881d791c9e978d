#!/usr/bin/env python3
"""Plays systemd for an installed autochaird: runs it as the unit does (Type=notify,
WatchdogSec=2s) with NOTIFY_SOCKET on a datagram socket bound here, and checks READY=1 once it
listens, WATCHDOG=1 pings while it runs, and STOPPING=1 then exit 0 on SIGTERM.

usage: notify_check.py WORK_DIR AUTOCHAIRD ARGS...
Prints what it saw; exits 1 with a FAIL line when a check fails.
"""
import os
import re
import signal
import socket
import subprocess
import sys
import time
import urllib.request

WATCHDOG_S = 2.0


def main():
    work, binary, args = sys.argv[1], sys.argv[2], sys.argv[3:]
    path = os.path.join(work, "notify.sock")
    sock = socket.socket(socket.AF_UNIX, socket.SOCK_DGRAM)
    sock.bind(path)
    env = dict(os.environ, NOTIFY_SOCKET=path, WATCHDOG_USEC=str(int(WATCHDOG_S * 1e6)))
    env.pop("WATCHDOG_PID", None)
    env.pop("JOURNAL_STREAM", None)
    log_path = os.path.join(work, "autochaird.log")
    with open(log_path, "wb") as log:
        proc = subprocess.Popen([binary] + args, env=env, stdout=log, stderr=subprocess.STDOUT)
    messages = []  # (seconds since start, datagram)
    start = time.monotonic()

    def receive(until, stop_when):
        while time.monotonic() < until:
            sock.settimeout(max(0.01, until - time.monotonic()))
            try:
                data = sock.recv(4096).decode()
            except socket.timeout:
                break
            messages.append((time.monotonic() - start, data))
            if stop_when(data):
                return True
        return False

    def fail(why):
        if proc.poll() is None:
            proc.kill()
            proc.wait()
        print("FAIL: " + why)
        print("notifications: %r" % messages)
        with open(log_path) as f:
            print("autochaird output:\n" + f.read())
        sys.exit(1)

    if not receive(start + 60, lambda m: "READY=1" in m.split("\n")):
        fail("no READY=1 within 60 s")
    ready_at = messages[-1][0]
    print("READY=1 after %.2f s: %r" % (ready_at, messages[-1][1]))
    # READY=1 comes once the server listens: the port in the log answers now.
    with open(log_path) as f:
        found = re.search(r"open http://localhost:(\d+)", f.read())
    if not found:
        fail("READY=1 before the server printed its port")
    port = found.group(1)
    try:
        with urllib.request.urlopen("http://127.0.0.1:%s/livez" % port, timeout=5) as r:
            if r.status != 200:
                fail("/livez answered %d" % r.status)
        with urllib.request.urlopen("http://127.0.0.1:%s/" % port, timeout=5) as r:
            page = r.read().decode()
            if "<html" not in page.lower():
                fail("/ is not the web app's page")
    except OSError as e:
        fail("the server does not answer after READY=1: %s" % e)

    # Pings for 3 s: at least one per watchdog timeout, and never more than a few per second.
    receive(time.monotonic() + 3.0, lambda m: False)
    pings = [t for t, m in messages if m == "WATCHDOG=1" and t > ready_at]
    print("WATCHDOG=1 pings after READY=1 at: %s" % ", ".join("%.2f" % t for t in pings))
    if len(pings) < 3:
        fail("expected at least 3 WATCHDOG=1 pings in 3 s, got %d" % len(pings))
    gaps = [b - a for a, b in zip(pings, pings[1:])]
    if max(gaps) >= WATCHDOG_S:
        fail("a %.2f s gap between pings would trip WatchdogSec=%g" % (max(gaps), WATCHDOG_S))
    if len(pings) > 3.0 / (WATCHDOG_S / 4) + 2:
        fail("%d pings in 3 s: not rate-limited to a quarter of the timeout" % len(pings))

    proc.send_signal(signal.SIGTERM)
    stopped = receive(time.monotonic() + 10, lambda m: "STOPPING=1" in m.split("\n"))
    try:
        code = proc.wait(timeout=10)
    except subprocess.TimeoutExpired:
        fail("still running 10 s after SIGTERM")
    if not stopped:
        fail("no STOPPING=1 after SIGTERM")
    if code != 0:
        fail("exit status %d after SIGTERM" % code)
    print("STOPPING=1 and exit 0 after SIGTERM")


if __name__ == "__main__":
    main()
