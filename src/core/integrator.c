/*
 * The integrator behind include/cvtbench/core/integrator.h.
 *
 * Tolerance: BDF uses rtol / 10 (BDF_TOL_FACTOR): at rtol itself its
 * global error left the energy ledger of a stiff shift law (k_shift = 3,
 * test_mechanical) open by 3.7e-8, at rtol / 10 by 4.4e-9, for ~30 % more
 * steps on the stiff segments only. ERK8 uses tol = rtol^(2/3)
 * (cvt_integrator_erk_tolerance): the pair's error estimator is of order
 * 5, so it overestimates the 8th-order solution's error by orders of
 * magnitude at these step sizes; with this map the global error stays near
 * rtol (default case: 2.2e-7 at rtol 1e-7, 4.5e-9 at 1e-8, 8e-10 at 1e-10).
 *
 * Readings (default case, 1-ms samples: rhs evaluations and instructions
 * of the whole run, against 2902 and 6.1M without readings):
 *   state_fast  DOP853's own extension: 3592 rhs, 12.2M. Its error against
 *               the true solution is ~7x that of a stopped run on the twist
 *               (7.9e-7 against 1.1e-7 of max(|twist|, 0.01)).
 *   state_at    refined where needed (refine): 11721 rhs, 22.7M. Its error
 *               against the true solution is that of a run stopped there
 *               (twist 1.1e-7, twist rate 2.1e-6 against 2.0e-6 of its
 *               0.1 rad/s floor). It differs from such a run by up to ~1e-6
 *               of that floor because a stop can change which step ends
 *               there (a clipped step may pass the error test where the
 *               full one was rejected): the difference of two equally good
 *               solutions, i.e. the local error the tolerance allows.
 *   state_exact a step ending exactly at t: ~11 rhs a call; equal to a
 *               stopped run whenever that run's last step starts where
 *               this one's does.
 *
 * Failures come back in words (cvt_integ_solver_failed) with SUNDIALS' own
 * message, which the error handlers route here instead of to stderr.
 */
#include "cvtbench/core/integrator.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <arkode/arkode_erkstep.h>
#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include "erk_dop853.h"
#include "erk_nvector.h"
#include "integrator_impl.h"

#define BDF_TOL_FACTOR 0.1 /* see Tolerance above */
#define SCREEN_POINTS 4        /* default points inside a step for crossings that come back */
#define SCREEN_MAX 16

/* ---------------------------------------------------------------- errors */

void cvt_integ_error_handler(int code, const char *module, const char *function, char *msg,
			     void *user)
{
	struct cvt_integrator *it = user;
	(void)module;
	if (code < 0)
		snprintf(it->solver_msg, sizeof it->solver_msg, "%s: %s", function, msg);
}

/* A SUNDIALS failure in words: what failed at which time, the likely cause
 * and SUNDIALS' own message; no flag names. */
