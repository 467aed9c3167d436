/*
 * The one command language (man cvtbench-scenario(5)): scenario files, the
 * workbench prompt and key bindings all go through cvt_command_parse and
 * cvt_command_exec. There is no other parser and no other executor.
 *
 * The commands, their arguments, where each may appear, its completion,
 * usage and help are the rows of commands.def (the one list); `at T
 * COMMAND` (a command at simulation time T) is syntax, not a row.
 *
 * Lexical rules: words are separated by blanks (space, tab, CR, VT, FF); a
 * `#` at the start of a word starts a comment; a word may be double-quoted
 * ("my file.scn", with \" and \\ escapes). Columns are 1-based byte offsets.
 *
 * Scope. Every row says where the command may appear (commands.def):
 *   - model commands run everywhere; `include` only in files;
 *   - display commands are accepted in files too, so a scenario or the
 *     workbench's init file can set up its view; headless runs ignore
 *     them; they cannot be timed;
 *   - live commands work only in the workbench (prompt and keys); in a
 *     file they are the error "'pause' works only in the workbench".
 * Timing: only rows of scope MODEL can follow `at`, and `set t_end` cannot
 * (the run length is fixed when a run starts).
 *
 * Memory: a parsed struct cvt_command owns one heap block holding its string
 * arguments; release it with cvt_command_clear. Copying the struct by value
 * moves that ownership (arrays of commands may be sorted by value).
 */
#ifndef CVTBENCH_COMMAND_H
#define CVTBENCH_COMMAND_H

#include <stddef.h>
#include "cvtbench/core/error.h"
#include "cvtbench/core/params.h"

struct cvt_sim;

#define CVT_LINE_MAX 4096         /* bytes of one line, without its end */
#define CVT_COMMAND_MAX_ARGS 32   /* string arguments of one command */
#define CVT_SPEED_MIN 0.1         /* workbench speed factor range */
#define CVT_SPEED_MAX 1000.0
#define CVT_WINDOW_MAX 3600.0     /* chart window, s */

enum cvt_command_kind {
#define CVT_MODEL(KIND, ...) CVT_CMD_##KIND,
#define CVT_FRONT(KIND, ...) CVT_CMD_##KIND,
#include "cvtbench/lang/commands.def"
#undef CVT_MODEL
#undef CVT_FRONT
	CVT_CMD_COUNT
};

/* How a number applies to the current value: =X (or X), +X, -X, *X, /X. */
enum cvt_set_op { CVT_OP_ABS, CVT_OP_ADD, CVT_OP_SUB, CVT_OP_MUL, CVT_OP_DIV };

/* on|off|toggle; for `scale`, ON is auto and OFF is fixed. */
enum cvt_switch { CVT_SWITCH_ON, CVT_SWITCH_OFF, CVT_SWITCH_TOGGLE };

/* Where a line comes from: decides which commands are allowed. */
enum cvt_origin {
	CVT_ORIGIN_FILE,    /* scenario file, init file, stdin */
	CVT_ORIGIN_PROMPT,  /* the workbench prompt and key bindings */
};

/* scope flags of a table row (commands.def's scope column) */
#define CVT_SCOPE_FILE   1u   /* allowed in files */
#define CVT_SCOPE_PROMPT 2u   /* allowed at the prompt and in bindings */
#define CVT_SCOPE_TIMED  4u   /* may follow `at` */
#define CVT_SCOPE_FRONT  8u   /* executed by the front end (ops), not the sim */
#define CVT_SCOPE_VIEW  16u   /* only looks or leaves (scope LOOK): answers with a
				 view, changes no state */

/* Key codes of `bind`: printable ASCII (including ' ') is itself, Ctrl-A..Z
 * is 1..26 (<C-a>), named keys are CVT_KEY_NAMED + k in this order. */
#define CVT_KEY_NAMED 0x100
enum cvt_named_key {
	CVT_KEY_UP = CVT_KEY_NAMED, CVT_KEY_DOWN, CVT_KEY_LEFT, CVT_KEY_RIGHT,
	CVT_KEY_ENTER, CVT_KEY_TAB, CVT_KEY_ESC, CVT_KEY_BACKSPACE,
	CVT_KEY_HOME, CVT_KEY_END, CVT_KEY_PAGEUP, CVT_KEY_PAGEDOWN,
	CVT_KEY_INSERT, CVT_KEY_DELETE,
	CVT_KEY_F1, CVT_KEY_F2, CVT_KEY_F3, CVT_KEY_F4, CVT_KEY_F5, CVT_KEY_F6,
	CVT_KEY_F7, CVT_KEY_F8, CVT_KEY_F9, CVT_KEY_F10, CVT_KEY_F11, CVT_KEY_F12,
	CVT_KEY_LIMIT
};

