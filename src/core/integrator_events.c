/*
 * ERK8's events behind include/cvtbench/core/integrator.h (see
 * integrator_impl.h).
 *
 * Events (ERK8): the event functions are evaluated at every step's end and
 * at screen_points times inside it on the continuous extension; a sign
 * change in a watched direction is located on the extension (Illinois) and
 * refined by secant iteration on steps from (t_{n-1}, y_{n-1}) ending at
 * the trial roots, so the step ends at the root with the accuracy of a
 * step ending there (oscillator: event times within 1e-9 s of the exact
 * crossings at rtol 1e-9). The integrator then resets ERKStep to that
 * point (ERKStepReset keeps the step size and the counters). A cubic
 * Hermite prescreen (needs_screening) skips the interior points on steps
 * where no event can turn back: on the default case (two events) the
 * screening cost 710 rhs and 2.2M instructions without it, 11 steps of
 * 231 are screened with it (9.04M -> 6.96M instructions for the run).
 */
#include <math.h>
#include <string.h>

#include "integrator_impl.h"

#define ROOT_ITERATIONS 60     /* on the continuous extension (Illinois) */
#define RESTEP_ITERATIONS 4    /* secant steps on re-stepped solutions */
#define JUMP_ITERATIONS 60     /* halvings of a jump's bracket */

/* The events' values at t on the continuous extension (into g). */
static int events_dense(struct cvt_integrator *it, double t, double *g)
{
	cvt_integ_dense_eval(it, t, it->ywork2, it->n);
	return it->roots(t, it->ywork2, g, it->user);
}

/* Root of event k in (a, b] on the continuous extension, ga = g_k(a) and gb
 * = g_k(b) of opposite signs (or gb = 0): Illinois. */
static double locate_dense(struct cvt_integrator *it, int k, double a, double ga, double b, double gb)
{
	int side = 0;
	double tol = 4e-16 * (fabs(b) > 1 ? fabs(b) : 1);
	for (int i = 0; i < ROOT_ITERATIONS && b - a > tol && gb != 0; i++) {
		double m = b - gb * (b - a) / (gb - ga);
		if (!(m > a && m < b))
			m = 0.5 * (a + b);
		if (events_dense(it, m, it->g2) < 0)
			return b;
		double gm = it->g2[k];
		if (sign_of(gm) == sign_of(ga) && gm != 0) {
			a = m, ga = gm;
			if (side == -1)
				gb *= 0.5;
			side = -1;
		} else {
			b = m, gb = gm;
			if (side == 1)
				ga *= 0.5;
			side = 1;
		}
	}
	return b;
}

/* g'(t) along the solution through (t, y) with y' = f and g(t, y) = g_here,
 * by a forward difference over delta: one evaluation of the event
 * functions, which can cost a right-hand side's work (the forces law's
 * events read the torques). Its error, delta/2 g'', is far inside the
 * prescreen's margins for delta ~ 1e-6 of the step. */
static int event_slopes(struct cvt_integrator *it, double t, const double *y, const double *f,
			const double *g_here, double delta, double *slope)
{
	double *z = it->ywork;
	for (int m = 0; m < it->n; m++)
		z[m] = y[m] + delta * f[m];
	if (it->roots(t + delta, z, it->g_ahead, it->user) < 0)
		return -1;
	for (int k = 0; k < it->nroots; k++)
		slope[k] = (it->g_ahead[k] - g_here[k]) / delta;
	return 0;
}

/* The roots of p'(x) = c1 + 2 c2 x + 3 c3 x^2 of p = c0 + c1 x + c2 x^2 + c3 x^3. */
static int critical_points(const double c[4], double xs[2])
{
	double qa = 3 * c[3], qb = 2 * c[2], qc = c[1];
	int nx = 0;
	if (qa != 0) {
		double disc = qb * qb - 4 * qa * qc;
		if (disc >= 0) {
			double r = sqrt(disc), inv = 0.5 / qa;
			xs[nx++] = (-qb - r) * inv;
			xs[nx++] = (-qb + r) * inv;
		}
	} else if (qb != 0) {
		xs[nx++] = -qc / qb;
	}
	return nx;
}

double cvt_cubic_max(const double c[4], double u1)
{
	double end = ((c[3] * u1 + c[2]) * u1 + c[1]) * u1 + c[0];
	double best = fmax(c[0], end), xs[2];
	int nx = critical_points(c, xs);
	for (int k = 0; k < nx; k++)
		if (xs[k] > 0 && xs[k] < u1)
			best = fmax(best, ((c[3] * xs[k] + c[2]) * xs[k] + c[1]) * xs[k] + c[0]);
	return best;
}

