/* Variator (doc/MODEL.md "The variator's forces law"): ramp, forces, the reference point, its
 * stability, the roller-mass scaling, belt capacity and the shift law. */
#include "cmocka_all.h"
#include <string.h>
#include "cvtbench/core/variator.h"

#define PI 3.14159265358979323846
#define DEG (PI / 180)
#define RPM (PI / 30)

/* The reference point of doc/MODEL.md "The variator's forces law": L from r_p = 20 mm, r_s = 52 mm at
 * ratio_min, ramp_travel = x_p(1.3), springs only. */
static struct cvt_variator reference(double m_roller, double kappa)
{
	double a = 0.2, L = cvt_geometry_belt_length(a, 0.020, 0.052);
	struct cvt_geometry lo, hi;
	cvt_geometry_solve(a, L, 0.020 / 0.052, &lo, NULL);
	cvt_geometry_solve(a, L, 1.3, &hi, NULL);
	struct cvt_variator_spec s = {
		.a = a, .L = L, .alpha = 14 * DEG, .ratio_min = 0.020 / 0.052, .ratio_max = 1.3,
		.n_rollers = 6, .m_roller = m_roller, .r_roller0 = 0.030,
		.phi_0 = 35 * DEG, .phi_1 = 55 * DEG,
		.ramp_travel = 2 * tan(14 * DEG) * (hi.rp - lo.rp),
		.F_s0 = 600, .k_s = 15e3, .r_cam = 0.030, .theta_cam = 40 * DEG, .kappa = kappa,
		.k_shift = 0.01, .mu_belt = 0.4,
	};
	struct cvt_variator v;
	struct cvt_error err;
	if (cvt_variator_init(&v, &s, &err) != 0)
		fail_msg("%s", err.msg);
	return v;
}

/* The engine speed at which F_p = F_p* at ratio i (F_p ~ w^2 without a
 * primary spring, so one evaluation at w = 1 rad/s gives it). */
static double equilibrium_speed(const struct cvt_variator *v, double i, double T_2)
{
	struct cvt_variator_state st;
	assert_int_equal(cvt_variator_eval(v, i, 1.0, T_2, 0, 1, &st, NULL), 0);
	return sqrt(st.F_p_target / st.F_p);
}

static void reference_point_of_variator_md(void **state)
{
	(void)state;
	struct cvt_variator v = reference(0.013, 0);
	assert_close(v.s.ramp_travel * 1e3, 10.7, 0.05);
	assert_close(v.rp_min, 0.020, 1e-12);
	assert_close(v.rs_max, 0.052, 1e-12);
	/* the first specification: about 3650 rpm at ratio_min, 5700 rpm at 1.3; the
	 * independent evaluation gives 3651.5 and 5700.2 */
	assert_close(equilibrium_speed(&v, v.s.ratio_min, 0) / RPM, 3650, 5);
	assert_close(equilibrium_speed(&v, 1.3, 0) / RPM, 5700, 5);
}

static void equilibrium_is_stable(void **state)
{
	(void)state;
	struct cvt_variator v = reference(0.013, 0.5);
	for (double w = 2000 * RPM; w <= 8000 * RPM; w += 1000 * RPM) {
		double Fp_prev = INFINITY, Fs_prev = -INFINITY;
		for (double i = v.s.ratio_min; i <= 1.3 + 1e-9; i += 0.01) {
			struct cvt_variator_state st;
			assert_int_equal(cvt_variator_eval(&v, i, w, 10, 0, 1, &st, NULL), 0);
			assert_true(st.F_p < Fp_prev);
			assert_true(st.F_p_target > Fs_prev);
			Fp_prev = st.F_p;
			Fs_prev = st.F_p_target;
		}
	}
}

static void equilibrium_speed_scales_as_inverse_root_of_roller_mass(void **state)
{
	(void)state;
	struct cvt_variator light = reference(0.010, 0), heavy = reference(0.040, 0);
	for (double i = 0.4; i <= 1.3; i += 0.1)
		assert_close(equilibrium_speed(&light, i, 0) / equilibrium_speed(&heavy, i, 0), 2, 1e-12);
}

static void torque_cam_shifts_higher_at_full_throttle(void **state)
{
	(void)state;
	struct cvt_variator v = reference(0.013, 0.5);
	for (double i = 0.4; i <= 1.3; i += 0.1)
		assert_true(equilibrium_speed(&v, i, 20) > equilibrium_speed(&v, i, 8));
	/* the cam pushes only while the secondary drives: max(T_2, 0) */
	assert_close(equilibrium_speed(&v, 0.5, -20), equilibrium_speed(&v, 0.5, 0), 1e-12);
	/* more contra-spring preload: higher */
	struct cvt_variator stiff = v;
	stiff.s.F_s0 = 800;
	assert_true(equilibrium_speed(&stiff, 0.7, 10) > equilibrium_speed(&v, 0.7, 10));
}

