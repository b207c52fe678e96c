/* camboost: the parameter table and its engine (see params.h and
 * camboost/params.h).
 *
 * Origins: [paper] stated in Bernard & Langlois (the seed paper); [derived]
 * follows from it; [pub] a public source named in the row; [assumption] an
 * engineering choice whose reasoning is given. The reference design is the
 * column `reference`; designs/reference.ini is this column written out
 * (camboost design --ini). */
#include "params.h"

#include <ctype.h>
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "camboost/bearing.h"
#include "camboost/intensifier.h"
#include "camboost/units.h"
#include "ini.h"
#include "suggest.h"

/* Ring leakage coefficient: file unit (L/min)/bar with nu in cSt
 * (eq. 12); SI: (m3/s)/Pa with nu/(1 cSt). */
#define LPM_PER_BAR (CB_LPM / CB_BAR)

/* ---- words ---------------------------------------------------------------- */

static const cb_param_word camlaw_words[] = {
    {"trapezoidal", CB_CAM_TRAPEZOIDAL}, {"cosine", CB_CAM_COSINE}, {"table", CB_CAM_TABLE}};
static const cb_param_word lub_words[] = {
    {"oil-bath", CB_LUB_OIL_BATH}, {"oil-jet", CB_LUB_OIL_JET},
    {"grease", CB_LUB_GREASE}, {"oil-air", CB_LUB_OIL_AIR}};
static const cb_param_word ratio_words[] = {
    {"ideal", CB_INTENSIFIER_RATIO_IDEAL}, {"point", CB_INTENSIFIER_RATIO_POINT}};
static const cb_param_word notch_words[] = {{"v", CB_NOTCH_V}, {"u", CB_NOTCH_U}};
static const cb_param_word auto_words[] = {{"auto", 1}};
static const cb_param_word target_words[] = {{"auto", 0}}; /* a sizing target: 0 = not given */

#define NWORDS(w) (sizeof(w) / sizeof(w)[0])

static int bearing_series_known(const char *name, char *list, size_t n)
{
    if (cb_bearing_series_find(name))
        return 1;
    if (n)
        list[0] = '\0';
    for (size_t i = 0; i < cb_bearing_series_count(); i++) {
        size_t len = strlen(list);
        if (len + 1 < n)
            snprintf(list + len, n - len, "%s%s", i ? ", " : "", cb_bearing_series_at(i)->name);
    }
    return 0;
}

/* ---- rows ------------------------------------------------------------------ */

#define F(field) offsetof(cb_design, field)
#define ROW(s_, k_, u_, kind_, field_) \
    .section = s_, .key = k_, .unit = u_, .kind = kind_, .target = CB_TARGET_DESIGN, \
    .offset = F(field_)
#define REAL(sec, key, unit, field, scale_, ref, lo, hi, desc, why)                   \
    {ROW(sec, key, unit, CB_PARAM_REAL, field), .scale = scale_, .reference = ref,     \
     .min = lo, .max = hi, .description = desc, .origin = why}
#define CELSIUS(sec, key, field, ref, lo, hi, desc, why)                              \
    {ROW(sec, key, "degC", CB_PARAM_REAL, field), .scale = 1.0,                        \
     .shift = CB_ZERO_CELSIUS_K, .reference = ref, .min = lo, .max = hi,                \
     .description = desc, .origin = why}
#define INT(sec, key, field, ref, lo, hi, desc, why)                                  \
    {ROW(sec, key, "", CB_PARAM_INT, field), .scale = 1.0, .reference = ref, .min = lo, \
     .max = hi, .description = desc, .origin = why}
#define PATH(sec, key, field, desc, why)                                              \
    {ROW(sec, key, "", CB_PARAM_PATH, field), .size = sizeof(((cb_design *)0)->field),  \
     .scale = 1.0, .reference_text = "", .description = desc, .origin = why}
#define NAME(sec, key, field, ref, known, desc, why)                                  \
    {ROW(sec, key, "", CB_PARAM_NAME, field), .size = sizeof(((cb_design *)0)->field),  \
     .scale = 1.0, .reference_text = ref, .name_known = known, .description = desc,     \
     .origin = why}
#define WORD(sec, key, field, w, ref, desc, why)                                      \
    {ROW(sec, key, "", CB_PARAM_WORD, field), .scale = 1.0, .reference_text = ref,      \
     .words = w, .nwords = NWORDS(w), .description = desc, .origin = why}
#define REAL_OR_WORD(sec, key, unit, field, mode_field, scale_, lo, hi, w, number, ref, \
                     desc, why)                                                       \
    {ROW(sec, key, unit, CB_PARAM_REAL_OR_WORD, field), .mode_offset = F(mode_field),   \
     .scale = scale_, .reference_text = ref, .min = lo, .max = hi, .words = w,          \
     .nwords = NWORDS(w), .number_mode = number, .description = desc, .origin = why}

#define PORT(sec, k, port_mm, xi1, groove_mm, xi2, chan_mm, xi3, area)                \
    REAL(sec, "port_diameter_mm", "mm", port[k].port_diameter, CB_MM, port_mm, 1.0, 60.0, \
         "port bore at the housing (reference of xi_port)",                            \
         "[assumption] housing port bore sized for < 5 m/s at 40 L/min"),              \
    REAL(sec, "xi_port", "", port[k].xi_port, 1.0, xi1, 0.0, 50.0,                    \
         "xi1: loss coefficient of the port inlet (paper fig. 6)",                      \
         "[pub] Crane TP-410: sharp entrance 0.5 + one 90 deg bend ~0.5"),             \
    REAL(sec, "groove_diameter_mm", "mm", port[k].groove_diameter, CB_MM, groove_mm, 1.0, \
         60.0, "equivalent diameter of the groove cross-section",                      \
         "[assumption] equivalent diameter of the groove cross-section"),              \
    REAL(sec, "xi_groove_segment", "", port[k].xi_groove_segment, 1.0, xi2, 0.0, 50.0, \
         "xi2: loss coefficient of one groove segment between two channels",           \
         "[pub] Idelchik 1994 ch. 7: branching tee run ~0.3-0.6"),                     \
    REAL(sec, "channel_diameter_mm", "mm", port[k].channel_diameter, CB_MM, chan_mm, 1.0, \
         60.0, "diameter of a valve channel (reference of xi_channel)",                \
         "[assumption] docs/model.md §12: channels 5-8 mm"),                          \
    REAL(sec, "xi_channel", "", port[k].xi_channel, 1.0, xi3, 0.0, 50.0,              \
         "xi3: loss coefficient of a valve channel",                                    \
         "[pub] Idelchik 1994 diag. 4-14 / Crane: tee branch + drilled bend"),         \
    REAL(sec, "inlet_position", "", port[k].inlet_position, 1.0, 0.5, 0.0, 64.0,      \
         "where the port enters the groove, in channel spacings",                       \
         "[assumption] port inlet midway between two channels"),                        \
    REAL(sec, "distributor_area_mm2", "mm2", port[k].distributor_area, CB_MM2, area, 0.0, \
         5000.0, "differential groove area of this port pushing the valve on the block", \
         "[assumption] differential groove area pushing the valve on the block (F_dist, fig. 5)")

