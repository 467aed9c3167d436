/*
 * The belt slipping on the primary with the shoe clutch behind it, belt_slip
 * on (doc/MODEL.md "Belt slip and primary engagement"): two couplings in
 * series. A clamp that always holds reproduces belt_slip off within the
 * tolerance contract; a weak clamp (low mu_belt) slips where the carried
 * torque reaches the capacity (the located event against the margin's
 * zero), the ledger closes with both couplings slipping, and the engine
 * runs away from the gripping belt's speeds.
 */
#include "cmocka_all.h"
#include "simtest.h"
#include "cvtbench/core/channels.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#define PI 3.14159265358979323846
#define RPM (2 * PI / 60)

/* simtest.h's scooter_125 (scenarios/vehicles/scooter-125.scn's values)
 * with the belt's slip on: J_f the primary side alone is the preset's 0.005
 * less the secondary's ~0.002 at mid ratio (i ~ 0.7: 0.001), the secondary
 * with the shoes' carrier 0.002 on its own side; mu_belt as given */
static void slipping_scooter(struct cvt_params *p, const char *mu_belt, const char *t_end)
{
	scooter_125(p);
	set_or_fail(p, "belt_slip=on");
	set_or_fail(p, "Jf=0.004");
	set_or_fail(p, "J_secondary=0.002");
	set_or_fail(p, mu_belt);
	set_or_fail(p, t_end);
	struct cvt_error err;
	if (cvt_params_validate(p, &err))
		fail_msg("slipping scooter: %s", err.msg);
}

/* every step's end: the belt's first grip -> slip (the step's end before
 * the first slipping one is the event's), and whether the belt and the
 * shoes ever slipped at once */
struct ends {
	double t_slip, t_prev;
	int last, both, belt_slips;
};

static int watch_end(void *ctx, const struct cvt_point *end)
{
	struct ends *e = ctx;
	int belt = (int)point_channel(end, "belt_slip");
	if (e->last == 2 && belt == 1 && isnan(e->t_slip))
		e->t_slip = e->t_prev;
	if (belt == 1) {
		e->belt_slips = 1;
		if (point_channel(end, "clutch_state") == 1)
			e->both = 1;
	}
	e->last = belt;
	e->t_prev = end->t;
	return 0;
}

static void no_sample(void *ctx, const struct cvt_point *pt)
{
	(void)ctx;
	(void)pt;
}

static struct ends run_watching(const struct cvt_params *p, double *residual, double *belt_loss,
				double *clutch_loss)
{
	struct ends e = { NAN, NAN, -1, 0, 0 };
	struct cvt_sim *sim = sim_or_fail(p);
	struct cvt_error err;
	assert_int_equal(cvt_sim_add_sampler(sim, 1, CVT_SAMPLE_MOTION, no_sample, &e, &err), 0);
	assert_int_equal(cvt_sim_gate_sampler(sim, watch_end, &err), 0);
	advance_or_fail(sim, p->t_end);
	*residual = cvt_sim_energy_residual(sim);
	const struct cvt_model *m = cvt_sim_model(sim);
	int belt = cvt_model_find_ledger(m, "belt slip loss"), shoes = cvt_model_find_ledger(m, "clutch slip loss");
	assert_true(belt >= 0 && shoes >= 0);
	struct cvt_point pt;
	cvt_sim_point(sim, &pt);
	*belt_loss = pt.ledger[belt];
	*clutch_loss = pt.ledger[shoes];
	cvt_sim_free(sim);
	return e;
}

/*
 * mu_belt = 0.4 (the default) clamps the scooter's belt far past its
 * torque (belt_use <= 0.54): it never slips, and with the secondary
 * massless against J_f (J_secondary 1e-12: belt_slip off lumps it into
 * J_f; its share e i^2 J_2 / J_f is 4e-10) the run is belt_slip off's
 * within the tolerance contract: at every 10 ms sample of the 10 s launch
 * each state differs from off's by less than off's own error, off against
 * itself at rtol 1e-12 (1.5e-8 against 3.3e-8 of the largest magnitude, at
 * rtol 1e-10; not bit for bit: the belt's state and events give the solver
 * other steps).
 */
enum { Q_WF, Q_WV, Q_RATIO, Q_TS, Q_WB, NQ };

/* The largest difference of each state between two recordings on the same
 * grid, against its largest magnitude over the run. */
static double worst_difference(const struct recording *a, const struct recording *b, const char *what)
{
	double top[NQ] = { 0 }, diff[NQ] = { 0 }, worst = 0;
	assert_int_equal(a->n, b->n);
	for (size_t k = 0; k < a->n; k++) {
		const struct cvt_point *x = &a->pts[k], *y = &b->pts[k];
		/* the bell's speed: the shoe clutch's output, its row */
		double u[NQ] = { x->y[CVT_Y_WF], x->y[CVT_Y_WV], x->ratio, x->T_s, point_channel(x, "n_bell_rpm") };
		double w[NQ] = { y->y[CVT_Y_WF], y->y[CVT_Y_WV], y->ratio, y->T_s, point_channel(y, "n_bell_rpm") };
		assert_false(isnan(u[Q_WB]) || isnan(w[Q_WB])); /* fmax would pass over a NAN */
		for (int j = 0; j < NQ; j++) {
			top[j] = fmax(top[j], fabs(u[j]));
			diff[j] = fmax(diff[j], fabs(u[j] - w[j]));
		}
	}
	for (int j = 0; j < NQ; j++)
		worst = fmax(worst, diff[j] / top[j]);
	printf("# %s: w_f %.3g, w_v %.3g, ratio %.3g, T_s %.3g, n_bell %.3g of their largest\n", what,
	       diff[Q_WF] / top[Q_WF], diff[Q_WV] / top[Q_WV], diff[Q_RATIO] / top[Q_RATIO], diff[Q_TS] / top[Q_TS],
	       diff[Q_WB] / top[Q_WB]);
	return worst;
}

