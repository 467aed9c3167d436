/*
 * cvtbench fit: least squares of the model against a measured log (the
 * scoring's residual vectors, logscore.h) or against summary targets, with
 * GSL's trust-region Levenberg-Marquardt (gsl_multifit_nlinear) on the
 * bounded parameters through a logistic transform; doc/MODEL.md "Fitting".
 *
 * The Jacobian is central differences at a fixed step in the solver's
 * variables, its 2p runs on the sweep's worker pool: each worker writes its
 * run's residual vector into a shared mapping at the run's own slot, so the
 * numbers, and every byte printed on stdout, do not depend on --jobs.
 *
 * Exit status: 0 converged; 1 not converged (the best point printed) or the
 * start's run failed; 2 bad input.
 */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <sys/resource.h>
#include <time.h>

#include <gsl/gsl_blas.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_multifit_nlinear.h>

#include "cvtbench/analysis/fit.h"
#include "cvtbench/analysis/summary.h"
#include "cvtbench/cli/cli.h"
#include "cvtbench/cli/log_options.h"
#include "cvtbench/cli/options.h"
#include "cvtbench/core/components.h"
#include "cvtbench/core/numfmt.h"
#include "cvtbench/core/params.h"
#include "cvtbench/core/sim.h"
#include "cvtbench/process/case.h"
#include "cvtbench/process/logscore.h"
#include "cvtbench/process/outfile.h"
#include "cvtbench/process/pool.h"

#define MAX_FREE 16
#define MAX_TARGETS 16
#define FD_STEP 1e-3      /* the Jacobian's step in the solver's variables */
#define MAX_ITER 60

struct free_param {
	const struct cvt_param_info *pi;
	char text[96];           /* as given: NAME[:LO:HI] */
	double lo, hi, start, fit, sigma;
};

struct target {
	const struct cvt_summary_key *key;
	double value, tol, got;
};

struct fit {
	struct cvt_sets sets;
	const char *out_path, *objective_text;
	const char *free_text[MAX_FREE];
	size_t nfree_text;
	const char *target_text[MAX_TARGETS];
	size_t ntargets;
	int jobs;
	const char *rollers_text, *springs_text;
	/* the discrete part of a candidate set, over the fitted values */
	const struct cvt_param_info *extra_pi[2];
	double extra_v[2];
	size_t nextra;
	struct cvt_cli_log log;
	struct cvt_case cs;
	const char *scenario;
	struct free_param fr[MAX_FREE];
	size_t p;
	struct target tg[MAX_TARGETS];
	unsigned objective;
	size_t nres;             /* residual vector's length */
	double *shared;          /* 2p residual vectors, shared with the workers */
	size_t shared_len;
	double fail_value;       /* every residual of a run that failed */
	double last_u[MAX_FREE]; /* where f ran last, and its residuals */
	double *last_r;
	int have_last;
	long runs, failed_runs;
	/* each run's step limit: --run-steps, else RUN_STEPS_FACTOR times the
	 * start's steps (at least RUN_STEPS_MIN), set once the start has run */
	long step_limit, steps_given;
	struct cvt_error last_fail;
	int iter;
};

/* A run of the fit that takes 20 times the start's steps is a point where
 * the model has found a mode too fast to follow (a chattering clutch, a
 * stiff corner), not one worth the wait: a failed evaluation, which the
 * trust region steps around. */
/* |correlation| above which two free parameters are "not separately
 * identifiable": a variance inflation 1/(1 - rho^2) of 10 (each sigma
 * 3.2 times its value with the other known); below it the printed sigmas,
 * which carry the correlation, say what the data pins (doc/MODEL.md
 * "Fitting") */
#define IDENTIFIABLE_CORR 0.95

#define RUN_STEPS_FACTOR 20
#define RUN_STEPS_MIN 10000L

/* ---- one run ---- */

struct outcome {
	double rms;              /* the reported residual (log_shift_rms_rpm, ...) */
	size_t used;             /* residual entries counted */
	struct cvt_log_score score;
	struct cvt_summary summary;
	int have_score;
	int empty;               /* the run worked, but nothing to hold it against */
	long steps;              /* the run's steps */
};

/* Writes the free parameters' values x (user units) into p. An integer
 * parameter (n_rollers) is moved as a real: the model takes it as one. */
static int put_values(const struct fit *f, const double *x, struct cvt_params *p, struct cvt_error *err)
{
	for (size_t j = 0; j < f->p; j++)
		if (cvt_param_set(p, f->fr[j].pi, x[j], err))
			return -1;
	for (size_t k = 0; k < f->nextra; k++)
		if (cvt_param_set(p, f->extra_pi[k], f->extra_v[k], err))
			return -1;
	return cvt_params_validate(p, err);
}

