/*
 * The model (model.h) directly, without the simulator or the integrator.
 *
 *  - The energy identity, at random admissible states of both ratio laws,
 *    with and without the clutch, in both efficiency modes and every road:
 *    the rate of the stored energy along the right-hand side,
 *    dE/dt = dE/dy . f + dE/dt|y (the schedule's i depends on t), equals
 *    the ledger's power terms (sources - losses - work, doc/MODEL.md
 *    "Energy ledger") to 1e-12 of the largest term. E is the sum of the
 *    components' stored energy functions (cvt_model_stored_energy). Every
 *    stored energy is 1/2 J w^2 or 1/2 kt eps^2 of a speed linear in each
 *    state and in t (w_v = i w_f / final_drive - u; the schedule's i linear
 *    in t within its line), so E is quadratic along each coordinate and a
 *    central difference is its derivative exactly: what is left is
 *    rounding, which steps of a quarter of the coordinate's size keep
 *    near 1e-15 of the terms.
 *  - cvt_model_point at the initial state against doc/MODEL.md "Initial
 *    state, events and restarts" and "Ratio schedule and belt geometry"
 *    (the preloaded spring, the locked drive line, the geometry's reference
 *    values), and its identities at random states.
 *  - cvt_model_ledger_balance: each term counts with its kind's sign.
 */
#include "cmocka_all.h"
#include "simtest.h"

#include <math.h>
#include <stdint.h>
#include <string.h>

#include "cvtbench/core/model.h"

#define PI 3.14159265358979323846

/* A small deterministic generator (xorshift64*): the same states on every
 * machine. */
static uint64_t rng_state = 0x9e3779b97f4a7c15u;
static double uniform(double lo, double hi)
{
	rng_state ^= rng_state >> 12;
	rng_state ^= rng_state << 25;
	rng_state ^= rng_state >> 27;
	double u = (double)((rng_state * 2685821657736338717u) >> 11) / 9007199254740992.0;
	return lo + (hi - lo) * u;
}

/* The scooter's mechanical CVT (scenarios/vehicles/scooter-125.scn). */
static void scooter(struct cvt_params *p)
{
	static const char *const sets[] = {
		"Jf=0.005", "Jv=10", "kt=3000", "ct=30", "eta=0.88", "bf=0.0005", "n_idle=1700",
		"k_gov=5", "mass=185", "rw=0.23", "cd=0.8", "area=0.65", "final_drive=9.5", "a=0.2",
		"L=0.6313257", "alpha=14", "ratio_law=forces", "ratio_min=0.3846154", "ratio_max=1.3",
		"ratio0=0.3846154", "m_roller=10", "ramp_travel=10.74", "F_p0=0", "k_p=0", "F_s0=750",
		"k_s=15", "theta_cam=35", "m_shoe=90", "F_shoe=80.5", NULL
	};
	for (const char *const *s = sets; *s; s++)
		set_or_fail(p, *s);
	static const double rpm[] = { 1500, 2500, 3500, 4500, 5500, 6500, 7500, 8500, 9500 };
	static const double nm[] = { 6.0, 7.2, 8.2, 9.0, 9.6, 10.0, 9.8, 9.0, 7.6 };
	struct cvt_error err;
	if (cvt_params_set_curve(p, rpm, nm, 9, &err))
		fail_msg("engine_curve: %s", err.msg);
	set_or_fail(p, "engine=curve");
}

struct config {
	const char *name;
	int forces, clutch;
	const char *sets[5];
	int belt; /* belt_slip on: the belt's coupling before the shoes' */
};

