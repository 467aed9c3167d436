/*
 * The measured log's options (log_options.h).
 */
#include "cvtbench/cli/log_options.h"
#include "cvtbench/cli/cli.h"
#include "cvtbench/core/channels.h"
#include "cvtbench/lang/names.h"
#include "cvtbench/process/case.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

/* The model's time where channel name first goes above level (a light run
 * on a 1 ms grid, linear between its points); NAN: never. */
static double model_crossing(const struct cvt_case *c, const struct cvt_sets *sets, const char *name,
			     double level, struct cvt_error *err, int *failed)
{
	int ch = cvt_channel_find(name);
	struct cvt_samples smp;
	*failed = 0;
	if (cvt_case_collect(c, sets->v, sets->n, 1e-3, CVT_COLLECT_END, &ch, 1, &smp, err)) {
		cvt_samples_free(&smp);
		*failed = 1;
		return NAN;
	}
	double t = NAN;
	for (size_t k = 0; k < smp.n; k++) {
		const double *row = smp.v + k * (1 + smp.nch), *prev = row - (1 + smp.nch);
		if (row[1] > level) {
			t = k == 0 ? row[0] : prev[0] + (level - prev[1]) / (row[1] - prev[1]) * (row[0] - prev[0]);
			break;
		}
	}
	cvt_samples_free(&smp);
	return t;
}

static int align_launch(struct cvt_cli_log *l, const struct cvt_case *c, const struct cvt_sets *sets)
{
	struct cvt_log *log = &l->log;
	const char *what;
	double t_log = cvt_log_launch(log, &what);
	/* the model's same event: its throttle only where it has one */
	const struct cvt_channel_info *th = cvt_channel_table(NULL) + cvt_channel_find("throttle");
	if (!strcmp(what, "throttle") && th->applies && !th->applies(&c->start)) {
		what = "v_kmh";
		t_log = cvt_log_crossing(log, what, CVT_LOG_LAUNCH_LEVEL(what));
	}
	if (isnan(t_log))
		return cvt_cli_failf(CVT_EXIT_USAGE, "--align launch: '%s' has no launch (no throttle opening, "
				     "no speed above 0.5 km/h)", log->path);
	struct cvt_error err;
	int failed;
	double t_model = model_crossing(c, sets, what, CVT_LOG_LAUNCH_LEVEL(what), &err, &failed);
	if (failed)
		return cvt_cli_fail(CVT_EXIT_RUNTIME, &err);
	if (isnan(t_model))
		return cvt_cli_failf(CVT_EXIT_USAGE, "--align launch: the model never launches (%s never above %g)",
				     what, CVT_LOG_LAUNCH_LEVEL(what));
	log->offset = t_log - t_model;
	fprintf(stderr, "cvtbench: log: offset %.6g s (--align launch: %s above %g at %.6g s in the log, "
		"%.6g s in the model)\n", log->offset, !strcmp(what, "throttle") ? "throttle" : "speed",
		CVT_LOG_LAUNCH_LEVEL(what), t_log, t_model);
	return CVT_EXIT_OK;
}

int cvt_cli_log_load(struct cvt_cli_log *l, const struct cvt_case *c, const struct cvt_sets *sets)
{
	if (!l->path) {
		const char *which = l->map ? "--map" : l->offset ? "--log-offset" : l->align ? "--align" : NULL;
		if (which)
			return cvt_cli_failf(CVT_EXIT_USAGE, "%s goes with --log", which);
		return CVT_EXIT_OK;
	}
	if (l->offset && l->align)
		return cvt_cli_failf(CVT_EXIT_USAGE, "--log-offset or --align, not both");
	if (l->align && strcmp(l->align, "launch"))
		return cvt_cli_failf(CVT_EXIT_USAGE, "--align '%s': the only value is 'launch'", l->align);
	double offset = 0;
	if (l->offset && cvt_parse_number(l->offset, &offset))
		return cvt_cli_failf(CVT_EXIT_USAGE, "--log-offset '%s' is not a number of seconds", l->offset);
	struct cvt_log_options o = { l->map, c->start.rw };
	struct cvt_error err;
	if (cvt_log_read(&l->log, l->path, &o, &err))
		return cvt_cli_fail(CVT_EXIT_USAGE, &err);
	l->loaded = 1;
	fputs(l->log.notes, stderr);
	if (l->align)
		return align_launch(l, c, sets);
	if (l->offset) {
		l->log.offset = offset;
		fprintf(stderr, "cvtbench: log: offset %.6g s (--log-offset)\n", offset);
	} else {
		fprintf(stderr, "cvtbench: log: offset %.6g s (the log's first time)\n", l->log.offset);
	}
	return CVT_EXIT_OK;
}

void cvt_cli_log_free(struct cvt_cli_log *l)
{
	if (l->loaded)
		cvt_log_free(&l->log);
	l->loaded = 0;
}

const struct cvt_log_channel *cvt_cli_log_channel(const struct cvt_cli_log *l, const char *cmd,
						  const char *opt, const char *name)
{
	if (!l->loaded) {
		cvt_cli_failf(CVT_EXIT_USAGE, "%s: %s %s: a measured channel needs --log FILE", cmd, opt, name);
		return NULL;
	}
	const struct cvt_log *log = &l->log;
	const struct cvt_log_channel *ch = cvt_log_find(log, name);
	if (ch)
		return ch;
	const char *names[CVT_LOG_MAX_CHANNELS + 1];
	char shown[CVT_LOG_MAX_CHANNELS][40];
	for (size_t j = 0; j < log->nch; j++) {
		snprintf(shown[j], sizeof shown[j], "log.%s", log->ch[j].name);
		names[j] = shown[j];
	}
	names[log->nch] = NULL;
	struct cvt_error err;
	char lead[CVT_ERROR_MAX / 2];
	snprintf(lead, sizeof lead, "%s: %s: '%.200s' has no channel", cmd, opt, log->path);
	cvt_error_unknown_as(&err, lead, name, names, NULL);
	cvt_cli_fail(CVT_EXIT_USAGE, &err);
	return NULL;
}
