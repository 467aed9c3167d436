/* Engine curve (doc/MODEL.md "Engine curve and throttle"): Fritsch-Carlson interpolation,
 * limiter, governor, corners as events, and the RPM:NM parser. */
#include "cmocka_all.h"
#include <string.h>
#include "cvtbench/core/engine_curve.h"

#define PI 3.14159265358979323846
#define RPM (PI / 30)

static struct cvt_engine_curve curve_of(const char *text, double band_rpm)
{
	struct cvt_engine_curve c;
	struct cvt_error err;
	if (cvt_engine_curve_parse(text, band_rpm * RPM, &c, &err) != 0)
		fail_msg("%s: %s", text, err.msg);
	return c;
}

static void reproduces_linear_data_exactly(void **state)
{
	(void)state;
	/* T = 2 + 0.01 n on the points, unevenly spaced */
	struct cvt_engine_curve c = curve_of("1000:12 1500:17 3000:32 3100:33 6000:62", 200);
	for (double n = 1000.5; n <= 6000; n += 7.3) {
		assert_close(cvt_engine_curve_torque(&c, n * RPM), 2 + 0.01 * n, 1e-12);
		assert_close(cvt_engine_curve_dtorque(&c, n * RPM), 0.01 / RPM, 1e-12);
	}
	struct cvt_engine_curve two = curve_of("2000:5 4000:9", 200);
	assert_close(cvt_engine_curve_torque(&two, 3000 * RPM), 7, 1e-13);
}

static const char *const scooter = "1500:6.0 2500:7.2 3500:8.2 4500:9.0 5500:9.6 6500:10.0 7500:9.8 8500:9.0 9500:7.6";

static void passes_through_the_points_and_never_overshoots(void **state)
{
	(void)state;
	struct cvt_engine_curve c = curve_of(scooter, 200);
	/* a sharp step and a spike: the cases where a plain cubic spline rings */
	struct cvt_engine_curve s = curve_of("1000:1 2000:1.2 2100:10 3000:10.5 3100:2 5000:2.5", 200);
	const struct cvt_engine_curve *cs[] = { &c, &s };
	for (int m = 0; m < 2; m++) {
		const struct cvt_engine_curve *k = cs[m];
		for (int j = 0; j < k->n; j++)
			assert_close(cvt_engine_curve_torque(k, k->w[j]), k->T[j], 1e-12);
		for (int j = 0; j + 1 < k->n; j++) {
			double lo = fmin(k->T[j], k->T[j + 1]), hi = fmax(k->T[j], k->T[j + 1]);
			double prev = k->T[j], dir = k->T[j + 1] - k->T[j];
			for (int q = 1; q <= 400; q++) {
				double w = k->w[j] + (k->w[j + 1] - k->w[j]) * q / 400.0;
				double T = cvt_engine_curve_torque(k, w);
				assert_true(T >= lo - 1e-12 && T <= hi + 1e-12);
				/* monotone on each interval, in the direction of the data */
				assert_true((T - prev) * dir >= -1e-12);
				prev = T;
			}
		}
	}
}

static void is_c1_at_the_knots(void **state)
{
	(void)state;
	struct cvt_engine_curve c = curve_of(scooter, 200);
	const double h = 1e-4; /* rad/s */
	for (int j = 1; j + 1 < c.n; j++) {
		double w = c.w[j];
		double left = (cvt_engine_curve_torque(&c, w) - cvt_engine_curve_torque(&c, w - h)) / h;
		double right = (cvt_engine_curve_torque(&c, w + h) - cvt_engine_curve_torque(&c, w)) / h;
		assert_close(left, right, 1e-5);
		assert_close(cvt_engine_curve_dtorque(&c, w), c.slope[j], 1e-12);
	}
	/* the analytic derivative against central differences inside the intervals */
	for (double n = 1600; n < 9500; n += 97) {
		double w = n * RPM;
		double fd = (cvt_engine_curve_torque(&c, w + h) - cvt_engine_curve_torque(&c, w - h)) / (2 * h);
		assert_close(cvt_engine_curve_dtorque(&c, w), fd, 1e-7);
	}
}

