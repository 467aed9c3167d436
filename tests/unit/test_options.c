/*
 * The option layer (options.h): values by '=' or the next word, unique
 * prefixes, short options, '--' and '-' as operands, repeated --set, and
 * the one wording of every bad option. Messages go to stderr; the tests
 * check the statuses and the destinations.
 */
#include "cmocka_all.h"

#include <stdio.h>
#include <string.h>

#include "cvtbench/cli/cli.h"
#include "cvtbench/cli/options.h"

static struct cvt_sets sets;
static const char *csv, *maybe;
static double every;
static int flag, maybe_calls;

static int on_maybe(void *ctx, const char *value, struct cvt_error *err)
{
	(void)ctx;
	maybe_calls++;
	maybe = value;
	if (value && strcmp(value, "all"))
		return cvt_error_set(err, "bad");
	return 0;
}

static const struct cvt_opt opts[] = {
	{ "set", 0, CVT_OPT_SET, "NAME=VALUE", "a parameter", &sets, NULL },
	{ "csv", 'c', CVT_OPT_STRING, "FILE", "a file", &csv, NULL },
	{ "every", 0, CVT_OPT_EVERY, "DT", "an interval", &every, NULL },
	{ "summary", 0, CVT_OPT_MAYBE, "all", "a flag with an optional value", NULL, on_maybe },
	{ "sum-up", 0, CVT_OPT_FLAG, NULL, "shares a prefix", &flag, NULL },
	CVT_OPT_END,
};

static const struct cvt_command_spec spec = {
	.name = "t", .synopsis = "[X]", .operand = "scenario", .max_operands = 2,
};

static int parse(struct cvt_operands *ops, int argc, char **argv)
{
	memset(&sets, 0, sizeof sets);
	csv = maybe = NULL;
	every = 0;
	flag = maybe_calls = 0;
	return cvt_options_parse(&spec, opts, argc, argv, ops);
}

#define ARGV(...) ((char *[]){ "t", __VA_ARGS__, NULL })
#define ARGC(...) ((int)(sizeof((char *[]){ "t", __VA_ARGS__ }) / sizeof(char *)))
#define PARSE(ops, ...) parse(ops, ARGC(__VA_ARGS__), ARGV(__VA_ARGS__))

static void test_values(void **state)
{
	(void)state;
	struct cvt_operands ops;
	assert_int_equal(PARSE(&ops, "a.scn", "--csv", "x.csv", "--every=0.5", "--set", "ct=1", "--set=kt=2", "-"),
			 CVT_OPTIONS_GO);
	assert_string_equal(csv, "x.csv");
	assert_close(every, 0.5, 0);
	assert_int_equal(sets.n, 2);
	assert_string_equal(sets.v[1], "kt=2");
	assert_int_equal(ops.n, 2);
	assert_string_equal(ops.v[0], "a.scn");
	assert_string_equal(ops.v[1], "-");
	/* short options, glued or not; a value that looks like an option */
	assert_int_equal(PARSE(&ops, "-cy.csv"), CVT_OPTIONS_GO);
	assert_string_equal(csv, "y.csv");
	assert_int_equal(PARSE(&ops, "-c", "--every"), CVT_OPTIONS_GO);
	assert_string_equal(csv, "--every");
	/* '--' ends the options */
	assert_int_equal(PARSE(&ops, "--", "--csv"), CVT_OPTIONS_GO);
	assert_null(csv);
	assert_int_equal(ops.n, 1);
	assert_string_equal(ops.v[0], "--csv");
}

static void test_prefixes_and_maybe(void **state)
{
	(void)state;
	struct cvt_operands ops;
	assert_int_equal(PARSE(&ops, "--cs", "z"), CVT_OPTIONS_GO);
	assert_string_equal(csv, "z");
	/* exact wins over a longer name */
	assert_int_equal(PARSE(&ops, "--summary"), CVT_OPTIONS_GO);
	assert_int_equal(maybe_calls, 1);
	assert_null(maybe);
	assert_int_equal(flag, 0);
	/* "--sum" could be --summary or --sum-up */
	assert_int_equal(PARSE(&ops, "--sum"), CVT_EXIT_USAGE);
	assert_int_equal(PARSE(&ops, "--sum-"), CVT_OPTIONS_GO);
	assert_int_equal(flag, 1);
	/* an optional value only with '=': the next word is an operand */
	assert_int_equal(PARSE(&ops, "--summary=all", "all"), CVT_OPTIONS_GO);
	assert_string_equal(maybe, "all");
	assert_int_equal(ops.n, 1);
	assert_int_equal(PARSE(&ops, "--summary=x"), CVT_EXIT_USAGE);
}

static void test_bad(void **state)
{
	(void)state;
	struct cvt_operands ops;
	assert_int_equal(PARSE(&ops, "--every"), CVT_EXIT_USAGE);       /* needs a value */
	assert_int_equal(PARSE(&ops, "--every", "0"), CVT_EXIT_USAGE);  /* out of range */
	assert_int_equal(PARSE(&ops, "--frob"), CVT_EXIT_USAGE);
	assert_int_equal(PARSE(&ops, "-x"), CVT_EXIT_USAGE);
	assert_int_equal(PARSE(&ops, "--sum-up=1"), CVT_EXIT_USAGE);    /* a flag takes no value */
	assert_int_equal(PARSE(&ops, "a", "b", "c"), CVT_EXIT_USAGE);   /* two operands at most */
	/* CVT_MAX_SETS --set options, and not one more */
	static char *many[CVT_MAX_SETS * 2 + 3];
	int n = 0;
	many[n++] = "t";
	for (int k = 0; k < CVT_MAX_SETS; k++) {
		many[n++] = "--set";
		many[n++] = "ct=1";
	}
	assert_int_equal(parse(&ops, n, many), CVT_OPTIONS_GO);
	assert_int_equal(sets.n, CVT_MAX_SETS);
	many[n++] = "--set";
	many[n++] = "ct=1";
	assert_int_equal(parse(&ops, n, many), CVT_EXIT_USAGE);
}

static void test_help(void **state)
{
	(void)state;
	char buf[2048];
	FILE *fp = fmemopen(buf, sizeof buf, "w");
	cvt_options_help(&spec, opts, fp);
	fclose(fp);
	assert_non_null(strstr(buf, "usage: cvtbench t [X]\n"));
	assert_non_null(strstr(buf, "  -c, --csv FILE"));
	assert_non_null(strstr(buf, "--summary[=all]"));
	assert_non_null(strstr(buf, "an interval\n"));
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_values),
		cmocka_unit_test(test_prefixes_and_maybe),
		cmocka_unit_test(test_bad),
		cmocka_unit_test(test_help),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
