/*
 * cvtbench run: one headless run, CSV and/or summary.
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
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cvtbench/core/channels.h"
#include "cvtbench/cli/cli.h"
#include "cvtbench/process/outfile.h"
#include "cvtbench/process/plot.h"
#include "cvtbench/lang/scenario.h"
#include "cvtbench/core/sim.h"
#include "cvtbench/analysis/summary.h"

#define MAX_SETS 256

struct csv_sink {
	FILE *fp;
	int error;       /* errno of the first failed write, 0 if none */
	double last_t;   /* time of the last row, -1 before the first */
	const struct cvt_channel_info *channels[64]; /* the run's (cvt_channels_for) */
	size_t nchannels;
};

/* One row of every channel; %.10g round-trips the checks, and is the slow
 * part of a CSV run, so rows are built in a buffer and written once. */
static void csv_row(void *ctx, const struct cvt_point *pt)
{
	struct csv_sink *sink = ctx;
	char row[1024];
	size_t used = 0;
	for (size_t k = 0; k < sink->nchannels; k++) {
		int n = snprintf(row + used, sizeof row - used, "%s%.10g", k ? "," : "",
				 sink->channels[k]->get(pt));
		if (n > 0 && (size_t)n < sizeof row - used)
			used += (size_t)n;
	}
	row[used++] = '\n';
	if (fwrite(row, 1, used, sink->fp) != used && !sink->error)
		sink->error = errno ? errno : EIO;
	sink->last_t = pt->t;
}

static void csv_header(struct csv_sink *sink)
{
	for (size_t k = 0; k < sink->nchannels; k++)
		fprintf(sink->fp, "%s%s", k ? "," : "", sink->channels[k]->name);
	fputc('\n', sink->fp);
}

/* How far a run goes between checks of the CSV stream: a write failure
 * stops a long run early. Runs up to this long advance in one call, as
 * before (the solver's step budget is per call). */
#define CHECK_EVERY 100.0 /* s simulated */

static int csv_failed(const struct csv_sink *sink, const char *path, struct cvt_error *err)
{
	if (!sink->fp || (!sink->error && !ferror(sink->fp)))
		return 0;
	const char *why = strerror(sink->error ? sink->error : EIO);
	if (!strcmp(path, "-"))
		return cvt_error_set(err, "cannot write standard output: %s", why);
	return cvt_error_set(err, "cannot write '%s': %s", path, why);
}

static void usage(FILE *out)
{
	fprintf(out,
		"usage: cvtbench run [SCENARIO] [--set NAME=VALUE]... [--csv FILE|-] [--every DT] [--summary]\n"
		"Runs the study's default case (or SCENARIO) headless.\n"
		"  SCENARIO          a scenario file, cvtbench-scenario(5); '-' reads stdin\n"
		"  --set NAME=VALUE  set a parameter (see 'cvtbench params'); repeatable\n"
		"  --csv FILE|-      write every channel as CSV, one row per sample\n"
		"  --every DT        sample interval in s for --csv (default 0.01)\n"
		"  --summary         print the summary keys, one key=value a line\n"
		"                    (to stderr when the CSV goes to stdout)\n"
		"  --chart CH[,CH]   print a text chart of each channel after the run\n"
		"  --size WxH        size of each chart in cells (default 100x20)\n"
		"Without --csv, --summary or --chart, --summary is implied.\n");
}

