/* The integrator against exact solutions: oscillator, decay, a stiff decay,
 * event times, stops, the continuous extension and failures in words. */
#include "cmocka_all.h"
#include "cvtbench/core/integrator.h"

#include <string.h>

#define PI 3.14159265358979323846
#define OMEGA 10.0 /* rad/s */

static const enum cvt_method both[] = { CVT_METHOD_ERK8, CVT_METHOD_BDF };
static const double floors2[2] = { 1e-3, 1e-2 };

/* y0'' = -OMEGA^2 y0: y0 = cos(OMEGA t), y1 = -OMEGA sin(OMEGA t) */
static int oscillator(double t, const double *y, double *dy, void *user)
{
	(void)t;
	(void)user;
	dy[0] = y[1];
	dy[1] = -OMEGA * OMEGA * y[0];
	return 0;
}

static int decay(double t, const double *y, double *dy, void *user)
{
	(void)t;
	(void)user;
	dy[0] = -y[0];
	return 0;
}

#define STIFF_RATE 1e5
static int stiff(double t, const double *y, double *dy, void *user)
{
	(void)user;
	dy[0] = -STIFF_RATE * (y[0] - cos(t));
	return 0;
}

static double stiff_exact(double t)
{
	double l = STIFF_RATE, l2 = l * l;
	return (l2 * cos(t) + l * sin(t)) / (l2 + 1) + exp(-l * t) / (l2 + 1);
}

static struct cvt_integrator *make(int n, cvt_rhs_fn rhs, void *user)
{
	struct cvt_integrator *it;
	struct cvt_error err;
	if (cvt_integrator_create(&it, n, 0, rhs, user, &err))
		fail_msg("%s", err.msg);
	return it;
}

static void start_oscillator(struct cvt_integrator *it, enum cvt_method m, double rtol, int nroots,
			     cvt_roots_fn roots, const int *dir)
{
	const double y0[2] = { 1, 0 };
	struct cvt_error err;
	if (cvt_integrator_start(it, m, 0, y0, rtol, floors2, nroots, roots, dir, &err))
		fail_msg("%s", err.msg);
}

static int step(struct cvt_integrator *it, double tstop, int *found)
{
	struct cvt_error err;
	int r = cvt_integrator_step(it, tstop, found, &err);
	if (r < 0)
		fail_msg("%s", err.msg);
	return r;
}

/* The largest error of the oscillator at the steps' ends and inside the
 * steps (at 7 points each) up to t_end, relative to the amplitude. */
static void oscillator_errors(enum cvt_method m, double rtol, double t_end, double *at_ends, double *inside)
{
	struct cvt_integrator *it = make(2, oscillator, NULL);
	start_oscillator(it, m, rtol, 0, NULL, NULL);
	*at_ends = *inside = 0;
	while (cvt_integrator_time(it) < t_end) {
		step(it, t_end, NULL);
		double t = cvt_integrator_time(it), t0 = cvt_integrator_step_start(it);
		const double *y = cvt_integrator_state(it);
		*at_ends = fmax(*at_ends, fabs(y[0] - cos(OMEGA * t)));
		*at_ends = fmax(*at_ends, fabs(y[1] + OMEGA * sin(OMEGA * t)) / OMEGA);
		for (int k = 1; k < 8; k++) {
			double ts = t0 + (t - t0) * k / 8, ys[2];
			cvt_integrator_state_at(it, ts, ys, 2);
			*inside = fmax(*inside, fabs(ys[0] - cos(OMEGA * ts)));
			*inside = fmax(*inside, fabs(ys[1] + OMEGA * sin(OMEGA * ts)) / OMEGA);
		}
	}
	assert_true(cvt_integrator_time(it) == t_end);
	cvt_integrator_free(it);
}

static void oscillator_matches_exact_solution(void **state)
{
	(void)state;
	for (size_t k = 0; k < 2; k++) {
		double ends, inside;
		oscillator_errors(both[k], 1e-8, 3, &ends, &inside);
		/* 5 periods; BDF's global error grows faster (order <= 5) */
		double tol = both[k] == CVT_METHOD_ERK8 ? 1e-7 : 1e-5;
		assert_true(ends < tol);
		assert_true(inside < tol);
	}
}

