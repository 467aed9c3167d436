/*
 * The mechanical CVT in the model (doc/MODEL.md "The mechanical CVT"): the channels
 * against the formulas evaluated here from the sampled state and the
 * parameters, the quasi-static shift law, its scalings, the clutch's
 * engagement and stick/slip events, the idle at standstill and the energy
 * ledger in every mode and load case.
 */
#include "cmocka_all.h"
#include "simtest.h"
#include "cvtbench/core/channels.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#define PI 3.14159265358979323846
#define RPM (2 * PI / 60)

/* A 125 cc scooter as scenarios/vehicles/scooter-125.scn sets it (the
 * shell test checks the file itself against issue 11's targets). */
/* A parameter in SI by name (the clutch's are its own, not fields). */
static double si(const struct cvt_params *p, const char *name)
{
	const struct cvt_param_info *pi = cvt_param_find(name);
	assert_non_null(pi);
	double v;
	memcpy(&v, (const char *)p + pi->offset, sizeof v); /* as stored: no unit round trip */
	return v;
}

static void scooter(struct cvt_params *p)
{
	scooter_125(p);
}

static double channel(const struct cvt_point *pt, const char *name)
{
	int k = cvt_channel_find(name);
	assert_true(k >= 0);
	return cvt_channel_value(&cvt_channel_table(NULL)[k], pt);
}

static double rel(double a, double b)
{
	return fabs(a - b) / fmax(fabs(b), 1e-300);
}

/* ---- the channels against doc/MODEL.md's formulas, evaluated here ---- */

/* r_r(x) of doc/MODEL.md "The variator's forces law" on the ramp (0 <= x <= x_max). */
static double ramp_radius(const struct cvt_params *p, double x)
{
	double k = (p->phi_1 - p->phi_0) / p->ramp_travel;
	return p->r_roller0 + log(sin(p->phi_0 + k * x) / sin(p->phi_0)) / k;
}

