/*
 * The workbench's state and logic, shared by the curses and headless paths
 * (see tui_impl.h): simulation time per frame, the command callbacks of the
 * language's executor, key dispatch, recording, `save` and `csv`.
 *
 * Time. Each frame advances the sim from the last frame's time by
 * wall_dt * speed with the scenario player (its `at` commands fire exactly at
 * their times) and stop_exactly = 0, so a keys-free run takes the same steps
 * as `cvtbench run`. A model command from a key or the prompt waits for the
 * next frame: that frame stops exactly at its time, the command runs there,
 * and the command is logged with that time, so `save` writes a scenario that
 * `cvtbench run` plays the same way.
 */
#include "tui_impl.h"
#include "cvtbench/cli/cli.h" /* exit statuses */
#include "cvtbench/core/numfmt.h"
#include "cvtbench/process/case.h"
#include "cvtbench/process/diagnostics.h"

#include <errno.h>
#include <langinfo.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

double tui_frame_step(const struct cvt_tui *t)
{
	return t->frame_dt * t->speed;
}

/* The source label of what is running now: a key, the prompt or the scenario. */
static const char *source_now(struct cvt_tui *t)
{
	if (t->applying)
		return t->applying;
	return "scenario";
}

static const char *source_of_key(int key, char *buf, size_t size)
{
	if (key < 0)
		return "prompt";
	char name[16];
	cvt_key_name(key, name, sizeof name);
	snprintf(buf, size, "key %s", name);
	return buf;
}

void tui_startup_note(struct cvt_tui *t, const char *text)
{
	char before[TUI_MSG_MAX];
	snprintf(before, sizeof before, "%s", t->message);
	if (before[0])
		tui_message(t, 1, "%s; %s", before, text);
	else
		tui_message(t, 1, "%s", text);
}

/* ---- key bindings ---- */

static const struct {
	const char *key, *command;
} default_bindings[] = {
	{ "<Up>", "set rate *1.25" },   { "<Down>", "set rate /1.25" },
	{ "a", "accelerate" },          { "d", "decelerate" },
	{ "h", "hold" },
	{ "1", "load smooth" },         { "2", "load rough" },
	{ "3", "load irregular" },
	{ "[", "set ct -1" },           { "]", "set ct +1" },
	{ "{", "set kt /1.1" },         { "}", "set kt *1.1" },
	{ "<Space>", "pause toggle" },  { "n", "step" },
	{ "r", "restart" },             { "p", "replay" },
	{ "<", "speed /2" },            { ">", "speed *2" },
	{ "c", "layout next" },         { "s", "scale toggle" },
	{ "b", "braille toggle" },      { "R", "record toggle" },
	{ "<Left>", "cursor left" },    { "<Right>", "cursor right" },
	{ "x", "cursor off" },          { "m", "marks toggle" },
	{ "l", "log" },
	{ ":", "prompt" },              { "?", "help" },
	{ "q", "quit" },
};

static int set_binding(struct cvt_tui *t, int key, const char *command)
{
	if (key < 0 || key >= CVT_KEY_LIMIT)
		return -1;
	char *copy = strdup(command);
	if (!copy)
		return -1;
	free(t->bind[key]);
	t->bind[key] = copy;
	return 0;
}

int tui_help_keys(const struct cvt_tui *t, int *keys, int max)
{
	/* the default keys in their documented order, then any others */
	int n = 0;
	char seen[CVT_KEY_LIMIT] = { 0 };
	for (size_t k = 0; k < sizeof default_bindings / sizeof default_bindings[0]; k++) {
		int key;
		if (cvt_key_parse(default_bindings[k].key, &key, NULL) || !t->bind[key] || seen[key])
			continue;
		seen[key] = 1;
		if (n < max)
			keys[n++] = key;
	}
	for (int key = 0; key < CVT_KEY_LIMIT; key++)
		if (t->bind[key] && !seen[key] && n < max)
			keys[n++] = key;
	return n;
}

const char *tui_binding(const struct cvt_tui *t, int key)
{
	if (key < 0 || key >= CVT_KEY_LIMIT)
		return NULL;
	return t->bind[key];
}

/* ---- the command callbacks ---- */

static int op_bind(void *ctx, int key, const char *command, struct cvt_error *err)
{
	struct cvt_tui *t = ctx;
	if (set_binding(t, key, command))
		return cvt_error_set(err, "cannot bind that key");
	char name[32];
	cvt_key_name(key, name, sizeof name);
	tui_message(t, 0, "%s runs '%s'", name, command);
	return 0;
}

static int op_chart(void *ctx, int n, const char *const *names, struct cvt_error *err)
{
	struct cvt_tui *t = ctx;
	if (n < 1 || n > TUI_MAX_CHARTS)
		return cvt_error_set(err, "'chart' takes 1 to %d channels", TUI_MAX_CHARTS);
	struct tui_chart_spec c[TUI_MAX_CHARTS];
	int vs = n >= 3 && !strcmp(names[n - 2], "vs");
	if (vs) {
		/* chart Y... vs X: one X-Y chart */
		if (n - 2 > CVT_CHART_MAX_LINES)
			return cvt_error_set(err, "'chart Y... vs X' takes 1 to %d channels before vs",
					     CVT_CHART_MAX_LINES);
		int xc = cvt_channel_find(names[n - 1]);
		if (xc < 0)
			return cvt_error_set(err, "unknown channel '%s'", names[n - 1]);
		c[0] = (struct tui_chart_spec){ t->chans[xc].name, n - 2, { 0 }, xc, 0 };
		for (int k = 0; k < n - 2; k++) {
			int ch = cvt_channel_find(names[k]);
			if (ch < 0)
				return cvt_error_set(err, "unknown channel '%s'", names[k]);
			c[0].ch[k] = ch;
		}
		c[0].title = t->chans[c[0].ch[0]].name;
		n = 1;
	}
	for (int k = 0; !vs && k < n; k++) {
		int ch = cvt_channel_find(names[k]);
		if (ch < 0)
			return cvt_error_set(err, "unknown channel '%s'", names[k]);
		c[k] = (struct tui_chart_spec){ t->chans[ch].name, 1, { ch }, 0, 0 };
	}
	int idx = -1;
	for (int k = 0; k < t->nlayouts; k++)
		if (!strcmp(t->layouts[k].name, "custom"))
			idx = k;
	if (idx < 0) {
		if (t->nlayouts >= TUI_MAX_LAYOUTS)
			return cvt_error_set(err, "too many layouts");
		idx = t->nlayouts;
		add_layout(t, "custom", n, c);
	} else {
		t->layouts[idx].ncharts = n;
		for (int k = 0; k < n; k++)
			t->layouts[idx].charts[k] = c[k];
	}
	t->layout = idx;
	reset_fixed(t);
	char list[512];
	size_t used = 0;
	list[0] = '\0';
	int nn = vs ? c[0].nlines + 2 : n;
	for (int k = 0; k < nn && used < sizeof list; k++)
		used += (size_t)snprintf(list + used, sizeof list - used, "%s%s", k && strcmp(names[k], "vs") &&
					 (k < 1 || strcmp(names[k - 1], "vs")) ? ", " : k ? " " : "", names[k]);
	tui_message(t, 0, "layout %d: %s", idx + 1, list);
	return 0;
}

