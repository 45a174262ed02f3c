#!/usr/bin/env bash
# flexrom reduce cb and flexrom modes on its output, end to end; prints expected and actual.
set -u
flexrom="$1"; data="$2"; vpy="$3"  # vpy: the project's .venv python (h5py, numpy)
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
check "unknown boundary grid: message" "error: --boundary: GRID 999 is not in $data/track_beam.bdf" "$(cat "$tmp/e")"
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
# 8. the plate halves of issue 14 (plate_decks.py: PS=126, SPC1 3 on the edges, ASET1 345 on the
#    shared line, 45 at its ends), reduced with every default and assembled with defaults
python3 "$(dirname "$0")/plate_decks.py" "$tmp"
"$flexrom" reduce cb "$tmp/left.bdf" -o "$tmp/pl.h5" --json >"$tmp/pl.json" 2>"$tmp/e"; rc=$?
check "plate half, every default: exit status" 0 "$rc"
check "plate half: default check grid loaded where it is free (T3 only: PS=126)" "[3] True" \
  "$(py "import json; s=json.load(open('$tmp/pl.json'))['validation']['static']; print(s['loaded_components'], s['default_grid'])")"
check "plate half: 25 boundary DOFs (7 x 345 + 2 x 45), 20 modes" "25 20" \
  "$(py "import json; d=json.load(open('$tmp/pl.json')); print(d['boundary_dofs'], d['modes'])")"
"$flexrom" reduce cb "$tmp/right.bdf" -o "$tmp/pr.h5" -q; rc=$?
check "other plate half, every default: exit status" 0 "$rc"
printf '[assembly]\ncomponents = ["pl.h5", "pr.h5"]\n' >"$tmp/plate.toml"
"$flexrom" modes "$tmp/plate.toml" -n 10 --json -o "$tmp/pa_modes.h5" >"$tmp/pa.json" 2>"$tmp/e"; rc=$?
check "plate assembly (both halves from SPOINT 900001): exit status" 0 "$rc"
check "plate assembly: modal coordinates renumbered, mapping in the JSON" "900001 901001 900001 True" \
  "$(py "
import json; c=json.load(open('$tmp/pa.json'))['components']
print(c[0]['spoints'][0], c[1]['spoints'][0], c[1]['original_spoints'][0], c[1]['renumbered'])")"
check "plate assembly: held boundary components held, not free (a-set = 40 modal + 25 line DOFs)" "65" \
  "$(py "import json; print(json.load(open('$tmp/pa.json'))['dofs'])")"
"$flexrom" modes "$tmp/plate.bdf" -n 10 --method dense --json >"$tmp/pw.json" 2>/dev/null
# Craig–Bampton is Rayleigh–Ritz: every assembled frequency is an upper bound of the whole
# plate's. Its error: for an exact mode (λ, φ) the truncated part e of each half's interior motion
# has fixed-interface amplitudes η_k = λ Φ_kᵀ g / (λ_k − λ) (g the inertia load of the constraint-
# mode motion), so R(φ − e) − λ = Σ_{k>n} (λ_k − λ) η_k² ≤ λ² / (λ_c − λ) · gᵀ M_ii⁻¹ g: relative
# error ≤ λ / (λ_c − λ) with the kept modes' kinetic energy share (≤ 1) as the factor. λ_c is the
# lowest dropped fixed-interface eigenvalue, bounded below by the highest kept one (λ_20).
check "plate assembly vs the whole plate: ten upper bounds within lambda/(lambda_20 - lambda)" "True True" \
  "$(py "
import json; a=json.load(open('$tmp/pa.json'))['frequencies_hz']; w=json.load(open('$tmp/pw.json'))['frequencies_hz']
f20=json.load(open('$tmp/pl.json'))['fixed_interface_hz'][-1]
err=[x/y-1 for x, y in zip(a, w)]
print(all(e >= -1e-9 for e in err), all(e <= (y/f20)**2 / (1 - (y/f20)**2) for e, y in zip(err, w)))")"
py "
import json; a=json.load(open('$tmp/pa.json'))['frequencies_hz']; w=json.load(open('$tmp/pw.json'))['frequencies_hz']
print('     whole plate [Hz]  assembled [Hz]  error')
for k, (x, y) in enumerate(zip(a, w)): print('  %2d %14.6f %14.6f  %9.2e' % (k + 1, y, x, x / y - 1))"
check "plate assembly HDF5: /assembly maps the 40 SPOINTs to their components, /dofs has them" \
  "40 [1 2] 901001 900001 pr.h5 True" \
  "$("$vpy" -c "
