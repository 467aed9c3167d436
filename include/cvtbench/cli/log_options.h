/*
 * The measured log's options, the same in every command that takes one
 * (run, plot, compare): --log FILE, --map CH=COLUMN[:UNIT],...,
 * --log-offset T, --align launch. Loading prints which column became which
 * channel and which offset was used, on stderr.
 */
#ifndef CVTBENCH_LOG_OPTIONS_H
#define CVTBENCH_LOG_OPTIONS_H

#include "cvtbench/cli/options.h"
#include "cvtbench/process/logfile.h"

struct cvt_case;

struct cvt_cli_log {
	const char *path, *map, *offset, *align;
	struct cvt_log log;
	int loaded;
};

#define CVT_CLI_LOG_OPTIONS(l) \
	{ "log", 0, CVT_OPT_STRING, "FILE", "a measured log (CSV) to hold the model against", &(l).path, NULL }, \
	{ "map", 0, CVT_OPT_STRING, "CH=COLUMN[:UNIT],...", "the log's columns for channels (t: its time)", \
	  &(l).map, NULL }, \
	{ "log-offset", 0, CVT_OPT_STRING, "T", "the log's time that is the model's t = 0 (default: its first)", \
	  &(l).offset, NULL }, \
	{ "align", 0, CVT_OPT_STRING, "launch", "match the log's launch (throttle opening, else speed\n" \
	  "leaving 0.5 km/h) to the model's (costs one more run)", &(l).align, NULL }

/* Reads the log for case c (its wheel radius) with the --set options, its
 * offset decided; prints the notes. Returns CVT_EXIT_OK (also without
 * --log), or CVT_EXIT_USAGE after the message (options without --log, a
 * bad log). */
int cvt_cli_log_load(struct cvt_cli_log *l, const struct cvt_case *c, const struct cvt_sets *sets);
void cvt_cli_log_free(struct cvt_cli_log *l);

/* The loaded log's channel name (log.CH or CH) for command cmd's option
 * opt, or NULL after the message (no --log; the log has no such channel:
 * the ones it has, did you mean). */
const struct cvt_log_channel *cvt_cli_log_channel(const struct cvt_cli_log *l, const char *cmd,
						  const char *opt, const char *name);

#endif
