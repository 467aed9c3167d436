/*
 * The chart renderer and the cell grid it draws into (see chart.h). Pure:
 * no curses, no files, no globals.
 */
#include "cvtbench/render/chart.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---- grid ---- */

static void blank(struct cvt_cell *c)
{
	c->ch = ' ';
	c->color = CVT_COLOR_DEFAULT;
	c->attr = 0;
}

int cvt_grid_init(struct cvt_grid *g, int w, int h, struct cvt_error *err)
{
	g->w = g->h = 0;
	g->cells = NULL;
	return cvt_grid_resize(g, w, h, err);
}

void cvt_grid_free(struct cvt_grid *g)
{
	free(g->cells);
	g->cells = NULL;
	g->w = g->h = 0;
}

int cvt_grid_resize(struct cvt_grid *g, int w, int h, struct cvt_error *err)
{
	if (w < 1 || h < 1 || w > 10000 || h > 10000)
		return cvt_error_set(err, "bad screen size %dx%d", w, h);
	struct cvt_cell *cells = malloc((size_t)w * (size_t)h * sizeof *cells);
	if (!cells)
		return cvt_error_set(err, "out of memory for a %dx%d screen", w, h);
	free(g->cells);
	g->cells = cells;
	g->w = w;
	g->h = h;
	cvt_grid_clear(g);
	return 0;
}

void cvt_grid_clear(struct cvt_grid *g)
{
	for (long k = 0; k < (long)g->w * g->h; k++)
		blank(&g->cells[k]);
}

struct cvt_cell *cvt_grid_cell(struct cvt_grid *g, int x, int y)
{
	if (x < 0 || y < 0 || x >= g->w || y >= g->h)
		return NULL;
	return &g->cells[(size_t)y * (size_t)g->w + (size_t)x];
}

const struct cvt_cell *cvt_grid_cell_const(const struct cvt_grid *g, int x, int y)
{
	if (x < 0 || y < 0 || x >= g->w || y >= g->h)
		return NULL;
	return &g->cells[(size_t)y * (size_t)g->w + (size_t)x];
}

void cvt_grid_put(struct cvt_grid *g, int x, int y, uint32_t ch, int color, unsigned attr)
{
	struct cvt_cell *c = cvt_grid_cell(g, x, y);
	if (!c)
		return;
	c->ch = ch;
	c->color = (unsigned char)color;
	c->attr = (unsigned char)attr;
}

/* Decodes one UTF-8 sequence; returns bytes used (>= 1), '?' when invalid. */
static int utf8_decode(const char *s, uint32_t *cp)
{
	const unsigned char *u = (const unsigned char *)s;
	int n;
	uint32_t v;
	if (u[0] < 0x80) {
		*cp = u[0];
		return 1;
	} else if ((u[0] & 0xe0) == 0xc0) {
		n = 2;
		v = u[0] & 0x1f;
	} else if ((u[0] & 0xf0) == 0xe0) {
		n = 3;
		v = u[0] & 0x0f;
	} else if ((u[0] & 0xf8) == 0xf0) {
		n = 4;
		v = u[0] & 0x07;
	} else {
		*cp = '?';
		return 1;
	}
	for (int k = 1; k < n; k++) {
		if ((u[k] & 0xc0) != 0x80) {
			*cp = '?';
			return 1;
		}
		v = (v << 6) | (u[k] & 0x3f);
	}
	*cp = v;
	return n;
}

int cvt_utf8_encode(uint32_t cp, char *buf)
{
	if (cp < 0x80) {
		buf[0] = (char)cp;
		return 1;
	} else if (cp < 0x800) {
		buf[0] = (char)(0xc0 | (cp >> 6));
		buf[1] = (char)(0x80 | (cp & 0x3f));
		return 2;
	} else if (cp < 0x10000) {
		buf[0] = (char)(0xe0 | (cp >> 12));
		buf[1] = (char)(0x80 | ((cp >> 6) & 0x3f));
		buf[2] = (char)(0x80 | (cp & 0x3f));
		return 3;
	}
	buf[0] = (char)(0xf0 | ((cp >> 18) & 0x07));
	buf[1] = (char)(0x80 | ((cp >> 12) & 0x3f));
	buf[2] = (char)(0x80 | ((cp >> 6) & 0x3f));
	buf[3] = (char)(0x80 | (cp & 0x3f));
	return 4;
}

int cvt_grid_text(struct cvt_grid *g, int x, int y, int maxw, const char *text,
		  int color, unsigned attr)
{
	if (maxw < 0)
		maxw = g->w - x;
	int used = 0;
	while (*text && *text != '\n' && used < maxw) {
		uint32_t cp;
		text += utf8_decode(text, &cp);
		if (cp < 0x20 || cp == 0x7f)
			cp = '?';
		cvt_grid_put(g, x + used, y, cp, color, attr);
		used++;
	}
	return used;
}