static const struct config configs[] = {
	{ "study", 0, 0, { NULL }, 0 },
	{ "study, paper", 0, 0, { "eta_mode=paper", NULL }, 0 },
	{ "study, torque engine, quadratic loss, rough", 0, 0, { "engine=torque", "bf_law=quadratic", "load=rough", NULL }, 0 },
	{ "study, irregular, grade", 0, 0, { "load=irregular", "grade=8", "final_drive=3", NULL }, 0 },
	{ "schedule with clutch", 0, 1, { "clutch=on", NULL }, 0 },
	{ "schedule with clutch, paper", 0, 1, { "clutch=on", "eta_mode=paper", NULL }, 0 },
	{ "forces", 1, 0, { NULL }, 0 },
	{ "forces with clutch", 1, 1, { "clutch=on", NULL }, 0 },
	{ "forces with clutch, paper, rough", 1, 1, { "clutch=on", "eta_mode=paper", "load=rough", NULL }, 0 },
	/* the belt before the shoes: a weak clamp slips it at every random
	 * state, the default one grips (the shoes open, slipping or locked) */
	{ "forces, belt slipping and clutch", 1, 1, { "clutch=on", "belt_slip=on", "mu_belt=0.05", NULL }, 1 },
	{ "forces, belt slipping and clutch, paper", 1, 1,
	  { "clutch=on", "belt_slip=on", "mu_belt=0.05", "eta_mode=paper", NULL }, 1 },
	{ "forces, belt gripping and clutch", 1, 1, { "clutch=on", "belt_slip=on", NULL }, 1 },
};

static void make_params(const struct config *c, struct cvt_params *p)
{
	cvt_params_default(p);
	if (c->forces)
		scooter(p);
	for (int k = 0; c->sets[k]; k++)
		set_or_fail(p, c->sets[k]);
	struct cvt_error err;
	if (cvt_params_validate(p, &err))
		fail_msg("%s: %s", c->name, err.msg);
}

static int state_of(const struct cvt_model *m, const char *name)
{
	int k = cvt_model_find_state(m, name);
	if (k < 0)
		fail_msg("no state %s", name);
	return k;
}

/* A random state the run could be in at time t: speeds and twist within
 * what the drive line reaches, the ratio (forces law) inside its stops,
 * the bell (clutch) locked to the secondary or slipping below or above it. */
static void random_state(struct cvt_model *m, const struct config *c, double *t, double *y)
{
	cvt_model_initial_state(m, y);
	/* on the ramp (0 to 16 s) or after it, not within 0.1 s of its end */
	*t = uniform(0, 19.8);
	if (*t > 15.9)
		*t += 0.2;
	double wf = uniform(60, 900);
	y[state_of(m, "wf")] = wf;
	y[state_of(m, "twist")] = uniform(-0.3, 0.3) * (c->forces ? 0.1 : 1);
	y[state_of(m, "twist_rate")] = uniform(-5, 5);
	y[state_of(m, "x")] = uniform(0, 800);
	double i = cvt_model_ratio(m, *t, y);
	if (c->forces) {
		double lo = m->p.ratio_min, hi = m->p.ratio_max;
		i = uniform(lo + 0.1 * (hi - lo), hi - 0.1 * (hi - lo));
		y[state_of(m, "ratio")] = i;
		*t = 0;
	}
	if (c->belt) {
		int how = (int)uniform(0, 3);
		y[state_of(m, "w_secondary")] = how == 0 ? i * wf : i * wf * uniform(how == 1 ? 0.2 : 1.05, how == 1 ? 0.95 : 1.5);
	}
	if (c->clutch) {
		int how = (int)uniform(0, 3);
		y[state_of(m, "wb")] = how == 0 ? i * wf : i * wf * uniform(how == 1 ? 0.2 : 1.05, how == 1 ? 0.95 : 1.5);
	}
	for (int j = m->nmotion; j < m->ny; j++)
		y[j] = uniform(-100, 100); /* the ledger: no pass reads it */
	cvt_model_lock_modes(m, *t, y);
}

/*
 * The derivative of E along y_j (j = -1: along t) by a central difference.
 * E is quadratic along each coordinate, E(h) = a + b h + c h^2, so the
 * difference is b exactly for any h, and only rounding is left: about
 * eps (|a| + c h^2) / h, least at h = sqrt(|a| / c). A step that small
 * against the coordinate (a quarter of u when u is near zero) would give
 * eps |a| / h, far beyond 1e-12 of the terms where E is large (the
 * vehicle's 1/2 Jv w_v^2 is megajoules). c comes from a second difference
 * first. hmax bounds the step (t: the schedule's line must not be left).
 */
