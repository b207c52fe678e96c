/* camboost: piston force balance (paper §3.2 eq. 6, fig. 4; docs/model.md §4).
 * API and sign conventions: camboost/forces.h.
 *
 * ======================================================================
 * Derivation (as implemented)
 * ======================================================================
 *
 * Frame.  Cam ring fixed, block turning at constant omega = dtheta/dt.  At the
 * piston use (e_r, e_t): e_r outward along its axis, e_t = z x e_r toward
 * increasing theta.  Vectors below are written (r, t) components; the planar
 * moment of force (Fr, Ft) applied at (x, y) about a point is x Ft - y Fr.
 * Origin for moments: the roller centre O = rho e_r (about the block axis
 * where stated).
 *
 * Kinematics [paper eqs. 1-2].  rho' = drho/dtheta, s = sqrt(rho^2+rho'^2).
 *   V = rho' omega,  rho_dd = rho'' omega^2,
 *   centre of mass (taken at O) acceleration, constant omega:
 *   a_r = (rho'' - rho) omega^2,  a_t = 2 rho' omega^2  (Coriolis 2 omega V).
 *   (Assumption: the piston's centre of mass really lies a few mm inward of
 *   O; that offset c would add a moment m a_t c about O, at most ~500 N x
 *   5 mm = 2.5 N m against guide moments ~ R l ~ 200 N m, and a term in
 *   L.  Taking it at O keeps the inputs to the brief's list and matches
 *   dL/dt = 2 m rho rho' omega^2.  Roller spin inertia is neglected: the
 *   spin changes slowly with s.)
 * Pressure angle: tan phi = rho'/rho, cos phi = rho/s, sin phi = rho'/s (no
 * trig calls).  Pitch tangent t = (sin phi, cos phi) = velocity direction of
 * O for omega > 0 (v_O = omega (rho', rho) = omega s t); outward normal
 * n = (cos phi, -sin phi); t = z x n.  Contact point C = O + r_r n.
 *
 * Roller spin.  Rolling without slip on the fixed cam: the roller's material
 * point at C has zero absolute velocity, v_O + Omega z x (r_r n) = 0, i.e.
 * omega s t + Omega r_r t = 0, so Omega = -omega s / r_r.  Relative to the
 * piston (which turns with the block at omega): omega_rel = Omega - omega
 * = -omega (s/r_r + 1), so sign(omega_rel) = -sign(omega) always.  Bushing
 * sliding speed V_rb = r_pin |omega_rel| = r_pin |omega| (s/r_r + 1).
 *
 * Roller/bushing friction: the friction circle.  The bushing's Coulomb
 * moment on the roller is -mu_rb N r_pin sign(omega_rel), N the pin load,
 * taken = R_CAM (the roller's own inertia force is small and is carried
 * through the pin; its spin inertia is neglected).  Moments on the roller
 * about O: the cam force must supply +mu_rb R r_pin sign(omega_rel), i.e.
 * its line of action is offset from O by mu_rb r_pin.  Acting at C (lever
 * r_r) this is a tilt gamma of the force off -n:
 *     sin gamma = mu_rb r_pin / r_r,
 *     direction d = -cos gamma n + sign(omega_rel) sin gamma t
 *                 = -cos gamma n - s_w sin gamma t,   s_w = sign(omega),
 * so that (r_r n) x (R d) = R r_r sin gamma sign(omega_rel) = +mu R r_pin
 * sign(omega_rel): the cam keeps the roller spinning against the bushing.
 * (The paper's phi_RB = atan(cof_RB), eq. 10, tilts the cam force by the
 * full friction angle; here the friction circle of radius ~ mu r_pin is
 * moved out to the contact radius r_r, hence the factor r_pin/r_r; with
 * r_pin = r_r it is asin(mu) = atan(mu) + O(mu^3).)  The tilt costs
 *     (R r_r sin gamma) |omega_rel| = mu_rb R V_rb = P_rb
 * in the bushing, which is the definition of P_rb used below (consistent by
 * construction; test_forces checks it from the output force vector).
 * Expanding d with psi = phi - s_w gamma:
 *     d = (-cos psi, sin psi),  cam force on roller = R (-cos psi, sin psi).
 *
 * Bore reactions.  Lateral N_H e_t, N_F e_t on the piston at the guide
 * edges, on the axis at -l_H, -l_F from O (l = rho - r_guide, fixed block
 * radii, so the arms move with rho).  A lateral N > 0 (along +e_t) comes
 * from a wall on the -e_t side: it acts at lateral offset y = -sign(N) D/2.
 * Its axial Coulomb friction f = -mu_pb |N| s_v e_r (s_v = sign V) acts there
 * too.  Moments about O:
 *     lateral:  (-l)(N) - y (0)         = -l N
 *     friction: (-l)(0) - y f = sign(N)(D/2)(-mu |N| s_v) = -mu s_v (D/2) N
 * so the friction moment is linear in N; only the axial friction force
 * -mu s_v |N| is piecewise linear.  Moment arm of guide j:
 *     k_j = l_j + s_v mu_j D_j / 2.
 *
 * Hydraulic force F = p_head A_a + p_foot A_f - p_case A_h along +e_r on the
 * axis (no moment about O) [MODEL §1, paper eq. 6].
 *
 * Equations (paper eq. 6 with inertia; m a = sum of forces):
 *   (r)  -R cos psi + F - s_v (mu_H |N_H| + mu_F |N_F|) = m a_r
 *   (t)   R sin psi + N_H + N_F                         = m a_t
 *   (M)  -q R - k_H N_H - k_F N_F                        = 0,
 *        q = s_w mu_rb r_pin = s_w r_r sin gamma  (cam-force moment about O
 *        is R (r_r n x d) = -q R).
 * (t) and (M) are linear in (N_H, N_F) given R:
 *   dk  = k_H - k_F   (= -(r_gh - r_gf) without friction: never 0)
 *   N_H = a_H R + b_H,  a_H = (k_F sin psi - q)/dk,  b_H = -k_F m a_t/dk
 *   N_F = a_F R + b_F,  a_F = (q - k_H sin psi)/dk,  b_F =  k_H m a_t/dk
 * and (r) becomes one scalar piecewise-linear equation in R:
 *   G(R) = R cos psi + s_v (mu_H |a_H R + b_H| + mu_F |a_F R + b_F|)
 *        = F - m a_r  =: B   (net outward axial load incl. centrifugal).
 * G has at most two kinks (where N_H or N_F changes sign).  Instead of
 * guessing the signs of N_H, N_F and correcting (which can flip-flop when the
 * system is not monotone), G is walked piece by piece over R >= 0: on each
 * piece the signs are fixed and the slope is
 *   gain = cos psi + s_v (mu_H sgn(N_H) a_H + mu_F sgn(N_F) a_F),
 * the axial load carried per newton of cam force.  The roots of G = B on
 * R >= 0 are counted exactly (no iteration, no sign guessing):
 *  - one root: R = R_left + (B - G(R_left))/gain on its piece (always an
 *    increasing piece); the unique solution;
 *  - gain <= CB_FORCES_MIN_GAIN on the last, unbounded piece (the branch
 *    that carries large loads, where sgn N_j = sgn a_j): self-locking, the
 *    cam force needed grows without bound (pumping: gain = cos psi -
 *    mu_H |a_H| - mu_F |a_F|; when motoring the friction adds to the gain
 *    there, so a motoring piston never locks);
 *  - no root: B < min G, R_CAM would be negative: lift-off;
 *  - several roots: only possible where a non-monotone small-load piece
 *    (kinks set by the Coriolis terms b_j, i.e. net loads of the order of
 *    the Coriolis force, up to a few hundred N at top speed, and guide
 *    friction ~ 0.5; never seen at boundary-level friction <= 0.15) meets B:
 *    several contact states balance the load, reported as locking
 *    (indeterminate).  This is what a flip-flop of assumed signs would be;
 *    here it is detected, never iterated.
 * |dk| too small or dk >= 0 (guide friction moments cancelling the guide
 * span: drawer wedging) makes the 3x3 singular: reported as locking.  The
 * 3x3 determinant is +-dk * gain, so these are exactly the singular
 * cases.
 *
 * Torque on the block.  Angular momentum of the piston about the block axis
 * (mass at O): L = m rho^2 omega, dL/dt = 2 m rho rho' omega^2.  Forces on
 * the piston from the block (pressures, guides) have moment -T about the
 * axis; the cam's has M_cam, so M_cam - T = dL/dt:
 *   T = M_cam - 2 m rho rho' omega^2.
 * M_cam (force R d at C = ((rho + r_r cos phi), -r_r sin phi)):
 *   M_cam = R [(rho + r_r cos phi) sin psi - r_r sin phi cos psi]
 *         = R [rho sin psi + r_r sin(psi - phi)] = R (rho sin psi - q).
 * Lossless and massless: R = F/cos phi and T = F rho tan phi = F rho'
 * (virtual work, MODEL §4).  Equivalently, from the reactions:
 *   T = -sum_j N_j (r_guide_j - s_v mu_j D_j/2)   (test_forces checks both).
 *
 * Energy identity (what the tests check).  KE = m (V^2 + rho^2 omega^2)/2,
 * dKE/dt = m rho' omega^3 (rho'' + rho).  The cam force does no work (its
 * point of application on the roller is at rest); pressures do F V; guide
 * friction does -P_pb; the bushing dissipates P_rb inside the piston; the
 * block receives T omega.  Hence, pointwise:
 *   T omega = F rho' omega - P_rb - P_pb - m rho' omega^3 (rho'' + rho).
 *
 * Bearing load contribution: F_cam - m a = (-R cos psi - m a_r,
 * R sin psi - m a_t) in (e_r, e_t) (see forces.h).
 *
 * Friction coefficients: mu_rb = cof_rb(V_rb, p*_rb), mu_j = cof_pb(|V|,
 * p*_j), fixed-point passes starting from the frictionless solve.  If the
 * frictionless pass already fails (lift-off at B < 0) the failure is
 * returned: friction could only rescue a contact whose net load is below
 * the Coriolis-induced guide friction, a corner not worth a special path.
 * At omega = 0 nothing rolls or slides: no tilt (s_w = 0) and no guide
 * friction (s_v = 0), whatever the callbacks return.
 * ====================================================================== */
