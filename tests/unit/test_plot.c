/*
 * gnuplot scripts (plot.h) without gnuplot: quoting that leaves gnuplot
 * nothing to expand, the format from the file name, and the script's data
 * and labels. Text charts (text_chart.h): the channel list and the size.
 */
#include "cmocka_all.h"

#include <stdlib.h>
#include <string.h>

#include "cvtbench/process/plot.h"
#include "cvtbench/render/text_chart.h"

static const char *quoted(const char *text)
{
	static char buf[512];
	size_t n = cvt_plot_quote(text, buf, sizeof buf);
	assert_int_equal(n, strlen(buf));
	return buf;
}

static void test_quote(void **state)
{
	(void)state;
	assert_string_equal(quoted("plain"), "'plain'");
	assert_string_equal(quoted("it's"), "'it''s'");
	assert_string_equal(quoted("a\nb\tc\x7f"), "'a?b?c?'");
	/* no expansion inside single quotes: these stay as written */
	assert_string_equal(quoted("`rm -rf`$(x)@v\\n"), "'`rm -rf`$(x)@v\\n'");
	/* cut at CVT_PLOT_TEXT_MAX bytes of text */
	char longer[CVT_PLOT_TEXT_MAX + 50];
	memset(longer, 'x', sizeof longer - 1);
	longer[sizeof longer - 1] = '\0';
	assert_int_equal(strlen(quoted(longer)), CVT_PLOT_TEXT_MAX + 2);
	/* the length it needs, like snprintf */
	char small[4];
	assert_int_equal(cvt_plot_quote("abcdef", small, sizeof small), 8);
	assert_int_equal(strlen(small), 3);
}

static void test_format_for(void **state)
{
	(void)state;
	enum cvt_plot_format f;
	struct cvt_error err;
	assert_int_equal(cvt_plot_format_for("a/b.png", &f, &err), 0);
	assert_int_equal(f, CVT_PLOT_PNG);
	assert_int_equal(cvt_plot_format_for("FIG.SVG", &f, &err), 0);
	assert_int_equal(f, CVT_PLOT_SVG);
	assert_int_equal(cvt_plot_format_for("fig.pdf", &f, &err), -1);
	assert_non_null(strstr(err.msg, "fig.pdf"));
}

static void test_script(void **state)
{
	(void)state;
	double xy[] = { 0, 1.5, 0.5, -2, 1, 0.25 }; /* rows (x, y) */
	double y2[] = { 3, NAN, 1e300 };
	double x2[] = { 0, 1, 2 };
	struct cvt_plot_curve c[2] = {
		{ "run 'a'", xy, xy + 1, 3, 2, 0 },
		{ NULL, x2, y2, 3, 1, 0 },
	};
	struct cvt_plot pl = { .format = CVT_PLOT_SVG, .width = 640, .height = 480, .title = "T",
			       .xlabel = "t (s)", .curves = c, .ncurves = 2, .has_yrange = 1,
			       .ymin = -1, .ymax = 2 };
	size_t len;
	struct cvt_error err;
	char *s = cvt_plot_script(&pl, &len, &err);
	assert_non_null(s);
	assert_int_equal(len, strlen(s));
	assert_non_null(strstr(s, "set terminal svg size 640,480 noenhanced"));
	assert_non_null(strstr(s, "set title 'T' noenhanced\n"));
	assert_non_null(strstr(s, "set xlabel 't (s)' noenhanced\n"));
	assert_null(strstr(s, "set ylabel"));
	assert_non_null(strstr(s, "set yrange [-1:2]\n"));
	assert_non_null(strstr(s, "title 'run ''a''' noenhanced"));
	assert_non_null(strstr(s, "notitle"));
	/* the data inline, curve by curve, each ended by e; non-finite as NaN */
	assert_non_null(strstr(s, "\n0 1.5\n0.5 -2\n1 0.25\ne\n0 3\n1 NaN\n2 1e+300\ne\n"));
	free(s);
	pl.ncurves = 0;
	assert_null(cvt_plot_script(&pl, &len, &err));
	assert_string_equal(err.msg, "nothing to plot");
}

static void test_text_chart_init(void **state)
{
	(void)state;
	struct cvt_text_chart tc;
	struct cvt_error err;
	assert_int_equal(cvt_text_chart_init(&tc, "torque,twist", "80x12", &err), 0);
	assert_int_equal(tc.n, 2);
	assert_int_equal(tc.width, 80);
	assert_int_equal(tc.height, 12);
	cvt_text_chart_free(&tc);
	assert_int_equal(cvt_text_chart_init(&tc, "torqe", NULL, &err), -1);
	assert_string_equal(err.msg, "--chart: unknown channel 'torqe' (did you mean 'torque'?)");
	assert_int_equal(cvt_text_chart_init(&tc, "t", NULL, &err), -1);
	assert_int_equal(cvt_text_chart_init(&tc, "twist", "5x5", &err), -1);
	assert_non_null(strstr(err.msg, "--size '5x5'"));
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_quote),
		cmocka_unit_test(test_format_for),
		cmocka_unit_test(test_script),
		cmocka_unit_test(test_text_chart_init),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
