#!/usr/bin/env bash
# camboost calibrate (least squares on the eq. 15 errors of p2 and Q2): on a
# few points of the example bench file the fit runs, reports `fitted` with
# value and std_error in --json, writes its tables,
# the calibrated design and the before/after comparisons; `compare -d` on
# calibrated.ini gives the "after" table 1 again (the INI holds the fitted
# design); bad input (unknown key with a suggestion, a key that is not a
# number, a key twice, too few bench points, no --fit, a bad --loo) fails
# with exit 2, one line, and writes nothing. A friction scale planted in a
# bench made by `camboost point` comes back.
#
# Small on purpose (6 bench points, one or two keys, linear leave-one-out,
# no pictures): the script also runs under valgrind.
#
#   bash tests/cli/test_calibrate.sh CAMBOOST_BINARY SOURCE_DIR
#
# Uses only bash, grep, head and awk.
set -u

. "$(dirname "$0")/lib.sh"
cli_test_init calibrate "$@"
head -8 "$SRC/examples/bench_example.csv" >"$TMP/bench.csv"   # comment, header, 6 points
SCALE=friction.roller_bushing_scale
ALPHA=seals.head_ring_alpha_lpm_per_bar

# json_num FILE KEY: the first number of "KEY": in a JSON file
json_num() { awk -v k="\"$2\":" '$1 == k { v = $2; sub(/,$/, "", v); print v; exit }' "$1"; }

# ---- help ---------------------------------------------------------------
run calibrate --help
ok=1
[ "$rc" -eq 0 ] || { note "help: exit $rc"; ok=0; }
grep -qF "usage: camboost calibrate --measured FILE.csv --fit SECTION.KEY" "$TMP/out" || { note "help: no usage line"; ok=0; }
done_case $ok

# ---- a fit: JSON, files, cost ---------------------------------------------
run calibrate --measured "$TMP/bench.csv" --fit "$SCALE,$ALPHA" --loo linear --no-plots \
    --threads 2 -o "$TMP/cal" --json
ok=1
[ "$rc" -eq 0 ] || { note "fit: exit $rc ($err)"; ok=0; }
cp "$TMP/out" "$TMP/fit.json"
for k in "\"fitted\": {" "\"$SCALE\": {" "\"$ALPHA\": {" '"value":' '"std_error":' '"status":' \
    '"iterations":' '"evaluations":' '"cost_before":' '"cost_after":' '"table1": [' '"correlation": [' \
    '"loo": [' '"loo_mode": "linear"' '"points_fitted": 6'; do
    grep -qF -- "$k" "$TMP/fit.json" || { note "fit --json lacks $k"; ok=0; }
done
for f in calibrate_params.csv calibrate_correlation.csv calibrate_table1.csv calibrate_loo.csv \
    calibrated.ini before/compare.csv after/compare.csv; do
    [ -s "$TMP/cal/$f" ] || { note "fit: no $f"; ok=0; }
done
[ "$(head -1 "$TMP/cal/calibrate_params.csv")" = "name,value,std_error,initial,unit,min,max,at_bound" ] ||
    { note "calibrate_params.csv header: $(head -1 "$TMP/cal/calibrate_params.csv")"; ok=0; }
[ "$(awk 'END { print NR }' "$TMP/cal/calibrate_correlation.csv")" -eq 5 ] || { note "correlation: not 2 x 2 rows"; ok=0; }
[ "$(awk 'END { print NR }' "$TMP/cal/calibrate_loo.csv")" -eq 7 ] || { note "loo: not 6 rows"; ok=0; }
grep -qiE 'nan|inf' "$TMP/cal/calibrate_params.csv" "$TMP/cal/calibrate_loo.csv" && { note "fit: NaN or inf in a CSV"; ok=0; }
done_case $ok

