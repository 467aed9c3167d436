/* Shift friction (doc/MODEL.md "Shift friction and hysteresis"): the cam's
 * wedge with friction, the self-locking refusal, the band on the primary's
 * coordinate, the shift law with the band and the friction's torque. */
#include "cmocka_all.h"
#include <string.h>
#include "cvtbench/core/variator.h"

#define PI 3.14159265358979323846
#define DEG (PI / 180)

/* The reference variator of doc/MODEL.md "The variator's forces law", with
 * the torque cam on and the given friction. */
static int make(struct cvt_variator *v, double F_fric_p, double F_fric_s, double mu_cam,
		struct cvt_error *err)
{
	double a = 0.2, L = cvt_geometry_belt_length(a, 0.020, 0.052);
	struct cvt_variator_spec s = {
		.a = a, .L = L, .alpha = 14 * DEG, .ratio_min = 0.020 / 0.052, .ratio_max = 1.3,
		.n_rollers = 6, .m_roller = 0.013, .r_roller0 = 0.030,
		.phi_0 = 35 * DEG, .phi_1 = 55 * DEG, .ramp_travel = 0.0107,
		.F_s0 = 600, .k_s = 15e3, .r_cam = 0.030, .theta_cam = 40 * DEG, .kappa = 0.5,
		.c_q = 0.3, .k_shift = 0.01, .mu_belt = 0.4,
		.F_fric_p = F_fric_p, .F_fric_s = F_fric_s, .mu_cam = mu_cam,
	};
	return cvt_variator_init(v, &s, err);
}

static struct cvt_variator variator(double F_fric_p, double F_fric_s, double mu_cam)
{
	struct cvt_variator v;
	struct cvt_error err;
	if (make(&v, F_fric_p, F_fric_s, mu_cam, &err) != 0)
		fail_msg("%s", err.msg);
	return v;
}

static double rel(double a, double b)
{
	return fabs(a - b) / fmax(fabs(b), 1e-300);
}

static void cam_follows_the_wedge_with_friction(void **state)
{
	(void)state;
	double T = 25, th = 40 * DEG, P = 0.5 * T / 0.030;
	/* mu_cam = 0: today's kappa max(T_2, 0)/(r tan theta) whatever the
	 * sliding direction, bit for bit */
	struct cvt_variator v0 = variator(0, 0, 0);
	double today = v0.cam_per_torque * T;
	for (int slide = -1; slide <= 1; slide++)
		assert_true(cvt_cam_force(&v0, 0.004, T, slide) == today);
	assert_true(cvt_secondary_force(&v0, 0.004, T) == 600 + 15e3 * 0.004 + today);
	/* mu = 0.1: P / tan(theta - rho) opening, P / tan(theta + rho) closing */
	struct cvt_variator v = variator(0, 0, 0.1);
	double rho = atan(0.1);
	assert_true(rel(cvt_cam_force(&v, 0.004, T, 1), P / tan(th - rho)) < 1e-13);
	assert_true(rel(cvt_cam_force(&v, 0.004, T, -1), P / tan(th + rho)) < 1e-13);
	assert_true(cvt_cam_force(&v, 0.004, T, 0) == v.cam_per_torque * T);
	/* opening needs more than the frictionless wedge, closing gives less */
	assert_true(cvt_cam_force(&v, 0.004, T, 1) > cvt_cam_force(&v, 0.004, T, 0));
	assert_true(cvt_cam_force(&v, 0.004, T, -1) < cvt_cam_force(&v, 0.004, T, 0));
	/* the overrun face carries nothing, so no friction either */
	for (int slide = -1; slide <= 1; slide++) {
		assert_true(cvt_cam_force(&v, 0.004, -T, slide) == 0);
		assert_true(cvt_cam_force(&v, 0.004, 0, slide) == 0);
	}
}

