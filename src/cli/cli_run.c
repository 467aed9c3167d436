/*
 * cvtbench run: one headless run, CSV and/or summary and/or text charts.
 *
 * Everything is parsed and validated before the run starts, and the CSV goes
 * to a temporary file renamed into place at the end: bad input or a failed
 * run leaves no file behind.
 *
 * Exit status: 2 when the CSV cannot even be created (missing or unwritable
 * folder: nothing ran), 1 when writing it fails during or at the end of the
 * run (a full disk, /dev/full, a file-size limit): the run stops at the next
 * 100 s of simulated time, the temporary is removed and an existing target is
 * left as it was. SIGINT, SIGTERM and SIGHUP during a CSV run remove the
 * temporary and end the process by the same signal (exit status 130, 143,
 * 129 to the shell): cvt_outfile_catch_signals.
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
#include "cvtbench/core/sim.h"
#include "cvtbench/core/grow.h"
#include "cvtbench/lang/names.h"
#include "cvtbench/process/case.h"
#include "cvtbench/process/csv.h"
#include "cvtbench/process/logscore.h"
#include "cvtbench/process/outfile.h"
#include "cvtbench/render/text_chart.h"

/* How far a run goes between checks of the CSV stream: a write failure
 * stops a long run early. Runs up to this long advance in one call, as
 * before (the solver's step budget is per call). */
#define CHECK_EVERY 100.0 /* s simulated */

struct run {
	struct cvt_sets sets;
	const char *csv_path, *chart_list, *chart_size;
	const char *columns;        /* --columns: the CSV's channels (NULL: the run's every one) */
	double every;
	struct cvt_key_list keys;   /* --summary[=all], --metric */
	struct cvt_text_chart chart;
	struct cvt_case cs;
	struct cvt_sim *sim;
	struct cvt_summary summary;
	int units;                  /* --units: the unit after each key's value */
	struct cvt_outfile out;
	struct cvt_csv row;
	struct cvt_channel_info *channels; /* the run's (cvt_channels_for), in table order */
	size_t nchannels;
	int csv_errno;              /* of the first failed CSV write */
	double last_t;              /* time of the last CSV row */
	struct cvt_cli_log log;     /* --log */
	struct cvt_log_score score;
	double near[CVT_LOG_MAX_CHANNELS]; /* the CSV's log.NAME columns: cvt_log_near */
	double *values;             /* a CSV row with them */
	struct chart_log {          /* --chart log.CH: the log's channel CH */
		const struct cvt_log *log;
		const struct cvt_log_channel *ch;
		double near;
	} chart_log[CVT_TEXT_CHART_MAX];
	int strict;                 /* --strict: belt_use > 1 is a failure */
	struct cvt_belt_watch belt;
};

static double chart_log_value(void *ctx, double t)
{
	const struct chart_log *c = ctx;
	return cvt_log_sample_near(c->log, c->ch, t, c->near);
}

/* The chart's channels: those the run has (cvt_channel_check). */
static int check_chart_channels(struct run *r)
{
	struct cvt_error err;
	for (int k = 0; r->chart_list && k < r->chart.n; k++)
		if (r->chart.ch[k] >= 0 && cvt_channel_check(r->chart.ch[k], &r->cs.start, &err))
			return cvt_cli_failf(CVT_EXIT_USAGE, "--chart: %s", err.msg);
	return CVT_EXIT_OK;
}

/* The chart's measured channels, log.CH, bound to the log's. */
static int bind_chart_log(struct run *r)
{
	for (int x = 0; r->chart_list && x < r->chart.nextra; x++) {
		const char *name = r->chart.extra[x].name;
		if (!r->log.loaded)
			return cvt_cli_failf(CVT_EXIT_USAGE, "--chart %s: a measured channel needs --log FILE", name);
		const struct cvt_log_channel *ch = cvt_log_find(&r->log.log, name);
		if (!ch)
			return cvt_cli_failf(CVT_EXIT_USAGE, "--chart %s: '%s' has no such channel", name,
					     r->log.log.path);
		/* the log's own samples, each at the chart's sample nearest it */
		r->chart_log[x] = (struct chart_log){ &r->log.log, ch, 0.5 * cvt_text_chart_every(r->cs.start.t_end) };
		cvt_text_chart_bind(&r->chart, name, chart_log_value, &r->chart_log[x]);
	}
	return CVT_EXIT_OK;
}

