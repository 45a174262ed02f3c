#!/usr/bin/env python3
"""flexrom transient on oscillator.bdf against the exact piecewise solution (stdlib only).

Exact: the mass starts at u = 0 with v0 > 0; it flies freely to u = delta (time delta/v0), is in
contact with the upper gap for half a period of w = sqrt(k/m) (pi/w), leaves with -v0, flies
2 delta to the lower gap (2 delta/v0), and so on. Checked: every contact instant, the period and
the peak gap force within 0.1 %, and the constraint force at each gap's grounded end equal to
its gap force (Nastran's SPCFORCES: the support holds the track end GB against +F x).
"""
import json, math, os, subprocess, sys, tempfile

flexrom, deck = sys.argv[1], sys.argv[2]
m, k, delta, v0 = 2.0, 800.0, 0.01, 0.5
w = math.sqrt(k / m)
t_free, t_contact = 2 * delta / v0, math.pi / w
period, peak = 2 * t_free + 2 * t_contact, k * v0 / w

out = subprocess.run([flexrom, "transient", deck, "--nodes", "1,2,3", "--json"], capture_output=True, text=True)
if out.returncode != 0:
    print(out.stderr)
    sys.exit(1)
d = json.loads(out.stdout)
fail = 0


def check(name, ok, text):
    global fail
    print(("ok   " if ok else "FAIL ") + name + ": " + text)
    fail |= not ok


exact, t = [], 0.5 * t_free
while t < d["time"][-1]:
    exact.append((t, True))
    t += t_contact
    if t < d["time"][-1]:
        exact.append((t, False))
    t += t_free
ev = d["gap_events"]
check("event count", len(ev) == len(exact), f"exact {len(exact)}, flexrom {len(ev)} (events: {d['events']})")
worst = 0.0
for i, ((te, closed), e) in enumerate(zip(exact, ev)):
    gap = 11 if (i // 2) % 2 == 0 else 12
    if e["closed"] != closed or e["gap"] != gap:
        check(f"event {i}", False, f"expected gap {gap} {'closing' if closed else 'opening'}, got {e}")
    worst = max(worst, abs(e["time"] - te) / period)
check("contact instants", worst < 1e-3, f"worst |t - t_exact| / period = {worst:.2e} (limit 1e-3)")
closings = [e["time"] for e in ev if e["gap"] == 11 and e["closed"]]
if len(closings) >= 2:
    T = closings[1] - closings[0]
    check("period", abs(T / period - 1) < 1e-3, f"exact {period:.6f} s, flexrom {T:.6f} s ({T / period - 1:+.2e})")
for gid in ("11", "12"):
    f = max(d["gap_forces"][gid])
    check(f"peak force gap {gid}", abs(f / peak - 1) < 1e-3, f"exact {peak:.6f} N, flexrom {f:.6f} N ({f / peak - 1:+.2e})")
# SPC force at the grounded ends: grid 2 (gap 11, axis +x) takes -F along x... the support's force
# on the structure is -(gap's push on GB) = -F x for gap 11 and +F x for gap 12 (axis -x).
for grid, gid, sign in (("2", "11", -1.0), ("3", "12", 1.0)):
    spc = [row[0] for row in d["spc_forces"][grid]]
    gf = d["gap_forces"][gid]
    err = max(abs(a - sign * b) for a, b in zip(spc, gf))
    check(f"SPC force at GRID {grid}", err < 1e-9 * peak, f"max |q_x - ({sign:+.0f}) F| = {err:.1e} N")
# The HDF5 results file (-o): written whole (OUT.tmp renamed on completion), same run.
with tempfile.TemporaryDirectory() as tmp:
    h5 = os.path.join(tmp, "osc.h5")
    p = subprocess.run([flexrom, "transient", deck, "-o", h5], capture_output=True, text=True)
    check("-o OUT.h5", p.returncode == 0 and os.path.getsize(h5) > 0 and not os.path.exists(h5 + ".tmp"),
          f"exit {p.returncode}, {os.path.getsize(h5) if os.path.exists(h5) else 0} bytes {p.stderr.strip()}")
check("seconds reported", "total" in d["seconds"] and "newton" in d["seconds"], str(sorted(d["seconds"])))
sys.exit(1 if fail else 0)