int cvt_integ_solver_failed(struct cvt_integrator *it, int flag, double t, struct cvt_error *err)
{
	const char *what;
	/* CVODE's and ARKODE's flags share their values for these failures */
	switch (flag) {
	case CV_TOO_MUCH_WORK:
		what = "took too many steps without reaching the next stop (a mode too fast to follow "
		       "with these parameters)";
		break;
	case CV_TOO_MUCH_ACC:
		what = "was asked for more accuracy than the machine's precision allows (rtol too small)";
		break;
	case CV_ERR_FAILURE:
		what = "could not keep the error below the tolerance: the step size fell below the "
		       "machine's resolution (a mode too fast or a discontinuity not located; try a "
		       "larger rtol or check the parameters)";
		break;
	case CV_CONV_FAILURE:
		what = "could not solve the implicit step equations: the Newton iteration failed to "
		       "converge even at the smallest step (a discontinuity not located, or a mode "
		       "too stiff; check the parameters)";
		break;
	case CV_LSETUP_FAIL:
	case CV_LSOLVE_FAIL:
		what = "could not solve the Newton iteration's linear system (a singular Jacobian: "
		       "check the parameters)";
		break;
	case CV_RHSFUNC_FAIL:
	case CV_UNREC_RHSFUNC_ERR:
		what = "stopped because the model's equations could not be evaluated";
		break;
	case CV_FIRST_RHSFUNC_ERR:
		what = "could not evaluate the model's equations at the start of the segment";
		break;
	case CV_REPTD_RHSFUNC_ERR:
		what = "kept failing to evaluate the model's equations even with smaller steps";
		break;
	case CV_RTFUNC_FAIL:
		what = "stopped because the event functions could not be evaluated";
		break;
	case CV_MEM_FAIL:
		what = "ran out of memory";
		break;
	case CV_TOO_CLOSE:
		what = "was asked to stop too close to the current time";
		break;
	case CV_ILL_INPUT:
		what = "was given an invalid input (a bad tolerance, stop time or state)";
		break;
	default:
		what = "failed";
		break;
	}
	const char *sep = it->solver_msg[0] ? "; SUNDIALS: " : "";
	if (flag == CV_RHSFUNC_FAIL || flag == CV_UNREC_RHSFUNC_ERR || flag == CV_REPTD_RHSFUNC_ERR ||
	    flag == CV_FIRST_RHSFUNC_ERR)
		return cvt_error_set(err, "the solver %s at t = %.9g s (the last good step ends at t = %.9g s%s%s)",
				     what, it->rhs_fail_t, t, sep, it->solver_msg);
	return cvt_error_set(err, "the solver %s at t = %.9g s%s%s%s", what, t,
			     it->solver_msg[0] ? " (SUNDIALS: " : "", it->solver_msg, it->solver_msg[0] ? ")" : "");
}

/* ------------------------------------------------------------ callbacks */

int cvt_integ_weights(N_Vector yv, N_Vector wv, void *user)
{
	const struct cvt_integrator *it = user;
	const double *y = N_VGetArrayPointer(yv);
	double *w = N_VGetArrayPointer(wv);
	/* ERKStep's vectors hold only the first nsolve components; its RMS
	 * norm over them, scaled by sqrt(nsolve / n), is the RMS over the
	 * whole state with the quadratures' errors left out: the norm the
	 * tolerance map (cvt_integrator_erk_tolerance) was measured with.
	 * A tally (abs_floor infinite: counted beside the ledger, no term of
	 * the motion's or the balance's) leaves ERKStep's count, so the
	 * explicit steps are those of the run without it; CVODE's vectors
	 * are whole, and there it is weighed as a ledger term of 1 J (a zero
	 * weight broke the Newton iteration's difference quotients) */
	int n = (int)N_VGetLength(yv);
	double scale = n < it->n ? it->quad_norm_scale : 1;
	for (int k = 0; k < n; k++)
		w[k] = scale / (it->tol * (fabs(y[k]) + (isinf(it->abs_floor[k]) ? 1 : it->abs_floor[k])));
	return 0;
}

double cvt_integrator_erk_tolerance(double rtol)
{
	return pow(rtol, 2.0 / 3.0);
}

/* ------------------------------------------------------ create and free */

static double *alloc_doubles(size_t count)
{
	return calloc(count ? count : 1, sizeof(double));
}