/* Runs the case at x, residuals into r (f->nres). 0, or -1 with err. */
static int run_at(struct fit *f, const double *x, double *r, struct outcome *o, struct cvt_error *err)
{
	struct cvt_params p = f->cs.start;
	struct cvt_sim *sim = NULL;
	memset(o, 0, sizeof *o);
	o->rms = NAN;
	cvt_summary_init(&o->summary);
	int rc = put_values(f, x, &p, err) || cvt_sim_create(&sim, &p, err) ? -1 : 0;
	if (!rc)
		cvt_sim_set_step_limit(sim, f->step_limit);
	if (!rc && f->log.loaded) {
		rc = cvt_log_score_attach(&o->score, &f->log.log, sim, p.t_end, err);
		o->have_score = !rc;
	}
	if (!rc && f->ntargets) {
		const struct cvt_summary_key *keys[MAX_TARGETS];
		for (size_t k = 0; k < f->ntargets; k++)
			keys[k] = f->tg[k].key;
		cvt_summary_select(&o->summary, keys, f->ntargets);
		rc = cvt_summary_attach(&o->summary, sim, err);
	}
	struct cvt_player player;
	if (!rc)
		rc = cvt_player_start(&player, &f->cs.sc, sim, NULL, NULL, err) || cvt_player_run(&player, err) ? -1 : 0;
	if (!rc && f->log.loaded) {
		cvt_log_score_finish(&o->score);
		o->used = cvt_log_score_residuals(&o->score, f->objective, r);
		if (f->objective == CVT_LOG_OBJ_SHIFT) {
			o->rms = o->score.shift_rms;
		} else {
			double s2 = 0;
			for (size_t k = 0; k < f->nres; k++)
				s2 += r[k] * r[k];
			o->rms = o->used ? sqrt(s2 / (double)o->used) : NAN;
		}
	}
	if (!rc && f->ntargets) {
		cvt_summary_finish(&o->summary, sim);
		double s2 = 0;
		for (size_t k = 0; k < f->ntargets; k++) {
			double v = f->tg[k].key->get(&o->summary);
			f->tg[k].got = v;
			r[k] = isnan(v) ? f->fail_value : (v - f->tg[k].value) / f->tg[k].tol;
			s2 += r[k] * r[k];
		}
		o->used = f->ntargets;
		o->rms = sqrt(s2 / (double)f->ntargets);
	}
	cvt_summary_release(&o->summary);
	o->steps = sim ? cvt_sim_steps(sim) : 0;
	if (sim)
		cvt_sim_free(sim);
	o->empty = !rc && isnan(o->rms);
	if (o->empty)
		rc = cvt_error_set(err, f->ntargets ? "the run has no value for a target's key"
				   : "the run's model has no rows to set against the log's");
	return rc;
}

static void free_outcome(struct outcome *o)
{
	if (o->have_score)
		cvt_log_score_free(&o->score);
	o->have_score = 0;
}

static void to_x(const struct fit *f, const double *u, double *x)
{
	for (size_t j = 0; j < f->p; j++)
		x[j] = cvt_fit_to_x(u[j], f->fr[j].lo, f->fr[j].hi);
}

static void say_values(const struct fit *f, const double *x, char *buf, size_t size)
{
	size_t used = 0;
	buf[0] = 0;
	for (size_t j = 0; j < f->p && used < size; j++) {
		int w = snprintf(buf + used, size - used, "%s%s = %s %s", j ? ", " : "", f->fr[j].pi->name,
				 cvt_num(x[j]).s, f->fr[j].pi->unit);
		used += w > 0 ? (size_t)w : 0;
	}
}

/* A run inside the fit that failed: a large residual, so the solver's
 * step is refused and its trust region shrinks: it steps around. */
static void failed_run(struct fit *f, const double *x, const struct cvt_error *err, double *r)
{
	char where[512];
	say_values(f, x, where, sizeof where);
	fprintf(stderr, "cvtbench: fit: a run failed at %s: %s (the fit steps around it)\n", where, err->msg);
	f->failed_runs++;
	for (size_t k = 0; k < f->nres; k++)
		r[k] = f->fail_value;
}

/* ---- the solver's callbacks ---- */

