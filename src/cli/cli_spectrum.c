/*
 * cvtbench spectrum: the amplitude spectrum of one channel of a run over
 * [T0, T1], as CSV freq_hz,amplitude (spectrum.h: mean removed, Hann or no
 * window, a unit sine gives 1). Samples are taken every DT (default 1 ms)
 * from the solver's dense output.
 */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cvtbench/analysis/spectrum.h"
#include "cvtbench/cli/cli.h"
#include "cvtbench/cli/log_options.h"
#include "cvtbench/cli/options.h"
#include "cvtbench/core/channels.h"
#include "cvtbench/core/numfmt.h"
#include "cvtbench/lang/names.h"
#include "cvtbench/process/case.h"
#include "cvtbench/process/csv.h"
#include "cvtbench/process/logscore.h"

/* Fewer samples give a window that is mostly its own edges. */
#define MIN_SAMPLES 8

struct spectrum {
	struct cvt_sets sets;
	int channel;
	const char *measured;  /* --channel log.CH: the log's CH, or NULL */
	struct cvt_cli_log log;
	double t0, t1, every;
	int every_given;
	enum cvt_window window;
	struct cvt_case cs;
	struct cvt_samples smp;
};

static int set_channel(void *ctx, const char *name, struct cvt_error *err)
{
	struct spectrum *x = ctx;
	x->measured = NULL;
	if (!strncmp(name, "log.", 4) && name[4]) {
		/* the log's channel: checked against the log once it is read */
		x->measured = name;
		return 0;
	}
	int ch = cvt_channel_find(name);
	if (ch < 0)
		return cvt_error_unknown(err, "--channel", "channel", name, cvt_channel_names(), NULL);
	if (ch == 0)
		return cvt_error_set(err, "--channel: 't' is the time axis, not a signal");
	x->channel = ch;
	return 0;
}

static int set_every(void *ctx, const char *text, struct cvt_error *err)
{
	struct spectrum *x = ctx;
	x->every_given = 1;
	return cvt_parse_every(text, &x->every, err);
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
	if (x->measured && x->log.log.n) {
		/* a measured channel's interval ends where the log or the run does */
		const struct cvt_log *log = &x->log.log;
		double last = log->t[log->n - 1] - log->offset;
		t_end = last < t_end ? last : t_end;
	}
	if (isnan(x->t1))
		x->t1 = t_end;
	if (x->t1 > t_end * (1 + 1e-12))
		return cvt_cli_failf(CVT_EXIT_USAGE, "--to '%s' is after the end of the run (t_end = %s s)",
				     cvt_num(x->t1).s, cvt_num(t_end).s);
	if (!(x->t0 < x->t1))
		return cvt_cli_failf(CVT_EXIT_USAGE, "--from '%s' must be before --to '%s'", cvt_num(x->t0).s,
				     cvt_num(x->t1).s);
	return CVT_EXIT_OK;
}

/* Runs the case and packs the samples within [t0, t1] into one column;
 * *n receives their number. */
/* The log's channel resampled every DT over [t0, t1] (linear between its
 * samples, cvt_log_value_at): a spectrum needs evenly spaced samples, so
 * a gap wider than the log's own nearness is refused at its time. */
static int sample_log(struct spectrum *x, size_t *n)
{
	const struct cvt_log *log = &x->log.log;
	const struct cvt_log_channel *ch = cvt_log_find(log, x->measured);
	double near = cvt_log_near(log, ch);
	size_t m = (size_t)floor((x->t1 - x->t0) / x->every * (1 + 1e-12)) + 1;
	free(x->smp.v);
	x->smp.v = malloc(m * sizeof *x->smp.v);
	if (!x->smp.v)
		return cvt_cli_failf(CVT_EXIT_RUNTIME, "spectrum: out of memory");
	for (*n = 0; *n < m; (*n)++) {
		double t = x->t0 + (double)*n * x->every;
		double v = cvt_log_value_at(log, ch, t, near);
		if (isnan(v))
			return cvt_cli_failf(CVT_EXIT_USAGE, "spectrum: --channel %s: '%s' has no sample near t = %s s "
					     "(the model's time; a spectrum needs the channel all through [%s, %s])",
					     x->measured, log->path, cvt_num(t).s, cvt_num(x->t0).s, cvt_num(x->t1).s);
		x->smp.v[*n] = v;
	}
	if (*n < MIN_SAMPLES)
		return cvt_cli_failf(CVT_EXIT_USAGE, "spectrum: [%s, %s] holds %zu samples at --every %s; it needs "
				     "%d or more", cvt_num(x->t0).s, cvt_num(x->t1).s, *n, cvt_num(x->every).s,
				     MIN_SAMPLES);
	return CVT_EXIT_OK;
}