static const cb_param_def table[] = {
    /* [machine] */
    INT("machine", "pistons", pistons, 3, 1, 32, "number of pistons N_P",
        "[paper] section 2.2: 3 pistons"),
    INT("machine", "lobes", lobes, 4, 1, 32, "number of cam lobes N_L",
        "[paper] section 2.2: 4 cam lobes"),
    REAL_OR_WORD("machine", "motor_displacement_cc", "cc", motor_displacement_target,
                 displacement_given, CB_CC, 0.1, 100000.0, target_words, 1, "auto",
                 "target motor displacement D_M: a number sizes the piston diameters (sizing rules), auto follows the diameters",
                 "[paper] section 2.2: 34.9 cc/rev, met by the reference diameters (auto)"),
    REAL_OR_WORD("machine", "ratio", "", ratio_target, ratio_given, 1.0, 1.05, 40.0,
                 target_words, 1, "auto",
                 "target displacement ratio r = D_M/D_P: a number sizes the foot diameter (sizing rules), auto follows the diameters",
                 "[paper] section 2.2: 3.27, met by the reference diameters (auto)"),
    REAL("machine", "rated_pressure_bar", "bar", rated_pressure, CB_BAR, 200.0, 1.0, 3000.0,
         "inlet pressure p1 of the rated point (power density, design comparison)",
         "[paper] fig. 17: 200 bar inlet"),
    REAL("machine", "rated_flow_lpm", "L/min", rated_flow, CB_LPM, 20.0, 0.01, 10000.0,
         "inlet flow Q1 of the rated point (power density, design comparison)",
         "[paper] fig. 17: 20 L/min inlet"),

    /* [cam] */
    WORD("cam", "law", cam_law, camlaw_words, "trapezoidal",
         "cam law: constant-acceleration ramps, cosine-blended ramps, or a tabulated profile",
         "[derived] docs/model.md §3: trapezoidal velocity ramps give zero ideal ripple with 3 pistons / 4 lobes"),
    REAL("cam", "stroke_mm", "mm", stroke, CB_MM, 8.0, 0.5, 100.0,
         "stroke h: lift of the roller centre from the inner to the outer dead centre",
         "[assumption] docs/model.md §12: 8 mm gives D_h 24.6 / D_f 11.9 mm for the paper's displacements"),
    REAL("cam", "base_radius_mm", "mm", base_radius, CB_MM, 40.0, 5.0, 1000.0,
         "roller-centre radius at the inner dead centre",
         "[assumption] docs/model.md §12: roller-centre radius at the inner dead centre; keeps phi_max ~20 deg"),
    REAL("cam", "accel_fraction", "", accel_fraction, 1.0, 1.0 / 3.0, 0.01, 0.5,
         "share of each ramp spent accelerating",
         "[derived] a = c = ramp/3 makes the summed delivery speed of 3 pistons constant (docs/model.md §3)"),
    REAL("cam", "dwell_outer_deg", "deg", dwell_outer, CB_DEG, 0.0, 0.0, 60.0,
         "dwell at the outer dead centre, in degrees of block rotation",
         "[pub] US 11067066 describes dwell arcs; none in the reference (they break constant flow)"),
    REAL("cam", "dwell_inner_deg", "deg", dwell_inner, CB_DEG, 0.0, 0.0, 60.0,
         "dwell at the inner dead centre, in degrees of block rotation",
         "[pub] US 11067066 describes dwell arcs; none in the reference"),
    REAL("cam", "max_pressure_angle_deg", "deg", max_pressure_angle, CB_DEG, 30.0, 5.0, 60.0,
         "design limit on the pressure angle phi",
         "[pub] Norton, Cam Design Handbook: keep phi <= ~30 deg"),
    REAL("cam", "min_curvature_margin", "", min_curvature_margin, 1.0, 2.0, 1.0, 100.0,
         "required |pitch-curve radius| / roller radius where the cam is convex toward the roller",
         "[pub] Rothbart, Cam Design Handbook: |R_p| >= 2-3 roller radii on the convex side"),
    PATH("cam", "profile_file", profile_file,
         "tabulated profile (law = table): CSV theta_deg,rho_mm over one lobe",
         "[assumption] none: the reference uses the trapezoidal law"),

    /* [piston] */
    REAL("piston", "head_diameter_mm", "mm", head_diameter, CB_MM, 24.6, 1.0, 200.0,
         "head diameter D_Ph (motor stage)",
         "[derived] D_h/D_f = sqrt(1 + r) with D_M = 34.9 cc/rev at h = 8 mm (paper 2.2, docs/model.md §2)"),
    REAL("piston", "foot_diameter_mm", "mm", foot_diameter, CB_MM, 11.915, 0.5, 200.0,
         "foot diameter D_Pf (pump stage)",
         "[derived] D_P = N_P N_L h pi D_f^2/4 = 10.7 cc/rev at h = 8 mm (paper 2.2)"),
    REAL("piston", "mass_g", "g", piston_mass, 1e-3, 150.0, 0.0, 1e5,
         "mass of a piston with its roller",
         "[assumption] steel stepped piston (~16 cc) plus roller (~3 cc) at 7.85 g/cc"),
    REAL("piston", "head_length_mm", "mm", head_length, CB_MM, 24.0, 1.0, 500.0,
         "roller centre to the end of the head land",
         "[assumption] roller centre to the end of the head land: keeps the whole head guide engaged at the outer dead centre (12 + 10 mm) with 2 mm to spare"),
    REAL("piston", "guide_head_radius_mm", "mm", guide_head_radius, CB_MM, 36.0, 1.0, 1000.0,
         "block radius of the head bore mouth, where R_PBH acts",
         "[assumption] block radius of the head bore mouth (R_PBH acts there), 4 mm inside rho_min"),
    REAL("piston", "guide_foot_radius_mm", "mm", guide_foot_radius, CB_MM, 16.0, 0.0, 1000.0,
         "block radius of the foot bore mouth, where R_PBF acts",
         "[assumption] block radius of the foot bore mouth (R_PBF acts there)"),
    REAL("piston", "guide_head_length_mm", "mm", guide_head_length, CB_MM, 10.0, 0.5, 500.0,
         "bearing length of the head guide (p* of the piston/bore curve)",
         "[assumption] bearing length of the head guide, for the p* of the piston/bore curve"),
    REAL("piston", "guide_foot_length_mm", "mm", guide_foot_length, CB_MM, 8.0, 0.5, 500.0,
         "bearing length of the foot guide",
         "[assumption] bearing length of the foot guide"),
    REAL("piston", "head_dead_volume_cc", "cc", head_dead_volume, CB_CC, 1.0, 0.0, 1000.0,
         "dead volume of a head chamber V_0,H",
         "[assumption] docs/model.md §12: ~1 cc between valve face and piston head (V_0,H)"),
    REAL("piston", "foot_dead_volume_cc", "cc", foot_dead_volume, CB_CC, 0.5, 0.0, 1000.0,
         "dead volume of a foot chamber V_0,F",
         "[assumption] docs/model.md §12: foot chamber drilling (6 mm x 12 mm) + clearance (V_0,F, paper fig. 10); it sets the pump's compressibility loss and ripple"),

    /* [roller] */
    REAL("roller", "radius_mm", "mm", roller_radius, CB_MM, 8.0, 0.5, 500.0,
         "roller radius R_r",
         "[assumption] docs/model.md §12: R_r = 8 mm, convex-side curvature margin ~11x"),
    REAL("roller", "length_mm", "mm", roller_length, CB_MM, 14.0, 0.5, 500.0,
         "roller length",
         "[assumption] docs/model.md §12: fits inside the 24.6 mm piston head"),
    REAL("roller", "bushing_radius_mm", "mm", bushing_radius, CB_MM, 8.0, 0.1, 500.0,
         "radius at which the roller slides in its bushing",
         "[paper] 3.3.2: the roller turns in a partial-arc bushing, sliding at its own radius"),

    /* [distributor] */
    REAL("distributor", "head_track_radius_mm", "mm", head_track_radius, CB_MM, 30.0, 1.0, 1000.0,
         "pitch radius of the head-stage orifices on the valve face",
         "[assumption] pitch radius of the head-stage orifices on the valve face"),
    REAL("distributor", "foot_track_radius_mm", "mm", foot_track_radius, CB_MM, 20.0, 1.0, 1000.0,
         "pitch radius of the foot-stage orifices (inner track)",
         "[assumption] pitch radius of the foot-stage orifices (inner track)"),
    REAL("distributor", "head_orifice_diameter_mm", "mm", head_orifice_diameter, CB_MM, 7.0, 0.5, 100.0,
         "diameter of a head-stage block orifice on the valve face",
         "[assumption] docs/model.md §12: 5-8 mm; opens fully in ~13 deg, matching the 15 deg acceleration ramp"),
    REAL("distributor", "foot_orifice_diameter_mm", "mm", foot_orifice_diameter, CB_MM, 6.0, 0.5, 100.0,
         "diameter of a foot-stage block orifice on the valve face",
         "[assumption] docs/model.md §12: 5-8 mm; opens over ~17 deg, spreading the pump's precompression backflow"),
    REAL("distributor", "land_overlap_deg", "deg", land_overlap, CB_DEG, 0.0, -10.0, 20.0,
         "lands wider (+) or narrower (-) than the orifice",
         "[assumption] lands exactly as wide as the orifice: switch at the dead centre (docs/model.md §5)"),
    REAL("distributor", "timing_advance_deg", "deg", timing_advance, CB_DEG, 0.0, -10.0, 10.0,
         "ports switch this much before the dead centre",
         "[assumption] ports centred on the dead centres"),
    REAL("distributor", "xi_interface", "", xi_interface, 1.0, 2.0, 0.1, 100.0,
         "loss coefficient of the valving interface, fully open",
         "[pub] sharp orifice Cd ~0.7 -> xi = 1/Cd^2 ~ 2 (docs/model.md §5)"),
    REAL("distributor", "xi_interface_closing", "", xi_interface_closing, 1.0, 1.0, 0.0, 100.0,
         "rise k of the interface loss as the opening closes, xi (1 + k (1 - A/A_full))",
         "[assumption] xi(theta) = xi_interface (1 + k (1 - A/A_full)): Cd falls as the opening closes (eq. 8)"),
    REAL("distributor", "notch_area_mm2", "mm2", notch_area, CB_MM2, 0.5, 0.0, 100.0,
         "passage open at every angle (a constant relief notch; 0 lets chambers be trapped)",
         "[assumption] relief notch at the port ends keeps the passage open near the dead centres"),
    REAL("distributor", "p1_head_open_deg", "deg", valve_p1_head_open, CB_DEG, 0.0, -20.0, 20.0,
         "head orifice starts to uncover the P1 slot, deg after the inner dead centre",
         "[assumption] opens at the dead centre (today's timing: lands as wide as the orifice)"),
    REAL("distributor", "p1_head_close_deg", "deg", valve_p1_head_close, CB_DEG, 0.0, -20.0, 20.0,
         "head orifice has left the P1 slot, deg after the outer dead centre",
         "[assumption] closes at the dead centre (today's timing: lands as wide as the orifice)"),
    REAL("distributor", "p3_head_open_deg", "deg", valve_p3_head_open, CB_DEG, 0.0, -20.0, 20.0,
         "head orifice starts to uncover the P3 slot, deg after the outer dead centre",
         "[assumption] opens at the dead centre (today's timing: lands as wide as the orifice)"),
    REAL("distributor", "p3_head_close_deg", "deg", valve_p3_head_close, CB_DEG, 0.0, -20.0, 20.0,
         "head orifice has left the P3 slot, deg after the inner dead centre",
         "[assumption] closes at the dead centre (today's timing: lands as wide as the orifice)"),
    REAL("distributor", "p3_foot_open_deg", "deg", valve_p3_foot_open, CB_DEG, 0.0, -20.0, 20.0,
         "foot orifice starts to uncover the P3 slot, deg after the inner dead centre",
         "[assumption] opens at the dead centre (today's timing: lands as wide as the orifice)"),
    REAL("distributor", "p3_foot_close_deg", "deg", valve_p3_foot_close, CB_DEG, 0.0, -20.0, 20.0,
         "foot orifice has left the P3 slot, deg after the outer dead centre",
         "[assumption] closes at the dead centre (today's timing: lands as wide as the orifice)"),
    REAL("distributor", "p2_foot_open_deg", "deg", valve_p2_foot_open, CB_DEG, 0.0, -20.0, 20.0,
         "foot orifice starts to uncover the P2 slot, deg after the outer dead centre",
         "[assumption] opens at the dead centre (today's timing: lands as wide as the orifice)"),
    REAL("distributor", "p2_foot_close_deg", "deg", valve_p2_foot_close, CB_DEG, 0.0, -20.0, 20.0,
         "foot orifice has left the P2 slot, deg after the inner dead centre",
         "[assumption] closes at the dead centre (today's timing: lands as wide as the orifice)"),
    WORD("distributor", "notch_shape", notch_shape, notch_words, "v",
         "shape of the relief notch at every slot's opening edge: v (section grows as t^2) or u (constant)",
         "[assumption] V notch, the usual silencing groove of a valve plate"),
    REAL("distributor", "notch_length_deg", "deg", notch_length, CB_DEG, 0.0, 0.0, 30.0,
         "length of the relief notch into the land before each slot (0: none)",
         "[assumption] no shaped notch on the reference (notch_area_mm2 keeps the passage open)"),
    REAL("distributor", "notch_width_mm", "mm", notch_width, CB_MM, 1.0, 0.0, 20.0,
         "width of the relief notch at the slot end",
         "[assumption] a 1 mm groove, when notch_length_deg > 0"),
    REAL("distributor", "notch_depth_mm", "mm", notch_depth, CB_MM, 0.5, 0.0, 20.0,
         "depth of the relief notch at the slot end",
         "[assumption] a 0.5 mm deep groove, when notch_length_deg > 0"),
    REAL("distributor", "xi_drilling", "", xi_drilling, 1.0, 1.5, 0.0, 100.0,
         "loss coefficient of the block drilling (cross-bore and elbow)",
         "[pub] Crane TP-410 / docs/model.md §5: drilled cross-bore 1.1-1.3 plus a short bend"),
    REAL("distributor", "critical_reynolds", "", critical_reynolds, 1.0, 12.0, 1.0, 1e4,
         "Reynolds number of the laminar/turbulent transition of the orifices",
         "[pub] laminar-turbulent transition of a sharp orifice, Re_cr ~ 10-12 (Merritt 1967; Simscape default 12)"),

    /* [port_p1] [port_p2] [port_p3] (paper fig. 6) */
    PORT("port_p1", 0, 12.0, 1.0, 9.0, 0.5, 6.0, 1.5, 150.0),
    PORT("port_p2", 1, 8.0, 1.0, 6.0, 0.5, 4.0, 1.5, 40.0),
    PORT("port_p3", 2, 14.0, 1.0, 10.0, 0.5, 7.0, 1.5, 0.0),

    /* [bearing] */
    NAME("bearing", "series", bearing_series, "320X", bearing_series_known,
         "tapered roller bearing series (sets the SKF friction constants)",
         "[pub] SKF tapered roller bearing 32006 X (series 320 X)"),
    REAL("bearing", "bore_mm", "mm", bearing_bore, CB_MM, 30.0, 3.0, 2000.0,
         "bearing bore d",
         "[pub] SKF 32006 X: d = 30 mm (docs/model.md §12: d ~ 30 mm)"),
    REAL("bearing", "outer_mm", "mm", bearing_outer, CB_MM, 55.0, 5.0, 3000.0,
         "bearing outer diameter D",
         "[pub] SKF 32006 X: D = 55 mm"),
    REAL("bearing", "width_mm", "mm", bearing_width, CB_MM, 17.0, 1.0, 1000.0,
         "bearing width T",
         "[pub] SKF 32006 X: T = 17 mm"),
    REAL("bearing", "axial_factor_y", "", bearing_y, 1.0, 1.4, 0.1, 10.0,
         "axial load factor Y",
         "[pub] SKF 32006 X: Y = 1.4"),
    WORD("bearing", "lubrication", bearing_lubrication, lub_words, "oil-bath",
         "lubrication method (sets K_rs and the drag term)",
         "[paper] the case is full of oil at p3: K_rs of the oil bath"),
    REAL("bearing", "mu_boundary", "", bearing_mu_boundary, 1.0, 0.15, 0.0, 1.0,
         "boundary-lubrication friction coefficient mu_bl",
         "[pub] SKF catalogue: mu_bl = 0.15 (0.12 in newer editions)"),
    REAL("bearing", "mu_ehl", "", bearing_mu_ehl, 1.0, 0.002, 0.0, 1.0,
         "full-film friction coefficient mu_EHL",
         "[pub] SKF catalogue: mu_EHL = 0.002 for tapered roller bearings"),

    /* [fluid]; the ranges lie inside those of the fluid model (fluid.c) */
    REAL("fluid", "viscosity_40c_cst", "cSt", nu40, CB_CST, 46.0, 1.0, 10000.0,
         "kinematic viscosity at 40 degC",
         "[pub] ISO VG 46 mineral oil (ISO 3448)"),
    REAL("fluid", "viscosity_100c_cst", "cSt", nu100, CB_CST, 6.8, 0.5, 1000.0,
         "kinematic viscosity at 100 degC",
         "[pub] ISO VG 46 with VI ~100 (docs/model.md §8)"),
    REAL("fluid", "density_15c_kgm3", "kg/m3", density15, 1.0, 875.0, 500.0, 2000.0,
         "density at 15 degC",
         "[pub] typical mineral hydraulic oil (docs/model.md §8)"),
    REAL("fluid", "thermal_expansion_per_k", "1/K", thermal_expansion, 1.0, 6.5e-4, 0.0, 2e-3,
         "volumetric thermal expansion coefficient",
         "[assumption] typical mineral oil (docs/model.md §8)"),
    REAL("fluid", "bulk_modulus_bar", "bar", bulk_modulus0, CB_BAR, 15000.0, 1000.0, 50000.0,
         "tangent bulk modulus K0 at 0 bar gauge",
         "[pub] tangent K ~1.4-1.8 GPa at low pressure (Vacca; HAWE lexicon: 0.7 %/100 bar)"),
    REAL("fluid", "bulk_modulus_slope", "", bulk_modulus_slope, 1.0, 8.0, 0.0, 20.0,
         "pressure slope m of the tangent bulk modulus, K = K0 + m p",
         "[pub] K = K0 + m p with m ~ 5-11 (docs/model.md §8)"),
    REAL("fluid", "barus_per_gpa", "1/GPa", barus_alpha, 1e-9, 20.0, 0.0, 50.0,
         "Barus pressure-viscosity coefficient alpha",
         "[pub] Stachowiak: mineral oils 16-28 GPa^-1"),
    REAL("fluid", "vapour_pressure_bar_abs", "bar", vapour_pressure, CB_BAR, 0.2, 0.0, 1.0,
         "air-release (cavitation) pressure, absolute",
         "[assumption] air-release pressure of mineral oil, 0.1-0.3 bar abs (docs/model.md §8)"),
    CELSIUS("fluid", "temp_min_c", temp_min, -20.0, -60.0, 200.0,
            "lowest temperature of the fluid model's validity",
            "[assumption] lower validity limit of the Walther fit for a VG 46 oil"),
    CELSIUS("fluid", "temp_max_c", temp_max, 120.0, -60.0, 250.0,
            "highest temperature of the fluid model's validity",
            "[assumption] upper limit: mineral oil ages fast above ~100 degC"),
    REAL("fluid", "specific_heat_j_per_kg_k", "J/(kg K)", specific_heat, 1.0, 1900.0, 500.0, 5000.0,
         "specific heat capacity c_p of the oil (outlet temperatures)",
         "[assumption] mineral hydraulic oils ~1.8-2.1 kJ/(kg K) at 20-100 degC (docs/model.md §7.6)"),

    /* [thermal] oil heating (docs/model.md §7.6) */
    REAL("thermal", "heat_transfer_w_per_k", "W/K", heat_transfer, 1.0, 0.0, 0.0, 1e4,
         "heat-transfer coefficient times area from the housing (case oil) to the ambient",
         "[assumption] 0: adiabatic, every loss heats the oil leaving (the highest outlet temperatures); "
         "a bare housing of ~0.1 m2 in still air is ~1 W/K (h ~ 10 W/(m2 K))"),
    CELSIUS("thermal", "ambient_c", ambient_temp, 20.0, -60.0, 100.0,
            "ambient temperature the housing exchanges heat with",
            "[assumption] 20 degC; used only with heat_transfer_w_per_k > 0"),

    /* [seals] eq. 12 */
    REAL("seals", "head_ring_alpha_lpm_per_bar", "L/min/bar", head_ring_alpha, LPM_PER_BAR, 1.0e-4, 0.0, 1.0,
         "leakage coefficient alpha_r of the head ring (eq. 12, nu in cSt)",
         "[assumption] eq. 12 alpha_r (nu in cSt): ~0.1 L/min P1->P3 at 200 bar, a few % of Q2 (docs/model.md §12)"),
    REAL("seals", "foot_ring_alpha_lpm_per_bar", "L/min/bar", foot_ring_alpha, LPM_PER_BAR, 3.0e-5, 0.0, 1.0,
         "leakage coefficient alpha_r of the foot ring (eq. 12, nu in cSt)",
         "[assumption] eq. 12 alpha_r: ~0.1 L/min P2->P3 at 600 bar"),
    REAL("seals", "distributor_alpha_13_lpm_per_bar", "L/min/bar", dist_alpha_13, LPM_PER_BAR, 1.0e-5, 0.0, 1.0,
         "leakage coefficient of the valve face, P1 to P3 (eq. 12)",
         "[assumption] valve-face land leakage P1->P3, small beside the rings (paper 3.4)"),
    REAL("seals", "distributor_alpha_23_lpm_per_bar", "L/min/bar", dist_alpha_23, LPM_PER_BAR, 1.0e-5, 0.0, 1.0,
         "leakage coefficient of the valve face, P2 to P3 (eq. 12)",
         "[assumption] valve-face land leakage P2->P3"),
    REAL("seals", "distributor_alpha_21_lpm_per_bar", "L/min/bar", dist_alpha_21, LPM_PER_BAR, 1.0e-5, 0.0, 1.0,
         "leakage coefficient of the valve face, P2 to P1 (eq. 12)",
         "[assumption] valve-face land leakage P2->P1 (the only P2->P1 path with ideal timing)"),
    REAL("seals", "viscosity_exponent", "", leak_exponent, 1.0, 0.4, -2.0, 2.0,
         "viscosity exponent of the leakage law, Q = alpha dp nu^x",
         "[paper] eq. 12: Q = alpha dp nu^0.4 (empirical, positive as published)"),

    /* [friction] */
    REAL("friction", "roller_bushing_scale", "", rb_scale, 1.0, 1.0, 0.0, 10.0,
         "multiplier on the roller/bushing Stribeck family (sensitivity studies)",
         "[assumption] 1: the curves as built in or read"),
    REAL("friction", "piston_bore_scale", "", pb_scale, 1.0, 1.0, 0.0, 10.0,
         "multiplier on the piston/bore Stribeck curve (sensitivity studies)",
         "[assumption] 1: the curve as built in or read"),
    PATH("friction", "roller_bushing_file", rb_file,
         "CSV p_star_mpa,s,cof replacing the built-in roller/bushing family",
         "[paper] fig. 8: the built-in family (none: no file)"),
    PATH("friction", "piston_bore_file", pb_file,
         "CSV p_star_mpa,s,cof replacing the built-in piston/bore curve",
         "[paper] fig. 9: the built-in curve (none: no file)"),

    /* [intensifier]: the machine the ripple study sets beside the booster
     * (camboost/intensifier.h); the reference values are those of
     * cb_intensifier_default (src/intensifier.c, which gives their reasons) */
    REAL_OR_WORD("intensifier", "ratio", "", intensifier.ratio, intensifier.ratio_mode, 1.0,
                 1.05, 40.0, ratio_words, CB_INTENSIFIER_RATIO_GIVEN, "ideal",
                 "area ratio i = A_L/A_H: ideal (the booster's D_M/D_P), point ((p2 - p3)/(p1 - p3) of the solved point) or a number",
                 "[assumption] ideal: the same ideal pressure ratio and mean flow as the booster (paper §4.3)"),
    REAL("intensifier", "plunger_diameter_mm", "mm", intensifier.plunger_diameter, CB_MM, 22.0, 3.0, 200.0,
         "high-pressure plunger diameter d_H",
         "[assumption] plausible commercial oil-to-oil oscillating booster for 20 L/min, 200 bar: with i = 3.26 the drive piston is 39.7 mm, the rod cycles at 3.4 Hz"),
    REAL("intensifier", "stroke_mm", "mm", intensifier.stroke, CB_MM, 40.0, 5.0, 500.0,
         "rod stroke s",
         "[assumption] 30-60 mm is the usual range of such units"),
    REAL("intensifier", "dead_volume_cc", "cc", intensifier.dead_volume, CB_CC, 3.0, 0.0, 1000.0,
         "dead volume V_0 of a high-pressure chamber at the end of its stroke (clearance, check valves, drillings)",
         "[assumption] a few cc"),
    REAL("intensifier", "reversal_ms", "ms", intensifier.reversal_time, CB_MS, 5.0, 0.0, 1000.0,
         "pilot-valve reversal dead time t_rev",
         "[assumption] maker literature describes a few-ms reversal (docs/model.md §10)"),
    REAL_OR_WORD("intensifier", "fill_pressure_bar", "bar", intensifier.fill_pressure,
                 intensifier.fill_auto, CB_BAR, -1.0, 3000.0, auto_words, 0, "auto",
                 "pressure the high-pressure chambers fill at: auto = p3 of the solved point, or a gauge pressure",
                 "[assumption] refilled from the booster's low-pressure port, as the booster's chambers are"),
    REAL_OR_WORD("intensifier", "outlet_pressure_bar", "bar", intensifier.outlet_pressure,
                 intensifier.outlet_auto, CB_BAR, 0.0, 5000.0, auto_words, 0, "auto",
                 "outlet pressure: auto = frictionless p_fill + i (p1 - p_fill), or a gauge pressure",
                 "[derived] force balance on the rod (camboost/intensifier.h)"),
    REAL_OR_WORD("intensifier", "bulk_modulus_mpa", "MPa", intensifier.bulk_modulus,
                 intensifier.bulk_modulus_auto, CB_MPA, 100.0, 10000.0, auto_words, 0, "auto",
                 "bulk modulus of the compressed oil: auto = the design oil's secant modulus from fill to outlet pressure",
                 "[derived] the booster's oil ([fluid])"),
};