struct cvt_command {
	enum cvt_command_kind kind;
	/* set, load, end: the parameter row (load and end use `load`, `t_end`) */
	const struct cvt_param_info *param;
	enum cvt_set_op op;       /* set, speed */
	double value;             /* set/load/end (user units; word index),
				     ratio, window, speed; layout: 0 = next, else N */
	enum cvt_switch sw;       /* scale, braille, record, pause (resume: OFF) */
	int key;                  /* bind: key code (see above) */
	int timed;                /* has `at` */
	double at;                /* the `at` time, s (0 when not timed) */
	/*
	 * String arguments, pointing into `strings`:
	 *   include/save/csv: argv[0] the path as written (unquoted);
	 *   chart: the channel names; help: argv[0] topic (argc 0: none);
	 *   bind: argv[0] the canonical key name ("<Up>", "a"), argv[1] the
	 *   bound command's text exactly as written.
	 */
	int argc;
	const char *argv[CVT_COMMAND_MAX_ARGS];
	char *strings;            /* owned block, NULL when argc == 0 */
	/* source: file (not owned, NULL outside files), line and column of the
	 * command word (of `at` for timed commands), 1-based */
	const char *file;
	int line, col;
	int arg_col;              /* column of the value (set, load, end, ratio)
				     or path (include), 0 if none */
	int time_col;             /* column of the `at` time, 0 if untimed */
};

/* How a row's arguments are read (commands.def's args column). */
enum cvt_args_spec {
	CVT_ARGS_NONE,        /* no arguments */
	CVT_ARGS_SET,         /* NAME VALUE */
	CVT_ARGS_NUMBER,      /* one number (ratio, end, window) */
	CVT_ARGS_WORD,        /* one of `words` (or of its parameter's words) */
	CVT_ARGS_OPT_WORD,    /* optional one of `words` (pause) */
	CVT_ARGS_LAYOUT,      /* next | N */
	CVT_ARGS_SPEED,       /* X | *X | /X */
	CVT_ARGS_PATH,        /* one path */
	CVT_ARGS_CHANNELS,    /* one or more channel names */
	CVT_ARGS_TOPIC,       /* optional word */
	CVT_ARGS_BIND,        /* KEY COMMAND... */
	CVT_ARGS_PARAMS,      /* zero or more parameter names (show) */
	CVT_ARGS_POINTS,      /* one or more RPM:NM points (engine_curve, engine_drag) */
	CVT_ARGS_LOGFILE,     /* PATH [offset T | align launch] (logfile) */
};

/* What completes a row's arguments (commands.def's complete column). */
enum cvt_complete {
	CVT_COMPLETE_NONE,         /* nothing (numbers, points) */
	CVT_COMPLETE_WORDS,        /* the first: `words`, or its parameter's words */
	CVT_COMPLETE_PARAM_VALUE,  /* a parameter's name, then its words (set) */
	CVT_COMPLETE_PARAMS,       /* parameter names, each of them (show) */
	CVT_COMPLETE_CHANNELS,     /* channel names, each of them (chart) */
	CVT_COMPLETE_TOPIC,        /* a command or parameter name (help) */
	CVT_COMPLETE_LAYOUT,       /* `words`, then the front end's layout numbers */
	CVT_COMPLETE_BIND,         /* after the key: a command line */
	CVT_COMPLETE_FILE,         /* file names */
	CVT_COMPLETE_FILE_WORDS,   /* `words`, and file names (logfile FILE|off) */
};

/* An option word after a command's first argument (logfile FILE offset T):
 * the words its value takes, NULL-terminated (NULL: a number, named arg in
 * the usage and described by what). */
struct cvt_command_option {
	const char *name;
	const char *const *values;
	const char *arg;
	const char *what;
};

/* A row of the command table (a row of commands.def). */
struct cvt_command_info {
	const char *name;
	enum cvt_command_kind kind;
	enum cvt_args_spec args;
	const char *const *words;   /* CVT_ARGS_WORD, _OPT_WORD, _LAYOUT; NULL-terminated */
	/* options after the first argument; ends with a NULL name (NULL: none) */
	const struct cvt_command_option *options;
	const char *param;          /* the parameter it sets (load, end), else NULL */
	enum cvt_complete complete;
	unsigned scope;             /* CVT_SCOPE_* */
	int hint;                   /* place on the workbench's hint line, 0: none */
	const char *usage;          /* "set NAME VALUE" */
	const char *help;           /* one line */
};

