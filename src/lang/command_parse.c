/*
 * The command language's parser (command.h).
 *
 * A line is lexed into words (command_lex.c), then the first word (after
 * an optional `at T`) picks a row of the table and the row's argument spec
 * decides how the rest is read. Parse errors carry the column of the word
 * at fault.
 */
#include "cvtbench/lang/command.h"
#include "cvtbench/core/channels.h"
#include "cvtbench/core/geometry.h"
#include "cvtbench/core/numfmt.h"
#include "cvtbench/core/strbuf.h"
#include "command_impl.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define CHART_MAX_CHANNELS 16

/* ---- numbers and messages ---- */

static int number_error(struct cvt_error *err, const char *what, const char *text)
{
	char *end;
	double any = strtod(text, &end);
	if (end != text && !*end && !isfinite(any))
		return cvt_error_set(err, "invalid %s '%s': not a finite number", what, text);
	return cvt_error_set(err, "invalid %s '%s': not a number", what, text);
}

/* Same wording as cvt_param_parse, for a value written with an operator. */
static int value_error(struct cvt_error *err, const struct cvt_param_info *pi,
		       const char *token, const char *number)
{
	char *end;
	double any = strtod(number, &end);
	if (end != number && !*end && !isfinite(any))
		return cvt_error_set(err, "invalid value '%s' for %s: not a finite number", token, pi->name);
	return cvt_error_set(err, "invalid value '%s' for %s: not a number", token, pi->name);
}

static int op_of(char ch, enum cvt_set_op *op)
{
	switch (ch) {
	case '=': *op = CVT_OP_ABS; return 1;
	case '+': *op = CVT_OP_ADD; return 1;
	case '-': *op = CVT_OP_SUB; return 1;
	case '*': *op = CVT_OP_MUL; return 1;
	case '/': *op = CVT_OP_DIV; return 1;
	default: return 0;
	}
}

double cvt_set_op_apply(enum cvt_set_op op, double current, double value)
{
	switch (op) {
	case CVT_OP_ADD: return current + value;
	case CVT_OP_SUB: return current - value;
	case CVT_OP_MUL: return current * value;
	case CVT_OP_DIV: return current / value;
	case CVT_OP_ABS: break;
	}
	return value;
}

int cvt_set_op_result(enum cvt_set_op op, double current, double value, const char *what,
		      double *out, struct cvt_error *err)
{
	static const char sign[] = { [CVT_OP_ADD] = '+', [CVT_OP_SUB] = '-', [CVT_OP_MUL] = '*',
				     [CVT_OP_DIV] = '/' };
	double v = cvt_set_op_apply(op, current, value);
	if (op != CVT_OP_ABS && !isfinite(v) && isfinite(current))
		return cvt_error_set(err, "%s %c%s: %s %c %s overflows (no number is that large)", what,
				     sign[op], cvt_num(value).s, cvt_num(current).s, sign[op],
				     cvt_num(value).s);
	*out = v;
	return 0;
}

int cvt_speed_check(double speed, struct cvt_error *err)
{
	if (!(speed >= CVT_SPEED_MIN && speed <= CVT_SPEED_MAX))
		return cvt_error_set(err, "speed %s is out of range: allowed [%g, %g]",
				     cvt_num(speed).s, CVT_SPEED_MIN, CVT_SPEED_MAX);
	return 0;
}

/* At parse time the parameters are not known yet: the widest range any
 * ratio_min..ratio_max can have. */
static int check_ratio_range(double ratio, struct cvt_error *err)
{
	const struct cvt_param_info *range = cvt_param_find("ratio_max");
	if (!(ratio >= range->min && ratio <= range->max))
		return cvt_error_set(err, "ratio %s is out of range: allowed [%g, %g]",
				     cvt_num(ratio).s, range->min, range->max);
	return 0;
}

int cvt_command_check_ratio(double ratio, const struct cvt_params *p, struct cvt_error *err)
{
	return cvt_params_check_ratio(p, ratio, err);
}

/* ---- parser ---- */

