/*
 * The CSV row writer (csv.h): %.10g, never -0, the C locale whatever the
 * process's, any number of columns, write errors returned.
 */
#include "cmocka_all.h"

#include <errno.h>
#include <locale.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cvtbench/process/csv.h"
#include "cvtbench/process/csv_read.h"
#include <unistd.h>

static const char *row(struct cvt_csv *c, const double *v, size_t n)
{
	assert_int_equal(cvt_csv_format(c, v, n), 0);
	static char buf[65536];
	assert_true(c->len < sizeof buf);
	memcpy(buf, c->buf, c->len);
	buf[c->len] = '\0';
	return buf;
}

static void test_numbers(void **state)
{
	(void)state;
	struct cvt_csv c = { 0 };
	double v[] = { 0, -0.0, 1.0 / 3, -2.5e-300, 1e21, 17.28086729 };
	assert_string_equal(row(&c, v, 6), "0,0,0.3333333333,-2.5e-300,1e+21,17.28086729\n");
	/* %.10g reads back within 5e-10 relative (half a unit in the 10th digit) */
	double third = strtod("0.3333333333", NULL);
	assert_close(third, 1.0 / 3, 5e-10 / 3);
	assert_string_equal(row(&c, v, 0), "\n");
	cvt_csv_free(&c);
}

static void test_locale(void **state)
{
	(void)state;
	const char *names[] = { "de_DE.UTF-8", "de_DE.utf8", "fr_FR.UTF-8", "C.UTF-8", NULL };
	const char *got = NULL;
	for (int k = 0; names[k] && !got; k++)
		got = setlocale(LC_ALL, names[k]);
	struct cvt_csv c = { 0 };
	double v[] = { 1.5, -0.25 };
	assert_string_equal(row(&c, v, 2), "1.5,-0.25\n");
	setlocale(LC_ALL, "C");
	cvt_csv_free(&c);
}

static void test_wide_rows(void **state)
{
	(void)state;
	/* no column cap: 3000 columns of the widest numbers */
	size_t n = 3000;
	double *v = malloc(n * sizeof *v);
	for (size_t k = 0; k < n; k++)
		v[k] = -1.234567891e-308;
	struct cvt_csv c = { 0 };
	const char *r = row(&c, v, n);
	assert_int_equal(strlen(r), n * 17 + (n - 1) + 1);
	assert_int_equal(strncmp(r, "-1.234567891e-308,-1.234567891e-308,", 36), 0);
	free(v);
	cvt_csv_free(&c);
}

static void test_write_errors(void **state)
{
	(void)state;
	struct cvt_csv c = { 0 };
	double v[] = { 1, 2 };
	FILE *fp = fopen("/dev/full", "w");
	if (!fp)
		skip();
	setvbuf(fp, NULL, _IONBF, 0);
	assert_int_equal(cvt_csv_write(&c, fp, v, 2), ENOSPC);
	fclose(fp);
	cvt_csv_free(&c);
}

/* What the writer writes the reader reads back: columns by name, %.10g
 * within 5e-10 relative, quoted names, CRLF, empty lines, junk cells as NaN. */
static void test_read_back(void **state)
{
	(void)state;
	char path[] = "/tmp/cvt-csv-XXXXXX";
	int fd = mkstemp(path);
	assert_true(fd >= 0);
	FILE *fp = fdopen(fd, "w");
	fputs("t,\"a,b\",err\r\n", fp);
	struct cvt_csv c = { 0 };
	for (int k = 0; k < 3; k++)
		assert_int_equal(cvt_csv_write(&c, fp, (double[3]){ k * 0.5, 1.0 / 3 - k, 0 }, 3), 0);
	fputs("\n9,x,\n", fp);
	fclose(fp);
	cvt_csv_free(&c);
	struct cvt_csv_table t;
	struct cvt_error err;
	assert_int_equal(cvt_csv_read(&t, path, &err), 0);
	assert_int_equal(t.ncol, 3);
	assert_int_equal(t.n, 4);
	assert_int_equal(cvt_csv_table_col(&t, "a,b"), 1);
	assert_int_equal(cvt_csv_table_col(&t, "err"), 2);
	assert_int_equal(cvt_csv_table_col(&t, "zz"), -1);
	for (int k = 0; k < 3; k++) {
		assert_close(t.v[k * 3], k * 0.5, 0);
		assert_close(t.v[k * 3 + 1], 1.0 / 3 - k, 5e-10 * fabs(1.0 / 3 - k));
	}
	assert_close(t.v[9], 9, 0);
	assert_true(isnan(t.v[10]) && isnan(t.v[11]));
	cvt_csv_table_free(&t);
	unlink(path);
	assert_int_equal(cvt_csv_read(&t, path, &err), CVT_CSV_READ_BAD);
	assert_non_null(strstr(err.msg, "cannot read '/tmp/cvt-csv-"));
	cvt_csv_table_free(&t);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_numbers),
		cmocka_unit_test(test_locale),
		cmocka_unit_test(test_wide_rows),
		cmocka_unit_test(test_write_errors),
		cmocka_unit_test(test_read_back),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