/* --channel log.CH: the log must have CH; --every defaults to its mean
 * spacing (finer only interpolates between its samples). */
static int bind_log(struct spectrum *x)
{
	if (!x->measured)
		return CVT_EXIT_OK;
	const struct cvt_log *log = &x->log.log;
	const struct cvt_log_channel *ch = cvt_cli_log_channel(&x->log, "spectrum", "--channel", x->measured);
	if (!ch)
		return CVT_EXIT_USAGE;
	if (!x->every_given) {
		double near = cvt_log_near(log, ch);
		if (!(near > 0))
			return cvt_cli_failf(CVT_EXIT_USAGE, "spectrum: --channel %s: '%s' has fewer than two samples of it",
					     x->measured, log->path);
		x->every = near / 1.5;
	}
	return CVT_EXIT_OK;
}

static int sample(struct spectrum *x, size_t *n)
{
	if (x->measured)
		return sample_log(x, n);
	struct cvt_error err;
	int rc = cvt_case_collect(&x->cs, x->sets.v, x->sets.n, x->every, 0, &x->channel, 1, &x->smp, &err);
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
		return cvt_cli_failf(CVT_EXIT_USAGE, "spectrum: [%s, %s] holds %zu samples at --every %s; it needs "
				     "%d or more", cvt_num(x->t0).s, cvt_num(x->t1).s, *n, cvt_num(x->every).s,
				     MIN_SAMPLES);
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
	.synopsis = "[SCENARIO] [--channel CH|log.CH] [--from T0] [--to T1]\n"
		    "[--window hann|none] [--every DT] [--set NAME=VALUE]...\n"
		    "[--log FILE [--map CH=COLUMN[:UNIT],...] [--log-offset T|--align launch]]",
	.about = "Prints the amplitude spectrum of a channel (default twist) over [T0, T1]\n"
		 "(default the whole run) as CSV freq_hz,amplitude; a sine of amplitude A\n"
		 "shows as A at its frequency. Mean removed; Hann window by default.\n"
		 "--channel log.CH (with --log): the measured channel, resampled linearly every DT\n"
		 "(default: its mean spacing) over the part of [T0, T1] the log covers.",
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
		{ "channel", 0, CVT_OPT_CALL, "CH", "the channel (default twist; log.CH: the log's)", &x, set_channel },
		{ "from", 0, CVT_OPT_CALL, "T0", "start of the interval in s (default 0)", &x.t0, set_from },
		{ "to", 0, CVT_OPT_CALL, "T1", "end of the interval in s (default t_end)", &x.t1, set_to },
		{ "window", 0, CVT_OPT_CALL, "hann|none", "the window (default hann)", &x.window, set_window },
		{ "every", 0, CVT_OPT_CALL, "DT", "sample interval in s (default 0.001; log.CH: the log's)", &x, set_every },
		{ "set", 0, CVT_OPT_SET, "NAME=VALUE", "set a parameter; repeatable", &x.sets, NULL },
		CVT_CLI_LOG_OPTIONS(x.log),
		CVT_OPT_END,
	};
	struct cvt_operands args;
	int status = cvt_options_parse(&spec, opts, argc, argv, &args);
	if (status != CVT_OPTIONS_GO)
		return status;
	status = cvt_cli_prepare(&x.cs, args.n ? args.v[0] : NULL, NULL, &x.sets, 0);
	size_t n = 0;
	if (!status)
		status = cvt_cli_log_load(&x.log, &x.cs, &x.sets);
	if (!status)
		status = bind_log(&x);
	if (!status)
		status = check_interval(&x);
	if (!status)
		status = sample(&x, &n);
	if (!status)
		status = report(&x, n);
	cvt_samples_free(&x.smp);
	cvt_cli_log_free(&x.log);
	cvt_case_free(&x.cs);
	return status;
}
