/*
 * The variator's profiles (doc/MODEL.md "Ramp, flyweight and helix
 * profiles"): the roller ramp as a table, the pivoted flyweight arm on its
 * ramp, the progressive helix and the secondary's torsion spring. Every
 * table is a pchip.h table; the flyweight's arm angle and the helix's
 * twist are solved once, at init, into caches over the travel.
 */
#include "cvtbench/core/variator.h"

#include <math.h>
#include <string.h>

#define PI 3.14159265358979323846

/* ---- the flyweight arm ---- */

/* The arm at contact radius q on the ramp (the derivation's symbols):
 * sheave travel x(q), dx/dq, the centre's radius r and dr/dx. */
struct fly_at {
	double x, dxdq, r, drdx, c, S;
};

static int fly_at_q(const struct cvt_variator_spec *s, double q, struct fly_at *f)
{
	const struct cvt_pchip *h = &s->fly_ramp;
	double sl = cvt_pchip_slope(h, q), k = cvt_pchip_curvature(h, q);
	double N = sqrt(1 + sl * sl), rho = s->fly_roller_r;
	double z = cvt_pchip_value(h, q) + rho / N;
	double r = q - rho * sl / N;
	double c = (s->fly_pivot_r - r) / s->fly_arm;
	if (!(c > -1 && c < 1))
		return -1;
	double S = sqrt(1 - c * c);
	double g = 1 - rho * k / (N * N * N);   /* the roller fits the ramp's hollows: g > 0 */
	double lever = sl + c / S;               /* tan(ramp) + cot(psi) */
	f->x = z + s->fly_arm * S - s->fly_pivot_z;
	f->dxdq = g * lever;
	f->r = r;
	f->drdx = 1 / lever;
	f->c = c;
	f->S = S;
	return g > 0 && lever > 0 ? 0 : -1;
}

/* The scan that brackets x(q): a coarse one first (it is the init's cost,
 * and a model is built several times a run), the fine one only to say
 * where a geometry that does not cover the travel ends. */
#define FLY_SCAN 2048
#define FLY_SCAN_COARSE 512

/* q with x(q) = x between two scanned q whose x bracket it: bracketed
 * Newton to the last bit, then Newton's polish (init only). */
static double fly_root(const struct cvt_variator_spec *s, double qa, double qb, double x)
{
	/* Newton inside the bracket, bisecting where a step would leave it or
	 * the geometry fails there: the scan's brackets are narrow and x(q)
	 * smooth, so it converges in a few steps where bisection to the last
	 * bit took ~50 (the flyweight's init was a sixth of a Baja launch) */
	struct fly_at f;
	double q = 0.5 * (qa + qb);
	for (int it = 0; it < 200; it++) {
		if (fly_at_q(s, q, &f) != 0) {
			qb = q; /* past the geometry's end: the root lies below */
			q = 0.5 * (qa + qb);
			continue;
		}
		if (f.x < x)
			qa = q;
		else
			qb = q;
		double next = q + (x - f.x) / f.dxdq;
		if (!(next > qa && next < qb))
			next = 0.5 * (qa + qb);
		double step = fabs(next - q);
		q = next;
		if (step <= 1e-15 * fmax(fabs(q), 1e-3) || qb - qa <= 1e-15 * fmax(fabs(qa), 1e-3))
			break;
	}
	for (int it = 0; it < 2 && fly_at_q(s, q, &f) == 0; it++)
		q += (x - f.x) / f.dxdq;
	return q;
}

/* Scans q over [qa, qb] at n points into qs, xs (NAN where the arm has no
 * geometry or x stops rising): the first monotone run that covers the
 * travel xa .. xb, and the longest one (for the message when none does). */
struct fly_runs {
	int run0, run1, best0, best1;
};

