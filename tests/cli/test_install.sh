#!/usr/bin/env bash
# Install and find: the build installed into a temporary prefix (staged with
# DESTDIR, then moved, so the tree must be relocatable) holds everything in
# its place and nothing outside the prefix; the installed CLI runs from
# anywhere; a small consumer program built against the installed tree, with
# pkg-config (shared, and static with --static) and with a CMake project
# using find_package(camboost), solves the paper's reference point to the
# CLI's p2, reports the header's version, and finds the shipped data inside
# the prefix (camboost/datadir.h).
set -u
. "$(dirname "$0")/lib.sh"
cli_test_init install "$@"

BUILD=$(dirname "$BIN")
STAGE=$TMP/stage
PREFIX=$TMP/prefix
WORK=$TMP/work
mkdir -p "$WORK"
# a sanitizer build's library needs its runtime in whatever links it
SAN=""
if grep -q '^CAMBOOST_SANITIZE:BOOL=ON' "$BUILD/CMakeCache.txt" 2>/dev/null; then
    SAN="-fsanitize=address,undefined -fno-sanitize-recover=all"
fi
CFLAGS_STRICT="-std=c17 -Wall -Wextra -Wpedantic -Werror"

# ---- install -------------------------------------------------------------------
ok=1
if ! DESTDIR=$STAGE cmake --install "$BUILD" --prefix "$PREFIX" >"$TMP/install.log" 2>&1; then
    note "cmake --install failed: $(tail -5 "$TMP/install.log")"
    ok=0
fi
done_case $ok
ok=1
outside=$(find "$STAGE" \( -type f -o -type l \) ! -path "$STAGE$PREFIX/*")
[ -z "$outside" ] || { note "installed outside the prefix: $outside"; ok=0; }
done_case $ok
mkdir -p "$(dirname "$PREFIX")"
mv "$STAGE$PREFIX" "$PREFIX" || exit 1
rm -rf "$STAGE"

libdir=$(dirname "$(find "$PREFIX" -name libcamboost.a | head -1)")
ok=1
for f in bin/camboost include/camboost/camboost.h include/camboost/version.h \
    include/camboost/datadir.h include/camboost/point.h \
    share/camboost/designs/reference.ini share/camboost/examples/bench_example.csv \
    share/camboost/examples/booster_point.c share/doc/camboost/README.md \
    share/doc/camboost/COPYING share/doc/camboost/model.md; do
    [ -f "$PREFIX/$f" ] || { note "not installed: $f"; ok=0; }
done
for f in libcamboost.a libcamboost.so libcamboost.so.0 pkgconfig/camboost.pc \
    cmake/camboost/camboostConfig.cmake cmake/camboost/camboostConfigVersion.cmake \
    cmake/camboost/camboostTargets.cmake; do
    [ -e "$libdir/$f" ] || { note "not installed: $libdir/$f"; ok=0; }
done
# the public headers and the generated version.h, nothing else
want=$(cd "$SRC/include/camboost" && { ls -- *.h; echo version.h; } | sort)
have=$(cd "$PREFIX/include/camboost" && ls | sort)
[ "$have" = "$want" ] || { note "installed headers differ from include/camboost: $(diff <(echo "$want") <(echo "$have") | grep '^[<>]' | tr '\n' ' ')"; ok=0; }
soname=$(readelf -d "$libdir/libcamboost.so" 2>/dev/null | sed -n 's/.*(SONAME).*\[\(.*\)\]/\1/p')
[ "$soname" = libcamboost.so.0 ] || { note "SONAME '$soname', want libcamboost.so.0"; ok=0; }
done_case $ok

