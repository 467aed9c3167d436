/*
 * The chart renderer on its own: ticks, autoscale, fixed scale with zero,
 * legend, clipping, NaN gaps, braille and ASCII, the time axis.
 */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdlib.h>
#include <stdio.h>
#include <string.h>

#include "cvtbench/render/chart.h"

#define W 60
#define H 14

static struct cvt_series S;
static struct cvt_grid G;

static int setup(void **state)
{
	(void)state;
	if (cvt_series_init(&S, 4096, 3, NULL) || cvt_grid_init(&G, W, H, NULL))
		return -1;
	return 0;
}

static int teardown(void **state)
{
	(void)state;
	cvt_series_free(&S);
	cvt_grid_free(&G);
	return 0;
}

/* col 1 = f(t), col 2 = g(t) every 10 ms over [0, tend] */
static void fill(double tend, double (*f)(double), double (*gf)(double))
{
	cvt_series_clear(&S);
	for (long k = 0; k * 0.01 <= tend + 1e-9; k++) {
		double t = k * 0.01;
		double row[3] = { t, f(t), gf ? gf(t) : 0 };
		cvt_series_push(&S, row);
	}
}

static double ramp(double t) { return 2.5 * t; }            /* 0..50 over 20 s */
static double high(double t) { return 40 + 0.5 * t; }       /* 40..50 */
static double sine(double t) { return 100 * sin(t); }
static double one(double t) { (void)t; return 1.0; }
static double gap(double t) { return (t >= 5 && t < 10) ? NAN : 3.0; }
static double neg(double t) { return -one(t); }

static struct cvt_chart chart1(void)
{
	struct cvt_chart c = {
		.title = "velocity", .unit = "km/h", .src = &S,
		.lines = { { "v", 1, 1.0 } }, .nlines = 1,
		.t_end = 20, .window = 20, .scale = CVT_SCALE_AUTO,
	};
	return c;
}

/* Row y of the grid as UTF-8 (static buffer). */
static const char *row_text(int y)
{
	static char buf[W * 4 + 1];
	size_t n = 0;
	for (int x = 0; x < W; x++)
		n += (size_t)cvt_utf8_encode(cvt_grid_cell_const(&G, x, y)->ch, buf + n);
	buf[n] = '\0';
	while (n > 0 && buf[n - 1] == ' ')
		buf[--n] = '\0';
	return buf;
}

static int is_plotted(uint32_t ch)
{
	return ch == '*' || ch == '+' || ch == 'o' || ch == 'x' || (ch > 0x2800 && ch <= 0x28ff);
}

static void test_nice_step(void **state)
{
	(void)state;
	assert_true(cvt_chart_nice_step(0, 10, 5) == 2);
	assert_true(cvt_chart_nice_step(0, 100, 3) == 50);
	assert_true(cvt_chart_nice_step(0, 7, 7) == 1);
	assert_true(fabs(cvt_chart_nice_step(0, 1, 4) - 0.5) < 1e-15);
	assert_true(fabs(cvt_chart_nice_step(-0.003, 0.003, 3) - 0.002) < 1e-15);
	assert_true(cvt_chart_nice_step(1, 1, 3) == 1); /* degenerate span */
}

static void test_format_tick(void **state)
{
	(void)state;
	char b[32];
	cvt_chart_format_tick(10, 5, b, sizeof b);
	assert_string_equal(b, "10");
	cvt_chart_format_tick(0.5, 0.5, b, sizeof b);
	assert_string_equal(b, "0.5");
	cvt_chart_format_tick(-0.25, 0.05, b, sizeof b);
	assert_string_equal(b, "-0.25");
	cvt_chart_format_tick(3 * 0.1, 0.1, b, sizeof b);   /* 0.30000000000000004 */
	assert_string_equal(b, "0.3");
	cvt_chart_format_tick(-1e-17, 0.1, b, sizeof b);    /* no "-0.0" */
	assert_string_equal(b, "0.0");
	cvt_chart_format_tick(2e7, 1e7, b, sizeof b);
	assert_string_equal(b, "2e+07");
}

