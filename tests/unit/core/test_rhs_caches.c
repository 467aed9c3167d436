/*
 * The right-hand side's caches (issue 21's sweep point): each returns what
 * the formula it stands for does, bit for bit, on the presets and after a
 * parameter changes mid-run. The variator's: the friction flag
 * (cvt_variator_has_friction at init) and the plain secondary's springs
 * made once a state (sec_plain, cvt_secondary_force's sum). The tables'
 * interval from a guess at the mean spacing: a bisection's. The engine's
 * fmax and fmin written as comparisons: fmax's and fmin's values, NAN
 * included.
 */
#include "cmocka_all.h"
#include "simtest.h"
#include "cvtbench/core/components.h"
#include "cvtbench/core/clutch.h"
#include "cvtbench/core/engine_curve.h"
#include "cvtbench/core/pchip.h"
#include "cvtbench/core/variator.h"

#include <math.h>
#include <string.h>

/* F_s of cvt_variator_target at torque T against cvt_secondary_force's,
 * the uncached formula, on a state cvt_variator_primary made */
static void secondary_matches(const struct cvt_variator *v, double i, double w_f)
{
	struct cvt_variator_state st;
	assert_int_equal(cvt_variator_primary(v, i, w_f, &st, NULL), 0);
	static const double torques[] = { -40, -1e-3, 0, 1e-9, 2.5, 25, 180, 1e4 };
	for (size_t k = 0; k < sizeof torques / sizeof torques[0]; k++) {
		double T = torques[k];
		cvt_variator_target(v, &st, T);
		double F_s = cvt_secondary_force(v, st.x_s, T);
		assert_memory_equal(&st.F_s, &F_s, sizeof F_s);
		/* F_p* = Q F_s with Q from the same F_s */
		double cap = cvt_belt_capacity(v, F_s, st.g.rs), tau = cap > 0 ? fabs(T) / cap : 0;
		double target = st.wrap_ratio * (1 + v->s.c_q * tau) * F_s;
		assert_memory_equal(&st.F_p_target, &target, sizeof target);
	}
}

static struct cvt_variator variator_of(const struct cvt_params *p)
{
	struct cvt_variator_spec vs;
	cvt_params_variator_spec(p, &vs);
	struct cvt_variator v;
	struct cvt_error err;
	if (cvt_variator_init(&v, &vs, &err) != 0)
		fail_msg("%s", err.msg);
	return v;
}

static void secondary_springs_cached(void **state)
{
	(void)state;
	struct cvt_params p;
	scooter_125(&p);
	set_or_fail(&p, "c_q=0.3");
	struct cvt_variator v = variator_of(&p);
	assert_false(v.profiled_secondary);
	for (double i = v.s.ratio_min; i <= v.s.ratio_max; i += 0.1)
		secondary_matches(&v, i, 700);
	/* the profiled secondary keeps its own sum (sec_springs): no plain
	 * springs there */
	set_or_fail(&p, "k_torsion=0.05");
	struct cvt_variator t = variator_of(&p);
	assert_true(t.profiled_secondary);
	struct cvt_variator_state st;
	assert_int_equal(cvt_variator_primary(&t, 1.0, 700, &st, NULL), 0);
	assert_true(isnan(st.sec_plain));
	cvt_variator_target(&t, &st, 30);
	double F_s = cvt_secondary_force(&t, st.x_s, 30);
	assert_memory_equal(&st.F_s, &F_s, sizeof F_s);
}

static void friction_flag_is_the_formula(void **state)
{
	(void)state;
	static const char *const sets[] = {
		"F_fric_p=0", "F_fric_p=30", "F_fric_s=5", "mu_cam=0.05", "kappa=0", "k_torsion=0.05",
		"mu_cam=0", "F_fric_p=0", "F_fric_s=0",
	};
	struct cvt_params p;
	scooter_125(&p);
	for (size_t k = 0; k < sizeof sets / sizeof sets[0]; k++) {
		set_or_fail(&p, sets[k]);
		struct cvt_variator v = variator_of(&p);
		assert_int_equal(v.friction, cvt_variator_has_friction(&v));
	}
}