static int fn_f(const gsl_vector *u, void *ctx, gsl_vector *res)
{
	struct fit *f = ctx;
	double x[MAX_FREE];
	to_x(f, u->data, x);
	struct outcome o;
	struct cvt_error err;
	f->runs++;
	if (run_at(f, x, res->data, &o, &err))
		failed_run(f, x, &err, res->data);
	free_outcome(&o);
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
	int rc = run_at(f, x, f->shared + (size_t)k * f->nres, &o, err);
	free_outcome(&o);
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
				say_values(f, x, where, sizeof where);
				fprintf(stderr, "cvtbench: fit: a run failed at %s: %s (the fit steps around it)\n",
					where, c.msg[2 * j + s]);
				f->failed_runs++;
			}
		for (size_t k = 0; k < f->nres; k++) {
			double d;
			if (okp && okd)
				d = (up[k] - dn[k]) / (2 * FD_STEP);
			else if (okp && center)
				d = (up[k] - f->last_r[k]) / FD_STEP;
			else if (okd && center)
				d = (f->last_r[k] - dn[k]) / FD_STEP;
			else
				d = 0;
			gsl_matrix_set(J, k, j, d);
		}
	}
	return GSL_SUCCESS;
}

static void progress(const size_t iter, void *ctx, const gsl_multifit_nlinear_workspace *w)
{
	struct fit *f = ctx;
	f->iter = (int)iter;
	double chi = gsl_blas_dnrm2(gsl_multifit_nlinear_residual(w)), x[MAX_FREE];
	to_x(f, gsl_multifit_nlinear_position(w)->data, x);
	char where[512];
	say_values(f, x, where, sizeof where);
	fprintf(stderr, "fit: iteration %zu: |r| %.6g at %s\n", iter, chi, where);
}

/* ---- options ---- */

static int add_free(void *ctx, const char *text, struct cvt_error *err)
{
	struct fit *f = ctx;
	const char *s = text;
	while (*s) {
		const char *e = strchr(s, ',');
		size_t len = e ? (size_t)(e - s) : strlen(s);
		if (f->nfree_text >= MAX_FREE)
			return cvt_error_set(err, "--free: at most %d free parameters", MAX_FREE);
		if (!len || len >= sizeof f->fr[0].text)
			return cvt_error_set(err, "--free '%s': expected NAME[:LO:HI][,NAME...]", text);
		memcpy(f->fr[f->nfree_text].text, s, len);
		f->fr[f->nfree_text].text[len] = 0;
		f->free_text[f->nfree_text] = f->fr[f->nfree_text].text;
		f->nfree_text++;
		s += len + (e ? 1 : 0);
	}
	return 0;
}

static int add_target(void *ctx, const char *text, struct cvt_error *err)
{
	struct fit *f = ctx;
	if (f->ntargets >= MAX_TARGETS)
		return cvt_error_set(err, "--target: at most %d targets", MAX_TARGETS);
	f->target_text[f->ntargets++] = text;
	return 0;
}

static int set_run_steps(void *ctx, const char *text, struct cvt_error *err)
{
	struct fit *f = ctx;
	double v;
	if (cvt_parse_number(text, &v) || !(v >= 1) || v > 1e12 || v != floor(v))
		return cvt_error_set(err, "--run-steps '%s' must be a whole number of steps, 1 or more", text);
	f->step_limit = f->steps_given = (long)v;
	return 0;
}

static int set_jobs(void *ctx, const char *text, struct cvt_error *err)
{
	return cvt_parse_jobs(text, &((struct fit *)ctx)->jobs, err);
}

/* A bound: a number, or *F (F times the start value). */
static int parse_bound(const char *text, double start, double *v)
{
	if (text[0] == '*') {
		double fac;
		if (cvt_parse_number(text + 1, &fac))
			return -1;
		*v = start * fac;
		return 0;
	}
	return cvt_parse_number(text, v);
}

/* The component whose rows have pi, when the scenario's model leaves it out. */
static const struct cvt_component *absent_component(const struct cvt_param_info *pi, const struct cvt_params *p)
{
	int n;
	const struct cvt_component *const *list = cvt_components_shipped(&n);
	for (int c = 0; c < n; c++)
		for (int k = 0; k < list[c]->nparams; k++)
			if (!strcmp(list[c]->params[k].name, pi->name))
				return list[c]->present && !list[c]->present(p) ? list[c] : NULL;
	return NULL;
}

