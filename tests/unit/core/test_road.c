/* Road load: doc/MODEL.md "Engine, flywheel and road" formulas written out independently here. */
#include "cmocka_all.h"
#include "cvtbench/core/params.h"
#include "cvtbench/core/road.h"

#define PI 3.14159265358979323846

static double frac(double v) { return v - floor(v); }

static double rough_by_hand(double x, double seed)
{
	double sum = 0;
	for (int k = 1; k <= 8; k++) {
		double lambda = 10 * pow(0.05, (k - 1) / 7.0);
		sum += sin(2 * PI * x / lambda + 2 * PI * frac((k + seed) * 0.6180339887498949));
	}
	return sqrt(2.0 / 8) * sum;
}

static void rough_multiplier_matches_formula(void **state)
{
	(void)state;
	const double xs[] = { 0, 0.3, 3.7, 12.5, 99.99, 1234.5 };
	for (size_t k = 0; k < sizeof xs / sizeof xs[0]; k++) {
		for (double seed = 0; seed < 3; seed++) {
			double want = 1 + 0.5 * rough_by_hand(xs[k], seed);
			assert_close(cvt_road_multiplier(CVT_LOAD_ROUGH, xs[k], 0.5, 8, seed), want, 1e-12);
		}
	}
}

static void rough_noise_has_unit_rms(void **state)
{
	(void)state;
	double sum2 = 0;
	long n = 0;
	for (double x = 0; x < 2000; x += 0.01, n++)
		sum2 += pow(cvt_road_rough_noise(x, 0), 2);
	assert_close(sqrt(sum2 / (double)n), 1.0, 0.02);
}

static void bumps_where_the_formula_puts_them(void **state)
{
	(void)state;
	double seed = 2;
	double xj = 5;
	for (int j = 1; j <= 30; j++) {
		/* peak of bump j at its middle, nothing just outside it */
		assert_close(cvt_road_multiplier(CVT_LOAD_IRREGULAR, xj + 0.2, 0.5, 8, seed), 9, 1e-12);
		assert_close(cvt_road_multiplier(CVT_LOAD_IRREGULAR, xj + 0.1, 0.5, 8, seed), 1 + 8 * 0.5, 1e-9);
		assert_close(cvt_road_multiplier(CVT_LOAD_IRREGULAR, xj - 1e-6, 0.5, 8, seed), 1, 0);
		assert_close(cvt_road_multiplier(CVT_LOAD_IRREGULAR, xj + 0.4 + 1e-6, 0.5, 8, seed), 1, 0);
		xj += 15 * (0.5 + frac((j + seed) * 0.6180339887498949));
	}
	assert_close(cvt_road_multiplier(CVT_LOAD_SMOOTH, 5.2, 0.5, 8, 0), 1, 0);
}

static void cursor_walks_both_ways(void **state)
{
	(void)state;
	struct cvt_bump_cursor c;
	cvt_bump_cursor_init(&c, 0);
	cvt_bump_cursor_seek(&c, 4.99);
	assert_int_equal(c.j, 0);
	cvt_bump_cursor_seek(&c, 500);
	long j = c.j;
	double xj = c.xj;
	assert_true(xj <= 500 && cvt_bump_next_start(&c) > 500);
	cvt_bump_cursor_seek(&c, 5.0);
	assert_int_equal(c.j, 1);
	assert_close(c.xj, 5.0, 1e-9);
	cvt_bump_cursor_seek(&c, 500);
	assert_int_equal(c.j, j);
	assert_close(c.xj, xj, 1e-9);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(rough_multiplier_matches_formula),
		cmocka_unit_test(rough_noise_has_unit_rms),
		cmocka_unit_test(bumps_where_the_formula_puts_them),
		cmocka_unit_test(cursor_walks_both_ways),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