static int op_window(void *ctx, double seconds, struct cvt_error *err)
{
	struct cvt_tui *t = ctx;
	if (!(seconds > 0 && seconds <= CVT_WINDOW_MAX))
		return cvt_error_set(err, "window '%s' must be in (0, %g] seconds", cvt_num(seconds).s, CVT_WINDOW_MAX);
	/* keep the window within the ring buffer: thin the history */
	double span = TUI_SAMPLE_DT * (double)(TUI_HISTORY_ROWS - 64);
	unsigned k = (unsigned)ceil(seconds / span);
	cvt_series_set_decimation(&t->hist, k < 1 ? 1 : k);
	double old = t->window;
	t->window = seconds;
	tui_message(t, 0, "window %g -> %g s", old, seconds);
	return 0;
}

static int op_layout(void *ctx, int next, int index, struct cvt_error *err)
{
	struct cvt_tui *t = ctx;
	if (next) {
		t->layout = (t->layout + 1) % t->nlayouts;
	} else {
		if (index < 1 || index > t->nlayouts)
			return cvt_error_set(err, "there is no layout %d (layouts 1 to %d)", index, t->nlayouts);
		t->layout = index - 1;
	}
	reset_fixed(t);
	tui_message(t, 0, "layout %d: %s", t->layout + 1, t->layouts[t->layout].name);
	return 0;
}

static int flip(enum cvt_switch sw, int cur)
{
	return sw == CVT_SWITCH_ON ? 1 : sw == CVT_SWITCH_OFF ? 0 : !cur;
}

static int op_scale(void *ctx, enum cvt_switch sw, struct cvt_error *err)
{
	(void)err;
	struct cvt_tui *t = ctx;
	/* ON is auto */
	int fixed = !flip(sw, !t->fixed);
	if (fixed && !t->fixed)
		reset_fixed(t);
	t->fixed = fixed;
	tui_message(t, 0, "%s", fixed ? "fixed scale (keeps zero)" : "autoscale");
	return 0;
}

static int op_braille(void *ctx, enum cvt_switch sw, struct cvt_error *err)
{
	struct cvt_tui *t = ctx;
	int on = flip(sw, t->braille);
	if (on && !t->utf8)
		return cvt_error_set(err, "braille needs a UTF-8 locale (LANG=C.UTF-8, for one)");
	t->braille = on;
	tui_message(t, 0, "%s", on ? "braille charts" : "ASCII charts");
	return 0;
}

static int op_speed(void *ctx, enum cvt_set_op op, double value, struct cvt_error *err)
{
	struct cvt_tui *t = ctx;
	double s;
	if (cvt_set_op_result(op, t->speed, value, "speed", &s, err) || cvt_speed_check(s, err))
		return -1;
	double old = t->speed;
	t->speed = s;
	tui_message(t, 0, "speed %gx -> %gx (a frame is %.4g s)", old, s, tui_frame_step(t));
	return 0;
}

static int op_pause(void *ctx, enum cvt_switch sw, struct cvt_error *err)
{
	(void)err;
	struct cvt_tui *t = ctx;
	t->paused = flip(sw, t->paused);
	t->rtf_sim = t->rtf_wall = 0;
	if (t->paused)
		tui_message(t, 0, "paused at t = %.3f s (n steps one frame, %.4g s)",
			    cvt_sim_time(t->sim), tui_frame_step(t));
	else
		tui_message(t, 0, "running from t = %.3f s", cvt_sim_time(t->sim));
	return 0;
}

static void advance(struct cvt_tui *t, double target, int exact);
static void run_queue(struct cvt_tui *t);
static void drop_played(struct cvt_tui *t);

/* One frame of simulated time, now; pauses first when running. */
static int op_step(void *ctx, struct cvt_error *err)
{
	struct cvt_tui *t = ctx;
	if (t->failed)
		return cvt_error_set(err, "the solver failed: change a parameter and press r to restart");
	t->paused = 1;
	double before = cvt_sim_time(t->sim);
	const char *src = t->applying;
	t->applying = NULL;   /* scenario events in this frame are the scenario's */
	advance(t, before + tui_frame_step(t), t->nqueue > 0);
	run_queue(t);
	t->applying = src;
	if (!t->message_error)
		tui_message(t, 0, "one frame: %.4g s, t = %.3f s", cvt_sim_time(t->sim) - before,
			    cvt_sim_time(t->sim));
	return 0;
}

static void clear_queue(struct cvt_tui *t)
{
	for (size_t k = 0; k < t->nqueue; k++)
		cvt_command_clear(&t->queue[k]);
	t->nqueue = 0;
}

/* A copy of the loaded scenario's commands (their file names stay owned by
 * t->orig), for the player to consume. */
static int copy_scenario(struct cvt_scenario *dst, const struct cvt_scenario *src)
{
	memset(dst, 0, sizeof *dst);
	if (!src->n)
		return 0;
	dst->cmds = calloc(src->n, sizeof *dst->cmds);
	if (!dst->cmds)
		return -1;
	for (size_t k = 0; k < src->n; k++) {
		if (cvt_command_copy(&dst->cmds[k], &src->cmds[k])) {
			cvt_scenario_free(dst);
			return -1;
		}
		dst->n++;
	}
	dst->n_start = src->n_start;
	return 0;
}