static void test_autoscale_and_ticks(void **state)
{
	(void)state;
	fill(20, ramp, NULL);
	struct cvt_chart c = chart1();
	struct cvt_chart_info info;
	cvt_grid_clear(&G);
	cvt_chart_render(&G, 0, 0, W, H, &c, &info);
	/* data 0..50: the range covers it by less than a tick on each side */
	assert_true(info.y_lo <= 0 && info.y_lo > -info.tick_step);
	assert_true(info.y_hi >= 50 && info.y_hi < 50 + info.tick_step);
	assert_true(info.data_lo == 0 && fabs(info.data_hi - 50) < 1e-9);
	assert_true(info.nticks >= 3);
	assert_int_equal(info.plot_y, 1);
	assert_int_equal(info.plot_h, H - 2);
	assert_int_equal(info.clipped, 0);
	/* the title with unit, the top and bottom tick labels beside the axis */
	assert_string_equal(row_text(0), "velocity (km/h)");
	char top[16], bot[16];
	cvt_chart_format_tick(info.y_hi, info.tick_step, top, sizeof top);
	cvt_chart_format_tick(info.y_lo, info.tick_step, bot, sizeof bot);
	assert_non_null(strstr(row_text(info.plot_y), top));
	assert_non_null(strstr(row_text(info.plot_y + info.plot_h - 1), bot));
	assert_true(cvt_grid_cell_const(&G, info.plot_x - 1, info.plot_y)->ch == '+');
	assert_true(cvt_grid_cell_const(&G, info.plot_x - 1, info.plot_y + 1)->ch == '|'
		    || cvt_grid_cell_const(&G, info.plot_x - 1, info.plot_y + 1)->ch == '+');
	/* a rising ramp: bottom-left and top-right are drawn */
	int bottom = info.plot_y + info.plot_h - 1;
	assert_true(is_plotted(cvt_grid_cell_const(&G, info.plot_x, bottom)->ch));
	int r50 = info.plot_y + (int)lround((info.y_hi - 50) / (info.y_hi - info.y_lo) * (info.plot_h - 1));
	assert_true(is_plotted(cvt_grid_cell_const(&G, info.plot_x + info.plot_w - 1, r50)->ch));
	assert_false(is_plotted(cvt_grid_cell_const(&G, info.plot_x + info.plot_w - 1, r50 + 2)->ch));
	assert_false(is_plotted(cvt_grid_cell_const(&G, info.plot_x, info.plot_y)->ch));
	/* the time axis of a filled 20 s window */
	assert_true(info.t_lo == 0 && info.t_hi == 20);
	const char *taxis = row_text(H - 1);
	assert_non_null(strstr(taxis, "0s"));
	assert_non_null(strstr(taxis, "10s"));
	assert_non_null(strstr(taxis, "20s"));
}

static void test_constant_is_drawn_mid_range(void **state)
{
	(void)state;
	fill(20, one, NULL);
	struct cvt_chart c = chart1();
	c.scale = CVT_SCALE_FIXED;
	c.y_min = 0;
	c.y_max = 2;
	struct cvt_chart_info info;
	cvt_grid_clear(&G);
	cvt_chart_render(&G, 0, 0, W, 13, &c, &info); /* 11 rows: 0 .. 2 */
	assert_true(info.y_lo == 0 && info.y_hi == 2);
	int mid = info.plot_y + 5;
	for (int x = info.plot_x; x < info.plot_x + info.plot_w; x++) {
		for (int y = info.plot_y; y < info.plot_y + info.plot_h; y++) {
			int p = is_plotted(cvt_grid_cell_const(&G, x, y)->ch);
			assert_int_equal(p, y == mid);
		}
	}
	/* a constant in autoscale gets a range around it */
	c.scale = CVT_SCALE_AUTO;
	double lo, hi, step;
	cvt_chart_y_range(&c, 11, &lo, &hi, &step);
	assert_true(lo < 1 && hi > 1 && hi - lo < 1);
}

