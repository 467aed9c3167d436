/*
 * Samples and peak trackers: a sample is what a step ending exactly at its
 * time gives (to 1e-7 of the channel's size), sampling never changes the
 * trajectory, and a screened peak tracker finds exactly the peak a sampler
 * on the same grid finds, evaluating few points.
 */
#include "cmocka_all.h"
#include "simtest.h"
#include "cvtbench/core/channels.h"

#include <math.h>

static void configure(struct cvt_params *p, const char *const *sets)
{
	cvt_params_default(p);
	for (; sets && *sets; sets++)
		set_or_fail(p, *sets);
}

/*
 * Samples every 1 ms against runs stopped exactly at their times, every
 * channel to 1e-7 of max(|value|, the channel's scale). A channel's scale
 * is the largest value over the run of the channels in its unit: the road
 * load is judged against the run's torques, not its own size (near
 * standstill its tanh turns a wheel-speed error of 1e-7 rad/s, 1e-7 of the
 * state's floor, into 2e-7 of the road load's own largest value).
 */
static void samples_match_exact_stops(void **state)
{
	(void)state;
	static const char *const cases[][3] = {
		{ NULL }, { "load=irregular", NULL }, { "load=rough", NULL }, { "bf=10", NULL },
	};
	size_t nch;
	const struct cvt_channel_info *ch = cvt_channel_table(&nch);
	for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
		struct cvt_params p;
		configure(&p, cases[c]);
		struct recording r = { 0 };
		record_run(&p, 1e-3, 1, &r);
		double own[64] = { 0 }, scale[64] = { 0 };
		assert_true(nch <= 64);
		for (size_t k = 0; k < r.n; k++)
			for (size_t j = 0; j < nch; j++)
				own[j] = fmax(own[j], fabs(cvt_channel_value(&ch[j], &r.pts[k])));
		for (size_t j = 0; j < nch; j++)
			for (size_t i = 0; i < nch; i++)
				if (!strcmp(ch[i].unit, ch[j].unit))
					scale[j] = fmax(scale[j], own[i]);
		double worst = 0;
		const char *worst_channel = "";
		/* 40 grid times spread over the run, off any step end */
		for (int q = 1; q <= 40; q++) {
			size_t k = (size_t)q * 523 % (r.n - 1);
			const struct cvt_point *a = &r.pts[k];
			struct cvt_sim *sim = sim_or_fail(&p);
			advance_or_fail(sim, a->t);
			struct cvt_point b;
			cvt_sim_point(sim, &b);
			cvt_sim_free(sim);
			for (size_t j = 0; j < nch; j++) {
				double va = cvt_channel_value(&ch[j], a), vb = cvt_channel_value(&ch[j], &b);
				double e = fabs(va - vb) / fmax(fabs(vb), fmax(scale[j], 1e-300));
				if (scale[j] > 0 && e > worst) {
					worst = e;
					worst_channel = ch[j].name;
				}
			}
		}
		print_message("%s: worst sample error %.3g of the channel's size (%s)\n",
			      cases[c][0] ? cases[c][0] : "default", worst, worst_channel);
		if (!(worst <= 1e-7))
			fail_msg("%s: a sample differs from an exact stop by %.3g (%s)",
				 cases[c][0] ? cases[c][0] : "default", worst, worst_channel);
		recording_free(&r);
	}
}

struct end_state {
	struct cvt_point pt;
	long steps;
};

static void run_to_end(const struct cvt_params *p, double every, struct end_state *out)
{
	struct cvt_sim *sim = sim_or_fail(p);
	struct recording r = { 0 };
	if (every > 0)
		assert_int_equal(cvt_sim_add_sampler(sim, every, 0, record_point, &r, NULL), 0);
	advance_or_fail(sim, p->t_end);
	cvt_sim_flush(sim);
	cvt_sim_point(sim, &out->pt);
	out->steps = cvt_sim_steps(sim);
	recording_free(&r);
	cvt_sim_free(sim);
}

