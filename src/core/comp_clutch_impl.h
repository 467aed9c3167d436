/*
 * The clutch's and the slipping belt's private parts, shared by its two
 * rooms: comp_clutch.c (its parameters, channels, torque, dynamics and the
 * component tables) and comp_clutch_modes.c (its modes: the decisions at
 * its events and restarts, the fold's sliding mode). Internal to the core.
 */
#ifndef CVTBENCH_COMP_CLUTCH_IMPL_H
#define CVTBENCH_COMP_CLUTCH_IMPL_H

#include "cvtbench/core/components.h"

enum { WB, NSTATES };

/* its private block */
struct clutch {
	/* the belt's: J_bell is the secondary side's inertia, the shoes unused */
	struct cvt_clutch_spec spec;
	int mode;   /* enum cvt_clutch_mode */
	int sides;  /* the engagement event's side (restart only) */
	int belt;   /* the belt on the primary (clutch = primary, belt_slip = on), not shoes */
	/* the belt with a shoe clutch behind it (belt_slip = on): its clamp is
	 * the one "Belt use" gives, F_p* on a stop, which the torque moves */
	int held;
	int place;  /* its place in the chain of couplings (0: the first) */
	/* locked on the fold at the cam's corner, in its sliding mode
	 * (doc/MODEL.md "The fold's sliding mode"); 0 in every other mode */
	int fold;
	/* locked on the near root, the stable one above the cam's corner,
	 * which it keeps while it exists (c_q > 0: doc/MODEL.md "The fold's
	 * sliding mode") */
	int near;
	/* locked off the fold, the side of the cam's corner its torque is on,
	 * which the fold's event watches it leave (-1: not known yet), and
	 * where that event set it (a restart there keeps it) */
	int below;
	double below_t;
	/* locked with the sheaves sliding, on the slide's root: the one the
	 * torque reaches from the stuck torque T_req(0), taken where the root
	 * from the load moves the ratio against the slide and kept while it
	 * moves it the slide's way (doc/MODEL.md "The slide's root") */
	int slid;
	/* a restart's question to torque(): measure the corner (FOLD_Q) */
	int probe;
	/* where the locked power's direction was last decided (its event's
	 * crossing, or a restart's look-ahead): a segment starting there keeps
	 * it, one starting elsewhere takes the one the locked torque has
	 * (cvt_clutch_begin_segment) */
	double direction_t;
	/* where a command's restart unlocked it (cvt_clutch_lock): the slip
	 * is judged again as that segment begins, in the other couplings'
	 * modes of the same command */
	double command_slip_t;
};

/* its own quantities: the capacity in the current direction, the locked
 * power's direction, the capacities of both directions (on its torque);
 * its input's and output's speeds and accelerations, its torque, and the
 * load the next coupling (or the final drive) puts on its output */
enum { T_CC, LOCK_DIRECTION, CAP_FWD, CAP_BACK, W_IN, W_OUT, DW_IN, DW_OUT, T_OWN, LOAD_J, LOAD_T,
       /* the fold (doc/MODEL.md "The fold's sliding mode"): at a probe,
        * where the corner is a kink maximum of h, sigma / |h'(0+)| (the
        * near root's height above the corner), else NAN; in the mode, its
        * exit event's value. One slot: two couplings' own quantities fill
        * CVT_MAX_OWN */
       FOLD_Q, NOWN };

enum { ENGAGE, LOCK, UNLOCK, DIRECTION, FOLD, NEVENTS };

static inline struct clutch *priv(struct cvt_model *m, const struct cvt_slots *s)
{
	return cvt_private(m, s);
}

static inline const struct clutch *cpriv(const struct cvt_model *m, const struct cvt_slots *s)
{
	return cvt_private_c(m, s);
}

/* The fold (doc/MODEL.md "The fold's sliding mode"): the corner's one-sided
 * slopes over FOLD_DELTA, the near root within FOLD_REACH of the corner (both
 * N*m relative to 1 + |T_s / N|), and the boundary layer's gain: the torque
 * settles within 1/FOLD_GAIN of the sliding torque at FOLD_GAIN times the
 * shift's own rate */
#define FOLD_DELTA 1e-6
#define FOLD_REACH 1e-6
#define FOLD_GAIN 1e3

/* comp_clutch.c */
enum cvt_clutch_mode cvt_clutch_mode_of(const struct cvt_model *m, const struct cvt_slots *s);
/* its input's speed from a state alone */
double cvt_clutch_input_speed(const struct cvt_model *m, const struct cvt_slots *s, double t, const double *y);
/* the engagement event's value */
double cvt_clutch_engage_value(const struct cvt_model *m, const struct cvt_slots *s, struct cvt_event_at *at);
/* the fold at the cam's corner can happen here (doc/MODEL.md "The fold's
 * sliding mode") */
int cvt_clutch_fold_possible(const struct cvt_model *m, const struct cvt_slots *s);
const struct cvt_event_decl *cvt_clutch_events_of(const struct cvt_model *m, const struct cvt_slots *s);

/* comp_clutch_modes.c: the component's init, lock, begin_segment and act */
void cvt_clutch_init(struct cvt_model *m, const struct cvt_slots *s, double *y);
void cvt_clutch_lock(struct cvt_model *m, const struct cvt_slots *s, double t, const double *y);
void cvt_clutch_begin_segment(struct cvt_model *m, const struct cvt_slots *s, double t, const double *y,
			      int *dir);
void cvt_clutch_act(struct cvt_model *m, const struct cvt_slots *s, int k, int found, double t, double *y);

#endif