int cvt_grid_printf(struct cvt_grid *g, int x, int y, int maxw, int color,
		    unsigned attr, const char *fmt, ...)
{
	char buf[1024];
	va_list ap;
	va_start(ap, fmt);
	vsnprintf(buf, sizeof buf, fmt, ap);
	va_end(ap);
	return cvt_grid_text(g, x, y, maxw, buf, color, attr);
}

void cvt_grid_fill(struct cvt_grid *g, int x, int y, int w, int h, uint32_t ch,
		   int color, unsigned attr)
{
	for (int r = y; r < y + h; r++)
		for (int c = x; c < x + w; c++)
			cvt_grid_put(g, c, r, ch, color, attr);
}

size_t cvt_grid_row_text(const struct cvt_grid *g, int y, char *buf)
{
	size_t n = 0;
	if (y < 0 || y >= g->h) {
		buf[0] = '\0';
		return 0;
	}
	int last = g->w - 1;
	while (last >= 0 && cvt_grid_cell_const(g, last, y)->ch == ' ')
		last--;
	for (int x = 0; x <= last; x++)
		n += (size_t)cvt_utf8_encode(cvt_grid_cell_const(g, x, y)->ch, buf + n);
	buf[n++] = '\n';
	buf[n] = '\0';
	return n;
}

char *cvt_grid_to_text(const struct cvt_grid *g)
{
	size_t size = (size_t)g->w * (size_t)g->h * 4 + (size_t)g->h + 2;
	char *out = malloc(size);
	if (!out)
		return NULL;
	size_t n = 0;
	for (int y = 0; y < g->h; y++)
		n += cvt_grid_row_text(g, y, out + n);
	out[n] = '\0';
	return out;
}

/* ---- ticks and ranges ---- */

double cvt_chart_nice_step(double lo, double hi, int target)
{
	if (target < 1)
		target = 1;
	double span = hi - lo;
	if (!(span > 0) || !isfinite(span))
		return 1;
	double raw = span / target;
	double mag = pow(10, floor(log10(raw)));
	double f = raw / mag;
	double nice = f <= 1.0 + 1e-9 ? 1 : f <= 2.0 + 1e-9 ? 2 : f <= 5.0 + 1e-9 ? 5 : 10;
	return nice * mag;
}

int cvt_chart_format_tick(double value, double step, char *buf, size_t size)
{
	if (fabs(value) < fabs(step) * 1e-6)
		value = 0;
	double a = fabs(value);
	if (a >= 1e6 || (a > 0 && a < 1e-4) || !(step > 0))
		return snprintf(buf, size, "%.3g", value);
	int d = 0;
	double p = step;
	while (d < 6 && fabs(p - floor(p + 0.5)) > 1e-6 * p) {
		p *= 10;
		d++;
	}
	return snprintf(buf, size, "%.*f", d, value);
}

void cvt_chart_t_range(const struct cvt_chart *c, double *t_lo, double *t_hi)
{
	double w = c->window > 0 ? c->window : 20;
	double end = isfinite(c->t_end) ? c->t_end : 0;
	if (end <= w) {
		*t_lo = 0;
		*t_hi = w;
	} else {
		*t_lo = end - w;
		*t_hi = end;
	}
}

/* The series line l reads (its own, else the chart's). */
static const struct cvt_series *line_src(const struct cvt_chart *c, int l)
{
	return c->lines[l].src ? c->lines[l].src : c->src;
}

/* Range of column col (scaled) of s over its rows in [t_lo, t_hi], into *lo, *hi. */
static void widen(const struct cvt_series *s, size_t col, double scale, double t_lo, double t_hi,
		  double *lo, double *hi)
{
	if (!s || col >= s->ncol)
		return;
	size_t n = cvt_series_count(s);
	for (size_t k = cvt_series_lower_bound(s, t_lo); k < n; k++) {
		const double *row = cvt_series_row(s, k);
		if (row[0] > t_hi)
			break;
		double v = row[col] * scale;
		if (!isfinite(v))
			continue;
		if (v < *lo)
			*lo = v;
		if (v > *hi)
			*hi = v;
	}
}

/* Another series' rows (a measured log) are drawn up to the run's time only. */
static double own_t_hi(const struct cvt_chart *c, int l, double t_hi)
{
	return c->lines[l].src ? fmin(t_hi, c->t_end) : t_hi;
}

static void data_range(const struct cvt_chart *c, double t_lo, double t_hi,
		       double *lo, double *hi)
{
	*lo = INFINITY;
	*hi = -INFINITY;
	for (int l = 0; l < c->nlines && l < CVT_CHART_MAX_LINES; l++) {
		const struct cvt_chart_line *ln = &c->lines[l];
		widen(line_src(c, l), ln->col, ln->scale, t_lo, own_t_hi(c, l, t_hi), lo, hi);
		for (int g = 0; !ln->src && g < c->nghosts && g < CVT_CHART_MAX_GHOSTS; g++)
			widen(c->ghosts[g], ln->col, ln->scale, t_lo, t_hi, lo, hi);
	}
}