static void self_locking_cam_is_refused(void **state)
{
	(void)state;
	struct cvt_variator v;
	struct cvt_error err;
	assert_int_equal(make(&v, 0, 0, tan(40 * DEG), &err), -1);
	assert_non_null(strstr(err.msg, "mu_cam = "));
	assert_non_null(strstr(err.msg, "allowed [0, tan(theta_cam)) = [0, 0.839"));
	assert_non_null(strstr(err.msg, "self-locks"));
	assert_int_equal(make(&v, 0, 0, 0.9, &err), -1);
	assert_int_equal(make(&v, 0, 0, 0.999 * tan(40 * DEG), &err), 0);
	assert_int_equal(make(&v, -1, 0, 0, &err), -1);
	assert_non_null(strstr(err.msg, "F_fric_p"));
}

/* F_band = F_fric_p + Q (F_fric_s + dF_cam) for each direction, the shift
 * law with the band, and the friction's torque P_f / w_f. */
static void band_and_shift_law(void **state)
{
	(void)state;
	struct cvt_variator v = variator(30, 20, 0.1);
	double i = 0.8, w = 600, T_2 = 25;
	struct cvt_variator_state st;
	assert_int_equal(cvt_variator_eval(&v, i, w, T_2, 10, 1, &st, NULL), 0);
	cvt_variator_band(&v, &st, T_2);
	double cam0 = cvt_cam_force(&v, st.x_s, T_2, 0);
	double up = 30 + st.Q * (20 + cvt_cam_force(&v, st.x_s, T_2, 1) - cam0);
	double down = 30 + st.Q * (20 + cam0 - cvt_cam_force(&v, st.x_s, T_2, -1));
	assert_true(rel(st.F_band_up, up) < 1e-12);
	assert_true(rel(st.F_band_down, down) < 1e-12);
	assert_true(st.F_band_up > st.F_band_down); /* the cam resists opening more */
	/* without the cam's friction both edges are F_fric_p + Q F_fric_s */
	struct cvt_variator vs = variator(30, 20, 0);
	struct cvt_variator_state ss = st;
	cvt_variator_band(&vs, &ss, T_2);
	assert_true(ss.F_band_up == 30 + st.Q * 20 && ss.F_band_down == ss.F_band_up);
	/* stuck or on a stop: no shift, no friction torque */
	assert_true(cvt_shift_rate_band(&v, CVT_STOP_NONE, 0, w, &st) == 0);
	assert_true(cvt_shift_rate_band(&v, CVT_STOP_MIN, 1, w, &st) == 0);
	assert_true(cvt_shift_friction_torque(&v, &st, 0, 0, w) == 0);
	for (int slide = -1; slide <= 1; slide += 2) {
		double band = slide > 0 ? st.F_band_up : -st.F_band_down;
		double di = cvt_shift_rate_band(&v, CVT_STOP_NONE, slide, w, &st);
		assert_true(rel(di, 0.01 * w * (st.F_p - st.F_p_target - band) / st.F_p_target) < 1e-14);
		/* P_f = F_band |x_p'|, x_p' = 2 tan(alpha) (dr_p/di) i' */
		double xp_rate = 2 * tan(14 * DEG) * st.g.drp_dratio * di;
		double T_f = cvt_shift_friction_torque(&v, &st, slide, di, w);
		assert_true(rel(T_f * w, fabs(band) * fabs(xp_rate)) < 1e-14);
		assert_true(T_f * w > 0);
	}
}

/* The mode from scratch: the stops hold until the imbalance beats the band,
 * off them it slides the way it beats it and sticks inside. */
