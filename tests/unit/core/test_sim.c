/*
 * The simulator against physics: an analytic limit, the study's eq. [15]
 * along a solution, the energy ledger, sampling independence,
 * events (bumps, efficiency switch), determinism.
 */
#include "cmocka_all.h"
#include "simtest.h"

#define PI 3.14159265358979323846

/* Step response of Jv e'' + ct e' + kt e = F, e(0) = e'(0) = 0 (underdamped). */
static double step_response(double t, double F, double J, double c, double k)
{
	if (t <= 0)
		return 0;
	double wn = sqrt(k / J), zeta = c / (2 * sqrt(k * J)), wd = wn * sqrt(1 - zeta * zeta);
	return F / k * (1 - exp(-zeta * wn * t) * (cos(wd * t) + zeta / sqrt(1 - zeta * zeta) * sin(wd * t)));
}

static void analytic_spring_limit(void **state)
{
	(void)state;
	struct cvt_params p;
	cvt_params_default(&p);
	set_or_fail(&p, "Jf=1e9");
	set_or_fail(&p, "engine=off");
	set_or_fail(&p, "eta=1");
	set_or_fail(&p, "bf=0");
	set_or_fail(&p, "cd=0");
	set_or_fail(&p, "crr=0");
	struct recording r = { 0 };
	record_run(&p, 1e-3, 0, &r);
	/* forcing Jv s wf0 while the ratio ramps (0 to 16 s), zero after:
	 * superpose a step up at 0 and a step down at 16 */
	double F = p.Jv * p.rate * p.w0, t_ramp = (p.ratio_max - p.ratio0) / p.rate, worst = 0;
	for (size_t k = 0; k < r.n; k++) {
		double t = r.pts[k].t;
		double want = step_response(t, F, p.Jv, p.ct, p.kt) - step_response(t - t_ramp, F, p.Jv, p.ct, p.kt);
		double e = fabs(r.pts[k].y[CVT_Y_TWIST] - want);
		if (e > worst)
			worst = e;
	}
	assert_int_equal(r.n, 21001);
	print_message("analytic limit: max twist error %.3g rad\n", worst);
	if (!(worst < 1e-6))
		fail_msg("twist differs from the closed form by %.3g rad", worst);
	recording_free(&r);
}

/*
 * [15]: eliminating wf and wv gives
 *   e'' + (1/Jv + i^2/(eta' Jf)) (ct e' + kt e) = i' wf + i (T_e - T_bf)/Jf + (T_drag + T_ex)/Jv
 * with eta' = eta forward, 1/eta when power flows back. e'' from second
 * differences of the dense output.
 */
static void study_equation_15_holds(void **state)
{
	(void)state;
	struct cvt_params p;
	cvt_params_default(&p);
	struct recording r = { 0 };
	const double h = 1e-3;
	record_run(&p, h, 0, &r);
	/* e'' by the fourth-order central difference with spacing 2h: its
	 * truncation error (~(2h)^4) is far below the tolerance, and the spacing
	 * keeps the dense output's own noise, amplified by 1/(2h)^2, small */
#define EPS(k) (r.pts[k].y[CVT_Y_TWIST])
#define D2(k) ((-EPS(k - 4) + 16 * EPS(k - 2) - 30 * EPS(k) + 16 * EPS(k + 2) - EPS(k + 4)) / (48 * h * h))
	double scale = 0, worst = 0, t_worst = 0;
	for (size_t k = 4; k + 4 < r.n; k++)
		scale = fmax(scale, fabs(D2(k)));
	size_t checked = 0;
	for (size_t k = 4; k + 4 < r.n; k++) {
		const struct cvt_point *a = &r.pts[k - 4], *b = &r.pts[k], *c = &r.pts[k + 4];
		/* away from discontinuities: the ratio kink and efficiency switches */
		if (a->ratio_rate != c->ratio_rate || (a->T_s < 0) != (c->T_s < 0))
			continue;
		double eta = b->T_s < 0 ? 1 / p.eta : p.eta;
		double lhs_rest = (1 / p.Jv + b->ratio * b->ratio / (eta * p.Jf)) * b->T_s;
		double rhs = b->ratio_rate * b->y[CVT_Y_WF] + b->ratio * (b->T_e - b->T_bf) / p.Jf +
			     (b->T_drag + b->T_ex) / p.Jv;
		double e = fabs(D2(k) + lhs_rest - rhs) / scale;
		if (e > worst) {
			worst = e;
			t_worst = b->t;
		}
		checked++;
	}
#undef D2
#undef EPS
	assert_true(checked > 20000);
	print_message("eq. [15]: worst residual %.3g of max |e''| (at t = %g s) over %zu points\n", worst,
		      t_worst, checked);
	if (!(worst < 1e-4))
		fail_msg("eq. [15] residual %.3g of max |e''| = %.3g", worst, scale);
	recording_free(&r);
}

