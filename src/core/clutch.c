#include "cvtbench/core/clutch.h"

#include <math.h>

/* secant steps before the bracketing fallback */
#define SECANT_STEPS 12

int cvt_clutch_check(const struct cvt_clutch_spec *c, struct cvt_error *err)
{
	if (c->n_shoes < 1)
		return cvt_error_set(err, "clutch needs at least one shoe, got %d", c->n_shoes);
	if (!(c->m_shoe > 0) || !(c->r_shoe > 0) || !(c->R_drum > 0))
		return cvt_error_set(err, "clutch shoe mass, shoe radius and drum radius must be positive");
	if (!(c->r_shoe < c->R_drum))
		return cvt_error_set(err, "shoe radius %g mm must lie inside the drum (%g mm)",
				     c->r_shoe * 1e3, c->R_drum * 1e3);
	if (!(c->F_shoe >= 0) || !(c->mu > 0) || !(c->J_bell > 0))
		return cvt_error_set(err, "clutch spring force >= 0, lining friction and bell inertia > 0");
	if (!(c->self_energise >= 1 && c->self_energise <= 2))
		return cvt_error_set(err, "self-energising factor %g must lie in [1, 2]", c->self_energise);
	return 0;
}

/*
 * No shoe clutch turns at 1e4 rad/s (95 000 rpm); an explicit method's
 * trial stage past the engagement corner can (a 0.13 s step over it, m_shoe
 * 300 g with F_shoe 1e4 N), and there the force's w_2^2 compounded with the
 * ratio's and the flywheel's growth until it overflowed, an evaluation
 * ERKStep cannot retry. Held at that speed the stage stays finite and the
 * step's error test rejects it (doc/MODEL.md "Stiff corners").
 */
#define SHOE_SPEED_MAX 1e4 /* rad/s */

double cvt_clutch_shoe_force(const struct cvt_clutch_spec *c, double w_2)
{
	double w = fmin(fabs(w_2), SHOE_SPEED_MAX);
	return fmax(0, c->m_shoe * c->r_shoe * w * w - c->F_shoe);
}

/* Leading shoe: s = 1/(1 - q); the same shoe trailing: 1/(1 + q). */
static double energising(const struct cvt_clutch_spec *c, int dir)
{
	if (dir >= 0)
		return c->self_energise;
	double q = 1 - 1 / c->self_energise;
	return 1 / (1 + q);
}

double cvt_clutch_capacity(const struct cvt_clutch_spec *c, double w_2, int dir)
{
	return c->n_shoes * c->mu * c->R_drum * cvt_clutch_shoe_force(c, w_2) * energising(c, dir);
}

void cvt_clutch_capacities(const struct cvt_clutch_spec *c, double w_2, double *fwd, double *back)
{
	/* cvt_clutch_capacity's product, the shoes' force made once (max(0,
	 * F) as a comparison: fmax is a call, the same value for every F) */
	double w = w_2 < 0 ? -w_2 : w_2;
	if (w > SHOE_SPEED_MAX)
		w = SHOE_SPEED_MAX; /* as cvt_clutch_shoe_force */
	double F = c->m_shoe * c->r_shoe * w * w - c->F_shoe;
	double per = c->n_shoes * c->mu * c->R_drum * (F > 0 ? F : 0);
	*fwd = per * energising(c, 1);
	*back = per * energising(c, -1);
}

double cvt_clutch_engage_speed(const struct cvt_clutch_spec *c)
{
	return sqrt(c->F_shoe / (c->m_shoe * c->r_shoe));
}

double cvt_clutch_spring_for(const struct cvt_clutch_spec *c, double w_2e)
{
	return c->m_shoe * c->r_shoe * w_2e * w_2e;
}

double cvt_clutch_slip_torque(const struct cvt_clutch_spec *c, double w_2, int dir)
{
	return dir * cvt_clutch_capacity(c, w_2, dir);
}

int cvt_clutch_mode_dir(enum cvt_clutch_mode mode)
{
	return mode == CVT_CLUTCH_SLIP_FWD ? 1 : mode == CVT_CLUTCH_SLIP_BACK ? -1 : 0;
}

