#!/usr/bin/env python3
"""SIGINT, SIGTERM and SIGHUP during an ensemble, and timeout(1): the exit
status is 128 + the signal (timeout's own 124), stderr is one line naming
the signal, no temporary file is left and the files the run would have
replaced are unchanged. Also SIGPIPE: a closed reader of standard output
ends the run quietly with 141 and no temporary file. One TAP line per case.

usage: test-signals.py FRACDAMP_PROGRAM
"""
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time

BIN = os.path.abspath(sys.argv[1])
# Long enough to be running when the signal comes (several seconds on one
# core), never run to the end: the signal stops it after a fraction.
LONG = ["ensemble", "--samples", "4000", "--t-end", "40", "--every", "50", "--M", "100",
        "--threads", "2"]

count = 0
failures = 0


def report(ok, desc, *details):
    global count, failures
    count += 1
    if not ok:
        failures += 1
    print(f"{'ok' if ok else 'not ok'} {count} - {desc}")
    for line in details if not ok else ():
        print(f"# {line}")


def temps(folder):
    return [n for n in os.listdir(folder) if n.startswith(".fracdamp-")]


def wait_for_temps(folder, proc, deadline=60.0):
    """The outputs are open (their temporary files exist): the run has begun."""
    end = time.monotonic() + deadline
    while time.monotonic() < end and proc.poll() is None:
        if temps(folder):
            return True
        time.sleep(0.01)
    return False


def interrupted(sig, expected):
    with tempfile.TemporaryDirectory() as tmp:
        keep = os.path.join(tmp, "m.csv")
        with open(keep, "w") as f:
            f.write("keep\n")
        args = [BIN] + LONG + ["--out", keep, "--pdf", os.path.join(tmp, "p.csv"),
                               "--stats", os.path.join(tmp, "s.csv")]
        proc = subprocess.Popen(args, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                                restore_signals=True)
        started = wait_for_temps(tmp, proc)
        time.sleep(0.2)
        proc.send_signal(sig)
        try:
            _, err = proc.communicate(timeout=60)
        except subprocess.TimeoutExpired:
            proc.kill()
            _, err = proc.communicate()
        err = err.decode(errors="replace")
        with open(keep) as f:
            kept = f.read() == "keep\n"
        left = temps(tmp)
        name = signal.Signals(sig).name
        ok = (started and proc.returncode == expected and kept and not left
              and not os.path.exists(os.path.join(tmp, "p.csv"))
              and not os.path.exists(os.path.join(tmp, "s.csv"))
              and err.count("\n") == 1 and name in err)
        report(ok, f"{name} during an ensemble: exit {expected}, one line, no temporary file, "
               "old file kept", f"started {started}, exit {proc.returncode}, left {left}",
               err.strip())


def under_timeout():
    with tempfile.TemporaryDirectory() as tmp:
        args = ["timeout", "-s", "TERM", "1", BIN] + LONG + ["--out", os.path.join(tmp, "m.csv")]
        proc = subprocess.run(args, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                              timeout=120, restore_signals=True)
        left = temps(tmp)
        ok = proc.returncode == 124 and not left and not os.path.exists(os.path.join(tmp, "m.csv"))
        report(ok, "timeout 1 fracdamp ensemble: timeout's 124, no temporary file, no output",
               f"exit {proc.returncode}, left {left}", proc.stderr.decode(errors="replace").strip())


def closed_pipe():
    """`fracdamp sample | head -n 1` with a --pdf-like second output: the
    reader leaves, the writer ends without debris."""
    with tempfile.TemporaryDirectory() as tmp:
        args = [BIN] + LONG + ["--out", "-", "--pdf", os.path.join(tmp, "p.csv")]
        proc = subprocess.Popen(args, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                                restore_signals=True)
        started = wait_for_temps(tmp, proc)
        proc.stdout.close()  # nobody will read the moments
        time.sleep(0.1)
        proc.send_signal(signal.SIGPIPE)  # what the first write would raise
        _, err = proc.communicate(timeout=60)
        left = temps(tmp)
        ok = started and proc.returncode == 128 + signal.SIGPIPE and not left and not err
        report(ok, "SIGPIPE (reader gone): exit 141, quiet, no temporary file",
               f"started {started}, exit {proc.returncode}, left {left}", err.decode().strip())


def main():
    if shutil.which("timeout") is None:
        print("1..0 # SKIP timeout(1) is missing")
        return 0
    for sig, code in ((signal.SIGINT, 130), (signal.SIGTERM, 143), (signal.SIGHUP, 129)):
        interrupted(sig, code)
    under_timeout()
    closed_pipe()
    print(f"1..{count}")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