struct ledger_case {
	const char *name;
	const char *sets[4];
	int accel_hold_decel;
};

static void run_ledger_case(const struct ledger_case *lc)
{
	struct cvt_params p;
	cvt_params_default(&p);
	for (int k = 0; k < 4 && lc->sets[k]; k++)
		set_or_fail(&p, lc->sets[k]);
	struct cvt_sim *sim = sim_or_fail(&p);
	struct recording r = { 0 };
	assert_int_equal(cvt_sim_add_sampler(sim, 1e-2, 0, record_point, &r, NULL), 0);
	if (lc->accel_hold_decel) {
		advance_or_fail(sim, 4);
		assert_int_equal(cvt_sim_ratio(sim, CVT_HOLD, 0, NULL), 0);
		advance_or_fail(sim, 8);
		assert_int_equal(cvt_sim_ratio(sim, CVT_DECELERATE, 0, NULL), 0);
	}
	advance_or_fail(sim, p.t_end);
	cvt_sim_flush(sim);
	double residual = cvt_sim_energy_residual(sim);
	if (!(residual < 1e-6))
		fail_msg("%s: energy residual %.3g", lc->name, residual);
	if (p.eta_mode == CVT_ETA_DISSIPATIVE) {
		for (size_t k = 1; k < r.n; k++) {
			const double *y0 = r.pts[k - 1].ledger, *y1 = r.pts[k].ledger;
			static const int losses[] = { CVT_L_FLYWHEEL, CVT_L_CVT, CVT_L_DAMPER, CVT_L_DRAG };
			for (int q = 0; q < 4; q++) {
				int j = losses[q];
				if (!(y1[j] >= -1e-9 && y1[j] >= y0[j] - 1e-9 * (1 + fabs(y0[j]))))
					fail_msg("%s: loss %d decreases at t = %g: %.17g -> %.17g", lc->name, j,
						 r.pts[k].t, y0[j], y1[j]);
			}
		}
	}
	recording_free(&r);
	cvt_sim_free(sim);
}

static void energy_ledger_closes(void **state)
{
	(void)state;
	static const struct ledger_case cases[] = {
		{ "default", { NULL }, 0 },
		{ "rough", { "load=rough" }, 0 },
		{ "rough, floor at zero", { "load=rough", "rough_amp=2" }, 0 },
		{ "rough, literal", { "load=rough", "rough_amp=2", "rough_clip=off" }, 0 },
		{ "irregular", { "load=irregular" }, 0 },
		{ "uphill", { "grade=8", "load=rough" }, 0 },
		{ "engine torque", { "engine=torque" }, 0 },
		{ "engine off", { "engine=off" }, 0 },
		/* rolls back down a 40 % grade: the flywheel turns backwards, and
		 * the CVT must still lose energy (power direction, not T_s's sign) */
		{ "roll-back", { "engine=off", "grade=40", "t_end=30" }, 0 },
		/* the flywheel stalls (held at zero by the CVT's losses) */
		{ "stall, heavy flywheel loss", { "bf=10" }, 0 },
		{ "stall then roll-back, steep grade", { "grade=50" }, 0 },
		{ "paper", { "eta_mode=paper" }, 0 },
		{ "quadratic loss", { "bf_law=quadratic" }, 0 },
		{ "accel-hold-decel", { "rate=0.25" }, 1 },
		{ "accel-hold-decel paper", { "rate=0.25", "eta_mode=paper" }, 1 },
		{ "accel-hold-decel irregular", { "rate=0.25", "load=irregular" }, 1 },
	};
	for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++)
		run_ledger_case(&cases[k]);
}

