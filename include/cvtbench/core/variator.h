/*
 * The mechanical variator (doc/MODEL.md "The variator's forces law"): rollers on a ramp in the
 * primary, contra spring and torque cam in the secondary, belt statics and
 * Ide's shift law. Pure functions of an explicit spec, SI inside (m, rad,
 * kg, N, N/m, N*m); the geometry is doc/MODEL.md "Ratio schedule and belt
 * geometry" (cvt_geometry_solve).
 *
 * Sheave travel from the position at ratio_min:
 *   x_p = 2 tan(alpha) (r_p - r_p,min),   x_s = 2 tan(alpha) (r_s,max - r_s)
 * Ramp (angle phi between the roller's path and the radial plane, so
 * dr_r/dx = cot phi):
 *   phi(x) = phi_0 + k clamp(x, 0, x_max),   k = (phi_1 - phi_0)/x_max
 *   r_r(x) = r_r0 + ln(sin phi(x)/sin phi_0)/k          0 <= x <= x_max
 *          = r_r0 + x cot phi_0                          k = 0
 *   and beyond the ramp's ends the path is straight at the end angle:
 *   r_r(x) = r_r(x_max) + (x - x_max) cot phi_1 for x > x_max (the first
 *   specification's formula, with min(x, x_max) inside phi, froze r_r
 *   there, which contradicts dr_r/dx = cot phi_1), r_r0 + x cot phi_0 for x < 0.
 * Forces:
 *   F_p  = N_r m_r w_f^2 r_r(x_p) cot phi(x_p) - (F_p0 + k_p x_p)
 *   F_s  = F_s0 + k_s x_s + kappa max(T_2, 0)/(r_cam tan theta_cam)
 *   F_p* = Q F_s,  Q = (gamma_1/gamma_2)(1 + c_Q tau_2),  tau_2 = |T_2|/T_cap,2
 *   T_cap,1 = 2 mu_b F_1 r_p / cos alpha,  T_cap,2 = 2 mu_b F_s r_s / cos alpha
 *   belt_use = max(|T_p|/T_cap,1, |T_2|/T_cap,2)
 * Shift law (Ide):
 *   i' = k_shift |w_f| (F_p - F_p*)/max(F_p*, 1 N),   0 on a stop while the
 *   imbalance pushes into it.
 * Roller mass that would hold a (scheduled) ratio:
 *   m_r,eq = (F_p* + F_p0 + k_p x_p)/(N_r w_f^2 r_r cot phi)
 */
#ifndef CVTBENCH_VARIATOR_H
#define CVTBENCH_VARIATOR_H

#include <math.h>

#include "cvtbench/core/error.h"
#include "cvtbench/core/geometry.h"
#include "cvtbench/core/pchip.h"

/* The primary's kind (doc/MODEL.md "Ramp, flyweight and helix profiles"). */
enum cvt_primary_kind { CVT_PRIMARY_ROLLERS, CVT_PRIMARY_FLYWEIGHT };

struct cvt_variator_spec {
	double a, L, alpha;          /* centre distance m, belt length m, groove half angle rad */
	double ratio_min, ratio_max;
	int n_rollers;
	double m_roller;             /* kg, each */
	double r_roller0;            /* m, roller radius with the sheaves wide apart */
	double phi_0, phi_1;         /* rad, ramp angle at both ends */
	double ramp_travel;          /* m, x_max */
	double F_p0, k_p;            /* primary spring: N, N/m */
	double F_s0, k_s;            /* contra spring: N, N/m */
	double r_cam, theta_cam;     /* torque cam: m, rad */
	double kappa;                /* share of torque on the movable half */
	double c_q;                  /* torque term of the thrust ratio */
	double k_shift;              /* shift-rate gain, 1/rad */
	double mu_belt;              /* belt-sheave friction */
	/* the profiles (doc/MODEL.md "Ramp, flyweight and helix profiles"),
	 * tables in SI; n = 0: none (the two-angle ramp, the constant
	 * theta_cam) */
	struct cvt_pchip ramp_profile; /* roller radius r_r(x_p), m over m */
	int primary;                 /* enum cvt_primary_kind */
	int n_fly;                   /* flyweights */
	double m_fly;                /* kg, each (its centre of mass at the roller's centre) */
	double fly_pivot_r;          /* m, the arm's pivot radius r_v */
	double fly_arm;              /* m, pivot to roller centre l */
	double fly_roller_r;         /* m, the arm's roller radius rho */
	double fly_pivot_z;          /* m, the pivot's axial distance from the ramp's datum at x_p = 0 */
	struct cvt_pchip fly_ramp;   /* ramp height h(q) toward the sheave, m over radius m */
	struct cvt_pchip helix;      /* helix angle theta(x_s), rad over m */
	double k_torsion;            /* secondary torsion spring, N*m/rad */
	double torsion_preload;      /* its twist at x_s = 0, rad */
	/* shift friction (doc/MODEL.md "Shift friction and hysteresis"):
	 * Coulomb friction of the sliding sheaves (N) and of the torque cam's
	 * contact on its helix; all 0: today's frictionless law */
	double F_fric_p, F_fric_s, mu_cam;
	double fric_static;          /* static over kinetic friction, >= 1 (0 reads as 1) */
};