static void mode_from_the_band(void **state)
{
	(void)state;
	struct cvt_variator v = variator(30, 20, 0);
	struct cvt_variator_state st = { 0 };
	st.F_p_target = 1000;
	st.F_band_up = st.F_band_down = 50;
	st.F_hold_up = st.F_hold_down = 50; /* static = kinetic */
	enum cvt_ratio_stop stop;
	int slide;
	double cases[][4] = {
		/* i, F_p, stop, slide */
		{ v.s.ratio_min, 1040, CVT_STOP_MIN, 0 }, { v.s.ratio_min, 1060, CVT_STOP_NONE, 1 },
		{ v.s.ratio_max, 960, CVT_STOP_MAX, 0 }, { v.s.ratio_max, 940, CVT_STOP_NONE, -1 },
		{ 0.8, 1040, CVT_STOP_NONE, 0 }, { 0.8, 960, CVT_STOP_NONE, 0 },
		{ 0.8, 1051, CVT_STOP_NONE, 1 }, { 0.8, 949, CVT_STOP_NONE, -1 },
	};
	for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
		st.F_p = cases[k][1];
		cvt_friction_mode_of(&v, cases[k][0], &st, &stop, &slide);
		assert_int_equal(stop, (int)cases[k][2]);
		assert_int_equal(slide, (int)cases[k][3]);
	}
	/* the events' values: the edges, and on a stop the band to beat */
	double g_stop[2], g[CVT_FRICTION_EV_N];
	st.F_p = 1070;
	cvt_friction_events(&v, CVT_STOP_MIN, 0, v.s.ratio_min, &st, g_stop, g);
	assert_true(g_stop[0] == 20 && g_stop[1] == 1);
	assert_true(g[CVT_FRICTION_EV_SLIDE_UP] == 20 && g[CVT_FRICTION_EV_SLIDE_DOWN] == -120);
	cvt_friction_events(&v, CVT_STOP_NONE, 0, 0.8, &st, g_stop, g);
	assert_true(rel(g_stop[0], 0.8 - v.s.ratio_min) < 1e-15 && rel(g_stop[1], 1.3 - 0.8) < 1e-15);
	/* static friction 1.4 times the kinetic: at rest the ratio leaves at
	 * the wider edges, sliding it sticks at the kinetic ones */
	st.F_hold_up = st.F_hold_down = 70;
	st.F_p = 1060;
	cvt_friction_mode_of(&v, 0.8, &st, &stop, &slide);
	assert_int_equal(slide, 0);
	cvt_friction_mode_of(&v, v.s.ratio_min, &st, &stop, &slide);
	assert_int_equal(stop, CVT_STOP_MIN);
	cvt_friction_events(&v, CVT_STOP_NONE, 0, 0.8, &st, g_stop, g);
	assert_true(g[CVT_FRICTION_EV_SLIDE_UP] == -10);
	cvt_friction_events(&v, CVT_STOP_NONE, 1, 0.8, &st, g_stop, g);
	assert_true(g[CVT_FRICTION_EV_SLIDE_UP] == 10);
	st.F_p = 1071;
	cvt_friction_mode_of(&v, 0.8, &st, &stop, &slide);
	assert_int_equal(slide, 1);
}

/* The static band from fric_static: every friction scaled, the cam's at
 * its static mu; a static mu_cam past tan(theta_cam) refused. */
static void static_band(void **state)
{
	(void)state;
	struct cvt_variator v = variator(30, 20, 0.1), vs = variator(45, 30, 0.15);
	v.s.fric_static = 1.5;
	struct cvt_variator_state st, ss;
	assert_int_equal(cvt_variator_eval(&v, 0.8, 600, 25, 10, 1, &st, NULL), 0);
	ss = st;
	cvt_variator_band(&v, &st, 25);
	cvt_variator_band(&vs, &ss, 25);
	assert_true(rel(st.F_hold_up, ss.F_band_up) < 1e-14 && rel(st.F_hold_down, ss.F_band_down) < 1e-14);
	assert_true(st.F_hold_up > st.F_band_up);
	/* fric_static 1 (or 0, unset): the static edges are the kinetic ones */
	v.s.fric_static = 1;
	cvt_variator_band(&v, &st, 25);
	assert_true(st.F_hold_up == st.F_band_up && st.F_hold_down == st.F_band_down);
	struct cvt_error err;
	double a = 0.2, L = cvt_geometry_belt_length(a, 0.020, 0.052);
	struct cvt_variator_spec s = v.s;
	s.a = a;
	s.L = L;
	s.mu_cam = 0.5;
	s.fric_static = 1.7; /* 0.85 > tan 40 deg = 0.839 */
	assert_int_equal(cvt_variator_init(&v, &s, &err), -1);
	assert_non_null(strstr(err.msg, "fric_static mu_cam = 0.85 is out of range"));
	s.fric_static = 1.6;
	assert_int_equal(cvt_variator_init(&v, &s, &err), 0);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(cam_follows_the_wedge_with_friction),
		cmocka_unit_test(self_locking_cam_is_refused),
		cmocka_unit_test(band_and_shift_law),
		cmocka_unit_test(mode_from_the_band),
		cmocka_unit_test(static_band),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