/* Simpson's rule for the integral of cot(phi(x)) from 0 to x. */
static double integrate_cot(const struct cvt_variator *v, double x)
{
	const int n = 2000;
	double h = x / n, sum = 0;
	for (int k = 0; k <= n; k++) {
		double c = 1 / tan(cvt_ramp_angle(v, k * h));
		sum += c * (k == 0 || k == n ? 1 : k % 2 ? 4 : 2);
	}
	return sum * h / 3;
}

static void roller_radius_is_the_integral_of_cot_phi(void **state)
{
	(void)state;
	struct cvt_variator v = reference(0.013, 0);
	double xmax = v.s.ramp_travel;
	assert_close(cvt_ramp_angle(&v, 0), 35 * DEG, 1e-15);
	assert_close(cvt_ramp_angle(&v, xmax), 55 * DEG, 1e-14);
	assert_close(cvt_ramp_angle(&v, 2 * xmax), 55 * DEG, 1e-14);
	/* beyond the ramp the path stays straight at phi_1 (the straight part's
	 * integral is exact, so Simpson across the corner is split there) */
	for (double x = 0; x <= 1.5 * xmax; x += xmax / 7) {
		double want = 0.030 + (x <= xmax ? integrate_cot(&v, x) :
				       integrate_cot(&v, xmax) + (x - xmax) / tan(55 * DEG));
		assert_close(cvt_ramp_radius(&v, x), want, 1e-12);
	}
	/* doc/MODEL.md's closed form on the ramp */
	double k = v.k_ramp;
	assert_close(cvt_ramp_radius(&v, 0.006),
		     0.030 + log(sin(35 * DEG + k * 0.006) / sin(35 * DEG)) / k, 1e-15);
	/* k = 0: a straight ramp, r_r0 + x cot phi_0; a tiny k agrees with it */
	struct cvt_variator flat = v;
	flat.s.phi_1 = flat.s.phi_0;
	flat.k_ramp = 0;
	assert_close(cvt_ramp_radius(&flat, 0.008), 0.030 + 0.008 / tan(35 * DEG), 1e-15);
	struct cvt_variator tiny = v;
	tiny.k_ramp = 1e-9;
	assert_close(cvt_ramp_radius(&tiny, 0.008), cvt_ramp_radius(&flat, 0.008), 1e-13);
}

static void forces_and_belt_capacity_match_the_formulas(void **state)
{
	(void)state;
	struct cvt_variator v = reference(0.013, 0.5);
	v.s.F_p0 = 50;
	v.s.k_p = 2e3;
	v.s.c_q = 0.2;
	double i = 0.8, w = 6000 * RPM, T2 = 15, Tp = 14;
	struct cvt_variator_state st;
	assert_int_equal(cvt_variator_eval(&v, i, w, T2, Tp, 1, &st, NULL), 0);
	struct cvt_geometry g;
	cvt_geometry_solve(v.s.a, v.s.L, i, &g, NULL);
	double xp = 2 * tan(14 * DEG) * (g.rp - 0.020), xs = 2 * tan(14 * DEG) * (0.052 - g.rs);
	assert_close(st.x_p, xp, 1e-15);
	assert_close(st.x_s, xs, 1e-15);
	double phi = 35 * DEG + v.k_ramp * xp;
	double rr = 0.030 + log(sin(phi) / sin(35 * DEG)) / v.k_ramp;
	assert_close(st.r_roller, rr, 1e-15);
	double Fp = 6 * 0.013 * w * w * rr / tan(phi) - (50 + 2e3 * xp);
	assert_close(st.F_p, Fp, 1e-9);
	double Fs = 600 + 15e3 * xs + 0.5 * 15 / (0.030 * tan(40 * DEG));
	assert_close(st.F_s, Fs, 1e-10);
	double cap2 = 2 * 0.4 * Fs * g.rs / cos(14 * DEG);
	assert_close(st.T_cap2, cap2, 1e-12);
	double Q = g.wrap_p / g.wrap_s * (1 + 0.2 * 15 / cap2);
	assert_close(st.F_p_target, Q * Fs, 1e-10);
	double cap1 = 2 * 0.4 * Fp * g.rp / cos(14 * DEG);
	assert_close(st.T_cap1, cap1, 1e-10);
	assert_close(st.belt_use, fmax(14 / cap1, 15 / cap2), 1e-14);
	/* re-evaluating at another torque gives what a full evaluation gives */
	struct cvt_variator_state full, re = st;
	cvt_variator_eval(&v, i, w, 25, 20, 1, &full, NULL);
	cvt_variator_retorque(&v, &re, 25, 20, 1);
	assert_close(re.F_s, full.F_s, 0);
	assert_close(re.F_p_target, full.F_p_target, 0);
	assert_close(re.belt_use, full.belt_use, 0);
	/* schedule law: F_1 = F_p*, and m_r,eq holds the ratio: put it in and
	 * F_p = F_p* comes out */
	assert_int_equal(cvt_variator_eval(&v, i, w, T2, Tp, 0, &st, NULL), 0);
	assert_close(st.T_cap1, 2 * 0.4 * st.F_p_target * g.rp / cos(14 * DEG), 1e-10);
	struct cvt_variator eq = v;
	eq.s.m_roller = st.m_roller_eq;
	struct cvt_variator_state se;
	cvt_variator_eval(&eq, i, w, T2, Tp, 0, &se, NULL);
	assert_close(se.F_p, se.F_p_target, 1e-9);
}