/* ---- numbers ------------------------------------------------------------- */

static int is_digit(char c) { return c >= '0' && c <= '9'; }

cb_status cb_parse_real(const char *text, double *out, const char **why)
{
    const char *w = "";
    cb_status st = CB_OK;
    double v = 0.0;
    if (!text || !out) {
        w = "not a number";
        st = CB_ERR_SYNTAX;
        goto done;
    }
    const char *s = text;
    if (*s == '+' || *s == '-')
        s++;
    int digits = 0, nonzero = 0;
    for (; is_digit(*s); s++, digits++)
        nonzero |= *s != '0';
    if (*s == '.')
        for (s++; is_digit(*s); s++, digits++)
            nonzero |= *s != '0';
    if (digits && (*s == 'e' || *s == 'E')) {
        const char *e = s + 1;
        if (*e == '+' || *e == '-')
            e++;
        if (is_digit(*e)) {
            while (is_digit(*e))
                e++;
            s = e;
        }
    }
    if (!digits || *s) {
        st = CB_ERR_SYNTAX;
        w = digits && (*s == 'x' || *s == 'X') ? "not a decimal number (hexadecimal is not accepted)"
                                               : "not a number";
        goto done;
    }
    errno = 0;
    char *end;
    v = strtod(text, &end);
    if (end != s) {
        st = CB_ERR_SYNTAX;
        w = "not a number";
    } else if (isinf(v)) {
        st = CB_ERR_RANGE;
        w = "too large (beyond the range of a double)";
    } else if (nonzero && !(fabs(v) >= CB_PARSE_TINY)) {
        st = CB_ERR_RANGE;
        w = "too small (a nonzero magnitude below 1e-300)";
    } else {
        *out = v;
    }
done:
    if (why)
        *why = w;
    return st;
}

