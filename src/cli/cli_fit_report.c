/*
 * The report of `cvtbench fit` (cli_fit_impl.h): the parameter table, the
 * 1-sigma uncertainty and correlations at the optimum with the
 * identifiability warnings, and the fitted scenario (-o).
 */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_blas.h>

#include "cli_fit_impl.h"
#include "cvtbench/analysis/fit.h"
#include "cvtbench/core/numfmt.h"
#include "cvtbench/process/outfile.h"

/* |correlation| above which two free parameters are "not separately
 * identifiable": a variance inflation 1/(1 - rho^2) of 10 (each sigma
 * 3.2 times its value with the other known); below it the printed sigmas,
 * which carry the correlation, say what the data pins (doc/MODEL.md
 * "Fitting") */
#define IDENTIFIABLE_CORR 0.95

/* path relative to folder `from` (both absolute, canonical). */
static void relative_path(const char *from, const char *path, char *out, size_t size)
{
	size_t common = 0, k = 0;
	while (from[k] && path[k] && from[k] == path[k]) {
		k++;
		if (from[k] == '/' || (!from[k] && path[k] == '/'))
			common = k;
	}
	if (!from[k] && path[k] == '/')
		common = k;
	size_t used = 0;
	out[0] = 0;
	for (const char *s = from + common; *s; s++)
		if (*s == '/' && used + 4 < size) {
			memcpy(out + used, "../", 3);
			used += 3;
		}
	snprintf(out + used, size - used, "%s", path + common + (path[common] == '/'));
}

int cvt_cli_fit_write(const struct fit *f, const char *residual_line, struct cvt_error *err)
{
	char *scn = realpath(f->scenario, NULL);
	char *outdir_text = strdup(f->out_path), *slash = outdir_text ? strrchr(outdir_text, '/') : NULL;
	if (outdir_text && slash)
		slash[slash == outdir_text ? 1 : 0] = 0;
	char *outdir = outdir_text ? realpath(slash ? outdir_text : ".", NULL) : NULL;
	if (!scn || !outdir) {
		free(scn);
		free(outdir);
		free(outdir_text);
		return cvt_error_set(err, "-o %s: cannot resolve the folders (%s)", f->out_path, strerror(errno));
	}
	char rel[4096];
	relative_path(outdir, scn, rel, sizeof rel);
	free(scn);
	free(outdir);
	free(outdir_text);
	struct cvt_outfile out;
	if (cvt_outfile_open(&out, f->out_path, err))
		return -1;
	FILE *fp = out.fp;
	fprintf(fp, "# fitted by cvtbench fit against %s: %s\n", f->log.loaded ? f->log.path : "targets",
		residual_line);
	fprintf(fp, strchr(rel, ' ') ? "include \"%s\"\n" : "include %s\n", rel);
	for (size_t k = 0; k < f->sets.n; k++) {
		const char *eq = strchr(f->sets.v[k], '=');
		fprintf(fp, "set %.*s %s  # --set\n", (int)(eq - f->sets.v[k]), f->sets.v[k], eq + 1);
	}
	for (size_t j = 0; j < f->p; j++) {
		const struct free_param *fp_ = &f->fr[j];
		fprintf(fp, "set %s %s  # %s, 1 sigma %s\n", fp_->pi->name, cvt_num(fp_->fit).s, fp_->pi->unit,
			isfinite(fp_->sigma) ? cvt_num(fp_->sigma).s : isnan(fp_->sigma) ? "- (at a bound)"
								      : "not identifiable");
	}
	return cvt_outfile_commit(&out, err);
}

const char *cvt_cli_fit_residual_name(const struct fit *f)
{
	if (f->ntargets)
		return "target rms (in tolerances)";
	return f->objective == CVT_LOG_OBJ_SHIFT ? "log_shift_rms_rpm" : "rms (in measured spreads)";
}

/* -1, 1: the fitted value is at its lower, upper bound (within 1e-4 of the
 * width: the logistic's u beyond about 9); 0: inside. */
int cvt_cli_fit_at_bound(const struct free_param *fp)
{
	double width = fp->hi - fp->lo;
	return fp->fit - fp->lo < 1e-4 * width ? -1 : fp->hi - fp->fit < 1e-4 * width ? 1 : 0;
}

static void print_table(const struct fit *f)
{
	printf("%-12s %-8s %-14s %-14s %-12s %s\n", "parameter", "unit", "start", "fitted", "1 sigma", "bounds");
	for (size_t j = 0; j < f->p; j++) {
		const struct free_param *fp = &f->fr[j];
		char lo[CVT_NUM_MAX], hi[CVT_NUM_MAX];
		snprintf(lo, sizeof lo, "%s", cvt_num(fp->lo).s);
		snprintf(hi, sizeof hi, "%s", cvt_num(fp->hi).s);
		const char *active = cvt_cli_fit_at_bound(fp) < 0 ? "  (at the lower bound)"
				     : cvt_cli_fit_at_bound(fp) > 0 ? "  (at the upper bound)"
								    : "";
		printf("%-12s %-8s %-14.8g %-14.8g %-12.3g [%s, %s]%s\n", fp->pi->name, fp->pi->unit, fp->start,
		       fp->fit, fp->sigma, lo, hi, active);
	}
}

