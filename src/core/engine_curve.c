#include "cvtbench/core/engine_curve.h"

#include <math.h>
#include <string.h>

#define PI 3.14159265358979323846
#define RPM (PI / 30)

/* one builder for both curves; what: the command's name in messages */
static int curve_init(struct cvt_engine_curve *c, const char *what, const double *w, const double *T,
		      int n, double w_band, struct cvt_error *err)
{
	if (n < 2)
		return cvt_error_set(err, "%s needs at least 2 points, got %d", what, n);
	if (n > CVT_ENGINE_CURVE_MAX)
		return cvt_error_set(err, "%s takes at most %d points, got %d", what,
				     CVT_ENGINE_CURVE_MAX, n);
	if (!(w_band > 0) || !isfinite(w_band))
		return cvt_error_set(err, "rev-limiter band %g rpm must be positive", w_band / RPM);
	for (int k = 0; k < n; k++) {
		if (!isfinite(w[k]) || !isfinite(T[k]))
			return cvt_error_set(err, "%s point %d: values must be finite", what, k + 1);
		if (w[k] < 0)
			return cvt_error_set(err, "%s point %d: speed %g rpm must not be negative",
					     what, k + 1, w[k] / RPM);
		if (T[k] < 0)
			return cvt_error_set(err, "%s point %d: torque %g N*m must not be negative",
					     what, k + 1, T[k]);
		if (k > 0 && !(w[k] > w[k - 1]))
			return cvt_error_set(err,
					     "%s point %d: speed %g rpm must be above the previous point's %g rpm",
					     what, k + 1, w[k] / RPM, w[k - 1] / RPM);
	}
	struct cvt_engine_curve out;
	out.n = n;
	out.w_band = w_band;
	memcpy(out.w, w, (size_t)n * sizeof *w);
	memcpy(out.T, T, (size_t)n * sizeof *T);
	cvt_pchip_tangents(out.w, out.T, out.slope, n);
	*c = out;
	return 0;
}

int cvt_engine_curve_init(struct cvt_engine_curve *c, const double *w, const double *T,
			  int n, double w_band, struct cvt_error *err)
{
	return curve_init(c, "engine_curve", w, T, n, w_band, err);
}

int cvt_engine_drag_init(struct cvt_engine_curve *c, const double *w, const double *T, int n,
			 struct cvt_error *err)
{
	/* the band is never read: the drag is held beyond its last point */
	return curve_init(c, "engine_drag", w, T, n, 1, err);
}

int cvt_engine_curve_parse_point(const char *token, double *w, double *T,
				 struct cvt_error *err)
{
	double rpm, nm;
	if (cvt_pchip_parse_pair(token, "RPM:NM", "speed", "torque", &rpm, &nm, err))
		return -1;
	if (rpm < 0)
		return cvt_error_set(err, "speed %g rpm must not be negative", rpm);
	if (nm < 0)
		return cvt_error_set(err, "torque %g N*m must not be negative", nm);
	*w = rpm * RPM;
	*T = nm;
	return 0;
}

int cvt_engine_curve_parse(const char *text, double w_band, struct cvt_engine_curve *c,
			   struct cvt_error *err)
{
	double w[CVT_ENGINE_CURVE_MAX], T[CVT_ENGINE_CURVE_MAX];
	int n = 0;
	const char *p = text;
	for (;;) {
		while (*p == ' ' || *p == '\t')
			p++;
		if (*p == '\0')
			break;
		size_t len = strcspn(p, " \t");
		char tok[128];
		int col = (int)(p - text) + 1;
		if (len >= sizeof tok)
			return cvt_error_set(err, "point %d (column %d): token too long", n + 1, col);
		memcpy(tok, p, len);
		tok[len] = '\0';
		if (n == CVT_ENGINE_CURVE_MAX)
			return cvt_error_set(err, "point %d '%s' (column %d): engine_curve takes at most %d points",
					     n + 1, tok, col, CVT_ENGINE_CURVE_MAX);
		struct cvt_error perr;
		if (cvt_engine_curve_parse_point(tok, &w[n], &T[n], &perr) != 0)
			return cvt_error_set(err, "point %d '%s' (column %d): %s", n + 1, tok, col, perr.msg);
		if (n > 0 && !(w[n] > w[n - 1]))
			return cvt_error_set(err,
					     "point %d '%s' (column %d): rpm must be strictly above the previous point's %g",
					     n + 1, tok, col, w[n - 1] / RPM);
		n++;
		p += len;
	}
	return cvt_engine_curve_init(c, w, T, n, w_band, err);
}

/* The right-hand side's chain (cvt_engine_curve_output: the curve, its
 * limiter, the drag table, the governor) in one function, not six calls:
 * static inline here, the public functions below are these. */
static inline double curve_torque(const struct cvt_engine_curve *c, double w)
{
	int n = c->n;
	if (!(w > c->w[0]))
		return c->T[0];
	if (w >= c->w[n - 1]) {
		double u = (w - c->w[n - 1]) / c->w_band;
		return u >= 1 ? 0 : c->T[n - 1] * (1 - u);
	}
	return cvt_pchip_inside(&c->table, w);
}