static void test_fixed_scale_keeps_zero(void **state)
{
	(void)state;
	fill(20, high, NULL);
	struct cvt_chart c = chart1();
	double lo, hi, step;
	cvt_chart_y_range(&c, 12, &lo, &hi, &step);
	assert_true(lo >= 35 && lo <= 40 && hi >= 50 && hi <= 55);  /* auto: tight */
	c.scale = CVT_SCALE_FIXED;
	c.y_min = 40;
	c.y_max = 50;
	cvt_chart_y_range(&c, 12, &lo, &hi, &step);
	assert_true(lo == 0 && hi >= 50 && hi < 50 + step);
	/* negative data: zero at the top */
	c.y_min = -30;
	c.y_max = -10;
	cvt_chart_y_range(&c, 12, &lo, &hi, &step);
	assert_true(hi == 0 && lo <= -30 && lo > -30 - step);
	/* and the label 0 is on screen */
	c.y_min = 40;
	c.y_max = 50;
	struct cvt_chart_info info;
	cvt_grid_clear(&G);
	cvt_chart_render(&G, 0, 0, W, H, &c, &info);
	const char *bottom = row_text(info.plot_y + info.plot_h - 1);
	assert_true(bottom[0] == '0' || strstr(bottom, " 0+") != NULL);
}

static void test_legend(void **state)
{
	(void)state;
	fill(20, one, neg);
	struct cvt_chart c = chart1();
	c.title = "pulley radii";
	c.unit = "mm";
	cvt_grid_clear(&G);
	cvt_chart_render(&G, 0, 0, W, H, &c, NULL);
	assert_null(strstr(row_text(0), "* v"));      /* one line: no legend */
	c.nlines = 2;
	c.lines[0].name = "rp";
	c.lines[1] = (struct cvt_chart_line){ .name = "rs", .col = 2, .scale = 1.0 };
	cvt_grid_clear(&G);
	cvt_chart_render(&G, 0, 0, W, H, &c, NULL);
	const char *t = row_text(0);
	assert_non_null(strstr(t, "pulley radii (mm)"));
	assert_non_null(strstr(t, "* rp  + rs"));
	/* right-aligned, in the lines' colours */
	assert_true(cvt_grid_cell_const(&G, W - 1, 0)->ch == 's');
	assert_int_equal(cvt_grid_cell_const(&G, W - 1, 0)->color, CVT_COLOR_LINE2);
	/* both lines drawn with their glyphs */
	int stars = 0, plus = 0;
	for (int y = 1; y < H - 1; y++)
		for (int x = 0; x < W; x++) {
			uint32_t ch = cvt_grid_cell_const(&G, x, y)->ch;
			stars += ch == '*';
			plus += ch == '+' && cvt_grid_cell_const(&G, x, y)->color == CVT_COLOR_LINE2;
		}
	assert_true(stars >= 40 && plus >= 40);
}

static void test_clipping(void **state)
{
	(void)state;
	fill(20, sine, NULL);      /* +-100 */
	struct cvt_chart c = chart1();
	c.scale = CVT_SCALE_FIXED;
	c.y_min = -10;
	c.y_max = 10;
	struct cvt_chart_info info;
	cvt_grid_clear(&G);
	cvt_chart_render(&G, 0, 0, W, H, &c, &info);
	assert_true(info.y_lo == -10 && info.y_hi == 10);
	assert_true(info.clipped > 1000);
	assert_string_equal(row_text(0), "velocity (km/h)");
	for (int y = 0; y < H; y++)
		for (int x = 0; x < W; x++) {
			int inside = x >= info.plot_x && x < info.plot_x + info.plot_w &&
				     y >= info.plot_y && y < info.plot_y + info.plot_h;
			if (!inside)
				assert_false(is_plotted(cvt_grid_cell_const(&G, x, y)->ch) &&
					     cvt_grid_cell_const(&G, x, y)->color == CVT_COLOR_LINE1);
		}
	/* the crossings through the range are drawn on every row */
	for (int y = info.plot_y; y < info.plot_y + info.plot_h; y++) {
		int n = 0;
		for (int x = info.plot_x; x < info.plot_x + info.plot_w; x++)
			n += is_plotted(cvt_grid_cell_const(&G, x, y)->ch);
		assert_true(n >= 3);
	}
	/* a chart in a sub-rectangle never draws outside it */
	cvt_grid_clear(&G);
	cvt_chart_render(&G, 10, 3, 30, 6, &c, &info);
	for (int y = 0; y < H; y++)
		for (int x = 0; x < W; x++)
			if (x < 10 || x >= 40 || y < 3 || y >= 9)
				assert_true(cvt_grid_cell_const(&G, x, y)->ch == ' ');
}

