#!/usr/bin/env bash
# camboost calc: each sub-model calculator through the real CLI, against
# published or hand-computed values, plus its usage errors.
#
#   oil      the reference oil (ISO VG 46) reproduces its own data sheet: 46 cSt
#            at 40 degC, 6.8 cSt at 100 degC (the Walther fit passes through
#            both points) and 875 kg/m3 at 15 degC, 0 bar; 3 significant digits,
#            as a data sheet gives them.  -d reads another oil from a file.
#   bearing  SKF 32006 X (series 320 X, 30/55/17 mm, Y 1.4), Fr 2000 N,
#            Fa 1000 N, 573 r/min, 30 cSt: rolling 125.1, sliding 87.05, drag
#            3.641, total 215.8 N mm (the hand evaluation of the catalogue
#            formulas in tests/test_bearing.c, 4 significant digits, so 0.2 %).
#   orifice  well above Re_crit the drop is 1/2 rho xi (Q/A)^2, recomputed here
#            by awk from the printed density (0.5 %: the transition adds
#            1/(2 k^4), k = Re/Re_crit, far below that); --cd C equals
#            --xi 1/C^2; below Re_crit the drop is above the turbulent value.
#   overlap  two unit circles one radius apart: 2 pi/3 - sqrt(3)/2 = 1.22837
#            (MathWorld, Circle-Circle Intersection); a slot of length 0 is a
#            circle; a small circle inside a big one is fully open.
#   ring     eq. 12 is linear in dp: twice the dp, twice the leakage; the value
#            alpha dp nu^0.4 is recomputed from the printed viscosity.
#   Identities between printed values are checked at 1e-8: the JSON carries
#   10 significant digits.
#   errors   exit 2, nothing on stdout, one line on stderr naming the option,
#            the value and the range or the alternatives.
#
#   bash tests/cli/test_calc.sh CAMBOOST_BINARY SOURCE_DIR
#
# Uses only bash, grep and awk.
set -u

. "$(dirname "$0")/lib.sh"
cli_test_init calc "$@"

# expect_ok NAME PART...: exit 0, stderr empty, no nan/inf, every PART in stdout
expect_ok() {
    local name=$1 ok=1 part
    shift
    [ "$rc" -eq 0 ] || { note "$name: exit code $rc, want 0 (stderr: $err)"; ok=0; }
    [ -z "$err" ] || { note "$name: stderr not empty: $err"; ok=0; }
    if grep -qiwE 'nan|-?inf|infinity' "$TMP/out"; then note "$name: non-finite value printed"; ok=0; fi
    for part in "$@"; do
        grep -qF -- "$part" "$TMP/out" || { note "$name: stdout lacks \"$part\""; ok=0; }
    done
    done_case $ok
}

# jget KEY: the value of "KEY" in the JSON on stdout (one key per line, as
# the library's JSON writer indents it); empty if absent.
jget() {
    awk -v k="\"$1\":" '$1 == k { v = $2; sub(/,$/, "", v); print v; exit }' "$TMP/out"
}

# close_to NAME GOT WANT RELTOL: |got - want| <= reltol |want|
close_to() {
    if awk -v g="$2" -v w="$3" -v t="$4" 'BEGIN {
            if (g == "" || g == "null") exit 1
            d = g - w; if (d < 0) d = -d
            a = w < 0 ? -w : w
            exit !(d <= t * a) }'; then
        done_case 1
    else
        note "$1: got '$2', want $3 within $4 (relative)"
        done_case 0
    fi
}

# sig3 NAME GOT WANT: GOT rounded to 3 significant digits prints as WANT
sig3() {
    local r
    r=$(awk -v g="$2" 'BEGIN { if (g == "" || g == "null") print "missing"; else printf "%.3g", g }')
    if [ "$r" = "$3" ]; then done_case 1; else note "$1: got '$2' (3 s.d. '$r'), want $3"; done_case 0; fi
}

# ---- help ---------------------------------------------------------------
run calc --help
expect_ok "calc --help" "usage: camboost calc NAME" oil bearing orifice overlap ring
calcs=$(awk '/^calculators:/ { on = 1; next } on && /^  [a-z]/ { print $1 } on && /^$/ { exit }' "$TMP/out")
[ "$(echo $calcs)" = "oil bearing orifice overlap ring" ] || { note "calc --help lists '$(echo $calcs)'"; done_case 0; }
for c in $calcs; do
    run calc "$c" --help
    expect_ok "calc $c --help" "usage: camboost calc $c" "--json"