cb_status cb_parse_int(const char *text, int *out, const char **why)
{
    double v;
    cb_status st = cb_parse_real(text, &v, why);
    if (st != CB_OK)
        return st;
    if (!out) {
        if (why)
            *why = "not a number";
        return CB_ERR_SYNTAX;
    }
    if (v != floor(v)) {
        if (why)
            *why = "not a whole number";
        return CB_ERR_RANGE;
    }
    if (v < (double)INT_MIN || v > (double)INT_MAX) {
        if (why)
            *why = "too large for an integer";
        return CB_ERR_RANGE;
    }
    *out = (int)v;
    return CB_OK;
}

/* ---- rows ------------------------------------------------------------------ */

size_t cb_param_def_count(void) { return sizeof table / sizeof table[0]; }

_Static_assert(sizeof table / sizeof table[0] <= CB_DESIGN_KEYS_MAX,
               "cb_design.given[] is smaller than the parameter table");

size_t cb_param_def_index(const cb_param_def *p) { return (size_t)(p - table); }

void cb_param_mark_given(void *base, const cb_param_def *p, int given)
{
    if (p->target == CB_TARGET_DESIGN)
        ((cb_design *)base)->given[cb_param_def_index(p)] = given ? 1 : 0;
}

int cb_param_is_given(const void *base, const cb_param_def *p)
{
    return p->target == CB_TARGET_DESIGN && ((const cb_design *)base)->given[cb_param_def_index(p)];
}

