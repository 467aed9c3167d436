/* Centrifugal clutch (doc/MODEL.md "Final drive and clutch"): shoe force, capacity,
 * engagement, self-energising, and the locked equations. */
#include "cmocka_all.h"
#include <string.h>
#include "cvtbench/core/clutch.h"

#define PI 3.14159265358979323846
#define RPM (PI / 30)

/* The first specification's typical clutch, spring for first torque at 3500 engine rpm
 * at ratio_min = 0.385 (doc/MODEL.md "The variator's forces law"'s
 * reference point). */
static struct cvt_clutch_spec typical(void)
{
	struct cvt_clutch_spec c = { .n_shoes = 3, .m_shoe = 0.060, .r_shoe = 0.045, .mu = 0.35,
				     .R_drum = 0.055, .J_bell = 0.01, .self_energise = 1 };
	c.F_shoe = cvt_clutch_spring_for(&c, 3500 * RPM * (0.020 / 0.052));
	return c;
}

static void engagement_and_capacity(void **state)
{
	(void)state;
	struct cvt_clutch_spec c = typical();
	double we = cvt_clutch_engage_speed(&c);
	assert_close(we, 3500 * RPM * (0.020 / 0.052), 1e-9);
	assert_close(c.F_shoe, 0.060 * 0.045 * we * we, 1e-12);
	/* no torque up to the engagement speed, then n mu R (m r w^2 - F) */
	assert_close(cvt_clutch_capacity(&c, 0, 1), 0, 0);
	assert_close(cvt_clutch_capacity(&c, 0.999 * we, 1), 0, 0);
	assert_close(cvt_clutch_shoe_force(&c, we), 0, 1e-12);
	double w = 3000 * RPM;
	double want = 3 * 0.35 * 0.055 * (0.060 * 0.045 * w * w - c.F_shoe);
	assert_close(cvt_clutch_capacity(&c, w, 1), want, 1e-12);
	/* doc/VARIATOR-calibration.md "The typical clutch and the calibrated
	 * one": about 12 N*m at 3000 clutch rpm */
	assert_close(want, 12, 0.5);
	/* and it is far from the ~23 N*m the secondary carries at ratio_min
	 * (eta 0.88 * 10 N*m / 0.385): a fixed ratio would need ~10000 engine rpm */
	double need = 0.88 * 10 / 0.385, w2 = sqrt((need / (3 * 0.35 * 0.055) + c.F_shoe) / (0.060 * 0.045));
	assert_close(cvt_clutch_capacity(&c, w2, 1), need, 1e-9);
	assert_true(w2 / 0.385 / RPM > 9000);
}

static void self_energising_leads_forward_and_trails_backward(void **state)
{
	(void)state;
	struct cvt_clutch_spec c = typical();
	double w = 4000 * RPM, plain = cvt_clutch_capacity(&c, w, 1);
	assert_close(cvt_clutch_capacity(&c, w, -1), plain, 1e-12);  /* s = 1: symmetric */
	c.self_energise = 1.25;                                        /* q = 0.2 */
	assert_close(cvt_clutch_capacity(&c, w, 1), 1.25 * plain, 1e-12);
	assert_close(cvt_clutch_capacity(&c, w, -1), plain / 1.2, 1e-12);
	assert_close(cvt_clutch_slip_torque(&c, w, 1), 1.25 * plain, 1e-12);
	assert_close(cvt_clutch_slip_torque(&c, w, -1), -plain / 1.2, 1e-12);
}

static struct cvt_clutch_line line(double A, double T_load)
{
	struct cvt_clutch_line l = { .J_f = 0.005, .A = A, .T_load = T_load, .i = 0.7,
				     .w_f = 650, .eta = 0.85, .eta_paper = 0 };
	return l;
}

/* The locked solution satisfies both slipping equations with w_b = i w_f. */
static void check_locked(const struct cvt_clutch_spec *c, const struct cvt_clutch_line *l,
			 double i_dot, const struct cvt_clutch_locked *r)
{
	double e = r->T_req >= 0 ? 1 / l->eta : l->eta;
	assert_close(r->e, e, 0);
	assert_close(l->J_f * r->dw_f, l->A - e * l->i * r->T_req, 1e-12);
	double dw_b = l->i * r->dw_f + i_dot * l->w_f;
	assert_close(c->J_bell * dw_b, r->T_req - l->T_load, 1e-12);
	assert_true(r->direction * r->T_req >= 0);
}

