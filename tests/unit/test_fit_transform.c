/*
 * The fit's pure parts (fit.h, doc/MODEL.md "Fitting"): the logistic bounds
 * transform keeps every u strictly inside the bounds, inverts itself and
 * has the derivative a finite difference gives; the covariance mapping
 * through that derivative gives the sigma of the physical parameter the
 * linearised transform predicts, and correlations that do not change.
 */
#include "cmocka_all.h"

#include <math.h>

#include "cvtbench/analysis/fit.h"

static void test_transform(void **state)
{
	(void)state;
	const double lo = 7, hi = 13;
	for (double u = -30; u <= 30; u += 0.37) {
		double x = cvt_fit_to_x(u, lo, hi);
		assert_true(x >= lo && x <= hi);
		if (fabs(u) < 9) { /* inside the 1e-4 of the width at each end */
			assert_true(x > lo && x < hi);
			assert_close(cvt_fit_to_u(x, lo, hi), u, 1e-8);
		}
		double h = 1e-6, fd = (cvt_fit_to_x(u + h, lo, hi) - cvt_fit_to_x(u - h, lo, hi)) / (2 * h);
		assert_close(cvt_fit_dxdu(u, lo, hi), fd, 1e-7);
	}
	/* the middle is u = 0, the steepest place: (hi - lo) / 4 */
	assert_close(cvt_fit_to_x(0, lo, hi), 10, 1e-15);
	assert_close(cvt_fit_dxdu(0, lo, hi), 1.5, 1e-15);
	/* a start on a bound is taken just inside, where the slope is not 0 */
	double u = cvt_fit_to_u(hi, lo, hi);
	assert_true(isfinite(u) && cvt_fit_dxdu(u, lo, hi) > 1e-5 * (hi - lo));
	assert_true(cvt_fit_to_x(u, lo, hi) < hi);
	/* no overflow far out */
	assert_close(cvt_fit_to_x(-800, lo, hi), lo, 0);
	assert_close(cvt_fit_to_x(800, lo, hi), hi, 0);
}

static void test_covariance(void **state)
{
	(void)state;
	/* cov_u of two variables: sigma_u 0.1 and 0.2, correlation -0.5 */
	const double cov_u[4] = { 0.01, -0.01, -0.01, 0.04 };
	const double dxdu[2] = { 3, 0.5 };
	double cov_x[4], sigma[2], corr[4];
	cvt_fit_covariance(cov_u, dxdu, 2, 4.0, cov_x, sigma, corr);
	/* s2 = 4 doubles each sigma; dx/du scales it */
	assert_close(sigma[0], 2 * 0.1 * 3, 1e-14);
	assert_close(sigma[1], 2 * 0.2 * 0.5, 1e-14);
	assert_close(cov_x[1], 4 * 3 * -0.01 * 0.5, 1e-14);
	assert_close(cov_x[1], cov_x[2], 0);
	/* the transform is monotonic: correlations stay what they were */
	assert_close(corr[1], -0.5, 1e-14);
	assert_close(corr[0], 1, 1e-14);
	/* against the transform itself: a small sigma_u maps to dx/du sigma_u */
	double lo = 0, hi = 1000, u = cvt_fit_to_u(11.3, lo, hi), d = cvt_fit_dxdu(u, lo, hi);
	const double cu[1] = { 1e-6 };
	cvt_fit_covariance(cu, &d, 1, 1, cov_x, sigma, NULL);
	double spread = (cvt_fit_to_x(u + 1e-3, lo, hi) - cvt_fit_to_x(u - 1e-3, lo, hi)) / 2;
	assert_close(sigma[0], spread, 1e-6 * spread);
	/* a variance of 0: no correlation to give */
	const double z[4] = { 0, 0, 0, 1 };
	cvt_fit_covariance(z, dxdu, 2, 1, cov_x, sigma, corr);
	assert_true(isnan(corr[1]));
	assert_close(sigma[0], 0, 0);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_transform),
		cmocka_unit_test(test_covariance),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
