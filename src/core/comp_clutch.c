/*
 * The final drive and the centrifugal clutch (VARIATOR.md section 1,
 * clutch.h). The clutch's state is the bell's speed wb; its modes are
 * slipping forward, slipping back and locked (the slip direction is a
 * mode, frozen between events), and while locked the power's direction
 * through the CVT (the sign of J_f B + J_b i A, an event). Its events:
 * the shoes' engagement corner (restart only), lock (the slip falls
 * through zero; the clutch locks if the torque that keeps it locked fits
 * the capacity, else the slip reverses), unlock (that torque leaves the
 * capacity). The ledger gains the slip loss T_c (w_2 - wb); the bell's
 * kinetic energy is stored.
 */
#include "cvtbench/core/components.h"

#include <math.h>

enum { WB, NSTATES };
static const struct cvt_state_decl states[] = {
	[WB] = { "wb", "rad/s", 1, CVT_Q(wb) },
};
_Static_assert(CVT_COUNT(states) == NSTATES, "one declaration per state");

enum { SLIP, NLEDGER };
static const struct cvt_ledger_decl ledger[] = {
	[SLIP] = { "clutch slip loss", CVT_LEDGER_LOSS },
};
_Static_assert(CVT_COUNT(ledger) == NLEDGER, "one declaration per ledger term");

static int present(const struct cvt_params *p)
{
	return p->clutch != 0;
}

/* ---- T_2 (called by the CVT's dynamics) ---- */

struct shift_ctx {
	const struct cvt_model *m;
	struct cvt_quantities *q;
};

static double shift_at(double T_2, void *ctx)
{
	struct shift_ctx *c = ctx;
	c->q->T_2 = T_2;
	c->m->law->shift(c->m, c->q);
	return c->q->di;
}

#define LOCK_TOL 1e-10 /* N*m, relative to 1 + |T_s / N|: the fixed point's tolerance */

void cvt_model_secondary_torque(const struct cvt_model *m, struct cvt_quantities *q)
{
	const struct cvt_params *p = &m->p;
	q->T_cc = 0;
	q->lock_direction = NAN;
	if (!p->clutch) {
		q->T_2 = q->T_s * m->inv_final_drive;
		if (m->law->shift)
			m->law->shift(m, q);
		return;
	}
	double w_2 = q->i * q->wf;
	enum cvt_clutch_mode mode = (enum cvt_clutch_mode)m->modes.clutch_mode;
	if (mode != CVT_CLUTCH_LOCKED) {
		int dir = cvt_clutch_mode_dir(mode);
		q->T_cc = cvt_clutch_capacity(&m->clutch, w_2, dir);
		q->T_2 = dir * q->T_cc;
		if (m->law->shift)
			m->law->shift(m, q);
		return;
	}
	struct cvt_clutch_line l = {
		.J_f = p->Jf, .A = q->T_e - q->T_bf, .T_load = q->T_s / p->final_drive,
		.i = q->i, .w_f = q->wf, .eta = p->eta, .eta_paper = p->eta_mode == CVT_ETA_PAPER,
		.e_mode = m->modes.power_back ? -1 : 1,
	};
	struct cvt_clutch_locked r;
	if (m->law->shift) {
		struct shift_ctx ctx = { m, q };
		/* converges in ~4 evaluations (doc/VARIATOR-calibration.md); a
		 * failure leaves the last iterate, whose error the ledger shows */
		(void)cvt_clutch_locked_solve(&m->clutch, &l, shift_at, &ctx,
					      LOCK_TOL * (1 + fabs(l.T_load)), &r);
	} else {
		cvt_clutch_locked_eval(&m->clutch, &l, q->di, &r);
	}
	q->T_2 = r.T_req;
	q->lock_direction = r.direction;
	q->T_cc = cvt_clutch_capacity(&m->clutch, w_2, r.T_req >= 0 ? 1 : -1);
}

