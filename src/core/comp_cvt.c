/*
 * The CVT's torque and loss (doc/MODEL.md "The CVT's efficiency and its
 * direction", [8]): T_p from
 * T_s through the efficiency in the direction the power flows. In
 * dissipative mode the direction is a mode; its switch, where T_s wf
 * crosses zero, is two events (T_s = 0, wf = 0). It publishes the
 * secondary's speed w_2 (once, in the kinematics) and the torque it
 * delivers T_2; the final drive takes them unless a coupling (the clutch,
 * model.h) sits between, which then also owns the power's direction.
 */
#include "cvtbench/core/components.h"

#include <math.h>

enum { LOSS, RECOVERED, NLEDGER };
static const struct cvt_ledger_decl ledger[] = {
	[LOSS] = { "CVT loss", CVT_LEDGER_LOSS },
	[RECOVERED] = { "energy recovered", CVT_LEDGER_TALLY },
};
_Static_assert(CVT_COUNT(ledger) == NLEDGER, "one declaration per ledger term");

static double shaft_torque(const struct cvt_model *m, const double *y)
{
	return cvt_shaft_torque(&m->p, y[CVT_Z_TWIST], y[CVT_Z_TWIST_RATE]);
}
/* Without a clutch T_2 = T_s / final_drive has T_s's sign: the events watch T_s. */

/*
 * The power T_s wf changes sign where either factor does. Watching the two
 * factors rather than their product keeps a step in which both cross (the
 * flywheel coming to rest) from hiding the switch: the product would have
 * the same sign at both ends of the step.
 */
static double torque_sign(const struct cvt_model *m, const struct cvt_slots *s, struct cvt_event_at *at)
{
	double t = at->t;
	const double *y = at->y;
	(void)s;
	(void)t;
	return shaft_torque(m, y);
}

static double speed_sign(const struct cvt_model *m, const struct cvt_slots *s, struct cvt_event_at *at)
{
	double t = at->t;
	const double *y = at->y;
	(void)m;
	(void)s;
	(void)t;
	return y[CVT_Z_WF];
}

enum { TORQUE_SIGN, SPEED_SIGN, NEVENTS };
static const struct cvt_event_decl events[] = {
	[TORQUE_SIGN] = { "power direction: T_s = 0", torque_sign },
	[SPEED_SIGN] = { "power direction: wf = 0", speed_sign },
};
_Static_assert(CVT_COUNT(events) == NEVENTS, "one declaration per event");

/* sizes that make T_s and wf comparable: the twist's and wf's tolerance
 * floors */
#define TORQUE_FLOOR 1e-2 /* rad of twist */
#define SPEED_FLOOR 1.0   /* rad/s */
/* of those sizes, far above the rounding a root leaves at a restart */
#define SURE 1e-6

static int sign(double v)
{
	return (v > 0) - (v < 0);
}

static void lock(struct cvt_model *m, const struct cvt_slots *s, double t, const double *y)
{
	(void)s;
	if (m->coupling) /* the coupling owns the power's direction */
		return;
	/* the power's direction, not T_s's sign: with the flywheel turning
	 * backwards (a roll-back) positive T_s carries power to the flywheel */
	double T_s = shaft_torque(m, y), wf = y[CVT_Z_WF], pw = T_s * wf;
	if (pw != 0) {
		m->modes.power_back = pw < 0;
	} else if (wf == 0 && T_s != 0) {
		/* at rest (n0 = 0) the power's sign is the one wf is about to
		 * give it: a root at the start cannot fire to correct it */
		double above, below;
		cvt_flywheel_stall_balance(m, t, y, &above, &below);
		if (above > 0)
			m->modes.power_back = T_s < 0;
		else if (below < 0)
			m->modes.power_back = T_s > 0;
	}
}

