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

/* The interval k with x[k] <= x < x[k+1], for x inside the knots. */
int cvt_pchip_interval(const struct cvt_pchip *t, double x);

/* Value, slope and second derivative inside [x_0, x_n-1] (the cubic of the
 * point's interval). */
double cvt_pchip_inside(const struct cvt_pchip *t, double x);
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
