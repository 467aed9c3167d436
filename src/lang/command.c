/*
 * The command language: one table, one parser, one executor (command.h).
 */
#include "cvtbench/lang/command.h"
#include "cvtbench/core/strbuf.h"
#include "command_impl.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* the words of commands.def's rows */
static const char *const switch_words[] = { "on", "off", "toggle", NULL };
static const char *const scale_words[] = { "auto", "fixed", "toggle", NULL };
static const char *const cursor_words[] = { "left", "right", "off", NULL };
static const char *const layout_words[] = { "next", NULL };
static const char *const logfile_words[] = { "off", NULL };
/* logfile FILE [offset T|align launch] (--log-offset, --align) */
static const char *const align_values[] = { "launch", NULL };
static const struct cvt_command_option logfile_options[] = {
	{ "offset", NULL, "T", "a time in s (the log's time that is the model's t = 0)" },
	{ "align", align_values, NULL, NULL },
	{ NULL, NULL, NULL, NULL },
};
static const char *const ghost_words[] = { "pin", "list", "clear", "compare", NULL };
static const char *const panel_words[] = { "short", "full", "toggle", NULL };
static const char *const curve_words[] = { "clear", NULL };

/* its scope column */
#define SCOPE_MODEL (CVT_SCOPE_FILE | CVT_SCOPE_PROMPT | CVT_SCOPE_TIMED)
#define SCOPE_SETUP (CVT_SCOPE_FILE | CVT_SCOPE_PROMPT)
#define SCOPE_FILEONLY CVT_SCOPE_FILE
#define SCOPE_DISPLAY (CVT_SCOPE_FILE | CVT_SCOPE_PROMPT | CVT_SCOPE_FRONT)
#define SCOPE_LIVE (CVT_SCOPE_PROMPT | CVT_SCOPE_FRONT)
#define SCOPE_LOOK (SCOPE_LIVE | CVT_SCOPE_VIEW)

static const struct cvt_command_info table[] = {
#define CVT_MODEL(KIND, name, args, words, options, param, complete, scope, hint, usage, help) \
	{ #name, CVT_CMD_##KIND, CVT_ARGS_##args, words, options, param, CVT_COMPLETE_##complete, \
	  SCOPE_##scope, hint, usage, help },
#define CVT_FRONT CVT_MODEL
#include "cvtbench/lang/commands.def"
#undef CVT_MODEL
#undef CVT_FRONT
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

const struct cvt_command_option *cvt_command_option_find(const struct cvt_command_info *info,
							  const char *name)
{
	for (const struct cvt_command_option *o = info ? info->options : NULL; o && o->name; o++)
		if (!strcmp(o->name, name))
			return o;
	return NULL;
}

const struct cvt_command_info *cvt_command_info_of(enum cvt_command_kind kind)
{
	/* the enum is made from the same rows, in their order */
	if ((unsigned)kind >= NCOMMANDS)
		return NULL;
	return &table[kind];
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

/* The shortest %g that reads back as exactly v. */
static void put_number(struct cvt_strbuf *b, double v)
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
	cvt_strbuf_adds(b, tmp);
}

static void put_word(struct cvt_strbuf *b, const char *s)
{
	int quote = !*s || *s == '#';
	for (const char *p = s; *p; p++)
		if (cvt_cmd_is_blank((unsigned char)*p) || *p == '"' || *p == '\\')
			quote = 1;
	if (!quote) {
		cvt_strbuf_adds(b, s);
		return;
	}
	cvt_strbuf_addch(b, '"');
	for (const char *p = s; *p; p++) {
		if (*p == '"' || *p == '\\')
			cvt_strbuf_addch(b, '\\');
		cvt_strbuf_addch(b, *p);
	}
	cvt_strbuf_addch(b, '"');
}

static const char op_chars[] = { '=', '+', '-', '*', '/' };

size_t cvt_command_format(const struct cvt_command *c, char *buf, size_t size)
{
	struct cvt_strbuf b;
	cvt_strbuf_init_fixed(&b, buf, size);
	const struct cvt_command_info *info = cvt_command_info_of(c->kind);
	if (!info)
		return 0;
	if (c->timed) {
		cvt_strbuf_adds(&b, "at ");
		put_number(&b, c->at);
		cvt_strbuf_adds(&b, " ");
	}
	cvt_strbuf_adds(&b, info->name);
	switch (info->args) {
	case CVT_ARGS_SET:
		cvt_strbuf_addf(&b, " %s ", c->param->name);
		if (c->param->kind == CVT_PARAM_WORD) {
			cvt_strbuf_adds(&b, c->param->words[(int)c->value]);
			break;
		}
		if (c->op != CVT_OP_ABS || c->value < 0 || (c->value == 0 && signbit(c->value)))
			cvt_strbuf_addch(&b, op_chars[c->op]);
		put_number(&b, c->value);
		break;
	case CVT_ARGS_WORD:
		if (info->param)
			cvt_strbuf_addf(&b, " %s", c->param->words[(int)c->value]);
		else
			cvt_strbuf_addf(&b, " %s", info->words[c->sw]);
		break;
	case CVT_ARGS_OPT_WORD:
		if (c->sw != CVT_SWITCH_ON)
			cvt_strbuf_addf(&b, " %s", info->words[c->sw]);
		break;
	case CVT_ARGS_NUMBER:
		cvt_strbuf_adds(&b, " ");
		put_number(&b, c->value);
		break;
	case CVT_ARGS_LAYOUT:
		if (c->sw == CVT_SWITCH_TOGGLE)
			cvt_strbuf_addf(&b, " %s", info->words[0]);
		else
			cvt_strbuf_addf(&b, " %d", (int)c->value);
		break;
	case CVT_ARGS_SPEED:
		cvt_strbuf_adds(&b, " ");
		if (c->op != CVT_OP_ABS)
			cvt_strbuf_addch(&b, op_chars[c->op]);
		put_number(&b, c->value);
		break;
	case CVT_ARGS_BIND:
		cvt_strbuf_addf(&b, " %s %s", c->argv[0], c->argv[1]);
		break;
	case CVT_ARGS_PATH:
	case CVT_ARGS_LOGFILE:
	case CVT_ARGS_CHANNELS:
	case CVT_ARGS_TOPIC:
	case CVT_ARGS_PARAMS:
	case CVT_ARGS_POINTS:
		for (int k = 0; k < c->argc; k++) {
			cvt_strbuf_adds(&b, " ");
			put_word(&b, c->argv[k]);
		}
		break;
	case CVT_ARGS_NONE:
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