/* The trajectory is the same bit for bit whatever is sampled. */
static void sampling_never_changes_the_trajectory(void **state)
{
	(void)state;
	static const char *const cases[][2] = { { NULL }, { "load=irregular", NULL }, { "load=rough", NULL } };
	for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
		struct cvt_params p;
		configure(&p, cases[c]);
		struct end_state none, fine, coarse;
		run_to_end(&p, 0, &none);
		run_to_end(&p, 1e-3, &fine);
		run_to_end(&p, 0.037, &coarse);
		assert_int_equal(fine.steps, none.steps);
		assert_int_equal(coarse.steps, none.steps);
		assert_memory_equal(fine.pt.y, none.pt.y, sizeof none.pt.y);
		assert_memory_equal(coarse.pt.y, none.pt.y, sizeof none.pt.y);
		assert_memory_equal(fine.pt.ledger, none.pt.ledger, sizeof none.pt.ledger);
	}
}

struct peaks {
	double torque, t_torque, twist, t_twist;
};

static void track(void *ctx, const struct cvt_point *pt)
{
	struct peaks *pk = ctx;
	if (pt->T_s > pk->torque) {
		pk->torque = pt->T_s;
		pk->t_torque = pt->t;
	}
	if (pt->y[CVT_Y_TWIST] > pk->twist) {
		pk->twist = pt->y[CVT_Y_TWIST];
		pk->t_twist = pt->t;
	}
}

static double get_torque(const struct cvt_point *pt) { return pt->T_s; }
static double get_twist(const struct cvt_point *pt) { return pt->y[CVT_Y_TWIST]; }

/* Screened trackers find the sampler's peaks bit for bit. */
static void peak_trackers_equal_a_sampler(void **state)
{
	(void)state;
	static const char *const cases[][4] = {
		{ NULL }, { "load=irregular", NULL }, { "load=rough", NULL }, { "bf=10", NULL },
		{ "rate=0.5", "ct=20", NULL }, { "ct=10000", NULL }, { "engine=off", "grade=40", "t_end=30" },
		{ "eta_mode=paper", "kt=50", NULL },
	};
	for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
		struct cvt_params p;
		configure(&p, cases[c]);
		struct cvt_sim *sim = sim_or_fail(&p);
		struct peaks pk = { -INFINITY, NAN, -INFINITY, NAN };
		struct cvt_peak torque, twist;
		assert_int_equal(cvt_sim_add_sampler(sim, 1e-3, CVT_SAMPLE_LIGHT, track, &pk, NULL), 0);
		assert_int_equal(cvt_sim_add_peak(sim, 1e-3, get_torque, &torque, NULL), 0);
		assert_int_equal(cvt_sim_add_peak(sim, 1e-3, get_twist, &twist, NULL), 0);
		if (c == 4) { /* commands mid-run: accelerate, decelerate, accelerate */
			advance_or_fail(sim, 2);
			assert_int_equal(cvt_sim_ratio(sim, CVT_DECELERATE, 0, NULL), 0);
			advance_or_fail(sim, 3.5);
			assert_int_equal(cvt_sim_ratio(sim, CVT_ACCELERATE, 0, NULL), 0);
		}
		advance_or_fail(sim, p.t_end);
		cvt_sim_flush(sim);
		const char *name = cases[c][0] ? cases[c][0] : "default";
		print_message("%s: peaks T_s %.10g at %g s, twist %.10g at %g s; exact %ld + %ld of %ld + %ld\n",
			      name, torque.value, torque.t, twist.value, twist.t, torque.exact, twist.exact,
			      torque.exact + torque.screened, twist.exact + twist.screened);
		assert_memory_equal(&torque.value, &pk.torque, sizeof pk.torque);
		assert_memory_equal(&torque.t, &pk.t_torque, sizeof pk.t_torque);
		assert_memory_equal(&twist.value, &pk.twist, sizeof pk.twist);
		assert_memory_equal(&twist.t, &pk.t_twist, sizeof pk.t_twist);
		if (c == 0) /* the default run's peak comes early: the rest is screened out */
			assert_true(torque.exact < (torque.exact + torque.screened) / 10);
		cvt_sim_free(sim);
	}
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(samples_match_exact_stops),
		cmocka_unit_test(sampling_never_changes_the_trajectory),
		cmocka_unit_test(peak_trackers_equal_a_sampler),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
