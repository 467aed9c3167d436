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
 *
 * This file is the command: its options, the free parameters and targets
 * checked against the tables; the runs, the solver, the report and the
 * discrete parts are the rooms of cli_fit_impl.h.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <sys/mman.h>

#include "cli_fit_impl.h"
#include "cvtbench/cli/cli.h"
#include "cvtbench/core/components.h"
#include "cvtbench/core/numfmt.h"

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
		else if ((f.rollers_text &&
			  cvt_cli_fit_parse_list("--rollers", f.rollers_text, 0, a, b, &n, &err)) ||
			 (f.springs_text && cvt_cli_fit_parse_list("--springs", f.springs_text, 1, a, b, &n, &err)))
			status = cvt_cli_fail(CVT_EXIT_USAGE, &err);
	}
	if (!status)
		status = cvt_cli_fit_main(&f);
	if (f.shared)
		munmap(f.shared, f.shared_len);
	free(f.last_r);
	cvt_cli_log_free(&f.log);
	cvt_case_free(&f.cs);
	return status;
}