static void error_falls_as_tolerance_tightens(void **state)
{
	(void)state;
	for (size_t k = 0; k < 2; k++) {
		double loose, tight, in_loose, in_tight;
		oscillator_errors(both[k], 1e-5, 3, &loose, &in_loose);
		oscillator_errors(both[k], 1e-9, 3, &tight, &in_tight);
		assert_true(tight < loose / 30);
		assert_true(in_tight < in_loose / 30);
	}
}

static void decay_matches_exact_solution(void **state)
{
	(void)state;
	const double y0 = 1, fl = 1e-6;
	for (size_t k = 0; k < 2; k++) {
		struct cvt_integrator *it = make(1, decay, NULL);
		struct cvt_error err;
		assert_int_equal(cvt_integrator_start(it, both[k], 0, &y0, 1e-8, &fl, 0, NULL, NULL, &err), 0);
		while (cvt_integrator_time(it) < 5) {
			step(it, 5, NULL);
			double t = cvt_integrator_time(it), t0 = cvt_integrator_step_start(it), y;
			assert_close(cvt_integrator_state(it)[0], exp(-t), 2e-7 * exp(-t) + 1e-12);
			assert_close(cvt_integrator_start_state(it)[0], exp(-t0), 2e-7 * exp(-t0) + 1e-12);
			/* the derivatives are f at the ends of the step */
			assert_close(cvt_integrator_derivative(it)[0], -cvt_integrator_state(it)[0], 1e-15);
			assert_close(cvt_integrator_start_derivative(it)[0], -cvt_integrator_start_state(it)[0], 1e-15);
			double tm = 0.5 * (t0 + t);
			cvt_integrator_state_at(it, tm, &y, 1);
			assert_close(y, exp(-tm), 2e-7 * exp(-tm) + 1e-12);
		}
		assert_close(cvt_integrator_state(it)[0], exp(-5), 3e-7 * exp(-5));
		assert_true(cvt_integrator_steps(it) > 0);
		assert_true(cvt_integrator_rhs_evals(it) > cvt_integrator_steps(it));
		cvt_integrator_free(it);
	}
}

/*
 * The contract of state_at: the value inside a step is what a step ending
 * exactly there gives, to ~1e-7 relative to max(|value|, floor). A run
 * stopped at ts takes the same steps as one that is not until the step
 * that contains ts.
 */
static void state_at_agrees_with_a_step_ending_there(void **state)
{
	(void)state;
	for (size_t k = 0; k < 2; k++) {
		for (double ts = 0.37; ts < 3; ts += 0.61) {
			struct cvt_integrator *free_run = make(2, oscillator, NULL), *stopped = make(2, oscillator, NULL);
			start_oscillator(free_run, both[k], 1e-8, 0, NULL, NULL);
			start_oscillator(stopped, both[k], 1e-8, 0, NULL, NULL);
			while (cvt_integrator_time(free_run) < ts)
				step(free_run, INFINITY, NULL);
			int r = CVT_STEP_OK;
			while (r != CVT_STEP_TSTOP)
				r = step(stopped, ts, NULL);
			assert_true(cvt_integrator_time(stopped) == ts);
			double y[2];
			cvt_integrator_state_at(free_run, ts, y, 2);
			const double *want = cvt_integrator_state(stopped);
			for (int c = 0; c < 2; c++) {
				double scale = fmax(fabs(want[c]), floors2[c]);
				assert_close(y[c], want[c], 1e-7 * scale);
			}
			cvt_integrator_free(free_run);
			cvt_integrator_free(stopped);
		}
	}
}

/* state_exact is the step a stopped run takes (when that run's last step
 * starts where the free run's does: a stop can also spare a rejected
 * attempt and start the last step earlier); state_fast is close to it. */