/*
 * A new run from t = 0 with parameters p: the scenario `sc` plays (replay)
 * or, with sc NULL, nothing more does (restart). Returns the number of
 * scenario events dropped by a restart, or -1 with err filled.
 */
/* The throttle keys, where the engine has one (engine = curve, often set
 * by the scenario's first commands): bound once the run has it. */
static void throttle_keys(struct cvt_tui *t)
{
	static const struct {
		const char *key, *command;
	} throttle_bindings[] = {
		{ "+", "set throttle +0.1" }, { "-", "set throttle -0.1" },
		{ "0", "set throttle 0" },    { "9", "set throttle 1" },
	};
	if (!t->sim || cvt_sim_params(t->sim)->engine != CVT_ENGINE_CURVE)
		return;
	for (size_t k = 0; k < sizeof throttle_bindings / sizeof throttle_bindings[0]; k++) {
		int key;
		if (cvt_key_parse(throttle_bindings[k].key, &key, NULL) == 0 && !t->bind[key])
			set_binding(t, key, throttle_bindings[k].command);
	}
}

static long start_run(struct cvt_tui *t, const struct cvt_params *p, int replay, struct cvt_error *err)
{
	struct cvt_sim *sim;
	struct cvt_scenario fresh = { 0 };
	if (replay && copy_scenario(&fresh, &t->orig))
		return cvt_error_set(err, "out of memory");
	if (make_sim(t, p, &sim, err)) {
		cvt_scenario_free(&fresh);
		return -1;
	}
	/* what the scenario (and `at` from the prompt) still had to play */
	long dropped = (long)(t->sc.n - (t->player.next < t->sc.n ? t->player.next : t->sc.n));
	cvt_sim_free(t->sim);
	t->sim = sim;
	t->ex.sim = sim;
	throttle_keys(t);

	t->failed = 0;
	cvt_series_clear(&t->hist);
	clear_queue(t);
	log_clear(t);
	/* the event log keeps the earlier runs (each starts with its restart
	 * entry); the marks belong to the run on the charts */
	t->nmarks = t->mark_next = 0;
	reset_fixed(t);
	t->rtf_sim = t->rtf_wall = 0;
	t->start = *p;
	t->shown = *p;
	t->t_end_logged = 0;
	t->cursor = 0;
	if (replay) {
		cvt_scenario_free(&t->sc);
		t->sc = fresh;
		struct cvt_error perr;
		if (cvt_player_start(&t->player, &t->sc, t->sim, &t->ops, t, &perr))
			tui_message(t, 1, "%s", perr.msg);
		throttle_keys(t);
	} else {
		t->player.ex.sim = sim;
		t->player.next = t->sc.n;
		drop_played(t);
		cvt_sim_set_next_stop(sim, INFINITY);
	}
	/* a recording is one run: the new run goes to a new file */
	if (t->recording) {
		if (record_stop(t, err) || record_start(t, err))
			return -1;
	}
	return dropped;
}

static int op_restart(void *ctx, struct cvt_error *err)
{
	struct cvt_tui *t = ctx;
	struct cvt_params p = *cvt_sim_params(t->sim);
	char old[sizeof t->rec_path];
	snprintf(old, sizeof old, "%s", t->rec_path);
	int was_recording = t->recording;
	long dropped = start_run(t, &p, 0, err);
	if (dropped < 0)
		return -1;
	char rec[sizeof t->rec_path * 2 + 64] = "";
	if (was_recording)
		snprintf(rec, sizeof rec, "; recorded %s, now recording to %s", old, t->rec_path);
	if (dropped > 0) {
		t->scenario_dropped = 1;
		tui_event(t, "run", 1, "restarted at t = 0, current parameters; %ld scenario events "
			  "dropped (p replays it)%s", dropped, rec);
	} else if (t->has_scenario) {
		t->scenario_dropped = 1;
		tui_event(t, "run", 1, "restarted at t = 0 with the current parameters, without the "
			  "scenario (p replays it)%s", rec);
	} else {
		tui_event(t, "run", 1, "restarted at t = 0 with the current parameters%s", rec);
	}
	return 0;
}

static int op_replay(void *ctx, struct cvt_error *err)
{
	struct cvt_tui *t = ctx;
	if (!t->has_scenario)
		return cvt_error_set(err, "no scenario is loaded (start with 'cvtbench tui FILE'); r restarts");
	char old[sizeof t->rec_path];
	snprintf(old, sizeof old, "%s", t->rec_path);
	int was_recording = t->recording;
	size_t events = t->orig.n - t->orig.n_start;
	if (start_run(t, &t->initial, 1, err) < 0)
		return -1;
	t->scenario_dropped = 0;
	char rec[sizeof t->rec_path * 2 + 64] = "";
	if (was_recording)
		snprintf(rec, sizeof rec, "; recorded %s, now recording to %s", old, t->rec_path);
	tui_event(t, "run", 1, "replaying %s from t = 0 (%zu timed events)%s", t->scenario_label,
		  events, rec);
	return 0;
}

static int op_marks(void *ctx, enum cvt_switch sw, struct cvt_error *err)
{
	(void)err;
	struct cvt_tui *t = ctx;
	t->marks = flip(sw, t->marks);
	tui_message(t, 0, "event marks %s", t->marks ? "on (a dotted line where a command took effect)" : "off");
	return 0;
}

static int op_cursor(void *ctx, int move, struct cvt_error *err)
{
	(void)err;
	struct cvt_tui *t = ctx;
	if (move == 2) {
		t->cursor = 0;
		tui_message(t, 0, "cursor off");
		return 0;
	}
	struct cvt_chart c = { .window = t->window, .t_end = cvt_sim_time(t->sim) };
	double lo, hi;
	cvt_chart_t_range(&c, &lo, &hi);
	double step = t->window / 50;
	if (!t->cursor) {
		double now = cvt_sim_time(t->sim);
		t->cursor_t = move == 0 ? now - step : lo + step;
	} else {
		t->cursor_t += move == 0 ? -step : step;
	}
	t->cursor = 1;
	if (t->cursor_t < lo)
		t->cursor_t = lo;
	if (t->cursor_t > hi)
		t->cursor_t = hi;
	tui_message(t, 0, "cursor at t = %.3f s (<Left> <Right> move it, x hides it)", t->cursor_t);
	return 0;
}

