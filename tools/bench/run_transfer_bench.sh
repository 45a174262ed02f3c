#!/usr/bin/env bash
# Load-transfer benchmark: 67,818 cells x 1446 steps onto 64 nodes (the paper's size, on the
# SYNTHETIC flap panel mesh), flexrom's transfer matrix against the machine's dgemm and the naive
# per-cell, per-step solve, in one run; prints one table (tools/bench/README.md).
#
#   tools/bench/run_transfer_bench.sh            # ~10 s on the 2-core machine
#
# Environment:
#   FLEXROM_BUILD             build folder (default: build)
#   FLEXROM_BENCH_DIR         where the table is saved (default /tmp/flexrom-bench)
#   FLEXROM_BENCH_NAIVE_STEPS steps timed for the naive solve, then extrapolated (default 3)
#   FLEXROM_BENCH_BLOCK       steps per block of the product (default 128)
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../.." && pwd)"
build="${FLEXROM_BUILD:-build}"
[[ "$build" = /* ]] || build="$root/$build"
bin="$build/tools/bench/flexrom_bench_transfer"
work="${FLEXROM_BENCH_DIR:-/tmp/flexrom-bench}"
[[ -x "$bin" ]] || { echo "run_transfer_bench: $bin missing; build the flexrom_bench_transfer target" >&2; exit 1; }
mkdir -p "$work"
echo "machine: $(nproc) cores, load average $(cut -d' ' -f1-3 /proc/loadavg) (wall-clock times; other work inflates them)"
"$bin" --steps 1446 --block "${FLEXROM_BENCH_BLOCK:-128}" --naive-steps "${FLEXROM_BENCH_NAIVE_STEPS:-3}" \
  | tee "$work/transfer_table.md"
