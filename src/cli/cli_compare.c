/*
 * cvtbench compare: setups side by side. Each scenario operand is a run,
 * and each --with a run of the first one with more overrides (relative
 * values allowed: override.h); --set applies to every run. One table, a
 * row per summary key with its unit, a column per run and, for every run
 * after the first, its difference to the first (absolute and %). Each run
 * is the one `run` makes with the same overrides (the same sim, the same
 * player), so the numbers are the separate runs' summaries exactly; one
 * run per setup whatever is asked (the overlay's samples and the log's
 * scores come from the same run).
 *
 * Every case is prepared, and every output checked, before anything runs:
 * bad input is exit 2 with nothing written.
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
#include "cvtbench/cli/summary_keys.h"
#include "cvtbench/core/channels.h"
#include "cvtbench/core/grow.h"
#include "cvtbench/lang/names.h"
#include "cvtbench/process/case.h"
#include "cvtbench/process/logscore.h"
#include "cvtbench/process/outfile.h"
#include "cvtbench/process/plot.h"

#define MAX_RUNS 16
#define MAX_WITH_SETS 32

struct with_list {
	const char *v[MAX_RUNS];
	size_t n;
};

struct one_run {
	char label[160];
	const char *path;
	const char *sets[CVT_MAX_SETS + MAX_WITH_SETS];
	size_t nsets;
	char *with_copy;            /* the --with text split at its commas */
	struct cvt_case cs;
	struct cvt_summary s;
	double *xy;                 /* overlay samples: (x, y) pairs */
	size_t n, cap;
	int oom;
	int xch, ych;
	double last_t;              /* of the last overlay sample */
	struct cvt_log_score score; /* --log */
};

/* A row of the table: a summary key's or a log key's values. */
struct row {
	char name[64];
	const char *unit;
	int is_count;
	double v[MAX_RUNS];
};

struct compare {
	struct cvt_sets sets;
	struct with_list with;
	struct cvt_key_list keys;
	const char *csv_path, *output, *channel, *vs;
	struct one_run runs[MAX_RUNS];
	size_t nruns;
	struct cvt_cli_log log;
	struct row rows[CVT_POOL_MAX_METRICS + 2 * CVT_LOG_MAX_CHANNELS + 4];
	size_t nrows;
};

static int add_with(void *ctx, const char *value, struct cvt_error *err)
{
	struct with_list *w = ctx;
	if (w->n == MAX_RUNS - 1)
		return cvt_error_set(err, "compare: more than %d --with options", MAX_RUNS - 1);
	if (!*value)
		return cvt_error_set(err, "--with: expected NAME=VALUE[,NAME=VALUE...]");
	w->v[w->n++] = value;
	return 0;
}

static void sample(void *ctx, const struct cvt_point *pt)
{
	struct one_run *r = ctx;
	if (r->oom)
		return;
	/* cap counts (x, y) pairs, the block twice as many doubles */
	size_t doubles = 2 * r->cap;
	if (CVT_GROW(&r->xy, &doubles, 2 * (r->n + 1))) {
		r->oom = 1;
		return;
	}
	r->cap = doubles / 2;
	const struct cvt_channel_info *t = cvt_channel_table(NULL);
	r->last_t = pt->t;
	r->xy[2 * r->n] = cvt_channel_value(&t[r->xch], pt) * t[r->xch].display_scale;
	r->xy[2 * r->n + 1] = cvt_channel_value(&t[r->ych], pt) * t[r->ych].display_scale;
	r->n++;
}

/* A model channel; log.CH names the log's CH, drawn as points beside the
 * runs' CH (the log is checked for it once read: log_channels). */
static int channel_arg(const char *name, int *out)
{
	if (!strncmp(name, "log.", 4) && name[4])
		name += 4;
	*out = cvt_channel_find(name);
	if (*out >= 0)
		return 0;
	struct cvt_error err;
	cvt_error_unknown(&err, "compare", "channel", name, cvt_channel_names(),
			  "see 'cvtbench params --channels'");
	return cvt_cli_fail(CVT_EXIT_USAGE, &err);
}