static void channels_match_formulas(void **state)
{
	(void)state;
	struct cvt_params p;
	scooter(&p);
	set_or_fail(&p, "t_end=12");
	struct recording r = { 0 };
	record_run(&p, 0.25, 1, &r);
	struct cvt_geometry lo;
	assert_int_equal(cvt_geometry_solve(p.a, p.L, p.ratio_min, &lo, NULL), 0);
	double worst = 0;
	int locked = 0, slipping = 0;
	for (size_t n = 1; n < r.n; n++) {
		const struct cvt_point *pt = &r.pts[n];
		double i = pt->ratio, wf = pt->y[CVT_Y_WF], ta = tan(p.alpha);
		struct cvt_geometry g;
		assert_int_equal(cvt_geometry_solve(p.a, p.L, i, &g, NULL), 0);
		double x_p = 2 * ta * (g.rp - lo.rp), x_s = 2 * ta * (lo.rs - g.rs);
		double k = (p.phi_1 - p.phi_0) / p.ramp_travel;
		double phi = p.phi_0 + k * fmin(x_p, p.ramp_travel);
		double r_r = ramp_radius(&p, fmin(x_p, p.ramp_travel));
		double F_p = p.n_rollers * p.m_roller * wf * wf * r_r / tan(phi) - (p.F_p0 + p.k_p * x_p);
		double T_2 = channel(pt, "T_clutch");
		double F_s = p.F_s0 + p.k_s * x_s + p.kappa * fmax(T_2, 0) / (p.r_cam * tan(p.theta_cam));
		double T_cap2 = 2 * p.mu_belt * F_s * g.rs / cos(p.alpha);
		double Q = (PI - 2 * g.delta) / (PI + 2 * g.delta) * (1 + p.c_q * fabs(T_2) / T_cap2);
		/* the rollers clamp a moving sheave; a held one (i' = 0) or one
		 * they no longer push (F_p <= 0) is clamped by the belt's
		 * reaction F_p* (doc/MODEL.md "Belt use") */
		double F_1 = channel(pt, "ratio_rate") != 0 && F_p > 0 ? F_p : Q * F_s;
		double T_cap1 = 2 * p.mu_belt * F_1 * g.rp / cos(p.alpha);
		double use = fmax(fabs(pt->T_p) / T_cap1, fabs(T_2) / T_cap2);
		double w_2 = i * wf;
		double F_n = fmax(0, si(&p, "m_shoe") * si(&p, "r_shoe") * w_2 * w_2 - si(&p, "F_shoe"));
		int st = (int)channel(pt, "clutch_state");
		double dir = st == 2 ? (T_2 >= 0 ? 1 : -1) : 1;
		double s = dir > 0 ? si(&p, "self_energise") : 1 / (2 - 1 / si(&p, "self_energise"));
		double T_cc = si(&p, "n_shoes") * si(&p, "mu_clutch") * si(&p, "R_drum") * F_n * s;
		double checks[][2] = {
			{ channel(pt, "x_p"), x_p * 1e3 }, { channel(pt, "x_s"), x_s * 1e3 },
			{ channel(pt, "r_roller"), r_r * 1e3 }, { channel(pt, "F_p"), F_p },
			{ channel(pt, "F_s"), F_s }, { channel(pt, "F_p_target"), Q * F_s },
			{ channel(pt, "belt_use"), use }, { channel(pt, "T_clutch_cap"), T_cc },
		};
		for (size_t c = 0; c < sizeof checks / sizeof checks[0]; c++)
			if (fabs(checks[c][1]) > 1e-9)
				worst = fmax(worst, rel(checks[c][0], checks[c][1]));
		if (st == 1) {
			slipping++;
			/* slipping: the clutch carries its capacity */
			assert_true(rel(T_2, T_cc) < 1e-12);
		}
		if (st == 2) {
			locked++;
			assert_true(rel(channel(pt, "n_bell_rpm"), w_2 / RPM) < 1e-12);
			assert_true(fabs(T_2) <= T_cc);
		}
		assert_true(rel(channel(pt, "throttle"), p.throttle) == 0);
	}
	print_message("channels: worst relative difference %.3g (%d slipping, %d locked samples)\n",
		      worst, slipping, locked);
	assert_true(slipping > 0 && locked > 0);
	assert_true(worst < 1e-9);
	recording_free(&r);
}

/* m_roller_eq: the mass that makes F_p = F_p* at the sampled state, in
 * the schedule law with belt_check and in the forces law (where F_p* carries
 * the torque cam's share of T_2 at that instant). */
static void check_roller_mass_equivalent(struct cvt_params p)
{
	struct recording r = { 0 };
	record_run(&p, 0.5, 0, &r);
	for (size_t n = 1; n < r.n; n++) {
		const struct cvt_point *pt = &r.pts[n];
		double m_eq = channel(pt, "m_roller_eq") * 1e-3;
		struct cvt_params q = p;
		q.m_roller = m_eq;
		struct cvt_variator_spec vs;
		struct cvt_variator v;
		cvt_params_variator_spec(&q, &vs);
		assert_int_equal(cvt_variator_init(&v, &vs, NULL), 0);
		struct cvt_variator_state st;
		assert_int_equal(cvt_variator_eval(&v, pt->ratio, pt->y[CVT_Y_WF], pt->T_s, pt->T_p, 0, &st, NULL), 0);
		assert_true(rel(st.F_p, channel(pt, "F_p_target")) < 1e-9);
		assert_true(isfinite(channel(pt, "belt_use")));
	}
	recording_free(&r);
}

static void roller_mass_equivalent(void **state)
{
	(void)state;
	struct cvt_params p;
	cvt_params_default(&p);
	set_or_fail(&p, "belt_check=on");
	set_or_fail(&p, "t_end=5");
	check_roller_mass_equivalent(p);
	scooter(&p);
	set_or_fail(&p, "t_end=8");
	check_roller_mass_equivalent(p);
}

