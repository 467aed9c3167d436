/*
 * cvtbench plot: one figure through gnuplot, one curve per input and
 * channel. An input is a scenario (run headless, sampled every DT) or a
 * CSV file (a sweep's or a spectrum's output, `run --csv`), whose columns
 * are found by their header names. Axis labels carry the channel's display
 * unit (channels.h), a summary key's or a parameter's unit.
 *
 * With -o FILE.png|.svg gnuplot's output goes to a temporary file renamed
 * into place when gnuplot succeeded and its output ends as a whole PNG or
 * SVG does; without -o a text plot (gnuplot's dumb terminal) goes to
 * stdout. Without gnuplot on PATH: exit 1, nothing runs. Exit 2 when -o
 * cannot be created, 1 when writing it fails; SIGINT/SIGTERM/SIGHUP remove
 * the temporary (cvt_outfile_catch_signals).
 */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cvtbench/analysis/summary.h"
#include "cvtbench/cli/cli.h"
#include "cvtbench/cli/log_options.h"
#include "cvtbench/cli/options.h"
#include "cvtbench/core/channels.h"
#include "cvtbench/core/strbuf.h"
#include "cvtbench/lang/names.h"
#include "cvtbench/process/case.h"
#include "cvtbench/process/csv_read.h"
#include "cvtbench/process/outfile.h"
#include "cvtbench/process/logscore.h"
#include "cvtbench/process/plot.h"

#define MAX_INPUTS 32
#define MAX_CHANNELS 8

/* One input's data: ncol named columns, n rows, row-major. */
struct table {
	char label[128];
	char **names;
	size_t ncol, n;
	double *v;
	struct cvt_case cs;       /* scenario inputs: the case */
	int is_case;
	struct cvt_samples smp;   /* scenario inputs: the storage behind v */
	struct cvt_csv_table csv; /* CSV inputs: the storage behind names and v */
};

static void table_free(struct table *t)
{
	if (t->is_case) {
		cvt_samples_free(&t->smp);
		cvt_case_free(&t->cs);
		free(t->names);
	} else {
		cvt_csv_table_free(&t->csv);
	}
	memset(t, 0, sizeof *t);
}

/* By its name, or a sweep --units column "NAME [UNIT]" by NAME. */
static long table_col(const struct table *t, const char *name)
{
	for (size_t k = 0; k < t->ncol; k++)
		if (!strcmp(t->names[k], name))
			return (long)k;
	size_t len = strlen(name);
	for (size_t k = 0; k < t->ncol; k++)
		if (!strncmp(t->names[k], name, len) && !strncmp(t->names[k] + len, " [", 2))
			return (long)k;
	return -1;
}

/* "INPUT has no column 'X' (did you mean 'Y'?)" or with the column list. */
static int no_column(const struct table *t, const char *path, const char *name)
{
	const char *names[64 + 1];
	size_t n = t->ncol < 64 ? t->ncol : 64;
	char list[512] = "";
	size_t used = 0;
	for (size_t k = 0; k < n; k++) {
		names[k] = t->names[k];
		int w = snprintf(list + used, sizeof list - used, "%s%s", k ? ", " : "", t->names[k]);
		if (w > 0 && (size_t)w < sizeof list - used)
			used += (size_t)w;
	}
	names[n] = NULL;
	char lead[CVT_ERROR_MAX / 2], hint[sizeof list + 16];
	snprintf(lead, sizeof lead, "'%s' has no column", path);
	snprintf(hint, sizeof hint, "it has: %s", list);
	struct cvt_error err;
	cvt_error_unknown_as(&err, lead, name, names, hint);
	return cvt_cli_fail(CVT_EXIT_USAGE, &err);
}