/* The runs: the operands, then one of the first per --with. */
static int plan(struct compare *x, const struct cvt_operands *args)
{
	size_t nops = args->n ? (size_t)args->n : 1;
	if (nops + x->with.n > MAX_RUNS)
		return cvt_cli_failf(CVT_EXIT_USAGE, "compare: more than %d runs", MAX_RUNS);
	if (nops + x->with.n < 2)
		return cvt_cli_failf(CVT_EXIT_USAGE, "compare: two runs at least (two scenarios, or --with)");
	for (size_t k = 0; k < nops + x->with.n; k++) {
		struct one_run *r = &x->runs[x->nruns++];
		cvt_summary_init(&r->s);
		r->path = k < nops ? (args->n ? args->v[k] : NULL) : x->runs[0].path;
		memcpy(r->sets, x->sets.v, x->sets.n * sizeof *x->sets.v);
		r->nsets = x->sets.n;
		if (k >= nops) {
			const char *w = x->with.v[k - nops];
			snprintf(r->label, sizeof r->label, "%s", w);
			r->with_copy = strdup(w);
			if (!r->with_copy)
				return cvt_cli_failf(CVT_EXIT_RUNTIME, "compare: out of memory");
			for (char *item = r->with_copy; item;) {
				char *comma = strchr(item, ',');
				if (comma)
					*comma = '\0';
				if (r->nsets == CVT_MAX_SETS + MAX_WITH_SETS)
					return cvt_cli_failf(CVT_EXIT_USAGE, "--with '%s': too many values", w);
				r->sets[r->nsets++] = item;
				item = comma ? comma + 1 : NULL;
			}
		}
	}
	/* prepared all before any runs: every bad input's message first */
	int status = CVT_EXIT_OK;
	for (size_t k = 0; k < x->nruns; k++) {
		struct one_run *r = &x->runs[k];
		struct cvt_sets s = { .n = 0 };
		memcpy(s.v, r->sets, r->nsets * sizeof *r->sets);
		s.n = r->nsets;
		if (cvt_cli_prepare(&r->cs, r->path, NULL, &s, 0))
			status = CVT_EXIT_USAGE;
		else if (k < x->nruns - x->with.n || !x->with.n)
			snprintf(r->label, sizeof r->label, "%s", r->cs.label);
	}
	return status;
}

/* One setup, as `run` runs it (cvt_case_make_sim, the player to t_end):
 * the summary, the overlay's samples and the log's scores from one run. */
static int run_one(struct compare *x, struct one_run *r, struct cvt_error *err)
{
	struct cvt_sim *sim;
	if (cvt_case_make_sim(&r->cs, &sim, err))
		return CVT_EXIT_USAGE;
	int status = CVT_EXIT_RUNTIME;
	const struct cvt_channel_info *t = cvt_channel_table(NULL);
	cvt_summary_select(&r->s, x->keys.v, x->keys.n);
	r->last_t = -1;
	unsigned flags = x->output && (t[r->xch].needs_geometry || t[r->ych].needs_geometry) ? CVT_SAMPLE_GEOMETRY : 0;
	struct cvt_player pl;
	if ((x->output && cvt_sim_add_sampler(sim, 0.01, flags, sample, r, err)) ||
	    (x->log.loaded && cvt_log_score_attach(&r->score, &x->log.log, sim, r->cs.start.t_end, err)) ||
	    cvt_summary_attach(&r->s, sim, err) ||
	    cvt_player_start(&pl, &r->cs.sc, sim, NULL, NULL, err) || cvt_player_run(&pl, err))
		goto out;
	if (x->output && r->last_t < cvt_sim_time(sim)) {
		struct cvt_point end;
		cvt_sim_point(sim, &end);
		sample(r, &end);
	}
	cvt_summary_finish(&r->s, sim);
	if (x->log.loaded)
		cvt_log_score_finish(&r->score);
	status = CVT_EXIT_OK;
out:
	cvt_sim_free(sim);
	return status;
}

