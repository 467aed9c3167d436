/*
 * The ratio schedule (schedule.h) directly, against doc/MODEL.md "Ratio
 * schedule and belt geometry": i moves linearly at the rate toward its
 * target and stays there; accelerate from 0.1 to 1 at 0.05625 /s takes
 * 16 s; retargeting and a new rate keep i continuous; the kink is the time
 * the target is reached, and none is left once it is.
 */
#include "cmocka_all.h"

#include <math.h>

#include "cvtbench/core/schedule.h"

static void the_study_ramp(void **state)
{
	(void)state;
	struct cvt_schedule s;
	cvt_schedule_init(&s, 0, 0.1, 0.05625, CVT_TARGET_MAX, 1);
	assert_true(fabs(cvt_schedule_kink(&s) - 16) <= 16 * 2e-16);
	assert_true(cvt_schedule_ratio(&s, 0) == 0.1);
	assert_true(fabs(cvt_schedule_ratio(&s, 8) - 0.55) <= 1e-15);
	assert_true(cvt_schedule_ratio_rate(&s, 8) == 0.05625);
	/* at and after the kink: the target exactly, no rate */
	assert_true(cvt_schedule_ratio(&s, cvt_schedule_kink(&s)) == 1);
	assert_true(cvt_schedule_ratio(&s, 21) == 1);
	assert_true(cvt_schedule_ratio_rate(&s, 16.5) == 0);
	/* the line between: linear in t (equal steps, equal changes) */
	for (double t = 0; t < 15; t += 1.25)
		assert_true(fabs((cvt_schedule_ratio(&s, t + 1) - cvt_schedule_ratio(&s, t)) - 0.05625) <= 1e-15);
}

static void decelerate_and_hold(void **state)
{
	(void)state;
	struct cvt_schedule s;
	cvt_schedule_init(&s, 0, 0.1, 0.05625, CVT_TARGET_MAX, 1);
	/* decelerate at t = 8 (i = 0.55): back to 0.1 in 0.45 / 0.05625 = 8 s */
	cvt_schedule_retarget(&s, 8, CVT_TARGET_MIN, 0.1);
	assert_true(s.t0 == 8 && fabs(s.i0 - 0.55) <= 1e-15);
	assert_true(fabs(cvt_schedule_kink(&s) - 16) <= 1e-14);
	assert_true(cvt_schedule_ratio_rate(&s, 9) == -0.05625);
	assert_true(fabs(cvt_schedule_ratio(&s, 12) - 0.325) <= 1e-15);
	assert_true(cvt_schedule_ratio(&s, 17) == 0.1);
	/* hold: the target is the ratio of the moment, so no kink */
	double now = cvt_schedule_ratio(&s, 10);
	cvt_schedule_retarget(&s, 10, CVT_TARGET_VALUE, now);
	assert_true(isinf(cvt_schedule_kink(&s)));
	assert_true(cvt_schedule_ratio(&s, 10) == now && cvt_schedule_ratio(&s, 1e6) == now);
	assert_true(cvt_schedule_ratio_rate(&s, 10) == 0);
}

/* Every change re-anchors the line at its time: i is continuous across it
 * (bit for bit at the change), only the slope changes. */
static void changes_keep_the_ratio_continuous(void **state)
{
	(void)state;
	struct cvt_schedule s;
	cvt_schedule_init(&s, 0, 0.1, 0.05625, CVT_TARGET_MAX, 1);
	double before = cvt_schedule_ratio(&s, 4);
	cvt_schedule_set_rate(&s, 4, 0.25);
	assert_true(cvt_schedule_ratio(&s, 4) == before);
	assert_true(cvt_schedule_ratio_rate(&s, 4) == 0.25);
	/* from 0.325 at t = 4 to 1 at 0.25 /s: 2.7 s */
	assert_true(fabs(cvt_schedule_kink(&s) - 6.7) <= 1e-14);
	before = cvt_schedule_ratio(&s, 5);
	cvt_schedule_retarget(&s, 5, CVT_TARGET_VALUE, 0.4);
	assert_true(cvt_schedule_ratio(&s, 5) == before);
	assert_true(cvt_schedule_ratio_rate(&s, 5) == -0.25);
	assert_true(fabs(cvt_schedule_kink(&s) - (5 + (before - 0.4) / 0.25)) <= 1e-14);
	/* a target the line has already reached: it stays there */
	cvt_schedule_init(&s, 3, 0.7, 1, CVT_TARGET_VALUE, 0.7);
	assert_true(isinf(cvt_schedule_kink(&s)));
	assert_true(cvt_schedule_ratio(&s, 100) == 0.7);
	/* a retarget after the kink starts from the target */
	cvt_schedule_init(&s, 0, 0.1, 0.5, CVT_TARGET_MAX, 1);
	cvt_schedule_retarget(&s, 10, CVT_TARGET_MIN, 0.1);
	assert_true(s.i0 == 1 && s.t0 == 10);
	assert_true(fabs(cvt_schedule_kink(&s) - 11.8) <= 1e-14);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(the_study_ramp),
		cmocka_unit_test(decelerate_and_hold),
		cmocka_unit_test(changes_keep_the_ratio_continuous),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
