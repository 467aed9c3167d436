/*
 * CVODE driver. One solver segment runs between two restarts; inside a
 * segment the right-hand side is analytic (the model's locked modes). The
 * driver knows no component: it asks the model for the state size, the
 * tolerance floors, the events of the segment with their directions, the
 * next hard stop and the method (stiffness), and tells it where an event or
 * a stop was reached. Segments end at
 *   - stop times: the model's next hard stop (a ratio kink), the player's
 *     next command (cvt_sim_set_next_stop), t_end and, with stop_exactly,
 *     the advance target;
 *   - events found by root finding (the model's components own them);
 *   - commands: any set/ratio at the current time.
 * Each event has a direction, so only the crossing that leaves the current
 * mode fires: an event sitting at the restart point cannot re-fire.
 *
 * Method: Adams-Moulton with fixed-point iteration. The drive line is not
 * stiff at the study's parameters (fastest mode ~ 22 rad/s, damping ratio
 * ~ 0.05), so no Jacobian or linear solve is needed. Where the model's
 * stiffness rate (the shaft's damping rate ct/J_eff) exceeds STIFF_RATE (a
 * tiny flywheel or vehicle, a huge damper) the segment runs with BDF and
 * Newton iteration on a dense difference-quotient Jacobian instead; the
 * choice is made at each restart.
 */
#include "cvtbench/core/sim.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#define CVT_MAX_ORDER 12 /* Adams */

/* Steps allowed per call of cvt_sim_advance before it gives up: generous for
 * a day-long run, small enough that a runaway corner fails in seconds. */
#define STEP_BUDGET_BASE 200000L
#define INITIAL_STEP 1e-6 /* s */
/* Adams order cap: on smooth roads order 6 takes fewer steps than the
 * default 12 (1418 against 1652 for the default case, 25 % fewer
 * instructions) and costs the same on rough ones */
#define ADAMS_MAX_ORDER 6
#define STIFF_RATE 2000.0  /* 1/s: above it, BDF (the default case: ~10) */
#define STEP_BUDGET_PER_SECOND 50000.0

struct sampler {
	double every;
	long k;              /* index of the next sample */
	unsigned flags;
	cvt_sample_fn fn;
	void *ctx;
};

struct cvt_sim {
	SUNContext sunctx;
	void *cvode;
	N_Vector y;
	SUNNonlinearSolver nls;   /* Adams: fixed point */
	SUNMatrix jac;            /* BDF: Newton on a dense Jacobian */
	SUNLinearSolver ls;
	int lmm;                  /* CV_ADAMS or CV_BDF */

	struct cvt_model model;
	double t;             /* complete up to here */
	double t_seg;         /* start of the current segment */
	double tn;            /* solver time, >= t unless a restart is pending */
	double next_stop;     /* from the player */
	double tstop_set;     /* the stop time CVODE has now (NAN if none) */
	int restart_pending;  /* restart at t from ycur before the next step */
	int switch_pending;   /* the solver stopped at an event or a model stop
			       * at tn that a later advance has not reached yet */
	int switch_events[CVT_MAX_EVENTS];
	int switch_at_stop;
	int started;          /* a step has been taken: initial state is fixed */
	int ny;               /* the model's state size */
	double ycur[CVT_MAX_STATES];

	double stored0;       /* stored energy at t = 0 */
	double param_work;    /* stored-energy jumps from parameter changes */
	long steps_before, rhs_before; /* work of finished segments */

	int nroots;

	/* the last step's interpolant as a Taylor polynomial about tn:
	 * y(t) = sum_k taylor[k] (t - tn)^k, built once per step on demand */
	N_Vector dky;
	double taylor[CVT_MAX_ORDER + 1][CVT_MAX_STATES];
	int taylor_q;
	int taylor_ready;

	struct sampler samplers[CVT_SIM_MAX_SAMPLERS];
	int nsamplers;
	char solver_msg[256];
	/* a CVODE call made where no error can be returned (sampling, work
	 * counters) failed: cvt_sim_advance reports it */
	int deferred_flag;
	const char *deferred_call;
};

/* Records the first failure of a call that cannot report it itself. */
static int defer(struct cvt_sim *sim, int flag, const char *call)
{
	if (flag < 0 && !sim->deferred_flag) {
		sim->deferred_flag = flag;
		sim->deferred_call = call;
	}
	return flag;
}

