/*
 * The monotone piecewise cubic through a table of points (Fritsch &
 * Carlson 1980): C1, each interval monotone, so never outside the two
 * knot values it joins; two points, or collinear points, give the straight
 * line exactly. The one table of the project: the engine's full-load and
 * motoring curves (engine_curve.h), the roller ramp's profile, the
 * flyweight's ramp and the secondary's helix (variator.h, doc/MODEL.md
 * "Ramp, flyweight and helix profiles").
 *
 * Outside its points a table goes on straight with its end slopes
 * (cvt_pchip_value), so value and slope stay continuous at the ends; a
 * user of the table that wants another continuation (the engine's held
 * ends, its limiter) tests the ends itself and calls cvt_pchip_inside.
 */
#ifndef CVTBENCH_PCHIP_H
#define CVTBENCH_PCHIP_H

#include "cvtbench/core/error.h"

#define CVT_PCHIP_MAX 32

struct cvt_pchip {
	int n;                      /* points, 2 .. CVT_PCHIP_MAX (0: no table) */
	double x[CVT_PCHIP_MAX];    /* strictly increasing */
	double y[CVT_PCHIP_MAX];
	double d[CVT_PCHIP_MAX];    /* dy/dx at the knots */
};

/* Fritsch-Carlson tangents d[] of n points (x strictly increasing). */
void cvt_pchip_tangents(const double *x, const double *y, double *d, int n);

/*
 * Builds t from n points. Fails, leaving t untouched, with a message that
 * begins with what ("ramp_profile point 3: ...") and names the rule: fewer
 * than 2 or more than CVT_PCHIP_MAX points, a non-finite value, an x not
 * strictly above the previous one.
 */
int cvt_pchip_init(struct cvt_pchip *t, const double *x, const double *y, int n, const char *what,
		   struct cvt_error *err);

/*
 * The interval k with x[k] <= x < x[k+1], for x inside the knots: a
 * bisection's (the largest k <= n - 2 with x >= x[k]; 0 below the knots
 * and for NAN), from a guess at the knots' mean spacing walked to it,
 * exact on evenly spaced knots (the shipped engine curves'), a step or two
 * on others. Inline, with cvt_pchip_inside: the right-hand side reads the
 * engine's curve and drag table each evaluation.
 */
static inline int cvt_pchip_interval(const struct cvt_pchip *t, double x)
{
	int last = t->n - 2;
	if (last <= 0 || !(x > t->x[0]))
		return 0;
	if (x >= t->x[last + 1])
		return last;
	int k = (int)((x - t->x[0]) / (t->x[last + 1] - t->x[0]) * (last + 1));
	if (k > last)
		k = last;
	while (x < t->x[k])
		k--;
	while (x >= t->x[k + 1])
		k++;
	return k;
}

static inline double cvt_pchip_inside(const struct cvt_pchip *c, double x)
{
	int k = cvt_pchip_interval(c, x);
	double h = c->x[k + 1] - c->x[k], t = (x - c->x[k]) / h;
	double t2 = t * t, t3 = t2 * t;
	return (2 * t3 - 3 * t2 + 1) * c->y[k] + (t3 - 2 * t2 + t) * h * c->d[k] +
	       (-2 * t3 + 3 * t2) * c->y[k + 1] + (t3 - t2) * h * c->d[k + 1];
}

/*
 * An event value whose zeros are the interior knots x[1] .. x[n-2], one
 * sign change at each (doc/MODEL.md "Knots of a table"): the cubic's
 * second derivative jumps there, and a step of an 8th-order method across
 * one has an error its estimate does not see. In interval k, between two
 * interior knots, (-1)^k (x - x[k])(x[k+1] - x)/(x[k+1] - x[k]), slope +-1 at
 * each knot; below x[1] and above x[n-2] straight on with that slope.
 * Without interior knots (n <= 2) the constant 1.
 */
double cvt_pchip_knot_event(const struct cvt_pchip *t, double x);

/* Value, slope and second derivative inside [x_0, x_n-1] (the cubic of the
 * point's interval); the value is cvt_pchip_inside above. */
double cvt_pchip_inside_slope(const struct cvt_pchip *t, double x);
double cvt_pchip_inside_curvature(const struct cvt_pchip *t, double x);

/* Everywhere: straight on with the end slopes outside the points (0 second
 * derivative there). */
double cvt_pchip_value(const struct cvt_pchip *t, double x);
double cvt_pchip_slope(const struct cvt_pchip *t, double x);
double cvt_pchip_curvature(const struct cvt_pchip *t, double x);

/*
 * One `X:Y` token (C locale, finite decimal numbers, one colon) in the
 * units it is written in. form names the pair ("RPM:NM"), xname and yname
 * the halves ("speed", "torque") for the messages: "torque 'x' is not a
 * number".
 */
int cvt_pchip_parse_pair(const char *token, const char *form, const char *xname, const char *yname,
			 double *x, double *y, struct cvt_error *err);

#endif
