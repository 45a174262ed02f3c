#!/usr/bin/env python3
"""Clamped thin-walled box wing (and a solid cantilever block) as a Nastran SOL 103 deck and as
the same mesh for CalculiX.

  wingbox.py OUT.bdf [--preset 10k|50k|200k|1m | --nx NX] [--no-caps] [--stringers K]
             [--ccx OUT.inp [--ccx-element S4|S8R]] [--modes 20] [--lumped]
  wingbox.py --solid OUT.bdf [--solid-dims NX NY NZ] [--ccx OUT.inp [--ccx-element C3D8|C3D20R]]

Wing box (units N, m, kg, s; aluminium 7075: E = 71.7 GPa, nu = 0.33, rho = 2810 kg/m^3):
  span 10 m along +y from the clamped root (y = 0); box chord 2.0 m and depth 0.4 m at the root,
  both scaled linearly to `taper` (default 0.5) at the tip; the front spar lies at x = 0, the
  rear spar at x = chord(y), the skins at z = +-depth(y)/2 (mid-surfaces).
  upper and lower skins (PSHELL 1, t = 4 mm), front and rear spars (PSHELL 2, t = 5 mm),
  ribs (PSHELL 3, t = 3 mm) at 20 equally spaced stations out to the tip, all CQUAD4;
  spar caps at the four skin-spar corners (CBAR, PBARL BAR 30 x 30 mm), optional stringers every
  K-th chordwise skin grid line (CBAR, PBARL BAR 15 x 15 mm). Square bar sections, so that the
  orientation conventions of Nastran and CalculiX cannot differ.
  Refinement: NX elements across the chord, NX/5 (at least 2) through the depth and 5 NX along
  the span (elements about chord/NX square at the root, shrinking with the taper). The a-set
  has about 96 NX^2 DOFs; presets: 10k (NX 10), 50k (NX 23), 200k (NX 46), 1m (NX 102).
  --thickness-scale S multiplies the three thicknesses (the global bending and torsion modes
  hardly change, the skin panel modes rise by S).
  Root grids clamped (SPC1 123456). Case control SPC = 1, METHOD = 1, EIGRL ND = --modes.
  PARAM,COUPMASS,1 (consistent mass), since CalculiX always uses a consistent mass matrix and
  the comparison should differ by discretization only; --lumped leaves it out (Nastran's
  default, lumped translational mass).

CalculiX deck (--ccx): the same geometry, elements S4 (the same mesh, bilinear) or S8R (the
same element grid with mid-side nodes, quadratic with reduced integration: the converged
reference, since CalculiX expands shells into solids and its S4 is stiff), B31 (S4) or B32
(S8R) beams with *BEAM SECTION, SECTION=RECT, *BOUNDARY on the root, *FREQUENCY for --modes.
CalculiX also expands beams into solids attached to the expanded shells; --no-caps leaves caps
and stringers out of both decks for a clean shell-only comparison.

Solid block (--solid): a cantilever block 1.0 x 0.4 x 0.3 m (x, y, z), clamped at x = 0,
CHEXA (8 nodes) + PSOLID for flexrom and C3D8 (same mesh) or C3D20R (same element grid with
mid-edge nodes) for CalculiX; default NX NY NZ = 20 8 6.

Only the standard library is used: runs with any python3.
"""
import argparse
import sys

E, NU, RHO = 71.7e9, 0.33, 2810.0
PRESETS = {"10k": 10, "50k": 23, "200k": 46, "1m": 102}
THICKNESS = {1: 0.004, 2: 0.005, 3: 0.003}  # PSHELL 1 skins, 2 spars, 3 ribs (m)


def fmt(v):
    """A free-field real with full precision (always with '.' or an exponent)."""
    s = repr(float(v))
    return s if ("." in s or "e" in s or "inf" in s) else s + "."


def small_field(name, *fields):
    """A small-field card, continuation lines of 8 fields with blank markers."""
    vals = []
    for f in fields:
        if f is None:
            s = ""
        elif isinstance(f, float):
            s = repr(f)
            if len(s) > 8:
                s = f"{f:.2e}".replace("e-0", "-").replace("e+0", "+").replace("e-", "-").replace("e+", "+")
        else:
            s = str(f)
        if len(s) > 8:
            raise ValueError(f"{name}: value {f!r} does not fit in 8 characters")
        vals.append(s)
    lines = [name.ljust(8) + "".join(v.rjust(8) for v in vals[:8])]
    rest = vals[8:]
    while rest:
        lines.append(" " * 8 + "".join(v.rjust(8) for v in rest[:8]))
        rest = rest[8:]
    return "\n".join(lines) + "\n"