static void keep_last(void *ctx, const struct cvt_point *pt)
{
	*(struct cvt_point *)ctx = *pt;
}

/* A sim of p whose last 0.5 s sample lands in *last. */
static struct cvt_sim *sampled_sim(const struct cvt_params *p, struct cvt_point *last)
{
	struct cvt_sim *sim;
	struct cvt_error err;
	if (cvt_sim_create(&sim, p, &err) || cvt_sim_add_sampler(sim, 0.5, 0, keep_last, last, &err))
		fail_msg("%s", err.msg);
	return sim;
}

/* A run of the scooter with friction switched on and off mid-run: the
 * model's variator after each change carries the flag and the springs of
 * the parameters it runs with. */
static void caches_follow_midrun_changes(void **state)
{
	(void)state;
	struct cvt_params p;
	scooter_125(&p);
	struct cvt_point last;
	struct cvt_sim *sim = sampled_sim(&p, &last);
	struct cvt_error err;
	static const struct { const char *name; double value; int friction; } steps[] = {
		{ "F_fric_p", 40, 1 }, { "F_s0", 450, 1 }, { "F_fric_p", 0, 0 }, { "k_s", 9, 0 },
	};
	double t = 0;
	for (size_t k = 0; k < sizeof steps / sizeof steps[0]; k++) {
		t += 2;
		if (cvt_sim_advance(sim, t, 1, &err))
			fail_msg("%s", err.msg);
		if (cvt_sim_set(sim, cvt_param_find(steps[k].name), steps[k].value, &err))
			fail_msg("%s", err.msg);
		const struct cvt_model *m = cvt_sim_model(sim);
		assert_int_equal(m->var.friction, steps[k].friction);
		assert_int_equal(m->var.friction, cvt_variator_has_friction(&m->var));
		secondary_matches(&m->var, 0.8, 600);
		/* the state the model itself makes at the last sample */
		struct cvt_quantities q;
		cvt_model_quantities(m, last.t, last.y, &q);
		assert_true(q.has_var);
		double springs = m->var.s.F_s0 + m->var.s.k_s * q.var.x_s;
		assert_memory_equal(&q.var.sec_plain, &springs, sizeof springs);
		/* (the locked clutch leaves F_s at its last iterate's torque,
		 * not at the T_2 it returns: the target again at T_2) */
		struct cvt_variator_state st = q.var;
		cvt_variator_target(&m->var, &st, q.T_2);
		double F_s = cvt_secondary_force(&m->var, q.var.x_s, q.T_2);
		assert_memory_equal(&st.F_s, &F_s, sizeof F_s);
	}
	cvt_sim_free(sim);
}

/* The bisection cvt_pchip_interval stands for. */
static int bisection(const struct cvt_pchip *t, double x)
{
	int lo = 0, hi = t->n - 1;
	while (hi - lo > 1) {
		int mid = (lo + hi) / 2;
		if (x >= t->x[mid])
			lo = mid;
		else
			hi = mid;
	}
	return lo;
}

static void interval_is_bisections(void **state)
{
	(void)state;
	static const double even[] = { 1500, 2500, 3500, 4500, 5500, 6500, 7500, 8500, 9500 };
	static const double uneven[] = { 0, 1e-3, 2, 2.5, 40, 41, 41.0000001, 300 };
	static const double high[] = { 0, 100, 290, 299, 299.5, 300 }; /* guesses past the interval */
	static const double two[] = { 3, 7 };
	static const struct { const double *x; int n; } tables[] = {
		{ even, 9 }, { uneven, 8 }, { high, 6 }, { two, 2 }, { even + 3, 3 },
	};
	for (size_t j = 0; j < sizeof tables / sizeof tables[0]; j++) {
		double y[CVT_PCHIP_MAX] = { 0 };
		struct cvt_pchip t;
		assert_int_equal(cvt_pchip_init(&t, tables[j].x, y, tables[j].n, "table", NULL), 0);
		double lo = t.x[0], hi = t.x[t.n - 1], span = hi - lo;
		for (int k = -50; k <= 1050; k++) {
			double x = lo + span * k / 1000.0;
			assert_int_equal(cvt_pchip_interval(&t, x), bisection(&t, x));
		}
		for (int k = 0; k < t.n; k++) { /* on the knots and a rounding either side */
			double x = t.x[k];
			assert_int_equal(cvt_pchip_interval(&t, x), bisection(&t, x));
			assert_int_equal(cvt_pchip_interval(&t, nextafter(x, -INFINITY)),
					 bisection(&t, nextafter(x, -INFINITY)));
			assert_int_equal(cvt_pchip_interval(&t, nextafter(x, INFINITY)),
					 bisection(&t, nextafter(x, INFINITY)));
		}
		assert_int_equal(cvt_pchip_interval(&t, NAN), bisection(&t, NAN));
		assert_int_equal(cvt_pchip_interval(&t, INFINITY), bisection(&t, INFINITY));
		assert_int_equal(cvt_pchip_interval(&t, -INFINITY), bisection(&t, -INFINITY));
	}
}

