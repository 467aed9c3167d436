/*
 * The parameter table's functions (params.h) directly: parsing a value,
 * the range check at both ends of every row (the nearest doubles outside
 * are refused), storing in SI and reading back in user units, the
 * suggestion for a typo, NAME=VALUE, the FROM:TO:STEP grid and the checks
 * between parameters, each with the exact message a user sees. Reference
 * values: doc/MODEL.md "Parameters" (the defaults, units and ranges of
 * `cvtbench params`).
 */
#include "cmocka_all.h"

#include <float.h>
#include <math.h>
#include <string.h>

#include "cvtbench/core/params.h"

#define PI 3.14159265358979323846

static const struct cvt_param_info *row(const char *name)
{
	const struct cvt_param_info *pi = cvt_param_find(name);
	if (!pi)
		fail_msg("no parameter %s", name);
	return pi;
}

/* The message of a call that must fail. */
#define ASSERT_FAILS(call, message)                                  \
	do {                                                         \
		struct cvt_error err_ = { "" };                      \
		struct cvt_error *err = &err_;                       \
		assert_int_equal((call), -1);                        \
		assert_string_equal(err_.msg, (message));            \
		(void)err;                                           \
	} while (0)

static void parse_numbers_and_words(void **state)
{
	(void)state;
	struct cvt_error e = { "" };
	double v = -1;
	assert_int_equal(cvt_param_parse(row("ct"), "0.25", &v, &e), 0);
	assert_true(v == 0.25);
	assert_int_equal(cvt_param_parse(row("ct"), "2e3", &v, &e), 0);
	assert_true(v == 2000);
	assert_int_equal(cvt_param_parse(row("grade"), "-50", &v, &e), 0);
	assert_true(v == -50);
	/* no range check here: the value comes back as written */
	assert_int_equal(cvt_param_parse(row("eta"), "7", &v, &e), 0);
	assert_true(v == 7);
	/* words give their index, case-sensitively */
	assert_int_equal(cvt_param_parse(row("eta_mode"), "paper", &v, &e), 0);
	assert_true(v == CVT_ETA_PAPER);
	assert_int_equal(cvt_param_parse(row("engine"), "curve", &v, &e), 0);
	assert_true(v == CVT_ENGINE_CURVE);
	assert_int_equal(cvt_param_parse(row("load"), "irregular", &v, &e), 0);
	assert_true(v == CVT_LOAD_IRREGULAR);
	ASSERT_FAILS(cvt_param_parse(row("eta_mode"), "Paper", &v, err),
		     "unknown eta_mode 'Paper' (expected dissipative or paper)");
	ASSERT_FAILS(cvt_param_parse(row("load"), "bumpy", &v, err),
		     "unknown load 'bumpy' (expected smooth, rough or irregular)");
	/* C decimal syntax only: no junk, no blanks, no hex, nan or inf */
	ASSERT_FAILS(cvt_param_parse(row("ct"), "abc", &v, err), "invalid value 'abc' for ct: not a number");
	ASSERT_FAILS(cvt_param_parse(row("ct"), "5x", &v, err), "invalid value '5x' for ct: not a number");
	ASSERT_FAILS(cvt_param_parse(row("ct"), "", &v, err), "invalid value '' for ct: not a number");
	ASSERT_FAILS(cvt_param_parse(row("ct"), " 5", &v, err), "invalid value ' 5' for ct: not a number");
	ASSERT_FAILS(cvt_param_parse(row("ct"), "0x10", &v, err), "invalid value '0x10' for ct: not a number");
	ASSERT_FAILS(cvt_param_parse(row("ct"), "nan", &v, err), "invalid value 'nan' for ct: not a finite number");
	ASSERT_FAILS(cvt_param_parse(row("ct"), "inf", &v, err), "invalid value 'inf' for ct: not a finite number");
	ASSERT_FAILS(cvt_param_parse(row("ct"), "1e999", &v, err),
		     "invalid value '1e999' for ct: not a finite number");
	assert_true(v == CVT_LOAD_IRREGULAR); /* untouched by the failures */
}

