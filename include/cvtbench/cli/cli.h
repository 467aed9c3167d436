/*
 * Front-end plumbing shared by the subcommands: the dispatch table's row
 * type, the subcommand entry points, and helpers for messages and exit
 * status. Only front ends include this; the core never prints.
 */
#ifndef CVTBENCH_CLI_H
#define CVTBENCH_CLI_H

#include "cvtbench/core/error.h"
#include "cvtbench/core/params.h"

enum { CVT_EXIT_OK = 0, CVT_EXIT_RUNTIME = 1, CVT_EXIT_USAGE = 2 };

struct cvt_subcommand {
	const char *name;
	int (*fn)(int argc, char **argv);
	const char *help;
};

/* `cvtbench` with no arguments (the workbench, or the default run). */
int cvt_cli_default(int argc, char **argv);
int cvt_cli_run(int argc, char **argv);
int cvt_cli_geometry(int argc, char **argv);
int cvt_cli_params(int argc, char **argv);
int cvt_cli_check(int argc, char **argv);
struct cvt_diags;
/* Prints scenario diagnostics to stderr, one line each (src/cli/cli_check.c). */
void cvt_cli_print_diags(const struct cvt_diags *d);
int cvt_cli_sweep(int argc, char **argv);
/* sweep --merge SHARD...: argv as cvt_cli_sweep's (src/cli/cli_sweep_merge.c). */
int cvt_cli_sweep_merge(int argc, char **argv);
int cvt_cli_spectrum(int argc, char **argv);
int cvt_cli_tui(int argc, char **argv);
int cvt_cli_plot(int argc, char **argv);
int cvt_cli_scenarios(int argc, char **argv);
/* CLI-ENTRY-POINTS: helpers declare theirs above this line */

/* Flushes stdout; on failure prints "cannot write standard output: REASON"
 * and returns 1, else 0. Every command that prints ends with it. */
int cvt_cli_flush_stdout(void);

/* Prints "cvtbench: MESSAGE\n" to stderr and returns status. */
int cvt_cli_fail(int status, const struct cvt_error *err);
int cvt_cli_failf(int status, const char *fmt, ...) CVT_PRINTF(2, 3);

#endif
