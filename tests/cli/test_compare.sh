#!/usr/bin/env bash
# camboost compare (paper §4.4, table 1, eq. 15): the example bench file
# reproduces its table (same min / max / average twice, on one thread and
# on two, and the same numbers in --json), the JSON carries the documented
# keys, compare.csv has one row per point, a malformed or out-of-range row
# fails with exit 2 naming its line and writes nothing, --skip-bad leaves it
# out and reports the line (and is hinted only where it would leave points
# to compare), inoperable points are listed and excluded.
#
#   bash tests/cli/test_compare.sh CAMBOOST_BINARY SOURCE_DIR
#
# Uses only bash, grep and awk.
set -u

. "$(dirname "$0")/lib.sh"
cli_test_init compare "$@"
EX=$SRC/examples/bench_example.csv


# expect_rc NAME CODE: the exit code of the last run
expect_rc() {
    if [ "$rc" -eq "$2" ]; then return 0; fi
    note "$1: exit code $rc, want $2 (stderr: $err)"
    return 1
}

# has FILE PART NAME: FILE contains PART
has() {
    grep -qF -- "$2" "$1" && return 0
    note "$3: $(basename "$1") lacks \"$2\""
    return 1
}

# the three rows of table 1 from a table output
table_rows() { awk '/^error in %/ { on = 1; print; next } on && /^(min|max|average) / { print } on && /^$/ { on = 0 }' "$1"; }

# ---- help ---------------------------------------------------------------
run compare --help
ok=1
expect_rc help 0 || ok=0
has "$TMP/out" "usage: camboost compare --measured FILE.csv" help || ok=0
has "$TMP/out" "eq. 15" help || ok=0
done_case $ok

# ---- the example file is labelled as generated and within the bench limit
ok=1
head -1 "$EX" | grep -q '^# GENERATED FOR ILLUSTRATION' || { note "example: first line is not the '# GENERATED FOR ILLUSTRATION' comment"; ok=0; }
grep -qi 'generated for illustration' "$SRC/examples/README.md" || { note "examples/README.md does not say the file is generated for illustration"; ok=0; }
n=$(awk -F, '!/^#/ && NR > 1 && !/^point/ { n++ } END { print n + 0 }' "$EX")
[ "$n" -ge 20 ] && [ "$n" -le 30 ] || { note "example: $n points, want 20-30"; ok=0; }
awk -F, '/^point/ { for (i = 1; i <= NF; i++) c[$i] = i; next } /^#/ { next }
         $c["p2_bar"] > 450 { bad = 1 } END { exit bad }' "$EX" || { note "example: a measured p2 above the 450 bar bench limit"; ok=0; }
done_case $ok

# ---- the example reproduces its table -----------------------------------
run compare --measured "$EX" -o "$TMP/a"
ok=1
expect_rc "example run 1" 0 || ok=0
[ -z "$err" ] || { note "example run 1: stderr not empty: $err"; ok=0; }
cp "$TMP/out" "$TMP/table_a"
has "$TMP/table_a" "error in %" "example table" || ok=0
has "$TMP/table_a" "$n in the statistics" "example table" || ok=0
[ "$(table_rows "$TMP/table_a" | wc -l)" -eq 4 ] || { note "example: table 1 is not header + min/max/average: $(table_rows "$TMP/table_a")"; ok=0; }
# every error a few per cent (the example's documented perturbations are
# within -8.5..+6.5 % on p2 and -3.1..+1.3 % on Q2, plus rounding)
table_rows "$TMP/table_a" | awk '/^(min|max|average)/ { if ($2 < -9 || $2 > 7 || $3 < -3.5 || $3 > 1.7) bad = 1 }
    END { exit bad }' || { note "example: errors are not a few per cent: $(table_rows "$TMP/table_a")"; ok=0; }
rows=$(awk 'NR > 1' "$TMP/a/compare.csv" | wc -l)
[ "$rows" -eq "$n" ] || { note "compare.csv: $rows rows, want $n"; ok=0; }
has "$TMP/a/compare.csv" "line,p1_bar,q1_lpm,p3_bar,temp_c,p2_measured_bar,q2_measured_lpm,p2_simulated_bar,q2_simulated_lpm,pressure_error_pct,flow_error_pct" compare.csv || ok=0
for pic in compare_pressure compare_flow; do
    [ -s "$TMP/a/$pic.gp" ] || { note "no $pic.gp"; ok=0; }
    if command -v gnuplot >/dev/null 2>&1; then
        [ -s "$TMP/a/$pic.png" ] && [ -s "$TMP/a/$pic.svg" ] || { note "no $pic.png / .svg though gnuplot is installed"; ok=0; }
    fi
done
grep -q "cblabel 'p1 \[bar\]'" "$TMP/a/compare_pressure.gp" || { note "pressure plot has no 'p1 [bar]' colour bar"; ok=0; }
done_case $ok

