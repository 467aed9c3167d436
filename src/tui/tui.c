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
#include "cvtbench/process/case.h"
#include "cvtbench/process/diagnostics.h"

#include <errno.h>
#include <langinfo.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

/* ---- messages ---- */

void tui_message(struct cvt_tui *t, int error, const char *fmt, ...)
{
	va_list ap;
	va_start(ap, fmt);
	vsnprintf(t->message, sizeof t->message, fmt, ap);
	va_end(ap);
	/* one line: a newline or escape in a file name shows as '?' */
	for (char *p = t->message; *p; p++)
		if ((unsigned char)*p < 0x20 || *p == 0x7f)
			*p = '?';
	t->message_error = error;
	t->dirty = 1;
}

/* ---- history and recording ---- */

/*
 * A recording whose writes fail (disk full, file too large, I/O error) stops
 * at once: its temporary is removed, so the target never holds part of a
 * run, and the message line says where and why.
 */
static void record_failed(struct cvt_tui *t, int errnum)
{
	cvt_outfile_abort(&t->rec);
	t->recording = 0;
	t->confirm_quit = 0;
	tui_message(t, 1, "recording stopped, nothing kept: cannot write '%s': %s",
		    t->rec_path, strerror(errnum ? errnum : EIO));
}

static void sample_cb(void *ctx, const struct cvt_point *pt)
{
	struct cvt_tui *t = ctx;
	double *row = t->sample_row;
	for (size_t k = 0; k < t->nch; k++) {
		row[k] = t->chans[k].get(pt);
		if (!isfinite(row[k]))
			t->nonfinite++;
	}
	t->samples++;
	cvt_series_push(&t->hist, row);
	if (t->recording) {
		int e = cvt_csv_write(&t->csv, t->rec.fp, row, t->nch);
		if (e) {
			record_failed(t, e);
			return;
		}
		t->rec_rows++;
	}
}

static int make_sim(struct cvt_tui *t, const struct cvt_params *p, struct cvt_sim **out,
		    struct cvt_error *err)
{
	struct cvt_sim *sim;
	if (cvt_sim_create(&sim, p, err))
		return -1;
	if (cvt_sim_add_sampler(sim, TUI_SAMPLE_DT, 1, sample_cb, t, err)) {
		cvt_sim_free(sim);
		return -1;
	}
	*out = sim;
	return 0;
}

static int record_start(struct cvt_tui *t, struct cvt_error *err)
{
	time_t now = time(NULL);
	struct tm tm;
	localtime_r(&now, &tm);
	char stamp[32];
	strftime(stamp, sizeof stamp, "%Y%m%d-%H%M%S", &tm);
	/* a second recording within the same second gets its own name */
	const char *dir = t->rec_dir, *sep = *dir && dir[strlen(dir) - 1] != '/' ? "/" : "";
	snprintf(t->rec_path, sizeof t->rec_path, "%s%scvtbench-%s.csv", dir, sep, stamp);
	for (int k = 2; k < 100 && access(t->rec_path, F_OK) == 0; k++)
		snprintf(t->rec_path, sizeof t->rec_path, "%s%scvtbench-%s-%d.csv", dir, sep, stamp, k);
	memset(&t->rec, 0, sizeof t->rec);
	if (cvt_outfile_open(&t->rec, t->rec_path, err))
		return -1;
	int e = cvt_csv_write_header(t->rec.fp, t->chans, t->nch);
	if (e) {
		cvt_outfile_abort(&t->rec);
		return cvt_error_set(err, "cannot write '%s': %s", t->rec_path, strerror(e));
	}
	t->recording = 1;
	t->rec_rows = 0;
	return 0;
}

static int record_stop(struct cvt_tui *t, struct cvt_error *err)
{
	if (!t->recording)
		return 0;
	t->recording = 0;
	return cvt_outfile_commit(&t->rec, err);
}

void tui_finish_recording(struct cvt_tui *t)
{
	struct cvt_error err;
	if (t->recording && record_stop(t, &err))
		fprintf(stderr, "cvtbench: %s\n", err.msg);
}

/* ---- the log `save` writes ---- */

static void log_clear(struct cvt_tui *t)
{
	for (size_t k = 0; k < t->nlog; k++)
		free(t->log[k].text);
	t->nlog = 0;
}

static void log_add(struct cvt_tui *t, double when, const char *text)
{
	if (t->nlog == t->caplog) {
		size_t cap = t->caplog ? 2 * t->caplog : 64;
		struct tui_logged *v = realloc(t->log, cap * sizeof *v);
		if (!v)
			return;
		t->log = v;
		t->caplog = cap;
	}
	char *copy = strdup(text);
	if (!copy)
		return;
	t->log[t->nlog++] = (struct tui_logged){ when, copy };
}

