/*
 * The solver of `cvtbench fit` (cli_fit_impl.h): GSL's trust-region
 * Levenberg-Marquardt on the logistic-transformed free parameters, its
 * callbacks (the residuals; the Jacobian's 2p runs on the worker pool,
 * each writing its residual vector into the shared mapping at its own
 * slot), and the fit's course from the start's run to the report.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <sys/resource.h>
#include <time.h>

#include <gsl/gsl_blas.h>
#include <gsl/gsl_errno.h>

#include "cli_fit_impl.h"
#include "cvtbench/analysis/fit.h"
#include "cvtbench/cli/cli.h"
#include "cvtbench/core/numfmt.h"
#include "cvtbench/core/sim.h"
#include "cvtbench/process/pool.h"

#define FD_STEP 1e-3      /* the Jacobian's step in the solver's variables */
#define MAX_ITER 60

/* A run of the fit that takes 20 times the start's steps is a point where
 * the model has found a mode too fast to follow (a chattering clutch, a
 * stiff corner), not one worth the wait: a failed evaluation, which the
 * trust region steps around. */
#define RUN_STEPS_FACTOR 20
#define RUN_STEPS_MIN 10000L

static void to_x(const struct fit *f, const double *u, double *x)
{
	for (size_t j = 0; j < f->p; j++)
		x[j] = cvt_fit_to_x(u[j], f->fr[j].lo, f->fr[j].hi);
}

/* A run inside the fit that failed: a large residual, so the solver's
 * step is refused and its trust region shrinks: it steps around. */
static void failed_run(struct fit *f, const double *x, const struct cvt_error *err, double *r)
{
	char where[512];
	cvt_cli_fit_say_values(f, x, where, sizeof where);
	fprintf(stderr, "cvtbench: fit: a run failed at %s: %s (the fit steps around it)\n", where, err->msg);
	f->failed_runs++;
	for (size_t k = 0; k < f->nres; k++)
		r[k] = f->fail_value;
}

/* ---- the solver's callbacks ---- */

static int fn_f(const gsl_vector *u, void *ctx, gsl_vector *res)
{
	struct fit *f = ctx;
	/* a slope that could not be estimated ends the fit (the trust region
	 * would try the same step again with the same Jacobian) */
	if (f->jacobian_failed)
		return GSL_EFAILED;
	double x[MAX_FREE];
	to_x(f, u->data, x);
	struct outcome o;
	struct cvt_error err;
	f->runs++;
	if (cvt_cli_fit_run(f, x, res->data, &o, &err))
		failed_run(f, x, &err, res->data);
	cvt_cli_fit_outcome_free(&o);
	memcpy(f->last_u, u->data, f->p * sizeof *f->last_u);
	memcpy(f->last_r, res->data, f->nres * sizeof *f->last_r);
	f->have_last = 1;
	return GSL_SUCCESS;
}

struct column_ctx {
	struct fit *f;
	const double *u;
	unsigned char ok[2 * MAX_FREE];
	char msg[2 * MAX_FREE][CVT_ERROR_MAX];
};

/* Point k: parameter k / 2, stepped up (k even) or down. */
static int column_point(void *ctx, long k, double *metrics, struct cvt_error *err)
{
	struct column_ctx *c = ctx;
	struct fit *f = c->f;
	double u[MAX_FREE], x[MAX_FREE];
	memcpy(u, c->u, f->p * sizeof *u);
	u[k / 2] += k % 2 ? -FD_STEP : FD_STEP;
	to_x(f, u, x);
	struct outcome o;
	int rc = cvt_cli_fit_run(f, x, f->shared + (size_t)k * f->nres, &o, err);
	cvt_cli_fit_outcome_free(&o);
	metrics[0] = 0;
	return rc;
}

static int column_row(void *ctx, const struct cvt_pool_result *r)
{
	struct column_ctx *c = ctx;
	c->ok[r->point] = (unsigned char)r->ok;
	if (!r->ok)
		snprintf(c->msg[r->point], sizeof c->msg[r->point], "%s", r->error);
	return 0;
}