const cb_param_def *cb_param_def_at(size_t i)
{
    return i < cb_param_def_count() ? &table[i] : NULL;
}

const cb_param_def *cb_param_def_find(const char *section, const char *key)
{
    if (!section || !key)
        return NULL;
    for (size_t i = 0; i < cb_param_def_count(); i++)
        if (strcmp(table[i].section, section) == 0 && strcmp(table[i].key, key) == 0)
            return &table[i];
    return NULL;
}

const cb_param_def *cb_param_section_first(const char *section)
{
    if (!section)
        return NULL;
    for (size_t i = 0; i < cb_param_def_count(); i++)
        if (strcmp(table[i].section, section) == 0)
            return &table[i];
    return NULL;
}

void cb_param_def_name(const cb_param_def *p, char *buf, size_t n)
{
    snprintf(buf, n, "%s.%s", p->section, p->key);
}

/* ", "-separated list into buf: the keys of a section, or every section. */
static void list_keys(const char *section, char *buf, size_t n)
{
    buf[0] = '\0';
    for (size_t i = 0; i < cb_param_def_count(); i++) {
        if (strcmp(table[i].section, section) != 0)
            continue;
        size_t len = strlen(buf);
        if (len + 1 < n)
            snprintf(buf + len, n - len, "%s%s", len ? ", " : "", table[i].key);
    }
}

static void list_sections(char *buf, size_t n)
{
    buf[0] = '\0';
    for (size_t i = 0; i < cb_param_def_count(); i++) {
        if (i && strcmp(table[i].section, table[i - 1].section) == 0)
            continue;
        size_t len = strlen(buf);
        if (len + 1 < n)
            snprintf(buf + len, n - len, "%s%s", len ? ", " : "", table[i].section);
    }
}

