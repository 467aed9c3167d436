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
#include "cvtbench/core/components.h"

#include <math.h>
#include <stdlib.h>
#include <stdio.h>
#include <string.h>

#define PI 3.14159265358979323846
#define RPM (2 * PI / 60)

/* A 125 cc scooter as scenarios/vehicles/scooter-125.scn sets it (the
 * shell test checks the file itself against issue 11's targets). */
/* A parameter in SI by name (the clutch's are its own, not fields). */
static void scooter(struct cvt_params *p)
{
	scooter_125(p);
}

static double rel(double a, double b)
{
	return fabs(a - b) / fmax(fabs(b), 1e-300);
}

/* ---- the channels against doc/MODEL.md's formulas, evaluated here ---- */

/* r_r(x) of doc/MODEL.md "The variator's forces law" on the ramp (0 <= x <= x_max). */
static double ramp_radius(const struct cvt_variator_spec *v, double x)
{
	double k = (v->phi_1 - v->phi_0) / v->ramp_travel;
	return v->r_roller0 + log(sin(v->phi_0 + k * x) / sin(v->phi_0)) / k;
}

static void channels_match_formulas(void **state)
{
	(void)state;
	struct cvt_params p;
	scooter(&p);
	set_or_fail(&p, "t_end=12");
	struct recording r = { 0 };
	record_run(&p, 0.25, 1, &r);
	/* the variator's parameters (the forces component's own) in SI */
	struct cvt_variator_spec vs;
	cvt_params_variator_spec(&p, &vs);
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
		double k = (vs.phi_1 - vs.phi_0) / vs.ramp_travel;
		double phi = vs.phi_0 + k * fmin(x_p, vs.ramp_travel);
		double r_r = ramp_radius(&vs, fmin(x_p, vs.ramp_travel));
		double F_p = vs.n_rollers * vs.m_roller * wf * wf * r_r / tan(phi) - (vs.F_p0 + vs.k_p * x_p);
		double T_2 = point_channel(pt, "T_clutch");
		double F_s = vs.F_s0 + vs.k_s * x_s + vs.kappa * fmax(T_2, 0) / (vs.r_cam * tan(vs.theta_cam));
		double T_cap2 = 2 * vs.mu_belt * F_s * g.rs / cos(p.alpha);
		double Q = (PI - 2 * g.delta) / (PI + 2 * g.delta) * (1 + vs.c_q * fabs(T_2) / T_cap2);
		/* the rollers clamp a moving sheave; a held one (i' = 0) or one
		 * they no longer push (F_p <= 0) is clamped by the belt's
		 * reaction F_p* (doc/MODEL.md "Belt use") */
		double F_1 = point_channel(pt, "ratio_rate") != 0 && F_p > 0 ? F_p : Q * F_s;
		double T_cap1 = 2 * vs.mu_belt * F_1 * g.rp / cos(p.alpha);
		double use = fmax(fabs(pt->T_p) / T_cap1, fabs(T_2) / T_cap2);
		double w_2 = i * wf;
		double F_n = fmax(0, param_si(&p, "m_shoe") * param_si(&p, "r_shoe") * w_2 * w_2 - param_si(&p, "F_shoe"));
		int st = (int)point_channel(pt, "clutch_state");
		double dir = st == 2 ? (T_2 >= 0 ? 1 : -1) : 1;
		double s = dir > 0 ? param_si(&p, "self_energise") : 1 / (2 - 1 / param_si(&p, "self_energise"));
		double T_cc = param_si(&p, "n_shoes") * param_si(&p, "mu_clutch") * param_si(&p, "R_drum") * F_n * s;
		double checks[][2] = {
			{ point_channel(pt, "x_p"), x_p * 1e3 }, { point_channel(pt, "x_s"), x_s * 1e3 },
			{ point_channel(pt, "r_roller"), r_r * 1e3 }, { point_channel(pt, "F_p"), F_p },
			{ point_channel(pt, "F_s"), F_s }, { point_channel(pt, "F_p_target"), Q * F_s },
			{ point_channel(pt, "belt_use"), use }, { point_channel(pt, "T_clutch_cap"), T_cc },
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
			assert_true(rel(point_channel(pt, "n_bell_rpm"), w_2 / RPM) < 1e-12);
			assert_true(fabs(T_2) <= T_cc);
		}
		assert_true(rel(point_channel(pt, "throttle"), p.throttle) == 0);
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
		double m_eq = point_channel(pt, "m_roller_eq") * 1e-3;
		struct cvt_variator_spec vs;
		struct cvt_variator v;
		cvt_params_variator_spec(&p, &vs);
		vs.m_roller = m_eq;
		assert_int_equal(cvt_variator_init(&v, &vs, NULL), 0);
		struct cvt_variator_state st;
		assert_int_equal(cvt_variator_eval(&v, pt->ratio, pt->y[CVT_Y_WF], pt->T_s, pt->T_p, 0, &st, NULL), 0);
		assert_true(rel(st.F_p, point_channel(pt, "F_p_target")) < 1e-9);
		assert_true(isfinite(point_channel(pt, "belt_use")));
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
				*worst_balance = fmax(*worst_balance, rel(point_channel(pt, "F_p"), point_channel(pt, "F_p_target")));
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
	double w_2e = sqrt(param_si(&p, "F_shoe") / (param_si(&p, "m_shoe") * param_si(&p, "r_shoe")));
	int locks = 0, unlocks = 0;
	double engage_w2 = NAN, lock_t = NAN;
	for (size_t n = 0; n < r.n; n++) {
		const struct cvt_point *pt = &r.pts[n];
		double w_2 = pt->ratio * pt->y[CVT_Y_WF];
		/* the clutch's outputs, through its rows */
		double cs = point_channel(pt, "clutch_state"), T_cc = point_channel(pt, "T_clutch_cap");
		assert_false(isnan(cs) || isnan(T_cc));
		int st = (int)cs;
		if (w_2 < w_2e)
			assert_true(point_channel(pt, "T_clutch") == 0 && T_cc == 0); /* no torque below w_2,e */
		if (isnan(engage_w2) && T_cc > 0)
			engage_w2 = w_2;
		if (n > 0) {
			int was = (int)point_channel(&r.pts[n - 1], "clutch_state");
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
	static const char *const cases[][4] = {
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
		/* shift friction (doc/MODEL.md "Shift friction and hysteresis"):
		 * the launch, the lock, engine braking (T_2 < 0: the cam's band
		 * closes; with the cam's friction alone it has no width), BDF */
		{ "F_fric_p=40", "F_fric_s=30", "mu_cam=0.1", "load=smooth" },
		{ "F_fric_p=40", "F_fric_s=0", "mu_cam=0", "load=rough" },
		{ "F_fric_p=0", "F_fric_s=0", "mu_cam=0.1", "load=smooth" },
		{ "F_fric_p=40", "F_fric_s=30", "mu_cam=0.1", "eta_mode=paper" },
		{ "F_fric_p=40", "F_fric_s=30", "mu_cam=0.1", "k_shift=3" },
		{ "F_fric_p=100", "F_fric_s=100", "mu_cam=0.3", "c_q=0.3" },
		/* static friction; with k_shift 1 the shift sticks and slips */
		{ "F_fric_p=40", "F_fric_s=30", "mu_cam=0.1", "fric_static=1.4" },
		{ "F_fric_p=40", "fric_static=1.5", "mu_cam=0.1", "k_shift=1" },
	};
	for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
		struct cvt_params p;
		scooter(&p);
		for (int j = 0; j < 4 && cases[k][j]; j++)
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
		print_message("%s %s %s %s: energy residual %.3g\n", cases[k][0], cases[k][1], cases[k][2],
			      cases[k][3] ? cases[k][3] : "", res);
		assert_true(res < 1e-8);
		cvt_sim_free(sim);
	}
}

/* A roller ramp that ends inside the primary's travel: its end is a kink of
 * the thrust and a restart (doc/MODEL.md "Stiff corners"); the segment that
 * starts at that crossing must not find the same crossing again (it did,
 * without end: 'set ramp_travel 6' never finished). The kink is crossed
 * (else this checks nothing), the run takes about as many steps as the
 * preset's (571), the ledger closes. */
static void short_ramp_end_crossed_once(void **state)
{
	(void)state;
	static const char *const travel[] = { "ramp_travel=6", "ramp_travel=8", "ramp_travel=4" };
	for (size_t k = 0; k < sizeof travel / sizeof travel[0]; k++) {
		struct cvt_params p;
		scooter(&p);
		set_or_fail(&p, travel[k]);
		struct cvt_sim *sim = sim_or_fail(&p);
		struct recording r = { 0 };
		assert_int_equal(cvt_sim_add_sampler(sim, 1e-3, 0, record_point, &r, NULL), 0);
		advance_or_fail(sim, p.t_end);
		cvt_sim_flush(sim);
		double x_max = 0, end_mm = param_si(&p, "ramp_travel") * 1e3;
		for (size_t n = 0; n < r.n; n++)
			x_max = fmax(x_max, point_channel(&r.pts[n], "x_p"));
		long steps = cvt_sim_steps(sim);
		double res = cvt_sim_energy_residual(sim);
		print_message("%s: x_p up to %.3f mm (ramp end %.3f mm), %ld steps, energy residual %.3g\n",
			      travel[k], x_max, end_mm, steps, res);
		assert_true(x_max > end_mm);
		assert_true(steps < 5000);
		assert_true(res < 1e-8);
		cvt_sim_free(sim);
		recording_free(&r);
	}
}

/* ---- shift friction (doc/MODEL.md "Shift friction and hysteresis") ---- */

/* What the friction tests read of a sample. */
struct fric_sample {
	double t, i, wf, mode, F_fric, F_p, F_p_target, T_2, power;
};
struct fric_run {
	struct fric_sample *s;
	size_t n, cap;
	/* the trapezoid of F_fric |x_p'| while sliding (x_p' = 2 tan(alpha)
	 * r_p' from the samples' geometry), sample to sample */
	double tan_alpha, trapezoid;
};

static void fric_point(void *ctx, const struct cvt_point *pt)
{
	struct fric_run *r = ctx;
	if (r->n == r->cap) {
		r->cap = r->cap ? 2 * r->cap : 4096;
		r->s = realloc(r->s, r->cap * sizeof *r->s);
		assert_non_null(r->s);
	}
	/* the friction's channels, found once (a sample every 0.1 ms) */
	static const struct cvt_channel_info *mode, *F_fric, *F_p, *F_p_target, *T_2;
	if (!mode) {
		const struct cvt_channel_info *table = cvt_channel_table(NULL);
		mode = &table[cvt_channel_find("shift_mode")];
		T_2 = &table[cvt_channel_find("T_clutch")]; /* the shoes': T_2 */
		F_fric = &table[cvt_channel_find("F_fric")];
		F_p = &table[cvt_channel_find("F_p")];
		F_p_target = &table[cvt_channel_find("F_p_target")];
	}
	struct fric_sample x = { pt->t, pt->ratio, pt->y[CVT_Y_WF], cvt_channel_value(mode, pt),
				 cvt_channel_value(F_fric, pt), cvt_channel_value(F_p, pt),
				 cvt_channel_value(F_p_target, pt), cvt_channel_value(T_2, pt), 0 };
	assert_false(isnan(x.F_p) || isnan(x.T_2)); /* every point has the variator's and clutch's outputs */
	if (r->tan_alpha > 0) {
		/* sliding, F_fric is the band's edge; held, nothing moves */
		x.power = x.mode != 0 ? fabs(x.F_fric) * fabs(2 * r->tan_alpha * pt->rp_dot) : 0;
		if (r->n > 0)
			r->trapezoid += 0.5 * (r->s[r->n - 1].power + x.power) * (x.t - r->s[r->n - 1].t);
	}
	r->s[r->n++] = x;
}

/* Full throttle from standstill for 20 s, then a 12 % grade slows the
 * scooter: the ratio shifts up, sticks, and shifts down at lower speed. */
static void fric_climb(struct cvt_params *p, struct fric_run *r, double every)
{
	struct cvt_sim *sim = sim_or_fail(p);
	assert_int_equal(cvt_sim_add_sampler(sim, every, 0, fric_point, r, NULL), 0);
	advance_or_fail(sim, 20);
	struct cvt_error err;
	if (cvt_sim_set(sim, cvt_param_find("grade"), 12, &err))
		fail_msg("%s", err.msg);
	advance_or_fail(sim, p->t_end);
	cvt_sim_flush(sim);
	assert_true(cvt_sim_energy_residual(sim) < 1e-8);
	cvt_sim_free(sim);
}

/* The engine speed and T_2 where a branch (mode) first passes ratio i0. */
static int branch_at(const struct fric_run *r, int mode, double i0, double *wf, double *T_2)
{
	for (size_t k = 1; k < r->n; k++) {
		const struct fric_sample *a = &r->s[k - 1], *b = &r->s[k];
		if (a->mode != mode || b->mode != mode || (a->i - i0) * (b->i - i0) > 0 || a->i == b->i)
			continue;
		double u = (i0 - a->i) / (b->i - a->i);
		*wf = a->wf + u * (b->wf - a->wf);
		*T_2 = a->T_2 + u * (b->T_2 - a->T_2);
		return 1;
	}
	return 0;
}

/* The variator of p at ratio i0 and torque T_2: dF_p/d(w^2), F_p* and the
 * band (quasi-statically the branches sit on the band's edges). */
static void fric_expect(const struct cvt_params *p, double i0, double T_2, double *lever, double *target,
			double *up, double *down)
{
	struct cvt_variator_spec spec;
	struct cvt_variator v;
	struct cvt_variator_state s1, s0;
	cvt_params_variator_spec(p, &spec);
	assert_int_equal(cvt_variator_init(&v, &spec, NULL), 0);
	assert_int_equal(cvt_variator_eval(&v, i0, 1, T_2, 0, 1, &s1, NULL), 0);
	assert_int_equal(cvt_variator_eval(&v, i0, 0, T_2, 0, 1, &s0, NULL), 0);
	cvt_variator_band(&v, &s1, T_2);
	*lever = s1.F_p - s0.F_p;
	*target = s1.F_p_target;
	*up = s1.F_band_up;
	*down = s1.F_band_down;
}

/* The climb with friction: inside the band the ratio does not move; at
 * each ratio the branches' w^2 differ by what the band's edges give
 * quasi-statically (k_shift = 1), each at its own torque T_2 (F_p* and the
 * cam's friction follow it); springs_only (kappa = 0, c_q = 0): both
 * branches see one F_p* and one band, w_up^2 - w_down^2 = 2 F_band /
 * (dF_p/dw^2). */
static void friction_hysteresis(const char *const *sets, int n, int springs_only)
{
	struct cvt_params p;
	scooter(&p);
	set_or_fail(&p, "k_shift=1");
	set_or_fail(&p, "t_end=60");
	for (int k = 0; k < n; k++)
		set_or_fail(&p, sets[k]);
	struct fric_run r = { 0 };
	fric_climb(&p, &r, 1e-3);
	int stuck_pairs = 0;
	for (size_t k = 1; k < r.n; k++) {
		const struct fric_sample *a = &r.s[k - 1], *b = &r.s[k];
		if (a->mode != 0 || b->mode != 0 || a->i <= p.ratio_min || a->i >= p.ratio_max)
			continue;
		/* the friction holds what the band allows */
		stuck_pairs++;
		/* (within 1e-9: an edge grazed between the two samples slides
		 * the ratio for an instant; on the scooter with the cam, 2e-12
		 * at 1.657 s, seen since the screening looks where the edge's
		 * cubic turns) */
		if (!(fabs(a->i - b->i) <= 1e-9 * a->i))
			fail_msg("held from t %.6f to %.6f s, the ratio moved: %.12g -> %.12g", a->t, b->t, a->i,
				 b->i);
		double lever, target, up, down;
		fric_expect(&p, a->i, a->T_2, &lever, &target, &up, &down);
		/* the edges' events are located to the run's tolerance, rtol of
		 * the forces (1.0e-6 N over the edge at 1.761 s, 1.0e-9 of F_p*) */
		double slack = p.rtol * a->F_p_target;
		if (!(a->F_fric <= up + slack && a->F_fric >= -down - slack))
			fail_msg("t %.6f i %.9g F_fric %.12g band %.12g %.12g (F_p* %.9g)", a->t, a->i, a->F_fric, up,
				 down, a->F_p_target);
	}
	assert_true(stuck_pairs > 1000); /* the turn at 20 s sticks for seconds */
	for (double i0 = 1.1; i0 <= 1.25; i0 += 0.05) {
		double w_up, w_down, T_up, T_down;
		assert_true(branch_at(&r, 1, i0, &w_up, &T_up));
		assert_true(branch_at(&r, -1, i0, &w_down, &T_down));
		double lever, t_up, t_down, up, down, dummy;
		fric_expect(&p, i0, T_up, &lever, &t_up, &up, &dummy);
		fric_expect(&p, i0, T_down, &lever, &t_down, &dummy, &down);
		double want = (t_up + up - (t_down - down)) / lever;
		if (springs_only) {
			assert_true(t_up == t_down && up == down);
			want = 2 * up / lever;
		}
		double got = w_up * w_up - w_down * w_down;
		print_message("friction %s %s %s, i = %.2f: T_2 %.2f / %.2f N*m, up %.1f rpm, down %.1f rpm; "
			      "w_up^2 - w_down^2 = %.6g, analytic %.6g (%.2g)\n", sets[0], sets[1], sets[n - 1],
			      i0, T_up, T_down, w_up / RPM, w_down / RPM, got, want, rel(got, want));
		assert_true(rel(got, want) < 0.01);
	}
	free(r.s);
}

static void friction_hysteresis_springs_only(void **state)
{
	(void)state;
	static const char *const sets[] = { "kappa=0", "F_fric_p=50", "F_fric_s=50" };
	friction_hysteresis(sets, 3, 1);
}

static void friction_hysteresis_with_cam(void **state)
{
	(void)state;
	static const char *const sets[] = { "F_fric_p=20", "F_fric_s=20", "mu_cam=0.1" };
	friction_hysteresis(sets, 3, 0);
}

/* Static friction 1.5 times the kinetic (fric_static): at rest the ratio
 * holds past the kinetic band and leaves at the static edge; sliding, the
 * friction is the kinetic band. */
static void friction_static_holds_more(void **state)
{
	(void)state;
	struct cvt_params p;
	scooter(&p);
	set_or_fail(&p, "kappa=0");
	set_or_fail(&p, "F_fric_p=50");
	set_or_fail(&p, "F_fric_s=50");
	set_or_fail(&p, "fric_static=1.5");
	set_or_fail(&p, "t_end=30");
	struct fric_run r = { 0 };
	fric_climb(&p, &r, 1e-3);
	int beyond = 0, sliding = 0, restarts = 0;
	for (size_t k = 1; k < r.n; k++) {
		const struct fric_sample *a = &r.s[k - 1], *b = &r.s[k];
		double lever, target, up, down;
		fric_expect(&p, b->i, b->T_2, &lever, &target, &up, &down);
		if (b->mode != 0) {
			sliding++;
			assert_true(rel(fabs(b->F_fric), b->mode > 0 ? up : down) < 1e-12);
			restarts += a->mode == 0;
		} else if (b->i > p.ratio_min && b->i < p.ratio_max) {
			double hold = 1.5 * up; /* kappa 0: the band scales with the friction */
			assert_true(b->F_fric <= hold + 1e-9 * b->F_p_target && b->F_fric >= -hold - 1e-9 * b->F_p_target);
			beyond += fabs(b->F_fric) > 1.01 * up;
		}
	}
	print_message("fric_static 1.5: %d samples held past the kinetic band, %d sliding, %d starts from rest\n",
		      beyond, sliding, restarts);
	assert_true(beyond > 100 && sliding > 1000 && restarts >= 2);
	free(r.s);
}

/* loss_shift_friction is the integral of F_band |x_p'|: against the
 * trapezoid over 0.1 ms samples of F_fric |x_p'|; and it is a part of the
 * CVT loss. With the cam on, the clutch's lock makes T_2 and with it the
 * cam's band jump, a first-order error of the trapezoid (2.5e-6 at 0.1 ms):
 * 1e-6 is asked of the sheaves' friction alone (kappa 0: a continuous
 * integrand), 1e-5 with the cam. */
static double friction_loss_against_trapezoid(const char *const *sets, int n)
{
	struct cvt_params p;
	scooter(&p);
	for (int k = 0; k < n; k++)
		set_or_fail(&p, sets[k]);
	struct cvt_sim *sim = sim_or_fail(&p);
	struct fric_run r = { .tan_alpha = tan(p.alpha) };
	assert_int_equal(cvt_sim_add_sampler(sim, 1e-4, CVT_SAMPLE_GEOMETRY, fric_point, &r, NULL), 0);
	advance_or_fail(sim, 8);
	cvt_sim_flush(sim);
	const struct cvt_model *m = cvt_sim_model(sim);
	int at = -1;
	for (int k = 0; k < m->nledger; k++)
		if (!strcmp(m->ledger_term[k]->name, "shift friction loss"))
			at = k;
	assert_true(at >= 0);
	struct cvt_point pt;
	cvt_sim_point(sim, &pt);
	double loss = pt.ledger[at];
	print_message("%s %s: shift friction loss %.10g J, trapezoid of |F_fric x_p'| over 0.1 ms %.10g J "
		      "(%.2g); CVT loss %.6g J\n", sets[0], sets[n - 1], loss, r.trapezoid,
		      rel(r.trapezoid, loss), pt.ledger[CVT_L_CVT]);
	assert_true(loss > 0.5);
	assert_true(loss < pt.ledger[CVT_L_CVT]);
	free(r.s);
	cvt_sim_free(sim);
	return rel(r.trapezoid, loss);
}

static void friction_loss_is_its_integral(void **state)
{
	(void)state;
	static const char *const sheaves[] = { "kappa=0", "F_fric_p=40", "F_fric_s=30" };
	static const char *const cam[] = { "F_fric_p=40", "F_fric_s=30", "mu_cam=0.1" };
	assert_true(friction_loss_against_trapezoid(sheaves, 3) < 1e-6);
	assert_true(friction_loss_against_trapezoid(cam, 3) < 1e-5);
}

/* mu_cam at or past tan(theta_cam) is refused where parameters are checked. */
static void self_locking_cam_refused(void **state)
{
	(void)state;
	struct cvt_params p;
	scooter(&p); /* theta_cam 35 deg: tan 0.7002 */
	set_or_fail(&p, "mu_cam=0.71");
	struct cvt_error err;
	struct cvt_sim *sim = NULL;
	assert_int_equal(cvt_sim_create(&sim, &p, &err), -1);
	assert_non_null(strstr(err.msg, "mu_cam = 0.71 is out of range: allowed [0, tan(theta_cam)) = [0, 0.7002"));
	set_or_fail(&p, "mu_cam=0.69");
	sim = sim_or_fail(&p);
	cvt_sim_free(sim);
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
	assert_non_null(strstr(err.msg, "needs clutch = shoe"));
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
		cmocka_unit_test(friction_hysteresis_springs_only),
		cmocka_unit_test(friction_hysteresis_with_cam),
		cmocka_unit_test(friction_static_holds_more),
		cmocka_unit_test(friction_loss_is_its_integral),
		cmocka_unit_test(self_locking_cam_refused),
		cmocka_unit_test(short_ramp_end_crossed_once),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
