/*
 * The measured log's options (log_options.h).
 */
#include "cvtbench/cli/log_options.h"
#include "cvtbench/cli/cli.h"
#include "cvtbench/core/channels.h"
#include "cvtbench/lang/names.h"
#include "cvtbench/process/case.h"
#include "cvtbench/process/logscore.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

static int align_launch(struct cvt_cli_log *l, const struct cvt_case *c, const struct cvt_sets *sets)
{
	struct cvt_error err;
	char note[256];
	int failed;
	if (cvt_log_align_launch(&l->log, c, sets->v, sets->n, note, sizeof note, &failed, &err)) {
		/* the CLI's option is --align */
		if (!failed && !strncmp(err.msg, "align launch", 12))
			return cvt_cli_failf(CVT_EXIT_USAGE, "--%s", err.msg);
		return cvt_cli_fail(failed ? CVT_EXIT_RUNTIME : CVT_EXIT_USAGE, &err);
	}
	fprintf(stderr, "cvtbench: log: %s\n", note);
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
