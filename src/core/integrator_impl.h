/*
 * The integrator's insides, shared by its sources in src/core only (the
 * public face is include/cvtbench/core/integrator.h):
 *
 *   integrator.c         create, start, step, read, count; errors
 *   integrator_erk.c     ERK8: DOP853 through ERKStep, stages, extensions
 *   integrator_events.c  ERK8's events: prescreen, screening, location
 *   integrator_bdf.c     CVODE BDF and its interpolant
 */
#ifndef CVTBENCH_INTEGRATOR_IMPL_H
#define CVTBENCH_INTEGRATOR_IMPL_H

#include "cvtbench/core/integrator.h"

#include <arkode/arkode_erkstep.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_matrix.h>

#include "erk_dop853.h"

#define INITIAL_STEP 1e-6 /* s: the first step of every segment, whatever stop follows */
#define BDF_MAX_ORDER 5
#define TAYLOR_MAX (BDF_MAX_ORDER + 1)
#define RING 16                /* >= the stages of a step */
#define MAX_SUB 6              /* pieces of the refined extension */

enum { NS = CVT_DOP853_STAGES, NS_FSAL = CVT_DOP853_STAGES_FSAL, NS_DENSE = CVT_DOP853_STAGES_DENSE };

/* inline: the events' loops call it for every event at every point */
static inline int sign_of(double v)
{
	return v > 0 ? 1 : v < 0 ? -1 : 0;
}

#define TSTOP_UNKNOWN (-INFINITY)

struct cvt_integrator {
	int n;
	int nsolve;              /* the leading components ERKStep integrates; the rest are quadratures */
	int weighted[NS], nweighted; /* the stages with a weight in b (DOP853's has four zeros) */
	double quad_norm_scale;  /* sqrt(nsolve / (n - tallies)): see cvt_integ_weights */
	cvt_rhs_fn rhs;
	void *user;
	SUNContext sunctx;
	N_Vector yv;             /* CVODE's output vector (serial: its dense solver needs one) */
	N_Vector ev;             /* ERKStep's (erk_nvector.h) */
	N_Vector dky;            /* CVODE's interpolant's derivatives */

	void *erk;               /* ARKODE ERKStep memory (created on first use) */
	ARKodeButcherTable table;
	void *cvode;             /* CVODE memory (created on first use) */
	SUNMatrix jac;
	SUNLinearSolver ls;
	enum cvt_method method;  /* of the current segment */
	int started;             /* a segment is running */

	double rtol, tol;        /* the caller's rtol; the one the method uses */
	double *abs_floor;

	int nroots, roots_cap;
	int screen_points;       /* ERK: event screening inside a step */
	cvt_roots_fn roots;
	int *dir;
	int *ref;                /* ERK: sign of g_k the next crossing leaves (0: not yet known) */
	double *g;               /* event values: at the step's end, */
	double *g2;              /* a trial point's, */
	double *t_found;         /* each crossing's time in the step, */
	double *g_ahead, *g_behind; /* either side of a point (a slope), */
	double *br_a, *br_ga, *br_b, *br_gb; /* and each crossing's bracket */
	double *slope_end;       /* ERK: g_k'(t) at the last step's end (slope_t), */
	double *slope_start;     /* at its start, */
	double *g3_prev;         /* and the previous step's Hermite g_k''' (prescreen) */
	double slope_t, h_hist;  /* where slope_end is valid; the previous step's length */
	int slope_ok, hist_ok;
	/* ERK: where the prescreen's cubics of the events that come near zero
	 * turn inside the last step (fractions of it, up to 2 nroots): screened
	 * too, so that a graze narrower than the points' spacing is seen */
	double *turn_u;
	int nturn;
	/* ERK: g at the last step's end (g_end_t) once it is the next step's
	 * start, so find_crossings need not evaluate it again (the forces
	 * law's events read the torques: 1/8 of the scooter's launch did) */
	double *g_end, g_end_t;
	int g_end_ok;

	double t_prev, t;        /* the last step [t_prev, t] */
	double *y_prev, *y;      /* states there */
	double *f_prev, *f;      /* derivatives there, when *_ok */
	int f_prev_ok, f_ok;
	/* the stop time the solver holds (NAN: none; TSTOP_UNKNOWN: any,
	 * after a ReInit or Reset, which keep the stop the solver held:
	 * SUNDIALS 6.4 has no ClearStopTime; the next step sets it anew) */
	double tstop_set;
	int resync;              /* ERK: ERKStep's own state is not (t, y) */

