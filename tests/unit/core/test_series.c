/* History ring buffers: order, overwrite, bounded memory, decimation. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>

#include "cvtbench/core/series.h"

static void push_t(struct cvt_series *s, double t)
{
	double row[3] = { t, 2 * t, -t };
	cvt_series_push(s, row);
}

static void test_push_in_order(void **state)
{
	(void)state;
	struct cvt_series s;
	assert_int_equal(cvt_series_init(&s, 8, 3, NULL), 0);
	assert_int_equal(cvt_series_count(&s), 0);
	assert_null(cvt_series_row(&s, 0));
	for (int k = 0; k < 5; k++)
		push_t(&s, k);
	assert_int_equal(cvt_series_count(&s), 5);
	for (int k = 0; k < 5; k++) {
		const double *r = cvt_series_row(&s, (size_t)k);
		assert_true(r[0] == k && r[1] == 2 * k && r[2] == -k);
	}
	assert_true(isnan(cvt_series_at(&s, 5, 0)));
	assert_true(isnan(cvt_series_at(&s, 0, 3)));
	assert_true(cvt_series_at(&s, 4, 1) == 8);
	cvt_series_free(&s);
}

static void test_overwrites_oldest_and_memory_is_bounded(void **state)
{
	(void)state;
	struct cvt_series s;
	assert_int_equal(cvt_series_init(&s, 100, 3, NULL), 0);
	size_t bytes = cvt_series_bytes(&s);
	assert_int_equal(bytes, 100 * 3 * sizeof(double));
	for (long k = 0; k < 1000000; k++)
		push_t(&s, (double)k);
	assert_int_equal(cvt_series_count(&s), 100);
	assert_int_equal(cvt_series_bytes(&s), bytes);
	/* the newest 100 rows, oldest first */
	assert_true(cvt_series_row(&s, 0)[0] == 999900);
	assert_true(cvt_series_row(&s, 99)[0] == 999999);
	for (size_t k = 1; k < 100; k++)
		assert_true(cvt_series_row(&s, k)[0] == cvt_series_row(&s, k - 1)[0] + 1);
	cvt_series_clear(&s);
	assert_int_equal(cvt_series_count(&s), 0);
	push_t(&s, 7);
	assert_true(cvt_series_row(&s, 0)[0] == 7);
	cvt_series_free(&s);
	cvt_series_free(&s); /* twice is harmless */
}

static void test_lower_bound(void **state)
{
	(void)state;
	struct cvt_series s;
	assert_int_equal(cvt_series_init(&s, 10, 3, NULL), 0);
	for (int k = 0; k < 25; k++) /* wraps: holds t = 15..24 */
		push_t(&s, k * 0.5);
	assert_int_equal(cvt_series_lower_bound(&s, -1), 0);
	assert_int_equal(cvt_series_lower_bound(&s, 7.5), 0);
	assert_int_equal(cvt_series_lower_bound(&s, 7.6), 1);
	assert_int_equal(cvt_series_lower_bound(&s, 10.0), 5);
	assert_int_equal(cvt_series_lower_bound(&s, 12.0), 9);
	assert_int_equal(cvt_series_lower_bound(&s, 12.1), 10);
	cvt_series_free(&s);
}

static void test_decimation(void **state)
{
	(void)state;
	struct cvt_series s;
	assert_int_equal(cvt_series_init(&s, 1000, 3, NULL), 0);
	assert_int_equal(cvt_series_set_decimation(&s, 3), 3);
	for (int k = 0; k < 10; k++)
		push_t(&s, k);
	/* kept: 0, 3, 6, 9 */
	assert_int_equal(cvt_series_count(&s), 4);
	assert_true(cvt_series_row(&s, 1)[0] == 3 && cvt_series_row(&s, 3)[0] == 9);

	/* raising to a multiple thins from the oldest row (the history keeps
	 * its start), spacing stays even */
	cvt_series_set_decimation(&s, 1);
	cvt_series_clear(&s);
	for (int k = 0; k < 11; k++)
		push_t(&s, k);
	assert_int_equal(cvt_series_set_decimation(&s, 2), 2);
	assert_int_equal(cvt_series_count(&s), 6);  /* 0 2 4 6 8 10 */
	for (size_t k = 0; k < 6; k++)
		assert_true(cvt_series_row(&s, k)[0] == 2.0 * (double)k);
	push_t(&s, 11); /* skipped */
	push_t(&s, 12); /* kept */
	assert_int_equal(cvt_series_count(&s), 7);
	assert_true(cvt_series_row(&s, 6)[0] == 12);

	/* where the newest row is not on the new grid: the start is kept, and
	 * the next kept row is k pushes after the last kept one */
	cvt_series_set_decimation(&s, 1);
	cvt_series_clear(&s);
	for (int k = 0; k < 11; k++)
		push_t(&s, k);
	assert_int_equal(cvt_series_set_decimation(&s, 3), 3);
	assert_int_equal(cvt_series_count(&s), 4);  /* 0 3 6 9 */
	for (size_t k = 0; k < 4; k++)
		assert_true(cvt_series_row(&s, k)[0] == 3.0 * (double)k);
	push_t(&s, 11); /* skipped (10 was) */
	assert_int_equal(cvt_series_count(&s), 4);
	push_t(&s, 12); /* kept: 3 after 9 */
	assert_int_equal(cvt_series_count(&s), 5);
	assert_true(cvt_series_row(&s, 4)[0] == 12);
	/* twice: from 3 to 6, the phase carried in pushes */
	push_t(&s, 13);
	assert_int_equal(cvt_series_set_decimation(&s, 6), 6); /* 0 6 12 kept; 13 one push since */
	assert_int_equal(cvt_series_count(&s), 3);
	assert_true(cvt_series_row(&s, 2)[0] == 12);
	for (int k = 14; k <= 18; k++)
		push_t(&s, k);
	assert_int_equal(cvt_series_count(&s), 4);
	assert_true(cvt_series_row(&s, 3)[0] == 18);

	/* a factor that is not a multiple starts over */
	cvt_series_set_decimation(&s, 3);
	assert_int_equal(cvt_series_count(&s), 0);
	assert_int_equal(cvt_series_set_decimation(&s, 0), 1);
	cvt_series_free(&s);
}

static void test_bad_sizes(void **state)
{
	(void)state;
	struct cvt_series s;
	struct cvt_error err;
	assert_int_equal(cvt_series_init(&s, 0, 3, &err), -1);
	assert_int_equal(cvt_series_init(&s, 3, 0, &err), -1);
	push_t(&s, 1); /* no storage: ignored */
	assert_int_equal(cvt_series_count(&s), 0);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_push_in_order),
		cmocka_unit_test(test_overwrites_oldest_and_memory_is_bounded),
		cmocka_unit_test(test_lower_bound),
		cmocka_unit_test(test_decimation),
		cmocka_unit_test(test_bad_sizes),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