static double time_tol(double t)
{
	return 1e-12 * (fabs(t) > 1 ? fabs(t) : 1);
}

static int rhs_cb(sunrealtype t, N_Vector yv, N_Vector ydot, void *user)
{
	const struct cvt_sim *sim = user;
	return cvt_model_rhs(&sim->model, t, N_VGetArrayPointer(yv), N_VGetArrayPointer(ydot));
}

static int roots_cb(sunrealtype t, N_Vector yv, sunrealtype *g, void *user)
{
	const struct cvt_sim *sim = user;
	cvt_model_event_values(&sim->model, t, N_VGetArrayPointer(yv), g);
	return 0;
}

/* CVODE reports through this instead of printing: the core does no I/O. */
static void error_cb(int code, const char *module, const char *function, char *msg, void *user)
{
	struct cvt_sim *sim = user;
	(void)module;
	if (code < 0)
		snprintf(sim->solver_msg, sizeof sim->solver_msg, "%s: %s", function, msg);
}

static int solver_error(struct cvt_sim *sim, int flag, const char *call, struct cvt_error *err)
{
	char *name = CVodeGetReturnFlagName(flag);
	cvt_error_set(err, "solver failed at t = %.9g s: %s returned %s%s%s", sim->tn, call,
		      name ? name : "an error", sim->solver_msg[0] ? " — " : "", sim->solver_msg);
	free(name);
	return -1;
}