/* The text of `show`: one line per parameter. */
static void show_lines(struct cvt_tui *t, int n, const char *const *names, char *buf, size_t size)
{
	const struct cvt_params *p = cvt_sim_params(t->sim);
	size_t used = 0, np;
	const struct cvt_param_info *tab = cvt_param_table(&np);
	buf[0] = '\0';
	for (size_t k = 0; k < (n ? (size_t)n : np) && used < size; k++) {
		const struct cvt_param_info *pi = n ? cvt_param_find(names[k]) : &tab[k];
		if (!pi || (!n && cvt_param_get(p, pi) == pi->def))
			continue;
		char row[512];
		cvt_command_describe_param(pi, p, row, sizeof row);
		used += (size_t)snprintf(buf + used, size - used, "%s%s", used ? "\n" : "", row);
	}
}

static int op_show(void *ctx, int n, const char *const *names, struct cvt_error *err)
{
	(void)err;
	struct cvt_tui *t = ctx;
	char text[sizeof t->show_text];
	show_lines(t, n, names, text, sizeof text);
	if (n == 1) {
		tui_message(t, 0, "%s", text);
		return 0;
	}
	if (!text[0]) {
		tui_message(t, 0, "every parameter has its default value (show NAME... shows any)");
		return 0;
	}
	snprintf(t->show_text, sizeof t->show_text, "%s", text);
	t->help_text[0] = '\0';

	t->help = 1;
	t->dirty = 1;
	return 0;
}

static int op_log(void *ctx, struct cvt_error *err)
{
	(void)err;
	struct cvt_tui *t = ctx;
	t->log_open = 1;
	t->log_scroll = 0;
	t->dirty = 1;
	return 0;
}

static int op_record(void *ctx, enum cvt_switch sw, struct cvt_error *err)
{
	struct cvt_tui *t = ctx;
	int on = flip(sw, t->recording);
	if (on == t->recording)
		return 0;
	if (on) {
		if (record_start(t, err))
			return -1;
		tui_message(t, 0, "recording every sample to %s", t->rec_path);
	} else {
		long rows = t->rec_rows;
		if (record_stop(t, err))
			return -1;
		tui_message(t, 0, "recorded %ld samples to %s", rows, t->rec_path);
	}
	return 0;
}

static int op_prompt(void *ctx, struct cvt_error *err)
{
	(void)err;
	struct cvt_tui *t = ctx;
	tui_prompt_open(t);
	return 0;
}

static int op_help(void *ctx, const char *topic, struct cvt_error *err)
{
	struct cvt_tui *t = ctx;
	t->help_text[0] = '\0';
	t->show_text[0] = '\0';
	if (topic && cvt_command_help_text(topic, cvt_sim_params(t->sim), t->help_text,
					   sizeof t->help_text)) {
		t->help_text[0] = '\0';
		return cvt_error_set(err, "no help for '%s' (a command or parameter name)", topic);
	}
	t->help = 1;
	t->dirty = 1;
	return 0;
}

static int op_quit(void *ctx, struct cvt_error *err)
{
	(void)err;
	struct cvt_tui *t = ctx;
	if (t->recording && !t->confirm_quit) {
		t->confirm_quit = 1;
		tui_post(t, TUI_WARN, "a recording to %s is running: quit anyway? (y/n)", t->rec_path);
		return 0;
	}
	t->quit = 1;
	return 0;
}

static int write_scenario(struct cvt_tui *t, FILE *fp)
{
	double now = cvt_sim_time(t->sim);
	fprintf(fp, "# written by the cvtbench workbench at t = %s s\n", cvt_num(now).s);
	fprintf(fp, "# 'cvtbench run FILE' plays this run again: the parameters it started\n");
	fprintf(fp, "# with, then every command at the time it took effect.\n");
	size_t n;
	const struct cvt_param_info *tab = cvt_param_table(&n);
	struct cvt_params def;
	cvt_params_default(&def);
	if (t->start.curve.n > 0 && t->start.engine == CVT_ENGINE_CURVE) { /* the points as given, so the curve is the same bit for bit */
		fprintf(fp, "engine_curve");
		for (int k = 0; k < t->start.curve.n; k++)
			fprintf(fp, " %s:%s", cvt_num(t->start.curve_rpm[k]).s, cvt_num(t->start.curve_nm[k]).s);
		fprintf(fp, "\n");
	}
	for (size_t k = 0; k < n; k++) {
		const struct cvt_param_info *pi = &tab[k];
		double v = cvt_param_get(&t->start, pi);
		if (v == cvt_param_get(&def, pi) || !strcmp(pi->name, "t_end"))
			continue;
		if (pi->kind == CVT_PARAM_WORD)
			fprintf(fp, "set %s %s\n", pi->name, cvt_param_word(&t->start, pi));
		else
			fprintf(fp, "set %s =%s\n", pi->name, cvt_num(v).s);
	}
	if (now > 0)
		fprintf(fp, "end %s\n", cvt_num(now).s);
	else
		fprintf(fp, "end %s\n", cvt_num(t->start.t_end).s);
	for (size_t k = 0; k < t->nlog; k++) {
		if (t->log[k].t == 0)
			fprintf(fp, "%s\n", t->log[k].text);
		else
			fprintf(fp, "at %s %s\n", cvt_num(t->log[k].t).s, t->log[k].text);
	}
	return ferror(fp) ? -1 : 0;
}

static int op_save(void *ctx, const char *path, struct cvt_error *err)
{
	struct cvt_tui *t = ctx;
	struct cvt_outfile o = { 0 };
	if (cvt_outfile_open(&o, path, err))
		return -1;
	write_scenario(t, o.fp);
	if (cvt_outfile_commit(&o, err))
		return -1;
	tui_message(t, 0, "wrote %s (%zu commands, t = %.3f s)", path, t->nlog, cvt_sim_time(t->sim));
	return 0;
}

