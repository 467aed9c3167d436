/*
 * The clutch's and the slipping belt's modes (comp_clutch.c is the rest of
 * the component): how a lock, a slip and the locked power's direction are
 * decided at its events and at every restart (doc/MODEL.md "Clutch
 * unlock"), and the lock's sliding mode along the fold at the torque cam's
 * corner (doc/MODEL.md "The fold's sliding mode").
 */
#include "comp_clutch_impl.h"

#include <math.h>
#include <string.h>

/* The locked power's direction was decided at t (its event's crossing, or
 * a restart's look-ahead: begin_segment): a reading of its value there is
 * rounding and does not decide again. */
static int direction_decided(const struct clutch *c, double t)
{
	return t == c->direction_t;
}

/* The power's direction through the CVT in the clutch's mode at (t, y):
 * the first coupling's to decide (the one the CVT delivers T_2 to). */
static void lock_power_direction(struct cvt_model *m, const struct cvt_slots *s, double t, const double *y)
{
	if (cpriv(m, s)->place != 0)
		return;
	int dir = cvt_clutch_mode_dir(cvt_clutch_mode_of(m, s));
	if (dir) {
		m->modes.power_back = dir < 0;
		return;
	}
	if (direction_decided(cpriv(m, s), t))
		return;
	struct cvt_quantities q;
	cvt_model_quantities(m, t, y, &q);
	double direction = q.own[s->own + LOCK_DIRECTION];
	if (direction != 0)
		m->modes.power_back = direction < 0;
}

/*
 * The quantities of the clutch locked at (t, y), with the power's direction
 * that locking gives there: the sign of J_f B + J_b i A. The direction of
 * the mode left behind (a backward slip flows power back) would weigh the
 * bell's inertia with the other efficiency and misjudge whether T_req fits
 * (kt 1e6 on the moped: locked T_req 83.4 N*m > 77.5 with eta, a lock with
 * 1/eta, so the clutch slipped forward while the bell ran ahead and the
 * slip loss went negative: doc/MODEL.md "Clutch unlock"). A next coupling
 * leaves the direction to the first.
 */
static void locked_quantities(struct cvt_model *m, const struct cvt_slots *s, double t, const double *y,
			      struct cvt_quantities *q)
{
	priv(m, s)->mode = CVT_CLUTCH_LOCKED;
	cvt_model_quantities(m, t, y, q);
	if (cpriv(m, s)->place != 0)
		return;
	double direction = q->own[s->own + LOCK_DIRECTION];
	if (direction != 0 && (direction < 0) != m->modes.power_back && !direction_decided(cpriv(m, s), t)) {
		m->modes.power_back = direction < 0;
		cvt_model_quantities(m, t, y, q);
	}
}

/* Whether the lock at (t, y) carries its torque inside both capacities in
 * the modes the other parts would start the segment in (the ratio leaving
 * its stop as the lock takes the cam's torque: slip_accel says why); q:
 * its quantities there. Every part's modes are left as they were. */
static int lock_fits_in_segment(struct cvt_model *m, const struct cvt_slots *s, double t, const double *y,
				struct cvt_quantities *q)
{
	struct cvt_model_mode_state saved;
	cvt_model_save_modes(m, &saved);
	cvt_model_segment_modes(m, s, t, y);
	locked_quantities(m, s, t, y, q);
	cvt_model_restore_modes(m, &saved);
	const double *own = q->own + s->own;
	return cvt_coupling_unlock_margin(own[CAP_FWD], own[CAP_BACK], own[T_OWN]) >= 0;
}

/* d(w_in - w_out)/dt at (t, y) with the speeds equal, slipping in MODE, in
 * the modes the other parts would start the segment in with it: the ratio
 * leaves its stop when the slip takes the cam's torque away, and a slip
 * judged with the stop still held ran the other way (doc/MODEL.md "Clutch
 * unlock"). The other parts' modes are left as they were. */