static cb_status unknown_key(const char *section, const char *key, cb_error *err)
{
    char list[320], hint[CB_PARAM_NAME_MAX * 2 + 40] = "";
    suggest sg;
    if (!cb_param_section_first(section)) {
        suggest_init(&sg, section);
        for (size_t i = 0; i < cb_param_def_count(); i++)
            suggest_offer(&sg, table[i].section);
        if (suggest_best(&sg))
            snprintf(hint, sizeof hint, ": did you mean [%s]?", suggest_best(&sg));
        list_sections(list, sizeof list);
        return cb_error_set(err, CB_ERR_UNKNOWN_KEY, "unknown section [%s]%s (sections: %s)",
                            section, hint, list);
    }
    /* the closest key of the section; else the key in another section */
    suggest_init(&sg, key);
    for (size_t i = 0; i < cb_param_def_count(); i++)
        if (strcmp(table[i].section, section) == 0)
            suggest_offer(&sg, table[i].key);
    if (suggest_best(&sg)) {
        snprintf(hint, sizeof hint, ": did you mean '%s'?", suggest_best(&sg));
    } else {
        for (size_t i = 0; i < cb_param_def_count() && !hint[0]; i++)
            if (key[0] && strcmp(table[i].key, key) == 0)
                snprintf(hint, sizeof hint, ": did you mean '%s' in [%s]?", key, table[i].section);
    }
    list_keys(section, list, sizeof list);
    char name[2 * CB_PARAM_NAME_MAX];
    snprintf(name, sizeof name, "%s.%s", section, key);
    return cb_error_set_param(err, CB_ERR_UNKNOWN_KEY, name, "unknown key '%s' in [%s]%s (keys: %s)",
                              key, section, hint, list);
}

const cb_param_def *cb_param_def_lookup(const char *name, cb_error *err)
{
    if (!name) {
        cb_error_set(err, CB_ERR_INPUT, "parameter name is NULL");
        return NULL;
    }
    const char *dot = strchr(name, '.');
    char section[CB_PARAM_NAME_MAX];
    if (!dot || dot == name || !dot[1] || (size_t)(dot - name) >= sizeof section) {
        cb_error_set(err, CB_ERR_UNKNOWN_KEY,
                     "parameter name '%s' is not section.key (e.g. cam.stroke_mm)", name);
        return NULL;
    }
    memcpy(section, name, (size_t)(dot - name));
    section[dot - name] = '\0';
    const cb_param_def *p = cb_param_def_find(section, dot + 1);
    if (!p)
        unknown_key(section, dot + 1, err);
    return p;
}

/* ---- values ------------------------------------------------------------------ */

static void *field_of(void *base, const cb_param_def *p) { return (char *)base + p->offset; }

static const void *cfield_of(const void *base, const cb_param_def *p)
{
    return (const char *)base + p->offset;
}

static double to_si(const cb_param_def *p, double v) { return v * p->scale + p->shift; }

static double from_si(const cb_param_def *p, double v) { return (v - p->shift) / p->scale; }

static int equal_nocase(const char *a, const char *b)
{
    for (; *a && *b; a++, b++)
        if (tolower((unsigned char)*a) != tolower((unsigned char)*b))
            return 0;
    return *a == *b;
}

static const cb_param_word *word_find(const cb_param_def *p, const char *text)
{
    for (size_t i = 0; i < p->nwords; i++)
        if (equal_nocase(text, p->words[i].word))
            return &p->words[i];
    return NULL;
}

static const char *word_of_mode(const cb_param_def *p, int mode)
{
    for (size_t i = 0; i < p->nwords; i++)
        if (p->words[i].mode == mode)
            return p->words[i].word;
    return NULL;
}

/* "a, b, c" */
static void list_words(const cb_param_def *p, char *buf, size_t n)
{
    buf[0] = '\0';
    for (size_t i = 0; i < p->nwords; i++) {
        size_t len = strlen(buf);
        if (len + 1 < n)
            snprintf(buf + len, n - len, "%s%s", i ? ", " : "", p->words[i].word);
    }
}

static const char *unit_sep(const cb_param_def *p) { return p->unit[0] ? " " : ""; }

/* A number for row p, in engineering units: range (and integer) checks. */
static cb_status check_number(const cb_param_def *p, double v, cb_error *err)
{
    char name[CB_PARAM_NAME_MAX];
    cb_param_def_name(p, name, sizeof name);
    if (!isfinite(v))
        return cb_error_set_range(err, CB_ERR_RANGE, name, v, p->min, p->max,
                                  "[%s] %s = %g is not a finite number (range [%g, %g]%s%s)",
                                  p->section, p->key, v, p->min, p->max, unit_sep(p), p->unit);
    if (v < p->min || v > p->max)
        return cb_error_set_range(err, CB_ERR_RANGE, name, v, p->min, p->max,
                                  "[%s] %s = %g is out of range [%g, %g]%s%s", p->section,
                                  p->key, v, p->min, p->max, unit_sep(p), p->unit);
    if (p->kind == CB_PARAM_INT && v != floor(v))
        return cb_error_set_range(err, CB_ERR_RANGE, name, v, p->min, p->max,
                                  "[%s] %s = %g must be an integer", p->section, p->key, v);
    return CB_OK;
}

/* Store a checked number. */
static void store_number(void *base, const cb_param_def *p, double v)
{
    if (p->kind == CB_PARAM_INT) {
        *(int *)field_of(base, p) = (int)v;
        return;
    }
    *(double *)field_of(base, p) = to_si(p, v);
    if (p->kind == CB_PARAM_REAL_OR_WORD)
        *(int *)((char *)base + p->mode_offset) = p->number_mode;
}

static void store_word(void *base, const cb_param_def *p, const cb_param_word *w)
{
    if (p->kind == CB_PARAM_WORD) {
        *(int *)field_of(base, p) = w->mode;
    } else {
        *(int *)((char *)base + p->mode_offset) = w->mode;
        *(double *)field_of(base, p) = 0.0; /* unused: one stored form per value */
    }
}

cb_status cb_param_set_number(void *base, const cb_param_def *p, double v, cb_error *err)
{
    char name[CB_PARAM_NAME_MAX];
    cb_param_def_name(p, name, sizeof name);
    if (p->kind != CB_PARAM_REAL && p->kind != CB_PARAM_INT && p->kind != CB_PARAM_REAL_OR_WORD)
        return cb_error_set_param(err, CB_ERR_INPUT, name,
                                  "[%s] %s takes a text, not a number", p->section, p->key);
    cb_status st = check_number(p, v, err);
    if (st == CB_OK)
        store_number(base, p, v);
    return st;
}

cb_status cb_param_set_text(void *base, const cb_param_def *p, const char *text,
                            const char *dir, cb_error *err)
{
    char name[CB_PARAM_NAME_MAX];
    cb_param_def_name(p, name, sizeof name);
    if (!text)
        return cb_error_set_param(err, CB_ERR_INPUT, name, "[%s] %s: NULL text", p->section,
                                  p->key);
    char list[256];
    switch (p->kind) {
    case CB_PARAM_REAL_OR_WORD: {
        const cb_param_word *w = word_find(p, text);
        if (w) {
            store_word(base, p, w);
            return CB_OK;
        }
    }
    /* fall through */
    case CB_PARAM_REAL:
    case CB_PARAM_INT: {
        double v;
        const char *why;
        cb_status st = cb_parse_real(text, &v, &why);
        if (st == CB_ERR_SYNTAX && p->kind == CB_PARAM_REAL_OR_WORD) {
            list_words(p, list, sizeof list);
            return cb_error_set_param(err, CB_ERR_SYNTAX, name,
                                      "[%s] %s = '%s' is neither a number nor one of %s",
                                      p->section, p->key, text, list);
        }
        if (st != CB_OK)
            return cb_error_set_param(err, st, name, "[%s] %s = '%s' is %s", p->section,
                                      p->key, text, why);
        return cb_param_set_number(base, p, v, err);
    }
    case CB_PARAM_WORD: {
        const cb_param_word *w = word_find(p, text);
        if (!w) {
            list_words(p, list, sizeof list);
            return cb_error_set_param(err, CB_ERR_RANGE, name, "[%s] %s = '%s' is unknown (%s)",
                                      p->section, p->key, text, list);
        }
        store_word(base, p, w);
        return CB_OK;
    }
    case CB_PARAM_NAME: {
        const size_t len = strlen(text);
        if (len == 0 || len >= p->size)
            return cb_error_set_param(err, CB_ERR_RANGE, name,
                                      "[%s] %s = '%s' must be 1-%zu characters", p->section,
                                      p->key, text, p->size - 1);
        if (p->name_known && !p->name_known(text, list, sizeof list))
            return cb_error_set_param(err, CB_ERR_RANGE, name,
                                      "[%s] %s = '%s' is unknown (known: %s)", p->section,
                                      p->key, text, list);
        memcpy(field_of(base, p), text, len + 1);
        return CB_OK;
    }
    case CB_PARAM_PATH: {
        char *dst = field_of(base, p);
        const int join = text[0] != '\0' && text[0] != '/' && dir && dir[0];
        const char *sep = join && dir[strlen(dir) - 1] != '/' ? "/" : "";
        const size_t need = strlen(text) + (join ? strlen(dir) + strlen(sep) : 0);
        if (need >= p->size)
            return cb_error_set_param(err, CB_ERR_RANGE, name,
                                      "[%s] %s: path longer than %zu characters", p->section,
                                      p->key, p->size - 1);
        if (join)
            snprintf(dst, p->size, "%s%s%s", dir, sep, text);
        else
            memcpy(dst, text, strlen(text) + 1);
        return CB_OK;
    }
    }
    return cb_error_set(err, CB_ERR_INPUT, "internal: parameter kind %d", (int)p->kind);
}