void cvt_clutch_locked_eval(const struct cvt_clutch_spec *c, const struct cvt_clutch_line *l,
			    double i_dot, struct cvt_clutch_locked *out)
{
	double Jb = c->J_bell, i = l->i;
	double B = l->T_load + Jb * i_dot * l->w_f;
	double direction = l->J_f * B + Jb * i * l->A;
	int forward = l->e_mode ? l->e_mode > 0 : direction >= 0;
	double e = (forward || l->eta_paper) ? 1 / l->eta : l->eta;
	double per_J = 1 / (l->J_f + e * i * i * Jb);
	out->direction = direction;
	out->e = e;
	out->T_req = direction * per_J;
	out->dw_f = (l->A - e * i * B) * per_J;
}

/* h(T) = T_req(i'(T)) - T, and the locked line's result at T. */
static double fixed_point_gap(const struct cvt_clutch_spec *c, const struct cvt_clutch_line *l,
			      double (*i_dot)(double T_2, void *ctx), void *ctx, double T,
			      struct cvt_clutch_locked *r)
{
	cvt_clutch_locked_eval(c, l, i_dot(T, ctx), r);
	return r->T_req - T;
}

/* Illinois' rule on [a, b], h(a) and h(b) of opposite signs. */
static int illinois(const struct cvt_clutch_spec *c, const struct cvt_clutch_line *l,
		    double (*i_dot)(double T_2, void *ctx), void *ctx, double tol, double a, double ha,
		    double b, double hb, struct cvt_clutch_locked *out)
{
	struct cvt_clutch_locked rm;
	int side = 0;
	for (int k = 0; k < 200; k++) {
		double m = b - hb * (b - a) / (hb - ha);
		if (!(m > fmin(a, b) && m < fmax(a, b)))
			m = 0.5 * (a + b);
		double hm = fixed_point_gap(c, l, i_dot, ctx, m, &rm);
		if (fabs(hm) <= tol || fabs(b - a) <= 1e-15 * fmax(1, fabs(m))) {
			*out = rm;
			return fabs(hm) <= tol ? 0 : -1;
		}
		if ((hm > 0) == (hb > 0)) {
			b = m, hb = hm;
			if (side == 1)
				ha *= 0.5;
			side = 1;
		} else {
			a = m, ha = hm;
			if (side == -1)
				hb *= 0.5;
			side = -1;
		}
	}
	*out = rm;
	return -1;
}

/*
 * The fallback where the secant does not settle: a stiff shift law (large
 * k_shift) makes the loop gain dT_req/dT exceed 1 on the torque cam's side
 * (T > 0), and at the cam's corner T = 0 the secant can cycle. T_req is
 * bounded (the shift rate saturates as the thrusts part), so h(T) ~ -T far
 * out: a bracket found by doubling from T_load and Illinois' rule give a
 * root.
 */
static int bracketed_solve(const struct cvt_clutch_spec *c, const struct cvt_clutch_line *l,
			   double (*i_dot)(double T_2, void *ctx), void *ctx, double tol,
			   struct cvt_clutch_locked *out)
{
	struct cvt_clutch_locked ra, rb;
	double a = l->T_load, ha = fixed_point_gap(c, l, i_dot, ctx, a, &ra);
	if (!isfinite(ha))
		return -1;
	if (fabs(ha) <= tol) {
		*out = ra;
		return 0;
	}
	double step = fmax(1, fabs(a)), b = a, hb = ha;
	for (int k = 0; k < 80 && (hb > 0) == (ha > 0); k++) {
		b = ha > 0 ? a + step : a - step;
		hb = fixed_point_gap(c, l, i_dot, ctx, b, &rb);
		if (!isfinite(hb))
			return -1;
		step *= 2;
	}
	if ((hb > 0) == (ha > 0))
		return -1;
	return illinois(c, l, i_dot, ctx, tol, a, ha, b, hb, out);
}

