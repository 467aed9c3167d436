/* Belt geometry: doc/MODEL.md "Ratio schedule and belt geometry" reference values and identities. */
#include "cmocka_all.h"
#include <string.h>
#include "cvtbench/core/geometry.h"

#define PI 3.14159265358979323846
#define A 0.275
#define L 0.8954

static void reference_values(void **state)
{
	(void)state;
	struct cvt_geometry g;
	assert_int_equal(cvt_geometry_solve(A, L, 0.1, &g, NULL), 0);
	assert_close(g.delta * 180 / PI, 17.64, 0.005);
	assert_close(g.rp * 1e3, 9.26, 0.005);
	assert_close(g.rs * 1e3, 92.6, 0.05);
	assert_int_equal(cvt_geometry_solve(A, L, 1.0, &g, NULL), 0);
	assert_close(g.delta, 0, 0);
	assert_close(g.rp * 1e3, 54.97, 0.005);
	assert_close(g.rs, g.rp, 0);
	/* i = 1 exactly: r = (L - 2a) / (2 pi), no 0/0 */
	assert_close(g.rs, (L - 2 * A) / (2 * PI), 1e-15);
}

static void belt_length_identity(void **state)
{
	(void)state;
	for (double i = 0.1; i <= 1.2 + 1e-9; i += 0.01) {
		struct cvt_geometry g;
		assert_int_equal(cvt_geometry_solve(A, L, i, &g, NULL), 0);
		assert_close(cvt_geometry_belt_length(A, g.rp, g.rs), L, 1e-12);
		assert_close(g.rp / g.rs, i, 1e-14);                /* [20] */
		assert_close(g.rs - g.rp, A * sin(g.delta), 1e-15); /* [19] */
		assert_close(g.wrap_p + g.wrap_s, 2 * PI, 1e-14);
	}
}

static void derivatives_match_finite_differences(void **state)
{
	(void)state;
	const double h = 1e-6;
	for (double i = 0.1; i <= 1.2 + 1e-9; i += 0.05) {
		struct cvt_geometry g, lo, hi;
		cvt_geometry_solve(A, L, i, &g, NULL);
		cvt_geometry_solve(A, L, i - h, &lo, NULL);
		cvt_geometry_solve(A, L, i + h, &hi, NULL);
		assert_close(g.drs_dratio, (hi.rs - lo.rs) / (2 * h), 1e-7);
		assert_close(g.drp_dratio, (hi.rp - lo.rp) / (2 * h), 1e-7);
		/* [36]: rp_dot = i rs_dot + rs i' */
		double rp_dot, rs_dot;
		cvt_geometry_rates(&g, 0.25, &rp_dot, &rs_dot);
		assert_close(rp_dot, i * rs_dot + g.rs * 0.25, 1e-15);
	}
}

/* The tabled solve (one Newton step from the table's guess) lands on the
 * plain solve's root to rounding, inside the table, at its ends and
 * outside it (where it falls back to the plain guess). */
static void tabled_solve_agrees_to_rounding(void **state)
{
	(void)state;
	struct cvt_geometry_table t;
	assert_int_equal(cvt_geometry_table_init(&t, A, L, 0.15, 1.15, NULL), 0);
	double worst = 0;
	for (int k = 0; k <= 4000; k++) {
		double i = 0.1 + 1.1 * k / 4000.0;
		struct cvt_geometry plain, tabled;
		assert_int_equal(cvt_geometry_solve(A, L, i, &plain, NULL), 0);
		assert_int_equal(cvt_geometry_solve_tabled(&t, i, &tabled, NULL), 0);
		double rel = fabs(tabled.rs - plain.rs) / plain.rs;
		if (rel > worst)
			worst = rel;
		assert_close(tabled.rp / tabled.rs, i, 1e-14);
		/* delta follows the last Newton step to first order */
		assert_close(tabled.delta, plain.delta, 4e-16);
		assert_close(cvt_geometry_belt_length(A, tabled.rp, tabled.rs), L, 1e-12);
	}
	assert_true(worst <= 4 * 2.2e-16);
	struct cvt_geometry g;
	assert_int_not_equal(cvt_geometry_table_init(&t, 0.5, 0.9, 0.1, 1.2, NULL), 0);
	assert_int_not_equal(cvt_geometry_table_init(&t, A, L, 1.2, 0.1, NULL), 0);
	assert_int_equal(cvt_geometry_table_init(&t, A, L, 0.15, 1.15, NULL), 0);
	assert_int_not_equal(cvt_geometry_solve_tabled(&t, -1, &g, NULL), 0);
}

static void refuses_impossible_geometry(void **state)
{
	(void)state;
	struct cvt_geometry g;
	struct cvt_error err;
	assert_int_equal(cvt_geometry_solve(A, 0.5, 0.5, &g, &err), -1); /* L < 2a */
	assert_non_null(strstr(err.msg, "twice the centre distance"));
	assert_int_equal(cvt_geometry_solve(A, L, 0, &g, &err), -1);
	assert_int_equal(cvt_geometry_solve(A, L, -1, &g, &err), -1);
	assert_int_equal(cvt_geometry_solve(A, L, NAN, &g, &err), -1);
	/* a belt too long to stay on the pulleys at a low ratio */
	assert_int_equal(cvt_geometry_solve(A, 3.0, 0.1, &g, &err), -1);
	assert_non_null(strstr(err.msg, "cannot reach"));
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(reference_values),
		cmocka_unit_test(belt_length_identity),
		cmocka_unit_test(derivatives_match_finite_differences),
		cmocka_unit_test(tabled_solve_agrees_to_rounding),
		cmocka_unit_test(refuses_impossible_geometry),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
