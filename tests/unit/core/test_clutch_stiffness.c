/*
 * The stiffness test counts the belt's slope where the belt slips on the
 * primary ahead of the shoes (belt_slip on; doc/MODEL.md "Stiff corners"):
 * the slipping belt's torque on the primary, its capacity T_cap,1, grows
 * with the rollers' thrust, which grows as w_f^2, and holds the flywheel
 * back at the rate (dT_p/dw_f) / J_f. Measured here on the model's own
 * torque, a difference quotient of T_p in w_f at a state where the belt
 * slips.
 */
#include "cmocka_all.h"
#include "simtest.h"
#include "cvtbench/core/model.h"

#include <string.h>

/* the scooter with the belt's slip on, a light primary side, heavy rollers
 * and a weak clamp (a capacity of ~3 N*m), rolling at 6000 rpm at full
 * throttle: the locked belt would carry more, so it starts slipping; light
 * shoes behind it (1 g, whose slope's rate e i^2 dT_cc/dw_2 / J_f, counted
 * at ratio_max, stays below the belt's) and no damper (ct 0), whose rate
 * would otherwise be of the belt's order */
static void slipping_belt(struct cvt_params *p)
{
	scooter_125(p);
	set_or_fail(p, "belt_slip=on");
	set_or_fail(p, "Jf=0.0001");
	set_or_fail(p, "J_secondary=0.002");
	set_or_fail(p, "ct=0");
	set_or_fail(p, "mu_belt=0.002");
	set_or_fail(p, "m_roller=400");
	set_or_fail(p, "start=rolling");
	set_or_fail(p, "n0=6000");
	set_or_fail(p, "m_shoe=1");
	set_or_fail(p, "F_shoe=1");
	struct cvt_error err;
	if (cvt_params_validate(p, &err))
		fail_msg("slipping belt: %s", err.msg);
}

static void the_slipping_belts_slope_is_counted(void **state)
{
	(void)state;
	struct cvt_params p;
	slipping_belt(&p);
	static struct cvt_model m;
	struct cvt_error err;
	assert_int_equal(cvt_model_init_with(&m, &p, NULL, 0, &err), 0);
	double y[CVT_MAX_STATES];
	cvt_model_initial_state(&m, y);
	struct cvt_quantities q0, q1;
	cvt_model_quantities(&m, 0, y, &q0);
	/* the belt slips: the primary turns faster than the secondary side
	 * behind the belt, i w_f > w_secondary once the slip has started; at
	 * the start they are equal and the torque is the capacity's */
	int belt = cvt_model_find_ledger(&m, "belt slip loss");
	assert_true(belt >= 0);
	double wf = y[CVT_Z_WF], dw = 1e-6 * wf;
	double y1[CVT_MAX_STATES];
	memcpy(y1, y, sizeof y1);
	y1[CVT_Z_WF] = wf + dw;
	cvt_model_quantities(&m, 0, y1, &q1);
	double rate = (q1.T_p - q0.T_p) / dw / p.Jf;
	/* the capacity grows as w_f^2: about 2 T_p / w_f */
	assert_true(q0.T_p > 0);
	assert_true(rate > 0.5 * 2 * q0.T_p / wf / p.Jf);
	/* well above the other parts' rates: the shift's 2 k_shift w_f (13 /s),
	 * the light shoes' (< 40 /s), no damper */
	assert_true(rate > 4 * 2 * 0.01 * wf); /* k_shift 0.01 */
	assert_true(cvt_model_stiffness(&m, 0, y) >= 0.99 * rate);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(the_slipping_belts_slope_is_counted),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
