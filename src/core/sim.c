/*
 * CVODE driver. One solver segment runs between two restarts; inside a
 * segment the right-hand side is analytic (the model's locked modes, the
 * schedule's current line). Segments end at
 *   - stop times: the schedule's next kink, the player's next command
 *     (cvt_sim_set_next_stop), t_end and, with stop_exactly, the advance
 *     target;
 *   - roots: T_s wf = 0 (power reverses: efficiency switch, dissipative
 *     mode only), wf = w_idle
 *     (power engine), x = the bump edges around x (irregular road),
 *     1 + rough_amp n(x) = 0 (the rough road's floor, rough_clip on);
 *   - commands: any set/ratio at the current time.
 * Each root has a direction (rootdir) so only the crossing that leaves the
 * current mode fires: a root sitting at the restart point cannot re-fire.
 *
 * Solver coordinates: the model's state with the wheel speed wv replaced by
 * the twist rate u = eps' = i wf - wv (same equations). The twist is the
 * integral of u, a small difference of two large speeds; controlling u's
 * error directly keeps the twist accurate without tightening the speeds.
 *
 * Method: Adams-Moulton with fixed-point iteration. The drive line is not
 * stiff at the study's parameters (fastest mode ~ 22 rad/s, damping ratio
 * ~ 0.05), so no Jacobian or linear solve is needed. Where the shaft's
 * damping rate ct/J_eff exceeds STIFF_RATE (a tiny flywheel or vehicle, a
 * huge damper) the segment runs with BDF and Newton iteration on a dense
 * difference-quotient Jacobian instead; the choice is made at each restart.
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

enum root_kind { ROOT_POWER_DIRECTION, ROOT_IDLE, ROOT_BUMP_BELOW, ROOT_BUMP_ABOVE, ROOT_ROAD_FLOOR,
		 ROOT_STALL_ABOVE, ROOT_STALL_BELOW };
#define MAX_ROOTS 6
#define CVT_MAX_ORDER 12 /* Adams */

/* Steps allowed per call of cvt_sim_advance before it gives up: generous for
 * a day-long run, small enough that a runaway corner fails in seconds. */
#define STEP_BUDGET_BASE 200000L
#define INITIAL_STEP 1e-6 /* s */
/* Adams order cap: on smooth roads order 6 takes fewer steps than the
 * default 12 (1418 against 1652 for the default case, 25 % fewer
 * instructions) and costs the same on rough ones */
#define ADAMS_MAX_ORDER 6
 /* |wf| below which a power reversal counts as wf crossing zero (the root
  * is located far closer; T_s crossing zero leaves wf large) */
#define STALL_SPEED 1e-6 /* rad/s */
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
	double segment_slope; /* di/dt inside the current segment */
	int switch_pending;   /* the solver stopped at a root or kink at tn that
			       * a later advance has not reached yet */
	int switch_roots[MAX_ROOTS];
	int switch_at_kink;
	int started;          /* a step has been taken: initial state is fixed */
	double ycur[CVT_NY];

	double stored0;       /* stored energy at t = 0 */
	double param_work;    /* stored-energy jumps from parameter changes */
	long steps_before, rhs_before; /* work of finished segments */

	int nroots;
	enum root_kind roots[MAX_ROOTS];
	int rootdir[MAX_ROOTS];
	double edge_below, edge_above; /* bump edges around x */

	/* the last step's interpolant as a Taylor polynomial about tn:
	 * y(t) = sum_k taylor[k] (t - tn)^k, built once per step on demand */
	N_Vector dky;
	double taylor[CVT_MAX_ORDER + 1][CVT_NY];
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

#define Z_TWIST_RATE CVT_Y_WV /* the slot of wv holds u in solver coordinates */

static void to_model(const struct cvt_sim *sim, double t, const double *z, double *y)
{
	memcpy(y, z, CVT_NY * sizeof *y);
	y[CVT_Y_WV] = cvt_schedule_ratio(&sim->model.sched, t) * z[CVT_Y_WF] - z[Z_TWIST_RATE];
}

static void to_solver(const struct cvt_sim *sim, double t, const double *y, double *z)
{
	memcpy(z, y, CVT_NY * sizeof *z);
	z[Z_TWIST_RATE] = cvt_schedule_ratio(&sim->model.sched, t) * y[CVT_Y_WF] - y[CVT_Y_WV];
}