/* --channel/--vs log.CH: the log must have CH. */
static int log_channels(struct compare *x)
{
	const char *given[2][2] = { { "--channel", x->channel }, { "--vs", x->vs } };
	for (int k = 0; k < 2; k++)
		if (given[k][1] && !strncmp(given[k][1], "log.", 4) &&
		    !cvt_cli_log_channel(&x->log, "compare", given[k][0], given[k][1]))
			return CVT_EXIT_USAGE;
	return CVT_EXIT_OK;
}

static int run_all(struct compare *x)
{
	int xch = -1, ych = -1;
	if (x->output) {
		if (channel_arg(x->vs ? x->vs : "v_kmh", &xch) || channel_arg(x->channel ? x->channel : "n_p_rpm", &ych))
			return CVT_EXIT_USAGE;
	}
	for (size_t k = 0; k < x->nruns; k++) {
		struct one_run *r = &x->runs[k];
		struct cvt_error err;
		if (x->output && (cvt_channel_check(xch, &r->cs.start, &err) || cvt_channel_check(ych, &r->cs.start, &err)))
			return cvt_cli_failf(CVT_EXIT_USAGE, "compare: %s: %s", r->label, err.msg);
	}
	for (size_t k = 0; k < x->nruns; k++) {
		struct one_run *r = &x->runs[k];
		struct cvt_error err;
		r->xch = xch;
		r->ych = ych;
		int status = run_one(x, r, &err);
		if (status)
			return cvt_cli_failf(status, "compare: %s: %s", r->label, err.msg);
		if (r->oom)
			return cvt_cli_failf(CVT_EXIT_RUNTIME, "compare: out of memory");
	}
	return CVT_EXIT_OK;
}

/* The keys shown: those a run shows (a mechanical CVT's key only where
 * one of the runs has the part, as `run --summary` lists them). */
static size_t shown_keys(const struct compare *x, const struct cvt_summary_key **out)
{
	size_t n = 0;
	for (size_t j = 0; j < x->keys.n; j++) {
		int show = 0;
		for (size_t k = 0; k < x->nruns && !show; k++) {
			const struct cvt_summary_key *one[CVT_POOL_MAX_METRICS];
			size_t m = cvt_key_list_shown(&x->keys, &x->runs[k].s, one);
			for (size_t i = 0; i < m; i++)
				show |= one[i] == x->keys.v[j];
		}
		if (show)
			out[n++] = x->keys.v[j];
	}
	return n;
}

/* The table's rows: the keys shown, then with --log the log's keys. */
static void make_rows(struct compare *x)
{
	const struct cvt_summary_key *keys[CVT_POOL_MAX_METRICS];
	size_t n = shown_keys(x, keys);
	for (size_t j = 0; j < n; j++) {
		struct row *w = &x->rows[x->nrows++];
		snprintf(w->name, sizeof w->name, "%s", keys[j]->name);
		w->unit = keys[j]->unit;
		w->is_count = keys[j]->is_count;
		for (size_t k = 0; k < x->nruns; k++)
			w->v[k] = keys[j]->get(&x->runs[k].s);
	}
	if (!x->log.loaded)
		return;
	const struct cvt_log *log = &x->log.log;
	const struct cvt_channel_info *t = cvt_channel_table(NULL);
	static const char *const shift[] = { "log_shift_rms_rpm", "rpm", "log_shift_bias_rpm", "rpm",
					     "log_shift_from_kmh", "km/h", "log_shift_to_kmh", "km/h" };
	for (size_t c = 0; c < 2 * log->nch + 4; c++) {
		struct row *w = &x->rows[x->nrows++];
		if (c < 2 * log->nch) {
			char ch[sizeof log->ch[0].name];
			memcpy(ch, log->ch[c / 2].name, sizeof ch);
			snprintf(w->name, sizeof w->name, "log_%s_%s", c % 2 ? "max" : "rms", ch);
			w->unit = t[log->ch[c / 2].channel].unit;
		} else {
			snprintf(w->name, sizeof w->name, "%s", shift[2 * (c - 2 * log->nch)]);
			w->unit = shift[2 * (c - 2 * log->nch) + 1];
		}
		w->is_count = 0;
		for (size_t k = 0; k < x->nruns; k++)
			cvt_log_score_get(&x->runs[k].score, w->name, &w->v[k]);
	}
}