static void set_slip_mode(struct cvt_model *m, const struct cvt_slots *s, enum cvt_clutch_mode mode)
{
	priv(m, s)->mode = mode;
	if (cpriv(m, s)->place == 0) /* the first decides the power's direction */
		m->modes.power_back = cvt_clutch_mode_dir(mode) < 0;
}

static double slip_accel(struct cvt_model *m, const struct cvt_slots *s, enum cvt_clutch_mode mode,
			 double t, const double *y, int in_segment_modes)
{
	struct cvt_model_mode_state saved;
	cvt_model_save_modes(m, &saved);
	set_slip_mode(m, s, mode);
	if (in_segment_modes)
		cvt_model_segment_modes(m, s, t, y);
	struct cvt_quantities q;
	cvt_model_quantities(m, t, y, &q);
	const double *own = q.own + s->own;
	double accel = (cpriv(m, s)->place == 0 ? q.di * q.wf + q.i * q.dwf : own[DW_IN]) - own[DW_OUT];
	cvt_model_restore_modes(m, &saved);
	set_slip_mode(m, s, mode); /* as before the trial: the callers read it */
	return accel;
}
/*
 * The slipping mode to leave a lock in (the speeds equal at (t, y)): one
 * whose friction torque lets the slip grow its own way, d(w_2 - w_b)/dt
 * of the mode's sign. With a fixed ratio rate that is the direction T_req
 * pushes past its capacity; under a stiff forces law (the cam's i' follows
 * T_2) the slip can run against it, and the friction of a slip that runs
 * the other way would feed energy in (k_shift 9.74: the slip loss went
 * negative). Where neither direction grows and the lock does not hold, no
 * mode fits: the fault says so (doc/MODEL.md "Clutch unlock").
 */
static enum cvt_clutch_mode slip_mode(struct cvt_model *m, const struct cvt_slots *s,
				      enum cvt_clutch_mode preferred, double t, const double *y, double T_req,
				      const double *own)
{
	enum cvt_clutch_mode other = preferred == CVT_CLUTCH_SLIP_FWD ? CVT_CLUTCH_SLIP_BACK : CVT_CLUTCH_SLIP_FWD;
	double a = 0, b = 0;
	/* first in the modes the other parts start the segment in; where
	 * neither slip grows there (the sheaves' friction band, which the
	 * slip's torque moves, sticking for one direction and sliding for the
	 * other), in the modes they are in now, whose events then follow the
	 * slip (how every such run went before the trial: ledgers closed) */
	for (int in_segment_modes = 1; in_segment_modes >= 0; in_segment_modes--) {
		a = slip_accel(m, s, preferred, t, y, in_segment_modes);
		b = slip_accel(m, s, other, t, y, in_segment_modes);
		/* at an unlock's root T_req = the capacity, so the preferred
		 * mode's slip starts with zero acceleration (to rounding; the slip
		 * grows as the torque goes on past the capacity): zero against the
		 * scale of the two modes' difference counts as growing */
		double zero = 1e-6 * (fabs(a) + fabs(b));
		if (cvt_clutch_mode_dir(preferred) * a >= -zero)
			return preferred;
		if (cvt_clutch_mode_dir(other) * b > zero)
			return other;
	}
	const char *what = cpriv(m, s)->belt ? "belt" : "clutch";
	cvt_model_fault(m, "%s: no mode fits at t = %.9g s: locked it would carry %.6g N*m "
			"against the capacities %.6g and -%.6g N*m, and slipping either way the slip "
			"would turn back at once (%.6g and %.6g rad/s^2): the shift law is too stiff "
			"for the %s (doc/MODEL.md \"Clutch unlock\")", what, t, T_req,
			own[CAP_FWD], own[CAP_BACK], a, b, what);
	return preferred;
}

/* A margin beyond this share of the capacities is no unlock's root moved
 * by rounding. */
#define UNLOCK_CLEAR 1e-6

/*
 * The mode a locked clutch is in at (t, y) (doc/MODEL.md "Clutch unlock"):
 * locked while both margins, capacity minus carried torque in each
 * direction, are >= 0 (always = 0: a located unlock, which slips whatever
 * side of its root the point lies on); else slipping, preferably the way
 * whose margin is the smaller.
 */