/* ---- modes and events ---- */

static enum cvt_clutch_mode mode_of(const struct cvt_model *m)
{
	return (enum cvt_clutch_mode)m->modes.clutch_mode;
}

static double engage(const struct cvt_model *m, const struct cvt_slots *s, struct cvt_event_at *at)
{
	double t = at->t;
	const double *y = at->y;
	(void)s;
	return cvt_model_ratio(m, t, y) * y[CVT_Z_WF] - cvt_clutch_engage_speed(&m->clutch);
}

static double lock_value(const struct cvt_model *m, const struct cvt_slots *s, struct cvt_event_at *at)
{
	double t = at->t;
	const double *y = at->y;
	double w_2 = cvt_model_ratio(m, t, y) * y[CVT_Z_WF];
	return cvt_clutch_mode_dir(mode_of(m)) * (w_2 - y[s->y + WB]);
}

static double unlock_value(const struct cvt_model *m, const struct cvt_slots *s, struct cvt_event_at *at)
{
	(void)s;
	const struct cvt_quantities *q = cvt_event_quantities(m, at);
	double g[CVT_CLUTCH_EV_N];
	cvt_clutch_events(&m->clutch, mode_of(m), q->i * q->wf, q->i * q->wf, q->T_2, g);
	return g[CVT_CLUTCH_EV_UNLOCK];
}

static double direction_value(const struct cvt_model *m, const struct cvt_slots *s, struct cvt_event_at *at)
{
	(void)s;
	return cvt_event_quantities(m, at)->lock_direction;
}

enum { ENGAGE, LOCK, UNLOCK, DIRECTION, NEVENTS };
static const struct cvt_event_decl events[] = {
	[ENGAGE] = { "clutch: engagement", engage },
	[LOCK] = { "clutch: lock", lock_value },
	[UNLOCK] = { "clutch: unlock", unlock_value },
	[DIRECTION] = { "clutch locked: power direction", direction_value },
};
_Static_assert(CVT_COUNT(events) == NEVENTS, "one declaration per event");

int cvt_event_sides(const struct cvt_model *m, const struct cvt_slots *s,
		    const struct cvt_event_decl *ev, int nevents, double t, const double *y)
{
	int sides = 0;
	struct cvt_event_at at;
	cvt_event_at_init(&at, t, y);
	for (int k = 0; k < nevents; k++)
		if (ev[k].value(m, s, &at) > 0)
			sides |= 1 << k;
	return sides;
}

/* The power's direction through the CVT in the clutch's mode at (t, y). */
static void lock_power_direction(struct cvt_model *m, double t, const double *y)
{
	int dir = cvt_clutch_mode_dir(mode_of(m));
	if (dir) {
		m->modes.power_back = dir < 0;
		return;
	}
	struct cvt_quantities q;
	cvt_model_quantities(m, t, y, &q);
	if (q.lock_direction != 0)
		m->modes.power_back = q.lock_direction < 0;
}

static void init(struct cvt_model *m, const struct cvt_slots *s, double *y)
{
	if (m->p.start == CVT_START_STANDSTILL) {
		/* at rest, the engine at idle: the open clutch slips forward
		 * with no capacity */
		y[s->y + WB] = 0;
		m->modes.clutch_mode = CVT_CLUTCH_SLIP_FWD;
	} else {
		y[s->y + WB] = cvt_model_ratio(m, 0, y) * y[CVT_Z_WF];
		m->modes.clutch_mode = CVT_CLUTCH_LOCKED;
	}
}

/*
 * The slipping mode a locked clutch leaves in when the torque it carries
 * has left the capacity of one direction (doc/MODEL.md "Clutch unlock"):
 * the direction whose margin, capacity minus carried torque, is the
 * smaller. Returns CVT_CLUTCH_LOCKED while both margins are >= 0.
 */