OMP_NUM_THREADS=1 "$BIN" compare --measured "$EX" -o "$TMP/b" --quiet --no-plots >"$TMP/table_b" 2>"$TMP/err"
rc=$?
ok=1
expect_rc "example run 2" 0 || ok=0
if [ "$(table_rows "$TMP/table_a")" != "$(table_rows "$TMP/table_b")" ]; then
    note "example: table differs between runs (or thread counts): $(table_rows "$TMP/table_a") / $(table_rows "$TMP/table_b")"; ok=0
fi
awk 'NR == FNR { a[FNR] = $0; n = FNR; next } { if (a[FNR] != $0) bad = 1 } END { exit bad || FNR != n }' \
    "$TMP/a/compare.csv" "$TMP/b/compare.csv" || { note "compare.csv differs between 2 threads and 1"; ok=0; }
grep -q ' | ok$' "$TMP/table_b" && { note "--quiet still prints the per-point table"; ok=0; }
ls "$TMP/b" | grep -q '\.gp$' && { note "--no-plots wrote a gnuplot script"; ok=0; }
done_case $ok

# ---- --json: keys, and the same numbers as the table --------------------
run compare --measured "$EX" -o "$TMP/c" --json --no-plots
ok=1
expect_rc json 0 || ok=0
for key in '"pressure_error_pct": {' '"flow_error_pct": {' '"min":' '"max":' '"mean":' '"points": [' \
           '"line":' '"p1_bar":' '"q1_lpm":' '"p2_measured_bar":' '"p2_simulated_bar":' \
           '"q2_measured_lpm":' '"q2_simulated_lpm":' '"status": "ok"' '"skipped": []'; do
    has "$TMP/out" "$key" json || ok=0