static int resolve_free(struct fit *f, struct cvt_error *err)
{
	for (size_t j = 0; j < f->nfree_text; j++) {
		struct free_param *fp = &f->fr[j];
		char name[96], lo[48] = "", hi[48] = "";
		snprintf(name, sizeof name, "%s", fp->text);
		char *c1 = strchr(name, ':');
		if (c1) {
			*c1++ = 0;
			char *c2 = strchr(c1, ':');
			if (!c2 || strchr(c2 + 1, ':'))
				return cvt_error_set(err, "--free '%s': expected NAME:LO:HI", fp->text);
			*c2++ = 0;
			snprintf(lo, sizeof lo, "%s", c1);
			snprintf(hi, sizeof hi, "%s", c2);
		}
		const struct cvt_param_info *pi = cvt_param_find(name);
		if (!pi) {
			const char *s = cvt_param_suggest(name);
			return s ? cvt_error_set(err, "--free: unknown parameter '%s' (did you mean %s?)", name, s)
				 : cvt_error_set(err, "--free: unknown parameter '%s' (see 'cvtbench params')", name);
		}
		if (pi->kind == CVT_PARAM_WORD)
			return cvt_error_set(err, "--free %s: a word-valued parameter; a fit moves numbers (set each "
					     "word with --set and compare the fits)", name);
		if (pi->flags & CVT_PARAM_INTEGER)
			return cvt_error_set(err, "--free %s: a whole number, which a least-squares fit cannot move "
					     "(fit the parameters it acts with: n_rollers acts only through "
					     "n_rollers x m_roller, so fit m_roller)", name);
		if (pi->structural == CVT_PARAM_PARTS)
			return cvt_error_set(err, "--free %s: it decides the model's parts, which a fit cannot move", name);
		if (!strcmp(name, "t_end") || !strcmp(name, "rtol") || !strcmp(name, "seed"))
			return cvt_error_set(err, "--free %s: it sets up the run, not the model", name);
		if (!strcmp(name, "rate") && f->cs.start.ratio_law == CVT_LAW_FORCES)
			return cvt_error_set(err, "--free rate: does not apply with ratio_law = forces (the rollers, "
					     "the contra spring and the torque cam set the ratio)");
		const struct cvt_component *absent = absent_component(pi, &f->cs.start);
		if (absent)
			return cvt_error_set(err, "--free %s: does not apply to this scenario (its model has no %s)",
					     name, absent->name);
		for (size_t k = 0; k < j; k++)
			if (f->fr[k].pi == pi)
				return cvt_error_set(err, "--free %s: given twice", name);
		fp->pi = pi;
		fp->start = cvt_param_get(&f->cs.start, pi);
		fp->lo = pi->min;
		fp->hi = pi->max;
		double v;
		if (*lo) {
			if (parse_bound(lo, fp->start, &v))
				return cvt_error_set(err, "--free '%s': bound '%s' is not a number or *FACTOR", fp->text, lo);
			fp->lo = v > fp->lo ? v : fp->lo;
		}
		if (*hi) {
			if (parse_bound(hi, fp->start, &v))
				return cvt_error_set(err, "--free '%s': bound '%s' is not a number or *FACTOR", fp->text, hi);
			fp->hi = v < fp->hi ? v : fp->hi;
		}
		char range[96];
		cvt_param_format_range(pi, range, sizeof range);
		if (!(fp->lo < fp->hi))
			return cvt_error_set(err, "--free '%s': empty bounds [%s, %s] (the parameter's range is %s)",
					     fp->text, cvt_num(fp->lo).s, cvt_num(fp->hi).s, range);
		/* on a bound the logistic is flat: a start there could not move, so
		 * it starts 1 % of the width inside (doc/MODEL.md "Fitting") */
		double width = fp->hi - fp->lo, inside = 0.01 * width;
		if (!(fp->start > fp->lo + 1e-4 * width && fp->start < fp->hi - 1e-4 * width)) {
			double at = fp->start <= fp->lo + 1e-4 * width ? fp->lo + inside : fp->hi - inside;
			fprintf(stderr, "cvtbench: fit: %s starts at %s %s, 1 %% of its bounds' width inside them, "
				"not at the scenario's %s\n", name, cvt_num(at).s, pi->unit, cvt_num(fp->start).s);
			fp->start = at;
		}
	}
	f->p = f->nfree_text;
	return 0;
}

static int resolve_targets(struct fit *f, struct cvt_error *err)
{
	for (size_t k = 0; k < f->ntargets; k++) {
		const char *t = f->target_text[k], *eq = strchr(t, '=');
		char key[64], val[64] = "", tol[64] = "";
		if (!eq || (size_t)(eq - t) >= sizeof key)
			return cvt_error_set(err, "--target '%s': expected KEY=VALUE[:TOL]", t);
		memcpy(key, t, (size_t)(eq - t));
		key[eq - t] = 0;
		snprintf(val, sizeof val, "%s", eq + 1);
		char *colon = strchr(val, ':');
		if (colon) {
			*colon = 0;
			snprintf(tol, sizeof tol, "%s", colon + 1);
		}
		const struct cvt_summary_key *sk = cvt_summary_find(key);
		if (!sk) {
			size_t n;
			const struct cvt_summary_key *all = cvt_summary_keys(&n);
			const char *names[128];
			size_t m = 0;
			for (size_t i = 0; i < n && m + 1 < 128; i++)
				names[m++] = all[i].name;
			names[m] = NULL;
			const char *s = cvt_suggest(key, names);
			return s ? cvt_error_set(err, "--target: unknown summary key '%s' (did you mean %s?)", key, s)
				 : cvt_error_set(err, "--target: unknown summary key '%s' (see 'cvtbench params --metrics')", key);
		}
		f->tg[k].key = sk;
		if (cvt_parse_number(val, &f->tg[k].value))
			return cvt_error_set(err, "--target '%s': '%s' is not a number", t, val);
		f->tg[k].tol = fabs(f->tg[k].value) * 1e-3;
		if (*tol && (cvt_parse_number(tol, &f->tg[k].tol) || !(f->tg[k].tol > 0)))
			return cvt_error_set(err, "--target '%s': the tolerance '%s' must be a number > 0", t, tol);
		if (!(f->tg[k].tol > 0))
			f->tg[k].tol = 1e-3;
	}
	return 0;
}