/* A CSV row: the channels, then the log's channels resampled (empty where
 * the log has no sample near). */
static int log_row(struct run *r, const struct cvt_point *pt)
{
	const struct cvt_log *log = &r->log.log;
	for (size_t k = 0; k < r->nchannels; k++)
		r->values[k] = cvt_channel_value(&r->channels[k], pt);
	if (cvt_csv_format(&r->row, r->values, r->nchannels))
		return ENOMEM;
	r->row.len--; /* its newline */
	for (size_t k = 0; k < log->nch; k++) {
		char cell[CVT_CSV_NUMBER_MAX + 1] = ",";
		double v = cvt_log_value_at(log, &log->ch[k], pt->t, r->near[k]);
		size_t n = 1 + (isnan(v) ? 0 : cvt_csv_number(v, cell + 1));
		if (CVT_GROW(&r->row.buf, &r->row.cap, r->row.len + n + 1))
			return ENOMEM;
		memcpy(r->row.buf + r->row.len, cell, n);
		r->row.len += n;
	}
	r->row.buf[r->row.len++] = '\n';
	errno = 0;
	if (fwrite(r->row.buf, 1, r->row.len, r->out.fp) != r->row.len || ferror(r->out.fp))
		return errno ? errno : EIO;
	return 0;
}

static void csv_row(void *ctx, const struct cvt_point *pt)
{
	struct run *r = ctx;
	int e = r->log.loaded ? log_row(r, pt)
		: cvt_csv_write_point(&r->row, r->out.fp, pt, r->channels, r->nchannels);
	if (e && !r->csv_errno)
		r->csv_errno = e;
	r->last_t = pt->t;
}

static int csv_failed(const struct run *r, struct cvt_error *err)
{
	if (!r->csv_path || (!r->csv_errno && !ferror(r->out.fp)))
		return 0;
	const char *why = strerror(r->csv_errno ? r->csv_errno : EIO);
	if (!strcmp(r->csv_path, "-"))
		return cvt_error_set(err, "cannot write standard output: %s", why);
	return cvt_error_set(err, "cannot write '%s': %s", r->csv_path, why);
}

/* Options that need each other, the chart's channels. */
static int check_options(struct run *r)
{
	struct cvt_error err;
	if (!r->csv_path && !r->chart_list && !r->keys.n)
		cvt_key_list_summary(&r->keys, NULL, NULL);
	if (r->chart_size && !r->chart_list)
		return cvt_cli_failf(CVT_EXIT_USAGE, "run: --size goes with --chart");
	if (r->chart_list && cvt_text_chart_init(&r->chart, r->chart_list, r->chart_size, &err))
		return cvt_cli_fail(CVT_EXIT_USAGE, &err);
	if (r->columns && !r->csv_path)
		return cvt_cli_failf(CVT_EXIT_USAGE, "run: --columns goes with --csv");
	return CVT_EXIT_OK;
}

/* --columns CH,...: t, then these channels in the order given, each one
 * this run has (made before the run, so that a bad name writes nothing). */
static int select_columns(struct run *r)
{
	if (!r->columns)
		return CVT_EXIT_OK;
	size_t ntable;
	const struct cvt_channel_info *table = cvt_channel_table(&ntable);
	r->channels = malloc(ntable * sizeof *r->channels);
	if (!r->channels)
		return cvt_cli_failf(CVT_EXIT_RUNTIME, "run: out of memory");
	r->channels[0] = table[0]; /* t */
	r->nchannels = 1;
	struct cvt_error err;
	const char *item = r->columns;
	for (;;) {
		size_t len = strcspn(item, ",");
		char name[64];
		if (len == 0 || len >= sizeof name)
			return cvt_cli_failf(CVT_EXIT_USAGE, "run: --columns '%s' must be CHANNEL[,CHANNEL...]",
					     r->columns);
		memcpy(name, item, len);
		name[len] = 0;
		int ch = cvt_channel_find(name);
		if (ch < 0) {
			cvt_error_unknown(&err, "--columns", "channel", name, cvt_channel_names(), NULL);
			return cvt_cli_fail(CVT_EXIT_USAGE, &err);
		}
		if (cvt_channel_check(ch, &r->cs.start, &err))
			return cvt_cli_failf(CVT_EXIT_USAGE, "--columns: %s", err.msg);
		for (size_t k = 0; k < r->nchannels; k++)
			if (!strcmp(r->channels[k].name, name))
				return cvt_cli_failf(CVT_EXIT_USAGE, "run: --columns names '%s' twice%s", name,
						     ch == 0 ? " (t is always the first column)" : "");
		r->channels[r->nchannels++] = table[ch];
		if (!item[len])
			return CVT_EXIT_OK;
		item += len + 1;
	}
}