static void sample_interval_does_not_change_the_run(void **state)
{
	(void)state;
	struct cvt_params p;
	cvt_params_default(&p);
	struct recording fine = { 0 }, coarse = { 0 };
	record_run(&p, 0.001, 1, &fine);
	record_run(&p, 0.05, 1, &coarse);
	assert_int_equal(coarse.n, 421);
	for (size_t k = 0; k < coarse.n; k++) {
		const struct cvt_point *a = &coarse.pts[k], *b = &fine.pts[50 * k];
		assert_close(a->t, b->t, 1e-12);
		for (int j = 0; j < CVT_NY_STUDY; j++)
			assert_close(a->y[j], b->y[j], 1e-9 * (1 + fabs(b->y[j])));
		for (int j = 0; j < CVT_NL_STUDY; j++)
			assert_close(a->ledger[j], b->ledger[j], 1e-9 * (1 + fabs(b->ledger[j])));
		assert_close(a->T_s, b->T_s, 1e-9 * (1 + fabs(b->T_s)));
		assert_close(a->geom.rp, b->geom.rp, 1e-12);
	}
	recording_free(&fine);
	recording_free(&coarse);
}

/* Every bump the vehicle passes shows in the load torque at full height on
 * the 1 ms grid, whatever the tolerance: the integrator never steps over one. */
static void bumps_are_never_stepped_over(void **state)
{
	(void)state;
	const char *rtols[] = { "rtol=1e-10", "rtol=1e-8", "rtol=1e-5", "rtol=1e-3" };
	for (size_t q = 0; q < 4; q++) {
		struct cvt_params p;
		cvt_params_default(&p);
		set_or_fail(&p, "load=irregular");
		set_or_fail(&p, rtols[q]);
		struct recording r = { 0 };
		record_run(&p, 1e-3, 0, &r);
		double T_roll = p.crr * p.mass * CVT_GRAVITY * p.rw, want = (1 + p.bump_height) * T_roll;
		double distance = r.pts[r.n - 1].y[CVT_Y_X];
		struct cvt_bump_cursor c;
		cvt_bump_cursor_init(&c, p.seed);
		int bumps = 0;
		for (cvt_bump_cursor_forward(&c); c.xj + CVT_BUMP_LENGTH < distance; cvt_bump_cursor_forward(&c)) {
			double peak = 0;
			for (size_t k = 0; k < r.n; k++) {
				double x = r.pts[k].y[CVT_Y_X];
				if (x >= c.xj && x <= c.xj + CVT_BUMP_LENGTH && r.pts[k].T_ex > peak)
					peak = r.pts[k].T_ex;
			}
			if (!(fabs(peak - want) <= 0.01 * want))
				fail_msg("%s: bump %ld at x = %.3f m peaks at %.4g N*m, expected %.4g", rtols[q], c.j,
					 c.xj, peak, want);
			bumps++;
		}
		assert_true(bumps >= 10);
		recording_free(&r);
	}
}

/* The rough road's rolling resistance never pushes the scooter (rough_clip
 * on): the multiplier is floored at zero, and the floor's edges are located.
 * The study's literal formula (rough_clip off, doc/MODEL.md "Departures from the study, and why") does
 * go negative. */
static void rough_road_floor(void **state)
{
	(void)state;
	for (int clip = 1; clip >= 0; clip--) {
		struct cvt_params p;
		cvt_params_default(&p);
		set_or_fail(&p, "load=rough");
		set_or_fail(&p, "rough_amp=1");
		set_or_fail(&p, clip ? "rough_clip=on" : "rough_clip=off");
		struct recording r = { 0 };
		record_run(&p, 1e-3, 0, &r);
		double lowest = INFINITY;
		size_t floored = 0;
		for (size_t k = 0; k < r.n; k++) {
			double want = 1 + cvt_road_rough_noise(r.pts[k].y[CVT_Y_X], p.seed);
			if (clip && want < 0)
				want = 0;
			/* samples within 1e-9 of a floor edge may sit on either side */
			if (fabs(r.pts[k].m_road - want) > 1e-9 && fabs(want) > 1e-6)
				fail_msg("t = %g: m_road %.17g, expected %.17g", r.pts[k].t, r.pts[k].m_road, want);
			lowest = fmin(lowest, r.pts[k].m_road);
			floored += r.pts[k].m_road == 0;
		}
		if (clip) {
			assert_true(lowest == 0);
			assert_true(floored > 100);
		} else {
			assert_true(lowest < -0.5);
		}
		recording_free(&r);
	}
}

/*
 * With a flywheel loss this large the load brings the flywheel to rest while
 * the engine's stall torque lies between what the CVT asks in its two power
 * directions: the flywheel is held at exactly zero (a sliding mode), the CVT
 * passing T_p = T_e inside [i T_s eta, i T_s / eta], until the balance lets
 * it go.
 */
