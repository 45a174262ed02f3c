#!/usr/bin/env python3
"""Writes the Craig-Bampton benchmark component: a flat CBAR grillage panel (SYNTHETIC).

nx x ny grids 0.05 m apart in the x-y plane, joined to their +x and +y neighbours by CBARs
(PBAR, MAT1 aluminium), with PARAM,COUPMASS,1. The boundary is 10 grids spread along the edge
x = 0 (ASET1 123456: 60 DOFs), the panel's attachment points; nothing else is constrained, so
the boundary holds the rigid-body motion. EIGRL asks for 50 modes.

  --size 200k   183 x 183 grids -> 200 934 DOFs (the issue's size)
  --size 20k     58 x 58 grids  ->  20 184 DOFs (a quick check)
Standard library only.
"""
import argparse

PRESETS = {"200k": (183, 183), "20k": (58, 58)}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("output")
    ap.add_argument("--size", choices=sorted(PRESETS), default="200k")
    a = ap.parse_args()
    nx, ny = PRESETS[a.size]
    gid = lambda i, j: 1 + i + nx * j
    with open(a.output, "w") as f:
        w = f.write
        w("$ cb_panel.py: SYNTHETIC %d x %d CBAR grillage, %d DOFs (flexrom Craig-Bampton benchmark)\n"
          % (nx, ny, 6 * nx * ny))
        w("SOL 103\nCEND\nMETHOD = 1\nBEGIN BULK\nPARAM,COUPMASS,1\n")
        w("MAT1,1,7.2E10,,0.33,2800.\nPBAR,1,1,2.0E-4,4.0E-9,2.0E-8,5.0E-9\n")
        for j in range(ny):
            for i in range(nx):
                w("GRID,%d,,%.4f,%.4f,0.\n" % (gid(i, j), 0.05 * i, 0.05 * j))
        e = 0
        for j in range(ny):
            for i in range(nx):
                if i + 1 < nx:
                    e += 1
                    w("CBAR,%d,1,%d,%d,0.,0.,1.\n" % (e, gid(i, j), gid(i + 1, j)))
                if j + 1 < ny:
                    e += 1
                    w("CBAR,%d,1,%d,%d,0.,0.,1.\n" % (e, gid(i, j), gid(i, j + 1)))
        rows = [round(k * (ny - 1) / 9) for k in range(10)]
        ids = [str(gid(0, j)) for j in rows]
        w("ASET1,123456," + ",".join(ids[:7]) + "\n," + ",".join(ids[7:]) + "\n")
        w("EIGRL,1,,,50\nENDDATA\n")


if __name__ == "__main__":
    main()
