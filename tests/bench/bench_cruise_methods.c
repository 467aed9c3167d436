/*
 * Prototype behind issue 21's 2 ms sweep point (by hand: `make
 * build/bench_cruise_methods && build/bench_cruise_methods [SCENARIO [T0
 * [NAME=VALUE ...]]]`; not part of make test): can a method that is not
 * bound by the drive line's torsion mode beat DOP853 where that mode bounds
 * DOP853's step? doc/MODEL.md "The sweep point's cost and the torsion
 * mode".
 *
 * The scenario (default: the scooter preset, with the overrides) runs to
 * T0 (default 22 s, its cruise: the clutch locked, no event up to t_end);
 * from that state the
 * rest of the run is integrated standalone, events and samples left out,
 * the model's modes as they are at T0:
 *   reference  DOP853 (the project's table, erk_dop853.h) at tol 1e-13;
 *   ERK8       DOP853 (ERKStep) from the project's tolerance map, rtol^(2/3);
 *   IMEX p     ARKStep's IMEX pair of order p (3, 4, 5) with the implicit
 *              part f_I = J0 y, J0 the model's Jacobian at T0 by forward
 *              differences (it holds the torsion mode), f_E = f - J0 y, a
 *              dense direct solve, ARKStepSetLinear: one Newton iteration
 *              a stage;
 *   Lawson8    DOP853 with the torsion block's linear part integrated
 *              exactly (run_lawson);
 * each at tolerances from the ERK8 one down to 1/100 of it.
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
	double L[CVT_MAX_STATES][CVT_MAX_STATES]; /* J0's torsion block (twist, twist rate), 0 elsewhere */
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

/* e^{tL} for the prototype: scaling and squaring of an 18-term Taylor
 * series (L's norm times t is a few units; cost is not what is measured) */
static void expm(const struct problem *pb, double t, double E[CVT_MAX_STATES][CVT_MAX_STATES])
{
	int n = pb->n, squarings = 0;
	double norm = 0;
	for (int i = 0; i < n; i++) {
		double row = 0;
		for (int j = 0; j < n; j++)
			row += fabs(pb->L[i][j] * t);
		norm = fmax(norm, row);
	}
	while (norm > 0.5)
		norm /= 2, squarings++;
	double A[CVT_MAX_STATES][CVT_MAX_STATES], term[CVT_MAX_STATES][CVT_MAX_STATES], next[CVT_MAX_STATES][CVT_MAX_STATES];
	for (int i = 0; i < n; i++)
		for (int j = 0; j < n; j++) {
			A[i][j] = pb->L[i][j] * t / ldexp(1, squarings);
			E[i][j] = term[i][j] = i == j;
		}
	for (int k = 1; k <= 18; k++) {
		for (int i = 0; i < n; i++)
			for (int j = 0; j < n; j++) {
				next[i][j] = 0;
				for (int m = 0; m < n; m++)
					next[i][j] += term[i][m] * A[m][j];
				next[i][j] /= k;
			}
		for (int i = 0; i < n; i++)
			for (int j = 0; j < n; j++)
				E[i][j] += term[i][j] = next[i][j];
	}
	for (int s = 0; s < squarings; s++) {
		for (int i = 0; i < n; i++)
			for (int j = 0; j < n; j++) {
				next[i][j] = 0;
				for (int m = 0; m < n; m++)
					next[i][j] += E[i][m] * E[m][j];
			}
		memcpy(E, next, sizeof next);
	}
}

static void mat_vec(int n, double E[CVT_MAX_STATES][CVT_MAX_STATES], const double *x, double *out)
{
	for (int i = 0; i < n; i++) {
		out[i] = 0;
		for (int j = 0; j < n; j++)
			out[i] += E[i][j] * x[j];
	}
}

/* DOP853 in the integrating-factor (Lawson) form on the torsion block L
 * (J0's twist and twist-rate rows and columns): over each step u = y - y_n
 * + s with L s = f(y_n) on the block (so that u' = L u + g with g = f - L u
 * vanishing to second order there), v(tau) = e^{-tau L} u(t_n + tau), v' =
 * e^{-tau L} g; DOP853's stages on v, y_{n+1} = y_n - s + e^{hL} v(h). The
 * mode's linear part is integrated exactly, so it leaves the stability
 * bound; the order, the embedded estimator (5th order, on v) and a plain
 * controller (safety 0.9, growth 0.2-6; with L = 0 it takes 108 steps
 * where ERKStep takes 105) are DOP853's. */