/* Every row: its default and both ends pass, the nearest doubles outside
 * fail with the row's range in the message; a word row takes exactly the
 * indices of its words. */
static void every_row_checks_both_ends(void **state)
{
	(void)state;
	size_t n;
	const struct cvt_param_info *t = cvt_param_table(&n);
	assert_true(n >= 60);
	struct cvt_error e = { "" };
	for (size_t k = 0; k < n; k++) {
		const struct cvt_param_info *pi = &t[k];
		assert_ptr_equal(cvt_param_find(pi->name), pi);
		if (cvt_param_check(pi, pi->def, &e))
			fail_msg("%s: default %g refused: %s", pi->name, pi->def, e.msg);
		if (pi->kind == CVT_PARAM_WORD) {
			size_t nw = 0;
			while (pi->words[nw])
				nw++;
			assert_true(pi->max == (double)nw - 1);
			for (size_t w = 0; w < nw; w++)
				assert_int_equal(cvt_param_check(pi, (double)w, &e), 0);
			assert_int_equal(cvt_param_check(pi, (double)nw, &e), -1);
			assert_non_null(strstr(e.msg, "index"));
			assert_int_equal(cvt_param_check(pi, -1, &e), -1);
			assert_int_equal(cvt_param_check(pi, 0.5, &e), -1);
			continue;
		}
		assert_int_equal(cvt_param_check(pi, pi->max, &e), 0);
		if (cvt_param_check(pi, nextafter(pi->max, INFINITY), &e) == 0)
			fail_msg("%s: a value just above %g passes", pi->name, pi->max);
		assert_non_null(strstr(e.msg, " is out of range: allowed "));
		assert_int_equal(strncmp(e.msg, pi->name, strlen(pi->name)), 0);
		double lo = pi->min;
		if (pi->flags & CVT_PARAM_OPEN_MIN) {
			if (cvt_param_check(pi, lo, &e) == 0)
				fail_msg("%s: the open minimum %g passes", pi->name, lo);
			assert_int_equal(cvt_param_check(pi, nextafter(lo, INFINITY), &e),
					 (pi->flags & CVT_PARAM_INTEGER) ? -1 : 0);
		} else {
			assert_int_equal(cvt_param_check(pi, lo, &e), 0);
			if (cvt_param_check(pi, nextafter(lo, -INFINITY), &e) == 0)
				fail_msg("%s: a value just below %g passes", pi->name, lo);
		}
		assert_int_equal(cvt_param_check(pi, NAN, &e), -1);
		assert_int_equal(cvt_param_check(pi, INFINITY, &e), -1);
	}
}

static void check_messages(void **state)
{
	(void)state;
	/* the shortest number that reads back as the value (doc/MODEL.md
	 * "Parameters": the message names parameter, value and range) */
	ASSERT_FAILS(cvt_param_check(row("eta"), nextafter(1, 2), err),
		     "eta = 1.0000000000000002 is out of range: allowed [1e-06, 1]");
	ASSERT_FAILS(cvt_param_check(row("Jf"), 1e12, err),
		     "Jf = 1000000000000 is out of range: allowed [0.0001, 1e+09] kg*m^2");
	ASSERT_FAILS(cvt_param_check(row("ct"), -5, err),
		     "ct = -5 is out of range: allowed [0, 10000] N*m*s/rad");
	ASSERT_FAILS(cvt_param_check(row("m_roller"), 0, err),
		     "m_roller = 0 is out of range: allowed (0, 1000] g");
	ASSERT_FAILS(cvt_param_check(row("seed"), 1.5, err), "seed = 1.5 must be a whole number");
	ASSERT_FAILS(cvt_param_check(row("n_rollers"), 6.5, err), "n_rollers = 6.5 must be a whole number");
	ASSERT_FAILS(cvt_param_check(row("eta_mode"), 2, err),
		     "invalid eta_mode index 2 (expected one of dissipative, paper)");
	ASSERT_FAILS(cvt_param_check(row("ct"), NAN, err), "invalid value 'nan' for ct: not a finite number");
}

