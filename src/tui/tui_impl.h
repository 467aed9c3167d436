/*
 * The workbench's insides, shared by the src/tui sources only (the public face is
 * include/cvtbench/tui/tui.h). One struct cvt_tui holds everything; the same
 * code runs under curses and headless: the only difference is where keys
 * come from, what the clock is and where the composed grid goes.
 *
 *   tui.c          state, frames (simulation time), keys, start and end
 *   tui_ops.c      the command callbacks
 *   tui_run.c      the runs: restart, replay, step, commands queued by `at`
 *   tui_log.c      the message line, the event log, the log `save` writes
 *   tui_record.c   the history's sampler, the shift curve's history, recording,
 *                  the run's CSV columns
 *   tui_events.c   the model's events (mode switches, milestones) in the log
 *   tui_layout.c   the chart layouts and their fixed scales
 *   tui_draw.c     the screen: status, charts, message, prompt, help overlay
 *   tui_prompt.c   readline through its callback interface (both modes)
 *   tui_term.c     curses: start, copy the grid, read keys, signals, restore
 *   tui_headless.c scripted keys, virtual clock, screen dumps
 */
#ifndef CVTBENCH_TUI_IMPL_H
#define CVTBENCH_TUI_IMPL_H

#include <stddef.h>
#include <stdint.h>

#include "cvtbench/core/channels.h"
#include "cvtbench/render/chart.h"
#include "cvtbench/lang/command.h"
#include "cvtbench/process/csv.h"
#include "cvtbench/process/outfile.h"
#include "cvtbench/lang/scenario.h"
#include "cvtbench/core/series.h"
#include "cvtbench/core/sim.h"
#include "cvtbench/tui/tui.h"
#include "cvtbench/process/logfile.h"
#include "cvtbench/analysis/summary.h"

#define TUI_MIN_W 60
#define TUI_MIN_H 20
#define TUI_FPS 30
#define TUI_SAMPLE_DT 0.01          /* history and recording sample interval, s */
/* the longest window kept at every sample (a longer one is thinned) */
#define TUI_WINDOW_UNTHINNED (TUI_SAMPLE_DT * (double)(TUI_HISTORY_ROWS - 64))
#define TUI_HISTORY_ROWS 4096       /* ring buffer rows (all channels each) */
#define TUI_CURVE_ROWS 4096         /* the shift curve's history of the whole run */
#define TUI_MAX_CHARTS 8
#define TUI_MAX_LAYOUTS 6
#define TUI_MSG_MAX 1024
#define TUI_MAX_GHOSTS CVT_CHART_MAX_GHOSTS

/*
 * Input events: the language's key codes (command.h: printable ASCII,
 * Ctrl 1..26, CVT_KEY_NAMED + k) and, for other characters, TUI_KEY_CHAR
 * | code point. TUI_KEY_RESIZE reports a new terminal size.
 */
#define TUI_KEY_CHAR 0x1000000
#define TUI_KEY_RESIZE 0x2000000

struct tui_chart_spec {
	const char *title;
	int nlines;
	int ch[CVT_CHART_MAX_LINES];    /* channel indices */
	int x_ch;                       /* X-Y chart against this channel (0: time) */
	int shift_guides;               /* the shift curve's ratio lines and engagement */
};

struct tui_layout {
	char name[32];
	int ncharts;
	struct tui_chart_spec charts[TUI_MAX_CHARTS];
};

/*
 * The message line is one piece: every answer, warning and error goes
 * through tui_post with a severity, and is stamped with the simulation time
 * it was posted at. A HINT (completion lists) is transient: closing the
 * prompt clears it.
 */
enum tui_severity { TUI_INFO, TUI_WARN, TUI_ERROR, TUI_HINT };

/*
 * Where the keys go (tui_key). Each mode is open or not; the keys go to
 * the open one that comes last here: the charts (the bindings; open when
 * nothing else is), the event log, the help overlay (help, show), the
 * prompt, the question "quit anyway?". Two are open at once only when a
 * help or show that waited for the queue (view_pending) opens with
 * another open: it is drawn over the log, or beside the prompt, which
 * keeps the keys.
 */
