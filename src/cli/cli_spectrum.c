/*
 * cvtbench spectrum: the amplitude spectrum of one channel of a run over
 * [T0, T1], as CSV freq_hz,amplitude (spectrum.h: mean removed, Hann or no
 * window, a unit sine gives 1). Samples are taken every DT (default 1 ms)
 * from the solver's dense output.
 */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "cvtbench/analysis/spectrum.h"
#include "cvtbench/cli/cli.h"
#include "cvtbench/cli/options.h"
#include "cvtbench/core/channels.h"
#include "cvtbench/lang/names.h"
#include "cvtbench/process/case.h"
#include "cvtbench/process/csv.h"

/* Fewer samples give a window that is mostly its own edges. */
#define MIN_SAMPLES 8

struct spectrum {
	struct cvt_sets sets;
	int channel;
	double t0, t1, every;
	enum cvt_window window;
	struct cvt_case cs;
	struct cvt_samples smp;
};

static int set_channel(void *ctx, const char *name, struct cvt_error *err)
{
	int ch = cvt_channel_find(name);
	if (ch < 0)
		return cvt_error_unknown(err, "--channel", "channel", name, cvt_channel_names(), NULL);
	if (ch == 0)
		return cvt_error_set(err, "--channel: 't' is the time axis, not a signal");
	*(int *)ctx = ch;
	return 0;
}

static int parse_time(const char *opt, const char *text, double *out, struct cvt_error *err)
{
	if (cvt_parse_number(text, out) || *out < 0)
		return cvt_error_set(err, "%s '%s' must be a time in s, 0 or more", opt, text);
	return 0;
}

static int set_from(void *ctx, const char *text, struct cvt_error *err)
{
	return parse_time("--from", text, ctx, err);
}

static int set_to(void *ctx, const char *text, struct cvt_error *err)
{
	return parse_time("--to", text, ctx, err);
}

static int set_window(void *ctx, const char *text, struct cvt_error *err)
{
	return cvt_window_parse(text, ctx, err);
}

/* The interval against the case's t_end. */
static int check_interval(struct spectrum *x)
{
	double t_end = x->cs.start.t_end;
	if (isnan(x->t1))
		x->t1 = t_end;
	if (x->t1 > t_end * (1 + 1e-12))
		return cvt_cli_failf(CVT_EXIT_USAGE, "--to '%g' is after the end of the run (t_end = %g s)", x->t1, t_end);
	if (!(x->t0 < x->t1))
		return cvt_cli_failf(CVT_EXIT_USAGE, "--from '%g' must be before --to '%g'", x->t0, x->t1);
	return CVT_EXIT_OK;
}

/* Runs the case and packs the samples within [t0, t1] into one column;
 * *n receives their number. */
static int sample(struct spectrum *x, size_t *n)
{
	struct cvt_error err;
	int rc = cvt_case_collect(&x->cs, x->sets.v, x->sets.n, x->every, &x->channel, 1, &x->smp, &err);
	if (rc)
		return cvt_cli_fail(cvt_cli_case_status(rc), &err);
	double tol = 1e-9 * x->every;
	*n = 0;
	for (size_t k = 0; k < x->smp.n; k++) {
		double t = x->smp.v[2 * k];
		if (t >= x->t0 - tol && t <= x->t1 + tol)
			x->smp.v[(*n)++] = x->smp.v[2 * k + 1];
	}
	if (*n < MIN_SAMPLES)
		return cvt_cli_failf(CVT_EXIT_USAGE, "spectrum: [%g, %g] holds %zu samples at --every %g; it needs "
				     "%d or more", x->t0, x->t1, *n, x->every, MIN_SAMPLES);
	return CVT_EXIT_OK;
}

static int report(const struct spectrum *x, size_t n)
{
	struct cvt_error err;
	struct cvt_spectrum sp;
	if (cvt_spectrum_compute(x->smp.v, n, x->every, x->window, 0, &sp, &err))
		return cvt_cli_fail(CVT_EXIT_RUNTIME, &err);
	errno = 0;
	printf("freq_hz,amplitude\n");
	struct cvt_csv row = { 0 };
	int e = 0;
	for (size_t k = 0; k < sp.nbins && !e; k++)
		e = cvt_csv_write(&row, stdout, (double[2]){ (double)k * sp.df, sp.amp[k] }, 2);
	cvt_csv_free(&row);
	cvt_spectrum_free(&sp);
	if (e)
		errno = e;
	if (fflush(stdout) || ferror(stdout))
		return cvt_cli_failf(CVT_EXIT_RUNTIME, "spectrum: cannot write standard output: %s",
				     strerror(errno ? errno : EIO));
	return CVT_EXIT_OK;
}

static const struct cvt_command_spec spec = {
	.name = "spectrum",
	.synopsis = "[SCENARIO] [--channel CH] [--from T0] [--to T1]\n"
		    "[--window hann|none] [--every DT] [--set NAME=VALUE]...",
	.about = "Prints the amplitude spectrum of a channel (default twist) over [T0, T1]\n"
		 "(default the whole run) as CSV freq_hz,amplitude; a sine of amplitude A\n"
		 "shows as A at its frequency. Mean removed; Hann window by default.",
	.operand = "scenario",
	.max_operands = 1,
};

int cvt_cli_spectrum(int argc, char **argv)
{
	static struct spectrum x;
	memset(&x, 0, sizeof x);
	x.channel = cvt_channel_find("twist");
	x.t1 = NAN;
	x.every = 1e-3;
	x.window = CVT_WINDOW_HANN;
	const struct cvt_opt opts[] = {
		{ "channel", 0, CVT_OPT_CALL, "CH", "the channel (default twist)", &x.channel, set_channel },
		{ "from", 0, CVT_OPT_CALL, "T0", "start of the interval in s (default 0)", &x.t0, set_from },
		{ "to", 0, CVT_OPT_CALL, "T1", "end of the interval in s (default t_end)", &x.t1, set_to },
		{ "window", 0, CVT_OPT_CALL, "hann|none", "the window (default hann)", &x.window, set_window },
		{ "every", 0, CVT_OPT_EVERY, "DT", "sample interval in s (default 0.001)", &x.every, NULL },
		{ "set", 0, CVT_OPT_SET, "NAME=VALUE", "set a parameter; repeatable", &x.sets, NULL },
		CVT_OPT_END,
	};
	struct cvt_operands args;
	int status = cvt_options_parse(&spec, opts, argc, argv, &args);
	if (status != CVT_OPTIONS_GO)
		return status;
	status = cvt_cli_prepare(&x.cs, args.n ? args.v[0] : NULL, NULL, &x.sets, 0);
	size_t n = 0;
	if (!status)
		status = check_interval(&x);
	if (!status)
		status = sample(&x, &n);
	if (!status)
		status = report(&x, n);
	cvt_samples_free(&x.smp);
	cvt_case_free(&x.cs);
	return status;
}