static void constant_below_and_limiter_above(void **state)
{
	(void)state;
	struct cvt_engine_curve c = curve_of(scooter, 200);
	assert_close(cvt_engine_curve_torque(&c, 0), 6.0, 0);
	assert_close(cvt_engine_curve_torque(&c, 1000 * RPM), 6.0, 0);
	assert_close(cvt_engine_curve_torque(&c, 9550 * RPM), 7.6 * 0.75, 1e-12);
	assert_close(cvt_engine_curve_torque(&c, 9600 * RPM), 3.8, 1e-12);
	assert_close(cvt_engine_curve_torque(&c, 9700 * RPM), 0, 1e-12);
	assert_close(cvt_engine_curve_torque(&c, 12000 * RPM), 0, 0);
	assert_close(cvt_engine_curve_dtorque(&c, 9600 * RPM), -7.6 / (200 * RPM), 1e-12);
}

static void throttle_and_idle_governor(void **state)
{
	(void)state;
	struct cvt_engine_curve c = curve_of(scooter, 200);
	struct cvt_throttle_spec t = { .throttle = 0, .w_idle = 1700 * RPM, .k_gov = 5 };
	assert_close(cvt_governor_throttle(&t, 1700 * RPM), 0, 1e-15);
	assert_close(cvt_governor_throttle(&t, 2000 * RPM), 0, 0);
	assert_close(cvt_governor_throttle(&t, 1530 * RPM), 0.5, 1e-12);  /* 5 * 170/1700 */
	assert_close(cvt_governor_throttle(&t, 1000 * RPM), 1, 0);
	assert_close(cvt_engine_curve_output(&c, &t, 1530 * RPM),
		     0.5 * cvt_engine_curve_torque(&c, 1530 * RPM), 1e-12);
	assert_close(cvt_engine_curve_output(&c, &t, 1360 * RPM), 1.0 * 6.0, 1e-12); /* governor full */
	t.throttle = 0.3;
	assert_close(cvt_throttle_effective(&t, 1530 * RPM), 0.5, 1e-12);
	assert_close(cvt_throttle_effective(&t, 1650 * RPM), 0.3, 1e-12);
	assert_close(cvt_engine_curve_output(&c, &t, 6500 * RPM), 3.0, 1e-12);

	/* each event value vanishes exactly at its corner */
	double g[CVT_ENGINE_EV_N];
	cvt_engine_events(&c, &t, 1700 * RPM, g);
	assert_close(g[CVT_ENGINE_EV_IDLE], 0, 1e-12);
	cvt_engine_events(&c, &t, 1700 * RPM * (1 - 1 / 5.0), g);
	assert_close(g[CVT_ENGINE_EV_GOV_FULL], 0, 1e-12);
	double w_cross = 1700 * RPM * (1 - 0.3 / 5);   /* theta_gov = 0.3 */
	cvt_engine_events(&c, &t, w_cross, g);
	assert_close(g[CVT_ENGINE_EV_GOV_CROSS], 0, 1e-12);
	assert_close(cvt_governor_throttle(&t, w_cross), 0.3, 1e-12);
	cvt_engine_events(&c, &t, 9500 * RPM, g);
	assert_close(g[CVT_ENGINE_EV_LIMIT_ON], 0, 1e-12);
	cvt_engine_events(&c, &t, 9700 * RPM, g);
	assert_close(g[CVT_ENGINE_EV_LIMIT_OFF], 0, 1e-12);
	cvt_engine_events(&c, &t, 1500 * RPM, g);
	assert_close(g[CVT_ENGINE_EV_CURVE_LOW], 0, 1e-12);
	/* no governor: its corners never cross */
	t.k_gov = 0;
	cvt_engine_events(&c, &t, 100, g);
	assert_close(g[CVT_ENGINE_EV_IDLE], 1, 0);
	assert_close(g[CVT_ENGINE_EV_GOV_FULL], 1, 0);
	assert_close(g[CVT_ENGINE_EV_GOV_CROSS], 1, 0);
}

/* The interior points are one event (doc/MODEL.md "Knots of a table"):
 * zero at each, one sign change at each and none between, slope +-1 there;
 * a curve of two points has none (the constant 1). */
