"""Writes the malformed HDF5 files of the catalogue (tests/malformed/hdf5, tests/malformed/reduced)
from valid ones, with h5py: .venv/bin/python tests/malformed/make_hdf5.py BUILD/validation/flexrom

The valid originals are made by flexrom itself (a Craig-Bampton reduction of toml/left.bdf and a
synthetic surface), then each copy is damaged in one way. The outputs are committed; this script
is how they were made (run it again after a schema change)."""
import os
import shutil
import subprocess
import sys
import tempfile

import h5py
import numpy as np

here = os.path.dirname(os.path.abspath(__file__))
flexrom = sys.argv[1]
tmp = tempfile.mkdtemp()
# ---- valid originals --------------------------------------------------------------------------
subprocess.run([flexrom, "reduce", "cb", os.path.join(here, "toml", "left.bdf"), "-n", "3", "--no-check", "-q",
                "-o", os.path.join(tmp, "rm.h5")], check=True)
with open(os.path.join(tmp, "synth.toml"), "w") as f:
    f.write('[structure]\nnodes = "nodes.csv"\n[surface]\nformat = "hdf5"\nfile = "surface.h5"\n'
            '[synthetic]\ntime_step = 1e-3\nsteps = 3\nchord_panels = 2\nspan_panels = 2\n')
subprocess.run([flexrom, "transfer", "--synthesize", os.path.join(tmp, "synth.toml"), "-q"], check=True)
RM, SF = os.path.join(tmp, "rm.h5"), os.path.join(tmp, "surface.h5")


def variant(src, out, edit=None):
    shutil.copy(src, out)
    if edit:
        with h5py.File(out, "r+") as f:
            edit(f)


def replace(f, name, data):
    del f[name]
    f[name] = data


# ---- surface files (read through a transfer case of the same name) -----------------------------
S = os.path.join(here, "hdf5")
shutil.copy(os.path.join(tmp, "nodes.csv"), os.path.join(S, "nodes.csv"))
surface = {
    "not_hdf5": None, "empty": None, "truncated": None,
    "nothing_inside": lambda f: [f.__delitem__(k) for k in list(f.keys())] and None,
    "layout_unknown": lambda f: f.attrs.__setitem__("layout", "spiral"),
    "layout_integer": lambda f: f.attrs.__setitem__("layout", 3),
    "no_time": lambda f: f.__delitem__("time"),
    "time_decreasing": lambda f: replace(f, "time", f["time"][()][::-1]),
    "time_nan": lambda f: replace(f, "time", np.array([0.0, np.nan, 2e-3])),
    "time_2d": lambda f: replace(f, "time", np.zeros((3, 2))),
    "centre_two_columns": lambda f: replace(f, "surface/centre", f["surface/centre"][()][:, :2]),
    "centre_rank3": lambda f: replace(f, "surface/centre", np.zeros((8, 3, 2))),
    "area_strings": lambda f: replace(f, "surface/area", np.array([b"big"] * 8)),
    "area_short": lambda f: replace(f, "surface/area", f["surface/area"][()][:3]),
    "normal_not_unit": lambda f: replace(f, "surface/normal", 2 * f["surface/normal"][()]),
    "area_negative": lambda f: replace(f, "surface/area", -f["surface/area"][()]),
    "pressure_wrong_shape": lambda f: replace(f, "pressure", np.zeros((2, 5))),
    "pressure_nan": lambda f: replace(f, "pressure", np.full(f["pressure"].shape, np.nan)),
    "pressure_huge_extent": lambda f: (f.__delitem__("pressure"),
                                       f.create_dataset("pressure", shape=(3, 2 ** 40), dtype="f8", chunks=(1, 1024))),
    "cells_id_text": lambda f: replace(f, "surface/cell_id", np.array([b"a"] * 8)),
}
for name, edit in surface.items():
    out = os.path.join(S, name + ".h5")
    if name == "not_hdf5":
        open(out, "w").write("this is a text file, not HDF5\n")
    elif name == "empty":
        open(out, "wb").close()
    elif name == "truncated":
        open(out, "wb").write(open(SF, "rb").read()[:1500])
    else:
        variant(SF, out, edit)
    with open(os.path.join(S, name + ".toml"), "w") as f:
        f.write(f'# malformed surface file {name}.h5 read by a transfer case\n[structure]\nnodes = "nodes.csv"\n'
                f'[surface]\nformat = "hdf5"\nfile = "{name}.h5"\n')
