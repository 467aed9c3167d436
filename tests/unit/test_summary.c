/*
 * The summary (summary.h): the key table's facts (the study's eleven keys
 * first, flags, units equal to the channels they reduce), values of a run
 * against the channels and against closed forms (a constant-power engine
 * above idle does P t of work), what is computed only when asked, the
 * format, and that a run's values converge with the tolerance.
 */
#include "cmocka_all.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "cvtbench/analysis/summary.h"
#include "cvtbench/core/channels.h"
#include "cvtbench/core/sim.h"
#include "simtest.h"

static const char *const study[] = { "peak_torque", "t_peak_torque", "peak_twist", "t_peak_twist",
				     "final_speed_kmh", "final_primary_rpm", "final_torque", "distance",
				     "energy_residual", "steps", "rhs_evals" };

static void test_table(void **state)
{
	(void)state;
	size_t n;
	const struct cvt_summary_key *k = cvt_summary_keys(&n);
	assert_int_equal(n, 30);
	for (size_t j = 0; j < CVT_SUMMARY_STUDY_KEYS; j++) {
		assert_string_equal(k[j].name, study[j]);
		assert_int_equal(k[j].flags & (CVT_KEY_ANALYSIS | CVT_KEY_MECHANICAL), 0);
	}
	for (size_t j = CVT_SUMMARY_STUDY_KEYS; j < n; j++) {
		/* the analysis keys, then the mechanical CVT's nine */
		int mechanical = j >= n - 9;
		assert_int_equal(!!(k[j].flags & CVT_KEY_MECHANICAL), mechanical);
		assert_int_equal(!!(k[j].flags & CVT_KEY_ANALYSIS), !mechanical);
		int history = !strcmp(k[j].name, "settle_time") || !strcmp(k[j].name, "osc_freq_hz");
		assert_int_equal(!!(k[j].flags & CVT_KEY_HISTORY), history);
	}
	for (size_t j = 0; j < n; j++) {
		assert_ptr_equal(cvt_summary_find(k[j].name), &k[j]);
		if (!k[j].channel)
			continue;
		int ch = cvt_channel_find(k[j].channel);
		assert_true(ch >= 0);
		/* a key in its channel's unit: one unit conversion, the channel's */
		assert_string_equal(k[j].unit, cvt_channel_table(NULL)[ch].unit);
	}
	assert_null(cvt_summary_find("peak"));
}

static double channel_at(const struct cvt_point *pt, const char *name)
{
	return cvt_channel_value(&cvt_channel_table(NULL)[cvt_channel_find(name)], pt);
}

/* A run of t_end seconds with the keys given (NULL: all). */
static void run(struct cvt_summary *s, double t_end, const char *key, struct cvt_point *end)
{
	struct cvt_params p;
	cvt_params_default(&p);
	p.t_end = t_end;
	struct cvt_sim *sim;
	struct cvt_error err;
	assert_int_equal(cvt_sim_create(&sim, &p, &err), 0);
	cvt_summary_init(s);
	if (key) {
		const struct cvt_summary_key *k = cvt_summary_find(key);
		cvt_summary_select(s, &k, 1);
	}
	assert_int_equal(cvt_summary_attach(s, sim, &err), 0);
	assert_int_equal(cvt_sim_advance(sim, t_end, 1, &err), 0);
	cvt_sim_flush(sim);
	cvt_sim_point(sim, end);
	cvt_summary_finish(s, sim);
	cvt_sim_free(sim);
}