static double E_at(const struct cvt_model *m, double t, const double *y, int j, double h)
{
	double z[CVT_MAX_STATES];
	memcpy(z, y, sizeof z);
	if (j < 0)
		return cvt_model_stored_energy(m, t + h, z);
	z[j] += h;
	return cvt_model_stored_energy(m, t, z);
}

static double dE_along(const struct cvt_model *m, double t, const double *y, int j, double hmax)
{
	double x = j < 0 ? t : y[j];
	double h = fmin(fmax(fabs(x), 1), hmax);
	double e0 = E_at(m, t, y, j, 0);
	double c = (E_at(m, t, y, j, h) - 2 * e0 + E_at(m, t, y, j, -h)) / (2 * h * h);
	if (c > 0)
		h = fmin(sqrt(fmax(fabs(e0), 1) / c), hmax);
	return (E_at(m, t, y, j, h) - E_at(m, t, y, j, -h)) / (2 * h);
}

static void stored_energy_rate_is_the_ledger_power(void **state)
{
	(void)state;
	double worst = 0;
	for (size_t c = 0; c < sizeof configs / sizeof configs[0]; c++) {
		struct cvt_params p;
		make_params(&configs[c], &p);
		struct cvt_model m;
		struct cvt_error err;
		if (cvt_model_init_with(&m, &p, NULL, 0, &err))
			fail_msg("%s: %s", configs[c].name, err.msg);
		assert_int_equal(cvt_model_find_state(&m, "wb") >= 0, configs[c].clutch);
		assert_int_equal(cvt_model_find_state(&m, "ratio") >= 0, configs[c].forces);
		for (int n = 0; n < 200; n++) {
			double t, y[CVT_MAX_STATES], dy[CVT_MAX_STATES];
			random_state(&m, &configs[c], &t, y);
			if (cvt_model_rhs(&m, t, y, dy))
				fail_msg("%s: the right-hand side is not finite at state %d", configs[c].name, n);
			double rate = 0, scale = 0;
			for (int j = 0; j < m.nmotion; j++) {
				double term = dE_along(&m, t, y, j, INFINITY) * dy[j];
				rate += term;
				scale = fmax(scale, fabs(term));
			}
			/* the schedule's i(t): its line (on the ramp, extended past
			 * its ends) or, after the ramp (t > 16 s), the constant 1 */
			double explicit_t = dE_along(&m, t, y, -1, t < 16 ? INFINITY : 0.5 * (t - 16));
			rate += explicit_t;
			scale = fmax(scale, fabs(explicit_t));
			/* the ledger's rates: dy's ledger block read as a ledger */
			double power = cvt_model_ledger_balance(&m, dy, NULL);
			for (int j = m.nmotion; j < m.ny; j++)
				scale = fmax(scale, fabs(dy[j]));
			assert_true(scale > 0);
			double rel = fabs(rate - power) / scale;
			worst = fmax(worst, rel);
			if (!(rel <= 1e-12))
				fail_msg("%s, state %d (t = %g): dE/dt = %.17g W, ledger %.17g W: %.3g of %.3g W",
					 configs[c].name, n, t, rate, power, rel, scale);
		}
	}
	print_message("worst |dE/dt - ledger power| / largest term: %.2g\n", worst);
}

/* A wrong sign anywhere shows: the identity fails for the paper mode's
 * CVT loss taken with the other sign (the check can fail). */
static void identity_sees_a_wrong_term(void **state)
{
	(void)state;
	struct cvt_params p;
	make_params(&configs[0], &p);
	struct cvt_model m;
	cvt_model_init(&m, &p);
	double t, y[CVT_MAX_STATES], dy[CVT_MAX_STATES];
	random_state(&m, &configs[0], &t, y);
	assert_int_equal(cvt_model_rhs(&m, t, y, dy), 0);
	double rate = dE_along(&m, t, y, -1, 0.1);
	for (int j = 0; j < m.nmotion; j++)
		rate += dE_along(&m, t, y, j, INFINITY) * dy[j];
	dy[m.nmotion + CVT_L_CVT] = -dy[m.nmotion + CVT_L_CVT];
	assert_true(dy[m.nmotion + CVT_L_CVT] != 0);
	double power = cvt_model_ledger_balance(&m, dy, NULL);
	assert_true(fabs(rate - power) > 1e-6 * fabs(rate));
}

