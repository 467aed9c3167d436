/*
 * Sweep machinery without the simulator: axis parsing (lists, grids, words,
 * errors), the point numbering, shards, and the worker pool: same rows in
 * the same order for 1, 2 and 4 jobs, failing points recorded, a worker
 * that dies replaced, interruption.
 */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cvtbench/analysis/sweep.h"
#include "cvtbench/process/pool.h"

static void test_axis_list_and_range(void **state)
{
	(void)state;
	struct cvt_sweep_axis ax;
	assert_int_equal(cvt_sweep_axis_parse(&ax, "ct=5,10,15,20", NULL), 0);
	assert_string_equal(ax.param->name, "ct");
	assert_int_equal(ax.n, 4);
	assert_true(ax.values[0] == 5 && ax.values[3] == 20);
	cvt_sweep_axis_free(&ax);

	assert_int_equal(cvt_sweep_axis_parse(&ax, "rate=0.06:0.5:0.01", NULL), 0);
	assert_int_equal(ax.n, 45); /* 0.06 .. 0.5 inclusive */
	assert_true(ax.values[0] == 0.06);
	assert_true(ax.values[7] == 0.13);   /* tidy, not 0.13000000000000001 */
	assert_true(ax.values[44] == 0.5);
	char buf[64];
	cvt_sweep_format_value(ax.param, ax.values[7], buf, sizeof buf);
	assert_string_equal(buf, "0.13");
	cvt_sweep_axis_free(&ax);

	/* n0 is in rpm at the edges: values stay in user units */
	assert_int_equal(cvt_sweep_axis_parse(&ax, "n0=1000:3000:1000", NULL), 0);
	assert_int_equal(ax.n, 3);
	assert_true(ax.values[2] == 3000);
	cvt_sweep_axis_free(&ax);

	/* words */
	assert_int_equal(cvt_sweep_axis_parse(&ax, "load=smooth,irregular", NULL), 0);
	assert_int_equal(ax.n, 2);
	cvt_sweep_format_value(ax.param, ax.values[1], buf, sizeof buf);
	assert_string_equal(buf, "irregular");
	cvt_sweep_axis_free(&ax);

	/* a single value is a list of one */
	assert_int_equal(cvt_sweep_axis_parse(&ax, "kt=1e3", NULL), 0);
	assert_int_equal(ax.n, 1);
	assert_true(ax.values[0] == 1000);
	cvt_sweep_format_value(ax.param, ax.values[0], buf, sizeof buf);
	assert_string_equal(buf, "1000");
	cvt_sweep_axis_free(&ax);
}

static void test_axis_errors(void **state)
{
	(void)state;
	struct cvt_sweep_axis ax;
	struct cvt_error err;
	assert_int_equal(cvt_sweep_axis_parse(&ax, "rat=1,2", &err), -1);
	assert_string_equal(err.msg, "--vary: unknown parameter 'rat' (did you mean 'rate'?)");
	assert_null(ax.values);
	assert_int_equal(cvt_sweep_axis_parse(&ax, "ct", &err), -1);
	assert_string_equal(err.msg, "--vary 'ct' must be NAME=LIST or NAME=FROM:TO:STEP");
	assert_int_equal(cvt_sweep_axis_parse(&ax, "ct=", &err), -1);
	assert_string_equal(err.msg, "--vary ct: no values");
	assert_int_equal(cvt_sweep_axis_parse(&ax, "ct=5,,6", &err), -1);
	assert_int_equal(cvt_sweep_axis_parse(&ax, "ct=5,abc", &err), -1);
	assert_non_null(strstr(err.msg, "--vary ct: "));
	assert_int_equal(cvt_sweep_axis_parse(&ax, "ct=5,-1", &err), -1); /* out of range */
	assert_non_null(strstr(err.msg, "--vary ct: "));
	assert_non_null(strstr(err.msg, "-1"));
	assert_int_equal(cvt_sweep_axis_parse(&ax, "ct=5:1:1", &err), -1);
	assert_string_equal(err.msg, "--vary ct: range '5:1:1': FROM must not exceed TO");
	assert_int_equal(cvt_sweep_axis_parse(&ax, "load=smooth,bumpy", &err), -1);
	assert_int_equal(cvt_sweep_axis_parse(&ax, "eta=0.5:1.5:0.5", &err), -1); /* 1.5 > 1 */
	assert_null(ax.values);
}

