/*
 * One SUNDIALS solver behind one small interface: the simulator (sim.c)
 * drives segments of an ODE y' = f(t, y) between restarts and never calls
 * SUNDIALS itself. Two methods:
 *
 *   CVT_METHOD_ERK8  ARKODE ERKStep with an 8th-order embedded explicit
 *                    Runge-Kutta pair (non-stiff segments: the default);
 *   CVT_METHOD_BDF   CVODE BDF with Newton iteration on a dense
 *                    difference-quotient Jacobian (stiff segments).
 *
 * A segment starts at (t0, y0) with a method, error weights and a set of
 * event functions g_k(t, y) with directions; it ends where the caller
 * restarts. Inside a segment the caller takes one step at a time, never
 * past a stop time, and reads the solution anywhere inside the last step
 * from the method's continuous extension.
 *
 * Accuracy contract of cvt_integrator_state_at: within the last step, the
 * value differs from what a step ending exactly at t would give by at most
 * ~1e-7 relative to max(|value|, the component's absolute floor) at the
 * default tolerances; it never changes the trajectory (stepping does not
 * depend on where the solution is read). Measured (integrator.c): ERK8's
 * state_at is as close to the true solution as a run stopped at t; it
 * differs from such a run by up to the local error the tolerance allows
 * (~1e-6 of the floor on the drive line's twist rate) where the stop
 * changes which step ends at t. cvt_integrator_state_exact gives the step
 * ending exactly at t itself.
 *
 * Ownership: the integrator owns its SUNDIALS memory; `user` belongs to the
 * caller and must outlive the integrator. Failure: functions returning int
 * return 0 or -1 with err filled in words (the time, what failed and the
 * likely cause; never a SUNDIALS flag name alone). After a failure the
 * integrator stays at the last good step.
 */
#ifndef CVTBENCH_INTEGRATOR_H
#define CVTBENCH_INTEGRATOR_H

#include "cvtbench/core/error.h"

enum cvt_method { CVT_METHOD_ERK8, CVT_METHOD_BDF };

/* y' = f(t, y); returns 0, > 0 for a recoverable failure (the step is
 * retried smaller), < 0 for an unrecoverable one. */
typedef int (*cvt_rhs_fn)(double t, const double *y, double *dy, void *user);
/* Event values g[0..nroots-1] at (t, y); returns 0 or < 0 on failure. */
typedef int (*cvt_roots_fn)(double t, const double *y, double *g, void *user);

struct cvt_integrator;

/*
 * n: the state size (fixed for the integrator's life). The last nquad
 * (0 <= nquad < n) components are quadratures, integrals of the others
 * that f never reads (the energy ledger): ERK8 keeps them out of ERKStep's
 * vectors and out of its error test, and integrates them with each step's
 * own weights (the formula it applies to the rest), so its linear
 * combinations and norms run over n - nquad components; BDF treats them
 * as states.
 */
int cvt_integrator_create(struct cvt_integrator **out, int n, int nquad, cvt_rhs_fn rhs, void *user,
			  struct cvt_error *err);
void cvt_integrator_free(struct cvt_integrator *it);

/*
 * Starts a segment at (t0, y0[n]). Error weight of component k:
 * 1 / (tol (|y_k| + abs_floor[k])), tol = rtol for BDF and
 * cvt_integrator_erk_tolerance(rtol) for ERK8 (whose error estimator is of
 * lower order than its solution: see integrator.c). nroots event functions with
 * directions dir[k] (+1 rising only, -1 falling only, 0 both); an event
 * exactly at t0 does not fire. The first step is the same whatever stop
 * time follows, so stops never change the step sequence.
 */
int cvt_integrator_start(struct cvt_integrator *it, enum cvt_method method, double t0,
			 const double *y0, double rtol, const double *abs_floor, int nroots,
			 cvt_roots_fn roots, const int *dir, struct cvt_error *err);

/*
 * ERK8 looks for event crossings not only at each step's end but also at
 * `points` equally spaced times inside it (default 4, at most 16) on the
 * continuous extension, so that an event function that crosses zero and
 * comes back within one step (steps are long: ~2.8 rad of the drive
 * line's shaft mode) is still seen. A step is screened only where a cubic
 * Hermite through the events' values and slopes at its ends comes near
 * zero (or a history to estimate its error is missing: a segment's first
 * step); a screened step costs ~3 evaluations and ~10k instructions, an
 * unscreened one two evaluations of the event functions. A caller whose
 * events are all monotone within a step may pass 0. BDF: CVODE's own root finding
 * (step ends only; its steps are short).
 */