void cb_param_set_references(void *base, cb_param_target target)
{
    for (size_t i = 0; i < cb_param_def_count(); i++) {
        const cb_param_def *p = &table[i];
        if (p->target != target)
            continue;
        if (p->kind == CB_PARAM_REAL || p->kind == CB_PARAM_INT)
            store_number(base, p, p->reference);
        else
            cb_param_set_text(base, p, p->reference_text, NULL, NULL);
    }
}

/* REAL_OR_WORD: the stored mode is the number's */
static int holds_number(const void *base, const cb_param_def *p)
{
    if (p->kind == CB_PARAM_REAL || p->kind == CB_PARAM_INT)
        return 1;
    if (p->kind == CB_PARAM_REAL_OR_WORD)
        return *(const int *)((const char *)base + p->mode_offset) == p->number_mode;
    return 0;
}

static double number_of(const void *base, const cb_param_def *p)
{
    if (p->kind == CB_PARAM_INT)
        return (double)*(const int *)cfield_of(base, p);
    return from_si(p, *(const double *)cfield_of(base, p));
}

cb_status cb_param_get_number(const void *base, const cb_param_def *p, double *v,
                              cb_error *err)
{
    char name[CB_PARAM_NAME_MAX];
    cb_param_def_name(p, name, sizeof name);
    if (!holds_number(base, p)) {
        char text[64] = "";
        if (p->kind == CB_PARAM_REAL_OR_WORD || p->kind == CB_PARAM_WORD)
            cb_param_get_text(base, p, text, sizeof text, NULL);
        if (text[0])
            return cb_error_set_param(err, CB_ERR_INPUT, name, "[%s] %s is '%s', not a number",
                                      p->section, p->key, text);
        return cb_error_set_param(err, CB_ERR_INPUT, name, "[%s] %s is a text, not a number",
                                  p->section, p->key);
    }
    *v = number_of(base, p);
    return CB_OK;
}

/* The shortest %g text of a REAL value that reads back to exactly the
 * stored SI double (%.10g would write 1/3 as 0.3333333333, another design). */
static void real_text(const cb_param_def *p, double si, char *buf, size_t n)
{
    const double v0 = from_si(p, si);
    /* from 6 digits (%g's own): fewer would write 40 as 4e+01 */
    for (int prec = 6; prec <= 17; prec++) {
        snprintf(buf, n, "%.*g", prec, v0);
        double v;
        if (cb_parse_real(buf, &v, NULL) == CB_OK && to_si(p, v) == si)
            return;
    }
    /* (x - shift) / scale may land an ulp off the value that gives x back */
    double up = v0, down = v0;
    for (int k = 0; k < 8; k++) {
        up = nextafter(up, INFINITY);
        down = nextafter(down, -INFINITY);
        const double c[2] = {up, down};
        for (int j = 0; j < 2; j++)
            if (to_si(p, c[j]) == si) {
                snprintf(buf, n, "%.17g", c[j]);
                return;
            }
    }
    snprintf(buf, n, "%.17g", v0); /* no decimal value maps to si exactly */
}

cb_status cb_param_get_text(const void *base, const cb_param_def *p, char *buf, size_t n,
                            cb_error *err)
{
    char name[CB_PARAM_NAME_MAX];
    cb_param_def_name(p, name, sizeof name);
    char tmp[64];
    const char *text = tmp;
    switch (p->kind) {
    case CB_PARAM_INT:
        snprintf(tmp, sizeof tmp, "%d", *(const int *)cfield_of(base, p));
        break;
    case CB_PARAM_REAL_OR_WORD:
        if (!holds_number(base, p)) {
            text = word_of_mode(p, *(const int *)((const char *)base + p->mode_offset));
            if (!text)
                return cb_error_set_param(err, CB_ERR_INPUT, name, "[%s] %s: mode %d is unknown",
                                          p->section, p->key,
                                          *(const int *)((const char *)base + p->mode_offset));
            break;
        }
    /* fall through */
    case CB_PARAM_REAL:
        real_text(p, *(const double *)cfield_of(base, p), tmp, sizeof tmp);
        break;
    case CB_PARAM_WORD:
        text = word_of_mode(p, *(const int *)cfield_of(base, p));
        if (!text)
            return cb_error_set_param(err, CB_ERR_INPUT, name, "[%s] %s: value %d is unknown",
                                      p->section, p->key, *(const int *)cfield_of(base, p));
        break;
    case CB_PARAM_PATH:
    case CB_PARAM_NAME:
        text = cfield_of(base, p);
        if (!memchr(text, '\0', p->size))
            return cb_error_set_param(err, CB_ERR_INPUT, name,
                                      "[%s] %s is not terminated within %zu characters",
                                      p->section, p->key, p->size);
        break;
    }
    if (!buf || strlen(text) >= n)
        return cb_error_set_param(err, CB_ERR_RANGE, name,
                                  "[%s] %s: its text needs %zu bytes, the buffer has %zu",
                                  p->section, p->key, strlen(text) + 1, buf ? n : 0);
    memcpy(buf, text, strlen(text) + 1);
    return CB_OK;
}

cb_status cb_param_check(const void *base, const cb_param_def *p, cb_error *err)
{
    char buf[CB_PATH_MAX];
    switch (p->kind) {
    case CB_PARAM_REAL:
    case CB_PARAM_INT:
        return check_number(p, number_of(base, p), err);
    case CB_PARAM_REAL_OR_WORD:
        if (holds_number(base, p))
            return check_number(p, number_of(base, p), err);
        return cb_param_get_text(base, p, buf, sizeof buf, err);
    case CB_PARAM_WORD:
        return cb_param_get_text(base, p, buf, sizeof buf, err);
    case CB_PARAM_PATH:
        return cb_param_get_text(base, p, buf, sizeof buf, err);
    case CB_PARAM_NAME: {
        cb_status st = cb_param_get_text(base, p, buf, sizeof buf, err);
        if (st != CB_OK)
            return st;
        char list[256];
        char name[CB_PARAM_NAME_MAX];
        cb_param_def_name(p, name, sizeof name);
        if (!buf[0])
            return cb_error_set_param(err, CB_ERR_RANGE, name, "[%s] %s is empty", p->section,
                                      p->key);
        if (p->name_known && !p->name_known(buf, list, sizeof list))
            return cb_error_set_param(err, CB_ERR_RANGE, name,
                                      "[%s] %s = '%s' is unknown (known: %s)", p->section,
                                      p->key, buf, list);
        return CB_OK;
    }
    }
    return cb_error_set(err, CB_ERR_INPUT, "internal: parameter kind %d", (int)p->kind);
}