#include "camboost/forces.h"
#include "forces_impl.h"

#include <math.h>
#include <stdbool.h>

static inline double sgn(double x) { return (double)((x > 0.0) - (x < 0.0)); }

/* Friction-independent part of one state. */
typedef struct fb_state {
    double cphi, sphi; /* cos, sin of the pressure angle */
    double s_w, s_v;   /* sign(omega), sign(V) */
    double lh, lf;     /* lever arms roller centre -> guide edges */
    double span;       /* lf - lh = r_gh - r_gf > 0 */
    double m_at;       /* m * a_t = 2 m rho' omega^2 */
    double b;          /* B = F - m a_r */
    double half_dh, half_df;
    double r_pin, r_r;
} fb_state;

typedef struct fb_solution {
    double r, nh, nf;  /* R_CAM, N_H, N_F */
    double cpsi, spsi; /* effective cam-force angle */
    double q;          /* s_w mu_rb r_pin */
} fb_solution;

typedef enum fb_result {
    FB_OK = 0,
    FB_LIFTOFF,
    FB_LOCKED_GAIN,
    FB_LOCKED_WEDGE,
    FB_INDETERMINATE
} fb_result;

/* The solution for cam force r: the guide reactions are linear in it. */
static fb_result fb_fill(fb_solution *sol, double r, double ah, double bh,
                         double af, double bf, double cpsi, double spsi, double q)
{
    sol->r = r;
    sol->nh = ah * r + bh;
    sol->nf = af * r + bf;
    sol->cpsi = cpsi;
    sol->spsi = spsi;
    sol->q = q;
    return FB_OK;
}