static void exact_and_fast_readings(void **state)
{
	(void)state;
	int compared = 0;
	for (double ts = 0.123; ts < 3; ts += 0.217) {
		struct cvt_integrator *free_run = make(2, oscillator, NULL), *stopped = make(2, oscillator, NULL);
		start_oscillator(free_run, CVT_METHOD_ERK8, 1e-8, 0, NULL, NULL);
		start_oscillator(stopped, CVT_METHOD_ERK8, 1e-8, 0, NULL, NULL);
		while (cvt_integrator_time(free_run) < ts)
			step(free_run, INFINITY, NULL);
		while (step(stopped, ts, NULL) != CVT_STEP_TSTOP)
			;
		double exact[2], fast[2];
		cvt_integrator_state_exact(free_run, ts, exact, 2);
		cvt_integrator_state_fast(free_run, ts, fast, 2);
		const double *want = cvt_integrator_state(stopped);
		for (int c = 0; c < 2; c++) {
			double scale = fmax(fabs(want[c]), floors2[c]);
			if (cvt_integrator_step_start(stopped) == cvt_integrator_step_start(free_run)) {
				assert_close(exact[c], want[c], 1e-13 * scale);
				compared++;
			}
			assert_close(fast[c], exact[c], 1e-6 * scale);
			/* both near the exact solution */
			double truth = c == 0 ? cos(OMEGA * ts) : -OMEGA * sin(OMEGA * ts);
			assert_close(exact[c], truth, 1e-7 * fmax(fabs(truth), OMEGA * c + 1 - c));
		}
		cvt_integrator_free(free_run);
		cvt_integrator_free(stopped);
	}
	assert_true(compared >= 10);
}

static void reading_never_changes_the_trajectory(void **state)
{
	(void)state;
	for (size_t k = 0; k < 2; k++) {
		struct cvt_integrator *a = make(2, oscillator, NULL), *b = make(2, oscillator, NULL);
		start_oscillator(a, both[k], 1e-8, 0, NULL, NULL);
		start_oscillator(b, both[k], 1e-8, 0, NULL, NULL);
		for (int i = 0; i < 200; i++) {
			step(a, 2, NULL);
			step(b, 2, NULL);
			double y[2], t0 = cvt_integrator_step_start(b), t = cvt_integrator_time(b);
			for (int j = 1; j < 4; j++)
				cvt_integrator_state_at(b, t0 + (t - t0) * j / 4, y, 2);
			cvt_integrator_state_fast(b, 0.5 * (t0 + t), y, 2);
			cvt_integrator_state_exact(b, 0.5 * (t0 + t), y, 2);
			(void)cvt_integrator_derivative(b);
			assert_true(cvt_integrator_time(a) == cvt_integrator_time(b));
			assert_memory_equal(cvt_integrator_state(a), cvt_integrator_state(b), 2 * sizeof(double));
			if (cvt_integrator_time(a) == 2)
				break;
		}
		cvt_integrator_free(a);
		cvt_integrator_free(b);
	}
}

static void tstop_is_landed_exactly(void **state)
{
	(void)state;
	const double stops[] = { 1.0 / 3, 0.7, 2.2 };
	for (size_t k = 0; k < 2; k++) {
		struct cvt_integrator *it = make(2, oscillator, NULL);
		start_oscillator(it, both[k], 1e-8, 0, NULL, NULL);
		for (size_t s = 0; s < 3; s++) {
			int r;
			do {
				r = step(it, stops[s], NULL);
				assert_true(cvt_integrator_time(it) <= stops[s]);
			} while (r != CVT_STEP_TSTOP);
			assert_true(cvt_integrator_time(it) == stops[s]);
			assert_close(cvt_integrator_state(it)[0], cos(OMEGA * stops[s]), 1e-5);
		}
		cvt_integrator_free(it);
	}
}

/* A stop a segment asked for and did not reach is gone after a restart:
 * CVODE's ReInit and ERKStep's Reset keep the stop the solver held, and a
 * later step without a stop came back at that old stop as if asked for it,
 * at t = inf (the moped with k_shift 8 and the throttle opened at 12 s
 * ran on as one step's extension to 9.8 million rpm). */
static void an_old_stop_does_not_outlive_a_restart(void **state)
{
	(void)state;
	for (size_t k = 0; k < 2; k++) {
		struct cvt_integrator *it = make(2, oscillator, NULL);
		start_oscillator(it, both[k], 1e-8, 0, NULL, NULL);
		step(it, 2.0, NULL); /* a stop far ahead, not reached */
		assert_true(cvt_integrator_time(it) < 2.0);
		start_oscillator(it, both[k], 1e-8, 0, NULL, NULL);
		int steps = 0;
		while (cvt_integrator_time(it) < 3.0 && steps++ < 100000) {
			int r = step(it, INFINITY, NULL);
			assert_true(isfinite(cvt_integrator_time(it)));
			assert_int_not_equal(r, CVT_STEP_TSTOP);
		}
		assert_close(cvt_integrator_state(it)[0], cos(OMEGA * cvt_integrator_time(it)), 1e-5);
		cvt_integrator_free(it);
	}
}

