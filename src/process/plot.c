#include "cvtbench/process/plot.h"
#include "cvtbench/core/channels.h"
#include "cvtbench/render/chart.h"

#include <errno.h>
#include <math.h>
#include <signal.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

int cvt_plot_format_for(const char *path, enum cvt_plot_format *f, struct cvt_error *err)
{
	size_t n = strlen(path);
	if (n > 4 && !strcasecmp(path + n - 4, ".png")) {
		*f = CVT_PLOT_PNG;
		return 0;
	}
	if (n > 4 && !strcasecmp(path + n - 4, ".svg")) {
		*f = CVT_PLOT_SVG;
		return 0;
	}
	return cvt_error_set(err, "output '%s' must end in .png or .svg", path);
}

size_t cvt_plot_quote(const char *text, char *buf, size_t size)
{
	size_t used = 0;
#define PUT(ch) do { if (used + 1 < size) buf[used] = (ch); used++; } while (0)
	PUT('\'');
	size_t k = 0;
	for (const unsigned char *c = (const unsigned char *)text;
	     *c && (k < CVT_PLOT_TEXT_MAX || (*c & 0xc0) == 0x80); c++, k++) {
		/* (a cut never splits a UTF-8 sequence) */
		if (*c == '\'') {
			PUT('\'');
			PUT('\'');
		} else if (*c < 0x20 || *c == 0x7f) {
			PUT('?');
		} else {
			PUT((char)*c);
		}
	}
	PUT('\'');
#undef PUT
	if (size)
		buf[used < size ? used : size - 1] = '\0';
	return used;
}

/* A growing string; `failed` once memory ran out. */
struct sbuf {
	char *s;
	size_t len, cap;
	int failed;
};

static void sb_reserve(struct sbuf *b, size_t more)
{
	if (b->failed || b->len + more + 1 <= b->cap)
		return;
	size_t cap = b->cap ? b->cap : 4096;
	while (cap < b->len + more + 1)
		cap *= 2;
	char *s = realloc(b->s, cap);
	if (!s) {
		b->failed = 1;
		return;
	}
	b->s = s;
	b->cap = cap;
}

static void sb_printf(struct sbuf *b, const char *fmt, ...) CVT_PRINTF(2, 3);
static void sb_printf(struct sbuf *b, const char *fmt, ...)
{
	va_list ap;
	va_start(ap, fmt);
	int n = vsnprintf(NULL, 0, fmt, ap);
	va_end(ap);
	if (n < 0) {
		b->failed = 1;
		return;
	}
	sb_reserve(b, (size_t)n);
	if (b->failed)
		return;
	va_start(ap, fmt);
	vsnprintf(b->s + b->len, b->cap - b->len, fmt, ap);
	va_end(ap);
	b->len += (size_t)n;
}

static void sb_quoted(struct sbuf *b, const char *text)
{
	size_t n = cvt_plot_quote(text, NULL, 0);
	sb_reserve(b, n);
	if (b->failed)
		return;
	cvt_plot_quote(text, b->s + b->len, b->cap - b->len);
	b->len += n;
}

static void sb_number(struct sbuf *b, double v)
{
	if (isfinite(v))
		sb_printf(b, "%.10g", v);
	else
		sb_printf(b, "NaN");
}

static void terminal(struct sbuf *b, const struct cvt_plot *pl)
{
	int w = pl->width, h = pl->height;
	switch (pl->format) {
	case CVT_PLOT_DUMB:
		sb_printf(b, "set terminal dumb size %d,%d noenhanced\n", w ? w : 100, h ? h : 30);
		break;
	case CVT_PLOT_PNG:
		/* pngcairo draws anti-aliased lines; the plain png terminal is the fallback */
		sb_printf(b, "if (strstrt(GPVAL_TERMINALS, 'pngcairo') > 0) {\n"
			     "  set terminal pngcairo size %d,%d noenhanced font ',10'\n"
			     "} else {\n"
			     "  set terminal png size %d,%d noenhanced\n"
			     "}\n", w ? w : 900, h ? h : 560, w ? w : 900, h ? h : 560);
		break;
	case CVT_PLOT_SVG:
		sb_printf(b, "set terminal svg size %d,%d noenhanced font 'sans,12'\n",
			  w ? w : 900, h ? h : 560);
		break;
	}
}

static void label(struct sbuf *b, const char *what, const char *text)
{
	if (!text)
		return;
	sb_printf(b, "set %s ", what);
	sb_quoted(b, text);
	sb_printf(b, " noenhanced\n");
}

