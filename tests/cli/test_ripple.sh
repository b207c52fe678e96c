#!/usr/bin/env bash
# camboost ripple: the flow-stability study (paper fig. 17) from the command
# line. The JSON summary has its keys, the booster's ripple is far below the
# oscillating intensifier's, the CSV files are written whole (headers, row
# counts, no NaN/inf, no .partial left), the pictures or their scripts are
# there, an [intensifier] file is read (design file < settings file <
# options), and bad input exits 2 with one line naming the option (the
# library's parameter names mapped to options), writing nothing.
#
#   bash tests/cli/test_ripple.sh CAMBOOST_BINARY SOURCE_DIR
#
# Test logic uses only bash, grep and awk (rm only to clean up).
set -u

BIN=${1:?usage: test_ripple.sh CAMBOOST_BINARY SOURCE_DIR}
SRC=${2:?usage: test_ripple.sh CAMBOOST_BINARY SOURCE_DIR}
[ -d "$SRC" ] || { echo "no source dir $SRC" >&2; exit 1; }
TMP="${TMPDIR:-/tmp}/cb_ripple_test.$$.$RANDOM"
trap 'rm -rf "$TMP" "$TMP.out" "$TMP.err" "$TMP.awk"' EXIT

passed=0
failed=0
note() { echo "FAIL: $*" >&2; }
done_case() { if [ "$1" -eq 1 ]; then passed=$((passed + 1)); else failed=$((failed + 1)); fi; }

run() {
    "$BIN" "$@" >"$TMP.out" 2>"$TMP.err"
    rc=$?
    out=$(<"$TMP.out")
    err=$(<"$TMP.err")
}

# a JSON number by key (first occurrence), as text
jnum() { awk -F': *' -v k="\"$1\"" '$1 ~ k"$" { v = $2; sub(/,$/, "", v); print v; exit }' "$TMP.out"; }

# expect_usage_error NAME PART...: exit 2, stdout empty, one line on stderr
# starting "camboost: " and containing every PART
expect_usage_error() {
    local name=$1 ok=1 part
    shift
    [ "$rc" -eq 2 ] || { note "$name: exit code $rc, want 2 (stderr: $err)"; ok=0; }
    [ -z "$out" ] || { note "$name: stdout not empty"; ok=0; }
    [ "$(awk 'END { print NR }' "$TMP.err")" -eq 1 ] || { note "$name: stderr is not one line: $err"; ok=0; }
    case $err in camboost:\ *) ;; *) note "$name: stderr does not start with 'camboost: ': $err"; ok=0 ;; esac
    for part in "$@"; do
        grep -qF -- "$part" "$TMP.err" || { note "$name: stderr lacks \"$part\": $err"; ok=0; }
    done
    done_case $ok
}

# ---- the paper's point, JSON ------------------------------------------------
run ripple --json --no-plots -o "$TMP/json"
ok=1
[ "$rc" -eq 0 ] || { note "json run: exit $rc ($err)"; ok=0; }
[ -z "$err" ] || { note "json run: stderr not empty: $err"; ok=0; }
for key in status booster_ripple_pct booster_peak_to_peak_lpm booster_mean_lpm \
    intensifier_ripple_pct intensifier_peak_to_peak_lpm intensifier_mean_lpm \
    intensifier_ideal_mean_lpm intensifier_dip_pct dominant_harmonic_order \
    ratio plunger_diameter_mm stroke_mm dead_volume_cc reversal_ms frequency_hz \
    harmonics speed_rpm p2_bar; do
    grep -q "\"$key\":" "$TMP.out" || { note "json lacks \"$key\""; ok=0; }
done
grep -q '"intensifier": {' "$TMP.out" || { note "json lacks the intensifier object"; ok=0; }
grep -qiE '\b(nan|inf|infinity)\b' "$TMP.out" && { note "json holds nan/inf"; ok=0; }
done_case $ok