static void format_value(const struct row *w, double v, char *buf, size_t size)
{
	if (w->is_count)
		snprintf(buf, size, "%ld", (long)v);
	else
		snprintf(buf, size, "%.10g", v);
}

static void diff_text(const struct row *key, double a, double b, char *abs, size_t asz,
		      char *pct, size_t psz)
{
	double d = b - a;
	if (key->is_count)
		snprintf(abs, asz, "%+ld", (long)b - (long)a);
	else
		snprintf(abs, asz, "%+.6g", d);
	if (isfinite(d) && a != 0)
		snprintf(pct, psz, "%+.3g%%", 100 * d / fabs(a));
	else if (d == 0)
		snprintf(pct, psz, "0%%");
	else
		snprintf(pct, psz, "nan");
}

static void write_csv(const struct compare *x, FILE *fp)
{
	fputs("key,unit", fp);
	for (size_t k = 0; k < x->nruns; k++) {
		/* a label with a comma or quote is quoted, RFC 4180 */
		const char *l = x->runs[k].label;
		int q = strpbrk(l, ",\"\n") != NULL;
		fputc(',', fp);
		for (int pass = 0; pass < (k ? 3 : 1); pass++) {
			if (pass)
				fputc(',', fp);
			if (q)
				fputc('"', fp);
			for (const char *c = l; *c; c++) {
				if (*c == '"')
					fputc('"', fp);
				fputc(*c, fp);
			}
			fputs(pass == 1 ? " diff" : pass == 2 ? " %" : "", fp);
			if (q)
				fputc('"', fp);
		}
	}
	fputc('\n', fp);
	for (size_t j = 0; j < x->nrows; j++) {
		const struct row *w = &x->rows[j];
		fprintf(fp, "%s,%s", w->name, w->unit);
		double a = w->v[0];
		for (size_t k = 0; k < x->nruns; k++) {
			char v[64], abs[64], pct[64];
			double b = w->v[k];
			format_value(w, b, v, sizeof v);
			fprintf(fp, ",%s", v);
			if (k) {
				diff_text(w, a, b, abs, sizeof abs, pct, sizeof pct);
				pct[strlen(pct) - (pct[strlen(pct) - 1] == '%')] = '\0';
				fprintf(fp, ",%s,%s", abs, pct);
			}
		}
		fputc('\n', fp);
	}
}

static void write_table(const struct compare *x, FILE *fp)
{
	int w = 12;
	for (size_t k = 0; k < x->nruns; k++)
		if ((int)strlen(x->runs[k].label) > w)
			w = (int)strlen(x->runs[k].label) > 40 ? 40 : (int)strlen(x->runs[k].label);
	fprintf(fp, "%-18s %-5s", "key", "unit");
	for (size_t k = 0; k < x->nruns; k++) {
		fprintf(fp, "  %*.*s", w, w, x->runs[k].label);
		if (k)
			fprintf(fp, "  %12s  %8s", "diff", "%");
	}
	fputc('\n', fp);
	for (size_t j = 0; j < x->nrows; j++) {
		const struct row *rw = &x->rows[j];
		fprintf(fp, "%-18s %-5s", rw->name, rw->unit);
		double a = rw->v[0];
		for (size_t k = 0; k < x->nruns; k++) {
			char v[64], abs[64], pct[64];
			double b = rw->v[k];
			format_value(rw, b, v, sizeof v);
			fprintf(fp, "  %*s", w, v);
			if (k) {
				diff_text(rw, a, b, abs, sizeof abs, pct, sizeof pct);
				fprintf(fp, "  %12s  %8s", abs, pct);
			}
		}
		fputc('\n', fp);
	}
}

