"""Independent check of a flexrom LOADS.h5 against the surface file it came from (METHODS.md §5).

Recomputes, per step, the surface resultant -sum p_A S_A n_A and its moment about three points in
long double from the surface file alone, and compares with the node loads in LOADS.h5 (sum of
/loads/f*, moments from /nodes/xyz). Relative errors as in flexrom: |dF| / sum|P_A|,
|dM| / sum |r_A - q| |P_A|. Also checks the synthetic generator's mean CL and CD (0.1 %).
usage: check_loads.py SURFACE.h5 LOADS.h5 TOL
"""
import sys

import h5py
import numpy as np

surface, loads, tol = sys.argv[1], sys.argv[2], float(sys.argv[3])
with h5py.File(surface, "r") as s, h5py.File(loads, "r") as l:
    c = s["/surface/centre"][...].astype(np.longdouble)
    n = s["/surface/normal"][...].astype(np.longdouble)
    a = s["/surface/area"][...].astype(np.longdouble)
    p = s["/pressure"][...].astype(np.longdouble)  # steps x cells
    xyz = l["/nodes/xyz"][...].astype(np.longdouble)
    f = np.stack([l["/loads/fx"][...], l["/loads/fy"][...], l["/loads/fz"][...]], axis=2).astype(np.longdouble)
    attrs = dict(s.attrs)
steps = p.shape[0]
v = -(a[:, None] * n)  # cell force per unit pressure
P = p[:, :, None] * v[None, :, :]  # steps x cells x 3
Fs, Fn = P.sum(axis=1), f.sum(axis=1)
scale = np.linalg.norm(P, axis=2).sum(axis=1)
ef = np.linalg.norm(Fn - Fs, axis=1) / scale
worst = {"force": float(ef.max())}
for name, q in (("origin", (0, 0, 0)), ("far", (25.0, -8.0, 3.0)), ("ref", (0.6, 2.0, 0.1))):
    q = np.array(q, dtype=np.longdouble)
    Ms = np.cross(c - q, P).sum(axis=1)
    Mn = np.cross(xyz - q, f).sum(axis=1)
    ms = (np.linalg.norm(c - q, axis=1)[None, :] * np.linalg.norm(P, axis=2)).sum(axis=1)
    worst["moment " + name] = float((np.linalg.norm(Mn - Ms, axis=1) / ms).max())
print("worst relative errors over", steps, "steps:", {k: f"{x:.2e}" for k, x in worst.items()})
ok = all(x < tol for x in worst.values())
if "cl" in attrs:
    qS = float(attrs["dynamic_pressure"]) * float(attrs["reference_area"])
    cl, cd = float(Fn[:, 2].mean()) / qS, float(Fn[:, 0].mean()) / qS
    ecl, ecd = abs(cl / float(attrs["cl"]) - 1), abs(cd / float(attrs["cd"]) - 1)
    print(f"mean CL {cl:.6f} (requested {float(attrs['cl'])}, error {ecl:.1e}), "
          f"mean CD {cd:.6f} (requested {float(attrs['cd'])}, error {ecd:.1e})")
    ok = ok and ecl < 1e-3 and ecd < 1e-3
print("ok" if ok else "FAIL")
sys.exit(0 if ok else 1)