int cvt_integrator_create(struct cvt_integrator **out, int n, int nquad, cvt_rhs_fn rhs, void *user,
			  struct cvt_error *err)
{
	*out = NULL;
	if (n < 1 || !rhs)
		return cvt_error_set(err, "integrator needs a state of at least one component and a right-hand side");
	if (nquad < 0 || nquad >= n)
		return cvt_error_set(err, "integrator: %d quadratures of %d components leave none to solve for",
				     nquad, n);
	struct cvt_integrator *it = calloc(1, sizeof *it);
	if (!it)
		return cvt_error_set(err, "out of memory");
	it->n = n;
	it->nsolve = n - nquad;
	it->quad_norm_scale = sqrt((double)it->nsolve / n);
	for (int s = 0; s < NS; s++)
		if (cvt_dop853_a[NS][s] != 0)
			it->weighted[it->nweighted++] = s;
	it->rhs = rhs;
	it->user = user;
	it->tstop_set = NAN;
	it->screen_points = SCREEN_POINTS;
	if (SUNContext_Create(NULL, &it->sunctx)) {
		free(it);
		return cvt_error_set(err, "solver failed: cannot create a SUNDIALS context");
	}
	/* one block for every per-component array */
	size_t blocks = 6 + NS_DENSE + 7 + NS + 2 + (size_t)(TAYLOR_MAX + 1) + NS_DENSE +
			(MAX_SUB + 1) + 7 * MAX_SUB + CVT_DOP853_DENSE_ROWS;
	double *mem = alloc_doubles(blocks * (size_t)n);
	it->yv = N_VNew_Serial(n, it->sunctx);
	it->ev = cvt_nvector_new(it->nsolve, n, it->sunctx);
	it->dky = N_VNew_Serial(n, it->sunctx);
	if (!mem || !it->yv || !it->ev || !it->dky) {
		free(mem);
		cvt_integrator_free(it);
		return cvt_error_set(err, "out of memory");
	}
	double *p = mem;
	it->abs_floor = p, p += n;
	it->y_prev = p, p += n;
	it->y = p, p += n;
	it->f_prev = p, p += n;
	it->f = p, p += n;
	it->ywork = p, p += n;
	for (int k = 0; k < NS_DENSE; k++)
		it->stage[k] = it->stage_own[k] = p, p += n;
	it->dense = p, p += 7 * n;
	for (int k = 0; k < NS; k++)
		it->restage[k] = p, p += n;
	it->ywork2 = p, p += n;
	for (int k = 0; k < NS_DENSE; k++)
		it->substage[k] = p, p += n;
	for (int k = 0; k <= MAX_SUB; k++)
		it->sub_y0[k] = p, p += n;
	for (int k = 0; k < MAX_SUB; k++)
		it->sub_dense[k] = p, p += 7 * n;
	for (int k = 0; k < CVT_DOP853_DENSE_ROWS; k++)
		it->dense_rows[k] = p, p += n;
	p += n; /* spare */
	it->taylor_heap = p;
	if (N_VEnableFusedOps_Serial(it->yv, SUNTRUE)) {
		free(mem);
		it->abs_floor = NULL;
		cvt_integrator_free(it);
		return cvt_error_set(err, "out of memory");
	}
	*out = it;
	return 0;
}

void cvt_integ_count_erk(struct cvt_integrator *it)
{
	long nst = 0, nfe = 0;
	if (!it->erk)
		return;
	if (ERKStepGetNumSteps(it->erk, &nst) == 0)
		it->steps_before += nst;
	if (ERKStepGetNumRhsEvals(it->erk, &nfe) == 0)
		it->rhs_before += nfe;
}

void cvt_integ_count_cvode(struct cvt_integrator *it)
{
	long nst = 0, nfe = 0, nfels = 0;
	if (!it->cvode)
		return;
	if (CVodeGetNumSteps(it->cvode, &nst) == 0)
		it->steps_before += nst;
	if (CVodeGetNumRhsEvals(it->cvode, &nfe) == 0)
		it->rhs_before += nfe;
	if (CVodeGetNumLinRhsEvals(it->cvode, &nfels) == 0)
		it->rhs_before += nfels;
}

void cvt_integrator_free(struct cvt_integrator *it)
{
	if (!it)
		return;
	if (it->erk)
		ERKStepFree(&it->erk);
	if (it->table)
		ARKodeButcherTable_Free(it->table);
	if (it->cvode)
		CVodeFree(&it->cvode);
	if (it->ls)
		SUNLinSolFree(it->ls);
	if (it->jac)
		SUNMatDestroy(it->jac);
	if (it->yv)
		N_VDestroy(it->yv);
	if (it->ev)
		N_VDestroy(it->ev);
	if (it->dky)
		N_VDestroy(it->dky);
	free(it->abs_floor); /* the start of the per-component block */
	free(it->dir);
	free(it->ref);
	free(it->g); /* the block of every per-event array but dir and ref */
	SUNContext_Free(&it->sunctx);
	free(it);
}