done
# the top-level statistics objects against table 1 (2 decimals)
json_stats() {
    awk -v key="$1" '$0 ~ "^  \"" key "\": \\{" { on = 1; next }
        on && /"(min|max|mean)":/ { gsub(/[",]/, ""); v[$1] = $2 }
        on && /^  }/ { printf "%.2f %.2f %.2f\n", v["min:"], v["max:"], v["mean:"]; exit }' "$TMP/out"
}
tab_p=$(table_rows "$TMP/table_a" | awk '/^min/ { a = $2 } /^max/ { b = $2 } /^average/ { c = $2 } END { printf "%.2f %.2f %.2f\n", a, b, c }')
tab_q=$(table_rows "$TMP/table_a" | awk '/^min/ { a = $3 } /^max/ { b = $3 } /^average/ { c = $3 } END { printf "%.2f %.2f %.2f\n", a, b, c }')
[ "$(json_stats pressure_error_pct)" = "$tab_p" ] || { note "json pressure stats $(json_stats pressure_error_pct) != table $tab_p"; ok=0; }
[ "$(json_stats flow_error_pct)" = "$tab_q" ] || { note "json flow stats $(json_stats flow_error_pct) != table $tab_q"; ok=0; }
[ "$(grep -c '"p2_measured_bar":' "$TMP/out")" -eq "$n" ] || { note "json: not $n points"; ok=0; }
done_case $ok

# ---- a malformed row: exit 2, the line named, nothing written -----------
{
    echo "p1_bar,q1_lpm,p2_bar,q2_lpm"
    echo "150,20,340,5.9"
    echo "150,twenty,340,5.9"
    echo "120,10,270,2.9"
} >"$TMP/bad.csv"
run compare --measured "$TMP/bad.csv" -o "$TMP/bad_out"
ok=1
expect_rc malformed 2 || ok=0
[ -z "$out" ] || { note "malformed: stdout not empty: $out"; ok=0; }
[ "$(wc -l <"$TMP/err")" -eq 1 ] || { note "malformed: stderr is not one line: $err"; ok=0; }
has "$TMP/err" "bad.csv:3:" malformed || ok=0
has "$TMP/err" "twenty" malformed || ok=0
has "$TMP/err" "--skip-bad" malformed || ok=0
[ -e "$TMP/bad_out" ] && { note "malformed: output directory created"; ok=0; }
done_case $ok

# an existing output directory gets no compare.csv
mkdir "$TMP/existing"
run compare --measured "$TMP/bad.csv" -o "$TMP/existing"
ok=1
expect_rc "malformed, existing dir" 2 || ok=0
[ -z "$(ls -A "$TMP/existing")" ] || { note "malformed: wrote into the existing directory: $(ls "$TMP/existing")"; ok=0; }
done_case $ok

# ---- the --skip-bad hint only for rows it would leave out ------------------
# A file refused as a whole (no header, a missing column, no data rows, a
# NUL byte, every row bad) gets no hint: --skip-bad would not help.
printf '' >"$TMP/empty.csv"
printf 'p1_bar,q1_lpm,p2_bar\n150,20,340\n' >"$TMP/nocol.csv"
printf 'p1_bar,q1_lpm,p2_bar,q2_lpm\n' >"$TMP/norows.csv"
printf 'p1_bar,q1_lpm,p2_bar,q2_lpm\n150,20\0,340,5.9\n120,10,270,2.9\n' >"$TMP/nul.csv"
printf 'p1_bar,q1_lpm,p2_bar,q2_lpm\n150,x,340,5.9\n' >"$TMP/allbad.csv"
for f in empty nocol norows nul allbad; do
    run compare --measured "$TMP/$f.csv" -o "$TMP/${f}_out"
    ok=1
    expect_rc "whole-file $f" 2 || ok=0
    grep -qF -- "--skip-bad" "$TMP/err" && { note "whole-file $f: a --skip-bad hint: $err"; ok=0; }
    done_case $ok
done

# ---- --skip-bad: succeeds, reports the line -----------------------------
run compare --measured "$TMP/bad.csv" -o "$TMP/skip" --skip-bad --no-plots
ok=1
expect_rc skip-bad 0 || ok=0
has "$TMP/out" "Skipped rows (1" skip-bad || ok=0
has "$TMP/out" "bad.csv:3:" skip-bad || ok=0
has "$TMP/out" "2 in the statistics" skip-bad || ok=0
[ "$(awk 'NR > 1' "$TMP/skip/compare.csv" | wc -l)" -eq 2 ] || { note "skip-bad: compare.csv is not 2 rows"; ok=0; }
awk -F, 'NR > 1 { print $1 }' "$TMP/skip/compare.csv" | tr '\n' ' ' | grep -q '^2 4 $' || { note "skip-bad: compare.csv lines are not 2 and 4"; ok=0; }
done_case $ok

run compare --measured "$TMP/bad.csv" -o "$TMP/skipj" --skip-bad --no-plots --json
ok=1
expect_rc "skip-bad json" 0 || ok=0
awk '/"skipped": \[/ { on = 1 } on && /"line": 3,/ { found = 1 } END { exit !found }' "$TMP/out" || { note "skip-bad json: skipped has no line 3"; ok=0; }
done_case $ok

# ---- out-of-range rows are reported like malformed ones -----------------
for case in "150,-4,340,5.9|q1_lpm -4" "15,10,340,5.9|p1_bar 15 must be above p3_bar 20"; do
    row=${case%%|*}
    want=${case#*|}
    printf 'p1_bar,q1_lpm,p2_bar,q2_lpm\n150,20,340,5.9\n%s\n' "$row" >"$TMP/range.csv"
    run compare --measured "$TMP/range.csv" -o "$TMP/range_out"
    ok=1
    expect_rc "range $row" 2 || ok=0
    has "$TMP/err" "range.csv:3: $want" "range $row" || ok=0
    [ -e "$TMP/range_out" ] && { note "range $row: output directory created"; ok=0; }
    done_case $ok
done
printf 'p1_bar,q1_lpm,p2_bar,q2_lpm,temp_c\n150,20,340,5.9,50\n150,20,340,5.9,180\n' >"$TMP/temp.csv"
run compare --measured "$TMP/temp.csv" -o "$TMP/temp_out"
ok=1
expect_rc "temperature range" 2 || ok=0
has "$TMP/err" "temp.csv:3: temp_c 180 is outside the fluid model's range" "temperature range" || ok=0
done_case $ok

# ---- an inoperable point is listed and excluded -------------------------
printf 'p1_bar,q1_lpm,p2_bar,q2_lpm\n150,20,340,5.9\n400,0.1,800,0.05\n' >"$TMP/inop.csv"
run compare --measured "$TMP/inop.csv" -o "$TMP/inop" --no-plots
ok=1
expect_rc inoperable 0 || ok=0
has "$TMP/out" "1 in the statistics" inoperable || ok=0
has "$TMP/out" "Excluded from the statistics (1" inoperable || ok=0
has "$TMP/out" "line 3: inoperable" inoperable || ok=0
done_case $ok
printf 'p1_bar,q1_lpm,p2_bar,q2_lpm\n400,0.1,800,0.05\n' >"$TMP/none.csv"
run compare --measured "$TMP/none.csv" -o "$TMP/none" --no-plots
ok=1
expect_rc "nothing simulated" 1 || ok=0
has "$TMP/err" "no bench point could be simulated" "nothing simulated" || ok=0
done_case $ok

# ---- usage errors -------------------------------------------------------
for args in "compare" "compare --measured $TMP/missing.csv" "compare --measured $EX --bogus"; do
    run $args -o "$TMP/usage"
    ok=1
    expect_rc "$args" 2 || ok=0
    [ "$(wc -l <"$TMP/err")" -eq 1 ] || { note "$args: stderr is not one line: $err"; ok=0; }
    [ -e "$TMP/usage" ] && { note "$args: output directory created"; ok=0; }
    done_case $ok
done

cli_test_finish