/* Unit and scale of a column by its name: channel, summary key, parameter. */
static const char *unit_of(const char *name, double *scale)
{
	*scale = 1;
	if (!strncmp(name, "log.", 4))
		name += 4;
	int ch = cvt_channel_find(name);
	if (ch >= 0) {
		const struct cvt_channel_info *info = &cvt_channel_table(NULL)[ch];
		*scale = info->display_scale;
		return info->display_unit;
	}
	const struct cvt_summary_key *key = cvt_summary_find(name);
	if (key)
		return key->unit;
	const struct cvt_param_info *pi = cvt_param_find(name);
	if (pi)
		return pi->kind == CVT_PARAM_REAL ? pi->unit : NULL;
	if (!strcmp(name, "freq_hz"))
		return "Hz";
	return NULL;
}

static void axis_label(char *buf, size_t size, const char *const *names, size_t n)
{
	double scale;
	const char *unit = unit_of(names[0], &scale);
	int same = 1;
	for (size_t k = 1; k < n; k++) {
		const char *u = unit_of(names[k], &scale);
		same &= (u == NULL && unit == NULL) || (u && unit && !strcmp(u, unit));
	}
	/* cut where the buffer ends */
	struct cvt_strbuf b;
	cvt_strbuf_init_fixed(&b, buf, size);
	for (size_t k = 0; k < n; k++) {
		const char *u = unit_of(names[k], &scale);
		cvt_strbuf_addf(&b, "%s%s", k ? ", " : "", names[k]);
		if (!same && u && strcmp(u, "-"))
			cvt_strbuf_addf(&b, " (%s)", u);
	}
	if (same && unit && strcmp(unit, "-"))
		cvt_strbuf_addf(&b, " (%s)", unit);
}

struct plot {
	struct cvt_sets sets;
	const char *channels[MAX_CHANNELS];
	size_t nch;
	const char *vs, *output;
	double every;
	struct cvt_plot pl;
	/* the columns a scenario run needs: --vs and the channels, once each */
	const char *need[MAX_CHANNELS + 1];
	int need_idx[MAX_CHANNELS + 1];
	size_t nneed;
	struct table tables[MAX_INPUTS];
	int ninputs, nt;
	char **inputs;
	struct cvt_plot_curve *curves;
	double **owned;           /* scaled copies, one per curve (or NULL) */
	char (*titles)[256];
	size_t ncurves;
	struct cvt_plot_curve *shown; /* the curves with a point to draw */
	size_t nshown;
	struct cvt_cli_log log;   /* --log: its channels as points */
	const char *log_only[MAX_CHANNELS]; /* --channel log.CH: the log's alone */
	size_t nlog_only;
	struct cvt_case log_case; /* the log's case when no input is a scenario */
	int has_log_case;
	struct cvt_plot_curve log_curves[2 * MAX_CHANNELS];
	double *log_xy[2 * MAX_CHANNELS];
	char log_titles[2 * MAX_CHANNELS][128];
	size_t nlog;
};

static int parse_pair(const char *opt, const char *text, char sep, double *a, double *b,
		      struct cvt_error *err)
{
	char buf[128];
	const char *mid = strchr(text, sep);
	if (!mid || (size_t)(mid - text) >= sizeof buf)
		goto bad;
	memcpy(buf, text, (size_t)(mid - text));
	buf[mid - text] = '\0';
	if (cvt_parse_number(buf, a) || cvt_parse_number(mid + 1, b) || !(*a < *b))
		goto bad;
	return 0;
bad:
	return cvt_error_set(err, "%s '%s' must be LO%cHI with LO < HI", opt, text, sep);
}

static int set_xrange(void *ctx, const char *text, struct cvt_error *err)
{
	struct cvt_plot *pl = ctx;
	pl->has_xrange = 1;
	return parse_pair("--xrange", text, ':', &pl->xmin, &pl->xmax, err);
}

static int set_yrange(void *ctx, const char *text, struct cvt_error *err)
{
	struct cvt_plot *pl = ctx;
	pl->has_yrange = 1;
	return parse_pair("--yrange", text, ':', &pl->ymin, &pl->ymax, err);
}

