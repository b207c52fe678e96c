#!/usr/bin/env bash
# camboost outputs are never clobbered, never half-written, never silently
# lost, through the real CLI:
#   - a symbolic link target is written through (the link stays, the file it
#     names is replaced); a link to a missing file, a directory, a device, a
#     FIFO and a socket are refused with exit 1 naming the path and what it
#     is, and are left as they were (never replaced by a regular file);
#   - a write error on standard output (/dev/full) is exit 1 with a message,
#     for every command;
#   - a directory being written by another camboost run is refused, naming
#     the run's pid, and nothing is written into it (every command that
#     writes a directory: map, ripple, compare, simulate, diff, run, point
#     --plot-losses);
#   - SIGINT or SIGTERM during a map run leaves no .partial file and no
#     empty picture.
#
#   bash tests/cli/test_outputs.sh CAMBOOST_BINARY SOURCE_DIR
#
# Uses bash, timeout, flock (util-linux), find, cmp, mkfifo.
set -u
. "$(dirname "$0")/lib.sh"
cli_test_init outputs "$@"

# expect_write_refused NAME PATH KIND CMD...: exit 1, one line naming PATH
# and KIND, nothing on stdout
expect_write_refused() {
    local name=$1 path=$2 kind=$3 ok=1
    shift 3
    timeout 20 "$BIN" "$@" >"$TMP/out" 2>"$TMP/err"
    rc=$?
    err=$(cat "$TMP/err")
    [ "$rc" -eq 1 ] || { note "$name: exit $rc, want 1 (stderr: $err)"; ok=0; }
    [ ! -s "$TMP/out" ] || { note "$name: stdout not empty"; ok=0; }
    grep -qF -- "$path" "$TMP/err" || { note "$name: stderr does not name $path: $err"; ok=0; }
    grep -qF -- "$kind" "$TMP/err" || { note "$name: stderr lacks '$kind': $err"; ok=0; }
    done_case $ok
}

no_partials() { [ -z "$(find "$1" -name '*.partial*' 2>/dev/null)" ]; }

# ---- symbolic links ---------------------------------------------------------
mkdir "$TMP/real"
echo old >"$TMP/real/kin.csv"
ln -s real/kin.csv "$TMP/link.csv"
run kinematics --step 5 -o "$TMP/link.csv"
ok=1
[ "$rc" -eq 0 ] || { note "kinematics -o link: exit $rc: $err"; ok=0; }
[ -L "$TMP/link.csv" ] || { note "kinematics -o link: the link was replaced"; ok=0; }
head -1 "$TMP/real/kin.csv" | grep -q '^theta_deg,' || { note "kinematics -o link: target not written"; ok=0; }
no_partials "$TMP" || { note "kinematics -o link: partial file left"; ok=0; }
done_case $ok

# a point's angle table through a link into another directory
ln -s real/angles.csv "$TMP/angles_link.csv"
: >"$TMP/real/angles.csv"
run point --p1 200 --q1 20 --step 5 --angles "$TMP/angles_link.csv"
ok=1
[ "$rc" -eq 0 ] && [ -L "$TMP/angles_link.csv" ] && [ -s "$TMP/real/angles.csv" ] || {
    note "point --angles link: exit $rc, link or target wrong"; ok=0; }
done_case $ok

ln -s nowhere/missing.csv "$TMP/dangling.csv"
expect_write_refused "dangling link" "$TMP/dangling.csv" "symbolic link to a missing file" \
    kinematics --step 5 -o "$TMP/dangling.csv"
[ -L "$TMP/dangling.csv" ] && [ ! -e "$TMP/nowhere" ] || { note "dangling link: changed"; done_case 0; }

# ---- devices, FIFOs, sockets, directories --------------------------------------
expect_write_refused "kinematics -o /dev/null" /dev/null "a character device" \
    kinematics --step 5 -o /dev/null
[ -c /dev/null ] || { note "/dev/null is no longer a character device"; done_case 0; }
expect_write_refused "point --angles /dev/null" /dev/null "a character device" \
    point --p1 200 --q1 20 --step 5 --angles /dev/null
mkfifo "$TMP/fifo"
expect_write_refused "kinematics -o FIFO" "$TMP/fifo" "a FIFO" kinematics --step 5 -o "$TMP/fifo"
[ -p "$TMP/fifo" ] || { note "the FIFO was replaced"; done_case 0; }
ln -s fifo "$TMP/fifo_link"
expect_write_refused "kinematics -o link to a FIFO" "$TMP/fifo_link" "a FIFO" \
    kinematics --step 5 -o "$TMP/fifo_link"
