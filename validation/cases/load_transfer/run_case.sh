#!/usr/bin/env bash
# Load transfer through the CLI; prints expected and actual for every check.
#   run_case.sh FLEXROM CASE_DIR VENV_PYTHON
set -u
flexrom="$1"; here="$2"; vpy="$3"
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fail=0
check() {  # name expected actual
  if [[ "$2" == "$3" ]]; then echo "ok   $1: $3"; else echo "FAIL $1: expected '$2', got '$3'"; fail=1; fi
}
contains() {  # name needle file
  if grep -qF -- "$2" "$3"; then echo "ok   $1: '$2'"; else echo "FAIL $1: no '$2' in: $(cat "$3")"; fail=1; fi
}
cp "$here/case.toml" "$tmp/case.toml"

# 1. synthetic flap loads and nodes from the case's [synthetic] table
"$flexrom" transfer --synthesize "$tmp/case.toml" >"$tmp/o" 2>"$tmp/e"; rc=$?
check "synthesize exit status" 0 "$rc"
contains "synthesize says SYNTHETIC" "SYNTHETIC" "$tmp/o"
check "nodes written" "65" "$(wc -l <"$tmp/nodes.csv" | tr -d ' ')"

# 2. the case: JSON conservation figures
"$flexrom" transfer "$tmp/case.toml" -o "$tmp/loads.h5" --json >"$tmp/j" 2>"$tmp/e"; rc=$?
check "transfer exit status" 0 "$rc"
check "no temporary file left" "absent" "$([[ -e "$tmp/loads.h5.tmp" ]] && echo present || echo absent)"
r=$(python3 -c "
import json; d=json.load(open('$tmp/j'))
print(d['steps'], d['nodes'], d['synthetic'], d['max_force_error'] < 1e-12, d['max_moment_error'] < 1e-12)")
check "transfer --json: steps nodes synthetic conserved" "300 64 True True True" "$r"

# 3. independent re-check from the files (needs h5py/numpy from the project's venv)
if [[ -x "$vpy" ]] && "$vpy" -c "import h5py, numpy" 2>/dev/null; then
  "$vpy" "$here/check_loads.py" "$tmp/surface.h5" "$tmp/loads.h5" 1e-12 >"$tmp/c" 2>&1; rc=$?
  cat "$tmp/c"
  check "independent conservation and CL/CD check" 0 "$rc"
else
  echo "skip independent HDF5 check: $vpy with h5py and numpy not found"
fi

# 4. one-step CSV form: random cloud, checked with math.fsum
python3 - "$tmp" <<'PY'
import random, sys
random.seed(5); d = sys.argv[1]
with open(f"{d}/nodes.csv", "w") as f:
    f.write("id,x,y,z\n")
    for i in range(20):
        f.write(f"{101 + i},{random.uniform(0, 2)},{random.uniform(0, 4)},{random.uniform(-0.2, 0.2)}\n")
with open(f"{d}/cells.csv", "w") as f:
    f.write("x,y,z,nx,ny,nz,area,pressure\n")
    for i in range(500):
        n = [random.gauss(0, 1) for _ in range(3)]; s = sum(x * x for x in n) ** 0.5
        f.write(",".join(repr(v) for v in [random.uniform(-0.5, 2.5), random.uniform(-0.5, 4.5), random.uniform(-0.3, 0.3),
                n[0] / s, n[1] / s, n[2] / s, random.uniform(1e-3, 1e-2), random.uniform(-3000, 5000)]) + "\n")
with open(f"{d}/line.csv", "w") as f:
    f.write("id,x,y,z\n1,0,0,0\n2,0,1,0\n3,0,2,0\n4,0,3,0\n")
with open(f"{d}/bad_cells.csv", "w") as f:
    f.write("x,y,z,nx,ny,nz,area,pressure\n0,0,0,0,0,1,0.1,10\n0,0,0,0,0,1,0.1\n")
PY
"$flexrom" transfer --nodes "$tmp/nodes.csv" --cells "$tmp/cells.csv" -o "$tmp/forces.csv" >"$tmp/o" 2>"$tmp/e"; rc=$?
check "one-step exit status" 0 "$rc"
check "one-step header" "id,fx,fy,fz" "$(head -1 "$tmp/forces.csv")"
python3 "$here/check_forces.py" "$tmp/nodes.csv" "$tmp/cells.csv" "$tmp/forces.csv" 1e-12; rc=$?
check "one-step conservation (math.fsum)" 0 "$rc"

# 5. collinear nodes: exit 2, names the component, writes nothing
"$flexrom" transfer --nodes "$tmp/line.csv" --cells "$tmp/cells.csv" -o "$tmp/f2.csv" >"$tmp/o" 2>"$tmp/e"; rc=$?
check "collinear exit status" 2 "$rc"
contains "collinear message names the component" "x component" "$tmp/e"
contains "collinear message says why" "collinear" "$tmp/e"
check "no output on bad geometry" "absent" "$([[ -e "$tmp/f2.csv" || -e "$tmp/f2.csv.tmp" ]] && echo present || echo absent)"

# 6. malformed cells: exit 2 with file:line
"$flexrom" transfer --nodes "$tmp/nodes.csv" --cells "$tmp/bad_cells.csv" -o "$tmp/f3.csv" >"$tmp/o" 2>"$tmp/e"; rc=$?
check "malformed CSV exit status" 2 "$rc"
contains "malformed CSV message" "bad_cells.csv:3: 7 fields" "$tmp/e"

# 7. Fluent step files (written here) through a case with format = "fluent"; spanwise dropped
mkdir -p "$tmp/fluent"
python3 - "$tmp" <<'PY'
import random, sys
random.seed(9); d = sys.argv[1]
cells = []
for i in range(300):
    n = [random.gauss(0, 1) for _ in range(3)]; s = sum(x * x for x in n) ** 0.5
    cells.append(([random.uniform(-0.5, 2.5), random.uniform(-0.5, 4.5), random.uniform(-0.3, 0.3)],
                  [x / s * random.uniform(1e-3, 1e-2) for x in n]))
for k in range(1, 12):  # step-1 .. step-11: natural order matters
    with open(f"{d}/fluent/flap-{k}.out", "w") as f:
        f.write("cellnumber,    x-coordinate,    y-coordinate,    z-coordinate,        pressure,"
                "     x-face-area,     y-face-area,     z-face-area\n")
        for i, (x, a) in enumerate(cells):
            p = 1000 * k + random.uniform(-500, 500)
            f.write(f"{i + 1:10d}, {x[0]: .9E}, {x[1]: .9E}, {x[2]: .9E}, {p: .9E}, {a[0]: .9E}, {a[1]: .9E}, {a[2]: .9E}\n")
PY
cat >"$tmp/fluent.toml" <<TOML
[structure]
nodes = "nodes.csv"
[surface]
format = "fluent"
files = "fluent/flap-*.out"
time_step = 6.67e-4
[transfer]
components = ["x", "z"]
TOML
"$flexrom" transfer "$tmp/fluent.toml" -o "$tmp/fl.h5" --json >"$tmp/j" 2>"$tmp/e"; rc=$?
check "fluent case exit status" 0 "$rc"
r=$(python3 -c "
import json; d=json.load(open('$tmp/j'))
print(d['steps'], d['components'], d['max_force_error'] < 1e-12, d['max_moment_error'] < 1e-12, d['max_dropped_force'][1] > 0)")
check "fluent case: steps components conserved dropped-y" "11 xz True True True" "$r"

# 8. a typo in the case file: exit 2 with its line
printf '[transfer]\nmethod = "spring_beam"\nkk = 1.0\n' >"$tmp/typo.toml"
"$flexrom" transfer "$tmp/typo.toml" -o "$tmp/t.h5" >"$tmp/o" 2>"$tmp/e"; rc=$?
check "unknown key exit status" 2 "$rc"
contains "unknown key message" "typo.toml:3: [transfer]: unknown key 'kk'" "$tmp/e"

# 9. structural nodes from a Nastran deck (GRIDs in the basic system), a subset by id
python3 - "$tmp" <<'PY'
import random, sys
random.seed(3); d = sys.argv[1]
with open(f"{d}/flap.bdf", "w") as f:
    f.write("BEGIN BULK\n")
    for i in range(1, 13):
        f.write(f"GRID,{i},,{random.uniform(0, 2):.6f},{random.uniform(0, 4):.6f},{random.uniform(-0.2, 0.2):.6f}\n")
    f.write("ENDDATA\n")
PY
cat >"$tmp/deck.toml" <<TOML
[structure]
deck = "flap.bdf"
grids = [1, 2, 3, 5, 8, 9, 10, 12]
[surface]
format = "fluent"
files = "fluent/flap-*.out"
time_step = 6.67e-4
TOML
"$flexrom" transfer "$tmp/deck.toml" -o "$tmp/deck.h5" --json >"$tmp/j" 2>"$tmp/e"; rc=$?
check "deck nodes exit status" 0 "$rc"
r=$(python3 -c "
import json; d=json.load(open('$tmp/j'))
print(d['nodes'], d['max_force_error'] < 1e-12, d['max_moment_error'] < 1e-12)")
check "deck nodes: count conserved" "8 True True" "$r"
sed -i 's/grids = \[1, 2/grids = [1, 99, 2/' "$tmp/deck.toml"
"$flexrom" transfer "$tmp/deck.toml" -o "$tmp/deck2.h5" >"$tmp/o" 2>"$tmp/e"; rc=$?
check "missing GRID exit status" 2 "$rc"
contains "missing GRID message" "GRID 99 is not in" "$tmp/e"

# 10. the comparison methods through the case file: RBF conserves force and moment (nodes span 3-D),
#     nearest node conserves the force only
for m in rbf nearest; do
  sed -e "s/^components = .*/method = \"$m\"/" "$tmp/fluent.toml" >"$tmp/$m.toml"
  "$flexrom" transfer "$tmp/$m.toml" -o "$tmp/$m.h5" --json >"$tmp/j" 2>"$tmp/e"; rc=$?
  check "$m exit status" 0 "$rc"
  r=$(python3 -c "
import json; d=json.load(open('$tmp/j'))
print(d['method'], d['max_force_error'] < 1e-12, d['max_moment_error'] < 1e-9)")
  if [[ $m == rbf ]]; then want="rbf True True"; else want="nearest True False"; fi
  check "$m: force conserved, moment conserved" "$want" "$r"
done

exit $fail