static void locked_equations_follow_from_the_slipping_ones(void **state)
{
	(void)state;
	struct cvt_clutch_spec c = typical();
	struct cvt_clutch_locked r;
	/* drive: engine pulls, the ratio moves */
	struct cvt_clutch_line l = line(9.5, 12);
	cvt_clutch_locked_eval(&c, &l, 0.3, &r);
	check_locked(&c, &l, 0.3, &r);
	assert_true(r.T_req > 0);
	/* the closed form of the header comment */
	double B = 12 + 0.01 * 0.3 * 650;
	assert_close(r.T_req, (0.005 * B + 0.01 * 0.7 * 9.5) / (0.005 + 0.7 * 0.7 * 0.01 / 0.85), 1e-12);
	/* overrun: the wheel drives back through the CVT, e = eta */
	l = line(-1.0, -20);
	cvt_clutch_locked_eval(&c, &l, -0.2, &r);
	check_locked(&c, &l, -0.2, &r);
	assert_true(r.T_req < 0);
	/* paper mode divides by eta in both directions */
	l.eta_paper = 1;
	cvt_clutch_locked_eval(&c, &l, -0.2, &r);
	assert_close(r.e, 1 / 0.85, 0);
	/* no bell inertia: the clutch carries the load, the flywheel the rest */
	struct cvt_clutch_spec light = c;
	light.J_bell = 0;
	l = line(9.5, 12);
	cvt_clutch_locked_eval(&light, &l, 0.3, &r);
	assert_close(r.T_req, 12, 1e-12);
}

/* i' from a torque cam: it falls as the secondary torque rises */
static double cam_rate(double T_2, void *ctx)
{
	(void)ctx;
	return 0.8 - 0.05 * T_2;
}

static void locked_solve_finds_the_forces_law_fixed_point(void **state)
{
	(void)state;
	struct cvt_clutch_spec c = typical();
	struct cvt_clutch_line l = line(9.5, 12);
	struct cvt_clutch_locked r;
	assert_int_equal(cvt_clutch_locked_solve(&c, &l, cam_rate, NULL, 1e-12, &r), 0);
	double i_dot = cam_rate(r.T_req, NULL);
	check_locked(&c, &l, i_dot, &r);
	struct cvt_clutch_locked again;
	cvt_clutch_locked_eval(&c, &l, i_dot, &again);
	assert_close(again.T_req, r.T_req, 1e-11);
}

/* A stiff cam (doc/MODEL.md "Clutch unlock"): i' = k (5 - T) around the
 * inside root, turning back below -50 N*m, so T = T_req(i'(T)) has a second
 * root far past the capacities (near -69 N*m), which the secant from a
 * load past them (T_load = -100 N*m, the bell's load reversed) reaches
 * first. */
static double stiff_cam_rate(double T_2, void *ctx)
{
	(void)ctx;
	double k = 10;
	return T_2 >= -50 ? k * (5 - T_2) : k * 55 + 3 * k * (T_2 + 50);
}

static void locked_solve_within_the_capacities_finds_the_stable_root(void **state)
{
	(void)state;
	struct cvt_clutch_spec c = typical();
	struct cvt_clutch_line l = line(9.5, -100);
	struct cvt_clutch_locked r, in;
	double tol = 1e-10;
	/* the secant's root past the capacities [-8, 15] is an unstable one
	 * (h rises through it): h(T_load) < 0 points away from it, so it is
	 * not the lock's; nothing turns h back below the load: -1, the
	 * secant's root in out */
	assert_int_equal(cvt_clutch_locked_solve(&c, &l, stiff_cam_rate, NULL, tol, &r), -1);
	assert_true(r.T_req < -60);
	assert_int_equal(cvt_clutch_locked_solve_within(&c, &l, stiff_cam_rate, NULL, -8, 15, tol, &in), 0);
	assert_true(in.T_req > -8 && in.T_req < 15);
	check_locked(&c, &l, stiff_cam_rate(in.T_req, NULL), &in);
	/* the stable one: h falls through it (a lag on i' would return to it) */
	struct cvt_clutch_locked a, b;
	cvt_clutch_locked_eval(&c, &l, stiff_cam_rate(in.T_req - 0.01, NULL), &a);
	cvt_clutch_locked_eval(&c, &l, stiff_cam_rate(in.T_req + 0.01, NULL), &b);
	assert_true(a.T_req - (in.T_req - 0.01) > 0 && b.T_req - (in.T_req + 0.01) < 0);
	/* no bracket (h > 0 at both ends: the slip forward would grow): -1,
	 * out untouched */
	struct cvt_clutch_locked none = { .T_req = 42 };
	assert_int_equal(cvt_clutch_locked_solve_within(&c, &l, stiff_cam_rate, NULL, -8, 3, tol, &none), -1);
	assert_true(none.T_req == 42);
}