static int tick_target(int rows)
{
	int t = rows / 3;
	if (t < 1)
		t = 1;
	if (t > 8)
		t = 8;
	return t;
}

void cvt_chart_y_range(const struct cvt_chart *c, int rows, double *lo, double *hi,
		       double *step)
{
	double l, h;
	if (c->scale == CVT_SCALE_FIXED) {
		l = isfinite(c->y_min) ? fmin(c->y_min, 0) : 0;
		h = isfinite(c->y_max) ? fmax(c->y_max, 0) : 0;
		if (!(h > l))
			h = l + 1;
	} else {
		double t_lo = -INFINITY, t_hi = INFINITY; /* X-Y: every sample kept */
		if (!c->xy)
			cvt_chart_t_range(c, &t_lo, &t_hi);
		data_range(c, t_lo, t_hi, &l, &h);
		if (!(l <= h)) {
			l = 0;
			h = 1;
		}
		double mag = fmax(fabs(l), fabs(h));
		if (h - l <= 1e-9 * mag || h - l < 1e-12) {
			double pad = mag > 0 ? mag * 0.05 : 1;
			l -= pad;
			h += pad;
		}
	}
	double s = cvt_chart_nice_step(l, h, tick_target(rows));
	double nl = floor(l / s + 1e-9) * s;
	double nh = ceil(h / s - 1e-9) * s;
	if (!(nh > nl))
		nh = nl + s;
	*lo = nl;
	*hi = nh;
	*step = s;
}

/* ---- y ticks ---- */

struct ticks {
	char labels[64][24];
	double vals[64];
	int n;
};

/* The tick values and labels of [lo, hi]; returns the widest label's length. */
static int make_ticks(double lo, double hi, double step, struct ticks *tk)
{
	long k0 = (long)ceil(lo / step - 1e-9), k1 = (long)floor(hi / step + 1e-9);
	int lw = 1;
	tk->n = 0;
	for (long k = k0; k <= k1 && tk->n < 64; k++) {
		tk->vals[tk->n] = (double)k * step;
		int len = cvt_chart_format_tick(tk->vals[tk->n], step, tk->labels[tk->n],
						sizeof tk->labels[tk->n]);
		if (len > lw)
			lw = len;
		tk->n++;
	}
	return lw;
}

int cvt_chart_label_width(const struct cvt_chart *c, int h)
{
	double lo, hi, step;
	struct ticks tk;
	cvt_chart_y_range(c, h - 2 > 1 ? h - 2 : 1, &lo, &hi, &step);
	return make_ticks(lo, hi, step, &tk);
}

/* ---- plotting ---- */

static const char ascii_glyphs[CVT_CHART_MAX_LINES] = { '*', '+', 'o', 'x' };
/* Dot columns drawn out of every 4 (bit k: column k mod 4), per line style. */
static const unsigned char style_mask[CVT_CHART_MAX_LINES] = { 0xf, 0x3, 0x1, 0x5 };
static const unsigned char braille_bits[2][4] = {
	{ 0x01, 0x02, 0x04, 0x40 },
	{ 0x08, 0x10, 0x20, 0x80 },
};

struct plot {
	struct cvt_grid *g;
	int px, py, pw, ph;   /* plot area in cells */
	int sx, sy;           /* dots per cell */
	long DX, DY;          /* plot area in dots */
	double lo, hi;        /* y range */
	int braille;
	int styled;
	long points;
	int ghost;            /* drawing a ghost: dim, styled dotted */
	int measured;         /* drawing measured points: a glyph per cell */
};

/* The plot area right of a label column lw wide, below the title row. */
static struct plot plot_area(struct cvt_grid *g, int x, int y, int w, int lw, int ph,
			     const struct cvt_chart *c, double lo, double hi)
{
	struct plot p = {
		.g = g, .px = x + lw + 1, .py = y + 1, .pw = w - lw - 1, .ph = ph,
		.sx = c->braille ? 2 : 1, .sy = c->braille ? 4 : 1,
		.lo = lo, .hi = hi, .braille = c->braille, .styled = c->styled,
	};
	p.DX = (long)p.pw * p.sx;
	p.DY = (long)p.ph * p.sy;
	return p;
}

/* What a render drew, for the caller (cursor readouts, axis alignment). */
static void report(struct cvt_chart_info *info, const struct plot *p, double lo, double hi,
		   double x_lo, double x_hi, double step, int labelled, long clipped)
{
	info->y_lo = lo;
	info->y_hi = hi;
	info->t_lo = x_lo;
	info->t_hi = x_hi;
	info->tick_step = step;
	info->nticks = labelled;
	info->plot_x = p->px;
	info->plot_y = p->py;
	info->plot_w = p->pw;
	info->plot_h = p->ph;
	info->points = p->points;
	info->clipped = clipped;
}


