#!/usr/bin/env python3
"""Benchmark peers for flexrom's modal solver: scipy's eigsh in shift-invert mode on the a-set K
and M that flexrom_bench_modes exported (HDF5, CSC arrays), with the same shift σ.

  peer_eigsh.py MATRICES.h5 --sigma S [--k 20] [--peers superlu,cholmod] [--timeout 600]

Peers (each timed in its own subprocess, so that ru_maxrss is the peer's own peak):
  superlu  eigsh(K, k, M=M, sigma=σ, which='LM'): scipy's default, SuperLU of K − σM
  cholmod  the same call with OPinv = LinearOperator over sksparse.cholmod.cholesky(K − σM);
           the OpenBLAS copies bundled in the numpy/scipy wheels get 1 thread (CHOLMOD's system
           OpenBLAS keeps its default), since their spinning threads otherwise slow CHOLMOD's
           solves several-fold on 2 cores
  cholmod-amd  the same with CHOLMOD's ordering fixed to AMD (no METIS trial; flexrom's choice on
           flat-panel shells, so that the two factorizations are the same)
  cholmod-default  the same without touching any thread setting (what a user gets by default)

stdout: a JSON list, one object per peer, with status "ok", "timeout", "out of memory",
"unavailable" or "error". Times: wall = K − σM + factorization + eigsh (everything a peer does
after its matrices are in memory); factor = the factorization; solves = wall − factor;
operator_solves = calls of (K − σM)⁻¹ and their own time (solve_op_seconds).
"""
import argparse
import json
import os
import resource
import subprocess
import sys
import time


def peak_rss_mb():
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0  # Linux: kB


def machine_busy_seconds():
    """CPU seconds used by all processes so far (/proc/stat, all but idle and iowait)."""
    try:
        with open("/proc/stat") as f:
            v = [int(x) for x in f.readline().split()[1:]]
    except OSError:
        return 0.0
    return (sum(v[:8]) - v[3] - v[4]) / os.sysconf("SC_CLK_TCK")


def own_cpu_seconds():
    r = resource.getrusage(resource.RUSAGE_SELF)
    return r.ru_utime + r.ru_stime


def load(path):
    import h5py
    import numpy as np
    import scipy.sparse as sp

    out = {}
    with h5py.File(path, "r") as f:
        for name in ("K", "M"):
            g = f[name]
            shape = tuple(int(v) for v in g["shape"][()])
            out[name] = sp.csc_matrix((g["data"][()], g["indices"][()], g["indptr"][()]), shape=shape)
        out["shift"] = float(f.attrs["shift"])
        out["flexrom_frequencies_hz"] = np.asarray(f["frequencies_hz"][()]).tolist()
    return out


def frequencies(lam):
    import numpy as np

    return (np.sign(lam) * np.sqrt(np.abs(lam)) / (2 * np.pi)).tolist()


def residuals(K, M, lam, phi):
    import numpy as np

    KP, MP = K @ phi, M @ phi
    r = np.linalg.norm(KP - MP * lam, axis=0) / np.maximum(np.linalg.norm(KP, axis=0), 1e-300)
    return float(r.max())


def limit_bundled_openblas(n_threads):
    """Sets the thread count of the OpenBLAS copies that numpy and scipy wheels bundle
    (libscipy_openblas*), leaving the system OpenBLAS that CHOLMOD uses as it is. Three OpenBLAS
    thread pools in one process spin against each other on a small machine; see the README."""
    import ctypes

    done = []
    with open("/proc/self/maps") as f:
        paths = sorted({line.split()[-1] for line in f if "scipy_openblas" in line and "/" in line})
    for p in paths:
        lib = ctypes.CDLL(p)
        for sym in ("scipy_openblas_set_num_threads64_", "scipy_openblas_set_num_threads"):
            fn = getattr(lib, sym, None)
            if fn is not None:
                fn(ctypes.c_int(n_threads))
                done.append(os.path.basename(p))
                break
    return done