/* ---- the shift law ---- */

/*
 * A quasi-static run: clutch off, rolling, k_shift large, the throttle
 * raised in small steps; returns the engine rpm where the ratio first
 * reaches i_at (NAN: never), and checks F_p = F_p* off the stops.
 */
static double quasi_static(struct cvt_params *p, double i_at, double *worst_balance)
{
	set_or_fail(p, "clutch=off");
	set_or_fail(p, "start=rolling");
	set_or_fail(p, "k_shift=1"); /* tau ~ 1.5 ms; still explicit (ERK8) */
	set_or_fail(p, "n0=2500");
	set_or_fail(p, "throttle=0.3");
	set_or_fail(p, "t_end=60");
	struct cvt_sim *sim = sim_or_fail(p);
	struct recording r = { 0 };
	assert_int_equal(cvt_sim_add_sampler(sim, 0.01, 0, record_point, &r, NULL), 0);
	const struct cvt_param_info *th = cvt_param_find("throttle");
	double rpm = NAN;
	*worst_balance = 0;
	for (int step = 0; step <= 70; step++) {
		double t = step * 0.5;
		if (step > 0) {
			struct cvt_error err;
			if (cvt_sim_set(sim, th, fmin(1, 0.3 + 0.01 * step), &err))
				fail_msg("throttle: %s", err.msg);
		}
		size_t first = r.n;
		advance_or_fail(sim, t + 0.5);
		for (size_t n = first; n < r.n; n++) {
			const struct cvt_point *pt = &r.pts[n];
			double i = pt->ratio;
			if (isnan(rpm) && i >= i_at && n > 0 && r.pts[n - 1].ratio < i_at) {
				const struct cvt_point *a = &r.pts[n - 1];
				double u = (i_at - a->ratio) / (i - a->ratio);
				rpm = (a->y[CVT_Y_WF] + u * (pt->y[CVT_Y_WF] - a->y[CVT_Y_WF])) / RPM;
			}
			if (i > p->ratio_min + 1e-3 && i < p->ratio_max - 1e-3 && pt->t - t > 0.25)
				*worst_balance = fmax(*worst_balance, rel(channel(pt, "F_p"), channel(pt, "F_p_target")));
		}
	}
	double res = cvt_sim_energy_residual(sim);
	if (!(res < 1e-8))
		fail_msg("quasi-static run: energy residual %g", res);
	cvt_sim_free(sim);
	recording_free(&r);
	return rpm;
}

static void quasi_static_equilibrium(void **state)
{
	(void)state;
	struct cvt_params p;
	scooter(&p);
	double worst;
	double rpm = quasi_static(&p, 0.8, &worst);
	print_message("quasi-static: |F_p - F_p*|/F_p* <= %.3g off the stops; i = 0.8 at %.1f rpm\n", worst, rpm);
	assert_true(isfinite(rpm));
	assert_true(worst < 1e-3);
}

static void heavier_rollers_shift_lower_as_inverse_root(void **state)
{
	(void)state;
	double rpm[2], mass[2] = { 10, 14 }, worst;
	for (int k = 0; k < 2; k++) {
		struct cvt_params p;
		scooter(&p);
		set_or_fail(&p, "kappa=0"); /* springs only */
		char m[32];
		snprintf(m, sizeof m, "m_roller=%g", mass[k]);
		set_or_fail(&p, m);
		rpm[k] = quasi_static(&p, 0.8, &worst);
	}
	double want = sqrt(mass[0] / mass[1]);
	print_message("springs only, i = 0.8: %.2f rpm (10 g), %.2f rpm (14 g); ratio %.6f, sqrt %.6f\n",
		      rpm[0], rpm[1], rpm[1] / rpm[0], want);
	assert_true(rel(rpm[1] / rpm[0], want) < 1e-4);
}

