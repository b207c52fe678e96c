#!/usr/bin/env bash
# camboost simulate: the time-domain model from the command line. The JSON
# summary has the issue's keys and settles, its cycle averages sit beside
# the quasi-static point of the same conditions, the two CSV files are
# written whole (headers, one row per sample / per sample and piston, no
# NaN/inf), the pictures are drawn from them (and --no-plots skips them),
# both forms and both loads run, and bad input exits 2 with one line naming
# the option.
#
#   bash tests/cli/test_simulate.sh CAMBOOST_BINARY SOURCE_DIR
set -u
. "$(dirname "$0")/lib.sh"
cli_test_init simulate "$@"

jnum() { awk -F': *' -v k="\"$1\"" '$1 ~ k"$" { v = $2; sub(/,$/, "", v); print v; exit }' "$TMP/out"; }

run simulate --q1 20 --p2 550 -o "$TMP/o" --json
ok=1
[ "$rc" -eq 0 ] || { note "bench form: exit $rc: $err"; ok=0; }
for k in p1_bar p2_bar q1_lpm q2_lpm speed_rpm efficiency q2_port_ripple_pct q2_line_ripple_pct \
         p2_ripple_bar max_chamber_pressure_bar min_chamber_pressure_bar energy_balance_error_pct \
         revolutions settled stable floquet_multiplier quasi_static; do
    grep -q "\"$k\"" "$TMP/out" || { note "JSON lacks $k"; ok=0; }
done
grep -q '"settled": true' "$TMP/out" || { note "not settled"; ok=0; }
done_case $ok

# the cycle means beside the quasi-static point (2 %), the mean p2 as asked
ok=1
p1=$(jnum p1_bar) q2=$(jnum q2_lpm) p2=$(jnum p2_bar) speed=$(jnum speed_rpm)
cp "$TMP/out" "$TMP/o.json"
run point --q1 20 --p2 550 --json
qp1=$(jnum p1_bar) qq2=$(jnum q2_lpm)
awk -v a="$p1" -v b="$qp1" -v c="$q2" -v d="$qq2" -v e="$p2" 'BEGIN {
    if (a / b - 1 > 0.02 || b / a - 1 > 0.02 || c / d - 1 > 0.02 || d / c - 1 > 0.02) exit 1;
    if (e < 549.5 || e > 550.5) exit 1 }' || { note "simulate p1 $p1 q2 $q2 p2 $p2 vs point p1 $qp1 q2 $qq2"; ok=0; }
done_case $ok

# files: headers and row counts (3600 samples; 3 pistons), finite numbers
ok=1
for f in simulate.csv chambers.csv; do
    [ -s "$TMP/o/$f" ] || { note "$f missing"; ok=0; }
done
head -1 "$TMP/o/simulate.csv" | grep -q '^time_ms,angle_deg,p1_bar,p2_bar,p3_bar,q_port1_lpm,q_port2_lpm' ||
    { note "simulate.csv header"; ok=0; }
head -1 "$TMP/o/chambers.csv" | grep -q '^time_ms,angle_deg,piston,p_head_bar,p_foot_bar' ||
    { note "chambers.csv header"; ok=0; }
[ "$(wc -l <"$TMP/o/simulate.csv")" -eq 3601 ] || { note "simulate.csv rows"; ok=0; }
[ "$(wc -l <"$TMP/o/chambers.csv")" -eq 10801 ] || { note "chambers.csv rows"; ok=0; }
grep -qiE 'nan|inf' "$TMP/o/simulate.csv" "$TMP/o/chambers.csv" && { note "non-finite value in a CSV"; ok=0; }
ls "$TMP/o" | grep -q partial && { note "partial file left"; ok=0; }
done_case $ok

# pictures: a script per picture beside the data, rendered where gnuplot
# runs, listed in the JSON; the spectrum's largest p2 harmonic is the
# commutation order N_P N_L = 12 of the reference, at 12 x speed / 60 Hz
ok=1
for p in chambers outlet pv spectrum; do
    [ -s "$TMP/o/$p.gp" ] || { note "$p.gp not written"; ok=0; }
    grep -q "\"$p.gp\"" "$TMP/o.json" || { note "$p.gp not in the JSON files"; ok=0; }
    if command -v gnuplot >/dev/null 2>&1; then
        [ -s "$TMP/o/$p.png" ] || { note "$p.png not rendered"; ok=0; }
        [ -s "$TMP/o/$p.svg" ] || { note "$p.svg not rendered"; ok=0; }
    fi
done
[ ! -s "$TMP/o/gnuplot.log" ] || { note "gnuplot complained: $(head -3 "$TMP/o/gnuplot.log")"; ok=0; }
head -1 "$TMP/o/spectrum.csv" | grep -q '^order,frequency_hz,p2_amplitude_bar,q_port2_amplitude_lpm,q_load_amplitude_lpm$' ||
    { note "spectrum.csv header"; ok=0; }
awk -F, -v n="$speed" 'NR > 1 && $3 > best { best = $3; k = $1; f = $2 }
    END { if (k != 12 || f / (12 * n / 60) - 1 > 1e-3 || 1 - f / (12 * n / 60) > 1e-3) exit 1 }' \
    "$TMP/o/spectrum.csv" || { note "spectrum: largest p2 harmonic not order 12 at 12 n"; ok=0; }
done_case $ok

run simulate --q1 20 --p2 550 -o "$TMP/np" --no-plots
ok=1
[ "$rc" -eq 0 ] || { note "--no-plots: exit $rc: $err"; ok=0; }
[ -s "$TMP/np/spectrum.csv" ] || { note "--no-plots: no spectrum.csv"; ok=0; }
ls "$TMP/np" | grep -qE '\.(gp|png|svg)$' && { note "--no-plots drew pictures"; ok=0; }
done_case $ok

