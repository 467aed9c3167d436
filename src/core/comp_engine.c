/*
 * Engine (doc/MODEL.md section 1): constant power above the idle speed,
 * constant torque, or off. The power engine's idle governor is a mode; its
 * switch at wf = w_idle is an event.
 */
#include "cvtbench/core/components.h"

enum { WORK, NLEDGER };
static const struct cvt_ledger_decl ledger[] = {
	[WORK] = { "engine work", CVT_LEDGER_SOURCE },
};
_Static_assert(CVT_COUNT(ledger) == NLEDGER, "one declaration per ledger term");

static double idle(const struct cvt_model *m, const struct cvt_slots *s, double t, const double *y)
{
	(void)s;
	(void)t;
	return y[CVT_Z_WF] - m->p.w_idle;
}

enum { IDLE, NEVENTS };
static const struct cvt_event_decl events[] = {
	[IDLE] = { "idle governor", idle },
};
_Static_assert(CVT_COUNT(events) == NEVENTS, "one declaration per event");

static void lock(struct cvt_model *m, const struct cvt_slots *s, double t, const double *y)
{
	(void)s;
	(void)t;
	if (m->p.engine == CVT_ENGINE_POWER && y[CVT_Z_WF] != m->p.w_idle)
		m->modes.below_idle = y[CVT_Z_WF] < m->p.w_idle;
}

static void begin_segment(struct cvt_model *m, const struct cvt_slots *s, double t, const double *y,
			  int *dir)
{
	(void)s;
	(void)t;
	(void)y;
	if (m->p.engine == CVT_ENGINE_POWER)
		dir[IDLE] = m->modes.below_idle ? 1 : -1;
}

static void act(struct cvt_model *m, const struct cvt_slots *s, int k, int found, double t, double *y)
{
	(void)s;
	(void)k;
	(void)t;
	(void)y;
	m->modes.below_idle = found < 0;
}

static void dynamics(const struct cvt_model *m, const struct cvt_slots *s, struct cvt_quantities *q)
{
	(void)s;
	q->T_e = cvt_engine_torque(&m->p, q->wf, m->modes.below_idle);
}

static void derivs(const struct cvt_model *m, const struct cvt_slots *s,
		   const struct cvt_quantities *q, double *dy, double *dl)
{
	(void)m;
	(void)dy;
	dl[s->ledger + WORK] = q->T_e * q->wf;
}

const struct cvt_component cvt_comp_engine = {
	.name = "engine",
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
