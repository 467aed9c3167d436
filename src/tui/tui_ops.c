/*
 * The command callbacks (see tui_impl.h): what each front-end command of
 * the language does in the workbench, and the hook that logs what a model
 * command changed.
 */
#include "tui_impl.h"
#include "cvtbench/core/numfmt.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* The source label of what is running now: a key, the prompt or the scenario. */
static const char *source_now(struct cvt_tui *t)
{
	if (t->applying)
		return t->applying;
	return "scenario";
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

void clear_queue(struct cvt_tui *t)
{
	for (size_t k = 0; k < t->nqueue; k++)
		cvt_command_clear(&t->queue[k]);
	t->nqueue = 0;
}

/* A copy of the loaded scenario's commands (their file names stay owned by
 * t->orig), for the player to consume. */
int copy_scenario(struct cvt_scenario *dst, const struct cvt_scenario *src)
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
void throttle_keys(struct cvt_tui *t)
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
int said_at_limit(struct cvt_tui *t, const struct cvt_command *c, const struct cvt_params *before)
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

void setup_ops(struct cvt_tui *t)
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
