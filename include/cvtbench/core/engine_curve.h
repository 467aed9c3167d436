/*
 * Engine with a full-load torque curve, a throttle, an idle governor and a
 * rev limiter (doc/MODEL.md "Engine curve and throttle"). Pure functions,
 * SI inside (rad/s, N*m); rpm only in the parser, which reads the scenario's
 * `engine_curve RPM:NM ...` points.
 *
 *   T_wot(w)  monotone piecewise cubic through the points (pchip.h:
 *             Fritsch-Carlson 1980, C1, each interval monotone, so never
 *             outside the two knot values it joins); T_wot = T_0 below the first point;
 *             above the last point w_n it falls linearly to 0 over the
 *             limiter band (w_n .. w_n + band), and is 0 beyond.
 *   T_e       = theta_eff T_wot(w) - (1 - theta_eff L(w)) T_mot(w),
 *               theta_eff = max(theta, theta_gov) (the plate)
 *   theta_gov = clamp(k_gov (w_idle - w) / w_idle, 0, 1)
 *   L(w)      the limiter's factor (1 up to w_n, falling to 0 over the band)
 *   T_mot(w)  the motoring torque (`engine_drag RPM:NM ...`, doc/MODEL.md
 *             "Motoring torque and engine braking"): the same cubic, held
 *             at its end values outside the points; none: 0
 *
 * The right-hand side has corners where the integrator must stop and
 * restart (root finding): see cvt_engine_events. The knots themselves are
 * C1 (only the second derivative jumps), so they are no events.
 */
#ifndef CVTBENCH_ENGINE_CURVE_H
#define CVTBENCH_ENGINE_CURVE_H

#include "cvtbench/core/error.h"
#include "cvtbench/core/pchip.h"

#define CVT_ENGINE_CURVE_MAX CVT_PCHIP_MAX

/* The curve is a table of pchip.h under the engine's names: the two
 * structs share their layout (a common initial sequence). */
struct cvt_engine_curve {
	union {
		struct cvt_pchip table;
		struct {
			int n;                               /* points, 2 .. CVT_ENGINE_CURVE_MAX */
			double w[CVT_ENGINE_CURVE_MAX];      /* rad/s, strictly increasing, >= 0 */
			double T[CVT_ENGINE_CURVE_MAX];      /* N*m, >= 0 */
			double slope[CVT_ENGINE_CURVE_MAX];  /* dT/dw at the knots, N*m*s/rad */
		};
	};
	double w_band;                       /* rev-limiter band, rad/s, > 0 */
};

/* The throttle and the idle governor. */
struct cvt_throttle_spec {
	double throttle;  /* theta, 0 .. 1 */
	double w_idle;    /* rad/s, > 0 */
	double k_gov;     /* governor gain, >= 0 (0: no governor) */
	const struct cvt_engine_curve *drag; /* T_mot; NULL or n = 0: none */
};

/*
 * Builds the curve from n points in SI (rad/s, N*m) and the limiter band
 * (rad/s). Fails, leaving c untouched, with a message naming the point
 * (1-based) and the rule it breaks: fewer than 2 or more than
 * CVT_ENGINE_CURVE_MAX points, a speed not strictly above the previous one,
 * a negative speed or torque, a non-finite value, a band <= 0.
 */
int cvt_engine_curve_init(struct cvt_engine_curve *c, const double *w, const double *T,
			  int n, double w_band, struct cvt_error *err);

/* The motoring torque's curve (`engine_drag`): the same rules, its messages
 * name engine_drag; it has no limiter band. */
int cvt_engine_drag_init(struct cvt_engine_curve *c, const double *w, const double *T, int n,
			 struct cvt_error *err);

/*
 * Reads one `RPM:NM` token (C locale, no sign on the rpm, finite numbers)
 * into rad/s and N*m. The message says which half is wrong and why.
 */
int cvt_engine_curve_parse_point(const char *token, double *w, double *T,
				 struct cvt_error *err);