/* The oscillator and two integrals of it that f never reads: q0 = int y0^2
 * = t/2 + sin(2 OMEGA t) / (4 OMEGA), q1 = int y0 y1 = (cos^2(OMEGA t) - 1) / 2. */
static int oscillator_quadratures(double t, const double *y, double *dy, void *user)
{
	oscillator(t, y, dy, user);
	dy[2] = y[0] * y[0];
	dy[3] = y[0] * y[1];
	return 0;
}

static int half_crossing(double t, const double *y, double *g, void *user)
{
	(void)t;
	(void)user;
	g[0] = y[0] - 0.5;
	return 0;
}

/* Quadratures ride along with each step (ERK8: outside ERKStep) through
 * stops, event roots and readings inside steps, and agree with the same
 * components integrated as states. */
static void quadratures_match_their_integrals(void **state)
{
	(void)state;
	const double floors4[4] = { 1e-3, 1e-2, 1, 1 };
	const double stops[] = { 0.37, 1.1, 2.0 };
	for (size_t k = 0; k < 2; k++) {
		for (int nquad = 0; nquad <= 2; nquad += 2) {
			struct cvt_integrator *it;
			struct cvt_error err;
			if (cvt_integrator_create(&it, 4, nquad, oscillator_quadratures, NULL, &err))
				fail_msg("%s", err.msg);
			const double y0[4] = { 1, 0, 0, 0 };
			const int dir[1] = { 0 };
			if (cvt_integrator_start(it, both[k], 0, y0, 1e-9, floors4, 1, half_crossing, dir, &err))
				fail_msg("%s", err.msg);
			int roots = 0, found[1];
			double worst = 0, worst_inside = 0;
			for (size_t s = 0; s < 3; s++) {
				int r;
				do {
					r = step(it, stops[s], found);
					roots += r == CVT_STEP_ROOT;
					double t = cvt_integrator_time(it), t0 = cvt_integrator_step_start(it);
					const double *y = cvt_integrator_state(it);
					double c = cos(OMEGA * t);
					worst = fmax(worst, fabs(y[2] - (t / 2 + sin(2 * OMEGA * t) / (4 * OMEGA))));
					worst = fmax(worst, fabs(y[3] - (c * c - 1) / 2));
					double tm = 0.5 * (t0 + t), ym[4];
					cvt_integrator_state_at(it, tm, ym, 4);
					worst_inside = fmax(worst_inside,
							    fabs(ym[2] - (tm / 2 + sin(2 * OMEGA * tm) / (4 * OMEGA))));
					/* the solved components there too */
					worst_inside = fmax(worst_inside, fabs(ym[0] - cos(OMEGA * tm)));
					/* f at the step's start, which the readings build on, is f
					 * there, after a restart too (ERKStep overwrites its own
					 * copy of it at the step's end) */
					double f0[4];
					oscillator_quadratures(t0, cvt_integrator_start_state(it), f0, NULL);
					const double *fs = cvt_integrator_start_derivative(it);
					for (int m = 0; m < 4; m++)
						assert_true(fs[m] == f0[m]);
				} while (r != CVT_STEP_TSTOP);
				assert_true(cvt_integrator_time(it) == stops[s]);
			}
			/* cos(OMEGA t) = 0.5 seven times by t = 2 */
			assert_int_equal(roots, 7);
			double tol = both[k] == CVT_METHOD_ERK8 ? 1e-8 : 1e-5;
			assert_true(worst < tol);
			assert_true(worst_inside < tol);
			cvt_integrator_free(it);
		}
	}
}

static void quadratures_leave_a_state_to_solve(void **state)
{
	(void)state;
	struct cvt_integrator *it = NULL;
	struct cvt_error err;
	assert_int_equal(cvt_integrator_create(&it, 2, 2, oscillator, NULL, &err), -1);
	assert_null(it);
	assert_non_null(strstr(err.msg, "2 quadratures of 2 components"));
	assert_int_equal(cvt_integrator_create(&it, 2, -1, oscillator, NULL, &err), -1);
}

