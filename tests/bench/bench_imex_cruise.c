/*
 * Prototype behind issue 21's 2 ms sweep point (by hand: `make
 * build/bench_imex_cruise && build/bench_imex_cruise [SCENARIO [T0 [NAME=VALUE ...]]]`; not
 * part of make test): can an implicit shaft beat DOP853 where the drive
 * line's torsion mode bounds DOP853's step? doc/MODEL.md "Step control on
 * fast shaft modes".
 *
 * The scenario (default: the scooter preset, with the overrides) runs to T0 (default 22 s, its
 * cruise: the clutch locked, no event up to t_end); from that state the
 * rest of the run is integrated standalone, events and samples left out,
 * the model's modes as they are at T0:
 *   reference  DOP853 (the project's table, erk_dop853.h) at tol 1e-13;
 *   ERK8       DOP853 at the project's tolerance map, rtol^(2/3);
 *   IMEX p     ARKStep's IMEX pair of order p (3, 4, 5) with the implicit
 *              part f_I = J0 y, J0 the model's Jacobian at T0 by forward
 *              differences (it holds the torsion mode), f_E = f - J0 y, a
 *              dense direct solve, ARKStepSetLinear: one Newton iteration
 *              a stage; at tolerances from the ERK8 one down to 1/100 of it.
 * Each line: steps, evaluations of the model (f_E's each cost one) and the
 * worst state's error at t_end relative to |y| + its floor. The point of
 * comparison is the model evaluations at the same error: f_I and the
 * linear algebra are extra.
 */
#include "cvtbench/process/case.h"
#include "../../src/core/sim_impl.h" /* the sim's state and model: a prototype's shortcut */
#include "../../src/core/erk_dop853.h"

#include <arkode/arkode_arkstep.h>
#include <arkode/arkode_erkstep.h>
#include <math.h>
#include <nvector/nvector_serial.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

struct problem {
	struct cvt_sim *sim;
	int n;                       /* the motion's states: the ledger is left out */
	double y_rest[CVT_MAX_STATES]; /* the ledger's values, which f does not read */
	double J0[CVT_MAX_STATES][CVT_MAX_STATES];
	double floor[CVT_MAX_STATES];
	long model_evals;
};

static int model_f(struct problem *pb, double t, const double *y, double *dy)
{
	double yy[CVT_MAX_STATES], dd[CVT_MAX_STATES];
	memcpy(yy, pb->y_rest, sizeof yy);
	memcpy(yy, y, (size_t)pb->n * sizeof *y);
	struct cvt_quantities q;
	cvt_model_quantities_warm(&pb->sim->model, t, yy, &q, NULL);
	int bad = cvt_model_rhs_from(&pb->sim->model, &q, dd);
	memcpy(dy, dd, (size_t)pb->n * sizeof *dy);
	pb->model_evals++;
	return bad;
}

static int f_whole(sunrealtype t, N_Vector y, N_Vector dy, void *user)
{
	return model_f(user, t, N_VGetArrayPointer(y), N_VGetArrayPointer(dy));
}

static void times_J0(const struct problem *pb, const double *y, double *out)
{
	for (int i = 0; i < pb->n; i++) {
		out[i] = 0;
		for (int j = 0; j < pb->n; j++)
			out[i] += pb->J0[i][j] * y[j];
	}
}

static int f_explicit(sunrealtype t, N_Vector y, N_Vector dy, void *user)
{
	struct problem *pb = user;
	double *Y = N_VGetArrayPointer(y), *D = N_VGetArrayPointer(dy), Jy[CVT_MAX_STATES];
	int bad = model_f(pb, t, Y, D);
	times_J0(pb, Y, Jy);
	for (int i = 0; i < pb->n; i++)
		D[i] -= Jy[i];
	return bad;
}

static int f_implicit(sunrealtype t, N_Vector y, N_Vector dy, void *user)
{
	(void)t;
	times_J0(user, N_VGetArrayPointer(y), N_VGetArrayPointer(dy));
	return 0;
}

static int jacobian(sunrealtype t, N_Vector y, N_Vector fy, SUNMatrix J, void *user, N_Vector t1,
		    N_Vector t2, N_Vector t3)
{
	(void)t, (void)y, (void)fy, (void)t1, (void)t2, (void)t3;
	const struct problem *pb = user;
	for (int i = 0; i < pb->n; i++)
		for (int j = 0; j < pb->n; j++)
			SM_ELEMENT_D(J, i, j) = pb->J0[i][j];
	return 0;
}

static N_Vector abs_tols(const struct problem *pb, double tol, SUNContext ctx)
{
	N_Vector a = N_VNew_Serial(pb->n, ctx);
	for (int i = 0; i < pb->n; i++)
		NV_Ith_S(a, i) = tol * pb->floor[i];
	return a;
}

static long run_erk(struct problem *pb, double t0, const double *y0, double t_end, double tol,
		    double *y_end, SUNContext ctx)
{
	N_Vector y = N_VNew_Serial(pb->n, ctx), a = abs_tols(pb, tol, ctx);
	memcpy(N_VGetArrayPointer(y), y0, (size_t)pb->n * sizeof *y0);
	void *mem = ERKStepCreate(f_whole, t0, y, ctx);
	ARKodeButcherTable table = cvt_dop853_table();
	ERKStepSetTable(mem, table);
	ERKStepSVtolerances(mem, tol, a);
	ERKStepSetUserData(mem, pb);
	ERKStepSetMaxNumSteps(mem, -1);
	ERKStepSetStopTime(mem, t_end);
	double tret;
	long steps = -1;
	if (ERKStepEvolve(mem, t_end, y, &tret, ARK_NORMAL) >= 0)
		ERKStepGetNumSteps(mem, &steps);
	memcpy(y_end, N_VGetArrayPointer(y), (size_t)pb->n * sizeof *y_end);
	ERKStepFree(&mem);
	ARKodeButcherTable_Free(table);
	N_VDestroy(y), N_VDestroy(a);
	return steps;
}

