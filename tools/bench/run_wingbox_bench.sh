#!/usr/bin/env bash
# Wing-box modal benchmark: 20 modes of the generated clamped box wing (tools/models/wingbox.py,
# CQUAD4 skins/spars/ribs + CBAR caps) at ~50k, ~200k and ~1M a-set DOFs, in one run, by
#   flexrom     flexrom_bench_modes (default block solver), with the lower bound measured after
#               the timed part (--lower-bound: factorization + the same number of right-hand
#               sides solved in blocks of 64; see README.md)
#   CalculiX    ccx on the same mesh (S4 shells + B31 beams, *FREQUENCY 20), wall and peak RSS
#   scipy       eigsh shift-invert with CHOLMOD (scikit-sparse) on flexrom's exported K and M
# and prints one table (wingbox_table.py): wall, peak memory, first three frequencies of each,
# for flexrom also factorization, right-hand sides, block solves and their time, lower bound and the ratio.
#
#   tools/bench/run_wingbox_bench.sh
#
# Environment:
#   FLEXROM_BENCH_DIR      work folder (default /tmp/flexrom-wingbox-bench)
#   FLEXROM_BENCH_SIZES    wingbox.py presets (default "50k 200k 1m")
#   FLEXROM_BENCH_CCX      1 (default): run ccx; 0: skip it. FLEXROM_BENCH_CCX_MAX: the largest
#                          preset ccx runs at (default 1m; ccx needs ~15 GB and ~7 min at 1m)
#   FLEXROM_BENCH_PEERS    Python peers (default "cholmod"; peer_eigsh.py)
#   FLEXROM_BENCH_TIMEOUT  seconds per ccx / Python peer run (default 1800)
#   FLEXROM_BENCH_MEM_GB   address-space cap of the Python peer, GB (default 20)
#   FLEXROM_BUILD          build folder with tools/bench/flexrom_bench_modes (default build)
#   FLEXROM_BENCH_WINGBOX  extra wingbox.py options (e.g. "--stringers 2")
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../.." && pwd)"
py="$root/.venv/bin/python"
build="${FLEXROM_BUILD:-build}"
[[ "$build" = /* ]] || build="$root/$build"
bin="$build/tools/bench/flexrom_bench_modes"
work="${FLEXROM_BENCH_DIR:-/tmp/flexrom-wingbox-bench}"
sizes="${FLEXROM_BENCH_SIZES:-50k 200k 1m}"
run_ccx="${FLEXROM_BENCH_CCX:-1}"
ccx_max="${FLEXROM_BENCH_CCX_MAX:-1m}"
peers="${FLEXROM_BENCH_PEERS:-cholmod}"
timeout="${FLEXROM_BENCH_TIMEOUT:-1800}"
mem_gb="${FLEXROM_BENCH_MEM_GB:-20}"
extra=(${FLEXROM_BENCH_WINGBOX:-})

[[ -x "$py" ]] || { echo "run_wingbox_bench: $py missing; run tools/setup.sh first" >&2; exit 1; }
[[ -x "$bin" ]] || { echo "run_wingbox_bench: $bin missing; build flexrom_bench_modes (FLEXROM_BUILD=...)" >&2; exit 1; }
mkdir -p "$work"
results="$work/results"
rm -rf "$results"
mkdir -p "$results"
log="$work/bench.log"
: >"$log"

# scikit-sparse as run_modes_bench.sh finds or builds it (a private copy in $FLEXROM_BENCH_DIR/pydeps).
pyenv=()
if ! "$py" -c "import sksparse.cholmod" 2>/dev/null; then
  for deps in "$work/pydeps" "/tmp/flexrom-bench/pydeps"; do
    if PYTHONPATH="$deps" "$py" -c "import sksparse.cholmod" 2>/dev/null; then pyenv=(env "PYTHONPATH=$deps"); break; fi
  done
  [[ ${#pyenv[@]} -gt 0 ]] || echo "run_wingbox_bench: sksparse.cholmod does not import (run tools/bench/run_modes_bench.sh" \
                                   "once to build it); the CHOLMOD peer will say 'unavailable'" >&2
fi

rank() { case "$1" in 10k) echo 1;; 50k) echo 2;; 200k) echo 3;; 1m) echo 4;; *) echo 9;; esac; }
core_state="$(git -C "$root" describe --always --dirty 2>/dev/null || echo unknown)"
echo "wing-box benchmark: 20 modes, $(nproc) cores, $(free -g | awk '/Mem:/{print $2}') GB; flexrom $core_state;" \
     "ccx $(ccx -v 2>/dev/null | awk '/Version/{print $NF}'); load average at start: $(cut -d' ' -f1-3 /proc/loadavg)"

for size in $sizes; do
  deck="$work/wingbox-$size.bdf"
  inp="$work/wingbox-$size.inp"
  h5="$work/wingbox-$size.h5"
  want_ccx=0
  if [[ "$run_ccx" == 1 && $(rank "$size") -le $(rank "$ccx_max") ]] && command -v ccx >/dev/null; then want_ccx=1; fi
  ccx_args=()
  [[ $want_ccx == 1 ]] && ccx_args=(--ccx "$inp" --ccx-element S4)
  python3 "$root/tools/models/wingbox.py" "$deck" --preset "$size" --modes 20 "${extra[@]}" "${ccx_args[@]}" 2>>"$log"

  echo "[$size] flexrom ..." >&2
  if ! "$bin" "$deck" --h5 "$h5" --lower-bound >"$results/flexrom-$size.json" 2>>"$log"; then
    echo "run_wingbox_bench: flexrom failed on $deck (see $log)" >&2
    continue
  fi
  sigma="$("$py" -c "import json,sys; print(repr(json.load(open(sys.argv[1]))['shift']))" "$results/flexrom-$size.json")"
  echo "[$size] scipy peers ($peers), sigma = $sigma ..." >&2
  "${pyenv[@]}" "$py" "$here/peer_eigsh.py" "$h5" --sigma "$sigma" --k 20 --peers "$peers" \
    --timeout "$timeout" --mem-limit-gb "$mem_gb" >"$results/peers-$size.json" 2>>"$log" || true
  rm -f "$h5"  # up to several GB at 1m

  if [[ $want_ccx == 1 ]]; then
    echo "[$size] ccx (S4 + B31, same mesh) ..." >&2
    job="$(basename "$inp" .inp)"
    OMP_NUM_THREADS="$(nproc)" python3 "$here/run_peak.py" --cwd "$work" --timeout "$timeout" --log "$work/ccx-$size.log" \
      -- ccx "$job" >"$results/ccx-$size.json" 2>>"$log" || true
    python3 - "$work/$job.dat" "$results/ccx-$size.json" <<'EOF'
import json, re, sys
dat, out = sys.argv[1], sys.argv[2]
res = json.load(open(out))
freqs, on = [], False
try:
    for line in open(dat):
        if "E I G E N V A L U E   O U T P U T" in line:
            on = True
            continue
        if on and "P A R T I C I P A T I O N" in line:
            on = False
        p = line.split()
        if on and len(p) == 5 and re.fullmatch(r"\d+", p[0]):
            freqs.append(float(p[3]))
except OSError:
    pass
res["frequencies_hz"] = freqs
json.dump(res, open(out, "w"))
EOF
    rm -f "$work/$job".{frd,sta,cvg,12d} 2>/dev/null || true
  fi
done

echo
"$py" "$here/wingbox_table.py" "$results"