struct parse {
	const struct lexed *lx;
	enum cvt_origin origin;
	int i;                      /* index of the command word */
	const struct cvt_command_info *info;
	struct cvt_command *c;
	int *col;
	struct cvt_error *err;
};

static int fail_at(struct parse *ps, int tok, const char *fmt, ...) CVT_PRINTF(3, 4);

static int fail_at(struct parse *ps, int tok, const char *fmt, ...)
{
	if (ps->col)
		*ps->col = ps->lx->t[tok].col;
	if (ps->err) {
		va_list ap;
		va_start(ap, fmt);
		vsnprintf(ps->err->msg, sizeof ps->err->msg, fmt, ap);
		va_end(ap);
	}
	return -1;
}

/* err already filled: just record the column */
static int fail_col(struct parse *ps, int tok)
{
	if (ps->col)
		*ps->col = ps->lx->t[tok].col;
	return -1;
}

static int nargs(const struct parse *ps)
{
	return ps->lx->n - ps->i - 1;
}

static const char *arg(const struct parse *ps, int k)
{
	return ps->lx->t[ps->i + 1 + k].text;
}

static int missing(struct parse *ps)
{
	return fail_at(ps, ps->i, "missing argument to '%s' (usage: %s)", ps->info->name, ps->info->usage);
}

/* Requires between lo and hi arguments. */
static int want_args(struct parse *ps, int lo, int hi)
{
	int n = nargs(ps);
	if (n < lo)
		return missing(ps);
	if (n > hi) {
		int extra = ps->i + 1 + hi;
		if (extra >= MAX_TOKENS)
			return fail_at(ps, ps->i, "too many arguments to '%s' (usage: %s)",
				       ps->info->name, ps->info->usage);
		return fail_at(ps, extra, "unexpected argument '%s' to '%s' (usage: %s)",
			       ps->lx->t[extra].text, ps->info->name, ps->info->usage);
	}
	return 0;
}

static int add_strings(struct cvt_command *c, int n, const char *const *s)
{
	size_t total = 0;
	for (int k = 0; k < n; k++)
		total += strlen(s[k]) + 1;
	free(c->strings);
	c->strings = NULL;
	c->argc = 0;
	if (n == 0)
		return 0;
	char *block = malloc(total);
	if (!block)
		return -1;
	char *p = block;
	for (int k = 0; k < n; k++) {
		size_t len = strlen(s[k]) + 1;
		memcpy(p, s[k], len);
		c->argv[k] = p;
		p += len;
	}
	c->strings = block;
	c->argc = n;
	return 0;
}

static int unknown_param(struct parse *ps, int tok, const char *name)
{
	const char *s = cvt_param_suggest(name);
	if (s)
		return fail_at(ps, tok, "unknown parameter '%s' (did you mean '%s'?)", name, s);
	return fail_at(ps, tok, "unknown parameter '%s' (see 'cvtbench params')", name);
}

static int parse_params(struct parse *ps);

static int parse_set(struct parse *ps)
{
	struct cvt_command *c = ps->c;
	/* `set NAME` alone at the prompt asks for the value: it is `show NAME` */
	if (nargs(ps) == 1 && ps->origin == CVT_ORIGIN_PROMPT && !c->timed) {
		c->kind = CVT_CMD_SHOW;
		return parse_params(ps);
	}
	if (want_args(ps, 2, 2))
		return -1;
	int tn = ps->i + 1, tv = ps->i + 2;
	const char *name = arg(ps, 0), *text = arg(ps, 1);
	const struct cvt_param_info *pi = cvt_param_find(name);
	if (!pi)
		return unknown_param(ps, tn, name);
	c->param = pi;
	c->op = CVT_OP_ABS;
	c->arg_col = ps->lx->t[tv].col;
	if (c->timed && !strcmp(pi->name, "t_end"))
		return fail_at(ps, tn, "'set t_end' cannot follow 'at': the run length is fixed when the run starts");
	if (pi->kind == CVT_PARAM_WORD) {
		if (text[0] == '=')
			text++;
		if (cvt_param_parse(pi, text, &c->value, ps->err))
			return fail_col(ps, tv);
		return 0;
	}
	const char *number = text;
	if (op_of(text[0], &c->op))
		number = text + 1;
	double v;
	if (number == text) {
		if (cvt_param_parse(pi, text, &v, ps->err))
			return fail_col(ps, tv);
	} else if (cvt_parse_number(number, &v)) {
		return value_error(ps->err, pi, text, number), fail_col(ps, tv);
	}
	if (c->op == CVT_OP_DIV && v == 0)
		return fail_at(ps, tv, "invalid value '%s' for %s: division by zero", text, pi->name);
	c->value = v;
	if (c->op == CVT_OP_ABS && cvt_param_check(pi, v, ps->err))
		return fail_col(ps, tv);
	return 0;
}