static long run_imex(struct problem *pb, double t0, const double *y0, double t_end, double tol,
		     int order, double *y_end, SUNContext ctx)
{
	N_Vector y = N_VNew_Serial(pb->n, ctx), a = abs_tols(pb, tol, ctx);
	memcpy(N_VGetArrayPointer(y), y0, (size_t)pb->n * sizeof *y0);
	void *mem = ARKStepCreate(f_explicit, f_implicit, t0, y, ctx);
	SUNMatrix A = SUNDenseMatrix(pb->n, pb->n, ctx);
	SUNLinearSolver ls = SUNLinSol_Dense(y, A, ctx);
	ARKStepSetLinearSolver(mem, ls, A);
	ARKStepSetJacFn(mem, jacobian);
	ARKStepSetLinear(mem, 0);
	ARKStepSetOrder(mem, order);
	ARKStepSVtolerances(mem, tol, a);
	ARKStepSetUserData(mem, pb);
	ARKStepSetMaxNumSteps(mem, -1);
	ARKStepSetStopTime(mem, t_end);
	double tret;
	long steps = -1;
	if (ARKStepEvolve(mem, t_end, y, &tret, ARK_NORMAL) >= 0)
		ARKStepGetNumSteps(mem, &steps);
	memcpy(y_end, N_VGetArrayPointer(y), (size_t)pb->n * sizeof *y_end);
	ARKStepFree(&mem);
	SUNLinSolFree(ls);
	SUNMatDestroy(A);
	N_VDestroy(y), N_VDestroy(a);
	return steps;
}

static double worst_error(const struct problem *pb, const double *y, const double *ref)
{
	double worst = 0;
	for (int i = 0; i < pb->n; i++)
		worst = fmax(worst, fabs(y[i] - ref[i]) / (fabs(ref[i]) + pb->floor[i]));
	return worst;
}

int main(int argc, char **argv)
{
	const char *path = argc > 1 ? argv[1] : "scenarios/vehicles/scooter-125.scn";
	double t0 = argc > 2 ? atof(argv[2]) : 22;
	struct cvt_case c;
	struct cvt_diags d = {0};
	struct cvt_error err;
	struct problem pb = {0};
	const char *const *overrides = argc > 3 ? (const char *const *)argv + 3 : NULL;
	size_t noverrides = argc > 3 ? (size_t)(argc - 3) : 0;
	if (cvt_case_prepare(&c, path, NULL, overrides, noverrides, 0, &d) || cvt_case_make_sim(&c, &pb.sim, &err) ||
	    cvt_sim_advance(pb.sim, t0, 1, &err)) {
		fprintf(stderr, "bench_imex_cruise: %s could not be run to %g s\n", path, t0);
		return 1;
	}
	struct cvt_sim *sim = pb.sim;
	double t_end = sim->model.p.t_end, y0[CVT_MAX_STATES], f0[CVT_MAX_STATES], f1[CVT_MAX_STATES];
	pb.n = sim->model.nmotion;
	cvt_sim_exact_state(sim, t0, pb.y_rest);
	memcpy(y0, pb.y_rest, sizeof y0);
	for (int i = 0; i < pb.n; i++)
		pb.floor[i] = sim->model.abs_floor[i];
	model_f(&pb, t0, y0, f0);
	for (int j = 0; j < pb.n; j++) {
		double yj[CVT_MAX_STATES], dj = 1e-7 * (fabs(y0[j]) + pb.floor[j]);
		memcpy(yj, y0, sizeof yj);
		yj[j] += dj;
		model_f(&pb, t0, yj, f1);
		for (int i = 0; i < pb.n; i++)
			pb.J0[i][j] = (f1[i] - f0[i]) / dj;
	}
	SUNContext ctx;
	if (SUNContext_Create(NULL, &ctx))
		return 1;
	double ref[CVT_MAX_STATES], y[CVT_MAX_STATES], tol = cvt_integrator_erk_tolerance(sim->model.p.rtol);
	run_erk(&pb, t0, y0, t_end, 1e-13, ref, ctx);
	printf("%s from %g s to %g s, %d states, rtol %g\n", path, t0, t_end, pb.n, sim->model.p.rtol);
	pb.model_evals = 0;
	long steps = run_erk(&pb, t0, y0, t_end, tol, y, ctx);
	printf("ERK8    tol %-8.2g steps %5ld  model evaluations %6ld  error %.2g\n", tol, steps,
	       pb.model_evals, worst_error(&pb, y, ref));
	for (int order = 3; order <= 5; order++)
		for (double f = 1; f >= 0.01; f /= sqrt(10)) {
			pb.model_evals = 0;
			steps = run_imex(&pb, t0, y0, t_end, tol * f, order, y, ctx);
			printf("IMEX %d  tol %-8.2g steps %5ld  model evaluations %6ld  error %.2g\n", order,
			       tol * f, steps, pb.model_evals, worst_error(&pb, y, ref));
		}
	SUNContext_Free(&ctx);
	cvt_sim_free(sim);
	cvt_case_free(&c);
	cvt_diags_free(&d);
	return 0;
}
