#!/usr/bin/env python3
"""Write data/models/regional_gfem/: a SYNTHETIC global finite element model (GFEM) of a regional jet.

Not any aircraft's data. The layout and dimensions are those of the shipped beam-and-mass aircraft
(tools/models/beam_aircraft.py: 33 m fuselage, 27.4 m span, low wing with winglets, T-tail, two
wing-mounted engines) and the stiffnesses and masses were sized by hand so that the free-free modes
fall near [GAP] Table 2 (references/000_f5bdf81bf7c08642.txt, modes 9-26 at 7-28 Hz) in order and
character; the total mass and centre of gravity are the beam aircraft's (its ground-test
configuration): 30 131.4 kg at x = 16.919 m, z = -0.371 m.

  regional_gfem.py [--size default|1m | --density N] [--out DIR] [--flap FLAP.bdf] [--quiet]

Structure (units N, m, kg, s; Nastran aircraft axes: x aft with the nose at x = 0, y to the right
wing, z up; free-free, no SPC; mirror symmetric about y = 0 except the massless flap attachments):
  fuselage   CQUAD4 skin on frames every 0.5 m (CBAR rings), CBAR stringers at every grid line
             along x, cabin floor (CBAR floor beams at every frame from x = 1.5 to 26 m, four CBAR
             seat rails at y = +-0.5 and +-0.95 m, CROD struts to the frames), a cut-out in the
             lower lobe for the wing centre box; nose drooped so the floor is level, tail cone
             upswept (straight crown line); open ends closed by their frames.
  wings      a box of CQUAD4 skins, front and rear spar webs and streamwise ribs, CBAR spar caps at
             the four corners and CBAR stringers on both skins; a centre box through the lower lobe
             of the fuselage (its upper skin meets the fuselage skin along the side-of-body line,
             its spar webs close the cut-out), the outer wings swept and with dihedral, a winglet
             (a bent box: an elbow about the wing tip's chord line, then a straight tapered box).
  fin, tailplane   boxes of skins, spars, ribs and caps; the fin's root rib shares the fuselage's
             crown grids and is tied to the neighbouring fuselage grids by RBE2 links; the
             tailplane sits on the fin tip on six RBE2 links at its front and rear spars (the
             pivot and the actuator of a T-tail).
  pylons     CBEAM sticks from two RBE2 spiders on the wing box (front spar and lower skin
             between the two pylon ribs) to the engine's centre of gravity, where the engine is a
             CONM2.
Non-structural mass: PSHELL/PBAR NSM (systems and lining on the fuselage skin, floor panels,
seats and payload on the seat rails, cargo on the lower-lobe skin) and CONM2 (leading- and
trailing-edge structure and systems of the wing and tails on their spar corner grids, cockpit
equipment, APU, engines, pylon equipment). The payload's amount and its linear distribution along
the cabin and the cargo are solved for so that the total mass and centre of gravity are the beam
aircraft's (to round-off).

Numbering (an interface the GFEM-to-beam and the study case files rely on): every member has its
own block of grid and element ids and of property ids:
    fuselage (with the centre box)  grids/elements 1 000 001-, properties 1001-1999
    wing_right (with winglet)       2 000 001-, 2001-2999      wing_left        3 000 001-, 3001-3999
    tailplane_right (y >= 0)        4 000 001-, 4001-4499      tailplane_left   4 500 001-, 4501-4999
    fin                             5 000 001-, 5001-5999
    pylon_right (with engine)       6 000 001-, 6001-6499      pylon_left       6 500 001-, 6501-6999
  joints (RBE2 between members)     9 000 001-
  flap attachments 7001-7010 (RBE2 9101-9110 to the right wing's rear spar, flap_attachments.csv),
  cabin sensors 8001-8012 (RBE2 9201-9212 to the cockpit floor and the seat rails, sensors.csv),
  SET1 9 100 000 + 1000 m + k: the grids of station k of member m (m = 1 fuselage, 2 wing_right,
  3 wing_left, 4 fin, 5 tailplane_right, 6 tailplane_left, 7 pylon_right, 8 pylon_left), listed
  with the reference axes in beam_members.toml, the `flexrom reduce beam` case of this GFEM.
The flap (issue 17's demonstrator) belongs to no member; --flap FLAP.bdf adds an INCLUDE of a flap
deck whose supports end on the grids 7001-7010 (see README.md).

Files written: regional_gfem.bdf (SOL 103 deck), sensors.csv, flap_attachments.csv,
mass_properties.json (the generator's own sums: mass and centre of gravity per member and in
total, for the ctest against `flexrom mass`), beam_members.toml. Sizes: --size default (about
60 000 DOFs, the shipped deck) or --size 1m (about 1.0 million DOFs, written on demand), or
--density N (elements per frame bay; default 2, 1m 8).

Standard library only; deterministic: python3 tools/models/regional_gfem.py [options]
"""
import argparse
import json
import math
import os
import sys

E, G, RHO = 7.0e10, 2.7e10, 2800.0  # aluminium alloy, as the beam aircraft
MID = 1001
TWO_PI = 2.0 * math.pi

# ---- geometry (metres) -------------------------------------------------------------------------
R_CABIN = 1.65
FUS_LENGTH = 33.0
FRAME_PITCH = 0.5
NOSE_END, TAIL_START = 4.0, 26.0
FLOOR_Z = -0.55
FLOOR_X = (1.5, 26.0)
RAIL_Y = (0.5, 0.95)
CABIN_X = (6.0, 24.5)  # seats and passengers (galley and lavatory aft of them)
SEATED_CG = 0.45  # above the seat rails
# wing planform of the beam aircraft: chord 5.2 -> 1.4 m from y = 1.6 to 13.7, elastic axis at
# 40 % chord through (15.5, 1.6) swept 25 degrees, dihedral 5 degrees
WING_TIP_Y = 13.7
X_FS_ROOT, X_RS_ROOT = 14.0, 16.5  # spar lines of the centre box (frame stations)
Z_TOP_ROOT, Z_BOT_ROOT = -1.10, -1.78  # centre box skins
DIHEDRAL = math.radians(5.0)
RIB_PITCH_OUTBOARD = 0.6
ENGINE_Y = 4.9
FLAP_Y = [2.0 + 4.5 * k / 7 for k in range(8)]  # flap track ribs (attachments 7001-7008)
WINGLET_BEND_RADIUS, WINGLET_CANT = 0.40, math.radians(73.0)  # 17 degrees from vertical
WINGLET_LENGTH, WINGLET_TAPER, WINGLET_SWEEP = 1.25, 0.5, math.radians(35.0)
# fin: box from the crown (z = 1.65) to the tip (z = 5.6)
FIN_ROOT_Z, FIN_TIP_Z = 1.65, 5.6
FIN_ROOT_BOX, FIN_TIP_BOX = (28.5, 30.5), (31.7, 33.1)
FIN_THICKNESS = 0.25  # box width / box chord
FIN_RIBS = 8
# tailplane: box from y = 0 on the fin tip, chord 1.2 -> 0.6 m, mid-chord swept 30 degrees
HT_SPAN = 5.2
HT_ROOT_BOX = FIN_TIP_BOX
HT_TIP_BOX_CHORD = 0.6
HT_SWEEP, HT_DIHEDRAL = math.radians(30.0), math.radians(3.0)
HT_DEPTH = 0.22  # box depth / box chord
HT_GAP = 0.05  # between the fin tip rib and the tailplane's lower skin (the fittings)
HT_RIBS = 10
ENGINE_CG_DX, ENGINE_CG_Z = -2.0, -2.1  # engine centre of gravity: x from the elastic axis, z

# ---- sizing (SI); the tuned values -------------------------------------------------------------
SIZING = {
    # fuselage
    "fus_skin": 2.5e-3, "cone_skin": 3.0e-3, "fus_skin_nsm": 10.0, "cone_skin_nsm": 7.0,
    "stringer_mean": 3.8e-3, "stringer_cos2": 1.6e-3,  # smeared thickness a + b cos(2 phi)
    "frame": (4.0e-4, 4.0e-7, 4.0e-6, 2.0e-8),  # A, I1 (out of plane), I2 (in plane), J
    "fin_frame": (25.0e-4, 1.0e-5, 1.0e-4, 1.0e-6),  # the forged frames under the fin root
    "floor_beam": (8.0e-4, 3.0e-5, 2.0e-6, 1.0e-7), "floor_nsm": 5.0,
    "rail": (4.0e-4, 2.0e-6, 4.0e-7, 5.0e-8), "strut": 3.0e-4,
    "cockpit_mass": 450.0, "galley_mass": 500.0, "apu_mass": 350.0,
    # wing box (values at the side of body, scaled with the local chord)
    "wing_skin_upper": 10.0e-3, "wing_skin_lower": 10.0e-3, "wing_stringers": 6.0e-3,
    "wing_spar": 8.0e-3, "wing_rib": 2.5e-3, "wing_cap": 15.0e-4,
    "rib_stiffener": (2.0e-4, 2.0e-6, 2.0e-7, 1.0e-8),  # A, I1 (out of the rib's plane), I2, J
    "centre_skin": 10.0e-3, "centre_spar": 8.0e-3, "centre_rib": 4.0e-3,
    "winglet_skin": 2.0e-3, "winglet_spar": 2.0e-3, "winglet_cap": 1.0e-4,
    "le_fraction": 0.26, "te_fraction": 0.74,  # of the wing's non-structural mass
    "le_chord": 0.0, "te_chord": 0.95,  # where those masses sit (fraction of the local chord)
    # fin and tailplane
    "fin_skin": 10.0e-3, "fin_spar": 5.0e-3, "fin_rib": 3.0e-3, "fin_cap": 15.0e-4,
    "ht_skin": 2.5e-3, "ht_spar": 3.0e-3, "ht_rib": 2.0e-3, "ht_cap": 4.0e-4, "ht_centre_rib": 8.0e-3,
    "fin_mass": 750.0, "ht_mass": 480.0,  # total, structure + edges and control surfaces
    # pylon and engine
    "pylon_aft": (0.02, 1.5e-3, 3.0e-3, 2.0e-3),  # A, I1 (lateral), I2 (vertical), J
    "pylon_fwd": (0.02, 1.5e-3, 1.5e-3, 2.0e-3),
    "engine_mass": 2100.0, "engine_inertia": (0.35, 1.3, 1.3),  # x m
    "pylon_mass": 450.0,
}
# the beam aircraft's wing mass per span (structure + CONM2), which the wing follows
BEAM_WING_LINE_MASS = (330.0, 84.0)  # kg/m at the 5.2 m chord: CONM2 (c/5.2)^1.5, beam (c/5.2)^2
TARGET_MASS, TARGET_CG = 30131.3958, (16.919114, 0.0, -0.371442)

MEMBERS = ["fuselage", "wing_right", "wing_left", "fin", "tailplane_right", "tailplane_left",
           "pylon_right", "pylon_left"]  # a member joins only members before it
ID_BASE = {"fuselage": 1000000, "wing_right": 2000000, "wing_left": 3000000,
           "tailplane_right": 4000000, "tailplane_left": 4500000, "fin": 5000000,
           "pylon_right": 6000000, "pylon_left": 6500000}