static int parse_objective(struct fit *f, struct cvt_error *err)
{
	const char *o = f->objective_text ? f->objective_text : "shift";
	if (!strcmp(o, "shift"))
		f->objective = CVT_LOG_OBJ_SHIFT;
	else if (!strcmp(o, "time"))
		f->objective = CVT_LOG_OBJ_TIME;
	else if (!strcmp(o, "both"))
		f->objective = CVT_LOG_OBJ_BOTH;
	else
		return cvt_error_set(err, "--objective '%s': expected shift, time or both", o);
	return 0;
}

/* ---- the fitted scenario ---- */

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

static int write_fitted(const struct fit *f, const char *residual_line, struct cvt_error *err)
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

/* ---- discrete parts (doc/MODEL.md "Fitting") ---- */

static const char *residual_name(const struct fit *f);

#define MAX_CATALOGUE 32
#define MAX_SETS 4096
#define SHOW_SETS 5

struct candidate {
	char label[96];
	double v[2];            /* the values of the set's parameters */
	double score;
	double spread;          /* largest minus smallest roller: ties go to the closer sizes */
	long index;
};

struct parts_ctx {
	struct fit *f;
	const double *x;        /* the fitted values */
	struct candidate *c;
	size_t n;
};

static int part_point(void *ctx, long k, double *metrics, struct cvt_error *err)
{
	struct parts_ctx *pc = ctx;
	struct fit *f = pc->f;
	f->extra_v[0] = pc->c[k].v[0];
	f->extra_v[1] = pc->c[k].v[1];
	struct outcome o;
	int rc = run_at(f, pc->x, f->shared + 0, &o, err);
	metrics[0] = rc ? NAN : o.rms;
	free_outcome(&o);
	return rc;
}

static int part_row(void *ctx, const struct cvt_pool_result *r)
{
	struct parts_ctx *pc = ctx;
	pc->c[r->point].score = r->ok ? r->metrics[0] : NAN;
	return 0;
}

static int by_score(const void *a, const void *b)
{
	const struct candidate *x = a, *y = b;
	int nx = isnan(x->score), ny = isnan(y->score);
	if (nx != ny)
		return nx - ny;
	if (!nx && x->score != y->score)
		return x->score < y->score ? -1 : 1;
	if (x->spread != y->spread)
		return x->spread < y->spread ? -1 : 1;
	return (x->index > y->index) - (x->index < y->index);
}

/* Parses a list of numbers ("8,9,10") or of pairs ("600:15,700:18"). */
static int parse_list(const char *opt, const char *text, int pairs, double *a, double *b, size_t *n,
		      struct cvt_error *err)
{
	char buf[1024];
	snprintf(buf, sizeof buf, "%s", text);
	*n = 0;
	for (char *save = NULL, *tok = strtok_r(buf, ",", &save); tok; tok = strtok_r(NULL, ",", &save)) {
		if (*n >= MAX_CATALOGUE)
			return cvt_error_set(err, "%s: at most %d entries", opt, MAX_CATALOGUE);
		char *colon = strchr(tok, ':');
		if (pairs != !!colon)
			return cvt_error_set(err, "%s '%s': expected %s", opt, tok, pairs ? "PRELOAD:RATE" : "a number");
		if (colon)
			*colon++ = 0;
		if (cvt_parse_number(tok, &a[*n]) || (colon && cvt_parse_number(colon, &b[*n])))
			return cvt_error_set(err, "%s: '%s' is not a number", opt, colon && !cvt_parse_number(tok, &a[*n]) ? colon : tok);
		(*n)++;
	}
	if (!*n)
		return cvt_error_set(err, "%s: an empty list", opt);
	return 0;
}

/* The sets of the catalogue with at most two sizes: n rollers of one size,
 * or k of size a and n - k of size b > a. */