int cvt_cli_run(int argc, char **argv)
{
	static const struct option opts[] = {
		{ "set", required_argument, NULL, 's' },
		{ "csv", required_argument, NULL, 'c' },
		{ "every", required_argument, NULL, 'e' },
		{ "summary", no_argument, NULL, 'S' },
		{ "chart", required_argument, NULL, 'C' },
		{ "size", required_argument, NULL, 'Z' },
		{ "help", no_argument, NULL, 'h' },
		{ NULL, 0, NULL, 0 },
	};
	const char *sets[MAX_SETS];
	int nsets = 0, want_summary = 0;
	const char *csv_path = NULL, *every_text = NULL;
	const char *chart_list = NULL, *chart_size = NULL;
	struct cvt_error err;
	int c;
	opterr = 0;
	optind = 1;
	while ((c = getopt_long(argc, argv, "h", opts, NULL)) != -1) {
		switch (c) {
		case 's':
			if (nsets == MAX_SETS)
				return cvt_cli_failf(2, "run: more than %d --set options", MAX_SETS);
			sets[nsets++] = optarg;
			break;
		case 'c':
			csv_path = optarg;
			break;
		case 'e':
			every_text = optarg;
			break;
		case 'S':
			want_summary = 1;
			break;
		case 'C':
			chart_list = optarg;
			break;
		case 'Z':
			chart_size = optarg;
			break;
		case 'h':
			usage(stdout);
			return 0;
		case ':':
			return cvt_cli_failf(2, "run: option '%s' needs a value", argv[optind - 1]);
		default:
			return cvt_cli_failf(2, "run: unknown option '%s' (see 'cvtbench run --help')",
					     argv[optind - 1]);
		}
	}
	const char *scenario_path = optind < argc ? argv[optind++] : NULL;
	if (optind < argc)
		return cvt_cli_failf(2, "run: unexpected argument '%s' (one scenario at a time)",
				     argv[optind]);
	if (!csv_path && !chart_list)
		want_summary = 1;
	struct cvt_text_chart chart = { 0 };
	if (chart_size && !chart_list)
		return cvt_cli_failf(2, "run: --size goes with --chart");
	if (chart_list && cvt_text_chart_init(&chart, chart_list, chart_size, &err))
		return cvt_cli_fail(2, &err);

	struct cvt_params p;
	cvt_params_default(&p);
	int bad = 0;
	for (int k = 0; !scenario_path && k < nsets; k++) {
		if (cvt_param_assign(&p, sets[k], &err)) {
			cvt_cli_failf(2, "--set %s: %s", sets[k], err.msg);
			bad = 1;
		}
	}
	if (bad)
		return 2;
	if (cvt_params_validate(&p, &err))
		return cvt_cli_fail(2, &err);
	double every = 0.01;
	if (every_text && (cvt_parse_number(every_text, &every) || !(every >= 1e-6 && every <= 1e6)))
		return cvt_cli_failf(2, "--every '%s' must be a number of seconds in [1e-06, 1e+06]", every_text);
	/* a scenario: its time-0 commands, then the --set overrides, give p */
	struct cvt_scenario scenario = { 0 };
	if (scenario_path) {
		struct cvt_diags diags = { 0 };
		cvt_scenario_load_file(&scenario, scenario_path, &diags);
		cvt_scenario_validate(&scenario, NULL, sets, (size_t)nsets, &p, &diags);
		int invalid = diags.n || diags.truncated;
		cvt_diags_sort(&diags);
		cvt_cli_print_diags(&diags);
		cvt_diags_free(&diags);
		if (invalid) {
			cvt_scenario_free(&scenario);
			return 2;
		}
	}

	struct cvt_sim *sim;
	if (cvt_sim_create(&sim, &p, &err)) {
		cvt_scenario_free(&scenario);
		return cvt_cli_fail(2, &err);
	}
	struct cvt_summary summary;
	cvt_summary_init(&summary);
	struct cvt_outfile out = { 0 };
	struct csv_sink sink = { 0 };
	int status = 0;
	if (want_summary && cvt_summary_attach(&summary, sim, &err)) {
		status = cvt_cli_fail(1, &err);
		goto done;
	}
	if (chart_list && cvt_text_chart_attach(&chart, sim, p.t_end, &err)) {
		status = cvt_cli_fail(1, &err);
		goto done;
	}
	if (csv_path) {
		if (strcmp(csv_path, "-"))
			cvt_outfile_catch_signals("run", csv_path);
		if (cvt_outfile_open(&out, csv_path, &err)) {
			status = cvt_cli_fail(2, &err);
			goto done;
		}
		sink.fp = out.fp;
		sink.last_t = -1;
		sink.nchannels = cvt_channels_for(cvt_sim_params(sim), sink.channels, 64);
		csv_header(&sink);
		if (cvt_sim_add_sampler(sim, every, 1, csv_row, &sink, &err)) {
			cvt_outfile_abort(&out);
			status = cvt_cli_fail(2, &err);
			goto done;
		}
	}
	struct cvt_player player;
	int failed = scenario_path && cvt_player_start(&player, &scenario, sim, NULL, NULL, &err);
	/* without stop_exactly, intermediate targets do not change the steps */
	for (double t = CHECK_EVERY; !failed && t < p.t_end; t += CHECK_EVERY) {
		failed = (scenario_path ? cvt_player_advance(&player, t, 0, &err)
					: cvt_sim_advance(sim, t, 0, &err)) ||
			 csv_failed(&sink, csv_path, &err);
	}
	if (!failed)
		failed = scenario_path ? cvt_player_run(&player, &err) : cvt_sim_advance(sim, p.t_end, 1, &err);
	if (failed) {
		if (csv_path)
			cvt_outfile_abort(&out);
		status = cvt_cli_fail(1, &err);
		goto done;
	}
	if (!scenario_path)
		cvt_sim_flush(sim);
	if (csv_path && sink.last_t < p.t_end) {
		/* t_end off the --every grid: the last row is the end state anyway */
		struct cvt_point end;
		cvt_sim_point(sim, &end);
		csv_row(&sink, &end);
	}
	if (csv_path && csv_failed(&sink, csv_path, &err)) {
		cvt_outfile_abort(&out);
		status = cvt_cli_fail(1, &err);
		goto done;
	}
	if (csv_path && cvt_outfile_commit(&out, &err)) {
		status = cvt_cli_fail(1, &err);
		goto done;
	}
	if (want_summary) {
		char text[4096];
		cvt_summary_finish(&summary, sim);
		cvt_summary_format(&summary, text, sizeof text);
		/* with the CSV on stdout the summary goes to stderr, so the CSV
		 * stays parseable */
		FILE *to = csv_path && !strcmp(csv_path, "-") ? stderr : stdout;
		errno = 0;
		fputs(text, to);
		if (fflush(to) || ferror(to))
			status = cvt_cli_failf(1, "cannot write %s: %s", to == stdout ? "standard output" : "standard error",
					       strerror(errno ? errno : EIO));
	}
	if (chart_list) {
		char *text = cvt_text_chart_render(&chart, cvt_sim_time(sim), &err);
		if (!text)
			status = cvt_cli_fail(1, &err);
		else if ((errno = 0, fputs(text, stdout)), cvt_cli_flush_stdout())
			status = 1;
		free(text);
	}
done:
	cvt_summary_release(&summary);
	cvt_text_chart_free(&chart);
	cvt_sim_free(sim);
	cvt_scenario_free(&scenario);
	return status;
}