static void engine_comparisons_are_fmax(void **state)
{
	(void)state;
	static const double w[] = { 150, 350, 550, 750, 950 }, T[] = { 0.5, 0.8, 1.2, 1.8, 2.5 };
	struct cvt_engine_curve drag;
	assert_int_equal(cvt_engine_curve_init(&drag, w, T, 5, 1, NULL), 0);
	static const double speeds[] = { NAN, -INFINITY, -5, 0, 60, 149.9, 150, 400, 950, 950.1, 1e4, INFINITY };
	static const double throttles[] = { 0, 0.2, 1, NAN };
	for (size_t j = 0; j < sizeof throttles / sizeof throttles[0]; j++) {
		struct cvt_throttle_spec t = { .throttle = throttles[j], .w_idle = 180, .k_gov = 4, .drag = &drag };
		for (size_t k = 0; k < sizeof speeds / sizeof speeds[0]; k++) {
			double v = speeds[k];
			double want = fmax(t.throttle, cvt_governor_throttle(&t, v)), got = cvt_throttle_effective(&t, v);
			assert_memory_equal(&got, &want, sizeof got);
			double d_want = cvt_engine_curve_torque(&drag, fmin(v, w[4])), d_got = cvt_engine_drag_torque(&drag, v);
			assert_memory_equal(&d_got, &d_want, sizeof d_got);
		}
	}
}

/* i'(T) of a forces law without friction: k w (F_p - Q F_s(T))/(Q F_s(T)),
 * F_s = F_0 + c max(T, 0); counts its calls */
struct law {
	double k, w, F_p, Q, F_0, c;
	int calls;
};

static double law_rate(double T, void *ctx)
{
	struct law *l = ctx;
	l->calls++;
	double F = l->Q * (l->F_0 + l->c * (T > 0 ? T : 0));
	return l->k * l->w * (l->F_p - F) / F;
}

