/*
 * cvtbench check SCENARIO...: parses and validates scenario files without
 * running them. Prints every error of every file, gcc style
 * ("FILE:LINE:COL: error: MESSAGE"); exit 0 when all are valid, else 2.
 */
#include <stdio.h>
#include <string.h>

#include "cvtbench/cli/cli.h"
#include "cvtbench/lang/scenario.h"

static void usage(FILE *out)
{
	fprintf(out,
		"usage: cvtbench check SCENARIO...\n"
		"Parses and validates scenario files ('-' is standard input) without running\n"
		"them; prints every error as FILE:LINE:COL: error: MESSAGE.\n"
		"Exit status 0 when every file is valid, 2 otherwise.\n"
		"The language is described in cvtbench-scenario(5).\n");
}

void cvt_cli_print_diags(const struct cvt_diags *d)
{
	for (size_t k = 0; k < d->n; k++) {
		char line[CVT_ERROR_MAX + 4200];
		cvt_diag_format(&d->v[k], line, sizeof line);
		fprintf(stderr, "%s%s\n", d->v[k].file ? "" : "cvtbench: ", line);
	}
	if (d->truncated)
		fprintf(stderr, "cvtbench: too many errors: only the first %d are shown\n", CVT_DIAGS_MAX);
}

int cvt_cli_check(int argc, char **argv)
{
	int first = 1, status = 0, nstdin = 0;
	if (argc > 1 && !strcmp(argv[1], "--")) {
		first = 2;
	} else {
		for (int k = 1; k < argc; k++) {
			if (!strcmp(argv[k], "--help") || !strcmp(argv[k], "-h")) {
				usage(stdout);
				return 0;
			}
			if (argv[k][0] == '-' && argv[k][1])
				return cvt_cli_failf(2, "check: unknown option '%s' (see 'cvtbench check --help')",
						     argv[k]);
		}
	}
	if (first >= argc)
		return cvt_cli_failf(2, "check: no scenario given (usage: cvtbench check SCENARIO...)");
	for (int k = first; k < argc; k++) {
		if (!strcmp(argv[k], "-") && nstdin++)
			return cvt_cli_failf(2, "check: standard input ('-') given twice");
	}
	for (int k = first; k < argc; k++) {
		struct cvt_scenario sc;
		struct cvt_diags d = { 0 };
		cvt_scenario_load_file(&sc, argv[k], &d);
		cvt_scenario_validate(&sc, NULL, NULL, 0, NULL, &d);
		if (d.n || d.truncated) {
			cvt_diags_sort(&d);
			cvt_cli_print_diags(&d);
			status = CVT_EXIT_USAGE;
		}
		cvt_scenario_free(&sc);
		cvt_diags_free(&d);
	}
	return status;
}