static void test_point_numbering(void **state)
{
	(void)state;
	double a[2] = { 1, 2 }, b[3] = { 10, 20, 30 };
	struct cvt_sweep_axis axes[2] = { { NULL, 2, a }, { NULL, 3, b } };
	assert_int_equal(cvt_sweep_count(axes, 2), 6);
	size_t idx[2];
	cvt_sweep_point(axes, 2, 0, idx);
	assert_true(idx[0] == 0 && idx[1] == 0);
	cvt_sweep_point(axes, 2, 4, idx); /* first axis outermost */
	assert_true(idx[0] == 1 && idx[1] == 1);
	cvt_sweep_point(axes, 2, 5, idx);
	assert_true(idx[0] == 1 && idx[1] == 2);
	assert_int_equal(cvt_sweep_count(axes, 0), 1);
	struct cvt_sweep_axis big[3] = { { NULL, 100000, a }, { NULL, 100000, a }, { NULL, 2, a } };
	assert_int_equal(cvt_sweep_count(big, 3), 0); /* over the limit */
}

static void test_shard_parse(void **state)
{
	(void)state;
	long k, n;
	struct cvt_error err;
	assert_int_equal(cvt_sweep_shard_parse("2/3", &k, &n, &err), 0);
	assert_true(k == 2 && n == 3);
	assert_int_equal(cvt_sweep_shard_parse("0/3", &k, &n, &err), -1);
	assert_string_equal(err.msg, "--shard '0/3' must be K/N with 1 <= K <= N");
	assert_int_equal(cvt_sweep_shard_parse("4/3", &k, &n, &err), -1);
	assert_int_equal(cvt_sweep_shard_parse("1/", &k, &n, &err), -1);
	assert_int_equal(cvt_sweep_shard_parse("1/2x", &k, &n, &err), -1);
	assert_int_equal(cvt_sweep_shard_parse("x", &k, &n, &err), -1);
	assert_int_equal(cvt_sweep_shard_size(10, 1, 3), 4); /* 0 3 6 9 */
	assert_int_equal(cvt_sweep_shard_size(10, 2, 3), 3); /* 1 4 7 */
	assert_int_equal(cvt_sweep_shard_size(10, 3, 3), 3); /* 2 5 8 */
	assert_int_equal(cvt_sweep_shard_size(2, 3, 3), 0);
}

/* ---- the pool with a synthetic point function ---- */

#define NPTS 300

struct collect {
	long points[NPTS];
	double m0[NPTS], m1[NPTS];
	int ok[NPTS];
	char err[NPTS][CVT_ERROR_MAX];
	int n;
	int stop_after;            /* row fn returns 1 after this many (0: never) */
	volatile sig_atomic_t *flag;
};

/* Deterministic metrics of p; p % 7 == 3 fails; p == crash_at kills its process. */
static long crash_at = -1;

static int point_fn(void *ctx, long p, double *m, struct cvt_error *err)
{
	(void)ctx;
	if (p == crash_at)
		raise(SIGKILL);
	if (p % 7 == 3)
		return cvt_error_set(err, "point %ld refused", p);
	double s = 0;
	for (int k = 1; k <= 2000 + (int)(p % 5) * 500; k++) /* uneven work */
		s += sin((double)(p * k));
	m[0] = (double)p * 0.5;
	m[1] = s;
	return 0;
}

static int row_fn(void *ctx, const struct cvt_pool_result *r)
{
	struct collect *c = ctx;
	assert_true(c->n < NPTS);
	c->points[c->n] = r->point;
	c->ok[c->n] = r->ok;
	c->m0[c->n] = r->metrics[0];
	c->m1[c->n] = r->metrics[1];
	snprintf(c->err[c->n], sizeof c->err[0], "%s", r->ok ? "" : r->error);
	c->n++;
	if (c->flag && c->n == c->stop_after)
		*c->flag = 1;
	else if (c->stop_after && c->n == c->stop_after)
		return 1;
	return 0;
}

static int execute(struct collect *c, long count, long k, long n, int jobs)
{
	memset(c->points, 0, sizeof c->points);
	c->n = 0;
	struct cvt_pool run = {
		.count = count, .shard_k = k, .shard_n = n, .nmetrics = 2, .jobs = jobs,
		.point = point_fn, .point_ctx = NULL, .row = row_fn, .row_ctx = c,
		.stop = c->flag,
	};
	struct cvt_error err;
	return cvt_pool_run(&run, &err);
}