static long run_lawson(struct problem *pb, double t0, const double *y0, double t_end, double tol,
		       double *y_end)
{
	enum { S = CVT_DOP853_STAGES_FSAL };
	int n = pb->n;
	double y[CVT_MAX_STATES], h = 1e-3, t = t0;
	long steps = 0;
	memcpy(y, y0, sizeof y);
	double L00 = pb->L[0][0], L01 = pb->L[0][1], L10 = pb->L[1][0], L11 = pb->L[1][1];
	double det = L00 * L11 - L01 * L10;
	while (t < t_end - 1e-12) {
		if (t + h > t_end)
			h = t_end - t;
		double K[S][CVT_MAX_STATES], V[CVT_MAX_STATES], U[CVT_MAX_STATES], Y[CVT_MAX_STATES], F[CVT_MAX_STATES];
		double E[CVT_MAX_STATES][CVT_MAX_STATES], Einv[CVT_MAX_STATES][CVT_MAX_STATES], LU[CVT_MAX_STATES];
		double fn[CVT_MAX_STATES], sh[CVT_MAX_STATES] = {0};
		model_f(pb, t, y, fn);
		/* the block's shift: L s = f_n on the torsion block */
		sh[0] = (L11 * fn[0] - L01 * fn[1]) / det;
		sh[1] = (-L10 * fn[0] + L00 * fn[1]) / det;
		for (int st = 0; st < S; st++) {
			for (int i = 0; i < n; i++) {
				V[i] = sh[i];
				for (int j = 0; j < st; j++)
					V[i] += h * cvt_dop853_a[st][j] * K[j][i];
			}
			double c = cvt_dop853_c[st];
			expm(pb, c * h, E);
			expm(pb, -c * h, Einv);
			mat_vec(n, E, V, U);
			for (int i = 0; i < n; i++)
				Y[i] = y[i] - sh[i] + U[i];
			if (st == 0)
				memcpy(F, fn, sizeof F);
			else
				model_f(pb, t + c * h, Y, F);
			mat_vec(n, pb->L, U, LU);
			for (int i = 0; i < n; i++)
				F[i] -= LU[i];
			mat_vec(n, Einv, F, K[st]);
		}
		double err = 0, vnew[CVT_MAX_STATES];
		for (int i = 0; i < n; i++) {
			double e = 0;
			vnew[i] = sh[i];
			for (int j = 0; j < CVT_DOP853_STAGES; j++) {
				vnew[i] += h * cvt_dop853_a[CVT_DOP853_STAGES][j] * K[j][i];
				e += h * cvt_dop853_e5[j] * K[j][i];
			}
			double w = tol * (fabs(y[i]) + pb->floor[i]);
			err += (e / w) * (e / w);
		}
		err = sqrt(err / n);
		double grow = err > 0 ? 0.9 * pow(err, -1.0 / 6) : 6;
		grow = fmin(6, fmax(0.2, grow));
		if (err <= 1) {
			expm(pb, h, E);
			mat_vec(n, E, vnew, U);
			for (int i = 0; i < n; i++)
				y[i] = y[i] - sh[i] + U[i];
			t += h;
			steps++;
		}
		h *= grow;
	}
	memcpy(y_end, y, (size_t)n * sizeof *y_end);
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
		fprintf(stderr, "bench_cruise_methods: %s could not be run to %g s\n", path, t0);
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
	for (int i = 0; i < 2; i++)
		for (int j = 0; j < 2; j++)
			pb.L[i][j] = pb.J0[i][j];
	SUNContext ctx;
	if (SUNContext_Create(NULL, &ctx))
		return 1;
	double ref[CVT_MAX_STATES], y[CVT_MAX_STATES], tol = cvt_integrator_erk_tolerance(sim->model.p.rtol);
	run_erk(&pb, t0, y0, t_end, 1e-13, ref, ctx);
	printf("%s from %g s to %g s, %d states, rtol %g\n", path, t0, t_end, pb.n, sim->model.p.rtol);
	long steps = 0;
	for (double f = 1; f >= 0.01; f /= sqrt(10)) {
		pb.model_evals = 0;
		steps = run_erk(&pb, t0, y0, t_end, tol * f, y, ctx);
		printf("ERK8    tol %-8.2g steps %5ld  model evaluations %6ld  error %.2g\n", tol * f, steps,
		       pb.model_evals, worst_error(&pb, y, ref));
	}
	for (int order = 3; order <= 5; order++)
		for (double f = 1; f >= 0.01; f /= sqrt(10)) {
			pb.model_evals = 0;
			steps = run_imex(&pb, t0, y0, t_end, tol * f, order, y, ctx);
			printf("IMEX %d  tol %-8.2g steps %5ld  model evaluations %6ld  error %.2g\n", order,
			       tol * f, steps, pb.model_evals, worst_error(&pb, y, ref));
		}
	for (double f = 1; f >= 0.01; f /= sqrt(10)) {
		pb.model_evals = 0;
		steps = run_lawson(&pb, t0, y0, t_end, tol * f, y);
		printf("Lawson8 tol %-8.2g steps %5ld  model evaluations %6ld  error %.2g\n", tol * f, steps,
		       pb.model_evals, worst_error(&pb, y, ref));
	}
	SUNContext_Free(&ctx);
	cvt_sim_free(sim);
	cvt_case_free(&c);
	cvt_diags_free(&d);
	return 0;
}