static enum cvt_clutch_mode unlock_mode(struct cvt_model *m, const struct cvt_slots *s, double t,
					const double *y, int always)
{
	struct cvt_quantities q;
	int power_back = m->modes.power_back;
	locked_quantities(m, s, t, y, &q);
	const double *own = q.own + s->own;
	double T = own[T_OWN];
	double fwd = own[CAP_FWD] - T;
	double back = own[CAP_BACK] + T;
	/* a located unlock measured with a power direction the lock no longer
	 * has (its margin's zero is not this torque's): the torque decides */
	if (always && m->modes.power_back != power_back)
		always = 0;
	/* nor one whose margin another coupling's act at the same instant
	 * moved clear of zero: the belt slipping as the shoes' unlock fired
	 * took the secondary's inertia off the engine, and the lock then
	 * carried -1.33 N*m inside 32.7 and -20.5 (slipping, either way ran
	 * back at once) */
	if (always && fmin(fwd, back) > UNLOCK_CLEAR * (own[CAP_FWD] + own[CAP_BACK]))
		always = 0;
	if (!always && fwd >= 0 && back >= 0)
		return CVT_CLUTCH_LOCKED;
	/* where it does not fit in the other parts' modes as they are, in
	 * those they start the locked segment in, as at a lock's event: a
	 * final drive cut on the Baja with k_shift 3.55 put the locked torque
	 * past the belt's capacity with the ratio still sliding up, but the
	 * ratio then slides down, and the lock carries 48.6 of its 61.8 N*m;
	 * slipping either way ran back at once there, and the slip chosen in
	 * the old modes fed energy in (doc/MODEL.md "Clutch unlock") */
	struct cvt_quantities trial;
	if (!always && lock_fits_in_segment(m, s, t, y, &trial))
		return CVT_CLUTCH_LOCKED;
	double caps[NOWN];
	memcpy(caps, own, sizeof caps);
	return slip_mode(m, s, fwd <= back ? CVT_CLUTCH_SLIP_FWD : CVT_CLUTCH_SLIP_BACK, t, y, T, caps);
}

/* The clutch's own quantities locked at (t, y) (on the fold when it is in
 * that mode), own[FOLD_Q] the corner's measure where probe, else the fold's
 * exit value. A question only: the power's direction is left as it is. */
static void probe_fold(struct cvt_model *m, const struct cvt_slots *s, double t, const double *y, int probe,
		       double *own)
{
	struct clutch *c = priv(m, s);
	int power_back = m->modes.power_back;
	c->probe = probe;
	struct cvt_quantities q;
	locked_quantities(m, s, t, y, &q);
	c->probe = 0;
	m->modes.power_back = power_back;
	memcpy(own, q.own + s->own, NOWN * sizeof *own);
}

/* A probe's answer: the corner is a kink maximum and the near root lies
 * within FOLD_REACH of it, or is gone (cvt_clutch_fold_at's test) */
static int on_fold(const double *own)
{
	return own[FOLD_Q] <= FOLD_REACH * (1 + fabs(own[LOAD_T]));
}

/* In the mode: its exit value still near its entry's 0, where the layer
 * has not settled (its torque (1 + g) sigma, sigma within the entry's
 * reach: -1.3e-6 and -1.2e-5 N*m seen at entries), not far past it, where
 * another's restart moved the loop (the shoes behind the held belt
 * unlocking took their inertia off it, and its layer carried -207 N*m
 * against a far root near -3 N*m, past the belt's capacity) */
#define FOLD_EXIT_SLACK 1e-2
static int on_fold_exit(const double *own)
{
	return own[FOLD_Q] >= -FOLD_EXIT_SLACK * (1 + fabs(own[LOAD_T]));
}

/*
 * Locked at (t, y): whether it is on the fold (doc/MODEL.md "The fold's
 * sliding mode"), and then in its sliding mode; the power flows back in
 * it (the sliding torque lies between the far root and 0). Whether the
 * torque fits the capacity is unlock_mode's, after.
 */
