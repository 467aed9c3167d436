/*
 * The integrator behind include/cvtbench/core/integrator.h.
 *
 * ERK8: ARKODE ERKStep takes the steps with DOP853 (erk_dop853.h) given as
 * a user Butcher table of 13 stages: the 12 of the 8th-order step and a
 * 13th at c = 1 whose row is b, i.e. the new solution. SUNDIALS 6.4.1's
 * ERKStep takes the last stage's derivative as f at the end of the step
 * whenever that stage sits at c = 1, without checking that its row is b;
 * with a table where it is not (DOP853's 12 stages alone, Fehlberg 13_7_8)
 * the next step starts from a wrong derivative. The 13th stage makes the
 * assumption true and costs nothing: its derivative is the next step's
 * first stage.
 *
 * Measured on the study's default case (21 s, 10 states, rtol 1e-8, a
 * throwaway driver of model.c through this interface; error = worst
 * component at t_end relative to max(|y|, floor) against ERK8 at rtol
 * 1e-14; instructions by callgrind for the whole process, of which ~0.7M
 * are start-up):
 *   DOP853 + the 13th stage  228 steps  2902 rhs  4.5e-9   6.1M instructions
 *   DOP853, 12 stages        848 steps 10119 rhs  3.1e-6   (the bug above)
 *   Fehlberg 13_7_8 + stage  203 steps  2701 rhs  1.0e-6   (tol as mapped here;
 *                            290 steps  3806 rhs  9.7e-9   at rtol 1e-10)
 *   Fehlberg 13_7_8          478 steps  6586 rhs  1.2e-6
 *   CVODE BDF (for scale)   1986 steps  2604 rhs  1.5e-6
 * DOP853 is the cheapest for the accuracy and has a 7th-order continuous
 * extension of its own; Verner's 8(7) pair was not tried. ARKODE's other
 * step-size controllers took as many or more steps for the same error.
 * NVECTOR_SERIAL's linear combinations were 62% of a run's instructions
 * (12.6M in all); the small vector of erk_nvector.c brings the run to 6.1M.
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
 * The step's stages: ERKStep does not expose them, but it evaluates them
 * through erk_rhs in order, so the last twelve evaluations of an accepted
 * step are its stages 1..12 (checked by their times: take_stages), and a
 * continuous extension costs only DOP853's three extra stages. Steps that
 * are not read pay nothing.
 *
 * Quadratures (the energy ledger: integrals f never reads) stay out of
 * ERKStep's vectors: each accepted step adds h sum_s b_s k_s of its own
 * stages (step_quadratures), which is what ERKStep would have computed for
 * them, and their errors stay out of the error test (weights). On the
 * default case (4 states and 6 ledger terms) ERKStep's linear combinations
 * shrink from three blocks of four values to one, and the run takes 219
 * steps instead of 231 with the same accuracy against the reference table
 * (worst key 6.2e-10 against 5.6e-10; energy residual 4.1e-12).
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
 * Failures come back in words (solver_failed) with SUNDIALS' own message,
 * which the error handlers route here instead of to stderr.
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
/* what state_at aims at, relative to max(|y|, floor): a quarter of the
 * contract's 1e-7, as the check is made at one point of the step */
#define DENSE_TARGET 2.5e-8

/* ---------------------------------------------------------------- errors */

void error_handler(int code, const char *module, const char *function, char *msg, void *user)
{
	struct cvt_integrator *it = user;
	(void)module;
	if (code < 0)
		snprintf(it->solver_msg, sizeof it->solver_msg, "%s: %s", function, msg);
}

/* A SUNDIALS failure in words: what failed at which time, the likely cause
 * and SUNDIALS' own message; no flag names. */
int solver_failed(struct cvt_integrator *it, int flag, double t, struct cvt_error *err)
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

/* ERKStep's right-hand side: its vectors are erk_nvector.h's, of nsolve
 * values with room for all n. f reads no quadrature (whatever the room
 * past nsolve holds in y) and writes the whole derivative into dy, where
 * ERKStep sees its part and the ring keeps the rest (take_stages). */
static int erk_rhs(sunrealtype t, N_Vector yv, N_Vector dyv, void *user)
{
	struct cvt_integrator *it = user;
	double *dy = cvt_nvector_data(dyv);
	int bad = it->rhs(t, cvt_nvector_data(yv), dy, it->user);
	if (bad)
		it->rhs_fail_t = t;
	it->ring[it->ring_pos] = dy;
	it->ring_t[it->ring_pos] = t;
	it->ring_pos = (it->ring_pos + 1) % RING;
	return bad;
}

