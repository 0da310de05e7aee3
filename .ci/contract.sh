#!/usr/bin/env bash
# Vendored from ../shared/checks/contract.sh (2026-12-15) so that a clone alone can check
# the CLI contract; .ci/run prefers the shared copy when it is there.
# Checks the shape of trigrasp's command-line contract (the issues define it): commands,
# CSV columns, JSON keys, exit codes. It checks interfaces only, not correctness.
# Usage, from the project root:  ../shared/checks/contract.sh [path/to/trigrasp]
set -u
BIN=${1:-target/release/trigrasp}
if [ $# -eq 0 ]; then cargo build --release --quiet || { echo "FAIL build"; exit 1; }; fi
[ -x "$BIN" ] || { echo "FAIL no binary at $BIN"; exit 1; }
T=$(mktemp -d); trap 'rm -rf "$T"' EXIT
pass=0; fail=0; absent=0
ok()   { echo "PASS $1"; pass=$((pass+1)); }
bad()  { echo "FAIL $1"; fail=$((fail+1)); }
none() { echo "---- $1 (command not there yet)"; absent=$((absent+1)); }
has()  { "$BIN" "$1" --help >/dev/null 2>&1; }
cols() { python3 -c "import csv,sys; h=next(csv.reader(open(sys.argv[1]))); m=[c for c in sys.argv[2:] if c not in h]; sys.exit(1 if m else 0)" "$@"; }
keys() { python3 -c "
import json,sys
d=json.loads(open(sys.argv[1]).read())
for k in sys.argv[2:]:
    x=d
    for p in k.split('.'):
        if not isinstance(x,dict) or p not in x: sys.exit(1)
        x=x[p]" "$@"; }
h=2.598076211353316
printf 'id,x1,y1,nx1,ny1,x2,y2,nx2,ny2,x3,y3,nx3,ny3,half_angle_deg\na,1.5,0,0,1,4.5,0,0,1,3,%s,0,-1,10\nb,1,0,0,1,2,0,0,1,3,0,0,1,10\n' $h >"$T/in.csv"
if has analyze; then
  "$BIN" analyze --input "$T/in.csv" --output "$T/out.csv" && cols "$T/out.csv" id paper wrench && ok "analyze: id,paper,wrench columns" || bad "analyze: id,paper,wrench columns"
  grep -q '^a,force_closure,force_closure' "$T/out.csv" && grep -q '^b,none,none' "$T/out.csv" && ok "analyze: verdict words" || bad "analyze: verdict words (a: force_closure, b: none)"
  "$BIN" analyze <"$T/in.csv" >"$T/out2.csv" && cmp -s "$T/out.csv" "$T/out2.csv" && ok "analyze: stdin/stdout" || bad "analyze: stdin/stdout give the same output"
  printf 'id,x1\n' >"$T/bad.csv"; "$BIN" analyze --input "$T/bad.csv" --output "$T/bad-out.csv" 2>/dev/null; rc=$?
  [ $rc -eq 2 ] && [ ! -e "$T/bad-out.csv" ] && ok "analyze: bad input exit 2, no output" || bad "analyze: bad input exit 2, no output (got $rc)"
  if cols "$T/out.csv" measure_deg epsilon epsilon_linf critical_half_angle_deg; then ok "analyze: measure columns"; else echo "---- analyze: measure columns (measures issue)"; fi
else none analyze; fi
if has sample; then
  "$BIN" sample scenarios/paper-trapezoid.toml --grasps 1000 --seed 1 --json >"$T/s.json" && keys "$T/s.json" grasps force_closure fc_fraction wrench_fc_fraction disagreements && ok "sample: JSON keys" || bad "sample: JSON keys"
  "$BIN" sample scenarios/paper-trapezoid.toml --grasps 1000 --seed 1 --output "$T/s1.csv" >/dev/null && "$BIN" sample scenarios/paper-trapezoid.toml --grasps 1000 --seed 1 --output "$T/s2.csv" >/dev/null && cmp -s "$T/s1.csv" "$T/s2.csv" && ok "sample: same seed, same bytes" || bad "sample: same seed, same bytes"
  cols "$T/s1.csv" id x1 y1 nx1 ny1 x2 y2 nx2 ny2 x3 y3 nx3 ny3 half_angle_deg && ok "sample: analyze input columns" || bad "sample: analyze input columns"
else none sample; fi
if has check; then "$BIN" check scenarios/paper-fig8a.toml >/dev/null && ok "check: runs on scenarios/paper-fig8a.toml" || bad "check: runs on scenarios/paper-fig8a.toml"; else none check; fi
if has validate; then
  "$BIN" validate scenarios/paper-trapezoid.toml --grasps 8 --wrenches 2 --seed 1 --output "$T/v" --json >"$T/v.json" &&
  keys "$T/v.json" grasps wrenches_per_grasp methods.paper.per_grasp.fc_held methods.wrench.per_grasp.nonfc_slipped per_wrench.resistible_held per_wrench.unresistible_slipped &&
  [ -f "$T/v/grasps.csv" ] && [ -f "$T/v/trials.csv" ] && ok "validate: JSON keys and CSVs" || bad "validate: JSON keys and CSVs"
else none validate; fi
if has sweep; then
  "$BIN" sweep scenarios/paper-trapezoid.toml --half-angles 5:15:5 --grasps 500 --output "$T/sw" >/dev/null && cols "$T/sw/sweep.csv" half_angle_deg grasps fc_fraction_paper fc_fraction_wrench disagreements && [ -f "$T/sw/fc_fraction.svg" ] && [ -f "$T/sw/critical.csv" ] && ok "sweep: sweep.csv, critical.csv, fc_fraction.svg" || bad "sweep: sweep.csv, critical.csv, fc_fraction.svg"
else none sweep; fi
if has render; then "$BIN" render scenarios/paper-fig8a.toml --output "$T/g.svg" >/dev/null && grep -q '<svg' "$T/g.svg" && ok "render: SVG" || bad "render: SVG"; else none render; fi
if has bench; then "$BIN" bench --grasps 20000 --json >"$T/b.json" && keys "$T/b.json" grasps ns_per_grasp.paper ns_per_grasp.wrench ns_per_grasp.lp && ok "bench: JSON keys" || bad "bench: JSON keys"; else none bench; fi
if has merge; then ok "merge: present (see the scale-out issue for its checks)"; else none merge; fi
echo "contract: $pass passed, $fail failed, $absent skipped"
[ $fail -eq 0 ]