/* The CSV's columns: the channels this run has (the mechanical CVT's only
 * where it has that part), or --columns'. */
static int csv_columns(struct run *r)
{
	if (r->columns)
		return 0;
	size_t ntable;
	cvt_channel_table(&ntable);
	const struct cvt_channel_info **has = malloc(ntable * sizeof *has);
	r->channels = malloc(ntable * sizeof *r->channels);
	if (!has || !r->channels) {
		free(has);
		return -1;
	}
	r->nchannels = cvt_channels_for(cvt_sim_params(r->sim), has, ntable);
	for (size_t k = 0; k < r->nchannels; k++)
		r->channels[k] = *has[k];
	free(has);
	return 0;
}

/* The header with the log's columns, log.NAME. */
static int log_header(struct run *r)
{
	const struct cvt_log *log = &r->log.log;
	r->values = malloc((r->nchannels + 1) * sizeof *r->values);
	if (!r->values)
		return ENOMEM;
	errno = 0;
	for (size_t k = 0; k < r->nchannels; k++)
		fprintf(r->out.fp, "%s%s", k ? "," : "", r->channels[k].name);
	for (size_t k = 0; k < log->nch; k++) {
		r->near[k] = cvt_log_near(log, &log->ch[k]);
		fprintf(r->out.fp, ",log.%s", log->ch[k].name);
	}
	fputc('\n', r->out.fp);
	return ferror(r->out.fp) ? (errno ? errno : EIO) : 0;
}

/* The sim with its samplers: summary, chart, CSV. */
static int attach(struct run *r)
{
	struct cvt_error err;
	if (cvt_case_make_sim(&r->cs, &r->sim, &err))
		return cvt_cli_fail(CVT_EXIT_USAGE, &err);
	if (r->log.loaded && cvt_log_score_attach(&r->score, &r->log.log, r->sim, r->cs.start.t_end, &err))
		return cvt_cli_fail(CVT_EXIT_RUNTIME, &err);
	if (r->keys.n) {
		cvt_summary_select(&r->summary, r->keys.v, r->keys.n);
		if (cvt_summary_attach(&r->summary, r->sim, &err))
			return cvt_cli_fail(CVT_EXIT_RUNTIME, &err);
	}
	if (r->chart_list && cvt_text_chart_attach(&r->chart, r->sim, r->cs.start.t_end, &err))
		return cvt_cli_fail(CVT_EXIT_RUNTIME, &err);
	if (cvt_belt_watch_attach(&r->belt, r->sim, &err))
		return cvt_cli_fail(CVT_EXIT_RUNTIME, &err);
	if (!r->csv_path)
		return CVT_EXIT_OK;
	if (csv_columns(r))
		return cvt_cli_failf(CVT_EXIT_RUNTIME, "run: out of memory");
	if (strcmp(r->csv_path, "-"))
		cvt_outfile_catch_signals("run", r->csv_path);
	if (cvt_outfile_open(&r->out, r->csv_path, &err))
		return cvt_cli_fail(CVT_EXIT_USAGE, &err);
	r->last_t = -1;
	r->csv_errno = r->log.loaded ? log_header(r)
		       : cvt_csv_write_header(r->out.fp, r->channels, r->nchannels);
	if (cvt_sim_add_sampler(r->sim, r->every, 1, csv_row, r, &err)) {
		cvt_outfile_abort(&r->out);
		return cvt_cli_fail(CVT_EXIT_USAGE, &err);
	}
	return CVT_EXIT_OK;
}