/*
 * Reads a blank-separated list of `RPM:NM` tokens (the arguments of the
 * `engine_curve` command) and builds the curve. A bad token's message names
 * the token's number and its 1-based column in text, then the rule:
 * "point 3 '4000:x' (column 17): torque 'x' is not a number". c is untouched
 * on failure.
 */
int cvt_engine_curve_parse(const char *text, double w_band, struct cvt_engine_curve *c,
			   struct cvt_error *err);

/* Full-load torque T_wot(w) and its derivative dT_wot/dw. */
double cvt_engine_curve_torque(const struct cvt_engine_curve *c, double w);
double cvt_engine_curve_dtorque(const struct cvt_engine_curve *c, double w);

/* The motoring torque T_mot(w) >= 0 of a drag curve. */
double cvt_engine_drag_torque(const struct cvt_engine_curve *d, double w);

/* theta_gov and theta_eff = max(theta, theta_gov). */
double cvt_governor_throttle(const struct cvt_throttle_spec *t, double w);
double cvt_throttle_effective(const struct cvt_throttle_spec *t, double w);

/* T_e at the plate theta_eff(w) (the output) or at a given plate:
 * plate T_wot(w) - (1 - plate L(w)) T_mot(w), the second term only with a
 * drag curve. */
double cvt_engine_curve_output(const struct cvt_engine_curve *c,
			       const struct cvt_throttle_spec *t, double w);
double cvt_engine_plate_torque(const struct cvt_engine_curve *c, const struct cvt_throttle_spec *t,
			       double plate, double w);

/*
 * Event values: each is a smooth function of w whose zero is a corner of
 * T_e(w). The sign says the side; the action at a crossing is only a
 * restart (the formulas above are continuous).
 *   IDLE       w - w_idle                       governor starts (theta_gov leaves 0)
 *   GOV_FULL   w - w_idle (1 - 1/k_gov)         theta_gov reaches 1 (only if k_gov > 1)
 *   GOV_CROSS  theta - k_gov (w_idle - w)/w_idle  theta = theta_gov (the max switches)
 *   CURVE_LOW  w - w_1                          constant part meets the cubic
 *   LIMIT_ON   w - w_n                          limiter starts
 *   LIMIT_OFF  w - (w_n + band)                 torque reaches 0
 *   DRAG_LOW   w - w_1 of the drag curve        T_mot leaves its first value
 *   DRAG_HIGH  w - w_n of the drag curve        T_mot reaches its last value
 *   CURVE_KNOTS, DRAG_KNOTS  zero at each interior knot (cvt_pchip_knot_event):
 *              the cubics' second derivatives jump there
 * Corners that cannot occur (k_gov <= 1 for GOV_FULL, k_gov = 0, no drag, no
 * interior knots) get the
 * constant 1, which never crosses.
 */
enum cvt_engine_event {
	CVT_ENGINE_EV_IDLE,
	CVT_ENGINE_EV_GOV_FULL,
	CVT_ENGINE_EV_GOV_CROSS,
	CVT_ENGINE_EV_CURVE_LOW,
	CVT_ENGINE_EV_LIMIT_ON,
	CVT_ENGINE_EV_LIMIT_OFF,
	CVT_ENGINE_EV_DRAG_LOW,
	CVT_ENGINE_EV_DRAG_HIGH,
	CVT_ENGINE_EV_CURVE_KNOTS,
	CVT_ENGINE_EV_DRAG_KNOTS,
	CVT_ENGINE_EV_N
};

void cvt_engine_events(const struct cvt_engine_curve *c, const struct cvt_throttle_spec *t,
		       double w, double g[CVT_ENGINE_EV_N]);
/* One of them (an event's value needs only its own). */
double cvt_engine_event(const struct cvt_engine_curve *c, const struct cvt_throttle_spec *t, double w,
			enum cvt_engine_event k);

#endif
