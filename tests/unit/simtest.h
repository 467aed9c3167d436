/* Helpers for tests that run the simulator: record samples into arrays.
 * Inline, so a test that uses a few of them is not warned about the rest. */
#ifndef CVT_TEST_SIMTEST_H
#define CVT_TEST_SIMTEST_H
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "cvtbench/core/sim.h"
#include "cvtbench/core/params.h"
#include "cvtbench/core/channels.h"

/* A shipped channel's value at a point (its row by name: a component's
 * outputs are read as the front ends read them) */
static inline double point_channel(const struct cvt_point *pt, const char *name)
{
	int k = cvt_channel_find(name);
	assert_true(k >= 0);
	return cvt_channel_value(&cvt_channel_table(NULL)[k], pt);
}

/* A parameter's SI value as stored (no unit round trip), and storing one:
 * the components' own parameters have no field of struct cvt_params */
static inline double param_si(const struct cvt_params *p, const char *name)
{
	const struct cvt_param_info *pi = cvt_param_find(name);
	assert_non_null(pi);
	double v;
	memcpy(&v, (const char *)p + pi->offset, sizeof v);
	return v;
}

static inline void param_si_set(struct cvt_params *p, const char *name, double v)
{
	const struct cvt_param_info *pi = cvt_param_find(name);
	assert_non_null(pi);
	memcpy((char *)p + pi->offset, &v, sizeof v);
}

struct recording {
	struct cvt_point *pts;
	size_t n, cap;
};

static inline void record_point(void *ctx, const struct cvt_point *pt)
{
	struct recording *r = ctx;
	if (r->n == r->cap) {
		r->cap = r->cap ? 2 * r->cap : 1024;
		r->pts = realloc(r->pts, r->cap * sizeof *r->pts);
		assert_non_null(r->pts);
	}
	r->pts[r->n++] = *pt;
}

static inline void recording_free(struct recording *r)
{
	free(r->pts);
	memset(r, 0, sizeof *r);
}

static inline struct cvt_sim *sim_or_fail(const struct cvt_params *p)
{
	struct cvt_sim *sim = NULL;
	struct cvt_error err;
	if (cvt_sim_create(&sim, p, &err))
		fail_msg("cvt_sim_create: %s", err.msg);
	return sim;
}

static inline void advance_or_fail(struct cvt_sim *sim, double t)
{
	struct cvt_error err;
	if (cvt_sim_advance(sim, t, 1, &err))
		fail_msg("cvt_sim_advance(%g): %s", t, err.msg);
}

/* Runs p to t_end recording every `every` s (with geometry if asked). */
static inline void record_run(const struct cvt_params *p, double every, int geometry, struct recording *r)
{
	struct cvt_sim *sim = sim_or_fail(p);
	assert_int_equal(cvt_sim_add_sampler(sim, every, geometry, record_point, r, NULL), 0);
	advance_or_fail(sim, p->t_end);
	cvt_sim_flush(sim);
	cvt_sim_free(sim);
}

/* The points at 4, 3, 2, 1 us before t_event of a run of p (its times in
 * times[]): an event's margin read just before it. */
static inline void record_before(const struct cvt_params *p, double t_event, double times[4],
				 struct recording *r)
{
	for (int k = 0; k < 4; k++)
		times[k] = t_event - (4 - k) * 1e-6;
	struct cvt_sim *sim = sim_or_fail(p);
	assert_int_equal(cvt_sim_add_times(sim, times, 4, 0, record_point, r, NULL), 0);
	advance_or_fail(sim, t_event + 1e-3);
	cvt_sim_flush(sim);
	cvt_sim_free(sim);
	assert_int_equal(r->n, 4);
}

/* The zero of the cubic through (t[k], g[k]), k = 0..3, near t[3]:
 * Newton on the Lagrange form from the last point (an event's margin read
 * just before it, extrapolated to its root). */
static inline double cubic_zero(const double times[4], const double g[4])
{
	double t = times[3];
	for (int it = 0; it < 20; it++) {
		double v = 0, d = 0;
		for (int a = 0; a < 4; a++) {
			double la = 1, dla = 0;
			for (int b = 0; b < 4; b++) {
				if (b == a)
					continue;
				double prod = 1;
				for (int c = 0; c < 4; c++)
					if (c != a && c != b)
						prod *= (t - times[c]) / (times[a] - times[c]);
				dla += prod / (times[a] - times[b]);
				la *= (t - times[b]) / (times[a] - times[b]);
			}
			v += g[a] * la;
			d += g[a] * dla;
		}
		t -= v / d;
	}
	return t;
}

/* The belt's slip event at t_slip against its margin: the capacity in the
 * carried torque's direction less the torque (T_belt_cap - T_belt), read
 * at 1, 2, 3, 4 us before the event while the belt grips, extrapolated by
 * the cubic through them to its zero, which lies within 1e-9 s of it. */
static inline void assert_slip_at_margin_zero(const struct cvt_params *p, double t_slip)
{
	double times[4];
	struct recording r = { 0 };
	record_before(p, t_slip, times, &r);
	double g[4];
	for (int k = 0; k < 4; k++) {
		assert_true(point_channel(&r.pts[k], "belt_slip") == 2);
		g[k] = point_channel(&r.pts[k], "T_belt_cap") - point_channel(&r.pts[k], "T_belt");
		assert_true(g[k] > 0);
	}
	double t = cubic_zero(times, g);
	printf("# slip event at %.12f s, the margin's zero at %.12f s (%.2e s apart)\n", t_slip, t,
	       fabs(t - t_slip));
	assert_true(fabs(t - t_slip) <= 1e-9);
	recording_free(&r);
}

static inline void set_or_fail(struct cvt_params *p, const char *assignment)
{
	struct cvt_error err;
	if (cvt_param_assign(p, assignment, &err))
		fail_msg("%s: %s", assignment, err.msg);
}

/* A 125 cc scooter as scenarios/vehicles/scooter-125.scn sets it (the
 * shell test checks the file itself against issue 11's targets), validated. */
static inline void scooter_125(struct cvt_params *p)
{
	static const char *const sets[] = {
		"Jf=0.005", "Jv=10", "kt=3000", "ct=30", "eta=0.88", "bf=0.0005",
		"n_idle=1700", "k_gov=5", "throttle=1", "mass=185", "rw=0.23", "cd=0.8",
		"area=0.65", "final_drive=9.5", "a=0.2", "L=0.6313257", "alpha=14",
		"ratio_law=forces", "ratio_min=0.3846154", "ratio_max=1.3", "ratio0=0.3846154",
		"m_roller=10", "ramp_travel=10.74", "F_s0=750", "k_s=15", "theta_cam=35",
		"k_shift=0.01", "clutch=on", "m_shoe=90", "F_shoe=80.5", "mu_clutch=0.4",
		"R_drum=62.5", "J_bell=0.004", "self_energise=1.3", "start=standstill", "t_end=30",
	};
	static const double rpm[] = { 1500, 2500, 3500, 4500, 5500, 6500, 7500, 8500, 9500 };
	static const double nm[] = { 6.0, 7.2, 8.2, 9.0, 9.6, 10.0, 9.8, 9.0, 7.6 };
	cvt_params_default(p);
	for (size_t k = 0; k < sizeof sets / sizeof sets[0]; k++)
		set_or_fail(p, sets[k]);
	struct cvt_error err;
	if (cvt_params_set_curve(p, rpm, nm, 9, &err))
		fail_msg("curve: %s", err.msg);
	set_or_fail(p, "engine=curve");
	if (cvt_params_validate(p, &err))
		fail_msg("scooter: %s", err.msg);
}
#endif
