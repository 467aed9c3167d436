#include "cvtbench/core/pchip.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Fritsch & Carlson (1980): start from the mean of the neighbouring secants
 * (0 at a local extremum), then scale each interval's pair of tangents into
 * the circle alpha^2 + beta^2 <= 9, which makes the cubic monotone there. The
 * end tangents are the end secants (so two points, or collinear points, give
 * the straight line exactly). */
void cvt_pchip_tangents(const double *x, const double *y, double *slope, int n)
{
	double d[CVT_PCHIP_MAX] = { 0 };
	if (n < 2)
		return;
	for (int k = 0; k + 1 < n; k++)
		d[k] = (y[k + 1] - y[k]) / (x[k + 1] - x[k]);
	slope[0] = d[0];
	slope[n - 1] = d[n - 2];
	for (int k = 1; k + 1 < n; k++)
		slope[k] = d[k - 1] * d[k] > 0 ? 0.5 * (d[k - 1] + d[k]) : 0;
	for (int k = 0; k + 1 < n; k++) {
		if (d[k] == 0) {
			slope[k] = slope[k + 1] = 0;
			continue;
		}
		double alpha = slope[k] / d[k], beta = slope[k + 1] / d[k];
		double r2 = alpha * alpha + beta * beta;
		if (r2 > 9) {
			double tau = 3 / sqrt(r2);
			slope[k] = tau * alpha * d[k];
			slope[k + 1] = tau * beta * d[k];
		}
	}
}

int cvt_pchip_init(struct cvt_pchip *t, const double *x, const double *y, int n, const char *what,
		   struct cvt_error *err)
{
	if (n < 2)
		return cvt_error_set(err, "%s needs at least 2 points, got %d", what, n);
	if (n > CVT_PCHIP_MAX)
		return cvt_error_set(err, "%s takes at most %d points, got %d", what, CVT_PCHIP_MAX, n);
	for (int k = 0; k < n; k++) {
		if (!isfinite(x[k]) || !isfinite(y[k]))
			return cvt_error_set(err, "%s point %d: values must be finite", what, k + 1);
		if (k > 0 && !(x[k] > x[k - 1]))
			return cvt_error_set(err, "%s point %d: its first value must be above the previous point's",
					     what, k + 1);
	}
	struct cvt_pchip out;
	memset(&out, 0, sizeof out);
	out.n = n;
	memcpy(out.x, x, (size_t)n * sizeof *x);
	memcpy(out.y, y, (size_t)n * sizeof *y);
	cvt_pchip_tangents(out.x, out.y, out.d, n);
	*t = out;
	return 0;
}

double cvt_pchip_inside_slope(const struct cvt_pchip *c, double x)
{
	int k = cvt_pchip_interval(c, x);
	double h = c->x[k + 1] - c->x[k], t = (x - c->x[k]) / h;
	double t2 = t * t;
	return ((6 * t2 - 6 * t) * (c->y[k] - c->y[k + 1])) / h +
	       (3 * t2 - 4 * t + 1) * c->d[k] + (3 * t2 - 2 * t) * c->d[k + 1];
}

double cvt_pchip_inside_curvature(const struct cvt_pchip *c, double x)
{
	int k = cvt_pchip_interval(c, x);
	double h = c->x[k + 1] - c->x[k], t = (x - c->x[k]) / h;
	return ((12 * t - 6) * (c->y[k] - c->y[k + 1])) / (h * h) +
	       ((6 * t - 4) * c->d[k] + (6 * t - 2) * c->d[k + 1]) / h;
}

double cvt_pchip_knot_event(const struct cvt_pchip *t, double x)
{
	int first = 1, last = t->n - 2; /* the interior knots */
	if (last < first)
		return 1;
	if (!(x > t->x[first]))
		return t->x[first] - x;
	if (x >= t->x[last])
		return (last % 2 ? -1 : 1) * (x - t->x[last]);
	int k = cvt_pchip_interval(t, x); /* first <= k < last */
	double g = (x - t->x[k]) * (t->x[k + 1] - x) / (t->x[k + 1] - t->x[k]);
	return k % 2 ? -g : g;
}

double cvt_pchip_value(const struct cvt_pchip *t, double x)
{
	int n = t->n;
	if (x <= t->x[0])
		return t->y[0] + (x - t->x[0]) * t->d[0];
	if (x >= t->x[n - 1])
		return t->y[n - 1] + (x - t->x[n - 1]) * t->d[n - 1];
	return cvt_pchip_inside(t, x);
}

double cvt_pchip_slope(const struct cvt_pchip *t, double x)
{
	int n = t->n;
	if (x <= t->x[0])
		return t->d[0];
	if (x >= t->x[n - 1])
		return t->d[n - 1];
	return cvt_pchip_inside_slope(t, x);
}

double cvt_pchip_curvature(const struct cvt_pchip *t, double x)
{
	if (x <= t->x[0] || x >= t->x[t->n - 1])
		return 0;
	return cvt_pchip_inside_curvature(t, x);
}

/* strtod with the whole token consumed; C syntax only (no nan, inf, hex). */
static int read_number(const char *s, size_t len, double *v)
{
	char buf[64];
	if (len == 0 || len >= sizeof buf)
		return -1;
	memcpy(buf, s, len);
	buf[len] = '\0';
	for (size_t k = 0; k < len; k++)
		if (!(isdigit((unsigned char)buf[k]) || strchr("+-.eE", buf[k])))
			return -1;
	char *end;
	errno = 0;
	*v = strtod(buf, &end);
	return *end == '\0' && errno == 0 && isfinite(*v) ? 0 : -1;
}

int cvt_pchip_parse_pair(const char *token, const char *form, const char *xname, const char *yname,
			 double *x, double *y, struct cvt_error *err)
{
	const char *colon = strchr(token, ':');
	if (!colon || strchr(colon + 1, ':'))
		return cvt_error_set(err, "'%s' is not %s (one colon between %s and %s)", token, form, xname,
				     yname);
	double a, b;
	size_t la = (size_t)(colon - token);
	if (read_number(token, la, &a) != 0)
		return cvt_error_set(err, "%s '%.*s' is not a number", xname, (int)la, token);
	if (read_number(colon + 1, strlen(colon + 1), &b) != 0)
		return cvt_error_set(err, "%s '%s' is not a number", yname, colon + 1);
	*x = a;
	*y = b;
	return 0;
}