static void test_nan_never_drawn(void **state)
{
	(void)state;
	fill(20, gap, NULL);
	struct cvt_chart c = chart1();
	c.scale = CVT_SCALE_FIXED;
	c.y_min = 0;
	c.y_max = 5;
	struct cvt_chart_info info;
	for (int braille = 0; braille <= 1; braille++) {
		c.braille = braille;
		cvt_grid_clear(&G);
		cvt_chart_render(&G, 0, 0, W, H, &c, &info);
		int sx = braille ? 2 : 1;
		long dots = (long)info.plot_w * sx;
		for (int x = info.plot_x; x < info.plot_x + info.plot_w; x++) {
			/* time slice of this cell */
			double t0 = (double)(x - info.plot_x) * 20.0 / (double)info.plot_w;
			double t1 = t0 + 20.0 / (double)info.plot_w;
			int drawn = 0;
			for (int y = info.plot_y; y < info.plot_y + info.plot_h; y++)
				drawn |= is_plotted(cvt_grid_cell_const(&G, x, y)->ch);
			if (t0 >= 5 && t1 <= 10 + 1e-9)
				assert_false(drawn);
			else if (t1 <= 5 - 0.01 || t0 >= 10 - 1e-9) {
				if (!drawn)
					print_error("cell %d [%g, %g) braille %d\n", x, t0, t1, braille);
				assert_true(drawn);
			}
		}
		assert_true(info.points >= dots - dots / 4 - 2);
		assert_true(info.data_lo == 3 && info.data_hi == 3);
	}
	/* nothing but NaN: nothing drawn, autoscale still sane */
	cvt_series_clear(&S);
	for (int k = 0; k < 100; k++) {
		double row[3] = { k * 0.1, NAN, NAN };
		cvt_series_push(&S, row);
	}
	c.scale = CVT_SCALE_AUTO;
	c.braille = 0;
	cvt_grid_clear(&G);
	cvt_chart_render(&G, 0, 0, W, H, &c, &info);
	assert_int_equal(info.points, 0);
	assert_true(isnan(info.data_lo));
	assert_true(info.y_lo < info.y_hi && isfinite(info.y_lo));
}

static void test_braille_and_ascii(void **state)
{
	(void)state;
	fill(20, sine, NULL);
	struct cvt_chart c = chart1();
	struct cvt_chart_info ia, ib;
	cvt_grid_clear(&G);
	cvt_chart_render(&G, 0, 0, W, H, &c, &ia);
	for (int y = 0; y < H; y++)
		for (int x = 0; x < W; x++)
			assert_true(cvt_grid_cell_const(&G, x, y)->ch < 128);
	c.braille = 1;
	cvt_grid_clear(&G);
	cvt_chart_render(&G, 0, 0, W, H, &c, &ib);
	int braille_cells = 0;
	for (int y = ib.plot_y; y < ib.plot_y + ib.plot_h; y++)
		for (int x = ib.plot_x; x < ib.plot_x + ib.plot_w; x++) {
			uint32_t ch = cvt_grid_cell_const(&G, x, y)->ch;
			assert_true(ch == ' ' || (ch > 0x2800 && ch <= 0x28ff));
			braille_cells += ch != ' ';
		}
	assert_true(braille_cells > 0);
	/* four times the vertical and twice the horizontal resolution */
	assert_true(ib.points > 2 * ia.points);
	assert_true(cvt_grid_cell_const(&G, ib.plot_x - 1, ib.plot_y)->ch == 0x2524);
	/* the same range and axes either way */
	assert_true(ia.y_lo == ib.y_lo && ia.y_hi == ib.y_hi);
}