static int rhs_cb(sunrealtype t, N_Vector zv, N_Vector zdot, void *user)
{
	const struct cvt_sim *sim = user;
	double y[CVT_NY];
	double *dz = N_VGetArrayPointer(zdot);
	to_model(sim, t, N_VGetArrayPointer(zv), y);
	int bad = cvt_model_rhs(&sim->model, t, y, dz);
	/* u' = i' wf + i wf' - wv', with the segment's own slope i' (at the
	 * segment's end the schedule has already turned the corner) */
	double i = cvt_schedule_ratio(&sim->model.sched, t);
	dz[Z_TWIST_RATE] = sim->segment_slope * y[CVT_Y_WF] + i * dz[CVT_Y_WF] - dz[CVT_Y_WV];
	return bad;
}

static int roots_cb(sunrealtype t, N_Vector zv, sunrealtype *g, void *user)
{
	const struct cvt_sim *sim = user;
	const double *y = N_VGetArrayPointer(zv);
	(void)t;
	for (int k = 0; k < sim->nroots; k++) {
		switch (sim->roots[k]) {
		case ROOT_POWER_DIRECTION: /* T_s wf: the power through the CVT */
			g[k] = (sim->model.p.kt * y[CVT_Y_TWIST] + sim->model.p.ct * y[Z_TWIST_RATE]) *
			       y[CVT_Y_WF];
			break;
		case ROOT_IDLE:
			g[k] = y[CVT_Y_WF] - sim->model.p.w_idle;
			break;
		case ROOT_BUMP_BELOW:
			g[k] = y[CVT_Y_X] - sim->edge_below;
			break;
		case ROOT_BUMP_ABOVE:
			g[k] = y[CVT_Y_X] - sim->edge_above;
			break;
		case ROOT_ROAD_FLOOR:
			g[k] = cvt_model_rough_multiplier(&sim->model, y[CVT_Y_X]);
			break;
		case ROOT_STALL_ABOVE:
		case ROOT_STALL_BELOW: {
			double ym[CVT_NY], above, below;
			to_model(sim, t, y, ym);
			cvt_model_stall_balance(&sim->model, t, ym, &above, &below);
			g[k] = sim->roots[k] == ROOT_STALL_ABOVE ? above : below;
			break;
		}
		}
	}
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

/* Which roots this segment needs, with the direction that leaves the mode. */
static void plan_roots(struct cvt_sim *sim)
{
	const struct cvt_model *m = &sim->model;
	const struct cvt_params *p = &m->p;
	int n = 0;
	if (m->modes.stalled) {
		/* held at wf = 0 until one side's balance lets it go */
		sim->roots[n] = ROOT_STALL_ABOVE;
		sim->rootdir[n++] = 1;
		sim->roots[n] = ROOT_STALL_BELOW;
		sim->rootdir[n++] = -1;
	} else if (p->eta_mode == CVT_ETA_DISSIPATIVE && p->eta < 1) {
		sim->roots[n] = ROOT_POWER_DIRECTION;
		sim->rootdir[n++] = m->modes.power_back ? 1 : -1;
	}
	if (p->engine == CVT_ENGINE_POWER) {
		sim->roots[n] = ROOT_IDLE;
		sim->rootdir[n++] = m->modes.below_idle ? 1 : -1;
	}
	if (p->load == CVT_LOAD_ROUGH && p->rough_clip) {
		sim->roots[n] = ROOT_ROAD_FLOOR;
		sim->rootdir[n++] = m->modes.road_floor ? 1 : -1;
	}
	if (p->load == CVT_LOAD_IRREGULAR) {
		const struct cvt_bump_cursor *b = &m->modes.bump;
		if (m->modes.in_bump) {
			sim->edge_below = b->xj;
			sim->edge_above = b->xj + CVT_BUMP_LENGTH;
		} else {
			sim->edge_below = b->j > 0 ? b->xj + CVT_BUMP_LENGTH : -INFINITY;
			sim->edge_above = cvt_bump_next_start(b);
		}
		if (isfinite(sim->edge_below)) {
			sim->roots[n] = ROOT_BUMP_BELOW;
			sim->rootdir[n++] = -1;
		}
		sim->roots[n] = ROOT_BUMP_ABOVE;
		sim->rootdir[n++] = 1;
	}
	sim->nroots = n;
}

/*
 * Error weights w_i = 1 / (rtol (|z_i| + abs_i)) in solver coordinates
 * (twist, wf, u, x, ledger). The floors are each component's small-signal
 * size: 0.01 rad of twist, 1 rad/s of speed, 0.1 rad/s of twist rate, 1 m,
 * 1 J. With u controlled directly the analytic spring limit is met to
 * 7e-8 rad at the default rtol.
 */
static const double weight_abs[CVT_NY] = { 1e-2, 1, 1e-1, 1, 1, 1, 1, 1, 1, 1 };
static int weights_cb(N_Vector yv, N_Vector wv, void *user)
{
	const struct cvt_sim *sim = user;
	const double *y = N_VGetArrayPointer(yv);
	double *w = N_VGetArrayPointer(wv), rtol = sim->model.p.rtol;
	for (int k = 0; k < CVT_NY; k++)
		w[k] = 1 / (rtol * (fabs(y[k]) + weight_abs[k]));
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
	to_solver(sim, sim->t, sim->ycur, N_VGetArrayPointer(sim->y));
	sim->segment_slope = cvt_schedule_ratio_rate(&sim->model.sched, sim->t);
	plan_roots(sim);
	double ratio_now = cvt_schedule_ratio(&sim->model.sched, sim->t);
	int lmm = cvt_model_damping_rate(&sim->model, ratio_now) > STIFF_RATE ? CV_BDF : CV_ADAMS;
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
			sim->jac = SUNDenseMatrix(CVT_NY, CVT_NY, sim->sunctx);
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
		CHECK(sim, CVodeSetRootDirection(sim->cvode, sim->rootdir), err);
	sim->tstop_set = NAN;
	sim->t_seg = sim->tn = sim->t;
	sim->taylor_ready = 0;
	sim->restart_pending = 0;
	return 0;
}

int cvt_sim_create(struct cvt_sim **out, const struct cvt_params *p, struct cvt_error *err)
{
	*out = NULL;
	if (cvt_params_validate(p, err))
		return -1;
	struct cvt_sim *sim = calloc(1, sizeof *sim);
	if (!sim)
		return cvt_error_set(err, "out of memory");
	if (SUNContext_Create(NULL, &sim->sunctx)) {
		free(sim);
		return cvt_error_set(err, "solver failed: cannot create a SUNDIALS context");
	}
	sim->y = N_VNew_Serial(CVT_NY, sim->sunctx);
	sim->dky = N_VNew_Serial(CVT_NY, sim->sunctx);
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
	cvt_model_init(&sim->model, p);
	cvt_model_initial_state(&sim->model, sim->ycur);
	sim->stored0 = cvt_model_stored_energy(&sim->model, sim->ycur);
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
		for (int j = 0; j < CVT_NY; j++)
			sim->taylor[k][j] = d[j] / factorial;
	}
	sim->taylor_q = q;
	sim->taylor_ready = 1;
}