# the booster's ripple is a few per cent, the intensifier's ~50 % (+-) with a
# -100 % dip, and the booster's ripple sits at order N_P N_L = 12
b=$(jnum booster_ripple_pct)
i=$(jnum intensifier_ripple_pct)
dip=$(jnum intensifier_dip_pct)
dom=$(jnum dominant_harmonic_order)
bm=$(jnum booster_mean_lpm)
im=$(jnum intensifier_mean_lpm)
if awk -v b="$b" -v i="$i" -v dip="$dip" -v dom="$dom" -v bm="$bm" -v im="$im" 'BEGIN {
        bad = 0
        if (!(b + 0 > 0 && b + 0 < 15)) { print "booster ripple " b " not a few per cent"; bad = 1 }
        if (!(b + 0 < i + 0)) { print "booster ripple " b " not below intensifier " i; bad = 1 }
        if (!(i + 0 > 50 && i + 0 < 60)) { print "intensifier ripple " i " not just over 50"; bad = 1 }
        if (dip + 0 != -100) { print "intensifier dip " dip " != -100"; bad = 1 }
        if (dom + 0 != 12) { print "dominant order " dom " != 12"; bad = 1 }
        # both near the ideal Q1/r = 6.13 L/min, below it
        if (!(bm > 5 && bm < 6.13 && im > 5 && im < 6.13)) { print "means " bm ", " im; bad = 1 }
        exit bad }' >"$TMP.awk"; then done_case 1; else note "json values: $(<"$TMP.awk")"; done_case 0; fi

# the booster's outlet: the time-domain model, which is unstable at the
# paper's point on the reference, so the labelled estimate is used and said;
# both machines into the same line and load
ok=1
grep -q '"booster_source": "estimate"' "$TMP.out" || { note "booster_source is not estimate"; ok=0; }
grep -q '"dynamic_status": "unstable"' "$TMP.out" || { note "dynamic_status is not unstable"; ok=0; }
grep -q '"dynamic_reason": ".*unstable' "$TMP.out" || { note "no dynamic_reason"; ok=0; }
for k in booster_dynamic_ripple_pct booster_estimate_ripple_pct booster_line_ripple_pct \
         intensifier_line_ripple_pct booster_line_p2_ripple_bar intensifier_line_p2_ripple_bar; do
    grep -q "\"$k\": [0-9]" "$TMP.out" || { note "JSON lacks a number for $k"; ok=0; }
done
done_case $ok

# ---- the files ----------------------------------------------------------------
ok=1
for f in ripple.csv harmonics.csv pv.csv; do
    [ -s "$TMP/json/$f" ] || { note "$f not written"; ok=0; }
    [ -e "$TMP/json/$f.partial" ] && { note "$f.partial left behind"; ok=0; }
done
[ "$(awk 'NR == 1' "$TMP/json/ripple.csv")" = "time_ms,booster_q2_lpm,intensifier_q_lpm,booster_estimate_q2_lpm,booster_line_q_lpm,intensifier_line_q_lpm" ] ||
    { note "ripple.csv header: $(awk 'NR == 1' "$TMP/json/ripple.csv")"; ok=0; }
[ "$(awk 'NR == 1' "$TMP/json/harmonics.csv")" = "order,frequency_hz,q_amplitude_lpm,p_amplitude_bar" ] ||
    { note "harmonics.csv header"; ok=0; }
[ "$(awk 'NR == 1' "$TMP/json/pv.csv")" = "loop,piston,theta_deg,volume_cc,pressure_bar" ] ||
    { note "pv.csv header"; ok=0; }
grep -qiE '(^|,)-?(nan|inf)' "$TMP/json/ripple.csv" "$TMP/json/harmonics.csv" "$TMP/json/pv.csv" &&
    { note "a CSV holds nan/inf"; ok=0; }
done_case $ok

# ripple.csv: six columns, time from 0 rising evenly over the window; the
# booster flow positive, the intensifier's between 0 and its peak, reaching 0
if awk -F, 'NR == 1 { next }
        NF != 6 { print "row " NR " has " NF " fields"; bad = 1; exit }
        NR == 2 { if ($1 + 0 != 0) { print "first time " $1; bad = 1 } t0 = $1 }
        NR == 3 { dt = $1 - t0 }
        NR > 2 && (($1 - prev) - dt > 1e-4 || dt - ($1 - prev) > 1e-4) { print "uneven time at row " NR; bad = 1; exit }
        { prev = $1; if ($2 + 0 <= 0) { print "booster flow " $2 " at row " NR; bad = 1; exit }
          if ($3 + 0 < 0) { print "negative intensifier flow"; bad = 1; exit }
          if ($3 + 0 == 0) zero = 1; if ($3 + 0 > 0) pos = 1; n++ }
        END { if (!bad && n < 1000) { print "only " n " rows"; bad = 1 }
              if (!bad && !(zero && pos)) { print "intensifier never stops or never delivers"; bad = 1 }
              exit bad }' "$TMP/json/ripple.csv" >"$TMP.awk"; then done_case 1; else
    note "ripple.csv: $(<"$TMP.awk")"; done_case 0; fi

