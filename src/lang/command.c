/*
 * The command language: one table, one parser, one executor (command.h).
 */
#include "cvtbench/lang/command.h"
#include "command_impl.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char *const switch_words[] = { "on", "off", "toggle", NULL };
static const char *const scale_words[] = { "auto", "fixed", "toggle", NULL };
static const char *const cursor_words[] = { "left", "right", "off", NULL };

#define MODEL (CVT_SCOPE_FILE | CVT_SCOPE_PROMPT | CVT_SCOPE_TIMED)
#define SETUP (CVT_SCOPE_FILE | CVT_SCOPE_PROMPT)
#define VIEW (CVT_SCOPE_FILE | CVT_SCOPE_PROMPT | CVT_SCOPE_FRONT)
#define LIVE (CVT_SCOPE_PROMPT | CVT_SCOPE_FRONT)
#define LOOK (LIVE | CVT_SCOPE_VIEW)

static const struct cvt_command_info table[] = {
	{ "set", CVT_CMD_SET, CVT_ARGS_SET, NULL, MODEL, "set NAME VALUE",
	  "set a parameter; VALUE may be relative: +X, -X, *X, /X (=X is absolute); a relative throttle stops at 0 and 1" },
	{ "accelerate", CVT_CMD_ACCELERATE, CVT_ARGS_NONE, NULL, MODEL, "accelerate",
	  "move the ratio toward ratio_max at the ratio rate" },
	{ "decelerate", CVT_CMD_DECELERATE, CVT_ARGS_NONE, NULL, MODEL, "decelerate",
	  "move the ratio toward ratio_min at the ratio rate" },
	{ "hold", CVT_CMD_HOLD, CVT_ARGS_NONE, NULL, MODEL, "hold",
	  "keep the ratio where it is" },
	{ "ratio", CVT_CMD_RATIO, CVT_ARGS_NUMBER, NULL, MODEL, "ratio X",
	  "move the ratio toward X at the ratio rate" },
	{ "load", CVT_CMD_LOAD, CVT_ARGS_WORD, NULL, MODEL, "load smooth|rough|irregular",
	  "road load case (same as set load)" },
	{ "engine_curve", CVT_CMD_ENGINE_CURVE, CVT_ARGS_POINTS, NULL, MODEL, "engine_curve RPM:NM RPM:NM...",
	  "full-load torque curve of engine = curve (monotone cubic through the points)" },
	{ "engine_drag", CVT_CMD_ENGINE_DRAG, CVT_ARGS_POINTS, NULL, MODEL, "engine_drag RPM:NM RPM:NM...",
	  "motoring torque of engine = curve at a closed throttle (engine braking; held beyond the points)" },
	{ "end", CVT_CMD_END, CVT_ARGS_NUMBER, NULL, SETUP, "end T",
	  "run length in seconds (same as set t_end)" },
	{ "include", CVT_CMD_INCLUDE, CVT_ARGS_PATH, NULL, CVT_SCOPE_FILE, "include FILE",
	  "read another scenario here (path relative to this file)" },
	{ "bind", CVT_CMD_BIND, CVT_ARGS_BIND, NULL, VIEW, "bind KEY COMMAND...",
	  "make KEY run COMMAND (KEY: a character, <Up>, <C-x>, <F1>, ...)" },
	{ "chart", CVT_CMD_CHART, CVT_ARGS_CHANNELS, NULL, VIEW, "chart CHANNEL...",
	  "show one chart per channel" },
	{ "window", CVT_CMD_WINDOW, CVT_ARGS_NUMBER, NULL, VIEW, "window T",
	  "chart time window in seconds" },
	{ "layout", CVT_CMD_LAYOUT, CVT_ARGS_LAYOUT, NULL, VIEW, "layout next|N",
	  "next chart layout, or layout N" },
	{ "scale", CVT_CMD_SCALE, CVT_ARGS_WORD, scale_words, VIEW, "scale auto|fixed|toggle",
	  "autoscale the charts, or a fixed scale that keeps zero visible" },
	{ "braille", CVT_CMD_BRAILLE, CVT_ARGS_WORD, switch_words, VIEW, "braille on|off|toggle",
	  "draw charts with braille dots (UTF-8) or ASCII" },
	{ "speed", CVT_CMD_SPEED, CVT_ARGS_SPEED, NULL, VIEW, "speed X|*X|/X",
	  "simulated seconds per wall-clock second (0.1 to 1000)" },
	{ "pause", CVT_CMD_PAUSE, CVT_ARGS_OPT_WORD, switch_words, LIVE, "pause [on|off|toggle]",
	  "stop simulation time (toggle: pause or resume)" },
	{ "resume", CVT_CMD_RESUME, CVT_ARGS_NONE, NULL, LIVE, "resume",
	  "let simulation time run again" },
	{ "step", CVT_CMD_STEP, CVT_ARGS_NONE, NULL, LIVE, "step",
	  "advance one frame while paused" },
	{ "restart", CVT_CMD_RESTART, CVT_ARGS_NONE, NULL, LIVE, "restart",
	  "start again from t = 0 with the current parameters" },
	{ "record", CVT_CMD_RECORD, CVT_ARGS_WORD, switch_words, LIVE, "record on|off|toggle",
	  "record every sample to a timestamped CSV file" },
	{ "replay", CVT_CMD_REPLAY, CVT_ARGS_NONE, NULL, LIVE, "replay",
	  "start the loaded scenario again from t = 0, with its events" },
	{ "marks", CVT_CMD_MARKS, CVT_ARGS_WORD, switch_words, VIEW, "marks on|off|toggle",
	  "mark on the charts the times at which commands took effect" },
	{ "cursor", CVT_CMD_CURSOR, CVT_ARGS_WORD, cursor_words, LOOK, "cursor left|right|off",
	  "move a time cursor over the charts; the panel reads the values there" },
	{ "show", CVT_CMD_SHOW, CVT_ARGS_PARAMS, NULL, LOOK, "show [PARAMETER...]",
	  "current value, default, unit and range (no name: the changed parameters)" },
	{ "log", CVT_CMD_LOG, CVT_ARGS_NONE, NULL, LOOK, "log",
	  "show the event log: scenario events and commands with their times" },
	{ "prompt", CVT_CMD_PROMPT, CVT_ARGS_NONE, NULL, LOOK, "prompt",
	  "open the command prompt" },
	{ "help", CVT_CMD_HELP, CVT_ARGS_TOPIC, NULL, LOOK, "help [COMMAND|PARAMETER]",
	  "show the keys and commands, or help on one command or parameter" },
	{ "quit", CVT_CMD_QUIT, CVT_ARGS_NONE, NULL, LOOK, "quit",
	  "leave the workbench" },
	{ "save", CVT_CMD_SAVE, CVT_ARGS_PATH, NULL, LIVE, "save FILE",
	  "write a scenario that reproduces this run" },
	{ "csv", CVT_CMD_CSV, CVT_ARGS_PATH, NULL, LIVE, "csv FILE",
	  "write the history in the chart window as CSV" },
};

