#!/usr/bin/env python3
"""Drives hcs through relay.py in a tmux server of its own (-L slow) and times what the report timed.

usage: drive.py BINARY RATE AHEAD COLSxROWS TEST
TEST: keys   - 20 Right presses 50 ms apart; time from the last press until output stops
      scene9 - press 9, wait 10 s, press 1; time until the title bar shows 1/9
      rate   - bytes/s: idle 5 s, stepping 4 presses/s for 10 s, scene 9 for 10 s
"""
import os, subprocess, sys, tempfile, time

binary, rate, ahead, size, test = sys.argv[1], sys.argv[2], sys.argv[3], sys.argv[4], sys.argv[5]
cols, rows = size.split("x")
work = tempfile.mkdtemp(prefix="hcs-slow-link-")
log = f"{work}/relay.log"
os.makedirs(f"{work}/home"); os.makedirs(f"{work}/xdg")
env = f"HOME={work}/home XDG_CONFIG_HOME={work}/xdg"
relay = os.path.join(os.path.dirname(os.path.abspath(__file__)), "relay.py")
T = ["tmux", "-L", "slow"]
subprocess.run(T + ["kill-server"], stderr=subprocess.DEVNULL)
subprocess.run(T + ["-f", "/dev/null", "new-session", "-d", "-x", cols, "-y", rows,
                f"env {env} LANG=C.UTF-8 python3 {relay} {rate} {log} {ahead} -- {binary} --no-save"], check=True)

def entries():
    with open(log) as f:
        lines = f.read().split("\n")
    t0 = float(lines[0].split()[1])
    out = []
    for l in lines[1:]:
        p = l.split()
        if len(p) == 3:
            out.append((t0 + float(p[0]), int(p[1]), int(p[2])))
    return out

def quiet(secs, limit=120):
    """Waits until no output for secs; returns the time of the last output."""
    end = time.monotonic() + limit
    while time.monotonic() < end:
        time.sleep(0.05)
        e = entries()
        if e and time.monotonic() - e[-1][0] > secs:
            return e[-1][0]
    raise SystemExit("never quiet")

def screen():
    return subprocess.run(T + ["capture-pane", "-p"], capture_output=True, text=True).stdout

def key(k):
    subprocess.run(T + ["send-keys", k], check=True)

def bytes_between(a, b):
    return sum(e[1] for e in entries() if a <= e[0] < b)

def frames_between(a, b):
    return sum(e[2] for e in entries() if a <= e[0] < b)

time.sleep(0.5)
quiet(2.0)
if test == "keys":
    for _ in range(20):
        key("Right")
        time.sleep(0.05)
    sent = time.monotonic()
    last = quiet(3.0)
    s = screen()
    line = next((l for l in s.split("\n") if "ξ*" in l and "━" in l), "?")
    print(f"keys: output settled {last - sent:.2f} s after the last press; {bytes_between(sent - 1.0, last + 1):.0f} B, {frames_between(sent - 1.0, last + 1)} frames; {line.strip()[:40]}")
elif test == "scene9":
    key("9")
    time.sleep(10)
    pressed = time.monotonic()
    key("1")
    while "1/9" not in screen().split("\n")[0]:
        time.sleep(0.02)
        if time.monotonic() - pressed > 120:
            raise SystemExit("never showed 1/9")
    print(f"scene9: '1' showed after {time.monotonic() - pressed:.2f} s")
elif test == "rate":
    a = time.monotonic(); time.sleep(5); b = time.monotonic()
    print(f"idle: {bytes_between(a, b) / (b - a):.0f} B/s")
    a = time.monotonic()
    for i in range(40):
        key("Right" if (i // 10) % 2 == 0 else "Left")
        time.sleep(0.25)
    b = time.monotonic()
    print(f"stepping 4/s: {bytes_between(a, b) / (b - a):.0f} B/s, {frames_between(a, b)} frames")
    quiet(1.0)
    key("9"); time.sleep(1); a = time.monotonic(); time.sleep(10); b = time.monotonic()
    print(f"scene 9: {bytes_between(a, b) / (b - a):.0f} B/s, {frames_between(a, b) / (b - a):.1f} frames/s")
key("q")
time.sleep(0.5)
subprocess.run(T + ["kill-server"], stderr=subprocess.DEVNULL)