/* Dot row (0 = top) of value v, unclamped. */
static double dot_row(const struct plot *p, double v)
{
	return (double)(p->DY - 1) - (v - p->lo) / (p->hi - p->lo) * (double)(p->DY - 1);
}

static void set_dot(struct plot *p, long dx, long dy, int line)
{
	int cx = p->px + (int)(dx / p->sx), cy = p->py + (int)(dy / p->sy);
	struct cvt_cell *cell = cvt_grid_cell(p->g, cx, cy);
	if (!cell)
		return;
	int color = CVT_COLOR_LINE1 + line;
	if (p->measured) {
		uint32_t glyph = p->braille ? CVT_CHART_MEASURED_UTF8 : CVT_CHART_MEASURED_ASCII;
		if (cell->ch != glyph)
			p->points++;
		cell->ch = glyph;
		cell->color = (unsigned char)color;
		cell->attr = CVT_ATTR_BOLD;
		return;
	}
	if (p->ghost && p->styled && p->braille && (dx + dy) % 2)
		return;   /* a ghost without colour: every other dot */
	if (p->braille) {
		uint32_t bits = (cell->ch >= 0x2800 && cell->ch <= 0x28ff) ? cell->ch - 0x2800 : 0;
		uint32_t bit = braille_bits[dx % 2][dy % 4];
		if (!(bits & bit))
			p->points++;
		cell->ch = 0x2800 + (bits | bit);
	} else {
		uint32_t glyph = p->ghost && p->styled ? '.' : (uint32_t)ascii_glyphs[line];
		if (cell->ch != glyph)
			p->points++;
		cell->ch = glyph;
	}
	cell->color = (unsigned char)color;
	cell->attr = p->ghost ? CVT_ATTR_DIM : 0;
}

/* Vertical span of values [a, b] at dot column dx, clipped to the plot. */
static void span(struct plot *p, long dx, double a, double b, int line)
{
	if (p->styled && p->braille && !p->ghost && !(style_mask[line] & (1u << (dx % 4))))
		return;
	double r1 = dot_row(p, fmax(a, b)), r2 = dot_row(p, fmin(a, b));
	long top = lround(r1), bot = lround(r2);
	if (bot < 0 || top > p->DY - 1)
		return;
	if (top < 0)
		top = 0;
	if (bot > p->DY - 1)
		bot = p->DY - 1;
	for (long dy = top; dy <= bot; dy++)
		set_dot(p, dx, dy, line);
}

static void plot_line(struct plot *p, const struct cvt_chart *c, int line, const struct cvt_series *s,
		      double t_lo, double t_hi, double t_stop, long *clipped)
{
	const struct cvt_chart_line *ln = &c->lines[line];
	if (!s || ln->col >= s->ncol)
		return;
	double dt = (t_hi - t_lo) / (double)p->DX;
	double prev = NAN;             /* last value of the previous slice */
	long col = -1;                 /* current slice */
	double cmin = 0, cmax = 0, last = NAN;
	int have = 0;
	size_t n = cvt_series_count(s);
	for (size_t k = cvt_series_lower_bound(s, t_lo); k <= n; k++) {
		const double *row = k < n ? cvt_series_row(s, k) : NULL;
		int end = !row || row[0] > t_hi || row[0] > t_stop;
		double v = end ? NAN : row[ln->col] * ln->scale;
		long dx = -1;
		if (!end) {
			dx = (long)floor((row[0] - t_lo) / dt + 1e-9);
			if (dx >= p->DX)
				dx = p->DX - 1;
			if (dx < 0)
				dx = 0;
		}
		/* flush the slice when it ends or a gap starts */
		if (have && (end || dx != col || !isfinite(v))) {
			double a = cmin, b = cmax;
			if (isfinite(prev)) {
				a = fmin(a, prev);
				b = fmax(b, prev);
			}
			span(p, col, a, b, line);
			prev = last;
			have = 0;
		}
		if (end)
			break;
		if (!isfinite(v)) {
			prev = NAN;
			continue;
		}
		if (v < p->lo || v > p->hi)
			(*clipped)++;
		if ((c->points | c->measured) & (1u << line)) {
			/* measured: the sample's own dot, nothing joined */
			long dy = lround(dot_row(p, v));
			if (dy >= 0 && dy <= p->DY - 1)
				set_dot(p, dx, dy, line);
			continue;
		}
		if (!have) {
			col = dx;
			cmin = cmax = v;
			have = 1;
		} else {
			cmin = fmin(cmin, v);
			cmax = fmax(cmax, v);
		}
		last = v;
	}
}

/* Plot column of time tv, or -1 outside [t_lo, t_hi]. */
static int time_column(const struct plot *p, double tv, double t_lo, double t_hi)
{
	if (!(tv >= t_lo && tv <= t_hi) || !(t_hi > t_lo))
		return -1;
	long dx = (long)floor((tv - t_lo) / (t_hi - t_lo) * (double)p->DX + 1e-9);
	if (dx > p->DX - 1)
		dx = p->DX - 1;
	return (int)(dx / p->sx);
}