static void interior_points_are_one_event(void **state)
{
	(void)state;
	struct cvt_engine_curve c = curve_of(scooter, 200);
	struct cvt_throttle_spec t = { .throttle = 1, .w_idle = 1700 * RPM, .k_gov = 5 };
	const double h = 1e-6;
	int changes = 0;
	double prev = cvt_engine_event(&c, &t, 0, CVT_ENGINE_EV_CURVE_KNOTS);
	for (double n = 0; n <= 12000; n += 0.5) {
		double g = cvt_engine_event(&c, &t, n * RPM, CVT_ENGINE_EV_CURVE_KNOTS);
		if ((g > 0) != (prev > 0) && g != 0)
			changes++;
		if (g != 0)
			prev = g;
	}
	assert_int_equal(changes, c.n - 2);
	for (int j = 1; j + 1 < c.n; j++) {
		double w = c.w[j];
		assert_true(cvt_engine_event(&c, &t, w, CVT_ENGINE_EV_CURVE_KNOTS) == 0);
		double slope = (cvt_engine_event(&c, &t, w + h, CVT_ENGINE_EV_CURVE_KNOTS) -
				cvt_engine_event(&c, &t, w - h, CVT_ENGINE_EV_CURVE_KNOTS)) / (2 * h);
		assert_close(fabs(slope), 1, 1e-6);
		/* of opposite signs in the intervals on either side */
		double mid_lo = 0.5 * (c.w[j - 1] + w), mid_hi = 0.5 * (w + c.w[j + 1]);
		assert_true(cvt_engine_event(&c, &t, mid_lo, CVT_ENGINE_EV_CURVE_KNOTS) *
				    cvt_engine_event(&c, &t, mid_hi, CVT_ENGINE_EV_CURVE_KNOTS) < 0);
	}
	/* the first and last points are their own corners, not these */
	assert_true(cvt_engine_event(&c, &t, c.w[0], CVT_ENGINE_EV_CURVE_KNOTS) != 0);
	assert_true(cvt_engine_event(&c, &t, c.w[c.n - 1], CVT_ENGINE_EV_CURVE_KNOTS) != 0);
	struct cvt_engine_curve two = curve_of("2000:5 4000:9", 200);
	assert_close(cvt_engine_event(&two, &t, 3000 * RPM, CVT_ENGINE_EV_CURVE_KNOTS), 1, 0);
	/* without a drag curve its points never cross */
	assert_close(cvt_engine_event(&c, &t, 3000 * RPM, CVT_ENGINE_EV_DRAG_KNOTS), 1, 0);
}

static void expect_error(const char *text, const char *part1, const char *part2)
{
	struct cvt_engine_curve c;
	memset(&c, 0x5a, sizeof c);
	struct cvt_engine_curve before = c;
	struct cvt_error err = { "" };
	assert_int_equal(cvt_engine_curve_parse(text, 200 * RPM, &c, &err), -1);
	if (!strstr(err.msg, part1) || (part2 && !strstr(err.msg, part2)))
		fail_msg("'%s' gave '%s', want '%s' and '%s'", text, err.msg, part1, part2 ? part2 : "");
	assert_memory_equal(&c, &before, sizeof c);  /* untouched on failure */
}

static void parser_names_the_token_and_the_rule(void **state)
{
	(void)state;
	expect_error("1000:5 900:6", "point 2 '900:6' (column 8)", "strictly above");
	expect_error("1000:5   4000:x", "point 2 '4000:x' (column 10)", "torque 'x' is not a number");
	expect_error("1000-5 2000:6", "point 1 '1000-5' (column 1)", "RPM:NM");
	expect_error("1000:5 2000:6:7", "point 2", "one colon");
	expect_error("abc:5 2000:6", "speed 'abc' is not a number", NULL);
	expect_error("nan:5 2000:6", "speed 'nan' is not a number", NULL);
	expect_error("1000:inf 2000:6", "torque 'inf' is not a number", NULL);
	expect_error("1000:-5 2000:6", "torque -5 N*m must not be negative", NULL);
	expect_error("1000:5", "at least 2 points", NULL);
	expect_error("", "at least 2 points", NULL);
	expect_error("1000:5 1000:6", "point 2", "strictly above");

	struct cvt_engine_curve c;
	struct cvt_error err;
	assert_int_equal(cvt_engine_curve_parse("1000:5 2000:6", 0, &c, &err), -1);
	assert_non_null(strstr(err.msg, "band"));
	/* tabs and repeated blanks separate too; rpm is converted to rad/s */
	assert_int_equal(cvt_engine_curve_parse("\t1000:5 \t 2000:6e0 ", 200 * RPM, &c, &err), 0);
	assert_int_equal(c.n, 2);
	assert_close(c.w[1], 2000 * RPM, 1e-12);
	assert_close(c.T[1], 6, 0);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(reproduces_linear_data_exactly),
		cmocka_unit_test(passes_through_the_points_and_never_overshoots),
		cmocka_unit_test(is_c1_at_the_knots),
		cmocka_unit_test(constant_below_and_limiter_above),
		cmocka_unit_test(throttle_and_idle_governor),
		cmocka_unit_test(interior_points_are_one_event),
		cmocka_unit_test(parser_names_the_token_and_the_rule),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