#define NCOMMANDS (sizeof table / sizeof table[0])

const struct cvt_command_info *cvt_command_table(size_t *n)
{
	if (n)
		*n = NCOMMANDS;
	return table;
}

const struct cvt_command_info *cvt_command_find(const char *name)
{
	for (size_t k = 0; k < NCOMMANDS; k++)
		if (!strcmp(table[k].name, name))
			return &table[k];
	return NULL;
}

const struct cvt_command_info *cvt_command_info_of(enum cvt_command_kind kind)
{
	for (size_t k = 0; k < NCOMMANDS; k++)
		if (table[k].kind == kind)
			return &table[k];
	return NULL;
}

const char *const *cvt_command_names(void)
{
	static const char *names[NCOMMANDS + 2];
	if (!names[0]) {
		for (size_t k = 0; k < NCOMMANDS; k++)
			names[k] = table[k].name;
		names[NCOMMANDS] = "at";
	}
	return names;
}

/* ---- formatting ---- */

struct sbuf {
	char *buf;
	size_t size, len;
};

static void put(struct sbuf *b, const char *fmt, ...) CVT_PRINTF(2, 3);
static void put(struct sbuf *b, const char *fmt, ...)
{
	va_list ap;
	va_start(ap, fmt);
	char *dst = b->len < b->size ? b->buf + b->len : NULL;
	size_t room = b->len < b->size ? b->size - b->len : 0;
	int n = vsnprintf(dst, room, fmt, ap);
	va_end(ap);
	if (n > 0)
		b->len += (size_t)n;
}

/* The shortest %g that reads back as exactly v. */
static void put_number(struct sbuf *b, double v)
{
	char tmp[40];
	/* no exponent for whole parts that %g would print in full anyway */
	int first = 1;
	if (fabs(v) >= 1 && fabs(v) < 1e15)
		first = (int)floor(log10(fabs(v))) + 1;
	for (int prec = first; prec <= 17; prec++) {
		snprintf(tmp, sizeof tmp, "%.*g", prec, v);
		if (strtod(tmp, NULL) == v)
			break;
	}
	put(b, "%s", tmp);
}

static void put_word(struct sbuf *b, const char *s)
{
	int quote = !*s || *s == '#';
	for (const char *p = s; *p; p++)
		if (is_blank((unsigned char)*p) || *p == '"' || *p == '\\')
			quote = 1;
	if (!quote) {
		put(b, "%s", s);
		return;
	}
	put(b, "\"");
	for (const char *p = s; *p; p++)
		put(b, "%s%c", *p == '"' || *p == '\\' ? "\\" : "", *p);
	put(b, "\"");
}