/* g0 = y0 - 0.5 (cos crosses 0.5), g1 = y1 (the velocity: zero at t0). */
static int events(double t, const double *y, double *g, void *user)
{
	(void)t;
	(void)user;
	g[0] = y[0] - 0.5;
	g[1] = y[1];
	return 0;
}

/* Crossings of cos(OMEGA t) = 0.5: falling at (acos 0.5 + 2 pi m) / OMEGA,
 * rising at (2 pi (m + 1) - acos 0.5) / OMEGA. Velocity zero at pi m / OMEGA
 * (falling through zero at even m... rising at odd m). */
static void events_at_exact_times_with_directions(void **state)
{
	(void)state;
	const int dirs[3][2] = { { 0, 0 }, { 1, 0 }, { -1, 1 } };
	for (size_t k = 0; k < 2; k++) {
		for (int d = 0; d < 3; d++) {
			struct cvt_integrator *it = make(2, oscillator, NULL);
			start_oscillator(it, both[k], 1e-9, 2, events, dirs[d]);
			int found[2], n_half = 0, n_zero = 0;
			double t_end = 2.0;
			while (cvt_integrator_time(it) < t_end) {
				if (step(it, t_end, found) != CVT_STEP_ROOT)
					continue;
				double t = cvt_integrator_time(it);
				assert_true(found[0] || found[1]);
				assert_true(t > 0);
				if (found[0]) {
					/* which crossing, by the direction reported */
					double a = acos(0.5), m, want;
					if (found[0] < 0) {
						m = round((OMEGA * t - a) / (2 * PI));
						want = (a + 2 * PI * m) / OMEGA;
					} else {
						m = round((OMEGA * t + a) / (2 * PI));
						want = (2 * PI * m - a) / OMEGA;
					}
					double tol = both[k] == CVT_METHOD_ERK8 ? 1e-9 : 1e-6;
					assert_close(t, want, tol);
					/* the event's own value at the root */
					assert_close(cvt_integrator_state(it)[0], 0.5, 1e-8);
					if (dirs[d][0])
						assert_int_equal(found[0], dirs[d][0]);
					n_half++;
				}
				if (found[1]) {
					double m = round(OMEGA * t / PI);
					assert_true(m >= 1); /* never the zero at t0 */
					assert_close(t, PI * m / OMEGA, both[k] == CVT_METHOD_ERK8 ? 1e-9 : 1e-6);
					/* y1 = -OMEGA sin: rising through zero at odd m */
					assert_int_equal(found[1], ((long)m % 2) ? 1 : -1);
					if (dirs[d][1])
						assert_int_equal(found[1], dirs[d][1]);
					n_zero++;
				}
			}
			/* 2 s = 3.18 periods: 7 crossings of 0.5 (half of them in one
			 * direction), 6 zeros of the velocity after t0 (3 rising) */
			assert_int_equal(n_half, dirs[d][0] ? (dirs[d][0] > 0 ? 3 : 4) : 7);
			assert_int_equal(n_zero, dirs[d][1] ? 3 : 6);
			cvt_integrator_free(it);
		}
	}
}

static int near_the_peaks(double t, const double *y, double *g, void *user)
{
	(void)t;
	(void)user;
	g[0] = y[0] - 0.999;
	return 0;
}

/* cos(OMEGA t) stays above 0.999 for 2 acos(0.999) / OMEGA = 9 ms around
 * each peak, less than a step: both crossings are found all the same. */
static void crossings_inside_one_step_are_found(void **state)
{
	(void)state;
	const int dir = 0;
	for (size_t k = 0; k < 2; k++) {
		struct cvt_integrator *it = make(2, oscillator, NULL);
		start_oscillator(it, both[k], 1e-8, 1, near_the_peaks, &dir);
		int found, n = 0;
		double longest = 0;
		while (cvt_integrator_time(it) < 2) {
			int r = step(it, 2, &found);
			longest = fmax(longest, cvt_integrator_time(it) - cvt_integrator_step_start(it));
			if (r != CVT_STEP_ROOT)
				continue;
			double t = cvt_integrator_time(it), a = acos(0.999);
			double m = round(OMEGA * t / (2 * PI));
			double want = (2 * PI * m + (found < 0 ? a : -a)) / OMEGA;
			assert_close(t, want, both[k] == CVT_METHOD_ERK8 ? 1e-9 : 1e-6);
			n++;
		}
		/* the first falling one near t0, then a pair around each peak */
		assert_int_equal(n, 7);
		if (both[k] == CVT_METHOD_ERK8)
			assert_true(longest > 2 * acos(0.999) / OMEGA);
		cvt_integrator_free(it);
	}
}