/* --------------------------------------------------------------- start */

int cvt_integrator_start(struct cvt_integrator *it, enum cvt_method method, double t0,
			 const double *y0, double rtol, const double *abs_floor, int nroots,
			 cvt_roots_fn roots, const int *dir, struct cvt_error *err)
{
	int n = it->n;
	if (!(rtol > 0) || !isfinite(t0) || nroots < 0 || (nroots && (!roots || !dir)))
		return cvt_error_set(err, "integrator: bad segment (rtol %g, %d events)", rtol, nroots);
	for (int k = 0; k < n; k++)
		if (!isfinite(y0[k]) || !(abs_floor[k] >= 0))
			return cvt_error_set(err, "the state is not finite at t = %.9g s (component %d)", t0, k);
	if (nroots > it->roots_cap) {
		int *nd = realloc(it->dir, (size_t)nroots * sizeof *nd);
		if (nd)
			it->dir = nd;
		int *nr = realloc(it->ref, (size_t)nroots * sizeof *nr);
		if (nr)
			it->ref = nr;
		double *ng = realloc(it->g, 15 * (size_t)nroots * sizeof *ng);
		if (ng) {
			double **slots[] = { &it->g, &it->g2, &it->t_found, &it->g_ahead, &it->g_behind,
					     &it->br_a, &it->br_ga, &it->br_b, &it->br_gb, &it->slope_end,
					     &it->slope_start, &it->g3_prev, &it->g_end, &it->turn_u };
			for (size_t k = 0; k < sizeof slots / sizeof slots[0]; k++)
				*slots[k] = ng + k * (size_t)nroots; /* turn_u: the last two */
		}
		if (!nd || !nr || !ng)
			return cvt_error_set(err, "out of memory");
		it->roots_cap = nroots;
	}
	if (it->started && it->method != method) {
		/* the other solver's work stays counted */
		if (it->method == CVT_METHOD_ERK8) {
			cvt_integ_count_erk(it);
			ERKStepFree(&it->erk);
		} else {
			cvt_integ_count_cvode(it);
			CVodeFree(&it->cvode);
			SUNLinSolFree(it->ls);
			SUNMatDestroy(it->jac);
			it->ls = NULL;
			it->jac = NULL;
		}
	}
	it->method = method;
	it->rtol = rtol;
	it->tol = method == CVT_METHOD_ERK8 ? cvt_integrator_erk_tolerance(rtol) : BDF_TOL_FACTOR * rtol;
	memcpy(it->abs_floor, abs_floor, (size_t)n * sizeof *abs_floor);
	int tallies = 0;
	for (int k = it->nsolve; k < n; k++)
		tallies += isinf(abs_floor[k]) != 0;
	it->quad_norm_scale = sqrt((double)it->nsolve / (n - tallies));
	it->nroots = nroots;
	it->roots = roots;
	if (nroots)
		memcpy(it->dir, dir, (size_t)nroots * sizeof *dir);
	it->t_prev = it->t = t0;
	memcpy(it->y, y0, (size_t)n * sizeof *y0);
	memcpy(it->y_prev, y0, (size_t)n * sizeof *y0);
	if (method == CVT_METHOD_ERK8) {
		memcpy(N_VGetArrayPointer(it->ev), y0, (size_t)n * sizeof *y0); /* it has the room */
	} else {
		memcpy(N_VGetArrayPointer(it->yv), y0, (size_t)n * sizeof *y0);
	}
	it->f_ok = it->f_prev_ok = 0;
	it->dense_ok = 0;
	it->refined_ok = 0;
	it->stages_ok = 0;
	it->taylor_ok = 0;
	it->tstop_set = TSTOP_UNKNOWN;
	it->resync = 0;
	it->slope_ok = it->hist_ok = 0;
	it->g_end_ok = 0;
	it->deferred = 0;
	it->solver_msg[0] = '\0';
	it->started = 1;
	if (method == CVT_METHOD_ERK8) {
		if (cvt_integ_start_erk(it, t0, err))
			return -1;
		if (nroots) {
			/* an event sitting at t0 (g = 0) does not fire: its reference
			 * sign is the first nonzero value after t0 */
			if (it->roots(t0, y0, it->g, it->user) < 0)
				return cvt_error_set(err, "the event functions could not be evaluated at t = %.9g s", t0);
			for (int k = 0; k < nroots; k++)
				it->ref[k] = sign_of(it->g[k]);
			cvt_integ_keep_g_end(it);
		}
		return 0;
	}
	return cvt_integ_start_bdf(it, t0, err);
}