static int set_size(void *ctx, const char *text, struct cvt_error *err)
{
	struct cvt_plot *pl = ctx;
	char *end;
	long lw = strtol(text, &end, 10), lh = 0;
	if (*end == 'x')
		lh = strtol(end + 1, &end, 10);
	if (*end || lw < 10 || lw > 10000 || lh < 5 || lh > 10000)
		return cvt_error_set(err, "--size '%s' must be WxH (10 <= W <= 10000, 5 <= H <= 10000)", text);
	pl->width = (int)lw;
	pl->height = (int)lh;
	return 0;
}

static int add_channels(void *ctx, const char *text, struct cvt_error *err)
{
	struct plot *x = ctx;
	const char *item = text;
	for (;;) {
		const char *end = strchr(item, ',');
		size_t len = end ? (size_t)(end - item) : strlen(item);
		if (len) {
			int measured = len > 4 && !strncmp(item, "log.", 4);
			if (measured ? x->nlog_only == MAX_CHANNELS : x->nch == MAX_CHANNELS)
				return cvt_error_set(err, "--channel: more than %d channels", MAX_CHANNELS);
			/* the names live as long as argv; a copy ends each one */
			char *name = malloc(len + 1);
			if (!name)
				return cvt_error_set(err, "out of memory");
			memcpy(name, item, len);
			name[len] = '\0';
			if (measured)
				x->log_only[x->nlog_only++] = name;
			else
				x->channels[x->nch++] = name;
		}
		if (!end)
			return 0;
		item = end + 1;
	}
}

static int is_csv(const char *path)
{
	size_t n = strlen(path);
	return n > 4 && !strcmp(path + n - 4, ".csv");
}

static int unknown_channel(const char *name, const char *input)
{
	struct cvt_error err;
	cvt_error_unknown(&err, input, "channel", name, cvt_channel_names(), NULL);
	return cvt_cli_fail(CVT_EXIT_USAGE, &err);
}

static int check_options(struct plot *x)
{
	struct cvt_error err;
	if (x->nch == 0 && x->nlog_only == 0)
		return cvt_cli_failf(CVT_EXIT_USAGE, "plot: say what to draw with --channel CH (see 'cvtbench plot --help')");
	if (x->nlog_only && !x->log.path)
		return cvt_cli_failf(CVT_EXIT_USAGE, "plot: --channel %s: a measured channel needs --log FILE", x->log_only[0]);
	if (x->output && cvt_plot_format_for(x->output, &x->pl.format, &err))
		return cvt_cli_fail(CVT_EXIT_USAGE, &err);
	if (x->ninputs > MAX_INPUTS)
		return cvt_cli_failf(CVT_EXIT_USAGE, "plot: more than %d inputs", MAX_INPUTS);
	if (strcmp(x->vs, "t"))
		x->need[x->nneed++] = x->vs;
	for (size_t k = 0; k < x->nch; k++) {
		int dup = !strcmp(x->channels[k], "t");
		for (size_t j = 0; j < x->nneed; j++)
			dup |= !strcmp(x->need[j], x->channels[k]);
		if (!dup)
			x->need[x->nneed++] = x->channels[k];
	}
	if (strcmp(x->vs, "t") && cvt_channel_find(x->vs) < 0 && x->ninputs == 0)
		return unknown_channel(x->vs, "--vs");
	return CVT_EXIT_OK;
}

/* Reads the CSV inputs and prepares the scenario inputs' cases; every
 * input is checked before anything runs. */
static int prepare_inputs(struct plot *x)
{
	for (int i = 0; i < x->nt; i++) {
		const char *path = x->ninputs ? x->inputs[i] : NULL;
		struct table *t = &x->tables[i];
		if (path && is_csv(path)) {
			struct cvt_error err;
			int rc = cvt_csv_read(&t->csv, path, &err);
			if (rc)
				return cvt_cli_fail(rc == CVT_CSV_READ_BAD ? CVT_EXIT_USAGE : CVT_EXIT_RUNTIME, &err);
			t->names = t->csv.names;
			t->ncol = t->csv.ncol;
			t->n = t->csv.n;
			t->v = t->csv.v;
			const char *base = strrchr(path, '/');
			base = base ? base + 1 : path;
			snprintf(t->label, sizeof t->label, "%.*s", (int)(strlen(base) - 4), base);
			continue;
		}
		for (size_t k = 0; k < x->nneed; k++) {
			x->need_idx[k] = cvt_channel_find(x->need[k]);
			if (x->need_idx[k] < 0)
				return unknown_channel(x->need[k], path ? path : "plot");
		}
		t->is_case = 1;
		int status = cvt_cli_prepare(&t->cs, path, NULL, &x->sets, 0);
		if (status)
			return status;
		snprintf(t->label, sizeof t->label, "%s", t->cs.label);
	}
	return CVT_EXIT_OK;
}

