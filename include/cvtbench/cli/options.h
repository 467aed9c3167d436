/*
 * The subcommands' option layer (in the spirit of git's parse-options): a
 * subcommand describes its options in a table, and one parser reads them,
 * one printer writes its --help, and every message about a bad option is
 * worded here.
 *
 * Syntax accepted: `--name VALUE`, `--name=VALUE`, a unique prefix of a long
 * name (`--sum`), `-x VALUE`, `-xVALUE`, options and operands in any order,
 * `--` ends the options, a lone `-` is an operand (standard input).
 * `--help` and `-h` print the generated help to stdout.
 *
 * Messages (stderr, "cvtbench: " first, exit status CVT_EXIT_USAGE):
 *   NAME: unknown option '--x' (see 'cvtbench NAME --help')
 *   NAME: option '--every' needs a value
 *   NAME: option '--summary' takes no value
 *   NAME: more than 256 --set options
 *   --every '0' must be a number of seconds in [1e-06, 1e+06]
 *   NAME: unexpected argument 'b.scn' (one scenario at most)
 */
#ifndef CVTBENCH_OPTIONS_H
#define CVTBENCH_OPTIONS_H

#include <stddef.h>
#include <stdio.h>
#include "cvtbench/core/error.h"

#define CVT_MAX_SETS 256

/* The --set NAME=VALUE options of a command line, in order (argv strings). */
struct cvt_sets {
	const char *v[CVT_MAX_SETS];
	size_t n;
};

enum cvt_opt_kind {
	CVT_OPT_FLAG,     /* int *dest = 1 */
	CVT_OPT_STRING,   /* const char **dest = value (the last one given wins) */
	CVT_OPT_SET,      /* struct cvt_sets *dest: appended */
	CVT_OPT_EVERY,    /* double *dest: a sample interval in [1e-6, 1e6] s */
	CVT_OPT_CALL,     /* call(dest, value, err); a failure is bad input */
	CVT_OPT_MAYBE,    /* call(dest, value or NULL, err): a value only as --name=VALUE */
};

struct cvt_opt {
	const char *name;        /* long name without "--" */
	char short_name;         /* 0: none */
	enum cvt_opt_kind kind;
	const char *value_name;  /* in the help ("FILE"); NULL for flags */
	const char *help;        /* one line; "\n" continues it indented */
	void *dest;
	/* CVT_OPT_CALL (and flags given a callback): err's message is printed
	 * with "cvtbench: " in front */
	int (*call)(void *dest, const char *value, struct cvt_error *err);
};

#define CVT_OPT_END { NULL, 0, CVT_OPT_FLAG, NULL, NULL, NULL, NULL }

struct cvt_command_spec {
	const char *name;        /* "run" */
	const char *synopsis;    /* after "usage: cvtbench NAME "; "\n" starts another line */
	const char *about;       /* what it does, before the options */
	const char *notes;       /* after the options; may be NULL */
	const char *operand;     /* "scenario": what an operand is; NULL: none taken */
	int max_operands;        /* -1: any number */
};

/* Operands in order (argv strings). */
struct cvt_operands {
	char **v;
	int n;
};

/* cvt_options_parse's "go on" value; anything else is an exit status. */
#define CVT_OPTIONS_GO (-1)

/*
 * Parses argv[1..argc) (argv[0] is the subcommand name) against spec and
 * its options (a table ended by CVT_OPT_END) into their destinations and
 * operands (which points into a static
 * array of argc entries, valid until the next call). Returns CVT_OPTIONS_GO,
 * or the status to exit with: 0 after --help (or 1 when stdout failed), or
 * CVT_EXIT_USAGE after printing why.
 */
int cvt_options_parse(const struct cvt_command_spec *spec, const struct cvt_opt *opts,
		      int argc, char **argv, struct cvt_operands *operands);

/* Writes the help generated from spec and opts. */
void cvt_options_help(const struct cvt_command_spec *spec, const struct cvt_opt *opts, FILE *out);

/* A sample interval: a number of seconds in [1e-6, 1e6], else the one
 * message of every --every. */
int cvt_parse_every(const char *text, double *every, struct cvt_error *err);

/* A number of worker processes (--jobs): a whole number in [1, 1024], else
 * the one message of every --jobs. */
int cvt_parse_jobs(const char *text, int *jobs, struct cvt_error *err);

#endif