static void test_pool_same_for_any_jobs(void **state)
{
	(void)state;
	static struct collect one, two, four;
	assert_int_equal(execute(&one, 250, 1, 1, 1), CVT_POOL_FAILED_POINTS);
	assert_int_equal(execute(&two, 250, 1, 1, 2), CVT_POOL_FAILED_POINTS);
	assert_int_equal(execute(&four, 250, 1, 1, 4), CVT_POOL_FAILED_POINTS);
	assert_int_equal(one.n, 250);
	assert_int_equal(two.n, 250);
	assert_int_equal(four.n, 250);
	for (int i = 0; i < 250; i++) {
		assert_int_equal(one.points[i], i); /* in order */
		assert_int_equal(two.points[i], i);
		assert_int_equal(four.points[i], i);
		assert_int_equal(one.ok[i], i % 7 != 3);
		assert_int_equal(two.ok[i], one.ok[i]);
		assert_int_equal(four.ok[i], one.ok[i]);
		if (one.ok[i]) {
			/* bit for bit */
			assert_memory_equal(&one.m1[i], &two.m1[i], sizeof(double));
			assert_memory_equal(&one.m1[i], &four.m1[i], sizeof(double));
			assert_true(four.m0[i] == i * 0.5);
		} else {
			char want[64];
			snprintf(want, sizeof want, "point %d refused", i);
			assert_string_equal(one.err[i], want);
			assert_string_equal(four.err[i], want);
		}
	}
}

static void test_pool_all_ok(void **state)
{
	(void)state;
	static struct collect c;
	assert_int_equal(execute(&c, 3, 1, 1, 2), CVT_POOL_OK); /* 0 1 2: none fails */
	assert_int_equal(c.n, 3);
	assert_int_equal(execute(&c, 0, 1, 1, 2), CVT_POOL_OK); /* empty */
	assert_int_equal(c.n, 0);
}

static void test_pool_shards(void **state)
{
	(void)state;
	static struct collect whole, part;
	assert_int_equal(execute(&whole, 100, 1, 1, 2), CVT_POOL_FAILED_POINTS);
	int seen[100] = { 0 };
	for (long k = 1; k <= 3; k++) {
		execute(&part, 100, k, 3, 2);
		assert_int_equal(part.n, cvt_sweep_shard_size(100, k, 3));
		for (int i = 0; i < part.n; i++) {
			long p = part.points[i];
			assert_int_equal(p % 3, k - 1);
			assert_int_equal(p, (k - 1) + 3 * i); /* in order within the shard */
			seen[p]++;
			assert_memory_equal(&part.m1[i], &whole.m1[p], sizeof(double));
		}
	}
	for (int p = 0; p < 100; p++)
		assert_int_equal(seen[p], 1);
}

static void test_pool_worker_dies(void **state)
{
	(void)state;
	static struct collect c;
	crash_at = 11;
	int st = execute(&c, 40, 1, 1, 2);
	crash_at = -1;
	assert_int_equal(st, CVT_POOL_FAILED_POINTS);
	assert_int_equal(c.n, 40);
	assert_false(c.ok[11]);
	assert_non_null(strstr(c.err[11], "worker died: signal 9"));
	assert_true(c.ok[12] && c.m0[12] == 6.0); /* the sweep went on */
	assert_true(c.ok[39]);
}

static void test_pool_stops(void **state)
{
	(void)state;
	static struct collect c;
	volatile sig_atomic_t flag = 0;
	c.stop_after = 5;
	c.flag = &flag;                 /* the "SIGINT handler" sets it after 5 rows */
	assert_int_equal(execute(&c, 200, 1, 1, 2), CVT_POOL_STOPPED);
	assert_true(c.n >= 5 && c.n < 200);
	flag = 0;
	assert_int_equal(execute(&c, 200, 1, 1, 1), CVT_POOL_STOPPED);
	assert_int_equal(c.n, 5);
	c.flag = NULL;                  /* the row function asks to stop */
	assert_int_equal(execute(&c, 200, 1, 1, 2), CVT_POOL_STOPPED);
	assert_int_equal(c.n, 5);
	c.stop_after = 0;
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_axis_list_and_range),
		cmocka_unit_test(test_axis_errors),
		cmocka_unit_test(test_point_numbering),
		cmocka_unit_test(test_shard_parse),
		cmocka_unit_test(test_pool_same_for_any_jobs),
		cmocka_unit_test(test_pool_all_ok),
		cmocka_unit_test(test_pool_shards),
		cmocka_unit_test(test_pool_worker_dies),
		cmocka_unit_test(test_pool_stops),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