def run_child(args):
    """One peer in this process; prints one JSON object."""
    import numpy as np
    import scipy
    import scipy.sparse.linalg as sla

    res = {"peer": args.child, "status": "ok", "scipy": scipy.__version__, "numpy": np.__version__}
    t0 = time.perf_counter()
    d = load(args.h5)
    K, M = d["K"], d["M"]
    res["load_seconds"] = time.perf_counter() - t0
    res["peak_rss_mb_after_load"] = peak_rss_mb()
    res["n"] = K.shape[0]
    sigma = args.sigma if args.sigma is not None else d["shift"]
    res["sigma"] = sigma
    n_solves = [0]
    solve_time = [0.0]
    factor_time = [None]
    eig_kwargs = dict(k=args.k, M=M, sigma=sigma, which="LM")
    if args.tol is not None:
        eig_kwargs["tol"] = args.tol
    if args.ncv is not None:
        eig_kwargs["ncv"] = args.ncv

    busy0, own0 = machine_busy_seconds(), own_cpu_seconds()
    if args.child == "superlu":
        # scipy's own path (SpLuInv over splu(K − σM)); instrumented, not replaced.
        from scipy.sparse.linalg._eigen.arpack import arpack as _arpack

        cls = _arpack.SpLuInv
        orig_init, orig_matvec = cls.__init__, cls._matvec

        def timed_init(self, A):
            t = time.perf_counter()
            orig_init(self, A)
            factor_time[0] = time.perf_counter() - t
            res["factor_nonzeros"] = int(self.M_lu.L.nnz + self.M_lu.U.nnz)

        def counted_matvec(self, x):
            t = time.perf_counter()
            y = orig_matvec(self, x)
            solve_time[0] += time.perf_counter() - t
            n_solves[0] += 1
            return y

        cls.__init__, cls._matvec = timed_init, counted_matvec
        t0 = time.perf_counter()
        lam, phi = sla.eigsh(K, **eig_kwargs)
        wall = time.perf_counter() - t0
    elif args.child in ("cholmod", "cholmod-amd", "cholmod-default"):
        try:
            from sksparse.cholmod import cholesky
        except Exception as e:  # noqa: BLE001 - any import failure makes the peer unavailable
            res.update(status="unavailable", message=f"sksparse.cholmod: {type(e).__name__}: {e}")
            print(json.dumps(res))
            return 0
        if args.child in ("cholmod", "cholmod-amd"):
            res["bundled_openblas_threads_set_to_1"] = limit_bundled_openblas(1)
        t0 = time.perf_counter()
        A = (K - sigma * M).tocsc()
        t1 = time.perf_counter()
        # cholmod-amd: AMD only, as flexrom's default chooses on flat-panel shell models; the
        # plain call lets CHOLMOD try METIS as well when AMD's fill is high
        factor = cholesky(A, ordering_method="amd") if args.child == "cholmod-amd" else cholesky(A)
        factor_time[0] = time.perf_counter() - t1
        res["shifted_matrix_seconds"] = t1 - t0
        del A

        def op(x):
            t = time.perf_counter()
            y = factor(x)
            solve_time[0] += time.perf_counter() - t
            n_solves[0] += 1
            return y

        OPinv = sla.LinearOperator(K.shape, matvec=op, dtype=K.dtype)
        lam, phi = sla.eigsh(K, OPinv=OPinv, **eig_kwargs)
        wall = time.perf_counter() - t0
        if args.factor_nnz:  # after the timing: Factor.L() turns the factor simplicial
            res["factor_nonzeros"] = int(factor.L().nnz)
    else:
        raise SystemExit(f"unknown peer {args.child}")
    own = own_cpu_seconds() - own0
    res["own_cpu_seconds"] = own
    res["other_processes_cpu_seconds"] = max(0.0, machine_busy_seconds() - busy0 - own)
    order = np.argsort(lam)
    lam, phi = lam[order], phi[:, order]
    res["peak_rss_mb"] = peak_rss_mb()
    res["wall_seconds"] = wall
    res["factor_seconds"] = factor_time[0]
    res["solve_seconds"] = wall - factor_time[0] if factor_time[0] is not None else None
    res["operator_solves"] = n_solves[0]
    res["solve_op_seconds"] = solve_time[0]
    res["eigenvalues"] = lam.tolist()
    res["frequencies_hz"] = frequencies(lam)
    res["max_residual"] = residuals(K, M, lam, phi)
    print(json.dumps(res))
    return 0


def run_peer(args, peer):
    """Runs one peer in a subprocess with a time limit and an address-space cap."""
    cmd = [sys.executable, os.path.abspath(__file__), args.h5, "--child", peer, "--k", str(args.k)]
    if args.sigma is not None:
        cmd += ["--sigma", repr(args.sigma)]
    if args.tol is not None:
        cmd += ["--tol", repr(args.tol)]
    if args.ncv is not None:
        cmd += ["--ncv", str(args.ncv)]
    if args.factor_nnz:
        cmd += ["--factor-nnz"]
    limit = int(args.mem_limit_gb * 1024**3) if args.mem_limit_gb > 0 else None

    def cap():
        if limit:
            resource.setrlimit(resource.RLIMIT_AS, (limit, limit))

    t0 = time.perf_counter()
    try:
        p = subprocess.run(cmd, capture_output=True, text=True, timeout=args.timeout, preexec_fn=cap)
    except subprocess.TimeoutExpired:
        return {"peer": peer, "status": "timeout", "message": f"no result within {args.timeout:g} s (killed)",
                "wall_seconds": time.perf_counter() - t0}
    elapsed = time.perf_counter() - t0
    err = p.stderr.strip()
    if p.returncode == 0 and p.stdout.strip():
        try:
            return json.loads(p.stdout.strip().splitlines()[-1])
        except json.JSONDecodeError:
            pass
    oom = p.returncode in (-9, 137) or "MemoryError" in err or "not enough memory" in err.lower() \
        or "out of memory" in err.lower() or "cannot allocate" in err.lower()
    status = "out of memory" if oom else "error"
    tail = err.splitlines()[-1] if err else f"exit code {p.returncode}"
    return {"peer": peer, "status": status, "message": tail, "returncode": p.returncode,
            "wall_seconds": elapsed}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("h5", help="HDF5 file written by flexrom_bench_modes --h5")
    ap.add_argument("--sigma", type=float, help="shift σ (default: the one stored by flexrom)")
    ap.add_argument("--k", type=int, default=20, help="number of modes")
    ap.add_argument("--tol", type=float, help="eigsh tol (default: scipy's, machine precision)")
    ap.add_argument("--ncv", type=int, help="eigsh ncv (default: scipy's, max(2k + 1, 20))")
    ap.add_argument("--peers", default="superlu,cholmod")
    ap.add_argument("--timeout", type=float, default=600.0, help="seconds per peer")
    ap.add_argument("--mem-limit-gb", type=float, default=20.0,
                    help="address-space cap per peer (0: none), so that running out of memory is a "
                         "MemoryError rather than the kernel's OOM killer")
    ap.add_argument("--factor-nnz", action="store_true", help="also count CHOLMOD's factor nonzeros")
    ap.add_argument("--child", help=argparse.SUPPRESS)
    args = ap.parse_args(argv)
    if args.child:
        return run_child(args)
    out = [run_peer(args, p.strip()) for p in args.peers.split(",") if p.strip()]
    print(json.dumps(out, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