/* set stores SI (the unit's factor exactly), get gives user units back;
 * a refused value leaves the parameters as they were. */
static void set_stores_si(void **state)
{
	(void)state;
	struct cvt_params p, before;
	cvt_params_default(&p);
	struct cvt_error e = { "" };
	assert_int_equal(cvt_param_set(&p, row("n0"), 3000, &e), 0);
	assert_true(p.w0 == 3000 * (2 * PI / 60));
	assert_true(fabs(cvt_param_get(&p, row("n0")) - 3000) <= 3000 * DBL_EPSILON);
	assert_int_equal(cvt_param_set(&p, row("grade"), 5, &e), 0);
	assert_true(p.grade == 5 * 0.01);
	assert_int_equal(cvt_param_set(&p, row("alpha"), 11, &e), 0);
	assert_true(p.alpha == 11 * (PI / 180));
	assert_int_equal(cvt_param_set(&p, row("m_roller"), 13, &e), 0);
	double m_roller; /* the forces component's own: in struct cvt_params.own */
	memcpy(&m_roller, (const char *)&p + row("m_roller")->offset, sizeof m_roller);
	assert_true(m_roller == 13 * 1e-3);
	assert_int_equal(cvt_param_set(&p, row("bf_law"), CVT_BF_QUADRATIC, &e), 0);
	assert_int_equal(p.bf_law, CVT_BF_QUADRATIC);
	assert_string_equal(cvt_param_word(&p, row("bf_law")), "quadratic");
	assert_null(cvt_param_word(&p, row("ct")));
	memcpy(&before, &p, sizeof p);
	assert_int_equal(cvt_param_set(&p, row("kt"), 0.5, &e), -1);
	assert_int_equal(cvt_param_set(&p, row("load"), 3, &e), -1);
	assert_memory_equal(&p, &before, sizeof p);
}

/* The defaults are the table's and the study's (doc/MODEL.md "Engine,
 * flywheel and road" and "Ratio schedule and belt geometry"): 2200 W above n_idle = 500 rpm, n0 = 2000 rpm, the ramp 0.1 -> 1
 * at 0.05625 /s, t_end = 21 s, a = 0.275 m, L = 0.8954 m, alpha = 11 deg. */
static void defaults_are_the_study(void **state)
{
	(void)state;
	struct cvt_params p;
	cvt_params_default(&p);
	assert_true(p.Pmax == 2200 && p.Tmax == 11);
	assert_true(p.w_idle == 500 * (2 * PI / 60) && p.w0 == 2000 * (2 * PI / 60));
	assert_true(p.ratio0 == 0.1 && p.ratio_min == 0.1 && p.ratio_max == 1 && p.rate == 0.05625);
	assert_true(p.t_end == 21 && p.a == 0.275 && p.L == 0.8954 && p.alpha == 11 * (PI / 180));
	assert_int_equal(p.eta_mode, CVT_ETA_DISSIPATIVE);
	assert_int_equal(p.engine, CVT_ENGINE_POWER);
	assert_int_equal(p.ratio_law, CVT_LAW_SCHEDULE);
	assert_int_equal(p.clutch, 0);
	struct cvt_error e = { "" };
	assert_int_equal(cvt_params_validate(&p, &e), 0);
	size_t n;
	const struct cvt_param_info *t = cvt_param_table(&n);
	for (size_t k = 0; k < n; k++)
		if (cvt_param_get(&p, &t[k]) != t[k].def &&
		    fabs(cvt_param_get(&p, &t[k]) - t[k].def) > 4 * DBL_EPSILON * fabs(t[k].def))
			fail_msg("%s: default %.17g reads back as %.17g", t[k].name, t[k].def,
				 cvt_param_get(&p, &t[k]));
	assert_false(cvt_params_mechanical(&p));
}