mkdir "$TMP/adir"
expect_write_refused "kinematics -o DIR" "$TMP/adir" "a directory" kinematics --step 5 -o "$TMP/adir"
[ -z "$(ls -A "$TMP/adir")" ] || { note "kinematics -o DIR: wrote into it"; done_case 0; }
# a study's file that is a FIFO in its directory
mkdir "$TMP/m_fifo"
mkfifo "$TMP/m_fifo/map.csv"
expect_write_refused "map with map.csv a FIFO" "$TMP/m_fifo/map.csv" "a FIFO" \
    map --p1 100:200:2 --q1 10:20:2 --no-plots --quiet --step 5 -o "$TMP/m_fifo"
[ -p "$TMP/m_fifo/map.csv" ] && no_partials "$TMP/m_fifo" || { note "map FIFO: changed or partial left"; done_case 0; }
# a socket, when a Unix socket can be made here (bash cannot: skipped without python3)
if command -v python3 >/dev/null 2>&1 &&
    python3 -c 'import socket,sys; socket.socket(socket.AF_UNIX).bind(sys.argv[1])' "$TMP/sock" 2>/dev/null; then
    expect_write_refused "kinematics -o socket" "$TMP/sock" "a socket" kinematics --step 5 -o "$TMP/sock"
    [ -S "$TMP/sock" ] || { note "the socket was replaced"; done_case 0; }
fi
# a map output directory that is a file
echo x >"$TMP/plain"
run map --p1 100:200:2 --q1 10:20:2 --no-plots --quiet --step 5 -o "$TMP/plain"
ok=1
[ "$rc" -eq 1 ] && grep -qF "$TMP/plain" "$TMP/err" && [ "$(cat "$TMP/plain")" = x ] || {
    note "map -o FILE: exit $rc, $err"; ok=0; }
done_case $ok

# ---- standard output is an output: /dev/full is exit 1 with a message -------------
BENCH=$SRC/examples/bench_example.csv
full_cases=(
    "--help" "--version" "point --help" "map --help"
    "design" "design --json" "design --ini" "design --keys"
    "kinematics --step 5"
    "point --p1 200 --q1 20 --step 5" "point --p1 200 --q1 20 --step 5 --json"
    "map --p1 100:200:2 --q1 10:20:2 --no-plots --quiet --step 5 -o $TMP/full_map1"
    "map --p1 100:200:2 --q1 10:20:2 --no-plots --quiet --step 5 --json -o $TMP/full_map2"
    "calc oil --temp 50" "calc oil --temp 50 --json"
    "fields" "fields point"
    "ripple --no-plots -o $TMP/full_ripple" "ripple --no-plots --json -o $TMP/full_ripple2"
    "compare --measured $BENCH --no-plots --quiet -o $TMP/full_cmp"
    "run --no-plots --quiet --threads 1 -o $TMP/full_run"
    "simulate --p1 200 --q1 20 --step 5 --no-plots -o $TMP/full_sim"
    "simulate --p1 200 --q1 20 --step 5 --no-plots --json -o $TMP/full_sim2"
    "diff - -" "diff - - --json"
    "point --p1 200 --q1 20 --step 5 --plot-losses $TMP/full_losses"
)
for c in "${full_cases[@]}"; do
    # shellcheck disable=SC2086
    "$BIN" $c >/dev/full 2>"$TMP/err"
    rc=$?
    ok=1
    [ "$rc" -eq 1 ] || { note "$c > /dev/full: exit $rc, want 1"; ok=0; }
    grep -q '^camboost: ' "$TMP/err" || { note "$c > /dev/full: no message: $(cat "$TMP/err")"; ok=0; }
    done_case $ok
done

# ---- one output directory, one run at a time -------------------------------------
GRID=(--p1 100:300:3 --q1 10:30:3 --step 5 --quiet)
# a lock held by another process (the lock file names pid 4242)
mkdir "$TMP/held"
echo 4242 >"$TMP/held/.camboost.lock"
exec {lockfd}<"$TMP/held/.camboost.lock"
flock -n "$lockfd" || { note "cannot take the test lock"; done_case 0; }
for cmd in map ripple run compare simulate diff point; do
    case $cmd in
    map) args=(map "${GRID[@]}" --no-plots -o "$TMP/held") ;;
    ripple) args=(ripple --no-plots -o "$TMP/held") ;;
    run) args=(run --no-plots --quiet -o "$TMP/held") ;;
    compare) args=(compare --measured "$BENCH" --no-plots --quiet -o "$TMP/held") ;;
    simulate) args=(simulate --p1 200 --q1 20 --step 5 --no-plots -o "$TMP/held") ;;
    diff) args=(diff - - --p1 100:200:2 --q1 10:20:2 --no-plots --quiet -o "$TMP/held") ;;
    point) args=(point --p1 200 --q1 20 --step 5 --plot-losses "$TMP/held") ;;
    esac
    run "${args[@]}"
    ok=1
    [ "$rc" -eq 1 ] || { note "$cmd on a locked directory: exit $rc, want 1"; ok=0; }
    grep -qF "$TMP/held is in use by another camboost run (pid 4242)" "$TMP/err" || {
        note "$cmd on a locked directory: $err"; ok=0; }
    [ "$(ls -A "$TMP/held")" = .camboost.lock ] || { note "$cmd wrote into a locked directory: $(ls -A "$TMP/held")"; ok=0; }
    done_case $ok
