/*
 * The option layer (options.h): one parser, one help printer, one wording
 * for every bad option of every subcommand.
 */
#include "cvtbench/cli/options.h"
#include "cvtbench/cli/cli.h"
#include "cvtbench/core/grow.h"

#include <stdlib.h>
#include <string.h>

int cvt_parse_every(const char *text, double *every, struct cvt_error *err)
{
	double v;
	if (cvt_parse_number(text, &v) || !(v >= 1e-6 && v <= 1e6))
		return cvt_error_set(err, "--every '%s' must be a number of seconds in [1e-06, 1e+06]", text);
	*every = v;
	return 0;
}

static const struct cvt_opt help_opt = { "help", 'h', CVT_OPT_FLAG, NULL, "this help", NULL, NULL };

/* The option named by "--NAME" (exact, else a unique prefix); NULL with
 * *ambiguous set when several start so. */
static const struct cvt_opt *find_long(const struct cvt_opt *opts, const char *name, size_t len,
				       int *ambiguous)
{
	const struct cvt_opt *prefix = NULL;
	int nprefix = 0;
	*ambiguous = 0;
	for (const struct cvt_opt *o = opts; o->name; o++) {
		if (strncmp(o->name, name, len))
			continue;
		if (strlen(o->name) == len)
			return o;
		prefix = o;
		nprefix++;
	}
	if (!strncmp(help_opt.name, name, len)) {
		if (strlen(help_opt.name) == len)
			return &help_opt;
		prefix = &help_opt;
		nprefix++;
	}
	*ambiguous = nprefix > 1;
	return nprefix == 1 ? prefix : NULL;
}

static const struct cvt_opt *find_short(const struct cvt_opt *opts, char c)
{
	for (const struct cvt_opt *o = opts; o->name; o++)
		if (o->short_name == c)
			return o;
	return c == 'h' ? &help_opt : NULL;
}

static int apply(const struct cvt_command_spec *spec, const struct cvt_opt *o, const char *value)
{
	struct cvt_error err;
	switch (o->kind) {
	case CVT_OPT_FLAG:
		if (o->call && o->call(o->dest, NULL, &err))
			return cvt_cli_fail(CVT_EXIT_USAGE, &err);
		if (!o->call)
			*(int *)o->dest = 1;
		return 0;
	case CVT_OPT_STRING:
		*(const char **)o->dest = value;
		return 0;
	case CVT_OPT_SET: {
		struct cvt_sets *s = o->dest;
		if (s->n == CVT_MAX_SETS)
			return cvt_cli_failf(CVT_EXIT_USAGE, "%s: more than %d --%s options", spec->name,
					     CVT_MAX_SETS, o->name);
		s->v[s->n++] = value;
		return 0;
	}
	case CVT_OPT_EVERY:
		if (cvt_parse_every(value, o->dest, &err))
			return cvt_cli_fail(CVT_EXIT_USAGE, &err);
		return 0;
	case CVT_OPT_CALL:
	case CVT_OPT_MAYBE:
		if (o->call(o->dest, value, &err))
			return cvt_cli_fail(CVT_EXIT_USAGE, &err);
		return 0;
	}
	return 0;
}

/* Takes the next argument as its value when none came with '='. */
static int takes_value(const struct cvt_opt *o)
{
	return o->kind != CVT_OPT_FLAG && o->kind != CVT_OPT_MAYBE;
}

static int help(const struct cvt_command_spec *spec, const struct cvt_opt *opts)
{
	cvt_options_help(spec, opts, stdout);
	return cvt_cli_flush_stdout();
}