static size_t roller_sets(const double *cat, size_t nc, int n, struct candidate *c)
{
	size_t m = 0;
	for (size_t i = 0; i < nc; i++) {
		snprintf(c[m].label, sizeof c[m].label, "%d x %s g", n, cvt_num(cat[i]).s);
		c[m].v[0] = cat[i];
		c[m].spread = 0;
		m++;
		for (size_t j = 0; j < nc; j++)
			for (int k = 1; cat[j] > cat[i] && k < n && m < MAX_SETS; k++, m++) {
				snprintf(c[m].label, sizeof c[m].label, "%d x %s g + %d x %s g", k, cvt_num(cat[i]).s,
					 n - k, cvt_num(cat[j]).s);
				/* the set acts as its mean mass (doc/MODEL.md "Fitting") */
				c[m].v[0] = (k * cat[i] + (n - k) * cat[j]) / n;
				c[m].spread = cat[j] - cat[i];
			}
	}
	return m;
}

static int discrete_parts(struct fit *f, const double *x, const char *opt, struct cvt_error *err)
{
	int springs = !strcmp(opt, "--springs");
	double a[MAX_CATALOGUE], b[MAX_CATALOGUE];
	size_t na;
	if (parse_list(opt, springs ? f->springs_text : f->rollers_text, springs, a, b, &na, err))
		return -1;
	static struct candidate c[MAX_SETS];
	size_t n;
	if (springs) {
		f->extra_pi[0] = cvt_param_find("F_s0");
		f->extra_pi[1] = cvt_param_find("k_s");
		f->nextra = 2;
		for (n = 0; n < na; n++) {
			snprintf(c[n].label, sizeof c[n].label, "%s N, %s N/mm", cvt_num(a[n]).s, cvt_num(b[n]).s);
			c[n].v[0] = a[n];
			c[n].v[1] = b[n];
		}
	} else {
		f->extra_pi[0] = cvt_param_find("m_roller");
		f->nextra = 1;
		n = roller_sets(a, na, (int)f->cs.start.n_rollers, c);
	}
	for (size_t k = 0; k < n; k++)
		c[k].index = (long)k;
	struct parts_ctx pc = { f, x, c, n };
	/* each worker's runs write their residuals into slot 0, which nobody reads */
	struct cvt_pool run = {
		.count = (long)n, .shard_k = 1, .shard_n = 1, .nmetrics = 1, .jobs = f->jobs,
		.point = part_point, .point_ctx = &pc, .row = part_row, .row_ctx = &pc,
	};
	int rc = cvt_pool_run(&run, err);
	f->nextra = 0;
	if (rc == CVT_POOL_ERROR || rc == CVT_POOL_STOPPED)
		return -1;
	f->runs += (long)n;
	qsort(c, n, sizeof *c, by_score);
	printf("%s: %zu set%s, each a run at the fitted values, best by %s:\n",
	       springs ? "springs" : "rollers", n, n == 1 ? "" : "s", residual_name(f));
	for (size_t k = 0; k < n && k < SHOW_SETS; k++) {
		char mean[64] = "";
		if (!springs)
			snprintf(mean, sizeof mean, "mean %.4g g", c[k].v[0]);
		printf("  %-28s %-24s %.10g\n", c[k].label, mean, c[k].score);
	}
	return 0;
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

static const char *residual_name(const struct fit *f)
{
	if (f->ntargets)
		return "target rms (in tolerances)";
	return f->objective == CVT_LOG_OBJ_SHIFT ? "log_shift_rms_rpm" : "rms (in measured spreads)";
}

/* -1, 1: the fitted value is at its lower, upper bound (within 1e-4 of the
 * width: the logistic's u beyond about 9); 0: inside. */
static int at_bound(const struct free_param *fp)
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
		const char *active = at_bound(fp) < 0 ? "  (at the lower bound)"
				     : at_bound(fp) > 0 ? "  (at the upper bound)" : "";
		printf("%-12s %-8s %-14.8g %-14.8g %-12.3g [%s, %s]%s\n", fp->pi->name, fp->pi->unit, fp->start,
		       fp->fit, fp->sigma, lo, hi, active);
	}
}

/* The uncertainty at the optimum, correlations and the identifiability
 * words (doc/MODEL.md "Fitting"). */