done

# ---- oil: the reference oil's data sheet ----------------------------------
run calc oil --temp 40 --json
expect_ok "oil 40 C" '"viscosity_cst"' '"dynamic_viscosity_mpas"' '"density_kgm3"' '"bulk_modulus_mpa"' '"temp_c"' '"p_bar"'
sig3 "oil viscosity at 40 C" "$(jget viscosity_cst)" 46
run calc oil --temp 100 --json
expect_ok "oil 100 C"
sig3 "oil viscosity at 100 C" "$(jget viscosity_cst)" 6.8
run calc oil --temp 15 --p 0 --json
expect_ok "oil 15 C"
sig3 "oil density at 15 C, 0 bar" "$(jget density_kgm3)" 875
# mu = nu rho at 0 bar gauge (1 cSt * 1 kg/m3 = 1e-3 mPa s)
nu15=$(jget viscosity_cst)
rho15=$(jget density_kgm3)
close_to "oil mu = nu rho at 15 C" "$(jget dynamic_viscosity_mpas)" "$(awk -v n="$nu15" -v r="$rho15" 'BEGIN { printf "%.17g\n", n * r * 1e-3 }')" 1e-8
# K0 = 15000 bar = 1500 MPa at 0 bar; K = K0 + m p with m = 8: 1500 + 8*100 MPa at 1000 bar
sig3 "oil bulk modulus at 0 bar" "$(jget bulk_modulus_mpa)" 1.5e+03
run calc oil --temp 15 --p 1000 --json
expect_ok "oil 15 C 1000 bar"
close_to "oil tangent bulk modulus K0 + m p at 1000 bar" "$(jget bulk_modulus_mpa)" 2300 1e-8
run calc oil --temp 40
expect_ok "oil table" "viscosity_cst" "density_kgm3" "bulk_modulus_mpa" "cavitation_p_bar"

# -d: another oil from a design file (an ISO VG 32 data sheet)
cat >"$TMP/vg32.ini" <<'EOF'
[fluid]
viscosity_40c_cst = 32
viscosity_100c_cst = 5.4
density_15c_kgm3 = 870
EOF
run calc oil --temp 40 -d "$TMP/vg32.ini" --json
expect_ok "oil -d VG 32"
sig3 "VG 32 viscosity at 40 C" "$(jget viscosity_cst)" 32
run calc oil --temp 100 --design "$TMP/vg32.ini" --json
expect_ok "oil --design VG 32"
sig3 "VG 32 viscosity at 100 C" "$(jget viscosity_cst)" 5.4

# ---- bearing: SKF 32006 X hand case ----------------------------------------
run calc bearing --series 320X --d 30 --D 55 --B 17 --Y 1.4 --fr 2000 --fa 1000 --rpm 573 --nu 30 --json
expect_ok "bearing 32006 X" '"seal_nmm"' '"phi_ish"' '"phi_rs"' '"phi_bl"'
close_to "bearing rolling 125.1 N mm" "$(jget rolling_nmm)" 125.1 0.002
close_to "bearing sliding 87.05 N mm" "$(jget sliding_nmm)" 87.05 0.002
close_to "bearing drag 3.64 N mm" "$(jget drag_nmm)" 3.641 0.002
close_to "bearing total 215.8 N mm" "$(jget total_nmm)" 215.8 0.002
close_to "bearing phi_ish 0.9934" "$(jget phi_ish)" 0.9934 0.002
close_to "bearing phi_rs 0.9849" "$(jget phi_rs)" 0.9849 0.002
close_to "bearing phi_bl 0.3909" "$(jget phi_bl)" 0.3909 0.002
total_explicit=$(jget total_nmm)
# the reference design's bearing is the same 32006 X: omitted geometry = same result
run calc bearing --fr 2000 --fa 1000 --rpm 573 --nu 30 --json
expect_ok "bearing design defaults" '"series": "320 X"'
close_to "bearing defaults = 32006 X" "$(jget total_nmm)" "$total_explicit" 1e-8
# the block turns both ways: the moment depends on |n|
run calc bearing --fr 2000 --fa 1000 --rpm -573 --nu 30 --json
expect_ok "bearing reversed"
close_to "bearing -573 rpm = 573 rpm" "$(jget total_nmm)" "$total_explicit" 1e-8
# grease has no oil-bath drag term
run calc bearing --fr 2000 --fa 1000 --rpm 573 --nu 30 --lubrication grease --json
expect_ok "bearing grease" '"lubrication": "grease"'
close_to "bearing grease: no drag" "$(awk -v v="$(jget drag_nmm)" 'BEGIN { printf "%.17g\n", v + 1 }')" 1 0
run calc bearing --series "320 X" --fr 2000 --fa 1000 --rpm 573 --nu 30
expect_ok "bearing table" "rolling_nmm" "sliding_nmm" "drag_nmm" "total_nmm" "215.8"

