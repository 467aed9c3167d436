/* Shortest round-trip number text: exact read-back, minimal length, and the
 * values whose rounded forms contradicted the range messages (issue 13). */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>

#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cvtbench/core/numfmt.h"

static void expect_text(double v, const char *want)
{
	char buf[CVT_NUM_MAX];
	int n = cvt_num_format(v, buf, sizeof buf);
	assert_int_equal(n, (int)strlen(want));
	assert_string_equal(buf, want);
	assert_string_equal(cvt_num(v).s, want);
}

static void test_the_contradicting_messages(void **state)
{
	(void)state;
	/* eta = 1 "out of range (0, 1]", time 21 "after t_end = 21", window 3600 "(0, 3600]" */
	expect_text(nextafter(1.0, 2.0), "1.0000000000000002");
	expect_text(nextafter(21.0, 22.0), "21.000000000000004");
	expect_text(nextafter(3600.0, 4000.0), "3600.0000000000005");
	expect_text(1.0, "1");
	expect_text(21.0, "21");
	expect_text(3600.0, "3600");
}

static void test_short_values_stay_short(void **state)
{
	(void)state;
	expect_text(0.1, "0.1");
	expect_text(0.7, "0.7");
	expect_text(2.9999999999999991, "2.999999999999999");
	expect_text(1e5, "100000");
	expect_text(1.5e15, "1.5e+15");
	expect_text(0.1 + 0.2, "0.30000000000000004");
	expect_text(-0.5, "-0.5");
	expect_text(0.0, "0");
	expect_text(-0.0, "-0");
	expect_text(1e300, "1e+300");
	expect_text(320, "320");
	expect_text(123456789, "123456789");
}

static void test_extremes(void **state)
{
	(void)state;
	expect_text(DBL_MAX, "1.7976931348623157e+308");
	expect_text(DBL_MIN, "2.2250738585072014e-308");
	expect_text(5e-324, "5e-324"); /* the smallest subnormal: one digit reads back */
	expect_text(INFINITY, "inf");
	expect_text(-INFINITY, "-inf");
	char buf[CVT_NUM_MAX];
	cvt_num_format(NAN, buf, sizeof buf);
	assert_true(strstr(buf, "nan") != NULL);
}

static void test_truncates_like_snprintf(void **state)
{
	(void)state;
	char buf[4];
	int n = cvt_num_format(nextafter(1.0, 2.0), buf, sizeof buf);
	assert_int_equal(n, 18);
	assert_string_equal(buf, "1.0");
}

/* Every double read back exactly, and one digit fewer would not: a seeded
 * sample of raw bit patterns (normals, subnormals, both signs). 20000 of
 * them in make test (200000 were 3.6 s CPU, the most per check of any unit
 * test); make soak runs 2000000 (tests/soak-numfmt.sh): CVT_NUMFMT_SAMPLES
 * sets the count, the same sequence longer. */
static void test_round_trip_and_minimal(void **state)
{
	(void)state;
	uint64_t x = 0x9e3779b97f4a7c15u;
	const char *env = getenv("CVT_NUMFMT_SAMPLES");
	long samples = env && atol(env) > 0 ? atol(env) : 20000;
	long checked = 0;
	for (long k = 0; k < samples; k++) {
		x ^= x << 13;
		x ^= x >> 7;
		x ^= x << 17;
		double v;
		memcpy(&v, &x, sizeof v);
		if (!isfinite(v))
			continue;
		char buf[CVT_NUM_MAX];
		cvt_num_format(v, buf, sizeof buf);
		double back = strtod(buf, NULL);
		assert_true(back == v);
		/* the digits used: the precision that produced it (whole
		 * parts below 1e15 start at their digit count) */
		int first = fabs(v) >= 1 && fabs(v) < 1e15 ? (int)floor(log10(fabs(v))) + 1 : 1;
		int prec = 0;
		for (int p = first; p <= 17; p++) {
			char tmp[CVT_NUM_MAX];
			snprintf(tmp, sizeof tmp, "%.*g", p, v);
			if (!strcmp(tmp, buf)) {
				prec = p;
				break;
			}
		}
		assert_true(prec >= 1);
		if (prec > first) {
			char shorter[CVT_NUM_MAX];
			snprintf(shorter, sizeof shorter, "%.*g", prec - 1, v);
			assert_true(strtod(shorter, NULL) != v);
		}
		checked++;
	}
	/* finite: all but the NaN and infinity patterns (1 in 2048) */
	assert_true(checked > samples - samples / 20);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_the_contradicting_messages),
		cmocka_unit_test(test_short_values_stay_short),
		cmocka_unit_test(test_extremes),
		cmocka_unit_test(test_truncates_like_snprintf),
		cmocka_unit_test(test_round_trip_and_minimal),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
