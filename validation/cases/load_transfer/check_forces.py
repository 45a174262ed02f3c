"""Independent check of the one-step CSV form: nodes.csv, cells.csv, forces.csv (math.fsum sums).
usage: check_forces.py NODES.csv CELLS.csv FORCES.csv TOL  -> prints worst errors, exit 1 if above TOL
"""
import csv
import math
import sys


def rows(path):
    with open(path) as fh:
        return [r for r in csv.DictReader(fh)]


nodes = {int(r["id"]): [float(r[k]) for k in "xyz"] for r in rows(sys.argv[1])}
cells = rows(sys.argv[2])
forces = {int(r["id"]): [float(r[k]) for k in ("fx", "fy", "fz")] for r in rows(sys.argv[3])}
tol = float(sys.argv[4])
assert set(forces) == set(nodes), "forces.csv must have one row per node"
P, X = [], []
for r in cells:
    p, s = float(r["pressure"]), float(r["area"])
    P.append([-p * s * float(r[k]) for k in ("nx", "ny", "nz")])
    X.append([float(r[k]) for k in "xyz"])


def cross(u, w):
    return [u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]]


norm = lambda u: math.sqrt(sum(x * x for x in u))
scale = math.fsum(norm(f) for f in P)
dF = [math.fsum([f[d] for f in forces.values()] + [-f[d] for f in P]) for d in range(3)]
worst = {"force": norm(dF) / scale}
for name, q in (("origin", (0, 0, 0)), ("far", (40.0, -7.0, 11.0)), ("near", (0.5, 0.5, 0.2))):
    terms = [cross([x[i] - q[i] for i in range(3)], f) for x, f in zip(X, P)]
    tn = [cross([nodes[i][k] - q[k] for k in range(3)], forces[i]) for i in nodes]
    dM = [math.fsum([t[d] for t in tn] + [-t[d] for t in terms]) for d in range(3)]
    ms = math.fsum(norm([x[i] - q[i] for i in range(3)]) * norm(f) for x, f in zip(X, P))
    worst["moment " + name] = norm(dM) / ms
print("worst relative errors:", {k: f"{x:.2e}" for k, x in worst.items()})
sys.exit(0 if all(x < tol for x in worst.values()) else 1)
