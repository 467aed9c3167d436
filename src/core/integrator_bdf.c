/*
 * The BDF method behind include/cvtbench/core/integrator.h (see
 * integrator_impl.h).
 *
 * BDF: CVODE BDF with Newton iteration on a dense difference-quotient
 * Jacobian, its own root finding, and the Taylor form of its Nordsieck
 * interpolant for the readings (exactly CVODE's interpolant, built once a
 * step). Stepping on after a root restarts CVODE there.
 */
#include <math.h>
#include <string.h>

#include <cvode/cvode.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include "integrator_impl.h"

/* ----------------------------------------------------------------- BDF */

/* CVODE's: serial vectors */
static int bdf_rhs(sunrealtype t, N_Vector yv, N_Vector dyv, void *user)
{
	struct cvt_integrator *it = user;
	int bad = it->rhs(t, N_VGetArrayPointer(yv), N_VGetArrayPointer(dyv), it->user);
	if (bad)
		it->rhs_fail_t = t;
	return bad;
}

static int cvode_roots(sunrealtype t, N_Vector yv, sunrealtype *g, void *user)
{
	const struct cvt_integrator *it = user;
	return it->roots(t, N_VGetArrayPointer(yv), g, it->user);
}

int cvt_integ_start_bdf(struct cvt_integrator *it, double t0, struct cvt_error *err)
{
	if (!it->cvode) {
		it->cvode = CVodeCreate(CV_BDF, it->sunctx);
		if (!it->cvode)
			return cvt_error_set(err, "solver failed: out of memory");
		CHECK(it, CVodeSetErrHandlerFn(it->cvode, cvt_integ_error_handler, it), err);
		CHECK(it, CVodeInit(it->cvode, bdf_rhs, t0, it->yv), err);
		CHECK(it, CVodeSetUserData(it->cvode, it), err);
		it->jac = SUNDenseMatrix(it->n, it->n, it->sunctx);
		it->ls = it->jac ? SUNLinSol_Dense(it->yv, it->jac, it->sunctx) : NULL;
		if (!it->ls)
			return cvt_error_set(err, "solver failed: out of memory");
		CHECK(it, CVodeSetLinearSolver(it->cvode, it->ls, it->jac), err);
		CHECK(it, CVodeSetMaxNumSteps(it->cvode, -1), err);
		CHECK(it, CVodeSetNoInactiveRootWarn(it->cvode), err);
		CHECK(it, CVodeSetMaxOrd(it->cvode, BDF_MAX_ORDER), err);
	} else {
		cvt_integ_count_cvode(it);
		CHECK(it, CVodeReInit(it->cvode, t0, it->yv), err);
	}
	CHECK(it, CVodeWFtolerances(it->cvode, cvt_integ_weights), err);
	/* CVODE would size the first step from the stop time when one is set:
	 * a fixed first step keeps the step sequence independent of stops */
	CHECK(it, CVodeSetInitStep(it->cvode, INITIAL_STEP), err);
	CHECK(it, CVodeRootInit(it->cvode, it->nroots, it->nroots ? cvode_roots : NULL), err);
	if (it->nroots)
		CHECK(it, CVodeSetRootDirection(it->cvode, it->dir), err);
	return 0;
}

int cvt_integ_bdf_step(struct cvt_integrator *it, double tstop, int *found, struct cvt_error *err)
{
	if (it->resync) {
		/* stepping on from a root: CVODE would look for the root again
		 * right there (and may fail with "root found at and very near t");
		 * a restart at the root with the last step size does not */
		sunrealtype h = INITIAL_STEP;
		CVodeGetLastStep(it->cvode, &h);
		cvt_integ_count_cvode(it);
		memcpy(N_VGetArrayPointer(it->yv), it->y, (size_t)it->n * sizeof *it->y);
		CHECK(it, CVodeReInit(it->cvode, it->t, it->yv), err);
		CHECK(it, CVodeSetInitStep(it->cvode, h), err);
		CHECK(it, CVodeRootInit(it->cvode, it->nroots, cvode_roots), err);
		CHECK(it, CVodeSetRootDirection(it->cvode, it->dir), err);
		it->tstop_set = TSTOP_UNKNOWN;
		it->resync = 0;
	}
	if (cvt_integ_set_stop(it, it->cvode, CVodeSetStopTime, tstop, err))
		return -1;
	double tret;
	int flag = CVode(it->cvode, it->t + 1.0, it->yv, &tret, CV_ONE_STEP);
	if (flag < 0)
		return cvt_integ_solver_failed(it, flag, it->t, err);
	if (cvt_integ_accept_step(it, it->yv, it->n, tret, err))
		return -1;
	if (flag == CV_TSTOP_RETURN) {
		/* only a stop this step asked for (a stale one, kept across a
		 * ReInit, had put the run at t = inf: the moped at 12.15 s,
		 * k_shift 8, the throttle opened at 12 s) */
		it->t = isfinite(tstop) ? tstop : tret;
		it->tstop_set = TSTOP_UNKNOWN;
		return CVT_STEP_TSTOP;
	}
	if (flag == CV_ROOT_RETURN) {
		CHECK(it, CVodeGetRootInfo(it->cvode, found), err);
		it->resync = 1;
		return CVT_STEP_ROOT;
	}
	return CVT_STEP_OK;
}

/* The Taylor form of CVODE's interpolant about tn: one CVodeGetDky per
 * derivative order a step instead of one per reading. */
void cvt_integ_build_taylor(struct cvt_integrator *it)
{
	int q = 1;
	if (CVodeGetLastOrder(it->cvode, &q) < 0 || q > TAYLOR_MAX)
		q = q > TAYLOR_MAX ? TAYLOR_MAX : 1;
	sunrealtype tn = it->t;
	CVodeGetCurrentTime(it->cvode, &tn);
	it->taylor_tn = tn;
	N_Vector dky = it->dky;
	double factorial = 1;
	for (int k = 0; k <= q; k++) {
		if (k > 0)
			factorial *= k;
		if (!dky || CVodeGetDky(it->cvode, tn, k, dky) < 0) {
			for (int m = 0; m < it->n; m++)
				it->taylor_heap[k * it->n + m] = NAN;
			continue;
		}
		const double *d = N_VGetArrayPointer(dky);
		for (int m = 0; m < it->n; m++)
			it->taylor_heap[k * it->n + m] = d[m] / factorial;
	}
	it->taylor_q = q;
	it->taylor_ok = 1;
}