static void enter_fold(struct cvt_model *m, const struct cvt_slots *s, double t, const double *y)
{
	double own[NOWN];
	probe_fold(m, s, t, y, 1, own);
	struct clutch *c = priv(m, s);
	c->fold = on_fold(own);
	if (c->fold) {
		c->near = 0;
		m->modes.power_back = 1;
	}
}

/* On the fold at a restart: the mode holds while the corner is still a
 * kink maximum (a stop, a command can end it) and its exit value is > 0,
 * or the state is still where it entered (the layer has not settled: its
 * value starts at 0 to the entry's tolerance); else the plain lock, or the
 * slip that the capacity asks for. */
static void recheck_fold(struct cvt_model *m, const struct cvt_slots *s, double t, const double *y)
{
	double corner[NOWN], own[NOWN];
	probe_fold(m, s, t, y, 1, corner);
	probe_fold(m, s, t, y, 0, own);
	struct clutch *c = priv(m, s);
	if (!isnan(corner[FOLD_Q]) && (own[FOLD_Q] > 0 || (on_fold(corner) && on_fold_exit(own))))
		return;
	c->fold = c->near = 0, c->below = -1;
	c->mode = unlock_mode(m, s, t, y, 0);
	lock_power_direction(m, s, t, y);
}

/* Locked off the fold at a restart (c_q > 0): on the near root while h has
 * its kink maximum at the corner above zero (sigma > 0) and the lock carries
 * a torque >= 0 there (or already was on it): a torque with any lag stays on
 * the stable root it sits on until that root vanishes at the fold, where the
 * searches from the load jumped early to the far one (doc/MODEL.md "The
 * fold's sliding mode"). Then the power's direction and the capacity of the
 * torque carried, which a restart of another's can move. */
static void near_branch(struct cvt_model *m, const struct cvt_slots *s, double t, const double *y)
{
	struct clutch *c = priv(m, s);
	if (c->mode != CVT_CLUTCH_LOCKED || c->fold || !cvt_clutch_fold_possible(m, s)) {
		c->near = 0;
		return;
	}
	double own[NOWN];
	probe_fold(m, s, t, y, 1, own);
	c->near = own[FOLD_Q] > 0 && (c->near || own[T_OWN] >= 0); /* NAN: no kink */
	/* the power's direction that of the torque carried, where that is
	 * clearly off 0 (at the power direction's own root its act decides):
	 * a lock whose act took it with the power flowing back carried +6.7
	 * N*m, and its margin, made with e = eta, fell through 0 short of the
	 * capacity ("no mode fits" at 12.337 s on the moped, c_q 3, the
	 * throttle opened at 12 s) */
	double T = own[T_OWN], off = 1e-6 * (1 + fabs(own[LOAD_T]));
	if ((T > off || T < -off) && !direction_decided(c, t))
		m->modes.power_back = T < 0;
	/* another's event can put the torque past the capacity at once (the
	 * ratio leaving a stop brings the loop back, and the root then lies
	 * far below the corner: -146 N*m against 10 at 24.521 s on the
	 * scooter, k_shift 0.1, c_q 3): no crossing is left to find, so the
	 * restart decides, as at a command (doc/MODEL.md "Clutch unlock") */
	if (cvt_coupling_unlock_margin(own[CAP_FWD], own[CAP_BACK], T) < 0) {
		c->mode = unlock_mode(m, s, t, y, 0);
		if (c->mode != CVT_CLUTCH_LOCKED)
			c->near = 0, c->below = -1;
		lock_power_direction(m, s, t, y);
	}
}

/* Locked off the fold: the corner's side, kept at the fold's event (its
 * located root may lie on either side of T = 0, and the crossing must not
 * be found again there) and wherever the torque is within rounding of the
 * corner, else taken from the torque: another's restart can move it across
 * (the ratio reaching its high stop took the held belt's torque from +0.21
 * to -2.05 N*m; the side kept from the event before made the stop's free
 * balance take the root above the corner, the ratio left the stop and came
 * back every few nanoseconds) */