# ---- orifice ---------------------------------------------------------------
run calc orifice --q 20 --d 2 --xi 2.5 --temp 50 --json
expect_ok "orifice turbulent" '"velocity_m_s"' '"reynolds"' '"regime": "turbulent"'
rho=$(jget density_kgm3)
nu=$(jget nu_cst)
want=$(awk -v r="$rho" 'BEGIN { q = 20e-3 / 60; a = 3.14159265358979 * 0.002^2 / 4; printf "%.17g\n", 0.5 * r * 2.5 * (q / a)^2 / 1e5 }')
close_to "orifice dp = 1/2 rho xi (Q/A)^2 at high Re" "$(jget dp_bar)" "$want" 0.005
close_to "orifice turbulent value" "$(jget dp_turbulent_bar)" "$want" 1e-8
close_to "orifice velocity Q/A" "$(jget velocity_m_s)" "$(awk 'BEGIN { printf "%.17g\n", (20e-3 / 60) / (3.14159265358979 * 0.002^2 / 4) }')" 1e-8
close_to "orifice Re = V d / nu" "$(jget reynolds)" "$(awk -v n="$nu" 'BEGIN { printf "%.17g\n", (20e-3 / 60) / (3.14159265358979 * 0.002^2 / 4) * 0.002 / (n * 1e-6) }')" 1e-8
dp_xi=$(jget dp_bar)
run calc orifice --q 20 --d 2 --cd 0.632455532 --temp 50 --json
expect_ok "orifice --cd"
close_to "orifice --cd 0.6325 = --xi 2.5" "$(jget dp_bar)" "$dp_xi" 1e-8
run calc orifice --q 0.01 --d 2 --xi 2.5 --json
expect_ok "orifice laminar" '"regime": "laminar"'
if awk -v a="$(jget dp_bar)" -v b="$(jget dp_turbulent_bar)" 'BEGIN { exit !(a > b && b > 0) }'; then
    done_case 1
else
    note "orifice: below Re_crit the drop should exceed the turbulent value"; done_case 0
fi
run calc orifice --q 20 --d 2
expect_ok "orifice table" "dp_bar" "reynolds" "velocity_m_s"

# ---- overlap ---------------------------------------------------------------
run calc overlap --r1 1 --r2 1 --d 1 --json
expect_ok "overlap lens" '"hydraulic_diameter_mm"'
close_to "overlap A(1,1,1) = 1.22837 (MathWorld)" "$(jget area_mm2)" 1.2283697 1e-6
lens=$(jget area_mm2)
run calc overlap --r1 1 --r2 1 --d 1 --slot-length 0 --json
expect_ok "overlap slot length 0"
close_to "overlap slot of length 0 = lens" "$(jget area_mm2)" "$lens" 1e-8
run calc overlap --r1 1 --r2 3 --d 0.5 --json
expect_ok "overlap contained"
close_to "overlap contained circle: pi r1^2" "$(jget area_mm2)" 3.14159265358979 1e-8
close_to "overlap contained circle: D_h = 2 r1" "$(jget hydraulic_diameter_mm)" 2 1e-8
run calc overlap --r1 1 --r2 1.5 --d -2 --slot-length 10
expect_ok "overlap slot table" "area_mm2" "3.14159"