static void suggestions(void **state)
{
	(void)state;
	/* one edit, a swap, a prefix, case */
	assert_string_equal(cvt_param_suggest("rat"), "rate");
	assert_string_equal(cvt_param_suggest("ratio_mx"), "ratio_max");
	assert_string_equal(cvt_param_suggest("tc"), "ct");
	assert_string_equal(cvt_param_suggest("ETA"), "eta");
	assert_string_equal(cvt_param_suggest("m_rolle"), "m_roller");
	/* nothing plausible: no suggestion */
	assert_null(cvt_param_suggest("frobnicate"));
	assert_null(cvt_param_suggest("zz"));
	static const char *const words[] = { "accelerate", "decelerate", "hold", NULL };
	assert_string_equal(cvt_suggest("acelerate", words), "accelerate");
	assert_null(cvt_suggest("brake", words));
}

static void assignments(void **state)
{
	(void)state;
	struct cvt_params p;
	cvt_params_default(&p);
	struct cvt_error e = { "" };
	assert_int_equal(cvt_param_assign(&p, "ct=7.5", &e), 0);
	assert_true(p.ct == 7.5);
	assert_int_equal(cvt_param_assign(&p, "load=rough", &e), 0);
	assert_int_equal(p.load, CVT_LOAD_ROUGH);
	ASSERT_FAILS(cvt_param_assign(&p, "ct", err), "expected NAME=VALUE, got 'ct'");
	ASSERT_FAILS(cvt_param_assign(&p, "=5", err), "expected NAME=VALUE, got '=5'");
	ASSERT_FAILS(cvt_param_assign(&p, "rat=1", err), "unknown parameter 'rat' (did you mean 'rate'?)");
	ASSERT_FAILS(cvt_param_assign(&p, "frobnicate=1", err),
		     "unknown parameter 'frobnicate' (see 'cvtbench params')");
	ASSERT_FAILS(cvt_param_assign(&p, "ct=-1", err), "ct = -1 is out of range: allowed [0, 10000] N*m*s/rad");
	ASSERT_FAILS(cvt_param_assign(&p, "ct=x", err), "invalid value 'x' for ct: not a number");
	assert_true(p.ct == 7.5);
}

static void ranges(void **state)
{
	(void)state;
	double from, to, step;
	long count;
	struct cvt_error e = { "" };
	assert_int_equal(cvt_parse_range("0.06:0.5:0.01", &from, &to, &step, &count, &e), 0);
	assert_true(from == 0.06 && to == 0.5 && step == 0.01);
	assert_int_equal(count, 45); /* the figures' damping sweep: 45 rates */
	/* the last point lands on TO exactly, not 1.0000000000000002 */
	assert_int_equal(cvt_parse_range("0.1:1:0.3", &from, &to, &step, &count, &e), 0);
	assert_int_equal(count, 4);
	assert_true(cvt_range_value(from, step, 3) == 1);
	assert_true(cvt_range_value(from, step, 1) == 0.4);
	/* TO off the grid: the points stop before it */
	assert_int_equal(cvt_parse_range("0:1:0.3", &from, &to, &step, &count, &e), 0);
	assert_int_equal(count, 4);
	assert_true(cvt_range_value(from, step, 3) == 0.9);
	assert_int_equal(cvt_parse_range("5:5:1", &from, &to, &step, &count, &e), 0);
	assert_int_equal(count, 1);
	assert_int_equal(cvt_parse_range("1:10000000:1", &from, &to, &step, &count, &e), 0);
	assert_int_equal(count, 10000000);
	ASSERT_FAILS(cvt_parse_range("0:10000000:1", &from, &to, &step, &count, err),
		     "range '0:10000000:1' has more than 10000000 points");
	ASSERT_FAILS(cvt_parse_range("0:1", &from, &to, &step, &count, err), "range '0:1' must be FROM:TO:STEP");
	ASSERT_FAILS(cvt_parse_range("0:1:x", &from, &to, &step, &count, err),
		     "range '0:1:x' must be FROM:TO:STEP with finite numbers");
	ASSERT_FAILS(cvt_parse_range("0:1:0", &from, &to, &step, &count, err),
		     "range '0:1:0': STEP must be positive");
	ASSERT_FAILS(cvt_parse_range("0:1:-0.1", &from, &to, &step, &count, err),
		     "range '0:1:-0.1': STEP must be positive");
	ASSERT_FAILS(cvt_parse_range("2:1:0.1", &from, &to, &step, &count, err),
		     "range '2:1:0.1': FROM must not exceed TO");
	char longer[300];
	memset(longer, '1', sizeof longer - 1);
	longer[sizeof longer - 1] = '\0';
	assert_int_equal(cvt_parse_range(longer, &from, &to, &step, &count, &e), -1);
	assert_non_null(strstr(e.msg, "is too long"));
}