static inline double curve_limiter(const struct cvt_engine_curve *c, double w)
{
	double u = (w - c->w[c->n - 1]) / c->w_band;
	return u <= 0 ? 1 : u >= 1 ? 0 : 1 - u;
}

static inline double drag_torque(const struct cvt_engine_curve *d, double w)
{
	/* held at the end values outside the points: at w_n, T_wot's formula
	 * gives T_n exactly (its limiter has not started) */
	/* fmin as a comparison (fmin is a call): the same for every w, NAN
	 * included, the last knot being positive */
	double last = d->w[d->n - 1];
	return curve_torque(d, w < last ? w : last);
}

static inline double governor_throttle(const struct cvt_throttle_spec *t, double w)
{
	double g = t->k_gov * (t->w_idle - w) / t->w_idle;
	return g < 0 ? 0 : g > 1 ? 1 : g;
}

static inline double throttle_effective(const struct cvt_throttle_spec *t, double w)
{
	/* fmax as a comparison (a call each right-hand side): the same value
	 * for every pair, NAN included (the other one) */
	double a = t->throttle, b = governor_throttle(t, w);
	return a > b ? a : b == b ? b : a;
}

static inline double plate_torque(const struct cvt_engine_curve *c, const struct cvt_throttle_spec *t,
				  double plate, double w)
{
	double T = plate * curve_torque(c, w);
	/* without a drag curve the formula before motoring, bit for bit */
	if (!t->drag || t->drag->n < 2)
		return T;
	return T - (1 - plate * curve_limiter(c, w)) * drag_torque(t->drag, w);
}

double cvt_engine_curve_torque(const struct cvt_engine_curve *c, double w)
{
	return curve_torque(c, w);
}

double cvt_engine_curve_dtorque(const struct cvt_engine_curve *c, double w)
{
	int n = c->n;
	if (!(w > c->w[0]))
		return 0;
	if (w >= c->w[n - 1])
		return w - c->w[n - 1] >= c->w_band ? 0 : -c->T[n - 1] / c->w_band;
	return cvt_pchip_inside_slope(&c->table, w);
}

double cvt_engine_drag_torque(const struct cvt_engine_curve *d, double w)
{
	return drag_torque(d, w);
}

double cvt_governor_throttle(const struct cvt_throttle_spec *t, double w)
{
	return governor_throttle(t, w);
}

double cvt_throttle_effective(const struct cvt_throttle_spec *t, double w)
{
	return throttle_effective(t, w);
}

double cvt_engine_curve_output(const struct cvt_engine_curve *c,
			       const struct cvt_throttle_spec *t, double w)
{
	return plate_torque(c, t, throttle_effective(t, w), w);
}

double cvt_engine_plate_torque(const struct cvt_engine_curve *c, const struct cvt_throttle_spec *t,
			       double plate, double w)
{
	return plate_torque(c, t, plate, w);
}

double cvt_engine_event(const struct cvt_engine_curve *c, const struct cvt_throttle_spec *t, double w,
			enum cvt_engine_event k)
{
	int governed = t->k_gov > 0, dragged = t->drag && t->drag->n >= 2;
	switch (k) {
	case CVT_ENGINE_EV_IDLE: return governed ? w - t->w_idle : 1;
	case CVT_ENGINE_EV_GOV_FULL: return t->k_gov > 1 ? w - t->w_idle * (1 - 1 / t->k_gov) : 1;
	case CVT_ENGINE_EV_GOV_CROSS:
		return governed ? t->throttle - t->k_gov * (t->w_idle - w) / t->w_idle : 1;
	case CVT_ENGINE_EV_CURVE_LOW: return w - c->w[0];
	case CVT_ENGINE_EV_LIMIT_ON: return w - c->w[c->n - 1];
	case CVT_ENGINE_EV_LIMIT_OFF: return w - (c->w[c->n - 1] + c->w_band);
	case CVT_ENGINE_EV_DRAG_LOW: return dragged ? w - t->drag->w[0] : 1;
	case CVT_ENGINE_EV_DRAG_HIGH: return dragged ? w - t->drag->w[t->drag->n - 1] : 1;
	case CVT_ENGINE_EV_CURVE_KNOTS: return cvt_pchip_knot_event(&c->table, w);
	case CVT_ENGINE_EV_DRAG_KNOTS: return dragged ? cvt_pchip_knot_event(&t->drag->table, w) : 1;
	default: return 1;
	}
}

void cvt_engine_events(const struct cvt_engine_curve *c, const struct cvt_throttle_spec *t,
		       double w, double g[CVT_ENGINE_EV_N])
{
	for (int k = 0; k < CVT_ENGINE_EV_N; k++)
		g[k] = cvt_engine_event(c, t, w, (enum cvt_engine_event)k);
}