# harmonics.csv: orders 1..48 (4 N_P N_L), f_k = k n, flow at multiples of
# 12 only (others below 1e-9 L/min)
if awk -F, 'NR == 1 { next }
        { n++; if ($1 + 0 != n) { print "order " $1 " at row " NR; bad = 1; exit }
          if (n == 1) f1 = $2
          if ($2 - n * f1 > 1e-4 * n * f1 || n * f1 - $2 > 1e-4 * n * f1) { print "f_" n " = " $2; bad = 1; exit }
          if (n % 12 != 0 && $3 + 0 > 1e-9) { print "order " n " carries " $3 " L/min"; bad = 1; exit }
          if (n % 12 == 0 && !($3 + 0 > 0)) { print "order " n " is empty"; bad = 1; exit } }
        END { if (!bad && n != 48) { print n " orders, want 48"; bad = 1 } exit bad }' \
    "$TMP/json/harmonics.csv" >"$TMP.awk"; then done_case 1; else
    note "harmonics.csv: $(<"$TMP.awk")"; done_case 0; fi

# pv.csv: simulated loops of every piston (closed: 361 rows each) and the two
# 5-point ideal loops
if awk -F, 'NR == 1 { next } { c[$1 "/" $2]++ }
        END { for (p = 1; p <= 3; p++) for (l = 0; l < 2; l++) {
                  k = (l ? "pump_foot_sim" : "motor_head_sim") "/" p
                  if (c[k] != 361) { print k " has " c[k] " rows"; bad = 1 } }
              if (c["motor_head_ideal/0"] != 5 || c["pump_foot_ideal/0"] != 5) { print "ideal loops"; bad = 1 }
              exit bad }' "$TMP/json/pv.csv" >"$TMP.awk"; then done_case 1; else
    note "pv.csv: $(<"$TMP.awk")"; done_case 0; fi

# ---- lossless: no ripple, no dominant order ------------------------------------
run ripple --json --no-plots --lossless -o "$TMP/lossless"
b=$(jnum booster_ripple_pct)
dom=$(jnum dominant_harmonic_order)
if [ "$rc" -eq 0 ] && awk -v b="$b" -v d="$dom" 'BEGIN { exit !(b != "" && b + 0 < 1e-9 && d + 0 == 0) }'; then
    done_case 1; else note "lossless: exit $rc, ripple $b, dominant $dom ($err)"; done_case 0; fi

# ---- text output and pictures ----------------------------------------------------
run ripple -o "$TMP/plots"
ok=1
[ "$rc" -eq 0 ] || { note "plots run: exit $rc ($err)"; ok=0; }
grep -q "booster Q2" "$TMP.out" || { note "text output lacks the booster line"; ok=0; }
grep -q "intensifier Q" "$TMP.out" || { note "text output lacks the intensifier line"; ok=0; }
for p in ripple harmonics pv; do
    [ -s "$TMP/plots/$p.gp" ] || { note "$p.gp not written"; ok=0; }
    if command -v gnuplot >/dev/null 2>&1; then
        [ -s "$TMP/plots/$p.png" ] || { note "$p.png not rendered"; ok=0; }
        [ -s "$TMP/plots/$p.svg" ] || { note "$p.svg not rendered"; ok=0; }
    fi
done
done_case $ok

# ---- an [intensifier] file, options over it ------------------------------------
printf '; a test machine\n[notes]\nwho = me\n[intensifier]\nratio = point\nstroke_mm = 50\nreversal_ms = 8\n' >"$TMP/int.ini"
run ripple --json --no-plots -o "$TMP/int" --intensifier "$TMP/int.ini" --int-reversal 4
ok=1
[ "$rc" -eq 0 ] || { note "--intensifier: exit $rc ($err)"; ok=0; }
[ "$(jnum stroke_mm)" = "50.0" ] || { note "stroke_mm $(jnum stroke_mm), want 50 from the file"; ok=0; }
[ "$(jnum reversal_ms)" = "4.0" ] || { note "reversal_ms $(jnum reversal_ms), want the option's 4"; ok=0; }
grep -q '"ratio_source": "point"' "$TMP.out" || { note "ratio_source is not point"; ok=0; }
# ratio = point makes the intensifier's frictionless outlet the booster's p2
p2=$(jnum p2_bar)
po=$(jnum outlet_pressure_bar)
awk -v a="$p2" -v b="$po" 'BEGIN { exit !(a - b < 1e-6 && b - a < 1e-6) }' || { note "outlet $po != p2 $p2"; ok=0; }
done_case $ok