void cvt_integrator_set_screening(struct cvt_integrator *it, int points);

/*
 * After a step that ended at a root (CVT_STEP_ROOT): goes on past the
 * crossings found[k] without a new segment, each event now watched in the
 * direction that leaves the side it crossed to (-found[k]); the next step
 * starts at the root with the step size the method had. 0, or -1 where it
 * cannot (BDF: the caller starts a segment).
 */
int cvt_integrator_step_past(struct cvt_integrator *it, const int *found);

/* The cubic Hermite p(x) = c0 + c1 x + c2 x^2 + c3 x^3 on [0, 1] through
 * p(0) = g0, p'(0) = d0, p(1) = g1, p'(1) = d1, and its range there
 * [lo, hi]. The integrator's event prescreen and the peak trackers'
 * screens bound a function over a step with it. */
void cvt_hermite_cubic(double g0, double d0, double g1, double d1, double c[4], double *lo,
		       double *hi);
/* The largest value of c0 + c1 x + c2 x^2 + c3 x^3 on [0, u1]. */
double cvt_cubic_max(const double c[4], double u1);

enum cvt_step_result {
	CVT_STEP_OK,     /* an ordinary step */
	CVT_STEP_TSTOP,  /* landed exactly on tstop */
	CVT_STEP_ROOT    /* stopped at an event: see found[] */
};

/*
 * One step from the current time, landing exactly on tstop if the step
 * would pass it (tstop = INFINITY: none). On CVT_STEP_ROOT, found[k] is
 * +1/-1 for each event k that crossed (rising/falling), 0 otherwise, and
 * the step ends at the crossing (an event exactly at tstop is reported as
 * CVT_STEP_ROOT; the time then equals tstop). Stepping on without a new
 * start continues from the crossing. Returns the result (>= 0) or -1.
 */
int cvt_integrator_step(struct cvt_integrator *it, double tstop, int *found,
			struct cvt_error *err);

/* Time and state at the end of the last step (after start: t0, y0). */
double cvt_integrator_time(const struct cvt_integrator *it);
const double *cvt_integrator_state(const struct cvt_integrator *it);
/* Start of the last step, and the state there. */
double cvt_integrator_step_start(const struct cvt_integrator *it);
const double *cvt_integrator_start_state(const struct cvt_integrator *it);
/* f(t, y) at the start and at the end of the last step (for cheap bounds
 * over a step, e.g. screening sample grids for peaks). */
const double *cvt_integrator_start_derivative(const struct cvt_integrator *it);
const double *cvt_integrator_derivative(const struct cvt_integrator *it);

/*
 * The first ncomp components of the solution at t inside the last step
 * [step_start, time] from the continuous extension (t is clamped to it),
 * to the accuracy contract above. ERK8: the first reading in a step checks
 * the method's own extension against a step ending at the step's midpoint
 * and, where it is not accurate enough, builds a finer one (see
 * integrator_erk.c: refine; ~12 to ~80 evaluations once per step read, then cheap).
 */
void cvt_integrator_state_at(struct cvt_integrator *it, double t, double *y, int ncomp);

/*
 * The same from the method's own continuous extension alone, for screening
 * (e.g. a sample grid for candidate peaks): ERK8 costs 3 evaluations once
 * per step read, then ~30 instructions a component; its error is larger
 * than state_at's (measured: ~1e-5 relative to the floor on the drive
 * line's fastest mode at the default rtol). BDF: the same as state_at.
 */
void cvt_integrator_state_fast(struct cvt_integrator *it, double t, double *y, int ncomp);

/*
 * The state at t inside the last step from a step from step_start ending
 * exactly at t: what a run stopped at t gives, to rounding (ERK8, ~11
 * evaluations a call). BDF: the same as state_at.
 */
void cvt_integrator_state_exact(struct cvt_integrator *it, double t, double *y, int ncomp);

/* The tolerance ERK8 uses for the caller's rtol. */
double cvt_integrator_erk_tolerance(double rtol);

/* Work so far over all segments; rhs_evals counts the solvers'
 * evaluations and those made here (continuous extension, event refinement,
 * derivatives). */
long cvt_integrator_steps(const struct cvt_integrator *it);
long cvt_integrator_rhs_evals(const struct cvt_integrator *it);
/* Whether the evaluation of f in progress is one the integrator makes for
 * itself (the continuous extension, event roots, the prescreen's slopes),
 * which depend on what is read, rather than one of the solver's steps. */
int cvt_integrator_own_eval(const struct cvt_integrator *it);

#endif