/* The flyweight's cache: the contact radius q over the primary's travel at
 * CVT_FLY_NODES equal steps, with its exact slopes (built once by
 * cvt_variator_init); an evaluation interpolates it and corrects once. */
#define CVT_FLY_NODES 129
/* The secondary's twist phi(x_s) = int dx/(r_h tan theta(x)) over the
 * helix table, at CVT_HELIX_NODES equal steps. */
#define CVT_HELIX_NODES 129

/* A ramp shorter than this share of the primary's travel x_p(ratio_max) is
 * a corner: its thrust would change from phi_0's to phi_1's within less
 * ratio than the solver resolves (doc/MODEL.md "Stiff corners"); the
 * variator takes it as straight at phi_1. */
#define CVT_RAMP_CORNER 1e-6

/* A spec with its reference geometry solved once. */
struct cvt_variator {
	struct cvt_variator_spec s;
	double rp_min, rs_max;       /* m, radii at ratio_min */
	double xp_max;               /* m, x_p at ratio_max */
	double k_ramp;               /* rad/m */
	/* the constant angles' functions, once (the right-hand side's hot path) */
	double tan_alpha, cos_alpha, tan_cam, tan_phi_0, tan_phi_1;
	double cam_per_torque;       /* kappa / (r_cam tan theta_cam), 1/m */
	double capacity_per_force;   /* 2 mu / cos alpha */
	struct cvt_geometry_table geometry; /* over the ratio range and a margin */
	/* the profiles (doc/MODEL.md "Ramp, flyweight and helix profiles") */
	int profiled_primary;        /* a ramp table or the flyweight */
	int profiled_secondary;      /* a helix table or a torsion spring */
	double xs_max;               /* m, x_s at ratio_max */
	double primary_curvature;    /* 1/m, max |d ln(dr/dx)/dx| of the table's lever */
	double helix_curvature;      /* 1/m, max |theta'|/(sin theta cos theta) */
	double fly_x0, fly_dx;       /* the flyweight's cache: first node, step (m) */
	double fly_q[CVT_FLY_NODES], fly_dq[CVT_FLY_NODES]; /* q (m) and dq/dx there */
	double helix_x0, helix_dx;   /* the twist's cache */
	double helix_phi[CVT_HELIX_NODES], helix_f[CVT_HELIX_NODES]; /* rad, rad/m */
	double profile_lo, profile_hi; /* x_p of the primary table's ends (NAN: none) */
	double n_m;                  /* kg, the rollers' or flyweights' mass, all of them */
	/* cvt_variator_has_friction, once: the forces law asks it a few
	 * times a right-hand side (the locked clutch's fixed point) */
	int friction;
};

/* The profiles' part of cvt_variator_init (variator_profiles.c). */
int cvt_variator_profiles_init(struct cvt_variator *v, struct cvt_error *err);
/* F_s with a helix table or a torsion spring (cvt_secondary_force's). */
double cvt_secondary_profiled_force(const struct cvt_variator *v, double x_s, double T_2);

/*
 * Checks the spec (positive masses, lengths and angles, 0 < phi < 90 deg,
 * ratio_min < ratio_max, geometry at both ends) and solves the geometry at
 * ratio_min. Fails with a message naming the quantity; v untouched.
 */
int cvt_variator_init(struct cvt_variator *v, const struct cvt_variator_spec *s,
		      struct cvt_error *err);

/* Sheave travels from the radii of a solved geometry. */
double cvt_variator_xp(const struct cvt_variator *v, double rp);
double cvt_variator_xs(const struct cvt_variator *v, double rs);

