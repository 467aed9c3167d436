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

/* A run of the scooter with friction switched on and off mid-run: the
 * model's variator after each change carries the flag and the springs of
 * the parameters it runs with. */
static void caches_follow_midrun_changes(void **state)
{
	(void)state;
	struct cvt_params p;
	scooter_125(&p);
	struct cvt_sim *sim;
	struct cvt_error err;
	if (cvt_sim_create(&sim, &p, &err))
		fail_msg("%s", err.msg);
	struct cvt_point last;
	if (cvt_sim_add_sampler(sim, 0.5, 0, keep_last, &last, &err))
		fail_msg("%s", err.msg);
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

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(secondary_springs_cached),
		cmocka_unit_test(friction_flag_is_the_formula),
		cmocka_unit_test(caches_follow_midrun_changes),
		cmocka_unit_test(interval_is_bisections),
		cmocka_unit_test(engine_comparisons_are_fmax),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
