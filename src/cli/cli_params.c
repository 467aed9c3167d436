/* cvtbench params: the parameter table, as text or as the man page's rows. */
#include <stdio.h>
#include <string.h>

#include "cvtbench/cli/cli.h"
#include "cvtbench/cli/options.h"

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

int cvt_cli_params(int argc, char **argv)
{
	static int man;
	man = 0;
	static const struct cvt_opt opts[] = {
		{ "man", 0, CVT_OPT_FLAG, NULL, "the roff rows of the man page's PARAMETERS section", &man, NULL },
		CVT_OPT_END,
	};
	static const struct cvt_command_spec spec = {
		.name = "params",
		.synopsis = "[--man]",
		.about = "Lists every parameter: name, default, unit, allowed range, meaning.\n"
			 "Values are in the units shown; set them with --set NAME=VALUE.",
		.max_operands = 0,
	};
	struct cvt_operands args;
	int status = cvt_options_parse(&spec, opts, argc, argv, &args);
	if (status != CVT_OPTIONS_GO)
		return status;
	if (man)
		print_man();
	else
		print_text();
	return cvt_cli_flush_stdout();
}