/*
 * The root that the torque reaches from the load when it follows h, as a
 * lag on the shift would move it (dT/dt of h's sign): from T_load (kept
 * inside [lo, hi]) steps of doubling length the way h points, up to the
 * interval's end; the first sign change brackets a root where h falls.
 * Without one that way, the interval's ends: h(lo) > 0 > h(hi) holds one.
 * The steps grow to WALK_STEP_MAX of the interval and no further: a step
 * that doubled on stepped over a root and the unstable one beside it with
 * h's sign unchanged (the moped with belt slip and c_q 1.29, its far root
 * at -5.54 N*m and the unstable one at -1.51 inside [-16.6, 0]: the walk
 * went from -8.1 to 0, and the lock jumped to the near root above the
 * corner at whichever instant the capacity's length made it step so;
 * doc/MODEL.md "The far root kept").
 */
#define WALK_STEP_MAX (1.0 / 64)

int cvt_clutch_locked_solve_within(const struct cvt_clutch_spec *c, const struct cvt_clutch_line *l,
				   double (*i_dot)(double T_2, void *ctx), void *ctx, double lo,
				   double hi, double tol, struct cvt_clutch_locked *out)
{
	return cvt_clutch_locked_solve_from(c, l, i_dot, ctx, l->T_load, lo, hi, tol, out);
}

int cvt_clutch_locked_solve_from(const struct cvt_clutch_spec *c, const struct cvt_clutch_line *l,
				 double (*i_dot)(double T_2, void *ctx), void *ctx, double start, double lo,
				 double hi, double tol, struct cvt_clutch_locked *out)
{
	if (!(lo < hi))
		return -1;
	struct cvt_clutch_locked r;
	double a = fmin(fmax(start, lo), hi), ha = fixed_point_gap(c, l, i_dot, ctx, a, &r);
	if (!isfinite(ha))
		return -1;
	if (fabs(ha) <= tol) {
		*out = r;
		return 0;
	}
	double step = 1e-3 * (hi - lo), b = a, hb = ha;
	while ((hb > 0) == (ha > 0) && (ha > 0 ? b < hi : b > lo)) {
		a = b, ha = hb;
		b = ha > 0 ? fmin(a + step, hi) : fmax(a - step, lo);
		hb = fixed_point_gap(c, l, i_dot, ctx, b, &r);
		if (!isfinite(hb))
			return -1;
		step = fmin(2 * step, WALK_STEP_MAX * (hi - lo));
	}
	if ((hb > 0) != (ha > 0))
		return illinois(c, l, i_dot, ctx, tol, fmin(a, b), a < b ? ha : hb, fmax(a, b),
				a < b ? hb : ha, out);
	double h_lo = fixed_point_gap(c, l, i_dot, ctx, lo, &r);
	double h_hi = fixed_point_gap(c, l, i_dot, ctx, hi, &r);
	if (!(h_lo > 0 && h_hi < 0))
		return -1;
	return illinois(c, l, i_dot, ctx, tol, lo, h_lo, hi, h_hi, out);
}

/*
 * Whether the secant's root T_r is the one the torque flows to from the load
 * (doc/MODEL.md "Clutch unlock"): h(T_load) points towards it (a root on the
 * other side is an unstable one, or one past a stable one), and h halfway
 * still has the load's sign (h monotone between: no crossing nearer the
 * load). *trial: the halfway trial was made (off the load only).
 */
static int reached_from_load(const struct cvt_clutch_spec *c, const struct cvt_clutch_line *l,
			     double (*i_dot)(double T_2, void *ctx), void *ctx, double tol, double h_L,
			     double T_r, int *trial)
{
	double T_L = l->T_load;
	*trial = 0;
	if (!(fabs(h_L) > tol) || !(fabs(T_r - T_L) > tol))
		return 1;
	if (h_L * (T_r - T_L) < 0)
		return 0;
	*trial = 1;
	struct cvt_clutch_locked rm;
	double hm = fixed_point_gap(c, l, i_dot, ctx, 0.5 * (T_L + T_r), &rm);
	return (hm > 0) == (h_L > 0);
}

