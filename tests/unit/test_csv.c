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
	/* %.10g reads back within a relative 5e-11 */
	double third = strtod("0.3333333333", NULL);
	assert_close(third, 1.0 / 3, 5e-11);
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

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_numbers),
		cmocka_unit_test(test_locale),
		cmocka_unit_test(test_wide_rows),
		cmocka_unit_test(test_write_errors),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