static int parse_number_arg(struct parse *ps)
{
	struct cvt_command *c = ps->c;
	if (want_args(ps, 1, 1))
		return -1;
	int tv = ps->i + 1;
	const char *text = arg(ps, 0);
	c->arg_col = ps->lx->t[tv].col;
	if (ps->info->param) {
		/* end: the number is its parameter's */
		c->param = cvt_param_find(ps->info->param);
		if (cvt_param_parse(c->param, text, &c->value, ps->err) ||
		    cvt_param_check(c->param, c->value, ps->err))
			return fail_col(ps, tv);
		return 0;
	}
	switch (c->kind) {
	case CVT_CMD_RATIO:
		if (cvt_parse_number(text, &c->value))
			return number_error(ps->err, "ratio", text), fail_col(ps, tv);
		if (check_ratio_range(c->value, ps->err))
			return fail_col(ps, tv);
		return 0;
	default: /* window */
		if (cvt_parse_number(text, &c->value))
			return number_error(ps->err, "window", text), fail_col(ps, tv);
		if (!(c->value > 0 && c->value <= CVT_WINDOW_MAX))
			return fail_at(ps, tv, "window %s is out of range: allowed (0, %g] s",
				       cvt_num(c->value).s, CVT_WINDOW_MAX);
		return 0;
	}
}

static void word_list(const char *const *words, char *buf, size_t size)
{
	struct cvt_strbuf b;
	cvt_strbuf_init_fixed(&b, buf, size);
	for (size_t k = 0; words[k] && b.len < size; k++) {
		cvt_strbuf_adds(&b, k == 0 ? "" : words[k + 1] ? ", " : " or ");
		cvt_strbuf_adds(&b, words[k]);
	}
}

static int parse_word(struct parse *ps, int optional)
{
	struct cvt_command *c = ps->c;
	if (want_args(ps, optional ? 0 : 1, 1))
		return -1;
	if (ps->info->param) {
		/* load: a word of its parameter */
		c->param = cvt_param_find(ps->info->param);
		c->arg_col = ps->lx->t[ps->i + 1].col;
		if (cvt_param_parse(c->param, arg(ps, 0), &c->value, ps->err))
			return fail_col(ps, ps->i + 1);
		return 0;
	}
	if (nargs(ps) == 0) {
		c->sw = CVT_SWITCH_ON;
		return 0;
	}
	const char *const *words = ps->info->words;
	for (int k = 0; words[k]; k++) {
		if (!strcmp(words[k], arg(ps, 0))) {
			c->sw = (enum cvt_switch)k;
			return 0;
		}
	}
	char list[128];
	word_list(words, list, sizeof list);
	return fail_at(ps, ps->i + 1, "invalid argument '%s' to '%s' (expected %s)",
		       arg(ps, 0), ps->info->name, list);
}

static int parse_layout(struct parse *ps)
{
	if (want_args(ps, 1, 1))
		return -1;
	const char *text = arg(ps, 0);
	double v;
	if (!strcmp(text, ps->info->words[0])) {
		ps->c->sw = CVT_SWITCH_TOGGLE;
		ps->c->value = 0;
		return 0;
	}
	/* which numbers exist is the front end's to say (one message for all) */
	if (cvt_parse_number(text, &v) || fabs(v) > 1e6 || v != floor(v))
		return fail_at(ps, ps->i + 1, "invalid layout '%s' (expected %s or a layout number)", text,
			       ps->info->words[0]);
	ps->c->sw = CVT_SWITCH_ON;
	ps->c->value = v;
	return 0;
}

