/*
 * cvtbench params: the parameter table, as text or as the man page's rows;
 * with --channels the channel table, with --metrics the summary keys. The
 * man page's PARAMETERS, CHANNELS and METRICS lists are this output
 * (--man), kept equal by test_docs.
 */
#include <stdio.h>
#include <string.h>

#include "cvtbench/cli/cli.h"
#include "cvtbench/process/logscore.h"
#include "cvtbench/cli/options.h"
#include "cvtbench/analysis/summary.h"
#include "cvtbench/core/channels.h"

static void print_text(void)
{
	size_t n;
	const struct cvt_param_info *t = cvt_param_table(&n);
	printf("%-12s %-12s %-10s %-26s %s\n", "name", "default", "unit", "range", "meaning");
	for (size_t k = 0; k < n; k++) {
		char def[64], range[128];
		cvt_param_format(&t[k], t[k].def, def, sizeof def);
		cvt_param_format_range(&t[k], range, sizeof range);
		printf("%-12s %-12s %-10s %-26s %s\n", t[k].name, def, t[k].kind == CVT_PARAM_WORD ? "word" : t[k].unit,
		       range, t[k].help);
	}
}

/* Prints text as roff input lines of at most 78 bytes, broken at blanks. */
static void print_wrapped(const char *text)
{
	const char *line = text;
	while (strlen(line) > 78) {
		const char *cut = line + 78;
		while (cut > line && *cut != ' ')
			cut--;
		if (cut == line)
			break;
		printf("%.*s\n", (int)(cut - line), line);
		line = cut + 1;
	}
	printf("%s\n", line);
}

/* roff rows for the PARAMETERS section of cvtbench(1); a test keeps the man
 * page equal to this output, so the table stays the one source */
static void print_man(void)
{
	size_t n;
	const struct cvt_param_info *t = cvt_param_table(&n);
	for (size_t k = 0; k < n; k++) {
		char def[64], range[128], text[512];
		cvt_param_format(&t[k], t[k].def, def, sizeof def);
		cvt_param_format_range(&t[k], range, sizeof range);
		printf(".TP\n.BR %s \" = %s\"\n", t[k].name, def);
		if (t[k].kind == CVT_PARAM_WORD)
			snprintf(text, sizeof text, "%s; one of %s.", t[k].help, range);
		else
			snprintf(text, sizeof text, "%s; %s in %s.", t[k].help,
				 strcmp(t[k].unit, "-") ? t[k].unit : "dimensionless", range);
		print_wrapped(text);
	}
}

/* A unit as the man page writes it. */
static const char *man_unit(const char *unit)
{
	return strcmp(unit, "-") ? unit : "\\-";
}

/* The last column is a text block in a column that takes the rest of the
 * line, so that groff wraps it at any width ("table wider than line width"
 * otherwise: MANWIDTH=80 man -l, test_docs). */
#define MAN_TABLE ".TS\nl l lx.\n"
#define MAN_ROW "%s\t%s\tT{\n%s\nT}\n"

static void print_channels(int man)
{
	size_t n;
	const struct cvt_channel_info *t = cvt_channel_table(&n);
	if (man)
		printf(MAN_TABLE);
	else
		printf("%-12s %-6s %-8s %s\n", "name", "unit", "charts", "meaning");
	for (size_t k = 0; k < n; k++) {
		int scaled = strcmp(t[k].unit, t[k].display_unit) != 0;
		if (man && scaled)
			printf("%s\t%s\tT{\n%s (charts: %s)\nT}\n", t[k].name, man_unit(t[k].unit), t[k].help, t[k].display_unit);
		else if (man)
			printf(MAN_ROW, t[k].name, man_unit(t[k].unit), t[k].help);
		else
			printf("%-12s %-6s %-8s %s\n", t[k].name, t[k].unit, t[k].display_unit, t[k].help);
	}
	if (man)
		printf(".TE\n");
}

/* The analysis keys (the study's and the mechanical CVT's are the SUMMARY
 * section's). */
static void print_metrics(int man)
{
	size_t n;
	const struct cvt_summary_key *t = cvt_summary_keys(&n);
	if (man)
		printf(MAN_TABLE);
	else
		printf("%-18s %-5s %-10s %-36s %s\n", "name", "unit", "kind", "applies to", "meaning");
	for (size_t k = 0; k < n; k++) {
		const char *kind = t[k].flags & CVT_KEY_MECHANICAL ? "mechanical"
				   : !(t[k].flags & CVT_KEY_ANALYSIS) ? "study"
				   : t[k].flags & CVT_KEY_HISTORY ? "history" : "analysis";
		if (man && (t[k].flags & CVT_KEY_ANALYSIS))
			printf(MAN_ROW, t[k].name, man_unit(t[k].unit), t[k].help);
		else if (!man)
			printf("%-18s %-5s %-10s %-36s %s\n", t[k].name, t[k].unit, kind, t[k].applies, t[k].help);
	}
	/* run --log's keys: a family a row (CH: each measured channel) */
	const struct cvt_log_key_family *f = cvt_log_key_families(&n);
	for (size_t k = 0; k < n; k++) {
		if (man)
			printf(MAN_ROW, f[k].name, man_unit(f[k].unit), f[k].help);
		else
			printf("%-18s %-5s %-10s %-36s %s\n", f[k].name, f[k].unit, "log", "run --log", f[k].help);
	}
	if (man)
		printf(".TE\n");
}

int cvt_cli_params(int argc, char **argv)
{
	static int man, channels, metrics;
	man = channels = metrics = 0;
	static const struct cvt_opt opts[] = {
		{ "man", 0, CVT_OPT_FLAG, NULL, "the roff rows of the man page's section", &man, NULL },
		{ "channels", 0, CVT_OPT_FLAG, NULL, "the channels (CSV columns) instead", &channels, NULL },
		{ "metrics", 0, CVT_OPT_FLAG, NULL, "the summary keys instead (--man: the analysis metrics)", &metrics, NULL },
		CVT_OPT_END,
	};
	static const struct cvt_command_spec spec = {
		.name = "params",
		.synopsis = "[--channels|--metrics] [--man]",
		.about = "Lists every parameter: name, default, unit, allowed range, meaning.\n"
			 "Values are in the units shown; set them with --set NAME=VALUE.",
		.max_operands = 0,
	};
	struct cvt_operands args;
	int status = cvt_options_parse(&spec, opts, argc, argv, &args);
	if (status != CVT_OPTIONS_GO)
		return status;
	if (channels && metrics)
		return cvt_cli_failf(CVT_EXIT_USAGE, "params: --channels or --metrics, not both");
	if (channels)
		print_channels(man);
	else if (metrics)
		print_metrics(man);
	else if (man)
		print_man();
	else
		print_text();
	return cvt_cli_flush_stdout();
}
