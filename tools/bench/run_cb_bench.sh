#!/usr/bin/env bash
# Craig–Bampton benchmark: reduction of the synthetic grillage panel (cb_panel.py, ~200k DOFs,
# 60 boundary DOFs, 50 fixed-interface modes) by flexrom and by a straightforward scipy
# implementation of the same steps (peer_cb.py, SuperLU and CHOLMOD) on the SAME matrices, in one
# run; prints one table.
#
#   tools/bench/run_cb_bench.sh            # FLEXROM_BENCH_CB_SIZE=20k for a quick check
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../.." && pwd)"
py="$root/.venv/bin/python"
build="${FLEXROM_BUILD:-build}"
[[ "$build" = /* ]] || build="$root/$build"
bin="$build/tools/bench/flexrom_bench_cb"
work="${FLEXROM_BENCH_DIR:-/tmp/flexrom-bench}"
size="${FLEXROM_BENCH_CB_SIZE:-200k}"
timeout="${FLEXROM_BENCH_TIMEOUT:-1200}"
[[ -x "$py" ]] || { echo "run_cb_bench: $py missing; run tools/setup.sh first" >&2; exit 1; }
[[ -x "$bin" ]] || { echo "run_cb_bench: $bin missing; run tools/build.sh first (or set FLEXROM_BUILD)" >&2; exit 1; }
mkdir -p "$work"
deck="$work/cb_panel_$size.bdf"
python3 "$here/cb_panel.py" "$deck" --size "$size"
t0=$(date +%s.%N)
"$bin" "$deck" --modes 50 --h5 "$work/cb_$size.h5" >"$work/cb_flexrom_$size.json"
t1=$(date +%s.%N)

for peer in cholmod superlu; do
  timeout "$timeout" "$py" "$here/peer_cb.py" "$work/cb_$size.h5" --peer "$peer" >"$work/cb_${peer}_$size.json" ||
    echo "{\"solver\": \"scipy+$peer\", \"failed\": true}" >"$work/cb_${peer}_$size.json"
done
python3 - "$work" "$size" "$(python3 -c "print($t1-$t0)")" <<'PY'
import json, sys
work, size, wall = sys.argv[1], sys.argv[2], float(sys.argv[3])
rows = [json.load(open(f"{work}/cb_{n}_{size}.json")) for n in ("flexrom", "cholmod", "superlu")]
f = rows[0]
print(f"Craig-Bampton reduction, {f['dofs']} DOFs, {f['boundary']} boundary DOFs, {f['modes']} modes")
print(f"{'solver':<16}{'factor':>9}{'psi':>9}{'modes':>9}{'reduce':>9}{'total':>9}{'RHS':>6}{'peak MB':>9}  agreement")
for r in rows:
    if r.get("failed"):
        print(f"{r['solver']:<16} failed or timed out"); continue
    agree = "" if r["solver"] == "flexrom" else f"freq {r['max_frequency_difference']:.1e}, K_bb {r['max_K_bb_difference']:.1e}, M_bm {r['max_M_bm_difference']:.1e}"
    print(f"{r['solver']:<16}{r['factor_seconds']:9.2f}{r['constraint_mode_seconds']:9.2f}{r['modes_seconds']:9.2f}"
          f"{r['reduce_seconds']:9.2f}{r['total_seconds']:9.2f}{r['operator_solves']:6d}{r['peak_mb']:9.0f}  {agree}")
print(f"flexrom: {f['block_solves']} block solves; reading and assembling the deck {f['model_seconds']:.2f} s (not in total);"
      f" peak {f['peak_mb_model']:.0f} MB after assembly")
for r in rows[1:]:
    if not r.get("failed"):
        print(f"{r['solver']}: other processes used {r['other_cpu_seconds']:.1f} CPU s during its run; speed-up of flexrom {r['total_seconds']/f['total_seconds']:.1f}x")
PY
