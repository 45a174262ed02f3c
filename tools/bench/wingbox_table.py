#!/usr/bin/env python3
"""The table of run_wingbox_bench.sh: one block of rows per wing-box size (flexrom, CalculiX,
scipy peers), from the JSON files in RESULTS (flexrom-SIZE.json, ccx-SIZE.json,
peers-SIZE.json). Standard library only.

  wingbox_table.py RESULTS
"""
import json
import os
import sys

ORDER = {"10k": 0, "50k": 1, "200k": 2, "1m": 3}


def load(path):
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, ValueError):
        return None


def f3(d):
    f = d.get("frequencies_hz") or []
    return " ".join(f"{x:8.4f}" for x in f[:3]) if f else "-"


def gb(mb):
    return f"{mb / 1024:.2f}" if mb else "-"


def main(argv):
    res = argv[1]
    sizes = sorted({n.split("-", 1)[1][:-5] for n in os.listdir(res) if n.endswith(".json") and "-" in n},
                   key=lambda s: ORDER.get(s, 9))
    head = (f"| {'model':<14} | {'solver':<22} | {'wall s':>8} | {'factor s':>8} | {'RHS':>5} | {'blocks':>6} | {'solves s':>8} | "
            f"{'lower bd s':>10} | {'wall/lb':>7} | {'peak GB':>7} | {'f1 f2 f3 [Hz]':<26} | {'other CPU s':>11} |")
    print(head)
    print("|" + "|".join("-" * (len(c)) for c in head.split("|")[1:-1]) + "|")
    for size in sizes:
        fx = load(os.path.join(res, f"flexrom-{size}.json"))
        if not fx:
            continue
        model = f"{size} ({fx['n_aset']})"
        wall = fx["modes_seconds"]
        lb = fx.get("lower_bound_seconds", -1)
        ratio = f"{wall / lb:.2f}" if lb and lb > 0 else "-"
        print(f"| {model:<14} | {'flexrom ' + fx.get('method', ''):<22} | {wall:8.1f} | {fx['factor_seconds']:8.1f} | "
              f"{fx['operator_solves']:5d} | {fx.get('block_solves', 0):6d} | {fx.get('operator_seconds', 0):8.1f} | "
              f"{lb:10.1f} | {ratio:>7} | "
              f"{gb(fx.get('peak_rss_mb_after_modes', fx.get('peak_rss_mb', 0))):>7} | {f3(fx):<26} | "
              f"{fx.get('other_processes_cpu_seconds', 0):11.1f} |")
        cc = load(os.path.join(res, f"ccx-{size}.json"))
        if cc:
            st = cc.get("status", "?")
            wall_c = f"{cc['wall_seconds']:8.1f}" if st == "ok" else f"{st:>8}"
            speed = f" ({cc['wall_seconds'] / wall:.1f}x)" if st == "ok" and wall > 0 else ""
            print(f"| {'':<14} | {'CalculiX S4+B31' + speed:<22} | {wall_c} | {'-':>8} | {'-':>5} | {'-':>6} | {'-':>8} | "
                  f"{'-':>10} | "
                  f"{'-':>7} | {gb(cc.get('peak_rss_mb', 0)):>7} | {f3(cc):<26} | "
                  f"{cc.get('other_processes_cpu_seconds', 0):11.1f} |")
        for p in load(os.path.join(res, f"peers-{size}.json")) or []:
            name = f"scipy eigsh {p.get('peer', '?')}"
            if p.get("status") != "ok":
                print(f"| {'':<14} | {name:<22} | {p.get('status', '?'):>8} | " + " | ".join(["-"] * 8) + " | - |")
                continue
            w = p["wall_seconds"]
            name += f" ({w / wall:.1f}x)" if wall > 0 else ""
            print(f"| {'':<14} | {name:<22} | {w:8.1f} | {p.get('factor_seconds') or 0:8.1f} | "
                  f"{p.get('operator_solves', 0):5d} | {'-':>6} | {'-':>8} | {'-':>10} | {'-':>7} | {gb(p.get('peak_rss_mb', 0)):>7} | "
                  f"{f3(p):<26} | {p.get('other_processes_cpu_seconds', 0):11.1f} |")
    print()
    print("wall: after K and M are in memory (flexrom: factorization + eigensolver + residual check; ccx: the "
          "whole run incl. reading and assembly; (Nx) = that peer's wall / flexrom's). solves: flexrom's block "
          "solves inside the eigensolver. lower bd = flexrom's "
          "factorization + the same number of right-hand sides solved in blocks of 64 (README.md). peak: "
          "ru_maxrss. other CPU: CPU seconds other processes used meanwhile (2 cores: inflates wall).")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