static void test_values(void **state)
{
	(void)state;
	struct cvt_summary s;
	struct cvt_point end;
	run(&s, 3, NULL, &end);
	/* final values are the channels at the end */
	assert_true(s.final_speed_kmh == channel_at(&end, "v_kmh"));
	assert_true(s.final_primary_rpm == channel_at(&end, "n_p_rpm"));
	assert_true(s.final_torque == channel_at(&end, "torque"));
	assert_true(s.distance == channel_at(&end, "dist"));
	assert_close(s.final_primary_rpm, end.y[CVT_Y_WF] * 60 / (2 * 3.14159265358979323846), 1e-9);
	/* peaks on the 1 ms grid: a grid time, and no smaller than the end */
	assert_close(s.t_peak_torque * 1000, floor(s.t_peak_torque * 1000 + 0.5), 1e-6);
	assert_true(s.peak_torque >= s.final_torque);
	assert_true(s.peak_twist >= s.min_twist);
	assert_int_equal(s.samples, 3001);
	/* the power engine stays above idle: its work is P t exactly */
	assert_close(s.energy_engine, 2200.0 * 3, 1e-6 * 2200 * 3);
	assert_true(s.loss_cvt > 0 && s.loss_damper > 0);
	assert_true(s.energy_residual < 1e-6);
	assert_true(s.osc_freq_hz > 1 && s.osc_freq_hz < 2); /* the drive line's ~1.5 Hz mode */
}

static void test_only_when_asked(void **state)
{
	(void)state;
	struct cvt_summary all, study_only, torque_only, no_hist;
	struct cvt_point end;
	run(&all, 2, NULL, &end);
	run(&study_only, 2, "peak_twist", &end);
	run(&torque_only, 2, "t_peak_torque", &end);
	run(&no_hist, 2, "loss_cvt", &end);
	/* the study's keys do not depend on what else is computed */
	assert_true(study_only.peak_twist == all.peak_twist);
	assert_true(torque_only.t_peak_torque == all.t_peak_torque);
	assert_true(study_only.energy_residual == all.energy_residual);
	/* a peak tracker runs only for the keys that read it */
	assert_true(isnan(study_only.t_peak_torque) && study_only.peak_torque == -INFINITY);
	assert_true(isnan(torque_only.t_peak_twist));
	assert_true(isnan(study_only.min_twist) && isnan(study_only.loss_cvt));
	assert_true(isnan(study_only.settle_time) && isnan(study_only.osc_freq_hz));
	/* analysis keys without the histories */
	assert_true(no_hist.loss_cvt == all.loss_cvt);
	assert_true(no_hist.min_twist == all.min_twist);
	assert_true(isnan(no_hist.settle_time) && isnan(no_hist.osc_freq_hz));
	assert_false(isnan(all.settle_time));
}

static void test_format(void **state)
{
	(void)state;
	struct cvt_summary s;
	cvt_summary_init(&s);
	s.peak_torque = 161.0205998;
	s.steps = 1418;
	s.final_torque = -0.0;
	const struct cvt_summary_key *k[3] = { cvt_summary_find("peak_torque"), cvt_summary_find("steps"),
					       cvt_summary_find("final_torque") };
	char buf[256];
	size_t n = cvt_summary_format_keys(&s, k, 3, 0, buf, sizeof buf);
	assert_string_equal(buf, "peak_torque=161.0205998\nsteps=1418\nfinal_torque=-0\n");
	assert_int_equal(n, strlen(buf));
	/* --units: the unit after the value, none for a count ("-") */
	char with[256];
	cvt_summary_format_keys(&s, k, 3, 1, with, sizeof with);
	assert_string_equal(with, "peak_torque=161.0205998 N*m\nsteps=1418\nfinal_torque=-0 N*m\n");
	/* a short buffer: the length it needs, like snprintf */
	char small[8];
	assert_int_equal(cvt_summary_format_keys(&s, k, 3, 0, small, sizeof small), n);
	char all[4096];
	size_t nall = cvt_summary_format(&s, all, sizeof all);
	assert_int_equal(nall, strlen(all));
	assert_non_null(strstr(all, "rhs_evals=0\nmin_twist="));
}

/* Every value but the counts and the residual moves by less than 1e-6
 * relative from rtol 1e-8 to 1e-10, and the finer run takes more steps. */
static void summary_of(const char *const *sets, struct cvt_summary *s)
{
	struct cvt_params p;
	cvt_params_default(&p);
	for (; *sets; sets++)
		set_or_fail(&p, *sets);
	struct cvt_sim *sim = sim_or_fail(&p);
	cvt_summary_init(s);
	assert_int_equal(cvt_summary_attach(s, sim, NULL), 0);
	advance_or_fail(sim, p.t_end);
	cvt_sim_flush(sim);
	cvt_summary_finish(s, sim);
	cvt_sim_free(sim);
}