/* The command as it took effect: parameters with their absolute new value. */
static void format_applied(const struct cvt_tui *t, const struct cvt_command *c,
			   char *buf, size_t size)
{
	if ((c->kind == CVT_CMD_SET || c->kind == CVT_CMD_LOAD || c->kind == CVT_CMD_END) && c->param) {
		const struct cvt_params *p = cvt_sim_params(t->sim);
		double v = cvt_param_get(p, c->param);
		if (c->param->kind == CVT_PARAM_WORD)
			snprintf(buf, size, "set %s %s", c->param->name, cvt_param_word(p, c->param));
		else
			snprintf(buf, size, "set %s =%.17g", c->param->name, v);
		return;
	}
	struct cvt_command plain = *c;
	plain.timed = 0;
	plain.at = 0;
	cvt_command_format(&plain, buf, size);
}

/* ---- layouts ---- */

static void add_layout(struct cvt_tui *t, const char *name, int n, const struct tui_chart_spec *c)
{
	if (t->nlayouts >= TUI_MAX_LAYOUTS)
		return;
	struct tui_layout *l = &t->layouts[t->nlayouts++];
	snprintf(l->name, sizeof l->name, "%s", name);
	l->ncharts = n;
	for (int k = 0; k < n; k++)
		l->charts[k] = c[k];
}

static void default_layouts(struct cvt_tui *t)
{
#define CH(name) cvt_channel_find(name)
	struct tui_chart_spec drive[] = {
		{ "velocity v_kmh", 1, { CH("v_kmh") } },
		{ "wheel torque T_s", 1, { CH("torque") } },
		{ "pulley radii", 2, { CH("rp"), CH("rs") } },
	};
	struct tui_chart_spec spring[] = {
		{ "spring twist", 1, { CH("twist") } },
		{ "speed ratio", 1, { CH("ratio") } },
		{ "belt angle delta_deg", 1, { CH("delta_deg") } },
		{ "primary speed n_p_rpm", 1, { CH("n_p_rpm") } },
	};
	struct tui_chart_spec power[] = {
		{ "power", 2, { CH("power_e"), CH("power_wheel") } },
		{ "road load T_ex", 1, { CH("torque_load") } },
		{ "axial sheave speeds", 2, { CH("vax_p"), CH("vax_s") } },
	};
#undef CH
	t->nlayouts = 0;
	add_layout(t, "drive line", 3, drive);
	add_layout(t, "spring and ratio", 4, spring);
	add_layout(t, "power and load", 3, power);
	t->layout = 0;
}