/* Ramp angle phi(x), roller radius r_r(x) and their use in F_p. */
double cvt_ramp_angle(const struct cvt_variator *v, double x);
double cvt_ramp_radius(const struct cvt_variator *v, double x);

/*
 * The primary's lever at travel x_p (doc/MODEL.md "Ramp, flyweight and
 * helix profiles"): the radius r of the rollers' or flyweights' centres and
 * its slope dr/dx = cot phi, so that the thrust is n m w^2 r dr/dx. The
 * two-angle ramp, the ramp table or the flyweight, as the spec says.
 */
void cvt_primary_lever(const struct cvt_variator *v, double x_p, double *r, double *dr_dx);

/* The flyweight's geometry solved from scratch at x_p (Newton to
 * convergence, what the cache is built from; the tests' reference): the
 * centre's radius and dr/dx, and the arm's angle psi from the radial
 * direction. Fails outside the geometry. */
int cvt_flyweight_solve(const struct cvt_variator *v, double x_p, double *r, double *dr_dx, double *psi);

/* The helix angle theta(x_s): the table (held at its end values beyond its
 * ends), or theta_cam. */
double cvt_helix_angle(const struct cvt_variator *v, double x_s);

/* The torsion spring's torque k_theta (theta_0 + twist(x_s)) at secondary
 * travel x_s, N*m (0 without one): what its helix button carries besides
 * the drive torque's share. */
double cvt_torsion_torque(const struct cvt_variator *v, double x_s);

/* The torsion spring's twist k_theta (theta_0 + phi(x_s)) as an axial
 * force through the helix: its torque over r_h tan theta(x_s). */
double cvt_torsion_force(const struct cvt_variator *v, double x_s);

/* Centrifugal roller thrust minus the primary spring at speed w_f, travel x_p. */
double cvt_primary_force(const struct cvt_variator *v, double w_f, double x_p);

/* Contra spring plus torque cam at travel x_s with secondary torque T_2. */
double cvt_secondary_force(const struct cvt_variator *v, double x_s, double T_2);

/* Belt capacities for axial force F on the pulley of radius r. */
static inline double cvt_belt_capacity(const struct cvt_variator *v, double F, double r)
{
	return v->capacity_per_force * F * r;
}

/* Everything at one instant (the samples, the right-hand side, the events). */
struct cvt_variator_state {
	struct cvt_geometry g;
	double x_p, x_s;             /* m */
	double phi, r_roller;        /* rad, m at x_p */
	double tan_phi;
	double F_p, F_s;             /* N */
	double wrap_ratio;           /* wrap_p / wrap_s of g */
	double T_cap2, tau2, Q;
	double F_p_target;           /* F_p* */
	double T_cap1;               /* from F_1 (F_p in the forces law, F_p* otherwise) */
	double belt_use;
	double m_roller_eq;          /* kg; 0 when w_f = 0 */
	/* the profiles' (cvt_variator_profile_state; NAN before it) */
	double psi_fly;              /* rad, the flyweight arm's angle from the radial direction */
	double theta_helix;          /* rad, the helix angle at x_s */
	double F_torsion;            /* N, the torsion spring's share of F_s */
	/* what the secondary's travel alone decides, filled by
	 * cvt_variator_primary where a helix table, a torsion spring or cam
	 * friction reads them: tan of the helix angle and 1/(r_cam tan), the
	 * torsion spring's torque (N*m), the profiled secondary's springs at
	 * T_2 = 0 (N) */
	double sec_tan, sec_f, sec_torsion, sec_springs;
	/* the plain secondary's springs F_s0 + k_s x_s (N; NAN with a helix
	 * table or a torsion spring): F_s less the cam's share, the same
	 * bits as cvt_secondary_force's sum, made once a state for the
	 * fixed point's thrust targets */
	double sec_plain;
	/* shift friction, on the primary's axial coordinate (the forces law
	 * fills them only where friction is on: cvt_variator_friction) */
	double F_band_up, F_band_down; /* N: the dead band's edges above and below F_p* */
	double F_hold_up, F_hold_down; /* N: the same with static friction (a ratio at rest) */
	double F_fric;               /* N: the friction's force against the rollers */
	double shift_mode;           /* 1 sliding up, -1 down, 0 held (band or stop) */
};

/* Fills the profiles' fields of a state cvt_variator_eval (or _primary)
 * filled: for the samples, not the right-hand side. */
void cvt_variator_profile_state(const struct cvt_variator *v, struct cvt_variator_state *st);