static int parse_speed(struct parse *ps)
{
	struct cvt_command *c = ps->c;
	if (want_args(ps, 1, 1))
		return -1;
	int tv = ps->i + 1;
	const char *text = arg(ps, 0), *number = text;
	c->op = CVT_OP_ABS;
	if (text[0] == '*' || text[0] == '/' || text[0] == '=') {
		op_of(text[0], &c->op);
		number++;
	} else if (text[0] == '+' || (text[0] == '-' && text[1])) {
		return fail_at(ps, tv, "invalid speed '%s' (expected X, *X or /X)", text);
	}
	if (cvt_parse_number(number, &c->value))
		return number_error(ps->err, "speed", text), fail_col(ps, tv);
	if (c->op == CVT_OP_ABS) {
		if (cvt_speed_check(c->value, ps->err))
			return fail_col(ps, tv);
	} else if (!(c->value > 0)) {
		return fail_at(ps, tv, "invalid speed '%s': the factor must be positive", text);
	}
	return 0;
}

static int parse_path(struct parse *ps)
{
	if (want_args(ps, 1, 1))
		return -1;
	const char *path = arg(ps, 0);
	ps->c->arg_col = ps->lx->t[ps->i + 1].col;
	if (!*path)
		return fail_at(ps, ps->i + 1, "empty file name");
	if (add_strings(ps->c, 1, &path))
		return fail_at(ps, ps->i, "out of memory");
	return 0;
}

/* "'offset T' or 'align launch'": a row's options as its usage has them */
static void options_text(const struct cvt_command_info *info, char *buf, size_t size)
{
	struct cvt_strbuf sb;
	cvt_strbuf_init_fixed(&sb, buf, size);
	for (const struct cvt_command_option *o = info->options; o && o->name; o++) {
		cvt_strbuf_addf(&sb, "%s'%s", o == info->options ? "" : o[1].name ? ", " : " or ", o->name);
		if (o->values)
			for (const char *const *v = o->values; *v; v++)
				cvt_strbuf_addf(&sb, "%s%s", v == o->values ? " " : "|", *v);
		else
			cvt_strbuf_addf(&sb, " %s", o->arg);
		cvt_strbuf_addf(&sb, "'");
	}
}

/* what an option's value must be: "'launch'", or its number's words */
static void values_text(const struct cvt_command_option *o, char *buf, size_t size)
{
	struct cvt_strbuf sb;
	cvt_strbuf_init_fixed(&sb, buf, size);
	if (!o->values) {
		cvt_strbuf_addf(&sb, "%s", o->what);
		return;
	}
	for (const char *const *v = o->values; *v; v++)
		cvt_strbuf_addf(&sb, "%s'%s'", v == o->values ? "" : " or ", *v);
}

/* logfile PATH [offset T | align launch]: the --log-offset and --align of
 * the command line (its row's options); argv keeps the words, value the
 * offset. */
static int parse_logfile(struct parse *ps)
{
	if (want_args(ps, 1, 3))
		return -1;
	int n = nargs(ps);
	const char *words[3] = { arg(ps, 0), n > 1 ? arg(ps, 1) : NULL, n > 2 ? arg(ps, 2) : NULL };
	ps->c->arg_col = ps->lx->t[ps->i + 1].col;
	if (!*words[0])
		return fail_at(ps, ps->i + 1, "empty file name");
	if (n > 1) {
		const struct cvt_command_option *o = cvt_command_option_find(ps->info, words[1]);
		char text[256];
		if (!o) {
			options_text(ps->info, text, sizeof text);
			return fail_at(ps, ps->i + 2, "'%s': after the file comes %s (usage: %s)", words[1],
				       text, ps->info->usage);
		}
		values_text(o, text, sizeof text);
		if (n < 3)
			return fail_at(ps, ps->i + 2, "'%s' needs %s after it", words[1], text);
		/* its one number is the offset, a time */
		if (!o->values && cvt_parse_number(words[2], &ps->c->value))
			return fail_at(ps, ps->i + 3, "%s '%s' is not a number of seconds", words[1], words[2]);
		int known = !o->values;
		for (const char *const *v = o->values; v && *v && !known; v++)
			known = !strcmp(*v, words[2]);
		if (!known)
			return fail_at(ps, ps->i + 3, "%s '%s': the only value%s %s", words[1], words[2],
				       o->values[0] && o->values[1] ? "s are" : " is", text);
	}
	if (add_strings(ps->c, n, words))
		return fail_at(ps, ps->i, "out of memory");
	return 0;
}

