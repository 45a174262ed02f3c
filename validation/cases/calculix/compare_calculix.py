#!/usr/bin/env python3
"""CalculiX as an independent solver: the first N natural frequencies of one generated model,
by flexrom (Nastran deck) and by ccx (CalculiX deck of the same geometry), must agree within a
relative tolerance. Both decks come from tools/models/wingbox.py, written into a fresh
temporary folder; prints a table and exits 0 (agree) or 1 (disagree, a solver failed, or ccx is missing)
(ccx not installed: ctest reports the test as skipped).

  compare_calculix.py --case wingbox|block --flexrom PATH [--ccx ccx] [--generator wingbox.py]
                      [--modes 10] [--tol 0.01] [--keep DIR]

Cases (chosen so that each side is converged to well inside the tolerance and the pair runs in
under a minute on 2 cores):
  wingbox  the clamped box wing without caps (CalculiX expands beams into solids too, which
           makes the joint to the expanded shells a modelling difference, not a solver check),
           shell thicknesses x3 so that the first ten modes are global bending, torsion and
           the first rib/panel modes rather than a cluster of thin-skin panel modes.
           flexrom: CQUAD4 (MITC4), NX = 23 (50 880 DOFs); CalculiX: S8R (8-node quadratic
           shells, reduced integration) on NX = 10. CalculiX's S4 is not used: it expands into
           linear bricks that are stiff in bending (4.7 % high on a thin plate's mode 6).
  block    the solid cantilever block 1.0 x 0.4 x 0.3 m clamped at x = 0: flexrom CHEXA (8
           nodes) on 30 x 12 x 9 elements, CalculiX C3D20R (20-node, reduced integration) on
           20 x 8 x 6.
Only the standard library is used.
"""
import argparse
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time

CASES = {
    "wingbox": {
        "flexrom": ["--nx", "23", "--no-caps", "--thickness-scale", "3"],
        "ccx": ["--nx", "10", "--no-caps", "--thickness-scale", "3", "--ccx-element", "S8R"],
        "element": "S8R (NX 10) vs flexrom CQUAD4 (NX 23)",
    },
    "block": {
        "flexrom": ["--solid", "--solid-dims", "30", "12", "9"],
        "ccx": ["--solid", "--solid-dims", "20", "8", "6", "--ccx-element", "C3D20R"],
        "element": "C3D20R (20x8x6) vs flexrom CHEXA8 (30x12x9)",
    },
}


def ccx_frequencies(dat_path):
    """Frequencies (cycles/time) of the eigenvalue table(s) in a CalculiX .dat file."""
    freqs = []
    in_table = False
    with open(dat_path) as f:
        for line in f:
            if "E I G E N V A L U E   O U T P U T" in line:
                in_table = True
                continue
            if in_table:
                if "P A R T I C I P A T I O N" in line or "E I G E N" in line:
                    in_table = False
                    continue
                parts = line.split()
                if len(parts) == 5 and re.fullmatch(r"\d+", parts[0]):
                    freqs.append(float(parts[3]))
    return freqs


