#!/usr/bin/env bash
# camboost sweep: a design of experiments over design keys. The rows are a
# function of the design index alone, so sweep.csv must be the same bytes
# with 1 and 2 threads and on 2 MPI ranks (mpirun, when the tool is built
# with MPI and mpirun is there); a run stopped part-way and resumed from its
# journal gives the same bytes as an uninterrupted run, and a journal of
# another study is refused; an infeasible design is a row with its reason;
# bad sweep files exit 2 naming the file, line and key.
#
#   bash tests/cli/test_sweep.sh CAMBOOST_BINARY SOURCE_DIR
set -u
. "$(dirname "$0")/lib.sh"
cli_test_init test_sweep "$@"

# 2 strokes x 2 pistons x 3 heads x 2 feet = 24 designs, a coarse step: a
# few seconds even under valgrind; the 10 mm head is below either foot
cat >"$TMP/s.ini" <<'EOF'
[sweep]
method = factorial
step_deg = 4
[vary]
cam.stroke_mm = 6,10
machine.pistons = 3,5
piston.head_diameter_mm = 10,22,26
piston.foot_diameter_mm = 15,15.5
EOF

# ---- help ---------------------------------------------------------------------
run sweep --help
ok=1
[ "$rc" -eq 0 ] && grep -q "usage: camboost sweep" "$TMP/out" || { note "sweep --help: exit $rc"; ok=0; }
done_case $ok

# ---- threads: the same bytes ----------------------------------------------------
run sweep -c "$TMP/s.ini" -o "$TMP/t1" --threads 1 --quiet --no-plots --json
ok=1
[ "$rc" -eq 0 ] || { note "sweep --threads 1: exit $rc: $err"; ok=0; }
rows=$(($(wc -l <"$TMP/t1/sweep.csv") - 1))
[ "$rows" -eq 24 ] || { note "sweep.csv has $rows rows, want 24 (2 x 2 x 3 x 2)"; ok=0; }
head -1 "$TMP/t1/sweep.csv" | grep -q '^index,cam.stroke_mm,machine.pistons,piston.head_diameter_mm,piston.foot_diameter_mm,status,reason,' ||
    { note "sweep.csv header: $(head -1 "$TMP/t1/sweep.csv")"; ok=0; }
grep -q '"designs": 24' "$TMP/out" || { note "JSON lacks designs 24: $out"; ok=0; }
[ -f "$TMP/t1/effects.csv" ] && [ -f "$TMP/t1/sensitivity.csv" ] || { note "no effects.csv / sensitivity.csv"; ok=0; }
[ ! -e "$TMP/t1/sweep.journal" ] || { note "the journal is left after a complete run"; ok=0; }
done_case $ok

# an infeasible design (head 10 mm below the 15 mm foot) is a row with its reason
ok=1
n_inf=$(grep -c ',infeasible,' "$TMP/t1/sweep.csv")
[ "$n_inf" -eq 8 ] || { note "$n_inf infeasible rows, want the 8 with a 10 mm head"; ok=0; }
grep ',10,15,infeasible,' "$TMP/t1/sweep.csv" | grep -q 'foot_diameter_mm' ||
    { note "the infeasible row does not name foot_diameter_mm: $(grep -m1 infeasible "$TMP/t1/sweep.csv")"; ok=0; }
done_case $ok

run sweep -c "$TMP/s.ini" -o "$TMP/t2" --threads 2 --quiet --no-plots
ok=1
[ "$rc" -eq 0 ] || { note "sweep --threads 2: exit $rc: $err"; ok=0; }
cmp -s "$TMP/t1/sweep.csv" "$TMP/t2/sweep.csv" || { note "sweep.csv differs between 1 and 2 threads"; ok=0; }
cmp -s "$TMP/t1/effects.csv" "$TMP/t2/effects.csv" || { note "effects.csv differs between 1 and 2 threads"; ok=0; }
done_case $ok

