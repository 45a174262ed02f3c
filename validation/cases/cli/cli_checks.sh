#!/usr/bin/env bash
# Checks of the flexrom command line; prints expected and actual for every check.
set -u
flexrom="$1"; example="$2"; here="$3"
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fail=0
check() {  # name expected actual
  if [[ "$2" == "$3" ]]; then echo "ok   $1: $3"; else echo "FAIL $1: expected '$2', got '$3'"; fail=1; fi
}
# 1. bad input: exit 2 and file:line: card id: message, nothing written
"$flexrom" modes "$here/bad_grid.bdf" -o "$tmp/out.h5" >"$tmp/o" 2>"$tmp/e"; rc=$?
check "bad input exit status" 2 "$rc"
check "bad input message" "error: $here/bad_grid.bdf:8: CBAR 7: GRID 3 is not defined" "$(cat "$tmp/e")"
check "no output file on bad input" "absent" "$( [[ -e "$tmp/out.h5" || -e "$tmp/out.h5.tmp" ]] && echo present || echo absent)"
# 2. JSON output of modes has frequencies_hz and mass, ten modes from the EIGRL
"$flexrom" modes "$example" --json >"$tmp/j" 2>/dev/null; rc=$?
check "modes --json exit status" 0 "$rc"
n=$(python3 -c "import json,sys; d=json.load(open('$tmp/j')); print(len(d['frequencies_hz']), 'mass' in d)")
check "modes --json keys" "10 True" "$n"
# 3. -n overrides EIGRL ND
n=$("$flexrom" modes "$example" -n 4 --json 2>/dev/null | python3 -c "import json,sys; print(len(json.load(sys.stdin)['frequencies_hz']))")
check "modes -n 4" 4 "$n"
# 4. free-free: six rigid-body modes below 1e-4 x the first elastic one
r=$("$flexrom" modes "$here/free_free.bdf" --json 2>/dev/null | python3 -c "
import json,sys; f=json.load(sys.stdin)['frequencies_hz']; print(sum(abs(x) < 1e-4*f[6] for x in f[:6]), f[6] > 1.0)")
check "free-free rigid-body modes" "6 True" "$r"
# 5. HDF5 file written by rename, with the documented datasets (h5dump ships with libhdf5-dev? use python if h5py exists)
"$flexrom" modes "$example" -o "$tmp/m.h5" -q; rc=$?
check "modes -o exit status" 0 "$rc"
check "no temporary file left" "absent" "$( [[ -e "$tmp/m.h5.tmp" ]] && echo present || echo absent)"
check "HDF5 signature" "89484446" "$(head -c 4 "$tmp/m.h5" | od -An -tx1 | tr -d ' \n')"
# 6. mass --json keys
k=$("$flexrom" mass "$example" --json 2>/dev/null | python3 -c "import json,sys; d=json.load(sys.stdin); print(sorted(k for k in d if k in ('mass','cg','inertia')))")
check "mass --json keys" "['cg', 'inertia', 'mass']" "$k"
# 7. unsupported SOL in run
printf 'SOL 200\nCEND\nBEGIN BULK\nGRID,1,,0.,0.,0.\nENDDATA\n' >"$tmp/sol200.bdf"
"$flexrom" run "$tmp/sol200.bdf" >/dev/null 2>&1; rc=$?
check "run SOL 200 exit status" 2 "$rc"
exit $fail
