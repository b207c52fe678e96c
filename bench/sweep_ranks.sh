#!/usr/bin/env bash
# Sweep throughput across processes (make bench): the same 480-design Latin
# hypercube as one process on 1 and 2 threads, then under `mpirun -n 2` and
# `-n 3` (rank 0 hands out designs, writes, and evaluates designs between
# messages: N ranks are N evaluators), each on 1 thread. Prints designs per second and checks
# that every run wrote the same sweep.csv. Skipped without mpirun or an MPI
# build. Wall times on a shared machine: read them as orders of magnitude.
set -u
BIN=${1:?usage: sweep_ranks.sh BIN SRC}
SRC=${2:?usage: sweep_ranks.sh BIN SRC}
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
sed -e 's/^samples = .*/samples = 480/' -e 's/^step_deg = .*/step_deg = 1/' "$SRC/examples/sweep.ini" >"$TMP/s.ini"
n=480
echo
echo "sweep across processes (480-design LHS of examples/sweep.ini at 1 deg, 2 duty points)"
run() { # label, output dir, threads, launcher...
    local label=$1 out=$2 threads=$3
    shift 3
    local t0 t1
    t0=$(date +%s.%N)
    if ! "$@" "$BIN" sweep -c "$TMP/s.ini" -o "$out" --threads "$threads" --quiet --no-plots \
        >"$TMP/log" 2>&1; then
        echo "  $label: failed: $(head -c 300 "$TMP/log")"
        return 1
    fi
    t1=$(date +%s.%N)
    awk -v a="$t0" -v b="$t1" -v n=$n -v l="$label" \
        'BEGIN { printf "  %-22s %8.1f designs/s  %8.2f ms per design (wall)\n", l, n / (b - a), 1e3 * (b - a) / n }'
}
run "1 process, 1 thread" "$TMP/t1" 1 env
run "1 process, 2 threads" "$TMP/t2" 2 env
if ! command -v mpirun >/dev/null 2>&1 || ! ldd "$BIN" | grep -q libmpi; then
    echo "  (no mpirun or no MPI build: the MPI figures are skipped)"
    exit 0
fi
root=()
[ "$(id -u)" = 0 ] && root=(--allow-run-as-root)
for np in 2 3; do
    run "mpirun -n $np (1 thread)" "$TMP/m$np" 1 mpirun -n $np "${root[@]}" --oversubscribe && {
        cmp -s "$TMP/t1/sweep.csv" "$TMP/m$np/sweep.csv" ||
            echo "  mpirun -n $np: sweep.csv DIFFERS from the one-process run"
    }
done
cmp -s "$TMP/t1/sweep.csv" "$TMP/t2/sweep.csv" || echo "  2 threads: sweep.csv DIFFERS from 1 thread"