/* The state at time t, which lies in the segment's last step (or is t);
 * the first n components (CVT_NY, or 4 for the mechanical state alone). */
static void state_at_n(struct cvt_sim *sim, double t, double *y, int n)
{
	if (sim->restart_pending) {
		memcpy(y, sim->ycur, CVT_NY * sizeof *y);
		return;
	}
	if (t == sim->tn) {
		to_model(sim, t, N_VGetArrayPointer(sim->y), y);
		return;
	}
	if (t < sim->t_seg)
		t = sim->t_seg;
	if (!sim->taylor_ready)
		build_taylor(sim);
	double s = t - sim->tn, z[CVT_NY];
	int q = sim->taylor_q;
	for (int j = n; j < CVT_NY; j++)
		z[j] = NAN;
	for (int j = 0; j < n; j++) {
		double v = sim->taylor[q][j];
		for (int k = q - 1; k >= 0; k--)
			v = v * s + sim->taylor[k][j];
		z[j] = v;
	}
	to_model(sim, t, z, y);
}

static void state_at(struct cvt_sim *sim, double t, double *y)
{
	state_at_n(sim, t, y, CVT_NY);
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
			double y[CVT_NY];
			struct cvt_point pt;
			double te = ts < sim->t_seg ? sim->t_seg : ts > sim->tn ? sim->tn : ts;
			int light = (s->flags & CVT_SAMPLE_LIGHT) != 0;
			state_at_n(sim, te, y, light ? CVT_Y_X + 1 : CVT_NY);
			if (light)
				cvt_model_point_light(&sim->model, te, y, &pt);
			else
				cvt_model_point(&sim->model, te, y, (s->flags & CVT_SAMPLE_GEOMETRY) != 0, &pt);
			pt.t = ts;
			s->fn(s->ctx, &pt);
			s->k++;
		}
	}
}