# the API reference: installed when the build has it (make docs, or the
# target docs), every file of it; absent otherwise (a plain install needs no
# doxygen)
ok=1
api_build=$BUILD/docs/api/html
api_inst=$PREFIX/share/doc/camboost/api
if [ -f "$api_build/index.html" ]; then
    [ -f "$api_inst/index.html" ] || { note "the API reference of $api_build is not installed in share/doc/camboost/api"; ok=0; }
    missing=$(cd "$api_build" && find . -type f | while read -r f; do [ -f "$api_inst/$f" ] || echo "$f"; done | head -5)
    [ -z "$missing" ] || { note "API reference files not installed: $missing"; ok=0; }
    grep -q 'cb_point_solve' "$api_inst/index.html" "$api_inst"/*.html 2>/dev/null ||
        { note "the installed API reference does not document cb_point_solve"; ok=0; }
else
    [ ! -e "$api_inst" ] || { note "share/doc/camboost/api installed, but the build has no API reference"; ok=0; }
fi
done_case $ok

version=$(sed -n 's/^#define CAMBOOST_VERSION_STRING "\(.*\)"/\1/p' "$PREFIX/include/camboost/version.h")
dataprefix=$(cd "$PREFIX/share/camboost" && pwd -P)

# ---- the installed CLI, run from elsewhere ----------------------------------------
ok=1
cli_out=$(cd / && env -u CAMBOOST_DATADIR "$PREFIX/bin/camboost" --version 2>&1)
[ "$cli_out" = "camboost $version" ] || { note "installed camboost --version: '$cli_out', want 'camboost $version'"; ok=0; }
done_case $ok
json_p2() { sed -n 's/^ *"p2_bar": \([-0-9.eE+]*\),\{0,1\}$/\1/p'; }
ok=1
cli_p2=$(cd / && env -u CAMBOOST_DATADIR "$PREFIX/bin/camboost" point --p1 200 --q1 20 --json | json_p2)
ini_p2=$(cd / && env -u CAMBOOST_DATADIR "$PREFIX/bin/camboost" point --p1 200 --q1 20 --json \
    -d "$PREFIX/share/camboost/designs/reference.ini" | json_p2)
[ -n "$cli_p2" ] || { note "installed camboost point --json gave no p2_bar"; ok=0; }
# the shipped design file is the built-in reference
[ "$ini_p2" = "$cli_p2" ] || { note "installed designs/reference.ini gives p2 $ini_p2, built-in $cli_p2"; ok=0; }
done_case $ok

# ---- the consumer ---------------------------------------------------------------
cat >"$WORK/consumer.c" <<'EOF'
/* a program using an installed camboost */
#include <stdio.h>

#include <camboost/camboost.h>
#include <camboost/datadir.h>

int main(int argc, char **argv)
{
    cb_library_init();
    printf("version %s\nheader %s\n", cb_version(), CAMBOOST_VERSION_STRING);
    cb_design d;
    cb_design_reference(&d);
    cb_model *m;
    cb_error err;
    if (cb_model_create(&d, 1.0 * CB_DEG, &m, &err) != CB_OK) {
        fprintf(stderr, "%s\n", err.message);
        return 1;
    }
    cb_conditions c;
    cb_conditions_default(&c);
    c.p1 = 200 * CB_BAR;
    c.q1 = 20 * CB_LPM;
    cb_point p;
    const cb_status st = cb_point_solve(m, &c, &p, NULL, &err);
    cb_model_free(m);
    if (st != CB_OK) {
        fprintf(stderr, "%s\n", err.message);
        return 1;
    }
    printf("p2_bar %.10g\n", p.p2 / CB_BAR);
    printf("datadir %s\n", cb_data_dir());
    for (int i = 1; i < argc; i++) {
        char path[4096];
        if (cb_data_path(argv[i], path, sizeof path, &err) == CB_OK)
            printf("path %s\n", path);
        else
            printf("error %d %s\n", (int)err.status, err.message);
    }
    return 0;
}
EOF
mkdir -p "$TMP/alt/examples"
echo "p1_bar,q1_lpm,p2_bar,q2_lpm" >"$TMP/alt/examples/bench_example.csv"
altdir=$(cd "$TMP/alt" && pwd -P)