static int grazing_the_peaks(double t, const double *y, double *g, void *user)
{
	(void)t;
	g[0] = y[0] - (1 - *(const double *)user);
	return 0;
}

/* Events that graze: cos(OMEGA t) above 1 - depth for a window far
 * narrower than the screening points' spacing (depth 1e-6: 0.28 ms of
 * 43 ms steps). The prescreen's cubic through the ends turns at the
 * peak, and the screening looks there too (integrator_events.c:
 * screen_times): both crossings of each peak are found. Before, the four
 * equally spaced points saw a window only where one fell inside it. */
static void grazes_between_the_screening_points_are_found(void **state)
{
	(void)state;
	const int dir = 0;
	const double depths[] = { 1e-4, 1e-5, 1e-6 };
	for (size_t d = 0; d < sizeof depths / sizeof depths[0]; d++) {
		double depth = depths[d];
		struct cvt_integrator *it = make(2, oscillator, &depth); /* the events' user too */
		start_oscillator(it, CVT_METHOD_ERK8, 1e-8, 1, grazing_the_peaks, &dir);
		int found, n = 0;
		double a = acos(1 - depth), longest = 0;
		while (cvt_integrator_time(it) < 2) {
			int r = step(it, 2, &found);
			longest = fmax(longest, cvt_integrator_time(it) - cvt_integrator_step_start(it));
			if (r != CVT_STEP_ROOT)
				continue;
			double t = cvt_integrator_time(it), m = round(OMEGA * t / (2 * PI));
			double want = (2 * PI * m + (found < 0 ? a : -a)) / OMEGA;
			/* near the peak dt = dy / (OMEGA sin a): the tolerance's 1e-8
			 * in y is ~1e-6 s at depth 1e-6 */
			assert_close(t, want, 1e-8 / (OMEGA * sin(a)) + 1e-9);
			n++;
		}
		print_message("depth %g: window %.3g ms, longest step %.3g ms, %d crossings\n", depth,
			      2e3 * a / OMEGA, 1e3 * longest, n);
		assert_int_equal(n, 7); /* the first falling one near t0, a pair around each peak */
		assert_true(longest > 5 * 2 * a / OMEGA);
		cvt_integrator_free(it);
	}
}

/* An event that jumps through zero as y falls through 1/2 (a solve inside
 * it switching branch): -0.1 before, +0.1 after, no root between. */
static int jump_at_half(double t, const double *y, double *g, void *user)
{
	(void)t;
	(void)user;
	g[0] = y[0] > 0.5 ? -0.1 - (y[0] - 0.5) : 0.1 + (0.5 - y[0]);
	return 0;
}

/* The root of an event that jumps is its far side (integrator_events.c:
 * jumped): the step ends where the event has crossed, so its owner acts on
 * the value the crossing gave, and a restart there does not find the same
 * crossing again at once. On the side before, each restart met it again
 * (the moped held on its low stop with c_q 2.43: 1000 restarts at one
 * instant). */
static void an_event_that_jumps_ends_past_its_jump(void **state)
{
	(void)state;
	const int dir = 1;
	const double rtols[] = { 1e-6, 1e-8, 1e-10 };
	for (size_t k = 0; k < sizeof rtols / sizeof rtols[0]; k++) {
		struct cvt_integrator *it = make(1, decay, NULL);
		const double y0[1] = { 1 }, floors[1] = { 1e-3 };
		struct cvt_error err;
		if (cvt_integrator_start(it, CVT_METHOD_ERK8, 0, y0, rtols[k], floors, 1, jump_at_half, &dir, &err))
			fail_msg("%s", err.msg);
		int found, roots = 0;
		while (cvt_integrator_time(it) < 1) {
			if (step(it, 1, &found) != CVT_STEP_ROOT)
				continue;
			double t = cvt_integrator_time(it), y[1] = { cvt_integrator_state(it)[0] }, g;
			assert_int_equal(found, 1);
			assert_close(t, log(2), 1e2 * rtols[k]);
			jump_at_half(t, y, &g, NULL);
			assert_true(g > 0); /* the side the crossing entered */
			roots++;
			/* a restart there, as the model's at an event */
			if (cvt_integrator_start(it, CVT_METHOD_ERK8, t, y, rtols[k], floors, 1, jump_at_half, &dir, &err))
				fail_msg("%s", err.msg);
		}
		assert_int_equal(roots, 1);
		cvt_integrator_free(it);
	}
}

