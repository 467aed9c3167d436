/*
 * Centrifugal clutch on the secondary shaft (doc/MODEL.md "Final drive and
 * clutch"), with its stick/slip logic as pure functions. SI inside (rad/s, N, m, N*m).
 *
 * Shoes (n_sh of mass m_sh, centre of gravity at r_cg, held in by springs of
 * force F_sh at the engagement position) on the secondary (speed w_2 = i w_f)
 * rub a drum of radius R_d on the bell (speed w_b, inertia J_b):
 *   F_n   = max(0, m_sh r_cg w_2^2 - F_sh)         per shoe
 *   T_cc  = n_sh mu_c R_d F_n s                    capacity
 *   w_2,e = sqrt(F_sh/(m_sh r_cg))                 first torque
 * s is the self-energising factor of leading shoes (the first specification
 * left it out; its calibration note asked for 1 .. 1.5): the friction moment about a
 * leading shoe's pivot presses it on, s = 1/(1 - q) in the drive direction
 * (w_2 > w_b). The same shoe trails when the bell overruns (w_b > w_2, engine
 * braking): s' = 1/(1 + q) with q = 1 - 1/s. s = 1 is a floating shoe.
 *
 * Slipping (w_2 != w_b): T_c = T_cc sign(w_2 - w_b) (capacity of that
 * direction); the secondary delivers T_2 = T_c.
 *
 * Locked (w_b = w_2), the clutch carries T_req, derived from the slipping
 * equations with w_b = w_2 = i w_f held for all t:
 *   flywheel   J_f w_f' = A - e i T_2,         A = T_e - T_bf
 *   bell       J_b w_b' = T_2 - T_s/N_fd
 *   constraint w_b' = i w_f' + i' w_f
 * where e = 1/eta when power flows to the wheel (T_2 >= 0), e = eta when it
 * flows back (doc/MODEL.md "The CVT's efficiency and its direction";
 * eta_mode = paper: e = 1/eta always). With
 * B = T_s/N_fd + J_b i' w_f (the load on the bell plus the torque that keeps
 * it on the constraint while the ratio moves):
 *   (J_f + e i^2 J_b) w_f' = A - e i B
 *   T_req = B + J_b i w_f' = (J_f B + J_b i A)/(J_f + e i^2 J_b)
 * The bell's inertia reaches the flywheel as e i^2 J_b: through the CVT,
 * with the efficiency of the power's direction. The sign of T_req is the
 * sign of J_f B + J_b i A whatever e is (the denominator is positive), so the
 * direction, and with it e, is decided without iteration; J_f B + J_b i A is
 * also the event value of the power-direction switch while locked.
 *
 * In the forces law i' depends on T_2 (torque cam, tau_2), so T_req solves
 * T = T_req(i'(T)): cvt_clutch_locked_solve iterates that scalar equation.
 *
 * Events: lock when w_2 - w_b crosses 0 (slipping) and |T_req| <= T_cc
 * there; unlock when T_req leaves [-T_cc', T_cc] (locked). Engagement: the
 * corner of max(0, ...) at w_2 = w_2,e.
 */
#ifndef CVTBENCH_CLUTCH_H
#define CVTBENCH_CLUTCH_H

#include "cvtbench/core/error.h"

/* The `clutch` parameter's values: how the drive engages (doc/MODEL.md
 * "Belt slip and primary engagement"). */
enum cvt_clutch_kind { CVT_CLUTCH_OFF, CVT_CLUTCH_SHOE, CVT_CLUTCH_PRIMARY };

struct cvt_clutch_spec {
	int n_shoes;
	double m_shoe;        /* kg, each */
	double r_shoe;        /* m, centre of gravity of a shoe */
	double F_shoe;        /* N, spring force per shoe at the engagement position */
	double mu;            /* lining friction */
	double R_drum;        /* m */
	double J_bell;        /* kg*m^2 */
	double self_energise; /* s >= 1, drive direction */
};