/* A mark (empty cells only) or the cursor (every cell) at time tv. */
static void vertical(struct plot *p, double tv, double t_lo, double t_hi, int cursor)
{
	int col = time_column(p, tv, t_lo, t_hi);
	if (col < 0)
		return;
	uint32_t glyph = cursor ? (p->braille ? 0x2502 : '|') : (p->braille ? 0x250a : ':');
	for (int r = 0; r < p->ph; r++) {
		struct cvt_cell *cell = cvt_grid_cell(p->g, p->px + col, p->py + r);
		if (!cell)
			continue;
		if (cell->ch == ' ' || (cursor && cell->ch == 0x250a) || (cursor && cell->ch == ':'))
			cvt_grid_put(p->g, p->px + col, p->py + r, glyph,
				     cursor ? CVT_COLOR_HIGHLIGHT : CVT_COLOR_AXIS,
				     cursor ? CVT_ATTR_BOLD : CVT_ATTR_DIM);
		else if (cursor)
			cell->attr |= CVT_ATTR_REVERSE;
	}
}

/* ---- X-Y charts ---- */

struct xaxis {
	double lo, hi;
	long DX;
};

/* An x-axis label centred on column cx, pulled in at the right edge (end),
 * left out where it would overlap the label before (*free_from). */
static void x_label(struct cvt_grid *g, int cx, int end, int row, const char *lab, int len,
		    int *free_from)
{
	int lx = cx - (len - 1) / 2;
	if (lx + len > end)
		lx = end - len;
	if (lx < *free_from)
		return;
	cvt_grid_text(g, lx, row, len, lab, CVT_COLOR_LABEL, 0);
	*free_from = lx + len + 1;
}

static double dot_col(const struct xaxis *a, double v)
{
	return (v - a->lo) / (a->hi - a->lo) * (double)(a->DX - 1);
}

/* A dot for (xv, yv) when it lies in the plot. */
static void xy_dot(struct plot *p, const struct xaxis *a, double xv, double yv, int line)
{
	long dx = lround(dot_col(a, xv)), dy = lround(dot_row(p, yv));
	if (dx < 0 || dx > p->DX - 1 || dy < 0 || dy > p->DY - 1)
		return;
	set_dot(p, dx, dy, line);
}

/* A segment between two points, as dots a dot apart. */
static void xy_segment(struct plot *p, const struct xaxis *a, double x0, double y0, double x1,
		       double y1, int line)
{
	double ddx = fabs(dot_col(a, x1) - dot_col(a, x0)), ddy = fabs(dot_row(p, y1) - dot_row(p, y0));
	long n = (long)ceil(fmax(ddx, ddy));
	if (n > 4 * (p->DX + p->DY))
		n = 4 * (p->DX + p->DY);
	for (long k = 0; k <= n; k++) {
		double u = n ? (double)k / (double)n : 0;
		xy_dot(p, a, x0 + u * (x1 - x0), y0 + u * (y1 - y0), line);
	}
}

/* Line l of an X-Y chart from s (x in column xcol), joined unless points. */
static void xy_line(struct plot *p, const struct xaxis *a, const struct cvt_chart *c, int l,
		    const struct cvt_series *s, size_t xcol, double t_lo, double t_hi, long *clipped)
{
	const struct cvt_chart_line *ln = &c->lines[l];
	if (!s || ln->col >= s->ncol || xcol >= s->ncol)
		return;
	double px0 = NAN, py0 = NAN;
	size_t n = cvt_series_count(s);
	for (size_t k = cvt_series_lower_bound(s, t_lo); k < n; k++) {
		const double *row = cvt_series_row(s, k);
		if (row[0] > t_hi)
			break;
		double xv = row[xcol] * c->x.scale, yv = row[ln->col] * ln->scale;
		if (!isfinite(xv) || !isfinite(yv)) {
			px0 = py0 = NAN;
			continue;
		}
		if (yv < p->lo || yv > p->hi)
			(*clipped)++;
		if (isfinite(px0) && !((c->points | c->measured) & (1u << l)))
			xy_segment(p, a, px0, py0, xv, yv, l);
		else
			xy_dot(p, a, xv, yv, l);
		px0 = xv;
		py0 = yv;
	}
}

/* Guide k's glyph (its own, so the legend tells them apart without colour)
 * and colour: the lines' colours after the first's, the data's. */
static uint32_t guide_glyph(const struct cvt_chart *c, int k)
{
	static const char glyphs[] = CVT_CHART_GUIDE_GLYPHS;
	if (k == 0 && c->braille)
		return 0x00b7;
	return (uint32_t)glyphs[k % (int)(sizeof glyphs - 1)];
}

static int guide_color(int k)
{
	return CVT_COLOR_LINE2 + k % 3;
}