/* Runs the scenario inputs, sampling the needed channels. */
static int run_inputs(struct plot *x)
{
	for (int i = 0; i < x->nt; i++) {
		struct table *t = &x->tables[i];
		if (!t->is_case)
			continue;
		struct cvt_error err;
		int rc = cvt_case_collect(&t->cs, x->sets.v, x->sets.n, x->every, CVT_COLLECT_END, x->need_idx, x->nneed,
					  &t->smp, &err);
		if (rc)
			return cvt_cli_fail(cvt_cli_case_status(rc), &err);
		/* columns: t, then the names */
		t->ncol = x->nneed + 1;
		t->names = malloc(t->ncol * sizeof *t->names);
		if (!t->names)
			return cvt_cli_failf(CVT_EXIT_RUNTIME, "out of memory");
		t->names[0] = "t";
		for (size_t k = 0; k < x->nneed; k++)
			t->names[k + 1] = (char *)x->need[k];
		t->n = t->smp.n;
		t->v = t->smp.v;
	}
	return CVT_EXIT_OK;
}

/* One curve per input and channel, in display units. */
static int make_curves(struct plot *x)
{
	size_t ncurves = (size_t)x->nt * x->nch;
	x->curves = calloc(ncurves, sizeof *x->curves);
	x->owned = calloc(ncurves, sizeof *x->owned);
	x->titles = calloc(ncurves, sizeof *x->titles);
	if (!x->curves || !x->owned || !x->titles)
		return cvt_cli_failf(CVT_EXIT_RUNTIME, "out of memory");
	for (int i = 0; i < x->nt; i++) {
		struct table *t = &x->tables[i];
		const char *name = x->ninputs ? x->inputs[i] : t->label;
		long xc = table_col(t, x->vs);
		if (xc < 0)
			return no_column(t, name, x->vs);
		double xs;
		unit_of(x->vs, &xs);
		for (size_t k = 0; k < x->nch; k++) {
			long yc = table_col(t, x->channels[k]);
			if (yc < 0)
				return no_column(t, name, x->channels[k]);
			double ys;
			unit_of(x->channels[k], &ys);
			size_t kc = x->ncurves++;
			struct cvt_plot_curve *cv = &x->curves[kc];
			if (ys != 1 || xs != 1) {
				/* display units (mm, kW): a scaled copy of the two columns */
				double *sc = malloc((2 * t->n + 1) * sizeof *sc);
				if (!sc)
					return cvt_cli_failf(CVT_EXIT_RUNTIME, "out of memory");
				x->owned[kc] = sc;
				for (size_t r = 0; r < t->n; r++) {
					sc[2 * r] = t->v[r * t->ncol + (size_t)xc] * xs;
					sc[2 * r + 1] = t->v[r * t->ncol + (size_t)yc] * ys;
				}
				cv->x = sc;
				cv->y = sc + 1;
				cv->stride = 2;
			} else {
				cv->x = t->v + xc;
				cv->y = t->v + yc;
				cv->stride = t->ncol;
			}
			cv->n = t->n;
			if (x->nt > 1 && x->nch > 1)
				snprintf(x->titles[kc], sizeof x->titles[kc], "%.127s %.100s", t->label, x->channels[k]);
			else if (x->nt > 1 || x->nch == 1)
				snprintf(x->titles[kc], sizeof x->titles[kc], "%.127s", t->label);
			else
				snprintf(x->titles[kc], sizeof x->titles[kc], "%.200s", x->channels[k]);
			cv->title = x->titles[kc];
		}
	}
	return CVT_EXIT_OK;
}