static void test_sliding_window(void **state)
{
	(void)state;
	fill(35, ramp, NULL);
	struct cvt_chart c = chart1();
	c.t_end = 35;
	struct cvt_chart_info info;
	cvt_grid_clear(&G);
	cvt_chart_render(&G, 0, 0, W, H, &c, &info);
	assert_true(info.t_lo == 15 && info.t_hi == 35);
	/* autoscale sees only the window: 37.5 .. 87.5 */
	assert_true(fabs(info.data_lo - 37.5) < 1e-9 && fabs(info.data_hi - 87.5) < 1e-9);
	assert_non_null(strstr(row_text(H - 1), "20s"));
	assert_null(strstr(row_text(H - 1), " 10s"));
	/* before the window fills it shows [0, window] */
	c.t_end = 3;
	c.window = 5;
	cvt_chart_t_range(&c, &info.t_lo, &info.t_hi);
	assert_true(info.t_lo == 0 && info.t_hi == 5);
}

static void test_too_small_gets_title_only(void **state)
{
	(void)state;
	fill(20, ramp, NULL);
	struct cvt_chart c = chart1();
	struct cvt_chart_info info;
	cvt_grid_clear(&G);
	cvt_chart_render(&G, 0, 0, W, 3, &c, &info);
	assert_string_equal(row_text(0), "velocity (km/h)");
	assert_string_equal(row_text(1), "");
	assert_int_equal(info.points, 0);
}

static void test_grid_text(void **state)
{
	(void)state;
	cvt_grid_clear(&G);
	assert_int_equal(cvt_grid_text(&G, 0, 0, -1, "a\xe2\xa3\xbf" "b", 0, 0), 3);
	assert_true(cvt_grid_cell_const(&G, 1, 0)->ch == 0x28ff);
	assert_int_equal(cvt_grid_text(&G, W - 2, 1, -1, "xyz", 0, 0), 2);
	assert_int_equal(cvt_grid_text(&G, 0, 2, 2, "xyz", 0, 0), 2);
	assert_int_equal(cvt_grid_text(&G, 0, 3, -1, "\xff" "\t", 0, 0), 2);
	assert_string_equal(row_text(3), "??");
	char *txt = cvt_grid_to_text(&G);
	assert_non_null(txt);
	assert_int_equal(strncmp(txt, "a\xe2\xa3\xbf" "b\n", 6), 0);
	free(txt);
}

/* One row as text (what headless dumps write) equals that row of the whole text. */
static void test_grid_row_text(void **state)
{
	(void)state;
	struct cvt_grid g;
	assert_int_equal(cvt_grid_init(&g, 5, 3, NULL), 0);
	cvt_grid_text(&g, 1, 0, -1, "\xe2\x86\x92x", 0, 0);
	cvt_grid_put(&g, 4, 2, '#', 0, 0);
	char buf[CVT_GRID_ROW_BYTES(5)];
	assert_int_equal(cvt_grid_row_text(&g, 0, buf), 6);
	assert_string_equal(buf, " \xe2\x86\x92x\n");   /* trailing blanks removed */
	assert_int_equal(cvt_grid_row_text(&g, 1, buf), 1);
	assert_string_equal(buf, "\n");
	assert_int_equal(cvt_grid_row_text(&g, 2, buf), 6);
	assert_string_equal(buf, "    #\n");
	assert_int_equal(cvt_grid_row_text(&g, 3, buf), 0);   /* outside */
	assert_int_equal(cvt_grid_row_text(&g, -1, buf), 0);
	char *txt = cvt_grid_to_text(&g);
	assert_non_null(txt);
	assert_string_equal(txt, " \xe2\x86\x92x\n\n    #\n");
	free(txt);
	/* a full row of 4-byte characters fits the documented size */
	struct cvt_grid w;
	assert_int_equal(cvt_grid_init(&w, 3, 1, NULL), 0);
	for (int x = 0; x < 3; x++)
		cvt_grid_put(&w, x, 0, 0x1f600, 0, 0);
	char big[CVT_GRID_ROW_BYTES(3)];
	assert_int_equal(cvt_grid_row_text(&w, 0, big), 13);
	cvt_grid_free(&w);
	cvt_grid_free(&g);
}

