/*
 * Issue 13, items 1 to 4: the energy ledger's invariants and the ranges
 * that keep every output finite.
 *   - in dissipative mode a loss term that goes negative stops the run,
 *     naming the term and the time (a component whose "loss" creates
 *     energy stands in for the efficiency switch that once did);
 *   - the energy residual closes (< 1e-6) at the flywheel's largest inertia
 *     at every tolerance, and still sees a real imbalance;
 *   - denormal and tiny values of t_end and eta are refused with the range;
 *   - a run whose t_end is a multiple of the sample interval in all but
 *     rounding ends with one row at t_end.
 */
#include "cmocka_all.h"
#include "simtest.h"
#include "cvtbench/core/components.h"

#include <math.h>
#include <string.h>

enum { LEAK, NLEAK };
static const struct cvt_ledger_decl leak_ledger[] = { [LEAK] = { "leak loss", CVT_LEDGER_LOSS } };

/* A "loss" that gives 1 kW back from t = 1 s on. */
static void leak_derivs(const struct cvt_model *m, const struct cvt_slots *s,
			const struct cvt_quantities *q, double *dy, double *dl)
{
	(void)m;
	(void)dy;
	dl[s->ledger + LEAK] = q->t >= 1 ? -1000 : 0;
}

static const struct cvt_component leak = {
	.name = "leak",
	.ledger = leak_ledger,
	.nledger = NLEAK,
	.derivs = leak_derivs,
};

static int run_with_leak(const char *eta_mode, struct cvt_error *err)
{
	struct cvt_params p;
	cvt_params_default(&p);
	set_or_fail(&p, "t_end=3");
	set_or_fail(&p, eta_mode);
	const struct cvt_component *extra[] = { &leak };
	struct cvt_sim *sim = NULL;
	if (cvt_sim_create_with(&sim, &p, extra, 1, err))
		fail_msg("cvt_sim_create_with: %s", err->msg);
	int rc = cvt_sim_advance(sim, p.t_end, 1, err);
	cvt_sim_free(sim);
	return rc;
}

static void a_negative_loss_stops_the_run(void **state)
{
	(void)state;
	struct cvt_error err;
	assert_int_equal(run_with_leak("eta_mode=dissipative", &err), -1);
	print_message("%s\n", err.msg);
	assert_non_null(strstr(err.msg, "energy check failed at t = 1"));
	assert_non_null(strstr(err.msg, "the leak loss is negative"));
	/* paper mode creates energy by design: no check */
	assert_int_equal(run_with_leak("eta_mode=paper", &err), 0);
}

static double residual_of(const char *const *sets, size_t n)
{
	struct cvt_params p;
	cvt_params_default(&p);
	for (size_t k = 0; k < n; k++)
		set_or_fail(&p, sets[k]);
	struct cvt_sim *sim = sim_or_fail(&p);
	advance_or_fail(sim, p.t_end);
	double r = cvt_sim_energy_residual(sim);
	cvt_sim_free(sim);
	return r;
}

static void residual_closes_at_the_largest_flywheel(void **state)
{
	(void)state;
	/* the cases (2.4e-4, 7e-3 and 0.45 at Jf = 1e12), at the new end
	 * of the range, with the short runs where little energy flows */
	static const char *const cases[][4] = {
		{ "Jf=1e9", "t_end=21", NULL, NULL },
		{ "Jf=1e9", "t_end=2", NULL, NULL },
		{ "Jf=1e9", "rtol=1e-12", "t_end=21", NULL },
		{ "Jf=1e9", "rtol=1e-12", "Jv=1e-3", "t_end=21" },
		{ "Jf=1e9", "Jv=1e-3", "t_end=2", NULL },
		{ "Jf=1e9", "n0=20000", "t_end=2", NULL },
	};
	for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
		size_t n = 0;
		while (n < 4 && cases[c][n])
			n++;
		double r = residual_of(cases[c], n);
		print_message("%s %s %s: residual %.3g\n", cases[c][0], cases[c][1], n > 2 ? cases[c][2] : "", r);
		if (!(r < 1e-6))
			fail_msg("case %zu: energy residual %.3g", c, r);
	}
	/* the rounding bound does not hide the integration's error: at the
	 * loosest tolerance the default case still shows one */
	static const char *const loose[] = { "rtol=1e-3", "kt=1e6" };
	double r = residual_of(loose, 2);
	print_message("rtol=1e-3 kt=1e6: residual %.3g\n", r);
	assert_true(r > 0);
}

static void refuse(const char *assignment, const char *want)
{
	struct cvt_params p;
	struct cvt_error err;
	cvt_params_default(&p);
	assert_int_equal(cvt_param_assign(&p, assignment, &err), -1);
	print_message("%s: %s\n", assignment, err.msg);
	if (!strstr(err.msg, want))
		fail_msg("%s: '%s' lacks '%s'", assignment, err.msg, want);
}

static void tiny_values_are_refused_with_their_range(void **state)
{
	(void)state;
	refuse("t_end=1e-310", "t_end = 1e-310 is out of range: allowed [1e-06, 1e+07] s");
	refuse("t_end=5e-324", "t_end = 5e-324 is out of range");
	refuse("t_end=1e-7", "t_end = 1e-07 is out of range");
	refuse("eta=1e-310", "eta = 1e-310 is out of range: allowed [1e-06, 1]");
	refuse("eta=1.0000000000000002", "eta = 1.0000000000000002 is out of range");
	refuse("Jf=1e12", "Jf = 1000000000000 is out of range: allowed [0.0001, 1e+09] kg*m^2");
	refuse("ct=-9.999888671826831e-321", "ct = -1e-320 is out of range");
}

static void one_final_row_at_t_end(void **state)
{
	(void)state;
	static const double cases[][2] = { { 0.9, 0.3 }, { 21, 0.0003 }, { 2, 0.1 }, { 2.2, 0.7 } };
	for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
		struct cvt_params p;
		cvt_params_default(&p);
		p.t_end = cases[c][0];
		struct recording r = { 0 };
		record_run(&p, cases[c][1], 0, &r);
		long on_grid = (long)floor(p.t_end / cases[c][1] + 1e-9) + 1;
		for (size_t k = 1; k < r.n; k++)
			if (!(r.pts[k].t > r.pts[k - 1].t))
				fail_msg("t_end %g every %g: row %zu at t = %.17g after %.17g", p.t_end,
					 cases[c][1], k, r.pts[k].t, r.pts[k - 1].t);
		assert_int_equal((long)r.n, on_grid);
		double last = r.pts[r.n - 1].t;
		if (fabs(p.t_end / cases[c][1] - round(p.t_end / cases[c][1])) < 1e-9 && last != p.t_end)
			fail_msg("t_end %g every %g: last row at %.17g", p.t_end, cases[c][1], last);
		recording_free(&r);
	}
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(a_negative_loss_stops_the_run),
		cmocka_unit_test(residual_closes_at_the_largest_flywheel),
		cmocka_unit_test(tiny_values_are_refused_with_their_range),
		cmocka_unit_test(one_final_row_at_t_end),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