static int overlay(struct compare *x)
{
	struct cvt_error err;
	struct cvt_plot pl = { 0 };
	if (cvt_plot_format_for(x->output, &pl.format, &err))
		return cvt_cli_fail(CVT_EXIT_USAGE, &err);
	struct cvt_plot_curve curves[MAX_RUNS + 1];
	for (size_t k = 0; k < x->nruns; k++) {
		struct one_run *r = &x->runs[k];
		curves[k] = (struct cvt_plot_curve){ .title = r->label, .x = r->xy, .y = r->xy + 1, .n = r->n, .stride = 2 };
	}
	const struct cvt_channel_info *t = cvt_channel_table(NULL);
	/* with --log the measured points beside the runs' lines */
	double *lxy = NULL;
	size_t ncurves = x->nruns;
	const struct cvt_log *log = &x->log.log;
	const struct cvt_log_channel *ly = x->log.loaded ? cvt_log_find(log, t[x->runs[0].ych].name) : NULL;
	const struct cvt_log_channel *lx = ly && strcmp(t[x->runs[0].xch].name, "t")
					   ? cvt_log_find(log, t[x->runs[0].xch].name) : NULL;
	if (ly && (lx || !strcmp(t[x->runs[0].xch].name, "t"))) {
		lxy = malloc((2 * log->n + 1) * sizeof *lxy);
		if (!lxy)
			return cvt_cli_failf(CVT_EXIT_RUNTIME, "compare: out of memory");
		double near = lx ? cvt_log_near(log, lx) : 0;
		for (size_t r = 0; r < log->n; r++) {
			double tm = log->t[r] - log->offset;
			double xv = !lx ? tm : !isnan(lx->v[r]) ? lx->v[r] : cvt_log_value_at(log, lx, tm, near);
			lxy[2 * r] = xv * (lx ? t[lx->channel].display_scale : 1);
			lxy[2 * r + 1] = ly->v[r] * t[ly->channel].display_scale;
		}
		curves[ncurves++] = (struct cvt_plot_curve){ .title = "log", .x = lxy, .y = lxy + 1, .n = log->n,
							     .stride = 2, .points = 1 };
	}
	char xl[128], yl[128];
	snprintf(xl, sizeof xl, "%s [%s]", t[x->runs[0].xch].name, t[x->runs[0].xch].display_unit);
	snprintf(yl, sizeof yl, "%s [%s]", t[x->runs[0].ych].name, t[x->runs[0].ych].display_unit);
	pl.xlabel = xl;
	pl.ylabel = yl;
	pl.curves = curves;
	pl.ncurves = ncurves;
	size_t len;
	char *script = cvt_plot_script(&pl, &len, &err);
	free(lxy);
	if (!script)
		return cvt_cli_fail(CVT_EXIT_RUNTIME, &err);
	int status = CVT_EXIT_OK, not_created;
	if (getenv("CVTBENCH_PLOT_SCRIPT")) {
		fwrite(script, 1, len, stderr);
	} else {
		cvt_outfile_catch_signals("compare", x->output);
		if (cvt_plot_write(script, len, pl.format, x->output, &not_created, &err))
			status = cvt_cli_fail(not_created ? CVT_EXIT_USAGE : CVT_EXIT_RUNTIME, &err);
	}
	free(script);
	return status;
}

static int report(struct compare *x)
{
	int status = CVT_EXIT_OK;
	make_rows(x);
	if (x->csv_path) {
		struct cvt_outfile out;
		struct cvt_error err;
		if (strcmp(x->csv_path, "-"))
			cvt_outfile_catch_signals("compare", x->csv_path);
		if (cvt_outfile_open(&out, x->csv_path, &err))
			return cvt_cli_fail(CVT_EXIT_USAGE, &err);
		write_csv(x, out.fp);
		if (ferror(out.fp)) {
			cvt_outfile_abort(&out);
			return cvt_cli_failf(CVT_EXIT_RUNTIME, "cannot write '%s': %s", x->csv_path, strerror(errno ? errno : EIO));
		}
		if (cvt_outfile_commit(&out, &err))
			return cvt_cli_fail(CVT_EXIT_RUNTIME, &err);
	}
	if (!x->csv_path || strcmp(x->csv_path, "-")) {
		write_table(x, stdout);
		status = cvt_cli_flush_stdout();
	}
	if (!status && x->output)
		status = overlay(x);
	return status;
}