static void flywheel_stalls(void **state)
{
	(void)state;
	struct cvt_params p;
	cvt_params_default(&p);
	set_or_fail(&p, "bf=10");
	struct recording r = { 0 };
	record_run(&p, 1e-3, 0, &r);
	size_t held = 0;
	for (size_t k = 0; k < r.n; k++) {
		const struct cvt_point *pt = &r.pts[k];
		if (pt->y[CVT_Y_WF] != 0)
			continue;
		held++;
		double lo = pt->ratio * pt->T_s * p.eta, hi = pt->ratio * pt->T_s / p.eta;
		if (!(pt->T_p >= fmin(lo, hi) - 1e-9 && pt->T_p <= fmax(lo, hi) + 1e-9))
			fail_msg("t = %g: held with T_p = %g outside [%g, %g]", pt->t, pt->T_p, lo, hi);
		assert_close(pt->T_p, p.Pmax / p.w_idle, 1e-9);
	}
	print_message("flywheel held at rest for %zu ms\n", held);
	assert_true(held > 20);
	recording_free(&r);
}

/* At an efficiency switch the integrator stops where T_s = 0. */
static void efficiency_switch_is_located(void **state)
{
	(void)state;
	struct cvt_params p;
	cvt_params_default(&p);
	set_or_fail(&p, "rate=0.25");
	struct cvt_sim *sim = sim_or_fail(&p);
	advance_or_fail(sim, 6);
	assert_int_equal(cvt_sim_ratio(sim, CVT_DECELERATE, 0, NULL), 0);
	struct recording r = { 0 };
	assert_int_equal(cvt_sim_add_sampler(sim, 1e-3, 0, record_point, &r, NULL), 0);
	advance_or_fail(sim, 12);
	int switches = 0;
	for (size_t k = 1; k < r.n; k++) {
		if ((r.pts[k - 1].T_s < 0) != (r.pts[k].T_s < 0)) {
			switches++;
			/* CVT loss rate must be >= 0 on both sides (it is, if the mode follows the sign) */
		}
		double loss_rate = (r.pts[k].ledger[CVT_L_CVT] - r.pts[k - 1].ledger[CVT_L_CVT]);
		assert_true(loss_rate >= -1e-9);
	}
	assert_true(switches >= 1);
	/* decelerating drives the flywheel from the wheel: power flows back
	 * (about a second after the command, t = 8 s) */
	assert_true(r.pts[2000].T_s < 0);
	recording_free(&r);
	cvt_sim_free(sim);
}

static void same_parameters_same_run(void **state)
{
	(void)state;
	struct cvt_params p;
	cvt_params_default(&p);
	set_or_fail(&p, "load=rough");
	struct recording a = { 0 }, b = { 0 };
	record_run(&p, 0.01, 1, &a);
	record_run(&p, 0.01, 1, &b);
	assert_int_equal(a.n, b.n);
	for (size_t k = 0; k < a.n; k++) {
		assert_memory_equal(a.pts[k].y, b.pts[k].y, sizeof a.pts[k].y);
		assert_memory_equal(&a.pts[k].T_ex, &b.pts[k].T_ex, sizeof a.pts[k].T_ex);
		assert_memory_equal(&a.pts[k].geom, &b.pts[k].geom, sizeof a.pts[k].geom);
	}
	recording_free(&a);
	recording_free(&b);
}