/* The uncertainty at the optimum, correlations and the identifiability
 * words (doc/MODEL.md "Fitting"). */
void cvt_cli_fit_uncertainty(struct fit *f, gsl_multifit_nlinear_workspace *w, size_t used)
{
	size_t p = f->p;
	gsl_matrix *J = gsl_multifit_nlinear_jac(w);
	const double *u = gsl_multifit_nlinear_position(w)->data;
	if (!(f->have_jacobian && !memcmp(f->jacobian_u, u, p * sizeof *u))) {
		/* no Jacobian was made at this point (its slope failed there):
		 * nothing to say about the uncertainty */
		for (size_t j = 0; j < p; j++)
			f->fr[j].sigma = NAN;
		print_table(f);
		printf("(no 1 sigma: the residual's slopes could not be estimated at this point)\n");
		return;
	}
	double chi = gsl_blas_dnrm2(gsl_multifit_nlinear_residual(w));
	double s2 = used > p ? chi * chi / (double)(used - p) : NAN;
	int dead[MAX_FREE] = { 0 };
	double maxnorm = 0, norm[MAX_FREE];
	for (size_t j = 0; j < p; j++) {
		gsl_vector_view col = gsl_matrix_column(J, j);
		norm[j] = gsl_blas_dnrm2(&col.vector);
		maxnorm = norm[j] > maxnorm ? norm[j] : maxnorm;
	}
	size_t live[MAX_FREE], nl = 0;
	for (size_t j = 0; j < p; j++) {
		/* at a bound the transform is flat: the parameter is pinned there, and
		 * its column says nothing about the data */
		int pinned = cvt_cli_fit_at_bound(&f->fr[j]) != 0;
		dead[j] = !pinned && (!(norm[j] > 1e-12 * maxnorm) || !(norm[j] > 0));
		if (pinned) {
			f->fr[j].sigma = NAN;
			continue;
		}
		if (!dead[j])
			live[nl++] = j;
		f->fr[j].sigma = dead[j] ? INFINITY : NAN;
	}
	double corr[MAX_FREE * MAX_FREE];
	for (size_t k = 0; k < p * p; k++)
		corr[k] = NAN;
	double rcond = 0;
	if (nl) {
		gsl_matrix *Jl = gsl_matrix_alloc(J->size1, nl), *cu = gsl_matrix_alloc(nl, nl);
		for (size_t a = 0; a < nl; a++) {
			gsl_vector_view src = gsl_matrix_column(J, live[a]);
			gsl_matrix_set_col(Jl, a, &src.vector);
		}
		gsl_multifit_nlinear_covar(Jl, 0.0, cu);
		double dxdu[MAX_FREE], cx[MAX_FREE * MAX_FREE], sg[MAX_FREE], cr[MAX_FREE * MAX_FREE];
		for (size_t a = 0; a < nl; a++)
			dxdu[a] = cvt_fit_dxdu(u[live[a]], f->fr[live[a]].lo, f->fr[live[a]].hi);
		cvt_fit_covariance(cu->data, dxdu, nl, s2, cx, sg, cr);
		for (size_t a = 0; a < nl; a++) {
			f->fr[live[a]].sigma = sg[a];
			for (size_t b = 0; b < nl; b++)
				corr[live[a] * p + live[b]] = cr[a * nl + b];
		}
		gsl_multifit_nlinear_rcond(&rcond, w);
		gsl_matrix_free(Jl);
		gsl_matrix_free(cu);
	}
	print_table(f);
	if (p > 1) {
		printf("correlation:\n%-12s", "");
		for (size_t j = 0; j < p; j++)
			printf(" %10s", f->fr[j].pi->name);
		printf("\n");
		for (size_t i = 0; i < p; i++) {
			printf("%-12s", f->fr[i].pi->name);
			for (size_t j = 0; j < p; j++)
				printf(" %10.3f", corr[i * p + j]);
			printf("\n");
		}
	}
	for (size_t j = 0; j < p; j++)
		if (dead[j])
			printf("warning: %s is not identifiable from this log: changing it does not change the "
			       "residual\n", f->fr[j].pi->name);
	int pair = 0;
	for (size_t i = 0; i < p; i++)
		for (size_t j = i + 1; j < p; j++)
			if (fabs(corr[i * p + j]) > IDENTIFIABLE_CORR) {
				/* each sigma is 1/sqrt(1 - rho^2) times what it would be
				 * with the other known (doc/MODEL.md "Fitting") */
				double rho = corr[i * p + j], inflate = 1 / sqrt(fmax(1 - rho * rho, 1e-300));
				printf("warning: %s and %s are not separately identifiable from this log "
				       "(correlation %.3f, each sigma %.3g times what it would be with the other known): "
				       "the data pins a combination of them, not each\n",
				       f->fr[i].pi->name, f->fr[j].pi->name, rho, inflate);
				pair = 1;
			}
	if (nl > 1 && !pair && rcond < 1e-10)
		printf("warning: the free parameters are not separately identifiable from this log "
		       "(the Jacobian is near-singular, reciprocal condition %.2g)\n", rcond);
}
