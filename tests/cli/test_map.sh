#!/usr/bin/env bash
# camboost map: the (p1, Q1) grid study (paper §4.1-4.2, figs. 13-16).
# A small grid gives one CSV row per point with every column named (the
# operating region last), both grid ends included, the inoperable corner
# reported, and the same bytes whatever
# --threads; bad grid specs and options exit 2 with a one-line reason naming
# the option and write nothing; pictures are rendered when gnuplot is there
# and, without it, the data and scripts are still written with a warning.
#
#   bash tests/cli/test_map.sh CAMBOOST_BINARY SOURCE_DIR
#
# Uses only bash, awk, grep and cmp (and mktemp/rm for the scratch dir).
set -u

BIN=${1:?usage: test_map.sh CAMBOOST_BINARY SOURCE_DIR}
SRC=${2:?usage: test_map.sh CAMBOOST_BINARY SOURCE_DIR}
case $BIN in /*) ;; *) BIN=$PWD/$BIN ;; esac
TMP=$(mktemp -d "${TMPDIR:-/tmp}/cb_map.XXXXXX") || exit 1
trap 'rm -rf "$TMP"' EXIT
: "$SRC"

passed=0
failed=0
pass() { passed=$((passed + 1)); }
fail() { echo "FAIL: $*" >&2; failed=$((failed + 1)); }

run() {
    "$BIN" "$@" >"$TMP/out" 2>"$TMP/err"
    rc=$?
}
lines() { awk 'END { print NR }' "$1"; }

GRID=(--p1 50:400:5 --q1 2:60:4)

# ---- help -----------------------------------------------------------------
run map --help
if [ "$rc" -eq 0 ] && grep -q "usage: camboost map" "$TMP/out"; then pass; else
    fail "map --help: exit $rc or no usage"
fi

# ---- a 5 x 4 grid, data only ------------------------------------------------
run map "${GRID[@]}" --no-plots --quiet --threads 1 -o "$TMP/t1"
if [ "$rc" -eq 0 ] && [ ! -s "$TMP/err" ]; then pass; else
    fail "5x4 --threads 1: exit $rc, stderr: $(<"$TMP/err")"
fi
CSV=$TMP/t1/map.csv
if [ -f "$CSV" ] && [ "$(lines "$CSV")" -eq 21 ]; then pass; else
    fail "map.csv: want header + 20 rows, got $( [ -f "$CSV" ] && lines "$CSV" || echo 'no file')"
fi
head_want='p1_bar,q1_lpm,p3_bar,temp_c,status,p2_bar,q2_lpm,q3_lpm,speed_rpm,pressure_ratio,flow_ratio,efficiency,q2_ripple_pct,min_p3_bar,'
if awk -v w="$head_want" 'NR == 1 { exit !(index($0, w) == 1 && $0 ~ /,power_in_w,power_out_w,warnings,region$/) }' "$CSV"; then pass; else
    fail "map.csv header: $(awk 'NR == 1' "$CSV")"
fi
# the outlet temperatures, then every loss column in W, each row as wide as the header
if awk -F, 'NR == 1 { n = NF; if ($15 != "t2_c" || $16 != "t3_c") exit 1
                      for (i = 17; i <= NF - 4; i++) if ($i !~ /_w$/) exit 1; next }
            NF != n { exit 1 }' "$CSV"; then pass; else
    fail "map.csv: no t2_c,t3_c, a loss column without _w or a row of the wrong width"
fi
# the last column is the operating region (fig. 16), one of the five names
if awk -F, 'NR > 1 && $NF !~ /^(valid|counter-productive|inoperable|cavitating|not converged)$/ { exit 1 }' "$CSV"; then pass; else
    fail "map.csv: a region that is not one of the five"
fi
if ! grep -qiE 'nan|inf' "$CSV"; then pass; else fail "map.csv holds NaN or inf"; fi
# both ends of both grids are in it, p1 varying fastest
if awk -F, 'NR == 2 { ok = $1 == "50.0000" && $2 == "2.0000" }
            NR == 3 { ok = ok && $1 == "137.5000" }
            END { exit !(ok && $1 == "400.0000" && $2 == "60.0000") }' "$CSV"; then pass; else
    fail "map.csv: grid ends 50..400 bar, 2..60 L/min not first/last"
fi
# the inoperable corner (50 bar, 60 L/min): efficiency 0 as in paper fig. 13
if awk -F, '$1 == "50.0000" && $2 == "60.0000" { found = $5 == "inoperable" && $12 == "0.000000" && $NF == "inoperable" }
            END { exit !found }' "$CSV"; then pass; else
    fail "map.csv: (50 bar, 60 L/min) not reported inoperable with efficiency 0"
fi
if awk -F, 'NR > 1 && $5 == "ok" { n++ } END { exit !(n >= 15) }' "$CSV"; then pass; else
    fail "map.csv: fewer than 15 ok points"
fi
shopt -s nullglob
extra=("$TMP"/t1/*.png "$TMP"/t1/*.gp "$TMP"/t1/*.partial "$TMP"/t1/map.da[t])
if [ "${#extra[@]}" -eq 0 ]; then pass; else fail "--no-plots wrote ${extra[*]}"; fi

# ---- the same bytes whatever the thread count ----------------------------------
for t in 2 0; do
    run map "${GRID[@]}" --no-plots --quiet --threads $t -o "$TMP/t$t"
    if [ "$rc" -eq 0 ] && cmp -s "$CSV" "$TMP/t$t/map.csv"; then pass; else
        fail "--threads $t: exit $rc or map.csv differs from --threads 1"
    fi
done

# ---- JSON summary --------------------------------------------------------------
run map "${GRID[@]}" --no-plots --quiet --json -o "$TMP/tj"
if [ "$rc" -eq 0 ] && grep -q '"inoperable": 1' "$TMP/out" && grep -q '"best"' "$TMP/out" &&
    grep -q '"points": 20' "$TMP/out" && grep -q 'map.csv' "$TMP/out"; then pass; else
    fail "--json: exit $rc, $(<"$TMP/out")"
fi

# ---- bad input: exit 2, one line naming the option, nothing written ------------------
bad() { # OPTION-NAME ARGS...
    local name=$1 ok=1
    shift
    run map "$@" --quiet -o "$TMP/bad"
    [ "$rc" -eq 2 ] || { fail "map $*: exit $rc, want 2"; ok=0; }
    [ ! -s "$TMP/out" ] || { fail "map $*: stdout not empty"; ok=0; }
    [ "$(lines "$TMP/err")" -eq 1 ] || { fail "map $*: stderr not one line: $(<"$TMP/err")"; ok=0; }
    grep -q "^camboost: .*$name" "$TMP/err" || { fail "map $*: stderr does not name $name: $(<"$TMP/err")"; ok=0; }
    [ ! -e "$TMP/bad" ] || { fail "map $*: wrote $TMP/bad"; ok=0; rm -rf "$TMP/bad"; }
    [ "$ok" -eq 1 ] && pass
}
bad --p1 --p1 50:400
bad --p1 --p1 50:400:41:3
bad --p1 --p1 a:400:41
bad --p1 --p1 50::41
bad --p1 --p1 50:400:0
bad --p1 --p1 50:400:1001
bad --p1 --p1 50:400:2.5
bad --p1 --p1 400:50:5
bad --p1 --p1 100:200:1
bad --q1 --q1 2:60:x
bad --q1 --q1 0:60:5
bad --p1 --p1 10:400:5
bad --p1 --p1 20:400:5 --p3 20
bad --threads --threads -1
bad --temp --temp 500
bad "'--bogus'" --bogus

# an output directory that cannot be made: exit 1, no file left behind
: >"$TMP/plainfile"
run map "${GRID[@]}" --no-plots --quiet -o "$TMP/plainfile/sub"
if [ "$rc" -eq 1 ] && [ ! -e "$TMP/plainfile/sub" ]; then pass; else
    fail "unwritable -o: exit $rc, want 1"
fi

# ---- pictures --------------------------------------------------------------------
pics="map_efficiency map_pressure_ratio map_q2 map_regions"
if command -v gnuplot >/dev/null 2>&1; then
    run map "${GRID[@]}" --quiet -o "$TMP/pic"
    ok=1
    [ "$rc" -eq 0 ] || { fail "with plots: exit $rc: $(<"$TMP/err")"; ok=0; }
    for p in $pics; do
        for ext in png svg gp; do
            [ -s "$TMP/pic/$p.$ext" ] || { fail "with plots: $p.$ext missing or empty"; ok=0; }
        done
    done
    [ -s "$TMP/pic/map.dat" ] || { fail "with plots: map.dat missing"; ok=0; }
    # gnuplot said nothing (no warning, no error)
    [ ! -s "$TMP/pic/gnuplot.log" ] || { fail "gnuplot.log: $(<"$TMP/pic/gnuplot.log")"; ok=0; }
    cmp -s "$CSV" "$TMP/pic/map.csv" || { fail "with plots: map.csv differs"; ok=0; }
    [ "$ok" -eq 1 ] && pass
else
    echo "note: gnuplot not installed, picture rendering not checked" >&2
fi

# without gnuplot on PATH: data and scripts, a warning naming gnuplot, exit 0
PATH=/nonexistent "$BIN" map "${GRID[@]}" --quiet -o "$TMP/nognu" >"$TMP/out" 2>"$TMP/err"
rc=$?
ok=1
[ "$rc" -eq 0 ] || { fail "no gnuplot: exit $rc, want 0"; ok=0; }
grep -q "warning.*gnuplot" "$TMP/err" || { fail "no gnuplot: no warning: $(<"$TMP/err")"; ok=0; }
for p in $pics; do
    [ -s "$TMP/nognu/$p.gp" ] || { fail "no gnuplot: $p.gp missing"; ok=0; }
    [ ! -e "$TMP/nognu/$p.png" ] || { fail "no gnuplot: $p.png exists"; ok=0; }
done
[ -s "$TMP/nognu/map.csv" ] && [ -s "$TMP/nognu/map.dat" ] || { fail "no gnuplot: data missing"; ok=0; }
[ "$ok" -eq 1 ] && pass

echo "map: $passed passed, $failed failed"
[ "$failed" -eq 0 ]