/* The table, in the man page's order (row k has kind k); *n receives its length. */
const struct cvt_command_info *cvt_command_table(size_t *n);
/* Exact lookup; NULL when there is no such command. */
const struct cvt_command_info *cvt_command_find(const char *name);
/* A row's option called name (NULL: none). */
const struct cvt_command_option *cvt_command_option_find(const struct cvt_command_info *info,
							  const char *name);
const struct cvt_command_info *cvt_command_info_of(enum cvt_command_kind kind);
/* NULL-terminated list of command names (completion, suggestions), incl. "at". */
const char *const *cvt_command_names(void);

/*
 * Parses one line. Returns 1 for a blank or comment-only line (c untouched),
 * 0 with c filled (release with cvt_command_clear), or -1 with err filled
 * and *col (may be NULL) the 1-based column of the offending word. The
 * line ends at NUL or a newline. Absolute values are range-checked here;
 * relative values can only be checked against a current value (at run time,
 * or by the scenario validator). Messages match `--set`'s.
 */
int cvt_command_parse(const char *line, enum cvt_origin origin,
		      struct cvt_command *c, int *col, struct cvt_error *err);

/* Frees c's strings and zeroes it; safe on a zeroed struct. */
void cvt_command_clear(struct cvt_command *c);
/* Deep copy (dst gets its own strings). Returns -1 when out of memory. */
int cvt_command_copy(struct cvt_command *dst, const struct cvt_command *src);

/*
 * The canonical text of c (what `save` writes): parsing it gives the same
 * command. Returns the length it needs (like snprintf).
 */
size_t cvt_command_format(const struct cvt_command *c, char *buf, size_t size);

/* Applies op to a current value: ABS gives value, ADD cur + value, ... */
double cvt_set_op_apply(enum cvt_set_op op, double current, double value);
/* The same into *out, or an error naming `what` when a finite current
 * value gives a result that overflows ("ct *1e308: 5 * 1e+308 overflows"). */
int cvt_set_op_result(enum cvt_set_op op, double current, double value, const char *what,
		      double *out, struct cvt_error *err);

/*
 * The value `set`/`load`/`end` gives its parameter when run against the
 * current parameters p: relative ops apply to p's value, and the result is
 * range-checked (cvt_param_check's message). A relative change of a
 * CVT_PARAM_SATURATES parameter (the throttle) stops at the end of the
 * range it reaches instead (within 1e-9 of the range of an end is that
 * end). Cross-parameter constraints are not checked here
 * (cvt_params_validate).
 */
int cvt_command_resolve(const struct cvt_command *c, const struct cvt_params *p,
			double *value, struct cvt_error *err);
/* 1 when c, run against p, is a relative change of a CVT_PARAM_SATURATES
 * parameter that ends at an end of its range ("at its limit"). */
int cvt_command_at_limit(const struct cvt_command *c, const struct cvt_params *p);
/* 1 when c is at its limit against p and p's value is that end already: the
 * executor then changes nothing (no restart of the run; ops->changed is
 * still called). A front end can answer such a command without stopping
 * the run for it, so the run stays the one its saved scenario replays. */
int cvt_command_changes_nothing(const struct cvt_command *c, const struct cvt_params *p);
/* A parameter command whose value is the one p already has (`set ct 30`
 * at ct = 30, a relative change at its limit): it must not stop or
 * restart the run (issue 24). */
int cvt_command_is_noop(const struct cvt_command *c, const struct cvt_params *p);

/* The ratio law's command (enum cvt_ratio_command, core/model.h) that c
 * gives: accelerate, decelerate, hold, ratio X; -1 for any other command. */
int cvt_command_ratio_kind(const struct cvt_command *c);

/* Checks a `ratio X` target against p's belt geometry (the sim's message). */
int cvt_command_check_ratio(double ratio, const struct cvt_params *p,
			    struct cvt_error *err);

/* Checks a speed factor against [CVT_SPEED_MIN, CVT_SPEED_MAX]. */
int cvt_speed_check(double speed, struct cvt_error *err);

/* Key names: parse "a", "<Up>", "<C-x>", "<Space>", "<Hash>"; name a code. */
int cvt_key_parse(const char *text, int *key, struct cvt_error *err);
/* Canonical name into buf ("a", "<Up>", "<C-x>", "<Space>"). */
void cvt_key_name(int key, char *buf, size_t size);

