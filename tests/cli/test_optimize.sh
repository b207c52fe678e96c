#!/usr/bin/env bash
# camboost optimize: a tiny study (tens of evaluations at a 3 degree model
# step) improves the reference's duty-weighted efficiency under a ratio
# constraint; --json has the documented keys; -o writes best.ini, which
# `camboost point -d` loads and solves, the history with one row per
# evaluation, the constraints and the side-by-side comparison; the same
# seed writes the same history byte for byte; a constraint no design meets
# exits 1 saying "no feasible design"; bad study files exit 2 naming the
# file, the line and the key.
#
#   bash tests/cli/test_optimize.sh CAMBOOST_BINARY SOURCE_DIR
. "$(dirname "$0")/lib.sh"
cli_test_init optimize "$@"

check() { # NAME CONDITION...
    local name=$1
    shift
    if "$@"; then done_case 1; else note "$name"; done_case 0; fi
}

GRID=(--p1 100:300:3 --q1 10:30:3 --quiet --no-plots)

cat >"$TMP/study.ini" <<'EOF'
[optimize]
budget_global = 24
budget_local = 12
seed = 5
step_deg = 3
pareto = mass
pareto_points = 3

[free]
cam.stroke_mm = 6:10
cam.base_radius_mm = 32:48

[constraints]
ratio_tolerance = 0.05
EOF

run optimize -c "$TMP/study.ini" -o "$TMP/a" --json "${GRID[@]}"
check "optimize exits 0 (stderr: $err)" [ "$rc" -eq 0 ]
for k in objective reference_value best_value best_design duty_points constraints evaluations; do
    check "--json has key $k" grep -q "\"$k\":" "$TMP/out"
done
for k in p1_bar q1_lpm p3_bar temp_c weight; do
    check "duty points have $k" grep -q "\"$k\":" "$TMP/out"
done
for k in name value limit satisfied; do
    check "constraints have $k" grep -q "\"$k\":" "$TMP/out"
done
check "the default duty is at 50 degC" grep -q '"temp_c": 50' "$TMP/out"
check "best_design is the written INI" grep -q "\"best_design\": \"$TMP/a/best.ini\"" "$TMP/out"
ref=$(sed -n 's/^  "reference_value": \(.*\),$/\1/p' "$TMP/out")
best=$(sed -n 's/^  "best_value": \(.*\),$/\1/p' "$TMP/out")
check "best ($best) beats the reference ($ref)" awk -v a="$best" -v b="$ref" 'BEGIN { exit !(a > b) }'
check "the ratio constraint is satisfied" grep -q '"satisfied": true' "$TMP/out"
n=$(sed -n 's/^  "evaluations": \(.*\),$/\1/p' "$TMP/out")
check "history.csv has a row per evaluation ($n)" [ "$(($(wc -l <"$TMP/a/history.csv") - 1))" -eq "$n" ]
check "history.csv names the free keys" grep -q '^index,stage,combo,cam.stroke_mm,cam.base_radius_mm,' "$TMP/a/history.csv"
check "history.csv holds no NaN or inf" bash -c "! grep -qiE 'nan|inf' '$TMP/a/history.csv'"
check "pareto.csv has 3 points" [ "$(wc -l <"$TMP/a/pareto.csv")" -eq 4 ]
check "the side-by-side comparison lists the stroke" grep -q '^cam.stroke_mm,' "$TMP/a/compare/params.csv"
check "both designs' maps" test -s "$TMP/a/compare/a/map.csv" -a -s "$TMP/a/compare/b/map.csv"

run point -d "$TMP/a/best.ini" --p1 200 --q1 20
check "camboost point -d best.ini exits 0 (stderr: $err)" [ "$rc" -eq 0 ]
check "best.ini solves the rated point" grep -qE '^  status +ok' "$TMP/out"

# the same seed, the same history, byte for byte
run optimize -c "$TMP/study.ini" -o "$TMP/b" "${GRID[@]}"
check "second run exits 0" [ "$rc" -eq 0 ]
check "same seed: same history.csv" cmp -s "$TMP/a/history.csv" "$TMP/b/history.csv"
check "same seed: same best.ini" cmp -s "$TMP/a/best.ini" "$TMP/b/best.ini"
check "text output says best" grep -q '^  best ' "$TMP/out"

# no design can meet this
printf '[optimize]\nbudget_global = 8\nbudget_local = 4\nstep_deg = 3\n[free]\ncam.stroke_mm = 6:10\n[constraints]\nmax_mass_kg = 0.5\n' >"$TMP/none.ini"
run optimize -c "$TMP/none.ini" --quiet
check "an infeasible study exits 1 (rc $rc)" [ "$rc" -eq 1 ]
check "it says no feasible design and the constraint" grep -q 'no feasible design.*max_mass_kg' "$TMP/err"

# bad input
printf '[optimize]\nbudget_globl = 3\n[free]\ncam.stroke_mm = 6:10\n' >"$TMP/bad1.ini"
run optimize -c "$TMP/bad1.ini"
expect_usage_error unknown_key "$TMP/bad1.ini:2:" budget_globl budget_global
printf '[free]\ncam.stroke_mm = 6:900\n' >"$TMP/bad2.ini"
run optimize -c "$TMP/bad2.ini"
expect_usage_error bad_range "$TMP/bad2.ini:2:" cam.stroke_mm
run optimize
expect_usage_error no_study "-c STUDY.ini"
run optimize -c "$TMP/missing.ini"
expect_usage_error missing_study "$TMP/missing.ini"

cli_test_finish