/* label_w moves the axis: two charts with it equal share one time axis */
static void test_label_width_aligns(void **state)
{
	(void)state;
	fill(20, ramp, NULL);
	struct cvt_chart c = chart1();
	int lw = cvt_chart_label_width(&c, H);
	assert_int_equal(lw, 2);   /* "50" */
	struct cvt_chart_info a, b;
	cvt_grid_clear(&G);
	cvt_chart_render(&G, 0, 0, W, H, &c, &a);
	c.label_w = 5;
	cvt_grid_clear(&G);
	cvt_chart_render(&G, 0, 0, W, H, &c, &b);
	assert_int_equal(a.plot_x, lw + 1);
	assert_int_equal(b.plot_x, 5 + 1);
	assert_int_equal(b.plot_w, W - 6);
}

/* Without colour, braille lines have styles: line 2 is dashed (half its dot
 * columns), and the legend samples differ. */
static void test_styled_lines(void **state)
{
	(void)state;
	fill(20, one, neg);
	struct cvt_chart c = chart1();
	c.lines[1] = (struct cvt_chart_line){ .name = "w", .col = 2, .scale = 1.0 };
	c.nlines = 2;
	c.braille = 1;
	c.styled = 1;
	struct cvt_chart_info info;
	cvt_grid_clear(&G);
	cvt_chart_render(&G, 0, 0, W, H, &c, &info);
	long solid = 0, dashed = 0;
	for (int x = info.plot_x; x < info.plot_x + info.plot_w; x++) {
		for (int y = info.plot_y; y < info.plot_y + info.plot_h; y++) {
			uint32_t ch = cvt_grid_cell_const(&G, x, y)->ch;
			if (ch > 0x2800 && ch <= 0x28ff)
				*(y < info.plot_y + info.plot_h / 2 ? &solid : &dashed) += 1;
		}
	}
	assert_int_equal(solid, info.plot_w);
	assert_true(dashed >= info.plot_w / 2 - 1 && dashed <= info.plot_w / 2 + 1);
	const char *legend = row_text(0);
	assert_non_null(strstr(legend, "\xe2\xa0\xa4\xe2\xa0\xa4 v"));   /* solid */
	assert_non_null(strstr(legend, "\xe2\xa0\xa4  w"));               /* dashed */
}

/* Measured points: their own glyph per sample up to t_end, in the legend
 * too; a ghost: under the lines, dim, and dotted ('.') without colour. */
static void test_measured_and_ghosts(void **state)
{
	(void)state;
	fill(10, one, NULL);
	struct cvt_series m, gh;
	assert_int_equal(cvt_series_init(&m, 16, 2, NULL), 0);
	assert_int_equal(cvt_series_init(&gh, 4096, 3, NULL), 0);
	/* points at 1, 3, 5 s at 40, 30, 20; one at 15 s, after the run's time */
	double pts[4][2] = { { 1, 40 }, { 3, 30 }, { 5, 20 }, { 15, 10 } };
	for (int k = 0; k < 4; k++)
		cvt_series_push(&m, pts[k]);
	for (long k = 0; k <= 1000; k++) {
		double row[3] = { k * 0.01, 50, 0 };
		cvt_series_push(&gh, row);
	}
	struct cvt_chart c = chart1();
	c.t_end = 10;
	c.lines[1] = (struct cvt_chart_line){ .name = "log.v", .col = 1, .scale = 1.0, .src = &m };
	c.nlines = 2;
	c.measured = 2u;
	c.ghosts[0] = &gh;
	c.nghosts = 1;
	for (int braille = 0; braille < 2; braille++) {
		c.braille = braille;
		c.styled = 1;
		struct cvt_chart_info info;
		cvt_grid_clear(&G);
		cvt_chart_render(&G, 0, 0, W, H, &c, &info);
		uint32_t glyph = braille ? CVT_CHART_MEASURED_UTF8 : CVT_CHART_MEASURED_ASCII;
		long measured = 0, ghost = 0, ghost_bright = 0;
		for (int x = info.plot_x; x < info.plot_x + info.plot_w; x++)
			for (int y = info.plot_y; y < info.plot_y + info.plot_h; y++) {
				const struct cvt_cell *cell = cvt_grid_cell_const(&G, x, y);
				measured += cell->ch == glyph;
				if (cell->attr & CVT_ATTR_DIM && cell->ch != ' ' && cell->color == CVT_COLOR_LINE1)
					ghost++;
				if (!braille && cell->ch == '.' && !(cell->attr & CVT_ATTR_DIM))
					ghost_bright++;
			}
		assert_int_equal(measured, 3);          /* not the one after t_end */
		assert_true(ghost >= info.plot_w / 3);  /* the ghost's line at 50 */
		assert_int_equal(ghost_bright, 0);
		/* the y range holds the ghost (50) and the points (20..40) */
		assert_true(info.y_hi >= 50 && info.y_lo <= 1);
		char want[16];
		int len = cvt_utf8_encode(glyph, want);
		snprintf(want + len, sizeof want - (size_t)len, "%s log.v", braille ? " " : "");
		assert_non_null(strstr(row_text(0), want));
		if (!braille) {
			/* without colour the ASCII ghost is dotted */
			int dots = 0;
			for (int x = info.plot_x; x < info.plot_x + info.plot_w; x++)
				for (int y = info.plot_y; y < info.plot_y + info.plot_h; y++)
					dots += cvt_grid_cell_const(&G, x, y)->ch == '.';
			assert_true(dots >= info.plot_w / 3);
		}
		/* the ghost has a legend entry of its own, dim, left of the
		 * lines' */
		const char *title = row_text(0);
		const char *ghost_at = strstr(title, " ghost");
		assert_non_null(ghost_at);
		assert_true(ghost_at < strstr(title, "log.v"));
	}
	/* two ghosts are counted */
	c.ghosts[1] = &gh;
	c.nghosts = 2;
	struct cvt_chart_info info;
	cvt_grid_clear(&G);
	cvt_chart_render(&G, 0, 0, W, H, &c, &info);
	assert_non_null(strstr(row_text(0), " 2 ghosts"));
	cvt_series_free(&m);
	cvt_series_free(&gh);
}

