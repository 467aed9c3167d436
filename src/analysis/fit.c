/*
 * The fit's bounds transform and uncertainty mapping (fit.h), doc/MODEL.md
 * "Fitting".
 */
#include "cvtbench/analysis/fit.h"

#include <math.h>

double cvt_fit_to_x(double u, double lo, double hi)
{
	/* the two forms keep exp from overflowing either way */
	if (u >= 0)
		return lo + (hi - lo) / (1 + exp(-u));
	double e = exp(u);
	return lo + (hi - lo) * e / (1 + e);
}

double cvt_fit_to_u(double x, double lo, double hi)
{
	double w = hi - lo, f = (x - lo) / w;
	if (f < 1e-4)
		f = 1e-4;
	if (f > 1 - 1e-4)
		f = 1 - 1e-4;
	return log(f / (1 - f));
}

double cvt_fit_dxdu(double u, double lo, double hi)
{
	double x = cvt_fit_to_x(u, lo, hi);
	return (x - lo) * (hi - x) / (hi - lo);
}

void cvt_fit_covariance(const double *cov_u, const double *dxdu, size_t p, double s2,
			double *cov_x, double *sigma, double *corr)
{
	for (size_t i = 0; i < p; i++)
		for (size_t j = 0; j < p; j++)
			cov_x[i * p + j] = s2 * dxdu[i] * cov_u[i * p + j] * dxdu[j];
	for (size_t i = 0; sigma && i < p; i++)
		sigma[i] = sqrt(cov_x[i * p + i]);
	for (size_t i = 0; corr && i < p; i++)
		for (size_t j = 0; j < p; j++) {
			double d = sqrt(cov_x[i * p + i] * cov_x[j * p + j]);
			corr[i * p + j] = d > 0 ? cov_x[i * p + j] / d : NAN;
		}
}
