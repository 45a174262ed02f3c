#!/usr/bin/env python3
"""Writes a 3D CBAR lattice as a Nastran SOL 103 deck for the modal benchmark.

nx × ny × nz grids on a unit-spaced cubic lattice (metres); each grid is joined to its +x, +y
and +z neighbours by a CBAR (PBAR section, MAT1 aluminium). The bottom face (z = 0) is clamped
by SPC1 123456, so the model has no rigid-body modes. Case control: SPC = 1, METHOD = 1,
EIGRL 1 asks for the 20 lowest modes; PARAM,COUPMASS,1 (coupled bar mass).

The a-set has 6 · nx · ny · (nz − 1) DOFs. Presets:
  --size 50k   20 × 20 × 22  ->  50 400 DOFs
  --size 500k  44 × 44 × 44  -> 499 488 DOFs

Plate grillage (--size plate50k, plate200k, plate1m, or --plate NX NY): a flat nx × ny grid of
grids spanning a 2 m × 2 m, 5 mm aluminium plate in the x–y plane, joined by CBARs along x, y and
both diagonals of every cell,
so that each grid couples to its 8 neighbours like a quadrilateral shell mesh (the sparsity the
block eigensolver is developed on before shells exist); the edge y = 0 is clamped. The a-set has
6 · nx · (ny − 1) DOFs:
  --size plate50k   92 × 92    ->    50 232 DOFs
  --size plate200k  183 × 183  ->   199 836 DOFs
  --size plate1m    409 × 409  -> 1 001 232 DOFs

Only the standard library is used (the benchmark's Python is the project's .venv, but this
script runs with any python3).
"""
import argparse
import sys

PRESETS = {"50k": (20, 20, 22), "500k": (44, 44, 44)}
PLATE_PRESETS = {"plate50k": (92, 92), "plate200k": (183, 183), "plate1m": (409, 409)}


def field(v):
    """An 8-character small-field value (reals as 1.5, 7.+10 or 7.3-8)."""
    if isinstance(v, float):
        s = repr(v)
        if "e" in s or len(s) > 8:
            m, e = f"{v:.6e}".split("e")
            m = m.rstrip("0")
            s = f"{m}{int(e):+d}"
            while len(s) > 8 and "." in m and not m.endswith("."):
                m = m[:-1]
                s = f"{m}{int(e):+d}"
    else:
        s = str(v)
    if len(s) > 8:
        raise ValueError(f"value {v!r} does not fit in 8 characters")
    return s


def card(name, *fields):
    """Small-field card, continuation lines of 8 fields with blank continuation markers."""
    vals = ["" if f is None else field(f) for f in fields]
    lines = [name.ljust(8) + "".join(v.rjust(8) for v in vals[:8])]
    rest = vals[8:]
    while rest:
        lines.append(" " * 8 + "".join(v.rjust(8) for v in rest[:8]))
        rest = rest[8:]
    return "\n".join(lines) + "\n"


def write_lattice(path, nx, ny, nz, n_modes=20):
    if min(nx, ny) < 1 or nz < 2:
        raise ValueError("need nx, ny >= 1 and nz >= 2")
    gid = lambda i, j, k: 1 + i + nx * (j + ny * k)  # bottom face: ids 1 .. nx*ny
    n_grids = nx * ny * nz
    n_aset = 6 * nx * ny * (nz - 1)
    out = []
    w = out.append
    w(f"$ lattice.py: {nx} x {ny} x {nz} CBAR lattice, a-set {n_aset} DOFs (flexrom benchmark)\n")
    w("$ units: N, m, kg, s\n")
    w("SOL 103\nCEND\n")
    w(f"TITLE = CBAR lattice {nx}x{ny}x{nz}\n")
    w("SPC = 1\nMETHOD = 1\n")
    w("BEGIN BULK\n")
    w(card("PARAM", "COUPMASS", 1))
    w(card("EIGRL", 1, None, None, n_modes))
    # Aluminium: E = 70 GPa, nu = 0.33, rho = 2700 kg/m^3 (G from E and nu).
    w(card("MAT1", 1, 7.0e10, None, 0.33, 2700.0))
    # 40 mm x 40 mm x 2 mm square tube: A = 3.04e-4 m^2, I = 7.3e-8 m^4, J = 1.1e-7 m^4.
    w(card("PBAR", 1, 1, 3.04e-4, 7.3e-8, 7.3e-8, 1.1e-7))
    for k in range(nz):
        for j in range(ny):
            for i in range(nx):
                w(card("GRID", gid(i, j, k), None, float(i), float(j), float(k)))
    eid = 1
    for k in range(nz):
        for j in range(ny):
            for i in range(nx):
                g = gid(i, j, k)
                if i + 1 < nx:  # along x: orientation vector z
                    w(card("CBAR", eid, 1, g, gid(i + 1, j, k), 0.0, 0.0, 1.0)); eid += 1
                if j + 1 < ny:  # along y: orientation vector z
                    w(card("CBAR", eid, 1, g, gid(i, j + 1, k), 0.0, 0.0, 1.0)); eid += 1
                if k + 1 < nz:  # along z: orientation vector x
                    w(card("CBAR", eid, 1, g, gid(i, j, k + 1), 1.0, 0.0, 0.0)); eid += 1
    w(card("SPC1", 1, 123456, 1, "THRU", nx * ny))
    w("ENDDATA\n")
    with open(path, "w") as f:
        f.writelines(out)
    return {"path": path, "nx": nx, "ny": ny, "nz": nz, "grids": n_grids, "cbars": eid - 1,
            "aset": n_aset}