static int op_csv(void *ctx, const char *path, struct cvt_error *err)
{
	struct cvt_tui *t = ctx;
	struct cvt_chart c = { .window = t->window, .t_end = cvt_sim_time(t->sim) };
	double lo, hi;
	cvt_chart_t_range(&c, &lo, &hi);
	struct cvt_outfile o = { 0 };
	if (cvt_outfile_open(&o, path, err))
		return -1;
	csv_header(o.fp, t);
	size_t n = cvt_series_count(&t->hist), rows = 0;
	double first = NAN, last = NAN;
	for (size_t k = cvt_series_lower_bound(&t->hist, lo); k < n; k++) {
		const double *row = cvt_series_row(&t->hist, k);
		if (row[0] > hi)
			break;
		csv_row(t, o.fp, row); /* a failed write shows in the commit */
		if (!rows)
			first = row[0];
		last = row[0];
		rows++;
	}
	if (cvt_outfile_commit(&o, err))
		return -1;
	if (rows)
		tui_message(t, 0, "wrote %s (%zu samples, t = %.10g to %.10g s)", path, rows, first, last);
	else
		tui_message(t, 0, "wrote %s (no samples yet: the header only)", path);
	return 0;
}

/* Forgets the scenario commands already played: what stays queued is what
 * is still to come, so `at` commands typed for hours use no more memory. */
static void drop_played(struct cvt_tui *t)
{
	struct cvt_scenario *sc = &t->sc;
	size_t k = t->player.next;
	if (k == 0 || k > sc->n)
		return;
	for (size_t j = 0; j < k; j++)
		cvt_command_clear(&sc->cmds[j]);
	memmove(sc->cmds, sc->cmds + k, (sc->n - k) * sizeof *sc->cmds);
	sc->n -= k;
	sc->n_start = sc->n_start > k ? sc->n_start - k : 0;
	t->player.next = 0;
}

static int op_schedule(void *ctx, const struct cvt_command *c, struct cvt_error *err)
{
	struct cvt_tui *t = ctx;
	drop_played(t);
	double now = cvt_sim_time(t->sim);
	if (!(c->at >= now))
		return cvt_error_set(err, "'at %s' is in the past (t = %s s)", cvt_num(c->at).s, cvt_num(now).s);
	struct cvt_scenario *sc = &t->sc;
	struct cvt_command *v = realloc(sc->cmds, (sc->n + 1) * sizeof *v);
	if (!v)
		return cvt_error_set(err, "out of memory");
	sc->cmds = v;
	struct cvt_command copy;
	if (cvt_command_copy(&copy, c))
		return cvt_error_set(err, "out of memory");
	/* after every queued command at or before c->at: time order, then entry order */
	size_t pos = t->player.next;
	while (pos < sc->n && sc->cmds[pos].at <= c->at)
		pos++;
	memmove(&sc->cmds[pos + 1], &sc->cmds[pos], (sc->n - pos) * sizeof *v);
	sc->cmds[pos] = copy;
	sc->n++;
	cvt_sim_set_next_stop(t->sim, cvt_player_next_time(&t->player));
	char text[512];
	struct cvt_command plain = *c;
	plain.timed = 0;
	cvt_command_format(&plain, text, sizeof text);
	tui_message(t, 0, "at %g s: %s (queued)", c->at, text);
	return 0;
}

/* What a model command changed, in words: "ct 5 -> 12 N*m*s/rad". */
static void describe_change(struct cvt_tui *t, const struct cvt_command *c, char *buf, size_t size)
{
	const struct cvt_params *p = cvt_sim_params(t->sim);
	if ((c->kind == CVT_CMD_SET || c->kind == CVT_CMD_LOAD || c->kind == CVT_CMD_END) && c->param) {
		const struct cvt_param_info *pi = c->param;
		double was = cvt_param_get(&t->shown, pi), now = cvt_param_get(p, pi);
		if (pi->kind == CVT_PARAM_WORD) {
			snprintf(buf, size, "%s %s -> %s", pi->name, cvt_param_word(&t->shown, pi),
				 cvt_param_word(p, pi));
			return;
		}
		const char *unit = strcmp(pi->unit, "-") ? pi->unit : "";
		snprintf(buf, size, "%s %.6g -> %.6g%s%s%s", pi->name, was, now, *unit ? " " : "", unit,
			 cvt_command_at_limit(c, &t->shown) ? " (at its limit)"
			 : was == now		     ? " (unchanged)"
						     : "");
		return;
	}
	struct cvt_point pt;
	cvt_sim_point(t->sim, &pt);
	switch (c->kind) {
	case CVT_CMD_ACCELERATE:
		snprintf(buf, size, "accelerate: ratio %.3f toward ratio_max %g at %.4g 1/s", pt.ratio,
			 p->ratio_max, p->rate);
		break;
	case CVT_CMD_DECELERATE:
		snprintf(buf, size, "decelerate: ratio %.3f toward ratio_min %g at %.4g 1/s", pt.ratio,
			 p->ratio_min, p->rate);
		break;
	case CVT_CMD_HOLD:
		snprintf(buf, size, "hold: ratio stays at %.3f", pt.ratio);
		break;
	case CVT_CMD_RATIO:
		snprintf(buf, size, "ratio %.3f toward %g at %.4g 1/s", pt.ratio, c->value, p->rate);
		break;
	default:
		cvt_command_format(c, buf, size);
		break;
	}
}

/* A throttle key pressed at its end stop (against the parameters before
 * the command): said on the message line, and nothing is logged, marked or
 * saved (the executor changes nothing). */
static int said_at_limit(struct cvt_tui *t, const struct cvt_command *c, const struct cvt_params *before)
{
	if (!cvt_command_changes_nothing(c, before))
		return 0;
	char range[64];
	cvt_param_format_range(c->param, range, sizeof range);
	tui_message(t, 0, "%s is at its limit: %.6g (allowed %s)", c->param->name,
		    cvt_param_get(before, c->param), range);
	return 1;
}

static void op_changed(void *ctx, const struct cvt_command *c)
{
	struct cvt_tui *t = ctx;
	char text[1024], said[1024];
	if (said_at_limit(t, c, &t->shown))
		return;
	format_applied(t, c, text, sizeof text);
	log_add(t, cvt_sim_time(t->sim), text);
	describe_change(t, c, said, sizeof said);
	t->shown = *cvt_sim_params(t->sim);
	const char *src = source_now(t);
	if (!strcmp(src, "scenario")) {
		/* the log has its own time and source columns */
		tui_post(t, TUI_INFO, "scenario at %.3f s: %s", cvt_sim_time(t->sim), said);
		event_add(t, t->message_t, src, 1, said);
	} else {
		tui_event(t, src, 1, "%s", said);
	}
}