# the other form and the held load run; text output names the state
run simulate --p1 230 --q1 20 -o "$TMP/o2"
ok=1
[ "$rc" -eq 0 ] || { note "P1 held: exit $rc: $err"; ok=0; }
grep -q 'p2_bar' "$TMP/out" || { note "P1 held: no p2 in the table"; ok=0; }
done_case $ok
run simulate --q1 20 --p2 550 --load pressure -o "$TMP/o3" --json
ok=1
[ "$rc" -eq 0 ] || { note "held p2: exit $rc: $err"; ok=0; }
grep -q '"p2_held_bar": 550' "$TMP/out" || { note "held p2 not reported"; ok=0; }
done_case $ok

# bad input
run simulate --q1 0 --p2 550 -o "$TMP/bad"
expect_usage_error "zero flow" "--q1"
run simulate --q1 20 --p2 550 --line-volume 0 -o "$TMP/bad"
expect_usage_error "no line volume" "--line-volume"
run simulate --q1 20 --p2 550 --load valve -o "$TMP/bad"
expect_usage_error "unknown load" "--load"
run simulate --p2 550 -o "$TMP/bad"
expect_usage_error "no flow" "--q1"
run simulate --q1 20 --p2 10 -o "$TMP/bad"
expect_usage_error "p2 below p3" "--p2"
ok=1
[ ! -e "$TMP/bad" ] || { note "bad input wrote $TMP/bad"; ok=0; }
done_case $ok

# the precompression study: a sweep as a field table (JSON and CSV), one row
# per value; a bad sweep is bad input
run simulate --precompression --vary p2_foot_open_deg=0,4 -o "$TMP/pc" --json --no-plots
ok=1
[ "$rc" -eq 0 ] || { note "precompression: exit $rc: $err"; ok=0; }
[ "$(grep -c '"timing": "p2_foot_open_deg=' "$TMP/out")" -eq 2 ] || { note "precompression: not 2 cases"; ok=0; }
for k in q2_port_ripple_pct q2_line_ripple_pct p2_ripple_bar max_chamber_pressure_bar min_chamber_pressure_bar; do
    grep -q "\"$k\"" "$TMP/out" || { note "precompression JSON lacks $k"; ok=0; }
done
[ "$(wc -l < "$TMP/pc/precompression.csv")" -eq 3 ] || { note "precompression.csv: not a header and 2 rows"; ok=0; }
! grep -qiE 'nan|inf' "$TMP/pc/precompression.csv" || { note "precompression.csv holds NaN/inf"; ok=0; }
done_case $ok
run simulate --precompression --vary p2_foot_open_deg -o "$TMP/pcbad" --no-plots
expect_usage_error "--vary without values" "--vary"
run simulate --precompression --vary nosuchkey_deg=1,2 -o "$TMP/pcbad" --no-plots
expect_usage_error "--vary with an unknown key" "nosuchkey_deg"

# transients: a load step at a stable point, CSV of speed and p2 against time
run simulate --transient load-step --q1 40 --p2 400 --duration 0.3 -o "$TMP/tr" --json --no-plots
ok=1
[ "$rc" -eq 0 ] || { note "transient: exit $rc: $err"; ok=0; }
for k in speed_start_rpm speed_end_rpm p2_start_bar p2_end_bar p2_time_constant_ms p2_tau_linear_ms; do
    grep -q "\"$k\"" "$TMP/out" || { note "transient JSON lacks $k"; ok=0; }
done
[ "$(awk 'NR == 1' "$TMP/tr/transient.csv")" = "time_s,speed_rpm,p1_bar,p2_bar,p3_bar,q_load_lpm,q_source1_lpm" ] ||
    { note "transient.csv header: $(awk 'NR == 1' "$TMP/tr/transient.csv")"; ok=0; }
[ "$(wc -l < "$TMP/tr/transient.csv")" -gt 100 ] || { note "transient.csv too short"; ok=0; }
done_case $ok
# start-up from rest (the default point, 40 L/min / 400 bar): it breaks
# away, reaches 90 % of the running speed within the run, and the summary
# says so through the "transient" field table
run simulate --transient startup --duration 0.4 -o "$TMP/tru" --json --no-plots
ok=1
[ "$rc" -eq 0 ] || { note "startup: exit $rc: $err"; ok=0; }
for k in time_to_90pct_speed_ms breakaway_ms p1_peak_bar p2_peak_bar speed_running_rpm energy_balance_error_pct; do
    grep -q "\"$k\": -\?[0-9]" "$TMP/out" || { note "startup JSON lacks a number for $k"; ok=0; }
done
grep -q '"speed_start_rpm": 0' "$TMP/out" || { note "startup does not start from rest"; ok=0; }
grep -q '"warning"' "$TMP/out" && { note "startup: $(grep warning "$TMP/out")"; ok=0; }
done_case $ok
run simulate --transient startup --start-speed -1 -o "$TMP/trbad"
expect_usage_error "--start-speed below 0" "--start-speed"
run simulate --start-speed 100 --q1 20 --p2 550 -o "$TMP/trbad"
expect_usage_error "--start-speed without --transient" "--start-speed"
run simulate --transient sideways -o "$TMP/trbad"
expect_usage_error "--transient with an unknown kind" "--transient"
run simulate --duration 1 --q1 20 --p2 550 -o "$TMP/trbad"
expect_usage_error "--duration without --transient" "--duration"

cli_test_finish
