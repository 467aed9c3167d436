/*
 * The chart renderer: a pure function from history (struct cvt_series) to a
 * grid of character cells. It never touches curses or files; the TUI copies
 * the grid to the terminal and the headless mode writes it as text, so the
 * screen a test compares is the screen a user sees.
 *
 * A chart occupies a rectangle of the grid:
 *
 *   row 0        title "(unit)", legend on the right when several lines
 *   rows 1..h-2  y tick labels | plot area (ASCII: one point per cell;
 *                braille: 2 x 4 dots per cell, U+2800..U+28FF)
 *   row h-1      time labels
 *
 * The time axis shows [t_end - window, t_end] (or [0, window] before the
 * window has filled). Each plot column spans one slice of time; the line is
 * drawn from the minimum to the maximum of the samples in the slice, joined to
 * the previous slice, so short spikes stay visible. NaN samples are never
 * drawn and break the line. Values outside the y range are clipped to the
 * plot area (nothing is drawn over the title or the axes).
 *
 * Event marks and the cursor are vertical lines at given times: a mark only
 * in empty plot cells (it never hides data), the cursor over the whole
 * height (the data cells it crosses are shown in reverse video).
 *
 * Y range: CVT_SCALE_AUTO spans the visible data, widened to round tick
 * values; CVT_SCALE_FIXED uses the given limits widened to include zero.
 */
#ifndef CVTBENCH_CHART_H
#define CVTBENCH_CHART_H

#include <stddef.h>
#include <stdint.h>
#include "cvtbench/core/error.h"
#include "cvtbench/core/series.h"

/* Colour roles; the TUI maps them to curses colour pairs (or none). */
enum cvt_color {
	CVT_COLOR_DEFAULT,
	CVT_COLOR_LINE1, CVT_COLOR_LINE2, CVT_COLOR_LINE3, CVT_COLOR_LINE4,
	CVT_COLOR_TITLE,
	CVT_COLOR_AXIS,
	CVT_COLOR_LABEL,
	CVT_COLOR_VALUE,
	CVT_COLOR_ERROR,
	CVT_COLOR_OK,
	CVT_COLOR_HIGHLIGHT,
	CVT_COLOR_COUNT
};

#define CVT_ATTR_BOLD    1u
#define CVT_ATTR_REVERSE 2u
#define CVT_ATTR_DIM     4u

struct cvt_cell {
	uint32_t ch;          /* Unicode code point, always one column wide */
	unsigned char color;  /* enum cvt_color */
	unsigned char attr;   /* CVT_ATTR_* */
};

/* A w x h screen of cells; the grid owns `cells`. */
struct cvt_grid {
	int w, h;
	struct cvt_cell *cells;
};

/* Allocates a blank grid (w, h >= 1). Fails on no memory. */
int cvt_grid_init(struct cvt_grid *g, int w, int h, struct cvt_error *err);
void cvt_grid_free(struct cvt_grid *g);
/* Reallocates to w x h (blank); g unchanged on failure. */
int cvt_grid_resize(struct cvt_grid *g, int w, int h, struct cvt_error *err);
/* Every cell blank (space, default colour). */
void cvt_grid_clear(struct cvt_grid *g);
/* Cell (x, y) or NULL outside the grid. */
struct cvt_cell *cvt_grid_cell(struct cvt_grid *g, int x, int y);
const struct cvt_cell *cvt_grid_cell_const(const struct cvt_grid *g, int x, int y);
/* Sets one cell; silently clipped outside the grid. */
void cvt_grid_put(struct cvt_grid *g, int x, int y, uint32_t ch, int color, unsigned attr);
/*
 * Writes UTF-8 text from (x, y), at most maxw columns (maxw < 0: to the
 * grid's edge); stops at a newline. Returns the columns used. Invalid UTF-8
 * bytes show as '?'.
 */
int cvt_grid_text(struct cvt_grid *g, int x, int y, int maxw, const char *text,
		  int color, unsigned attr);
int cvt_grid_printf(struct cvt_grid *g, int x, int y, int maxw, int color,
		    unsigned attr, const char *fmt, ...) CVT_PRINTF(7, 8);
/* Fills a rectangle (clipped). */
void cvt_grid_fill(struct cvt_grid *g, int x, int y, int w, int h, uint32_t ch,
		   int color, unsigned attr);
/*
 * The grid as UTF-8 text, one line per row, trailing blanks removed, each
 * line ending in '\n'. Returns a malloc'ed string (NULL on no memory).
 */
char *cvt_grid_to_text(const struct cvt_grid *g);
/*
 * Row y of the grid the same way (trailing blanks removed, '\n' at the end,
 * then a NUL) into buf, which must hold CVT_GRID_ROW_BYTES(g->w) bytes.
 * Returns the length without the NUL (0 when y is outside the grid).
 */
#define CVT_GRID_ROW_BYTES(w) ((size_t)(w) * 4 + 2)
size_t cvt_grid_row_text(const struct cvt_grid *g, int y, char *buf);
/* Encodes one code point as UTF-8 into buf (>= 5 bytes); returns the length. */
int cvt_utf8_encode(uint32_t cp, char *buf);

enum cvt_chart_scale { CVT_SCALE_AUTO, CVT_SCALE_FIXED };

#define CVT_CHART_MAX_LINES 4