/* Checks the spec; the message names the quantity and its range. */
int cvt_clutch_check(const struct cvt_clutch_spec *c, struct cvt_error *err);

/* Per-shoe normal force, and the capacity in the drive (dir >= 0) or
 * overrun (dir < 0) direction, at secondary speed w_2. */
double cvt_clutch_shoe_force(const struct cvt_clutch_spec *c, double w_2);
double cvt_clutch_capacity(const struct cvt_clutch_spec *c, double w_2, int dir);
/* Both at once (the same values bit for bit): the coupling's every
 * evaluation needs both. */
void cvt_clutch_capacities(const struct cvt_clutch_spec *c, double w_2, double *fwd, double *back);

/* w_2,e, and the spring force that puts it at a given speed. */
double cvt_clutch_engage_speed(const struct cvt_clutch_spec *c);
double cvt_clutch_spring_for(const struct cvt_clutch_spec *c, double w_2e);

/*
 * Slipping torque dir T_cc(dir), dir = +1 while w_2 > w_b, -1 while w_b > w_2.
 * The direction is part of the mode, frozen between events, not sign(w_2 -
 * w_b) evaluated in the right-hand side: a step that crosses w_2 = w_b would
 * otherwise average the two signs and step over the lock (a fixed-step
 * prototype did exactly that: a sliding mode that never locked).
 */
double cvt_clutch_slip_torque(const struct cvt_clutch_spec *c, double w_2, int dir);

/* The drive line at one instant, as the locked equations need it. */
struct cvt_clutch_line {
	double J_f;      /* flywheel (+ primary, + secondary reflected) */
	double A;        /* T_e - T_bf, N*m */
	double T_load;   /* T_s / N_fd, N*m on the bell */
	double i, w_f;
	double eta;
	int eta_paper;   /* 1: e = 1/eta in both directions */
	/* +1: e = 1/eta, -1: e = eta, 0: by the sign of T_req (a model locks
	 * the power's direction for a segment and finds its switch as an event) */
	int e_mode;
};

struct cvt_clutch_locked {
	double T_req;    /* N*m through the clutch */
	double dw_f;     /* w_f' */
	double e;        /* 1/eta or eta, the one used */
	double direction;/* J_f B + J_b i A: sign of T_req, smooth */
};

/* T_req and w_f' for a given ratio rate i'. */
void cvt_clutch_locked_eval(const struct cvt_clutch_spec *c, const struct cvt_clutch_line *l,
			    double i_dot, struct cvt_clutch_locked *out);

/*
 * The forces law's fixed point: i_dot(T_2, ctx) gives i' for a trial
 * secondary torque; returns 0 with out filled when |T - T_req(i'(T))| <=
 * tol (N*m): secant steps, and where they do not settle (a stiff shift law,
 * the cam's corner) a bracket and Illinois' rule; else -1 with the last
 * iterate in out. A secant root the torque does not flow to from the load
 * (h(T_load) points away from it, or h changes sign halfway) is refused:
 * 1 with the root that steps from the load the way h points reach, else -1
 * with the refused one (doc/MODEL.md "Clutch unlock"). i_dot's last call is
 * always at out's own trial torque.
 */
int cvt_clutch_locked_solve(const struct cvt_clutch_spec *c, const struct cvt_clutch_line *l,
			    double (*i_dot)(double T_2, void *ctx), void *ctx, double tol,
			    struct cvt_clutch_locked *out);
/*
 * A warm start of cvt_clutch_locked_solve (doc/MODEL.md "Locked solve's
 * warm start"): the root of the last solve and the secant's slope h'
 * there (NAN: not known); ok = 0: none (a segment's first solve).
 */
struct cvt_clutch_warm {
	double T, slope;
	int ok;
};
/*
 * cvt_clutch_locked_solve from w's root, its first step with w's slope,
 * where w has one (else, and where the secant does not settle in a few
 * steps, cvt_clutch_locked_solve itself); w becomes the root found and the
 * slope of the secant's last step (ok = 0 after a failure). The root is the
 * same one to the tolerance where h has one root near; w = NULL is
 * cvt_clutch_locked_solve.
 */