static void command_applies_exactly_at_its_time(void **state)
{
	(void)state;
	struct cvt_params p;
	cvt_params_default(&p);
	struct recording base = { 0 }, changed = { 0 };
	record_run(&p, 0.01, 0, &base);
	struct cvt_sim *sim = sim_or_fail(&p);
	assert_int_equal(cvt_sim_add_sampler(sim, 0.01, 0, record_point, &changed, NULL), 0);
	cvt_sim_set_next_stop(sim, 5);
	advance_or_fail(sim, 5);
	assert_int_equal(cvt_sim_set(sim, cvt_param_find("ct"), 20, NULL), 0);
	advance_or_fail(sim, p.t_end);
	cvt_sim_flush(sim);
	assert_int_equal(changed.n, base.n);
	/* before 5 the runs are the same: bit for bit up to the last solver step
	 * before 5 (which the stop shortens), to solver accuracy after it */
	for (size_t k = 0; k < 490; k++) {
		assert_memory_equal(changed.pts[k].y, base.pts[k].y, sizeof base.pts[k].y);
		assert_memory_equal(changed.pts[k].ledger, base.pts[k].ledger, sizeof base.pts[k].ledger);
	}
	for (size_t k = 490; k < 500; k++) {
		for (int j = 0; j < CVT_NY_STUDY; j++)
			assert_close(changed.pts[k].y[j], base.pts[k].y[j], 1e-8 * (1 + fabs(base.pts[k].y[j])));
		for (int j = 0; j < CVT_NL_STUDY; j++)
			assert_close(changed.pts[k].ledger[j], base.pts[k].ledger[j],
				     1e-8 * (1 + fabs(base.pts[k].ledger[j])));
	}
	/* the sample at 5 shows the new damping: same state, different torque */
	const struct cvt_point *a = &base.pts[500], *b = &changed.pts[500];
	assert_close(b->t, 5, 0);
	assert_close(b->y[CVT_Y_TWIST], a->y[CVT_Y_TWIST], 1e-8);
	assert_close(b->y[CVT_Y_WV], a->y[CVT_Y_WV], 1e-9);
	assert_close(b->T_s - a->T_s, 15 * a->twist_rate, 1e-7);
	assert_true(fabs(changed.pts[1000].y[CVT_Y_TWIST] - base.pts[1000].y[CVT_Y_TWIST]) > 1e-6);
	recording_free(&base);
	recording_free(&changed);
	cvt_sim_free(sim);
}

static void frame_stepping_equals_one_call(void **state)
{
	(void)state;
	struct cvt_params p;
	cvt_params_default(&p);
	set_or_fail(&p, "load=irregular");
	struct recording one = { 0 }, frames = { 0 };
	record_run(&p, 0.01, 0, &one);
	struct cvt_sim *sim = sim_or_fail(&p);
	assert_int_equal(cvt_sim_add_sampler(sim, 0.01, 0, record_point, &frames, NULL), 0);
	struct cvt_error err;
	for (int f = 1; f * (1.0 / 30) < p.t_end; f++)
		assert_int_equal(cvt_sim_advance(sim, f * (1.0 / 30), 0, &err), 0);
	advance_or_fail(sim, p.t_end);
	cvt_sim_flush(sim);
	/* the same steps, so the same samples bit for bit */
	assert_int_equal(frames.n, one.n);
	for (size_t k = 0; k < one.n; k++)
		assert_memory_equal(frames.pts[k].y, one.pts[k].y, sizeof one.pts[k].y);
	recording_free(&one);
	recording_free(&frames);
	cvt_sim_free(sim);
}

/* A huge damper mid-run switches the segment to BDF and back: the run goes
 * on at a modest cost and the energy balance still closes. */
static void stiff_segment_switches_method(void **state)
{
	(void)state;
	struct cvt_params p;
	cvt_params_default(&p);
	struct cvt_sim *sim = sim_or_fail(&p);
	const struct cvt_param_info *ct = cvt_param_find("ct");
	advance_or_fail(sim, 5);
	assert_int_equal(cvt_sim_set(sim, ct, 1e4, NULL), 0);
	advance_or_fail(sim, 10);
	long stiff_steps = cvt_sim_steps(sim);
	assert_int_equal(cvt_sim_set(sim, ct, 5, NULL), 0);
	advance_or_fail(sim, p.t_end);
	double residual = cvt_sim_energy_residual(sim);
	print_message("ct 5 -> 1e4 -> 5: %ld steps, energy residual %.3g\n", cvt_sim_steps(sim), residual);
	assert_true(stiff_steps < 20000); /* Adams would need ~100000 for those 5 s */
	assert_true(residual < 1e-6);
	cvt_sim_free(sim);
}