def write_plate(path, nx, ny, n_modes=20, width=2.0, thickness=0.005):
    """Flat CBAR grillage with diagonals (8-neighbour coupling) standing in for a width × width
    aluminium plate of the given thickness; edge y = 0 clamped. Each orthogonal bar carries the
    strip of plate it represents (A = h t, I1 = h t³/12 out of plane, I2 = t h³/12, J = h t³/6);
    the diagonals add a third of that for in-plane shear and twist."""
    if nx < 2 or ny < 2:
        raise ValueError("need nx, ny >= 2")
    gid = lambda i, j: 1 + i + nx * j  # edge y = 0: ids 1 .. nx
    n_aset = 6 * nx * (ny - 1)
    h = width / (max(nx, ny) - 1)
    t = thickness
    out = []
    w = out.append
    w(f"$ lattice.py: {nx} x {ny} CBAR plate grillage with diagonals, a-set {n_aset} DOFs (flexrom benchmark)\n")
    w(f"$ {width} m wide, {t} m thick equivalent aluminium plate, grid spacing {h:.6g} m; units: N, m, kg, s\n")
    w("SOL 103\nCEND\n")
    w(f"TITLE = CBAR plate grillage {nx}x{ny}\n")
    w("SPC = 1\nMETHOD = 1\n")
    w("BEGIN BULK\n")
    w(card("PARAM", "COUPMASS", 1))
    w(card("EIGRL", 1, None, None, n_modes))
    w(card("MAT1", 1, 7.0e10, None, 0.33, 2700.0))
    sig = lambda v: float(f"{v:.4e}")
    for pid, scale in ((1, 1.0), (2, 1.0 / 3.0)):
        w(card("PBAR", pid, 1, sig(scale * h * t), sig(scale * h * t**3 / 12), sig(scale * t * h**3 / 12),
               sig(scale * h * t**3 / 6)))
    for j in range(ny):
        for i in range(nx):
            w(card("GRID", gid(i, j), None, round(h * i, 9), round(h * j, 9), 0.0))
    eid = 1
    for j in range(ny):
        for i in range(nx):
            g = gid(i, j)
            if i + 1 < nx:
                w(card("CBAR", eid, 1, g, gid(i + 1, j), 0.0, 0.0, 1.0)); eid += 1
            if j + 1 < ny:
                w(card("CBAR", eid, 1, g, gid(i, j + 1), 0.0, 0.0, 1.0)); eid += 1
            if i + 1 < nx and j + 1 < ny:
                w(card("CBAR", eid, 2, g, gid(i + 1, j + 1), 0.0, 0.0, 1.0)); eid += 1
                w(card("CBAR", eid, 2, gid(i + 1, j), gid(i, j + 1), 0.0, 0.0, 1.0)); eid += 1
    w(card("SPC1", 1, 123456, 1, "THRU", nx))
    w("ENDDATA\n")
    with open(path, "w") as f:
        f.writelines(out)
    return {"path": path, "nx": nx, "ny": ny, "nz": 1, "grids": nx * ny, "cbars": eid - 1, "aset": n_aset}


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("output", help="BDF file to write")
    p.add_argument("--size", choices=sorted(PRESETS) + sorted(PLATE_PRESETS), help="preset dimensions")
    p.add_argument("--dims", nargs=3, type=int, metavar=("NX", "NY", "NZ"))
    p.add_argument("--plate", nargs=2, type=int, metavar=("NX", "NY"), help="plate grillage of NX x NY grids")
    p.add_argument("--modes", type=int, default=20)
    a = p.parse_args(argv)
    if sum(bool(v) for v in (a.size, a.dims, a.plate)) != 1:
        p.error("give exactly one of --size, --dims or --plate")
    if a.plate or a.size in PLATE_PRESETS:
        nx, ny = a.plate if a.plate else PLATE_PRESETS[a.size]
        info = write_plate(a.output, nx, ny, a.modes)
        kind = f"{nx}x{ny} plate grillage"
    else:
        nx, ny, nz = PRESETS[a.size] if a.size else a.dims
        info = write_lattice(a.output, nx, ny, nz, a.modes)
        kind = f"{nx}x{ny}x{nz} grids"
    print(f"lattice: {info['path']}: {kind}, {info['cbars']} CBARs, a-set {info['aset']} DOFs", file=sys.stderr)


if __name__ == "__main__":
    main()