char *cvt_plot_script(const struct cvt_plot *pl, size_t *len, struct cvt_error *err)
{
	if (pl->ncurves == 0) {
		cvt_error_set(err, "nothing to plot");
		return NULL;
	}
	struct sbuf b = { 0 };
	sb_printf(&b, "# cvtbench plot\nset encoding utf8\n");
	terminal(&b, pl);
	label(&b, "title", pl->title);
	label(&b, "xlabel", pl->xlabel);
	label(&b, "ylabel", pl->ylabel);
	sb_printf(&b, "set grid\nset key outside right top noenhanced\nset datafile missing 'NaN'\nset autoscale xfix\n");
	if (pl->has_xrange) {
		sb_printf(&b, "set xrange [");
		sb_number(&b, pl->xmin);
		sb_printf(&b, ":");
		sb_number(&b, pl->xmax);
		sb_printf(&b, "]\n");
	}
	if (pl->has_yrange) {
		sb_printf(&b, "set yrange [");
		sb_number(&b, pl->ymin);
		sb_printf(&b, ":");
		sb_number(&b, pl->ymax);
		sb_printf(&b, "]\n");
	}
	sb_printf(&b, "plot ");
	for (size_t k = 0; k < pl->ncurves; k++) {
		sb_printf(&b, "%s'-' using 1:2 with lines lw %s", k ? ", \\\n     " : "",
			  pl->format == CVT_PLOT_DUMB ? "1" : "1.5");
		if (pl->curves[k].title) {
			sb_printf(&b, " title ");
			sb_quoted(&b, pl->curves[k].title);
			sb_printf(&b, " noenhanced");
		} else {
			sb_printf(&b, " notitle");
		}
	}
	sb_printf(&b, "\n");
	for (size_t k = 0; k < pl->ncurves; k++) {
		const struct cvt_plot_curve *c = &pl->curves[k];
		size_t st = c->stride ? c->stride : 1;
		for (size_t i = 0; i < c->n; i++) {
			sb_number(&b, c->x[i * st]);
			sb_printf(&b, " ");
			sb_number(&b, c->y[i * st]);
			sb_printf(&b, "\n");
		}
		sb_printf(&b, "e\n");
	}
	if (b.failed) {
		free(b.s);
		cvt_error_set(err, "out of memory for the gnuplot script");
		return NULL;
	}
	*len = b.len;
	return b.s;
}

int cvt_plot_find_gnuplot(char *buf, size_t size)
{
	const char *path = getenv("PATH");
	if (!path || !*path)
		return -1;
	const char *dir = path;
	for (;;) {
		const char *end = strchr(dir, ':');
		size_t dlen = end ? (size_t)(end - dir) : strlen(dir);
		int n = dlen ? snprintf(buf, size, "%.*s/gnuplot", (int)dlen, dir)
			     : snprintf(buf, size, "./gnuplot");
		struct stat st;
		if (n > 0 && (size_t)n < size && stat(buf, &st) == 0 && S_ISREG(st.st_mode) &&
		    access(buf, X_OK) == 0)
			return 0;
		if (!end)
			return -1;
		dir = end + 1;
	}
}

int cvt_plot_run(const char *script, size_t len, int out_fd, struct cvt_error *err)
{
	char exe[4096];
	if (cvt_plot_find_gnuplot(exe, sizeof exe))
		return cvt_error_set(err, "gnuplot not found on PATH (install gnuplot, e.g. 'apt-get install gnuplot-nox')");
	int in[2];
	if (pipe(in))
		return cvt_error_set(err, "cannot start gnuplot: %s", strerror(errno));
	fflush(NULL);
	pid_t pid = fork();
	if (pid < 0) {
		int e = errno;
		close(in[0]);
		close(in[1]);
		return cvt_error_set(err, "cannot start gnuplot: %s", strerror(e));
	}
	if (pid == 0) {
		if (dup2(in[0], 0) < 0 || (out_fd != 1 && dup2(out_fd, 1) < 0))
			_exit(126);
		close(in[0]);
		close(in[1]);
		if (out_fd != 1)
			close(out_fd);
		char *args[] = { "gnuplot", NULL };
		execv(exe, args);
		_exit(127);
	}
	close(in[0]);
	void (*old)(int) = signal(SIGPIPE, SIG_IGN);
	const char *p = script;
	size_t left = len;
	int write_failed = 0;
	while (left > 0) {
		ssize_t w = write(in[1], p, left);
		if (w < 0) {
			if (errno == EINTR)
				continue;
			write_failed = 1; /* gnuplot stopped reading: its status says why */
			break;
		}
		p += w;
		left -= (size_t)w;
	}
	close(in[1]);
	signal(SIGPIPE, old);
	int st = 0;
	while (waitpid(pid, &st, 0) < 0) {
		if (errno != EINTR)
			return cvt_error_set(err, "gnuplot: cannot wait for it: %s", strerror(errno));
	}
	if (WIFSIGNALED(st))
		return cvt_error_set(err, "gnuplot died: signal %d", WTERMSIG(st));
	if (WEXITSTATUS(st) == 127)
		return cvt_error_set(err, "cannot run '%s'", exe);
	if (WEXITSTATUS(st) != 0)
		return cvt_error_set(err, "gnuplot failed (exit status %d)", WEXITSTATUS(st));
	if (write_failed)
		return cvt_error_set(err, "gnuplot stopped reading its script");
	return 0;
}