static void a_clamp_that_holds_reproduces_belt_slip_off(void **state)
{
	(void)state;
	struct cvt_params off, on, ref;
	scooter_125(&off);
	set_or_fail(&off, "t_end=10");
	set_or_fail(&off, "rtol=1e-10");
	on = off;
	set_or_fail(&on, "belt_slip=on");
	set_or_fail(&on, "J_secondary=1e-12");
	ref = off;
	set_or_fail(&ref, "rtol=1e-12");
	struct recording a = { 0 }, b = { 0 }, c = { 0 };
	record_run(&off, 0.01, 0, &a);
	record_run(&on, 0.01, 0, &b);
	record_run(&ref, 0.01, 0, &c);
	for (size_t k = 0; k < b.n; k++)
		assert_true(point_channel(&b.pts[k], "belt_slip") == 2); /* gripping throughout */
	double between = worst_difference(&a, &b, "belt_slip on against off");
	double own = worst_difference(&a, &c, "off against itself at rtol 1e-12");
	assert_true(between <= own);
	recording_free(&a);
	recording_free(&b);
	recording_free(&c);
}

/*
 * mu_belt = 0.1: the standstill launch's belt grips while the shoes slip,
 * then the torque the belt must carry reaches its capacity and it slips
 * with the shoes still slipping. The located event against the margin
 * (capacity in the carried torque's direction minus the torque) at 1 to 4
 * us before it, gripping, extrapolated to zero by the cubic through them.
 * The ledger closes with both couplings slipping and both losses real.
 */
static void slip_starts_at_the_capacity_and_the_ledger_closes(void **state)
{
	(void)state;
	struct cvt_params p;
	slipping_scooter(&p, "mu_belt=0.1", "t_end=3");
	set_or_fail(&p, "rtol=1e-11");
	double residual, belt_loss, clutch_loss;
	struct ends e = run_watching(&p, &residual, &belt_loss, &clutch_loss);
	printf("# belt slips at %.9f s; both slipping: %d; residual %.3g; belt slip loss %.6g J, clutch "
	       "slip loss %.6g J\n", e.t_slip, e.both, residual, belt_loss, clutch_loss);
	assert_false(isnan(e.t_slip));
	assert_true(e.both);
	assert_true(residual <= 1e-8);
	assert_true(belt_loss > 100 && clutch_loss > 100);
	assert_slip_at_margin_zero(&p, e.t_slip);
}

/* The largest engine speed of a launch's first seconds, and the time to
 * 30 km/h (NAN: not reached). */
static void launch(const struct cvt_params *p, double *n_max, double *t_30)
{
	struct recording r = { 0 };
	record_run(p, 0.001, 0, &r);
	*n_max = 0;
	*t_30 = NAN;
	for (size_t k = 0; k < r.n; k++) {
		if (r.pts[k].y[CVT_Y_WF] > *n_max)
			*n_max = r.pts[k].y[CVT_Y_WF];
		if (isnan(*t_30) && r.pts[k].v * 3.6 >= 30)
			*t_30 = r.pts[k].t;
	}
	recording_free(&r);
}

/*
 * The weak clamp's launch against the same scooter whose belt grips
 * (mu_belt 0.4): the slipping belt lets the engine run up past the speeds
 * the gripping belt holds it to, and the scooter gets to 30 km/h later.
 */
static void a_weak_clamp_slips_and_the_engine_over_revs(void **state)
{
	(void)state;
	struct cvt_params grip, weak;
	slipping_scooter(&grip, "mu_belt=0.4", "t_end=5");
	slipping_scooter(&weak, "mu_belt=0.1", "t_end=5");
	double n_grip, n_weak, t_grip, t_weak;
	launch(&grip, &n_grip, &t_grip);
	launch(&weak, &n_weak, &t_weak);
	printf("# largest engine speed %.0f rpm slipping, %.0f rpm gripping; 0-30 km/h %.3f s, %.3f s\n",
	       n_weak / RPM, n_grip / RPM, t_weak, t_grip);
	assert_true(n_weak > n_grip + 500 * RPM);
	assert_false(isnan(t_grip));
	assert_true(isnan(t_weak) || t_weak > t_grip + 0.5);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(a_clamp_that_holds_reproduces_belt_slip_off),
		cmocka_unit_test(slip_starts_at_the_capacity_and_the_ledger_closes),
		cmocka_unit_test(a_weak_clamp_slips_and_the_engine_over_revs),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