void cvt_hermite_cubic(double g0, double d0, double g1, double d1, double c[4], double *lo,
		       double *hi)
{
	c[0] = g0;
	c[1] = d0;
	c[2] = 3 * (g1 - g0) - 2 * d0 - d1;
	c[3] = 2 * (g0 - g1) + d0 + d1;
	*lo = fmin(g0, g1);
	*hi = fmax(g0, g1);
	double xs[2];
	int nx = critical_points(c, xs);
	for (int k = 0; k < nx; k++) {
		if (xs[k] > 0 && xs[k] < 1) {
			double x = xs[k], v = ((c[3] * x + c[2]) * x + c[1]) * x + c[0];
			*hi = fmax(*hi, v);
			*lo = fmin(*lo, v);
		}
	}
}

/*
 * Whether the last step needs the screening points: a watched event may
 * have crossed inside it. Where every watched event keeps its sign at
 * both ends and the cubic Hermite through the events' values and slopes
 * at the ends stays farther from zero than PRESCREEN_MARGIN of its
 * variation over the step and PRESCREEN_SAFETY times its error estimated
 * from the change of its third derivative since the last step, no event
 * can turn back inside the step and the continuous extension is not
 * needed. g at the step's start is in it->g2, at its end in it->g. The
 * slopes cost one evaluation of the event functions a step (the start's
 * slope is the last step's end's), none of f (f at both ends are
 * ERKStep's stages); the first step of a segment, without a history, is
 * always screened.
 */
#define PRESCREEN_MARGIN 0.25
#define PRESCREEN_SAFETY 8.0
/* fmax and fmin as comparisons (they are calls, a few an event a step):
 * the same value for every pair, NAN included (the other one) */
static inline double max_of(double a, double b)
{
	return a > b ? a : b == b ? b : a;
}

static inline double min_of(double a, double b)
{
	return a < b ? a : b == b ? b : a;
}

/* The turns inside the step of the cubic through an event's values and
 * slopes (times the step) at the ends, into it->turn_u. */
static void add_turns(struct cvt_integrator *it, double g0, double d0, double g1, double d1)
{
	double c[4], lo, hi, xs[2];
	cvt_hermite_cubic(g0, d0, g1, d1, c, &lo, &hi);
	int nx = critical_points(c, xs);
	for (int j = 0; j < nx; j++)
		if (xs[j] > 0 && xs[j] < 1)
			it->turn_u[it->nturn++] = xs[j];
}

static int needs_screening(struct cvt_integrator *it)
{
	double h = it->t - it->t_prev;
	if (!(h > 0))
		return 1;
	double delta = 1e-6 * h;
	int nr = it->nroots;
	if (!(it->slope_ok && it->slope_t == it->t_prev)) {
		if (event_slopes(it, it->t_prev, it->y_prev, cvt_integ_f_start(it), it->g2, delta,
				 it->slope_start))
			return 1;
	} else {
		memcpy(it->slope_start, it->slope_end, (size_t)nr * sizeof *it->slope_start);
	}
	it->slope_ok = 0;
	if (event_slopes(it, it->t, it->y, cvt_integ_f_end(it), it->g, delta, it->slope_end))
		return 1;
	it->slope_ok = 1;
	it->slope_t = it->t;
	int need = !it->hist_ok;
	it->nturn = 0;
	/* the step's factors, once: divisions are slow next to the rest */
	double inv_h3 = 1 / (h * h * h), inv_hmean = 1 / (0.5 * (h + it->h_hist));
	double error_factor = PRESCREEN_SAFETY * (h * h * h * h) / 384;
	for (int k = 0; k < nr; k++) {
		double g0 = it->g2[k], g1 = it->g[k];
		double d0 = h * it->slope_start[k], d1 = h * it->slope_end[k];
		double g3 = 6 * (2 * (g0 - g1) + d0 + d1) * inv_h3;
		double g4 = it->hist_ok ? fabs(g3 - it->g3_prev[k]) * inv_hmean : INFINITY;
		it->g3_prev[k] = g3;
		int r = it->ref[k];
		if (r == 0)
			continue;
		if (sign_of(g1) != r) {
			/* crossed by the end: where the cubic turns is screened too
			 * (a step from a root whose value rounded to the side it
			 * left, -1e-16, with the graze's other crossing before the
			 * first point: located at the start otherwise) */
			need = 1;
			add_turns(it, g0, d0, g1, d1);
			continue;
		}
		double variation = fabs(g1 - g0) + 0.5 * (fabs(d0) + fabs(d1));
		double margin = max_of(PRESCREEN_MARGIN * variation, error_factor * g4);
		/* The cubic is the chord plus x (1 - x) ((1 - x)(d0 - dg) - x (d1 -
		 * dg)), dg = g1 - g0, so it stays within a quarter of max(|d0 - dg|,
		 * |d1 - dg|) of the chord's ends: where that alone keeps it clear of
		 * the margin (most steps), its extremes are not needed. */
		double dg = g1 - g0, bulge = 0.25 * max_of(fabs(d0 - dg), fabs(d1 - dg));
		if ((r > 0 ? min_of(g0, g1) - bulge : -(max_of(g0, g1) + bulge)) > margin)
			continue;
		double c[4], lo, hi;
		cvt_hermite_cubic(g0, d0, g1, d1, c, &lo, &hi);
		if (!((r > 0 ? lo : -hi) > margin)) {
			need = 1;
			add_turns(it, g0, d0, g1, d1);
		}
	}
	it->h_hist = h;
	it->hist_ok = 1;
	return need;
}

