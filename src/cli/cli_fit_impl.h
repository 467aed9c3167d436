/*
 * What the rooms of `cvtbench fit` share (src/cli): cli_fit.c (the
 * command: its options, the free parameters and targets resolved),
 * cli_fit_run.c (one run of the case at a point), cli_fit_solve.c (GSL's
 * solver, its callbacks, the Jacobian's runs on the pool and the fit's
 * course), cli_fit_report.c (the table, the uncertainty and
 * identifiability, the fitted scenario), cli_fit_parts.c (the discrete
 * parts ranked after the fit). Not an interface: the command is
 * cvt_cli_fit (cvtbench/cli/cli.h).
 */
#ifndef CVTBENCH_CLI_FIT_IMPL_H
#define CVTBENCH_CLI_FIT_IMPL_H

#include <gsl/gsl_multifit_nlinear.h>

#include "cvtbench/analysis/summary.h"
#include "cvtbench/cli/log_options.h"
#include "cvtbench/cli/options.h"
#include "cvtbench/core/params.h"
#include "cvtbench/process/case.h"
#include "cvtbench/process/logscore.h"

#define MAX_FREE 16
#define MAX_TARGETS 16
#define MAX_CATALOGUE 32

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
	int jacobian_failed; /* a slope could not be estimated (fn_df): never converged, */
	size_t failed_iter;  /* in this iteration */
	int have_jacobian;   /* fn_df made one, at jacobian_u (the report's uncertainty) */
	double jacobian_u[MAX_FREE];
	/* each run's step limit: --run-steps, else RUN_STEPS_FACTOR times the
	 * start's steps (at least RUN_STEPS_MIN), set once the start has run */
	long step_limit, steps_given;
	struct cvt_error last_fail;
	int iter;
};

struct outcome {
	double rms;              /* the reported residual (log_shift_rms_rpm, ...) */
	size_t used;             /* residual entries counted */
	struct cvt_log_score score;
	struct cvt_summary summary;
	int have_score;
	int empty;               /* the run worked, but nothing to hold it against */
	long steps;              /* the run's steps */
};

/* cli_fit_run.c: runs the case at x (user units), residuals into r
 * (f->nres). 0, or -1 with err; free o with cvt_cli_fit_outcome_free on
 * every path. The point's values as "NAME = VALUE UNIT, ...". */
int cvt_cli_fit_run(struct fit *f, const double *x, double *r, struct outcome *o, struct cvt_error *err);
void cvt_cli_fit_outcome_free(struct outcome *o);
void cvt_cli_fit_say_values(const struct fit *f, const double *x, char *buf, size_t size);

/* cli_fit_solve.c: the fit from the start's run to the report; an exit
 * status. */
int cvt_cli_fit_main(struct fit *f);

/* cli_fit_report.c: the reported residual's name; -1, 1: the fitted
 * value at its lower, upper bound, 0 inside; the table, uncertainty and
 * identifiability at the optimum (used: residual entries counted); the
 * fitted scenario written to f->out_path. */
const char *cvt_cli_fit_residual_name(const struct fit *f);
int cvt_cli_fit_at_bound(const struct free_param *fp);
void cvt_cli_fit_uncertainty(struct fit *f, gsl_multifit_nlinear_workspace *w, size_t used);
int cvt_cli_fit_write(const struct fit *f, const char *residual_line, struct cvt_error *err);

/* cli_fit_parts.c: a list of numbers ("8,9,10") or of pairs
 * ("600:15,700:18") of option opt; the sets of --rollers or --springs
 * (opt) ranked, each a run at the fitted values x. */
int cvt_cli_fit_parse_list(const char *opt, const char *text, int pairs, double *a, double *b, size_t *n,
			   struct cvt_error *err);
int cvt_cli_fit_parts(struct fit *f, const double *x, const char *opt, struct cvt_error *err);

#endif