/*
 * What the front end (the workbench) does for display and live commands.
 * run[KIND] runs a CVT_FRONT row's command: it gets ctx and the parsed
 * command, returns 0 or -1 with err filled (in the language's style:
 * lowercase, values quoted '...', no full stop), and must leave everything
 * unchanged when it fails. A NULL entry means "not available here": the
 * executor fails with "'NAME' is not available here".
 *
 * What a handler reads in c, and must do, by command:
 *   bind      key, argv[1] the command, parsed and valid (prompt origin):
 *             store a copy, run it through cvt_command_parse + _exec when
 *             the key is pressed
 *   chart     argc channel names, valid (cvt_channel_find >= 0), maybe
 *             "Y... vs X": a layout of one chart per channel in this order
 *   window    value: 0 < T <= CVT_WINDOW_MAX seconds
 *   layout    sw TOGGLE: the next layout (cycling); else layout value
 *             (fail when there is none, naming the layouts there are)
 *   scale     sw: ON autoscale, OFF fixed scale keeping zero visible
 *   speed     new = cvt_set_op_apply(op, current, value), refused unless
 *             cvt_speed_check(new) passes (use its message)
 *   pause     sw: ON pauses, OFF resumes, TOGGLE toggles; resume: OFF
 *   cursor    sw: the index of its word (0 left, 1 right, 2 off)
 *   braille, record, marks   sw
 *   panel     sw: the index of its word (0 short, 1 full, 2 toggle)
 *   curve     nothing more to read (its one word, clear)
 *   help      argc 0: the overview; argv[0] a command or parameter name
 *             (cvt_command_find / cvt_param_find; cvt_command_help_text)
 *   show      argc valid parameter names; argc 0: the changed ones
 *   save, csv argv[0] the path
 *   step (one frame while paused), restart (t = 0, current parameters),
 *   replay (the loaded scenario from t = 0 with its events), prompt,
 *   log, quit: nothing to read
 */
typedef int cvt_command_fn(void *ctx, const struct cvt_command *c, struct cvt_error *err);

struct cvt_command_ops {
	cvt_command_fn *run[CVT_CMD_COUNT];   /* CVT_FRONT rows only */
	/* at T COMMAND typed at the prompt: queue c (copy it with
	 * cvt_command_copy) to run when simulation time reaches c->at; NULL:
	 * "'at' works only in scenario files". */
	int (*schedule)(void *ctx, const struct cvt_command *c, struct cvt_error *err);
	/* Called after a model command changed the sim (status redraw, the
	 * history `save` writes), and after a saturating change that found
	 * its parameter at its limit and changed nothing (cvt_command_at_limit
	 * against the parameters before it). May be NULL. */
	void (*changed)(void *ctx, const struct cvt_command *c);
};

/* What the executor acts on. */
struct cvt_exec {
	struct cvt_sim *sim;                 /* model commands act on the sim; */
	struct cvt_params *params;           /* or, with sim NULL, on these */
	int params_partial;                  /* with params: check ranges only
						(the caller validates the set later) */
	int running;                         /* with params: a change after t = 0
						(ratio0 no longer constrained) */
	const struct cvt_command_ops *ops;   /* NULL: no front end */
	void *ctx;
};

/*
 * Runs one parsed command now. Model commands go to ex->sim (cvt_sim_set,
 * cvt_sim_ratio) or ex->params; front-end commands to ex->ops. On failure
 * nothing changes. `include` cannot be executed (the scenario loader
 * expands it); a timed command goes to ops->schedule.
 */
int cvt_command_exec(const struct cvt_exec *ex, const struct cvt_command *c,
		     struct cvt_error *err);

/* Parses and runs one line from the prompt (origin PROMPT); a blank line is
 * a no-op. The error message has no position (the prompt shows its own). */
int cvt_command_run_line(const struct cvt_exec *ex, const char *line,
			 struct cvt_error *err);

/*
 * One parameter as the prompt shows it: with p, "NAME = VALUE UNIT (default
 * D), allowed RANGE" ("(the default)" when it is); with p NULL, "NAME =
 * DEFAULT UNIT, allowed RANGE". Returns the length it needs (like snprintf).
 */
int cvt_command_describe_param(const struct cvt_param_info *pi, const struct cvt_params *p,
			       char *buf, size_t size);

/* "usage: set NAME VALUE\nHELP" for a command name, or a parameter's row
 * (cvt_command_describe_param, then ": HELP"; p as there); -1 when neither
 * exists. */
int cvt_command_help_text(const char *topic, const struct cvt_params *p, char *buf, size_t size);

/* The points of an `engine_curve` or `engine_drag` command: rpm as
 * written, N*m. */
int cvt_command_curve_points(const struct cvt_command *c, double *rpm, double *nm,
			     struct cvt_error *err);

/* Installs a points command's curve in p (cvt_params_set_curve, or
 * cvt_params_set_drag for engine_drag): the one path for both. */
int cvt_command_set_points(const struct cvt_command *c, struct cvt_params *p, const double *rpm,
			   const double *nm, struct cvt_error *err);

#endif