int cvt_clutch_locked_solve(const struct cvt_clutch_spec *c, const struct cvt_clutch_line *l,
			    double (*i_dot)(double T_2, void *ctx), void *ctx, double tol,
			    struct cvt_clutch_locked *out)
{
	/* h(T) = T_req(i'(T)) - T; h' = dT_req/dT - 1 < 0 at the shift laws
	 * of the presets (the loop gain J_f J_b w_f di'/dT / J is below 1), so
	 * the secant converges in ~4 evaluations */
	struct cvt_clutch_locked r0, r1;
	double T0 = l->T_load, h0 = fixed_point_gap(c, l, i_dot, ctx, T0, &r0);
	double h_L = h0;
	double T1 = r0.T_req, T_r1 = T1;
	for (int it = 0; it < SECANT_STEPS; it++) {
		T_r1 = T1;
		double h1 = fixed_point_gap(c, l, i_dot, ctx, T1, &r1);
		if (fabs(h1) <= tol) {
			int trial;
			if (!reached_from_load(c, l, i_dot, ctx, tol, h_L, T1, &trial))
				goto against;
			/* the caller's shift quantities are the last trial's:
			 * the root's again (the same numbers) */
			if (trial)
				(void)fixed_point_gap(c, l, i_dot, ctx, T1, &r1);
			*out = r1;
			return 0;
		}
		if (!isfinite(h1))
			break;
		double T2 = h1 != h0 ? T1 - h1 * (T1 - T0) / (h1 - h0) : r1.T_req;
		T0 = T1;
		h0 = h1;
		T1 = T2;
	}
	if (bracketed_solve(c, l, i_dot, ctx, tol, out) == 0)
		return 0;
	*out = r1;
	return -1;
against:
	/* the root the torque flows to from the load, by coarse doubling
	 * steps (the caller looks for it inside the capacities); else the
	 * secant's, its trial the last */
	if (bracketed_solve(c, l, i_dot, ctx, tol, out) == 0)
		return 1;
	(void)fixed_point_gap(c, l, i_dot, ctx, T_r1, &r1);
	*out = r1;
	return -1;
}

/* secant steps of a warm start before the cold solve takes over: from
 * the last root the secant settles in ~2 (doc/MODEL.md "Locked solve's
 * warm start") */
#define WARM_STEPS 4

int cvt_clutch_locked_solve_warm(const struct cvt_clutch_spec *c, const struct cvt_clutch_line *l,
				 double (*i_dot)(double T_2, void *ctx), void *ctx, double tol,
				 struct cvt_clutch_warm *w, struct cvt_clutch_locked *out)
{
	if (w && w->ok) {
		struct cvt_clutch_locked r0, r1;
		double T0 = w->T, h0 = fixed_point_gap(c, l, i_dot, ctx, T0, &r0);
		if (fabs(h0) <= tol) {
			*out = r0;
			w->T = r0.T_req;
			return 0;
		}
		/* Newton's step with the last slope (h' ~ -1 + the loop gain,
		 * which the state moves little from one evaluation to the next);
		 * without one the fixed-point step, as the cold solve's first */
		double T1 = isfinite(w->slope) && w->slope != 0 ? T0 - h0 / w->slope : r0.T_req;
		for (int it = 0; it < WARM_STEPS && isfinite(h0); it++) {
			double h1 = fixed_point_gap(c, l, i_dot, ctx, T1, &r1);
			if (fabs(h1) <= tol) {
				*out = r1;
				if (T1 != T0 && h1 != h0)
					w->slope = (h1 - h0) / (T1 - T0);
				w->T = r1.T_req;
				return 0;
			}
			if (!isfinite(h1) || h1 == h0)
				break;
			double T2 = T1 - h1 * (T1 - T0) / (h1 - h0);
			T0 = T1;
			h0 = h1;
			T1 = T2;
		}
	}
	int rc = cvt_clutch_locked_solve(c, l, i_dot, ctx, tol, out);
	if (w) {
		w->ok = rc == 0;
		w->T = out->T_req;
		w->slope = NAN;
	}
	return rc;
}

int cvt_clutch_fold_at(const struct cvt_clutch_spec *c, const struct cvt_clutch_line *l,
		       double (*i_dot)(double T_2, void *ctx), void *ctx, double delta,
		       double reach, struct cvt_clutch_fold *f)
{
	struct cvt_clutch_locked r;
	double hm = fixed_point_gap(c, l, i_dot, ctx, -delta, &r);
	double hp = fixed_point_gap(c, l, i_dot, ctx, delta, &r);
	double h0 = fixed_point_gap(c, l, i_dot, ctx, 0, &r);
	f->sigma = h0;
	f->d_minus = (h0 - hm) / delta;
	f->d_plus = (hp - h0) / delta;
	/* the near root lies at about sigma / |h'(0+)| above the corner */
	return isfinite(h0) && f->d_minus > 0 && f->d_plus < 0 && h0 <= -reach * f->d_plus;
}