/* The ghosts' legend on the title row, left of the lines' (from x to end):
 * their own mark, dim as they are drawn ('.' and a dotted braille cell
 * without colour), and how many; returns where it starts (end: not
 * drawn, no room). */
static int ghost_legend(struct cvt_grid *g, int x, int end, int y, const struct cvt_chart *c)
{
	char text[32];
	int n = c->nghosts < CVT_CHART_MAX_GHOSTS ? c->nghosts : CVT_CHART_MAX_GHOSTS;
	snprintf(text, sizeof text, n == 1 ? "ghost" : "%d ghosts", n);
	int need = 2 + (int)strlen(text) + 2;
	if (x + need > end)
		return end;
	int lx = end - need;
	uint32_t mark = c->braille ? (c->styled ? 0x2824 : 0x28ff) : '.';
	cvt_grid_put(g, lx, y, mark, CVT_COLOR_LINE1, CVT_ATTR_DIM);
	cvt_grid_text(g, lx + 2, y, -1, text, CVT_COLOR_LINE1, CVT_ATTR_DIM);
	return lx - 2 < x ? x : lx - 2;
}

/* The guides' legend on the title row, left of the lines' (from x to end). */
static void guide_legend(struct cvt_grid *g, int x, int end, int y, const struct cvt_chart *c)
{
	int need = 0;
	for (int k = 0; k < c->nguides && k < CVT_CHART_MAX_GUIDES; k++)
		if (c->guides[k].name)
			need += 2 + (int)strlen(c->guides[k].name) + (need ? 2 : 0);
	if (!need || x + need > end)
		return;
	int lx = end - need;
	for (int k = 0, first = 1; k < c->nguides && k < CVT_CHART_MAX_GUIDES; k++) {
		if (!c->guides[k].name)
			continue;
		lx += first ? 0 : 2;
		first = 0;
		cvt_grid_put(g, lx, y, guide_glyph(c, k), guide_color(k), 0);
		lx += 2;
		lx += cvt_grid_text(g, lx, y, -1, c->guides[k].name, guide_color(k), 0);
	}
}

static void render_xy(struct cvt_grid *g, int x, int y, int w, int h, const struct cvt_chart *c,
		      int lw, struct ticks *tk, double lo, double hi, double step,
		      struct cvt_chart_info *info)
{
	int ph = h - 2;
	struct plot p = plot_area(g, x, y, w, lw, ph, c, lo, hi);
	double t_lo = -INFINITY, t_hi = INFINITY; /* every sample kept */
	struct xaxis a;
	a.lo = INFINITY;
	a.hi = -INFINITY;
	widen(c->src, c->x.col, c->x.scale, t_lo, t_hi, &a.lo, &a.hi);
	for (int l = 0; l < c->nlines && l < CVT_CHART_MAX_LINES; l++)
		if (c->lines[l].src)
			widen(c->lines[l].src, c->lines[l].x_col, c->x.scale, t_lo, own_t_hi(c, l, t_hi), &a.lo,
			      &a.hi);
	for (int k = 0; k < c->nghosts && k < CVT_CHART_MAX_GHOSTS; k++)
		widen(c->ghosts[k], c->x.col, c->x.scale, t_lo, t_hi, &a.lo, &a.hi);
	if (!(a.lo <= a.hi)) {
		a.lo = 0;
		a.hi = 1;
	}
	a.lo = fmin(a.lo, 0);
	double xs = cvt_chart_nice_step(a.lo, a.hi, p.pw / 10 > 1 ? p.pw / 10 : 1);
	a.lo = floor(a.lo / xs + 1e-9) * xs;
	a.hi = ceil(a.hi / xs - 1e-9) * xs;
	if (!(a.hi > a.lo))
		a.hi = a.lo + xs;
	a.DX = p.DX;