# ---- a planted coefficient comes back --------------------------------------
# A bench made by `camboost point` on a design whose roller/bushing friction
# scale is 0.6 (noise-free, 4 points over the bench's range), calibrated from
# the reference (scale 1): the fit must find 0.6, to the few 1e-4 that the
# bench file's printed digits (0.01 bar, 1e-4 L/min) allow.
printf '[friction]\nroller_bushing_scale = 0.6\n' >"$TMP/planted.ini"
{
    echo "point,q1_lpm,p1_bar,p3_bar,temp_c,q2_lpm,p2_bar"
    i=0
    for pq in "120 10" "150 30" "180 20" "200 36"; do
        set -- $pq
        i=$((i + 1))
        "$BIN" point -d "$TMP/planted.ini" --p1 "$1" --q1 "$2" --json >"$TMP/pt.json" 2>/dev/null
        printf '%d,%s,%s,20,50,%.4f,%.2f\n' "$i" "$2" "$1" "$(json_num "$TMP/pt.json" q2_lpm)" \
            "$(json_num "$TMP/pt.json" p2_bar)"
    done
} >"$TMP/planted.csv"
run calibrate --measured "$TMP/planted.csv" --fit "$SCALE" --loo none --no-plots -o "$TMP/calp" --json
ok=1
[ "$rc" -eq 0 ] || { note "planted fit: exit $rc ($err)"; ok=0; }
got=$(awk -v k="\"$SCALE\": {" 'index($0, k) { on = 1; next } on && /"value":/ { v = $2; sub(/,$/, "", v); print v; exit }' "$TMP/out")
awk -v g="$got" 'BEGIN { d = g - 0.6; if (d < 0) d = -d; exit !(g != "" && d < 2e-3) }' ||
    { note "planted friction scale 0.6, fitted '$got'"; ok=0; }
done_case $ok

# ---- the calibrated design reproduces the "after" statistics -------------
run compare --measured "$TMP/bench.csv" -d "$TMP/cal/calibrated.ini" --no-plots -o "$TMP/cmp" --json
ok=1
[ "$rc" -eq 0 ] || { note "compare -d calibrated.ini: exit $rc ($err)"; ok=0; }
# after pressure row of table 1 against compare's pressure statistics
want=$(awk -F, '$1 == "after" && $2 == "pressure" { print $3, $4, $5 }' "$TMP/cal/calibrate_table1.csv")
got=$(awk '/"pressure_error_pct": \{/ { on = 1 } on && /"(min|max|mean)":/ { v = $2; sub(/,$/, "", v); printf "%.4f ", v }
           on && /\}/ { exit }' "$TMP/out" | sed 's/ $//')
[ -n "$want" ] && [ "$want" = "$got" ] || { note "after table 1 '$want', compare -d calibrated.ini '$got'"; ok=0; }
done_case $ok

# ---- the table output ---------------------------------------------------
run calibrate --measured "$TMP/bench.csv" --fit "$SCALE" --loo none --no-plots --quiet -o "$TMP/cal2"
ok=1
[ "$rc" -eq 0 ] || { note "table: exit $rc ($err)"; ok=0; }
grep -qE "^$SCALE +[0-9.]+ +[0-9.e-]+ +1 " "$TMP/out" || { note "table: no fitted row for $SCALE: $out"; ok=0; }
grep -qF "before     after" "$TMP/out" || { note "table: no table 1 before/after"; ok=0; }
[ ! -e "$TMP/cal2/calibrate_loo.csv" ] || { note "table: --loo none wrote calibrate_loo.csv"; ok=0; }
done_case $ok

# ---- bad input ------------------------------------------------------------
bad() {
    local name=$1 fit=$2 bench=$3
    shift 3
    run calibrate --measured "$bench" --fit "$fit" -o "$TMP/bad" --no-plots
    expect_usage_error "$name" "$@"
    if [ -e "$TMP/bad" ]; then note "$name: wrote $TMP/bad"; rm -rf "$TMP/bad"; done_case 0; fi
}
bad "unknown key" seals.head_ring_alpa_lpm_per_bar "$TMP/bench.csv" "--fit" "did you mean 'head_ring_alpha_lpm_per_bar'"
bad "file key" friction.roller_bushing_file "$TMP/bench.csv" "--fit" "not a real number"
bad "integer key" machine.pistons "$TMP/bench.csv" "machine.pistons" "whole number"
bad "key twice" "$SCALE,$ALPHA,$SCALE" "$TMP/bench.csv" "listed twice"
bad "empty name" "$SCALE," "$TMP/bench.csv" "empty name"
head -4 "$SRC/examples/bench_example.csv" >"$TMP/two.csv"   # 2 points
bad "too few points" "$SCALE,$ALPHA" "$TMP/two.csv" "2 bench points" "at least 3 needed"
run calibrate --measured "$TMP/bench.csv" -o "$TMP/bad"
expect_usage_error "no --fit" "--fit"
run calibrate --measured "$TMP/bench.csv" --fit "$SCALE" --loo sometimes -o "$TMP/bad"
expect_usage_error "bad --loo" "--loo" "refit, linear or none"

cli_test_finish
