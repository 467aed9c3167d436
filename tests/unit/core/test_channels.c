/*
 * The channel table and cvt_channels_for (channels.h): the study's
 * channels in doc/MODEL.md "Outputs" order for every run, each part of the
 * mechanical CVT adding exactly its own, in table order; a short buffer
 * gets the first ones; and at a run's initial point every channel the run
 * has is finite and equal to its formula (n_s = i n_p, v = 3.6 rw w_v,
 * power_e = T_e w_f).
 */
#include "cmocka_all.h"
#include "simtest.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "cvtbench/core/channels.h"
#include "cvtbench/core/model.h"

#define PI 3.14159265358979323846

static const char *const study[] = {
	"t", "ratio", "ratio_rate", "delta_deg", "rp", "rs", "rp_dot", "rs_dot", "vax_p", "vax_s",
	"n_p_rpm", "n_s_rpm", "v_kmh", "dist", "twist", "twist_rate", "torque", "torque_p",
	"torque_e", "torque_load", "power_e", "power_wheel", NULL
};
static const char *const variator[] = { "F_p", "F_p_target", "F_s", "x_p", "x_s", "r_roller", "belt_use", NULL };
static const char *const clutch[] = { "T_clutch", "T_clutch_cap", "n_bell_rpm", "clutch_state", NULL };

static int in_list(const char *name, const char *const *list)
{
	for (; *list; list++)
		if (!strcmp(*list, name))
			return 1;
	return 0;
}

static size_t count(const char *const *list)
{
	size_t n = 0;
	while (list[n])
		n++;
	return n;
}

/* The channels of p: the study's first, in order, then exactly the extra
 * ones the parts give, in the table's order. */
static void expect_channels(const struct cvt_params *p, int curve, int var, int clu, int belt_check)
{
	const struct cvt_channel_info *out[64];
	size_t n = cvt_channels_for(p, out, 64);
	size_t want = count(study) + (size_t)curve + (var ? count(variator) : 0) + (clu ? count(clutch) : 0) +
		      (size_t)belt_check;
	assert_int_equal(n, want);
	for (size_t k = 0; study[k]; k++)
		assert_string_equal(out[k]->name, study[k]);
	size_t ntable;
	const struct cvt_channel_info *table = cvt_channel_table(&ntable);
	for (size_t k = count(study); k < n; k++) {
		const char *name = out[k]->name;
		int expected = (curve && !strcmp(name, "throttle")) || (var && in_list(name, variator)) ||
			       (clu && in_list(name, clutch)) || (belt_check && !strcmp(name, "m_roller_eq"));
		if (!expected)
			fail_msg("channel %s in a run without its part", name);
		/* table order, and the table's own row */
		assert_true(out[k] > out[k - 1]);
		assert_ptr_equal(&table[cvt_channel_find(name)], out[k]);
	}
}

static void each_part_adds_its_channels(void **state)
{
	(void)state;
	struct cvt_params p;
	cvt_params_default(&p);
	expect_channels(&p, 0, 0, 0, 0);
	set_or_fail(&p, "clutch=on");
	expect_channels(&p, 0, 0, 1, 0);
	cvt_params_default(&p);
	set_or_fail(&p, "ratio_law=forces");
	expect_channels(&p, 0, 1, 0, 0);
	cvt_params_default(&p);
	set_or_fail(&p, "belt_check=on");
	expect_channels(&p, 0, 1, 0, 1); /* the schedule's roller mass too */
	set_or_fail(&p, "ratio_law=forces");
	expect_channels(&p, 0, 1, 0, 0); /* the forces law has no scheduled ratio */
	cvt_params_default(&p);
	p.engine = CVT_ENGINE_CURVE;
	expect_channels(&p, 1, 0, 0, 0);
	set_or_fail(&p, "clutch=on");
	set_or_fail(&p, "ratio_law=forces");
	expect_channels(&p, 1, 1, 1, 0);
	/* the table is every channel once, and find agrees with it */
	size_t n;
	const struct cvt_channel_info *table = cvt_channel_table(&n);
	const char *const *names = cvt_channel_names();
	for (size_t k = 0; k < n; k++) {
		assert_int_equal(cvt_channel_find(table[k].name), (int)k);
		assert_string_equal(names[k], table[k].name);
	}
	assert_null(names[n]);
	assert_int_equal(cvt_channel_find("torque "), -1);
	assert_int_equal(cvt_channel_find(""), -1);
}

static void a_short_buffer_gets_the_first(void **state)
{
	(void)state;
	struct cvt_params p;
	cvt_params_default(&p);
	set_or_fail(&p, "clutch=on");
	const struct cvt_channel_info *all[64], *few[5];
	size_t n = cvt_channels_for(&p, all, 64);
	assert_int_equal(cvt_channels_for(&p, few, 5), 5);
	assert_memory_equal(few, all, sizeof few);
	assert_int_equal(cvt_channels_for(&p, few, 0), 0);
	assert_true(n > 5);
}

