/*
 * The variator's profiles (doc/MODEL.md "Ramp, flyweight and helix
 * profiles"): a straight ramp given as a table is the two-angle ramp with
 * phi_0 = phi_1; the flyweight arm's thrust is its virtual work (the
 * centrifugal potential's slope) and its geometry the flat ramp's closed
 * form; a torsion spring through a straight helix is a preload and a rate;
 * the whole run with it is the run with those linear springs.
 */
#include "cmocka_all.h"
#include "simtest.h"
#include "cvtbench/core/variator.h"
#include "cvtbench/core/params.h"
#include "cvtbench/core/components.h"

#include <math.h>
#include <string.h>

#define PI 3.14159265358979323846
#define DEG (PI / 180)
#define RPM (PI / 30)

static double rel(double a, double b)
{
	return fabs(a - b) / fmax(fabs(b), 1e-300);
}

/* The reference point of doc/MODEL.md "The variator's forces law" with a
 * straight ramp at phi. */
static struct cvt_variator_spec spec(double phi)
{
	double a = 0.2, L = cvt_geometry_belt_length(a, 0.020, 0.052);
	struct cvt_variator_spec s = {
		.a = a, .L = L, .alpha = 14 * DEG, .ratio_min = 0.020 / 0.052, .ratio_max = 1.3,
		.n_rollers = 6, .m_roller = 0.013, .r_roller0 = 0.030, .phi_0 = phi, .phi_1 = phi,
		.ramp_travel = 0.0107, .F_s0 = 600, .k_s = 15e3, .r_cam = 0.030, .theta_cam = 40 * DEG,
		.kappa = 0.5, .k_shift = 0.01, .mu_belt = 0.4,
	};
	return s;
}

static struct cvt_variator made(const struct cvt_variator_spec *s)
{
	struct cvt_variator v;
	struct cvt_error err;
	if (cvt_variator_init(&v, s, &err))
		fail_msg("%s", err.msg);
	return v;
}

static struct cvt_pchip table(const double *x, const double *y, int n)
{
	struct cvt_pchip t;
	struct cvt_error err;
	if (cvt_pchip_init(&t, x, y, n, "table", &err))
		fail_msg("%s", err.msg);
	return t;
}

static void straight_ramp_table_is_phi0_equal_phi1(void **state)
{
	(void)state;
	double phi = 40 * DEG;
	struct cvt_variator_spec s = spec(phi);
	struct cvt_variator angles = made(&s);
	/* five points on the straight path r_r0 + x cot phi, inside the travel */
	double x[5], r[5];
	for (int k = 0; k < 5; k++) {
		x[k] = 0.002 + 0.002 * k;
		r[k] = s.r_roller0 + x[k] / tan(phi);
	}
	s.ramp_profile = table(x, r, 5);
	struct cvt_variator tabled = made(&s);
	assert_true(tabled.profiled_primary);
	double worst = 0;
	for (double i = s.ratio_min; i <= s.ratio_max; i += 0.01) {
		for (double w = 2000 * RPM; w <= 8000 * RPM; w += 1500 * RPM) {
			struct cvt_variator_state a, b;
			assert_int_equal(cvt_variator_eval(&angles, i, w, 20, 10, 1, &a, NULL), 0);
			assert_int_equal(cvt_variator_eval(&tabled, i, w, 20, 10, 1, &b, NULL), 0);
			worst = fmax(worst, rel(b.F_p, a.F_p));
			worst = fmax(worst, rel(b.r_roller, a.r_roller));
			worst = fmax(worst, rel(b.m_roller_eq, a.m_roller_eq));
			worst = fmax(worst, rel(cvt_primary_force(&tabled, w, a.x_p), cvt_primary_force(&angles, w, a.x_p)));
		}
	}
	print_message("straight ramp table against phi_0 = phi_1: worst relative %.3g\n", worst);
	assert_true(worst < 1e-9);
	/* beyond the table's ends the path goes on straight */
	double r0, d0;
	cvt_primary_lever(&tabled, -0.001, &r0, &d0);
	assert_true(rel(r0, s.r_roller0 - 0.001 / tan(phi)) < 1e-12);
	assert_true(rel(d0, 1 / tan(phi)) < 1e-12);
}

