/* The locked clutch's fold at the torque cam's corner (doc/MODEL.md "The
 * fold's sliding mode"): the corner's measure (cvt_clutch_fold_at) and the
 * sliding mode's boundary layer (cvt_clutch_fold_layer) on a toy shift law
 * whose one state is the ratio. */
#include "cmocka_all.h"
#include "cvtbench/core/clutch.h"

/*
 * i'(T) = K (i_star - i) - q T_c tanh(|T|/T_c) - p max(T, 0): the thrust
 * ratio's c_q |T| (q, saturating as the shift rate does) and the cam (p)
 * slow the shift as |T| grows, a corner at T = 0. Just below it di'/dT = q,
 * so G- = S q (S = dT_req/di'); above it -(p + q).
 */
struct toy {
	double K, i_star, q, T_c, p;
	double i; /* the state */
};

static double toy_rate(double T, void *ctx)
{
	const struct toy *y = ctx;
	return y->K * (y->i_star - y->i) - y->q * y->T_c * tanh(fabs(T) / y->T_c) - y->p * fmax(T, 0);
}

static struct cvt_clutch_spec spec(void)
{
	struct cvt_clutch_spec c = { .n_shoes = 3, .m_shoe = 0.09, .r_shoe = 0.045, .F_shoe = 80, .mu = 0.4,
				     .R_drum = 0.0625, .J_bell = 0.004, .self_energise = 1.3 };
	return c;
}

/* engine braking: the engine's drag and the wheel's load both negative, the
 * power flowing back (e = eta, fixed for the segment) */
static struct cvt_clutch_line line_at(const struct toy *y)
{
	struct cvt_clutch_line l = { .J_f = 0.02, .A = -2, .T_load = -5, .i = y->i, .w_f = 700, .eta = 0.85,
				     .eta_paper = 0, .e_mode = -1 };
	return l;
}

static double S_of(const struct cvt_clutch_spec *c, const struct cvt_clutch_line *l)
{
	return l->J_f * c->J_bell * l->w_f / (l->J_f + l->eta * l->i * l->i * c->J_bell);
}

/* h(T) = T_req(i'(T)) - T */
static double h(const struct cvt_clutch_spec *c, struct toy *y, double T)
{
	struct cvt_clutch_line l = line_at(y);
	struct cvt_clutch_locked r;
	cvt_clutch_locked_eval(c, &l, toy_rate(T, y), &r);
	return r.T_req - T;
}

/* the ratio at which sigma = h(0) = 0: the fold (h(0) falls as i grows) */
static double fold_ratio(const struct cvt_clutch_spec *c, struct toy *y)
{
	double lo = 0.5, hi = 2;
	for (int k = 0; k < 200; k++) {
		y->i = 0.5 * (lo + hi);
		if (h(c, y, 0) > 0)
			lo = y->i;
		else
			hi = y->i;
	}
	return 0.5 * (lo + hi);
}

/* the far root, below the unstable one: h > 0 far down, < 0 near the corner */
static double far_root(const struct cvt_clutch_spec *c, struct toy *y)
{
	double lo = -1e4, hi = -1e-3;
	assert_true(h(c, y, lo) > 0 && h(c, y, hi) < 0);
	for (int k = 0; k < 200; k++) {
		double m = 0.5 * (lo + hi);
		if (h(c, y, m) > 0)
			lo = m;
		else
			hi = m;
	}
	return 0.5 * (lo + hi);
}

static struct toy toy(void)
{
	struct toy y = { .K = 20, .i_star = 1.1, .q = 1, .T_c = 10, .p = 0.5, .i = 1 };
	return y;
}

static void the_corner_is_a_fold_where_the_near_pair_meets(void **state)
{
	(void)state;
	struct cvt_clutch_spec c = spec();
	struct toy y = toy();
	double i_f = fold_ratio(&c, &y);
	y.i = i_f;
	struct cvt_clutch_line l = line_at(&y);
	double S = S_of(&c, &l);
	assert_true(S * y.q > 1); /* G- > 1: h rises below the corner */
	struct cvt_clutch_fold f;
	assert_int_equal(cvt_clutch_fold_at(&c, &l, toy_rate, &y, 1e-6, 1e-6, &f), 1);
	assert_close(f.sigma, 0, 1e-9);
	/* the one-sided slopes G -/+ minus 1 */
	assert_close(f.d_minus, S * y.q - 1, 1e-6);
	assert_close(f.d_plus, -S * (y.q + y.p) - 1, 1e-6);
	/* before the fold the near root lies well above the corner: not on it */
	y.i = i_f - 1e-3;
	l = line_at(&y);
	assert_true(h(&c, &y, 0) > 1e-4);
	assert_int_equal(cvt_clutch_fold_at(&c, &l, toy_rate, &y, 1e-6, 1e-6, &f), 0);
	assert_true(f.d_minus > 0 && f.d_plus < 0); /* the kink is there all the same */
	/* a weak torque term (G- < 1): h falls on both sides, the root goes on
	 * below the corner, no fold */
	y.q = 0.2;
	y.i = fold_ratio(&c, &y);
	l = line_at(&y);
	assert_int_equal(cvt_clutch_fold_at(&c, &l, toy_rate, &y, 1e-6, 1e-6, &f), 0);
	assert_true(f.d_minus < 0);
}