static struct fly_runs fly_scan(const struct cvt_variator_spec *s, double qa, double qb, double xa, double xb,
				int n, double *qs, double *xs)
{
	struct fly_runs r = { -1, -1, -1, -1 };
	int start = -1;
	for (int k = 0; k < n; k++) {
		struct fly_at f;
		qs[k] = qa + (qb - qa) * k / (n - 1);
		int ok = fly_at_q(s, qs[k], &f) == 0 && (start < 0 || f.x > xs[k - 1]);
		xs[k] = ok ? f.x : NAN;
		if (ok && start < 0)
			start = k;
		if (!ok || k == n - 1) {
			int end = ok ? k : k - 1;
			if (start >= 0 && end > start) {
				if (r.best0 < 0 || xs[end] - xs[start] > xs[r.best1] - xs[r.best0]) {
					r.best0 = start;
					r.best1 = end;
				}
				if (r.run0 < 0 && xs[start] <= xa && xs[end] >= xb) {
					r.run0 = start;
					r.run1 = end;
				}
			}
			start = ok && k < n - 1 ? k : -1;
		}
	}
	return r;
}

static int fly_init(struct cvt_variator *v, struct cvt_error *err)
{
	const struct cvt_variator_spec *s = &v->s;
	if (s->n_fly < 1 || !(s->m_fly > 0))
		return cvt_error_set(err, "flyweights: %d of %g g, need at least one of positive mass", s->n_fly,
				     s->m_fly * 1e3);
	if (!(s->fly_pivot_r > 0 && s->fly_arm > 0 && s->fly_roller_r >= 0))
		return cvt_error_set(err, "flyweight: pivot radius %g mm and arm %g mm must be positive, roller "
				     "radius %g mm not negative", s->fly_pivot_r * 1e3, s->fly_arm * 1e3,
				     s->fly_roller_r * 1e3);
	if (s->fly_ramp.n < 2)
		return cvt_error_set(err, "primary = flyweight needs the ramp its rollers roll on: give it with "
				     "`fly_ramp R_MM:H_MM R_MM:H_MM ...`");
	/* the travel the cache covers: the stops and the stages' margin */
	double xa = -0.05 * v->xp_max, xb = 1.05 * v->xp_max;
	double qa = s->fly_pivot_r - s->fly_arm - s->fly_roller_r, qb = s->fly_pivot_r + s->fly_arm + s->fly_roller_r;
	double qs[FLY_SCAN], xs[FLY_SCAN];
	struct fly_runs r = fly_scan(s, qa, qb, xa, xb, FLY_SCAN_COARSE, qs, xs);
	if (r.run0 < 0)
		r = fly_scan(s, qa, qb, xa, xb, FLY_SCAN, qs, xs);
	int run0 = r.run0, run1 = r.run1, best0 = r.best0, best1 = r.best1;
	if (run0 < 0) {
		if (best0 < 0)
			return cvt_error_set(err, "flyweight: the arm never rests on its ramp (pivot radius, arm, "
					     "roller and fly_pivot_z do not meet fly_ramp)");
		return cvt_error_set(err, "flyweight: with the arm on its ramp the sheave travels only %g .. %g mm, "
				     "the primary needs %g .. %g mm (ratio_min .. ratio_max and a margin): move "
				     "fly_pivot_z or reshape fly_ramp", xs[best0] * 1e3, xs[best1] * 1e3, xa * 1e3,
				     xb * 1e3);
	}
	v->fly_x0 = xa;
	v->fly_dx = (xb - xa) / (CVT_FLY_NODES - 1);
	double curv = 0, prev = 0;
	int i = run0;
	for (int j = 0; j < CVT_FLY_NODES; j++) {
		double x = xa + j * v->fly_dx;
		while (i + 1 < run1 && xs[i + 1] < x)
			i++;
		double q = fly_root(s, qs[i], qs[i + 1], x);
		struct fly_at f;
		if (fly_at_q(s, q, &f) != 0)
			return cvt_error_set(err, "flyweight: no arm geometry at travel %g mm", x * 1e3);
		v->fly_q[j] = q;
		v->fly_dq[j] = 1 / f.dxdq;
		double lnd = log(f.drdx);
		if (j > 0)
			curv = fmax(curv, fabs(lnd - prev) / v->fly_dx);
		prev = lnd;
	}
	v->primary_curvature = curv;
	v->n_m = s->n_fly * s->m_fly;
	return 0;
}