static int fn_df(const gsl_vector *u, void *ctx, gsl_matrix *J)
{
	struct fit *f = ctx;
	struct column_ctx c = { .f = f, .u = u->data };
	struct cvt_pool run = {
		.count = (long)(2 * f->p), .shard_k = 1, .shard_n = 1, .nmetrics = 1,
		.jobs = f->jobs, .point = column_point, .point_ctx = &c, .row = column_row, .row_ctx = &c,
	};
	struct cvt_error err;
	int rc = cvt_pool_run(&run, &err);
	if (rc == CVT_POOL_ERROR || rc == CVT_POOL_STOPPED)
		return GSL_EFAILED;
	f->runs += (long)(2 * f->p);
	int center = f->have_last && !memcmp(f->last_u, u->data, f->p * sizeof *f->last_u);
	for (size_t j = 0; j < f->p; j++) {
		const double *up = f->shared + 2 * j * f->nres, *dn = up + f->nres;
		int okp = c.ok[2 * j], okd = c.ok[2 * j + 1];
		for (int s = 0; s < 2; s++)
			if (!c.ok[2 * j + s]) {
				double uu[MAX_FREE], x[MAX_FREE];
				memcpy(uu, u->data, f->p * sizeof *uu);
				uu[j] += s ? -FD_STEP : FD_STEP;
				to_x(f, uu, x);
				char where[512];
				cvt_cli_fit_say_values(f, x, where, sizeof where);
				fprintf(stderr, "cvtbench: fit: a run failed at %s: %s (the fit steps around it)\n",
					where, c.msg[2 * j + s]);
				f->failed_runs++;
			}
		if (!(okp && okd) && !((okp || okd) && center)) {
			/* no difference to take: the column is not known, and a
			 * column of zeros would tell the solver (and the report)
			 * that the residual does not depend on the parameter, a
			 * converged fit with the parameter "not identifiable" */
			double x[MAX_FREE];
			to_x(f, u->data, x);
			char where[512];
			cvt_cli_fit_say_values(f, x, where, sizeof where);
			fprintf(stderr, "cvtbench: fit: the residual's slope in %s cannot be estimated at %s: the runs "
					"on both sides of it failed\n",
				f->fr[j].pi->name, where);
			f->jacobian_failed = 1;
			f->failed_iter = (size_t)f->iter + 1;
			return GSL_EFAILED;
		}
		for (size_t k = 0; k < f->nres; k++) {
			double d;
			if (okp && okd)
				d = (up[k] - dn[k]) / (2 * FD_STEP);
			else if (okp)
				d = (up[k] - f->last_r[k]) / FD_STEP;
			else
				d = (f->last_r[k] - dn[k]) / FD_STEP;
			gsl_matrix_set(J, k, j, d);
		}
	}
	memcpy(f->jacobian_u, u->data, f->p * sizeof *f->jacobian_u);
	f->have_jacobian = 1;
	return GSL_SUCCESS;
}

static void progress(const size_t iter, void *ctx, const gsl_multifit_nlinear_workspace *w)
{
	struct fit *f = ctx;
	f->iter = (int)iter;
	if (f->jacobian_failed) /* said once, where it happened; GSL's loop runs out its count */
		return;
	double chi = gsl_blas_dnrm2(gsl_multifit_nlinear_residual(w)), x[MAX_FREE];
	to_x(f, gsl_multifit_nlinear_position(w)->data, x);
	char where[512];
	cvt_cli_fit_say_values(f, x, where, sizeof where);
	fprintf(stderr, "fit: iteration %zu: |r| %.6g at %s\n", iter, chi, where);
}

/* ---- the fit ---- */

static double cpu_seconds(void)
{
	struct rusage a, b;
	getrusage(RUSAGE_SELF, &a);
	getrusage(RUSAGE_CHILDREN, &b);
	return (double)(a.ru_utime.tv_sec + b.ru_utime.tv_sec + a.ru_stime.tv_sec + b.ru_stime.tv_sec) +
	       1e-6 * (double)(a.ru_utime.tv_usec + b.ru_utime.tv_usec + a.ru_stime.tv_usec + b.ru_stime.tv_usec);
}

