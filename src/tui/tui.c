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
#include "cvtbench/core/grow.h"
#include "cvtbench/cli/cli.h" /* exit statuses */
#include "cvtbench/process/case.h"
#include "cvtbench/process/diagnostics.h"

#include <errno.h>
#include <langinfo.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

double tui_frame_step(const struct cvt_tui *t)
{
	return t->frame_dt * t->speed;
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
	{ "g", "ghost pin" },           { "G", "ghost clear" },
	{ "P", "panel toggle" },        { "C", "curve clear" },
	{ ":", "prompt" },              { "?", "help" },
	{ "q", "quit" },
};

int tui_set_binding(struct cvt_tui *t, int key, const char *command)
{
	if (key < 0 || key >= CVT_KEY_LIMIT)
		return -1;
	char *copy = strdup(command);
	if (!copy)
		return -1;
	/* what it runs, for the hint line (bound commands are valid) */
	struct cvt_command c;
	struct cvt_error err;
	int kind = -1;
	if (cvt_command_parse(command, CVT_ORIGIN_PROMPT, &c, NULL, &err) == 0) {
		kind = (int)c.kind;
		cvt_command_clear(&c);
	}
	free(t->bind[key]);
	t->bind[key] = copy;
	t->bind_kind[key] = kind;
	return 0;
}

void tui_keys_text(const struct cvt_tui *t, enum cvt_command_kind kind, char *buf, size_t size)
{
	int keys[CVT_KEY_LIMIT];
	int n = tui_keys_of(t, kind, keys, CVT_KEY_LIMIT), single = 1;
	char names[CVT_KEY_LIMIT][16];
	for (int k = 0; k < n; k++) {
		if (keys[k] == ' ')
			snprintf(names[k], sizeof names[k], "space");
		else
			cvt_key_name(keys[k], names[k], sizeof names[k]);
		single &= strlen(names[k]) == 1;
	}
	size_t used = 0;
	buf[0] = '\0';
	for (int k = 0; k < n && used < size; k++)
		used += (size_t)snprintf(buf + used, size - used, "%s%s", k && !single ? "/" : "", names[k]);
}

const char *tui_key_or_command(const struct cvt_tui *t, enum cvt_command_kind kind, const char *prefix,
			       char *buf, size_t size)
{
	tui_keys_text(t, kind, buf, size);
	if (!buf[0])
		snprintf(buf, size, "%s%s", prefix, cvt_command_info_of(kind)->name);
	return buf;
}

const char *tui_restart_hint(const struct cvt_tui *t, char *buf, size_t size)
{
	char keys[100];
	tui_keys_text(t, CVT_CMD_RESTART, keys, sizeof keys);
	if (keys[0])
		snprintf(buf, size, "press %s", keys);
	else
		snprintf(buf, size, "type :restart");
	return buf;
}