/* Gives the solver the stop time if it changed (none: out of reach, as
 * neither solver here can clear one). */
int cvt_integ_set_stop(struct cvt_integrator *it, void *mem, cvt_integ_set_stop_fn set,
		       double tstop, struct cvt_error *err)
{
	if (isfinite(tstop) && tstop != it->tstop_set) {
		if (!(tstop > it->t))
			return cvt_error_set(err, "integrator: stop time %.17g s is not after t = %.17g s", tstop, it->t);
		CHECK(it, set(mem, tstop), err);
		it->tstop_set = tstop;
	} else if (!isfinite(tstop) && !isnan(it->tstop_set)) {
		CHECK(it, set(mem, 1e300), err);
		it->tstop_set = NAN;
	}
	return 0;
}

int cvt_integ_not_finite(double tret, struct cvt_error *err)
{
	return cvt_error_set(err, "the solver failed at t = %.9g s: the state is not finite "
			     "(a mode too fast to follow; check the parameters)", tret);
}

/* The solver's step to tret (its output, the first n components, in out)
 * becomes the last step. */
int cvt_integ_accept_step(struct cvt_integrator *it, N_Vector out, int n, double tret,
			  struct cvt_error *err)
{
	const double *yv = N_VGetArrayPointer(out);
	if (!(tret > it->t))
		/* CVODE goes on with steps that no longer move t (a right-hand
		 * side that keeps failing in a recoverable way drives h down) */
		return cvt_error_set(err, "the solver made no progress at t = %.9g s: the step size fell below "
				     "the machine's resolution (the model's equations keep failing there, or a "
				     "mode too fast to follow; check the parameters)", it->t);
	for (int k = 0; k < n; k++)
		if (!isfinite(yv[k]))
			return cvt_integ_not_finite(tret, err);
	double *swap = it->y_prev;
	it->y_prev = it->y, it->y = swap;
	swap = it->f_prev;
	it->f_prev = it->f, it->f = swap;
	it->f_prev_ok = it->f_ok;
	it->f_ok = 0;
	it->t_prev = it->t;
	it->t = tret;
	memcpy(it->y, yv, (size_t)n * sizeof *yv);
	it->dense_ok = 0;
	it->refined_ok = 0;
	it->taylor_ok = 0;
	return 0;
}

/* ---------------------------------------------------------- the rest */

int cvt_integrator_step(struct cvt_integrator *it, double tstop, int *found, struct cvt_error *err)
{
	if (!it->started)
		return cvt_error_set(err, "integrator: step before start");
	if (it->nroots)
		memset(found, 0, (size_t)it->nroots * sizeof *found);
	it->solver_msg[0] = '\0';
	int r = it->method == CVT_METHOD_ERK8 ? cvt_integ_erk_step(it, tstop, found, err) :
		cvt_integ_bdf_step(it, tstop, found, err);
	if (r >= 0 && it->deferred) {
		/* an evaluation for the continuous extension, an event or a
		 * derivative failed since the last step */
		it->deferred = 0;
		return cvt_error_set(err, "the model's equations could not be evaluated at t = %.9g s "
				     "(while reading the solution inside the last step)", it->deferred_t);
	}
	return r;
}