PID_BASE = {"fuselage": 1000, "wing_right": 2000, "wing_left": 3000, "tailplane_right": 4000,
            "tailplane_left": 4500, "fin": 5000, "pylon_right": 6000, "pylon_left": 6500}
JOINT_BASE = 9000000
SET_BASE = 9100000


# ---- small vector helpers ----------------------------------------------------------------------
def add(a, b):
    return (a[0] + b[0], a[1] + b[1], a[2] + b[2])


def sub(a, b):
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


def scale(a, s):
    return (a[0] * s, a[1] * s, a[2] * s)


def cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def norm(a):
    return math.sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2])


def lerp(a, b, t):
    return tuple(x + t * (y - x) for x, y in zip(a, b))


def flat_area_centroid(P):
    """Area and centroid of a flat triangle or quadrilateral (two triangles): the mass and first
    moment of a shell whose lumped mass is the integral of the shape functions (exact for flat
    elements, as flexrom's lumping is)."""
    area, moment = 0.0, (0.0, 0.0, 0.0)
    for a, b, c in [(P[0], P[1], P[2])] + ([(P[0], P[2], P[3])] if len(P) == 4 else []):
        ar = 0.5 * norm(cross(sub(b, a), sub(c, a)))
        area += ar
        moment = add(moment, scale(add(add(a, b), c), ar / 3.0))
    return area, scale(moment, 1.0 / area)


def real(v):
    """A free-field real that reads back to the double the generator uses (10 digits)."""
    s = "%.10G" % v
    if "." not in s:
        s = s.replace("E", ".E") if "E" in s else s + "."
    return s


def rounded(v):
    return float(real(v))


def fields(*values):
    out = []
    for v in values:
        if v is None:
            out.append("")
        elif isinstance(v, float):
            out.append(real(v))
        else:
            out.append(str(v))
    return ",".join(out)


def card(name, values, per_line=8):
    """A free-field card; long lists continue on lines that start with a comma."""
    values = list(values)
    head, rest = values[:per_line], values[per_line:]
    text = name + "," + fields(*head)
    while rest:
        text += "\n," + fields(*rest[:8])
        rest = rest[8:]
    return text + "\n"


# ---- the deck ----------------------------------------------------------------------------------
class Deck:
    """Grids, elements, properties and masses, with the generator's own mass bookkeeping: every
    element's mass and first moment computed exactly (flat shells: area and centroid; bars: length
    and mid-point; CONM2: mass at the grid plus its offset), summed per member."""

    def __init__(self):
        self.xyz = {}  # grid id -> (x, y, z) as written
        self.grid_member = {}
        self.next_grid = dict(ID_BASE)
        self.next_elem = dict(ID_BASE)
        self.next_pid = dict(PID_BASE)
        self.next_joint = JOINT_BASE
        self.shells, self.bars, self.beams, self.rods, self.masses, self.rigid = [], [], [], [], [], []
        self.rbe3s = []
        self.pshell, self.pbar, self.pbeam, self.prod = {}, {}, {}, {}
        self.prop_member = {}
        self.sets = {}
        self.mass = {m: [0.0, 0.0, 0.0, 0.0] for m in MEMBERS}  # m, m x, m y, m z
        self.grid_mass = {}  # lumped translational mass per grid (for the mode classifier)

    # grids
    def grid(self, member, p, gid=None):
        if gid is None:
            gid = self.next_grid[member] = self.next_grid[member] + 1
        assert gid not in self.xyz, gid
        self.xyz[gid] = tuple(rounded(c) for c in p)
        self.grid_member[gid] = member
        return gid

    # properties
    def new_pid(self, member):
        self.next_pid[member] += 1
        pid = self.next_pid[member]
        assert pid < PID_BASE[member] + (500 if member.startswith(("tailplane", "pylon")) else 1000), member
        self.prop_member[pid] = member
        return pid

    def add_pshell(self, member, t, nsm=0.0, name=""):
        pid = self.new_pid(member)
        self.pshell[pid] = (rounded(t), rounded(nsm), name)
        return pid

    def add_pbar(self, member, section, nsm=0.0, name=""):
        pid = self.new_pid(member)
        self.pbar[pid] = (tuple(rounded(v) for v in section), rounded(nsm), name)
        return pid

    def add_pbeam(self, member, section, nsm=0.0, name=""):
        pid = self.new_pid(member)
        self.pbeam[pid] = (tuple(rounded(v) for v in section), rounded(nsm), name)
        return pid

    def add_prod(self, member, area, name=""):
        pid = self.new_pid(member)
        self.prod[pid] = (rounded(area), name)
        return pid

    # elements
    def new_eid(self, member):
        self.next_elem[member] += 1
        return self.next_elem[member]

    def _book(self, member, m, centroid, grids, shares):
        b = self.mass[member]
        b[0] += m
        for k in range(3):
            b[k + 1] += m * centroid[k]
        for g, s in zip(grids, shares):
            self.grid_mass[g] = self.grid_mass.get(g, 0.0) + m * s

    def shell(self, member, pid, g):
        """CQUAD4 (4 grids) or CTRIA3 (3), flat: mass = (rho t + NSM) x area at the centroid."""
        eid = self.new_eid(member)
        self.shells.append((eid, pid, tuple(g)))
        t, nsm, _ = self.pshell[pid]
        area, centroid = flat_area_centroid([self.xyz[i] for i in g])
        self._book(member, (RHO * t + nsm) * area, centroid, g, [1.0 / len(g)] * len(g))
        return eid

    def bar(self, member, pid, ga, gb, v):
        return self._oriented_line(self.bars, self.pbar, member, pid, ga, gb, v)

    def beam(self, member, pid, ga, gb, v):
        return self._oriented_line(self.beams, self.pbeam, member, pid, ga, gb, v)

    def _oriented_line(self, cards, props, member, pid, ga, gb, v):
        """CBAR or CBEAM with orientation vector v: mass (rho A + NSM) x length at the mid-point."""
        eid = self.new_eid(member)
        cards.append((eid, pid, ga, gb, tuple(rounded(c) for c in v)))
        (a, _, _, _), nsm, _ = props[pid]
        self._line_mass(member, RHO * a + nsm, ga, gb)
        return eid

    def rod(self, member, pid, ga, gb):
        eid = self.new_eid(member)
        self.rods.append((eid, pid, ga, gb))
        a, _ = self.prod[pid]
        self._line_mass(member, RHO * a, ga, gb)
        return eid

    def _line_mass(self, member, mu, ga, gb):
        pa, pb = self.xyz[ga], self.xyz[gb]
        m = mu * norm(sub(pb, pa))
        self._book(member, m, scale(add(pa, pb), 0.5), (ga, gb), (0.5, 0.5))

    def conm2(self, member, g, m, offset=(0.0, 0.0, 0.0), inertia=(0.0, 0.0, 0.0)):
        eid = self.new_eid(member)
        m = rounded(m)
        offset = tuple(rounded(c) for c in offset)
        inertia = tuple(rounded(c) for c in inertia)
        self.masses.append((eid, g, m, offset, inertia))
        self._book(member, m, add(self.xyz[g], offset), (g,), (1.0,))
        return eid

    def rbe2(self, gn, gm, eid=None):
        if eid is None:
            self.next_joint += 1
            eid = self.next_joint
        self.rigid.append((eid, gn, tuple(gm)))
        return eid

    def mass_point(self, member, p, m, independents):
        """A lumped mass at p (a CONM2 on a grid of its own) carried by an RBE3 from the translations
        of the given structural grids (not on one line), so that the structure's rotations carry no
        offset mass: the usual way to hang leading-edge and control-surface masses on a box."""
        g = self.grid(member, p)
        self.conm2(member, g, m)
        self.next_joint += 1
        self.rbe3s.append((self.next_joint, g, tuple(independents)))
        return g

    def set1(self, sid, grids):
        assert sid not in self.sets
        self.sets[sid] = sorted(set(grids))


# ---- fuselage geometry -------------------------------------------------------------------------
def fus_scale(x):
    if x < NOSE_END:
        return 0.45 + 0.55 * x / NOSE_END
    if x > TAIL_START:
        return 1.0 - 0.55 * (x - TAIL_START) / (FUS_LENGTH - TAIL_START)
    return 1.0


def fus_centre_z(x):
    """Nose drooped so that the floor stays at FLOOR_Z; tail cone upswept under a straight crown."""
    s = fus_scale(x)
    if x < NOSE_END:
        return FLOOR_Z * (1.0 - s)
    if x > TAIL_START:
        return R_CABIN * (1.0 - s)
    return 0.0


PHI_FLOOR = math.acos(FLOOR_Z / R_CABIN)
PHI_BOX = math.acos(Z_TOP_ROOT / R_CABIN)
Y_SOB = R_CABIN * math.sin(PHI_BOX)  # side of body: where the centre box's upper skin meets the skin


def fus_point(x, phi):
    r = R_CABIN * fus_scale(x)
    return (x, r * math.sin(phi), fus_centre_z(x) + r * math.cos(phi))


# ---- wing geometry -----------------------------------------------------------------------------
def chord(y):
    return 5.2 + (y - 1.6) * (1.4 - 5.2) / (WING_TIP_Y - 1.6)


def leading_edge_x(y):
    return 15.5 + (y - 1.6) * math.tan(math.radians(25.0)) - 0.40 * chord(y)


F_FS = (X_FS_ROOT - leading_edge_x(Y_SOB)) / chord(Y_SOB)
F_RS = (X_RS_ROOT - leading_edge_x(Y_SOB)) / chord(Y_SOB)
H_ROOT = Z_TOP_ROOT - Z_BOT_ROOT
Z_MID_ROOT = 0.5 * (Z_TOP_ROOT + Z_BOT_ROOT)


def wing_depth(y):
    return H_ROOT * chord(y) / chord(Y_SOB)


def wing_mid_z(y):
    return Z_MID_ROOT + (y - Y_SOB) * math.tan(DIHEDRAL)


def wing_point(y, f, g):
    """Box point at span y, chord fraction f (of the box: 0 front spar, 1 rear spar), depth
    fraction g (0 lower skin, 1 upper skin); similar sections, so every panel is flat."""
    c = chord(y)
    return (leading_edge_x(y) + (F_FS + f * (F_RS - F_FS)) * c, y,
            wing_mid_z(y) + (g - 0.5) * wing_depth(y))


def elastic_axis(y):
    return (leading_edge_x(y) + 0.40 * chord(y), y, wing_mid_z(y))


def subdivide(stations, h):
    """Stations with each interval split into max(1, round(length / h)) equal parts."""
    out = [stations[0]]
    for a, b in zip(stations[:-1], stations[1:]):
        n = max(1, int(round(abs(b - a) / h)))
        out += [a + (b - a) * k / n for k in range(1, n)] + [b]
    return out


