/*
 * Relative parameter values as scenario files take them (`set NAME +X`,
 * -X, *X, /X, =X; command.h cvt_command_resolve): the arithmetic is on the
 * value in user units (rpm, %, deg), the result is range-checked with
 * cvt_param_check's message, an overflow names the operation, words take
 * no arithmetic, and `=-X` is absolute. (The throttle's end stops:
 * test_throttle_limit.)
 */
#include "cmocka_all.h"

#include <math.h>
#include <string.h>

#include "cvtbench/lang/command.h"

/* The value `line` (read as a scenario file's) gives against the defaults
 * changed by `sets`; NAN and the message in *why when it is refused. */
static double resolved(const char *line, const char *sets, char *why)
{
	struct cvt_params p;
	cvt_params_default(&p);
	struct cvt_error err = { "" };
	if (sets && cvt_param_assign(&p, sets, &err))
		fail_msg("%s: %s", sets, err.msg);
	struct cvt_command c;
	if (cvt_command_parse(line, CVT_ORIGIN_FILE, &c, NULL, &err)) {
		strcpy(why, err.msg);
		return NAN;
	}
	double v;
	int rc = cvt_command_resolve(&c, &p, &v, &err);
	cvt_command_clear(&c);
	strcpy(why, rc ? err.msg : "");
	return rc ? NAN : v;
}

static void arithmetic_in_user_units(void **state)
{
	(void)state;
	char why[256];
	/* ct = 5 N*m*s/rad */
	assert_true(resolved("set ct +2.5", NULL, why) == 7.5);
	assert_true(resolved("set ct -5", NULL, why) == 0);
	assert_true(resolved("set ct *3", NULL, why) == 15);
	assert_true(resolved("set ct /4", NULL, why) == 1.25);
	assert_true(resolved("set ct =2", NULL, why) == 2);
	/* n0 = 2000 rpm, not 209.4 rad/s: +100 gives 2100 rpm */
	assert_true(fabs(resolved("set n0 +100", NULL, why) - 2100) <= 1e-12 * 2100);
	/* grade in %: 4 % doubled is 8 % */
	assert_true(fabs(resolved("set grade *2", "grade=4", why) - 8) <= 1e-15 * 8);
	/* alpha in degrees: 11 + 1 = 12 */
	assert_true(fabs(resolved("set alpha +1", NULL, why) - 12) <= 1e-14 * 12);
	/* an absolute negative value is written =-X (a bare -X is relative) */
	assert_true(resolved("set grade =-3", NULL, why) == -3);
	assert_true(fabs(resolved("set grade -3", "grade=5", why) - 2) <= 1e-15);
	/* the value as stored is what the next relative change starts from:
	 * Jf 0.7 * 2 = 1.4 exactly as 0.7 + 0.7 */
	assert_true(resolved("set Jf *2", NULL, why) == 0.7 + 0.7);
}

static void results_are_range_checked(void **state)
{
	(void)state;
	char why[256];
	assert_true(isnan(resolved("set ct -6", NULL, why)));
	assert_string_equal(why, "ct = -1 is out of range: allowed [0, 10000] N*m*s/rad");
	assert_true(isnan(resolved("set eta *2", NULL, why)));
	assert_string_equal(why, "eta = 1.5 is out of range: allowed [1e-06, 1]");
	assert_true(isnan(resolved("set seed +0.5", NULL, why)));
	assert_string_equal(why, "seed = 0.5 must be a whole number");
	/* a result at the range's end is in it */
	assert_true(resolved("set eta +0.25", NULL, why) == 1);
	/* overflow: the operation, the operands, no inf */
	assert_true(isnan(resolved("set ct *1e308", NULL, why)));
	assert_string_equal(why, "ct *1e+308: 5 * 1e+308 overflows (no number is that large)");
	assert_true(isnan(resolved("set ct /1e-308", NULL, why)));
	assert_non_null(strstr(why, "overflows"));
	double out;
	struct cvt_error err = { "" };
	assert_int_equal(cvt_set_op_result(CVT_OP_MUL, 1e300, 1e10, "x", &out, &err), -1);
	assert_int_equal(cvt_set_op_result(CVT_OP_ABS, 1e300, 5, "x", &out, &err), 0);
	assert_true(out == 5);
	assert_int_equal(cvt_set_op_result(CVT_OP_SUB, 1, 3, "x", &out, &err), 0);
	assert_true(out == -2);
}

static void words_take_no_arithmetic(void **state)
{
	(void)state;
	char why[256];
	assert_true(resolved("set load rough", NULL, why) == CVT_LOAD_ROUGH);
	assert_true(isnan(resolved("set load +1", NULL, why)));
	assert_true(strlen(why) > 0);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(arithmetic_in_user_units),
		cmocka_unit_test(results_are_range_checked),
		cmocka_unit_test(words_take_no_arithmetic),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