/* doc/MODEL.md "Initial state, events and restarts": w_f = n0, i = ratio0,
 * w_v = i w_f, the spring preloaded for the road load, x = 0, the ledger
 * zero; the geometry at i = 0.1: delta = 17.64 deg, r_p = 9.26 mm,
 * r_s = 92.6 mm. */
static void initial_point(void **state)
{
	(void)state;
	struct cvt_params p;
	cvt_params_default(&p);
	struct cvt_model m;
	cvt_model_init(&m, &p);
	double y[CVT_MAX_STATES];
	cvt_model_initial_state(&m, y);
	struct cvt_point pt;
	cvt_model_point(&m, 0, y, 1, 1, &pt);
	double wf = 2000 * 2 * PI / 60;
	assert_true(pt.t == 0 && pt.ratio == 0.1);
	assert_true(fabs(pt.y[CVT_Y_WF] - wf) <= 1e-15 * wf);
	assert_true(fabs(pt.y[CVT_Y_WV] - 0.1 * pt.y[CVT_Y_WF]) <= 1e-15 * pt.y[CVT_Y_WV]);
	assert_true(pt.twist_rate == 0 && pt.y[CVT_Y_X] == 0);
	/* the preload: kt eps = T_ex + b_v w_v^2, so the vehicle starts unaccelerated */
	assert_true(fabs(pt.T_s - (pt.T_ex + pt.T_drag)) <= 1e-13 * pt.T_s);
	assert_true(fabs(p.kt * pt.y[CVT_Y_TWIST] - pt.T_s) <= 1e-13 * pt.T_s);
	/* T_ex = crr m g rw tanh(rw w_v / 0.1) on the flat; drag 1/2 rho cd A rw^3 w_v^2 */
	double wv = pt.y[CVT_Y_WV];
	assert_true(fabs(pt.T_ex - 0.015 * 225 * CVT_GRAVITY * 0.175 * tanh(0.175 * wv / 0.1)) <= 1e-13 * pt.T_ex);
	assert_true(fabs(pt.T_drag - 0.5 * 1.2 * 0.26 * 0.6 * pow(0.175, 3) * wv * wv) <= 1e-13 * pt.T_drag);
	/* 2200 W at 2000 rpm; power to the wheel: T_p = i T_s / eta */
	assert_true(fabs(pt.T_e - 2200 / wf) <= 1e-14 * pt.T_e);
	assert_true(fabs(pt.T_p - 0.1 * pt.T_s / 0.75) <= 1e-14 * pt.T_p);
	assert_true(fabs(pt.v - 0.175 * wv) <= 1e-15 * pt.v);
	for (int j = 0; j < CVT_NL_STUDY; j++)
		assert_true(pt.ledger[j] == 0);
	assert_true(pt.has_geometry);
	assert_true(fabs(pt.geom.delta * 180 / PI - 17.64) < 0.005);
	assert_true(fabs(pt.geom.rp * 1e3 - 9.26) < 0.005);
	assert_true(fabs(pt.geom.rs * 1e3 - 92.6) < 0.05);
	assert_true(fabs(pt.geom.rp - 0.1 * pt.geom.rs) <= 1e-15);
	/* no mechanical part: its fields say so */
	assert_true(isnan(point_channel(&pt, "clutch_state")));
	assert_true(m.nout > 0 && m.nout <= CVT_MAX_OUT);
	for (int k = 0; k < m.nout; k++)
		assert_true(isnan(pt.out[k]));
	assert_true(isnan(point_channel(&pt, "F_p")) && isnan(point_channel(&pt, "throttle")));
	/* without the ledger: NAN there, the rest the same */
	struct cvt_point bare;
	cvt_model_point(&m, 0, y, 0, 0, &bare);
	assert_true(isnan(bare.ledger[CVT_L_ENGINE]));
	assert_true(bare.T_s == pt.T_s && bare.T_p == pt.T_p && bare.y[CVT_Y_WV] == pt.y[CVT_Y_WV]);
	assert_false(bare.has_geometry);
}

