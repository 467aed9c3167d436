/*
 * The live workbench (`cvtbench tui`, and `cvtbench` with no arguments):
 * the model running in real time under curses, charts, a status panel,
 * keys bound to commands of the language, a readline prompt, recording and
 * scenario playback.
 *
 * Scripted headless mode runs the same logic without a terminal: a virtual
 * clock advances each frame by a fixed step, keys come from a string, and the
 * screen (the same cell grid curses is given) is written as text. Key
 * notation: characters stand for themselves; <Name> is a key of the
 * language (<Up>, <Enter>, <Esc>, <Tab>, <Space>, <C-x>, ...); <lt> is '<';
 * <Wait:T> lets T wall-clock seconds pass (frames run); <Resize:WxH>
 * changes the screen size; <Mark> notes the memory in use and the time
 * there for the report (--report).
 *
 * Only front ends include this. Exit status as the CLI's: 0, 1 runtime,
 * 2 bad input.
 */
#ifndef CVTBENCH_TUI_H
#define CVTBENCH_TUI_H

struct cvt_tui;
struct cvt_log;

struct cvt_tui_options {
	const char *scenario;      /* NULL: the default case */
	const char *const *sets;   /* "NAME=VALUE" overrides */
	int nsets;
	int no_color;              /* --no-color (NO_COLOR is checked too) */
	int no_init;               /* skip $XDG_CONFIG_HOME/cvtbench/init.scn */
	int ascii;                 /* start in ASCII mode even with UTF-8 */
	const char *record_dir;    /* folder of recordings (NULL: the working folder) */
	/* headless */
	int headless;
	int width, height;
	const char *keys;          /* key notation above */
	const char *script;        /* file of keys (line ends ignored, # comments) */
	const char *dump;          /* screen dump file ("-": stdout) */
	int dump_every;            /* also dump every N frames (0: only at the end) */
	double frame_dt;           /* virtual seconds per frame (0: 1/30) */
	const char *report;        /* key=value lines after the run (NULL: none) */
	int strict;                /* belt_use > 1 makes the exit status 1 */
	/* --log: a measured log read by the CLI's loader (log_options.h), its
	 * offset decided; the workbench takes it over (frees it). NULL: none */
	struct cvt_log *log;
	const char *log_map;       /* --map, for `logfile FILE` too */
};

/* Runs the workbench; returns the exit status. Prints its own errors. */
int cvt_tui_main(const struct cvt_tui_options *o);

#endif