import h5py, numpy as np; f=h5py.File('$tmp/pa_modes.h5', 'r'); a=f['/assembly']
sp=a['spoint_id'][:]; comp=a['spoint_component'][:]; orig=a['spoint_original'][:]
ids=f['/dofs/node_id'][:]; cm=f['/dofs/component'][:]
name=a.attrs['component_2']; name=name.decode() if isinstance(name, bytes) else name
print(len(sp), np.unique(comp), sp[comp == 2][0], orig[comp == 2][0], name.split('/')[-1],
      all(((ids == s) & (cm == 0)).any() for s in sp))" 2>&1)"
# every fixed-interface mode kept: exact for every finite eigenvalue (tests/rom/component_assembly_test.cpp:
# the massless rotations take no part), so the whole plate's modes to round-off
"$flexrom" reduce cb "$tmp/left.bdf" -n 100000 --no-check -o "$tmp/plx.h5" -q &&
  "$flexrom" reduce cb "$tmp/right.bdf" -n 100000 --no-check -o "$tmp/prx.h5" -q
printf '[assembly]\ncomponents = ["plx.h5", "prx.h5"]\n' >"$tmp/platex.toml"
"$flexrom" modes "$tmp/platex.toml" -n 10 --method dense --json >"$tmp/pax.json" 2>"$tmp/e"
check "plate assembly, every mode kept: ten frequencies of the whole plate to 1e-8" "10 True" \
  "$(py "
import json; a=json.load(open('$tmp/pax.json'))['frequencies_hz']; w=json.load(open('$tmp/pw.json'))['frequencies_hz']
print(len(a), all(abs(x/y-1) < 1e-8 for x, y in zip(a, w)))")"
# θy of the line boundary in one half, interior in the other: exit 2 naming both
mkdir -p "$tmp/c" && python3 "$(dirname "$0")/plate_decks.py" "$tmp/c" 34
"$flexrom" reduce cb "$tmp/c/right.bdf" -o "$tmp/pr34.h5" -q --no-check
printf '[assembly]\ncomponents = ["pl.h5", "pr34.h5"]\n' >"$tmp/conflict.toml"
"$flexrom" modes "$tmp/conflict.toml" >/dev/null 2>"$tmp/e"; rc=$?
check "boundary in one half, interior in the other: exit status" 2 "$rc"
check "boundary in one half, interior in the other: message names both and the DOF" "yes" \
  "$(grep -qE "^error: GRID [0-9]+ component 5 is a boundary DOF of $tmp/pl.h5 but condensed \(an interior DOF\) in $tmp/pr34.h5" "$tmp/e" && echo yes || echo no)"
# a check grid the user names where a force does nothing: exit 2, the message names the option
"$flexrom" reduce cb "$tmp/left.bdf" --check-grid 1 -o "$tmp/bad.h5" >/dev/null 2>"$tmp/e"; rc=$?
check "--check-grid at a held grid: exit status" 2 "$rc"
check "--check-grid at a held grid: message" "yes" \
  "$(grep -q '^error: --check-grid 1: a force at GRID 1 does nothing (T1 held by GRID 1 PS=126' "$tmp/e" && echo yes || echo no)"
printf '[reduce]\nmodel = "left.bdf"\ncheck_grid = 1\n' >"$tmp/held.toml"
"$flexrom" reduce cb "$tmp/held.toml" >/dev/null 2>"$tmp/e"; rc=$?
check "check_grid at a held grid in a case file: the message names the key" "2 yes" \
  "$rc $(grep -q "^error: $tmp/held.toml:3: \[reduce\] check_grid 1: a force at GRID 1 does nothing" "$tmp/e" && echo yes || echo no)"
