/*
 * Case preparation (case.h): every error of every source in one list (the
 * file's, its includes', the overrides'), the default case's errors without
 * a file, the start's cross-parameter constraints left to the points when a
 * sweep varies one, and runs that report bad input and failures apart.
 */
#include "cmocka_all.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cvtbench/process/case.h"

static char dir[64];

static int setup(void **state)
{
	(void)state;
	snprintf(dir, sizeof dir, "/tmp/cvt-case-XXXXXX");
	return mkdtemp(dir) ? 0 : -1;
}

static char *write_scn(const char *name, const char *text)
{
	static char path[128];
	snprintf(path, sizeof path, "%s/%s", dir, name);
	FILE *fp = fopen(path, "w");
	fputs(text, fp);
	fclose(fp);
	return path;
}

static int teardown(void **state)
{
	(void)state;
	unlink(write_scn("bad.scn", ""));
	unlink(write_scn("cross.scn", ""));
	unlink(write_scn("ok.scn", ""));
	return rmdir(dir);
}

/* Sorted diagnostics as lines. */
static const char *text_of(struct cvt_diags *d)
{
	static char buf[4096];
	size_t used = 0;
	buf[0] = '\0';
	cvt_diags_sort(d);
	for (size_t k = 0; k < d->n; k++) {
		char line[1024];
		cvt_diag_format(&d->v[k], line, sizeof line);
		used += (size_t)snprintf(buf + used, sizeof buf - used, "%s\n", line);
	}
	return buf;
}

static void test_every_error(void **state)
{
	(void)state;
	/* a parse error, a range error, and two bad overrides */
	char *path = write_scn("bad.scn", "set ct =-1\nfrobnicate\n");
	char p[128];
	snprintf(p, sizeof p, "%s", path);
	const char *sets[] = { "xx=1", "ct=nan" };
	struct cvt_case c;
	struct cvt_diags d = { 0 };
	assert_int_equal(cvt_case_prepare(&c, p, NULL, sets, 2, 0, &d), -1);
	char want[2048];
	snprintf(want, sizeof want,
		 "%s:1:8: error: ct = -1 is out of range: allowed [0, 10000] N*m*s/rad\n"
		 "%s:2:1: error: unknown command 'frobnicate'\n"
		 "--set xx=1: unknown parameter 'xx' (see 'cvtbench params')\n"
		 "--set ct=nan: invalid value 'nan' for ct: not a finite number\n", p, p);
	assert_int_equal(d.n, 4);
	assert_string_equal(text_of(&d), want);
	assert_string_equal(c.label, "bad");
	cvt_diags_free(&d);
	cvt_case_free(&c);
}

static void test_default_case(void **state)
{
	(void)state;
	const char *sets[] = { "ratio_min=0.5", "ratio_max=0.4" };
	struct cvt_case c;
	struct cvt_diags d = { 0 };
	assert_int_equal(cvt_case_prepare(&c, NULL, NULL, sets, 2, 0, &d), -1);
	assert_int_equal(d.n, 1);
	assert_null(d.v[0].file); /* no file the user has */
	/* at the --set that made the constraint fail, with the other one */
	assert_string_equal(d.v[0].msg, "--set ratio_max=0.4: ratio_min = 0.5 exceeds ratio_max = 0.4 "
			    "(with ratio_min (--set ratio_min=0.5))");
	assert_string_equal(c.label, "default");
	cvt_diags_free(&d);
	cvt_case_free(&c);

	/* the same with the cross check left to a sweep's points */
	assert_int_equal(cvt_case_prepare(&c, NULL, NULL, sets, 2, CVT_CASE_VARIED_CROSS, &d), 0);
	assert_int_equal(d.n, 0);
	cvt_case_free(&c);

	/* a good one: the starting parameters with the overrides applied */
	const char *one[] = { "ct=12" };
	assert_int_equal(cvt_case_prepare(&c, NULL, NULL, one, 1, 0, &d), 0);
	assert_close(c.start.ct, 12, 0);
	cvt_case_free(&c);
}

static void test_runs(void **state)
{
	(void)state;
	char p[128];
	snprintf(p, sizeof p, "%s", write_scn("ok.scn", "set t_end 1\nat 0.5 set ct 10\n"));
	struct cvt_case c;
	struct cvt_diags d = { 0 };
	assert_int_equal(cvt_case_prepare(&c, p, NULL, NULL, 0, 0, &d), 0);
	struct cvt_error err;
	struct cvt_summary s;
	cvt_summary_init(&s);
	assert_int_equal(cvt_case_run(&c, NULL, 0, NULL, 0, &s, &err), CVT_CASE_OK);
	assert_true(s.energy_residual < 1e-6);
	assert_int_equal(s.samples, 1001);
	/* a point whose overrides break the constraints is bad input */
	const char *bad[] = { "ratio0=0.9", "ratio_max=0.5" };
	cvt_summary_init(&s);
	assert_int_equal(cvt_case_run(&c, bad, 2, NULL, 0, &s, &err), CVT_CASE_INVALID);
	assert_non_null(strstr(err.msg, "ratio0 = 0.9 is outside"));
	/* samples: rows of t and the channels, every `every` */
	int ch[1] = { 0 };
	struct cvt_samples smp;
	assert_int_equal(cvt_case_collect(&c, NULL, 0, 0.25, 0, ch, 1, &smp, &err), CVT_CASE_OK);
	assert_int_equal(smp.n, 5);
	assert_close(smp.v[2 * 4], 1.0, 1e-12);
	assert_close(smp.v[2 * 4 + 1], 1.0, 1e-12); /* channel 0 is t */
	cvt_samples_free(&smp);
	cvt_case_free(&c);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_every_error),
		cmocka_unit_test(test_default_case),
		cmocka_unit_test(test_runs),
	};
	return cmocka_run_group_tests(tests, setup, teardown);
}
