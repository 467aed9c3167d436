#include "cvtbench/core/geometry.h"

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
 * (pi - 2 delta) i + (pi + 2 delta) because the delta terms cancel by [19]. */
static double length_error(double a, double L, double i, double rs, double *slope)
{
	double delta = asin(clamp_unit((1 - i) * rs / a));
	*slope = (PI - 2 * delta) * i + (PI + 2 * delta);
	return (PI - 2 * delta) * i * rs + (PI + 2 * delta) * rs + 2 * a * cos(delta) - L;
}

int cvt_geometry_solve(double a, double L, double i, struct cvt_geometry *g,
		       struct cvt_error *err)
{
	if (!(a > 0) || !(L > 2 * a))
		return cvt_error_set(err, "belt length %g m must exceed twice the centre distance %g m", L, a);
	if (!(i > 0) || !isfinite(i))
		return cvt_error_set(err, "ratio %g must be positive", i);
	double rs;
	if (i == 1) {
		rs = (L - 2 * a) / (2 * PI);
	} else {
		/* rs is bracketed by 0 (length 2a < L) and the radius at which the
		 * belt would stand perpendicular to the centre line (|delta| = pi/2) */
		double lo = 0, hi = a / fabs(1 - i), slope;
		if (length_error(a, L, i, hi, &slope) <= 0)
			return cvt_error_set(err, "no belt geometry at ratio %g: the belt cannot reach both pulleys", i);
		rs = 0.5 * (L - 2 * a) / (PI * (1 + i) / 2 + PI / 2);
		if (!(rs > lo && rs < hi))
			rs = 0.5 * (lo + hi);
		for (int iter = 0; iter < 200; iter++) {
			double f = length_error(a, L, i, rs, &slope);
			if (f == 0)
				break;
			if (f < 0)
				lo = rs;
			else
				hi = rs;
			double next = rs - f / slope;
			if (!(next > lo && next < hi))
				next = 0.5 * (lo + hi);
			if (fabs(next - rs) <= 1e-16 * rs || hi - lo <= 4e-16 * hi) {
				rs = next;
				break;
			}
			rs = next;
		}
	}
	double delta = asin(clamp_unit((1 - i) * rs / a));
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

void cvt_geometry_rates(const struct cvt_geometry *g, double ratio_rate,
			double *rp_dot, double *rs_dot)
{
	*rs_dot = g->drs_dratio * ratio_rate;
	*rp_dot = g->drp_dratio * ratio_rate;
}