static void corner_side(struct cvt_model *m, const struct cvt_slots *s, double t, const double *y)
{
	struct clutch *c = priv(m, s);
	if (c->mode != CVT_CLUTCH_LOCKED || c->fold || !cvt_clutch_fold_possible(m, s)) {
		c->below = -1;
		return;
	}
	if (c->below >= 0 && c->below_t == t)
		return;
	double own[NOWN];
	probe_fold(m, s, t, y, 0, own);
	double T = own[T_OWN], off = 1e-6 * (1 + fabs(own[LOAD_T]));
	if (c->below < 0 || T > off || T < -off)
		c->below = T < 0;
}

/* Locked, the first coupling, with the sheaves sliding (doc/MODEL.md "The
 * slide's root"): on the slide's root where the root from the load moves
 * the ratio against the slide (its edge's event would end the slide at
 * once, and stuck, the imbalance would push out of the band again), kept
 * while it moves the ratio the slide's way */
static void slide_side(struct cvt_model *m, const struct cvt_slots *s, double t, const double *y)
{
	struct clutch *c = priv(m, s);
	if (c->mode != CVT_CLUTCH_LOCKED || c->fold || c->place != 0 || !m->law->shift || !m->var.friction) {
		c->slid = 0;
		return;
	}
	int was = c->slid;
	struct cvt_quantities q;
	c->slid = 0;
	cvt_model_quantities(m, t, y, &q);
	int slide = q.var.shift_mode;
	if (slide == 0 || (!was && !(q.di * slide < 0)))
		return;
	c->slid = 1;
	cvt_model_quantities(m, t, y, &q);
	if (!(q.di * slide > 0))
		c->slid = 0;
}

void cvt_clutch_init(struct cvt_model *m, const struct cvt_slots *s, double *y)
{
	struct clutch *c = priv(m, s);
	if (m->p.start == CVT_START_STANDSTILL && !c->held) {
		/* at rest, the engine at idle: the open clutch slips forward
		 * with no capacity (the held belt grips, lock decides: the
		 * shoes behind it are open) */
		y[s->y + WB] = 0;
		c->mode = CVT_CLUTCH_SLIP_FWD;
		c->fold = c->near = 0, c->below = -1;
	} else {
		/* every coupling before it is locked too: its input is w_2 */
		y[s->y + WB] = cvt_coupling_input_speed(m, 0, 0, y);
		c->mode = CVT_CLUTCH_LOCKED;
		c->fold = c->near = 0, c->below = -1;
	}
}

void cvt_clutch_lock(struct cvt_model *m, const struct cvt_slots *s, double t, const double *y)
{
	/* a command (mu_clutch, F_shoe, kt, the throttle) or a rolling start
	 * below engagement can put the carried torque past the capacity
	 * before the segment starts: no crossing is left to find, so the
	 * mode is decided here (doc/MODEL.md "Clutch unlock") */
	/* on the fold, first whether the mode still holds: a command moves
	 * sigma off 0, and the layer's torque (1 + g) sigma with it (the
	 * scooter with c_q 2.12, m_roller x1.271 at 14.612 s: 22319 N*m against
	 * a capacity of 123, "no mode fits" where the near root lay inside) */
	if (cvt_clutch_mode_of(m, s) == CVT_CLUTCH_LOCKED && priv(m, s)->fold)
		recheck_fold(m, s, t, y);
	if (cvt_clutch_mode_of(m, s) == CVT_CLUTCH_LOCKED) {
		priv(m, s)->mode = unlock_mode(m, s, t, y, 0);
		/* decided before the couplings after it decide theirs (a belt
		 * that slips at the same command): judged again in their modes
		 * as the segment begins (doc/MODEL.md "Initial state, events and
		 * restarts") */
		if (cvt_clutch_mode_of(m, s) != CVT_CLUTCH_LOCKED)
			priv(m, s)->command_slip_t = t;
	}
	if (cvt_clutch_mode_of(m, s) != CVT_CLUTCH_LOCKED)
		priv(m, s)->fold = priv(m, s)->near = 0;
	priv(m, s)->below = -1; /* a command can move the torque across the corner */
	priv(m, s)->sides = cvt_event_sides(m, s, cvt_clutch_events_of(m, s), 1, t, y);
	lock_power_direction(m, s, t, y);
}