def run(cmd, cwd, log, timeout, env=None, err_log=None):
    """Runs cmd with stdout to `log` (and stderr there too, or to `err_log`); (exit code, seconds)."""
    t0 = time.monotonic()
    with open(log, "w") as out, open(err_log or os.devnull, "w") as err:
        p = subprocess.run(cmd, cwd=cwd, stdout=out, stderr=err if err_log else subprocess.STDOUT, timeout=timeout,
                           env=env)
    return p.returncode, time.monotonic() - t0


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--case", choices=sorted(CASES), required=True)
    ap.add_argument("--flexrom", required=True)
    ap.add_argument("--ccx", default="ccx")
    here = os.path.dirname(os.path.abspath(__file__))
    ap.add_argument("--generator", default=os.path.join(here, "..", "..", "..", "tools", "models", "wingbox.py"))
    ap.add_argument("--modes", type=int, default=10)
    ap.add_argument("--tol", type=float, default=0.01)
    ap.add_argument("--timeout", type=float, default=600)
    ap.add_argument("--keep", help="work in this folder and keep it (default: a temporary folder, removed)")
    a = ap.parse_args(argv)

    ccx = shutil.which(a.ccx)
    if not ccx:
        print(f"compare_calculix: CalculiX ({a.ccx}) not found: tools/setup.sh installs it (calculix-ccx); "
              "the comparison cannot run without it")
        return 1
    a.flexrom = os.path.abspath(a.flexrom)
    case = CASES[a.case]
    work = a.keep or tempfile.mkdtemp(prefix=f"flexrom_calculix_{a.case}_")
    os.makedirs(work, exist_ok=True)
    try:
        gen = [sys.executable, a.generator]
        bdf = os.path.join(work, "model.bdf")
        inp = os.path.join(work, "job.inp")
        subprocess.run(gen + [bdf, "--modes", str(a.modes)] + case["flexrom"], check=True, capture_output=True)
        subprocess.run(gen + [os.path.join(work, "ccx_mesh.bdf"), "--modes", str(a.modes), "--ccx", inp] + case["ccx"],
                       check=True, capture_output=True)

        env = dict(os.environ)
        env.setdefault("OMP_NUM_THREADS", "2")
        rc, t_ccx = run([ccx, "job"], work, os.path.join(work, "ccx.log"), a.timeout, env)  # job name without .inp
        dat = os.path.join(work, "job.dat")
        f_ccx = ccx_frequencies(dat) if os.path.exists(dat) else []
        if rc != 0 or len(f_ccx) < a.modes:
            print(f"compare_calculix: ccx failed (exit {rc}, {len(f_ccx)} frequencies); see {work}/ccx.log")
            with open(os.path.join(work, "ccx.log")) as f:
                print("".join(f.readlines()[-15:]))
            a.keep = a.keep or work
            return 1

        rc, t_flexrom = run([a.flexrom, "modes", bdf, "--json", "-n", str(a.modes)], work,
                            os.path.join(work, "flexrom.json"), a.timeout, err_log=os.path.join(work, "flexrom.log"))
        with open(os.path.join(work, "flexrom.json")) as f:
            text = f.read()
        with open(os.path.join(work, "flexrom.log")) as f:
            text_err = f.read()
        if rc != 0:
            print(f"compare_calculix: flexrom modes failed (exit {rc}):\n{text_err.strip()}\n{text.strip()}")
            if rc == 2 and "not supported" in text + text_err:
                print("compare_calculix: flexrom does not read this deck's elements yet (CQUAD4/PSHELL or "
                      "CHEXA/PSOLID): the comparison is waiting for them")
            a.keep = a.keep or work
            return 1
        start = text.find("{")
        f_flex = json.loads(text[start:])["frequencies_hz"]
        if len(f_flex) < a.modes:
            print(f"compare_calculix: flexrom returned {len(f_flex)} frequencies, {a.modes} asked")
            return 1

        print(f"{a.case}: CalculiX {case['element']}; tolerance {100 * a.tol:g} %")
        print(f"  ccx {t_ccx:.1f} s, flexrom {t_flexrom:.1f} s (wall, including reading the decks)")
        print(f"  {'mode':>4}  {'flexrom [Hz]':>14}  {'CalculiX [Hz]':>14}  {'difference':>10}")
        worst = 0.0
        for i in range(a.modes):
            d = (f_flex[i] - f_ccx[i]) / f_ccx[i]
            worst = max(worst, abs(d))
            flag = "" if abs(d) <= a.tol else "  <-- outside tolerance"
            print(f"  {i + 1:4d}  {f_flex[i]:14.5f}  {f_ccx[i]:14.5f}  {100 * d:9.3f} %{flag}")
        ok = worst <= a.tol
        print(f"{a.case}: largest difference {100 * worst:.3f} % -> {'PASS' if ok else 'FAIL'}")
        return 0 if ok else 1
    finally:
        if not a.keep:
            shutil.rmtree(work, ignore_errors=True)
        else:
            print(f"compare_calculix: files kept in {work}")


if __name__ == "__main__":
    sys.exit(main())