static void preload_shifts_higher_part_throttle_lower(void **state)
{
	(void)state;
	double worst;
	struct cvt_params p;
	scooter(&p);
	double base = quasi_static(&p, 0.8, &worst);
	scooter(&p);
	set_or_fail(&p, "F_s0=850");
	double preloaded = quasi_static(&p, 0.8, &worst);
	print_message("i = 0.8: %.1f rpm (F_s0 750 N), %.1f rpm (850 N)\n", base, preloaded);
	assert_true(preloaded > base + 50);

	/* full against half throttle, from standstill: the engine rpm at
	 * i = 0.8 is lower at part throttle (the torque cam) */
	double at[2];
	for (int k = 0; k < 2; k++) {
		scooter(&p);
		set_or_fail(&p, k ? "throttle=0.5" : "throttle=1");
		set_or_fail(&p, "t_end=40");
		struct recording r = { 0 };
		record_run(&p, 0.01, 0, &r);
		at[k] = NAN;
		for (size_t n = 1; n < r.n && isnan(at[k]); n++)
			if (r.pts[n].ratio >= 0.8)
				at[k] = r.pts[n].y[CVT_Y_WF] / RPM;
		recording_free(&r);
	}
	print_message("i = 0.8 from standstill: %.1f rpm full throttle, %.1f rpm half\n", at[0], at[1]);
	assert_true(at[1] < at[0] - 200);
}

/* ---- the clutch ---- */

static void clutch_engages_locks_once(void **state)
{
	(void)state;
	struct cvt_params p;
	scooter(&p);
	struct cvt_sim *sim = sim_or_fail(&p);
	struct recording r = { 0 };
	assert_int_equal(cvt_sim_add_sampler(sim, 1e-3, 0, record_point, &r, NULL), 0);
	advance_or_fail(sim, p.t_end);
	cvt_sim_flush(sim);
	double w_2e = sqrt(si(&p, "F_shoe") / (si(&p, "m_shoe") * si(&p, "r_shoe")));
	int locks = 0, unlocks = 0;
	double engage_w2 = NAN, lock_t = NAN;
	for (size_t n = 0; n < r.n; n++) {
		const struct cvt_point *pt = &r.pts[n];
		double w_2 = pt->ratio * pt->y[CVT_Y_WF];
		int st = pt->clutch_state;
		if (w_2 < w_2e)
			assert_true(pt->T_2 == 0 && pt->T_cc == 0); /* no torque below w_2,e */
		if (isnan(engage_w2) && pt->T_cc > 0)
			engage_w2 = w_2;
		if (n > 0) {
			int was = r.pts[n - 1].clutch_state;
			locks += st == 2 && was != 2;
			unlocks += st != 2 && was == 2;
			if (st == 2 && was != 2 && isnan(lock_t))
				lock_t = pt->t;
		}
	}
	double res = cvt_sim_energy_residual(sim);
	print_message("clutch: first torque at w_2 = %.4f rad/s (w_2,e %.4f, engine %.1f rpm at ratio_min); "
		      "%d lock at %.3f s, %d unlocks; energy residual %.3g\n",
		      engage_w2, w_2e, w_2e / p.ratio_min / RPM, locks, lock_t, unlocks, res);
	/* the first sample after the engagement lies within one sample's rise */
	assert_true(engage_w2 > w_2e && engage_w2 < w_2e * 1.01);
	assert_int_equal(locks, 1);
	assert_int_equal(unlocks, 0);
	assert_true(res < 1e-8);
	cvt_sim_free(sim);
	recording_free(&r);
}

static void standstill_idles(void **state)
{
	(void)state;
	struct cvt_params p;
	scooter(&p);
	set_or_fail(&p, "throttle=0");
	struct recording r = { 0 };
	record_run(&p, 0.1, 0, &r);
	for (size_t n = 0; n < r.n; n++) {
		assert_true(r.pts[n].v == 0 && r.pts[n].y[CVT_Y_X] == 0);
		if (r.pts[n].t > 2)
			assert_true(rel(r.pts[n].y[CVT_Y_WF], p.w_idle) < 0.01);
	}
	print_message("standstill, throttle 0: engine %.1f rpm (idle %.0f), v = 0\n",
		      r.pts[r.n - 1].y[CVT_Y_WF] / RPM, p.w_idle / RPM);
	recording_free(&r);
}