/* The locked power's direction just after (t, y), along the motion: at a
 * restart on its zero (another event at the same instant: the torque cam's
 * corner, where T_2 = 0) the value at t is rounding and says nothing, and
 * its side is the one the motion goes into. A step of 1e-9 s moves it by
 * far more than rounding and less than any mode's time scale. */
static double direction_ahead(struct cvt_model *m, const struct cvt_slots *s, double t, const double *y)
{
	struct cvt_quantities q;
	double dy[CVT_MAX_STATES], ahead[CVT_MAX_STATES], dt = 1e-9 * (1 + fabs(t));
	cvt_model_quantities(m, t, y, &q);
	if (cvt_model_rhs_from(m, &q, dy))
		return q.own[s->own + LOCK_DIRECTION];
	for (int k = 0; k < m->ny; k++)
		ahead[k] = y[k] + dt * dy[k];
	cvt_model_quantities(m, t + dt, ahead, &q);
	return q.own[s->own + LOCK_DIRECTION];
}

/* Slip speeds closer than this at a lock or unlock count as equal. */
static double slip_tol(double w_2)
{
	return 1e-6 * (1 + fabs(w_2));
}

/*
 * In a pass again (cvt_model_begin_segment): a slip begun at this restart
 * (the speeds still equal), judged in the modes the others had then. On
 * the scooter with c_q 2.49 and F_fric_s 75.6 the lock's act at 13.918 s
 * took the lock, the restart's turn of the power's direction let it slip
 * backward, and the shift friction judged again in that slip turned to
 * sliding down, in which the backward slip ran forward at once with its
 * torque still backward (the slip loss went negative). It stays where it
 * grows its own way in the modes as they now are, else the other slip
 * where that grows, else the lock where its torque fits (doc/MODEL.md
 * "Initial state, events and restarts").
 */
static void recheck_slip(struct cvt_model *m, const struct cvt_slots *s, double t, const double *y)
{
	struct clutch *c = priv(m, s);
	enum cvt_clutch_mode mode = c->mode;
	if (mode == CVT_CLUTCH_LOCKED)
		return;
	double w_2 = cvt_clutch_input_speed(m, s, t, y);
	if (fabs(w_2 - y[s->y + WB]) > slip_tol(w_2))
		return;
	enum cvt_clutch_mode other = mode == CVT_CLUTCH_SLIP_FWD ? CVT_CLUTCH_SLIP_BACK : CVT_CLUTCH_SLIP_FWD;
	double a = slip_accel(m, s, mode, t, y, 0);
	double b = slip_accel(m, s, other, t, y, 0);
	double zero = 1e-6 * (fabs(a) + fabs(b));
	/* each trial leaves its own mode set: the one kept is set after them */
	enum cvt_clutch_mode keep = mode;
	if (cvt_clutch_mode_dir(mode) * a < -zero) {
		if (cvt_clutch_mode_dir(other) * b > zero) {
			keep = other;
		} else {
			/* neither grows: locked, where its torque fits there */
			struct cvt_quantities q;
			locked_quantities(m, s, t, y, &q);
			const double *own = q.own + s->own;
			if (cvt_coupling_unlock_margin(own[CAP_FWD], own[CAP_BACK], own[T_OWN]) >= 0) {
				c->mode = CVT_CLUTCH_LOCKED;
				lock_power_direction(m, s, t, y);
				return;
			}
		}
	}
	set_slip_mode(m, s, keep);
}

