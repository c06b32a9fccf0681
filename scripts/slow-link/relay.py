#!/usr/bin/env python3
"""Runs a command on a pty and relays its output to stdout at RATE bytes/s.

usage: relay.py RATE LOG BUFFER -- cmd args...
RATE: bytes per second (0: unlimited). LOG: a file of "time bytes" per write to stdout.
BUFFER: bytes the relay itself reads ahead from the pty (models an ssh window; 0: none,
the pty's own kernel buffer is the only one). Input from stdin goes to the pty at once, and
a resize of the outer terminal to the pty.
"""
import os, pty, sys, time, select, tty, termios, fcntl, struct, signal

rate = float(sys.argv[1]); log = open(sys.argv[2], "w", buffering=1); ahead = int(sys.argv[3])
cmd = sys.argv[5:]
cols, rows = os.get_terminal_size(0)
pid, fd = pty.fork()
if pid == 0:
    os.execvp(cmd[0], cmd)
fcntl.ioctl(fd, termios.TIOCSWINSZ, struct.pack("HHHH", rows, cols, 0, 0))
os.kill(pid, signal.SIGWINCH)
def _winch(*_):
    """The outer terminal's new size goes to the pty, as sshd passes a window change on."""
    c, r = os.get_terminal_size(0)
    fcntl.ioctl(fd, termios.TIOCSWINSZ, struct.pack("HHHH", r, c, 0, 0))
    os.kill(pid, signal.SIGWINCH)
signal.signal(signal.SIGWINCH, _winch)
old = termios.tcgetattr(0)
tty.setraw(0)
out = sys.stdout.fileno()
queue = bytearray()
tokens = 0.0
last = time.monotonic()
SYNC = b'\x1b[?2026h'
CHUNK = 256  # bytes sent per burst at most
t0 = time.monotonic()
log.write(f"start {t0:.6f}\n")
try:
    while True:
        now = time.monotonic()
        if rate > 0:
            tokens = min(tokens + (now - last) * rate, CHUNK)
        last = now
        want_read = (len(queue) < ahead) or (rate > 0 and ahead == 0 and tokens >= 1 and not queue) or rate == 0
        rl = [0] + ([fd] if want_read else [])
        timeout = None if rate == 0 else 0.01
        r, _, _ = select.select(rl, [], [], timeout)
        if 0 in r:
            data = os.read(0, 1024)
            if not data:
                break
            os.write(fd, data)
        if fd in r:
            n = 65536 if rate == 0 else (max(ahead - len(queue), 1) if ahead else int(tokens))
            try:
                data = os.read(fd, max(n, 1))
            except OSError:
                break
            if not data:
                break
            queue += data
        if queue:
            n = len(queue) if rate == 0 else min(len(queue), int(tokens))
            if n > 0:
                chunk = bytes(queue[:n])
                os.write(out, chunk)
                del queue[:n]
                tokens -= n
                log.write(f"{time.monotonic() - t0:.4f} {n} {chunk.count(SYNC)}\n")
finally:
    termios.tcsetattr(0, termios.TCSADRAIN, old)