/*
 * The power reversed because wf reached zero (not T_s): if the balances on
 * both sides push wf back to zero, the flywheel stalls there. Otherwise the
 * solver would chatter between the two modes.
 */
static void stall_if_held(struct cvt_sim *sim)
{
	double *y = sim->ycur;
	double T_s = cvt_model_shaft_torque(&sim->model, sim->tn, y);
	if (!(fabs(y[CVT_Y_WF]) < STALL_SPEED) || T_s == 0)
		return;
	double above, below, wf = y[CVT_Y_WF];
	y[CVT_Y_WF] = 0;
	cvt_model_stall_balance(&sim->model, sim->tn, y, &above, &below);
	if (above < 0 && below > 0)
		sim->model.modes.stalled = 1;
	else
		y[CVT_Y_WF] = wf;
}

/* The segment ended on a root: switch the mode it belongs to. */
static void apply_roots(struct cvt_sim *sim)
{
	const int *found = sim->switch_roots;
	struct cvt_modes *md = &sim->model.modes;
	for (int k = 0; k < sim->nroots; k++) {
		if (!found[k])
			continue;
		switch (sim->roots[k]) {
		case ROOT_POWER_DIRECTION:
			md->power_back = found[k] < 0;
			stall_if_held(sim);
			break;
		case ROOT_STALL_ABOVE: /* the engine wins: turns forward */
			md->stalled = 0;
			md->power_back = cvt_model_shaft_torque(&sim->model, sim->tn, sim->ycur) < 0;
			break;
		case ROOT_STALL_BELOW: /* the load wins: turns backward */
			md->stalled = 0;
			md->power_back = cvt_model_shaft_torque(&sim->model, sim->tn, sim->ycur) >= 0;
			break;
		case ROOT_IDLE:
			md->below_idle = found[k] < 0;
			break;
		case ROOT_BUMP_ABOVE:
			if (md->in_bump) {
				md->in_bump = 0;
			} else {
				cvt_bump_cursor_forward(&md->bump);
				md->in_bump = 1;
			}
			break;
		case ROOT_ROAD_FLOOR:
			md->road_floor = found[k] < 0;
			break;
		case ROOT_BUMP_BELOW:
			if (md->in_bump) {
				md->in_bump = 0;
				cvt_bump_cursor_back(&md->bump);
			} else {
				md->in_bump = 1;
			}
			break;
		}
	}
}