static void warm_start_is_the_cold_root(void **state)
{
	(void)state;
	struct cvt_clutch_spec spec = { .n_shoes = 3, .m_shoe = 0.1, .r_shoe = 0.04, .R_drum = 0.06,
					.F_shoe = 300, .mu = 0.3, .J_bell = 0.02, .self_energise = 1.2 };
	struct law law = { .k = 0.01, .w = 600, .F_p = 2400, .Q = 0.9, .F_0 = 700, .c = 30 };
	struct cvt_clutch_line l = { .J_f = 0.02, .A = 9, .T_load = 20, .i = 0.8, .w_f = 600, .eta = 0.9,
				     .e_mode = 1 };
	double tol = 1e-10 * (1 + fabs(l.T_load));
	struct cvt_clutch_locked cold, warm;
	assert_int_equal(cvt_clutch_locked_solve(&spec, &l, law_rate, &law, tol, &cold), 0);
	/* no warm start: the cold solve's numbers, bit for bit, and w filled */
	struct cvt_clutch_warm w = { 0 };
	assert_int_equal(cvt_clutch_locked_solve_warm(&spec, &l, law_rate, &law, tol, &w, &warm), 0);
	assert_memory_equal(&warm, &cold, sizeof warm);
	assert_true(w.ok);
	assert_int_equal(cvt_clutch_locked_solve_warm(&spec, &l, law_rate, &law, tol, NULL, &warm), 0);
	assert_memory_equal(&warm, &cold, sizeof warm);
	/* along a launch: the load, the speed and the thrusts move, the warm
	 * start's root is the cold one's to the tolerance, in fewer
	 * evaluations; a jump (a parameter changed mid-run: F_0) leaves the
	 * start stale, not the root */
	int cold_calls = 0, warm_calls = 0;
	for (int k = 0; k < 200; k++) {
		l.T_load = 20 + 0.05 * k;
		l.w_f = law.w = 600 + 0.5 * k;
		law.F_p = 2400 + 2.0 * k;
		if (k == 120)
			law.F_0 = 450;
		tol = 1e-10 * (1 + fabs(l.T_load));
		law.calls = 0;
		assert_int_equal(cvt_clutch_locked_solve(&spec, &l, law_rate, &law, tol, &cold), 0);
		cold_calls += law.calls;
		law.calls = 0;
		assert_int_equal(cvt_clutch_locked_solve_warm(&spec, &l, law_rate, &law, tol, &w, &warm), 0);
		warm_calls += law.calls;
		/* both within tol of the fixed point: within 2 tol of each other */
		assert_true(fabs(warm.T_req - cold.T_req) <= 2 * tol);
		assert_true(w.ok);
	}
	assert_true(warm_calls < cold_calls);
}

/* The model's side: the forces law says where its fixed point has one
 * root (shift_falls), and there a warm quantities evaluation gives the
 * cold one's torque to the lock's tolerance, also with a start made
 * before a parameter changed mid-run. */
static void model_warm_start(void **state)
{
	(void)state;
	struct cvt_params p;
	scooter_125(&p);
	struct cvt_point last;
	struct cvt_sim *sim = sampled_sim(&p, &last);
	struct cvt_error err;
	struct cvt_clutch_warm warm[CVT_MAX_COUPLINGS] = { { 0 } };
	int solves = 0;
	for (double t = 6; t <= 14; t += 2) {
		if (cvt_sim_advance(sim, t, 1, &err))
			fail_msg("%s", err.msg);
		if (t == 10 && cvt_sim_set(sim, cvt_param_find("F_s0"), 450, &err))
			fail_msg("%s", err.msg);
		const struct cvt_model *m = cvt_sim_model(sim);
		struct cvt_quantities cold, hot;
		cvt_model_quantities(m, last.t, last.y, &cold);
		assert_true(cold.shift_falls);
		cvt_model_quantities_warm(m, last.t, last.y, &hot, warm);
		double tol = 2e-10 * (1 + fabs(cold.T_s / m->p.final_drive));
		assert_true(fabs(hot.T_2 - cold.T_2) <= tol);
		solves += warm[0].ok;
	}
	assert_true(solves > 0); /* the clutch was locked: the warm start ran */
	cvt_sim_free(sim);
	/* c_q != 0 (Q moves with T_2) and shift friction: no claim */
	static const char *const others[] = { "c_q=0.3", "F_fric_p=30" };
	for (size_t k = 0; k < sizeof others / sizeof others[0]; k++) {
		scooter_125(&p);
		set_or_fail(&p, others[k]);
		sim = sampled_sim(&p, &last);
		if (cvt_sim_advance(sim, 8, 1, &err))
			fail_msg("%s", err.msg);
		struct cvt_quantities q;
		cvt_model_quantities(cvt_sim_model(sim), last.t, last.y, &q);
		assert_false(q.shift_falls);
		cvt_sim_free(sim);
	}
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(secondary_springs_cached),
		cmocka_unit_test(friction_flag_is_the_formula),
		cmocka_unit_test(caches_follow_midrun_changes),
		cmocka_unit_test(interval_is_bisections),
		cmocka_unit_test(engine_comparisons_are_fmax),
		cmocka_unit_test(warm_start_is_the_cold_root),
		cmocka_unit_test(model_warm_start),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