int cvt_flyweight_solve(const struct cvt_variator *v, double x_p, double *r, double *dr_dx, double *psi)
{
	/* from the cache's neighbouring nodes, the bracket, as at init */
	const struct cvt_variator_spec *s = &v->s;
	int j = (int)floor((x_p - v->fly_x0) / v->fly_dx);
	if (j < 0 || j >= CVT_FLY_NODES - 1)
		return -1;
	double q = fly_root(s, v->fly_q[j], v->fly_q[j + 1], x_p);
	struct fly_at f;
	if (fly_at_q(s, q, &f) != 0)
		return -1;
	*r = f.r;
	*dr_dx = f.drdx;
	*psi = atan2(f.S, f.c);
	return 0;
}

/* The cache's cubic (exact values and slopes at the nodes) and one Newton
 * correction: the error of the cubic, squared. */
static void fly_lever(const struct cvt_variator *v, double x, double *r, double *drdx)
{
	const int last = CVT_FLY_NODES - 1;
	double u = (x - v->fly_x0) / v->fly_dx;
	struct fly_at f;
	if (!(u >= 0 && u <= last)) {
		/* a stage beyond the margin: straight on from the cache's end */
		int e = u > last ? last : 0;
		(void)fly_at_q(&v->s, v->fly_q[e], &f);
		*r = f.r + (x - (v->fly_x0 + e * v->fly_dx)) * f.drdx;
		*drdx = f.drdx;
		return;
	}
	int j = (int)u < last ? (int)u : last - 1;
	double t = u - j, h = v->fly_dx, t2 = t * t, t3 = t2 * t;
	double q = (2 * t3 - 3 * t2 + 1) * v->fly_q[j] + (t3 - 2 * t2 + t) * h * v->fly_dq[j] +
		   (-2 * t3 + 3 * t2) * v->fly_q[j + 1] + (t3 - t2) * h * v->fly_dq[j + 1];
	if (fly_at_q(&v->s, q, &f) == 0)
		q += (x - f.x) / f.dxdq;
	(void)fly_at_q(&v->s, q, &f);
	*r = f.r;
	*drdx = f.drdx;
}

/* ---- the roller ramp's table ---- */

static int ramp_table_init(struct cvt_variator *v, struct cvt_error *err)
{
	const struct cvt_pchip *t = &v->s.ramp_profile;
	for (int k = 0; k < t->n; k++) {
		if (!(t->y[k] > 0))
			return cvt_error_set(err, "ramp_profile point %d: roller radius %g mm must be positive", k + 1,
					     t->y[k] * 1e3);
		if (k > 0 && !(t->y[k] > t->y[k - 1]))
			return cvt_error_set(err, "ramp_profile point %d: roller radius %g mm must be above the "
					     "previous point's %g mm (a roller moves out as the sheave closes)",
					     k + 1, t->y[k] * 1e3, t->y[k - 1] * 1e3);
	}
	/* |r''/r'| over the travel: r'' is linear in an interval, r' a
	 * quadratic; 32 samples an interval bound it well enough for a
	 * stiffness estimate */
	double curv = 0, lo = fmin(0, t->x[0]), hi = fmax(v->xp_max, t->x[t->n - 1]);
	for (int k = 0; k <= 32 * (t->n - 1); k++) {
		double x = lo + (hi - lo) * k / (32.0 * (t->n - 1));
		double d = cvt_pchip_slope(t, x);
		if (d > 0)
			curv = fmax(curv, fabs(cvt_pchip_curvature(t, x)) / d);
	}
	v->primary_curvature = curv;
	v->n_m = v->s.n_rollers * v->s.m_roller;
	return 0;
}

void cvt_primary_lever(const struct cvt_variator *v, double x_p, double *r, double *dr_dx)
{
	if (v->s.primary == CVT_PRIMARY_FLYWEIGHT) {
		fly_lever(v, x_p, r, dr_dx);
	} else if (v->s.ramp_profile.n >= 2) {
		*r = cvt_pchip_value(&v->s.ramp_profile, x_p);
		*dr_dx = cvt_pchip_slope(&v->s.ramp_profile, x_p);
	} else {
		*r = cvt_ramp_radius(v, x_p);
		*dr_dx = 1 / tan(cvt_ramp_angle(v, x_p));
	}
}

