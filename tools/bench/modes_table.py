#!/usr/bin/env python3
"""Prints the modal benchmark table from the JSON that run_modes_bench.sh collected.

  modes_table.py RESULTS_DIR

RESULTS_DIR holds, per size S: flexrom-S.json (flexrom_bench_modes, default method), optionally
flexrom-lanczos-S.json, and peers-S.json (peer_eigsh.py). Exit status 1 when a solver that ran
gave frequencies differing from flexrom's by more than --rtol (relative, every mode).
"""
import argparse
import glob
import json
import os
import sys

PEER_LABEL = {
    "superlu": "scipy eigsh + SuperLU",
    "cholmod": "scipy eigsh + CHOLMOD",
    "cholmod-amd": "scipy eigsh + CHOLMOD (AMD)",
    "cholmod-default": "scipy eigsh + CHOLMOD (default threads)",
}


def fnum(v, fmt="{:.2f}"):
    return "-" if v is None else fmt.format(v)


def size_key(path):
    s = os.path.basename(path)[len("flexrom-"):-len(".json")]
    return float(s[:-1]) * (1000 if s.endswith("k") else 1e6 if s.endswith("M") else 1) if s[-1] in "kM" else float(s)


def load_json(path):
    if not os.path.exists(path):
        return None
    with open(path) as f:
        txt = f.read().strip()
    return json.loads(txt) if txt else None


def main(argv=None):
    ap = argparse.ArgumentParser()
    ap.add_argument("results")
    ap.add_argument("--rtol", type=float, default=1e-6)
    a = ap.parse_args(argv)

    rows, checks, notes = [], [], []
    bad = False
    files = [p for p in glob.glob(os.path.join(a.results, "flexrom-*.json")) if "lanczos" not in os.path.basename(p)]
    for fpath in sorted(files, key=size_key):
        tag = os.path.basename(fpath)[len("flexrom-"):-len(".json")]
        fx = load_json(fpath)
        if fx is None:
            rows.append([tag, "flexrom", "no result"] + ["-"] * 7)
            continue
        n = fx["n_aset"]
        ref = fx["frequencies_hz"]
        base = fx["modes_seconds"]

        def row(label, wall, factor, solves, nsolves, mem, freqs, ratio, other=None):
            f3 = " ".join(f"{f:.6f}" for f in freqs[:3]) if freqs else "-"
            return [f"{n}", label, fnum(wall), fnum(factor), fnum(solves), nsolves, fnum(mem, "{:.0f}"), f3,
                    ratio, fnum(other, "{:.0f}")]

        def solves_str(d):
            s = str(d.get("operator_solves", "-"))
            if d.get("block_solves") and d["block_solves"] != d.get("operator_solves"):
                s += f" ({d['block_solves']} blocks)"
            return s

        flex_label = f"flexrom: {fx.get('method', '?')}"
        rows.append(row(flex_label, base, fx["factor_seconds"], fx["solve_seconds"], solves_str(fx),
                        fx.get("peak_rss_mb_after_modes", fx.get("peak_rss_mb")), ref, "1.00",
                        fx.get("other_processes_cpu_seconds")))
        notes.append(f"{n} DOF: flexrom read {fx['read_seconds']:.2f} s, assembly+constraints "
                     f"{fx['assembly_constraints_seconds']:.2f} s (not in the wall time); shift sigma = "
                     f"{fx['shift']:.6g}; {fx['iterations']} restarts; max residual {fx['max_residual']:.1e}")
        compared = []
        lz = load_json(os.path.join(a.results, f"flexrom-lanczos-{tag}.json"))
        if lz is not None and lz.get("method") != fx.get("method"):
            rows.append(row(f"flexrom: {lz.get('method', 'Lanczos')}", lz["modes_seconds"], lz["factor_seconds"],
                            lz["solve_seconds"], solves_str(lz), lz.get("peak_rss_mb_after_modes"),
                            lz["frequencies_hz"], f"{lz['modes_seconds'] / base:.2f}",
                            lz.get("other_processes_cpu_seconds")))
            compared.append((f"flexrom: {lz.get('method')}", lz["frequencies_hz"]))
        peers = load_json(os.path.join(a.results, f"peers-{tag}.json")) or []
        for p in peers:
            label = PEER_LABEL.get(p["peer"], p["peer"])
            if p["status"] != "ok":
                status = p["status"]
                if status == "timeout":
                    status = f"timeout (> {p.get('wall_seconds', 0):.0f} s)"
                rows.append([f"{n}", label, status, "-", "-", "-", "-", "-", "-", "-"])
                notes.append(f"{n} DOF: {label}: {p['status']}: {p.get('message', '')}")
                continue
            rows.append(row(label, p["wall_seconds"], p["factor_seconds"], p["solve_seconds"],
                            str(p["operator_solves"]), p["peak_rss_mb"], p["frequencies_hz"],
                            f"{p['wall_seconds'] / base:.2f}", p.get("other_processes_cpu_seconds")))
            compared.append((label, p["frequencies_hz"]))
        for label, fr in compared:
            k = min(len(fr), len(ref))
            if k < len(ref):
                checks.append(f"{n} DOF: {label}: only {k} of {len(ref)} frequencies")
                bad = True
            err = max(abs(fr[i] - ref[i]) / abs(ref[i]) for i in range(k)) if k else float("inf")
            ok = err <= a.rtol
            bad |= not ok
            checks.append(f"{n} DOF: {label} vs flexrom: max relative frequency difference over {k} modes "
                          f"{err:.1e} -> {'ok' if ok else 'FAIL'} (tolerance {a.rtol:g})")

    head = ["size (DOF)", "peer", "wall [s]", "factor [s]", "solves [s]", "op. solves", "peak [MB]",
            "f1 f2 f3 [Hz]", "peer/flexrom", "others' CPU [s]"]
    w = [max(len(str(r[i])) for r in rows + [head]) for i in range(len(head))]
    line = lambda r: "  ".join(str(c).ljust(w[i]) if i in (1, 7) else str(c).rjust(w[i]) for i, c in enumerate(r))
    print(line(head))
    print("  ".join("-" * x for x in w))
    last = None
    for r in rows:
        if last is not None and r[0] != last:
            print()
        print(line(r))
        last = r[0]
    print()
    print("wall = everything after the matrices are in memory: K - sigma*M, factorization, eigensolver "
          "(flexrom also its residual check); solves = wall - factor; op. solves = right-hand sides solved "
          "with the factor; peak = ru_maxrss of the peer's own process; others' CPU = CPU seconds that other processes "
          "used on the machine during the timed part (0 on a quiet machine; the machine has 2 cores).")
    for s in notes:
        print("note: " + s)
    for s in checks:
        print("check: " + s)
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