struct cvt_chart_line {
	const char *name;     /* legend text */
	size_t col;           /* column in the series */
	double scale;         /* plotted value = stored value * scale */
	/* A line of another series (a measured log): its rows, its columns
	 * (x_col: an X-Y chart's x in it); NULL: the chart's src. An X-Y
	 * chart draws its rows up to t_end only (the log as far as the run). */
	const struct cvt_series *src;
	size_t x_col;
};

/* A straight guide line y = slope x + offset of an X-Y chart (drawn dimmed
 * where the plot is empty): the shift curve's ratio lines and engagement.
 * Guide k has a glyph of its own (CVT_CHART_GUIDE_GLYPHS, the same with
 * and without colour) and a colour of its own; with a name, the title row
 * lists it as a legend ("... low stop"). */
struct cvt_chart_guide {
	double slope, offset;
	const char *name;
};
#define CVT_CHART_GUIDE_GLYPHS ".:-'"

#define CVT_CHART_MAX_GUIDES 4
#define CVT_CHART_MAX_GHOSTS 3
/* A measured point's cell: braille charts U+2022, ASCII '@' */
#define CVT_CHART_MEASURED_UTF8 0x2022
#define CVT_CHART_MEASURED_ASCII '@'

struct cvt_chart {
	const char *title;
	const char *unit;     /* shown as "(unit)" after the title; NULL: none */
	const struct cvt_series *src;
	struct cvt_chart_line lines[CVT_CHART_MAX_LINES];
	int nlines;
	double t_end;         /* time at the right edge (usually the sim time) */
	double window;        /* seconds shown (> 0) */
	enum cvt_chart_scale scale;
	double y_min, y_max;  /* CVT_SCALE_FIXED: limits before adding zero */
	int braille;          /* 2 x 4 dots per cell; else one glyph per cell */
	/* Line styles for a screen without colour: in braille, line 1 is solid,
	 * line 2 dashed, line 3 dotted, line 4 sparse-dotted, and the legend
	 * draws each style; ASCII lines have their own glyphs anyway. */
	int styled;
	int label_w;          /* at least this many columns of y labels (0: as
				 needed), so stacked charts share a time axis */
	const double *marks;  /* times to mark with a thin vertical line where
				 the plot is empty (events); NULL: none */
	int nmarks;
	double cursor_t;      /* time of the cursor line, NAN: none (0 is a time:
				 set NAN explicitly) */
	int has_cursor;       /* cursor_t is meant (a zeroed chart has none) */
	/* X-Y chart: the lines against column x.col (x.scale, x.name labels the
	 * axis with x_unit) instead of time, over the samples of the window;
	 * with guide lines. Marks and cursor do not apply. */
	int xy;
	unsigned points;      /* bit l: line l is a dot per sample, never joined
				 (a measured log beside the model's lines) */
	unsigned measured;    /* bit l: line l is measured points drawn with a glyph
				 of their own (CVT_CHART_MEASURED_*), the legend too */
	/* Ghosts: earlier runs' histories (same columns as src), each line of
	 * src drawn from each under the lines, dim; styled: dotted (ASCII '.') */
	const struct cvt_series *ghosts[CVT_CHART_MAX_GHOSTS];
	int nghosts;
	struct cvt_chart_line x;
	const char *x_unit;
	struct cvt_chart_guide guides[CVT_CHART_MAX_GUIDES];
	int nguides;
};

/* What the renderer used (tests and the TUI's sticky fixed scale read it). */
struct cvt_chart_info {
	double y_lo, y_hi;    /* y range drawn */
	double t_lo, t_hi;    /* time range drawn */
	double tick_step;     /* y tick spacing */
	int nticks;           /* y ticks labelled */
	int plot_x, plot_y, plot_w, plot_h; /* plot area, grid cells */
	long points;          /* plot cells or dots set */
	long clipped;         /* samples outside the y range */
	double data_lo, data_hi; /* finite visible data (NaN when none) */
};

/* Smallest chart the renderer draws anything but a title into. */
#define CVT_CHART_MIN_W 16
#define CVT_CHART_MIN_H 4

/*
 * Draws chart c into the rectangle (x, y, w, h) of g, clipped to the grid.
 * Fills info when not NULL. Too small a rectangle gets only the title.
 */
void cvt_chart_render(struct cvt_grid *g, int x, int y, int w, int h,
		      const struct cvt_chart *c, struct cvt_chart_info *info);

/*
 * Columns of y tick labels chart c needs in a rectangle h rows high (the
 * renderer uses the larger of this and c->label_w, at most w / 3).
 */
int cvt_chart_label_width(const struct cvt_chart *c, int h);

/*
 * Round tick spacing (1, 2 or 5 times a power of ten) for about `target`
 * intervals over [lo, hi] (lo < hi, target >= 1).
 */
double cvt_chart_nice_step(double lo, double hi, int target);

/*
 * Formats a tick value with just enough decimals for `step`; "0" for values
 * within a step's rounding of zero. Returns the length.
 */
int cvt_chart_format_tick(double value, double step, char *buf, size_t size);

/*
 * The y range chart c would use with `rows` plot rows: the visible data
 * (AUTO) or the fixed limits with zero, widened to round ticks.
 */
void cvt_chart_y_range(const struct cvt_chart *c, int rows, double *lo,
		       double *hi, double *step);

/* The time range [t_lo, t_hi] chart c shows. */
void cvt_chart_t_range(const struct cvt_chart *c, double *t_lo, double *t_hi);

#endif
