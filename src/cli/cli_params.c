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
#include "cvtbench/core/components.h"

/* A part's name as a command line gives it: blanks or hyphens between the
 * words ("engine-corners" is "engine corners"). */
static int part_named(const char *name, const char *given)
{
	for (; *name && *given; name++, given++)
		if (*name != *given && !(*name == ' ' && *given == '-'))
			return 0;
	return !*name && !*given;
}

/* The component that brings the row, or NULL: the table's own rows. */
static const struct cvt_component *row_owner(const struct cvt_param_info *row)
{
	int ncomp;
	const struct cvt_component *const *comp = cvt_components_shipped(&ncomp);
	for (int k = 0; k < ncomp; k++)
		for (int j = 0; j < comp[k]->nparams; j++)
			if (!strcmp(comp[k]->params[j].name, row->name))
				return comp[k];
	return NULL;
}

/* --of PART: the component of that name that brings parameter rows; the
 * message lists those that do. */
static const struct cvt_component *find_part(const char *given)
{
	int ncomp;
	const struct cvt_component *const *comp = cvt_components_shipped(&ncomp);
	for (int k = 0; k < ncomp; k++)
		if (comp[k]->nparams > 0 && part_named(comp[k]->name, given))
			return comp[k];
	char list[256] = "";
	size_t used = 0;
	for (int k = 0; k < ncomp; k++)
		if (comp[k]->nparams > 0 && used < sizeof list) {
			int w = snprintf(list + used, sizeof list - used, "%s%s", used ? ", " : "", comp[k]->name);
			used += w > 0 ? (size_t)w : 0;
		}
	cvt_cli_failf(CVT_EXIT_USAGE, "params: --of '%s': no part of that name brings parameters "
		      "(the parts that do: %s; write blanks as '-')", given, list);
	return NULL;
}

static void print_text(const struct cvt_component *part)
{
	size_t n;
	const struct cvt_param_info *t = cvt_param_table(&n);
	printf("%-12s %-12s %-10s %-26s %s\n", "name", "default", "unit", "range", "meaning");
	for (size_t k = 0; k < n; k++) {
		if (part && row_owner(&t[k]) != part)
			continue;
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
	static const char *of;
	man = channels = metrics = 0;
	of = NULL;
	static const struct cvt_opt opts[] = {
		{ "man", 0, CVT_OPT_FLAG, NULL, "the roff rows of the man page's section", &man, NULL },
		{ "channels", 0, CVT_OPT_FLAG, NULL, "the channels (CSV columns) instead", &channels, NULL },
		{ "metrics", 0, CVT_OPT_FLAG, NULL, "the summary keys instead (--man: the analysis metrics)", &metrics, NULL },
		{ "of", 0, CVT_OPT_STRING, "PART", "only the rows that PART brings (clutch, forces, ...)", &of, NULL },
		CVT_OPT_END,
	};
	static const struct cvt_command_spec spec = {
		.name = "params",
		.synopsis = "[--channels|--metrics] [--man] [--of PART]",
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
	const struct cvt_component *part = NULL;
	if (of && (channels || metrics || man))
		return cvt_cli_failf(CVT_EXIT_USAGE, "params: --of lists parameter rows as text; "
				     "not with --channels, --metrics or --man");
	if (of && !(part = find_part(of)))
		return CVT_EXIT_USAGE;
	if (channels)
		print_channels(man);
	else if (metrics)
		print_metrics(man);
	else if (man)
		print_man();
	else
		print_text(part);
	return cvt_cli_flush_stdout();
}