/* ---- commands from keys and the prompt ---- */

void tui_run_line(struct cvt_tui *t, const char *line)
{
	struct cvt_command c;
	struct cvt_error err;
	int rc = cvt_command_parse(line, CVT_ORIGIN_PROMPT, &c, NULL, &err);
	if (rc < 0) {
		tui_message(t, 1, "%s", err.msg);
		return;
	}
	if (rc > 0)
		return;
	const struct cvt_command_info *info = cvt_command_info_of(c.kind);
	if ((c.kind == CVT_CMD_SHOW || c.kind == CVT_CMD_HELP) && t->nqueue) {
		/* it reads what the waiting commands change: after them, at the frame */
		snprintf(t->view_line, sizeof t->view_line, "%s", line);
		t->view_pending = 1;
		cvt_command_clear(&c);
		return;
	}
	if (c.timed || !info || (info->scope & CVT_SCOPE_FRONT)) {
		/* these act on the run as it stands: earlier commands first */
		if (c.kind == CVT_CMD_RESTART || c.kind == CVT_CMD_SAVE || c.kind == CVT_CMD_CSV ||
		    c.kind == CVT_CMD_STEP || c.kind == CVT_CMD_REPLAY)
			tui_apply_queue(t);
		t->message[0] = '\0';
		char srcbuf[24];
		const char *src = source_of_key(t->source_key, srcbuf, sizeof srcbuf);
		snprintf(t->applying_buf, sizeof t->applying_buf, "%s", src);
		t->applying = t->applying_buf;
		if (cvt_command_exec(&t->ex, &c, &err))
			tui_message(t, 1, "%s", err.msg);
		else if (info && !(info->scope & CVT_SCOPE_VIEW) && t->message[0] &&
			 c.kind != CVT_CMD_RESTART && c.kind != CVT_CMD_REPLAY && !t->confirm_quit)
			event_add(t, cvt_sim_time(t->sim), src, 0, t->message);
		t->applying = NULL;
		cvt_command_clear(&c);
		t->dirty = 1;
		return;
	}
	/* model commands act at the next frame's time; one that changes nothing
	 * is answered now, without stopping the run at a frame for it */
	if (!t->nqueue && said_at_limit(t, &c, cvt_sim_params(t->sim))) {
		cvt_command_clear(&c);
		return;
	}
	if (t->nqueue == t->capqueue) {
		size_t cap = t->capqueue ? 2 * t->capqueue : 16;
		struct cvt_command *v = realloc(t->queue, cap * sizeof *v);
		int *src = v ? realloc(t->queue_src, cap * sizeof *src) : NULL;
		if (!v || !src) {
			if (v)
				t->queue = v;
			cvt_command_clear(&c);
			tui_message(t, 1, "out of memory");
			return;
		}
		t->queue = v;
		t->queue_src = src;
		t->capqueue = cap;
	}
	t->queue_src[t->nqueue] = t->source_key;
	t->queue[t->nqueue++] = c;
	if (t->paused || t->failed)
		tui_apply_queue(t);
}

static void run_queue(struct cvt_tui *t)
{
	struct cvt_error err;
	for (size_t k = 0; k < t->nqueue; k++) {
		t->applying = source_of_key(t->queue_src[k], t->applying_buf, sizeof t->applying_buf);
		if (t->applying != t->applying_buf) {
			snprintf(t->applying_buf, sizeof t->applying_buf, "%s", t->applying);
			t->applying = t->applying_buf;
		}
		if (cvt_command_exec(&t->ex, &t->queue[k], &err))
			tui_message(t, 1, "%s", err.msg);
		t->applying = NULL;
		cvt_command_clear(&t->queue[k]);
	}
	t->nqueue = 0;
	if (t->view_pending) {
		/* a help or show typed after a change shows the value now in force */
		t->view_pending = 0;
		if (cvt_command_run_line(&t->ex, t->view_line, &err))
			tui_message(t, 1, "%s", err.msg);
	}
	t->dirty = 1;
}

/* Advances the sim to `target` through the player; a solver failure stops time. */
static void advance(struct cvt_tui *t, double target, int exact)
{
	struct cvt_error err;
	if (!cvt_player_advance(&t->player, target, exact, &err))
		return;
	double now = cvt_sim_time(t->sim);
	if (now < target) {
		t->failed = 1;
		t->paused = 1;
		tui_message(t, 1, "%s (change a parameter and press r to restart)", err.msg);
	} else {
		tui_message(t, 1, "%s", err.msg);
	}
}

void tui_apply_queue(struct cvt_tui *t)
{
	if (!t->nqueue)
		return;
	if (!t->failed)
		advance(t, cvt_sim_time(t->sim), 1);
	run_queue(t);
}

void tui_frame(struct cvt_tui *t, double wall_dt)
{
	t->frame++;
	double dt = 0;
	if (!t->paused && !t->failed)
		dt = wall_dt * t->speed;
	double before = cvt_sim_time(t->sim);
	if (dt > 0 || t->nqueue) {
		if (!t->failed)
			advance(t, before + dt, t->nqueue > 0);
		run_queue(t);
		t->dirty = 1;
	}
	if (t->cursor) {
		/* the cursor stays inside the window as it slides */
		struct cvt_chart c = { .window = t->window, .t_end = cvt_sim_time(t->sim) };
		double lo, hi;
		cvt_chart_t_range(&c, &lo, &hi);
		if (t->cursor_t < lo)
			t->cursor_t = lo;
	}
	double end = cvt_sim_params(t->sim)->t_end;
	if (!t->t_end_logged && cvt_sim_time(t->sim) >= end) {
		t->t_end_logged = 1;
		char msg[TUI_MSG_MAX];
		int keep = t->message_error;
		snprintf(msg, sizeof msg, "%s", t->message);
		tui_event(t, "run", 1, "passed t_end = %g s: the run goes on until you stop it", end);
		if (keep)   /* an error stays on the message line; the log has the event */
			tui_message(t, 1, "%s", msg);
	}
	/* real-time factor over about half a second of wall time */
	if (!t->paused) {
		t->rtf_sim += cvt_sim_time(t->sim) - before;
		t->rtf_wall += wall_dt;
		if (t->rtf_wall >= 0.5 - 1e-9) {
			t->rtf = t->rtf_sim / t->rtf_wall;
			t->rtf_sim = t->rtf_wall = 0;
		}
	} else if (t->rtf != 0) {
		t->rtf = 0;
		t->dirty = 1;
	}
}

