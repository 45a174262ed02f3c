#!/usr/bin/env bash
# flexrom reduce cb and flexrom modes on its output, end to end; prints expected and actual.
set -u
flexrom="$1"; data="$2"
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fail=0
check() {  # name expected actual
  if [[ "$2" == "$3" ]]; then echo "ok   $1: $3"; else echo "FAIL $1: expected '$2', got '$3'"; fail=1; fi
}
py() { python3 -c "$1"; }
# 1. the track beam, boundary from its ASET1, held at the forward attachment for the static check
"$flexrom" reduce cb "$data/track_beam.bdf" -n 10 --resvec 31 --check-grid 31 --hold 1 -o "$tmp/tb.h5" \
  --dmig "$tmp/tb.pch" --json >"$tmp/r.json" 2>"$tmp/e"; rc=$?
check "reduce cb exit status" 0 "$rc"
check "reduce cb sizes (boundary, modes, residual vectors, reduced)" "24 10 6 40" \
  "$(py "import json; d=json.load(open('$tmp/r.json')); print(d['boundary_dofs'], d['modes'], d['residual_vectors'], d['reduced_size'])")"
check "static check: |dd%| < 0.01 with residual vectors, > 0.01 without" "True True" \
  "$(py "import json; s=json.load(open('$tmp/r.json'))['validation']['static']; print(abs(s['delta_d_percent']) < 0.01, abs(s['delta_d_percent_without_resvec']) > 0.01)")"
check "first ten modes: six rigid, elastic ones within 1 % of the full model" "6 True" \
  "$(py "import json; m=json.load(open('$tmp/r.json'))['validation']['modes']; print(sum(x['rigid'] for x in m), all(x['rigid'] or abs(x['error_percent']) < 1 for x in m))")"
check "reduced model and DMIG written, no temporary files" "yes yes no" \
  "$([[ -s $tmp/tb.h5 ]] && echo yes || echo no) $([[ -s $tmp/tb.pch ]] && echo yes || echo no) $(ls "$tmp" | grep -q '\.tmp$' && echo yes || echo no)"
check "DMIG cards: SPOINTs and both matrices" "16 1 1" \
  "$(grep -c '^SPOINT' "$tmp/tb.pch") $(grep -c '^DMIG    KAAX' "$tmp/tb.pch") $(grep -c '^DMIG    MAAX' "$tmp/tb.pch")"
# 2. flexrom modes on the reduced model: the same frequencies as the reduction's orthogonalized basis
"$flexrom" modes "$tmp/tb.h5" -n 12 --json >"$tmp/m.json" 2>"$tmp/e"; rc=$?
check "modes REDUCED.h5 exit status" 0 "$rc"
check "modes REDUCED.h5 = orthogonalized frequencies (12 modes, elastic to 1e-7)" "12 True" \
  "$(py "
import json; m=json.load(open('$tmp/m.json'))['frequencies_hz']; o=json.load(open('$tmp/r.json'))['orthogonal_hz']
print(len(m), all(abs(a-b) <= 1e-7*abs(b) for a, b in zip(m[6:12], o[6:12])))")"
check "modes REDUCED.h5 JSON keys" "True" \
  "$(py "import json; d=json.load(open('$tmp/m.json')); print(all(k in d for k in ('frequencies_hz','mass','dofs','max_residual','method')))")"
check "modes REDUCED.h5 total mass = the deck's" "True" \
  "$(a=$("$flexrom" mass "$data/track_beam.bdf" --json | py "import json,sys; print(json.load(sys.stdin)['mass'])"); py "import json; print(abs(json.load(open('$tmp/m.json'))['mass'] - $a) < 1e-9 * $a)")"