/*
 * Evaluates the variator at ratio i, primary speed w_f, secondary torque T_2
 * and primary torque T_p. forces_law selects F_1 = F_p (1) or F_1 = F_p* (0,
 * the schedule law's diagnostics). Fails only when the geometry does not
 * exist at i.
 */
int cvt_variator_eval(const struct cvt_variator *v, double i, double w_f, double T_2,
		      double T_p, int forces_law, struct cvt_variator_state *st,
		      struct cvt_error *err);

/* The part of cvt_variator_eval that the ratio and w_f decide (geometry,
 * travels, ramp, F_p): the forces law's kinematics, whose torques follow. */
int cvt_variator_primary(const struct cvt_variator *v, double i, double w_f,
			 struct cvt_variator_state *st, struct cvt_error *err);

/*
 * Re-evaluates only what depends on the torques (F_s, T_cap,2, tau_2, Q,
 * F_p*, T_cap,1, belt_use) on a state cvt_variator_eval filled at the same
 * ratio and speed; m_roller_eq is left as it was. The geometry is not solved
 * again: this is the cheap i'(T_2) the locked clutch's fixed point iterates.
 */
void cvt_variator_retorque(const struct cvt_variator *v, struct cvt_variator_state *st,
			   double T_2, double T_p, int forces_law);
/* m_roller_eq again for the state's F_p* (after cvt_variator_retorque). */
void cvt_variator_rebalance(const struct cvt_variator *v, struct cvt_variator_state *st, double w_f);

/* The part of cvt_variator_retorque that F_p* needs (F_s, T_cap,2, tau_2,
 * Q, F_p*): what Ide's law reads, without the belt's use. Inline: the
 * locked clutch's fixed point makes it ~3.5 times a right-hand side. */
static inline void cvt_variator_target(const struct cvt_variator *v, struct cvt_variator_state *st, double T_2)
{
	/* the profiled secondary: its springs at this travel (secondary_at)
	 * and the drive torque's share through the helix, as
	 * cvt_secondary_profiled_force */
	double drive = T_2 > 0 ? T_2 : 0;
	if (v->profiled_secondary)
		st->F_s = st->sec_springs + v->s.kappa * drive * st->sec_f;
	else /* cvt_secondary_force's sum, its springs made once (sec_plain);
	      * without a helix table the frictionless wedge is the constant */
		st->F_s = st->sec_plain + v->cam_per_torque * drive;
	st->T_cap2 = cvt_belt_capacity(v, st->F_s, st->g.rs);
	st->tau2 = st->T_cap2 > 0 ? fabs(T_2) / st->T_cap2 : 0;
	st->Q = st->wrap_ratio * (1 + v->s.c_q * st->tau2);
	st->F_p_target = st->Q * st->F_s;
}

/* Where the ratio sits: free, or held on a stop. */
enum cvt_ratio_stop { CVT_STOP_NONE, CVT_STOP_MIN, CVT_STOP_MAX };

/* Ide's law, 0 on a stop (inline, as cvt_variator_target). */
static inline double cvt_shift_rate(const struct cvt_variator *v, enum cvt_ratio_stop stop, double w_f,
				    double F_p, double F_p_target)
{
	if (stop != CVT_STOP_NONE)
		return 0;
	/* fmax(F_p_target, 1) as a comparison (fmax is a call): the same
	 * value for every F_p_target, NAN included */
	return v->s.k_shift * fabs(w_f) * (F_p - F_p_target) / (F_p_target > 1.0 ? F_p_target : 1.0);
}

/*
 * The stop a state belongs to (at the start and after every event):
 * on a stop when i is at (or past) it and the imbalance pushes into it.
 */
enum cvt_ratio_stop cvt_ratio_stop_of(const struct cvt_variator *v, double i, double F_p,
				      double F_p_target);

/*
 * Event values of the forces law (smooth; the action is a restart with
 * the stop re-decided by cvt_ratio_stop_of, and i clamped onto the stop
 * when reached):
 *   STOP_MIN  free: i - ratio_min, falls through 0 when the low stop is
 *             reached; on it: F_p - F_p*, rises through 0 when the ratio
 *             leaves it; on the other stop: 1
 *   STOP_MAX  free: ratio_max - i; on it: F_p* - F_p; on the other stop: 1
 *   CAM       T_2: the corner of max(T_2, 0) in the torque cam (1 when
 *             kappa = 0)
 */