/*
 * The layer holds the state on sigma = 0 with the sliding torque: here only
 * the ratio moves (i' = u), so d sigma/dt = sigma'(i) u = 0 asks u = 0, and
 * the sliding torque is T_req at u = 0. The near branch's field brings the
 * state to the fold (u > 0, sigma falls), the far root's sends it back
 * (u < 0): Filippov's hull holds u = 0 and T_s between T_far and 0.
 */
static void the_layer_slides_on_the_fold_with_the_torque_between_the_branches(void **state)
{
	(void)state;
	struct cvt_clutch_spec c = spec();
	struct toy y = toy();
	y.i = fold_ratio(&c, &y);
	double T_far = far_root(&c, &y);
	/* the two sides' ratio rates: near (T_n = 0 at the fold) and far */
	assert_true(toy_rate(0, &y) > 0);
	assert_true(toy_rate(T_far, &y) < 0);
	double dt = 1e-5, sigma0 = 0;
	struct cvt_clutch_locked r;
	double u = NAN, leave = NAN;
	for (int k = 0; k < 20000; k++) { /* 0.2 s: thousands of the layer's time constants */
		struct cvt_clutch_line l = line_at(&y);
		assert_int_equal(cvt_clutch_fold_layer(&c, &l, toy_rate, &y, 1e3, &r, &u, &leave), 0);
		if (k == 0)
			sigma0 = h(&c, &y, 0);
		y.i += dt * u;
	}
	struct cvt_clutch_line l = line_at(&y);
	double S = S_of(&c, &l);
	double sigma = h(&c, &y, 0);
	/* on the surface: sigma within the layer's offset S u_0 / g of 0, and
	 * there at rest (d sigma/dt = sigma'(i) u = 0) */
	assert_close(sigma0, 0, 1e-9);
	assert_true(fabs(sigma) <= 2 * S * toy_rate(0, &y) / 1e3);
	assert_close(u, 0, 1e-9);
	/* the torque is T_req(u), (1 + g) sigma, and the sliding torque T_req(0) */
	assert_close(r.T_req, 1001 * sigma, 1e-9);
	struct cvt_clutch_locked at_rest;
	cvt_clutch_locked_eval(&c, &l, 0, &at_rest);
	assert_close(r.T_req, at_rest.T_req, 1e-9);
	/* between the branches, and the exit's value says so */
	assert_true(r.T_req < 0 && r.T_req > far_root(&c, &y));
	assert_true(leave > 0);
	/* the locked equations hold at that rate (the ledger's) */
	assert_close(l.J_f * r.dw_f, l.A - r.e * l.i * r.T_req, 1e-12);
}

/* The exit: the same value falls through 0 where the near root is back
 * (sigma > 0: T > 0) and where the torque passes the far root (h(T) > 0). */
static void the_layer_leaves_where_the_torque_leaves_the_hull(void **state)
{
	(void)state;
	struct cvt_clutch_spec c = spec();
	struct toy y = toy();
	double i_f = fold_ratio(&c, &y);
	struct cvt_clutch_locked r;
	double u, leave;
	/* the near root back: sigma > 0 */
	y.i = i_f - 1e-4;
	struct cvt_clutch_line l = line_at(&y);
	assert_int_equal(cvt_clutch_fold_layer(&c, &l, toy_rate, &y, 1e3, &r, &u, &leave), 0);
	assert_true(r.T_req > 0 && leave < 0);
	/* a little past the fold: inside the hull */
	y.i = i_f + 1e-6;
	l = line_at(&y);
	assert_int_equal(cvt_clutch_fold_layer(&c, &l, toy_rate, &y, 1e3, &r, &u, &leave), 0);
	assert_true(r.T_req < 0 && r.T_req > far_root(&c, &y) && leave > 0);
	assert_close(leave, fmin(-r.T_req, -h(&c, &y, r.T_req)), 1e-12);
	/* far past it the layer's torque lies below the far root: out */
	y.i = i_f + 0.2;
	l = line_at(&y);
	assert_int_equal(cvt_clutch_fold_layer(&c, &l, toy_rate, &y, 1e3, &r, &u, &leave), 0);
	assert_true(r.T_req < far_root(&c, &y) && leave < 0);
	/* the shift's last trial is at the torque carried */
	assert_close(u, toy_rate(0, &y) + 1e3 * h(&c, &y, 0) / S_of(&c, &l), 1e-9);
	/* no layer without the flywheel turning forward */
	l.w_f = 0;
	assert_int_equal(cvt_clutch_fold_layer(&c, &l, toy_rate, &y, 1e3, &r, &u, &leave), -1);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(the_corner_is_a_fold_where_the_near_pair_meets),
		cmocka_unit_test(the_layer_slides_on_the_fold_with_the_torque_between_the_branches),
		cmocka_unit_test(the_layer_leaves_where_the_torque_leaves_the_hull),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