static int simulate(struct run *r)
{
	struct cvt_error err;
	struct cvt_player player;
	double t_end = r->cs.start.t_end;
	int failed = cvt_player_start(&player, &r->cs.sc, r->sim, NULL, NULL, &err);
	/* without stop_exactly, intermediate targets do not change the steps */
	for (double t = CHECK_EVERY; !failed && t < t_end; t += CHECK_EVERY)
		failed = cvt_player_advance(&player, t, 0, &err) || csv_failed(r, &err);
	if (!failed)
		failed = cvt_player_run(&player, &err);
	/* a segment that crawled says what limits its step (even when the
	 * step budget then ended the run) */
	const char *note = cvt_sim_note(r->sim);
	if (note)
		fprintf(stderr, "cvtbench: note: %s\n", note);
	/* the belt would slip: said once; --strict makes it the run's failure
	 * (no CSV left behind, exit 1) */
	char belt[CVT_ERROR_MAX - 32];
	if (!failed && cvt_belt_watch_text(&r->belt, belt, sizeof belt)) {
		if (r->strict)
			failed = cvt_error_set(&err, "%s (--strict)", belt) != 0;
		else
			fprintf(stderr, "cvtbench: note: %s\n", belt);
	}
	if (!failed && r->csv_path && r->last_t < t_end) {
		/* t_end off the --every grid: the last row is the end state anyway */
		struct cvt_point end;
		cvt_sim_point(r->sim, &end);
		csv_row(r, &end);
	}
	if (!failed)
		failed = csv_failed(r, &err);
	if (failed && r->csv_path)
		cvt_outfile_abort(&r->out);
	else if (!failed && r->csv_path)
		failed = cvt_outfile_commit(&r->out, &err);
	return failed ? cvt_cli_fail(CVT_EXIT_RUNTIME, &err) : CVT_EXIT_OK;
}

static int report(struct run *r)
{
	struct cvt_error err;
	int status = CVT_EXIT_OK;
	if (r->keys.n) {
		char text[4096];
		cvt_summary_finish(&r->summary, r->sim);
		const struct cvt_summary_key *shown[CVT_POOL_MAX_METRICS];
		size_t n = cvt_key_list_shown(&r->keys, &r->summary, shown);
		cvt_summary_format_keys(&r->summary, shown, n, r->units, text, sizeof text);
		/* with the CSV on stdout the summary goes to stderr, so the CSV
		 * stays parseable */
		FILE *to = r->csv_path && !strcmp(r->csv_path, "-") ? stderr : stdout;
		if (r->cs.start.eta_mode == CVT_ETA_PAPER || cvt_sim_params(r->sim)->eta_mode == CVT_ETA_PAPER)
			fputs("cvtbench: note: eta_mode = paper divides by eta whichever way the power flows "
			      "(eq. [8]): the CVT creates energy when it flows back, and loss_cvt can be negative\n",
			      stderr);
		if (r->log.loaded) {
			size_t used = strlen(text);
			cvt_log_score_finish(&r->score);
			cvt_log_score_format(&r->score, text + used, sizeof text - used);
		}
		errno = 0;
		fputs(text, to);
		if (fflush(to) || ferror(to))
			status = cvt_cli_failf(CVT_EXIT_RUNTIME, "cannot write %s: %s",
					       to == stdout ? "standard output" : "standard error",
					       strerror(errno ? errno : EIO));
	}
	if (r->chart_list) {
		char *text = cvt_text_chart_render(&r->chart, cvt_sim_time(r->sim), &err);
		/* like the summary: a CSV on stdout stays parseable */
		int to_stderr = r->csv_path && !strcmp(r->csv_path, "-");
		if (!text) {
			status = cvt_cli_fail(CVT_EXIT_RUNTIME, &err);
		} else if (to_stderr) {
			errno = 0;
			fputs(text, stderr);
			if (fflush(stderr) || ferror(stderr))
				status = cvt_cli_failf(CVT_EXIT_RUNTIME, "cannot write standard error: %s",
						       strerror(errno ? errno : EIO));
		} else if ((errno = 0, fputs(text, stdout)), cvt_cli_flush_stdout()) {
			status = CVT_EXIT_RUNTIME;
		}
		free(text);
	}
	return status;
}