int cvt_options_parse(const struct cvt_command_spec *spec, const struct cvt_opt *opts,
		      int argc, char **argv, struct cvt_operands *operands)
{
	static char **v;
	static size_t cap;
	if (CVT_GROW_EXACT(&v, &cap, (size_t)argc))
		return cvt_cli_failf(CVT_EXIT_RUNTIME, "out of memory");
	operands->v = v;
	operands->n = 0;
	int only_operands = 0;
	for (int k = 1; k < argc; k++) {
		char *arg = argv[k];
		if (only_operands || arg[0] != '-' || !arg[1]) {
			v[operands->n++] = arg;
			continue;
		}
		if (!strcmp(arg, "--")) {
			only_operands = 1;
			continue;
		}
		const struct cvt_opt *o;
		const char *value = NULL;
		char shown[64];
		if (arg[1] == '-') {
			const char *name = arg + 2, *eq = strchr(name, '=');
			size_t len = eq ? (size_t)(eq - name) : strlen(name);
			int ambiguous;
			o = find_long(opts, name, len, &ambiguous);
			if (!o)
				return cvt_cli_failf(CVT_EXIT_USAGE, "%s: %s option '%.*s' (see 'cvtbench %s --help')",
						     spec->name, ambiguous ? "ambiguous" : "unknown",
						     (int)(eq ? (size_t)(eq - arg) : strlen(arg)), arg, spec->name);
			snprintf(shown, sizeof shown, "--%s", o->name);
			if (eq) {
				if (o->kind == CVT_OPT_FLAG)
					return cvt_cli_failf(CVT_EXIT_USAGE, "%s: option '%s' takes no value",
							     spec->name, shown);
				value = eq + 1;
			}
		} else {
			o = find_short(opts, arg[1]);
			if (!o)
				return cvt_cli_failf(CVT_EXIT_USAGE, "%s: unknown option '%s' (see 'cvtbench %s --help')",
						     spec->name, arg, spec->name);
			snprintf(shown, sizeof shown, "-%c", arg[1]);
			if (arg[2]) {
				if (!takes_value(o))
					return cvt_cli_failf(CVT_EXIT_USAGE, "%s: unknown option '%s' (see 'cvtbench %s --help')",
							     spec->name, arg, spec->name);
				value = arg + 2;
			}
		}
		if (o == &help_opt)
			return help(spec, opts);
		if (takes_value(o) && !value) {
			if (k + 1 >= argc)
				return cvt_cli_failf(CVT_EXIT_USAGE, "%s: option '%s' needs a value", spec->name, shown);
			value = argv[++k];
		}
		int st = apply(spec, o, value);
		if (st)
			return st;
	}
	if (spec->max_operands >= 0 && operands->n > spec->max_operands) {
		const char *extra = operands->v[spec->max_operands];
		if (!spec->operand || spec->max_operands == 0)
			return cvt_cli_failf(CVT_EXIT_USAGE, "%s: unexpected argument '%s'", spec->name, extra);
		return cvt_cli_failf(CVT_EXIT_USAGE, "%s: unexpected argument '%s' (one %s at most)",
				     spec->name, extra, spec->operand);
	}
	return CVT_OPTIONS_GO;
}

/* Prints text with every "\n" followed by indent spaces; a line of its own
 * "cvtbench ..." (a second form of the command) lines up under "usage: ". */
static void put_indented(FILE *out, const char *text, int indent)
{
	for (const char *c = text; *c; c++) {
		fputc(*c, out);
		if (*c == '\n')
			fprintf(out, "%*s", strncmp(c + 1, "cvtbench ", 9) ? indent : 7, "");
	}
}

void cvt_options_help(const struct cvt_command_spec *spec, const struct cvt_opt *opts, FILE *out)
{
	fprintf(out, "usage: cvtbench %s ", spec->name);
	put_indented(out, spec->synopsis, (int)strlen(spec->name) + 17);
	fputc('\n', out);
	if (spec->about)
		fprintf(out, "%s\n", spec->about);
	int width = 0;
	char col[96];
	for (const struct cvt_opt *o = opts; o->name; o++) {
		int w = snprintf(col, sizeof col, "--%s%s%s", o->name,
				 o->value_name ? (o->kind == CVT_OPT_MAYBE ? "[=" : " ") : "",
				 o->value_name ? o->value_name : "");
		w += o->kind == CVT_OPT_MAYBE;
		if (o->short_name)
			w += 4;
		if (w > width)
			width = w;
	}
	if (width > 28)
		width = 28;
	for (const struct cvt_opt *o = opts; o->name; o++) {
		char sh[8] = "";
		if (o->short_name)
			snprintf(sh, sizeof sh, "-%c, ", o->short_name);
		snprintf(col, sizeof col, "%s--%s%s%s%s", sh, o->name,
			 o->value_name ? (o->kind == CVT_OPT_MAYBE ? "[=" : " ") : "",
			 o->value_name ? o->value_name : "",
			 o->value_name && o->kind == CVT_OPT_MAYBE ? "]" : "");
		if ((int)strlen(col) > width)
			fprintf(out, "  %s\n  %*s  ", col, width, "");
		else
			fprintf(out, "  %-*s  ", width, col);
		put_indented(out, o->help, width + 4);
		fputc('\n', out);
	}
	if (spec->notes)
		fprintf(out, "%s\n", spec->notes);
}

int cvt_parse_jobs(const char *text, int *jobs, struct cvt_error *err)
{
	double v;
	if (cvt_parse_number(text, &v) || v < 1 || v > 1024 || v != (double)(int)v)
		return cvt_error_set(err, "--jobs '%s' must be a whole number in [1, 1024]", text);
	*jobs = (int)v;
	return 0;
}