class Mesh:
    """Grids (id -> xyz), shells (pid, nodes: 4 corners [+ 4 mid-sides]), beams (pid, nodes:
    2 ends [+ mid], orientation vector), solids (pid, nodes), clamped grid ids."""

    def __init__(self):
        self.xyz = {}
        self.ids = {}
        self.shells = []
        self.beams = []
        self.solids = []
        self.clamped = []

    def node(self, key, xyz):
        i = self.ids.get(key)
        if i is None:
            i = len(self.ids) + 1
            self.ids[key] = i
            self.xyz[i] = xyz
        return i


def wingbox_mesh(nx, order=1, caps=True, stringers=0, span=10.0, chord=2.0, depth=0.4, taper=0.5, n_ribs=20):
    nz = max(2, round(nx * depth / chord))
    ny = max(n_ribs, round(nx * span / chord))
    ny = (ny + n_ribs - 1) // n_ribs * n_ribs  # ribs on element boundaries
    p = order
    A, B, J = p * nx, p * nz, p * ny  # lattice sizes

    def xyz(a, b, j):
        eta = j / J
        scale = 1.0 - (1.0 - taper) * eta
        return (chord * scale * a / A, span * eta, depth * scale * (b / B - 0.5))

    m = Mesh()
    # Root grids first (ids 1..N) so that one SPC1 ... THRU clamps them: the perimeter at j = 0.
    perimeter = [(a, b) for b in (0, B) for a in range(A + 1)] + [(a, b) for a in (0, A) for b in range(1, B)]
    for a, b in perimeter:
        m.node((a, b, 0), xyz(a, b, 0))
    m.clamped = list(range(1, len(m.ids) + 1))

    def nid(a, b, j):
        return m.node((a, b, j), xyz(a, b, j))

    def quad(pid, c):  # c(u, v) -> lattice key, u, v in {0, ..., p}
        corners = [c(0, 0), c(p, 0), c(p, p), c(0, p)]
        nodes = [nid(*k) for k in corners]
        if p == 2:
            nodes += [nid(*k) for k in (c(1, 0), c(2, 1), c(1, 2), c(0, 1))]
        m.shells.append((pid, nodes))

    for s in range(ny):
        j = p * s
        for i in range(nx):  # skins: upper (b = B) and lower (b = 0)
            a = p * i
            quad(1, lambda u, v, a=a, j=j: (a + u, B, j + v))
            quad(1, lambda u, v, a=a, j=j: (a + u, 0, j + v))
        for k in range(nz):  # spars: front (a = 0) and rear (a = A)
            b = p * k
            quad(2, lambda u, v, b=b, j=j: (0, b + u, j + v))
            quad(2, lambda u, v, b=b, j=j: (A, b + u, j + v))
    rib_every = ny // n_ribs
    for r in range(1, n_ribs + 1):
        j = p * r * rib_every
        for i in range(nx):
            for k in range(nz):
                quad(3, lambda u, v, a=p * i, b=p * k, j=j: (a + u, b + v, j))

    lines = []
    if caps:
        lines += [(11, a, b) for a in (0, A) for b in (0, B)]
    if stringers:
        lines += [(12, p * i, b) for i in range(stringers, nx, stringers) for b in (0, B)]
    for pid, a, b in lines:
        for s in range(ny):
            j = p * s
            nodes = [nid(a, b, j), nid(a, b, j + p)]
            if p == 2:
                nodes.insert(1, nid(a, b, j + 1))
            m.beams.append((pid, nodes, (0.0, 0.0, 1.0)))
    m.info = {"nx": nx, "nz": nz, "ny": ny, "order": order}
    return m