/* The solve without friction (every coefficient 0), the first of every
 * state: fb_solve's arithmetic with mu = 0 written out (no tilt, no bore
 * friction moments: G(R) = cos(phi) R), so that it costs one division
 * instead of fb_solve's square root and walk. The same numbers as
 * fb_solve(st, 0, 0, 0, ...). */
static inline fb_result fb_solve_frictionless(const fb_state *st, fb_solution *sol,
                                              double *diag)
{
    const double dk = st->lh - st->lf;
    if (!(dk < -CB_FORCES_MIN_WEDGE * st->span)) {
        *diag = dk;
        return FB_LOCKED_WEDGE;
    }
    const double cpsi = st->cphi;
    if (!(cpsi > CB_FORCES_MIN_GAIN)) {
        *diag = cpsi;
        return FB_LOCKED_GAIN;
    }
    if (!(st->b > 0.0)) {
        *diag = 0.0;
        return FB_LIFTOFF;
    }
    const double idk = 1.0 / dk;
    const double spsi = st->sphi;
    const double r = st->b / cpsi;
    sol->r = r;
    sol->nh = ((st->lf * spsi) * idk) * r + (-st->lf * st->m_at * idk);
    sol->nf = (-(st->lh * spsi) * idk) * r + (st->lh * st->m_at * idk);
    sol->cpsi = cpsi;
    sol->spsi = spsi;
    sol->q = 0.0;
    return FB_OK;
}

