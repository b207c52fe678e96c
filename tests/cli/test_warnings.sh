#!/usr/bin/env bash
# Warnings (docs/model.md §9.9) through the real CLI: a point outside the
# fitted ranges keeps its status (exit 0) and each front-end reports the
# library's one rule: `point` on stderr ("camboost: warning: ...") and in
# its JSON ("warnings": the names) and text table; map.csv in its
# `warnings` column (the count); compare.csv in its `outside_fit_range`
# flag. A point inside the ranges (the reference 200 bar, 20 L/min) says
# nothing on stderr and has an empty list.
#
#   bash tests/cli/test_warnings.sh CAMBOOST_BINARY SOURCE_DIR
#
# Uses only bash, grep and awk.
set -u
. "$(dirname "$0")/lib.sh"
cli_test_init warnings "$@"

# ---- point: 2000 bar warns, 200 bar does not --------------------------------------
run point --p1 2000 --q1 20 --step 5
ok=1
[ "$rc" -eq 0 ] || { note "p1 2000: exit $rc, want 0 (the status is kept): $err"; ok=0; }
grep -q '^camboost: warning: p2 [0-9]* bar is above [0-9]* bar' "$TMP/err" ||
    { note "p1 2000: no pressure warning on stderr: $err"; ok=0; }
grep -q 'roller/bushing load p\* up to' "$TMP/err" || { note "p1 2000: no friction-load warning on stderr: $err"; ok=0; }
grep -Eq '^ *warnings +pressure,roller_bushing_load' "$TMP/out" || { note "p1 2000: text table lacks the warnings row: $out"; ok=0; }
grep -Eq '^ *status +ok' "$TMP/out" || { note "p1 2000: status is not ok: $out"; ok=0; }
done_case $ok

run point --p1 2000 --q1 20 --step 5 --json
ok=1
[ "$rc" -eq 0 ] || { note "p1 2000 --json: exit $rc"; ok=0; }
grep -q '"warnings": "pressure,roller_bushing_load"' "$TMP/out" || { note "p1 2000 --json: no warnings key: $out"; ok=0; }
grep -q '"warning_text": "p2 ' "$TMP/out" || { note "p1 2000 --json: no warning_text: $out"; ok=0; }
done_case $ok

run point --p1 200 --q1 20 --step 5 --json
ok=1
[ "$rc" -eq 0 ] && [ -z "$err" ] || { note "p1 200: exit $rc, stderr: $err"; ok=0; }
grep -q '"warnings": ""' "$TMP/out" || { note "p1 200: warnings is not empty: $out"; ok=0; }
! grep -q '"warning_text"' "$TMP/out" || { note "p1 200: a warning_text: $out"; ok=0; }
done_case $ok

# ---- map: the count column, 0 at 200 bar and 2 at 2000 bar --------------------------
run map --p1 200:2000:2 --q1 20:30:2 --step 5 --no-plots --quiet -o "$TMP/map"
ok=1
[ "$rc" -eq 0 ] || { note "map: exit $rc: $err"; ok=0; }
awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; if (!c["warnings"]) exit 1; next }
         $c["p1_bar"] + 0 == 200 && $c["warnings"] != 0 { exit 1 }
         $c["p1_bar"] + 0 == 2000 && $c["warnings"] != 2 { exit 1 }
         { n++ } END { exit n != 4 }' "$TMP/map/map.csv" ||
    { note "map.csv: warnings column wrong: $(cat "$TMP/map/map.csv" 2>/dev/null | cut -c1-300)"; ok=0; }
done_case $ok

# ---- compare: the flag per row ------------------------------------------------------
printf 'q1_lpm,p1_bar,q2_lpm,p2_bar\n20,200,5.7,470\n20,2000,5,2900\n' >"$TMP/bench.csv"
run compare --measured "$TMP/bench.csv" -o "$TMP/cmp"
ok=1
[ "$rc" -eq 0 ] || { note "compare: exit $rc: $err"; ok=0; }
awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; if (!c["outside_fit_range"]) exit 1; next }
         NR == 2 && $c["outside_fit_range"] != "false" { exit 1 }
         NR == 3 && $c["outside_fit_range"] != "true" { exit 1 }' "$TMP/cmp/compare.csv" ||
    { note "compare.csv: outside_fit_range wrong: $(cat "$TMP/cmp/compare.csv" 2>/dev/null)"; ok=0; }
done_case $ok

cli_test_finish