/* ---- the ledger in every mode and load case ---- */

static void energy_closes_everywhere(void **state)
{
	(void)state;
	static const char *const cases[][3] = {
		{ "load=smooth", "start=standstill", "ratio_law=forces" },
		{ "load=rough", "start=standstill", "ratio_law=forces" },
		{ "load=irregular", "start=standstill", "ratio_law=forces" },
		{ "load=smooth", "start=rolling", "ratio_law=forces" },
		{ "load=rough", "start=rolling", "ratio_law=schedule" },
		{ "load=irregular", "start=standstill", "ratio_law=schedule" },
		{ "grade=5", "start=standstill", "ratio_law=forces" },
		{ "eta_mode=paper", "start=standstill", "ratio_law=forces" },
		/* a stiff shift law: the segments run on BDF */
		{ "k_shift=3", "start=standstill", "ratio_law=forces" },
		{ "k_shift=10", "load=rough", "ratio_law=forces" },
	};
	for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
		struct cvt_params p;
		scooter(&p);
		for (int j = 0; j < 3; j++)
			set_or_fail(&p, cases[k][j]);
		if (p.ratio_law == CVT_LAW_SCHEDULE) {
			set_or_fail(&p, "rate=0.1");
		}
		struct cvt_sim *sim = sim_or_fail(&p);
		advance_or_fail(sim, 10);
		/* throttle closed: overrun, engine braking through the clutch */
		struct cvt_error err;
		if (cvt_sim_set(sim, cvt_param_find("throttle"), 0, &err))
			fail_msg("%s", err.msg);
		advance_or_fail(sim, 20);
		double res = cvt_sim_energy_residual(sim);
		print_message("%s %s %s: energy residual %.3g\n", cases[k][0], cases[k][1], cases[k][2], res);
		assert_true(res < 1e-8);
		cvt_sim_free(sim);
	}
}

/* ---- refusals ---- */

static void forces_law_refuses_ratio_commands(void **state)
{
	(void)state;
	struct cvt_params p;
	scooter(&p);
	struct cvt_sim *sim = sim_or_fail(&p);
	struct cvt_error err;
	assert_int_equal(cvt_sim_ratio(sim, CVT_ACCELERATE, 0, &err), -1);
	assert_non_null(strstr(err.msg, "ratio_law = forces"));
	assert_int_equal(cvt_sim_set(sim, cvt_param_find("rate"), 0.2, &err), -1);
	assert_non_null(strstr(err.msg, "rate does not apply"));
	advance_or_fail(sim, 1);
	assert_int_equal(cvt_sim_set(sim, cvt_param_find("ratio_law"), CVT_LAW_SCHEDULE, &err), -1);
	assert_non_null(strstr(err.msg, "after the run has started"));
	cvt_sim_free(sim);
	/* standstill without a clutch */
	scooter(&p);
	set_or_fail(&p, "clutch=off");
	assert_int_equal(cvt_params_validate(&p, &err), -1);
	assert_non_null(strstr(err.msg, "needs clutch = on"));
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(channels_match_formulas),
		cmocka_unit_test(roller_mass_equivalent),
		cmocka_unit_test(quasi_static_equilibrium),
		cmocka_unit_test(heavier_rollers_shift_lower_as_inverse_root),
		cmocka_unit_test(preload_shifts_higher_part_throttle_lower),
		cmocka_unit_test(clutch_engages_locks_once),
		cmocka_unit_test(standstill_idles),
		cmocka_unit_test(energy_closes_everywhere),
		cmocka_unit_test(forces_law_refuses_ratio_commands),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