/* One solve with given coefficients.  On FB_LOCKED_GAIN *gain_out is the
 * offending slope; on FB_LIFTOFF it is G(0). */
static inline fb_result fb_solve(const fb_state *st, double mu_rb, double mu_h,
                                 double mu_f, double hint_nh, double hint_nf,
                                 fb_solution *sol, double *diag)
{
    /* sin gamma (< 1 checked by the caller); no tilt when the roller does
     * not spin (omega = 0: direction undefined, kinetic model gives 0). */
    const double sg = st->s_w != 0.0 ? mu_rb * st->r_pin / st->r_r : 0.0;
    const double cg = sqrt(1.0 - sg * sg);
    const double cpsi = st->cphi * cg + st->s_w * st->sphi * sg;
    const double spsi = st->sphi * cg - st->s_w * st->cphi * sg;
    const double q = st->s_w * mu_rb * st->r_pin;
    const double kh = st->lh + st->s_v * mu_h * st->half_dh;
    const double kf = st->lf + st->s_v * mu_f * st->half_df;
    const double dk = kh - kf;

    if (!(dk < -CB_FORCES_MIN_WEDGE * st->span)) {
        *diag = dk;
        return FB_LOCKED_WEDGE;
    }
    const double idk = 1.0 / dk;
    const double ah = (kf * spsi - q) * idk, bh = -kf * st->m_at * idk;
    const double af = (q - kh * spsi) * idk, bf = kh * st->m_at * idk;
    const double wh = st->s_v * mu_h, wf = st->s_v * mu_f;

    if (wh == 0.0 && wf == 0.0) {
        /* No bore friction: G(R) = cos(psi) R on every piece, one root
         * R = B / cos(psi) (the walk below gives the same); the point
         * solver's first pass of every state takes this path. */
        if (!(cpsi > CB_FORCES_MIN_GAIN)) {
            *diag = cpsi;
            return FB_LOCKED_GAIN;
        }
        if (!(st->b > 0.0)) {
            *diag = 0.0;
            return FB_LIFTOFF;
        }
        return fb_fill(sol, st->b / cpsi, ah, bh, af, bf, cpsi, spsi, q);
    }

    /* The common case without the walk: when every piece of G rises
     * (cos psi outweighs both friction terms whatever their signs) G has
     * at most one root, and with B above G(0) it lies on R > 0. The
     * reactions' signs of the previous solve (hint_nh, hint_nf: the
     * frictionless one) give the piece to try; if the root found there has
     * those signs it is the root, the one the walk finds (to round-off).
     * Otherwise, the walk. */
    const double rise = cpsi - fabs(wh * ah) - fabs(wf * af);
    if (rise > CB_FORCES_MIN_GAIN && hint_nh != 0.0 && hint_nf != 0.0 &&
        st->b > wh * fabs(bh) + wf * fabs(bf)) {
        const double sh = hint_nh > 0.0 ? 1.0 : -1.0, sf = hint_nf > 0.0 ? 1.0 : -1.0;
        const double gain = cpsi + wh * sh * ah + wf * sf * af;
        const double r = (st->b - wh * sh * bh - wf * sf * bf) / gain;
        if (r > 0.0 && (ah * r + bh) * sh >= 0.0 && (af * r + bf) * sf >= 0.0)
            return fb_fill(sol, r, ah, bh, af, bf, cpsi, spsi, q);
    }

    /* Kinks of G on R > 0, sorted. */
    double t[2];
    int nt = 0;
    if (ah != 0.0) {
        const double x = -bh / ah;
        if (x > 0.0)
            t[nt++] = x;
    }
    if (af != 0.0) {
        const double x = -bf / af;
        if (x > 0.0)
            t[nt++] = x;
    }
    if (nt == 2 && t[1] < t[0]) {
        const double tmp = t[0];
        t[0] = t[1];
        t[1] = tmp;
    }

    /* Walk the pieces (0, t0], (t0, t1], (t1, inf) (the first one closed at
     * 0), count the roots of G(R) = B.  On each piece the signs of N_H, N_F
     * are those at an interior point. */
    const double b = st->b;
    double left = 0.0;
    double g_left = wh * fabs(bh) + wf * fabs(bf); /* G(0) */
    double g_min = g_left, gain_min = INFINITY, r = 0.0;
    int roots = 0;
    for (int i = 0; i <= nt; i++) {
        const bool last = (i == nt);
        const double mid = last ? 2.0 * left + 1.0 : 0.5 * (left + t[i]);
        const double gain = cpsi + wh * sgn(ah * mid + bh) * ah +
                            wf * sgn(af * mid + bf) * af;
        gain_min = gain < gain_min ? gain : gain_min; /* fmin, inlined: finite */
        const bool at_left_ok = (i == 0) ? (b == g_left) : false;
        if (last) {
            /* the branch that carries large cam forces */
            if (!(gain > CB_FORCES_MIN_GAIN)) {
                *diag = gain;
                return FB_LOCKED_GAIN;
            }
            if (b > g_left || at_left_ok) {
                r = left + (b - g_left) / gain;
                roots++;
            }
            break;
        }
        const double g_right = g_left + gain * (t[i] - left);
        if (fabs(gain) <= CB_FORCES_MIN_GAIN) {
            if (b >= (g_left < g_right ? g_left : g_right) && b <= (g_left < g_right ? g_right : g_left))
                roots += 2; /* flat piece at the load: indeterminate */
        } else if (gain > 0.0 ? ((b > g_left || at_left_ok) && b <= g_right)
                              : ((b < g_left || at_left_ok) && b >= g_right)) {
            r = left + (b - g_left) / gain;
            roots++;
        }
        g_min = g_right < g_min ? g_right : g_min;
        left = t[i];
        g_left = g_right;
    }
    if (roots == 0) { /* B < min G: R_CAM would be negative */
        *diag = g_min;
        return FB_LIFTOFF;
    }
    if (roots > 1) { /* several contact states balance B */
        *diag = gain_min;
        return FB_INDETERMINATE;
    }
    return fb_fill(sol, r, ah, bh, af, bf, cpsi, spsi, q);
}