static int parse_channels(struct parse *ps)
{
	int n = nargs(ps);
	if (n < 1)
		return missing(ps);
	if (n > CHART_MAX_CHANNELS)
		return fail_at(ps, ps->i, "too many channels for 'chart' (at most %d)", CHART_MAX_CHANNELS);
	const char *names[CVT_COMMAND_MAX_ARGS];
	for (int k = 0; k < n; k++) {
		names[k] = arg(ps, k);
		/* chart Y... vs X: an X-Y chart */
		if (k == n - 2 && k > 0 && !strcmp(names[k], "vs"))
			continue;
		/* a "vs" anywhere else is a misplaced keyword, not a channel */
		if (!strcmp(names[k], "vs") && cvt_channel_find("vs") < 0)
			return fail_at(ps, ps->i + 1 + k, k == n - 1 ? "'vs' needs a channel after it (chart Y... vs X)"
							       : "'vs' comes once, before the last channel (chart Y... vs X)");
		if (cvt_channel_find(names[k]) < 0) {
			const char *s = cvt_suggest(names[k], cvt_channel_names());
			if (s)
				return fail_at(ps, ps->i + 1 + k, "unknown channel '%s' (did you mean '%s'?)",
					       names[k], s);
			return fail_at(ps, ps->i + 1 + k, "unknown channel '%s' (see 'man cvtbench')", names[k]);
		}
	}
	if (add_strings(ps->c, n, names))
		return fail_at(ps, ps->i, "out of memory");
	return 0;
}

static int parse_points(struct parse *ps)
{
	int n = nargs(ps);
	const char *name = cvt_command_info_of(ps->c->kind)->name;
	int kind = cvt_points_kind_of(name);
	if (kind < 0)
		kind = CVT_POINTS_CURVE;
	if (n < 2)
		return fail_at(ps, ps->i, "'%s' needs at least 2 points %s", name, cvt_points_info(kind)->form);
	if (n > CVT_COMMAND_MAX_ARGS)
		return fail_at(ps, ps->i, "too many points for '%s' (at most %d)", name, CVT_COMMAND_MAX_ARGS);
	const char *words[CVT_COMMAND_MAX_ARGS];
	double rpm[CVT_COMMAND_MAX_ARGS], nm[CVT_COMMAND_MAX_ARGS];
	for (int k = 0; k < n; k++) {
		struct cvt_error why;
		words[k] = arg(ps, k);
		if (cvt_points_parse(kind, words[k], &rpm[k], &nm[k], &why))
			return fail_at(ps, ps->i + 1 + k, "point %d '%s': %s", k + 1, words[k], why.msg);
	}
	/* the order and the signs, checked where the points are */
	struct cvt_params scratch;
	struct cvt_error why;
	cvt_params_default(&scratch);
	/* the first m points, m = 2 .. n: the first prefix that fails ends at
	 * the point its message names, whose column the message gets */
	for (int m = 2; m <= n; m++) {
		struct cvt_command probe = { .kind = ps->c->kind, .argc = m };
		if (cvt_command_set_points(&probe, &scratch, rpm, nm, &why))
			return fail_at(ps, ps->i + m, "%s", why.msg);
	}
	if (add_strings(ps->c, n, words))
		return fail_at(ps, ps->i, "out of memory");
	return 0;
}