# ---- resume: a run stopped after some designs, then resumed ------------------------
# A run whose sweep.csv cannot be written (a directory in its place) fails at
# the end and keeps its journal; cut to its first 7 designs and a torn line
# (what a killed run leaves), --resume must evaluate the rest and give the
# uninterrupted run's bytes.
mkdir -p "$TMP/r/sweep.csv"
run sweep -c "$TMP/s.ini" -o "$TMP/r" --threads 2 --quiet --no-plots
ok=1
[ "$rc" -eq 1 ] || { note "a sweep.csv directory: exit $rc, want 1"; ok=0; }
[ -f "$TMP/r/sweep.journal" ] || { note "no journal kept by the failed run"; ok=0; }
[ "$(wc -l <"$TMP/r/sweep.journal")" -eq 25 ] || { note "journal: $(wc -l <"$TMP/r/sweep.journal") lines, want 25"; ok=0; }
rmdir "$TMP/r/sweep.csv"
head -8 "$TMP/r/sweep.journal" >"$TMP/j" && head -c 40 <(sed -n 9p "$TMP/r/sweep.journal") >>"$TMP/j"
mv "$TMP/j" "$TMP/r/sweep.journal"
run sweep -c "$TMP/s.ini" -o "$TMP/r" --threads 2 --quiet --no-plots --resume --json
[ "$rc" -eq 0 ] || { note "--resume: exit $rc: $err"; ok=0; }
grep -q '"resumed": 7' "$TMP/out" || { note "--resume did not take the 7 journalled designs: $(grep resumed "$TMP/out")"; ok=0; }
cmp -s "$TMP/t1/sweep.csv" "$TMP/r/sweep.csv" || { note "resumed sweep.csv differs from the full run"; ok=0; }
done_case $ok

# a real interruption: SIGKILL once a few designs are journalled, then
# --resume. The study is long enough (48 designs at 0.25 deg, about half a
# second on one core, minutes under valgrind) that a 10 ms poll always
# finds it running; a run that still ends first is a failure, not a skip.
ok=1
sed -e 's/^step_deg = 4$/step_deg = 0.25/' "$TMP/s.ini" >"$TMP/fine.ini"
printf 'machine.lobes = 4,6\n' >>"$TMP/fine.ini"
"${CB_MEMCHECK[@]}" "$BIN" sweep -c "$TMP/fine.ini" -o "$TMP/k" --threads 1 --quiet --no-plots >/dev/null 2>&1 &
pid=$!
journalled=0
for _ in $(seq 1 6000); do
    [ -f "$TMP/k/sweep.journal" ] && journalled=$(wc -l <"$TMP/k/sweep.journal")
    [ "$journalled" -ge 4 ] && break
    kill -0 $pid 2>/dev/null || break
    sleep 0.01
done
killed=0
kill -0 $pid 2>/dev/null && kill -KILL $pid 2>/dev/null && killed=1
wait $pid 2>/dev/null
left=$(cat "$TMP/k/sweep.journal" 2>/dev/null | wc -l)
if [ $killed -eq 1 ]; then
    run sweep -c "$TMP/fine.ini" -o "$TMP/k" --threads 2 --quiet --no-plots --resume --json
    [ "$rc" -eq 0 ] || { note "--resume after SIGKILL: exit $rc: $err"; ok=0; }
    # the designs the journal held at the kill are taken, not evaluated again
    [ "$left" -ge 2 ] || { note "the killed run's journal holds $left lines (want >= 2: it was killed after 4)"; ok=0; }
    grep -q '"resumed": 0,' "$TMP/out" && { note "--resume after SIGKILL resumed nothing"; ok=0; }
    run sweep -c "$TMP/fine.ini" -o "$TMP/k2" --threads 2 --quiet --no-plots
    cmp -s "$TMP/k/sweep.csv" "$TMP/k2/sweep.csv" || { note "sweep.csv after kill + resume differs from a full run"; ok=0; }
else
    note "the 48-design sweep ended before the kill (journal: $journalled lines): nothing was interrupted"
    ok=0
fi
done_case $ok

# a journal of another study is refused
ok=1
mkdir -p "$TMP/x/sweep.csv"
run sweep -c "$TMP/s.ini" -o "$TMP/x" --quiet --no-plots
rmdir "$TMP/x/sweep.csv"
sed 's/^step_deg = 4$/step_deg = 5/' "$TMP/s.ini" >"$TMP/other.ini"
run sweep -c "$TMP/other.ini" -o "$TMP/x" --quiet --no-plots --resume
expect_usage_error "resume of another study" "sweep.journal" "another study"