/* The fractions of the step to screen at: `points` equally spaced, and
 * the prescreen's turns where there is room (a turn within 1e-3 of the
 * step of another time adds nothing). */
#define SCREEN_TIMES_MAX 64
static int screen_times(const struct cvt_integrator *it, int points, double *u)
{
	int n = 0;
	for (int j = 1; j <= points && n < SCREEN_TIMES_MAX; j++)
		u[n++] = (double)j / (points + 1);
	for (int k = 0; points > 0 && k < it->nturn && n < SCREEN_TIMES_MAX; k++) {
		double x = it->turn_u[k];
		int at = 0;
		while (at < n && u[at] < x)
			at++;
		if ((at < n && u[at] - x < 1e-3) || (at > 0 && x - u[at - 1] < 1e-3) || x > 1 - 1e-3)
			continue;
		memmove(u + at + 1, u + at, (size_t)(n - at) * sizeof *u);
		u[at] = x;
		n++;
	}
	return n;
}

/*
 * The watched crossings of the last step: found[k] = +1/-1 and a bracket
 * (br_a, br_b] of the first one; returns how many. The events are screened
 * at screen_points equally spaced times inside the step on the continuous extension as well as
 * at its end (it->g), so that a pair of crossings inside one step (an
 * oscillating torque passing zero and back) is not missed; a crossing in
 * an unwatched direction only moves the reference sign on.
 */
int cvt_integ_find_crossings(struct cvt_integrator *it, int *found, struct cvt_error *err)
{
	int nr = it->nroots, count = 0;
	double ta = it->t_prev;
	if (it->g_end_ok && it->g_end_t == it->t_prev)
		memcpy(it->g2, it->g_end, (size_t)nr * sizeof *it->g2);
	else if (it->roots(it->t_prev, it->y_prev, it->g2, it->user) < 0)
		return cvt_error_set(err, "the event functions could not be evaluated at t = %.9g s", it->t_prev);
	for (int k = 0; k < nr; k++) {
		found[k] = 0;
		it->br_ga[k] = it->g2[k];
		it->t_found[k] = it->ref[k]; /* the running sign */
	}
	int points = it->screen_points;
	it->nturn = 0;
	if (points > 0 && !needs_screening(it))
		points = 0;
	/* the equally spaced points and the cubics' turns, in order */
	double u[SCREEN_TIMES_MAX];
	int nu = screen_times(it, points, u);
	for (int j = 0; j <= nu && count == 0; j++) {
		double tb = j < nu ? it->t_prev + (it->t - it->t_prev) * u[j] : it->t;
		const double *g = it->g;
		if (j < nu) {
			if (events_dense(it, tb, it->g_ahead) < 0)
				return cvt_error_set(err, "the event functions could not be evaluated at t = %.9g s", tb);
			g = it->g_ahead;
		}
		for (int k = 0; k < nr; k++) {
			int r = (int)it->t_found[k], s = sign_of(g[k]);
			if (s != 0 && s != r) {
				int d = r < 0 ? 1 : -1;
				if (r != 0 && (it->dir[k] == 0 || it->dir[k] == d)) {
					found[k] = d;
					it->br_a[k] = ta;
					it->br_b[k] = tb;
					it->br_gb[k] = g[k];
					count++;
				}
				it->t_found[k] = s;
			} else if (s == 0 && r != 0) {
				/* landing exactly on zero counts as crossing */
				int d = r < 0 ? 1 : -1;
				if (it->dir[k] == 0 || it->dir[k] == d) {
					found[k] = d;
					it->br_a[k] = ta;
					it->br_b[k] = tb;
					it->br_gb[k] = 0;
					count++;
				}
			}
			if (!found[k])
				it->br_ga[k] = g[k];
		}
		ta = tb;
	}
	return count;
}

