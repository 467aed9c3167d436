/* The one grow helper (include/cvtbench/core/grow.h): amortized growth,
 * contents kept, byte counts that overflow size_t refused at the exact
 * boundary with the block untouched, and zero sizes. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>

#include <errno.h>
#include <stdlib.h>

#include "cvtbench/core/grow.h"

static void test_growth_is_geometric(void **state)
{
	(void)state;
	assert_int_equal(cvt_grow_capacity(0, 1, 8), 24);
	assert_int_equal(cvt_grow_capacity(24, 25, 8), 60);
	assert_int_equal(cvt_grow_capacity(1000, 1001, 1), 1524);
	/* a need beyond the next step is met exactly */
	assert_int_equal(cvt_grow_capacity(10, 5000, 4), 5000);
	/* enough already: unchanged */
	assert_int_equal(cvt_grow_capacity(100, 100, 4), 100);
	assert_int_equal(cvt_grow_capacity(100, 3, 4), 100);

	/* one append at a time: few reallocs, capacity always enough */
	int *v = NULL;
	size_t alloc = 0, grows = 0;
	for (size_t n = 0; n < 100000; n++) {
		size_t before = alloc;
		assert_int_equal(CVT_GROW(&v, &alloc, n + 1), 0);
		assert_true(alloc >= n + 1);
		grows += alloc != before;
		v[n] = (int)n;
	}
	assert_true(grows < 30);
	free(v);
}

static void test_contents_are_kept(void **state)
{
	(void)state;
	double *v = NULL;
	size_t alloc = 0;
	for (size_t n = 0; n < 5000; n++) {
		assert_int_equal(CVT_GROW(&v, &alloc, n + 1), 0);
		v[n] = 0.5 * (double)n;
	}
	for (size_t n = 0; n < 5000; n++)
		assert_true(v[n] == 0.5 * (double)n);
	free(v);
}

static void test_overflow_is_refused_at_the_boundary(void **state)
{
	(void)state;
	/* the largest count whose byte count fits is allowed (capped), one more is not */
	assert_int_equal(cvt_grow_capacity(0, SIZE_MAX / 8, 8), SIZE_MAX / 8);
	assert_int_equal(cvt_grow_capacity(0, SIZE_MAX / 8 + 1, 8), 0);
	assert_int_equal(cvt_grow_capacity(SIZE_MAX / 8 - 1, SIZE_MAX / 8, 8), SIZE_MAX / 8);
	/* the 3/2 step near the top stops at the largest count, it does not wrap */
	assert_int_equal(cvt_grow_capacity(SIZE_MAX / 3, SIZE_MAX / 3 + 1, 1), (SIZE_MAX / 3 + 16) / 2 * 3);
	assert_int_equal(cvt_grow_capacity(SIZE_MAX / 3 * 2, SIZE_MAX / 3 * 2 + 1, 1), SIZE_MAX);
	assert_int_equal(cvt_grow_capacity(SIZE_MAX - 1, SIZE_MAX, 1), SIZE_MAX);
	/* elements so large that fewer than 16 fit */
	assert_int_equal(cvt_grow_capacity(0, 1, SIZE_MAX / 4), 4);
	assert_int_equal(cvt_grow_capacity(0, 5, SIZE_MAX / 4), 0);

	/* refused without a realloc: the block, its contents and alloc stay */
	long *v = NULL;
	size_t alloc = 0;
	assert_int_equal(CVT_GROW(&v, &alloc, 3), 0);
	v[0] = 7;
	long *before = v;
	size_t had = alloc;
	assert_int_equal(CVT_GROW(&v, &alloc, SIZE_MAX / sizeof *v + 1), EOVERFLOW);
	assert_ptr_equal(v, before);
	assert_int_equal(alloc, had);
	assert_int_equal(v[0], 7);
	assert_int_equal(CVT_GROW_EXACT(&v, &alloc, SIZE_MAX / sizeof *v + 1), EOVERFLOW);
	assert_ptr_equal(v, before);
	assert_int_equal(alloc, had);
	free(v);
}

static void test_exact_growth(void **state)
{
	(void)state;
	short *v = NULL;
	size_t alloc = 0;
	assert_int_equal(CVT_GROW_EXACT(&v, &alloc, 5), 0);
	assert_int_equal(alloc, 5);
	for (int k = 0; k < 5; k++)
		v[k] = (short)(k * k);
	assert_int_equal(CVT_GROW_EXACT(&v, &alloc, 3), 0);
	assert_int_equal(alloc, 5);
	assert_int_equal(CVT_GROW_EXACT(&v, &alloc, 6), 0);
	assert_int_equal(alloc, 6);
	for (int k = 0; k < 5; k++)
		assert_int_equal(v[k], k * k);
	free(v);
}

static void test_zero_sizes(void **state)
{
	(void)state;
	/* nothing needed: nothing allocated, no error */
	char *p = NULL;
	size_t alloc = 0;
	assert_int_equal(CVT_GROW(&p, &alloc, 0), 0);
	assert_null(p);
	assert_int_equal(alloc, 0);
	/* zero-byte elements are a caller's mistake, not a zero-byte realloc */
	assert_int_equal(cvt_grow(&p, &alloc, 4, 0), EINVAL);
	assert_int_equal(cvt_grow_exact(&p, &alloc, 4, 0), EINVAL);
	assert_null(p);
	assert_int_equal(alloc, 0);
	assert_int_equal(cvt_grow_capacity(0, 4, 0), 0);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_growth_is_geometric),
		cmocka_unit_test(test_contents_are_kept),
		cmocka_unit_test(test_overflow_is_refused_at_the_boundary),
		cmocka_unit_test(test_exact_growth),
		cmocka_unit_test(test_zero_sizes),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