/* At the study's initial point every channel is finite and is its formula;
 * the units are the table's (CSV in SI or the unit named). */
static void values_at_the_start(void **state)
{
	(void)state;
	struct cvt_params p;
	cvt_params_default(&p);
	set_or_fail(&p, "clutch=on");
	struct cvt_model m;
	struct cvt_error err;
	assert_int_equal(cvt_model_init_with(&m, &p, NULL, 0, &err), 0);
	double y[CVT_MAX_STATES];
	cvt_model_initial_state(&m, y);
	struct cvt_point pt;
	cvt_model_point(&m, 0, y, 1, 1, &pt);
	const struct cvt_channel_info *ch[64];
	size_t n = cvt_channels_for(&p, ch, 64);
	for (size_t k = 0; k < n; k++)
		if (!isfinite(cvt_channel_value(ch[k], &pt)))
			fail_msg("%s = %g at the start", ch[k]->name, cvt_channel_value(ch[k], &pt));
	const struct cvt_channel_info *table = cvt_channel_table(NULL);
#define V(name) cvt_channel_value(&table[cvt_channel_find(name)], &pt)
	double to_rpm = 60 / (2 * PI);
	assert_true(fabs(V("n_p_rpm") - 2000) <= 1e-12 * 2000);
	assert_true(V("n_s_rpm") == pt.ratio * pt.y[CVT_Y_WF] * to_rpm);
	assert_true(fabs(V("v_kmh") - 3.6 * 0.175 * pt.y[CVT_Y_WV]) <= 1e-15 * V("v_kmh"));
	assert_true(V("power_e") == pt.T_e * pt.y[CVT_Y_WF]);
	assert_true(fabs(V("power_e") - 2200) <= 1e-12 * 2200); /* constant power above idle */
	assert_true(V("power_wheel") == pt.T_s * pt.y[CVT_Y_WV]);
	assert_true(V("torque") == pt.T_s && V("torque_load") == pt.T_ex);
	assert_true(fabs(V("delta_deg") - 17.64) < 0.005);
	assert_true(fabs(V("rp") - 9.26e-3) < 5e-6 && fabs(V("rs") - 92.6e-3) < 5e-5);
	/* a rolling start with the secondary at 200 rpm, below the shoes'
	 * first torque: the clutch cannot carry, so it starts open (doc/MODEL.md
	 * "Clutch unlock"), the bell turning with the secondary */
	assert_true(V("T_clutch_cap") == 0);
	assert_true(V("clutch_state") == 0);
	assert_true(fabs(V("n_bell_rpm") - V("n_s_rpm")) <= 1e-12 * V("n_s_rpm"));
#undef V
	/* display scales: mm for radii, kW for power */
	const struct cvt_channel_info *rp = &table[cvt_channel_find("rp")];
	assert_string_equal(rp->unit, "m");
	assert_string_equal(rp->display_unit, "mm");
	assert_true(rp->display_scale == 1e3 && rp->needs_geometry);
}

/* cvt_channel_check: refused exactly where the row does not apply, with
 * the channel, its meaning and the part it belongs to (issue 24 item 14). */
static void a_channel_the_run_lacks_is_refused(void **state)
{
	(void)state;
	struct cvt_params p_study, p_clutch;
	cvt_params_default(&p_study);
	cvt_params_default(&p_clutch);
	set_or_fail(&p_clutch, "clutch=on");
	size_t n;
	const struct cvt_channel_info *table = cvt_channel_table(&n);
	int refused = 0;
	for (size_t k = 0; k < n; k++) {
		const struct cvt_params *ps[2] = { &p_study, &p_clutch };
		for (int j = 0; j < 2; j++) {
			struct cvt_error err = { .msg = "" };
			int applies = !table[k].applies || table[k].applies(ps[j]);
			int rc = cvt_channel_check((int)k, ps[j], &err);
			if (rc != (applies ? 0 : -1))
				fail_msg("%s: check %d where it %s", table[k].name, rc, applies ? "applies" : "does not");
			if (!applies) {
				refused++;
				char want[96];
				snprintf(want, sizeof want, "channel '%s' (%s)", table[k].name, table[k].help);
				if (!strstr(err.msg, want))
					fail_msg("%s: '%s' does not name it", table[k].name, err.msg);
			}
		}
	}
	assert_true(refused >= 4); /* the clutch's four, at least, on the p_study case */
	struct cvt_error err;
	assert_int_equal(cvt_channel_check(cvt_channel_find("T_clutch"), &p_study, &err), -1);
	assert_non_null(strstr(err.msg, "belongs to the clutch, and this run has no clutch"));
	assert_int_equal(cvt_channel_check(cvt_channel_find("T_clutch"), &p_clutch, &err), 0);
	assert_int_equal(cvt_channel_check(-1, &p_study, &err), -1);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(each_part_adds_its_channels),
		cmocka_unit_test(a_short_buffer_gets_the_first),
		cmocka_unit_test(values_at_the_start),
		cmocka_unit_test(a_channel_the_run_lacks_is_refused),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