done
exec {lockfd}<&-

# two camboost runs: the first one stopped while it writes its pictures; the
# second is refused naming the first's pid; the first then completes
# (no job control here: wait reports the exit, not the stop)
"$BIN" map "${GRID[@]}" -o "$TMP/shared" >"$TMP/first.out" 2>&1 &
first=$!
# the pid is written once the lock is held
for i in $(seq 1000); do
    [ -s "$TMP/shared/.camboost.lock" ] && break
    sleep 0.02
done
kill -STOP "$first"
run map "${GRID[@]}" --no-plots -o "$TMP/shared"
ok=1
[ "$rc" -eq 1 ] && grep -qF "$TMP/shared is in use by another camboost run (pid $first)" "$TMP/err" || {
    note "second map run: exit $rc, stderr: $err"; ok=0; }
kill -CONT "$first"
wait "$first"
frc=$?
[ "$frc" -eq 0 ] || { note "first map run: exit $frc: $(cat "$TMP/first.out")"; ok=0; }
[ ! -e "$TMP/shared/.camboost.lock" ] || { note "lock file left after the run"; ok=0; }
no_partials "$TMP/shared" || { note "shared: partial files left"; ok=0; }
run map "${GRID[@]}" --no-plots -o "$TMP/alone"
cmp -s "$TMP/shared/map.csv" "$TMP/alone/map.csv" || { note "shared map.csv differs from a run alone"; ok=0; }
done_case $ok

# ---- signals: no .partial file, no empty picture -------------------------------------
set -m # background jobs get SIGINT (not ignored as without job control)
# sig_during_pictures SIG: a map run is sent SIG while gnuplot renders
sig_during_pictures() {
    local sig=$1 d=$TMP/sig_$1 ok=1 i
    "$BIN" map "${GRID[@]}" -o "$d" >/dev/null 2>&1 &
    local pid=$!
    for i in $(seq 1000); do
        [ -n "$(find "$d" -name '*.png.partial-*' 2>/dev/null)" ] && break
        sleep 0.01
    done
    [ -n "$(find "$d" -name '*.partial-*' 2>/dev/null)" ] || { note "$sig: no picture being rendered seen"; ok=0; }
    kill -"$sig" "$pid"
    wait "$pid" 2>/dev/null
    local r=$?
    [ "$r" -gt 128 ] || { note "map killed by SIG$sig: exit $r, want death by the signal"; ok=0; }
    sleep 0.2 # a surviving gnuplot would write its file now
    no_partials "$d" || { note "SIG$sig: partial files left: $(find "$d" -name '*.partial*')"; ok=0; }
    [ -z "$(find "$d" -type f -empty ! -name gnuplot.log)" ] || { note "SIG$sig: empty files: $(find "$d" -type f -empty)"; ok=0; }
    [ ! -e "$d/.camboost.lock" ] || { note "SIG$sig: lock file left"; ok=0; }
    done_case $ok
}
# Under memcheck the tool runs inside valgrind, which delivers signals to it
# at its own points (and lets the gnuplot child finish first), so the timing
# these cases assert is valgrind's, not camboost's: they run in the plain and
# sanitizer builds, memcheck checks the same run for memory errors only.
case "$BIN" in
*camboost-memcheck) ;;
*)
    sig_during_pictures INT
    sig_during_pictures TERM
    ;;
esac

# SIGTERM while the map is being computed: nothing at all is written (a
# 100 x 100 map at 0.25 deg on one thread: about 2 s of computing on the
# development machine, so the signal at 0.5 s always lands before writing)
"$BIN" map --p1 50:400:100 --q1 2:80:100 --step 0.25 --quiet --threads 1 -o "$TMP/sig_compute" >/dev/null 2>&1 &
pid=$!
sleep 0.5
kill -TERM "$pid"
wait "$pid" 2>/dev/null
r=$?
ok=1
[ "$r" -gt 128 ] || { note "SIGTERM while computing: exit $r"; ok=0; }
[ ! -e "$TMP/sig_compute" ] || [ -z "$(find "$TMP/sig_compute" -type f)" ] || { note "SIGTERM while computing: files written"; ok=0; }
done_case $ok
set +m

cli_test_finish