/* The constraints between parameters (doc/MODEL.md "Parameters"). */
static void constraints_between_parameters(void **state)
{
	(void)state;
	struct cvt_params p;
	cvt_params_default(&p);
	struct cvt_error e = { "" };
	p.ratio_min = 0.8;
	p.ratio_max = 0.7;
	assert_int_equal(cvt_params_validate(&p, &e), -1);
	assert_non_null(strstr(e.msg, "ratio_min"));
	cvt_params_default(&p);
	p.ratio0 = 1.5; /* above ratio_max = 1 */
	assert_int_equal(cvt_params_validate(&p, &e), -1);
	assert_non_null(strstr(e.msg, "ratio0"));
	/* after the start ratio0 no longer matters */
	assert_int_equal(cvt_params_validate_running(&p, &e), 0);
	/* no belt geometry: a belt shorter than twice the centre distance */
	cvt_params_default(&p);
	p.L = 0.5;
	assert_int_equal(cvt_params_validate(&p, &e), -1);
	cvt_params_default(&p);
	assert_int_equal(cvt_params_check_ratio(&p, 1, &e), 0);
	assert_int_equal(cvt_params_check_ratio(&p, 0.1, &e), 0);
	ASSERT_FAILS(cvt_params_check_ratio(&p, 1.2, err),
		     "ratio 1.2 is out of range: allowed [ratio_min, ratio_max] = [0.1, 1]");
	/* a mechanical part makes the run mechanical */
	p.clutch = 1;
	assert_true(cvt_params_mechanical(&p));
}

static void formats(void **state)
{
	(void)state;
	char buf[128];
	cvt_param_format_range(row("eta"), buf, sizeof buf);
	assert_string_equal(buf, "[1e-06, 1]");
	cvt_param_format_range(row("m_roller"), buf, sizeof buf);
	assert_string_equal(buf, "(0, 1000]");
	cvt_param_format_range(row("engine"), buf, sizeof buf);
	assert_string_equal(buf, "power, torque, off, curve");
	cvt_param_format(row("engine"), CVT_ENGINE_OFF, buf, sizeof buf);
	assert_string_equal(buf, "off");
	cvt_param_format(row("engine"), 9, buf, sizeof buf);
	assert_string_equal(buf, "?");
	cvt_param_format(row("rate"), 0.05625, buf, sizeof buf);
	assert_string_equal(buf, "0.05625");
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(parse_numbers_and_words),
		cmocka_unit_test(every_row_checks_both_ends),
		cmocka_unit_test(check_messages),
		cmocka_unit_test(set_stores_si),
		cmocka_unit_test(defaults_are_the_study),
		cmocka_unit_test(suggestions),
		cmocka_unit_test(assignments),
		cmocka_unit_test(ranges),
		cmocka_unit_test(constraints_between_parameters),
		cmocka_unit_test(formats),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