/* A Baja-like arm: pivot at 60 mm, arm 30 mm, roller 5 mm, on a ramp rising
 * 6 mm toward the sheave between radii 30 and 75 mm. */
static struct cvt_variator_spec flyweight(const double *hq, const double *hh, int n, double pivot_z)
{
	struct cvt_variator_spec s = spec(40 * DEG);
	s.primary = CVT_PRIMARY_FLYWEIGHT;
	s.n_fly = 3;
	s.m_fly = 0.075;
	s.fly_pivot_r = 0.060;
	s.fly_arm = 0.030;
	s.fly_roller_r = 0.005;
	s.fly_pivot_z = pivot_z;
	s.fly_ramp = table(hq, hh, n);
	return s;
}

static void flyweight_thrust_is_its_virtual_work(void **state)
{
	(void)state;
	static const double q[] = { 0.030, 0.045, 0.060, 0.075 }, h[] = { 0, 0.003, 0.005, 0.006 };
	struct cvt_variator_spec s = flyweight(q, h, 4, 0.026);
	struct cvt_variator v = made(&s);
	double w = 3000 * RPM, nm = s.n_fly * s.m_fly, worst = 0, worst_cache = 0;
	for (double x = 0; x <= v.xp_max; x += v.xp_max / 37) {
		/* U(x) = -1/2 n m w^2 r(x)^2, r from the geometry solved afresh */
		double hx = 1e-7, rp, rm, d, psi;
		assert_int_equal(cvt_flyweight_solve(&v, x + hx, &rp, &d, &psi), 0);
		assert_int_equal(cvt_flyweight_solve(&v, x - hx, &rm, &d, &psi), 0);
		double Up = -0.5 * nm * w * w * rp * rp, Um = -0.5 * nm * w * w * rm * rm;
		double F_vw = -(Up - Um) / (2 * hx);
		double F = cvt_primary_force(&v, w, x); /* no primary spring */
		worst = fmax(worst, rel(F, F_vw));
		/* the cache and its correction against the solve */
		double r, dr, r_s, dr_s;
		cvt_primary_lever(&v, x, &r, &dr);
		assert_int_equal(cvt_flyweight_solve(&v, x, &r_s, &dr_s, &psi), 0);
		worst_cache = fmax(worst_cache, fmax(rel(r, r_s), rel(dr, dr_s)));
		assert_true(psi > 0 && psi < PI / 2);
	}
	print_message("flyweight: thrust against the potential's slope %.3g, cache against the solve %.3g\n",
		      worst, worst_cache);
	assert_true(worst < 1e-8);
	assert_true(worst_cache < 1e-12);
}

static void flyweight_on_a_flat_ramp_is_the_closed_form(void **state)
{
	(void)state;
	/* h = 0: the roller's centre at z = rho, sin psi = (x + z_v - rho)/l,
	 * r = r_v - l cos psi, dr/dx = tan psi */
	static const double q[] = { 0.020, 0.080 }, h[] = { 0, 0 };
	struct cvt_variator_spec s = flyweight(q, h, 2, 0.020);
	struct cvt_variator v = made(&s);
	for (double x = 0; x <= v.xp_max; x += v.xp_max / 11) {
		double sn = (x + s.fly_pivot_z - s.fly_roller_r) / s.fly_arm, psi = asin(sn);
		double r, dr;
		cvt_primary_lever(&v, x, &r, &dr);
		assert_true(rel(r, s.fly_pivot_r - s.fly_arm * cos(psi)) < 1e-12);
		assert_true(rel(dr, tan(psi)) < 1e-12);
	}
}

static void flyweight_refuses_a_geometry_that_misses_the_travel(void **state)
{
	(void)state;
	static const double q[] = { 0.020, 0.080 }, h[] = { 0, 0 };
	/* the pivot too far from the ramp: the arm cannot reach it */
	struct cvt_variator_spec s = flyweight(q, h, 2, 0.060);
	struct cvt_variator v;
	struct cvt_error err;
	assert_int_equal(cvt_variator_init(&v, &s, &err), -1);
	assert_non_null(strstr(err.msg, "flyweight"));
}