static void uncertainty(struct fit *f, gsl_multifit_nlinear_workspace *w, size_t used)
{
	size_t p = f->p;
	gsl_matrix *J = gsl_multifit_nlinear_jac(w);
	const double *u = gsl_multifit_nlinear_position(w)->data;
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
		int pinned = at_bound(&f->fr[j]) != 0;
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

static int fit_main(struct fit *f)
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
	if (run_at(f, x0, r0, &o, &err)) {
		if (o.empty) {
			free(r0);
			free_outcome(&o);
			return cvt_cli_failf(CVT_EXIT_USAGE, "fit: the log %s has nothing the objective needs: %s",
					     f->ntargets ? "(targets)" : f->log.path, err.msg);
		}
		char where[512];
		say_values(f, x0, where, sizeof where);
		free(r0);
		free_outcome(&o);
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
	free_outcome(&o);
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
	int converged = status == GSL_SUCCESS || status == GSL_ENOPROG;
	double ubest[MAX_FREE], xbest[MAX_FREE];
	memcpy(ubest, gsl_multifit_nlinear_position(w)->data, p * sizeof *ubest);
	to_x(f, ubest, xbest);
	for (size_t j = 0; j < p; j++)
		f->fr[j].fit = xbest[j];
	/* the reported residual: the fitted point's own run, as `run --log` computes it */
	double *rb = malloc(f->nres * sizeof *rb);
	f->runs++;
	int bad = !rb || run_at(f, xbest, rb, &o, &err);
	double rms1 = bad ? NAN : o.rms;
	size_t used1 = bad ? 0 : o.used;
	free_outcome(&o);
	free(rb);
	clock_gettime(CLOCK_MONOTONIC, &w1);
	double cpu = cpu_seconds() - t0;

	printf("fit: %s against %s, %zu free parameter%s\n", f->cs.label,
	       f->ntargets ? "targets" : f->log.path, p, p == 1 ? "" : "s");
	uncertainty(f, w, used1 ? used1 : used0);
	char line[256];
	snprintf(line, sizeof line, "%s %.10g -> %.10g", residual_name(f), rms0, rms1);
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
			if (at_bound(&f->fr[j]) < 0)
				printf("; %s is at its lower bound %s", f->fr[j].pi->name, cvt_num(f->fr[j].lo).s);
			else if (at_bound(&f->fr[j]) > 0)
				printf("; %s is at its upper bound %s", f->fr[j].pi->name, cvt_num(f->fr[j].hi).s);
		}
		printf("\n");
	}
	printf("runs %ld (%ld failed), iterations %zu, %s\n", f->runs, f->failed_runs,
	       gsl_multifit_nlinear_niter(w),
	       status == GSL_SUCCESS ? "converged"
	       : status == GSL_ENOPROG ? "converged (no step lowers the residual further)"
				       : "not converged");
	fprintf(stderr, "fit: %ld runs, %zu iterations, %.3f s CPU, %.3f s wall\n", f->runs,
		gsl_multifit_nlinear_niter(w), cpu,
		(double)(w1.tv_sec - w0.tv_sec) + 1e-9 * (double)(w1.tv_nsec - w0.tv_nsec));
	gsl_multifit_nlinear_free(w);
	int rc = cvt_cli_flush_stdout();
	if (!rc && unmet)
		rc = CVT_EXIT_RUNTIME;
	if (bad)
		return cvt_cli_failf(CVT_EXIT_RUNTIME, "fit: the fitted point's run failed: %s", err.msg);
	if (!converged) {
		fprintf(stderr, "cvtbench: fit: did not converge (%s); the best point is printed above\n",
			gsl_strerror(status));
		return CVT_EXIT_RUNTIME;
	}
	for (int k = 0; !rc && k < 2; k++) {
		const char *opt = k ? "--springs" : "--rollers";
		if (!(k ? f->springs_text : f->rollers_text))
			continue;
		if (discrete_parts(f, xbest, opt, &err))
			return cvt_cli_fail(CVT_EXIT_RUNTIME, &err);
		rc = cvt_cli_flush_stdout();
	}
	if (!rc && f->out_path) {
		if (write_fitted(f, line, &err))
			return cvt_cli_fail(CVT_EXIT_RUNTIME, &err);
	}
	return rc;
}

static const struct cvt_command_spec spec = {
	.name = "fit",
	.synopsis = "SCENARIO --free NAME[:LO:HI][,NAME...] (--log FILE [--map CH=COLUMN[:UNIT],...]\n"
		    "[--objective shift|time|both] | --target KEY=VALUE[:TOL]...) [--set NAME=VALUE]...\n"
		    "[--rollers G,...] [--springs F0:K,...] [-o FITTED.scn] [--jobs N] [--run-steps N]",
	.about = "Fits the free parameters of SCENARIO by least squares: to a measured log\n"
		 "(calibration) or to summary targets (design). GSL's trust-region\n"
		 "Levenberg-Marquardt; doc/MODEL.md \"Fitting\".",
	.notes = "Bounds: the parameter's range, narrowed by LO:HI; *F is F times the start value\n"
		 "(m_roller:*0.7:*1.3). Prints start and fitted values, the 1-sigma uncertainty\n"
		 "from the Jacobian at the optimum scaled by the residual variance, the\n"
		 "correlations and identifiability warnings; progress and time on stderr.\n"
		 "Exit status 1 when the fit does not converge (the best point is printed).",
	.operand = "scenario",
	.max_operands = 1,
};