static size_t finite_points(const struct cvt_plot_curve *cv)
{
	size_t n = 0;
	for (size_t r = 0; r < cv->n; r++)
		n += isfinite(cv->x[r * cv->stride]) && isfinite(cv->y[r * cv->stride]);
	return n;
}

/*
 * gnuplot fails on a figure without a point ("x range is invalid") and
 * warns about each empty curve: a curve without a finite point is left out
 * with a word naming its input, and a figure left without any is refused.
 */
static int keep_drawable(struct plot *x)
{
	x->shown = calloc(x->ncurves ? x->ncurves : 1, sizeof *x->shown);
	if (!x->shown)
		return cvt_cli_failf(CVT_EXIT_RUNTIME, "out of memory");
	for (size_t kc = 0; kc < x->ncurves; kc++)
		if (finite_points(&x->curves[kc]))
			x->shown[x->nshown++] = x->curves[kc];
	size_t kc = 0;
	for (int i = 0; i < x->nt; i++) {
		const struct table *t = &x->tables[i];
		const char *name = x->ninputs ? x->inputs[i] : t->label;
		for (size_t k = 0; k < x->nch; k++, kc++) {
			if (finite_points(&x->curves[kc]))
				continue;
			char why[CVT_ERROR_MAX / 2];
			if (t->n == 0)
				snprintf(why, sizeof why, "'%s' has no rows", name);
			else
				snprintf(why, sizeof why, "'%s' has no finite value of %s against %s", name,
					 x->channels[k], x->vs);
			if (x->nshown == 0)
				return cvt_cli_failf(CVT_EXIT_USAGE, "plot: nothing to draw: %s", why);
			fprintf(stderr, "cvtbench: plot: %s: its curve is left out\n", why);
		}
	}
	return CVT_EXIT_OK;
}

/* Reads --log for the first scenario input (its wheel radius, its launch),
 * else for the default case. */
static int load_log(struct plot *x)
{
	if (!x->log.path)
		return cvt_cli_log_load(&x->log, NULL, &x->sets);
	const struct cvt_case *c = NULL;
	for (int i = 0; i < x->nt && !c; i++)
		if (x->tables[i].is_case)
			c = &x->tables[i].cs;
	if (!c) {
		x->has_log_case = 1;
		int status = cvt_cli_prepare(&x->log_case, NULL, NULL, &x->sets, 0);
		if (status)
			return status;
		c = &x->log_case;
	}
	int status = cvt_cli_log_load(&x->log, c, &x->sets);
	if (status)
		return status;
	for (size_t k = 0; k < x->nlog_only; k++)
		if (!cvt_cli_log_channel(&x->log, "plot", "--channel", x->log_only[k]))
			return CVT_EXIT_USAGE;
	return CVT_EXIT_OK;
}

/* The log's points of channel y against --vs (t: the model's time of each
 * row; a channel: the log's, linear between its samples where the row has
 * none), in display units. */
static int log_curve(struct plot *x, const struct cvt_log_channel *y)
{
	const struct cvt_log *log = &x->log.log;
	const struct cvt_log_channel *xc = strcmp(x->vs, "t") ? cvt_log_find(log, x->vs) : NULL;
	if (strcmp(x->vs, "t") && !xc)
		return CVT_EXIT_OK; /* the log has no such x: nothing of it to draw */
	if (x->nlog == 2 * MAX_CHANNELS)
		return CVT_EXIT_OK;
	double *xy = malloc((2 * log->n + 1) * sizeof *xy);
	if (!xy)
		return cvt_cli_failf(CVT_EXIT_RUNTIME, "out of memory");
	const struct cvt_channel_info *t = cvt_channel_table(NULL);
	double ys = t[y->channel].display_scale, xs = xc ? t[xc->channel].display_scale : 1;
	double near = xc ? cvt_log_near(log, xc) : 0;
	for (size_t r = 0; r < log->n; r++) {
		double tm = log->t[r] - log->offset;
		double xv = !xc ? tm : !isnan(xc->v[r]) ? xc->v[r] : cvt_log_value_at(log, xc, tm, near);
		xy[2 * r] = xv * xs;
		xy[2 * r + 1] = y->v[r] * ys;
	}
	size_t k = x->nlog++;
	x->log_xy[k] = xy;
	snprintf(x->log_titles[k], sizeof x->log_titles[k], "log.%s", y->name);
	x->log_curves[k] = (struct cvt_plot_curve){ .title = x->log_titles[k], .x = xy, .y = xy + 1,
						    .n = log->n, .stride = 2, .points = 1 };
	return CVT_EXIT_OK;
}

