#!/usr/bin/env python3
"""Write SYNTHETIC Nastran decks of high-lift components for the Craig-Bampton verification.

The components follow the modelling that [CB] (references/001_96ca356b8b6b758c.txt, section 3)
describes for its Nastran models, with invented dimensions (they are no aircraft's data):

  track_beam.bdf   a flap track beam (free-free, boundary = its attachments): a beam (CBEAM, three PBEAM sections along its length) at the
                   centre of mass, concentrated masses (CONM2) for fittings; a forward attachment
                   (grid 1), a spigot (grid 100) and two friction pads (grids 101, 102) on short
                   arms, and the tip (grid 31) where the check load goes.
  flap_body.bdf    a flap body: a beam at the shear centre, RBE2 arms to the nose, trailing edge and
                   centre of mass (CONM2) at three stations; connections to the inboard and outboard
                   track stations (grids 201, 202); trailing-edge point 303 for the check load.
  fairing.bdf      an outboard fairing: a tapered beam along the tail cone with masses, two pivot
                   grids (1, 2) and the tail-cone tip (grid 40).
  track_station.bdf  the track beam held by its attachments through CBUSH springs to ground
                   (forward attachment, spigot, inboard pad, outboard pad): the [CB] section 4.2
                   station, whose spring forces are the constraint forces of Tables 2 and 3.

Units: N, m, kg, s. Standard library only; the output is deterministic:
    python3 tools/models/high_lift_components.py data/models/high_lift
"""
import math
import os
import sys

STEEL = "MAT1,1,2.07E11,,0.3,7850.\n"
ALU = "MAT1,2,7.2E10,,0.33,2800.\n"


def real(v):
    s = "%.9G" % v
    if "." not in s and "E" not in s:
        s += "."
    return s


def grid(gid, x, y, z):
    return "GRID,%d,,%s,%s,%s\n" % (gid, real(x), real(y), real(z))


def header(title, sol=103, extra=""):
    return ("$ SYNTHETIC component for the flexrom Craig-Bampton verification (%s)\n"
            "$ written by tools/models/high_lift_components.py; invented dimensions, not aircraft data\n"
            "SOL %d\nCEND\nTITLE = %s\nECHO = NONE\n%sBEGIN BULK\nPARAM,COUPMASS,1\n" % (title, sol, title, extra))


def track_beam_bulk():
    """Bulk data of the track beam (shared by track_beam.bdf and track_station.bdf)."""
    s = STEEL
    # three sections: deep at the attachments, tapering to the tip (A, I1, I2, J)
    s += "PBEAM,11,1,4.0E-3,1.2E-5,4.0E-6,0.,6.0E-6\n"
    s += "PBEAM,12,1,3.0E-3,7.0E-6,2.5E-6,0.,3.5E-6\n"
    s += "PBEAM,13,1,2.0E-3,3.0E-6,1.2E-6,0.,1.5E-6\n"
    n, length = 30, 1.5
    for i in range(n + 1):
        x = length * i / n
        z = -0.08 * (x / length) ** 2  # the track curves down toward the tip
        s += grid(i + 1, x, 0.0, z)
    for e in range(1, n + 1):
        pid = 11 if e <= 10 else (12 if e <= 20 else 13)
        s += "CBEAM,%d,%d,%d,%d,0.,1.,0.\n" % (e, pid, e, e + 1)
    # fittings and carriage as concentrated masses with offsets
    for mid, (g, m, dz) in enumerate([(6, 1.8, 0.04), (16, 2.5, -0.05), (26, 1.2, 0.03)]):
        s += "CONM2,%d,%d,,%s,0.,0.,%s\n+,0.01,,0.01,,,0.01\n" % (901 + mid, g, real(m), real(dz))
    # attachments on short stiff arms: spigot below grid 11, pads either side of grid 13
    s += "PBEAM,14,1,6.0E-3,2.0E-5,2.0E-5,0.,3.0E-5\n"
    s += grid(100, 0.5, 0.0, -0.06) + "CBEAM,100,14,11,100,1.,0.,0.\n"
    s += grid(101, 0.6, 0.07, 0.0) + "CBEAM,101,14,13,101,0.,0.,1.\n"
    s += grid(102, 0.6, -0.07, 0.0) + "CBEAM,102,14,13,102,0.,0.,1.\n"
    return s


def track_beam():
    s = header("track beam (free-free; attachments as boundary)", 103, "METHOD = 1\n")
    s += track_beam_bulk()
    s += "ASET1,123456,1,100,101,102\n"
    s += "EIGRL,1,,,20\n"
    return s + "ENDDATA\n"