static void converges_with_tolerance(void **state)
{
	(void)state;
	const char *coarse[] = { "rtol=1e-8", NULL }, *fine[] = { "rtol=1e-10", NULL };
	struct cvt_summary a, b;
	summary_of(coarse, &a);
	summary_of(fine, &b);
	size_t n;
	const struct cvt_summary_key *keys = cvt_summary_keys(&n);
	for (size_t k = 0; k < n; k++) {
		if (keys[k].is_count || !strcmp(keys[k].name, "energy_residual") ||
		    ((keys[k].flags & CVT_KEY_MECHANICAL) && !a.mechanical))
			continue;
		double va = keys[k].get(&a), vb = keys[k].get(&b);
		if (!(fabs(va - vb) <= 1e-6 * fabs(vb)))
			fail_msg("%s: %.12g at rtol 1e-8, %.12g at 1e-10", keys[k].name, va, vb);
	}
	assert_true(b.steps > a.steps);
}

/* every step end the gates see, with the clutch's state there */
struct clutch_ends {
	int n, last;
	double t_first[3]; /* the first end in each state */
	double t_before[3]; /* and the end before it */
};

static int record_clutch(void *ctx, const struct cvt_point *end)
{
	struct clutch_ends *e = ctx;
	static const struct cvt_channel_info *state_row;
	if (!state_row)
		state_row = &cvt_channel_table(NULL)[cvt_channel_find("clutch_state")];
	int st = (int)cvt_channel_value(state_row, end);
	if (st >= 0 && st <= 2 && isnan(e->t_first[st])) {
		e->t_first[st] = end->t;
		e->t_before[st] = e->n ? e->t_before[0] : NAN;
	}
	e->t_before[0] = end->t; /* (the last end so far, reused as scratch before the first) */
	e->n++;
	return 0;
}

static void ignore_sample(void *ctx, const struct cvt_point *pt)
{
	(void)ctx;
	(void)pt;
}

/* The clutch's engagement and lock are read at the restart of their
 * events' segments (doc/MODEL.md, the summary keys): the gates see a
 * restart's state in its new modes as an end at the root, so the first
 * locked end lies at the same instant as the end before it (the root in
 * the modes before), and t_lockup is that instant. Before, the first locked
 * end was the segment's first step's, 1e-6 s after the lock. */
static void clutch_keys_at_their_events(void **state)
{
	(void)state;
	struct cvt_params p;
	scooter_125(&p);
	set_or_fail(&p, "t_end=3");
	struct cvt_sim *sim = sim_or_fail(&p);
	struct cvt_summary s;
	cvt_summary_init(&s);
	struct cvt_error err;
	assert_int_equal(cvt_summary_attach(&s, sim, &err), 0);
	struct clutch_ends e = { 0, 0, { NAN, NAN, NAN }, { NAN, NAN, NAN } };
	assert_int_equal(cvt_sim_add_sampler(sim, 1, CVT_SAMPLE_MOTION, ignore_sample, &e, &err), 0);
	assert_int_equal(cvt_sim_gate_sampler(sim, record_clutch, &err), 0);
	advance_or_fail(sim, p.t_end);
	cvt_sim_flush(sim);
	cvt_summary_finish(&s, sim);
	print_message("lock: first locked end %.12g s, the end before %.12g s; t_lockup %.12g s\n", e.t_first[2],
		      e.t_before[2], s.t_lockup);
	assert_false(isnan(e.t_first[2]));
	assert_true(e.t_first[2] == e.t_before[2]);
	assert_true(s.t_lockup == e.t_first[2]);
	/* the engagement too: its first end at the root of its event */
	print_message("engagement: first end %.12g s, before %.12g s\n", e.t_first[1], e.t_before[1]);
	assert_false(isnan(e.t_first[1]));
	assert_true(e.t_first[1] == e.t_before[1]);
	cvt_sim_free(sim);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_table),
		cmocka_unit_test(test_values),
		cmocka_unit_test(test_only_when_asked),
		cmocka_unit_test(test_format),
		cmocka_unit_test(converges_with_tolerance),
		cmocka_unit_test(clutch_keys_at_their_events),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
