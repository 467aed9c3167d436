/*
 * The drive-line model (MODEL.md sections 1, 2, 5, 7): right-hand side,
 * initial state, derived quantities and the energy ledger. No I/O, no solver.
 *
 *   eps'  = i wf - wv                                   [11]
 *   T_s   = kt eps + ct eps'                            [5]
 *   T_p   = i T_s / eta   (T_s wf >= 0: power to the wheel)     [8]
 *         = i T_s * eta   (T_s wf <  0, eta_mode dissipative; note A;
 *                          MODEL.md tests T_s alone, the same while wf > 0)
 *   Jf wf' = T_e(wf) - T_bf(wf) - T_p                   [1] [9]
 *   Jv wv' = T_s - b_v wv |wv| - T_ex                   [10]
 *   x'    = rw wv
 *
 * Every place where the right-hand side is not smooth (efficiency switch at
 * T_s = 0, engine idle governor, bump edges, the rough road's floor at zero,
 * ratio kinks) is a *mode*: the
 * right-hand side uses the mode locked at the start of a solver segment and
 * extends smoothly past the switch, and the simulator finds the switch by
 * root finding and restarts there ("discontinuity locking"). That keeps each
 * segment analytic, so the integrator never steps over a switch.
 */
#ifndef CVTBENCH_MODEL_H
#define CVTBENCH_MODEL_H

#include "cvtbench/core/params.h"
#include "cvtbench/core/schedule.h"
#include "cvtbench/core/road.h"
#include "cvtbench/core/geometry.h"

enum cvt_state_index {
	CVT_Y_TWIST,      /* eps, rad */
	CVT_Y_WF,         /* flywheel = primary speed, rad/s */
	CVT_Y_WV,         /* wheel speed, rad/s */
	CVT_Y_X,          /* distance, m */
	CVT_Y_E_ENGINE,   /* int T_e wf, J */
	CVT_Y_L_FLYWHEEL, /* int T_bf wf, J */
	CVT_Y_L_CVT,      /* int wf (T_p - i T_s), J */
	CVT_Y_L_DAMPER,   /* int ct eps'^2, J */
	CVT_Y_L_DRAG,     /* int b_v |wv|^3, J */
	CVT_Y_W_ROAD,     /* int T_ex wv, J */
	CVT_NY
};

/* The locked modes of the current segment. */
struct cvt_modes {
	int power_back;   /* T_s wf < 0: power flows from wheel to flywheel */
	int below_idle;   /* engine=power and wf < w_idle */
	int in_bump;      /* irregular road: x inside bump `bump.j` */
	int road_floor;   /* rough road, rough_clip on: 1 + A n(x) < 0, m_road = 0 */
	int stalled;      /* wf held at 0: the CVT's losses hold the flywheel
			   * (dissipative mode; see cvt_model_stall_balance) */
	struct cvt_bump_cursor bump; /* the last bump starting at or before x */
};

struct cvt_model {
	struct cvt_params p;        /* the model's own copy */
	struct cvt_schedule sched;
	struct cvt_modes modes;
	/* derived constants, refreshed by cvt_model_refresh */
	double b_v;                 /* 1/2 rho cd A rw^3 */
	double T_roll;              /* crr m g rw */
	double T_grade;             /* m g sin(atan(grade)) rw */
};

/* Everything the channels, the summary and the tests read at one instant. */
struct cvt_point {
	double t;
	double y[CVT_NY];
	double ratio, ratio_rate;
	double twist_rate;          /* eps' */
	double v;                   /* vehicle speed rw wv, m/s */
	double T_s, T_p, T_e, T_bf, T_ex, T_drag;
	double m_road;
	int has_geometry;           /* the fields below are valid */
	struct cvt_geometry geom;
	double rp_dot, rs_dot, vax_p, vax_s;
};

#define CVT_GRAVITY 9.80665
#define CVT_V_EPS 0.1          /* m/s, rolling resistance smoothing */

/* Copies p, refreshes constants, starts the schedule: accelerate at t = 0. */
void cvt_model_init(struct cvt_model *m, const struct cvt_params *p);

/* Recomputes the derived constants after m->p changed. */
void cvt_model_refresh(struct cvt_model *m);

/* Initial state of MODEL.md section 5 (ledger zero); locks the modes. */
void cvt_model_initial_state(struct cvt_model *m, double y[CVT_NY]);

/*
 * Chooses every mode from the state at time t (a start, or after a parameter
 * change): the sign of T_s, wf against the idle speed, the bump under x.
 * A quantity exactly at its switch keeps the current mode. Switches found by
 * root finding are applied by the simulator, which knows the direction.
 */
void cvt_model_lock_modes(struct cvt_model *m, double t, const double y[CVT_NY]);

/* dy/dt under the locked modes. Returns 0, or 1 if a value is not finite. */
int cvt_model_rhs(const struct cvt_model *m, double t, const double y[CVT_NY],
		  double dy[CVT_NY]);

/* Derived quantities; geometry (a root solve) only when with_geometry. */
void cvt_model_point(const struct cvt_model *m, double t, const double y[CVT_NY],
		     int with_geometry, struct cvt_point *pt);

/* The fields of CVT_SAMPLE_LIGHT only (see sim.h); the others are NAN. */
void cvt_model_point_light(const struct cvt_model *m, double t, const double y[CVT_NY],
			   struct cvt_point *pt);

/* 1 + rough_amp n(x): the rough road's multiplier before its floor (a root). */
double cvt_model_rough_multiplier(const struct cvt_model *m, double x);

/* Wheel-shaft torque T_s for the state (the efficiency switch's root). */
double cvt_model_shaft_torque(const struct cvt_model *m, double t,
			      const double y[CVT_NY]);

/*
 * The damping rate ct / J_eff (1/s) of the shaft mode, J_eff the inertia
 * the spring sees between the wheel and the flywheel reflected through the
 * CVT (1/J_eff = 1/Jv + i^2 / (eta Jf)) at the largest ratio the run can
 * reach: a large value means a stiff system.
 */
double cvt_model_damping_rate(const struct cvt_model *m, double ratio_now);

/*
 * The flywheel's torque balance T_e - T_bf - T_p at wf = 0, just above zero
 * speed (*above: the CVT in the mode that wf > 0 would put it in) and just
 * below (*below). In dissipative mode T_p depends on the power's direction,
 * so the two differ; when *above < 0 < *below both push wf back to zero and
 * the flywheel stalls there (a sliding mode, like static friction).
 */
void cvt_model_stall_balance(const struct cvt_model *m, double t, const double y[CVT_NY],
			     double *above, double *below);

/* Stored energy 1/2 Jf wf^2 + 1/2 Jv wv^2 + 1/2 kt eps^2 with m's parameters. */
double cvt_model_stored_energy(const struct cvt_model *m, const double y[CVT_NY]);

#endif