static const char op_chars[] = { '=', '+', '-', '*', '/' };

size_t cvt_command_format(const struct cvt_command *c, char *buf, size_t size)
{
	struct sbuf b = { buf, size, 0 };
	const struct cvt_command_info *info = cvt_command_info_of(c->kind);
	if (size)
		buf[0] = '\0';
	if (!info)
		return 0;
	if (c->timed) {
		put(&b, "at ");
		put_number(&b, c->at);
		put(&b, " ");
	}
	put(&b, "%s", info->name);
	switch (c->kind) {
	case CVT_CMD_SET:
		put(&b, " %s ", c->param->name);
		if (c->param->kind == CVT_PARAM_WORD) {
			put(&b, "%s", c->param->words[(int)c->value]);
			break;
		}
		if (c->op != CVT_OP_ABS || c->value < 0 || (c->value == 0 && signbit(c->value)))
			put(&b, "%c", op_chars[c->op]);
		put_number(&b, c->value);
		break;
	case CVT_CMD_LOAD:
		put(&b, " %s", c->param->words[(int)c->value]);
		break;
	case CVT_CMD_END:
	case CVT_CMD_RATIO:
	case CVT_CMD_WINDOW:
		put(&b, " ");
		put_number(&b, c->value);
		break;
	case CVT_CMD_LAYOUT:
		if (c->sw == CVT_SWITCH_TOGGLE)
			put(&b, " next");
		else
			put(&b, " %d", (int)c->value);
		break;
	case CVT_CMD_SCALE:
		put(&b, " %s", scale_words[c->sw]);
		break;
	case CVT_CMD_BRAILLE:
	case CVT_CMD_RECORD:
	case CVT_CMD_MARKS:
		put(&b, " %s", switch_words[c->sw]);
		break;
	case CVT_CMD_CURSOR:
		put(&b, " %s", cursor_words[c->sw]);
		break;
	case CVT_CMD_PAUSE:
		if (c->sw != CVT_SWITCH_ON)
			put(&b, " %s", switch_words[c->sw]);
		break;
	case CVT_CMD_SPEED:
		put(&b, " ");
		if (c->op != CVT_OP_ABS)
			put(&b, "%c", op_chars[c->op]);
		put_number(&b, c->value);
		break;
	case CVT_CMD_BIND:
		put(&b, " %s %s", c->argv[0], c->argv[1]);
		break;
	case CVT_CMD_INCLUDE:
	case CVT_CMD_SAVE:
	case CVT_CMD_CSV:
	case CVT_CMD_ENGINE_CURVE:
	case CVT_CMD_ENGINE_DRAG:
	case CVT_CMD_CHART:
	case CVT_CMD_HELP:
	case CVT_CMD_SHOW:
		for (int k = 0; k < c->argc; k++) {
			put(&b, " ");
			put_word(&b, c->argv[k]);
		}
		break;
	default:
		break;
	}
	return b.len;
}

int cvt_command_describe_param(const struct cvt_param_info *pi, const struct cvt_params *p,
				char *buf, size_t size)
{
	char def[64], cur[64], range[256];
	const char *unit = strcmp(pi->unit, "-") ? pi->unit : "";
	const char *sp = *unit ? " " : "";
	cvt_param_format(pi, pi->def, def, sizeof def);
	cvt_param_format_range(pi, range, sizeof range);
	if (!p)
		return snprintf(buf, size, "%s = %s%s%s, allowed %s", pi->name, def, sp, unit, range);
	double v = cvt_param_get(p, pi);
	cvt_param_format(pi, v, cur, sizeof cur);
	if (v == pi->def)
		return snprintf(buf, size, "%s = %s%s%s (the default), allowed %s", pi->name, cur, sp,
				unit, range);
	return snprintf(buf, size, "%s = %s%s%s (default %s), allowed %s", pi->name, cur, sp, unit,
			def, range);
}

int cvt_command_help_text(const char *topic, const struct cvt_params *p, char *buf, size_t size)
{
	const struct cvt_command_info *info = cvt_command_find(topic);
	if (info) {
		snprintf(buf, size, "usage: %s\n%s", info->usage, info->help);
		return 0;
	}
	if (!strcmp(topic, "at")) {
		snprintf(buf, size, "usage: at T COMMAND\nrun COMMAND when simulation time reaches T seconds");
		return 0;
	}
	const struct cvt_param_info *pi = cvt_param_find(topic);
	if (pi) {
		char row[512];
		cvt_command_describe_param(pi, p, row, sizeof row);
		snprintf(buf, size, "%s: %s", row, pi->help);
		return 0;
	}
	return -1;
}