int cvt_clutch_locked_solve_warm(const struct cvt_clutch_spec *c, const struct cvt_clutch_line *l,
				 double (*i_dot)(double T_2, void *ctx), void *ctx, double tol,
				 struct cvt_clutch_warm *w, struct cvt_clutch_locked *out);
/*
 * A stable root of the same equation inside the capacities [lo, hi] =
 * [-T_cc', T_cc] (h(T) = T_req(i'(T)) - T falls through it): the one the
 * torque reaches from T_load following h's sign, else one between the
 * ends where h(lo) > 0 > h(hi) (slipping either way the slip would turn
 * back); Illinois' rule on the bracket. Returns 0 with out filled; -1
 * without one (out untouched) or when it does not settle. doc/MODEL.md
 * "Clutch unlock": under a stiff shift law (|dT_req/dT| >> 1) the equation
 * has roots far past the capacities beside this one, which the secant can
 * reach first.
 */
int cvt_clutch_locked_solve_within(const struct cvt_clutch_spec *c, const struct cvt_clutch_line *l,
				   double (*i_dot)(double T_2, void *ctx), void *ctx, double lo,
				   double hi, double tol, struct cvt_clutch_locked *out);
/*
 * The same from another start: the stable root the torque reaches from
 * start (kept inside [lo, hi]) following h's sign. From lo, the lowest
 * stable root of the interval: the lock's far root below the cam's corner,
 * which the root from the load leaves where the load crosses the unstable
 * root between (doc/MODEL.md "The far root kept").
 */
int cvt_clutch_locked_solve_from(const struct cvt_clutch_spec *c, const struct cvt_clutch_line *l,
				 double (*i_dot)(double T_2, void *ctx), void *ctx, double start, double lo,
				 double hi, double tol, struct cvt_clutch_locked *out);

/*
 * The fold at the torque cam's corner (doc/MODEL.md "The fold's sliding
 * mode"): with c_q > 0, h(T) = T_req(i'(T)) - T has a kink maximum at
 * T = 0, and where sigma = h(0) falls through 0 the lock's stable root
 * (just above 0) and its unstable partner (just below) meet and vanish.
 * cvt_clutch_fold_at measures the corner: sigma, the one-sided slopes h'(0-)
 * and h'(0+) (difference quotients over delta), and whether the state is
 * on the fold (returns 1): a kink maximum (h'(0-) > 0 > h'(0+)) with
 * sigma <= reach |h'(0+)|, the near root (or what is left of it) within
 * reach (N*m) of the corner.
 */
struct cvt_clutch_fold {
	double sigma;   /* h(0), N*m */
	double d_minus; /* h'(0-): > 0, no root continues below the corner */
	double d_plus;  /* h'(0+): < 0 */
};
int cvt_clutch_fold_at(const struct cvt_clutch_spec *c, const struct cvt_clutch_line *l,
		       double (*i_dot)(double T_2, void *ctx), void *ctx, double delta,
		       double reach, struct cvt_clutch_fold *f);
/*
 * The fold's sliding mode in its boundary layer: the ratio rate
 *   u = i'(0) + gain sigma / (dT_req/di')
 * (dT_req/di' = J_f J_b w_f / (J_f + e i^2 J_b) > 0, w_f > 0), which holds
 * the state within sigma ~ sigma_eq = O(1/gain) of the fold surface; the
 * torque T = T_req(u) = (1 + gain) sigma lies between the two branches
 * while the mode holds. out: the locked line at u (T_req is the sliding
 * torque); *rate: u; *leave: the exit event's value, min(-T, -h(T)) > 0
 * inside the mode: it falls through 0 where T rises through 0 (the near
 * root is back) or reaches the far root (h(T) = 0: the hull's other end).
 * i_dot's last call is at T (the thrusts of the torque carried: a ratio
 * stop decides by them). Returns -1 where the layer is not defined
 * (w_f <= 0).
 */