int cvt_cli_fit(int argc, char **argv)
{
	static struct fit f;
	memset(&f, 0, sizeof f);
	f.jobs = 1;
	const struct cvt_opt opts[] = {
		{ "free", 0, CVT_OPT_CALL, "NAME[:LO:HI][,...]", "the parameters to fit, with bounds (LO, HI: a number\n"
		  "or *F, F times the start value); repeatable", &f, add_free },
		CVT_CLI_LOG_OPTIONS(f.log),
		{ "objective", 0, CVT_OPT_STRING, "shift|time|both", "with --log: the shift curve (model minus measured\n"
		  "rpm at the measured speed; default), the mapped channels in\n"
		  "time (each over its measured spread), or both", &f.objective_text, NULL },
		{ "target", 0, CVT_OPT_CALL, "KEY=VALUE[:TOL]", "a summary key to reach, within TOL (default 0.1 %\n"
		  "of VALUE); repeatable; instead of --log", &f, add_target },
		{ "set", 0, CVT_OPT_SET, "NAME=VALUE", "set a parameter first; repeatable", &f.sets, NULL },
		{ "output", 'o', CVT_OPT_STRING, "FITTED.scn", "write a scenario that includes SCENARIO and sets the\n"
		  "fitted values", &f.out_path, NULL },
		{ "rollers", 0, CVT_OPT_STRING, "G,G,...", "after the fit: rank the sets of n_rollers from this\n"
		  "catalogue (g) with at most two sizes, each a real run", &f.rollers_text, NULL },
		{ "springs", 0, CVT_OPT_STRING, "F0:K,...", "after the fit: rank these contra springs (preload N :\n"
		  "rate N/mm), each a real run", &f.springs_text, NULL },
		{ "jobs", 0, CVT_OPT_CALL, "N", "worker processes for the Jacobian's runs (default 1;\n"
		  "the results do not depend on it)", &f, set_jobs },
		{ "run-steps", 0, CVT_OPT_CALL, "N", "each run's step limit: a run past it is a failed\n"
		  "evaluation (default 20 times the start's steps, 10000 at least)", &f, set_run_steps },
		CVT_OPT_END,
	};
	struct cvt_operands args;
	int status = cvt_options_parse(&spec, opts, argc, argv, &args);
	if (status != CVT_OPTIONS_GO)
		return status;
	struct cvt_error err;
	if (!args.n)
		return cvt_cli_failf(CVT_EXIT_USAGE, "fit: needs a SCENARIO (see 'cvtbench fit --help')");
	if (!f.nfree_text)
		return cvt_cli_failf(CVT_EXIT_USAGE, "fit: needs --free NAME[,NAME...]");
	if (!f.log.path && !f.ntargets)
		return cvt_cli_failf(CVT_EXIT_USAGE, "fit: needs --log FILE or --target KEY=VALUE");
	if (f.log.path && f.ntargets)
		return cvt_cli_failf(CVT_EXIT_USAGE, "fit: --log and --target are two objectives: give one");
	if (f.objective_text && !f.log.path)
		return cvt_cli_failf(CVT_EXIT_USAGE, "fit: --objective needs --log");
	if (parse_objective(&f, &err) || resolve_targets(&f, &err))
		return cvt_cli_fail(CVT_EXIT_USAGE, &err);
	f.scenario = args.v[0];
	if (!strcmp(f.scenario, "-") && f.out_path)
		return cvt_cli_failf(CVT_EXIT_USAGE, "fit: -o needs a SCENARIO file to include, not standard input");
	status = cvt_cli_prepare(&f.cs, f.scenario, NULL, &f.sets, 0);
	if (!status)
		status = cvt_cli_log_load(&f.log, &f.cs, &f.sets);
	if (!status && resolve_free(&f, &err))
		status = cvt_cli_fail(CVT_EXIT_USAGE, &err);
	if (!status && (f.rollers_text || f.springs_text)) {
		double a[MAX_CATALOGUE], b[MAX_CATALOGUE];
		size_t n;
		const struct cvt_component *absent = absent_component(cvt_param_find("m_roller"), &f.cs.start);
		if (absent)
			status = cvt_cli_failf(CVT_EXIT_USAGE, "%s: does not apply to this scenario (its model has no %s)",
					       f.rollers_text ? "--rollers" : "--springs", absent->name);
		else if ((f.rollers_text && parse_list("--rollers", f.rollers_text, 0, a, b, &n, &err)) ||
			 (f.springs_text && parse_list("--springs", f.springs_text, 1, a, b, &n, &err)))
			status = cvt_cli_fail(CVT_EXIT_USAGE, &err);
	}
	if (!status)
		status = fit_main(&f);
	if (f.shared)
		munmap(f.shared, f.shared_len);
	free(f.last_r);
	cvt_cli_log_free(&f.log);
	cvt_case_free(&f.cs);
	return status;
}