enum cvt_variator_event {
	CVT_VARIATOR_EV_STOP_MIN,
	CVT_VARIATOR_EV_STOP_MAX,
	CVT_VARIATOR_EV_CAM,
	CVT_VARIATOR_EV_N
};

void cvt_variator_events(const struct cvt_variator *v, enum cvt_ratio_stop stop, double i,
			 double F_p, double F_p_target, double T_2,
			 double g[CVT_VARIATOR_EV_N]);

/*
 * Shift friction (doc/MODEL.md "Shift friction and hysteresis"). The
 * sheaves' Coulomb friction F_fric_p, F_fric_s and the cam's mu_cam make a
 * dead band on the primary's thrust around F_p*:
 *   F_band,up   = F_fric_p + Q (F_fric_s + dF_cam,up)
 *   F_band,down = F_fric_p + Q (F_fric_s + dF_cam,down)
 * dF_cam the cam's friction share of its axial force for the sliding
 * direction (cvt_cam_force). The ratio slides up while F_p - F_p* exceeds
 * F_band,up, down while F_p* - F_p exceeds F_band,down, and is stuck
 * between; the direction is a mode (slide: +1, -1, 0), frozen between the
 * events at the band's edges. At rest (stuck, or on a stop) the frictions
 * are static, fric_static times the kinetic ones: the ratio leaves at the
 * wider edges F_hold,up, F_hold,down (equal to the band at fric_static 1).
 */

/* Whether any of the friction parameters is on (else the law is today's). */
int cvt_variator_has_friction(const struct cvt_variator *v);

/*
 * The cam's axial force at secondary travel x_s carrying T_2, sliding
 * slide = +1 (secondary opening: the ratio up), -1 (closing) or 0 (no
 * slide: the frictionless wedge, today's kappa max(T_2, 0)/(r_cam tan theta)).
 * Only the drive face presses (T_2 > 0); the overrun face carries nothing,
 * as in the frictionless law.
 */
double cvt_cam_force(const struct cvt_variator *v, double x_s, double T_2, int slide);

/* F_band,up, F_band,down and the static F_hold,up, F_hold,down into st
 * (after cvt_variator_target at T_2). */
void cvt_variator_band(const struct cvt_variator *v, struct cvt_variator_state *st, double T_2);

/* Ide's law with the dead band: 0 on a stop or stuck (slide 0), else
 * k_shift |w_f| (F_p - F_p* - slide F_band,slide)/max(F_p*, 1 N). */
double cvt_shift_rate_band(const struct cvt_variator *v, enum cvt_ratio_stop stop, int slide,
			   double w_f, const struct cvt_variator_state *st);

/* The friction's torque on the primary, P_f / w_f with P_f = F_band |x_p'|,
 * for the ratio rate di (0 where the ratio does not move). */
double cvt_shift_friction_torque(const struct cvt_variator *v, const struct cvt_variator_state *st,
				 int slide, double di, double w_f);

/* The mode a state takes from scratch (at rest: the static edges): on the
 * low stop while i <= ratio_min and F_p - F_p* <= F_hold,up, on the high
 * stop while i >= ratio_max and F_p* - F_p <= F_hold,down; off them,
 * sliding the way the imbalance beats the static band, stuck inside it. */
void cvt_friction_mode_of(const struct cvt_variator *v, double i, const struct cvt_variator_state *st,
			  enum cvt_ratio_stop *stop, int *slide);

/*
 * Event values with friction in the mode (stop, slide) (to follow
 * cvt_variator_events' STOP_MIN, STOP_MAX; their free values are the
 * distances to the stops):
 *   STOP_MIN    on it: F_p - F_p* - F_hold,up (rises: the ratio leaves, up)
 *   STOP_MAX    on it: F_p* - F_p - F_hold,down (rises: it leaves, down)
 *   SLIDE_UP    stuck: F_p - F_p* - F_hold,up, rises (starts up); sliding
 *               up: F_p - F_p* - F_band,up, falls (sticks)
 *   SLIDE_DOWN  the same downwards
 */
enum cvt_friction_event { CVT_FRICTION_EV_SLIDE_UP, CVT_FRICTION_EV_SLIDE_DOWN, CVT_FRICTION_EV_N };
void cvt_friction_events(const struct cvt_variator *v, enum cvt_ratio_stop stop, int slide, double i,
			 const struct cvt_variator_state *st, double g_stop[2],
			 double g[CVT_FRICTION_EV_N]);

#endif