static int parse_topic(struct parse *ps)
{
	if (want_args(ps, 0, 1))
		return -1;
	if (nargs(ps) == 0)
		return 0;
	const char *topic = arg(ps, 0);
	if (!cvt_command_find(topic) && !cvt_param_find(topic) && strcmp(topic, "at")) {
		const char *s = cvt_suggest(topic, cvt_command_names());
		if (!s)
			s = cvt_param_suggest(topic);
		if (s)
			return fail_at(ps, ps->i + 1, "no help on '%s' (did you mean '%s'?)", topic, s);
		return fail_at(ps, ps->i + 1, "no help on '%s' (not a command or parameter)", topic);
	}
	if (add_strings(ps->c, 1, &topic))
		return fail_at(ps, ps->i, "out of memory");
	return 0;
}

static int parse_params(struct parse *ps)
{
	int n = nargs(ps);
	if (n > CVT_COMMAND_MAX_ARGS)
		return fail_at(ps, ps->i, "too many parameters for 'show' (at most %d)", CVT_COMMAND_MAX_ARGS);
	const char *names[CVT_COMMAND_MAX_ARGS];
	for (int k = 0; k < n; k++) {
		names[k] = arg(ps, k);
		if (!cvt_param_find(names[k]))
			return unknown_param(ps, ps->i + 1 + k, names[k]);
	}
	if (add_strings(ps->c, n, names))
		return fail_at(ps, ps->i, "out of memory");
	return 0;
}

static int parse_bind(struct parse *ps)
{
	struct cvt_command *c = ps->c;
	if (nargs(ps) < 2)
		return missing(ps);
	int tk = ps->i + 1, tc = ps->i + 2;
	if (cvt_key_parse(arg(ps, 0), &c->key, ps->err))
		return fail_col(ps, tk);
	/* the bound command: raw text from its first word to the last word */
	int last = (ps->lx->n < MAX_TOKENS ? ps->lx->n : MAX_TOKENS) - 1;
	const char *raw = ps->lx->t[tc].raw;
	const char *raw_end = ps->lx->t[last].raw_end;
	if (ps->lx->n > MAX_TOKENS) {
		/* more words than stored: take the rest of the line */
		raw_end = raw;
		while (!cvt_cmd_is_end(*raw_end))
			raw_end++;
	}
	size_t len = (size_t)(raw_end - raw);
	char *text = malloc(len + 1);
	if (!text)
		return fail_at(ps, ps->i, "out of memory");
	memcpy(text, raw, len);
	text[len] = '\0';
	struct cvt_command inner = { 0 };
	int icol = 1;
	int rc = cvt_command_parse(text, CVT_ORIGIN_PROMPT, &inner, &icol, ps->err);
	if (rc == 0 && (inner.kind == CVT_CMD_BIND || inner.timed)) {
		cvt_error_set(ps->err, "'%s' cannot be bound to a key", inner.timed ? "at" : "bind");
		rc = -1;
		icol = 1;
	}
	cvt_command_clear(&inner);
	if (rc) {
		free(text);
		if (ps->col)
			*ps->col = ps->lx->t[tc].col + icol - 1;
		return -1;
	}
	char keyname[16];
	cvt_key_name(c->key, keyname, sizeof keyname);
	const char *s[2] = { keyname, text };
	rc = add_strings(c, 2, s);
	free(text);
	if (rc)
		return fail_at(ps, ps->i, "out of memory");
	return 0;
}

