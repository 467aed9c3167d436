/*
 * The metrics of analysis.h on signals whose answers are known in closed
 * form: settling of an exponential, the first peak of a step response, the
 * frequency of a damped oscillation on a trend, the positive part of a sine,
 * the end of a linear ramp, and the bounded history's decimation.
 */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdlib.h>

#include "cvtbench/analysis/analysis.h"

#include "cvtbench/core/constants.h"

static void test_history_exact_when_short(void **state)
{
	(void)state;
	struct cvt_history h;
	cvt_history_init(&h, 0.5, 1e-3, 0);
	assert_int_equal(h.n, 0);
	assert_null(h.v);
	for (int k = 0; k < 10000; k++)
		cvt_history_push(&h, k * 0.25);
	assert_int_equal(h.n, 10000);
	assert_int_equal(h.factor, 1);
	assert_false(h.failed);
	assert_true(h.v[1234] == 1234 * 0.25);
	assert_true(fabs(cvt_history_time(&h, 1234) - (0.5 + 1.234)) < 1e-12);
	assert_true(cvt_history_step(&h) == 1e-3);
	cvt_history_free(&h);
	assert_null(h.v);
}

/* With max = 8 and inputs 0, 1, 2, ... each held sample is the mean of its block. */
static void test_history_decimates(void **state)
{
	(void)state;
	struct cvt_history h;
	cvt_history_init(&h, 0, 1, 8);
	for (int k = 0; k < 8; k++)
		cvt_history_push(&h, k);
	assert_int_equal(h.n, 8);
	assert_int_equal(h.factor, 1);
	cvt_history_push(&h, 8); /* full: halves; 8 opens a pair */
	assert_int_equal(h.factor, 2);
	assert_int_equal(h.n, 4);
	cvt_history_push(&h, 9);
	assert_int_equal(h.n, 5);
	for (size_t i = 0; i < 5; i++) {
		/* block i holds inputs 2i, 2i+1: mean 2i + 0.5, time 2i + 0.5 */
		assert_true(h.v[i] == 2.0 * (double)i + 0.5);
		assert_true(cvt_history_time(&h, i) == 2.0 * (double)i + 0.5);
	}
	for (int k = 10; k < 100; k++)
		cvt_history_push(&h, k);
	/* 100 inputs into at most 8 slots: factor 16, 6 full blocks */
	assert_int_equal(h.factor, 16);
	assert_int_equal(h.n, 6);
	for (size_t i = 0; i < h.n; i++) {
		double mid = 16.0 * (double)i + 7.5;
		assert_true(fabs(h.v[i] - mid) < 1e-12);
		assert_true(fabs(cvt_history_time(&h, i) - mid) < 1e-12);
	}
	assert_true(cvt_history_step(&h) == 16);
	cvt_history_free(&h);
}

/* y = e^{-t}: |y - 0| falls below 5 % of |1 - 0| at t = ln 20. */
static void test_settle_time_exponential(void **state)
{
	(void)state;
	size_t n = 10001;
	double dt = 1e-3, *y = malloc(n * sizeof *y);
	for (size_t i = 0; i < n; i++)
		y[i] = exp(-(double)i * dt);
	double ts = cvt_settle_time(y, n, 0, dt, 1.0, 0.0, 0.05);
	assert_true(fabs(ts - log(20.0)) < 1e-6);
	/* the time offset is honoured; a 1 % band takes ln 100 */
	assert_true(fabs(cvt_settle_time(y, n, 2.0, dt, 1.0, 0.0, 0.01) - (2.0 + log(100.0))) < 1e-6);
	free(y);
}

/* Decaying oscillation about 3 from a peak of 5: last exit of the 0.1 band. */
static void test_settle_time_oscillation(void **state)
{
	(void)state;
	size_t n = 20001;
	double dt = 1e-3, *y = malloc(n * sizeof *y);
	for (size_t i = 0; i < n; i++) {
		double t = (double)i * dt;
		y[i] = 3.0 + 2.0 * exp(-0.5 * t) * cos(2 * CVT_PI * t);
	}
	double ts = cvt_settle_time(y, n, 0, dt, 5.0, 3.0, 0.05);
	/* the answer: the last t with |2 e^{-t/2} cos(2 pi t)| = 0.1 */
	double g = fabs(2.0 * exp(-0.5 * ts) * cos(2 * CVT_PI * ts));
	assert_true(fabs(g - 0.1) < 1e-6);
	assert_true(ts > 5.0 && ts < 6.0); /* e^{-t/2} = 0.05 at t = 6.0 */
	for (double t = ts + 0.001; t < 20; t += 0.001)
		assert_true(fabs(2.0 * exp(-0.5 * t) * cos(2 * CVT_PI * t)) <= 0.1 + 1e-9);
	free(y);
}

static void test_settle_time_edges(void **state)
{
	(void)state;
	double flat[5] = { 2, 2, 2, 2, 2 };
	assert_true(cvt_settle_time(flat, 5, 1.0, 0.5, 2, 2, 0.05) == 1.0); /* never out */
	double late[5] = { 0, 0, 0, 0, 9 };
	assert_true(cvt_settle_time(late, 5, 0, 0.5, 9, 0, 0.05) == 2.0); /* last sample out */
}

