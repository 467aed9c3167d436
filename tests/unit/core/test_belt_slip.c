/*
 * The belt slipping on the primary, clutch = primary (doc/MODEL.md "Belt
 * slip and primary engagement"): the capacity's transformation through the
 * ratio and the efficiency, the slip's start at the located crossing of the
 * carried torque and the capacity, the first torque at the analytic clamp
 * speed, and the ledger with slip.
 */
#include "cmocka_all.h"
#include "simtest.h"
#include "cvtbench/core/clutch.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#define PI 3.14159265358979323846
#define RPM (2 * PI / 60)

/* The 125 cc scooter (simtest.h's scooter_125: scenarios/vehicles/
 * scooter-125.scn's values), its primary made the clutch: a spring of 150 N
 * and 20 N/mm that the rollers meet 3 mm before the belt; the shoes' values
 * stay and are not read. */
static void primary_scooter(struct cvt_params *p, const char *start)
{
	static const char *const sets[] = {
		"clutch=primary", "F_p0=150", "k_p=20", "belt_gap=3", "J_secondary=0.01", "t_end=3",
	};
	scooter_125(p);
	for (size_t k = 0; k < sizeof sets / sizeof sets[0]; k++)
		set_or_fail(p, sets[k]);
	set_or_fail(p, start);
	struct cvt_error err;
	if (cvt_params_validate(p, &err))
		fail_msg("primary scooter: %s", err.msg);
}

/* |T_p| <= T_cap,1 with T_p = e i T_2: the capacity on T_2 is T_cap,1/(e i) */
static void capacity_through_ratio_and_efficiency(void **state)
{
	(void)state;
	double T1 = 12, i = 0.4, eta = 0.88;
	assert_close(cvt_belt_slip_capacity(T1, i, eta, 0, 1) * (1 / eta) * i, T1, 1e-12);
	assert_close(cvt_belt_slip_capacity(T1, i, eta, 0, -1) * eta * i, T1, 1e-12);
	/* the paper's mode: e = 1/eta both ways */
	assert_close(cvt_belt_slip_capacity(T1, i, eta, 1, -1), cvt_belt_slip_capacity(T1, i, eta, 1, 1), 0);
	/* the shared stick/slip logic: the shoe clutch's wrappers are it */
	assert_int_equal(cvt_coupling_mode_after(5, 3, 10, 10, 4.9, 1e-6), CVT_CLUTCH_LOCKED);
	assert_int_equal(cvt_coupling_mode_after(5, 3, 10, 10, 5.1, 1e-6), CVT_CLUTCH_SLIP_FWD);
	assert_int_equal(cvt_coupling_mode_after(5, 3, 10, 10, -3.1, 1e-6), CVT_CLUTCH_SLIP_BACK);
	assert_close(cvt_coupling_unlock_margin(5, 3, -2.5), 0.5, 1e-15);
}

/* every step's end: the mode changes only at an event's restart, and the
 * gate sees the event's end before the restart (with the mode left
 * behind): the end before the first one gripping -> slipping is the slip
 * event, the end before the first one carrying torque the clamp's */
struct ends {
	double t_slip, t_first, t_prev;
	int last;
};

static int watch_end(void *ctx, const struct cvt_point *end)
{
	struct ends *e = ctx;
	/* the belt's state, its output (its row found once: every step) */
	static const struct cvt_channel_info *belt;
	if (!belt)
		belt = &cvt_channel_table(NULL)[cvt_channel_find("belt_slip")];
	double state = cvt_channel_value(belt, end);
	assert_false(isnan(state));
	if (e->last == 2 && state == 1 && isnan(e->t_slip))
		e->t_slip = e->t_prev;
	if (e->last == 0 && state >= 1 && isnan(e->t_first))
		e->t_first = e->t_prev;
	e->last = (int)state;
	e->t_prev = end->t;
	return 0;
}

static void no_sample(void *ctx, const struct cvt_point *pt)
{
	(void)ctx;
	(void)pt;
}

static struct ends run_watching(const struct cvt_params *p, double t_end, double *residual)
{
	struct ends e = { NAN, NAN, NAN, -1 };
	struct cvt_sim *sim = sim_or_fail(p);
	struct cvt_error err;
	assert_int_equal(cvt_sim_add_sampler(sim, 1, CVT_SAMPLE_MOTION, no_sample, &e, &err), 0);
	assert_int_equal(cvt_sim_gate_sampler(sim, watch_end, &err), 0);
	advance_or_fail(sim, t_end);
	if (residual)
		*residual = cvt_sim_energy_residual(sim);
	cvt_sim_free(sim);
	return e;
}

/*
 * A rolling start at 5000 rpm grips; the spring winds up and the torque the
 * belt must carry reaches its capacity at about 0.065 s. The located event
 * against the crossing of the gripping trajectory's margin T_belt_cap -
 * T_belt (the belt's capacity on T_2 less T_2),
 * read from the dense output just before it and extrapolated to zero.
 */
static void slip_starts_where_the_torque_reaches_the_capacity(void **state)
{
	(void)state;
	struct cvt_params p;
	primary_scooter(&p, "start=rolling");
	set_or_fail(&p, "n0=5000");
	set_or_fail(&p, "rtol=1e-11");
	struct ends e = run_watching(&p, 0.2, NULL);
	assert_false(isnan(e.t_slip));
	assert_true(e.t_slip > 0.03 && e.t_slip < 0.1);
	assert_slip_at_margin_zero(&p, e.t_slip);
}

/* The standstill launch: the belt first carries torque at the analytic
 * clamp speed sqrt((F_p0 + k_p gap)/(N_r m_r r_r0 cot phi_0)); the ledger
 * closes with the slip. */
static void first_torque_at_the_spring_force_at_contact(void **state)
{
	(void)state;
	struct cvt_params p;
	primary_scooter(&p, "start=standstill");
	double residual;
	struct cvt_sim *sim = sim_or_fail(&p);
	double engage = cvt_model_engage_speed(cvt_sim_model(sim)) / p.ratio_min;
	cvt_sim_free(sim);
	double F = 150 + 20e3 * 3e-3, a = 6 * 0.010 * 0.030 / tan(35 * PI / 180);
	assert_close(engage, sqrt(F / a), 1e-9 * sqrt(F / a));
	struct ends e = run_watching(&p, 3, &residual);
	assert_false(isnan(e.t_first));
	/* the engine speed at the first torque: the summary's engage_rpm */
	struct recording r = { 0 };
	double at[1] = { e.t_first };
	sim = sim_or_fail(&p);
	assert_int_equal(cvt_sim_add_times(sim, at, 1, 0, record_point, &r, NULL), 0);
	advance_or_fail(sim, e.t_first + 0.01);
	cvt_sim_flush(sim);
	cvt_sim_free(sim);
	assert_int_equal(r.n, 1);
	double wf = r.pts[0].y[CVT_Y_WF];
	printf("# first torque at %.9g rpm, analytic %.9g rpm (F_p %.3g N); energy residual %.3g\n",
	       wf / RPM, sqrt(F / a) / RPM, point_channel(&r.pts[0], "F_p"), residual);
	assert_true(fabs(wf - sqrt(F / a)) <= 1e-6 * sqrt(F / a));
	assert_true(residual <= 1e-8);
	recording_free(&r);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(capacity_through_ratio_and_efficiency),
		cmocka_unit_test(slip_starts_where_the_torque_reaches_the_capacity),
		cmocka_unit_test(first_torque_at_the_spring_force_at_contact),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