/* The measured points: of each drawn channel the log has, and the log.CH
 * channels; appended to the curves shown. */
static int add_log_curves(struct plot *x)
{
	if (!x->log.loaded)
		return CVT_EXIT_OK;
	const struct cvt_log *log = &x->log.log;
	for (size_t k = 0; k < x->nch + x->nlog_only; k++) {
		const char *name = k < x->nch ? x->channels[k] : x->log_only[k - x->nch];
		const struct cvt_log_channel *y = cvt_log_find(log, name);
		int status = y ? log_curve(x, y) : CVT_EXIT_OK;
		if (status)
			return status;
	}
	struct cvt_plot_curve *more = realloc(x->shown, (x->nshown + x->nlog + 1) * sizeof *more);
	if (!more)
		return cvt_cli_failf(CVT_EXIT_RUNTIME, "out of memory");
	x->shown = more;
	for (size_t k = 0; k < x->nlog; k++)
		if (finite_points(&x->log_curves[k]))
			x->shown[x->nshown++] = x->log_curves[k];
	if (!x->nshown)
		return cvt_cli_failf(CVT_EXIT_USAGE, "plot: nothing to draw: '%s' has no finite value of the "
				     "channels against %s", log->path, x->vs);
	return CVT_EXIT_OK;
}

static int draw(struct plot *x)
{
	struct cvt_error err;
	char xlabel[256], ylabel[512];
	x->pl.curves = x->shown;
	x->pl.ncurves = x->nshown;
	axis_label(xlabel, sizeof xlabel, &x->vs, 1);
	/* the y axis names the log's channels too (log.CH: CH's unit) */
	const char *ynames[2 * MAX_CHANNELS];
	size_t ny = 0;
	for (size_t k = 0; k < x->nch; k++)
		ynames[ny++] = x->channels[k];
	for (size_t k = 0; k < x->nlog_only; k++)
		ynames[ny++] = x->log_only[k];
	axis_label(ylabel, sizeof ylabel, ynames, ny);
	x->pl.xlabel = xlabel;
	x->pl.ylabel = ylabel;
	size_t len;
	char *script = cvt_plot_script(&x->pl, &len, &err);
	if (!script)
		return cvt_cli_fail(CVT_EXIT_RUNTIME, &err);
	int status = CVT_EXIT_OK, not_created;
	if (getenv("CVTBENCH_PLOT_SCRIPT")) {
		/* for tests and debugging: the script instead of the figure */
		fwrite(script, 1, len, stdout);
	} else if (x->output) {
		cvt_outfile_catch_signals("plot", x->output);
		if (cvt_plot_write(script, len, x->pl.format, x->output, &not_created, &err))
			status = cvt_cli_fail(not_created ? CVT_EXIT_USAGE : CVT_EXIT_RUNTIME, &err);
	} else if (cvt_plot_run(script, len, 1, &err)) {
		status = cvt_cli_fail(CVT_EXIT_RUNTIME, &err);
	}
	free(script);
	return status;
}

