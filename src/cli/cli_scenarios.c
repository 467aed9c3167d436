/*
 * cvtbench scenarios: the scenarios found on the search path (searchpath.h),
 * name, folder and first comment line; --names only the names (for shell
 * completion), --path the folders searched, in order.
 */
#include <getopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cvtbench/cli/cli.h"
#include "cvtbench/lang/searchpath.h"

static void usage(FILE *out)
{
	fprintf(out,
		"usage: cvtbench scenarios [--names | --path]\n"
		"Lists the scenarios on the search path: name, folder, first comment line.\n"
		"A name not found as a file is looked up in $CVTBENCH_PATH, then the\n"
		"checkout's scenarios/ when the working folder is in a cvtbench checkout,\n"
		"$XDG_DATA_HOME/cvtbench/scenarios, each $XDG_DATA_DIRS/cvtbench/scenarios,\n"
		"then the install prefix's folder; the first folder holding it wins\n"
		"(the others' copies are listed as hidden). A folder that cannot be\n"
		"searched (a loop, a file in its place) is skipped with a note.\n"
		"  --names   each name once, sorted, nothing else\n"
		"  --path    the folders searched, in order, with where each comes from\n");
}

/* The first comment line's text, "" when the file opens otherwise. */
static void first_comment(const char *path, char *buf, size_t size)
{
	buf[0] = '\0';
	FILE *fp = fopen(path, "r");
	if (!fp)
		return;
	char line[512];
	while (fgets(line, sizeof line, fp)) {
		char *s = line;
		if (!strncmp(s, "\xEF\xBB\xBF", 3))
			s += 3;
		s += strspn(s, " \t");
		if (*s == '\n' || *s == '\r' || !*s)
			continue;
		if (*s == '#') {
			s++;
			s += strspn(s, " \t");
			s[strcspn(s, "\r\n")] = '\0';
			snprintf(buf, size, "%s", s);
		}
		break;
	}
	fclose(fp);
}

static int name_cmp(const void *a, const void *b)
{
	return strcmp(*(const char *const *)a, *(const char *const *)b);
}

static int print_names(const struct cvt_search_entry *e, size_t n)
{
	const char **names = n ? malloc(n * sizeof *names) : NULL;
	size_t m = 0;
	if (n && !names)
		return -1;
	for (size_t k = 0; k < n; k++)
		if (!e[k].hidden)
			names[m++] = e[k].name;
	if (m)
		qsort(names, m, sizeof *names, name_cmp);
	for (size_t k = 0; k < m; k++)
		printf("%s\n", names[k]);
	free(names);
	return 0;
}

static void print_table(const struct cvt_search_path *sp, const struct cvt_search_entry *e, size_t n)
{
	int wname = 4, wdir = 6;
	for (size_t k = 0; k < n; k++) {
		int a = (int)strlen(e[k].name), b = (int)strlen(sp->dirs[e[k].dir].path);
		wname = a > wname ? a : wname;
		wdir = b > wdir ? b : wdir;
	}
	printf("%-*s  %-*s  %s\n", wname, "name", wdir, "folder", "description");
	for (size_t k = 0; k < n; k++) {
		const char *dir = sp->dirs[e[k].dir].path;
		char path[8192], text[512];
		snprintf(path, sizeof path, "%s/%s", dir, e[k].name);
		first_comment(path, text, sizeof text);
		printf("%-*s  %-*s  %s%s\n", wname, e[k].name, wdir, dir, e[k].hidden ? "(hidden) " : "", text);
	}
}

int cvt_cli_scenarios(int argc, char **argv)
{
	static const struct option opts[] = {
		{ "names", no_argument, NULL, 'n' },
		{ "path", no_argument, NULL, 'p' },
		{ "help", no_argument, NULL, 'h' },
		{ NULL, 0, NULL, 0 },
	};
	int mode = 0, c;
	opterr = 0;
	optind = 1;
	while ((c = getopt_long(argc, argv, "h", opts, NULL)) != -1) {
		switch (c) {
		case 'n':
		case 'p':
			mode = c;
			break;
		case 'h':
			usage(stdout);
			return cvt_cli_flush_stdout();
		default:
			return cvt_cli_failf(2, "scenarios: unknown option '%s' (see 'cvtbench scenarios --help')",
					     argv[optind - 1]);
		}
	}
	if (optind < argc)
		return cvt_cli_failf(2, "scenarios: unexpected argument '%s'", argv[optind]);
	struct cvt_search_path sp;
	struct cvt_search_entry *e = NULL;
	size_t n = 0;
	if (cvt_search_path_init(&sp) || (mode != 'p' && cvt_search_path_list(&sp, &e, &n)) ||
	    (mode == 'n' && print_names(e, n))) {
		cvt_search_entries_free(e, n);
		cvt_search_path_free(&sp);
		return cvt_cli_failf(1, "scenarios: out of memory");
	}
	if (mode == 'p')
		for (size_t k = 0; k < sp.n; k++)
			printf("%s\t%s\n", sp.dirs[k].path, sp.dirs[k].origin);
	else if (mode != 'n')
		print_table(&sp, e, n);
	if (!mode && !n)
		fprintf(stderr, "cvtbench: no scenarios on the search path (see 'cvtbench scenarios --path')\n");
	cvt_search_entries_free(e, n);
	cvt_search_path_free(&sp);
	return cvt_cli_flush_stdout();
}