	double *stage[NS_DENSE]; /* ERK: the last step's stages, when dense_ok: stage_own's or */
	double *stage_own[NS_DENSE]; /* (1..12, stages_ok) the ring's entries (take_stages) */
	double *dense;           /* ERK: coefficients of the continuous extension, [component][7] */
	double *ring[RING];      /* ERK: where ERKStep's last evaluations wrote their whole derivatives, */
	double ring_t[RING];     /* their times, */
	int ring_pos;            /* and where the next one goes */
	int stages_ok;           /* stage[1..12] hold the last step's stages (from the ring) */
	int dense_ok;
	double *restage[NS];     /* ERK: stages of a re-step (root refinement) */
	double *substage[NS_DENSE]; /* ERK: stages of a piece of the refined extension */
	double *sub_y0[MAX_SUB + 1]; /* ERK: the pieces' start values (and the midpoint) */
	double *sub_dense[MAX_SUB]; /* ERK: the pieces' extensions */
	int pieces, refined_ok;  /* ERK: refine() has run for the last step */
	double *ywork, *ywork2;
	double *dense_rows[CVT_DOP853_DENSE_ROWS]; /* scratch of dense_coefficients */

	double *taylor_heap;      /* BDF: Taylor coefficients [order][component] of the last step */
	double taylor_tn;        /* BDF: CVODE's tn, the Taylor expansion's centre */
	int taylor_q, taylor_ok;

	long steps_before, rhs_before; /* work of solvers since freed or reinitialised */
	long own_evals;          /* evaluations made here (dense output, roots, derivatives) */
	int in_own;              /* inside one of them (cvt_integrator_own_eval) */
	double rhs_fail_t;       /* where the right-hand side last failed */
	int deferred;            /* an evaluation where no error can be returned failed */
	double deferred_t;
	char solver_msg[256];
};

/* integrator.c */
void cvt_integ_error_handler(int code, const char *module, const char *function, char *msg,
			     void *user);
/* A SUNDIALS failure in words: what failed at which time, the likely cause
 * and SUNDIALS' own message; no flag names. */
int cvt_integ_solver_failed(struct cvt_integrator *it, int flag, double t, struct cvt_error *err);
/* Returns a SUNDIALS call's failure in words. */
#define CHECK(it, call, err) \
	do { \
		int flag_ = (call); \
		if (flag_ < 0) \
			return cvt_integ_solver_failed((it), flag_, (it)->t, (err)); \
	} while (0)

/* The error weights of both solvers (the tolerance with the floors). */
int cvt_integ_weights(N_Vector yv, N_Vector wv, void *user);
/* Adds a freed or reinitialised solver's work to the counts. */
void cvt_integ_count_erk(struct cvt_integrator *it);
void cvt_integ_count_cvode(struct cvt_integrator *it);
/* A state that is not finite at tret, in words. */
int cvt_integ_not_finite(double tret, struct cvt_error *err);
typedef int (*cvt_integ_set_stop_fn)(void *mem, sunrealtype tstop);
/* Gives the solver the stop time if it changed (none: out of reach, as
 * neither solver here can clear one). */
int cvt_integ_set_stop(struct cvt_integrator *it, void *mem, cvt_integ_set_stop_fn set,
		       double tstop, struct cvt_error *err);
/* The solver's step to tret (its output, the first n components, in out)
 * becomes the last step. */
int cvt_integ_accept_step(struct cvt_integrator *it, N_Vector out, int n, double tret,
			  struct cvt_error *err);

/* integrator_erk.c */
int cvt_integ_start_erk(struct cvt_integrator *it, double t0, struct cvt_error *err);
int cvt_integ_erk_step(struct cvt_integrator *it, double tstop, int *found, struct cvt_error *err);
/* f at the start and at the end of the last step, computed on demand. */
const double *cvt_integ_f_start(struct cvt_integrator *it);
const double *cvt_integ_f_end(struct cvt_integrator *it);
/* The last step's own continuous extension. */
void cvt_integ_dense_eval(struct cvt_integrator *it, double t, double *y, int ncomp);
/* The state at t from a step from (t_prev, y_prev) ending exactly at t. */
void cvt_integ_restep(struct cvt_integrator *it, double t, double *ynew);
/* The extension behind state_at: refined where DOP853's own is not
 * accurate enough (refine). */
void cvt_integ_refined_eval(struct cvt_integrator *it, double t, double *y, int ncomp);

/* integrator_events.c */
/* The watched crossings of the last step: found[k] = +1/-1 and a bracket
 * of the first one; returns how many, or -1 with err filled. */
int cvt_integ_find_crossings(struct cvt_integrator *it, int *found, struct cvt_error *err);
/* After a step without a watched crossing: the reference signs follow g. */
void cvt_integ_follow_signs(struct cvt_integrator *it, const double *g);
/* it->g becomes the next step's start values (find_crossings reads them). */
void cvt_integ_keep_g_end(struct cvt_integrator *it);
/* Ends the last step at its first crossing. */
int cvt_integ_end_at_root(struct cvt_integrator *it, int *found, struct cvt_error *err);

/* integrator_bdf.c */
int cvt_integ_start_bdf(struct cvt_integrator *it, double t0, struct cvt_error *err);
int cvt_integ_bdf_step(struct cvt_integrator *it, double tstop, int *found, struct cvt_error *err);
/* The Taylor form of CVODE's interpolant about tn (the readings). */
void cvt_integ_build_taylor(struct cvt_integrator *it);

#endif