#define CHECK(sim, call, err) \
	do { \
		int flag_ = (call); \
		if (flag_ < 0) \
			return solver_error((sim), flag_, #call, (err)); \
	} while (0)

/* Error weights w_i = 1 / (rtol (|y_i| + floor_i)), the floors the
 * components declare. */
static int weights_cb(N_Vector yv, N_Vector wv, void *user)
{
	const struct cvt_sim *sim = user;
	const double *y = N_VGetArrayPointer(yv);
	double *w = N_VGetArrayPointer(wv), rtol = sim->model.p.rtol;
	for (int k = 0; k < sim->ny; k++)
		w[k] = 1 / (rtol * (fabs(y[k]) + sim->model.abs_floor[k]));
	return 0;
}

static void count_work(struct cvt_sim *sim)
{
	long nst = 0, nfe = 0;
	if (!sim->cvode)
		return;
	defer(sim, CVodeGetNumSteps(sim->cvode, &nst), "CVodeGetNumSteps");
	defer(sim, CVodeGetNumRhsEvals(sim->cvode, &nfe), "CVodeGetNumRhsEvals");
	sim->steps_before += nst;
	sim->rhs_before += nfe;
}

static void free_solver(struct cvt_sim *sim)
{
	if (sim->cvode)
		CVodeFree(&sim->cvode);
	if (sim->nls)
		SUNNonlinSolFree(sim->nls);
	if (sim->ls)
		SUNLinSolFree(sim->ls);
	if (sim->jac)
		SUNMatDestroy(sim->jac);
	sim->nls = NULL;
	sim->ls = NULL;
	sim->jac = NULL;
}

/* Starts a new segment at sim->t from sim->ycur. */
static int restart(struct cvt_sim *sim, struct cvt_error *err)
{
	memcpy(N_VGetArrayPointer(sim->y), sim->ycur, (size_t)sim->ny * sizeof sim->ycur[0]);
	sim->nroots = cvt_model_begin_segment(&sim->model, sim->t, sim->ycur);
	int lmm = cvt_model_stiffness(&sim->model, sim->t, sim->ycur) > STIFF_RATE ? CV_BDF : CV_ADAMS;
	if (sim->cvode && lmm != sim->lmm) {
		count_work(sim);
		free_solver(sim);
	}
	if (!sim->cvode) {
		sim->lmm = lmm;
		sim->cvode = CVodeCreate(lmm, sim->sunctx);
		if (!sim->cvode)
			return cvt_error_set(err, "solver failed: out of memory");
		CHECK(sim, CVodeSetErrHandlerFn(sim->cvode, error_cb, sim), err);
		CHECK(sim, CVodeInit(sim->cvode, rhs_cb, sim->t, sim->y), err);
		CHECK(sim, CVodeSetUserData(sim->cvode, sim), err);
		if (lmm == CV_ADAMS) {
			sim->nls = SUNNonlinSol_FixedPoint(sim->y, 0, sim->sunctx);
			if (!sim->nls)
				return cvt_error_set(err, "solver failed: out of memory");
			CHECK(sim, CVodeSetNonlinearSolver(sim->cvode, sim->nls), err);
		} else {
			sim->jac = SUNDenseMatrix(sim->ny, sim->ny, sim->sunctx);
			sim->ls = sim->jac ? SUNLinSol_Dense(sim->y, sim->jac, sim->sunctx) : NULL;
			if (!sim->ls)
				return cvt_error_set(err, "solver failed: out of memory");
			CHECK(sim, CVodeSetLinearSolver(sim->cvode, sim->ls, sim->jac), err);
		}
		CHECK(sim, CVodeSetMaxNumSteps(sim->cvode, -1), err);
		CHECK(sim, CVodeSetNoInactiveRootWarn(sim->cvode), err);
		if (lmm == CV_ADAMS)
			CHECK(sim, CVodeSetMaxOrd(sim->cvode, ADAMS_MAX_ORDER), err);
	} else {
		count_work(sim);
		CHECK(sim, CVodeReInit(sim->cvode, sim->t, sim->y), err);
	}
	CHECK(sim, CVodeWFtolerances(sim->cvode, weights_cb), err);
	/* CVODE would size the first step from the stop time when one is set, so
	 * a run that knows its next command (a replay) would step differently
	 * from one that does not (the live workbench); a fixed first step makes
	 * the step sequence independent of stops. Growth from it costs a few
	 * steps per restart. */
	CHECK(sim, CVodeSetInitStep(sim->cvode, INITIAL_STEP), err);
	CHECK(sim, CVodeRootInit(sim->cvode, sim->nroots, sim->nroots ? roots_cb : NULL), err);
	if (sim->nroots)
		CHECK(sim, CVodeSetRootDirection(sim->cvode, sim->model.event_dir), err);
	sim->tstop_set = NAN;
	sim->t_seg = sim->tn = sim->t;
	sim->taylor_ready = 0;
	sim->restart_pending = 0;
	return 0;
}

int cvt_sim_create(struct cvt_sim **out, const struct cvt_params *p, struct cvt_error *err)
{
	return cvt_sim_create_with(out, p, NULL, 0, err);
}

int cvt_sim_create_with(struct cvt_sim **out, const struct cvt_params *p,
			const struct cvt_component *const *extra, int nextra, struct cvt_error *err)
{
	*out = NULL;
	if (cvt_params_validate(p, err))
		return -1;
	struct cvt_sim *sim = calloc(1, sizeof *sim);
	if (!sim)
		return cvt_error_set(err, "out of memory");
	if (cvt_model_init_with(&sim->model, p, extra, nextra, err)) {
		free(sim);
		return -1;
	}
	sim->ny = sim->model.ny;
	if (SUNContext_Create(NULL, &sim->sunctx)) {
		free(sim);
		return cvt_error_set(err, "solver failed: cannot create a SUNDIALS context");
	}
	sim->y = N_VNew_Serial(sim->ny, sim->sunctx);
	sim->dky = N_VNew_Serial(sim->ny, sim->sunctx);
	if (!sim->y || !sim->dky) {
		cvt_sim_free(sim);
		return cvt_error_set(err, "out of memory");
	}
	/* fused vector kernels: without them CVODE's and CVodeGetDky's linear
	 * combinations fall back to chains of N_VLinearSum calls, the largest
	 * single cost of a run; CVODE's own vectors are clones and inherit it */
	if (N_VEnableFusedOps_Serial(sim->y, SUNTRUE) || N_VEnableFusedOps_Serial(sim->dky, SUNTRUE)) {
		cvt_sim_free(sim);
		return cvt_error_set(err, "out of memory");
	}
	cvt_model_initial_state(&sim->model, sim->ycur);
	sim->stored0 = cvt_model_stored_energy(&sim->model, 0, sim->ycur);
	sim->next_stop = INFINITY;
	sim->restart_pending = 1;
	*out = sim;
	return 0;
}

void cvt_sim_free(struct cvt_sim *sim)
{
	if (!sim)
		return;
	free_solver(sim);
	if (sim->y)
		N_VDestroy(sim->y);
	if (sim->dky)
		N_VDestroy(sim->dky);
	SUNContext_Free(&sim->sunctx);
	free(sim);
}

int cvt_sim_add_sampler(struct cvt_sim *sim, double every, unsigned flags,
			cvt_sample_fn fn, void *ctx, struct cvt_error *err)
{
	if (!(every > 0) || !isfinite(every))
		return cvt_error_set(err, "sample interval %g must be a positive number of seconds", every);
	if (sim->nsamplers == CVT_SIM_MAX_SAMPLERS)
		return cvt_error_set(err, "too many samplers");
	struct sampler *s = &sim->samplers[sim->nsamplers++];
	s->every = every;
	s->k = (long)ceil(sim->t / every - 1e-9);
	if (s->k < 0)
		s->k = 0;
	s->flags = flags;
	s->fn = fn;
	s->ctx = ctx;
	return 0;
}

double cvt_sim_time(const struct cvt_sim *sim) { return sim->t; }
const struct cvt_params *cvt_sim_params(const struct cvt_sim *sim) { return &sim->model.p; }
const struct cvt_model *cvt_sim_model(const struct cvt_sim *sim) { return &sim->model; }
void cvt_sim_set_next_stop(struct cvt_sim *sim, double t) { sim->next_stop = t; }

/* Builds the Taylor form of the last step's interpolant (CVODE's Nordsieck
 * polynomial, exactly): one CVodeGetDky per derivative order per step
 * instead of one per sample. */
static void build_taylor(struct cvt_sim *sim)
{
	int q = 1;
	defer(sim, CVodeGetLastOrder(sim->cvode, &q), "CVodeGetLastOrder");
	if (q > CVT_MAX_ORDER)
		q = CVT_MAX_ORDER;
	double factorial = 1;
	const double *d = N_VGetArrayPointer(sim->dky);
	for (int k = 0; k <= q; k++) {
		if (k > 0)
			factorial *= k;
		if (defer(sim, CVodeGetDky(sim->cvode, sim->tn, k, sim->dky), "CVodeGetDky") < 0)
			N_VConst(NAN, sim->dky);
		for (int j = 0; j < sim->ny; j++)
			sim->taylor[k][j] = d[j] / factorial;
	}
	sim->taylor_q = q;
	sim->taylor_ready = 1;
}

/* The state at time t, which lies in the segment's last step (or is t);
 * the first n components (ny, or nmotion without the ledger). */
static void state_at_n(struct cvt_sim *sim, double t, double *y, int n)
{
	if (sim->restart_pending) {
		memcpy(y, sim->ycur, (size_t)sim->ny * sizeof *y);
		return;
	}
	if (t == sim->tn) {
		memcpy(y, N_VGetArrayPointer(sim->y), (size_t)sim->ny * sizeof *y);
		return;
	}
	if (t < sim->t_seg)
		t = sim->t_seg;
	if (!sim->taylor_ready)
		build_taylor(sim);
	double s = t - sim->tn;
	int q = sim->taylor_q;
	for (int j = n; j < sim->ny; j++)
		y[j] = NAN;
	for (int j = 0; j < n; j++) {
		double v = sim->taylor[q][j];
		for (int k = q - 1; k >= 0; k--)
			v = v * s + sim->taylor[k][j];
		y[j] = v;
	}
}

static void state_at(struct cvt_sim *sim, double t, double *y)
{
	state_at_n(sim, t, y, sim->ny);
}

/* Delivers every sample before `limit` (or at it, when inclusive). */
static void emit_samples(struct cvt_sim *sim, double limit, int inclusive)
{
	double tol = time_tol(limit);
	for (int k = 0; k < sim->nsamplers; k++) {
		struct sampler *s = &sim->samplers[k];
		for (;;) {
			double ts = (double)s->k * s->every;
			if (inclusive ? ts > limit + tol : ts >= limit - tol)
				break;
			double y[CVT_MAX_STATES];
			struct cvt_point pt;
			double te = ts < sim->t_seg ? sim->t_seg : ts > sim->tn ? sim->tn : ts;
			int light = (s->flags & CVT_SAMPLE_LIGHT) != 0;
			state_at_n(sim, te, y, light ? sim->model.nmotion : sim->ny);
			cvt_model_point(&sim->model, te, y, !light, (s->flags & CVT_SAMPLE_GEOMETRY) != 0, &pt);
			pt.t = ts;
			s->fn(s->ctx, &pt);
			s->k++;
		}
	}
}

/* The segment ended at an event or a stop: the model switches its modes. */
static void apply_switch(struct cvt_sim *sim)
{
	if (sim->nroots)
		cvt_model_apply_events(&sim->model, sim->t, sim->ycur, sim->switch_events);
	if (sim->switch_at_stop)
		cvt_model_take_stops(&sim->model, sim->t, time_tol(sim->t), sim->ycur);
}

/* Switches the modes at the pending event or stop and starts a new segment there. */
static int take_switch(struct cvt_sim *sim, struct cvt_error *err)
{
	sim->switch_pending = 0;
	memcpy(sim->ycur, N_VGetArrayPointer(sim->y), (size_t)sim->ny * sizeof sim->ycur[0]);
	sim->t = sim->tn;
	apply_switch(sim); /* may adjust ycur (a stall sets wf = 0 exactly) */
	return restart(sim, err);
}

int cvt_sim_advance(struct cvt_sim *sim, double target, int stop_exactly, struct cvt_error *err)
{
	if (!(target >= sim->t - time_tol(sim->t)) || !isfinite(target))
		return cvt_error_set(err, "cannot advance from t = %g s to %g s", sim->t, target);
	if (!sim->restart_pending && stop_exactly && sim->tn > target) {
		/* the solver ran ahead (a frame without stop): restart at target,
		 * from the last step's interpolant; a switch beyond it will be
		 * found again */
		emit_samples(sim, target, 0);
		state_at(sim, target, sim->ycur);
		sim->t = target;
		sim->switch_pending = 0;
		sim->restart_pending = 1;
		return 0;
	}
	if (sim->restart_pending && restart(sim, err))
		return -1;
	long budget = STEP_BUDGET_BASE + (long)(STEP_BUDGET_PER_SECOND * (target - sim->t));
	long steps = 0;
	double *y = N_VGetArrayPointer(sim->y);
	for (;;) {
		emit_samples(sim, sim->tn < target ? sim->tn : target, 0);
		if (sim->deferred_flag)
			return solver_error(sim, sim->deferred_flag, sim->deferred_call, err);
		if (sim->switch_pending) {
			if (target < sim->tn)
				break;
			if (take_switch(sim, err))
				return -1;
			continue;
		}
		if (stop_exactly ? sim->tn == target : sim->tn >= target)
			break;
		double ahead = sim->tn + time_tol(sim->tn);
		double model_stop = cvt_model_next_stop(&sim->model, ahead);
		double tstop = model_stop;
		if (sim->next_stop > ahead && sim->next_stop < tstop)
			tstop = sim->next_stop;
		/* t_end too, so a run advanced in frames (the workbench, which
		 * goes on past it) takes the same steps as a headless one */
		if (sim->model.p.t_end > ahead && sim->model.p.t_end < tstop)
			tstop = sim->model.p.t_end;
		if (stop_exactly && target < tstop)
			tstop = target;
		if (isfinite(tstop) && tstop != sim->tstop_set) {
			CHECK(sim, CVodeSetStopTime(sim->cvode, tstop), err);
			sim->tstop_set = tstop;
		}
		if (++steps > budget)
			return cvt_error_set(err, "solver failed at t = %.9g s: more than %ld steps "
					     "to reach t = %g s (a mode too fast to follow with these parameters)",
					     sim->tn, budget, target);
		double tret;
		sim->solver_msg[0] = '\0';
		int flag = CVode(sim->cvode, sim->t_seg + 1.0, sim->y, &tret, CV_ONE_STEP);
		if (flag < 0)
			return solver_error(sim, flag, "CVode", err);
		sim->started = 1;
		sim->tn = tret;
		sim->taylor_ready = 0;
		for (int k = 0; k < sim->ny; k++)
			if (!isfinite(y[k]))
				return cvt_error_set(err, "solver failed at t = %.9g s: the state is not finite", tret);
		if (flag == CV_TSTOP_RETURN)
			sim->tstop_set = NAN; /* CVODE clears it once reached */
		sim->switch_at_stop = flag == CV_TSTOP_RETURN && tret >= model_stop - time_tol(model_stop);
		memset(sim->switch_events, 0, sizeof sim->switch_events);
		if (flag == CV_ROOT_RETURN)
			CHECK(sim, CVodeGetRootInfo(sim->cvode, sim->switch_events), err);
		/* a switch of the right-hand side: a new segment starts there, once
		 * every sample before it has come from this segment's interpolant */
		sim->switch_pending = flag == CV_ROOT_RETURN || sim->switch_at_stop;
	}
	if (target > sim->t)
		sim->t = target;
	return 0;
}

void cvt_sim_flush(struct cvt_sim *sim)
{
	emit_samples(sim, sim->t, 1);
}

/* The state at the current time becomes the start of a new segment. */
static void begin_change(struct cvt_sim *sim)
{
	if (sim->switch_pending && sim->t == sim->tn && !sim->restart_pending) {
		/* a command exactly at a switch: take the switch's modes first */
		sim->switch_pending = 0;
		state_at(sim, sim->t, sim->ycur);
		sim->restart_pending = 1;
		apply_switch(sim);
	}
	sim->switch_pending = 0;
	if (!sim->restart_pending) {
		state_at(sim, sim->t, sim->ycur);
		sim->restart_pending = 1;
	}
}

int cvt_sim_set(struct cvt_sim *sim, const struct cvt_param_info *pi, double value,
		struct cvt_error *err)
{
	struct cvt_params next = sim->model.p;
	int at_start = !sim->started && sim->t == 0;
	if (cvt_param_set(&next, pi, value, err) ||
	    (at_start ? cvt_params_validate(&next, err) : cvt_params_validate_running(&next, err)))
		return -1;
	char what[96];
	snprintf(what, sizeof what, "%s = %g", pi->name, value);
	double y[CVT_MAX_STATES];
	state_at(sim, sim->t, y);
	if (cvt_model_check_params(&sim->model, &next, sim->t, y, at_start, what, err))
		return -1;
	begin_change(sim);
	struct cvt_model *m = &sim->model;
	double stored_before = cvt_model_stored_energy(m, sim->t, sim->ycur);
	cvt_model_set_params(m, &next, sim->t, sim->ycur, at_start);
	if (at_start) {
		/* nothing has run yet: the initial state follows the parameters */
		sim->stored0 = cvt_model_stored_energy(m, 0, sim->ycur);
		sim->param_work = 0;
	} else {
		sim->param_work += cvt_model_stored_energy(m, sim->t, sim->ycur) - stored_before;
	}
	return 0;
}

int cvt_sim_ratio(struct cvt_sim *sim, enum cvt_ratio_command cmd, double value,
		  struct cvt_error *err)
{
	/* refused commands leave the run as it was: try on a copy first */
	double y[CVT_MAX_STATES];
	state_at(sim, sim->t, y);
	struct cvt_model trial = sim->model;
	if (cvt_model_ratio_command(&trial, sim->t, y, cmd, value, err))
		return -1;
	begin_change(sim);
	return cvt_model_ratio_command(&sim->model, sim->t, sim->ycur, cmd, value, err);
}

double cvt_sim_ratio_target(const struct cvt_sim *sim)
{
	return cvt_model_ratio_target(&sim->model, sim->t);
}

void cvt_sim_point(struct cvt_sim *sim, struct cvt_point *pt)
{
	double y[CVT_MAX_STATES];
	state_at(sim, sim->t, y);
	cvt_model_point(&sim->model, sim->t, y, 1, 1, pt);
}

long cvt_sim_steps(const struct cvt_sim *sim)
{
	long nst = 0;
	if (sim->cvode && CVodeGetNumSteps(sim->cvode, &nst) < 0)
		nst = 0;
	return sim->steps_before + nst;
}

long cvt_sim_rhs_evals(const struct cvt_sim *sim)
{
	long nfe = 0;
	if (sim->cvode && CVodeGetNumRhsEvals(sim->cvode, &nfe) < 0)
		nfe = 0;
	return sim->rhs_before + nfe;
}

double cvt_sim_energy_residual(struct cvt_sim *sim)
{
	double y[CVT_MAX_STATES], sources;
	state_at(sim, sim->t, y);
	double balance = cvt_model_ledger_balance(&sim->model, y, &sources);
	double d_stored = cvt_model_stored_energy(&sim->model, sim->t, y) - sim->stored0 - sim->param_work;
	double scale = fabs(sources);
	if (fabs(d_stored) > scale)
		scale = fabs(d_stored);
	if (scale < 1)
		scale = 1;
	return fabs(balance - d_stored) / scale;
}
