#!/usr/bin/env python3
"""Plots of a flexrom LOADS.h5 (flexrom transfer CASE.toml -o LOADS.h5).

  .venv/bin/python tools/plot/plot_transfer.py LOADS.h5 [-o loads.png] [--nodes 1011,4041]

Four panels: the resultant force histories (sum over nodes, before and after transfer), the force
histories of a few nodes, the per-step conservation errors (force, and moment about the reference
point; definitions in rom/load_history.h), and the spectrum of the resultant lift fluctuation.
"""
import argparse

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("loads")
    ap.add_argument("-o", "--output", default="transfer.png")
    ap.add_argument("--nodes", default="", help="node ids to plot (default: four spread over the set)")
    a = ap.parse_args()
    with h5py.File(a.loads, "r") as h:
        t = h["/time"][...]
        ids = h["/nodes/id"][...]
        f = {c: h[f"/loads/f{c}"][...] for c in "xyz"}
        fs, fn = h["/checks/force_surface"][...], h["/checks/force_nodes"][...]
        ef, em = h["/checks/force_error"][...], h["/checks/moment_error"][...]
        q = h["/checks/reference_point"][...]
        synthetic = h.attrs.get("synthetic", b"")
        method = h.attrs.get("method", b"")
    as_str = lambda v: v.decode() if isinstance(v, bytes) else str(v)
    synthetic, method = as_str(synthetic), as_str(method)
    pick = [int(s) for s in a.nodes.split(",") if s] or list(ids[np.linspace(0, len(ids) - 1, 4).astype(int)])
    col = {int(i): k for k, i in enumerate(ids)}

    fig, ax = plt.subplots(2, 2, figsize=(13, 8))
    title = f"{a.loads}: {len(ids)} nodes, {len(t)} steps, {method}"
    if synthetic == "yes":
        title += "  (SYNTHETIC input, not CFD)"
    fig.suptitle(title)
    for k, c in enumerate("xyz"):
        ax[0, 0].plot(t, fn[:, k], label=f"F{c} nodes")
        ax[0, 0].plot(t, fs[:, k], "k:", lw=0.8, label=f"F{c} surface" if k == 0 else None)
    ax[0, 0].set(xlabel="time [s]", ylabel="resultant force", title="resultant: surface (dotted) and nodes")
    ax[0, 0].legend(fontsize=8)
    for i in pick:
        if i not in col:
            raise SystemExit(f"plot_transfer: node {i} is not in {a.loads}")
        ax[0, 1].plot(t, f["z"][:, col[i]], label=f"node {i} Fz")
        ax[0, 1].plot(t, f["x"][:, col[i]], "--", lw=0.8, label=f"node {i} Fx")
    ax[0, 1].set(xlabel="time [s]", ylabel="force", title="node force histories")
    ax[0, 1].legend(fontsize=7, ncol=2)
    floor = 1e-18  # an exactly zero error is drawn here
    ax[1, 0].semilogy(t, np.maximum(ef, floor), lw=0.8, label="force |dF| / sum|P_A|")
    ax[1, 0].semilogy(t, np.maximum(em, floor), lw=0.8, label=f"moment about ({q[0]:.3g}, {q[1]:.3g}, {q[2]:.3g})")
    ax[1, 0].axhline(1e-12, color="r", ls="--", lw=0.8, label="1e-12")
    ax[1, 0].set(xlabel="time [s]", ylabel="relative error", title="conservation error per step (0 drawn at 1e-18)",
                 ylim=(floor / 2, max(1e-11, 2 * max(ef.max(), em.max()))))
    ax[1, 0].legend(fontsize=8)
    if len(t) > 4:
        dt = t[1] - t[0]
        x = fn[:, 2] - fn[:, 2].mean()
        spec = np.abs(np.fft.rfft(x * np.hanning(len(x)))) ** 2
        fr = np.fft.rfftfreq(len(x), dt)
        ax[1, 1].semilogy(fr[1:], spec[1:])
        peak = fr[1:][np.argmax(spec[1:])]
        ax[1, 1].axvline(peak, color="r", ls=":", lw=0.8)
        ax[1, 1].set(xlabel="frequency [Hz]", ylabel="|FFT|^2 (Hann)", title=f"resultant Fz spectrum, peak {peak:.1f} Hz",
                     xlim=(0, min(fr[-1], 100)))
    fig.tight_layout()
    fig.savefig(a.output, dpi=110)
    print(f"wrote {a.output}: worst force error {ef.max():.2e}, worst moment error {em.max():.2e}")


if __name__ == "__main__":
    main()
