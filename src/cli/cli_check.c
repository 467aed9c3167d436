/*
 * cvtbench check SCENARIO...: parses and validates scenario files without
 * running them. Prints every error of every file, gcc style
 * ("FILE:LINE:COL: error: MESSAGE"); exit 0 when all are valid, else 2.
 * On a terminal a clean check says so ("ok: 3 files, 41 commands"); piped,
 * it stays quiet.
 */
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "cvtbench/cli/cli.h"
#include "cvtbench/cli/options.h"
#include "cvtbench/process/case.h"

static struct cvt_sets sets;

static const struct cvt_opt opts[] = {
	{ "set", 0, CVT_OPT_SET, "NAME=VALUE", "check with this parameter too (as run --set); repeatable", &sets, NULL },
	CVT_OPT_END,
};

static const struct cvt_command_spec spec = {
	.name = "check",
	.synopsis = "[--set NAME=VALUE]... SCENARIO...",
	.about = "Parses and validates scenario files ('-' is standard input) without running\n"
		 "them; prints every error as FILE:LINE:COL: error: MESSAGE.",
	.notes = "Exit status 0 when every file is valid, 2 otherwise.\n"
		 "The language is described in cvtbench-scenario(5).",
	.operand = "scenario",
	.max_operands = -1,
};

int cvt_cli_check(int argc, char **argv)
{
	sets.n = 0;
	struct cvt_operands files;
	int status = cvt_options_parse(&spec, opts, argc, argv, &files);
	if (status != CVT_OPTIONS_GO)
		return status;
	status = CVT_EXIT_OK;
	if (files.n == 0)
		return cvt_cli_failf(CVT_EXIT_USAGE, "check: no scenario given (usage: cvtbench check SCENARIO...)");
	int nstdin = 0;
	for (int k = 0; k < files.n; k++)
		if (!strcmp(files.v[k], "-") && nstdin++)
			return cvt_cli_failf(CVT_EXIT_USAGE, "check: standard input ('-') given twice");
	size_t commands = 0;
	for (int k = 0; k < files.n; k++) {
		struct cvt_case c;
		if (cvt_cli_prepare(&c, files.v[k], NULL, &sets, 0))
			status = CVT_EXIT_USAGE;
		commands += c.sc.n;
		cvt_case_free(&c);
	}
	if (status == CVT_EXIT_OK && isatty(STDOUT_FILENO)) {
		printf("ok: %d file%s, %zu command%s\n", files.n, files.n == 1 ? "" : "s", commands,
		       commands == 1 ? "" : "s");
		status = cvt_cli_flush_stdout();
	}
	return status;
}