/*
 * The quantities of the clutch locked at (t, y), with the power's direction
 * that locking gives there: the sign of J_f B + J_b i A. The direction of
 * the mode left behind (a backward slip flows power back) would weigh the
 * bell's inertia with the other efficiency and misjudge whether T_req fits
 * (kt 1e6 on the moped: locked T_req 83.4 N*m > 77.5 with eta, a lock with
 * 1/eta, so the clutch slipped forward while the bell ran ahead and the
 * slip loss went negative: doc/MODEL.md "Clutch unlock").
 */
static void locked_quantities(struct cvt_model *m, double t, const double *y, struct cvt_quantities *q)
{
	m->modes.clutch_mode = CVT_CLUTCH_LOCKED;
	cvt_model_quantities(m, t, y, q);
	if (q->lock_direction != 0 && (q->lock_direction < 0) != m->modes.power_back) {
		m->modes.power_back = q->lock_direction < 0;
		cvt_model_quantities(m, t, y, q);
	}
}

/* d(w_2 - w_b)/dt at (t, y) with the speeds equal, slipping in MODE */
static double slip_accel(struct cvt_model *m, enum cvt_clutch_mode mode, double t, const double *y)
{
	m->modes.clutch_mode = mode;
	m->modes.power_back = cvt_clutch_mode_dir(mode) < 0;
	struct cvt_quantities q;
	cvt_model_quantities(m, t, y, &q);
	return q.di * q.wf + q.i * q.dwf - q.dwb;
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
static enum cvt_clutch_mode slip_mode(struct cvt_model *m, enum cvt_clutch_mode preferred, double t,
				      const double *y, double T_req)
{
	enum cvt_clutch_mode other = preferred == CVT_CLUTCH_SLIP_FWD ? CVT_CLUTCH_SLIP_BACK : CVT_CLUTCH_SLIP_FWD;
	double a = slip_accel(m, preferred, t, y), b = slip_accel(m, other, t, y);
	/* at an unlock's root T_req = the capacity, so the preferred mode's
	 * slip starts with zero acceleration (to rounding; the slip grows as
	 * the torque goes on past the capacity): zero against the scale of the
	 * two modes' difference counts as growing */
	double zero = 1e-6 * (fabs(a) + fabs(b));
	if (cvt_clutch_mode_dir(preferred) * a >= -zero)
		return preferred;
	if (cvt_clutch_mode_dir(other) * b > zero)
		return other;
	cvt_model_fault(m, "clutch: no mode fits at t = %.9g s: locked it would carry %.6g N*m "
			"against the capacities %.6g and -%.6g N*m, and slipping either way the slip "
			"would turn back at once (%.6g and %.6g rad/s^2): the shift law is too stiff "
			"for the clutch (doc/MODEL.md \"Clutch unlock\")", t, T_req,
			cvt_clutch_capacity(&m->clutch, cvt_model_ratio(m, t, y) * y[CVT_Z_WF], 1),
			cvt_clutch_capacity(&m->clutch, cvt_model_ratio(m, t, y) * y[CVT_Z_WF], -1), a, b);
	return preferred;
}

static enum cvt_clutch_mode unlock_mode(struct cvt_model *m, double t, const double *y, int always)
{
	struct cvt_quantities q;
	locked_quantities(m, t, y, &q);
	double w_2 = q.i * q.wf;
	double fwd = cvt_clutch_capacity(&m->clutch, w_2, 1) - q.T_2;
	double back = cvt_clutch_capacity(&m->clutch, w_2, -1) + q.T_2;
	if (!always && fwd >= 0 && back >= 0)
		return CVT_CLUTCH_LOCKED;
	return slip_mode(m, fwd <= back ? CVT_CLUTCH_SLIP_FWD : CVT_CLUTCH_SLIP_BACK, t, y, q.T_2);
}

static void lock(struct cvt_model *m, const struct cvt_slots *s, double t, const double *y)
{
	/* a command (mu_clutch, F_shoe, kt, the throttle) or a rolling start
	 * below engagement can put the carried torque past the capacity
	 * before the segment starts: no crossing is left to find, so the
	 * mode is decided here (doc/MODEL.md "Clutch unlock") */
	if (mode_of(m) == CVT_CLUTCH_LOCKED)
		m->modes.clutch_mode = unlock_mode(m, t, y, 0);
	m->modes.clutch_sides = cvt_event_sides(m, s, events, 1, t, y);
	lock_power_direction(m, t, y);
}

static void begin_segment(struct cvt_model *m, const struct cvt_slots *s, double t, const double *y,
			  int *dir)
{
	(void)s;
	(void)t;
	(void)y;
	if (mode_of(m) == CVT_CLUTCH_LOCKED) {
		dir[UNLOCK] = -1;
		dir[DIRECTION] = m->modes.power_back ? 1 : -1;
	} else {
		dir[ENGAGE] = m->modes.clutch_sides ? -1 : 1;
		dir[LOCK] = -1;
	}
}

/* Slip speeds closer than this at a lock or unlock count as equal. */
static double slip_tol(double w_2)
{
	return 1e-6 * (1 + fabs(w_2));
}

static void act(struct cvt_model *m, const struct cvt_slots *s, int k, int found, double t, double *y)
{
	double w_2 = cvt_model_ratio(m, t, y) * y[CVT_Z_WF];
	switch (k) {
	case ENGAGE:
		m->modes.clutch_sides = found > 0;
		return;
	case DIRECTION:
		m->modes.power_back = found < 0;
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
			next = unlock_mode(m, t, y, 1);
		} else {
			/* the torque that would keep it locked here decides */
			struct cvt_quantities q;
			locked_quantities(m, t, y, &q);
			next = cvt_clutch_mode_after(&m->clutch, w_2, y[s->y + WB], q.T_2, slip_tol(w_2));
			if (next != CVT_CLUTCH_LOCKED && fabs(w_2 - y[s->y + WB]) <= slip_tol(w_2)) {
				/* the slip reverses: the way it can grow */
				y[s->y + WB] = w_2;
				next = slip_mode(m, next, t, y, q.T_2);
			}
		}
		m->modes.clutch_mode = next;
		y[s->y + WB] = w_2; /* the speeds meet exactly */
		struct cvt_event_at here;
		cvt_event_at_init(&here, t, y);
		m->modes.clutch_sides = engage(m, s, &here) > 0;
		lock_power_direction(m, t, y);
		return;
	}
	}
}