static void begin_segment(struct cvt_model *m, const struct cvt_slots *s, double t, const double *y,
			  int *dir)
{
	(void)s;
	(void)t;
	/* a stalled flywheel watches its own balance instead; a coupling owns
	 * the power's direction when there is one */
	if (m->coupling || m->modes.stalled || m->p.eta_mode != CVT_ETA_DISSIPATIVE || !(m->p.eta < 1))
		return;
	/* a restart at one factor's crossing finds it within rounding of zero,
	 * on either side: the factor farther from zero (each against its
	 * tolerance floor's size) keeps its sign, the mode gives the other's */
	double T_s = shaft_torque(m, y), wf = y[CVT_Z_WF];
	/* both factors clearly away from zero and the mode against their
	 * product: a switch taken where both were near zero at once (a flywheel
	 * just about resting at eta = 1e-6) gave the wrong direction, and no
	 * root would correct it. The product decides. */
	double pw = T_s * wf;
	if (fabs(T_s) > SURE * m->p.kt * TORQUE_FLOOR && fabs(wf) > SURE * SPEED_FLOOR &&
	    (pw < 0) != m->modes.power_back)
		m->modes.power_back = pw < 0;
	int back = m->modes.power_back ? -1 : 1;
	int torque, speed;
	if (fabs(T_s) / (m->p.kt * TORQUE_FLOOR) >= fabs(wf) / SPEED_FLOOR) {
		torque = T_s >= 0 ? 1 : -1;
		speed = back * torque;
	} else {
		speed = wf >= 0 ? 1 : -1;
		torque = back * speed;
	}
	dir[TORQUE_SIGN] = -torque;
	dir[SPEED_SIGN] = -speed;
}

static void act(struct cvt_model *m, const struct cvt_slots *s, int k, int found, double t, double *y)
{
	(void)s;
	int other = k == TORQUE_SIGN ? sign(y[CVT_Z_WF]) : sign(shaft_torque(m, y));
	m->modes.power_back = found * other < 0;
	cvt_flywheel_stall_if_held(m, t, y);
}

/* after the ratio law's (i) and the flywheel's state (wf); a coupling's
 * kinematics, later in model order, may set w_out again */
static void kinematics(const struct cvt_model *m, const struct cvt_slots *s, double t,
		       const double *y, struct cvt_quantities *q)
{
	(void)m;
	(void)s;
	(void)t;
	(void)y;
	q->w_out = q->w_2 = cvt_secondary_speed(q->i, q->wf);
}

static void dynamics(const struct cvt_model *m, const struct cvt_slots *s, struct cvt_quantities *q)
{
	(void)s;
	q->T_fric = 0;
	if (m->coupling) {
		m->coupling->torque(m, cvt_coupling_slots(m), q);
	} else {
		q->T_2 = q->T_s * m->inv_final_drive;
		if (m->law->shift)
			m->law->shift(m, q);
	}
	q->T_p = cvt_primary_torque(m, q->i, q->T_2, m->modes.power_back);
	/* the shift friction's power F_band |x_p'| is drawn from the primary
	 * (doc/MODEL.md "Shift friction and hysteresis"); a frictionless law
	 * leaves T_p's bits as they were */
	if (q->T_fric != 0)
		q->T_p += q->T_fric;
}

static void derivs(const struct cvt_model *m, const struct cvt_slots *s,
		   const struct cvt_quantities *q, double *dy, double *dl)
{
	(void)m;
	(void)dy;
	dl[s->ledger + LOSS] = q->wf * (q->T_p - q->i * q->T_2);
	/* the power into the flywheel while the wheel drives it
	 * (doc/MODEL.md "Energy ledger"): T_p carries T_2's sign, so with a
	 * clutch it flows back when T_2 < 0; its sign changes at the power
	 * direction's events, so the quadrature's integrand is smooth in each
	 * segment (a jump at a command is a segment's end) */
	double back = -q->T_p * q->wf;
	dl[s->ledger + RECOVERED] = back > 0 ? back : 0;
}

const struct cvt_component cvt_comp_cvt = {
	.name = "cvt",
	.ledger = ledger,
	.nledger = NLEDGER,
	.events = events,
	.nevents = NEVENTS,
	.lock = lock,
	.begin_segment = begin_segment,
	.act = act,
	.kinematics = kinematics,
	.dynamics = dynamics,
	.derivs = derivs,
};