enum tui_mode {
	TUI_MODE_CHARTS,
	TUI_MODE_LOG,
	TUI_MODE_HELP,
	TUI_MODE_PROMPT,
	TUI_MODE_CONFIRM_QUIT,
};

/* One entry of the event log: what took effect, when, and from where. */
struct tui_event {
	double t;          /* simulation time */
	char source[24];   /* "scenario", "key ]", "prompt", "run" */
	char *text;        /* what changed, as the message line said it */
	int mark;          /* drawn as a mark on the charts (model events) */
};

#define TUI_EVENTS_MAX 5000  /* the oldest entries go first */
#define TUI_MARKS_MAX 256    /* marks drawn: the latest ones */

struct tui_logged {
	double t;
	char *text;        /* canonical command text, absolute values */
};

struct cvt_tui {
	/* configuration */
	int headless;
	int color;                /* colours wanted (curses decides if it can) */
	int utf8;                 /* the locale is UTF-8: braille possible */
	double frame_dt;          /* wall seconds of one frame (virtual in headless) */
	char scenario_label[256];

	/* model */
	struct cvt_params start;  /* parameters at t = 0 of the current run */
	struct cvt_sim *sim;
	struct cvt_scenario sc;   /* playback (empty without a scenario) */
	struct cvt_player player;
	struct cvt_command_ops ops;
	struct cvt_exec ex;       /* sim + ops, for keys and the prompt */
	struct cvt_command *queue;/* model commands waiting for the next frame */
	size_t nqueue, capqueue;
	int failed;               /* the solver failed: time stands still */

	/* history */
	const struct cvt_channel_info *chans;
	size_t nch;
	int ch_t, ch_v, ch_np, ch_torque, ch_twist, ch_ratio, ch_belt;
	/* the clutch's rows (its state: -1 no clutch), the workbench's reads
	 * of a component's quantities (not struct cvt_point's fields) */
	int ch_clutch, ch_T_clutch, ch_T_clutch_cap, ch_F_p, ch_F_p_target, ch_F_s, ch_shift_mode;
	/* the belt's slip with a shoe clutch behind it (belt_slip on) */
	int ch_belt_slip, ch_T_belt, ch_T_belt_cap;
	/* the largest belt_use sampled and its time (-inf: none), for the
	 * headless note and --strict (doc/MODEL.md "Belt use") */
	double belt_max, belt_max_t;
	struct cvt_series hist;
	double *sample_row;       /* one sample of every channel, then its CSV columns */
	struct cvt_csv csv;       /* rows of `csv` and recordings */
	double window;

	/* time */
	double speed;
	int paused;
	double rtf;               /* measured simulated s per wall s */
	double rtf_sim, rtf_wall; /* accumulators of the current measurement */
	long frame;

	/* view */
	struct tui_layout layouts[TUI_MAX_LAYOUTS];
	int nlayouts, layout;
	int fixed;                /* fixed scale keeping zero (sticky per chart) */
	double fixed_lo[TUI_MAX_CHARTS], fixed_hi[TUI_MAX_CHARTS];
	int braille;

	/* input */
	char *bind[CVT_KEY_LIMIT];
	int bind_kind[CVT_KEY_LIMIT];  /* the command kind each binding runs, -1: none */
	unsigned modes;           /* bit 1 << m: mode m (enum tui_mode) is open */
	char help_text[2048];     /* `help TOPIC`: the topic's text, else "" */
	char message[TUI_MSG_MAX];
	int message_error;        /* message_sev == TUI_ERROR */
	enum tui_severity message_sev;
	double message_t;         /* simulation time it was posted at */
	int source_key;           /* key whose command is running, -1: the prompt */
	int *queue_src;           /* source_key of each queued command */
	const char *applying;     /* source of the model command being applied;
				     NULL: the scenario player */
	char applying_buf[24];
	struct cvt_params shown;  /* parameters as last reported (old -> new) */