/* The i' that makes T_req(i'(T)) = T + g(T) on the test's line: from the
 * locked equations (clutch.h), with e of the wanted T_req's sign. g: an
 * unstable root at -15 N*m, a stable one at 5, negative past both, as the
 * moped's near its high stop (doc/MODEL.md "Clutch unlock"). */
static double two_roots_rate(double T_2, void *ctx)
{
	const struct cvt_clutch_line *l = ctx;
	double J_b = typical().J_bell;
	double want = T_2 - 0.5 * (T_2 + 15) * (T_2 - 5);
	double e = want >= 0 ? 1 / l->eta : l->eta;
	double B = (want * (l->J_f + e * l->i * l->i * J_b) - J_b * l->i * l->A) / l->J_f;
	return (B - l->T_load) / (J_b * l->w_f);
}

static void locked_solve_within_follows_h_from_the_load(void **state)
{
	(void)state;
	struct cvt_clutch_spec c = typical();
	struct cvt_clutch_line l = line(9.5, 0);
	struct cvt_clutch_locked r;
	double tol = 1e-10;
	/* h(0) > 0: the torque rises to the stable root, though h < 0 at both
	 * capacities (no bracket from the ends) */
	assert_int_equal(cvt_clutch_locked_solve_within(&c, &l, two_roots_rate, &l, -78, 124, tol, &r), 0);
	assert_close(r.T_req, 5, 1e-8);
	check_locked(&c, &l, two_roots_rate(r.T_req, &l), &r);
	/* from below the unstable root h < 0 all the way down to -78: no
	 * stable root that way, and none between the ends' signs: the slip
	 * backward grows (-1: not locked) */
	l.T_load = -20;
	assert_int_equal(cvt_clutch_locked_solve_within(&c, &l, two_roots_rate, &l, -78, 124, tol, &r), -1);
}

/* The i' that makes T_req(i'(T)) = T + g(T) on the test's line, g = -a (T -
 * 30)(T + 20)(T + 74): stable roots at 30 and -74, an unstable one at -20
 * between (the Baja with k_shift 5 and c_q 1 at 0.894 s: its load 30.5 N*m
 * beside the stable root at 30.1, and one at -73.9 that the secant reached
 * from the load's steep h). */
/* the rate i' at which the locked line carries T_req = want */
static double rate_for(const struct cvt_clutch_line *l, double want)
{
	double J_b = typical().J_bell;
	double e = want >= 0 ? 1 / l->eta : l->eta;
	double B = (want * (l->J_f + e * l->i * l->i * J_b) - J_b * l->i * l->A) / l->J_f;
	return (B - l->T_load) / (J_b * l->w_f);
}

static double three_roots_rate(double T_2, void *ctx)
{
	return rate_for(ctx, T_2 - 0.05 * (T_2 - 30) * (T_2 + 20) * (T_2 + 74));
}

/* The lock's root is the one the torque reaches from the load (doc/MODEL.md
 * "Clutch unlock"): the secant's first trial T_req(T_load) = T_load + h
 * lands far past the stable root next to the load when h is steep; the root
 * it settles on there is refused (1: the root reached from the load
 * instead), whichever side of the load it lies on. */