static const struct cvt_command_spec spec = {
	.name = "run",
	.synopsis = "[SCENARIO] [--set NAME=VALUE]... [--csv FILE|-] [--every DT] [--columns CH,...]\n"
		    "[--summary[=all]] [--metric KEY,...] [--chart CH[,CH]] [--size WxH] [--strict]\n"
		    "[--log FILE [--map CH=COLUMN[:UNIT],...] [--log-offset T|--align launch]]",
	.about = "Runs the study's default case (or SCENARIO, a cvtbench-scenario(5) file;\n"
		 "'-' reads stdin) headless.",
	.notes = "Without --csv, --summary, --metric or --chart, --summary is implied.\n"
		 "With --log the summary adds log_rms_CH and log_max_CH per measured channel and\n"
		 "log_shift_* (model minus measured), and --csv adds log.CH columns.",
	.operand = "scenario",
	.max_operands = 1,
};

int cvt_cli_run(int argc, char **argv)
{
	static struct run r;
	memset(&r, 0, sizeof r);
	r.every = 0.01;
	cvt_summary_init(&r.summary);
	const struct cvt_opt opts[] = {
		{ "set", 0, CVT_OPT_SET, "NAME=VALUE", "set a parameter (see 'cvtbench params'); repeatable", &r.sets, NULL },
		{ "csv", 0, CVT_OPT_STRING, "FILE|-", "write every channel as CSV, one row per sample", &r.csv_path, NULL },
		{ "every", 0, CVT_OPT_EVERY, "DT", "sample interval in s for --csv (default 0.01)", &r.every, NULL },
		{ "columns", 0, CVT_OPT_STRING, "CH[,CH...]", "write only these channels to --csv, after t (default:\n"
		  "every channel the run has)", &r.columns, NULL },
		{ "summary", 0, CVT_OPT_MAYBE, "all", "print the study's summary keys (the mechanical CVT's too\n"
		  "for runs with it), one key=value a line (=all: the analysis\n"
		  "metrics too; to stderr when the CSV goes to stdout)", &r.keys, cvt_key_list_summary },
		{ "metric", 0, CVT_OPT_CALL, "KEY[,KEY...]", "print these summary keys (analysis metrics included)", &r.keys, cvt_key_list_add },
		{ "units", 0, CVT_OPT_FLAG, NULL, "add each key's unit to its key=value line (t_0_50=4.85 s;\n"
		  "none for dimensionless keys)", &r.units, NULL },
		{ "chart", 0, CVT_OPT_STRING, "CH[,CH]", "print a text chart of each channel after the run\n"
		  "(log.CH with --log: the log's, beside CH's line)", &r.chart_list, NULL },
		{ "size", 0, CVT_OPT_STRING, "WxH", "size of each chart in cells (default 100x20)", &r.chart_size, NULL },
		CVT_CLI_LOG_OPTIONS(r.log),
		{ "strict", 0, CVT_OPT_FLAG, NULL, "a run whose belt_use exceeds 1 (the belt would slip) fails\n"
		  "with exit status 1 instead of a note", &r.strict, NULL },
		CVT_OPT_END,
	};
	struct cvt_operands args;
	int status = cvt_options_parse(&spec, opts, argc, argv, &args);
	if (status != CVT_OPTIONS_GO)
		return status;
	status = check_options(&r);
	if (!status)
		status = cvt_cli_prepare(&r.cs, args.n ? args.v[0] : NULL, NULL, &r.sets, 0);
	if (!status)
		status = cvt_cli_log_load(&r.log, &r.cs, &r.sets);
	if (!status)
		status = check_chart_channels(&r);
	if (!status)
		status = select_columns(&r);
	if (!status)
		status = bind_chart_log(&r);
	if (!status)
		status = attach(&r);
	if (!status)
		status = simulate(&r);
	if (!status)
		status = report(&r);
	cvt_summary_release(&r.summary);
	cvt_log_score_free(&r.score);
	cvt_cli_log_free(&r.log);
	free(r.values);
	cvt_text_chart_free(&r.chart);
	cvt_csv_free(&r.row);
	free(r.channels);
	if (r.sim)
		cvt_sim_free(r.sim);
	cvt_case_free(&r.cs);
	return status;
}