int cvt_clutch_fold_layer(const struct cvt_clutch_spec *c, const struct cvt_clutch_line *l,
			  double (*i_dot)(double T_2, void *ctx), void *ctx, double gain,
			  struct cvt_clutch_locked *out, double *rate, double *leave)
{
	if (!(l->w_f > 0))
		return -1;
	struct cvt_clutch_locked r0, rg;
	double u0 = i_dot(0, ctx);
	cvt_clutch_locked_eval(c, l, u0, &r0);
	/* T_req is affine in i' with this slope (e is the segment's) */
	double slope = l->J_f * c->J_bell * l->w_f / (l->J_f + r0.e * l->i * l->i * c->J_bell);
	double u = u0 + gain * r0.T_req / slope;
	cvt_clutch_locked_eval(c, l, u, out);
	double T = out->T_req;
	double gap = fixed_point_gap(c, l, i_dot, ctx, T, &rg);
	*rate = u;
	*leave = fmin(-T, -gap);
	return 0;
}

double cvt_coupling_unlock_margin(double cap_fwd, double cap_back, double T_req)
{
	return fmin(cap_fwd - T_req, cap_back + T_req);
}

void cvt_clutch_events(const struct cvt_clutch_spec *c, enum cvt_clutch_mode mode,
		       double w_2, double w_b, double T_req, double g[CVT_CLUTCH_EV_N])
{
	g[CVT_CLUTCH_EV_ENGAGE] = w_2 - cvt_clutch_engage_speed(c);
	if (mode == CVT_CLUTCH_LOCKED) {
		g[CVT_CLUTCH_EV_LOCK] = 1;
		g[CVT_CLUTCH_EV_UNLOCK] = cvt_coupling_unlock_margin(cvt_clutch_capacity(c, w_2, 1),
								     cvt_clutch_capacity(c, w_2, -1), T_req);
	} else {
		g[CVT_CLUTCH_EV_LOCK] = cvt_clutch_mode_dir(mode) * (w_2 - w_b);
		g[CVT_CLUTCH_EV_UNLOCK] = 1;
	}
}

enum cvt_clutch_mode cvt_coupling_mode_after(double cap_fwd, double cap_back, double w_2,
					     double w_b, double T_req, double tol)
{
	if (fabs(w_2 - w_b) > tol)
		return w_2 > w_b ? CVT_CLUTCH_SLIP_FWD : CVT_CLUTCH_SLIP_BACK;
	int dir = T_req >= 0 ? 1 : -1;
	if (fabs(T_req) <= (dir > 0 ? cap_fwd : cap_back))
		return CVT_CLUTCH_LOCKED;
	return dir > 0 ? CVT_CLUTCH_SLIP_FWD : CVT_CLUTCH_SLIP_BACK;
}

enum cvt_clutch_mode cvt_clutch_mode_after(const struct cvt_clutch_spec *c, double w_2,
					   double w_b, double T_req, double tol)
{
	return cvt_coupling_mode_after(cvt_clutch_capacity(c, w_2, 1), cvt_clutch_capacity(c, w_2, -1),
				       w_2, w_b, T_req, tol);
}

double cvt_belt_slip_capacity(double T_cap1, double i, double eta, int eta_paper, int dir)
{
	/* T_cap,1 / (e i): e = 1/eta while the primary drives (and always in
	 * the paper's mode), eta while the wheel drives */
	double per_e = dir >= 0 || eta_paper ? eta : 1 / eta;
	return T_cap1 * per_e / i;
}

void cvt_belt_slip_capacities(double T_cap1, double i, double eta, int eta_paper, double *fwd, double *back)
{
	/* cvt_belt_slip_capacity's two directions, the same values bit for bit */
	*fwd = T_cap1 * eta / i;
	*back = T_cap1 * (eta_paper ? eta : 1 / eta) / i;
}

int cvt_clutch_state(enum cvt_clutch_mode mode, int engaged)
{
	return mode == CVT_CLUTCH_LOCKED ? 2 : engaged ? 1 : 0;
}