# check_consumer NAME EXE [ENV...]: run EXE from / (no CAMBOOST_DATADIR) and
# check its version, p2 and data paths, then with CAMBOOST_DATADIR set
check_consumer() {
    local name=$1 exe=$2 ok=1 o
    shift 2
    if ! o=$(cd / && env -u CAMBOOST_DATADIR "$@" "$exe" examples/bench_example.csv \
        examples/no_such_file.csv 2>&1); then
        note "$name: the consumer failed: $o"
        done_case 0
        return
    fi
    field() { sed -n "s/^$1 //p" <<<"$o"; }
    [ "$(field version)" = "$version" ] || { note "$name: cb_version() '$(field version)', installed header $version"; ok=0; }
    [ "$(field header)" = "$version" ] || { note "$name: CAMBOOST_VERSION_STRING '$(field header)', want $version"; ok=0; }
    awk -v a="$(field p2_bar)" -v b="$cli_p2" 'BEGIN { d = a - b; if (d < 0) d = -d; exit !(b > 0 && d <= 1e-9 * b) }' ||
        { note "$name: p2 $(field p2_bar) bar, the installed CLI's $cli_p2"; ok=0; }
    [ "$(field datadir)" = "$dataprefix" ] || { note "$name: cb_data_dir() '$(field datadir)', want $dataprefix"; ok=0; }
    [ "$(sed -n 1p <<<"$(field path)")" = "$dataprefix/examples/bench_example.csv" ] ||
        { note "$name: cb_data_path(examples/bench_example.csv) '$(field path)', want it in $dataprefix"; ok=0; }
    # CB_ERR_FILE (-4), naming the file
    case $(field error) in "-4 "*no_such_file.csv*) ;; *) note "$name: missing data file: '$(field error)'"; ok=0 ;; esac
    # CAMBOOST_DATADIR first; a file it lacks falls through to the prefix
    o=$(cd / && env CAMBOOST_DATADIR="$altdir" "$@" "$exe" examples/bench_example.csv \
        designs/reference.ini 2>&1)
    [ "$(field datadir)" = "$altdir" ] || { note "$name: with CAMBOOST_DATADIR, cb_data_dir() '$(field datadir)'"; ok=0; }
    [ "$(field path | tr '\n' ' ')" = "$altdir/examples/bench_example.csv $dataprefix/designs/reference.ini " ] ||
        { note "$name: with CAMBOOST_DATADIR, cb_data_path gave '$(field path | tr '\n' ' ')'"; ok=0; }
    done_case $ok
}
needs_shared() { readelf -d "$1" 2>/dev/null | grep -q 'NEEDED.*\[libcamboost\.so\.0\]'; }

# pkg-config, shared library
export PKG_CONFIG_PATH=$libdir/pkgconfig
ok=1
pc_cflags=$(pkg-config --cflags camboost) && pc_libs=$(pkg-config --libs camboost) ||
    { note "pkg-config camboost failed"; ok=0; }
[ "$(pkg-config --modversion camboost)" = "$version" ] || { note "pkg-config --modversion: $(pkg-config --modversion camboost)"; ok=0; }
case " $pc_cflags " in *" -I$PREFIX/include "*) ;; *) note "pkg-config --cflags '$pc_cflags' lacks -I$PREFIX/include"; ok=0 ;; esac
# shellcheck disable=SC2086
cc $CFLAGS_STRICT $SAN -o "$WORK/consumer_pc" "$WORK/consumer.c" $pc_cflags $pc_libs \
    >"$TMP/cc.log" 2>&1 || { note "cc with pkg-config: $(cat "$TMP/cc.log")"; ok=0; }
needs_shared "$WORK/consumer_pc" || { note "the pkg-config consumer does not load libcamboost.so.0"; ok=0; }
done_case $ok
[ $ok -eq 1 ] && check_consumer pkg-config "$WORK/consumer_pc" LD_LIBRARY_PATH="$libdir"

