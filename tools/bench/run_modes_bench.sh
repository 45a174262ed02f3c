#!/usr/bin/env bash
# Modal benchmark: 20 modes of 3D CBAR lattices (~50k and ~500k a-set DOFs) by flexrom and by
# scipy's eigsh in shift-invert mode (SuperLU, and CHOLMOD through scikit-sparse) on the SAME
# K and M (flexrom exports its a-set matrices to HDF5), in one run; prints one table.
#
#   tools/bench/run_modes_bench.sh
#
# Environment:
#   FLEXROM_BENCH_DIR      work folder (default /tmp/flexrom-bench): decks, HDF5, JSON, logs
#   FLEXROM_BENCH_SIZES    lattice presets (default "50k 500k"; see lattice.py)
#   FLEXROM_BENCH_TIMEOUT  seconds per Python peer before it is killed (default 600)
#   FLEXROM_BENCH_MEM_GB   address-space cap per Python peer, GB (default 20)
#   FLEXROM_BENCH_PEERS    Python peers (default "superlu,cholmod,cholmod-default")
#   FLEXROM_BENCH_LANCZOS  1 (default): also time flexrom's Lanczos method when the core has
#                          another default; 0: only the default
#   FLEXROM_BENCH_EIGSH_TOL  eigsh tol (default: scipy's own, machine precision)
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../.." && pwd)"
py="$root/.venv/bin/python"
bin="$root/build/tools/bench/flexrom_bench_modes"
work="${FLEXROM_BENCH_DIR:-/tmp/flexrom-bench}"
sizes="${FLEXROM_BENCH_SIZES:-50k 500k}"
timeout="${FLEXROM_BENCH_TIMEOUT:-600}"
mem_gb="${FLEXROM_BENCH_MEM_GB:-20}"
peers="${FLEXROM_BENCH_PEERS:-superlu,cholmod,cholmod-default}"
lanczos="${FLEXROM_BENCH_LANCZOS:-1}"

[[ -x "$py" ]] || { echo "run_modes_bench: $py missing; run tools/setup.sh first" >&2; exit 1; }
mkdir -p "$work"
results="$work/results"
rm -rf "$results"
mkdir -p "$results"
log="$work/bench.log"
: >"$log"

if [[ ! -x "$bin" ]]; then
  echo "run_modes_bench: building flexrom_bench_modes" >&2
  cmake -S "$root" -B "$root/build" -G Ninja >>"$log" 2>&1
  ninja -C "$root/build" flexrom_bench_modes >>"$log" 2>&1
fi

# scikit-sparse: the .venv's copy, else a private build in $work/pydeps. (scikit-sparse 0.4.12, the
# last release for Debian 12's SuiteSparse 5, builds by default against numpy 1.23 headers and then
# fails to import under numpy 2: "numpy.dtype size changed". Rebuilt against the installed numpy
# with Cython 3 it works; only this benchmark uses it.)
pyenv=()
if ! "$py" -c "import sksparse.cholmod" 2>/dev/null && [[ "$peers" == *cholmod* ]]; then
  deps="$work/pydeps"
  if ! PYTHONPATH="$deps" "$py" -c "import sksparse.cholmod" 2>/dev/null; then
    echo "run_modes_bench: the .venv's sksparse.cholmod does not import; building scikit-sparse 0.4.12 against its numpy into $deps" >&2
    bt="$work/pybuild"
    rm -rf "$bt" && mkdir -p "$bt"
    if "$py" -m pip install -q --disable-pip-version-check --target "$bt/tools" cython wheel setuptools >>"$log" 2>&1 &&
       "$py" -m pip download -q --disable-pip-version-check --no-deps --no-binary :all: scikit-sparse==0.4.12 -d "$bt" >>"$log" 2>&1 &&
       tar -xzf "$bt"/scikit-sparse-0.4.12.tar.gz -C "$bt" &&
       PYTHONPATH="$bt/tools" "$py" -m pip wheel -q --disable-pip-version-check --no-build-isolation --no-deps \
         "$bt/scikit-sparse-0.4.12" -w "$bt/wheel" >>"$log" 2>&1 &&
       "$py" -m pip install -q --disable-pip-version-check --no-deps --upgrade --target "$deps" "$bt"/wheel/scikit_sparse-*.whl >>"$log" 2>&1; then
      :
    else
      echo "run_modes_bench: private scikit-sparse build failed (see $log); the CHOLMOD peers will say 'unavailable'" >&2
    fi
  fi
  PYTHONPATH="$deps" "$py" -c "import sksparse.cholmod" 2>/dev/null && pyenv=(env "PYTHONPATH=$deps")
fi

core_state="$(git -C "$root" describe --always --dirty 2>/dev/null || echo unknown)"
core_dirty="$(git -C "$root" status --porcelain -- core 2>/dev/null | wc -l)"
echo "modal benchmark: 20 modes, $(nproc) cores, $(free -g | awk '/Mem:/{print $2}') GB; flexrom $core_state" \
     "($core_dirty uncommitted files under core/); load average at start: $(cut -d' ' -f1-3 /proc/loadavg)"

for size in $sizes; do
  deck="$work/lattice-$size.bdf"
  h5="$work/lattice-$size.h5"
  python3 "$here/lattice.py" --size "$size" "$deck" 2>>"$log"
  echo "[$size] flexrom ..." >&2
  if ! "$bin" "$deck" --h5 "$h5" >"$results/flexrom-$size.json" 2>>"$log"; then
    echo "run_modes_bench: flexrom failed on $deck (see $log)" >&2
    continue
  fi
  if [[ "$lanczos" == 1 ]]; then
    method="$("$py" -c "import json,sys; print(json.load(open(sys.argv[1]))['method'])" "$results/flexrom-$size.json")"
    if [[ "$method" != Lanczos* ]]; then
      echo "[$size] flexrom --method lanczos ..." >&2
      "$bin" "$deck" --method lanczos >"$results/flexrom-lanczos-$size.json" 2>>"$log" ||
        rm -f "$results/flexrom-lanczos-$size.json"
    fi
  fi
  sigma="$("$py" -c "import json,sys; print(repr(json.load(open(sys.argv[1]))['shift']))" "$results/flexrom-$size.json")"
  echo "[$size] scipy peers ($peers), sigma = $sigma ..." >&2
  tol_args=()
  [[ -n "${FLEXROM_BENCH_EIGSH_TOL:-}" ]] && tol_args=(--tol "$FLEXROM_BENCH_EIGSH_TOL")
  "${pyenv[@]}" "$py" "$here/peer_eigsh.py" "$h5" --sigma "$sigma" --k 20 --peers "$peers" \
    --timeout "$timeout" --mem-limit-gb "$mem_gb" "${tol_args[@]}" >"$results/peers-$size.json" 2>>"$log"
done

echo
"$py" "$here/modes_table.py" "$results"