static void test_first_peak(void **state)
{
	(void)state;
	/* underdamped step response 1 - e^{-zwt}(cos wd t + ...) peaks at pi / wd */
	size_t n = 5000;
	double dt = 1e-3, w = 2 * CVT_PI * 1.5, z = 0.1, wd = w * sqrt(1 - z * z);
	double *y = malloc(n * sizeof *y);
	for (size_t i = 0; i < n; i++) {
		double t = (double)i * dt;
		y[i] = 1 - exp(-z * w * t) * (cos(wd * t) + z / sqrt(1 - z * z) * sin(wd * t));
	}
	size_t i = cvt_first_peak(y, n);
	assert_true(fabs((double)i * dt - CVT_PI / wd) <= dt);
	double mono[4] = { 1, 2, 3, 4 };
	assert_int_equal(cvt_first_peak(mono, 4), 4);
	double plateau[5] = { 0, 1, 1, 0.5, 2 }; /* first of a flat top */
	assert_int_equal(cvt_first_peak(plateau, 5), 1);
	free(y);
}

/*
 * A damped 1.04 Hz oscillation riding on a slow ramp and an offset (what the
 * twist looks like during a ratio ramp): the dominant frequency is the
 * oscillation's to better than 1 %.
 */
static void test_dominant_frequency(void **state)
{
	(void)state;
	size_t n = 15000;
	double dt = 1e-3, f = 1.0382, *y = malloc(n * sizeof *y);
	for (size_t i = 0; i < n; i++) {
		double t = (double)i * dt;
		y[i] = 0.5 + 0.01 * t + 0.2 * exp(-0.2 * t) * cos(2 * CVT_PI * f * t + 0.3);
	}
	double got;
	assert_int_equal(cvt_dominant_frequency(y, n, dt, &got, NULL), 0);
	assert_true(fabs(got - f) < 0.01 * f);
	/* too short a record: 0, no error */
	assert_int_equal(cvt_dominant_frequency(y, 5, dt, &got, NULL), 0);
	assert_true(got == 0);
	y[3] = NAN;
	struct cvt_error err;
	assert_int_equal(cvt_dominant_frequency(y, n, dt, &got, &err), -1);
	free(y);
}

/* The positive half of sin over whole periods integrates to 2 per period. */
static void test_positive_integral_sine(void **state)
{
	(void)state;
	size_t n = 30001;
	double *t = malloc(n * sizeof *t), *f = malloc(n * sizeof *f);
	for (size_t k = 0; k < n; k++) {
		t[k] = (double)k * (6 * CVT_PI / (double)(n - 1));
		f[k] = sin(t[k]);
	}
	assert_true(fabs(cvt_positive_integral(t, f, n) - 6.0) < 1e-6); /* 3 periods */
	free(t);
	free(f);
}

/* Piecewise-linear data: the sign changes give exact triangles. */
static void test_positive_integral_linear(void **state)
{
	(void)state;
	double t[4] = { 0, 1, 2, 4 }, f[4] = { -1, 3, -1, -5 };
	/* 0..1: rises through 0 at 0.25: 0.75*3/2; 1..2: falls, 0 at 1.75: 0.75*3/2 */
	assert_true(fabs(cvt_positive_integral(t, f, 4) - 2.25) < 1e-15);
	double g[2] = { 2, 4 };
	assert_true(cvt_positive_integral(t, g, 2) == 3.0);
	assert_true(cvt_positive_integral(t, g, 1) == 0.0);
	assert_true(cvt_positive_integral(t, g, 0) == 0.0);
}

/* Ratio 0.1 -> 1 at 0.07 /s ends at 0.9 / 0.07 = 12.857142857 s, off the grid. */
static void test_ramp_end(void **state)
{
	(void)state;
	double s = 0.07, end = 0.9 / s;
	struct cvt_ramp_tracker r;
	cvt_ramp_tracker_init(&r);
	assert_true(cvt_ramp_end(&r) == 0);
	for (int k = 0; k <= 20000; k++) {
		double t = k * 1e-3;
		double ratio = t < end ? 0.1 + s * t : 1.0;
		double rate = t < end ? s : 0.0;
		cvt_ramp_tracker_add(&r, t, ratio, rate);
		if (k == 10000)
			assert_true(isnan(cvt_ramp_end(&r))); /* still moving */
	}
	assert_true(fabs(cvt_ramp_end(&r) - end) < 1e-9);

	/* ramp up, hold, ramp down: the last ramp's end counts */
	cvt_ramp_tracker_init(&r);
	for (int k = 0; k <= 3000; k++) {
		double t = k * 1e-3, ratio, rate;
		if (t < 1)
			ratio = 0.1 + 0.5 * t, rate = 0.5;
		else if (t < 2)
			ratio = 0.6, rate = 0;
		else if (t < 2.5)
			ratio = 0.6 - 0.5 * (t - 2), rate = -0.5;
		else
			ratio = 0.35, rate = 0;
		cvt_ramp_tracker_add(&r, t, ratio, rate);
	}
	assert_true(fabs(cvt_ramp_end(&r) - 2.5) < 1e-9);

	/* never moves */
	cvt_ramp_tracker_init(&r);
	for (int k = 0; k < 10; k++)
		cvt_ramp_tracker_add(&r, k * 0.1, 1.0, 0.0);
	assert_true(cvt_ramp_end(&r) == 0);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_history_exact_when_short),
		cmocka_unit_test(test_history_decimates),
		cmocka_unit_test(test_settle_time_exponential),
		cmocka_unit_test(test_settle_time_oscillation),
		cmocka_unit_test(test_settle_time_edges),
		cmocka_unit_test(test_first_peak),
		cmocka_unit_test(test_dominant_frequency),
		cmocka_unit_test(test_positive_integral_sine),
		cmocka_unit_test(test_positive_integral_linear),
		cmocka_unit_test(test_ramp_end),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