def track_station():
    """The track beam on its attachment springs ([CB] 4.2), a 1000 N trisectrix load at the tip."""
    s = header("track station on attachment springs", 101, "SUBCASE 1\n  LOAD = 1\n")
    s += track_beam_bulk()
    # attachment stiffnesses (N/m, N m/rad): the pads carry most of the load, as in [CB]
    s += "PBUSH,21,K,2.0E8,2.0E8,2.0E8,1.0E5,1.0E5,1.0E5\n"   # forward attachment
    s += "PBUSH,22,K,5.0E7,5.0E7,5.0E7,0.,0.,0.\n"           # spigot (a pin)
    s += "PBUSH,23,K,8.0E8,8.0E8,8.0E8,0.,0.,0.\n"           # pads
    s += "CBUSH,1001,21,1,,,,,0\n"
    s += "CBUSH,1002,22,100,,,,,0\n"
    s += "CBUSH,1003,23,101,,,,,0\n"
    s += "CBUSH,1004,23,102,,,,,0\n"
    # 1000 N along (1,1,1)/sqrt(3): scale 1000/sqrt(3) to full precision, N = (1, 1, 1)
    s += "FORCE,1,31,,%s,1.,1.,1.\n" % ("%.17G" % (1000.0 / math.sqrt(3.0)))
    return s + "ENDDATA\n"


def flap_body():
    s = header("flap body (free-free; track-station connections as boundary)", 103, "METHOD = 1\n")
    s += ALU
    s += "PBEAM,31,2,6.0E-3,4.0E-6,9.0E-5,0.,1.2E-5\n"  # chordwise-stiff, thin box
    n, span = 24, 4.0
    for i in range(n + 1):
        s += grid(i + 1, 0.0, span * i / n, 0.0)
    for e in range(1, n + 1):
        s += "CBEAM,%d,31,%d,%d,1.,0.,0.\n" % (e, e, e + 1)
    # nose, trailing edge and centre of mass at three stations, on RBE2 arms
    rid = 301
    for k, g in enumerate([5, 13, 21]):
        y = span * (g - 1) / n
        nose, te, cg = 300 + 10 * k + 1, 300 + 10 * k + 2, 300 + 10 * k + 3
        s += grid(nose, -0.25, y, 0.02) + grid(te, 0.55, y, -0.03) + grid(cg, 0.08, y, 0.0)
        s += "RBE2,%d,%d,123456,%d,%d,%d\n" % (rid, g, nose, te, cg)
        rid += 1
        s += "CONM2,%d,%d,,6.0,,,,\n+,0.05,,0.4,,,0.4\n" % (950 + k, cg)
    # connections to the track stations (carriage grids below the flap)
    s += "PBEAM,32,2,8.0E-3,2.0E-5,2.0E-5,0.,3.0E-5\n"
    s += grid(201, 0.1, span * 6 / n, -0.15) + "CBEAM,201,32,7,201,1.,0.,0.\n"
    s += grid(202, 0.1, span * 18 / n, -0.15) + "CBEAM,202,32,19,202,1.,0.,0.\n"
    s += "ASET1,123456,201,202\n"
    s += "EIGRL,1,,,20\n"
    return s + "ENDDATA\n"


def fairing():
    s = header("outboard fairing, held at its pivots", 103, "METHOD = 1\n")
    s += ALU
    n, length = 36, 2.4
    # tapered tail cone: properties fall with the radius
    pid = 40
    for i in range(n + 1):
        x = length * i / n
        s += grid(i + 3, x, 0.0, -0.2 * x / length)
    for e in range(1, n + 1):
        r = 0.25 * (1 - 0.7 * (e - 0.5) / n)
        t = 0.002
        a = 2 * math.pi * r * t
        i_ = math.pi * r ** 3 * t
        s += "PBEAM,%d,2,%s,%s,%s,0.,%s\n" % (pid + e, real(a), real(i_), real(i_), real(2 * i_))
        s += "CBEAM,%d,%d,%d,%d,0.,0.,1.\n" % (e, pid + e, e + 2, e + 3)
    for k, g in enumerate([8, 16, 24, 32]):
        s += "CONM2,%d,%d,,%s\n" % (960 + k, g, real(3.0 - 0.5 * k))
    # two pivots on arms from the front of the cone
    s += "PBEAM,80,2,5.0E-3,1.0E-5,1.0E-5,0.,2.0E-5\n"
    s += grid(1, 0.2, 0.15, 0.1) + "CBEAM,901,80,5,1,0.,0.,1.\n"
    s += grid(2, 0.2, -0.15, 0.1) + "CBEAM,902,80,5,2,0.,0.,1.\n"
    # tail-cone tip: the last grid is 39; one more short segment to grid 40
    s += grid(40, length + 0.05, 0.0, -0.2) + "CBEAM,903,%d,39,40,0.,0.,1.\n" % (pid + n)
    s += "ASET1,123456,1,2\n"
    s += "EIGRL,1,,,20\n"
    return s + "ENDDATA\n"


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else "data/models/high_lift"
    os.makedirs(out, exist_ok=True)
    for name, text in [("track_beam.bdf", track_beam()), ("track_station.bdf", track_station()),
                       ("flap_body.bdf", flap_body()), ("fairing.bdf", fairing())]:
        with open(os.path.join(out, name), "w") as f:
            f.write(text)
        print("wrote", os.path.join(out, name))


if __name__ == "__main__":
    main()
