#include "cvtbench/core/geometry.h"
#include "cvtbench/core/numfmt.h"

#include <math.h>

#define PI 3.14159265358979323846

static double clamp_unit(double v)
{
	return v > 1 ? 1 : v < -1 ? -1 : v;
}

double cvt_geometry_belt_length(double a, double rp, double rs)
{
	double delta = asin(clamp_unit((rs - rp) / a));
	return (PI - 2 * delta) * rp + (PI + 2 * delta) * rs + 2 * a * cos(delta);
}

/* Belt length minus L at secondary radius rs; *slope gets d/d rs, which is
 * (pi - 2 delta) i + (pi + 2 delta) because the delta terms cancel by [19];
 * *delta and *cos_delta the belt's inclination there. */
static double length_error_at(double a, double L, double i, double rs, double *slope,
			      double *delta, double *cos_delta)
{
	*delta = asin(clamp_unit((1 - i) * rs / a));
	*cos_delta = cos(*delta);
	*slope = (PI - 2 * *delta) * i + (PI + 2 * *delta);
	return (PI - 2 * *delta) * i * rs + (PI + 2 * *delta) * rs + 2 * a * *cos_delta - L;
}

/*
 * The safeguarded Newton iteration on rs from rs0 (NAN: a guess from the
 * circle of the same length). From a table's guess, within 1e-9 of the
 * root, one step lands on it to rounding (the error squares: (f''/2f') e^2
 * ~ 1e-18 rs at the pulleys' sizes), so the iteration ends after a step of
 * that size; from the crude guess it runs until the step vanishes.
 */
static int solve_from(double a, double L, double i, double rs0, struct cvt_geometry *g,
		      struct cvt_error *err)
{
	if (!(a > 0) || !(L > 2 * a))
		return cvt_error_set(err, "belt length %s m must exceed twice the centre distance %s m",
				     cvt_num(L).s, cvt_num(a).s);
	if (!(i > 0) || !isfinite(i))
		return cvt_error_set(err, "ratio %s must be positive", cvt_num(i).s);
	double rs, delta = NAN;
	if (i == 1) {
		rs = (L - 2 * a) / (2 * PI);
	} else {
		/* rs is bracketed by 0 (length 2a < L) and the radius at which the
		 * belt would stand perpendicular to the centre line (|delta| = pi/2) */
		double lo = 0, hi = a / fabs(1 - i), slope;
		/* the length there in closed form: delta = +-pi/2, cos delta = 0
		 * (the same as length_error's, without its asin and cos: this
		 * check is half the trigonometry of a solve from a table's guess) */
		double length_hi = i < 1 ? 2 * PI * hi : 2 * PI * i * hi;
		if (length_hi - L <= 0)
			return cvt_error_set(err, "no belt geometry at ratio %s: the belt cannot reach both pulleys",
					     cvt_num(i).s);
		int tabled = !isnan(rs0);
		double settled = tabled ? 1e-9 : 1e-16;
		rs = tabled ? rs0 : 0.5 * (L - 2 * a) / (PI * (1 + i) / 2 + PI / 2);
		if (!(rs > lo && rs < hi))
			rs = 0.5 * (lo + hi);
		for (int iter = 0; iter < 200; iter++) {
			double d, cd;
			double f = length_error_at(a, L, i, rs, &slope, &d, &cd);
			if (f == 0) {
				if (tabled)
					delta = d;
				break;
			}
			if (f < 0)
				lo = rs;
			else
				hi = rs;
			double next = rs - f / slope;
			int newton = next > lo && next < hi;
			if (!newton)
				next = 0.5 * (lo + hi);
			if (fabs(next - rs) <= settled * rs || hi - lo <= 4e-16 * hi) {
				/* from the table's guess the last Newton step is ~1e-9 of
				 * rs: delta follows it to first order, d delta/d rs = (1 -
				 * i)/(a cos delta), with an error below rounding */
				if (tabled && newton)
					delta = d + (1 - i) * (next - rs) / (a * cd);
				rs = next;
				break;
			}
			rs = next;
		}
	}
	if (isnan(delta))
		delta = asin(clamp_unit((1 - i) * rs / a));
	g->ratio = i;
	g->delta = delta;
	g->rs = rs;
	g->rp = i * rs;
	g->wrap_p = PI - 2 * delta;
	g->wrap_s = PI + 2 * delta;
	/* [34] divided by di/dt */
	g->drs_dratio = -(PI / 2 - delta) * rs / ((PI / 2 - delta) * i + (PI / 2 + delta));
	g->drp_dratio = i * g->drs_dratio + rs; /* [36] */
	return 0;
}

int cvt_geometry_solve(double a, double L, double i, struct cvt_geometry *g,
		       struct cvt_error *err)
{
	return solve_from(a, L, i, NAN, g, err);
}

int cvt_geometry_table_init(struct cvt_geometry_table *t, double a, double L, double lo,
			    double hi, struct cvt_error *err)
{
	if (!(lo > 0 && hi > lo))
		return cvt_error_set(err, "ratio range %s .. %s must be positive and increasing", cvt_num(lo).s,
				     cvt_num(hi).s);
	struct cvt_geometry g;
	for (int k = 0; k <= CVT_GEOMETRY_TABLE_N; k++) {
		double i = k == CVT_GEOMETRY_TABLE_N ? hi : lo + (hi - lo) * k / CVT_GEOMETRY_TABLE_N;
		if (cvt_geometry_solve(a, L, i, &g, err))
			return -1;
		t->rs[k] = g.rs;
		t->drs[k] = g.drs_dratio;
	}
	t->a = a;
	t->L = L;
	t->lo = lo;
	t->hi = hi;
	t->step = (hi - lo) / CVT_GEOMETRY_TABLE_N;
	return 0;
}

/* The cubic Hermite interpolant of rs through the table (NAN outside it). */
static double table_guess(const struct cvt_geometry_table *t, double i)
{
	if (!(i >= t->lo && i <= t->hi))
		return NAN;
	double u = (i - t->lo) / t->step;
	int k = (int)u;
	if (k >= CVT_GEOMETRY_TABLE_N)
		k = CVT_GEOMETRY_TABLE_N - 1;
	double s = u - k, h = t->step;
	double r0 = t->rs[k], r1 = t->rs[k + 1], d0 = h * t->drs[k], d1 = h * t->drs[k + 1];
	double s2 = s * s, s3 = s2 * s;
	return (2 * s3 - 3 * s2 + 1) * r0 + (s3 - 2 * s2 + s) * d0 + (-2 * s3 + 3 * s2) * r1 +
	       (s3 - s2) * d1;
}

int cvt_geometry_solve_tabled(const struct cvt_geometry_table *t, double ratio,
			      struct cvt_geometry *g, struct cvt_error *err)
{
	return solve_from(t->a, t->L, ratio, table_guess(t, ratio), g, err);
}

void cvt_geometry_rates(const struct cvt_geometry *g, double ratio_rate,
			double *rp_dot, double *rs_dot)
{
	*rs_dot = g->drs_dratio * ratio_rate;
	*rp_dot = g->drp_dratio * ratio_rate;
}