	/* event log, marks, cursor */
	struct tui_event *events;
	size_t nevents, capevents;
	int log_scroll;           /* entries scrolled back from the newest */
	int help_scroll;          /* lines of the help overlay scrolled past */
	int marks;                /* event marks on the charts */
	double mark_t[TUI_MARKS_MAX];
	int nmarks, mark_next;    /* ring of the latest marked events */
	int cursor;               /* time cursor shown */
	double cursor_t;
	int t_end_logged;         /* passing t_end has been logged */
	char show_text[2048];     /* `show NAME...` overlay text, "" when none */
	const char *show_title;   /* its box's title (NULL: " show ") */
	char view_line[CVT_LINE_MAX + 1]; /* help or show waiting for the queue */
	int view_pending;

	/* replay: the scenario as loaded and the parameters it starts with */
	struct cvt_scenario orig;
	struct cvt_params initial;
	int has_scenario;
	int scenario_dropped;     /* a restart dropped the rest of it */
	int quit;

	/* recording */
	struct cvt_outfile rec;
	int recording;
	char rec_dir[4096];       /* "" : the working folder */
	char rec_path[4096 + 128];
	long rec_rows;

	/* health of the run (the headless report) */
	long long samples;        /* samples taken, over restarts */
	long long nonfinite;      /* NaN or inf values among them */

	/* what `save` writes */
	struct tui_logged *log;
	size_t nlog, caplog;

	/* the live run's summary so far (ghost compare), one per sim */
	struct cvt_summary *sum;

	/* the measured log (--log, logfile): its points as a series, row per
	 * log row: the model's time, each channel's values (NAN: missing),
	 * then each channel filled between its samples (an X-Y chart's x) */
	int has_meas;
	struct cvt_log meas;
	struct cvt_series meas_series;
	char meas_map[1024];      /* --map, for logfile FILE */
	const char *const *meas_sets; /* --set, for logfile FILE align launch's light run */
	size_t meas_nsets;

	/* ghosts: pinned histories, oldest first, with their summaries */
	int nghosts, ghost_seq;   /* pinned now; pins so far (their numbers) */
	struct tui_ghost {
		struct cvt_series hist;
		struct cvt_series curve;  /* the shift curve's history as pinned */
		struct cvt_summary sum;
		double t;             /* pinned at */
		int id;
	} ghosts[TUI_MAX_GHOSTS];

	/* the model's events (tui_events.c): what was seen at the last step
	 * end and the last sample */
	struct tui_watch {
		struct cvt_sim *sim;  /* the sim it watches (events of no other) */
		int seen;             /* a step end has been seen */
		char mode[CVT_MAX_COMPONENTS][64]; /* each component's mode_text there */
		double t, rpm, kmh;   /* that step end */
		int clutch;           /* its clutch_state (-2: none seen) */
		int sampled;
		double st, skmh, sx, srpm; /* the last sample */
		int v50, x100;        /* reached (logged once a run) */
	} watch;

	/* the panel: the parameters away from default too (panel full) */
	int panel_full;

	/* the shift curve's history of the whole run (X-Y charts draw it):
	 * the history's rows, kept where a point of an X-Y chart has moved
	 * on it (so a branch back, hysteresis, stays a branch of its own) */
	struct cvt_series curve;
	double *curve_lo, *curve_hi;     /* each channel's range seen (nch each) */

	/* screen */
	struct cvt_grid grid;
	int dirty;
};

/* tui.c */
/* The mode the keys go to. */
enum tui_mode tui_mode(const struct cvt_tui *t);
int tui_mode_open(const struct cvt_tui *t, enum tui_mode m);
void tui_mode_set(struct cvt_tui *t, enum tui_mode m, int open);
int tui_init(struct cvt_tui *t, const struct cvt_tui_options *o, int width, int height,
	     struct cvt_error *err);
void tui_free(struct cvt_tui *t);
/* One frame: advances simulation time by wall_dt * speed (unless paused)
 * and applies the commands waiting for it. */
void tui_frame(struct cvt_tui *t, double wall_dt);
/* Whether a command of the queue changes something at target (after the
 * scenario's commands due there): only then does the frame stop exactly. */