class Mesh:
    """Mesh sizes from the density N (elements per 0.5 m frame bay)."""

    def __init__(self, n):
        self.n = n
        self.h = FRAME_PITCH / n  # target element size
        self.wing_chord = int(round((X_RS_ROOT - X_FS_ROOT) / FRAME_PITCH)) * n  # = fuselage rings across the centre box
        self.fin_chord = int(round((FIN_ROOT_BOX[1] - FIN_ROOT_BOX[0]) / FRAME_PITCH)) * n
        self.depth = max(2, int(round(H_ROOT / self.h)))
        self.fin_width = 2 * max(1, int(round(0.2 / self.h)))  # even: a grid line at y = 0
        self.circ = [max(1, int(round(R_CABIN * d / self.h)))
                     for d in (PHI_FLOOR, PHI_BOX - PHI_FLOOR, math.pi - PHI_BOX)]


# ---- the model -----------------------------------------------------------------------------------
class Builder:
    def __init__(self, n, payload=(0.0, 0.0, 0.0)):
        self.payload = tuple(rounded(v) for v in payload)
        self.m = Mesh(n)
        self.d = Deck()
        self.ring_x = []  # fuselage ring stations
        self.F = {}  # (ring, circumferential index) -> grid
        self.stations = {mem: [] for mem in MEMBERS}  # (arc position point, [grids]) per station
        self.wing = {}  # per side: dict of node tables
        self.box = {}  # centre box node tables

    # -- fuselage skin, frames, stringers --------------------------------------------------------
    def fuselage_angles(self):
        n1, n2, n3 = self.m.circ
        right = [PHI_FLOOR * k / n1 for k in range(n1)]
        right += [PHI_FLOOR + (PHI_BOX - PHI_FLOOR) * k / n2 for k in range(n2)]
        right += [PHI_BOX + (math.pi - PHI_BOX) * k / n3 for k in range(n3 + 1)]
        self.J = len(right) - 1  # index of the keel
        self.j_floor, self.j_box = n1, n1 + n2
        # circumferential index ic: 0 crown, J keel, 2J - j on the left
        self.phi = right + [TWO_PI - right[j] for j in range(self.J - 1, 0, -1)]
        self.nc = len(self.phi)

    def ic(self, j, side):
        return j if side > 0 else (self.nc - j) % self.nc

    def build_fuselage(self):
        d, m = self.d, self.m
        self.fuselage_angles()
        frames = [FRAME_PITCH * k for k in range(int(round(FUS_LENGTH / FRAME_PITCH)) + 1)]
        self.ring_x = subdivide(frames, m.h)
        self.frame_rings = [i for i, x in enumerate(self.ring_x) if abs(x / FRAME_PITCH - round(x / FRAME_PITCH)) < 1e-9]
        self.ix_fs = self.ring_x.index(X_FS_ROOT)
        self.ix_rs = self.ring_x.index(X_RS_ROOT)
        assert self.ix_rs - self.ix_fs == m.wing_chord
        self.ix_fin = (self.ring_x.index(FIN_ROOT_BOX[0]), self.ring_x.index(FIN_ROOT_BOX[1]))
        lower = set(self.ic(j, s) for j in range(self.j_box + 1, self.J + 1) for s in (1, -1))
        for i, x in enumerate(self.ring_x):
            for c, phi in enumerate(self.phi):
                if self.ix_fs < i < self.ix_rs and c in lower:
                    continue  # the cut-out for the centre box
                self.F[(i, c)] = d.grid("fuselage", fus_point(x, phi))
        S = SIZING
        # zones along x: nose cone, forward cabin, centre box, aft cabin, tail cone
        zones = [(0.0, NOSE_END, "nose"), (NOSE_END, X_FS_ROOT, "forward cabin"),
                 (X_FS_ROOT, X_RS_ROOT, "centre"), (X_RS_ROOT, TAIL_START, "aft cabin"),
                 (TAIL_START, FUS_LENGTH, "tail cone")]
        self.zone_of = lambda x: next(k for k, (a, b, _) in enumerate(zones) if x <= b + 1e-9)
        cone = lambda k: zones[k][2] in ("nose", "tail cone")
        skin_pid = [d.add_pshell("fuselage", S["cone_skin"] if zones[k][2] == "tail cone" else S["fus_skin"],
                                 S["cone_skin_nsm"] if cone(k) else S["fus_skin_nsm"],
                                 "fuselage skin, %s" % zones[k][2]) for k in range(len(zones))]
        self.cargo_pid = {}
        frame_pid = d.add_pbar("fuselage", S["frame"], 0.0, "frames")
        fin_frame_pid = d.add_pbar("fuselage", S["fin_frame"], 0.0, "fin attachment frames")
        # stringers: smeared thickness a + b cos(2 phi), area = thickness x grid spacing
        str_pid = {}
        for j in range(self.J + 1):
            phi = self.phi[j]
            before = self.phi[j - 1] if j > 0 else -self.phi[1]
            after = self.phi[j + 1] if j < self.J else TWO_PI - self.phi[self.J - 1]
            dphi = 0.5 * (after - before)
            t = S["stringer_mean"] + S["stringer_cos2"] * math.cos(2 * phi)
            a = t * R_CABIN * dphi
            sec = (a, a * 1.0e-3, a * 1.0e-3, a * 1.0e-5)
            str_pid[j] = d.add_pbar("fuselage", sec, 0.0, "stringer at %.1f deg" % math.degrees(phi))
        self.skin_pid = skin_pid
        self.lower_arc = lower
        for i in range(len(self.ring_x) - 1):
            xm = 0.5 * (self.ring_x[i] + self.ring_x[i + 1])
            k = self.zone_of(xm)
            in_box = self.ix_fs <= i < self.ix_rs
            for c in range(self.nc):
                c2 = (c + 1) % self.nc
                if in_box and (c in lower or c2 in lower):
                    continue
                pid = skin_pid[k]
                crown = min(abs(math.sin(0.5 * self.phi[c])), abs(math.sin(0.5 * self.phi[c2]))) <= math.sin(math.radians(30.0)) + 1e-12
                crown = crown and max(abs(math.sin(0.5 * self.phi[c])), abs(math.sin(0.5 * self.phi[c2]))) <= math.sin(math.radians(30.0)) + 1e-12
                if crown and zones[k][2] != "nose" and zones[k][2] != "tail cone":
                    if k not in self.cargo_pid:
                        self.cargo_pid[k] = d.add_pshell("fuselage", S["fus_skin"], S["fus_skin_nsm"] + self.payload[2],
                                                         "fuselage crown, %s (with overhead stowage and systems)" % zones[k][2])
                    pid = self.cargo_pid[k]
                d.shell("fuselage", pid, [self.F[(i, c)], self.F[(i + 1, c)], self.F[(i + 1, c2)], self.F[(i, c2)]])
            # stringers along x
            for c in range(self.nc):
                if in_box and c in lower:
                    continue
                j = c if c <= self.J else self.nc - c
                d.bar("fuselage", str_pid[j], self.F[(i, c)], self.F[(i + 1, c)],
                      (0.0, math.sin(self.phi[c]), math.cos(self.phi[c])))
        # frames: rings every 0.5 m (upper arc only inside the box's cut-out)
        for i in self.frame_rings:
            inside = self.ix_fs < i < self.ix_rs
            for c in range(self.nc):
                c2 = (c + 1) % self.nc
                if inside and (c in lower or c2 in lower):
                    continue
                pid = fin_frame_pid if FIN_ROOT_BOX[0] - 1e-9 <= self.ring_x[i] <= FIN_ROOT_BOX[1] + 1e-9 else frame_pid
                d.bar("fuselage", pid, self.F[(i, c)], self.F[(i, c2)], (1.0, 0.0, 0.0))

    # -- floor -----------------------------------------------------------------------------------
    def build_floor(self):
        d, S = self.d, SIZING
        beam_pid = d.add_pbar("fuselage", S["floor_beam"], S["floor_nsm"], "floor beams (with the floor panels)")
        strut_pid = d.add_prod("fuselage", S["strut"], "floor struts")
        self.rail_pid = {}
        self.floor = {}  # (frame ring, y) -> grid
        rails = sorted([-y for y in RAIL_Y] + [0.0] + list(RAIL_Y))
        prev = None
        for i in self.frame_rings:
            x = self.ring_x[i]
            if not (FLOOR_X[0] - 1e-9 <= x <= FLOOR_X[1] + 1e-9):
                continue
            row = [self.F[(i, self.ic(self.j_floor, -1))]]
            for y in rails:
                g = self.d.grid("fuselage", (x, y, FLOOR_Z))
                self.floor[(i, y)] = g
                row.append(g)
            row.append(self.F[(i, self.ic(self.j_floor, 1))])
            for a, b in zip(row[:-1], row[1:]):
                d.bar("fuselage", beam_pid, a, b, (0.0, 0.0, 1.0))
            for s in (1, -1):  # struts from the outer rail to the frame below
                d.rod("fuselage", strut_pid, self.floor[(i, s * RAIL_Y[1])], self.F[(i, self.ic(self.j_box, s))])
            if prev is not None:
                if "rail" not in self.rail_pid:
                    self.rail_pid["rail"] = d.add_pbar("fuselage", S["rail"], 0.0, "seat rails")
                pid = self.rail_pid["rail"]
                for y in rails:
                    if y != 0.0:
                        d.bar("fuselage", pid, self.floor[(prev, y)], self.floor[(i, y)], (0.0, 0.0, 1.0))
            prev = i

    # -- wing centre box (fuselage member) -------------------------------------------------------
    def build_centre_box(self):
        d, m, S = self.d, self.m, SIZING
        J, jb = self.J, self.j_box
        mq = J - jb  # columns per side
        skin = d.add_pshell("fuselage", S["centre_skin"], 0.0, "centre box skins")
        spar = d.add_pshell("fuselage", S["centre_spar"], 0.0, "centre box spar webs")
        rib = d.add_pshell("fuselage", S["centre_rib"], 0.0, "centre box ribs")
        cap = d.add_pbar("fuselage", self.cap_section(S["wing_cap"]), 0.0, "centre box spar caps")
        strg = d.add_pbar("fuselage", self.cap_section(S["wing_stringers"] * (X_RS_ROOT - X_FS_ROOT) / m.wing_chord),
                          0.0, "centre box stringers")
        qs = list(range(-mq, mq + 1))

        def yq(q):
            return math.copysign(R_CABIN * math.sin(self.phi[J - abs(q)]), q) if q else 0.0

        def arc(ix, q):
            return self.F[(ix, self.ic(J - abs(q), 1 if q >= 0 else -1))]

        U, L = {}, {}
        for ix in range(self.ix_fs, self.ix_rs + 1):
            x = self.ring_x[ix]
            for q in qs:
                if abs(q) == mq:
                    U[(ix, q)] = arc(ix, q)
                else:
                    U[(ix, q)] = d.grid("fuselage", (x, yq(q), Z_TOP_ROOT))
                L[(ix, q)] = d.grid("fuselage", (x, yq(q), Z_BOT_ROOT))
        # spar webs at the two spar frames: lower web (n_d levels between the box's lower skin and
        # the fuselage's lower arc) and one row from the arc up to the box's upper skin
        W = {}
        nd = m.depth
        for ix in (self.ix_fs, self.ix_rs):
            x = self.ring_x[ix]
            for q in qs:
                a = arc(ix, q)
                za = self.d.xyz[a][2]
                col = [L[(ix, q)]]
                for k in range(1, nd):
                    col.append(d.grid("fuselage", (x, yq(q), Z_BOT_ROOT + (za - Z_BOT_ROOT) * k / nd)))
                col.append(a)
                W[(ix, q)] = col
            for q0, q1 in zip(qs[:-1], qs[1:]):
                c0, c1 = W[(ix, q0)], W[(ix, q1)]
                for k in range(nd):
                    d.shell("fuselage", spar, [c0[k], c1[k], c1[k + 1], c0[k + 1]])
                top0, top1 = U[(ix, q0)], U[(ix, q1)]
                a0, a1 = c0[-1], c1[-1]
                if top0 == a0:
                    d.shell("fuselage", spar, [a0, a1, top1])
                elif top1 == a1:
                    d.shell("fuselage", spar, [a0, a1, top0])
                else:
                    d.shell("fuselage", spar, [a0, a1, top1, top0])
        # skins
        for ix in range(self.ix_fs, self.ix_rs):
            for q0, q1 in zip(qs[:-1], qs[1:]):
                d.shell("fuselage", skin, [U[(ix, q0)], U[(ix, q1)], U[(ix + 1, q1)], U[(ix + 1, q0)]])
                d.shell("fuselage", skin, [L[(ix, q0)], L[(ix + 1, q0)], L[(ix + 1, q1)], L[(ix, q1)]])
        # spanwise caps (corners) and stringers along the chordwise grid lines, through the box
        for ix in range(self.ix_fs, self.ix_rs + 1):
            pid = cap if ix in (self.ix_fs, self.ix_rs) else strg
            for q0, q1 in zip(qs[:-1], qs[1:]):
                for T in (U, L):
                    d.bar("fuselage", pid, T[(ix, q0)], T[(ix, q1)], (0.0, 0.0, 1.0))
        # ribs: centreline, side of body, and one between on each side
        qmid = max(1, int(round(mq / 2.0)))
        self.box_rib_cols = {}
        for q in sorted(set([0, -qmid, qmid, -mq, mq])):
            levels = [self.d.xyz[g][2] for g in W[(self.ix_fs, q)]]
            if abs(q) != mq:
                levels.append(Z_TOP_ROOT)
            grid_rows = []
            for ix in range(self.ix_fs, self.ix_rs + 1):
                if ix in (self.ix_fs, self.ix_rs):
                    col = list(W[(ix, q)]) + ([U[(ix, q)]] if abs(q) != mq else [])
                else:
                    col = [L[(ix, q)]] + [d.grid("fuselage", (self.ring_x[ix], yq(q), z)) for z in levels[1:-1]] + [U[(ix, q)]]
                grid_rows.append(col)
            for a, b in zip(grid_rows[:-1], grid_rows[1:]):
                for k in range(len(levels) - 1):
                    d.shell("fuselage", rib, [a[k], b[k], b[k + 1], a[k + 1]])
            self.box_rib_cols[q] = grid_rows
        self.box = {"U": U, "L": L, "W": W, "mq": mq, "y": yq}

    @staticmethod
    def cap_section(a):
        """A compact bar of area a (I = a^2 / 12 about both axes, J = a^2 / 6)."""
        return (a, a * a / 12.0, a * a / 12.0, a * a / 6.0)

    # -- outer wing, winglet ----------------------------------------------------------------------
    def wing_stations(self):
        ribs = [Y_SOB, 0.5 * (Y_SOB + FLAP_Y[0])] + FLAP_Y
        n_out = int(round((WING_TIP_Y - FLAP_Y[-1]) / RIB_PITCH_OUTBOARD))
        ribs += [FLAP_Y[-1] + (WING_TIP_Y - FLAP_Y[-1]) * k / n_out for k in range(1, n_out + 1)]
        self.wing_ribs = ribs
        self.wing_y = subdivide(ribs, self.m.h)

    def build_wing(self, side):
        """The right wing (side = 1) or its mirror image (side = -1): outer box and winglet."""
        d, m, S = self.d, self.m, SIZING
        mem = "wing_right" if side > 0 else "wing_left"
        nch, nd = m.wing_chord, m.depth
        ys = self.wing_y
        box = self.box
        mq = box["mq"]

        def mirror(p):
            return (p[0], side * p[1], p[2])

        # node tables: skins U[s][i], L[s][i]; spar webs FS[s][k], RS[s][k]
        U, L, FS, RS = [], [], [], []
        for s, y in enumerate(ys):
            if s == 0:  # shared with the centre box's side-of-body column
                U.append([box["U"][(self.ix_fs + i, side * mq)] for i in range(nch + 1)])
                L.append([box["L"][(self.ix_fs + i, side * mq)] for i in range(nch + 1)])
                FS.append(list(box["W"][(self.ix_fs, side * mq)]))
                RS.append(list(box["W"][(self.ix_rs, side * mq)]))
                continue
            u = [d.grid(mem, mirror(wing_point(y, i / nch, 1.0))) for i in range(nch + 1)]
            l = [d.grid(mem, mirror(wing_point(y, i / nch, 0.0))) for i in range(nch + 1)]
            fs = [l[0]] + [d.grid(mem, mirror(wing_point(y, 0.0, k / nd))) for k in range(1, nd)] + [u[0]]
            rs = [l[-1]] + [d.grid(mem, mirror(wing_point(y, 1.0, k / nd))) for k in range(1, nd)] + [u[-1]]
            U.append(u), L.append(l), FS.append(fs), RS.append(rs)
        rib_set = set(self.wing_ribs)
        # properties per rib bay
        c0 = chord(Y_SOB)
        bay_pids = []
        for b in range(len(self.wing_ribs) - 1):
            ym = 0.5 * (self.wing_ribs[b] + self.wing_ribs[b + 1])
            r = chord(ym) / c0
            bay_pids.append({
                "upper": d.add_pshell(mem, S["wing_skin_upper"] * r, 0.0, "wing upper skin, bay %d" % (b + 1)),
                "lower": d.add_pshell(mem, S["wing_skin_lower"] * r, 0.0, "wing lower skin, bay %d" % (b + 1)),
                "spar": d.add_pshell(mem, S["wing_spar"] * r, 0.0, "wing spar webs, bay %d" % (b + 1)),
                "cap": d.add_pbar(mem, self.cap_section(S["wing_cap"] * r * r), 0.0, "wing spar caps, bay %d" % (b + 1)),
                "stringer": d.add_pbar(mem, self.cap_section(S["wing_stringers"] * r * r * (X_RS_ROOT - X_FS_ROOT) / nch),
                                       0.0, "wing stringers, bay %d" % (b + 1)),
            })
        rib_pid = d.add_pshell(mem, S["wing_rib"], 0.0, "wing ribs")
        stiffener_pid = d.add_pbar(mem, S["rib_stiffener"], 0.0, "wing rib stiffeners")
        bay = 0
        flip = side < 0

        def quad(pid, g):
            d.shell(mem, pid, list(reversed(g)) if flip else g)

        for s in range(len(ys) - 1):
            if ys[s] >= self.wing_ribs[bay + 1] - 1e-9:
                bay += 1
            p = bay_pids[bay]
            for i in range(nch):
                quad(p["upper"], [U[s][i], U[s][i + 1], U[s + 1][i + 1], U[s + 1][i]])
                quad(p["lower"], [L[s][i], L[s + 1][i], L[s + 1][i + 1], L[s][i + 1]])
            for k in range(nd):
                quad(p["spar"], [FS[s][k], FS[s + 1][k], FS[s + 1][k + 1], FS[s][k + 1]])
                quad(p["spar"], [RS[s][k], RS[s][k + 1], RS[s + 1][k + 1], RS[s + 1][k]])
            for i in range(nch + 1):
                pid = p["cap"] if i in (0, nch) else p["stringer"]
                for T in (U, L):
                    d.bar(mem, pid, T[s][i], T[s + 1][i], (0.0, 0.0, 1.0))
        # ribs (not the side-of-body rib, which belongs to the centre box)
        ribs = {}
        for s, y in enumerate(ys):
            if s == 0 or not any(abs(y - r) < 1e-9 for r in rib_set):
                continue
            grid = [[None] * (nd + 1) for _ in range(nch + 1)]
            for i in range(nch + 1):
                grid[i][0], grid[i][nd] = L[s][i], U[s][i]
            for k in range(nd + 1):
                grid[0][k], grid[nch][k] = FS[s][k], RS[s][k]
            for i in range(1, nch):
                for k in range(1, nd):
                    grid[i][k] = d.grid(mem, mirror(wing_point(y, i / nch, k / nd)))
            for i in range(nch):
                for k in range(nd):
                    quad(rib_pid, [grid[i][k], grid[i + 1][k], grid[i + 1][k + 1], grid[i][k + 1]])
            for i in range(1, nch):  # vertical stiffeners on the interior chordwise grid lines
                for k in range(nd):
                    d.bar(mem, stiffener_pid, grid[i][k], grid[i][k + 1], (0.0, 1.0, 0.0))
            ribs[s] = grid
        self.wing[side] = {"U": U, "L": L, "FS": FS, "RS": RS, "ribs": ribs, "member": mem, "y": ys}
        self.wing[side]["box_mass"] = d.mass[mem][0]
        self.build_winglet(side)
        self.wing[side]["winglet_mass"] = d.mass[mem][0] - self.wing[side]["box_mass"]

    def build_winglet(self, side):
        d, m, S = self.d, self.m, SIZING
        w = self.wing[side]
        mem = w["member"]
        nch, nd = m.wing_chord, m.depth
        flip = side < 0
        yt = WING_TIP_Y
        zt = wing_mid_z(yt)
        ht = wing_depth(yt)
        xs = [wing_point(yt, i / nch, 0.0)[0] for i in range(nch + 1)]
        b_tip = xs[-1] - xs[0]
        z_axis = zt + WINGLET_BEND_RADIUS

        def mirror(p):
            return (p[0], side * p[1], p[2])

        def quad(pid, g):
            d.shell(mem, pid, list(reversed(g)) if flip else g)

        skin = d.add_pshell(mem, S["winglet_skin"], 0.0, "winglet skins")
        spar = d.add_pshell(mem, S["winglet_spar"], 0.0, "winglet spar webs")
        rib_pid = d.add_pshell(mem, S["winglet_skin"], 0.0, "winglet ribs")
        cap = d.add_pbar(mem, self.cap_section(S["winglet_cap"]), 0.0, "winglet spar caps")
        n_bend = max(2, int(round(WINGLET_CANT * WINGLET_BEND_RADIUS / m.h)))
        n_straight = max(2, int(round(WINGLET_LENGTH / m.h)))
        tw = (0.0, -math.sin(WINGLET_CANT), math.cos(WINGLET_CANT))  # thickness direction
        nw = (0.0, math.cos(WINGLET_CANT), math.sin(WINGLET_CANT))  # span direction
        c_end = (0.0, yt + WINGLET_BEND_RADIUS * math.sin(WINGLET_CANT),
                 z_axis - WINGLET_BEND_RADIUS * math.cos(WINGLET_CANT))

        def section(t):
            """(chordwise x list, centre (y, z), thickness direction, depth) at winglet station t."""
            if t <= n_bend:
                th = WINGLET_CANT * t / n_bend
                centre = (0.0, yt + WINGLET_BEND_RADIUS * math.sin(th), z_axis - WINGLET_BEND_RADIUS * math.cos(th))
                return xs, centre, (0.0, -math.sin(th), math.cos(th)), ht
            dd = WINGLET_LENGTH * (t - n_bend) / n_straight
            r = 1.0 - (1.0 - WINGLET_TAPER) * dd / WINGLET_LENGTH
            x0 = xs[0] + dd * math.tan(WINGLET_SWEEP)
            return ([x0 + r * (x - xs[0]) for x in xs], add(c_end, scale(nw, dd)), tw, ht * r)

        T = n_bend + n_straight
        U, L, FS, RS = [w["U"][-1]], [w["L"][-1]], [w["FS"][-1]], [w["RS"][-1]]
        secs = [section(t) for t in range(T + 1)]
        for t in range(1, T + 1):
            xl, cen, dirn, h = secs[t]

            def pt(i, g):
                return mirror((xl[i], cen[1] + (g - 0.5) * h * dirn[1], cen[2] + (g - 0.5) * h * dirn[2]))
            u = [d.grid(mem, pt(i, 1.0)) for i in range(nch + 1)]
            l = [d.grid(mem, pt(i, 0.0)) for i in range(nch + 1)]
            fs = [l[0]] + [d.grid(mem, pt(0, k / nd)) for k in range(1, nd)] + [u[0]]
            rs = [l[-1]] + [d.grid(mem, pt(nch, k / nd)) for k in range(1, nd)] + [u[-1]]
            U.append(u), L.append(l), FS.append(fs), RS.append(rs)
        for s in range(T):
            for i in range(nch):
                quad(skin, [U[s][i], U[s][i + 1], U[s + 1][i + 1], U[s + 1][i]])
                quad(skin, [L[s][i], L[s + 1][i], L[s + 1][i + 1], L[s][i + 1]])
            for k in range(nd):
                quad(spar, [FS[s][k], FS[s + 1][k], FS[s + 1][k + 1], FS[s][k + 1]])
                quad(spar, [RS[s][k], RS[s][k + 1], RS[s + 1][k + 1], RS[s + 1][k]])
            for i in (0, nch):
                for Tb in (U, L):
                    d.bar(mem, cap, Tb[s][i], Tb[s + 1][i], mirror(secs[s][2]))
        # ribs at the end of the bend and at the tip
        ribs = {}
        for t in (n_bend, T):
            xl, cen, dirn, h = secs[t]
            grid = [[None] * (nd + 1) for _ in range(nch + 1)]
            for i in range(nch + 1):
                grid[i][0], grid[i][nd] = L[t][i], U[t][i]
            for k in range(nd + 1):
                grid[0][k], grid[nch][k] = FS[t][k], RS[t][k]
            for i in range(1, nch):
                for k in range(1, nd):
                    g = k / nd
                    grid[i][k] = d.grid(mem, mirror((xl[i], cen[1] + (g - 0.5) * h * dirn[1], cen[2] + (g - 0.5) * h * dirn[2])))
            for i in range(nch):
                for k in range(nd):
                    quad(rib_pid, [grid[i][k], grid[i + 1][k], grid[i + 1][k + 1], grid[i][k + 1]])
            ribs[t] = grid
        w["winglet"] = {"U": U, "L": L, "FS": FS, "RS": RS, "ribs": ribs, "secs": secs, "n_bend": n_bend}

    # -- fin ---------------------------------------------------------------------------------------
    def fin_point(self, z, f, g):
        t = (z - FIN_ROOT_Z) / (FIN_TIP_Z - FIN_ROOT_Z)
        x0 = FIN_ROOT_BOX[0] + t * (FIN_TIP_BOX[0] - FIN_ROOT_BOX[0])
        x1 = FIN_ROOT_BOX[1] + t * (FIN_TIP_BOX[1] - FIN_ROOT_BOX[1])
        b = x1 - x0
        return (x0 + f * b, (g - 0.5) * FIN_THICKNESS * b, z)

    def build_fin(self):
        d, m, S = self.d, self.m, SIZING
        mem = "fin"
        nch, nw = m.fin_chord, m.fin_width
        ribs = [FIN_ROOT_Z + (FIN_TIP_Z - FIN_ROOT_Z) * k / FIN_RIBS for k in range(FIN_RIBS + 1)]
        zs = subdivide(ribs, m.h)
        self.fin_z, self.fin_ribs = zs, ribs
        ix0 = self.ix_fin[0]
        P = []  # P[s][i][k]: perimeter and rib grids, None where absent
        for s, z in enumerate(zs):
            layer = [[None] * (nw + 1) for _ in range(nch + 1)]
            is_rib = any(abs(z - r) < 1e-9 for r in ribs)
            for i in range(nch + 1):
                for k in range(nw + 1):
                    on_perimeter = i in (0, nch) or k in (0, nw)
                    if not (on_perimeter or is_rib):
                        continue
                    if s == 0 and 2 * k == nw:
                        layer[i][k] = self.F[(ix0 + i, 0)]  # the root rib's centre line: crown grids
                    else:
                        layer[i][k] = d.grid(mem, self.fin_point(z, i / nch, k / nw))
            P.append(layer)
        r = lambda z: (lambda b: b / (FIN_ROOT_BOX[1] - FIN_ROOT_BOX[0]))(self.fin_point(z, 1, 0)[0] - self.fin_point(z, 0, 0)[0])
        bay = 0
        pids = []
        for b in range(FIN_RIBS):
            zm = 0.5 * (ribs[b] + ribs[b + 1])
            rr = r(zm)
            pids.append({"skin": d.add_pshell(mem, S["fin_skin"] * math.sqrt(rr), 0.0, "fin skins, bay %d" % (b + 1)),
                         "spar": d.add_pshell(mem, S["fin_spar"] * math.sqrt(rr), 0.0, "fin spar webs, bay %d" % (b + 1)),
                         "cap": d.add_pbar(mem, self.cap_section(S["fin_cap"] * rr), 0.0, "fin spar caps, bay %d" % (b + 1))})
        rib_pid = d.add_pshell(mem, S["fin_rib"], 0.0, "fin ribs")
        end_rib_pid = d.add_pshell(mem, S["ht_centre_rib"], 0.0, "fin root and tip ribs")
        for s in range(len(zs) - 1):
            if zs[s] >= ribs[bay + 1] - 1e-9:
                bay += 1
            p = pids[bay]
            a, b = P[s], P[s + 1]
            for i in range(nch):  # side skins (k = 0 left, k = nw right)
                d.shell(mem, p["skin"], [a[i][nw], a[i + 1][nw], b[i + 1][nw], b[i][nw]])
                d.shell(mem, p["skin"], [a[i][0], b[i][0], b[i + 1][0], a[i + 1][0]])
            for k in range(nw):  # spar webs (i = 0 front, i = nch rear)
                d.shell(mem, p["spar"], [a[0][k], b[0][k], b[0][k + 1], a[0][k + 1]])
                d.shell(mem, p["spar"], [a[nch][k], a[nch][k + 1], b[nch][k + 1], b[nch][k]])
            for i in (0, nch):
                for k in (0, nw):
                    d.bar(mem, p["cap"], a[i][k], b[i][k], (0.0, 1.0, 0.0))
        for s, z in enumerate(zs):
            if not any(abs(z - rr) < 1e-9 for rr in ribs):
                continue
            L = P[s]
            pid = end_rib_pid if s in (0, len(zs) - 1) else rib_pid
            for i in range(nch):
                for k in range(nw):
                    d.shell(mem, pid, [L[i][k], L[i + 1][k], L[i + 1][k + 1], L[i][k + 1]])
        self.fin = P
        # root rib tied to the fuselage: each root grid not on the crown to the nearest fuselage grid
        # of its ring (upper arc), by RBE2 (independent: the fuselage grid)
        ties = {}
        for i in range(nch + 1):
            ring = ix0 + i
            for k in range(nw + 1):
                g = P[0][i][k]
                if g is None or 2 * k == nw:
                    continue
                p = d.xyz[g]
                same_side = [c for c in range(self.nc) if c not in self.lower_arc and
                             self.d.xyz[self.F[(ring, c)]][1] * p[1] > 0]
                best = min(same_side, key=lambda c: math.dist(d.xyz[self.F[(ring, c)]], p))
                ties.setdefault(self.F[(ring, best)], []).append(g)
        for gn in sorted(ties):
            d.rbe2(gn, ties[gn])

    # -- tailplane -------------------------------------------------------------------------------
    def ht_point(self, y, f, g):
        t = y / HT_SPAN
        b0 = HT_ROOT_BOX[1] - HT_ROOT_BOX[0]
        b = b0 + t * (HT_TIP_BOX_CHORD - b0)
        xm = 0.5 * (HT_ROOT_BOX[0] + HT_ROOT_BOX[1]) + y * math.tan(HT_SWEEP)
        zm = FIN_TIP_Z + HT_GAP + 0.5 * HT_DEPTH * b0 + y * math.tan(HT_DIHEDRAL)
        return (xm + (f - 0.5) * b, y, zm + (g - 0.5) * HT_DEPTH * b)

    def build_tailplane(self):
        d, m, S = self.d, self.m, SIZING
        nch = m.fin_chord
        nd = max(2, int(round(HT_DEPTH * (HT_ROOT_BOX[1] - HT_ROOT_BOX[0]) / m.h)))
        half_w = 0.5 * FIN_THICKNESS * (FIN_TIP_BOX[1] - FIN_TIP_BOX[0])
        ribs = [0.0, half_w] + [half_w + (HT_SPAN - half_w) * k / HT_RIBS for k in range(1, HT_RIBS + 1)]
        ys = subdivide(ribs, m.h)
        self.ht_y, self.ht_ribs = ys, ribs
        self.ht = {}
        b0 = HT_ROOT_BOX[1] - HT_ROOT_BOX[0]
        root = None
        for side in (1, -1):
            mem = "tailplane_right" if side > 0 else "tailplane_left"
            flip = side < 0
            P = []
            for s, y in enumerate(ys):
                if s == 0 and root is not None:
                    P.append(root)
                    continue
                layer = [[None] * (nd + 1) for _ in range(nch + 1)]
                is_rib = any(abs(y - r) < 1e-9 for r in ribs)
                for i in range(nch + 1):
                    for k in range(nd + 1):
                        if i in (0, nch) or k in (0, nd) or is_rib:
                            p = self.ht_point(y, i / nch, k / nd)
                            layer[i][k] = d.grid(mem, (p[0], side * p[1], p[2]))
                P.append(layer)
                if s == 0:
                    root = layer
            pids = []
            for b in range(len(ribs) - 1):
                ym = 0.5 * (ribs[b] + ribs[b + 1])
                rr = (self.ht_point(ym, 1, 0)[0] - self.ht_point(ym, 0, 0)[0]) / b0
                pids.append({"skin": d.add_pshell(mem, S["ht_skin"] * rr, 0.0, "tailplane skins, bay %d" % (b + 1)),
                             "spar": d.add_pshell(mem, S["ht_spar"] * rr, 0.0, "tailplane spar webs, bay %d" % (b + 1)),
                             "cap": d.add_pbar(mem, self.cap_section(S["ht_cap"] * rr * rr), 0.0, "tailplane spar caps, bay %d" % (b + 1))})
            rib_pid = d.add_pshell(mem, S["ht_rib"], 0.0, "tailplane ribs")
            centre_rib_pid = d.add_pshell(mem, S["ht_centre_rib"], 0.0, "tailplane centre and fin-side ribs")

            def quad(pid, g):
                d.shell(mem, pid, list(reversed(g)) if flip else g)
            bay = 0
            for s in range(len(ys) - 1):
                if ys[s] >= ribs[bay + 1] - 1e-9:
                    bay += 1
                p = pids[bay]
                a, b = P[s], P[s + 1]
                for i in range(nch):
                    quad(p["skin"], [a[i][nd], a[i + 1][nd], b[i + 1][nd], b[i][nd]])
                    quad(p["skin"], [a[i][0], b[i][0], b[i + 1][0], a[i + 1][0]])
                for k in range(nd):
                    quad(p["spar"], [a[0][k], b[0][k], b[0][k + 1], a[0][k + 1]])
                    quad(p["spar"], [a[nch][k], a[nch][k + 1], b[nch][k + 1], b[nch][k]])
                for i in (0, nch):
                    for k in (0, nd):
                        d.bar(mem, p["cap"], a[i][k], b[i][k], (0.0, 0.0, 1.0))
            for s, y in enumerate(ys):
                if not any(abs(y - r) < 1e-9 for r in ribs) or (s == 0 and side < 0):
                    continue
                L = P[s]
                pid = centre_rib_pid if y <= half_w + 1e-9 else rib_pid
                for i in range(nch):
                    for k in range(nd):
                        quad(pid, [L[i][k], L[i + 1][k], L[i + 1][k + 1], L[i][k + 1]])
            self.ht[side] = P
        self.ht_depth = nd
        # attachment (the pivot and actuator fittings of a T-tail and the fairing between, as one
        # stiff joint): the tailplane's lower-skin grids on its centre rib and its two fin-side ribs
        # (y = 0, +-half_w) on the fin tip rib's grids below them, by RBE2
        tip = self.fin[-1]
        nw = m.fin_width
        s_half = ys.index(half_w)
        for i in range(nch + 1):
            for side, s, k in ((1, 0, nw // 2), (1, s_half, nw), (-1, s_half, 0)):
                self.d.rbe2(tip[i][k], [self.ht[side][s][i][0]])

    # -- pylons and engines ----------------------------------------------------------------------
    def build_pylon(self, side):
        d, m, S = self.d, self.m, SIZING
        mem = "pylon_right" if side > 0 else "pylon_left"
        w = self.wing[side]
        ys = w["y"]
        s_in = min(range(len(ys)), key=lambda s: abs(ys[s] - FLAP_Y[4]))
        s_out = min(range(len(ys)), key=lambda s: abs(ys[s] - FLAP_Y[5]))
        y = ENGINE_Y
        lower = wing_point(y, 0.0, 0.0)
        nch = m.wing_chord
        i_r = int(round(0.45 * nch))
        aft = wing_point(y, i_r / nch, 0.0)
        ea = elastic_axis(y)

        def mirror(p):
            return (p[0], side * p[1], p[2])
        Wf = d.grid(mem, mirror((lower[0], y, lower[2] - 0.10)))
        Wr = d.grid(mem, mirror((aft[0], y, aft[2] - 0.10)))
        E_ = (ea[0] + ENGINE_CG_DX, y, ENGINE_CG_Z)
        Pm = d.grid(mem, lerp(d.xyz[Wf], mirror(E_), 0.5))
        Eg = d.grid(mem, mirror(E_))
        aft_pid = d.add_pbeam(mem, S["pylon_aft"], 0.0, "pylon, aft of the front spar")
        fwd_pid = d.add_pbeam(mem, S["pylon_fwd"], 0.0, "pylon, front spar to engine")
        d.beam(mem, aft_pid, Wr, Wf, (0.0, 1.0, 0.0))
        d.beam(mem, fwd_pid, Wf, Pm, (0.0, 1.0, 0.0))
        d.beam(mem, fwd_pid, Pm, Eg, (0.0, 1.0, 0.0))
        me = S["engine_mass"]
        d.conm2(mem, Eg, me, (0.0, 0.0, 0.0), tuple(me * k for k in S["engine_inertia"]))
        beams_mass = d.mass[mem][0] - me
        rest = S["pylon_mass"] - beams_mass
        d.conm2(mem, Wf, 0.5 * rest)
        d.conm2(mem, Pm, 0.5 * rest)
        # spiders: front fitting on the front spar webs of the two pylon ribs, aft fitting on the
        # lower skin there
        d.rbe2(Wf, list(w["FS"][s_in]) + list(w["FS"][s_out]))
        d.rbe2(Wr, [w["L"][s][i] for s in (s_in, s_out) for i in (i_r - 1, i_r, i_r + 1)])
        self.pylon = getattr(self, "pylon", {})
        self.pylon[side] = (Wr, Wf, Pm, Eg)

    # -- wing and tail edge masses -----------------------------------------------------------------
    def wing_edge_masses(self, side):
        """The beam aircraft's wing mass per span less the box's own structure, as CONM2s on the
        spar corners of the ribs (leading edge forward of the front spar, trailing edge aft of the
        rear spar). The target per rib: the beam aircraft's line mass integrated over the half-bays
        either side of the rib."""
        d, S = self.d, SIZING
        w = self.wing[side]
        mem = w["member"]
        ribs = self.wing_ribs

        def line_mass(y):
            r = chord(y) / 5.2
            return BEAM_WING_LINE_MASS[0] * r ** 1.5 + BEAM_WING_LINE_MASS[1] * r ** 2

        def integral(a, b, n=32):
            h = (b - a) / n
            return sum(line_mass(a + (k + 0.5) * h) for k in range(n)) * h
        target_total = integral(Y_SOB, WING_TIP_Y)
        nsm_total = target_total - w["box_mass"]
        assert nsm_total > 0, nsm_total
        # the winglet: up to the beam aircraft's (its 28 + 18 kg tip masses and its two beams), on
        # the corners of its two ribs (end of the bend 40 %, tip 60 %)
        wl = w["winglet"]
        extra = 46.0 + RHO * 0.5 * (3.0e-3 + 2.0e-3) * 1.6 - w["winglet_mass"]
        assert extra > 0, extra
        nch, nd = self.m.wing_chord, self.m.depth
        for t, share in zip(sorted(wl["ribs"]), (0.4, 0.6)):
            grid = wl["ribs"][t]
            for g in (grid[0][0], grid[0][nd], grid[nch][0], grid[nch][nd]):
                d.conm2(mem, g, 0.25 * share * extra)
        weights = []
        for r, y in enumerate(ribs):
            a = ribs[r - 1] if r > 0 else y
            b = ribs[r + 1] if r + 1 < len(ribs) else y
            weights.append(integral(0.5 * (a + y), 0.5 * (y + b)) if b > a else 0.0)
        weights[1] += weights[0]  # nothing on the side-of-body rib: its grids are shared with the fuselage
        weights[0] = 0.0
        total_w = sum(weights)
        rib_index = {s: y for s, y in enumerate(w["y"])}
        for s, y in rib_index.items():
            rr = [r for r, yr in enumerate(ribs) if abs(yr - y) < 1e-9]
            if not rr:
                continue
            mr = nsm_total * weights[rr[0]] / total_w
            c = chord(y)
            xle = leading_edge_x(y)
            for frac, share, col, i in ((S["le_chord"], S["le_fraction"], w["FS"][s], 1),
                                        (S["te_chord"], S["te_fraction"], w["RS"][s], nch - 1)):
                p = (xle + frac * c, side * y, wing_mid_z(y))
                d.mass_point(mem, p, share * mr, list(col) + [w["U"][s][i], w["L"][s][i]])

    def tail_edge_masses(self):
        """Fin and tailplane: their structure plus CONM2s at the rib spar corners (leading edge,
        rudder/elevator) up to the totals in SIZING, shared by the ribs in proportion to the box chord."""
        d, S = self.d, SIZING
        # fin
        need = S["fin_mass"] - d.mass["fin"][0]
        assert need > 0, need
        # (not on the root rib, whose centre grids are the fuselage's)
        rib_layers = [s for s, z in enumerate(self.fin_z) if any(abs(z - r) < 1e-9 for r in self.fin_ribs) and s > 0]
        nch, nw = self.m.fin_chord, self.m.fin_width
        weights = [self.d.xyz[self.fin[s][nch][0]][0] - self.d.xyz[self.fin[s][0][0]][0] for s in rib_layers]
        for s, wgt in zip(rib_layers, weights):
            share = need * wgt / sum(weights)
            L = self.fin[s]
            z = self.fin_z[s]
            for i, i2, f, off in ((0, 1, 0.35, -0.35), (nch, nch - 1, 0.65, 0.45)):
                p = (self.d.xyz[L[i][0]][0] + off * wgt, 0.0, z)
                d.mass_point("fin", p, f * share, [g for g in L[i] if g is not None] + [L[i2][0], L[i2][nw]])
        # tailplane halves: the same masses at mirror-image grids (the root rib's structure is on
        # the right half's books)
        nd = self.ht_depth
        need = 0.5 * (S["ht_mass"] - d.mass["tailplane_right"][0] - d.mass["tailplane_left"][0])
        assert need > 0, need
        for side in (1, -1):
            mem = "tailplane_right" if side > 0 else "tailplane_left"
            layers = [s for s, y in enumerate(self.ht_y) if any(abs(y - r) < 1e-9 for r in self.ht_ribs)]
            layers = [s for s in layers if s > 0]  # the root rib's grids are shared by both halves
            P = self.ht[side]
            weights = [self.d.xyz[P[s][nch][0]][0] - self.d.xyz[P[s][0][0]][0] for s in layers]
            for s, wgt in zip(layers, weights):
                share = need * wgt / sum(weights)
                L = P[s]
                for i, i2, f, off in ((0, 1, 0.35, -0.35), (nch, nch - 1, 0.65, 0.45)):
                    a, b = self.d.xyz[L[i][0]], self.d.xyz[L[i][nd]]
                    p = (a[0] + off * wgt, a[1], 0.5 * (a[2] + b[2]))
                    d.mass_point(mem, p, f * share, [g for g in L[i] if g is not None] + [L[i2][0], L[i2][nd]])

    # -- cockpit, APU, payload solved for the mass and centre of gravity -------------------------
    def fuselage_masses(self):
        d, S = self.d, SIZING
        for x0, mass in ((2.5, S["cockpit_mass"]), (25.5, S["galley_mass"])):
            nodes = [g for (i, y), g in self.floor.items() if abs(self.ring_x[i] - x0) <= 0.5 + 1e-9 and y != 0.0]
            for g in sorted(nodes):
                d.conm2("fuselage", g, mass / len(nodes), (0.0, 0.0, 0.5))
        # seats and passengers: CONM2s on the seat-rail grids of the cabin, a + b (x - 15) per metre of
        # each rail, 0.55 m above the rails (the seated centre of gravity)
        a, b = self.payload[0], self.payload[1]
        for (i, y), g in sorted(self.floor.items()):
            x = self.ring_x[i]
            if y != 0.0 and CABIN_X[0] - 1e-9 <= x <= CABIN_X[1] + 1e-9:
                d.conm2("fuselage", g, (a + b * (x - 15.0)) * FRAME_PITCH, (0.0, 0.0, SEATED_CG))
        apu_rings = [i for i in self.frame_rings if 31.0 - 1e-9 <= self.ring_x[i] <= 32.0 + 1e-9]
        apu = [self.F[(i, c)] for i in apu_rings for c in range(self.nc)]
        for g in apu:
            d.conm2("fuselage", g, S["apu_mass"] / len(apu))

    def solve_payload(self):
        """The seats and passengers (CONM2s on the seat rails, a + b (x - 15) kg per metre of rail) and
        the overhead stowage and systems (NSM c per m^2 on the crown skin of the cabin): the three
        unknowns that make the total mass and the x and z of the centre of gravity the beam
        aircraft's. The books are linear in them: the generator evaluates them with unit values on
        this (payload-free) build and solves the 3x3 system."""
        d = self.d
        crown = [e for e in d.shells if e[1] in self.cargo_pid.values()]
        seats = [(self.ring_x[i], d.xyz[g]) for (i, y), g in self.floor.items()
                 if y != 0.0 and CABIN_X[0] - 1e-9 <= self.ring_x[i] <= CABIN_X[1] + 1e-9]

        def books(a, b, c):
            m = [0.0, 0.0, 0.0, 0.0]
            for x, p in seats:
                mm = (a + b * (x - 15.0)) * FRAME_PITCH
                q = (p[0], p[1], p[2] + SEATED_CG)
                m[0] += mm
                for k in range(3):
                    m[k + 1] += mm * q[k]
            for _, _, g in crown:
                ar, cen = flat_area_centroid([d.xyz[i] for i in g])
                m[0] += c * ar
                for k in range(3):
                    m[k + 1] += c * ar * cen[k]
            return m
        base = [sum(v[k] for v in d.mass.values()) for k in range(4)]
        cols = [books(1, 0, 0), books(0, 1, 0), books(0, 0, 1)]
        target = [TARGET_MASS, TARGET_MASS * TARGET_CG[0], TARGET_MASS * TARGET_CG[2]]
        A = [[cols[j][r] for j in range(3)] for r in (0, 1, 3)]
        rhs = [target[0] - base[0], target[1] - base[1], target[2] - base[3]]
        x = solve3(A, rhs)
        a, b, c = x
        assert a - abs(b) * 11.0 > 0 and c > 0, x
        return a, b, c

    # -- sensors, flap attachments ---------------------------------------------------------------
    def sensors(self):
        out = [(8001, "cockpit_left", 2.5, -RAIL_Y[0]), (8002, "cockpit_right", 2.5, RAIL_Y[0])]
        for k, x in enumerate([6.0, 10.0, 14.0, 18.0, 22.0]):
            out.append((8003 + 2 * k, "seat_rail_left_x%02d" % int(x), x, -RAIL_Y[1]))
            out.append((8004 + 2 * k, "seat_rail_right_x%02d" % int(x), x, RAIL_Y[1]))
        rows = []
        for gid, name, x, y in out:
            i = self.ring_x.index(x)
            host = self.floor[(i, y)]
            p = self.d.xyz[host]
            self.d.grid("fuselage", p, gid)
            self.d.grid_member[gid] = None
            self.d.rbe2(host, [gid], 9200 + gid - 8000)
            rows.append((gid, name) + p)
        return rows

    def flap_attachments(self):
        """7001-7008 on the flap track ribs along the flap's front edge (72 % chord), 7009-7010 at its
        inboard end (80 %), as the beam aircraft's; each the independent grid of an RBE2 whose
        dependent grids are the rear spar's grids (lower skin to upper skin) at its rib or, for
        7009-7010, at the nearest spanwise grid line no other attachment uses. The left wing has
        the same fittings (grids 7101-7110, RBE2 9111-9120) with nothing on them, so that the
        model stays mirror symmetric."""
        rows = []
        for side in (1, -1):
            w = self.wing[side]
            ys = w["y"]

            def point(y, frac):
                return (leading_edge_x(y) + frac * chord(y), side * y, wing_mid_z(y) - 0.05)
            att = [(7001 + k, point(y, 0.72)) for k, y in enumerate(FLAP_Y)]
            att += [(7009, point(1.95, 0.80)), (7010, point(2.25, 0.80))]
            used = set()
            for gid, p in att:
                cand = [s for s in range(1, len(ys)) if s not in used]
                s = min(cand, key=lambda s: abs(ys[s] - abs(p[1])))
                used.add(s)
                gid = gid if side > 0 else gid + 100
                self.d.grid(w["member"], p, gid)
                self.d.grid_member[gid] = None
                self.d.rbe2(gid, w["RS"][s], 9100 + (gid - 7000 if side > 0 else gid - 7100 + 10))
                if side > 0:
                    rows.append((gid,) + self.d.xyz[gid])
        return rows

    # -- stations (SET1) for the GFEM-to-beam reduction ------------------------------------------
    def station_sets(self):
        d = self.d
        out = {}
        # a station holds only grids of its member's own elements (the GFEM-to-beam reduction
        # fits the member's own section: the side-of-body rib is the fuselage's, the tailplane's
        # centre rib the right half's)
        own = {}
        pid_member = d.prop_member
        for eid, pid, g in d.shells:
            own.setdefault(pid_member[pid], set()).update(g)
        for cards in (d.bars, d.beams, d.rods):
            for e in cards:
                own.setdefault(pid_member[e[1]], set()).update(e[2:4])

        def put(member, k, grids, point):
            sid = SET_BASE + 1000 * (MEMBERS.index(member) + 1) + k
            grids = [g for g in grids if g in own[member]]
            d.set1(sid, grids)
            out.setdefault(member, []).append((sid, point))
        # fuselage: every grid of the fuselage member at the ring's x (skin, floor, centre box)
        by_x = {}
        for g, p in d.xyz.items():
            if d.grid_member.get(g) == "fuselage":
                by_x.setdefault(round(p[0], 6), []).append(g)
        fus_x = [0.0, 1.0, 2.5, 4.0, 6.0, 8.0, 10.0, 12.0, 14.0, 15.5, 17.0, 18.0, 20.0, 22.0, 24.0, 26.0,
                 28.0, 29.5, 31.0, 33.0]
        for k, x in enumerate(fus_x):
            put("fuselage", k, by_x[round(x, 6)], (x, 0.0, fus_centre_z(x)))
        for side in (1, -1):
            w = self.wing[side]
            mem = w["member"]
            k = 0
            for s, y in enumerate(w["y"]):
                if s == 0 or s in w["ribs"]:
                    grids = set(w["U"][s] + w["L"][s] + w["FS"][s] + w["RS"][s])
                    if s in w["ribs"]:
                        grids |= set(g for col in w["ribs"][s] for g in col)
                    if s == 0:
                        grids |= set(g for col in self.box_rib_cols[side * self.box["mq"]] for g in col)
                    ea = elastic_axis(y)
                    put(mem, k, grids, (ea[0], side * y, ea[2]))
                    k += 1
            wl = w["winglet"]
            for t in sorted(wl["ribs"])[-1:]:  # the winglet as one segment: wing tip rib to its tip rib
                grids = set(g for col in wl["ribs"][t] for g in col)
                xl, cen, _, _ = wl["secs"][t]
                put(mem, k, grids, (xl[0] + 0.5 * (xl[-1] - xl[0]), side * cen[1], cen[2]))
                k += 1
        for side in (1, -1):
            mem = "tailplane_right" if side > 0 else "tailplane_left"
            P = self.ht[side]
            k = 0
            for s, y in enumerate(self.ht_y):
                if any(abs(y - r) < 1e-9 for r in self.ht_ribs):
                    grids = [g for col in P[s] for g in col if g is not None]
                    c = self.ht_point(y, 0.5, 0.5)
                    put(mem, k, grids, (c[0], side * y, c[2]))
                    k += 1
        k = 0
        for s, z in enumerate(self.fin_z):
            if any(abs(z - r) < 1e-9 for r in self.fin_ribs):
                grids = [g for col in self.fin[s] for g in col if g is not None]
                c = self.fin_point(z, 0.5, 0.5)
                put("fin", k, grids, c)
                k += 1
        for side in (1, -1):
            mem = "pylon_right" if side > 0 else "pylon_left"
            for k, g in enumerate(self.pylon[side]):
                put(mem, k, [g], d.xyz[g])
        return out

    def build(self):
        self.build_fuselage()
        self.build_floor()
        self.build_centre_box()
        self.wing_stations()
        for side in (1, -1):
            self.build_wing(side)
        self.build_fin()
        self.build_tailplane()
        for side in (1, -1):
            self.build_pylon(side)
        for side in (1, -1):
            self.wing_edge_masses(side)
        self.tail_edge_masses()
        self.fuselage_masses()
        self.sensor_rows = self.sensors()
        self.attachment_rows = self.flap_attachments()
        self.sets = self.station_sets()


def solve3(A, b):
    """Gaussian elimination with partial pivoting for the 3x3 payload system."""
    M = [list(A[r]) + [b[r]] for r in range(3)]
    for c in range(3):
        p = max(range(c, 3), key=lambda r: abs(M[r][c]))
        M[c], M[p] = M[p], M[c]
        for r in range(c + 1, 3):
            f = M[r][c] / M[c][c]
            for k in range(c, 4):
                M[r][k] -= f * M[c][k]
    x = [0.0] * 3
    for r in (2, 1, 0):
        x[r] = (M[r][3] - sum(M[r][k] * x[k] for k in range(r + 1, 3))) / M[r][r]
    return x


# ---- output ------------------------------------------------------------------------------------
PRESETS = {"default": 2, "1m": 8}


def write_deck(path, b, flap=None):
    d = b.d
    n_dep = len(set(g for _, _, gm in d.rigid for g in gm) | set(g for _, g, _ in d.rbe3s))
    with open(path, "w") as f:
        f.write("$ regional_gfem.bdf: SYNTHETIC global FE model of a regional jet, written by\n"
                "$ tools/models/regional_gfem.py --density %d (see data/models/regional_gfem/README.md).\n"
                "$ %d grids (%d on rigid elements), %d shells, %d bars, %d beams, %d rods, %d masses.\n"
                "$ Units N, m, kg, s; x aft, y right, z up; free-free (no SPC).\n"
                % (b.m.n, len(d.xyz), n_dep, len(d.shells), len(d.bars), len(d.beams), len(d.rods), len(d.masses)))
        f.write("SOL 103\nCEND\nTITLE = synthetic regional-jet GFEM\nMETHOD = 1\nBEGIN BULK\n"
                "PARAM,GRDPNT,0\nEIGRL,1,,,40\n")
        f.write("MAT1," + fields(MID, E, G, None, RHO) + "\n")
        f.write("$ ---- properties\n")
        for pid in sorted(d.pshell):
            t, nsm, name = d.pshell[pid]
            f.write("$ %s\nPSHELL,%s\n" % (name, fields(pid, MID, t, MID, 1.0, MID, 0.833333, nsm)))
        for pid in sorted(d.pbar):
            (a, i1, i2, j), nsm, name = d.pbar[pid]
            f.write("$ %s\nPBAR,%s\n" % (name, fields(pid, MID, a, i1, i2, j, nsm)))
        for pid in sorted(d.pbeam):
            (a, i1, i2, j), nsm, name = d.pbeam[pid]
            f.write("$ %s\nPBEAM,%s\n,%s\n" % (name, fields(pid, MID, a, i1, i2, 0.0, j, nsm),
                                               fields("NO", 1.0, a, i1, i2, 0.0, j, nsm)))
        for pid in sorted(d.prod):
            a, name = d.prod[pid]
            f.write("$ %s\nPROD,%s\n" % (name, fields(pid, MID, a, 0.0)))
        f.write("$ ---- grids\n")
        for g in sorted(d.xyz):
            x, y, z = d.xyz[g]
            f.write("GRID,%s\n" % fields(g, None, x, y, z))
        f.write("$ ---- shells\n")
        for eid, pid, g in d.shells:
            f.write("%s,%s\n" % ("CQUAD4" if len(g) == 4 else "CTRIA3", fields(eid, pid, *g)))
        f.write("$ ---- bars (stringers, frames, caps, floor)\n")
        for eid, pid, ga, gb, v in d.bars:
            f.write("CBAR,%s\n" % fields(eid, pid, ga, gb, *v))
        f.write("$ ---- beams (pylons)\n")
        for eid, pid, ga, gb, v in d.beams:
            f.write("CBEAM,%s\n" % fields(eid, pid, ga, gb, *v))
        f.write("$ ---- rods (floor struts)\n")
        for eid, pid, ga, gb in d.rods:
            f.write("CROD,%s\n" % fields(eid, pid, ga, gb))
        f.write("$ ---- concentrated masses\n")
        for eid, g, m, off, inertia in d.masses:
            f.write("CONM2,%s\n,%s\n" % (fields(eid, g, 0, m, *off), fields(inertia[0], 0.0, inertia[1], 0.0, 0.0, inertia[2])))
        f.write("$ ---- rigid elements (joints between members, pylon spiders, flap attachments, sensors)\n")
        for eid, gn, gm in sorted(d.rigid):
            f.write(card("RBE2", [eid, gn, 123456] + list(gm)))
        f.write("$ ---- leading-edge, trailing-edge and control-surface masses on RBE3 (translations of the box)\n")
        for eid, g, ind in d.rbe3s:
            f.write(card("RBE3", [eid, None, g, 123456, 1.0, 123] + list(ind)))
        f.write("$ ---- stations of the members (SET1 9 100 000 + 1000 member + station; beam_members.toml)\n")
        for sid in sorted(d.sets):
            f.write(card("SET1", [sid] + d.sets[sid]))
        if flap:
            f.write("$ ---- the flap (issue 17), supported on the attachment grids 7001-7010\nINCLUDE '%s'\n" % flap)
        f.write("ENDDATA\n")


def member_summary(b):
    d = b.d
    out = {}
    tot = [0.0] * 4
    for mem in MEMBERS:
        m = d.mass[mem]
        out[mem] = {"mass": m[0], "cg": [m[k] / m[0] for k in (1, 2, 3)],
                    "elements": [ID_BASE[mem] + 1, d.next_elem[mem]],
                    "grids": [ID_BASE[mem] + 1, d.next_grid[mem]],
                    "properties": [PID_BASE[mem] + 1, d.next_pid[mem]]}
        for k in range(4):
            tot[k] += m[k]
    return out, {"mass": tot[0], "cg": [tot[k] / tot[0] for k in (1, 2, 3)]}


def toml_real(v):
    """A TOML float (digits on both sides of the point) of the value the deck holds."""
    v = rounded(v) + 0.0  # no negative zero
    s = "%.10g" % v
    if "." not in s and "e" not in s and "inf" not in s and "nan" not in s:
        s += ".0"
    return s


def write_beam_case(path, b, deck_name, prefix=""):
    """The `flexrom reduce beam` case (issue 15 schema) of this GFEM: one member per structural
    component, each by its element id range, its stations on the SET1s of its ribs/frames. With a
    prefix ("beam."), the same tables nested for the study case file (data/studies/regional.toml)."""
    d = b.d
    members, _ = member_summary(b)
    fus_join = {"fuselage": None}
    joins = {
        "wing_right": ("fuselage", 9), "wing_left": ("fuselage", 9),  # x = 15.5 m
        "fin": ("fuselage", 17),  # x = 29.5 m
        "tailplane_right": ("fin", FIN_RIBS), "tailplane_left": ("fin", FIN_RIBS),
    }
    ys = b.wing[1]["y"]
    ribs = [s for s in range(len(ys)) if s == 0 or s in b.wing[1]["ribs"]]
    pylon_station = min(range(len(ribs)), key=lambda k: abs(ys[ribs[k]] - ENGINE_Y))
    joins["pylon_right"] = ("wing_right", pylon_station)
    joins["pylon_left"] = ("wing_left", pylon_station)
    first = {"fuselage": 1000, "wing_right": 2000, "wing_left": 3000, "tailplane_right": 4000,
             "tailplane_left": 4100, "fin": 5000, "pylon_right": 6000, "pylon_left": 6100}
    section_y = {"fuselage": (0.0, 0.0, 1.0), "pylon_right": (0.0, 1.0, 0.0), "pylon_left": (0.0, 1.0, 0.0)}
    keep = {"fuselage": [r[0] for r in b.sensor_rows], "wing_right": [r[0] for r in b.attachment_rows]}
    lines = ["# flexrom reduce beam case (issue 15) for the SYNTHETIC regional-jet GFEM, written by",
             "# tools/models/regional_gfem.py: every member by its element id range, its stations on the",
             "# SET1 cards of its frames or ribs (the grids of the section), root first; identified with",
             "# the root section held (the GFEM is free-free), joined root-to-station as the GFEM joins them.",
             "# The flap (when included) belongs to no member.",
             "[%sgfem]" % prefix, 'deck = "%s"' % deck_name, ""]
    for mem in MEMBERS:
        st = b.sets[mem]
        pts = [p for _, p in st]
        pos = [0.0]
        for p, q in zip(pts[:-1], pts[1:]):
            pos.append(pos[-1] + norm(sub(q, p)))
        lines.append("[[%smember]]" % prefix)
        lines.append('name = "%s"' % mem)
        lines.append("axis = [%s]" % ", ".join("[%s]" % ", ".join(toml_real(c) for c in p) for p in pts))
        lines.append("positions = [%s]" % ", ".join(toml_real(v) for v in pos))
        lines.append("section_y = [%s]" % ", ".join(toml_real(c) for c in section_y.get(mem, (-1.0, 0.0, 0.0))))
        lines.append('clamp = "root_section"')
        lines.append("elements = [[%d, %d]]" % tuple(members[mem]["elements"]))
        lines.append("first_grid = %d" % (first[mem] if mem != "fuselage" else 1000))
        lines.append("section_sets = [%s]" % ", ".join(str(sid) for sid, _ in st))
        if mem in keep:
            lines.append("keep_grids = [%s]" % ", ".join(str(g) for g in keep[mem]))
        if mem in joins:
            lines.append('joins = [{member = "%s", station = %d}]' % joins[mem])
        lines.append("")
    text = "\n".join(lines)
    if path is None:
        return text
    with open(path, "w") as f:
        f.write(text)


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--size", choices=sorted(PRESETS), default="default")
    ap.add_argument("--density", type=int, help="elements per 0.5 m frame bay (overrides --size)")
    ap.add_argument("--out", default=os.path.join(here, "..", "..", "data", "models", "regional_gfem"))
    ap.add_argument("--flap", help="INCLUDE this flap deck (path as written into the deck)")
    ap.add_argument("--quiet", action="store_true")
    ap.add_argument("--study-beam", action="store_true",
                    help="print the [beam] tables of data/studies/regional.toml (this GFEM's reduce-beam case) and stop")
    args = ap.parse_args()
    n = args.density or PRESETS[args.size]
    if n < 1:
        ap.error("--density must be at least 1")
    first = Builder(n)
    first.build()
    payload = first.solve_payload()
    b = Builder(n, payload)
    b.build()
    if args.study_beam:
        print(write_beam_case(None, b, "../models/regional_gfem/regional_gfem.bdf", "beam."))
        return
    os.makedirs(args.out, exist_ok=True)
    write_deck(os.path.join(args.out, "regional_gfem.bdf"), b, args.flap)
    with open(os.path.join(args.out, "sensors.csv"), "w") as f:
        f.write("id,name,x,y,z\n")
        for gid, name, x, y, z in b.sensor_rows:
            f.write("%d,%s,%s,%s,%s\n" % (gid, name, real(x), real(y), real(z)))
    with open(os.path.join(args.out, "flap_attachments.csv"), "w") as f:
        f.write("id,x,y,z\n")
        for gid, x, y, z in b.attachment_rows:
            f.write("%d,%s,%s,%s\n" % (gid, real(x), real(y), real(z)))
    members, total = member_summary(b)
    d = b.d
    dependent = len(set(g for _, _, gm in d.rigid for g in gm) | set(g for _, g, _ in d.rbe3s))
    summary = {
        "source": "tools/models/regional_gfem.py --density %d (SYNTHETIC)" % n,
        "grids": len(d.xyz), "g_set_dofs": 6 * len(d.xyz), "a_set_dofs": 6 * (len(d.xyz) - dependent),
        "total": total, "members": members,
        "payload": {"seats_kg_per_rail_metre_at_x15": b.payload[0], "seats_gradient_kg_per_rail_metre_per_m": b.payload[1],
                    "overhead_kg_per_m2_of_crown_skin": b.payload[2]},
    }
    with open(os.path.join(args.out, "mass_properties.json"), "w") as f:
        json.dump(summary, f, indent=1, sort_keys=True)
        f.write("\n")
    write_beam_case(os.path.join(args.out, "beam_members.toml"), b, "regional_gfem.bdf")
    if not args.quiet:
        print("wrote %s: %d grids, a-set %d DOFs, mass %.1f kg, cg (%.4f, %.4f, %.4f)"
              % (os.path.normpath(args.out), len(d.xyz), summary["a_set_dofs"], total["mass"], *total["cg"]))


if __name__ == "__main__":
    main()
