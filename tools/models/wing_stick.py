#!/usr/bin/env python3
"""Writes data/models/wing_stick.bdf: a synthetic wing stick model (not an aircraft's data).

A 15 m half wing along +y made of 15 CBAR elements whose PBAR section stiffness and mass taper
linearly from root to tip, a CONM2 at every station offset 0.4 m aft of the beam (secondary
structure and fuel, with inertia), an engine CONM2 on a pylon tied by RBE2 at station 5, a CBUSH
wing-root attachment to a clamped ground grid, and SOL 103 with EIGRL for 10 modes.
Only the standard library is used; run it again to regenerate the deck exactly.
"""
import os

def f8(x):
    """A real in 8 columns, with Nastran's shorthand exponent (5.534-5) when needed."""
    for p in range(7, 0, -1):
        s = f"{x:.{p}g}"
        if "e" in s:
            mant, exp = s.split("e")
            if "." not in mant:
                mant += "."
            s = mant + str(int(exp)) if int(exp) < 0 else mant + "+" + str(int(exp))
        elif "." not in s:
            s += "."
        if len(s) <= 8:
            return s.rjust(8)
    raise ValueError(f"cannot write {x} in 8 columns")

def card(*fields):
    out = "".join(str(fields[0]).ljust(8) for _ in [0])
    for v in fields[1:]:
        out += (f8(v) if isinstance(v, float) else str(v).rjust(8))
    return out.rstrip() + "\n"

def main():
    here = os.path.dirname(os.path.abspath(__file__))
    path = os.path.join(here, "..", "..", "data", "models", "wing_stick.bdf")
    n = 15
    span = 15.0
    lines = ["$ wing_stick.bdf: SYNTHETIC wing stick model written by tools/models/wing_stick.py\n",
             "$ units: N, m, kg, s\n",
             "SOL 103\nCEND\nTITLE = synthetic wing stick model\nSPC = 1\nMETHOD = 1\nBEGIN BULK\n",
             card("PARAM", "COUPMASS", 1), card("PARAM", "GRDPNT", 1),
             card("EIGRL", 1, "", "", 10),
             card("MAT1", 1, 7.0e10, "", 0.33, 2800.0)]
    for i in range(n + 1):
        lines.append(card("GRID", i + 1, "", 0.0, span * i / n, 0.0))
    lines.append(card("GRID", 100, "", 0.0, 0.0, 0.0))          # ground attachment
    lines.append(card("GRID", 200, "", 1.5, span * 5 / n, -1.2))  # engine cg
    for e in range(n):
        t = (e + 0.5) / n
        scale = 1.0 - 0.6 * t
        A = 0.06 * scale ** 2
        I1 = 4.0e-2 * scale ** 4    # chordwise bending (in-plane)
        I2 = 4.0e-3 * scale ** 4    # flapwise bending
        J = 6.0e-3 * scale ** 4
        lines.append(card("PBAR", e + 1, 1, A, I1, I2, J, 5.0 * scale))
        lines.append("+\n")
        lines.append(card("", 0.8333333, 0.8333333))
        lines.append(card("CBAR", e + 1, e + 1, e + 1, e + 2, 0.0, 0.0, 1.0))
    for i in range(n + 1):
        m = 60.0 * (1.0 - 0.5 * i / n)
        lines.append(card("CONM2", 1000 + i, i + 1, 0, m, -0.4, 0.0, 0.0))
        lines.append(card("", 2.0, "", 0.5, "", "", 2.0))
    lines.append(card("CONM2", 2000, 200, 0, 2500.0))
    lines.append(card("", 300.0, "", 800.0, "", "", 800.0))
    lines.append(card("RBE2", 3000, 6, 123456, 200))
    lines.append(card("PBUSH", 10, "K", 1.0e10, 1.0e10, 1.0e10, 5.0e9, 5.0e9, 5.0e9))
    lines.append(card("CBUSH", 4000, 10, 100, 1, "", "", "", 0))
    lines.append(card("SPC1", 1, 123456, 100))
    lines.append("ENDDATA\n")
    with open(path, "w") as f:
        f.writelines(lines)
    print(f"wrote {os.path.normpath(path)}")

if __name__ == "__main__":
    main()