int tui_keys_of(const struct cvt_tui *t, enum cvt_command_kind kind, int *keys, int max)
{
	int all[CVT_KEY_LIMIT];
	int n = tui_help_keys(t, all, CVT_KEY_LIMIT), found = 0;
	for (int k = 0; k < n; k++)
		if (t->bind_kind[all[k]] == (int)kind && found < max)
			keys[found++] = all[k];
	return found;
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
			 c.kind != CVT_CMD_RESTART && c.kind != CVT_CMD_REPLAY &&
			 !tui_mode_open(t, TUI_MODE_CONFIRM_QUIT))
			tui_event_add(t, cvt_sim_time(t->sim), src, 0, t->message);
		t->applying = NULL;
		cvt_command_clear(&c);
		t->dirty = 1;
		return;
	}
	/* model commands act at the next frame's time; one that changes nothing
	 * is answered now, without stopping the run at a frame for it */
	if (!t->nqueue && tui_said_at_limit(t, &c, cvt_sim_params(t->sim))) {
		cvt_command_clear(&c);
		return;
	}
	/* nor is one that sets a value already in force, or one the run
	 * refuses (a ratio command under the forces law): stopping at a frame
	 * for it would restart the integrator there, and the run would differ
	 * from one without it (and from the replay of :save, which has no
	 * such command) */
	if (!t->nqueue && !t->paused && !t->failed) {
		int kind = cvt_command_ratio_kind(&c);
		if (cvt_command_is_noop(&c, cvt_sim_params(t->sim))) {
			char value[48];
			cvt_param_format(c.param, cvt_param_get(cvt_sim_params(t->sim), c.param), value, sizeof value);
			tui_message(t, 0, "%s is already %s: nothing to change", c.param->name, value);
			cvt_command_clear(&c);
			return;
		}
		if (kind >= 0 && cvt_sim_ratio_check(t->sim, (enum cvt_ratio_command)kind, c.value, &err)) {
			tui_message(t, 1, "%s", err.msg);
			cvt_command_clear(&c);
			return;
		}
	}
	/* two arrays, one capacity: it grows once both have */
	size_t cap = t->capqueue, cap_src = t->capqueue;
	if (CVT_GROW(&t->queue, &cap, t->nqueue + 1) ||
	    CVT_GROW_EXACT(&t->queue_src, &cap_src, cap)) {
		cvt_command_clear(&c);
		tui_message(t, 1, "out of memory");
		return;
	}
	t->capqueue = cap;
	t->queue_src[t->nqueue] = t->source_key;
	t->queue[t->nqueue++] = c;
	if (t->paused || t->failed)
		tui_apply_queue(t);
}

void tui_run_queue(struct cvt_tui *t)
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
void tui_advance(struct cvt_tui *t, double target, int exact)
{
	struct cvt_error err;
	if (!cvt_player_advance(&t->player, target, exact, &err))
		return;
	double now = cvt_sim_time(t->sim);
	if (now < target) {
		t->failed = 1;
		t->paused = 1;
		char how[128];
		tui_message(t, 1, "%s (change a parameter and %s to restart)", err.msg,
			    tui_restart_hint(t, how, sizeof how));
	} else {
		tui_message(t, 1, "%s", err.msg);
	}
}

void tui_apply_queue(struct cvt_tui *t)
{
	if (!t->nqueue)
		return;
	if (!t->failed)
		tui_advance(t, cvt_sim_time(t->sim), 1);
	tui_run_queue(t);
}

int tui_queue_changes_something(struct cvt_tui *t, double target)
{
	if (!t->nqueue)
		return 0;
	/* the queue runs at target after the scenario's commands due there */
	struct cvt_params p = *cvt_sim_params(t->sim);
	if (cvt_player_params_at(&t->player, target, &p))
		return 1;
	for (size_t k = 0; k < t->nqueue; k++)
		if (!cvt_command_is_noop(&t->queue[k], &p))
			return 1;
	return 0;
}

