/*
 * The fit's pure parts (doc/MODEL.md "Fitting"): the bounds' transform,
 * which lets an unbounded least-squares solver (GSL's trust-region
 * Levenberg-Marquardt) move a parameter inside [lo, hi], and the
 * uncertainty mapped from the solver's variables back to the parameters.
 */
#ifndef CVTBENCH_FIT_H
#define CVTBENCH_FIT_H

#include <stddef.h>

/* x = lo + (hi - lo) / (1 + exp(-u)): strictly inside (lo, hi) for every
 * finite u, one-to-one. */
double cvt_fit_to_x(double u, double lo, double hi);
/* Its inverse; x within 1e-4 of the width of a bound, or beyond,
 * is taken 1e-4 of the width inside (where the transform is still steep
 * enough for a finite difference to see the parameter). */
double cvt_fit_to_u(double x, double lo, double hi);
/* dx/du at u: (x - lo)(hi - x)/(hi - lo). */
double cvt_fit_dxdu(double u, double lo, double hi);

/*
 * The parameters' covariance from the solver variables' (both p x p,
 * row-major): cov_x = D cov_u D with D = diag(dx/du), times s2 (the
 * residual variance, chi^2 / (N - p)). sigma (may be NULL) receives the
 * 1-sigma uncertainties, corr (may be NULL) the correlation matrix (NAN
 * where a variance is 0).
 */
void cvt_fit_covariance(const double *cov_u, const double *dxdu, size_t p, double s2,
			double *cov_x, double *sigma, double *corr);

#endif