/* At random states of every configuration: the point's physical state is
 * the solver's (w_v = w_out / final_drive - u), T_s = kt eps + ct eps',
 * v = rw w_v, T_bf the flywheel's law, and the motion point agrees with
 * the full one bit for bit where it has a value. */
static void point_identities(void **state)
{
	(void)state;
	for (size_t c = 0; c < sizeof configs / sizeof configs[0]; c++) {
		struct cvt_params p;
		make_params(&configs[c], &p);
		struct cvt_model m;
		struct cvt_error err;
		assert_int_equal(cvt_model_init_with(&m, &p, NULL, 0, &err), 0);
		for (int n = 0; n < 50; n++) {
			double t, y[CVT_MAX_STATES];
			random_state(&m, &configs[c], &t, y);
			struct cvt_point pt, mo;
			cvt_model_point(&m, t, y, 1, 0, &pt);
			cvt_model_motion_point(&m, t, y, &mo);
			double wf = y[state_of(&m, "wf")], u = y[state_of(&m, "twist_rate")];
			double eps = y[state_of(&m, "twist")];
			assert_true(pt.y[CVT_Y_WF] == wf && pt.y[CVT_Y_TWIST] == eps && pt.twist_rate == u);
			/* behind the belt a locked clutch's bell turns with the
			 * secondary, which may slip: wb is the final drive's input */
			double cs = point_channel(&pt, "clutch_state"), wb = point_channel(&pt, "n_bell_rpm") * (PI / 30);
			double w_out = cs >= 0 && (cs != 2 || configs[c].belt) ? wb : pt.ratio * wf;
			double wv = w_out / p.final_drive - u;
			assert_true(fabs(pt.y[CVT_Y_WV] - wv) <= 1e-14 * fmax(fabs(wv), fabs(w_out)));
			assert_true(fabs(pt.T_s - (p.kt * eps + p.ct * u)) <= 1e-14 * (fabs(p.kt * eps) + fabs(p.ct * u)));
			assert_true(pt.v == p.rw * pt.y[CVT_Y_WV]);
			double Tbf = p.bf * wf * (p.bf_law == CVT_BF_QUADRATIC ? fabs(wf) : 1);
			assert_true(fabs(pt.T_bf - Tbf) <= 1e-15 * fabs(Tbf));
			assert_int_equal(cs >= 0, configs[c].clutch);
			for (int j = 0; j < m.nledger; j++)
				assert_true(pt.ledger[j] == y[m.nmotion + j]);
			assert_true(mo.t == pt.t && mo.ratio == pt.ratio && mo.v == pt.v && mo.T_s == pt.T_s);
			assert_true(mo.twist_rate == pt.twist_rate);
			/* the outputs it has (the clutch's speeds and state among them) */
			assert_int_equal(point_channel(&mo, "clutch_state") >= 0, configs[c].clutch);
			for (int j = 0; j < m.nout; j++)
				assert_true(isnan(mo.out[j]) || mo.out[j] == pt.out[j]);
			for (int j = 0; j < CVT_NY_STUDY; j++)
				assert_true(mo.y[j] == pt.y[j]);
			assert_true(isnan(mo.T_e) && isnan(mo.ledger[0]));
		}
	}
}