/*
 * The held belt gripping with the shoes behind it open (no torque, no
 * inertia on its output): the power's direction through the CVT is that of
 * the torque it carries to the secondary, where that is clearly off 0. A
 * restart can move that torque across zero with no crossing left to find:
 * the ratio reaching its high stop at 0.568 s on the scooter with light
 * shoes (m_shoe x0.1714, r_shoe x0.2656) and belt slip took i' and its
 * inertia term away, +7.94 N*m became -0.60, and the forward efficiency ran
 * on with the power flowing back until the CVT loss went negative at
 * 9.257 s (doc/MODEL.md "Belt slip and primary engagement").
 */
static void held_open_direction(struct cvt_model *m, const struct cvt_slots *s, double t, const double *y)
{
	struct cvt_quantities q;
	cvt_model_quantities(m, t, y, &q);
	const double *own = q.own + s->own;
	double T = own[T_OWN], off = 1e-6 * (1 + fabs(T));
	if (own[LOAD_T] != 0 || own[LOAD_J] != 0 || !(T > off || T < -off))
		return;
	m->modes.power_back = T < 0;
}

void cvt_clutch_begin_segment(struct cvt_model *m, const struct cvt_slots *s, double t, const double *y,
			      int *dir)
{
	/* a slip a command's restart began is judged again in the modes the
	 * couplings after it took at the same command (the belt slipping too:
	 * the shoes' slip backward then ran forward at once with its torque
	 * still backward, on the scooter with belt slip, c_q 1.1 and m_roller
	 * x0.81 at 12.983 s: the slip loss reached -1233 J) */
	if (m->segment_again || priv(m, s)->command_slip_t == t)
		recheck_slip(m, s, t, y);
	/* the fold's and the near root's choices carry history (a torque stays
	 * on the root it sits on): made once a restart, in its first pass
	 * (doc/MODEL.md "Initial state, events and restarts") */
	if (!m->segment_again) {
		if (cpriv(m, s)->fold)
			recheck_fold(m, s, t, y);
		near_branch(m, s, t, y);
		corner_side(m, s, t, y);
	}
	slide_side(m, s, t, y);
	struct clutch *c = priv(m, s);
	if (cvt_clutch_mode_of(m, s) == CVT_CLUTCH_LOCKED && c->place == 0 && !c->held && !direction_decided(c, t)) {
		/* another part's mode change at this restart (the ratio reaching
		 * or leaving a stop, the governor taking over) can move the locked
		 * power's direction across zero, where no crossing is left to
		 * find: the direction is the lock's own, and with it the torque
		 * may no longer fit (doc/MODEL.md "Clutch unlock"). Not the belt
		 * held by the shoes behind it: where they slip its locked value
		 * is not the chain's power direction (it turned the scooter's
		 * forward at each unlock of the shoes, and their slip loss went
		 * negative) */
		double direction = direction_ahead(m, s, t, y);
		if (direction != 0 && (direction < 0) != m->modes.power_back) {
			/* decided here: the lock's readings at t (rounding where
			 * the restart sits on the direction's zero) keep it */
			m->modes.power_back = direction < 0;
			c->direction_t = t;
			c->mode = unlock_mode(m, s, t, y, 0);
			if (c->mode != CVT_CLUTCH_LOCKED)
				c->fold = c->near = 0, c->below = -1;
			lock_power_direction(m, s, t, y);
		}
	}
	if (cvt_clutch_mode_of(m, s) == CVT_CLUTCH_LOCKED && c->held && !direction_decided(c, t))
		held_open_direction(m, s, t, y);
	if (cvt_clutch_mode_of(m, s) == CVT_CLUTCH_LOCKED) {
		dir[UNLOCK] = -1;
		if (c->place == 0) /* the first decides the power's direction */
			dir[DIRECTION] = m->modes.power_back ? 1 : -1;
		if (c->fold)
			dir[FOLD] = -1;
		else if (cvt_clutch_fold_possible(m, s))
			dir[FOLD] = c->below ? 1 : -1;
	} else {
		if (!c->held) /* the held belt's clamp has no corner */
			dir[ENGAGE] = c->sides ? -1 : 1;
		dir[LOCK] = -1;
	}
}

