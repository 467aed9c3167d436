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

int tui_cmd_bind(void *ctx, const struct cvt_command *c, struct cvt_error *err)
{
	struct cvt_tui *t = ctx;
	int key = c->key;
	const char *command = c->argv[1];
	if (tui_set_binding(t, key, command))
		return cvt_error_set(err, "cannot bind that key");
	char name[32];
	cvt_key_name(key, name, sizeof name);
	tui_message(t, 0, "%s runs '%s'", name, command);
	return 0;
}

int tui_cmd_chart(void *ctx, const struct cvt_command *cmd, struct cvt_error *err)
{
	struct cvt_tui *t = ctx;
	int n = cmd->argc;
	const char *const *names = cmd->argv;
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
	/* a channel this run does not have would draw a curve of nothing */
	for (int k = 0; k < n; k++)
		for (int j = -1; j < c[k].nlines; j++)
			if ((j >= 0 || vs) && cvt_channel_check(j < 0 ? c[k].x_ch : c[k].ch[j], cvt_sim_params(t->sim), err))
				return -1;
	int idx = -1;
	for (int k = 0; k < t->nlayouts; k++)
		if (!strcmp(t->layouts[k].name, "custom"))
			idx = k;
	if (idx < 0) {
		if (t->nlayouts >= TUI_MAX_LAYOUTS)
			return cvt_error_set(err, "too many layouts");
		idx = t->nlayouts;
		tui_add_layout(t, "custom", n, c);
	} else {
		t->layouts[idx].ncharts = n;
		for (int k = 0; k < n; k++)
			t->layouts[idx].charts[k] = c[k];
	}
	t->layout = idx;
	tui_reset_fixed(t);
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

int tui_cmd_window(void *ctx, const struct cvt_command *c, struct cvt_error *err)
{
	struct cvt_tui *t = ctx;
	double seconds = c->value;
	if (!(seconds > 0 && seconds <= CVT_WINDOW_MAX))
		return cvt_error_set(err, "window '%s' must be in (0, %g] seconds", cvt_num(seconds).s, CVT_WINDOW_MAX);
	/* keep the window within the ring buffer: thin the history */
	double span = TUI_WINDOW_UNTHINNED;
	unsigned k = (unsigned)ceil(seconds / span);
	cvt_series_set_decimation(&t->hist, k < 1 ? 1 : k);
	double old = t->window;
	t->window = seconds;
	tui_message(t, 0, "window %g -> %g s", old, seconds);
	return 0;
}

int tui_cmd_layout(void *ctx, const struct cvt_command *c, struct cvt_error *err)
{
	struct cvt_tui *t = ctx;
	int next = c->sw == CVT_SWITCH_TOGGLE, index = (int)c->value;
	if (next) {
		t->layout = (t->layout + 1) % t->nlayouts;
	} else {
		if (index < 1 || index > t->nlayouts)
			return cvt_error_set(err, "there is no layout %d (layouts 1 to %d)", index, t->nlayouts);
		t->layout = index - 1;
	}
	tui_reset_fixed(t);
	tui_message(t, 0, "layout %d: %s", t->layout + 1, t->layouts[t->layout].name);
	return 0;
}

static int flip(enum cvt_switch sw, int cur)
{
	return sw == CVT_SWITCH_ON ? 1 : sw == CVT_SWITCH_OFF ? 0 : !cur;
}

int tui_cmd_scale(void *ctx, const struct cvt_command *c, struct cvt_error *err)
{
	(void)err;
	struct cvt_tui *t = ctx;
	enum cvt_switch sw = c->sw;
	/* ON is auto */
	int fixed = !flip(sw, !t->fixed);
	if (fixed && !t->fixed)
		tui_reset_fixed(t);
	t->fixed = fixed;
	tui_message(t, 0, "%s", fixed ? "fixed scale (keeps zero)" : "autoscale");
	return 0;
}

int tui_cmd_braille(void *ctx, const struct cvt_command *c, struct cvt_error *err)
{
	struct cvt_tui *t = ctx;
	int on = flip(c->sw, t->braille);
	if (on && !t->utf8)
		return cvt_error_set(err, "braille needs a UTF-8 locale (LANG=C.UTF-8, for one)");
	t->braille = on;
	tui_message(t, 0, "%s", on ? "braille charts" : "ASCII charts");
	return 0;
}

int tui_cmd_speed(void *ctx, const struct cvt_command *c, struct cvt_error *err)
{
	struct cvt_tui *t = ctx;
	double s;
	if (cvt_set_op_result(c->op, t->speed, c->value, "speed", &s, err) || cvt_speed_check(s, err))
		return -1;
	double old = t->speed;
	t->speed = s;
	tui_message(t, 0, "speed %gx -> %gx (a frame is %.4g s)", old, s, tui_frame_step(t));
	return 0;
}

int tui_cmd_pause(void *ctx, const struct cvt_command *c, struct cvt_error *err)
{
	(void)err;
	struct cvt_tui *t = ctx;
	char keys[100];
	t->paused = flip(c->sw, t->paused);
	t->rtf_sim = t->rtf_wall = 0;
	if (t->paused)
		tui_message(t, 0, "paused at t = %.3f s (%s steps one frame, %.4g s)",
			    cvt_sim_time(t->sim), tui_key_or_command(t, CVT_CMD_STEP, ":", keys, sizeof keys),
			    tui_frame_step(t));
	else
		tui_message(t, 0, "running from t = %.3f s", cvt_sim_time(t->sim));
	return 0;
}

/* the parser gives resume sw OFF */
int tui_cmd_resume(void *ctx, const struct cvt_command *c, struct cvt_error *err)
{
	return tui_cmd_pause(ctx, c, err);
}

int tui_cmd_marks(void *ctx, const struct cvt_command *c, struct cvt_error *err)
{
	(void)err;
	struct cvt_tui *t = ctx;
	t->marks = flip(c->sw, t->marks);
	tui_message(t, 0, "event marks %s", t->marks ? "on (a dotted line where a command took effect)" : "off");
	return 0;
}

int tui_cmd_panel(void *ctx, const struct cvt_command *c, struct cvt_error *err)
{
	(void)err;
	struct cvt_tui *t = ctx;
	t->panel_full = (int)c->sw == 2 ? !t->panel_full : (int)c->sw == 1;
	tui_message(t, 0, "panel %s", t->panel_full ? "full: the parameters away from default too"
						    : "short: the values that matter");
	return 0;
}

int tui_cmd_curve(void *ctx, const struct cvt_command *c, struct cvt_error *err)
{
	(void)c;
	(void)err;
	struct cvt_tui *t = ctx;
	tui_curve_clear(t);
	tui_message(t, 0, "shift curve cleared: it draws the run from t = %.3f s on", cvt_sim_time(t->sim));
	return 0;
}

int tui_cmd_cursor(void *ctx, const struct cvt_command *cmd, struct cvt_error *err)
{
	(void)err;
	struct cvt_tui *t = ctx;
	int move = (int)cmd->sw;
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

int tui_cmd_show(void *ctx, const struct cvt_command *c, struct cvt_error *err)
{
	(void)err;
	struct cvt_tui *t = ctx;
	int n = c->argc;
	const char *const *names = c->argv;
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
	t->show_title = NULL;
	t->help_text[0] = '\0';

	tui_mode_set(t, TUI_MODE_HELP, 1);
	t->dirty = 1;
	return 0;
}

int tui_cmd_log(void *ctx, const struct cvt_command *c, struct cvt_error *err)
{
	(void)c;
	(void)err;
	struct cvt_tui *t = ctx;
	tui_mode_set(t, TUI_MODE_LOG, 1);
	t->log_scroll = 0;
	t->dirty = 1;
	return 0;
}

int tui_cmd_record(void *ctx, const struct cvt_command *c, struct cvt_error *err)
{
	struct cvt_tui *t = ctx;
	int on = flip(c->sw, t->recording);
	if (on == t->recording)
		return 0;
	if (on) {
		if (tui_record_start(t, err))
			return -1;
		tui_message(t, 0, "recording every sample to %s", t->rec_path);
	} else {
		long rows = t->rec_rows;
		if (tui_record_stop(t, err))
			return -1;
		tui_message(t, 0, "recorded %ld samples to %s", rows, t->rec_path);
	}
	return 0;
}

int tui_cmd_prompt(void *ctx, const struct cvt_command *c, struct cvt_error *err)
{
	(void)c;
	(void)err;
	struct cvt_tui *t = ctx;
	tui_prompt_open(t);
	return 0;
}

int tui_cmd_help(void *ctx, const struct cvt_command *c, struct cvt_error *err)
{
	struct cvt_tui *t = ctx;
	const char *topic = c->argc ? c->argv[0] : NULL;
	t->help_text[0] = '\0';
	t->show_text[0] = '\0';
	if (topic && cvt_command_help_text(topic, cvt_sim_params(t->sim), t->help_text,
					   sizeof t->help_text)) {
		t->help_text[0] = '\0';
		return cvt_error_set(err, "no help for '%s' (a command or parameter name)", topic);
	}
	tui_mode_set(t, TUI_MODE_HELP, 1);
	t->dirty = 1;
	return 0;
}

int tui_cmd_quit(void *ctx, const struct cvt_command *c, struct cvt_error *err)
{
	(void)c;
	(void)err;
	struct cvt_tui *t = ctx;
	if (t->recording && !tui_mode_open(t, TUI_MODE_CONFIRM_QUIT)) {
		tui_mode_set(t, TUI_MODE_CONFIRM_QUIT, 1);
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
	/* the tables' points as given, so each table is the same bit for bit
	 * (the engine's only with the curve engine, which they need) */
	for (int k = 0; k < CVT_POINTS_N; k++) {
		const double *x, *y;
		int np = cvt_params_points(&t->start, (enum cvt_points_kind)k, &x, &y);
		if (np == 0 || ((k == CVT_POINTS_CURVE || k == CVT_POINTS_DRAG) && t->start.engine != CVT_ENGINE_CURVE))
			continue;
		fprintf(fp, "%s", cvt_points_info((enum cvt_points_kind)k)->command);
		for (int j = 0; j < np; j++)
			fprintf(fp, " %s:%s", cvt_num(x[j]).s, cvt_num(y[j]).s);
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

int tui_cmd_save(void *ctx, const struct cvt_command *c, struct cvt_error *err)
{
	struct cvt_tui *t = ctx;
	const char *path = c->argv[0];
	struct cvt_outfile o = { 0 };
	if (cvt_outfile_open(&o, path, err))
		return -1;
	write_scenario(t, o.fp);
	if (cvt_outfile_commit(&o, err))
		return -1;
	tui_message(t, 0, "wrote %s (%zu commands, t = %.3f s)", path, t->nlog, cvt_sim_time(t->sim));
	return 0;
}

int tui_cmd_csv(void *ctx, const struct cvt_command *cmd, struct cvt_error *err)
{
	struct cvt_tui *t = ctx;
	const char *path = cmd->argv[0];
	struct cvt_chart c = { .window = t->window, .t_end = cvt_sim_time(t->sim) };
	double lo, hi;
	cvt_chart_t_range(&c, &lo, &hi);
	struct cvt_outfile o = { 0 };
	if (cvt_outfile_open(&o, path, err))
		return -1;
	tui_csv_header(o.fp, t);
	size_t n = cvt_series_count(&t->hist), rows = 0;
	double first = NAN, last = NAN;
	for (size_t k = cvt_series_lower_bound(&t->hist, lo); k < n; k++) {
		const double *row = cvt_series_row(&t->hist, k);
		if (row[0] > hi)
			break;
		tui_csv_row(t, o.fp, row); /* a failed write shows in the commit */
		if (!rows)
			first = row[0];
		last = row[0];
		rows++;
	}
	if (cvt_outfile_commit(&o, err))
		return -1;
	unsigned thin = t->hist.decim;
	if (rows && thin > 1)
		/* the ring holds a fixed number of rows: a long window is kept
		 * at every thin-th sample, and the file is what the charts draw */
		tui_message(t, 0, "wrote %s (%zu samples every %.10g s, t = %.10g to %.10g s; thinned for the %g s "
			    "window, full to %g s)", path, rows, TUI_SAMPLE_DT * thin, first, last, t->window,
			    TUI_WINDOW_UNTHINNED);
	else if (rows)
		tui_message(t, 0, "wrote %s (%zu samples, t = %.10g to %.10g s)", path, rows, first, last);
	else
		tui_message(t, 0, "wrote %s (no samples yet: the header only)", path);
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
int tui_said_at_limit(struct cvt_tui *t, const struct cvt_command *c, const struct cvt_params *before)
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
	if (tui_said_at_limit(t, c, &t->shown))
		return;
	tui_format_applied(t, c, text, sizeof text);
	tui_log_add(t, cvt_sim_time(t->sim), text);
	describe_change(t, c, said, sizeof said);
	t->shown = *cvt_sim_params(t->sim);
	const char *src = source_now(t);
	if (!strcmp(src, "scenario")) {
		/* the log has its own time and source columns */
		tui_post(t, TUI_INFO, "scenario at %.3f s: %s", cvt_sim_time(t->sim), said);
		tui_event_add(t, t->message_t, src, 1, said);
	} else {
		tui_event(t, src, 1, "%s", said);
	}
}

void tui_setup_ops(struct cvt_tui *t)
{
	struct cvt_command_ops *o = &t->ops;
	memset(o, 0, sizeof *o);
	/* every front-end row of commands.def has its tui_cmd_NAME */
#define CVT_MODEL(...)
#define CVT_FRONT(KIND, name, ...) o->run[CVT_CMD_##KIND] = tui_cmd_##name;
#include "cvtbench/lang/commands.def"
#undef CVT_MODEL
#undef CVT_FRONT
	o->schedule = tui_op_schedule;
	o->changed = op_changed;
}