/* ---- the helix and the torsion spring ---- */

double cvt_helix_angle(const struct cvt_variator *v, double x_s)
{
	const struct cvt_pchip *t = &v->s.helix;
	if (t->n < 2)
		return v->s.theta_cam;
	double x = x_s < t->x[0] ? t->x[0] : x_s > t->x[t->n - 1] ? t->x[t->n - 1] : x_s;
	return cvt_pchip_inside(t, x);
}

/* d phi/dx = 1/(r_h tan theta(x)) */
static double twist_rate(const struct cvt_variator *v, double x)
{
	return 1 / (v->s.r_cam * tan(cvt_helix_angle(v, x)));
}

/* 5-point Gauss-Legendre over [a, b] (init only) */
static double twist_between(const struct cvt_variator *v, double a, double b)
{
	static const double xi[] = { 0, 0.5384693101056831, -0.5384693101056831, 0.9061798459386640,
				     -0.9061798459386640 };
	static const double wi[] = { 0.5688888888888889, 0.4786286704993665, 0.4786286704993665,
				     0.2369268850561891, 0.2369268850561891 };
	double m = 0.5 * (a + b), h = 0.5 * (b - a), sum = 0;
	for (int k = 0; k < 5; k++)
		sum += wi[k] * twist_rate(v, m + h * xi[k]);
	return h * sum;
}

static int helix_init(struct cvt_variator *v, struct cvt_error *err)
{
	const struct cvt_pchip *t = &v->s.helix;
	for (int k = 0; k < t->n; k++)
		if (!(t->y[k] > 0 && t->y[k] < PI / 2))
			return cvt_error_set(err, "helix_profile point %d: helix angle %g deg must lie in (0, 90)",
					     k + 1, t->y[k] * 180 / PI);
	if (!(v->s.r_cam > 0))
		return cvt_error_set(err, "the helix and the torsion spring need a positive r_cam");
	if (!(v->s.k_torsion >= 0 && isfinite(v->s.torsion_preload)))
		return cvt_error_set(err, "torsion spring: rate %g N*m/rad must not be negative", v->s.k_torsion);
	if (t->n < 2)
		return 0;
	/* the twist phi over the travel and the stages' margin, from 0 at x_s = 0 */
	double xa = -0.05 * v->xs_max, xb = 1.05 * v->xs_max;
	v->helix_x0 = xa;
	v->helix_dx = (xb - xa) / (CVT_HELIX_NODES - 1);
	double sum = 0;
	for (int j = 0; j < CVT_HELIX_NODES; j++) {
		double x = xa + j * v->helix_dx;
		/* the table's knots inside a step split its quadrature (the
		 * cubic's pieces are smooth) */
		if (j > 0) {
			double a = x - v->helix_dx;
			for (int k = 0; k < t->n; k++)
				if (t->x[k] > a && t->x[k] < x) {
					sum += twist_between(v, a, t->x[k]);
					a = t->x[k];
				}
			sum += twist_between(v, a, x);
		}
		v->helix_phi[j] = sum;
		v->helix_f[j] = twist_rate(v, x);
	}
	/* phi(0) = 0 */
	double at0 = 0, a = xa;
	for (int k = 0; k < t->n; k++)
		if (t->x[k] > a && t->x[k] < 0) {
			at0 += twist_between(v, a, t->x[k]);
			a = t->x[k];
		}
	at0 += twist_between(v, a, 0);
	for (int j = 0; j < CVT_HELIX_NODES; j++)
		v->helix_phi[j] -= at0;
	double curv = 0;
	for (int k = 0; k <= 32 * (t->n - 1); k++) {
		double x = t->x[0] + (t->x[t->n - 1] - t->x[0]) * k / (32.0 * (t->n - 1));
		double th = cvt_pchip_inside(t, x);
		curv = fmax(curv, fabs(cvt_pchip_inside_slope(t, x)) / (sin(th) * cos(th)));
	}
	v->helix_curvature = curv;
	return 0;
}