static void shift_law_and_its_stops(void **state)
{
	(void)state;
	struct cvt_variator v = reference(0.013, 0.5);
	double w = 600;
	assert_close(cvt_shift_rate(&v, CVT_STOP_NONE, w, 1100, 1000), 0.01 * 600 * 0.1, 1e-15);
	assert_close(cvt_shift_rate(&v, CVT_STOP_NONE, -w, 900, 1000), -0.01 * 600 * 0.1, 1e-15);
	assert_close(cvt_shift_rate(&v, CVT_STOP_NONE, w, 0.5, 0.2), 0.01 * 600 * 0.3, 1e-15); /* 1 N floor */
	assert_close(cvt_shift_rate(&v, CVT_STOP_MIN, w, 900, 1000), 0, 0);
	assert_close(cvt_shift_rate(&v, CVT_STOP_MAX, w, 1100, 1000), 0, 0);

	double lo = v.s.ratio_min, hi = v.s.ratio_max;
	assert_int_equal(cvt_ratio_stop_of(&v, lo, 900, 1000), CVT_STOP_MIN);
	assert_int_equal(cvt_ratio_stop_of(&v, lo, 1100, 1000), CVT_STOP_NONE);
	assert_int_equal(cvt_ratio_stop_of(&v, hi, 1100, 1000), CVT_STOP_MAX);
	assert_int_equal(cvt_ratio_stop_of(&v, hi, 900, 1000), CVT_STOP_NONE);
	assert_int_equal(cvt_ratio_stop_of(&v, 0.7, 900, 1000), CVT_STOP_NONE);

	double g[CVT_VARIATOR_EV_N];
	cvt_variator_events(&v, CVT_STOP_NONE, 0.5, 1000, 1000, 12, g);
	assert_close(g[CVT_VARIATOR_EV_STOP_MIN], 0.5 - lo, 1e-15);
	assert_close(g[CVT_VARIATOR_EV_STOP_MAX], hi - 0.5, 1e-15);
	assert_close(g[CVT_VARIATOR_EV_CAM], 12, 0);
	cvt_variator_events(&v, CVT_STOP_MIN, lo, 990, 1000, -3, g);
	assert_close(g[CVT_VARIATOR_EV_STOP_MIN], -10, 1e-12);   /* rises through 0 to leave */
	assert_true(g[CVT_VARIATOR_EV_STOP_MAX] > 0);
	assert_close(g[CVT_VARIATOR_EV_CAM], -3, 0);
	cvt_variator_events(&v, CVT_STOP_MAX, hi, 1010, 1000, 0, g);
	assert_close(g[CVT_VARIATOR_EV_STOP_MAX], -10, 1e-12);
	v.s.kappa = 0;
	cvt_variator_events(&v, CVT_STOP_NONE, 0.5, 1000, 1000, 12, g);
	assert_close(g[CVT_VARIATOR_EV_CAM], 1, 0);
}

static void refuses_bad_specs(void **state)
{
	(void)state;
	struct cvt_variator v = reference(0.013, 0.5), out;
	struct cvt_error err;
	struct cvt_variator_spec s = v.s;
	s.phi_1 = 95 * DEG;
	assert_int_equal(cvt_variator_init(&out, &s, &err), -1);
	assert_non_null(strstr(err.msg, "ramp angles"));
	s = v.s;
	s.L = 3.0;  /* too long to stay on the pulleys */
	assert_int_equal(cvt_variator_init(&out, &s, &err), -1);
	assert_non_null(strstr(err.msg, "cannot reach"));
	s = v.s;
	s.ratio_max = s.ratio_min;
	assert_int_equal(cvt_variator_init(&out, &s, &err), -1);
	assert_non_null(strstr(err.msg, "ratio range"));
	s = v.s;
	s.m_roller = 0;
	assert_int_equal(cvt_variator_init(&out, &s, &err), -1);
	assert_non_null(strstr(err.msg, "rollers"));
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(reference_point_of_variator_md),
		cmocka_unit_test(equilibrium_is_stable),
		cmocka_unit_test(equilibrium_speed_scales_as_inverse_root_of_roller_mass),
		cmocka_unit_test(torque_cam_shifts_higher_at_full_throttle),
		cmocka_unit_test(roller_radius_is_the_integral_of_cot_phi),
		cmocka_unit_test(forces_and_belt_capacity_match_the_formulas),
		cmocka_unit_test(shift_law_and_its_stops),
		cmocka_unit_test(refuses_bad_specs),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