static cb_status fb_fail(cb_piston_forces *out, cb_piston_regime regime,
                         double f_hyd, cb_error *err, cb_status status,
                         const char *what, double value, double bound)
{
    *out = (cb_piston_forces){0};
    out->hydraulic_force_n = isfinite(f_hyd) ? f_hyd : 0.0;
    out->regime = regime;
    return cb_error_set(err, status, "piston force balance: %s = %g (bound %g)",
                        what, value, bound);
}

/* The point solver's friction coefficient: the prepared family's value
 * scaled, capped (as its callback cof_eval was). */
static inline double fb_cof(const friction_prep *p, const cb_friction_family *f, double mu,
                            double scale, double cap, double speed, double load)
{
    const double cof = scale * friction_prep_eval(p, f, mu, speed, load);
    return cof < cap ? cof : cap; /* fmin(cap, cof), NaN too */
}

static inline bool fb_pos(double x) { return isfinite(x) && x > 0.0; }
static inline bool fb_nonneg(double x) { return isfinite(x) && x >= 0.0; }

cb_status cb_piston_force_balance(const cb_piston_geometry *g,
                                  const cb_piston_input *in,
                                  const cb_piston_friction *fr,
                                  cb_piston_forces *out, cb_error *err)
{
    if (!out)
        return cb_error_set(err, CB_ERR_INPUT,
                            "piston force balance: output pointer is NULL");
    if (!g || !in) {
        *out = (cb_piston_forces){0};
        out->regime = CB_PISTON_INVALID;
        return cb_error_set(err, CB_ERR_INPUT,
                            "piston force balance: geometry or input pointer is NULL");
    }

    cb_status st = cb_piston_check(g, in, out, err);
    if (st != CB_OK)
        return st;
    return cb_piston_force_balance_trusted(g, in, fr, out, err);
}