static void locked_solve_takes_the_root_reached_from_the_load(void **state)
{
	(void)state;
	struct cvt_clutch_spec c = typical();
	double tol = 1e-10;
	double loads[] = { 30.5, 31, 35, 29.5, 25, -73, -80, -19 };
	double roots[] = { 30, 30, 30, 30, 30, -74, -74, 30 };
	for (size_t k = 0; k < sizeof loads / sizeof loads[0]; k++) {
		struct cvt_clutch_line l = line(9.5, loads[k]);
		struct cvt_clutch_locked r;
		int rc = cvt_clutch_locked_solve(&c, &l, three_roots_rate, &l, tol, &r);
		assert_true(rc == 0 || rc == 1);
		assert_close(r.T_req, roots[k], 1e-8);
	}
}

/* The far root kept (doc/MODEL.md "The far root kept"): from a load just
 * above the unstable root (-20) the torque reaches the stable root above it
 * (30); a lock below the cam's corner searches from the overrun capacity
 * upward and keeps the far one (-74), the lowest stable root of the
 * interval, whatever the load. Where the interval holds no stable root
 * (its lowest point above -74, h < 0 there and falling away): -1, out
 * untouched. */
static void locked_solve_from_below_keeps_the_far_root(void **state)
{
	(void)state;
	struct cvt_clutch_spec c = typical();
	double tol = 1e-10;
	const double loads[] = { -19, -10, 0, -73, -80 };
	for (size_t k = 0; k < sizeof loads / sizeof loads[0]; k++) {
		struct cvt_clutch_line l = line(9.5, loads[k]);
		struct cvt_clutch_locked r;
		assert_int_equal(cvt_clutch_locked_solve_from(&c, &l, three_roots_rate, &l, -100, -100, 0, tol, &r), 0);
		assert_close(r.T_req, -74, 1e-8);
		/* a root of the fixed point: T_req at its own rate is itself */
		struct cvt_clutch_locked at;
		cvt_clutch_locked_eval(&c, &l, three_roots_rate(r.T_req, &l), &at);
		assert_close(at.T_req, r.T_req, 1e-8);
		/* from the load, inside the same capacities: the root it reaches */
		struct cvt_clutch_locked in;
		assert_int_equal(cvt_clutch_locked_solve_within(&c, &l, three_roots_rate, &l, -100, 100, tol, &in), 0);
		assert_close(in.T_req, loads[k] > -20 ? 30 : -74, 1e-8);
	}
	struct cvt_clutch_line l = line(9.5, -10);
	struct cvt_clutch_locked none = { .T_req = 42 };
	assert_int_equal(cvt_clutch_locked_solve_from(&c, &l, three_roots_rate, &l, -50, -50, 0, tol, &none), -1);
	assert_true(none.T_req == 42);
}

/* h = -0.05 (T + 5.55) (T + 1.5) (T - 0.23): the far root, the unstable
 * one and the near root of the moped with belt slip and c_q 1.29 below its
 * cam's corner (soak seed 101) */
static double close_pair_rate(double T_2, void *ctx)
{
	return rate_for(ctx, T_2 - 0.05 * (T_2 + 5.55) * (T_2 + 1.5) * (T_2 - 0.23));
}

/* From the overrun capacity (-16.6) upward the walk meets the far root
 * (-5.55) first: its steps stop growing before they could step over it and
 * the unstable root together (h > 0 at -8.1 and at 0 alike); whatever the
 * interval's length, and from a start just below the far root too. */
static void locked_solve_from_steps_over_no_pair_of_roots(void **state)
{
	(void)state;
	struct cvt_clutch_spec c = typical();
	double tol = 1e-10;
	const double lows[] = { -16.6, -16.3, -20, -40, -6 };
	for (size_t k = 0; k < sizeof lows / sizeof lows[0]; k++) {
		struct cvt_clutch_line l = line(9.5, 0.2);
		struct cvt_clutch_locked r;
		assert_int_equal(
			cvt_clutch_locked_solve_from(&c, &l, close_pair_rate, &l, lows[k], lows[k], 0, tol, &r), 0);
		assert_close(r.T_req, -5.55, 1e-8);
	}
}