int cvt_clutch_fold_layer(const struct cvt_clutch_spec *c, const struct cvt_clutch_line *l,
			  double (*i_dot)(double T_2, void *ctx), void *ctx, double gain,
			  struct cvt_clutch_locked *out, double *rate, double *leave);

/* Slipping forward (w_2 > w_b: drive, and the open clutch at standstill),
 * slipping backward (the bell overruns), locked. */
enum cvt_clutch_mode { CVT_CLUTCH_SLIP_FWD, CVT_CLUTCH_SLIP_BACK, CVT_CLUTCH_LOCKED };

/* The direction of a slipping mode (+1, -1; 0 when locked). */
int cvt_clutch_mode_dir(enum cvt_clutch_mode mode);

/*
 * Event values:
 *   ENGAGE  w_2 - w_2,e (corner of the shoe force, clutch state 0 <-> 1)
 *   LOCK    slipping forward: w_2 - w_b, backward: w_b - w_2, falling
 *           through 0 (lock if T_req fits there, else the slip reverses);
 *           locked: 1
 *   UNLOCK  locked: min(T_cc - T_req, T_cc' + T_req) falls through 0;
 *           slipping: 1
 * cvt_clutch_mode_after decides the mode at a restart.
 */
enum cvt_clutch_event { CVT_CLUTCH_EV_ENGAGE, CVT_CLUTCH_EV_LOCK, CVT_CLUTCH_EV_UNLOCK,
			CVT_CLUTCH_EV_N };

void cvt_clutch_events(const struct cvt_clutch_spec *c, enum cvt_clutch_mode mode,
		       double w_2, double w_b, double T_req, double g[CVT_CLUTCH_EV_N]);

/* The mode at a restart: slipping in the direction of w_2 - w_b when the
 * speeds differ by more than tol rad/s; when they match, locked if T_req
 * fits the capacity of its direction, else slipping the way T_req pushes
 * (T_req > T_cc: the secondary runs ahead). */
enum cvt_clutch_mode cvt_clutch_mode_after(const struct cvt_clutch_spec *c, double w_2,
					   double w_b, double T_req, double tol);

/*
 * The same stick/slip logic for any capacity (the shoe clutch's above, the
 * belt's on the primary below): the capacities of the two directions,
 * cap_fwd (the secondary drives, w_2 > w_b) and cap_back (>= 0 each).
 *   margin: min(cap_fwd - T_req, cap_back + T_req), the unlock event
 *   mode:   as cvt_clutch_mode_after
 */
double cvt_coupling_unlock_margin(double cap_fwd, double cap_back, double T_req);
enum cvt_clutch_mode cvt_coupling_mode_after(double cap_fwd, double cap_back, double w_2,
					     double w_b, double T_req, double tol);

/*
 * The belt slipping on the primary (doc/MODEL.md "Belt slip and primary
 * engagement"): the capacity on the primary T_cap,1 = 2 mu_b F_1 r_p /
 * cos(alpha) from the clamp force F_1 >= 0, referred to the secondary
 * through the ratio and the efficiency of the power's direction:
 *   T_p = e i T_2,  |T_p| <= T_cap,1  <=>  |T_2| <= T_cap,1 / (e i)
 * dir >= 0: the primary drives (e = 1/eta), dir < 0: the wheel drives
 * (e = eta; paper: 1/eta always).
 */
double cvt_belt_slip_capacity(double T_cap1, double i, double eta, int eta_paper, int dir);
/* Both directions at once (the coupling's every evaluation needs both). */
void cvt_belt_slip_capacities(double T_cap1, double i, double eta, int eta_paper, double *fwd, double *back);

/* Clutch state channel: 0 open (no capacity), 1 slipping, 2 locked;
 * engaged: past the engagement event's root (its side: the shoe force's
 * sign, or the belt's clamp, except at the root itself, where the force is
 * 0 and the segment after it is already the engaged one). */
int cvt_clutch_state(enum cvt_clutch_mode mode, int engaged);

#endif
