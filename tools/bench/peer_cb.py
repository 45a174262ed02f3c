#!/usr/bin/env python3
"""Craig-Bampton reduction with scipy, the straightforward way, on the matrices flexrom_bench_cb
exported (a-set K, M as full symmetric CSC, boundary indices). The same steps as flexrom
(METHODS.md section 2): one factorization of K_ii, constraint modes Psi = -K_ii^-1 K_ib, the
lowest n fixed-interface modes by eigsh in shift-invert at sigma = 0 on that factorization, and the
reduced K_r, M_r. Factorization: 'superlu' (scipy.sparse.linalg.splu, scipy's own) or 'cholmod'
(scikit-sparse). Prints one JSON object; run by run_cb_bench.sh, each peer in its own process.

    peer_cb.py MATRICES.h5 --peer superlu|cholmod [--modes 50]
"""
import argparse
import json
import os
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from peer_eigsh import limit_bundled_openblas, machine_busy_seconds, own_cpu_seconds, peak_rss_mb  # noqa: E402


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("h5")
    ap.add_argument("--peer", choices=["superlu", "cholmod"], required=True)
    ap.add_argument("--modes", type=int, default=50)
    a = ap.parse_args()
    import h5py
    import numpy as np
    import scipy.sparse as sp
    import scipy.sparse.linalg as sla

    with h5py.File(a.h5, "r") as f:
        mats = {}
        for name in ("K", "M"):
            g = f[name]
            shape = tuple(int(v) for v in g["shape"][()])
            mats[name] = sp.csc_matrix((g["data"][()], g["indices"][()], g["indptr"][()]), shape=shape)
        b = np.asarray(f["boundary"][()], dtype=np.int64)
        ref_hz = np.asarray(f["fixed_interface_hz"][()])
        ref_Kr, ref_Mr = np.asarray(f["K_r"][()]), np.asarray(f["M_r"][()])
    if a.peer == "cholmod":
        limit_bundled_openblas(1)  # the wheels' OpenBLAS; CHOLMOD keeps the system one (README)
    K, M = mats["K"], mats["M"]
    n = K.shape[0]
    i = np.setdiff1d(np.arange(n), b)
    busy0, cpu0 = machine_busy_seconds(), own_cpu_seconds()
    t0 = time.perf_counter()
    # 1. partition
    K_ii, K_ib, K_bb = K[i][:, i].tocsc(), K[i][:, b].toarray(), K[b][:, b].toarray()
    M_ii, M_ib, M_bb = M[i][:, i].tocsc(), M[i][:, b].toarray(), M[b][:, b].toarray()
    t_part = time.perf_counter()
    # 2. one factorization of K_ii
    if a.peer == "superlu":
        lu = sla.splu(K_ii)
        solve = lu.solve
    else:
        from sksparse.cholmod import cholesky

        fac = cholesky(K_ii)
        solve = fac
    t_fact = time.perf_counter()
    # 3. constraint modes
    psi = -solve(K_ib)
    t_psi = time.perf_counter()
    # 4. fixed-interface modes: eigsh shift-invert at sigma = 0 with the same factor
    count = [0]

    def opinv(x):
        count[0] += 1 if x.ndim == 1 else x.shape[1]
        return solve(x)

    op = sla.LinearOperator(K_ii.shape, matvec=opinv, dtype=float)
    lam, phi = sla.eigsh(K_ii, k=a.modes, M=M_ii, sigma=0.0, OPinv=op, which="LM")
    order = np.argsort(lam)
    lam, phi = lam[order], phi[:, order]
    t_eig = time.perf_counter()
    # 5. reduced matrices (METHODS.md section 2)
    nb, nm = len(b), a.modes
    Kr = np.zeros((nb + nm, nb + nm))
    Mr = np.zeros_like(Kr)
    Kr[:nb, :nb] = K_bb + K_ib.T @ psi
    Kr[nb:, nb:] = np.diag(lam)
    Mii_psi = M_ii @ psi
    Mr[:nb, :nb] = M_bb + M_ib.T @ psi + psi.T @ M_ib + psi.T @ Mii_psi
    Mbm = (M_ib.T + Mii_psi.T) @ phi
    Mr[:nb, nb:], Mr[nb:, :nb] = Mbm, Mbm.T
    Mr[nb:, nb:] = np.eye(nm)
    t_end = time.perf_counter()
    hz = np.sqrt(np.abs(lam)) / (2 * np.pi)
    # agreement with flexrom: frequencies, and the boundary blocks (mode signs differ, so M_bm is
    # compared through M_bm M_bmᵀ, which does not depend on them)
    f_err = float(np.max(np.abs(hz - ref_hz) / ref_hz))
    kbb_err = float(np.max(np.abs(Kr[:nb, :nb] - ref_Kr[:nb, :nb])) / np.max(np.abs(ref_Kr[:nb, :nb])))
    G, Gref = Mbm @ Mbm.T, ref_Mr[:nb, nb:] @ ref_Mr[:nb, nb:].T
    mbm_err = float(np.max(np.abs(G - Gref)) / np.max(np.abs(Gref)))
    print(json.dumps({
        "solver": "scipy+" + a.peer, "dofs": n, "boundary": nb, "modes": nm,
        "partition_seconds": t_part - t0, "factor_seconds": t_fact - t_part,
        "constraint_mode_seconds": t_psi - t_fact, "modes_seconds": t_eig - t_psi,
        "reduce_seconds": t_end - t_eig, "total_seconds": t_end - t0, "operator_solves": count[0],
        "peak_mb": peak_rss_mb(), "other_cpu_seconds": (machine_busy_seconds() - busy0) - (own_cpu_seconds() - cpu0),
        "max_frequency_difference": f_err, "max_K_bb_difference": kbb_err, "max_M_bm_difference": mbm_err,
    }, indent=2))


if __name__ == "__main__":
    main()
