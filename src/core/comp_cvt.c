/*
 * The CVT's torque and loss (doc/MODEL.md section 1, [8], note A): T_p from
 * T_s through the efficiency in the direction the power flows. In
 * dissipative mode the direction is a mode; its switch, where T_s wf
 * crosses zero, is an event.
 */
#include "cvtbench/core/components.h"

#include <math.h>

enum { LOSS, NLEDGER };
static const struct cvt_ledger_decl ledger[] = {
	[LOSS] = { "CVT loss", CVT_LEDGER_LOSS },
};
_Static_assert(CVT_COUNT(ledger) == NLEDGER, "one declaration per ledger term");

/* T_s wf: the power through the CVT */
static double power(const struct cvt_model *m, const struct cvt_slots *s, double t, const double *y)
{
	(void)s;
	(void)t;
	return cvt_shaft_torque(&m->p, y[CVT_Z_TWIST], y[CVT_Z_TWIST_RATE]) * y[CVT_Z_WF];
}

enum { POWER_DIRECTION, NEVENTS };
static const struct cvt_event_decl events[] = {
	[POWER_DIRECTION] = { "power direction", power },
};
_Static_assert(CVT_COUNT(events) == NEVENTS, "one declaration per event");

static void lock(struct cvt_model *m, const struct cvt_slots *s, double t, const double *y)
{
	/* the power's direction, not T_s's sign: with the flywheel turning
	 * backwards (a roll-back) positive T_s carries power to the flywheel */
	double pw = power(m, s, t, y);
	if (pw != 0)
		m->modes.power_back = pw < 0;
}

static void begin_segment(struct cvt_model *m, const struct cvt_slots *s, double t, const double *y,
			  int *dir)
{
	(void)s;
	(void)t;
	(void)y;
	/* a stalled flywheel watches its own balance instead */
	if (!m->modes.stalled && m->p.eta_mode == CVT_ETA_DISSIPATIVE && m->p.eta < 1)
		dir[POWER_DIRECTION] = m->modes.power_back ? 1 : -1;
}

static void act(struct cvt_model *m, const struct cvt_slots *s, int k, int found, double t, double *y)
{
	(void)s;
	(void)k;
	m->modes.power_back = found < 0;
	cvt_flywheel_stall_if_held(m, t, y);
}

static void dynamics(const struct cvt_model *m, const struct cvt_slots *s, struct cvt_quantities *q)
{
	(void)s;
	q->T_p = cvt_primary_torque(&m->p, q->i, q->T_s, m->modes.power_back);
}

static void derivs(const struct cvt_model *m, const struct cvt_slots *s,
		   const struct cvt_quantities *q, double *dy, double *dl)
{
	(void)m;
	(void)dy;
	dl[s->ledger + LOSS] = q->wf * (q->T_p - q->i * q->T_s);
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
	.dynamics = dynamics,
	.derivs = derivs,
};
