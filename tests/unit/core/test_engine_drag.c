/*
 * The engine's motoring torque and its speed governor (doc/MODEL.md
 * "Motoring torque and engine braking", "Speed governor") against
 * references computed here: a coast-down at a closed throttle follows the
 * ODE of T_mot alone (solved analytically for a linear T_mot) and its
 * engine work is the integral of -T_mot w (Simpson's rule on the analytic
 * solution); a governed engine at constant load sits on the droop line.
 */
#include "cmocka_all.h"
#include "simtest.h"
#include "cvtbench/core/channels.h"

#include <math.h>

#define PI 3.14159265358979323846
#define RPM (2 * PI / 60)

/* The schedule law at a fixed ratio, no clutch, no road load, no other
 * loss: the drive line is the flywheel and the vehicle, rigid but for the
 * stiff spring. */
static void bare_drive(struct cvt_params *p)
{
	static const char *const sets[] = {
		"ratio0=0.1", "ratio_min=0.1", "ratio_max=0.1", "eta=1", "bf=0", "crr=0", "cd=0",
		"grade=0", "Jf=0.05", "Jv=0.001", "kt=1e5", "ct=2", "k_gov=0", "throttle=0",
	};
	static const double rpm[] = { 0, 9000 }, nm[] = { 10, 10 };
	cvt_params_default(p);
	for (size_t k = 0; k < sizeof sets / sizeof sets[0]; k++)
		set_or_fail(p, sets[k]);
	struct cvt_error err;
	if (cvt_params_set_curve(p, rpm, nm, 2, &err))
		fail_msg("curve: %s", err.msg);
	set_or_fail(p, "engine=curve");
}

/* T_mot = a + b w through two points (the cubic of two points is the
 * straight line exactly), wide enough that w never leaves them */
#define DRAG_A 1.0  /* N*m at 0 rpm */
#define DRAG_B 0.01 /* N*m*s/rad */

static void set_linear_drag(struct cvt_params *p)
{
	double rpm[] = { 0, 3000 };
	double nm[] = { DRAG_A, DRAG_A + DRAG_B * 3000 * RPM };
	struct cvt_error err;
	if (cvt_params_set_drag(p, rpm, nm, 2, &err))
		fail_msg("drag: %s", err.msg);
}

/* J w' = -(a + b w): w(t) = (w0 + a/b) exp(-b t / J) - a/b */
static double coast_speed(double J, double w0, double t)
{
	return (w0 + DRAG_A / DRAG_B) * exp(-DRAG_B * t / J) - DRAG_A / DRAG_B;
}

static void coast_down_follows_the_motoring_ode(void **state)
{
	(void)state;
	struct cvt_params p;
	bare_drive(&p);
	set_linear_drag(&p);
	set_or_fail(&p, "t_end=5");
	struct cvt_error err;
	if (cvt_params_validate(&p, &err))
		fail_msg("%s", err.msg);
	/* the vehicle rides on the flywheel through the ratio: J = Jf + i^2 Jv */
	double J = p.Jf + p.ratio0 * p.ratio0 * p.Jv, w0 = p.w0;
	struct recording r = { 0 };
	record_run(&p, 0.01, 0, &r);
	assert_true(r.n > 400);
	double worst = 0, worst_work = 0;
	for (size_t n = 1; n < r.n; n++) {
		const struct cvt_point *pt = &r.pts[n];
		double t = pt->t, w = coast_speed(J, w0, t);
		worst = fmax(worst, fabs(pt->y[CVT_Y_WF] - w) / w);
		/* T_e = -T_mot at a closed plate without a governor */
		assert_true(fabs(pt->T_e + (DRAG_A + DRAG_B * pt->y[CVT_Y_WF])) < 1e-12);
		if (n % 50)
			continue;
		/* -int T_mot w dt by Simpson's rule on the analytic w(t) */
		int N = 2000;
		double h = t / N, sum = 0;
		for (int k = 0; k <= N; k++) {
			double wk = coast_speed(J, w0, k * h);
			double f = -(DRAG_A + DRAG_B * wk) * wk;
			sum += f * (k == 0 || k == N ? 1 : k % 2 ? 4 : 2);
		}
		double work = sum * h / 3;
		worst_work = fmax(worst_work, fabs(pt->ledger[CVT_L_ENGINE] - work) / fabs(work));
	}
	print_message("coast-down: worst |w - w_ref|/w_ref %.3g, engine work %.3g (rtol %g)\n", worst,
		      worst_work, p.rtol);
	/* the speed fell by a sixth: the drag did something */
	assert_true(r.pts[r.n - 1].y[CVT_Y_WF] < 0.85 * w0);
	assert_true(worst < 10 * p.rtol);
	assert_true(worst_work < 10 * p.rtol);
	/* braking is engine work out */
	assert_true(r.pts[r.n - 1].ledger[CVT_L_ENGINE] < 0);
	recording_free(&r);
}

/* No drag curve: the torque is the one before motoring, bit for bit; with
 * one, T = plate T_wot - (1 - plate L) T_mot at every plate and speed. */