void cvt_clutch_act(struct cvt_model *m, const struct cvt_slots *s, int k, int found, double t, double *y)
{
	struct clutch *c = priv(m, s);
	double w_2 = cvt_clutch_input_speed(m, s, t, y);
	switch (k) {
	case ENGAGE:
		c->sides = found > 0;
		return;
	case DIRECTION:
		m->modes.power_back = found < 0;
		c->direction_t = t;
		return;
	case FOLD:
		if (!c->fold) {
			/* the carried torque reached the cam's corner: from above,
			 * on the fold the lock slides along it; elsewhere (h falls
			 * through the corner on both sides) the root goes on below
			 * it, and from below on above it */
			c->below = found < 0;
			c->below_t = t;
			if (found > 0)
				return;
			enter_fold(m, s, t, y);
			if (!c->fold)
				return;
		} else {
			/* the sliding torque left the hull: back to the near root
			 * (T rose through 0) or on to the far one; the side from
			 * the torque at the restart */
			c->fold = c->near = 0, c->below = -1;
		}
		c->mode = unlock_mode(m, s, t, y, 0);
		if (c->mode != CVT_CLUTCH_LOCKED)
			c->fold = c->near = 0, c->below = -1;
		lock_power_direction(m, s, t, y);
		return;
	case LOCK:
	case UNLOCK: {
		enum cvt_clutch_mode next;
		if (k == UNLOCK) {
			/* the margin fell through zero: it slips, whatever side of
			 * the root the located point lies on (re-deciding by the
			 * torque there kept it locked at |T| = capacity to rounding,
			 * and the next segment, starting past the root, never saw
			 * the crossing again: doc/MODEL.md "Clutch unlock") */
			next = unlock_mode(m, s, t, y, 1);
			c->fold = c->near = 0, c->below = -1;
		} else {
			c->fold = c->near = 0, c->below = -1;
			/* the torque that would keep it locked here decides: in the
			 * other parts' modes as they are, and where it does not fit
			 * there, in those they would start the locked segment in
			 * (slip_accel says why: the ratio leaving its stop) */
			struct cvt_quantities q;
			locked_quantities(m, s, t, y, &q);
			double caps[NOWN];
			memcpy(caps, q.own + s->own, sizeof caps);
			next = cvt_coupling_mode_after(caps[CAP_FWD], caps[CAP_BACK], w_2, y[s->y + WB],
						       caps[T_OWN], slip_tol(w_2));
			if (next != CVT_CLUTCH_LOCKED && fabs(w_2 - y[s->y + WB]) <= slip_tol(w_2) &&
			    lock_fits_in_segment(m, s, t, y, &q)) {
				next = CVT_CLUTCH_LOCKED;
				memcpy(caps, q.own + s->own, sizeof caps);
			}
			if (next != CVT_CLUTCH_LOCKED && fabs(w_2 - y[s->y + WB]) <= slip_tol(w_2)) {
				/* the slip reverses: the way it can grow */
				y[s->y + WB] = w_2;
				next = slip_mode(m, s, next, t, y, caps[T_OWN], caps);
			}
		}
		/* the speeds meet exactly where they meet: a lock's root located
		 * short of the meeting (a loose tolerance's step: 1.15 rad/s
		 * apart at rtol 1e-5) leaves the slip as it is, so the crossing
		 * is found again; snapping the bell onto the secondary there
		 * started a slip the wrong way that no event could end
		 * (doc/MODEL.md "Clutch unlock") */
		int met = k == UNLOCK || fabs(w_2 - y[s->y + WB]) <= slip_tol(w_2);
		c->mode = next;
		if (met)
			y[s->y + WB] = w_2;
		struct cvt_event_at here;
		cvt_event_at_init(&here, t, y);
		c->sides = cvt_clutch_engage_value(m, s, &here) > 0;
		lock_power_direction(m, s, t, y);
		return;
	}
	}
}