/* ---- headless text charts ---- */

int cvt_text_chart_init(struct cvt_text_chart *tc, const char *channels,
			const char *size, struct cvt_error *err)
{
	memset(tc, 0, sizeof *tc);
	tc->width = 100;
	tc->height = 20;
	cvt_channel_table(&tc->nch);
	const char *item = channels;
	for (;;) {
		const char *end = strchr(item, ',');
		size_t len = end ? (size_t)(end - item) : strlen(item);
		char name[64];
		if (len == 0 || len >= sizeof name)
			return cvt_error_set(err, "--chart '%s' must be CHANNEL[,CHANNEL...]", channels);
		memcpy(name, item, len);
		name[len] = '\0';
		int ch = cvt_channel_find(name);
		if (ch < 0) {
			const char *close = cvt_suggest(name, cvt_channel_names());
			if (close)
				return cvt_error_set(err, "--chart: unknown channel '%s' (did you mean '%s'?)", name, close);
			return cvt_error_set(err, "--chart: unknown channel '%s'", name);
		}
		if (ch == 0)
			return cvt_error_set(err, "--chart: 't' is the time axis, not a channel to draw");
		if (tc->n == CVT_TEXT_CHART_MAX)
			return cvt_error_set(err, "--chart: more than %d channels", CVT_TEXT_CHART_MAX);
		tc->ch[tc->n++] = ch;
		if (!end)
			break;
		item = end + 1;
	}
	if (size) {
		char *e;
		long w = strtol(size, &e, 10), h = -1;
		if (*e == 'x')
			h = strtol(e + 1, &e, 10);
		if (*e || w < CVT_CHART_MIN_W || w > 1000 || h < CVT_CHART_MIN_H || h > 1000)
			return cvt_error_set(err, "--size '%s' must be WxH with %d <= W <= 1000, %d <= H <= 1000",
					     size, CVT_CHART_MIN_W, CVT_CHART_MIN_H);
		tc->width = (int)w;
		tc->height = (int)h;
	}
	return 0;
}

static void text_chart_sample(void *ctx, const struct cvt_point *pt)
{
	struct cvt_text_chart *tc = ctx;
	const struct cvt_channel_info *tab = cvt_channel_table(NULL);
	double row[64];
	size_t n = tc->nch < 64 ? tc->nch : 64;
	for (size_t k = 0; k < n; k++)
		row[k] = tab[k].get(pt);
	cvt_series_push(&tc->hist, row);
}

int cvt_text_chart_attach(struct cvt_text_chart *tc, struct cvt_sim *sim,
			  double t_end, struct cvt_error *err)
{
	double every = t_end / 20000 > 0.01 ? t_end / 20000 : 0.01;
	size_t rows = (size_t)(t_end / every) + 2;
	size_t ncol = tc->nch < 64 ? tc->nch : 64;
	if (cvt_series_init(&tc->hist, rows, ncol, err))
		return -1;
	const struct cvt_channel_info *tab = cvt_channel_table(NULL);
	int geometry = 0;
	for (int k = 0; k < tc->n; k++)
		geometry |= tab[tc->ch[k]].needs_geometry;
	return cvt_sim_add_sampler(sim, every, geometry, text_chart_sample, tc, err);
}

char *cvt_text_chart_render(const struct cvt_text_chart *tc, double t_end,
			    struct cvt_error *err)
{
	struct cvt_grid g;
	if (cvt_grid_init(&g, tc->width, tc->height * tc->n, err))
		return NULL;
	const struct cvt_channel_info *tab = cvt_channel_table(NULL);
	for (int k = 0; k < tc->n; k++) {
		const struct cvt_channel_info *ci = &tab[tc->ch[k]];
		struct cvt_chart c = {
			.title = ci->name,
			.unit = strcmp(ci->display_unit, "-") ? ci->display_unit : NULL,
			.src = &tc->hist,
			.nlines = 1,
			.t_end = t_end,
			.window = t_end > 0 ? t_end : 1,
			.scale = CVT_SCALE_AUTO,
		};
		c.lines[0] = (struct cvt_chart_line){ ci->name, (size_t)tc->ch[k], ci->display_scale };
		cvt_chart_render(&g, 0, k * tc->height, tc->width, tc->height, &c, NULL);
	}
	char *text = cvt_grid_to_text(&g);
	cvt_grid_free(&g);
	if (!text)
		cvt_error_set(err, "out of memory for the chart");
	return text;
}

void cvt_text_chart_free(struct cvt_text_chart *tc)
{
	cvt_series_free(&tc->hist);
}