int cvt_integrator_step_past(struct cvt_integrator *it, const int *found)
{
	if (it->method != CVT_METHOD_ERK8)
		return -1;
	for (int k = 0; k < it->nroots; k++)
		if (found[k])
			it->dir[k] = -found[k];
	return 0;
}

void cvt_integrator_set_screening(struct cvt_integrator *it, int points)
{
	it->screen_points = points < 0 ? 0 : points > SCREEN_MAX ? SCREEN_MAX : points;
}

double cvt_integrator_time(const struct cvt_integrator *it) { return it->t; }
const double *cvt_integrator_state(const struct cvt_integrator *it) { return it->y; }
double cvt_integrator_step_start(const struct cvt_integrator *it) { return it->t_prev; }
const double *cvt_integrator_start_state(const struct cvt_integrator *it) { return it->y_prev; }

const double *cvt_integrator_start_derivative(const struct cvt_integrator *it)
{
	return cvt_integ_f_start((struct cvt_integrator *)it);
}

const double *cvt_integrator_derivative(const struct cvt_integrator *it)
{
	return cvt_integ_f_end((struct cvt_integrator *)it);
}

enum reading { READ_ACCURATE, READ_FAST, READ_EXACT };

static void read_state(struct cvt_integrator *it, double t, double *y, int ncomp, enum reading how)
{
	if (ncomp > it->n)
		ncomp = it->n;
	if (t >= it->t || it->t == it->t_prev) {
		memcpy(y, it->y, (size_t)ncomp * sizeof *y);
		return;
	}
	if (t <= it->t_prev) {
		memcpy(y, it->y_prev, (size_t)ncomp * sizeof *y);
		return;
	}
	if (it->method == CVT_METHOD_ERK8) {
		if (how == READ_FAST) {
			cvt_integ_dense_eval(it, t, y, ncomp);
		} else if (how == READ_EXACT) {
			cvt_integ_restep(it, t, it->ywork2);
			memcpy(y, it->ywork2, (size_t)ncomp * sizeof *y);
		} else {
			cvt_integ_refined_eval(it, t, y, ncomp);
		}
		return;
	}
	if (!it->taylor_ok)
		cvt_integ_build_taylor(it);
	double s = t - it->taylor_tn;
	int q = it->taylor_q, n = it->n;
	for (int m = 0; m < ncomp; m++) {
		double v = it->taylor_heap[q * n + m];
		for (int k = q - 1; k >= 0; k--)
			v = v * s + it->taylor_heap[k * n + m];
		y[m] = v;
	}
}

void cvt_integrator_state_at(struct cvt_integrator *it, double t, double *y, int ncomp)
{
	read_state(it, t, y, ncomp, READ_ACCURATE);
}

void cvt_integrator_state_fast(struct cvt_integrator *it, double t, double *y, int ncomp)
{
	read_state(it, t, y, ncomp, READ_FAST);
}

void cvt_integrator_state_exact(struct cvt_integrator *it, double t, double *y, int ncomp)
{
	read_state(it, t, y, ncomp, READ_EXACT);
}

long cvt_integrator_steps(const struct cvt_integrator *it)
{
	long nst = 0;
	if (it->erk && ERKStepGetNumSteps(it->erk, &nst) < 0)
		nst = 0;
	if (it->cvode && CVodeGetNumSteps(it->cvode, &nst) < 0)
		nst = 0;
	return it->steps_before + nst;
}

int cvt_integrator_own_eval(const struct cvt_integrator *it)
{
	return it->in_own;
}

long cvt_integrator_rhs_evals(const struct cvt_integrator *it)
{
	long nfe = 0, nfels = 0;
	if (it->erk && ERKStepGetNumRhsEvals(it->erk, &nfe) < 0)
		nfe = 0;
	if (it->cvode) {
		if (CVodeGetNumRhsEvals(it->cvode, &nfe) < 0)
			nfe = 0;
		if (CVodeGetNumLinRhsEvals(it->cvode, &nfels) < 0)
			nfels = 0;
	}
	return it->rhs_before + nfe + nfels + it->own_evals;
}