def block_mesh(nx, ny, nz, order=1, size=(1.0, 0.4, 0.3)):
    p = order
    A, B, C = p * nx, p * ny, p * nz
    m = Mesh()

    def xyz(a, b, c):
        return (size[0] * a / A, size[1] * b / B, size[2] * c / C)

    for b in range(B + 1):  # clamped face x = 0 first
        for c in range(C + 1):
            if p == 2 and b % 2 and c % 2:
                continue  # face centres are not nodes of serendipity elements
            m.node((0, b, c), xyz(0, b, c))
    m.clamped = list(range(1, len(m.ids) + 1))

    def nid(a, b, c):
        return m.node((a, b, c), xyz(a, b, c))

    for i in range(nx):
        for j in range(ny):
            for k in range(nz):
                a, b, c = p * i, p * j, p * k
                cor = [(a, b, c), (a + p, b, c), (a + p, b + p, c), (a, b + p, c)]
                cor += [(x, y, z + p) for x, y, z in cor]
                nodes = [nid(*q) for q in cor]
                if p == 2:  # Abaqus/CalculiX C3D20 order: bottom edges, top edges, vertical edges
                    mid = lambda q1, q2: tuple((u + v) // 2 for u, v in zip(q1, q2))
                    edges = [(0, 1), (1, 2), (2, 3), (3, 0), (4, 5), (5, 6), (6, 7), (7, 4),
                             (0, 4), (1, 5), (2, 6), (3, 7)]
                    nodes += [nid(*mid(cor[e0], cor[e1])) for e0, e1 in edges]
                m.solids.append((1, nodes))
    m.info = {"nx": nx, "ny": ny, "nz": nz, "order": order}
    return m


def write_atomic(path, text):
    tmp = path + ".tmp"
    with open(tmp, "w") as f:
        f.write(text)
    import os

    os.replace(tmp, path)


def write_bdf(m, path, title, n_modes=20, coupmass=True, thickness=None):
    if m.info["order"] != 1:
        raise ValueError("the Nastran deck is written for the linear mesh only")
    out = []
    w = out.append
    w(f"$ wingbox.py: {title}\n$ units: N, m, kg, s\n")
    w(f"$ {len(m.xyz)} grids, {len(m.shells)} CQUAD4, {len(m.beams)} CBAR, {len(m.solids)} CHEXA; "
      f"a-set {(3 if m.solids else 6) * (len(m.xyz) - len(m.clamped))} DOFs\n")
    w("SOL 103\nCEND\n")
    w(f"TITLE = {title}\nSPC = 1\nMETHOD = 1\nBEGIN BULK\n")
    if coupmass:
        w("PARAM,COUPMASS,1\n")
    w(f"EIGRL,1,,,{n_modes}\n")
    w(f"MAT1,1,{fmt(E)},,{fmt(NU)},{fmt(RHO)}\n")
    if m.shells:
        for pid, t in (thickness or THICKNESS).items():
            w(f"PSHELL,{pid},1,{fmt(t)},1,,1\n")
    if m.beams:
        w(small_field("PBARL", 11, 1, None, "BAR", None, None, None, None, 0.03, 0.03))
        w(small_field("PBARL", 12, 1, None, "BAR", None, None, None, None, 0.015, 0.015))
    if m.solids:
        w("PSOLID,1,1\n")
    for i, (x, y, z) in m.xyz.items():
        w(f"GRID,{i},,{fmt(x)},{fmt(y)},{fmt(z)}\n")
    eid = 1
    for pid, nodes in m.shells:
        w(f"CQUAD4,{eid},{pid},{nodes[0]},{nodes[1]},{nodes[2]},{nodes[3]}\n")
        eid += 1
    for pid, nodes, v in m.beams:
        w(f"CBAR,{eid},{pid},{nodes[0]},{nodes[-1]},{fmt(v[0])},{fmt(v[1])},{fmt(v[2])}\n")
        eid += 1
    for pid, nodes in m.solids:
        w(small_field("CHEXA", eid, pid, *nodes))
        eid += 1
    w(f"SPC1,1,{'123' if m.solids else '123456'},{m.clamped[0]},THRU,{m.clamped[-1]}\n")
    w("ENDDATA\n")
    write_atomic(path, "".join(out))


def write_inp(m, path, title, n_modes=20, element=None, thickness=None):
    out = []
    w = out.append
    w(f"** wingbox.py: {title}\n** units: N, m, kg, s\n*HEADING\n{title}\n*NODE, NSET=NALL\n")
    for i, (x, y, z) in m.xyz.items():
        w(f"{i}, {x!r}, {y!r}, {z!r}\n")

    def elements(etype, elset, rows, start):
        w(f"*ELEMENT, TYPE={etype}, ELSET={elset}\n")
        eid = start
        for nodes in rows:
            ids = [str(eid)] + [str(n) for n in nodes]
            # at most 16 entries per line; continuation lines end the previous with a comma
            chunks = [ids[k:k + 16] for k in range(0, len(ids), 16)]
            w(",\n".join(", ".join(c) for c in chunks) + "\n")
            eid += 1
        return eid

    eid = 1
    order = m.info["order"]
    shell_type = element or ("S4" if order == 1 else "S8R")
    beam_type = "B31" if order == 1 else "B32"
    solid_type = element or ("C3D8" if order == 1 else "C3D20R")
    for pid in sorted({pid for pid, _ in m.shells}):
        eid = elements(shell_type, f"SHELL{pid}", [n for q, n in m.shells if q == pid], eid)
    for pid in sorted({pid for pid, _, _ in m.beams}):
        eid = elements(beam_type, f"BEAM{pid}", [n for q, n, _ in m.beams if q == pid], eid)
    if m.solids:
        eid = elements(solid_type, "SOLID1", [n for _, n in m.solids], eid)
    w("*NSET, NSET=ROOT\n")
    for k in range(0, len(m.clamped), 16):
        w(", ".join(str(i) for i in m.clamped[k:k + 16]) + "\n")
    w(f"*MATERIAL, NAME=AL\n*ELASTIC\n{E!r}, {NU!r}\n*DENSITY\n{RHO!r}\n")
    for pid, t in (thickness or THICKNESS).items():
        if any(q == pid for q, _ in m.shells):
            w(f"*SHELL SECTION, ELSET=SHELL{pid}, MATERIAL=AL\n{t!r}\n")
    for pid, side in ((11, 0.03), (12, 0.015)):
        if any(q == pid for q, _, _ in m.beams):
            v = next(v for q, _, v in m.beams if q == pid)
            w(f"*BEAM SECTION, ELSET=BEAM{pid}, MATERIAL=AL, SECTION=RECT\n{side!r}, {side!r}\n"
              f"{v[0]!r}, {v[1]!r}, {v[2]!r}\n")
    if m.solids:
        w("*SOLID SECTION, ELSET=SOLID1, MATERIAL=AL\n")
    w(f"*BOUNDARY\nROOT, 1, {3 if m.solids else 6}\n")
    w(f"*STEP\n*FREQUENCY\n{n_modes}\n*END STEP\n")
    write_atomic(path, "".join(out))


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("output", help="Nastran deck to write (.bdf)")
    p.add_argument("--preset", choices=sorted(PRESETS), help="refinement preset (a-set DOFs)")
    p.add_argument("--nx", type=int, help="elements across the chord")
    p.add_argument("--taper", type=float, default=0.5)
    p.add_argument("--no-caps", action="store_true", help="no spar caps (and no stringers)")
    p.add_argument("--stringers", type=int, default=0, metavar="K", help="a stringer every K-th skin grid line")
    p.add_argument("--thickness-scale", type=float, default=1.0, metavar="S",
                   help="multiply all shell thicknesses (S > 1 moves the skin panel modes above the global ones)")
    p.add_argument("--modes", type=int, default=20)
    p.add_argument("--lumped", action="store_true", help="no PARAM,COUPMASS,1")
    p.add_argument("--ccx", metavar="OUT.inp", help="also write the CalculiX deck")
    p.add_argument("--ccx-element", choices=["S4", "S8R", "C3D8", "C3D20R"],
                   help="CalculiX element (default S8R for shells, C3D20R for the block)")
    p.add_argument("--solid", action="store_true", help="the solid cantilever block instead of the wing box")
    p.add_argument("--solid-dims", nargs=3, type=int, default=(20, 8, 6), metavar=("NX", "NY", "NZ"))
    a = p.parse_args(argv)
    if a.solid:
        nx, ny, nz = a.solid_dims
        title = f"solid cantilever block {nx}x{ny}x{nz} CHEXA"
        m = block_mesh(nx, ny, nz)
        write_bdf(m, a.output, title, a.modes, coupmass=not a.lumped)
        if a.ccx:
            el = a.ccx_element or "C3D20R"
            if el not in ("C3D8", "C3D20R"):
                p.error("the block takes --ccx-element C3D8 or C3D20R")
            mc = m if el == "C3D8" else block_mesh(nx, ny, nz, order=2)
            write_inp(mc, a.ccx, title + f" ({el})", a.modes, element=el)
        n_aset = 3 * (len(m.xyz) - len(m.clamped))
    else:
        if bool(a.preset) == bool(a.nx):
            p.error("give exactly one of --preset or --nx")
        nx = PRESETS[a.preset] if a.preset else a.nx
        caps = not a.no_caps
        stringers = 0 if a.no_caps else a.stringers
        m = wingbox_mesh(nx, caps=caps, stringers=stringers, taper=a.taper)
        title = (f"wing box nx={nx} nz={m.info['nz']} ny={m.info['ny']}" + ("" if caps else ", no caps") +
                 (f", stringers every {stringers}" if stringers else ""))
        th = {pid: a.thickness_scale * t for pid, t in THICKNESS.items()}
        if a.thickness_scale != 1.0:
            title += f", thickness x{a.thickness_scale:g}"
        write_bdf(m, a.output, title, a.modes, coupmass=not a.lumped, thickness=th)
        if a.ccx:
            el = a.ccx_element or "S8R"
            if el not in ("S4", "S8R"):
                p.error("the wing box takes --ccx-element S4 or S8R")
            mc = m if el == "S4" else wingbox_mesh(nx, order=2, caps=caps, stringers=stringers, taper=a.taper)
            write_inp(mc, a.ccx, title + f" ({el})", a.modes, element=el, thickness=th)
        n_aset = 6 * (len(m.xyz) - len(m.clamped))
    print(f"wingbox: {a.output}: {title}: {len(m.xyz)} grids, a-set {n_aset} DOFs"
          + (f"; CalculiX deck {a.ccx}" if a.ccx else ""), file=sys.stderr)


if __name__ == "__main__":
    main()
