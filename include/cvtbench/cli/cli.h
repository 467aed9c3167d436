/*
 * Front-end plumbing shared by the subcommands: the dispatch table's row
 * type, the subcommand entry points, exit statuses by name, and helpers for
 * messages. Only front ends include this; the core never prints.
 *
 * Each subcommand's main reads parse (options.h) -> prepare the case
 * (case.h, diagnostics printed by diagnostics.h) -> run -> report.
 */
#ifndef CVTBENCH_CLI_H
#define CVTBENCH_CLI_H

#include "cvtbench/core/error.h"
#include "cvtbench/core/params.h"

/* Exit statuses. A signal that ends a command is 128 + its number. */
enum {
	CVT_EXIT_OK = 0,
	CVT_EXIT_RUNTIME = 1,   /* the run or a write failed */
	CVT_EXIT_USAGE = 2,     /* bad input: nothing ran, nothing written */
};

struct cvt_subcommand {
	const char *name;
	int (*fn)(int argc, char **argv);
	const char *help;
};

/* `cvtbench [WORKBENCH OPTIONS] [SCENARIO]`: the workbench (cli_tui.c). */
int cvt_cli_default(int argc, char **argv);
int cvt_cli_run(int argc, char **argv);
int cvt_cli_geometry(int argc, char **argv);
int cvt_cli_params(int argc, char **argv);
int cvt_cli_check(int argc, char **argv);
int cvt_cli_sweep(int argc, char **argv);
/* sweep --merge SHARD...: argv as cvt_cli_sweep's (src/cli/cli_sweep_merge.c). */
int cvt_cli_sweep_merge(int argc, char **argv);
int cvt_cli_spectrum(int argc, char **argv);
int cvt_cli_tui(int argc, char **argv);
int cvt_cli_plot(int argc, char **argv);
int cvt_cli_scenarios(int argc, char **argv);
int cvt_cli_compare(int argc, char **argv);
int cvt_cli_fit(int argc, char **argv);
/* CLI-ENTRY-POINTS: helpers declare theirs above this line */

/* Flushes stdout; on failure prints "cannot write standard output: REASON"
 * and returns CVT_EXIT_RUNTIME, else CVT_EXIT_OK. Every command that
 * prints ends with it. */
int cvt_cli_flush_stdout(void);

/* Prints "cvtbench: MESSAGE\n" to stderr and returns status. */
int cvt_cli_fail(int status, const struct cvt_error *err);
int cvt_cli_failf(int status, const char *fmt, ...) CVT_PRINTF(2, 3);

struct cvt_case;
struct cvt_sets;
/* cvt_case_prepare (case.h) with the --set options, every error printed
 * (diagnostics.h). Returns CVT_EXIT_OK, or CVT_EXIT_USAGE after the
 * errors; free c with cvt_case_free either way. */
int cvt_cli_prepare(struct cvt_case *c, const char *path, const struct cvt_params *base,
		    const struct cvt_sets *sets, unsigned flags);

/* The exit status for a cvt_case_run result (case.h). */
int cvt_cli_case_status(int case_rc);

#endif