# 9. what a plain Nastran deck brings: ASET1 123456 on an RBE2 spider's independent grid (its 126
#    have no stiffness: AUTOSPC), ASET1 on a PS-held or RBE2-dependent DOF, the deck's EIGRL and
#    QSET1 as the defaults for the modes and their SPOINTs, a missing component of an assembly
{ grep -v '^ASET1,345' "$tmp/left.bdf" | grep -v '^ENDDATA'
  printf 'GRID,999,,0.4,0.2,0.\nRBE2,5000,999,345,26,43,60,77,94\n,111,128\nASET1,123456,999\nENDDATA\n'; } >"$tmp/spider.bdf"
"$flexrom" reduce cb "$tmp/spider.bdf" -o "$tmp/spider.h5" --json >"$tmp/sp.json" 2>"$tmp/e"; rc=$?
check "RBE2 spider on the boundary: exit status, boundary DOFs (999/345 + 2 x 45)" "0 7" \
  "$rc $(py "import json; print(json.load(open('$tmp/sp.json'))['boundary_dofs'])")"
check "RBE2 spider: the note names the card and the DOFs AUTOSPC removed" "yes" \
  "$(grep -q "^note: $tmp/spider.bdf: $tmp/spider.bdf:[0-9]*: ASET1 names GRID 999 126, which AUTOSPC removed" "$tmp/e" && echo yes || echo no)"
sed 's/^ASET1,123456,999/ASET1,3,26/' "$tmp/spider.bdf" >"$tmp/dep.bdf"
"$flexrom" reduce cb "$tmp/dep.bdf" -q >/dev/null 2>"$tmp/e"; rc=$?
check "ASET1 on an RBE2 dependent: exit 2, names both cards" "2 yes" \
  "$rc $(grep -qE "^error: $tmp/dep.bdf:[0-9]+: ASET1: GRID 26 component 3 cannot be a boundary DOF: it is dependent on RBE2 5000 \($tmp/dep.bdf:[0-9]+\)" "$tmp/e" && echo yes || echo no)"
sed 's/^ASET1,345,/ASET1,1345,/' "$tmp/left.bdf" >"$tmp/ps.bdf"
"$flexrom" reduce cb "$tmp/ps.bdf" -q >/dev/null 2>"$tmp/e"; rc=$?
check "ASET1 on a PS-held component: exit 2, names the ASET1 and the GRID" "2 yes" \
  "$rc $(grep -qE "^error: $tmp/ps.bdf:[0-9]+: ASET1: GRID 26 component 1 cannot be a boundary DOF: it is held by GRID 26 PS=126" "$tmp/e" && echo yes || echo no)"
sed 's/^SPC = 1/SPC = 1\nMETHOD = 7/; s/^ENDDATA/EIGRL,7,,,8\nSPOINT,700001,THRU,700010\nQSET1,0,700001,THRU,700010\nENDDATA/' \
  "$tmp/left.bdf" >"$tmp/qset.bdf"
"$flexrom" reduce cb "$tmp/qset.bdf" --no-check -o "$tmp/qset.h5" --json >"$tmp/q.json" 2>/dev/null; rc=$?
check "EIGRL ND and QSET1 of the deck: 8 modes, SPOINTs from 700001" "0 8 700001" \
  "$rc $(py "import json; print(json.load(open('$tmp/q.json'))['modes'])") $("$vpy" -c "
import h5py; f=h5py.File('$tmp/qset.h5', 'r'); print(f['/reduced/id'][f['/reduced/kind'][:] == 1][0])")"
printf '[assembly]\ncomponents = ["pl.h5", "absent.h5"]\n' >"$tmp/missing.toml"
"$flexrom" modes "$tmp/missing.toml" >/dev/null 2>"$tmp/e"; rc=$?
check "assembly with a missing component file: exit 2, one line naming it" "2 error: $tmp/missing.toml:2: [assembly] components: $tmp/absent.h5: no such file" \
  "$rc $(cat "$tmp/e")"
exit $fail