/* phi(x_s): exact for the constant angle, the cache's cubic for a table */
static double twist(const struct cvt_variator *v, double x)
{
	if (v->s.helix.n < 2)
		return x / (v->s.r_cam * v->tan_cam);
	const int last = CVT_HELIX_NODES - 1;
	double u = (x - v->helix_x0) / v->helix_dx;
	if (!(u >= 0 && u <= last)) {
		int e = u > last ? last : 0;
		return v->helix_phi[e] + (x - (v->helix_x0 + e * v->helix_dx)) * v->helix_f[e];
	}
	int j = (int)u < last ? (int)u : last - 1;
	double t = u - j, h = v->helix_dx, t2 = t * t, t3 = t2 * t;
	return (2 * t3 - 3 * t2 + 1) * v->helix_phi[j] + (t3 - 2 * t2 + t) * h * v->helix_f[j] +
	       (-2 * t3 + 3 * t2) * v->helix_phi[j + 1] + (t3 - t2) * h * v->helix_f[j + 1];
}

double cvt_torsion_force(const struct cvt_variator *v, double x_s)
{
	if (v->s.k_torsion == 0)
		return 0;
	return v->s.k_torsion * (v->s.torsion_preload + twist(v, x_s)) * twist_rate(v, x_s);
}

/* F_s with the profiles: the springs, the torsion spring and the cam's
 * torque, both through the helix at x_s */
double cvt_torsion_torque(const struct cvt_variator *v, double x_s)
{
	return v->s.k_torsion == 0 ? 0 : v->s.k_torsion * (v->s.torsion_preload + twist(v, x_s));
}

double cvt_secondary_profiled_force(const struct cvt_variator *v, double x_s, double T_2)
{
	double f = twist_rate(v, x_s);
	double twisted = v->s.k_torsion == 0 ? 0 : v->s.k_torsion * (v->s.torsion_preload + twist(v, x_s)) * f;
	return v->s.F_s0 + v->s.k_s * x_s + twisted + v->s.kappa * (T_2 > 0 ? T_2 : 0) * f;
}

int cvt_variator_profiles_init(struct cvt_variator *v, struct cvt_error *err)
{
	v->n_m = v->s.n_rollers * v->s.m_roller;
	v->primary_curvature = 0;
	v->helix_curvature = 0;
	v->profile_lo = v->profile_hi = NAN;
	v->profiled_primary = v->s.primary == CVT_PRIMARY_FLYWEIGHT || v->s.ramp_profile.n >= 2;
	v->profiled_secondary = v->s.helix.n >= 2 || v->s.k_torsion != 0;
	if (v->s.primary == CVT_PRIMARY_FLYWEIGHT) {
		if (fly_init(v, err))
			return -1;
		struct fly_at f;
		const struct cvt_pchip *h = &v->s.fly_ramp;
		if (fly_at_q(&v->s, h->x[0], &f) == 0)
			v->profile_lo = f.x;
		if (fly_at_q(&v->s, h->x[h->n - 1], &f) == 0)
			v->profile_hi = f.x;
	} else if (v->s.ramp_profile.n >= 2) {
		if (ramp_table_init(v, err))
			return -1;
		v->profile_lo = v->s.ramp_profile.x[0];
		v->profile_hi = v->s.ramp_profile.x[v->s.ramp_profile.n - 1];
	}
	if (v->profiled_secondary && helix_init(v, err))
		return -1;
	return 0;
}

void cvt_variator_profile_state(const struct cvt_variator *v, struct cvt_variator_state *st)
{
	/* cos psi = (r_v - r)/l at the centre's radius the state holds */
	st->psi_fly = v->s.primary == CVT_PRIMARY_FLYWEIGHT ?
		acos(fmax(-1, fmin(1, (v->s.fly_pivot_r - st->r_roller) / v->s.fly_arm))) : NAN;
	st->theta_helix = cvt_helix_angle(v, st->x_s);
	st->F_torsion = cvt_torsion_force(v, st->x_s);
}