	uint32_t vbar = c->braille ? 0x2502 : '|', vtick = c->braille ? 0x2524 : '+';
	for (int r = 0; r < ph; r++)
		cvt_grid_put(g, x + lw, p.py + r, vbar, CVT_COLOR_AXIS, 0);
	int last_row = -1, labelled = 0;
	for (int k = tk->n - 1; k >= 0; k--) {
		long dr = lround(dot_row(&p, tk->vals[k]));
		if (dr < 0 || dr > p.DY - 1)
			continue;
		int row = (int)(dr / p.sy);
		if (row == last_row)
			continue;
		last_row = row;
		int len = (int)strlen(tk->labels[k]);
		int lx = x + lw - len;
		cvt_grid_text(g, lx < x ? x : lx, p.py + row, lw, tk->labels[k], CVT_COLOR_LABEL, 0);
		cvt_grid_put(g, x + lw, p.py + row, vtick, CVT_COLOR_AXIS, 0);
		labelled++;
	}
	/* x labels, the last with the unit */
	int free_from = x;
	for (long k = (long)ceil(a.lo / xs - 1e-9); (double)k * xs <= a.hi + 1e-9 * xs; k++) {
		double xv = (double)k * xs;
		char lab[48];
		int len = cvt_chart_format_tick(xv, xs, lab, sizeof lab - 16);
		if ((double)(k + 1) * xs > a.hi + 1e-9 * xs && c->x_unit)
			len += snprintf(lab + len, sizeof lab - (size_t)len, " %s", c->x_unit);
		int cx = p.px + (int)(lround(dot_col(&a, xv)) / p.sx);
		x_label(g, cx, x + w, y + h - 1, lab, len, &free_from);
	}
	/* guides first: the data draws over them */
	struct plot guide = p;
	for (int k = 0; k < c->nguides && k < CVT_CHART_MAX_GUIDES; k++) {
		const struct cvt_chart_guide *gd = &c->guides[k];
		for (long dx = 0; dx < p.DX; dx += 2) {
			double xv = a.lo + (double)dx / (double)(p.DX - 1) * (a.hi - a.lo);
			double yv = gd->slope * xv + gd->offset;
			long dy = lround(dot_row(&guide, yv));
			if (dy < 0 || dy > p.DY - 1)
				continue;
			int cx = p.px + (int)(dx / p.sx), cy = p.py + (int)(dy / p.sy);
			struct cvt_cell *cell = cvt_grid_cell(g, cx, cy);
			if (cell && cell->ch == ' ')
				cvt_grid_put(g, cx, cy, guide_glyph(c, k), guide_color(k), CVT_ATTR_DIM);
		}
	}
	long clipped = 0, ghost_clipped = 0;
	int nlines = c->nlines > CVT_CHART_MAX_LINES ? CVT_CHART_MAX_LINES : c->nlines;
	/* ghosts under the lines, measured points over them */
	p.ghost = 1;
	for (int k = 0; k < c->nghosts && k < CVT_CHART_MAX_GHOSTS; k++)
		for (int l = 0; l < nlines; l++)
			if (!c->lines[l].src && !(c->measured & (1u << l)))
				xy_line(&p, &a, c, l, c->ghosts[k], c->x.col, t_lo, t_hi, &ghost_clipped);
	p.ghost = 0;
	for (int pass = 0; pass < 2; pass++)
		for (int l = 0; l < nlines; l++) {
			p.measured = (int)((c->measured >> l) & 1u);
			if (p.measured == pass)
				xy_line(&p, &a, c, l, line_src(c, l), c->lines[l].src ? c->lines[l].x_col : c->x.col,
					t_lo, own_t_hi(c, l, t_hi), &clipped);
		}
	p.measured = 0;
	report(info, &p, lo, hi, a.lo, a.hi, step, labelled, clipped);
}