# ---- reduced models (flexrom modes FILE.h5) -------------------------------------------------------
R = os.path.join(here, "reduced")
def asym(f):
    K = f["reduced/K"][()]
    K[0, 1] += 1.0 + abs(K).max()
    replace(f, "reduced/K", K)
reduced = {
    "not_hdf5": None, "empty": None, "truncated": None,
    "no_format": lambda f: f.attrs.__delitem__("format"),
    "format_other": lambda f: f.attrs.__setitem__("format", "flexrom reduced model 99"),
    "format_integer": lambda f: f.attrs.__setitem__("format", 1),
    "missing_K": lambda f: f.__delitem__("reduced/K"),
    "K_not_square": lambda f: replace(f, "reduced/K", f["reduced/K"][()][:, :-1]),
    "K_rank3": lambda f: replace(f, "reduced/K", np.zeros((2, 2, 2))),
    "K_strings": lambda f: replace(f, "reduced/K", np.array([b"k"] * 4)),
    "K_nan": lambda f: replace(f, "reduced/K", np.where(np.eye(f["reduced/K"].shape[0]) > 0, np.nan, f["reduced/K"][()])),
    "K_not_symmetric": asym,
    "M_wrong_size": lambda f: replace(f, "reduced/M", f["reduced/M"][()][:-1, :-1]),
    "M_zero": lambda f: replace(f, "reduced/M", np.zeros(f["reduced/M"].shape)),
    "kind_out_of_range": lambda f: replace(f, "reduced/kind", np.full(f["reduced/kind"].shape, 7)),
    "kind_reals": lambda f: replace(f, "reduced/kind", f["reduced/kind"][()].astype("f8") + 0.5),
    "id_negative": lambda f: replace(f, "reduced/id", -np.abs(f["reduced/id"][()])),
    "id_too_large": lambda f: replace(f, "reduced/id", f["reduced/id"][()] + 2 ** 40),
    "component_seven": lambda f: replace(f, "reduced/component", np.full(f["reduced/component"].shape, 7)),
    "grids_x_short": lambda f: replace(f, "grids/x", f["grids/x"][()][:1]),
    "grids_duplicate": lambda f: (replace(f, "grids/id", np.array([1, 1])),),
    "recovery_mismatch": lambda f: replace(f, "recovery/matrix", np.zeros((1, 2))),
    "K_huge_extent": lambda f: (f.__delitem__("reduced/K"),
                                f.create_dataset("reduced/K", shape=(2 ** 20, 2 ** 20), dtype="f8", chunks=(64, 64))),
    "format_vlen_array": lambda f: f.attrs.__setitem__("format", ["flexrom reduced model 1", "x"]),
    "dof_status_short": lambda f: replace(f, "grids/dof_status", f["grids/dof_status"][()][:5]),
    "dof_status_value": lambda f: replace(f, "grids/dof_status", np.full(f["grids/dof_status"].shape, 7)),
    "dof_status_reals": lambda f: replace(f, "grids/dof_status", f["grids/dof_status"][()].astype("f8") + 0.5),
}
for name, edit in reduced.items():
    out = os.path.join(R, name + ".h5")
    if name == "not_hdf5":
        open(out, "w").write("$ a Nastran deck with a .h5 name\nBEGIN BULK\nENDDATA\n")
    elif name == "empty":
        open(out, "wb").close()
    elif name == "truncated":
        open(out, "wb").write(open(RM, "rb").read()[:3000])
    else:
        variant(RM, out, edit)
shutil.rmtree(tmp)
print(f"{len(surface)} surface files, {len(reduced)} reduced models")