/* The events' values at the end of a step without a crossing (or at a
 * start), it->g: the next step starts from that state (a restart or a
 * root moves the state and forgets them). */
void cvt_integ_keep_g_end(struct cvt_integrator *it)
{
	memcpy(it->g_end, it->g, (size_t)it->nroots * sizeof *it->g_end);
	it->g_end_t = it->t;
	it->g_end_ok = 1;
}

/* After a step without a watched crossing: the reference signs follow g. */
void cvt_integ_follow_signs(struct cvt_integrator *it, const double *g)
{
	for (int k = 0; k < it->nroots; k++)
		if (g[k] != 0)
			it->ref[k] = sign_of(g[k]);
}

/* The direction of event k's crossing in the step that no screening point
 * saw (its value g past its reference sign, in a watched direction), or 0. */
static int unseen_crossing(const struct cvt_integrator *it, const int *found, int k, double g)
{
	int r = it->ref[k], s = sign_of(g), d = s > 0 ? 1 : -1;
	return !found[k] && s != 0 && r != 0 && s != r && (it->dir[k] == 0 || it->dir[k] == d) ? d : 0;
}

/*
 * An event function that jumps through zero: a solve inside it switching
 * branch, as the locked loop's root from the load does where its basin
 * ends. The secant has no root to reach there and ends on whichever side
 * its last trial fell; ended on the side before the jump, the restart
 * decides the modes as they were and the same crossing is found again at
 * once (the moped with c_q 2.43 held on its low stop: 1000 restarts at
 * 15.0176710126 s, "the modes chatter"). A jump: the secant ended before
 * the crossing on a value that is not rounding, 1e-6 of the values that
 * bracket the crossing in the step, with a trial past it (doc/MODEL.md
 * "Events that jump").
 */
static int jumped(const struct cvt_integrator *it, int k, int way, double Gb, double t_in)
{
	double scale = fabs(it->br_ga[k]) + fabs(it->br_gb[k]);
	return sign_of(Gb) == -way && isfinite(t_in) && fabs(Gb) > 1e-6 * scale;
}

/* A trial (t, G) of a crossing entering G's side way: the bracket's end
 * on its side. */
static void bracket(int way, double t, double G, double *t_in, double *G_in, double *t_out, double *G_out)
{
	if (sign_of(G) == way)
		*t_in = t, *G_in = G;
	else
		*t_out = t, *G_out = G;
}

/* The state of a step from the last one's start to t, and the events
 * there (into it->g2). */
static int restep_events(struct cvt_integrator *it, double t, double *y, struct cvt_error *err)
{
	cvt_integ_restep(it, t, y);
	if (it->roots(t, y, it->g2, it->user) < 0)
		return cvt_error_set(err, "the event functions could not be evaluated at t = %.9g s", t);
	return 0;
}

/*
 * The last step crossed events: end it at the first crossing. Located on
 * the continuous extension, then refined by secant iteration on the
 * events' values at the ends of steps from (t_prev, y_prev), so the state
 * at the root is a step's, not the interpolant's.
 */