cb_status cb_piston_check(const cb_piston_geometry *g,
                          const cb_piston_input *in, cb_piston_forces *out,
                          cb_error *err)
{
    /* ---- validation (geometry first, then the state) ---- */
#define FB_REQ(cond, name, val, bound, status)                               \
    do {                                                                     \
        if (!(cond))                                                         \
            return fb_fail(out, CB_PISTON_INVALID, 0.0, err, (status),       \
                           (name), (val), (bound));                          \
    } while (0)
    FB_REQ(fb_nonneg(g->area_annulus_m2), "area_annulus_m2", g->area_annulus_m2, 0.0, CB_ERR_INPUT);
    FB_REQ(fb_nonneg(g->area_foot_m2), "area_foot_m2", g->area_foot_m2, 0.0, CB_ERR_INPUT);
    FB_REQ(fb_nonneg(g->area_head_m2), "area_head_m2", g->area_head_m2, 0.0, CB_ERR_INPUT);
    FB_REQ(fb_pos(g->head_diameter_m), "head_diameter_m", g->head_diameter_m, 0.0, CB_ERR_INPUT);
    FB_REQ(fb_pos(g->foot_diameter_m), "foot_diameter_m", g->foot_diameter_m, 0.0, CB_ERR_INPUT);
    FB_REQ(fb_nonneg(g->mass_kg), "mass_kg", g->mass_kg, 0.0, CB_ERR_INPUT);
    FB_REQ(fb_pos(g->roller_radius_m), "roller_radius_m", g->roller_radius_m, 0.0, CB_ERR_INPUT);
    FB_REQ(fb_pos(g->roller_length_m), "roller_length_m", g->roller_length_m, 0.0, CB_ERR_INPUT);
    FB_REQ(fb_pos(g->pin_radius_m), "pin_radius_m", g->pin_radius_m, 0.0, CB_ERR_INPUT);
    FB_REQ(fb_pos(g->guide_head_length_m), "guide_head_length_m", g->guide_head_length_m, 0.0, CB_ERR_INPUT);
    FB_REQ(fb_pos(g->guide_foot_length_m), "guide_foot_length_m", g->guide_foot_length_m, 0.0, CB_ERR_INPUT);
    FB_REQ(fb_nonneg(g->guide_foot_radius_m), "guide_foot_radius_m", g->guide_foot_radius_m, 0.0, CB_ERR_INPUT);
    FB_REQ(isfinite(g->guide_head_radius_m), "guide_head_radius_m", g->guide_head_radius_m, 0.0, CB_ERR_INPUT);
    FB_REQ(g->pin_radius_m < g->roller_radius_m, "pin_radius_m", g->pin_radius_m, g->roller_radius_m, CB_ERR_GEOMETRY);
    FB_REQ(g->guide_foot_radius_m < g->guide_head_radius_m, "guide_foot_radius_m", g->guide_foot_radius_m, g->guide_head_radius_m, CB_ERR_GEOMETRY);
    FB_REQ(isfinite(in->drho_m), "drho_m", in->drho_m, 0.0, CB_ERR_INPUT);
    FB_REQ(isfinite(in->ddrho_m), "ddrho_m", in->ddrho_m, 0.0, CB_ERR_INPUT);
    FB_REQ(isfinite(in->omega_rads), "omega_rads", in->omega_rads, 0.0, CB_ERR_INPUT);
    FB_REQ(isfinite(in->p_head_pa), "p_head_pa", in->p_head_pa, 0.0, CB_ERR_INPUT);
    FB_REQ(isfinite(in->p_foot_pa), "p_foot_pa", in->p_foot_pa, 0.0, CB_ERR_INPUT);
    FB_REQ(isfinite(in->p_case_pa), "p_case_pa", in->p_case_pa, 0.0, CB_ERR_INPUT);
    FB_REQ(fb_pos(in->rho_m), "rho_m", in->rho_m, 0.0, CB_ERR_INPUT);
    FB_REQ(in->rho_m > g->guide_head_radius_m, "rho_m (roller centre inside the head guide edge)", in->rho_m, g->guide_head_radius_m, CB_ERR_GEOMETRY);
#undef FB_REQ

    return CB_OK;
}