void tui_frame(struct cvt_tui *t, double wall_dt)
{
	t->frame++;
	double dt = 0;
	if (!t->paused && !t->failed)
		dt = wall_dt * t->speed;
	double before = cvt_sim_time(t->sim);
	if (dt > 0 || t->nqueue) {
		/* a stop exactly at the frame only for a command that changes
		 * something there: a stop restarts the integrator */
		if (!t->failed)
			tui_advance(t, before + dt, tui_queue_changes_something(t, before + dt));
		tui_run_queue(t);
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

/* ---- modes and keys ---- */

enum tui_mode tui_mode(const struct cvt_tui *t)
{
	enum tui_mode top = TUI_MODE_CHARTS;
	for (int m = TUI_MODE_CHARTS; m <= TUI_MODE_CONFIRM_QUIT; m++)
		if (t->modes & (1u << m))
			top = (enum tui_mode)m;
	return top;
}

int tui_mode_open(const struct cvt_tui *t, enum tui_mode m)
{
	return m == TUI_MODE_CHARTS || (t->modes & (1u << m)) != 0;
}

void tui_mode_set(struct cvt_tui *t, enum tui_mode m, int open)
{
	if (open && m == TUI_MODE_HELP && !tui_mode_open(t, m))
		t->help_scroll = 0;
	if (open)
		t->modes |= 1u << m;
	else
		t->modes &= ~(1u << m);
}

/* A key in the help overlay: scrolls it (what the box cannot hold), or
 * closes it; the overlay clamps the scroll. */
static void help_key(struct cvt_tui *t, int key)
{
	int page = t->grid.h - 6 > 1 ? t->grid.h - 6 : 1;
	switch (key) {
	case CVT_KEY_UP: t->help_scroll--; break;
	case CVT_KEY_DOWN: t->help_scroll++; break;
	case CVT_KEY_PAGEUP: t->help_scroll -= page; break;
	case CVT_KEY_PAGEDOWN: t->help_scroll += page; break;
	case CVT_KEY_HOME: t->help_scroll = 0; break;
	case CVT_KEY_END: t->help_scroll = 1 << 20; break;
	default:
		tui_mode_set(t, TUI_MODE_HELP, 0);
		t->show_text[0] = '\0';
		return;
	}
	if (t->help_scroll < 0)
		t->help_scroll = 0;
}

/* A key in the event log: scrolls it, or closes it. */
static void log_key(struct cvt_tui *t, int key)
{
	int page = t->grid.h - 6 > 1 ? t->grid.h - 6 : 1;
	int most = (int)t->nevents - 1 > 0 ? (int)t->nevents - 1 : 0;
	switch (key) {
	case CVT_KEY_UP: t->log_scroll++; break;
	case CVT_KEY_DOWN: t->log_scroll--; break;
	case CVT_KEY_PAGEUP: t->log_scroll += page; break;
	case CVT_KEY_PAGEDOWN: t->log_scroll -= page; break;
	case CVT_KEY_HOME: t->log_scroll = most; break;
	case CVT_KEY_END: t->log_scroll = 0; break;
	default: tui_mode_set(t, TUI_MODE_LOG, 0); return;
	}
	if (t->log_scroll > most)
		t->log_scroll = most;
	if (t->log_scroll < 0)
		t->log_scroll = 0;
}

void tui_key(struct cvt_tui *t, int key)
{
	t->dirty = 1;
	switch (tui_mode(t)) {
	case TUI_MODE_CONFIRM_QUIT:
		tui_mode_set(t, TUI_MODE_CONFIRM_QUIT, 0);
		if (key == 'y' || key == 'Y') {
			t->quit = 1;
		} else {
			tui_message(t, 0, "still recording to %s", t->rec_path);
		}
		return;
	case TUI_MODE_PROMPT:
		tui_prompt_key(t, key);
		return;
	case TUI_MODE_HELP:
		help_key(t, key);
		return;
	case TUI_MODE_LOG:
		log_key(t, key);
		return;
	case TUI_MODE_CHARTS:
		break;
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
	char keys[100];
	tui_message(t, 1, "key %s is not bound (%s lists the keys)", name,
		    tui_key_or_command(t, CVT_CMD_HELP, ":", keys, sizeof keys));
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
	return cvt_command_ratio_kind(c) >= 0;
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
	t->ch_belt = cvt_channel_find("belt_use");
	t->ch_clutch = cvt_channel_find("clutch_state");
	t->ch_belt_slip = cvt_channel_find("belt_slip");
	t->ch_T_belt = cvt_channel_find("T_belt");
	t->ch_T_belt_cap = cvt_channel_find("T_belt_cap");
	t->ch_T_clutch = cvt_channel_find("T_clutch");
	t->ch_T_clutch_cap = cvt_channel_find("T_clutch_cap");
	t->ch_F_p = cvt_channel_find("F_p");
	t->ch_F_p_target = cvt_channel_find("F_p_target");
	t->ch_F_s = cvt_channel_find("F_s");
	t->ch_shift_mode = cvt_channel_find("shift_mode");
	t->belt_max = -INFINITY;
	t->belt_max_t = NAN;
	const char *cs = nl_langinfo(CODESET);
	t->utf8 = cs && (!strcmp(cs, "UTF-8") || !strcmp(cs, "utf8"));
	t->braille = t->utf8 && !o->ascii;
	tui_setup_ops(t);
	tui_default_layouts(t);
	tui_reset_fixed(t);
	for (size_t k = 0; k < sizeof default_bindings / sizeof default_bindings[0]; k++) {
		int key;
		if (cvt_key_parse(default_bindings[k].key, &key, NULL) == 0)
			tui_set_binding(t, key, default_bindings[k].command);
	}
	if (cvt_grid_init(&t->grid, width, height, err))
		return CVT_EXIT_RUNTIME;
	if (cvt_series_init(&t->hist, TUI_HISTORY_ROWS, t->nch, err) ||
	    cvt_series_init(&t->curve, TUI_CURVE_ROWS, t->nch, err))
		return CVT_EXIT_RUNTIME;
	t->sample_row = malloc(2 * t->nch * sizeof *t->sample_row);
	t->curve_lo = malloc(2 * t->nch * sizeof *t->curve_lo);
	t->curve_hi = t->curve_lo ? t->curve_lo + t->nch : NULL;
	tui_curve_clear(t);
	/* the curve fills slowly (only where the point moves): its memory is
	 * taken now, so the run's footprint stays flat as it fills */
	memset(t->curve.data, 0, t->curve.cap * t->curve.ncol * sizeof *t->curve.data);
	if (!t->sample_row || !t->curve_lo) {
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
	if (tui_make_sim(t, &p, &t->sim, &t->sum, err))
		return CVT_EXIT_USAGE;
	tui_watch_reset(t);
	if (o->log_map)
		snprintf(t->meas_map, sizeof t->meas_map, "%s", o->log_map);
	t->meas_sets = o->sets;
	t->meas_nsets = (size_t)(o->nsets > 0 ? o->nsets : 0);
	if (o->log && tui_meas_set(t, o->log, err))
		return CVT_EXIT_RUNTIME;
	t->start = p;
	t->initial = p;
	t->shown = p;
	t->has_scenario = o->scenario != NULL;
	/* t->orig keeps the scenario as loaded (it owns the file names), for
	 * replay; the player consumes a copy */
	t->orig = t->sc;
	if (tui_copy_scenario(&t->sc, &t->orig)) {
		fprintf(stderr, "cvtbench: out of memory\n");
		return 1;
	}
	t->ex = (struct cvt_exec){ .sim = t->sim, .ops = &t->ops, .ctx = t };
	if (cvt_player_start(&t->player, &t->sc, t->sim, &t->ops, t, err))
		tui_message(t, 1, "%s", err->msg);
	tui_throttle_keys(t);
	t->dirty = 1;
	return 0;
}

void tui_free(struct cvt_tui *t)
{
	tui_finish_recording(t);
	tui_clear_queue(t);
	free(t->queue);
	free(t->queue_src);
	tui_log_clear(t);
	free(t->log);
	tui_events_clear(t);
	free(t->events);
	cvt_scenario_free(&t->orig);
	for (int k = 0; k < CVT_KEY_LIMIT; k++)
		free(t->bind[k]);
	if (t->sim)
		cvt_sim_free(t->sim);
	free(t->sum);
	tui_meas_drop(t);
	tui_ghosts_clear(t);
	cvt_scenario_free(&t->sc);
	cvt_series_free(&t->hist);
	cvt_series_free(&t->curve);
	free(t->curve_lo);
	cvt_grid_free(&t->grid);
	cvt_csv_free(&t->csv);
	free(t->sample_row);
	memset(t, 0, sizeof *t);
}