static void refuses_bad_commands(void **state)
{
	(void)state;
	struct cvt_params p;
	cvt_params_default(&p);
	struct cvt_sim *sim = sim_or_fail(&p);
	struct cvt_error err;
	assert_int_equal(cvt_sim_set(sim, cvt_param_find("ct"), -1, &err), -1);
	assert_string_equal(err.msg, "ct = -1 is out of range: allowed [0, 10000] N*m*s/rad");
	assert_int_equal(cvt_sim_set(sim, cvt_param_find("ratio_min"), 1.5, &err), -1);
	assert_string_equal(err.msg, "ratio_min = 1.5 exceeds ratio_max = 1");
	assert_int_equal(cvt_sim_ratio(sim, CVT_RATIO, 7, &err), -1);
	assert_string_equal(err.msg, "ratio 7 is out of range: allowed [ratio_min, ratio_max] = [0.1, 1]");
	assert_int_equal(cvt_sim_ratio(sim, CVT_RATIO, 1.5, &err), -1);
	/* after t = 0, ratio0 no longer constrains the range */
	advance_or_fail(sim, 1);
	assert_int_equal(cvt_sim_set(sim, cvt_param_find("ratio_min"), 0.5, &err), 0);
	/* a fixed target must stay inside a narrowed range */
	assert_int_equal(cvt_sim_ratio(sim, CVT_RATIO, 0.6, &err), 0);
	assert_int_equal(cvt_sim_set(sim, cvt_param_find("ratio_min"), 0.7, &err), -1);
	assert_string_equal(err.msg, "ratio_min = 0.7 leaves the ratio target outside the range: "
				     "ratio 0.6 is out of range: allowed [ratio_min, ratio_max] = [0.7, 1]");
	assert_int_equal(cvt_sim_advance(sim, -1, 1, &err), -1);
	assert_close(cvt_sim_params(sim)->ct, 5, 0);
	assert_close(cvt_sim_params(sim)->ratio_min, 0.5, 0);
	cvt_sim_free(sim);
}

/* the step ends the gates see: time and engine rpm, and how many came
 * twice at one instant (a restart's new segment is seen at its root) */
struct curve_ends {
	int n, twice_at_point, at_point[9];
	double t_prev;
};

static const double scooter_points[] = { 1500, 2500, 3500, 4500, 5500, 6500, 7500, 8500, 9500 };

static int see_end(void *ctx, const struct cvt_point *end)
{
	struct curve_ends *e = ctx;
	double rpm = end->y[CVT_Y_WF] * 30 / PI;
	for (int k = 1; k < 8; k++) /* the interior points */
		if (fabs(rpm - scooter_points[k]) <= 1e-6 * scooter_points[k]) {
			e->at_point[k]++;
			if (e->n && end->t == e->t_prev)
				e->twice_at_point++;
		}
	e->t_prev = end->t;
	e->n++;
	return 0;
}

static void ignore(void *ctx, const struct cvt_point *pt)
{
	(void)ctx;
	(void)pt;
}

/* An engine curve's interior points end a step (doc/MODEL.md "Knots of a
 * table": the cubic's second derivative jumps there) but start no segment:
 * the scooter revving free (its shoes held open by F_shoe 10000) through
 * 2500 .. 8500 rpm has a step end on each point, and none seen twice (a
 * restart's new segment is, at its root). */
static void curve_points_end_steps_without_restarts(void **state)
{
	(void)state;
	struct cvt_params p;
	scooter_125(&p);
	set_or_fail(&p, "F_shoe=10000");
	set_or_fail(&p, "t_end=1.5");
	struct cvt_sim *sim = sim_or_fail(&p);
	struct cvt_error err;
	struct curve_ends e = { 0 };
	assert_int_equal(cvt_sim_add_sampler(sim, 1, CVT_SAMPLE_MOTION, ignore, &e, &err), 0);
	assert_int_equal(cvt_sim_gate_sampler(sim, see_end, &err), 0);
	advance_or_fail(sim, p.t_end);
	for (int k = 1; k < 8; k++) {
		print_message("%g rpm: %d step ends\n", scooter_points[k], e.at_point[k]);
		assert_int_equal(e.at_point[k], 1);
	}
	assert_int_equal(e.twice_at_point, 0);
	cvt_sim_free(sim);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(analytic_spring_limit),
		cmocka_unit_test(study_equation_15_holds),
		cmocka_unit_test(energy_ledger_closes),
		cmocka_unit_test(sample_interval_does_not_change_the_run),
		cmocka_unit_test(bumps_are_never_stepped_over),
		cmocka_unit_test(rough_road_floor),
		cmocka_unit_test(flywheel_stalls),
		cmocka_unit_test(efficiency_switch_is_located),
		cmocka_unit_test(same_parameters_same_run),
		cmocka_unit_test(command_applies_exactly_at_its_time),
		cmocka_unit_test(frame_stepping_equals_one_call),
		cmocka_unit_test(stiff_segment_switches_method),
		cmocka_unit_test(refuses_bad_commands),
		cmocka_unit_test(curve_points_end_steps_without_restarts),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