void cb_piston_step_init(cb_piston_step *k, const cb_piston_geometry *g,
                         double rho, double drho, double ddrho)
{
    k->rho = rho;
    k->drho = drho;
    k->ddrho = ddrho;
    k->s = sqrt(rho * rho + drho * drho); /* no overflow at these scales */
    const double inv_s = 1.0 / k->s;
    k->cphi = rho * inv_s;
    k->sphi = drho * inv_s;
    k->lh = rho - g->guide_head_radius_m;
    k->lf = rho - g->guide_foot_radius_m;
    k->srb = k->s / g->roller_radius_m + 1.0;
}

/* The balance, for both entries: the kinematic constants from k (or
 * computed from in when k is NULL: the same expressions), friction from
 * the callbacks of fr or, when fp is given, from the prepared families
 * (inlined, so that the three evaluations overlap). Always inlined into
 * the two entries, which therefore compile to specialised code. */
static inline __attribute__((always_inline)) cb_status
fb_balance(const cb_piston_geometry *g, const cb_piston_input *in,
           const cb_piston_step *k, const cb_piston_friction *fr,
           const cb_piston_friction_prep *fp, cb_piston_forces *out, cb_error *err)
{
    const double rho = in->rho_m, drho = in->drho_m, w = in->omega_rads;
    const double m = g->mass_kg;
    const double w2 = w * w;
    const double f_hyd = in->p_head_pa * g->area_annulus_m2 +
                         in->p_foot_pa * g->area_foot_m2 -
                         in->p_case_pa * g->area_head_m2;
    cb_piston_step kk;
    if (!k) {
        cb_piston_step_init(&kk, g, rho, drho, in->ddrho_m);
        k = &kk;
    }
    const double v = drho * w;
    const double m_ar = m * (in->ddrho_m - rho) * w2;

    fb_state st;
    st.cphi = k->cphi;
    st.sphi = k->sphi;
    st.s_w = sgn(w);
    st.s_v = sgn(v);
    st.lh = k->lh;
    st.lf = k->lf;
    st.span = g->guide_head_radius_m - g->guide_foot_radius_m;
    st.m_at = 2.0 * m * drho * w2;
    st.b = f_hyd - m_ar;
    st.half_dh = 0.5 * g->head_diameter_m;
    st.half_df = 0.5 * g->foot_diameter_m;
    st.r_pin = g->pin_radius_m;
    st.r_r = g->roller_radius_m;

    const double speed_rb = g->pin_radius_m * fabs(w) * k->srb;
    const double speed_pb = fabs(v);
    const double area_rb = 2.0 * g->pin_radius_m * g->roller_length_m;
    const double area_h = g->head_diameter_m * g->guide_head_length_m;
    const double area_f = g->foot_diameter_m * g->guide_foot_length_m;

    double mu_rb = 0.0, mu_h = 0.0, mu_f = 0.0, diag = 0.0;
    const bool has_rb = fp || (fr && fr->cof_rb), has_pb = fp || (fr && fr->cof_pb);
    fb_solution sol;
    fb_result res = fb_solve_frictionless(&st, &sol, &diag);

    if (res == FB_OK && (has_rb || has_pb)) {
        const int passes = fp ? 1 : fr->iterations < 1 ? 1 : fr->iterations;
        for (int k = 0; k < passes && res == FB_OK; k++) {
            if (has_rb) {
                mu_rb = fp ? fb_cof(fp->rb, fp->rb_family, fp->mu, fp->rb_scale, fp->cap, speed_rb, sol.r / area_rb)
                           : fr->cof_rb(fr->ctx_rb, speed_rb, sol.r / area_rb);
                if (!fb_nonneg(mu_rb))
                    return fb_fail(out, CB_PISTON_INVALID, f_hyd, err, CB_ERR_RANGE,
                                   "cof_rb callback value", mu_rb, 0.0);
                if (!(mu_rb * g->pin_radius_m < g->roller_radius_m))
                    return fb_fail(out, CB_PISTON_LOCKED, f_hyd, err, CB_ERR_RANGE,
                                   "cof_rb*r_pin/r_r (bushing friction circle reaches "
                                   "the cam contact: roller would skid)",
                                   mu_rb * g->pin_radius_m / g->roller_radius_m, 1.0);
            }
            if (has_pb) {
                if (fp) {
                    mu_h = fb_cof(fp->pb, fp->pb_family, fp->mu, fp->pb_scale, fp->cap, speed_pb, fabs(sol.nh) / area_h);
                    mu_f = fb_cof(fp->pb, fp->pb_family, fp->mu, fp->pb_scale, fp->cap, speed_pb, fabs(sol.nf) / area_f);
                } else {
                    mu_h = fr->cof_pb(fr->ctx_pb, speed_pb, fabs(sol.nh) / area_h);
                    mu_f = fr->cof_pb(fr->ctx_pb, speed_pb, fabs(sol.nf) / area_f);
                }
                if (!fb_nonneg(mu_h))
                    return fb_fail(out, CB_PISTON_INVALID, f_hyd, err, CB_ERR_RANGE,
                                   "cof_pb callback value (head guide)", mu_h, 0.0);
                if (!fb_nonneg(mu_f))
                    return fb_fail(out, CB_PISTON_INVALID, f_hyd, err, CB_ERR_RANGE,
                                   "cof_pb callback value (foot guide)", mu_f, 0.0);
            }
            res = fb_solve(&st, mu_rb, mu_h, mu_f, sol.nh, sol.nf, &sol, &diag);
        }
    }
    switch (res) {
    case FB_OK:
        break;
    case FB_LIFTOFF:
        return fb_fail(out, CB_PISTON_LIFTOFF, f_hyd, err, CB_ERR_RANGE,
                       "net outward load F - m*a_r in N (roller lifts off the cam; "
                       "bound is the bore friction at zero cam force)",
                       st.b, diag);
    case FB_LOCKED_GAIN:
        return fb_fail(out, CB_PISTON_LOCKED, f_hyd, err, CB_ERR_RANGE,
                       "axial load per newton of cam force (self-locking: pressure "
                       "angle and friction too large)",
                       diag, CB_FORCES_MIN_GAIN);
    case FB_INDETERMINATE:
        return fb_fail(out, CB_PISTON_LOCKED, f_hyd, err, CB_ERR_RANGE,
                       "smallest axial load per newton of cam force (indeterminate: "
                       "several contact states balance the net load, friction too "
                       "large for the Coriolis-loaded guides)",
                       diag, CB_FORCES_MIN_GAIN);
    case FB_LOCKED_WEDGE:
        return fb_fail(out, CB_PISTON_LOCKED, f_hyd, err, CB_ERR_RANGE,
                       "guide span net of bore friction moments in m (wedging: "
                       "singular balance)",
                       -diag, CB_FORCES_MIN_WEDGE * st.span);
    }

    const double r = sol.r;
    out->r_cam_n = r;
    out->r_pbh_n = sol.nh;
    out->r_pbf_n = sol.nf;
    out->cof_rb = mu_rb;
    out->cof_pbh = mu_h;
    out->cof_pbf = mu_f;
    out->torque_nm = r * (rho * sol.spsi - sol.q) - 2.0 * m * rho * drho * w2;
    out->power_rb_w = mu_rb * r * speed_rb;
    out->power_pb_w = (mu_h * fabs(sol.nh) + mu_f * fabs(sol.nf)) * speed_pb;
    out->speed_rb_ms = speed_rb;
    out->speed_pb_ms = speed_pb;
    out->pstar_rb_pa = r / area_rb;
    out->pstar_pbh_pa = fabs(sol.nh) / area_h;
    out->pstar_pbf_pa = fabs(sol.nf) / area_f;
    out->force_radial_n = -r * sol.cpsi - m_ar;
    out->force_tangential_n = r * sol.spsi - st.m_at;
    out->hydraulic_force_n = f_hyd;
    out->regime = CB_PISTON_CONTACT;
    return CB_OK;
}

cb_status cb_piston_force_balance_trusted(const cb_piston_geometry *g,
                                          const cb_piston_input *in,
                                          const cb_piston_friction *fr,
                                          cb_piston_forces *out, cb_error *err)
{
    return fb_balance(g, in, NULL, fr, NULL, out, err);
}

cb_status cb_piston_force_balance_step(const cb_piston_geometry *g,
                                       const cb_piston_step *k, double omega,
                                       double p_head, double p_foot, double p_case,
                                       const cb_piston_friction_prep *fp,
                                       cb_piston_forces *out)
{
    const cb_piston_input in = {k->rho, k->drho, k->ddrho, omega, p_head, p_foot, p_case};
    return fb_balance(g, &in, k, NULL, fp, out, NULL);
}