static void torsion_spring_through_a_straight_helix_is_preload_and_rate(void **state)
{
	(void)state;
	struct cvt_variator_spec s = spec(40 * DEG);
	s.k_torsion = 0.05 / DEG; /* 0.05 N*m/deg */
	s.torsion_preload = 90 * DEG;
	s.kappa = 0;
	double rt = s.r_cam * tan(s.theta_cam);
	for (int tabled = 0; tabled < 2; tabled++) {
		if (tabled) {
			double x[] = { 0, 0.004, 0.012 }, th[] = { s.theta_cam, s.theta_cam, s.theta_cam };
			s.helix = table(x, th, 3);
		}
		struct cvt_variator v = made(&s);
		double worst = 0;
		for (double x = 0; x <= v.xs_max; x += v.xs_max / 50) {
			double expect = s.k_torsion * s.torsion_preload / rt + s.k_torsion / (rt * rt) * x;
			worst = fmax(worst, rel(cvt_torsion_force(&v, x), expect));
			worst = fmax(worst, rel(cvt_secondary_force(&v, x, 30) - (s.F_s0 + s.k_s * x), expect));
		}
		print_message("torsion spring, %s helix: worst relative %.3g\n", tabled ? "tabled" : "constant", worst);
		assert_true(worst < 1e-12);
	}
}

static void progressive_helix_clamps_harder_where_it_is_steeper(void **state)
{
	(void)state;
	/* the helix angle falls from 45 to 30 deg: the cam's thrust per torque
	 * 1/(r tan theta) grows with the travel, and the twist's rate too */
	struct cvt_variator_spec s = spec(40 * DEG);
	double x[] = { 0, 0.006, 0.012 }, th[] = { 45 * DEG, 38 * DEG, 30 * DEG };
	s.helix = table(x, th, 3);
	s.F_s0 = s.k_s = 0;
	struct cvt_variator v = made(&s);
	double T = 20, lo = cvt_secondary_force(&v, 0, T), hi = cvt_secondary_force(&v, 0.012, T);
	assert_true(rel(lo, s.kappa * T / (s.r_cam * tan(45 * DEG))) < 1e-12);
	assert_true(rel(hi, s.kappa * T / (s.r_cam * tan(30 * DEG))) < 1e-12);
	assert_true(rel(cvt_helix_angle(&v, 0.020), 30 * DEG) < 1e-15); /* held beyond its end */
	/* with a torsion spring, its twist is the integral of 1/(r tan theta) */
	s.k_torsion = 1;
	s.torsion_preload = 0;
	s.kappa = 0;
	v = made(&s);
	double phi = 0, n = 20000;
	for (int k = 0; k < n; k++) { /* midpoint rule */
		double xm = 0.009 * (k + 0.5) / n;
		phi += 0.009 / n / (s.r_cam * tan(cvt_helix_angle(&v, xm)));
	}
	double expect = phi / (s.r_cam * tan(cvt_helix_angle(&v, 0.009)));
	print_message("progressive helix's twist: relative %.3g\n", rel(cvt_torsion_force(&v, 0.009), expect));
	assert_true(rel(cvt_torsion_force(&v, 0.009), expect) < 1e-7);
}

/* The 125 cc scooter of the mechanical tests, shortened, at a tight rtol. */
static void scooter(struct cvt_params *p)
{
	scooter_125(p);
	set_or_fail(p, "t_end=12");
	set_or_fail(p, "rtol=1e-10");
}