# 3. bad input: exit 2, the message names the grid, nothing written
"$flexrom" reduce cb "$data/track_beam.bdf" --boundary 1,999 -o "$tmp/bad.h5" >/dev/null 2>"$tmp/e"; rc=$?
check "unknown boundary grid: exit status" 2 "$rc"
check "unknown boundary grid: message" "error: GRID 999 is not in the model" "$(cat "$tmp/e")"
check "unknown boundary grid: no output" "absent" "$([[ -e $tmp/bad.h5 || -e $tmp/bad.h5.tmp ]] && echo present || echo absent)"
# 4. a boundary that does not hold the free-free beam: numerical failure, exit 3, names a DOF
"$flexrom" reduce cb "$data/track_beam.bdf" --boundary 1/123 -o "$tmp/mech.h5" >/dev/null 2>"$tmp/e"; rc=$?
check "boundary that does not hold the body: exit status" 3 "$rc"
check "boundary that does not hold the body: message" "yes" "$(grep -q 'singular.*GRID' "$tmp/e" && echo yes || echo no)"
check "boundary that does not hold the body: no output" "absent" "$([[ -e $tmp/mech.h5 ]] && echo present || echo absent)"
# 5. a file that is not a reduced model is read as a deck (and fails as one)
printf 'not hdf5\n' >"$tmp/x.h5"
"$flexrom" modes "$tmp/x.h5" >/dev/null 2>&1; rc=$?
check "modes on a non-model file: exit status" 2 "$rc"
# 6. a case file gives the same reduction; a misspelt key is an error with its line
"$flexrom" reduce cb "$data/track_beam_cb.toml" -o "$tmp/case.h5" --json >"$tmp/c.json" 2>"$tmp/e"; rc=$?
check "case file: exit status" 0 "$rc"
check "case file: same static check as the options" "True" \
  "$(py "import json; a=json.load(open('$tmp/c.json'))['validation']['static']; b=json.load(open('$tmp/r.json'))['validation']['static']; print(a == b)")"
{ cat "$data/track_beam_cb.toml"; echo "mode = 12"; } >"$tmp/typo.toml"
"$flexrom" reduce cb "$tmp/typo.toml" >/dev/null 2>"$tmp/e"; rc=$?
check "case file typo: exit status" 2 "$rc"
check "case file typo: message" "error: $tmp/typo.toml:9: [reduce]: unknown key 'mode'" "$(cat "$tmp/e")"
# 7. an assembly case: a free-free beam split at grid 21 into two reduced halves (15 modes each),
#    solved as one model; its first ten elastic frequencies against the whole beam's
py "
def deck(first, last, path):
    s = 'SOL 103\\nCEND\\nBEGIN BULK\\nPARAM,COUPMASS,1\\nMAT1,1,7.0E10,,0.33,2700.\\nPBEAM,1,1,1.2E-3,8.0E-7,3.0E-7,0.,5.0E-7\\n'
    for i in range(first, last + 1):
        s += 'GRID,%d,,%.4f,%.4f,0.\\n' % (i, 0.05 * (i - 1), 0.001 * (i - 1))
    for e in range(first, last):
        s += 'CBEAM,%d,1,%d,%d,0.,1.,1.\\n' % (e, e, e + 1)
    open(path, 'w').write(s + 'ENDDATA\\n')
deck(1, 41, '$tmp/whole.bdf'); deck(1, 21, '$tmp/left.bdf'); deck(21, 41, '$tmp/right.bdf')"
"$flexrom" reduce cb "$tmp/left.bdf" --boundary 21 -n 15 --no-check -o "$tmp/left.h5" -q &&
  "$flexrom" reduce cb "$tmp/right.bdf" --boundary 21 -n 15 --first-spoint 910001 --no-check -o "$tmp/right.h5" -q
check "halves reduced" 0 "$?"
printf '[assembly]\ncomponents = ["left.h5", "right.h5"]\n' >"$tmp/assembly.toml"
"$flexrom" modes "$tmp/assembly.toml" -n 16 --json >"$tmp/a.json" 2>"$tmp/e"; rc=$?
check "modes ASSEMBLY.toml exit status" 0 "$rc"
"$flexrom" modes "$tmp/whole.bdf" -n 16 --method dense --json >"$tmp/w.json" 2>/dev/null
check "assembly: 36 DOFs, first ten elastic frequencies within 0.5 % of the whole beam" "36 True" \
  "$(py "
import json; a=json.load(open('$tmp/a.json')); w=json.load(open('$tmp/w.json'))['frequencies_hz']
fa=a['frequencies_hz']; print(a['dofs'], all(abs(x-y) < 5e-3*y for x, y in zip(fa[6:16], w[6:16])))")"
exit $fail