printf '[intensifier]\nstroke_mm = 50\nfrobnicate = 1\n' >"$TMP/bad.ini"
run ripple --no-plots -o "$TMP/bad1" --intensifier "$TMP/bad.ini"
expect_usage_error "unknown [intensifier] key" "bad.ini:3" "frobnicate"
printf '[intensifier]\nstroke_mm = 2\n' >"$TMP/bad2.ini"
run ripple --no-plots -o "$TMP/bad2" --intensifier "$TMP/bad2.ini"
expect_usage_error "[intensifier] value out of range" "bad2.ini:2" "stroke_mm = 2" "[5, 500]"
# the design file's [intensifier] section is part of the design; precedence
# design file < --intensifier FILE < options
printf '[machine]\npistons = 3\n[intensifier]\nstroke_mm = 50\nreversal_ms = 6\n' >"$TMP/design.ini"
run ripple --no-plots --json -o "$TMP/ok3" -d "$TMP/design.ini"
ok=1
[ "$rc" -eq 0 ] || { note "exit $rc, want 0 ($err)"; ok=0; }
grep -q '"stroke_mm": 50' <<<"$out" || { note "intensifier stroke from the design file not used"; ok=0; }
printf '[intensifier]\nstroke_mm = 45\n' >"$TMP/over.ini"
run ripple --no-plots --json -o "$TMP/ok4" -d "$TMP/design.ini" --intensifier "$TMP/over.ini"
[ "$(jnum stroke_mm)" = "45.0" ] || { note "settings file over the design: stroke $(jnum stroke_mm), want 45"; ok=0; }
[ "$(jnum reversal_ms)" = "6.0" ] || { note "design's reversal $(jnum reversal_ms), want 6"; ok=0; }
run ripple --no-plots --json -o "$TMP/ok5" -d "$TMP/design.ini" --intensifier "$TMP/over.ini" --int-stroke 42
[ "$(jnum stroke_mm)" = "42.0" ] || { note "option over the settings file: stroke $(jnum stroke_mm), want 42"; ok=0; }
done_case $ok
# a settings file holds [intensifier] only
printf '[cam]\nstroke_mm = 5\n' >"$TMP/bad3.ini"
run ripple --no-plots -o "$TMP/bad3" --intensifier "$TMP/bad3.ini"
expect_usage_error "another design section in the settings file" "--intensifier" "bad3.ini:1" "[cam]"

# ---- bad input: exit 2, one line naming the option, nothing written --------------
run ripple --frobnicate
expect_usage_error "unknown option" "--frobnicate"
run ripple --p1
expect_usage_error "option without value" "--p1"
run ripple --p1 10 -o "$TMP/bad4"
expect_usage_error "p1 below p3" "--p1 10" "p3"
run ripple --q1 0 -o "$TMP/bad5"
expect_usage_error "q1 zero" "--q1 0"
run ripple --int-stroke 1 -o "$TMP/bad6"
expect_usage_error "stroke out of range" "--int-stroke 1" "[5, 500]"
run ripple --int-ratio fast -o "$TMP/bad7"
expect_usage_error "ratio not a number" "--int-ratio" "fast"
run ripple --int-reversal 500 -o "$TMP/bad8"
expect_usage_error "reversal longer than the stroke" "reversal time 500 ms" "--int-reversal"
grep -q "intensifier\.\|ripple\." "$TMP.err" && { note "a parameter name not mapped to its option: $err"; done_case 0; }
run ripple --orders 1000 -o "$TMP/bad9"
expect_usage_error "orders beyond half the samples" "--orders 1000" "[1, 180]"
run ripple --line-volume -1 -o "$TMP/bad10"
expect_usage_error "negative line volume" "--line-volume -1"
ok=1
for d in bad1 bad2 bad3 bad4 bad5 bad6 bad7 bad8 bad9 bad10; do
    [ -e "$TMP/$d" ] && { note "bad input still created $d"; ok=0; }
done
done_case $ok

# ---- an unwritable output directory: exit 1, no partial file --------------------
printf 'x' >"$TMP/file"
run ripple --no-plots -o "$TMP/file/sub"
ok=1
[ "$rc" -eq 1 ] || { note "unwritable -o: exit $rc, want 1"; ok=0; }
done_case $ok

echo "ripple: $passed passed, $failed failed"
[ "$failed" -eq 0 ]