int cvt_command_parse(const char *line, enum cvt_origin origin, struct cvt_command *out,
		      int *col, struct cvt_error *err)
{
	struct lexed lx;
	int dummy_col;
	if (!col)
		col = &dummy_col;
	*col = 1;
	if (cvt_cmd_lex(line, &lx, col, err)) {
		free(lx.buf);
		return -1;
	}
	if (lx.n == 0) {
		free(lx.buf);
		return 1;
	}
	struct cvt_command c = { 0 };
	struct parse ps = { &lx, origin, 0, NULL, &c, col, err };
	int rc = -1;
	c.line = 1;
	c.col = lx.t[0].col;
	if (!strcmp(lx.t[0].text, "at")) {
		if (lx.n == 1) {
			fail_at(&ps, 0, "missing time and command after 'at' (usage: at T COMMAND)");
			goto out;
		}
		const char *t = lx.t[1].text;
		if (cvt_parse_number(t, &c.at)) {
			number_error(err, "time", t);
			fail_col(&ps, 1);
			goto out;
		}
		if (c.at < 0) {
			fail_at(&ps, 1, "invalid time '%s': must not be negative", t);
			goto out;
		}
		if (lx.n < 3) {
			fail_at(&ps, 0, "missing command after 'at %s' (usage: at T COMMAND)", t);
			goto out;
		}
		if (!strcmp(lx.t[2].text, "at")) {
			fail_at(&ps, 2, "'at' cannot follow 'at'");
			goto out;
		}
		c.timed = 1;
		c.time_col = lx.t[1].col;
		ps.i = 2;
	}
	const char *name = lx.t[ps.i].text;
	ps.info = cvt_command_find(name);
	if (!ps.info) {
		const char *s = cvt_suggest(name, cvt_command_names());
		if (cvt_param_find(name))
			fail_at(&ps, ps.i, "unknown command '%s' (did you mean 'set %s'?)", name, name);
		else if (s)
			fail_at(&ps, ps.i, "unknown command '%s' (did you mean '%s'?)", name, s);
		else
			fail_at(&ps, ps.i, "unknown command '%s'", name);
		goto out;
	}
	c.kind = ps.info->kind;
	if (origin == CVT_ORIGIN_FILE && !(ps.info->scope & CVT_SCOPE_FILE)) {
		fail_at(&ps, ps.i, "'%s' works only in the workbench", name);
		goto out;
	}
	if (origin == CVT_ORIGIN_PROMPT && !(ps.info->scope & CVT_SCOPE_PROMPT)) {
		fail_at(&ps, ps.i, "'%s' works only in scenario files", name);
		goto out;
	}
	if (c.timed && !(ps.info->scope & CVT_SCOPE_TIMED)) {
		if (c.kind == CVT_CMD_END)
			fail_at(&ps, ps.i, "'end' cannot follow 'at': the run length is fixed when the run starts");
		else
			fail_at(&ps, ps.i, "'%s' cannot follow 'at'", name);
		goto out;
	}
	switch (ps.info->args) {
	case CVT_ARGS_NONE:
		rc = want_args(&ps, 0, 0);
		if (c.kind == CVT_CMD_RESUME)
			c.sw = CVT_SWITCH_OFF;
		break;
	case CVT_ARGS_SET: rc = parse_set(&ps); break;
	case CVT_ARGS_NUMBER: rc = parse_number_arg(&ps); break;
	case CVT_ARGS_WORD: rc = parse_word(&ps, 0); break;
	case CVT_ARGS_OPT_WORD: rc = parse_word(&ps, 1); break;
	case CVT_ARGS_LAYOUT: rc = parse_layout(&ps); break;
	case CVT_ARGS_SPEED: rc = parse_speed(&ps); break;
	case CVT_ARGS_PATH: rc = parse_path(&ps); break;
	case CVT_ARGS_LOGFILE: rc = parse_logfile(&ps); break;
	case CVT_ARGS_CHANNELS: rc = parse_channels(&ps); break;
	case CVT_ARGS_TOPIC: rc = parse_topic(&ps); break;
	case CVT_ARGS_BIND: rc = parse_bind(&ps); break;
	case CVT_ARGS_PARAMS: rc = parse_params(&ps); break;
	case CVT_ARGS_POINTS: rc = parse_points(&ps); break;
	}
out:
	free(lx.buf);
	if (rc) {
		cvt_command_clear(&c);
		return -1;
	}
	*out = c;
	return 0;
}

void cvt_command_clear(struct cvt_command *c)
{
	free(c->strings);
	memset(c, 0, sizeof *c);
}

int cvt_command_copy(struct cvt_command *dst, const struct cvt_command *src)
{
	struct cvt_command c = *src;
	c.strings = NULL;
	c.argc = 0;
	if (add_strings(&c, src->argc, src->argv))
		return -1;
	*dst = c;
	return 0;
}