/* Sources count +, losses and work -; sources also alone in *sources. */
static void ledger_balance_by_kind(void **state)
{
	(void)state;
	for (size_t c = 0; c < sizeof configs / sizeof configs[0]; c++) {
		struct cvt_params p;
		make_params(&configs[c], &p);
		struct cvt_model m;
		struct cvt_error err;
		assert_int_equal(cvt_model_init_with(&m, &p, NULL, 0, &err), 0);
		/* the study's seven terms, then the forces law's shift friction
		 * loss (a tally) and the clutch's slip loss */
		assert_int_equal(m.nledger, CVT_NL_STUDY + configs[c].clutch + configs[c].belt +
						    (p.ratio_law == CVT_LAW_FORCES));
		assert_int_equal(m.ledger_term[CVT_L_ENGINE]->kind, CVT_LEDGER_SOURCE);
		assert_int_equal(m.ledger_term[CVT_L_ROAD]->kind, CVT_LEDGER_WORK);
		assert_int_equal(m.ledger_term[CVT_L_DAMPER]->kind, CVT_LEDGER_LOSS);
		/* the energy recovered is counted apart: not in the balance */
		assert_int_equal(m.ledger_term[CVT_L_RECOVERED]->kind, CVT_LEDGER_TALLY);
		/* ... and out of the error norm: the steps are those without it
		 * (test_docs: the README's study run, its steps, bit for bit) */
		assert_true(isinf(m.abs_floor[m.nmotion + CVT_L_RECOVERED]));
		assert_true(m.abs_floor[m.nmotion + CVT_L_CVT] == 1);
		double y[CVT_MAX_STATES];
		for (int j = 0; j < m.nledger; j++) {
			memset(y, 0, sizeof y);
			y[m.nmotion + j] = 3;
			double in = -1, b = cvt_model_ledger_balance(&m, y, &in);
			int source = m.ledger_term[j]->kind == CVT_LEDGER_SOURCE;
			int tally = m.ledger_term[j]->kind == CVT_LEDGER_TALLY;
			assert_true(b == (source ? 3 : tally ? 0 : -3));
			assert_true(in == (source ? 3 : 0));
			assert_int_equal(source, j == CVT_L_ENGINE);
		}
		/* E_e = 100 J in; 10 + 5 + 1 + 2 J lost, 30 J of road work: 52 J stored */
		memset(y, 0, sizeof y);
		double *l = y + m.nmotion;
		l[CVT_L_ENGINE] = 100, l[CVT_L_DAMPER] = 10, l[CVT_L_CVT] = 5, l[CVT_L_FLYWHEEL] = 1;
		l[CVT_L_DRAG] = 2, l[CVT_L_ROAD] = 30;
		double in;
		assert_true(cvt_model_ledger_balance(&m, y, &in) == 52 && in == 100);
		/* the motion states are not the ledger's */
		y[0] = 1e6;
		assert_true(cvt_model_ledger_balance(&m, y, NULL) == 52);
	}
}

/* A non-finite right-hand side is explained by the first quantity behind
 * it in the order the passes make them: the spring's T_s before the
 * coupling's T_2, and T_2 with the coupling and its mode. The final drive
 * zeroed in the model's copy makes T_s / N_fd, the locked clutch's load,
 * infinite while T_s stays finite. */
static void rhs_explain_names_the_coupling(void **state)
{
	(void)state;
	struct cvt_params p;
	make_params(&configs[7], &p);
	set_or_fail(&p, "start=rolling");
	set_or_fail(&p, "n0=5000");
	struct cvt_model m;
	struct cvt_error err;
	assert_int_equal(cvt_model_init_with(&m, &p, NULL, 0, &err), 0);
	double y[CVT_MAX_STATES];
	cvt_model_initial_state(&m, y);
	char why[512];
	m.p.final_drive = 0;
	m.inv_final_drive = INFINITY;
	cvt_model_rhs_explain(&m, 0, y, why, sizeof why);
	print_message("%s\n", why);
	assert_non_null(strstr(why, "the secondary's torque T_2 is not finite (the clutch's equations, clutch locked"));
	y[state_of(&m, "twist")] = NAN;
	cvt_model_rhs_explain(&m, 0, y, why, sizeof why);
	print_message("%s\n", why);
	assert_non_null(strstr(why, "the shaft torque T_s is not finite (the spring)"));
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(stored_energy_rate_is_the_ledger_power),
		cmocka_unit_test(identity_sees_a_wrong_term),
		cmocka_unit_test(initial_point),
		cmocka_unit_test(point_identities),
		cmocka_unit_test(ledger_balance_by_kind),
		cmocka_unit_test(rhs_explain_names_the_coupling),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