static void plot_free(struct plot *x)
{
	if (x->owned)
		for (size_t k = 0; k < x->ncurves; k++)
			free(x->owned[k]);
	free(x->owned);
	free(x->curves);
	free(x->shown);
	free(x->titles);
	for (int i = 0; i < x->nt; i++)
		table_free(&x->tables[i]);
	for (size_t k = 0; k < x->nch; k++)
		free((char *)x->channels[k]);
	for (size_t k = 0; k < x->nlog_only; k++)
		free((char *)x->log_only[k]);
	for (size_t k = 0; k < x->nlog; k++)
		free(x->log_xy[k]);
	cvt_cli_log_free(&x->log);
	if (x->has_log_case)
		cvt_case_free(&x->log_case);
}

static const struct cvt_command_spec spec = {
	.name = "plot",
	.synopsis = "[INPUT...] --channel CH[,CH...]... [--vs CH] [-o FILE.png|.svg]\n"
		    "[--title TEXT] [--xrange LO:HI] [--yrange LO:HI] [--size WxH]\n"
		    "[--set NAME=VALUE]... [--every DT]\n"
		    "[--log FILE [--map CH=COLUMN[:UNIT],...] [--log-offset T|--align launch]]",
	.about = "Draws one figure with gnuplot: one curve per INPUT and channel against --vs\n"
		 "(default t). An INPUT is a scenario (run headless; none: the default case) or\n"
		 "a FILE.csv (columns by header name: sweep, spectrum or run --csv output).\n"
		 "Without -o, a text plot goes to standard output. With --log, the log's\n"
		 "channels are drawn as points beside the lines (--channel log.CH: the log's alone).",
	.operand = "input",
	.max_operands = -1,
};

int cvt_cli_plot(int argc, char **argv)
{
	static struct plot x;
	memset(&x, 0, sizeof x);
	x.vs = "t";
	x.every = 0.01;
	x.pl.format = CVT_PLOT_DUMB;
	const struct cvt_opt opts[] = {
		{ "channel", 0, CVT_OPT_CALL, "CH[,CH...]", "channels or CSV columns to draw; repeatable", &x, add_channels },
		{ "vs", 0, CVT_OPT_STRING, "CH", "the x axis (default t)", &x.vs, NULL },
		{ "output", 'o', CVT_OPT_STRING, "FILE", "a .png or .svg figure (default: text on stdout)", &x.output, NULL },
		{ "title", 0, CVT_OPT_STRING, "TEXT", "the figure's title", &x.pl.title, NULL },
		{ "xrange", 0, CVT_OPT_CALL, "LO:HI", "x axis range", &x.pl, set_xrange },
		{ "yrange", 0, CVT_OPT_CALL, "LO:HI", "y axis range", &x.pl, set_yrange },
		{ "size", 0, CVT_OPT_CALL, "WxH", "pixels (default 900x560), characters without -o (100x30)", &x.pl, set_size },
		{ "set", 0, CVT_OPT_SET, "NAME=VALUE", "a parameter of every scenario input; repeatable", &x.sets, NULL },
		{ "every", 0, CVT_OPT_EVERY, "DT", "sample interval of scenario runs in s (default 0.01)", &x.every, NULL },
		CVT_CLI_LOG_OPTIONS(x.log),
		CVT_OPT_END,
	};
	struct cvt_operands args;
	int status = cvt_options_parse(&spec, opts, argc, argv, &args);
	if (status != CVT_OPTIONS_GO) {
		plot_free(&x);
		return status;
	}
	x.inputs = args.v;
	x.ninputs = args.n;
	x.nt = args.n > MAX_INPUTS ? 0 : args.n ? args.n : 1;
	char exe[4096];
	status = check_options(&x);
	if (!status)
		status = prepare_inputs(&x);
	if (!status)
		status = load_log(&x);
	if (!status && cvt_plot_find_gnuplot(exe, sizeof exe))
		status = cvt_cli_failf(CVT_EXIT_RUNTIME, "plot: gnuplot not found on PATH (install gnuplot, "
				       "e.g. 'apt-get install gnuplot-nox')");
	if (!status)
		status = run_inputs(&x);
	if (!status)
		status = make_curves(&x);
	if (!status)
		status = keep_drawable(&x);
	if (!status)
		status = add_log_curves(&x);
	if (!status)
		status = draw(&x);
	plot_free(&x);
	return status;
}
