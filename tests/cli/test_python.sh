#!/usr/bin/env bash
# The Python package (python/camboost) over the build tree's shared library:
# python/tests/test_camboost.py (its values against the CLI's --json, design
# keys, errors, calculators, the README example), test_studies.py (sweep,
# optimize, evaluate, calibrate, compare, diff against the CLI's --json and
# files) and test_numpy.py (results as numpy arrays), run twice: with python3 and numpy hidden (the standard
# library only: columns are lists), and with an interpreter that has numpy
# (/usr/bin/python3 first; the numpy part is skipped, said so, when none
# has it); then the package as installed into a temporary prefix, finding
# the installed library by itself and solving the same point as the
# installed CLI. Skipped (exit 0) only when python3 is absent.
set -u
. "$(dirname "$0")/lib.sh"
cli_test_init python "$@"

if ! command -v python3 >/dev/null; then
    echo "python: SKIPPED: python3 not found (the Python package is not tested)"
    exit 0
fi
SRC=$(cd "$SRC" && pwd)
BUILD=$(dirname "$BIN")
LIB=$BUILD/libcamboost.so.0
[ -e "$LIB" ] || { echo "python: no shared library $LIB (build the default target)" >&2; exit 1; }
# a sanitizer build's library cannot be loaded into python3 without its runtime
if grep -q '^CAMBOOST_SANITIZE:BOOL=ON' "$BUILD/CMakeCache.txt" 2>/dev/null; then
    asan=$(gcc -print-file-name=libasan.so 2>/dev/null)
    ubsan=$(gcc -print-file-name=libubsan.so 2>/dev/null)
    export LD_PRELOAD="$asan $ubsan"
    export ASAN_OPTIONS=detect_leaks=0
fi

# ---- the unit tests, with the build tree's library ---------------------------------
# unittests NAME PYTHON [PATH...] [VAR=VALUE...]: python/tests/test_camboost.py
# and test_numpy.py with interpreter PYTHON, PATH first on its module path
unittests() {
    local name=$1 py=$2 path="" ok=1
    shift 2
    while [ $# -gt 0 ] && [ "${1#*=}" = "$1" ]; do path=$path$1:; shift; done
    if ! (cd "$TMP" && env CAMBOOST_LIB="$LIB" CAMBOOST_CLI="$BIN" CAMBOOST_SOURCE="$SRC" \
            PYTHONPATH="$path$SRC/python/tests:$SRC/python" PYTHONDONTWRITEBYTECODE=1 "$@" \
            "$py" -m unittest -v test_camboost test_studies test_numpy) >"$TMP/unittest-$name.log" 2>&1; then
        note "python/tests with $py ($name) failed:"
        cat "$TMP/unittest-$name.log" >&2
        ok=0
    fi
    local skipped
    skipped=$(sed -n 's/^OK (skipped=\([0-9]*\))$/\1/p' "$TMP/unittest-$name.log")
    echo "$name ($py): $(grep -E '^Ran [0-9]+ tests' "$TMP/unittest-$name.log"), ${skipped:-0} skipped"
    done_case $ok
}
# the standard-library path: python3 with numpy hidden (a module that fails
# to import in its place), so that the columns are lists
mkdir -p "$TMP/no-numpy/numpy"
echo 'raise ImportError("numpy hidden by test_python.sh")' >"$TMP/no-numpy/numpy/__init__.py"
unittests lists python3 "$TMP/no-numpy"
# the numpy path: the first interpreter that has numpy (Debian's python3-numpy
# is for /usr/bin/python3, which need not be the python3 on PATH)
numpy_py=""
for py in /usr/bin/python3 "$(command -v python3)"; do
    if [ -x "$py" ] && "$py" -c 'import numpy' 2>/dev/null; then numpy_py=$py; break; fi
done
if [ -n "$numpy_py" ]; then
    unittests numpy "$numpy_py" CAMBOOST_EXPECT_NUMPY=1
else
    echo "python: numpy part SKIPPED: no python3 with numpy (Debian: python3-numpy)"
fi

# ---- the installed package finds the installed library ---------------------------
PREFIX=$TMP/prefix
ok=1
if ! cmake --install "$BUILD" --prefix "$PREFIX" >"$TMP/install.log" 2>&1; then
    note "cmake --install failed: $(tail -5 "$TMP/install.log")"
    ok=0
fi
pkg=$PREFIX/lib/python3/dist-packages
[ -f "$pkg/camboost/__init__.py" ] || { note "not installed: $pkg/camboost/__init__.py"; ok=0; }
[ -f "$pkg/camboost/_install.py" ] || { note "not installed: $pkg/camboost/_install.py"; ok=0; }
done_case $ok
ok=1
py_out=$(cd / && env -u CAMBOOST_LIB -u CAMBOOST_DATADIR PYTHONPATH=$pkg PYTHONDONTWRITEBYTECODE=1 python3 -c '
import camboost, camboost._native as n
print(n.LIB_PATH)
print("%.10g" % camboost.Design.reference().point(p1_bar=200, q1_lpm=20).p2_bar)
print(camboost.data_path("designs/reference.ini"))' 2>&1)
lib_used=$(sed -n 1p <<<"$py_out")
py_p2=$(sed -n 2p <<<"$py_out")
data=$(sed -n 3p <<<"$py_out")
case $lib_used in
    "$PREFIX"/*) ;;
    *) note "installed package loaded '$lib_used', not the library in $PREFIX ($py_out)"; ok=0 ;;
esac
cli_p2=$(cd / && env -u CAMBOOST_DATADIR "$PREFIX/bin/camboost" point --p1 200 --q1 20 --json |
    sed -n 's/^ *"p2_bar": \([-0-9.eE+]*\),\{0,1\}$/\1/p')
[ -n "$cli_p2" ] && [ "$py_p2" = "$cli_p2" ] ||
    { note "installed package p2 '$py_p2', installed CLI '$cli_p2'"; ok=0; }
case $data in
    "$PREFIX"/share/camboost/designs/reference.ini) ;;
    *) note "installed package finds its data at '$data', not in $PREFIX"; ok=0 ;;
esac
done_case $ok

cli_test_finish