/* A mark never hides data; the cursor crosses the whole plot. */
static void test_marks_and_cursor(void **state)
{
	(void)state;
	fill(20, one, NULL);
	struct cvt_chart c = chart1();
	double marks[1] = { 10 };
	c.marks = marks;
	c.nmarks = 1;
	c.has_cursor = 1;
	c.cursor_t = 5;
	struct cvt_chart_info info;
	cvt_grid_clear(&G);
	cvt_chart_render(&G, 0, 0, W, H, &c, &info);
	int mx = info.plot_x + (int)(10.0 / 20 * info.plot_w), cx = info.plot_x + (int)(5.0 / 20 * info.plot_w);
	int marks_drawn = 0, data_kept = 0, cursor = 0, reversed = 0;
	for (int y = info.plot_y; y < info.plot_y + info.plot_h; y++) {
		const struct cvt_cell *m = cvt_grid_cell_const(&G, mx, y), *k = cvt_grid_cell_const(&G, cx, y);
		marks_drawn += m->ch == ':';
		data_kept += is_plotted(m->ch);
		cursor += k->ch == '|';
		reversed += is_plotted(k->ch) && (k->attr & CVT_ATTR_REVERSE);
	}
	assert_int_equal(data_kept, 1);
	assert_int_equal(marks_drawn, info.plot_h - 1);
	assert_int_equal(cursor, info.plot_h - 1);
	assert_int_equal(reversed, 1);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_nice_step),
		cmocka_unit_test(test_format_tick),
		cmocka_unit_test(test_autoscale_and_ticks),
		cmocka_unit_test(test_constant_is_drawn_mid_range),
		cmocka_unit_test(test_fixed_scale_keeps_zero),
		cmocka_unit_test(test_legend),
		cmocka_unit_test(test_clipping),
		cmocka_unit_test(test_nan_never_drawn),
		cmocka_unit_test(test_braille_and_ascii),
		cmocka_unit_test(test_sliding_window),
		cmocka_unit_test(test_too_small_gets_title_only),
		cmocka_unit_test(test_grid_text),
		cmocka_unit_test(test_grid_row_text),
		cmocka_unit_test(test_label_width_aligns),
		cmocka_unit_test(test_styled_lines),
		cmocka_unit_test(test_marks_and_cursor),
		cmocka_unit_test(test_measured_and_ghosts),
	};
	return cmocka_run_group_tests(tests, setup, teardown);
}