# pkg-config --static: the static library with everything it needs, in a
# program installed beside the CLI (which is linked the same way)
mkdir -p "$WORK/static"
ln -s "$libdir/libcamboost.a" "$WORK/static/libcamboost.a"
ok=1
# shellcheck disable=SC2086
cc $CFLAGS_STRICT $SAN -o "$PREFIX/bin/consumer_static" "$WORK/consumer.c" -L"$WORK/static" \
    $(pkg-config --static --cflags --libs camboost) >"$TMP/cc.log" 2>&1 ||
    { note "cc with pkg-config --static: $(cat "$TMP/cc.log")"; ok=0; }
[ $ok -eq 0 ] || ! needs_shared "$PREFIX/bin/consumer_static" || { note "the static consumer loads libcamboost.so.0"; ok=0; }
done_case $ok
[ $ok -eq 1 ] && check_consumer "pkg-config --static" "$PREFIX/bin/consumer_static"
rm -f "$PREFIX/bin/consumer_static"

# CMake: find_package(camboost), both targets
mkdir -p "$WORK/cmake"
cat >"$WORK/cmake/CMakeLists.txt" <<'EOF'
cmake_minimum_required(VERSION 3.25)
project(consumer LANGUAGES C)
set(CMAKE_C_STANDARD 17)
find_package(camboost 0.1 REQUIRED)
add_executable(consumer ../consumer.c)
target_link_libraries(consumer PRIVATE camboost::camboost)
add_executable(consumer_static ../consumer.c)
target_link_libraries(consumer_static PRIVATE camboost::camboost_static)
EOF
ok=1
if ! cmake -S "$WORK/cmake" -B "$WORK/cmake/build" -DCMAKE_PREFIX_PATH="$PREFIX" \
    -DCMAKE_BUILD_TYPE=Release -DCMAKE_C_FLAGS="-Wall -Wextra -Wpedantic -Werror $SAN" \
    -DCMAKE_EXE_LINKER_FLAGS="$SAN" >"$TMP/cmake.log" 2>&1 ||
    ! cmake --build "$WORK/cmake/build" >>"$TMP/cmake.log" 2>&1; then
    note "CMake consumer: $(tail -20 "$TMP/cmake.log")"
    ok=0
fi
found=$(sed -n 's/^camboost_DIR:PATH=//p' "$WORK/cmake/build/CMakeCache.txt" 2>/dev/null)
[ "$found" = "$libdir/cmake/camboost" ] || { note "find_package found camboost in '$found', want $libdir/cmake/camboost"; ok=0; }
[ $ok -eq 0 ] || needs_shared "$WORK/cmake/build/consumer" || { note "camboost::camboost does not load libcamboost.so.0"; ok=0; }
[ $ok -eq 0 ] || ! needs_shared "$WORK/cmake/build/consumer_static" || { note "camboost::camboost_static loads libcamboost.so.0"; ok=0; }
done_case $ok
# the build tree's RPATH finds the library: no LD_LIBRARY_PATH
[ $ok -eq 1 ] && check_consumer find_package "$WORK/cmake/build/consumer"
if [ $ok -eq 1 ]; then
    # outside the prefix the static one finds no data beside itself: only
    # the numbers are checked
    o=$(cd / && "$WORK/cmake/build/consumer_static" 2>&1)
    ok=1
    [ "$(sed -n 's/^version //p' <<<"$o")" = "$version" ] || { note "camboost::camboost_static: $o"; ok=0; }
    [ "$(sed -n 's/^p2_bar //p' <<<"$o")" = "$(sed -n 's/^p2_bar //p' <<<"$(cd / && "$WORK/cmake/build/consumer")")" ] ||
        { note "camboost::camboost_static: p2 differs from the shared library's: $o"; ok=0; }
    done_case $ok
fi

cli_test_finish