static void reset_fixed(struct cvt_tui *t)
{
	for (int k = 0; k < TUI_MAX_CHARTS; k++)
		t->fixed_lo[k] = t->fixed_hi[k] = NAN;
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
	{ "r", "restart" },
	{ "<", "speed /2" },            { ">", "speed *2" },
	{ "c", "layout next" },         { "s", "scale toggle" },
	{ "b", "braille toggle" },      { "R", "record toggle" },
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
	for (int k = 0; k < n; k++) {
		int ch = cvt_channel_find(names[k]);
		if (ch < 0)
			return cvt_error_set(err, "unknown channel '%s'", names[k]);
		c[k] = (struct tui_chart_spec){ t->chans[ch].name, 1, { ch } };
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
	t->dirty = 1;
	return 0;
}

static int op_window(void *ctx, double seconds, struct cvt_error *err)
{
	struct cvt_tui *t = ctx;
	if (!(seconds > 0 && seconds <= CVT_WINDOW_MAX))
		return cvt_error_set(err, "window '%g' must be in (0, %g] seconds", seconds, CVT_WINDOW_MAX);
	/* keep the window within the ring buffer: thin the history */
	double span = TUI_SAMPLE_DT * (double)(TUI_HISTORY_ROWS - 64);
	unsigned k = (unsigned)ceil(seconds / span);
	cvt_series_set_decimation(&t->hist, k < 1 ? 1 : k);
	t->window = seconds;
	t->dirty = 1;
	return 0;
}

static int op_layout(void *ctx, int index, struct cvt_error *err)
{
	struct cvt_tui *t = ctx;
	if (index == 0) {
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
	t->dirty = 1;
	return 0;
}

static int op_speed(void *ctx, enum cvt_set_op op, double value, struct cvt_error *err)
{
	struct cvt_tui *t = ctx;
	double s = cvt_set_op_apply(op, t->speed, value);
	if (cvt_speed_check(s, err))
		return -1;
	t->speed = s;
	t->dirty = 1;
	return 0;
}

static int op_pause(void *ctx, enum cvt_switch sw, struct cvt_error *err)
{
	(void)err;
	struct cvt_tui *t = ctx;
	t->paused = flip(sw, t->paused);
	t->rtf_sim = t->rtf_wall = 0;
	t->dirty = 1;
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
	advance(t, cvt_sim_time(t->sim) + t->frame_dt * t->speed, t->nqueue > 0);
	run_queue(t);
	t->dirty = 1;
	return 0;
}

static void clear_queue(struct cvt_tui *t)
{
	for (size_t k = 0; k < t->nqueue; k++)
		cvt_command_clear(&t->queue[k]);
	t->nqueue = 0;
}

static int op_restart(void *ctx, struct cvt_error *err)
{
	struct cvt_tui *t = ctx;
	struct cvt_params p = *cvt_sim_params(t->sim);
	struct cvt_sim *sim;
	if (make_sim(t, &p, &sim, err))
		return -1;
	cvt_sim_free(t->sim);
	t->sim = sim;
	t->ex.sim = sim;
	/* the scenario has been played: what is left of it is dropped */
	t->player.ex.sim = sim;
	t->player.next = t->sc.n;
	drop_played(t);
	cvt_sim_set_next_stop(sim, INFINITY);
	t->start = p;
	t->failed = 0;
	cvt_series_clear(&t->hist);
	clear_queue(t);
	log_clear(t);
	reset_fixed(t);
	t->rtf_sim = t->rtf_wall = 0;
	/* a recording is one run: the restarted run goes to a new file */
	if (t->recording) {
		char old[sizeof t->rec_path];
		snprintf(old, sizeof old, "%s", t->rec_path);
		if (record_stop(t, err) || record_start(t, err))
			return -1;
		tui_message(t, 0, "restarted at t = 0; recorded %s, now recording to %s", old, t->rec_path);
		return 0;
	}
	tui_message(t, 0, "restarted at t = 0 with the current parameters");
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
	if (topic && cvt_command_help_text(topic, t->help_text, sizeof t->help_text)) {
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
		tui_message(t, 1, "a recording to %s is running: quit anyway? (y/n)", t->rec_path);
		return 0;
	}
	t->quit = 1;
	return 0;
}

static int write_scenario(struct cvt_tui *t, FILE *fp)
{
	double now = cvt_sim_time(t->sim);
	fprintf(fp, "# written by the cvtbench workbench at t = %.17g s\n", now);
	fprintf(fp, "# 'cvtbench run FILE' plays this run again: the parameters it started\n");
	fprintf(fp, "# with, then every command at the time it took effect.\n");
	size_t n;
	const struct cvt_param_info *tab = cvt_param_table(&n);
	struct cvt_params def;
	cvt_params_default(&def);
	for (size_t k = 0; k < n; k++) {
		const struct cvt_param_info *pi = &tab[k];
		double v = cvt_param_get(&t->start, pi);
		if (v == cvt_param_get(&def, pi) || !strcmp(pi->name, "t_end"))
			continue;
		if (pi->kind == CVT_PARAM_WORD)
			fprintf(fp, "set %s %s\n", pi->name, cvt_param_word(&t->start, pi));
		else
			fprintf(fp, "set %s =%.17g\n", pi->name, v);
	}
	if (now > 0)
		fprintf(fp, "end %.17g\n", now);
	else
		fprintf(fp, "end %.17g\n", t->start.t_end);
	for (size_t k = 0; k < t->nlog; k++) {
		if (t->log[k].t == 0)
			fprintf(fp, "%s\n", t->log[k].text);
		else
			fprintf(fp, "at %.17g %s\n", t->log[k].t, t->log[k].text);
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
	cvt_csv_write_header(o.fp, t->chans, t->nch);
	size_t n = cvt_series_count(&t->hist), rows = 0;
	for (size_t k = cvt_series_lower_bound(&t->hist, lo); k < n; k++) {
		const double *row = cvt_series_row(&t->hist, k);
		if (row[0] > hi)
			break;
		cvt_csv_write(&t->csv, o.fp, row, t->nch); /* a failed write shows in the commit */
		rows++;
	}
	if (cvt_outfile_commit(&o, err))
		return -1;
	tui_message(t, 0, "wrote %s (%zu samples, t = %g to %g s)", path, rows, lo, hi);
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
		return cvt_error_set(err, "'at %g' is in the past (t = %.3f s)", c->at, now);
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
	tui_message(t, 0, "at %g s: %s", c->at, text);
	return 0;
}

static void op_changed(void *ctx, const struct cvt_command *c)
{
	struct cvt_tui *t = ctx;
	char text[1024];
	format_applied(t, c, text, sizeof text);
	log_add(t, cvt_sim_time(t->sim), text);
	t->dirty = 1;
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
	if (c.timed || !info || (info->scope & CVT_SCOPE_FRONT)) {
		/* these act on the run as it stands: earlier commands first */
		if (c.kind == CVT_CMD_RESTART || c.kind == CVT_CMD_SAVE || c.kind == CVT_CMD_CSV ||
		    c.kind == CVT_CMD_STEP)
			tui_apply_queue(t);
		t->message[0] = '\0';
		if (cvt_command_exec(&t->ex, &c, &err))
			tui_message(t, 1, "%s", err.msg);
		cvt_command_clear(&c);
		t->dirty = 1;
		return;
	}
	/* model commands act at the next frame's time */
	if (t->nqueue == t->capqueue) {
		size_t cap = t->capqueue ? 2 * t->capqueue : 16;
		struct cvt_command *v = realloc(t->queue, cap * sizeof *v);
		if (!v) {
			cvt_command_clear(&c);
			tui_message(t, 1, "out of memory");
			return;
		}
		t->queue = v;
		t->capqueue = cap;
	}
	t->queue[t->nqueue++] = c;
	if (t->paused || t->failed)
		tui_apply_queue(t);
}

static void run_queue(struct cvt_tui *t)
{
	struct cvt_error err;
	for (size_t k = 0; k < t->nqueue; k++) {
		if (cvt_command_exec(&t->ex, &t->queue[k], &err))
			tui_message(t, 1, "%s", err.msg);
		else if (!t->message_error || k == 0)
			t->message[0] = '\0';
		cvt_command_clear(&t->queue[k]);
	}
	t->nqueue = 0;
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
		return;
	}
	const char *cmd = tui_binding(t, key);
	if (cmd) {
		tui_run_line(t, cmd);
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

static const char *config_path(char *buf, size_t size)
{
	const char *x = getenv("XDG_CONFIG_HOME");
	const char *home = getenv("HOME");
	if (x && *x)
		snprintf(buf, size, "%s/cvtbench/init.scn", x);
	else if (home && *home)
		snprintf(buf, size, "%s/.config/cvtbench/init.scn", home);
	else
		return NULL;
	return buf;
}

/*
 * The init file: its time-0 settings make the base parameters, its display
 * commands (bind, chart, ...) set up the view. Errors are shown, not fatal:
 * a broken init file must not lock the user out of the workbench.
 */
static void load_init(struct cvt_tui *t, struct cvt_params *base)
{
	char path[4096];
	if (!config_path(path, sizeof path))
		return;
	FILE *fp = fopen(path, "r");
	if (!fp)
		return;
	fclose(fp);
	struct cvt_scenario sc = { 0 };
	struct cvt_diags d = { 0 };
	struct cvt_params p;
	if (cvt_scenario_load_file(&sc, path, &d) == 0 &&
	    cvt_scenario_validate(&sc, NULL, NULL, 0, &p, &d) == 0) {
		*base = p;
		for (size_t k = 0; k < sc.n; k++) {
			const struct cvt_command_info *info = cvt_command_info_of(sc.cmds[k].kind);
			if (!info || !(info->scope & CVT_SCOPE_FRONT) || sc.cmds[k].timed)
				continue;
			struct cvt_error err;
			struct cvt_exec ex = { .ops = &t->ops, .ctx = t };
			if (cvt_command_exec(&ex, &sc.cmds[k], &err))
				tui_message(t, 1, "%s:%d:%d: error: %s", path, sc.cmds[k].line,
					    sc.cmds[k].col, err.msg);
		}
	} else if (d.n) {
		char line[CVT_ERROR_MAX + 512];
		cvt_diag_format(&d.v[0], line, sizeof line);
		tui_message(t, 1, "init file ignored: %s", line);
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
	t->sample_row = malloc(t->nch * sizeof *t->sample_row);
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
	t->ex = (struct cvt_exec){ .sim = t->sim, .ops = &t->ops, .ctx = t };
	if (cvt_player_start(&t->player, &t->sc, t->sim, &t->ops, t, err))
		tui_message(t, 1, "%s", err->msg);
	t->dirty = 1;
	return 0;
}

void tui_free(struct cvt_tui *t)
{
	tui_finish_recording(t);
	clear_queue(t);
	free(t->queue);
	log_clear(t);
	free(t->log);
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