/* ---- files ------------------------------------------------------------------ */

typedef struct apply_ctx {
    void *const *base;
    const char *dir;
    const char *const *sections;
    int skip;  /* inside a section that is not applied */
    int found; /* an applied section appeared */
} apply_ctx;

static int listed(const char *const *list, const char *s)
{
    for (; *list; list++)
        if (strcmp(*list, s) == 0)
            return 1;
    return 0;
}

static void list_allowed(const char *const *list, char *buf, size_t n)
{
    buf[0] = '\0';
    for (; *list; list++) {
        size_t len = strlen(buf);
        if (len + 1 < n)
            snprintf(buf + len, n - len, "%s[%s]", len ? ", " : "", *list);
    }
}

static cb_status apply_item(void *user, const cb_ini_item *it, cb_error *err)
{
    apply_ctx *c = user;
    if (!it->key) {
        c->skip = 0;
        const cb_param_def *first = cb_param_section_first(it->section);
        char list[256];
        if (c->sections) {
            if (listed(c->sections, it->section) && first && c->base[first->target]) {
                c->found = 1;
                return CB_OK;
            }
            if (!first) { /* not ours: notes, another tool's settings */
                c->skip = 1;
                return CB_OK;
            }
            list_allowed(c->sections, list, sizeof list);
            return cb_error_set_param(err, CB_ERR_UNKNOWN_KEY, it->section,
                                      "section [%s] is not read from this file (it may hold %s)",
                                      it->section, list);
        }
        if (!first)
            return unknown_key(it->section, "", err);
        if (!c->base[first->target])
            return cb_error_set_param(err, CB_ERR_UNKNOWN_KEY, it->section,
                                      "section [%s] is not read from this file", it->section);
        c->found = 1;
        return CB_OK;
    }
    if (c->skip)
        return CB_OK;
    const cb_param_def *p = cb_param_def_find(it->section, it->key);
    if (!p)
        return unknown_key(it->section, it->key, err);
    cb_status st = cb_param_set_text(c->base[p->target], p, it->value, c->dir, err);
    if (st == CB_OK)
        cb_param_mark_given(c->base[p->target], p, 1);
    return st;
}

cb_status cb_param_apply_file(const char *path, void *const base[CB_TARGET_COUNT],
                              const char *const *sections, int *found, cb_error *err)
{
    char dir[CB_PATH_MAX] = "";
    const char *slash = path ? strrchr(path, '/') : NULL;
    if (slash) {
        if ((size_t)(slash - path) >= sizeof dir)
            return cb_error_set(err, CB_ERR_FILE, "%s: directory name longer than %zu characters",
                                path, sizeof dir - 1);
        memcpy(dir, path, (size_t)(slash - path));
        dir[slash - path] = '\0';
        if (slash == path)
            snprintf(dir, sizeof dir, "/");
    }
    apply_ctx c = {base, dir, sections, 0, 0};
    cb_status st = cb_ini_parse_file(path, apply_item, &c, err);
    if (found)
        *found = c.found;
    return st;
}

cb_status cb_param_apply_text(const char *text, const char *origin, const char *dir,
                              void *const base[CB_TARGET_COUNT],
                              const char *const *sections, int *found, cb_error *err)
{
    if (!text)
        return cb_error_set(err, CB_ERR_INPUT, "%s: NULL text", origin ? origin : "(text)");
    apply_ctx c = {base, dir, sections, 0, 0};
    cb_status st = cb_ini_parse_text(text, strlen(text), origin ? origin : "(text)", apply_item,
                                     &c, err);
    if (found)
        *found = c.found;
    return st;
}

/* ---- the public view ---------------------------------------------------------- */

static const char *const target_names[CB_TARGET_COUNT] = {"design", "study"};

static void fill_info(const cb_param_def *p, cb_param_info *info)
{
    memset(info, 0, sizeof *info);
    cb_param_def_name(p, info->name, sizeof info->name);
    info->section = p->section;
    info->key = p->key;
    info->unit = p->unit;
    info->target = target_names[p->target];
    info->kind = p->kind;
    info->reference = p->reference;
    info->reference_text = p->kind == CB_PARAM_REAL || p->kind == CB_PARAM_INT
                               ? NULL : p->reference_text;
    info->min = p->min;
    info->max = p->max;
    for (size_t i = 0; i < p->nwords && i < CB_PARAM_WORDS_MAX; i++)
        info->words[info->nwords++] = p->words[i].word;
    info->description = p->description;
    info->origin = p->origin;
}

size_t cb_param_count(void) { return cb_param_def_count(); }

cb_status cb_param_info_at(size_t i, cb_param_info *info)
{
    const cb_param_def *p = cb_param_def_at(i);
    if (!p || !info)
        return CB_ERR_INPUT;
    fill_info(p, info);
    return CB_OK;
}

cb_status cb_param_lookup(const char *name, cb_param_info *info, cb_error *err)
{
    const cb_param_def *p = cb_param_def_lookup(name, err);
    if (!p)
        return err ? err->status : CB_ERR_UNKNOWN_KEY;
    if (!info)
        return cb_error_set(err, CB_ERR_INPUT, "cb_param_lookup: NULL info");
    fill_info(p, info);
    return CB_OK;
}

/* Text for a Markdown table cell: '|' escaped. */
static void md_cell(FILE *f, const char *text)
{
    for (const char *c = text; *c; c++) {
        if (*c == '|')
            fputc('\\', f);
        fputc(*c, f);
    }
}

cb_status cb_param_write_markdown(const cb_design *d, FILE *f, cb_error *err)
{
    if (!f)
        return cb_error_set(err, CB_ERR_INPUT, "cb_param_write_markdown: NULL file");
    cb_design ref;
    if (!d) {
        cb_design_reference(&ref);
        d = &ref;
    }
    const char *section = "";
    for (size_t i = 0; i < cb_param_def_count(); i++) {
        const cb_param_def *p = &table[i];
        if (p->target != CB_TARGET_DESIGN)
            continue;
        if (strcmp(p->section, section) != 0) {
            section = p->section;
            fprintf(f, "\n**[%s]**\n\n| key | unit | reference | range | meaning | origin |\n"
                       "|---|---|---|---|---|---|\n", section);
        }
        char text[CB_PATH_MAX], words[256];
        cb_status st = cb_param_get_text(d, p, text, sizeof text, err);
        if (st != CB_OK)
            return st;
        const int numeric = holds_number(d, p);
        list_words(p, words, sizeof words);
        fprintf(f, "| `%s` | ", p->key);
        switch (p->kind) {
        case CB_PARAM_REAL:
        case CB_PARAM_INT:
            fprintf(f, "%s | %.6g | %g .. %g | ", p->unit[0] ? p->unit : "-", number_of(d, p),
                    p->min, p->max);
            break;
        case CB_PARAM_REAL_OR_WORD:
            fprintf(f, "%s | ", p->unit[0] ? p->unit : "-");
            if (numeric)
                fprintf(f, "%.6g", number_of(d, p));
            else
                fputs(text, f);
            fprintf(f, " | %s, or %g .. %g | ", words, p->min, p->max);
            break;
        case CB_PARAM_WORD:
            fprintf(f, "text | %s | %s | ", text, words);
            break;
        case CB_PARAM_PATH:
        case CB_PARAM_NAME:
            fputs("text | ", f);
            md_cell(f, text[0] ? text : "(none)");
            fputs(" | | ", f);
            break;
        }
        md_cell(f, p->description);
        fputs(" | ", f);
        md_cell(f, p->origin);
        fputs(" |\n", f);
    }
    if (ferror(f))
        return cb_error_set(err, CB_ERR_FILE, "key reference: write error");
    return CB_OK;
}
