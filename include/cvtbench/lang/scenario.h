/*
 * Scenario files (man cvtbench-scenario(5)): a file of commands of the one
 * language (command.h), loaded with its includes, validated as a whole, then
 * played on a sim by a player that headless runs and the workbench share.
 *
 * Order. The commands of a scenario are kept in playing order: commands
 * without `at` in file order (includes expanded where they stand), then the
 * `at` commands stably sorted by time (same time: file order). Commands at
 * time 0 (no `at`, or `at 0`) make the run's starting point: their parameter
 * settings, then the caller's overrides (`--set`), give the parameters the
 * sim is created with (cvt_scenario_validate's `initial`).
 *
 * Life cycle (front ends do the first three through cvt_case_prepare,
 * process/case.h, and print with cvt_diags_print, process/diagnostics.h):
 *   cvt_scenario_load_file(&sc, path, &diags)         parse, expand includes
 *   cvt_scenario_validate(&sc, NULL, sets, n, &p, &diags)   check everything
 *   if diags.n: print them (sorted), exit 2, nothing ran
 *   cvt_sim_create(&sim, &p, ...); add samplers
 *   cvt_player_start(&pl, &sc, sim, NULL, NULL, &err)
 *   cvt_player_run(&pl, &err)                 (headless: to t_end, flush)
 *   or, per frame: cvt_player_advance(&pl, t_frame, 0, &err)   (workbench)
 *   cvt_scenario_free(&sc); cvt_diags_free(&diags)
 *
 * Files: read whole; lines up to CVT_LINE_MAX bytes (CRLF accepted); NUL
 * bytes make a file "not a text file"; only regular files (and `-`, standard
 * input, at the top) are read; include paths are relative to the including
 * file's folder (the working folder for standard input and strings); a file
 * including itself, directly or not, is an error.
 */
#ifndef CVTBENCH_SCENARIO_H
#define CVTBENCH_SCENARIO_H

#include <stddef.h>
#include "cvtbench/lang/command.h"
#include "cvtbench/core/params.h"

struct cvt_sim;

#define CVT_INCLUDE_DEPTH 32         /* nesting limit of include */
#define CVT_SCENARIO_MAX_BYTES (16L << 20)
#define CVT_DIAGS_MAX 200            /* a file's errors stop being collected here */

/* One error. file NULL: not from a file (an override); line/col 0: none. */
struct cvt_diag {
	const char *file;    /* owned by the scenario that produced it */
	int line, col;
	char msg[CVT_ERROR_MAX];
};

/* Errors collected in the order they were found. Zero-initialise. */
struct cvt_diags {
	struct cvt_diag *v;
	size_t n, cap;
	int truncated;       /* more than CVT_DIAGS_MAX were found */
};

void cvt_diags_free(struct cvt_diags *d);
/* "FILE:LINE:COL: error: MSG" (or "FILE: error: MSG", or "MSG" without a
 * file). Returns the length it needs, like snprintf. */
size_t cvt_diag_format(const struct cvt_diag *diag, char *buf, size_t size);

/* Sorts stably by file (in order of first appearance) then line and column,
 * so parse and validation errors read top to bottom. */
void cvt_diags_sort(struct cvt_diags *d);

struct cvt_scenario {
	char *name;                  /* the top file as given; "<stdin>" for - */
	struct cvt_command *cmds;    /* playing order (see above) */
	size_t n;
	size_t n_start;              /* cmds[0 .. n_start) are at time 0 */
	char **files;                /* every file name read (owned); commands'
					and diags' `file` point here */
	size_t nfiles;
	int end_broken;              /* an `end`/t_end line failed to parse */
};

/* flags */
#define CVT_SCENARIO_NO_INCLUDE 1u   /* `include` is an error (fuzzing) */

/*
 * Loads a file ("-": standard input) and its includes. Returns 0, or -1
 * when errors were added to d (sc then holds the commands that parsed and
 * must not be run). sc must be released with cvt_scenario_free either way.
 */
int cvt_scenario_load_file(struct cvt_scenario *sc, const char *path,
			   struct cvt_diags *d);
/* The same from memory: `name` labels the diagnostics, `dir` is the folder
 * includes are relative to (NULL: the working folder). */
int cvt_scenario_load_string(struct cvt_scenario *sc, const char *name,
			     const char *text, size_t len, const char *dir,
			     unsigned flags, struct cvt_diags *d);
void cvt_scenario_free(struct cvt_scenario *sc);

/*
 * Checks everything that can be checked before running, without a sim:
 * the time-0 block against base (defaults when NULL) then the overrides
 * ("NAME=VALUE", as --set), cross-parameter constraints, then every `at`
 * command in time order against the parameters it will meet (relative
 * values resolved, ranges and constraints, ratio targets against the
 * geometry), and `at` times beyond t_end. Errors are added to d; returns 0
 * when none were added. `initial` (may be NULL) receives the parameters to
 * create the sim with.
 */
int cvt_scenario_validate(const struct cvt_scenario *sc, const struct cvt_params *base,
			  const char *const *overrides, size_t noverrides,
			  struct cvt_params *initial, struct cvt_diags *d);

/* validate flags */
#define CVT_VALIDATE_NO_START_CROSS 1u  /* do not check the cross-parameter
					   constraints of the start (a sweep whose
					   axes vary such a parameter checks them
					   at each point) */

/* cvt_scenario_validate with flags. */
int cvt_scenario_validate_flags(const struct cvt_scenario *sc, const struct cvt_params *base,
				const char *const *overrides, size_t noverrides, unsigned flags,
				struct cvt_params *initial, struct cvt_diags *d);

/* Plays a scenario on a sim, command by command at their exact times. */
struct cvt_player {
	const struct cvt_scenario *sc;
	struct cvt_exec ex;          /* sim + front end */
	size_t next;                 /* index of the next command to run */
};

/*
 * Starts playing sc on sim, which must be at t = 0 and made from
 * cvt_scenario_validate's `initial` parameters: runs the time-0 commands
 * that act on the sim (ratio commands) and, when ops is given, the display
 * commands (otherwise they are skipped: headless). Time-0 parameter
 * settings are skipped: they are in the sim's parameters already.
 */
int cvt_player_start(struct cvt_player *pl, const struct cvt_scenario *sc,
		     struct cvt_sim *sim, const struct cvt_command_ops *ops,
		     void *ctx, struct cvt_error *err);

/* Time of the next command to run; INFINITY when none is left. */
double cvt_player_next_time(const struct cvt_player *pl);

/* Runs every command due at or before the sim's current time. On an error
 * (its message prefixed "FILE:LINE:COL: ") the command is skipped, the
 * rest stay queued. */
int cvt_player_apply_due(struct cvt_player *pl, struct cvt_error *err);
/* *p (the parameters now) as the scenario's parameter commands due up to
 * t leave them; -1 when some other model command is due (its effect is the
 * sim's to know). */
int cvt_player_params_at(const struct cvt_player *pl, double t, struct cvt_params *p);

/*
 * Advances the sim to t, stopping exactly at each command time on the way
 * and running the commands there; stop_exactly as cvt_sim_advance. Keeps
 * the sim's next stop at the next command time so frame-by-frame and
 * command-to-command playing take the same steps.
 */
int cvt_player_advance(struct cvt_player *pl, double t, int stop_exactly,
		       struct cvt_error *err);

/* The headless run: cvt_player_advance to the sim's t_end exactly, flush. */
int cvt_player_run(struct cvt_player *pl, struct cvt_error *err);

#endif