void cvt_chart_render(struct cvt_grid *g, int x, int y, int w, int h,
		      const struct cvt_chart *c, struct cvt_chart_info *info)
{
	struct cvt_chart_info dummy;
	if (!info)
		info = &dummy;
	memset(info, 0, sizeof *info);
	info->data_lo = info->data_hi = NAN;
	if (w < 1 || h < 1)
		return;
	int nlines = c->nlines < 0 ? 0 : c->nlines > CVT_CHART_MAX_LINES ? CVT_CHART_MAX_LINES : c->nlines;

	/* title and legend */
	char title[256];
	if (c->unit && *c->unit)
		snprintf(title, sizeof title, "%s (%s)", c->title ? c->title : "", c->unit);
	else
		snprintf(title, sizeof title, "%s", c->title ? c->title : "");
	int tw = cvt_grid_text(g, x, y, w, title, CVT_COLOR_TITLE, CVT_ATTR_BOLD);
	int legend_x = x + w; /* where the lines' legend starts */
	if (nlines > 1) {
		/* a styled braille legend draws two cells of each line's dash pattern */
		int sample = c->styled && c->braille ? 2 : 1;
		int lw = 0;
		for (int l = 0; l < nlines; l++)
			lw += sample + 1 + (int)strlen(c->lines[l].name ? c->lines[l].name : "") + (l ? 2 : 0);
		if (tw + 2 + lw <= w) {
			int lx = x + w - lw;
			legend_x = lx - 2;
			for (int l = 0; l < nlines; l++) {
				if (l)
					lx += 2;
				for (int k = 0; k < sample; k++) {
					uint32_t mark = c->braille ? 0x28ff : (uint32_t)ascii_glyphs[l];
					if (c->measured & (1u << l)) {
						/* the points' own glyph, then a blank */
						cvt_grid_put(g, lx + k, y, k ? ' ' : c->braille ? CVT_CHART_MEASURED_UTF8 :
							     CVT_CHART_MEASURED_ASCII, CVT_COLOR_LINE1 + l, CVT_ATTR_BOLD);
						continue;
					}
					if (sample > 1) {
						/* dots 3 and 6: a line through the middle of the cell */
						unsigned m = style_mask[l] >> (2 * k);
						mark = 0x2800 + ((m & 1) ? 0x04 : 0) + ((m & 2) ? 0x20 : 0);
						if (mark == 0x2800)
							mark = ' ';
					}
					cvt_grid_put(g, lx + k, y, mark, CVT_COLOR_LINE1 + l, 0);
				}
				lx += sample + 1;
				lx += cvt_grid_text(g, lx, y, -1, c->lines[l].name ? c->lines[l].name : "",
						    CVT_COLOR_LINE1 + l, 0);
			}
		}
	}
	if (c->nghosts > 0)
		legend_x = ghost_legend(g, x + tw + 2, legend_x, y, c);
	if (c->xy)
		guide_legend(g, x + tw + 2, legend_x, y, c);
	if (w < CVT_CHART_MIN_W || h < CVT_CHART_MIN_H)
		return;

	int ph = h - 2;
	double lo, hi, step;
	cvt_chart_y_range(c, ph, &lo, &hi, &step);
	double t_lo, t_hi;
	cvt_chart_t_range(c, &t_lo, &t_hi);
	data_range(c, t_lo, t_hi, &info->data_lo, &info->data_hi);
	if (!(info->data_lo <= info->data_hi))
		info->data_lo = info->data_hi = NAN;

	/* y tick labels decide the axis position */
	struct ticks tk;
	int lw = make_ticks(lo, hi, step, &tk);
	if (c->label_w > lw)
		lw = c->label_w;
	if (lw > w / 3)
		lw = w / 3;
	if (c->xy) {
		render_xy(g, x, y, w, h, c, lw, &tk, lo, hi, step, info);
		return;
	}
	int nt = tk.n;
	char (*labels)[24] = tk.labels;
	double *tvals = tk.vals;

	struct plot p = plot_area(g, x, y, w, lw, ph, c, lo, hi);

	/* axis and its tick labels */
	uint32_t vbar = c->braille ? 0x2502 : '|', vtick = c->braille ? 0x2524 : '+';
	for (int r = 0; r < ph; r++)
		cvt_grid_put(g, x + lw, p.py + r, vbar, CVT_COLOR_AXIS, 0);
	int last_row = -1;
	int labelled = 0;
	for (int k = nt - 1; k >= 0; k--) {
		long dr = lround(dot_row(&p, tvals[k]));
		if (dr < 0 || dr > p.DY - 1)
			continue;
		int row = (int)(dr / p.sy);
		if (row == last_row)
			continue;
		last_row = row;
		int len = (int)strlen(labels[k]);
		int lx = x + lw - len;
		if (lx < x)
			lx = x;
		cvt_grid_text(g, lx, p.py + row, lw, labels[k], CVT_COLOR_LABEL, 0);
		cvt_grid_put(g, x + lw, p.py + row, vtick, CVT_COLOR_AXIS, 0);
		labelled++;
	}

	/* time labels */
	double ts = cvt_chart_nice_step(t_lo, t_hi, p.pw / 10 > 1 ? p.pw / 10 : 1);
	int free_from = x;
	for (long k = (long)ceil(t_lo / ts - 1e-9); (double)k * ts <= t_hi + 1e-9 * ts; k++) {
		double tv = (double)k * ts;
		char lab[32];
		int len = cvt_chart_format_tick(tv, ts, lab, sizeof lab - 1);
		lab[len++] = 's';
		lab[len] = '\0';
		long dx = (long)floor((tv - t_lo) / (t_hi - t_lo) * (double)p.DX);
		if (dx > p.DX - 1)
			dx = p.DX - 1;
		int cx = p.px + (int)(dx / p.sx);
		x_label(g, cx, x + w, y + h - 1, lab, len, &free_from);
	}

	long clipped = 0, ghost_clipped = 0;
	/* ghosts under the lines, measured points over them */
	p.ghost = 1;
	for (int k = 0; k < c->nghosts && k < CVT_CHART_MAX_GHOSTS; k++)
		for (int l = 0; l < nlines; l++)
			if (!c->lines[l].src && !(c->measured & (1u << l)))
				plot_line(&p, c, l, c->ghosts[k], t_lo, t_hi, t_hi, &ghost_clipped);
	p.ghost = 0;
	for (int pass = 0; pass < 2; pass++)
		for (int l = 0; l < nlines; l++) {
			p.measured = (int)((c->measured >> l) & 1u);
			if (p.measured == pass)
				plot_line(&p, c, l, line_src(c, l), t_lo, t_hi, own_t_hi(c, l, t_hi), &clipped);
		}
	p.measured = 0;
	for (int k = 0; c->marks && k < c->nmarks; k++)
		vertical(&p, c->marks[k], t_lo, t_hi, 0);
	if (c->has_cursor && isfinite(c->cursor_t))
		vertical(&p, c->cursor_t, t_lo, t_hi, 1);

	report(info, &p, lo, hi, t_lo, t_hi, step, labelled, clipped);
}
