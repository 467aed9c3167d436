/*
 * cvtbench: the command-line front end. Dispatches to one function per
 * subcommand; each lives in src/cli/cli_NAME.c and takes (argc, argv) with
 * argv[0] the subcommand name. Without a subcommand the words go to the
 * workbench: `cvtbench`, `cvtbench --ascii`, `cvtbench FILE.scn`. Exit
 * status: CVT_EXIT_* (cli.h).
 */
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "cvtbench/cli/cli.h"
#include "cvtbench/lang/names.h"
#include "cvtbench/lang/searchpath.h"

static const struct cvt_subcommand subcommands[] = {
	{ "run", cvt_cli_run, "run a scenario or the default case headless" },
	{ "geometry", cvt_cli_geometry, "print belt geometry against ratio as CSV" },
	{ "params", cvt_cli_params, "list every parameter with default, unit and range" },
	{ "check", cvt_cli_check, "parse and validate scenario files without running them" },
	{ "sweep", cvt_cli_sweep, "run a parameter sweep, one CSV row per point" },
	{ "spectrum", cvt_cli_spectrum, "print the amplitude spectrum of a channel as CSV" },
	{ "tui", cvt_cli_tui, "open the live workbench (the default with no command)" },
	{ "plot", cvt_cli_plot, "draw channels of runs or CSV columns with gnuplot" },
	{ "scenarios", cvt_cli_scenarios, "list the scenarios on the search path" },
	{ "fit", cvt_cli_fit, "fit parameters to a measured log or to summary targets" },
	{ "compare", cvt_cli_compare, "run setups side by side: a table of their summaries" },
	/* SUBCOMMANDS: helpers add one row each above this line */
};

#define NSUB (sizeof subcommands / sizeof subcommands[0])

static void usage(FILE *out)
{
	fprintf(out, "usage: cvtbench [COMMAND] [ARGS]\n"
		     "       cvtbench [WORKBENCH OPTIONS] [SCENARIO]   (see 'cvtbench tui --help')\n"
		     "       cvtbench --help | --version\n\ncommands:\n");
	for (size_t k = 0; k < NSUB; k++)
		fprintf(out, "  %-10s %s\n", subcommands[k].name, subcommands[k].help);
	fprintf(out, "\n'cvtbench COMMAND --help' describes one command; man cvtbench for the rest.\n");
}

/* A first word that is no command but names a scenario for the workbench:
 * an option, '-', a file that exists, or a .scn name. */
static int is_workbench_word(const char *word)
{
	size_t n = strlen(word);
	return word[0] == '-' || access(word, F_OK) == 0 || (n > 4 && !strcmp(word + n - 4, ".scn"));
}

static void print_note(const char *msg)
{
	fprintf(stderr, "cvtbench: note: %s\n", msg);
}

int main(int argc, char **argv)
{
	cvt_search_set_note_hook(print_note);
	if (argc < 2)
		return cvt_cli_default(argc, argv);
	const char *name = argv[1];
	if (!strcmp(name, "--help") || !strcmp(name, "-h") || !strcmp(name, "help")) {
		usage(stdout);
		return cvt_cli_flush_stdout();
	}
	if (!strcmp(name, "--version")) {
		printf("cvtbench %s\n", CVT_VERSION);
		return cvt_cli_flush_stdout();
	}
	for (size_t k = 0; k < NSUB; k++)
		if (!strcmp(subcommands[k].name, name))
			return subcommands[k].fn(argc - 1, argv + 1);
	if (is_workbench_word(name))
		return cvt_cli_default(argc, argv);
	const char *names[NSUB + 1];
	for (size_t k = 0; k < NSUB; k++)
		names[k] = subcommands[k].name;
	names[NSUB] = NULL;
	struct cvt_error err;
	cvt_error_unknown(&err, NULL, "command", name, names, "see 'cvtbench --help'");
	return cvt_cli_fail(CVT_EXIT_USAGE, &err);
}