static void dynamics(const struct cvt_model *m, const struct cvt_slots *s, struct cvt_quantities *q)
{
	(void)s;
	if (mode_of(m) == CVT_CLUTCH_LOCKED)
		q->dwb = q->di * q->wf + q->i * q->dwf;
	else
		q->dwb = (q->T_2 - q->T_s / m->p.final_drive) / m->p.J_bell;
}

static void derivs(const struct cvt_model *m, const struct cvt_slots *s,
		   const struct cvt_quantities *q, double *dy, double *dl)
{
	dy[s->y + WB] = q->dwb;
	dl[s->ledger + SLIP] = mode_of(m) == CVT_CLUTCH_LOCKED ? 0 : q->T_2 * (q->i * q->wf - q->wb);
}

static double stored(const struct cvt_model *m, const struct cvt_quantities *q)
{
	double w = cvt_output_speed(&m->p, &m->modes, q);
	return 0.5 * m->p.J_bell * w * w;
}

const struct cvt_component cvt_comp_clutch = {
	.name = "clutch",
	.states = states,
	.nstates = NSTATES,
	.ledger = ledger,
	.nledger = NLEDGER,
	.events = events,
	.nevents = NEVENTS,
	.present = present,
	.init = init,
	.lock = lock,
	.begin_segment = begin_segment,
	.act = act,
	.dynamics = dynamics,
	.derivs = derivs,
	.stored = stored,
};