# ---- MPI: the same bytes on 2 ranks ----------------------------------------------
case $(basename "$BIN") in
*memcheck*) echo "test_sweep: MPI part skipped under memcheck (valgrind under mpirun is not checked here)" ;;
*)
    if ! command -v mpirun >/dev/null 2>&1; then
        echo "test_sweep: MPI part skipped: no mpirun"
    elif ! ldd "$BIN" 2>/dev/null | grep -q 'libmpi'; then
        echo "test_sweep: MPI part skipped: camboost built without MPI (CAMBOOST_MPI=OFF)"
    else
        ok=1
        as_root=()
        [ "$(id -u)" -eq 0 ] && as_root=(--allow-run-as-root)
        # Open MPI does not free its own allocations at MPI_Finalize (its
        # operation tables, its plugins): in a sanitizer build LeakSanitizer
        # would fail the run on them, so leak checking is off for the ranks
        # here (camboost's own leaks are checked by the serial runs above)
        ASAN_OPTIONS="${ASAN_OPTIONS:+$ASAN_OPTIONS:}detect_leaks=0" \
            timeout 120 mpirun "${as_root[@]}" --oversubscribe -x ASAN_OPTIONS -n 2 \
            "$BIN" sweep -c "$TMP/s.ini" -o "$TMP/m" --threads 1 --quiet --no-plots --json \
            >"$TMP/mout" 2>"$TMP/merr"
        mrc=$?
        [ $mrc -eq 0 ] || { note "mpirun -n 2: exit $mrc: $(head -5 "$TMP/merr")"; ok=0; }
        grep -q '"ranks": 2' "$TMP/mout" || { note "mpirun -n 2: not 2 ranks: $(grep ranks "$TMP/mout")"; ok=0; }
        cmp -s "$TMP/t1/sweep.csv" "$TMP/m/sweep.csv" || { note "sweep.csv differs on 2 MPI ranks"; ok=0; }
        done_case $ok
    fi
    ;;
esac

# ---- bad sweep files -----------------------------------------------------------
printf '[sweep]\nmethod = factorial\nstep = 2\n[vary]\ncam.stroke_mm = 6,8\n' >"$TMP/b1.ini"
run sweep -c "$TMP/b1.ini" -o "$TMP/b"
expect_usage_error "unknown key" "b1.ini:3" "unknown key 'step'" "step_deg"

printf '[sweep]\nmethod = factorial\n[vary]\ncam.stroke_mm = 6:8\n' >"$TMP/b2.ini"
run sweep -c "$TMP/b2.ini" -o "$TMP/b"
expect_usage_error "factorial without levels" "b2.ini:4" "cam.stroke_mm" "levels"

printf '[sweep]\nmethod = lhs\n[vary]\ncam.stroke_mm = 6:800\n' >"$TMP/b3.ini"
run sweep -c "$TMP/b3.ini" -o "$TMP/b"
expect_usage_error "value out of range" "b3.ini:4" "cam.stroke_mm" "allowed range"

printf '[sweep]\nmethod = lhs\n[vary]\nstroke_mm = 6:8\n' >"$TMP/b4.ini"
run sweep -c "$TMP/b4.ini" -o "$TMP/b"
expect_usage_error "[vary] key without a section" "b4.ini:4" "stroke_mm" "section.key"

printf '[sweep]\nmethod = lhs\n[vary]\ncam.strok_mm = 6:8\n' >"$TMP/b5.ini"
run sweep -c "$TMP/b5.ini" -o "$TMP/b"
expect_usage_error "unknown design key" "b5.ini:4" "strok_mm" "did you mean 'stroke_mm'"

run sweep -o "$TMP/b"
expect_usage_error "no -c" "-c SWEEP.ini"
ok=1
[ ! -e "$TMP/b" ] || { note "a refused sweep file created the output directory"; ok=0; }
done_case $ok

cli_test_finish