int cvt_integ_end_at_root(struct cvt_integrator *it, int *found, struct cvt_error *err)
{
	int n = it->n, nr = it->nroots, first = -1;
	double *g_end = it->g, t_root = it->t;
	double *t_found = it->t_found;
	for (int k = 0; k < nr; k++) {
		t_found[k] = INFINITY;
		if (!found[k])
			continue;
		/* at br_a g_k had the side the crossing leaves (or sat at zero) */
		double ga = it->br_ga[k];
		if (sign_of(ga) != -found[k])
			ga = -found[k] * fmax(fabs(ga), 1e-300);
		t_found[k] = locate_dense(it, k, it->br_a[k], ga, it->br_b[k], it->br_gb[k]);
		if (t_found[k] < t_root || first < 0) {
			t_root = t_found[k];
			first = k;
		}
	}
	double tol = 1e-14 * (fabs(t_root) > 1 ? fabs(t_root) : 1);
	if (t_root < it->t) {
		/* secant on G(t) = g_first(t, step to t), kept inside the
		 * bracket its trials have found: t_out on the side the crossing
		 * leaves, t_in on the side it enters */
		double ta = t_root, tb = t_root, Ga = NAN, Gb;
		double t_out = NAN, t_in = NAN, G_out = NAN, G_in = NAN;
		double *y = it->ywork2;
		if (restep_events(it, tb, y, err))
			return -1;
		Gb = it->g2[first];
		bracket(found[first], tb, Gb, &t_in, &G_in, &t_out, &G_out);
		for (int i = 0; i < RESTEP_ITERATIONS && Gb != 0; i++) {
			double slope;
			if (isnan(Ga)) {
				/* the slope of g along the continuous extension */
				double dt = 1e-7 * (it->t - it->t_prev);
				events_dense(it, tb + dt, it->g_ahead);
				events_dense(it, tb - dt, it->g_behind);
				slope = (it->g_ahead[first] - it->g_behind[first]) / (2 * dt);
			} else {
				slope = (Gb - Ga) / (tb - ta);
			}
			if (!(slope != 0) || !isfinite(slope))
				break;
			double tn = tb - Gb / slope;
			if (tn <= it->t_prev)
				tn = 0.5 * (it->t_prev + tb);
			if (tn > it->t)
				tn = it->t;
			/* a secant that leaves the bracket: false position in it */
			if (isfinite(t_in) && isfinite(t_out) && !(tn > fmin(t_in, t_out) && tn < fmax(t_in, t_out)))
				tn = t_out - G_out * (t_in - t_out) / (G_in - G_out);
			double step = fabs(tn - tb);
			ta = tb, Ga = Gb, tb = tn;
			if (restep_events(it, tb, y, err))
				return -1;
			Gb = it->g2[first];
			bracket(found[first], tb, Gb, &t_in, &G_in, &t_out, &G_out);
			if (step <= tol)
				break;
		}
		if (jumped(it, first, found[first], Gb, t_in)) {
			/* the root is the jump's far side, where the owner sees the
			 * crossing it acts on: the bracket halved to tol */
			for (int i = 0; i < JUMP_ITERATIONS && fabs(t_in - tb) > tol; i++) {
				double tm = 0.5 * (tb + t_in);
				if (restep_events(it, tm, y, err))
					return -1;
				*(sign_of(it->g2[first]) == found[first] ? &t_in : &tb) = tm;
			}
			tb = t_in;
			if (restep_events(it, tb, y, err))
				return -1;
		}
		int overshot = 0;
		for (int k = 0; k < nr; k++)
			overshot |= unseen_crossing(it, found, k, it->g2[k]) != 0;
		if (overshot) {
			/* the secant walked past another watched crossing: an event
			 * hovering at zero in rounding (a friction edge held to 1e-10
			 * N) took it to the step's end, past the clutch's lock,
			 * which no segment then saw (those found in the root's
			 * bracket fire with it); the root on the extension comes
			 * first */
			tb = t_found[first];
			if (restep_events(it, tb, y, err))
				return -1;
		}
		t_root = tb;
		memcpy(it->y, y, (size_t)n * sizeof *y);
		memcpy(g_end, it->g2, (size_t)nr * sizeof *g_end);
		it->g_end_ok = 0;
		it->t = t_root;
		it->f_ok = 0;
		it->dense_ok = 0;
		it->refined_ok = 0;
		it->stages_ok = 0;
		it->resync = 1;
	}
	/* the events that fire here: the first, and any other watched one
	 * that has crossed by the root (or was located there) */
	for (int k = 0; k < nr; k++) {
		if (!found[k])
			continue;
		int crossed = k == first || t_found[k] <= t_root + tol ||
			      (g_end[k] != 0 && sign_of(g_end[k]) != it->ref[k]);
		if (!crossed)
			found[k] = 0;
	}
	/* a watched one whose sign at the root is past its reference crossed
	 * by the root too, though no screening point saw it: it fires here
	 * (moving its reference on would lose it) */
	for (int k = 0; k < nr; k++)
		if (!found[k])
			found[k] = unseen_crossing(it, found, k, g_end[k]);
	for (int k = 0; k < nr; k++) {
		if (found[k])
			it->ref[k] = found[k];
		else if (g_end[k] != 0)
			it->ref[k] = sign_of(g_end[k]);
	}
	return CVT_STEP_ROOT;
}
