#!/usr/bin/env python3
"""Runs one command and prints a JSON object: wall seconds, the child's peak RSS (ru_maxrss of
the waited-for children), exit code, and the CPU seconds that OTHER processes used meanwhile
(/proc/stat minus the child's own CPU), like the other benchmark peers.

  run_peak.py [--cwd DIR] [--timeout S] [--log FILE] -- COMMAND ...

Only the standard library is used.
"""
import argparse
import json
import os
import resource
import subprocess
import sys
import time


def machine_busy_seconds():
    try:
        with open("/proc/stat") as f:
            v = [int(x) for x in f.readline().split()[1:]]
    except OSError:
        return 0.0
    return (sum(v[:8]) - v[3] - v[4]) / os.sysconf("SC_CLK_TCK")


def main(argv=None):
    ap = argparse.ArgumentParser()
    ap.add_argument("--cwd")
    ap.add_argument("--timeout", type=float)
    ap.add_argument("--log", default=os.devnull)
    ap.add_argument("cmd", nargs=argparse.REMAINDER)
    a = ap.parse_args(argv)
    cmd = a.cmd[1:] if a.cmd and a.cmd[0] == "--" else a.cmd
    busy0 = machine_busy_seconds()
    t0 = time.perf_counter()
    status = "ok"
    with open(a.log, "w") as log:
        try:
            p = subprocess.run(cmd, cwd=a.cwd, stdout=log, stderr=subprocess.STDOUT, timeout=a.timeout)
            rc = p.returncode
        except subprocess.TimeoutExpired:
            rc, status = -1, "timeout"
    wall = time.perf_counter() - t0
    ru = resource.getrusage(resource.RUSAGE_CHILDREN)
    own = ru.ru_utime + ru.ru_stime
    if rc != 0 and status == "ok":
        status = "error"
    print(json.dumps({"status": status, "returncode": rc, "wall_seconds": wall, "peak_rss_mb": ru.ru_maxrss / 1024.0,
                      "cpu_seconds": own,
                      "other_processes_cpu_seconds": max(0.0, machine_busy_seconds() - busy0 - own)}))
    return 0


if __name__ == "__main__":
    sys.exit(main())