/* Switches the modes at the pending root or kink and starts a new segment there. */
static int take_switch(struct cvt_sim *sim, struct cvt_error *err)
{
	sim->switch_pending = 0;
	to_model(sim, sim->tn, N_VGetArrayPointer(sim->y), sim->ycur);
	apply_roots(sim); /* may adjust ycur (a stall sets wf = 0 exactly) */
	struct cvt_schedule *sc = &sim->model.sched;
	if (sim->switch_at_kink) /* the ratio has arrived: hold it exactly */
		cvt_schedule_init(sc, sim->tn, sc->target, sc->rate, sc->kind, sc->target);
	sim->t = sim->tn;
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
		double kink = cvt_schedule_kink(&sim->model.sched);
		double tstop = kink > ahead ? kink : INFINITY;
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
		for (int k = 0; k < CVT_NY; k++)
			if (!isfinite(y[k]))
				return cvt_error_set(err, "solver failed at t = %.9g s: the state is not finite", tret);
		if (flag == CV_TSTOP_RETURN)
			sim->tstop_set = NAN; /* CVODE clears it once reached */
		sim->switch_at_kink = flag == CV_TSTOP_RETURN && tret >= kink - time_tol(kink);
		memset(sim->switch_roots, 0, sizeof sim->switch_roots);
		if (flag == CV_ROOT_RETURN)
			CHECK(sim, CVodeGetRootInfo(sim->cvode, sim->switch_roots), err);
		/* a switch of the right-hand side: a new segment starts there, once
		 * every sample before it has come from this segment's interpolant */
		sim->switch_pending = flag == CV_ROOT_RETURN || sim->switch_at_kink;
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
		apply_roots(sim);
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
	if (!at_start && (next.a != sim->model.p.a || next.L != sim->model.p.L)) {
		/* the ratio may lie outside a range narrowed earlier */
		struct cvt_geometry g;
		double now = cvt_schedule_ratio(&sim->model.sched, sim->t);
		if (cvt_geometry_solve(next.a, next.L, now, &g, err))
			return cvt_error_prefix(err, "%s = %g", pi->name, value);
	}
	if (sim->model.sched.kind == CVT_TARGET_VALUE &&
	    cvt_params_check_ratio(&next, sim->model.sched.target, err))
		return cvt_error_prefix(err, "%s = %g leaves the ratio target outside the range", pi->name, value);
	begin_change(sim);
	struct cvt_model *m = &sim->model;
	double stored_before = cvt_model_stored_energy(m, sim->ycur);
	struct cvt_params prev = m->p;
	m->p = next;
	cvt_model_refresh(m);
	if (next.rate != prev.rate)
		cvt_schedule_set_rate(&m->sched, sim->t, next.rate);
	if ((m->sched.kind == CVT_TARGET_MAX && next.ratio_max != prev.ratio_max) ||
	    (m->sched.kind == CVT_TARGET_MIN && next.ratio_min != prev.ratio_min))
		cvt_schedule_retarget(&m->sched, sim->t, m->sched.kind,
				      m->sched.kind == CVT_TARGET_MAX ? next.ratio_max : next.ratio_min);
	if (!sim->started && sim->t == 0) {
		/* nothing has run yet: the initial state follows the parameters */
		enum cvt_target kind = m->sched.kind;
		double target = kind == CVT_TARGET_MAX ? next.ratio_max :
				kind == CVT_TARGET_MIN ? next.ratio_min : m->sched.target;
		cvt_schedule_init(&m->sched, 0, next.ratio0, next.rate, kind,
				  kind == CVT_TARGET_VALUE && target == prev.ratio0 ? next.ratio0 : target);
		cvt_model_initial_state(m, sim->ycur);
		sim->stored0 = cvt_model_stored_energy(m, sim->ycur);
		sim->param_work = 0;
	} else {
		cvt_model_lock_modes(m, sim->t, sim->ycur);
		sim->param_work += cvt_model_stored_energy(m, sim->ycur) - stored_before;
	}
	return 0;
}

int cvt_sim_ratio(struct cvt_sim *sim, enum cvt_ratio_command cmd, double value,
		  struct cvt_error *err)
{
	struct cvt_model *m = &sim->model;
	enum cvt_target kind = CVT_TARGET_VALUE;
	double target = value;
	switch (cmd) {
	case CVT_ACCELERATE:
		kind = CVT_TARGET_MAX;
		target = m->p.ratio_max;
		break;
	case CVT_DECELERATE:
		kind = CVT_TARGET_MIN;
		target = m->p.ratio_min;
		break;
	case CVT_HOLD:
		target = cvt_schedule_ratio(&m->sched, sim->t);
		break;
	case CVT_RATIO:
		if (cvt_params_check_ratio(&m->p, value, err))
			return -1;
		break;
	}
	begin_change(sim);
	cvt_schedule_retarget(&m->sched, sim->t, kind, target);
	return 0;
}

void cvt_sim_point(struct cvt_sim *sim, struct cvt_point *pt)
{
	double y[CVT_NY];
	state_at(sim, sim->t, y);
	cvt_model_point(&sim->model, sim->t, y, 1, pt);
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
	double y[CVT_NY];
	state_at(sim, sim->t, y);
	double e_engine = y[CVT_Y_E_ENGINE];
	double d_stored = cvt_model_stored_energy(&sim->model, y) - sim->stored0 - sim->param_work;
	double losses = y[CVT_Y_L_FLYWHEEL] + y[CVT_Y_L_CVT] + y[CVT_Y_L_DAMPER] + y[CVT_Y_L_DRAG] +
			y[CVT_Y_W_ROAD];
	double scale = fabs(e_engine);
	if (fabs(d_stored) > scale)
		scale = fabs(d_stored);
	if (scale < 1)
		scale = 1;
	return fabs(e_engine - d_stored - losses) / scale;
}
