/*
 * cvtbench run: one headless run, CSV and/or summary.
 *
 * Everything is parsed and validated before the run starts, and the CSV goes
 * to a temporary file renamed into place at the end: bad input or a failed
 * run leaves no file behind.
 */
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cvtbench/channels.h"
#include "cvtbench/cli.h"
#include "cvtbench/outfile.h"
#include "cvtbench/sim.h"
#include "cvtbench/summary.h"

#define MAX_SETS 256

struct csv_sink {
	FILE *fp;
	const struct cvt_channel_info *channels;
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
				 sink->channels[k].get(pt));
		if (n > 0 && (size_t)n < sizeof row - used)
			used += (size_t)n;
	}
	row[used++] = '\n';
	fwrite(row, 1, used, sink->fp);
}

static void csv_header(struct csv_sink *sink)
{
	for (size_t k = 0; k < sink->nchannels; k++)
		fprintf(sink->fp, "%s%s", k ? "," : "", sink->channels[k].name);
	fputc('\n', sink->fp);
}

static void usage(FILE *out)
{
	fprintf(out,
		"usage: cvtbench run [SCENARIO] [--set NAME=VALUE]... [--csv FILE|-] [--every DT] [--summary]\n"
		"Runs the study's default case (or SCENARIO) headless.\n"
		"  --set NAME=VALUE  set a parameter (see 'cvtbench params'); repeatable\n"
		"  --csv FILE|-      write every channel as CSV, one row per sample\n"
		"  --every DT        sample interval in s for --csv (default 0.01)\n"
		"  --summary         print the summary keys, one key=value a line\n"
		"Without --csv or --summary, --summary is implied.\n");
}

int cvt_cli_run(int argc, char **argv)
{
	static const struct option opts[] = {
		{ "set", required_argument, NULL, 's' },
		{ "csv", required_argument, NULL, 'c' },
		{ "every", required_argument, NULL, 'e' },
		{ "summary", no_argument, NULL, 'S' },
		{ "help", no_argument, NULL, 'h' },
		{ NULL, 0, NULL, 0 },
	};
	const char *sets[MAX_SETS];
	int nsets = 0, want_summary = 0;
	const char *csv_path = NULL, *every_text = NULL;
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
	if (optind < argc)
		return cvt_cli_failf(2, "run: unexpected argument '%s' (scenario files come with 'cvtbench run SCENARIO')",
				     argv[optind]);
	if (!csv_path)
		want_summary = 1;

	struct cvt_params p;
	cvt_params_default(&p);
	int bad = 0;
	for (int k = 0; k < nsets; k++) {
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

	struct cvt_sim *sim;
	if (cvt_sim_create(&sim, &p, &err))
		return cvt_cli_fail(2, &err);
	struct cvt_summary summary;
	cvt_summary_init(&summary);
	struct cvt_outfile out = { 0 };
	struct csv_sink sink = { 0 };
	int status = 0;
	if (want_summary && cvt_summary_attach(&summary, sim, &err)) {
		status = cvt_cli_fail(1, &err);
		goto done;
	}
	if (csv_path) {
		if (cvt_outfile_open(&out, csv_path, &err)) {
			status = cvt_cli_fail(2, &err);
			goto done;
		}
		sink.fp = out.fp;
		sink.channels = cvt_channel_table(&sink.nchannels);
		csv_header(&sink);
		if (cvt_sim_add_sampler(sim, every, 1, csv_row, &sink, &err)) {
			cvt_outfile_abort(&out);
			status = cvt_cli_fail(2, &err);
			goto done;
		}
	}
	if (cvt_sim_advance(sim, p.t_end, 1, &err)) {
		if (csv_path)
			cvt_outfile_abort(&out);
		status = cvt_cli_fail(1, &err);
		goto done;
	}
	cvt_sim_flush(sim);
	if (csv_path && cvt_outfile_commit(&out, &err)) {
		status = cvt_cli_fail(1, &err);
		goto done;
	}
	if (want_summary) {
		char text[4096];
		cvt_summary_finish(&summary, sim);
		cvt_summary_format(&summary, text, sizeof text);
		fputs(text, stdout);
		if (fflush(stdout) || ferror(stdout))
			status = cvt_cli_failf(1, "cannot write standard output");
	}
done:
	cvt_sim_free(sim);
	return status;
}

/*
 * `cvtbench` with no arguments, until the workbench links in its own
 * (stronger) definition: the study's default case, headless, with summary.
 */
__attribute__((weak)) int cvt_cli_default(int argc, char **argv)
{
	char *args[] = { "run", "--summary", NULL };
	(void)argc;
	(void)argv;
	return cvt_cli_run(2, args);
}