# ---- ring --------------------------------------------------------------------
run calc ring --dp 200 --json
expect_ok "ring 200 bar" '"leakage_lpm"'
q200=$(jget leakage_lpm)
nu=$(jget nu_cst)
close_to "ring Q = alpha dp nu^0.4 (design head ring 1e-4)" "$q200" "$(awk -v n="$nu" 'BEGIN { printf "%.17g\n", 1e-4 * 200 * n^0.4 }')" 1e-8
run calc ring --dp 400 --json
expect_ok "ring 400 bar"
close_to "ring leakage doubles with dp" "$(jget leakage_lpm)" "$(awk -v q="$q200" 'BEGIN { printf "%.17g\n", 2 * q }')" 1e-8
run calc ring --alpha 3e-5 --dp 600 --temp 80 --exponent 0 --json
expect_ok "ring options"
close_to "ring x = 0: Q = alpha dp" "$(jget leakage_lpm)" 0.018 1e-8
run calc ring --dp 200
expect_ok "ring table" "leakage_lpm"
# one oil: by default the calculators take the viscosity where the operating
# point does (p3), and the Barus effect raises it with the pressure
run point --p1 200 --q1 20 --json
nu_point=$(jget oil_viscosity_cst)
rho_point=$(jget oil_density_kgm3)
run calc ring --dp 200 --json
close_to "ring viscosity = the point's (at p3 = 20 bar)" "$(jget nu_cst)" "$nu_point" 1e-9
run calc orifice --q 20 --d 2 --json
close_to "orifice viscosity = the point's" "$(jget nu_cst)" "$nu_point" 1e-9
close_to "orifice density = the point's" "$(jget density_kgm3)" "$rho_point" 1e-9
run calc ring --dp 200 --p 0 --json
nu0=$(jget nu_cst)
run calc ring --dp 200 --p 300 --json
if awk -v a="$nu0" -v b="$(jget nu_cst)" -v c="$nu_point" 'BEGIN { exit !(a < c && c < b) }'; then
    done_case 1
else
    note "ring viscosity does not rise with --p (0, 20, 300 bar): $nu0, $nu_point, $(jget nu_cst)"
    done_case 0
fi
run calc ring --dp 200 --p -5
expect_usage_error "ring --p below 0" "--p -5" "out of range"

# ---- bad input -----------------------------------------------------------------
run calc oil --temp 180
expect_usage_error "oil temperature out of range" "--temp 180" "-20..120"
run calc orifice --q 1 --d 1 --temp -40
expect_usage_error "orifice temperature out of range" "--temp -40" "-20..120"
run calc oil
expect_usage_error "oil without --temp" "--temp"
run calc oil --temp warm
expect_usage_error "oil --temp not a number" "--temp" "warm"
run calc bearing --series 999 --fr 2000 --fa 1000 --rpm 573 --nu 30
expect_usage_error "bearing unknown series" "--series" "999" "known:" "320 X" "302"
run calc bearing --fa 1000 --rpm 573 --nu 30
expect_usage_error "bearing missing --fr" "missing" "--fr"
run calc bearing --fr 2000 --fa 1000 --rpm 573
expect_usage_error "bearing missing --nu" "missing" "--nu"
run calc bearing --fr 2000 --fa 1000 --rpm 573 --nu 0
expect_usage_error "bearing --nu 0" "--nu 0" "out of range"
run calc bearing --fr -5 --fa 1000 --rpm 573 --nu 30
expect_usage_error "bearing negative --fr" "--fr -5" "out of range"
run calc bearing --fr 2000 --fa 1000 --rpm 573 --nu 30 --lubrication splash
expect_usage_error "bearing unknown lubrication" "splash" "oil-bath"
run calc bearing --fr 2000 --fa 1000 --rpm 573 --nu 30 --D 20
expect_usage_error "bearing D <= d" "20"
run calc orifice --q 1 --d 1 --xi 2 --cd 0.6
expect_usage_error "orifice --xi with --cd" "--xi" "--cd"
run calc orifice --q -1 --d 1
expect_usage_error "orifice negative --q" "--q -1" "out of range"
run calc orifice --q 0 --d 1
expect_usage_error "orifice zero --q" "--q 0" "out of range"
run calc orifice --q 1 --d 1 --cd 1.5
expect_usage_error "orifice --cd above 1" "--cd 1.5" "out of range"
run calc overlap --r1 1 --r2 1 --d -1
expect_usage_error "overlap negative centre distance" "--d -1" "out of range"
run calc overlap --r1 0 --r2 1 --d 1
expect_usage_error "overlap zero radius" "--r1 0" "out of range"
run calc ring --dp 200 --alpha 2
expect_usage_error "ring --alpha out of range" "--alpha 2" "out of range"
run calc ring --dp 200 --frobnicate 1
expect_usage_error "ring unknown option" "--frobnicate"
run calc ring --dp
expect_usage_error "ring option without value" "--dp"
run calc
expect_usage_error "calc without calculator" "calc"
run calc viscosity
expect_usage_error "calc unknown calculator" "viscosity" "oil"
cat >"$TMP/badoil.ini" <<'EOF'
[fluid]
viscosity_40c_cst = 10
viscosity_100c_cst = 20
EOF
run calc oil --temp 40 -d "$TMP/badoil.ini"
expect_usage_error "oil bad [fluid] section" "fluid"

cli_test_finish