static void torsion_run_is_the_linear_springs_run(void **state)
{
	(void)state;
	/* the contra spring's 750 N and 15 N/mm split: half stays a compression
	 * spring, half is a torsion spring whose preload and rate through the
	 * helix are the other half */
	struct cvt_params lin, tor;
	scooter(&lin);
	tor = lin;
	double rt = param_si(&lin, "r_cam") * tan(param_si(&lin, "theta_cam"));
	double k_s = param_si(&lin, "k_s"), F_s0 = param_si(&lin, "F_s0");
	double k_theta = 0.5 * k_s * rt * rt, theta0 = 0.5 * F_s0 * rt / k_theta;
	param_si_set(&tor, "F_s0", 0.5 * F_s0);
	param_si_set(&tor, "k_s", 0.5 * k_s);
	param_si_set(&tor, "k_torsion", k_theta);
	param_si_set(&tor, "torsion_preload", theta0);
	struct cvt_error err;
	if (cvt_params_validate(&lin, &err) || cvt_params_validate(&tor, &err))
		fail_msg("%s", err.msg);
	struct recording a = { 0 }, b = { 0 };
	record_run(&lin, 0.05, 0, &a);
	record_run(&tor, 0.05, 0, &b);
	assert_int_equal(a.n, b.n);
	double worst = 0, top = 0;
	for (size_t k = 0; k < a.n; k++) {
		top = fmax(top, a.pts[k].ratio);
		worst = fmax(worst, rel(b.pts[k].y[CVT_Y_WF], a.pts[k].y[CVT_Y_WF]));
		worst = fmax(worst, rel(b.pts[k].ratio, a.pts[k].ratio));
		worst = fmax(worst, rel(b.pts[k].v, fmax(a.pts[k].v, 1e-3)) * (a.pts[k].v > 1e-3));
	}
	print_message("torsion against linear springs: worst relative %.3g over %zu samples (rtol %g)\n", worst,
		      a.n, lin.rtol);
	assert_true(worst < 10 * lin.rtol);
	assert_true(top > lin.ratio_min + 0.3); /* it shifted: the springs held the ratio against the rollers */
	recording_free(&a);
	recording_free(&b);
}

/* The channels of a launch with the flyweight and a torsion spring against
 * the geometry and the formula. */
static void profile_channels_match_the_geometry(void **state)
{
	(void)state;
	struct cvt_params p;
	scooter(&p);
	static const char *const sets[] = { "primary=flyweight", "m_fly=20", "fly_pivot_z=26", "k_torsion=0.3",
					    "torsion_preload=60", "F_s0=400", "t_end=6" };
	for (size_t k = 0; k < sizeof sets / sizeof sets[0]; k++)
		set_or_fail(&p, sets[k]);
	double q[] = { 30, 45, 60, 75 }, h[] = { 0, 3, 5, 6 };
	struct cvt_error err;
	if (cvt_params_set_points(&p, CVT_POINTS_FLY_RAMP, q, h, 4, &err) || cvt_params_validate(&p, &err))
		fail_msg("%s", err.msg);
	struct cvt_variator_spec vs;
	cvt_params_variator_spec(&p, &vs);
	struct cvt_variator v = made(&vs);
	struct recording r = { 0 };
	record_run(&p, 0.1, 0, &r);
	double rt = vs.r_cam * tan(vs.theta_cam), worst = 0, top = 0;
	int seen = 0;
	for (size_t k = 0; k < r.n; k++) {
		/* the channels, in mm, deg and N */
		const struct cvt_point *pt = &r.pts[k];
		double x_p = point_channel(pt, "x_p") * 1e-3, x_s = point_channel(pt, "x_s") * 1e-3;
		if (isnan(x_p))
			continue;
		double rs, d, psi;
		assert_int_equal(cvt_flyweight_solve(&v, x_p, &rs, &d, &psi), 0);
		worst = fmax(worst, fabs(point_channel(pt, "psi_fly") * DEG - psi));
		worst = fmax(worst, rel(point_channel(pt, "F_torsion"), vs.k_torsion * (vs.torsion_preload + x_s / rt) / rt));
		top = fmax(top, x_p);
		seen++;
	}
	print_message("profile channels: worst %.3g over %d samples, x_p up to %.3g mm\n", worst, seen, top * 1e3);
	assert_true(seen > 50);
	assert_true(top > 0.5 * v.xp_max);
	assert_true(worst < 1e-9);
	recording_free(&r);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(straight_ramp_table_is_phi0_equal_phi1),
		cmocka_unit_test(flyweight_thrust_is_its_virtual_work),
		cmocka_unit_test(flyweight_on_a_flat_ramp_is_the_closed_form),
		cmocka_unit_test(flyweight_refuses_a_geometry_that_misses_the_travel),
		cmocka_unit_test(torsion_spring_through_a_straight_helix_is_preload_and_rate),
		cmocka_unit_test(progressive_helix_clamps_harder_where_it_is_steeper),
		cmocka_unit_test(torsion_run_is_the_linear_springs_run),
		cmocka_unit_test(profile_channels_match_the_geometry),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