/* ---- keys ---- */

void tui_key(struct cvt_tui *t, int key)
{
	t->dirty = 1;
	if (t->confirm_quit) {
		t->confirm_quit = 0;
		if (key == 'y' || key == 'Y') {
			t->quit = 1;
		} else {
			tui_message(t, 0, "still recording to %s", t->rec_path);
		}
		return;
	}
	if (t->prompt) {
		tui_prompt_key(t, key);
		return;
	}
	if (t->help) {
		t->help = 0;
		t->show_text[0] = '\0';
		return;
	}
	if (t->log_open) {
		int page = t->grid.h - 6 > 1 ? t->grid.h - 6 : 1;
		int most = (int)t->nevents - 1 > 0 ? (int)t->nevents - 1 : 0;
		switch (key) {
		case CVT_KEY_UP: t->log_scroll++; break;
		case CVT_KEY_DOWN: t->log_scroll--; break;
		case CVT_KEY_PAGEUP: t->log_scroll += page; break;
		case CVT_KEY_PAGEDOWN: t->log_scroll -= page; break;
		case CVT_KEY_HOME: t->log_scroll = most; break;
		case CVT_KEY_END: t->log_scroll = 0; break;
		default: t->log_open = 0; return;
		}
		if (t->log_scroll > most)
			t->log_scroll = most;
		if (t->log_scroll < 0)
			t->log_scroll = 0;
		return;
	}
	const char *cmd = tui_binding(t, key);
	if (cmd) {
		t->source_key = key;
		tui_run_line(t, cmd);
		t->source_key = -1;
		return;
	}
	char name[32];
	if (key & TUI_KEY_CHAR)
		snprintf(name, sizeof name, "U+%04X", (unsigned)(key & 0xffffff));
	else
		cvt_key_name(key, name, sizeof name);
	tui_message(t, 1, "key %s is not bound (? lists the keys)", name);
}

int tui_resize(struct cvt_tui *t, int w, int h)
{
	if (w == t->grid.w && h == t->grid.h)
		return 0;
	if (cvt_grid_resize(&t->grid, w, h, NULL))
		return -1;
	t->dirty = 1;
	return 0;
}

/* ---- start and end ---- */

/* Fills buf with the init file's path; returns NULL when there is none. A
 * relative XDG_CONFIG_HOME is invalid (XDG base directory spec): ignored,
 * and *note says so. */
static const char *config_path(char *buf, size_t size, const char **note)
{
	const char *x = getenv("XDG_CONFIG_HOME");
	const char *home = getenv("HOME");
	*note = NULL;
	if (x && *x && *x != '/')
		*note = "XDG_CONFIG_HOME is not an absolute path: ignored";
	if (x && *x == '/')
		snprintf(buf, size, "%s/cvtbench/init.scn", x);
	else if (home && *home == '/')
		snprintf(buf, size, "%s/.config/cvtbench/init.scn", home);
	else
		return NULL;
	return buf;
}

static void init_note(struct cvt_tui *t, const char *fmt, ...) CVT_PRINTF(2, 3);
static void init_note(struct cvt_tui *t, const char *fmt, ...)
{
	char msg[TUI_MSG_MAX];
	va_list ap;
	va_start(ap, fmt);
	vsnprintf(msg, sizeof msg, fmt, ap);
	va_end(ap);
	tui_startup_note(t, msg);
}

/* Commands the init file holds but the start cannot use: timed ones (the
 * init file is not played) and those that steer the ratio. */
static int init_ignores(const struct cvt_command *c)
{
	if (c->timed && c->at > 0)
		return 1;
	return c->kind == CVT_CMD_ACCELERATE || c->kind == CVT_CMD_DECELERATE ||
	       c->kind == CVT_CMD_HOLD || c->kind == CVT_CMD_RATIO;
}

/*
 * The init file: its time-0 settings make the base parameters, its display
 * commands (bind, chart, ...) set up the view. Errors are shown, not fatal:
 * a broken init file must not lock the user out of the workbench. What it
 * cannot use (`at 1 set ct 12`, `accelerate`) is named on the message line.
 * Only a regular file is read (the scenario loader's rule): a FIFO there
 * would block the start forever.
 */
static void load_init(struct cvt_tui *t, struct cvt_params *base)
{
	char path[4096];
	const char *note;
	const char *found = config_path(path, sizeof path, &note);
	if (note)
		tui_startup_note(t, note);
	struct stat st;
	if (!found || (stat(path, &st) && errno == ENOENT))
		return;
	struct cvt_scenario sc = { 0 };
	struct cvt_diags d = { 0 };
	struct cvt_params p;
	if (cvt_scenario_load_file(&sc, path, &d) == 0 &&
	    cvt_scenario_validate(&sc, NULL, NULL, 0, &p, &d) == 0) {
		*base = p;
		size_t ignored = 0, first = 0;
		for (size_t k = 0; k < sc.n; k++) {
			if (init_ignores(&sc.cmds[k]) && !ignored++)
				first = k;
			const struct cvt_command_info *info = cvt_command_info_of(sc.cmds[k].kind);
			if (!info || !(info->scope & CVT_SCOPE_FRONT) || sc.cmds[k].timed)
				continue;
			struct cvt_error err;
			struct cvt_exec ex = { .ops = &t->ops, .ctx = t };
			if (cvt_command_exec(&ex, &sc.cmds[k], &err))
				init_note(t, "%s:%d:%d: error: %s", path, sc.cmds[k].line, sc.cmds[k].col,
					  err.msg);
		}
		if (ignored) {
			const struct cvt_command *c = &sc.cmds[first];
			char text[256];
			cvt_command_format(c, text, sizeof text);
			char more[48] = "";
			if (ignored > 1)
				snprintf(more, sizeof more, " (and %zu more)", ignored - 1);
			init_note(t, "%s:%d:%d: '%s' ignored%s: the init file only sets the start;"
				  " a scenario plays commands like it", c->file ? c->file : path, c->line,
				  c->col, text, more);
		}
	} else if (d.n) {
		char line[CVT_ERROR_MAX + 512];
		cvt_diag_format(&d.v[0], line, sizeof line);
		init_note(t, "init file ignored: %s", line);
	}
	cvt_scenario_free(&sc);
	cvt_diags_free(&d);
}