int tui_queue_changes_something(struct cvt_tui *t, double target);
/* Applies waiting commands now (paused: the prompt and keys act at once). */
void tui_apply_queue(struct cvt_tui *t);
/* One input event. */
void tui_key(struct cvt_tui *t, int key);
/* Runs a command line from the prompt or a key binding. */
void tui_run_line(struct cvt_tui *t, const char *line);
int tui_resize(struct cvt_tui *t, int w, int h);
/* Frame step: simulated seconds one frame (and `step`) advances. */
double tui_frame_step(const struct cvt_tui *t);
/* Word-wraps text (newlines kept) at width columns into at most max lines;
 * each line is copied into lines[k] (size bytes). Returns the line count. */
int tui_wrap(const char *text, int width, char (*lines)[256], int max);
/* A warning at start (init file, history location): after "; " when the
 * message line already holds one, so each start-up problem is seen once. */
void tui_startup_note(struct cvt_tui *t, const char *text);
/* Bound keys in help order (defaults first); returns how many. */
int tui_help_keys(const struct cvt_tui *t, int *keys, int max);
/* The keys bound now to commands of `kind`, as the hint line writes them:
 * run together when each is one character ("<>"), else with a slash
 * ("space/<F2>"); "" when no key runs one. */
void tui_keys_text(const struct cvt_tui *t, enum cvt_command_kind kind, char *buf, size_t size);
/* The same, or prefix and the command's name when no key runs it (":step"). */
const char *tui_key_or_command(const struct cvt_tui *t, enum cvt_command_kind kind, const char *prefix,
			       char *buf, size_t size);
/* How to restart after a solver failure: "press r", or "type :restart". */
const char *tui_restart_hint(const struct cvt_tui *t, char *buf, size_t size);
/* The keys bound to commands of `kind`, in help order; returns how many. */
int tui_keys_of(const struct cvt_tui *t, enum cvt_command_kind kind, int *keys, int max);
/* Bound command of a key or NULL. */
const char *tui_binding(const struct cvt_tui *t, int key);
int tui_set_binding(struct cvt_tui *t, int key, const char *command);
/* Advances the sim to `target` through the player; a solver failure stops time. */
void tui_advance(struct cvt_tui *t, double target, int exact);
/* Runs the queued model commands, then a help or show waiting for them. */
void tui_run_queue(struct cvt_tui *t);

/* tui_ops.c: the command callbacks */
/* Fills t->ops with the workbench's handlers. */
void tui_setup_ops(struct cvt_tui *t);
/* A command that changes nothing (a throttle key at its end stop): said on
 * the message line; returns 1 then, else 0. */
int tui_said_at_limit(struct cvt_tui *t, const struct cvt_command *c, const struct cvt_params *before);

/* The handler of each front-end command of commands.def, tui_cmd_NAME:
 * tui_ops.c, and tui_run.c for step, restart and replay. */
#define CVT_MODEL(...)
#define CVT_FRONT(KIND, name, ...) \
	int tui_cmd_##name(void *ctx, const struct cvt_command *c, struct cvt_error *err);
#include "cvtbench/lang/commands.def"
#undef CVT_MODEL
#undef CVT_FRONT

/* tui_run.c: the runs */
/* The callback of `at` from the prompt. */
int tui_op_schedule(void *ctx, const struct cvt_command *c, struct cvt_error *err);
void tui_clear_queue(struct cvt_tui *t);
/* A copy of the loaded scenario's commands (their file names stay owned by
 * the source), for the player to consume. */
int tui_copy_scenario(struct cvt_scenario *dst, const struct cvt_scenario *src);
/* The throttle keys, where the engine has one: bound once the run has it. */
void tui_throttle_keys(struct cvt_tui *t);

/* tui_log.c: the message line and the two logs */
/* Posts a message (replacing the last one), stamped with the sim time. */
void tui_post(struct cvt_tui *t, enum tui_severity sev, const char *fmt, ...) CVT_PRINTF(3, 4);
/* tui_post with TUI_ERROR (error != 0) or TUI_INFO. */
void tui_message(struct cvt_tui *t, int error, const char *fmt, ...) CVT_PRINTF(3, 4);
/* Logs an event at the current sim time from `source` and posts it (INFO). */
void tui_event(struct cvt_tui *t, const char *source, int mark, const char *fmt, ...)
	CVT_PRINTF(4, 5);