static int far_from_zero(double t, const double *y, double *g, void *user)
{
	(void)t;
	(void)user;
	g[0] = y[0] - 1.5; /* the amplitude is 1 */
	return 0;
}

/* An event that cannot turn back inside a step costs no evaluations of f
 * there (the prescreen, integrator_events.c: needs_screening), but in the
 * segment's first step, which has no history yet: its start's f and the
 * three stages of the continuous extension; and f where the last step
 * lands on the stop (the events' slope there). The steps are the same as
 * without the event. */
static void events_far_from_zero_cost_no_evaluations(void **state)
{
	(void)state;
	const int dir = 0;
	long evals[2], steps[2];
	for (int with = 0; with < 2; with++) {
		struct cvt_integrator *it = make(2, oscillator, NULL);
		start_oscillator(it, CVT_METHOD_ERK8, 1e-8, with, with ? far_from_zero : NULL, with ? &dir : NULL);
		int found;
		while (cvt_integrator_time(it) < 2)
			assert_int_not_equal(step(it, 2, &found), CVT_STEP_ROOT);
		evals[with] = cvt_integrator_rhs_evals(it);
		steps[with] = cvt_integrator_steps(it);
		cvt_integrator_free(it);
	}
	assert_int_equal(steps[1], steps[0]);
	assert_true(steps[0] > 20);
	assert_true(evals[1] - evals[0] <= 5);
}

static void stiff_decay_with_bdf_in_few_steps(void **state)
{
	(void)state;
	const double y0 = 1, fl = 1e-6;
	struct cvt_integrator *it = make(1, stiff, NULL);
	struct cvt_error err;
	assert_int_equal(cvt_integrator_start(it, CVT_METHOD_BDF, 0, &y0, 1e-8, &fl, 0, NULL, NULL, &err), 0);
	while (cvt_integrator_time(it) < 2)
		step(it, 2, NULL);
	assert_close(cvt_integrator_state(it)[0], stiff_exact(2), 1e-7);
	/* an explicit method would need ~1e5 steps for stability alone */
	assert_true(cvt_integrator_steps(it) < 1000);
	cvt_integrator_free(it);
}

static int fails_after_half_a_second(double t, const double *y, double *dy, void *user)
{
	(void)user;
	if (t > 0.5)
		return -1;
	dy[0] = -y[0];
	return 0;
}

static void failure_is_reported_in_words(void **state)
{
	(void)state;
	const double y0 = 1, fl = 1e-6;
	for (size_t k = 0; k < 2; k++) {
		struct cvt_integrator *it = make(1, fails_after_half_a_second, NULL);
		struct cvt_error err;
		assert_int_equal(cvt_integrator_start(it, both[k], 0, &y0, 1e-8, &fl, 0, NULL, NULL, &err), 0);
		int r = 0;
		while (r >= 0 && cvt_integrator_time(it) < 5)
			r = cvt_integrator_step(it, 5, NULL, &err);
		assert_int_equal(r, -1);
		assert_non_null(strstr(err.msg, "model's equations"));
		assert_non_null(strstr(err.msg, "t = 0.5"));
		assert_null(strstr(err.msg, "ARK_"));
		assert_null(strstr(err.msg, "CV_"));
		/* stays at the last good step */
		assert_true(cvt_integrator_time(it) <= 0.5 + 1e-9);
		assert_close(cvt_integrator_state(it)[0], exp(-cvt_integrator_time(it)), 1e-7);
		cvt_integrator_free(it);
	}
}

static int recoverable_failure_after_half_a_second(double t, const double *y, double *dy, void *user)
{
	(void)user;
	if (t > 0.5)
		return 1;
	dy[0] = -y[0];
	return 0;
}