static void plate_torque_is_the_combination(void **state)
{
	(void)state;
	struct cvt_params p;
	bare_drive(&p);
	double rpm[] = { 1500, 5000, 9000 }, nm[] = { 6, 9, 7 };
	struct cvt_error err;
	assert_int_equal(cvt_params_set_curve(&p, rpm, nm, 3, &err), 0);
	struct cvt_throttle_spec th;
	cvt_params_throttle_spec(&p, &th);
	assert_null(th.drag);
	for (double n = 0; n < 9400; n += 37) {
		double w = n * RPM;
		for (double plate = 0; plate <= 1; plate += 0.125)
			assert_true(cvt_engine_plate_torque(&p.curve, &th, plate, w) ==
				    plate * cvt_engine_curve_torque(&p.curve, w));
	}
	double drpm[] = { 1000, 4000, 8000 }, dnm[] = { 0.5, 1.2, 2.5 };
	assert_int_equal(cvt_params_set_drag(&p, drpm, dnm, 3, &err), 0);
	cvt_params_throttle_spec(&p, &th);
	assert_non_null(th.drag);
	for (double n = 0; n < 9400; n += 37) {
		double w = n * RPM;
		double L = n <= 9000 ? 1 : fmax(0, 1 - (w - 9000 * RPM) / p.w_cut_band);
		double T_mot = cvt_engine_drag_torque(&p.drag, w);
		/* held at its ends outside the points */
		if (n <= 1000)
			assert_true(T_mot == 0.5);
		if (n >= 8000)
			assert_true(T_mot == 2.5);
		for (double plate = 0; plate <= 1; plate += 0.125) {
			double want = plate * cvt_engine_curve_torque(&p.curve, w) - (1 - plate * L) * T_mot;
			assert_true(fabs(cvt_engine_plate_torque(&p.curve, &th, plate, w) - want) < 1e-12);
		}
	}
	/* its messages name it */
	double bad[] = { 2000, 1000 };
	assert_int_equal(cvt_params_set_drag(&p, bad, dnm, 2, &err), -1);
	assert_non_null(strstr(err.msg, "engine_drag point 2"));
}

/* A governed engine at full driver throttle against a constant load (a
 * grade, nothing else) settles where g T_wot - (1 - g) T_mot = T_L and
 * n = n_g (1 - delta g) (flat curves make g* the only speed dependence). */
static void governed_speed_sits_on_the_droop_line(void **state)
{
	(void)state;
	struct cvt_params p;
	bare_drive(&p);
	static const char *const sets[] = {
		"throttle=1", "k_gov=5", "n_idle=1000", "Jf=0.7", "Jv=7.5", "kt=3000", "ct=30",
		"gov_rpm=3000", "gov_droop=0.1", "gov_tau=0.2", "grade=5", "t_end=40",
	};
	for (size_t k = 0; k < sizeof sets / sizeof sets[0]; k++)
		set_or_fail(&p, sets[k]);
	double rpm[] = { 0, 9000 }, nm[] = { 1.5, 1.5 };
	struct cvt_error err;
	assert_int_equal(cvt_params_set_drag(&p, rpm, nm, 2, &err), 0);
	if (cvt_params_validate(&p, &err))
		fail_msg("%s", err.msg);
	double T_grade = p.mass * CVT_GRAVITY * sin(atan(p.grade)) * p.rw;
	double T_L = p.ratio0 * T_grade; /* eta = 1, final_drive = 1 */
	double g = (T_L + 1.5) / (10 + 1.5);
	assert_true(g > 0.2 && g < 0.8);
	double n_want = 3000 * (1 - 0.1 * g);
	struct recording r = { 0 };
	record_run(&p, 1, 0, &r);
	const struct cvt_point *end = &r.pts[r.n - 1];
	double n = end->y[CVT_Y_WF] / RPM;
	int k = cvt_channel_find("gov_throttle");
	assert_true(k >= 0);
	double g_run = cvt_channel_value(&cvt_channel_table(NULL)[k], end);
	print_message("governed: n %.6f rpm, droop line %.6f rpm, g %.9f (load's %.9f)\n", n, n_want,
		      g_run, g);
	assert_true(fabs(n - n_want) / n_want < 0.005);
	/* and the plate on the line through the run's own speed */
	assert_true(fabs(n - 3000 * (1 - 0.1 * g_run)) / n < 1e-6);
	/* it governs: the driver asks for full throttle */
	assert_true(g_run < 0.9);
	/* the ledger closes with the governor's state and the drag */
	recording_free(&r);
	struct cvt_sim *sim = sim_or_fail(&p);
	advance_or_fail(sim, p.t_end);
	assert_true(cvt_sim_energy_residual(sim) <= 1e-8);
	cvt_sim_free(sim);
}

/* gov_rpm = 0 leaves the state vector as it was; 0 against non-zero is a
 * structural change, other values are live. */
static void governor_state_only_when_on(void **state)
{
	(void)state;
	struct cvt_params p;
	bare_drive(&p);
	struct cvt_model m;
	cvt_model_init(&m, &p);
	int ny = m.nmotion;
	assert_int_equal(cvt_model_find_state(&m, "gov_plate"), -1);
	set_or_fail(&p, "gov_rpm=5000");
	cvt_model_init(&m, &p);
	assert_int_equal(m.nmotion, ny + 1);
	assert_true(cvt_model_find_state(&m, "gov_plate") >= 0);
	struct cvt_params next = p;
	set_or_fail(&next, "gov_rpm=4000");
	assert_int_equal(cvt_params_structure_change(&p, &next, NULL), CVT_PARAM_LIVE);
	set_or_fail(&next, "gov_rpm=0");
	assert_int_equal(cvt_params_structure_change(&p, &next, NULL), CVT_PARAM_PARTS);
	/* below n_idle the two governors would fight: refused */
	set_or_fail(&p, "n_idle=4900");
	struct cvt_error err;
	assert_int_equal(cvt_params_validate(&p, &err), -1);
	assert_non_null(strstr(err.msg, "n_idle"));
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(plate_torque_is_the_combination),
		cmocka_unit_test(coast_down_follows_the_motoring_ode),
		cmocka_unit_test(governed_speed_sits_on_the_droop_line),
		cmocka_unit_test(governor_state_only_when_on),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