void tui_events_clear(struct cvt_tui *t);
void tui_event_add(struct cvt_tui *t, double when, const char *source, int mark, const char *text);
void tui_log_clear(struct cvt_tui *t);
void tui_log_add(struct cvt_tui *t, double when, const char *text);
/* The command as it took effect: parameters with their absolute new value. */
void tui_format_applied(const struct cvt_tui *t, const struct cvt_command *c,
		    char *buf, size_t size);

/* tui_record.c: the history's sampler and recording */
/* The header of the run's columns (the one CSV writer, csv.h). */
int tui_csv_header(FILE *fp, const struct cvt_tui *t);
/* One history row, the run's columns only, as `cvtbench run --csv` writes it. */
int tui_csv_row(struct cvt_tui *t, FILE *fp, const double *row);
/* A sim with p whose samples go to the history (and a running recording). */
int tui_make_sim(struct cvt_tui *t, const struct cvt_params *p, struct cvt_sim **out,
		 struct cvt_summary **sum, struct cvt_error *err);
/* Offers a history row to the shift curve's history (t->curve). */
void tui_curve_push(struct cvt_tui *t, const double *row);
void tui_curve_clear(struct cvt_tui *t);
/* A key ghost compare prints (the summary's study and mechanical keys). */
int tui_compared_key(const struct cvt_summary_key *k);
int tui_record_start(struct cvt_tui *t, struct cvt_error *err);
int tui_record_stop(struct cvt_tui *t, struct cvt_error *err);
/* Commits a running recording (at exit). */
void tui_finish_recording(struct cvt_tui *t);

/* tui_ghost.c: the measured log and the ghosts */
/* Takes over log (NULL: none) as the measured log; -1 with err on no memory. */
int tui_meas_set(struct cvt_tui *t, struct cvt_log *log, struct cvt_error *err);
void tui_meas_drop(struct cvt_tui *t);
/* The measured channel of channel table row ch, its index in the log (-1: none). */
int tui_meas_index(const struct cvt_tui *t, int ch);
void tui_ghosts_clear(struct cvt_tui *t);
/* The live summary so far into out (a copy finished at the sim's time). */
void tui_summary_now(const struct cvt_tui *t, struct cvt_summary *out);

/* tui_layout.c: the chart layouts */
void tui_add_layout(struct cvt_tui *t, const char *name, int n, const struct tui_chart_spec *c);
/* The built-in layouts; the first is shown. */
void tui_default_layouts(struct cvt_tui *t);
/* Forgets the fixed scales (a new layout, run or `scale`). */
void tui_reset_fixed(struct cvt_tui *t);

/* tui_events.c: the model's events in the event log */
void tui_watch_reset(struct cvt_tui *t);
/* Watches sim's step ends for mode switches (a gate, no samples). */
int tui_watch_attach(struct cvt_tui *t, struct cvt_sim *sim, struct cvt_error *err);
/* A history sample: the speed and distance milestones between samples. */
void tui_watch_sample(struct cvt_tui *t, const struct cvt_point *pt);

/* tui_headless.c: scripted keys, virtual clock, screen dumps */
int tui_run_headless(const struct cvt_tui_options *o);

/* tui_draw.c */
void tui_draw(struct cvt_tui *t);
/* Column of the prompt cursor on the last row (-1 when closed). */
int tui_cursor_x(const struct cvt_tui *t);

/* tui_prompt.c: readline, one instance per process */
int tui_prompt_setup(struct cvt_tui *t, struct cvt_error *err);
void tui_prompt_teardown(void);
void tui_prompt_open(struct cvt_tui *t);
void tui_prompt_close(struct cvt_tui *t);
/* Feeds one key to readline (prompt open). */
void tui_prompt_key(struct cvt_tui *t, int key);
/* The line being edited and the cursor (characters before it). */
const char *tui_prompt_text(void);
int tui_prompt_cursor_chars(void);
/* Completion candidates for the word from `start` to `end` of `line`, as
 * readline's attempted completion returns them (matches[0] their common
 * start; NULL: none, or file names wanted). Tests call it too. */
char **tui_complete(const struct cvt_tui *t, const char *line, int start, int end);

#endif