/* A right-hand side that keeps failing "recoverably" ends in an error, not
 * in steps that no longer move t. */
static void repeated_recoverable_failure_stops(void **state)
{
	(void)state;
	const double y0 = 1, fl = 1e-6;
	for (size_t k = 0; k < 2; k++) {
		struct cvt_integrator *it = make(1, recoverable_failure_after_half_a_second, NULL);
		struct cvt_error err;
		assert_int_equal(cvt_integrator_start(it, both[k], 0, &y0, 1e-8, &fl, 0, NULL, NULL, &err), 0);
		int r = 0;
		for (long i = 0; r >= 0 && i < 100000; i++)
			r = cvt_integrator_step(it, 5, NULL, &err);
		assert_int_equal(r, -1);
		assert_non_null(strstr(err.msg, "t = 0."));
		assert_null(strstr(err.msg, "ARK_"));
		assert_null(strstr(err.msg, "CV_"));
		cvt_integrator_free(it);
	}
}

/* A new segment from the same state repeats the same steps. */
static void restart_repeats_the_step_sequence(void **state)
{
	(void)state;
	for (size_t k = 0; k < 2; k++) {
		struct cvt_integrator *it = make(2, oscillator, NULL);
		double t1[20], t2[20];
		for (int pass = 0; pass < 2; pass++) {
			start_oscillator(it, both[k], 1e-8, 0, NULL, NULL);
			for (int i = 0; i < 20; i++) {
				step(it, INFINITY, NULL);
				(pass ? t2 : t1)[i] = cvt_integrator_time(it);
			}
		}
		assert_memory_equal(t1, t2, sizeof t1);
		cvt_integrator_free(it);
	}
}

/* cvt_cubic_max against a dense scan: interior maxima, maxima at either
 * end, and a prefix [0, u1] that cuts a maximum off. */
static void cubic_max_on_prefixes(void **state)
{
	(void)state;
	static const double cases[][4] = {
		{ 0, 3, -3, 0 },       /* 3x - 3x^2: max 3/4 at 1/2 */
		{ 1, -1, 0, 0 },       /* falling: max at 0 */
		{ 0, 0, 0, 1 },        /* x^3: max at the end */
		{ 0.2, 1, -4, 2.5 },   /* a max and a min inside */
	};
	for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
		const double *c = cases[k];
		for (double u1 = 0.1; u1 <= 1.0 + 1e-12; u1 += 0.15) {
			double best = -INFINITY;
			for (int j = 0; j <= 100000; j++) {
				double x = u1 * j / 100000.0;
				best = fmax(best, ((c[3] * x + c[2]) * x + c[1]) * x + c[0]);
			}
			double got = cvt_cubic_max(c, u1);
			assert_true(got >= best - 1e-15);
			assert_close(got, best, 1e-9);
		}
	}
	assert_close(cvt_cubic_max(cases[0], 1), 0.75, 1e-15);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(cubic_max_on_prefixes),
		cmocka_unit_test(oscillator_matches_exact_solution),
		cmocka_unit_test(error_falls_as_tolerance_tightens),
		cmocka_unit_test(decay_matches_exact_solution),
		cmocka_unit_test(state_at_agrees_with_a_step_ending_there),
		cmocka_unit_test(exact_and_fast_readings),
		cmocka_unit_test(reading_never_changes_the_trajectory),
		cmocka_unit_test(tstop_is_landed_exactly),
		cmocka_unit_test(an_old_stop_does_not_outlive_a_restart),
		cmocka_unit_test(quadratures_match_their_integrals),
		cmocka_unit_test(quadratures_leave_a_state_to_solve),
		cmocka_unit_test(events_at_exact_times_with_directions),
		cmocka_unit_test(crossings_inside_one_step_are_found),
		cmocka_unit_test(grazes_between_the_screening_points_are_found),
		cmocka_unit_test(an_event_that_jumps_ends_past_its_jump),
		cmocka_unit_test(events_far_from_zero_cost_no_evaluations),
		cmocka_unit_test(stiff_decay_with_bdf_in_few_steps),
		cmocka_unit_test(failure_is_reported_in_words),
		cmocka_unit_test(repeated_recoverable_failure_stops),
		cmocka_unit_test(restart_repeats_the_step_sequence),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
