/*
 * cvtbench spectrum: the amplitude spectrum of one channel of a run over
 * [T0, T1], as CSV freq_hz,amplitude (spectrum.h: mean removed, Hann or no
 * window, a unit sine gives 1). Samples are taken every DT (default 1 ms)
 * from the solver's dense output.
 */
#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cvtbench/core/channels.h"
#include "cvtbench/cli/cli.h"
#include "cvtbench/analysis/spectrum.h"
#include "cvtbench/analysis/sweep.h"

#define MIN_SAMPLES 8

#define MAX_SETS 256

static void usage(FILE *out)
{
	fprintf(out,
		"usage: cvtbench spectrum [SCENARIO] [--channel CH] [--from T0] [--to T1]\n"
		"                         [--window hann|none] [--every DT] [--set NAME=VALUE]...\n"
		"Prints the amplitude spectrum of a channel (default twist) over [T0, T1]\n"
		"(default the whole run) as CSV freq_hz,amplitude; a sine of amplitude A\n"
		"shows as A at its frequency. Mean removed; Hann window by default.\n"
		"  --every DT   sample interval in s (default 0.001)\n");
}

static void print_diags(struct cvt_diags *d)
{
	cvt_diags_sort(d);
	cvt_cli_print_diags(d);
	cvt_diags_free(d);
}

static int parse_time(const char *opt, const char *text, double *out)
{
	if (cvt_parse_number(text, out) || *out < 0)
		return cvt_cli_failf(2, "%s '%s' must be a time in s, 0 or more", opt, text);
	return 0;
}

int cvt_cli_spectrum(int argc, char **argv)
{
	static const struct option opts[] = {
		{ "channel", required_argument, NULL, 'c' },
		{ "from", required_argument, NULL, 'f' },
		{ "to", required_argument, NULL, 't' },
		{ "window", required_argument, NULL, 'w' },
		{ "every", required_argument, NULL, 'e' },
		{ "set", required_argument, NULL, 's' },
		{ "help", no_argument, NULL, 'h' },
		{ NULL, 0, NULL, 0 },
	};
	const char *sets[MAX_SETS];
	size_t nsets = 0;
	const char *channel = "twist";
	double t0 = 0, t1 = NAN, every = 1e-3;
	enum cvt_window window = CVT_WINDOW_HANN;
	struct cvt_error err;
	int c;
	opterr = 0;
	optind = 1;
	while ((c = getopt_long(argc, argv, "h", opts, NULL)) != -1) {
		switch (c) {
		case 'c':
			channel = optarg;
			break;
		case 'f':
			if (parse_time("--from", optarg, &t0))
				return 2;
			break;
		case 't':
			if (parse_time("--to", optarg, &t1))
				return 2;
			break;
		case 'w':
			if (cvt_window_parse(optarg, &window, &err))
				return cvt_cli_fail(2, &err);
			break;
		case 'e':
			if (cvt_parse_number(optarg, &every) || !(every >= 1e-6 && every <= 1e6))
				return cvt_cli_failf(2, "--every '%s' must be a number of seconds in [1e-06, 1e+06]", optarg);
			break;
		case 's':
			if (nsets == MAX_SETS)
				return cvt_cli_failf(2, "spectrum: more than %d --set options", MAX_SETS);
			sets[nsets++] = optarg;
			break;
		case 'h':
			usage(stdout);
			return 0;
		case ':':
			return cvt_cli_failf(2, "spectrum: option '%s' needs a value", argv[optind - 1]);
		default:
			return cvt_cli_failf(2, "spectrum: unknown option '%s' (see 'cvtbench spectrum --help')",
					     argv[optind - 1]);
		}
	}
	if (argc - optind > 1)
		return cvt_cli_failf(2, "spectrum: one scenario at most (got '%s' and '%s')",
				     argv[optind], argv[optind + 1]);
	int ch = cvt_channel_find(channel);
	if (ch < 0) {
		const char *close = cvt_suggest(channel, cvt_channel_names());
		if (close)
			return cvt_cli_failf(2, "--channel: unknown channel '%s' (did you mean '%s'?)", channel, close);
		return cvt_cli_failf(2, "--channel: unknown channel '%s'", channel);
	}
	if (ch == 0)
		return cvt_cli_failf(2, "--channel: 't' is the time axis, not a signal");

	struct cvt_case cs;
	struct cvt_diags d = { 0 };
	if (cvt_case_load(&cs, optind < argc ? argv[optind] : NULL, &d)) {
		print_diags(&d);
		cvt_case_free(&cs);
		return 2;
	}
	struct cvt_params p;
	if (cvt_case_check(&cs, sets, nsets, &p, &d)) {
		print_diags(&d);
		cvt_case_free(&cs);
		return 2;
	}
	cvt_diags_free(&d);
	int status = 2;
	if (isnan(t1))
		t1 = p.t_end;
	if (t1 > p.t_end * (1 + 1e-12)) {
		cvt_cli_failf(2, "--to '%g' is after the end of the run (t_end = %g s)", t1, p.t_end);
		goto out_case;
	}
	if (!(t0 < t1)) {
		cvt_cli_failf(2, "--from '%g' must be before --to '%g'", t0, t1);
		goto out_case;
	}

	struct cvt_samples smp;
	int rc = cvt_case_collect(&cs, sets, nsets, every, &ch, 1, &smp, &err);
	if (rc) {
		status = cvt_cli_fail(rc, &err);
		goto out_samples;
	}
	/* the samples within [t0, t1], packed into one column */
	double tol = 1e-9 * every;
	size_t n = 0;
	for (size_t k = 0; k < smp.n; k++) {
		double t = smp.v[2 * k];
		if (t >= t0 - tol && t <= t1 + tol)
			smp.v[n++] = smp.v[2 * k + 1];
	}
	/* fewer samples than this give a window that is mostly its own edges:
	 * no spectrum worth printing */
	if (n < MIN_SAMPLES) {
		cvt_cli_failf(2, "spectrum: [%g, %g] holds %zu samples at --every %g; it needs "
			      "%d or more",
			      t0, t1, n, every, MIN_SAMPLES);
		goto out_samples;
	}
	struct cvt_spectrum sp;
	if (cvt_spectrum_compute(smp.v, n, every, window, 0, &sp, &err)) {
		status = cvt_cli_fail(1, &err);
		goto out_samples;
	}
	errno = 0;
	printf("freq_hz,amplitude\n");
	for (size_t k = 0; k < sp.nbins; k++)
		printf("%.10g,%.10g\n", (double)k * sp.df, sp.amp[k]);
	cvt_spectrum_free(&sp);
	status = 0;
	if (fflush(stdout) || ferror(stdout))
		status = cvt_cli_failf(1, "spectrum: cannot write standard output: %s", strerror(errno ? errno : EIO));
out_samples:
	cvt_samples_free(&smp);
out_case:
	cvt_case_free(&cs);
	return status;
}