static void setup_ops(struct cvt_tui *t)
{
	struct cvt_command_ops *o = &t->ops;
	memset(o, 0, sizeof *o);
	o->bind = op_bind;
	o->chart = op_chart;
	o->window = op_window;
	o->layout = op_layout;
	o->scale = op_scale;
	o->braille = op_braille;
	o->speed = op_speed;
	o->pause = op_pause;
	o->step = op_step;
	o->restart = op_restart;
	o->record = op_record;
	o->prompt = op_prompt;
	o->help = op_help;
	o->quit = op_quit;
	o->save = op_save;
	o->csv = op_csv;
	o->replay = op_replay;
	o->marks = op_marks;
	o->cursor = op_cursor;
	o->show = op_show;
	o->log = op_log;
	o->schedule = op_schedule;
	o->changed = op_changed;
}

/*
 * Returns 0, or the exit status (2 bad input, 1 runtime) with err filled;
 * the case's diagnostics are printed here already (err->msg then empty).
 */
int tui_init(struct cvt_tui *t, const struct cvt_tui_options *o, int width, int height,
	     struct cvt_error *err)
{
	memset(t, 0, sizeof *t);
	t->headless = o->headless;
	snprintf(t->rec_dir, sizeof t->rec_dir, "%s", o->record_dir ? o->record_dir : "");
	t->frame_dt = o->frame_dt > 0 ? o->frame_dt : 1.0 / TUI_FPS;
	t->speed = 1;
	t->window = 20;
	t->source_key = -1;
	t->marks = 1;
	const char *nc = getenv("NO_COLOR");
	t->color = !o->no_color && !(nc && *nc);
	t->chans = cvt_channel_table(&t->nch);
	t->ch_t = cvt_channel_find("t");
	t->ch_v = cvt_channel_find("v_kmh");
	t->ch_np = cvt_channel_find("n_p_rpm");
	t->ch_torque = cvt_channel_find("torque");
	t->ch_twist = cvt_channel_find("twist");
	t->ch_ratio = cvt_channel_find("ratio");
	const char *cs = nl_langinfo(CODESET);
	t->utf8 = cs && (!strcmp(cs, "UTF-8") || !strcmp(cs, "utf8"));
	t->braille = t->utf8 && !o->ascii;
	setup_ops(t);
	default_layouts(t);
	reset_fixed(t);
	for (size_t k = 0; k < sizeof default_bindings / sizeof default_bindings[0]; k++) {
		int key;
		if (cvt_key_parse(default_bindings[k].key, &key, NULL) == 0)
			set_binding(t, key, default_bindings[k].command);
	}
	if (cvt_grid_init(&t->grid, width, height, err))
		return CVT_EXIT_RUNTIME;
	if (cvt_series_init(&t->hist, TUI_HISTORY_ROWS, t->nch, err))
		return CVT_EXIT_RUNTIME;
	t->sample_row = malloc(2 * t->nch * sizeof *t->sample_row);
	if (!t->sample_row) {
		cvt_error_set(err, "out of memory");
		return CVT_EXIT_RUNTIME;
	}

	struct cvt_params base;
	cvt_params_default(&base);
	if (!o->no_init)
		load_init(t, &base);

	/* the scenario and --set over the init file's parameters */
	struct cvt_case start;
	struct cvt_diags d = { 0 };
	int bad = cvt_case_prepare(&start, o->scenario, &base, o->sets, (size_t)(o->nsets > 0 ? o->nsets : 0),
				   0, &d);
	if (bad) {
		cvt_diags_print(&d, stderr);
		cvt_diags_free(&d);
		cvt_case_free(&start);
		err->msg[0] = '\0'; /* printed */
		return CVT_EXIT_USAGE;
	}
	cvt_diags_free(&d);
	if (o->scenario) {
		const char *slash = strrchr(o->scenario, '/');
		snprintf(t->scenario_label, sizeof t->scenario_label, "%s", slash ? slash + 1 : o->scenario);
	} else {
		snprintf(t->scenario_label, sizeof t->scenario_label, "default case");
	}
	t->sc = start.sc; /* the workbench owns the scenario from here */
	struct cvt_params p = start.start;
	if (make_sim(t, &p, &t->sim, err))
		return CVT_EXIT_USAGE;
	t->start = p;
	t->initial = p;
	t->shown = p;
	t->has_scenario = o->scenario != NULL;
	/* t->orig keeps the scenario as loaded (it owns the file names), for
	 * replay; the player consumes a copy */
	t->orig = t->sc;
	if (copy_scenario(&t->sc, &t->orig)) {
		fprintf(stderr, "cvtbench: out of memory\n");
		return 1;
	}
	t->ex = (struct cvt_exec){ .sim = t->sim, .ops = &t->ops, .ctx = t };
	if (cvt_player_start(&t->player, &t->sc, t->sim, &t->ops, t, err))
		tui_message(t, 1, "%s", err->msg);
	throttle_keys(t);
	t->dirty = 1;
	return 0;
}

void tui_free(struct cvt_tui *t)
{
	tui_finish_recording(t);
	clear_queue(t);
	free(t->queue);
	free(t->queue_src);
	log_clear(t);
	free(t->log);
	events_clear(t);
	free(t->events);
	cvt_scenario_free(&t->orig);
	for (int k = 0; k < CVT_KEY_LIMIT; k++)
		free(t->bind[k]);
	if (t->sim)
		cvt_sim_free(t->sim);
	cvt_scenario_free(&t->sc);
	cvt_series_free(&t->hist);
	cvt_grid_free(&t->grid);
	cvt_csv_free(&t->csv);
	free(t->sample_row);
	memset(t, 0, sizeof *t);
}