static void modes_and_events(void **state)
{
	(void)state;
	struct cvt_clutch_spec c = typical();
	c.self_energise = 1.25;
	double we = cvt_clutch_engage_speed(&c), w = 3 * we;
	double cap = cvt_clutch_capacity(&c, w, 1), back = cvt_clutch_capacity(&c, w, -1);
	double tol = 1e-9;
	assert_int_equal(cvt_clutch_mode_after(&c, w, 0, 5, tol), CVT_CLUTCH_SLIP_FWD);
	assert_int_equal(cvt_clutch_mode_after(&c, w, w + 1, 5, tol), CVT_CLUTCH_SLIP_BACK);
	assert_int_equal(cvt_clutch_mode_after(&c, w, w, 0.99 * cap, tol), CVT_CLUTCH_LOCKED);
	assert_int_equal(cvt_clutch_mode_after(&c, w, w, 1.01 * cap, tol), CVT_CLUTCH_SLIP_FWD);
	assert_int_equal(cvt_clutch_mode_after(&c, w, w, -0.99 * back, tol), CVT_CLUTCH_LOCKED);
	assert_int_equal(cvt_clutch_mode_after(&c, w, w, -1.01 * back, tol), CVT_CLUTCH_SLIP_BACK);
	/* below engagement there is no capacity: any torque unlocks */
	assert_int_equal(cvt_clutch_mode_after(&c, 0.5 * we, 0.5 * we, 0.1, tol), CVT_CLUTCH_SLIP_FWD);

	double g[CVT_CLUTCH_EV_N];
	cvt_clutch_events(&c, CVT_CLUTCH_SLIP_FWD, w, w - 2, 0, g);
	assert_close(g[CVT_CLUTCH_EV_ENGAGE], w - we, 1e-12);
	assert_close(g[CVT_CLUTCH_EV_LOCK], 2, 1e-12);
	assert_close(g[CVT_CLUTCH_EV_UNLOCK], 1, 0);
	cvt_clutch_events(&c, CVT_CLUTCH_SLIP_BACK, w, w + 3, 0, g);
	assert_close(g[CVT_CLUTCH_EV_LOCK], 3, 1e-12);  /* falls through 0 in both directions */
	cvt_clutch_events(&c, CVT_CLUTCH_LOCKED, w, w, cap - 1, g);
	assert_close(g[CVT_CLUTCH_EV_UNLOCK], 1, 1e-12);
	cvt_clutch_events(&c, CVT_CLUTCH_LOCKED, w, w, -back + 0.5, g);
	assert_close(g[CVT_CLUTCH_EV_UNLOCK], 0.5, 1e-12);
	assert_close(g[CVT_CLUTCH_EV_LOCK], 1, 0);

	/* engaged where the shoe force is past zero (the engagement event's side) */
	assert_int_equal(cvt_clutch_state(CVT_CLUTCH_SLIP_FWD, cvt_clutch_shoe_force(&c, 0.5 * we) > 0), 0);
	assert_int_equal(cvt_clutch_state(CVT_CLUTCH_SLIP_FWD, cvt_clutch_shoe_force(&c, w) > 0), 1);
	assert_int_equal(cvt_clutch_state(CVT_CLUTCH_LOCKED, 1), 2);
	assert_int_equal(cvt_clutch_mode_dir(CVT_CLUTCH_LOCKED), 0);
}

static void refuses_bad_specs(void **state)
{
	(void)state;
	struct cvt_error err;
	struct cvt_clutch_spec c = typical();
	assert_int_equal(cvt_clutch_check(&c, &err), 0);
	c.r_shoe = 0.06;
	assert_int_equal(cvt_clutch_check(&c, &err), -1);
	assert_non_null(strstr(err.msg, "inside the drum"));
	c = typical();
	c.self_energise = 0.9;
	assert_int_equal(cvt_clutch_check(&c, &err), -1);
	assert_non_null(strstr(err.msg, "self-energising"));
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(engagement_and_capacity),
		cmocka_unit_test(self_energising_leads_forward_and_trails_backward),
		cmocka_unit_test(locked_equations_follow_from_the_slipping_ones),
		cmocka_unit_test(locked_solve_finds_the_forces_law_fixed_point),
		cmocka_unit_test(locked_solve_within_the_capacities_finds_the_stable_root),
		cmocka_unit_test(locked_solve_within_follows_h_from_the_load),
		cmocka_unit_test(locked_solve_from_below_keeps_the_far_root),
		cmocka_unit_test(locked_solve_from_steps_over_no_pair_of_roots),
		cmocka_unit_test(locked_solve_takes_the_root_reached_from_the_load),
		cmocka_unit_test(modes_and_events),
		cmocka_unit_test(refuses_bad_specs),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