int weights(N_Vector yv, N_Vector wv, void *user)
{
	const struct cvt_integrator *it = user;
	const double *y = N_VGetArrayPointer(yv);
	double *w = N_VGetArrayPointer(wv);
	/* ERKStep's vectors hold only the first nsolve components; its RMS
	 * norm over them, scaled by sqrt(nsolve / n), is the RMS over the
	 * whole state with the quadratures' errors left out: the norm the
	 * tolerance map (cvt_integrator_erk_tolerance) was measured with */
	int n = (int)N_VGetLength(yv);
	double scale = n < it->n ? it->quad_norm_scale : 1;
	for (int k = 0; k < n; k++)
		w[k] = scale / (it->tol * (fabs(y[k]) + it->abs_floor[k]));
	return 0;
}

/* An evaluation of f made here (not by a solver). */
static int own_rhs(struct cvt_integrator *it, double t, const double *y, double *dy)
{
	it->own_evals++;
	int bad = it->rhs(t, y, dy, it->user);
	if (bad)
		it->rhs_fail_t = t;
	if (bad && !it->deferred) {
		it->deferred = 1;
		it->deferred_t = t;
	}
	return bad;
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

static void count_erk(struct cvt_integrator *it)
{
	long nst = 0, nfe = 0;
	if (!it->erk)
		return;
	if (ERKStepGetNumSteps(it->erk, &nst) == 0)
		it->steps_before += nst;
	if (ERKStepGetNumRhsEvals(it->erk, &nfe) == 0)
		it->rhs_before += nfe;
}

void count_cvode(struct cvt_integrator *it)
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

static int make_table(struct cvt_integrator *it, struct cvt_error *err)
{
	double A[NS_FSAL * NS_FSAL], b[NS_FSAL], d[NS_FSAL], c[NS_FSAL];
	memset(A, 0, sizeof A);
	for (int i = 0; i < NS_FSAL; i++) {
		c[i] = cvt_dop853_c[i];
		for (int j = 0; j < i; j++)
			A[i * NS_FSAL + j] = cvt_dop853_a[i][j];
	}
	for (int j = 0; j < NS_FSAL; j++) {
		b[j] = cvt_dop853_a[NS][j];
		d[j] = j < NS ? b[j] - cvt_dop853_e5[j] : 0;
	}
	it->table = ARKodeButcherTable_Create(NS_FSAL, 8, 5, c, A, b, d);
	if (!it->table)
		return cvt_error_set(err, "solver failed: out of memory");
	return 0;
}

static int start_erk(struct cvt_integrator *it, double t0, struct cvt_error *err)
{
	if (!it->erk) {
		if (!it->table && make_table(it, err))
			return -1;
		it->erk = ERKStepCreate(erk_rhs, t0, it->ev, it->sunctx);
		if (!it->erk)
			return cvt_error_set(err, "solver failed: out of memory");
		CHECK(it, ERKStepSetErrHandlerFn(it->erk, error_handler, it), err);
		CHECK(it, ERKStepSetUserData(it->erk, it), err);
		CHECK(it, ERKStepSetTable(it->erk, it->table), err);
		CHECK(it, ERKStepSetMaxNumSteps(it->erk, -1), err);
	} else {
		count_erk(it);
		CHECK(it, ERKStepReInit(it->erk, erk_rhs, t0, it->ev), err);
	}
	CHECK(it, ERKStepWFtolerances(it->erk, weights), err);
	CHECK(it, ERKStepSetInitStep(it->erk, INITIAL_STEP), err);
	return 0;
}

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
		double *ng = realloc(it->g, 12 * (size_t)nroots * sizeof *ng);
		if (ng) {
			double **slots[] = { &it->g, &it->g2, &it->t_found, &it->g_ahead, &it->g_behind,
					     &it->br_a, &it->br_ga, &it->br_b, &it->br_gb, &it->slope_end,
					     &it->slope_start, &it->g3_prev };
			for (size_t k = 0; k < sizeof slots / sizeof slots[0]; k++)
				*slots[k] = ng + k * (size_t)nroots;
		}
		if (!nd || !nr || !ng)
			return cvt_error_set(err, "out of memory");
		it->roots_cap = nroots;
	}
	if (it->started && it->method != method) {
		/* the other solver's work stays counted */
		if (it->method == CVT_METHOD_ERK8) {
			count_erk(it);
			ERKStepFree(&it->erk);
		} else {
			count_cvode(it);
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
	it->tstop_set = NAN;
	it->resync = 0;
	it->slope_ok = it->hist_ok = 0;
	it->deferred = 0;
	it->solver_msg[0] = '\0';
	it->started = 1;
	if (method == CVT_METHOD_ERK8) {
		if (start_erk(it, t0, err))
			return -1;
		if (nroots) {
			/* an event sitting at t0 (g = 0) does not fire: its reference
			 * sign is the first nonzero value after t0 */
			if (it->roots(t0, y0, it->g, it->user) < 0)
				return cvt_error_set(err, "the event functions could not be evaluated at t = %.9g s", t0);
			for (int k = 0; k < nroots; k++)
				it->ref[k] = sign_of(it->g[k]);
		}
		return 0;
	}
	return start_bdf(it, t0, err);
}

/* --------------------------------------------------------- ERK helpers */

/* f at the start and at the end of the last step, computed on demand. */
const double *f_start(struct cvt_integrator *it)
{
	if (!it->f_prev_ok) {
		own_rhs(it, it->t_prev, it->y_prev, it->f_prev);
		it->f_prev_ok = 1;
	}
	return it->f_prev;
}

const double *f_end(struct cvt_integrator *it)
{
	if (!it->f_ok) {
		own_rhs(it, it->t, it->y, it->f);
		it->f_ok = 1;
	}
	return it->f;
}

/* z = y0 + h sum_{j < s} a[s][j] k_j */
static void stage_state(const struct cvt_integrator *it, int s, const double *y0, double h,
			double *const *k, double *z)
{
	const double *a = cvt_dop853_a[s];
	int n = it->n;
	for (int m = 0; m < n; m++)
		z[m] = 0;
	for (int j = 0; j < s; j++) {
		if (a[j] == 0) /* DOP853 is a third zeros */
			continue;
		const double *restrict kj = k[j];
		double *restrict zz = z, aj = a[j];
		for (int m = 0; m < n; m++)
			zz[m] += aj * kj[m];
	}
	for (int m = 0; m < n; m++)
		z[m] = y0[m] + h * z[m];
}

/* Stages 1..11 of a step of length h from (t0, y0), k[0] = f there; the
 * new solution into ynew (if not NULL). */
static void stages_from(struct cvt_integrator *it, double t0, const double *y0, double h,
			double *const *k, double *ynew)
{
	for (int s = 1; s < NS; s++) {
		stage_state(it, s, y0, h, k, it->ywork);
		own_rhs(it, t0 + cvt_dop853_c[s] * h, it->ywork, k[s]);
	}
	if (ynew)
		stage_state(it, NS, y0, h, k, ynew); /* row 12 is b */
}

/*
 * ERKStep evaluates stages 1..12 of a step in order, the accepted attempt's
 * last, each into its own vector F[s] (whose room past nsolve holds the
 * quadratures' rates: erk_rhs), which it leaves alone until its next step;
 * so the ring's last 12 entries are the step's stages if their times are
 * t_prev + c_s h, and stage[1..12] point at them (no copy): then the
 * quadratures need no evaluation and the continuous extension only its
 * three own stages.
 * Anything else (a future ERKStep that orders its work differently) finds
 * the times wrong and the stages are computed again into stage_own.
 */
static void take_stages(struct cvt_integrator *it, double h)
{
	double tol = 1e-13 * (fabs(it->t_prev) + fabs(h));
	it->stages_ok = 0;
	for (int s = 1; s <= NS; s++)
		it->stage[s] = it->stage_own[s];
	for (int s = NS; s >= 1; s--) {
		int idx = ((it->ring_pos - 1 - (NS - s)) % RING + RING) % RING;
		if (!(fabs(it->ring_t[idx] - (it->t_prev + cvt_dop853_c[s] * h)) <= tol))
			return;
	}
	for (int s = 1; s <= NS; s++)
		it->stage[s] = it->ring[((it->ring_pos - 1 - (NS - s)) % RING + RING) % RING];
	/* stage 12 is f at the new solution */
	memcpy(it->f, it->stage[NS], (size_t)it->n * sizeof(double));
	it->f_ok = 1;
	it->stages_ok = 1;
}

/*
 * DOP853's continuous extension of the step (t0, y0) -> (t0 + h, y1) with
 * k[0..12] known: its three own stages, then the coefficients d[7 m + r]
 * of component m.
 */
static void dense_coefficients(struct cvt_integrator *it, double t0, const double *y0, double h,
			       const double *y1, double *const *k, double *d)
{
	for (int s = NS_FSAL; s < NS_DENSE; s++) {
		stage_state(it, s, y0, h, k, it->ywork);
		own_rhs(it, t0 + cvt_dop853_c[s] * h, it->ywork, k[s]);
	}
	int n = it->n;
	for (int r = 0; r < CVT_DOP853_DENSE_ROWS; r++) {
		double *restrict acc = it->dense_rows[r];
		for (int m = 0; m < n; m++)
			acc[m] = 0;
		for (int s = 0; s < NS_DENSE; s++) {
			double c = cvt_dop853_d[r][s];
			if (c == 0)
				continue;
			const double *restrict ks = k[s];
			for (int m = 0; m < n; m++)
				acc[m] += c * ks[m];
		}
	}
	for (int m = 0; m < n; m++, d += 7) {
		double dy = y1[m] - y0[m];
		double f0 = k[0][m], f1 = k[NS][m];
		d[0] = dy;
		d[1] = h * f0 - dy;
		d[2] = 2 * dy - h * (f1 + f0);
		for (int r = 0; r < CVT_DOP853_DENSE_ROWS; r++)
			d[3 + r] = h * it->dense_rows[r][m];
	}
}

/* The continuous extension at x = (t - t0) / h in [0, 1]. */
static void dense_poly(const double *d, const double *y0, double x, double *y, int ncomp)
{
	double x1 = 1 - x;
	for (int m = 0; m < ncomp; m++, d += 7) {
		/* y0 + x (d0 + x1 (d1 + x (d2 + x1 (d3 + x (d4 + x1 (d5 + x d6)))))) */
		double v = d[5] + x * d[6];
		v = d[4] + x1 * v;
		v = d[3] + x * v;
		v = d[2] + x1 * v;
		v = d[1] + x * v;
		v = d[0] + x1 * v;
		y[m] = y0[m] + x * v;
	}
}

/* The last step's stages k[0..12] over h, k[0] = f at its start: the
 * ring's where take_stages found them, else computed again into stage_own. */
static double **step_stages(struct cvt_integrator *it, double h)
{
	double **k = it->stage;
	size_t bytes = (size_t)it->n * sizeof **k;
	memcpy(k[0], f_start(it), bytes);
	if (!it->stages_ok) {
		for (int s = 1; s <= NS; s++)
			k[s] = it->stage_own[s];
		stages_from(it, it->t_prev, it->y_prev, h, k, NULL);
		memcpy(k[NS], f_end(it), bytes);
	}
	return k;
}

/* The last step's own continuous extension. */
void dense_eval(struct cvt_integrator *it, double t, double *y, int ncomp)
{
	double h = it->t - it->t_prev;
	if (!it->dense_ok) {
		double **k = step_stages(it, h);
		dense_coefficients(it, it->t_prev, it->y_prev, h, it->y, k, it->dense);
		it->dense_ok = 1;
	}
	dense_poly(it->dense, it->y_prev, h > 0 ? (t - it->t_prev) / h : 1, y, ncomp);
}

/* The state at t from a step from (t_prev, y_prev) ending exactly at t. */
void restep(struct cvt_integrator *it, double t, double *ynew)
{
	memcpy(it->restage[0], f_start(it), (size_t)it->n * sizeof(double));
	stages_from(it, it->t_prev, it->y_prev, t - it->t_prev, it->restage, ynew);
}

/*
 * The accurate extension behind state_at. DOP853's own continuous
 * extension (order 7) misses the drive line's shaft mode by ~1e-5 of the
 * twist rate's floor at the default tolerance (the steps are ~2.8 rad of
 * that mode long: ERK8's accuracy on the solution does not need more), so
 * each step that is read is checked once: a step ending exactly at its
 * midpoint against the extension there. Where they differ by more than
 * DENSE_TARGET (relative to max(|y|, floor)), the step is cut into m equal
 * pieces whose ends are steps ending exactly there and whose own DOP853
 * extensions are m^8 times more accurate; m from the measured difference.
 */
static void refine(struct cvt_integrator *it)
{
	int n = it->n;
	double h = it->t - it->t_prev, tm = it->t_prev + 0.5 * h;
	double *ymid = it->sub_y0[MAX_SUB], *yd = it->ywork2;
	restep(it, tm, ymid);
	dense_eval(it, tm, yd, n);
	double worst = 0;
	for (int m = 0; m < n; m++) {
		double e = fabs(yd[m] - ymid[m]) / fmax(fabs(ymid[m]), it->abs_floor[m]);
		if (e > worst)
			worst = e;
	}
	int pieces = 1;
	if (worst > DENSE_TARGET) {
		pieces = (int)ceil(pow(worst / DENSE_TARGET, 1.0 / 8));
		pieces = pieces < 2 ? 2 : pieces > MAX_SUB ? MAX_SUB : pieces;
	}
	it->pieces = pieces;
	it->refined_ok = 1;
	if (pieces == 1)
		return;
	/* the pieces' ends: steps from (t_prev, y_prev) ending exactly there */
	memcpy(it->sub_y0[0], it->y_prev, (size_t)n * sizeof *ymid);
	for (int j = 1; j < pieces; j++) {
		double tj = it->t_prev + h * j / pieces;
		if (2 * j == pieces)
			memcpy(it->sub_y0[j], ymid, (size_t)n * sizeof *ymid);
		else
			restep(it, tj, it->sub_y0[j]);
	}
	double **k = it->substage;
	for (int j = 0; j < pieces; j++) {
		double t0 = it->t_prev + h * j / pieces;
		double t1 = j + 1 < pieces ? it->t_prev + h * (j + 1) / pieces : it->t;
		const double *y0 = it->sub_y0[j], *y1 = j + 1 < pieces ? it->sub_y0[j + 1] : it->y;
		if (j == 0)
			memcpy(k[0], f_start(it), (size_t)n * sizeof **k);
		else
			own_rhs(it, t0, y0, k[0]);
		stages_from(it, t0, y0, t1 - t0, k, it->ywork2);
		own_rhs(it, t1, it->ywork2, k[NS]);
		dense_coefficients(it, t0, y0, t1 - t0, y1, k, it->sub_dense[j]);
	}
}

static void refined_eval(struct cvt_integrator *it, double t, double *y, int ncomp)
{
	if (!it->refined_ok)
		refine(it);
	if (it->pieces == 1) {
		dense_eval(it, t, y, ncomp);
		return;
	}
	double h = it->t - it->t_prev;
	int j = (int)floor((t - it->t_prev) / h * it->pieces);
	j = j < 0 ? 0 : j >= it->pieces ? it->pieces - 1 : j;
	double t0 = it->t_prev + h * j / it->pieces;
	double t1 = j + 1 < it->pieces ? it->t_prev + h * (j + 1) / it->pieces : it->t;
	dense_poly(it->sub_dense[j], it->sub_y0[j], (t - t0) / (t1 - t0), y, ncomp);
}

/* Gives the solver the stop time if it changed (none: out of reach, as
 * neither solver here can clear one). */
int set_stop(struct cvt_integrator *it, void *mem, set_stop_fn set, double tstop,
		    struct cvt_error *err)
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

static int not_finite(double tret, struct cvt_error *err)
{
	return cvt_error_set(err, "the solver failed at t = %.9g s: the state is not finite "
			     "(a mode too fast to follow; check the parameters)", tret);
}

/* The solver's step to tret (its output, the first n components, in out)
 * becomes the last step. */
int accept_step(struct cvt_integrator *it, N_Vector out, int n, double tret, struct cvt_error *err)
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
			return not_finite(tret, err);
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

/*
 * The quadratures over the last step, ERKStep's own formula for its
 * components applied to the rest: y_q(t_prev + h) = y_q(t_prev) +
 * h sum_s b_s k_s, from the step's stages (computed again where the ring
 * does not hold them). At a stop ERKStep's step ends a few roundoffs short
 * of it: the end's rate carries the quadratures there.
 */
static int step_quadratures(struct cvt_integrator *it, double h, struct cvt_error *err)
{
	int n = it->n;
	const double *k0 = NULL;
	if (!it->f_prev_ok && it->stages_ok) {
		/* after a restart: ERKStep's own evaluation at the step's start,
		 * the ring's entry before stage 1. Only its quadratures' part is
		 * that: at the step's end ERKStep copies the end's f over its own
		 * part (first same as last), so f_start must not take it. */
		int idx = ((it->ring_pos - 1 - NS) % RING + RING) % RING;
		if (it->ring_t[idx] == it->t_prev)
			k0 = it->ring[idx];
	}
	double *const *k = it->stage;
	if (!k0) {
		k = step_stages(it, h);
		k0 = k[0];
	}
	const double *kend = k[NS];
	double beyond = it->t - (it->t_prev + h);
	for (int m = it->nsolve; m < n; m++) {
		double sum = 0;
		for (int j = 0; j < it->nweighted; j++) {
			int s = it->weighted[j];
			sum += cvt_dop853_a[NS][s] * (s == 0 ? k0 : k[s])[m];
		}
		it->y[m] = it->y_prev[m] + h * sum + beyond * kend[m];
		if (!isfinite(it->y[m]))
			return not_finite(it->t, err);
	}
	return 0;
}

static int erk_step(struct cvt_integrator *it, double tstop, int *found, struct cvt_error *err)
{
	if (it->resync) {
		memcpy(N_VGetArrayPointer(it->ev), it->y, (size_t)it->nsolve * sizeof *it->y);
		CHECK(it, ERKStepReset(it->erk, it->t, it->ev), err);
		it->tstop_set = NAN;
		it->resync = 0;
	}
	if (set_stop(it, it->erk, ERKStepSetStopTime, tstop, err))
		return -1;
	double tret;
	it->stages_ok = 0; /* stage[] may point into the ring, which the step overwrites */
	int flag = ERKStepEvolve(it->erk, it->t + 1.0, it->ev, &tret, ARK_ONE_STEP);
	if (flag < 0)
		return solver_failed(it, flag, it->t, err);
	if (accept_step(it, it->ev, it->nsolve, tret, err))
		return -1;
	double h_last = it->t - it->t_prev;
	if (ERKStepGetLastStep(it->erk, &h_last) == 0)
		take_stages(it, h_last);
	else
		it->stages_ok = 0;
	int result = CVT_STEP_OK;
	if (flag == ARK_TSTOP_RETURN) {
		/* ARKODE ends the step a few roundoffs short of tstop and returns
		 * its interpolant there; continue from exactly (tstop, y) */
		it->t = tstop;
		it->tstop_set = NAN;
		it->resync = 1;
		result = CVT_STEP_TSTOP;
	}
	if (it->nsolve < it->n && step_quadratures(it, h_last, err))
		return -1;
	if (it->nroots) {
		if (it->roots(it->t, it->y, it->g, it->user) < 0)
			return cvt_error_set(err, "the event functions could not be evaluated at t = %.9g s", it->t);
		int crossings = find_crossings(it, found, err);
		if (crossings < 0)
			return -1;
		if (crossings)
			return end_at_root(it, found, err);
		follow_signs(it, it->g);
	}
	return result;
}

/* ---------------------------------------------------------- the rest */

int cvt_integrator_step(struct cvt_integrator *it, double tstop, int *found, struct cvt_error *err)
{
	if (!it->started)
		return cvt_error_set(err, "integrator: step before start");
	if (it->nroots)
		memset(found, 0, (size_t)it->nroots * sizeof *found);
	it->solver_msg[0] = '\0';
	int r = it->method == CVT_METHOD_ERK8 ? erk_step(it, tstop, found, err) :
		bdf_step(it, tstop, found, err);
	if (r >= 0 && it->deferred) {
		/* an evaluation for the continuous extension, an event or a
		 * derivative failed since the last step */
		it->deferred = 0;
		return cvt_error_set(err, "the model's equations could not be evaluated at t = %.9g s "
				     "(while reading the solution inside the last step)", it->deferred_t);
	}
	return r;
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
	return f_start((struct cvt_integrator *)it);
}

const double *cvt_integrator_derivative(const struct cvt_integrator *it)
{
	return f_end((struct cvt_integrator *)it);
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
			dense_eval(it, t, y, ncomp);
		} else if (how == READ_EXACT) {
			restep(it, t, it->ywork2);
			memcpy(y, it->ywork2, (size_t)ncomp * sizeof *y);
		} else {
			refined_eval(it, t, y, ncomp);
		}
		return;
	}
	if (!it->taylor_ok)
		build_taylor(it);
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