static const struct cvt_command_spec spec = {
	.name = "compare",
	.synopsis = "SCENARIO SCENARIO [SCENARIO...] [--set NAME=VALUE]... [--metric KEY,...]\n"
		    "cvtbench compare SCENARIO --with NAME=VALUE[,NAME=VALUE...]... [options]\n"
		    "[--csv FILE|-] [-o FILE.png|.svg [--channel CH] [--vs CH]]\n"
		    "[--log FILE [--map CH=COLUMN[:UNIT],...] [--log-offset T|--align launch]]",
	.about = "Runs setups side by side: a column per run (each scenario, then the first with each\n"
		 "--with), a row per summary key with its unit, and each run's difference to\n"
		 "the first, absolute and in %.",
	.notes = "The numbers are those 'cvtbench run' prints for each setup (with --log its\n"
		 "log_* keys too: each setup against the log). Values in --set and --with may be\n"
		 "relative: NAME=*X, NAME=/X, NAME+=X, NAME-=X.",
	.operand = "scenario",
	.max_operands = MAX_RUNS,
};

int cvt_cli_compare(int argc, char **argv)
{
	static struct compare x;
	memset(&x, 0, sizeof x);
	const struct cvt_opt opts[] = {
		{ "set", 0, CVT_OPT_SET, "NAME=VALUE", "set a parameter in every run; repeatable", &x.sets, NULL },
		{ "with", 0, CVT_OPT_CALL, "NAME=VALUE,...", "one more run: the first scenario with these; repeatable",
		  &x.with, add_with },
		{ "metric", 0, CVT_OPT_CALL, "KEY[,KEY...]", "these keys instead of the summary's", &x.keys, cvt_key_list_add },
		{ "csv", 0, CVT_OPT_STRING, "FILE|-", "write the table as CSV ('-': stdout, instead of the table)", &x.csv_path, NULL },
		{ "output", 'o', CVT_OPT_STRING, "FILE", "overlay the runs' curves into FILE.png or FILE.svg", &x.output, NULL },
		{ "channel", 0, CVT_OPT_STRING, "CH", "the overlay's channel (default n_p_rpm; log.CH: CH, and the\n"
		  "log's CH as points, which it must have)", &x.channel, NULL },
		{ "vs", 0, CVT_OPT_STRING, "CH", "against this channel (default v_kmh: the shift curve; log.CH\n"
		  "as for --channel)", &x.vs, NULL },
		CVT_CLI_LOG_OPTIONS(x.log),
		CVT_OPT_END,
	};
	struct cvt_operands args;
	int status = cvt_options_parse(&spec, opts, argc, argv, &args);
	if (status != CVT_OPTIONS_GO)
		return status;
	if ((x.channel || x.vs) && !x.output)
		return cvt_cli_failf(CVT_EXIT_USAGE, "compare: --channel and --vs go with -o");
	if (x.with.n && args.n > 1)
		return cvt_cli_failf(CVT_EXIT_USAGE, "compare: --with varies one scenario, not %d", args.n);
	if (x.output) {
		struct cvt_error err;
		enum cvt_plot_format f;
		int ignored;
		if (cvt_plot_format_for(x.output, &f, &err))
			return cvt_cli_fail(CVT_EXIT_USAGE, &err);
		if (channel_arg(x.vs ? x.vs : "v_kmh", &ignored) ||
		    channel_arg(x.channel ? x.channel : "n_p_rpm", &ignored))
			return CVT_EXIT_USAGE;
	}
	if (!x.keys.n)
		cvt_key_list_summary(&x.keys, NULL, NULL);
	status = plan(&x, &args);
	if (!status)
		status = cvt_cli_log_load(&x.log, &x.runs[0].cs, &x.sets);
	if (!status)
		status = log_channels(&x);
	if (!status)
		status = run_all(&x);
	if (!status)
		status = report(&x);
	for (size_t k = 0; k < x.nruns; k++) {
		struct one_run *r = &x.runs[k];
		cvt_summary_release(&r->s);
		cvt_log_score_free(&r->score);
		cvt_case_free(&r->cs);
		free(r->with_copy);
		free(r->xy);
	}
	cvt_cli_log_free(&x.log);
	return status;
}