int cvt_cli_fit_main(struct fit *f)
{
	struct cvt_error err;
	size_t p = f->p;
	double x0[MAX_FREE], u0[MAX_FREE];
	for (size_t j = 0; j < p; j++) {
		u0[j] = cvt_fit_to_u(f->fr[j].start, f->fr[j].lo, f->fr[j].hi);
		x0[j] = f->fr[j].start;
	}
	/* the residual vector's length, from the start's run */
	struct outcome o;
	if (f->ntargets) {
		f->nres = f->ntargets;
	} else {
		struct cvt_sim *sim = NULL;
		struct cvt_log_score s;
		if (cvt_sim_create(&sim, &f->cs.start, &err) ||
		    cvt_log_score_attach(&s, &f->log.log, sim, f->cs.start.t_end, &err)) {
			if (sim)
				cvt_sim_free(sim);
			return cvt_cli_fail(CVT_EXIT_RUNTIME, &err);
		}
		f->nres = cvt_log_score_residual_len(&s, f->objective);
		cvt_log_score_free(&s);
		cvt_sim_free(sim);
	}
	if (!f->ntargets && (f->objective & CVT_LOG_OBJ_SHIFT) &&
	    (!cvt_log_find(&f->log.log, "n_p_rpm") || !cvt_log_find(&f->log.log, "v_kmh")))
		return cvt_cli_failf(CVT_EXIT_USAGE, "fit: the log %s has nothing the objective '%s' needs (the "
				     "shift curve needs its engine rpm and speed)", f->log.path,
				     f->objective_text ? f->objective_text : "shift");
	if (f->nres < (f->ntargets ? 1 : p + 1))
		return cvt_cli_failf(CVT_EXIT_USAGE, "fit: the log %s has nothing the objective '%s' needs "
				     "(%zu residuals for %zu free parameters)", f->log.path,
				     f->objective_text ? f->objective_text : "shift", f->nres, p);
	f->last_r = malloc(f->nres * sizeof *f->last_r);
	double *r0 = malloc(f->nres * sizeof *r0);
	f->shared_len = 2 * p * f->nres * sizeof *f->shared;
	void *m = mmap(NULL, f->shared_len, PROT_READ | PROT_WRITE, MAP_SHARED | MAP_ANONYMOUS, -1, 0);
	f->shared = m == MAP_FAILED ? NULL : m;
	if (!f->last_r || !r0 || !f->shared) {
		free(r0);
		return cvt_cli_failf(CVT_EXIT_RUNTIME, "fit: out of memory");
	}
	f->fail_value = 0;
	f->runs++;
	if (cvt_cli_fit_run(f, x0, r0, &o, &err)) {
		if (o.empty) {
			free(r0);
			cvt_cli_fit_outcome_free(&o);
			return cvt_cli_failf(CVT_EXIT_USAGE, "fit: the log %s has nothing the objective needs: %s",
					     f->ntargets ? "(targets)" : f->log.path, err.msg);
		}
		char where[512];
		cvt_cli_fit_say_values(f, x0, where, sizeof where);
		free(r0);
		cvt_cli_fit_outcome_free(&o);
		return cvt_cli_failf(CVT_EXIT_RUNTIME, "fit: the start's run failed at %s: %s", where, err.msg);
	}
	double rms0 = o.rms;
	size_t used0 = o.used;
	if (!f->step_limit) {
		long limit = RUN_STEPS_FACTOR * o.steps;
		f->step_limit = limit > RUN_STEPS_MIN ? limit : RUN_STEPS_MIN;
	}
	fprintf(stderr, "cvtbench: fit: the start's run took %ld steps; each run is limited to %ld (%s)\n", o.steps,
		f->step_limit, f->steps_given ? "--run-steps" : "20 times the start's, 10000 at least");
	cvt_cli_fit_outcome_free(&o);
	if (!used0 || (!f->ntargets && f->objective == CVT_LOG_OBJ_SHIFT && isnan(rms0))) {
		free(r0);
		return cvt_cli_failf(CVT_EXIT_USAGE, "fit: the log %s has nothing the objective needs", f->log.path);
	}
	double big = 0;
	for (size_t k = 0; k < f->nres; k++)
		big = fabs(r0[k]) > big ? fabs(r0[k]) : big;
	f->fail_value = 10 * big + 1e3;
	free(r0);

	fprintf(stderr, "fit: %zu free parameter%s, %zu residuals, %d job%s\n", p, p == 1 ? "" : "s", f->nres,
		f->jobs, f->jobs == 1 ? "" : "s");
	double t0 = cpu_seconds();
	struct timespec w0, w1;
	clock_gettime(CLOCK_MONOTONIC, &w0);

	gsl_set_error_handler_off();
	gsl_multifit_nlinear_parameters fp = gsl_multifit_nlinear_default_parameters();
	fp.trs = gsl_multifit_nlinear_trs_lm;
	gsl_multifit_nlinear_workspace *w = gsl_multifit_nlinear_alloc(gsl_multifit_nlinear_trust, &fp, f->nres, p);
	gsl_multifit_nlinear_fdf fdf = { .f = fn_f, .df = fn_df, .fvv = NULL, .n = f->nres, .p = p, .params = f };
	gsl_vector_view uv = gsl_vector_view_array(u0, p);
	int status = gsl_multifit_nlinear_init(&uv.vector, &fdf, w);
	int info = 0;
	if (!status)
		status = gsl_multifit_nlinear_driver(MAX_ITER, 1e-8, 1e-10, 1e-10, progress, f, &info, w);
	int converged = (status == GSL_SUCCESS || status == GSL_ENOPROG) && !f->jacobian_failed;
	double ubest[MAX_FREE], xbest[MAX_FREE];
	memcpy(ubest, gsl_multifit_nlinear_position(w)->data, p * sizeof *ubest);
	to_x(f, ubest, xbest);
	for (size_t j = 0; j < p; j++)
		f->fr[j].fit = xbest[j];
	/* the reported residual: the fitted point's own run, as `run --log` computes it */
	double *rb = malloc(f->nres * sizeof *rb);
	f->runs++;
	int bad = !rb || cvt_cli_fit_run(f, xbest, rb, &o, &err);
	double rms1 = bad ? NAN : o.rms;
	size_t used1 = bad ? 0 : o.used;
	cvt_cli_fit_outcome_free(&o);
	free(rb);
	clock_gettime(CLOCK_MONOTONIC, &w1);
	double cpu = cpu_seconds() - t0;

	printf("fit: %s against %s, %zu free parameter%s\n", f->cs.label,
	       f->ntargets ? "targets" : f->log.path, p, p == 1 ? "" : "s");
	cvt_cli_fit_uncertainty(f, w, used1 ? used1 : used0);
	char line[256];
	snprintf(line, sizeof line, "%s %.10g -> %.10g", cvt_cli_fit_residual_name(f), rms0, rms1);
	printf("residual: %s\n", line);
	for (size_t k = 0; k < f->ntargets; k++) {
		double miss = f->tg[k].got - f->tg[k].value;
		printf("target %s = %.10g: got %.10g (%s by %.4g, tolerance %.4g)\n", f->tg[k].key->name,
		       f->tg[k].value, f->tg[k].got, fabs(miss) <= f->tg[k].tol ? "met" : "missed", miss,
		       f->tg[k].tol);
	}
	int unmet = 0;
	for (size_t k = 0; k < f->ntargets; k++)
		unmet |= !(fabs(f->tg[k].got - f->tg[k].value) <= f->tg[k].tol);
	if (unmet) {
		printf("the targets cannot all be met within the bounds: this is the nearest point");
		for (size_t j = 0; j < p; j++) {
			if (cvt_cli_fit_at_bound(&f->fr[j]) < 0)
				printf("; %s is at its lower bound %s", f->fr[j].pi->name, cvt_num(f->fr[j].lo).s);
			else if (cvt_cli_fit_at_bound(&f->fr[j]) > 0)
				printf("; %s is at its upper bound %s", f->fr[j].pi->name, cvt_num(f->fr[j].hi).s);
		}
		printf("\n");
	}
	/* (where a slope failed, the iterations the fit made: GSL's loop ran
	 * out its count on nothing) */
	size_t niter = f->jacobian_failed ? f->failed_iter : gsl_multifit_nlinear_niter(w);
	printf("runs %ld (%ld failed), iterations %zu, %s\n", f->runs, f->failed_runs, niter,
	       !converged		 ? "not converged"
	       : status == GSL_ENOPROG ? "converged (no step lowers the residual further)"
				       : "converged");
	fprintf(stderr, "fit: %ld runs, %zu iterations, %.3f s CPU, %.3f s wall\n", f->runs, niter, cpu,
		(double)(w1.tv_sec - w0.tv_sec) + 1e-9 * (double)(w1.tv_nsec - w0.tv_nsec));
	gsl_multifit_nlinear_free(w);
	int rc = cvt_cli_flush_stdout();
	if (!rc && unmet)
		rc = CVT_EXIT_RUNTIME;
	if (bad)
		return cvt_cli_failf(CVT_EXIT_RUNTIME, "fit: the fitted point's run failed: %s", err.msg);
	if (!converged) {
		fprintf(stderr, "cvtbench: fit: did not converge (%s); the best point is printed above\n",
			f->jacobian_failed ? "a slope could not be estimated, the runs on both sides of a point failed"
					   : gsl_strerror(status));
		return CVT_EXIT_RUNTIME;
	}
	for (int k = 0; !rc && k < 2; k++) {
		const char *opt = k ? "--springs" : "--rollers";
		if (!(k ? f->springs_text : f->rollers_text))
			continue;
		if (cvt_cli_fit_parts(f, xbest, opt, &err))
			return cvt_cli_fail(CVT_EXIT_RUNTIME, &err);
		rc = cvt_cli_flush_stdout();
	}
	if (!rc && f->out_path) {
		if (cvt_cli_fit_write(f, line, &err))
			return cvt_cli_fail(CVT_EXIT_RUNTIME, &err);
	}
	return rc;
}
