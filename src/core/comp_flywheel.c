/*
 * Flywheel + primary (doc/MODEL.md "State and equations", [1], [9]) and its
 * stall mode ("Engine, flywheel and road"):
 * when the power through the CVT reverses with the flywheel at rest and the
 * engine's torque lies between what the CVT asks in its two power
 * directions, both sides push wf back to zero and the flywheel is held
 * there (a sliding mode, like static friction) until one side's balance
 * lets it go: two events.
 */
#include "cvtbench/core/components.h"

#include <math.h>

/* |wf| below which a power reversal counts as wf crossing zero (the event
 * is located far closer; T_s crossing zero leaves wf large) */
#define STALL_SPEED 1e-6 /* rad/s */

enum { WF, NSTATES };
static const struct cvt_state_decl states[] = {
	[WF] = { "wf", "rad/s", 1, CVT_Q(wf) },
};
_Static_assert(CVT_COUNT(states) == NSTATES, "one declaration per state");

enum { LOSS, NLEDGER };
static const struct cvt_ledger_decl ledger[] = {
	[LOSS] = { "flywheel loss", CVT_LEDGER_LOSS },
};
_Static_assert(CVT_COUNT(ledger) == NLEDGER, "one declaration per ledger term");

void cvt_flywheel_stall_balance(const struct cvt_model *m, double t, const double *y, double *above,
				double *below)
{
	const struct cvt_params *p = &m->p;
	double i = cvt_model_ratio(m, t, y);
	/* wf taken as 0 with the wheel speed kept: eps' = 0 - wv */
	double wv = cvt_secondary_speed(i, y[CVT_Z_WF]) / p->final_drive - y[CVT_Z_TWIST_RATE];
	double T_s = cvt_shaft_torque(p, y[CVT_Z_TWIST], i * 0 - wv) / p->final_drive;
	/* at rest the power engine is below its idle speed, a speed
	 * governor's target is fully open (its lag not seen here); T_bf(0) = 0 */
	double T_e = cvt_engine_torque(p, 0, 1, 1);
	double forward = cvt_primary_torque(m, i, T_s, 0), back = cvt_primary_torque(m, i, T_s, 1);
	/* just above zero speed power flows to the wheel iff T_s >= 0 */
	*above = T_e - (T_s >= 0 ? forward : back);
	*below = T_e - (T_s >= 0 ? back : forward);
}

static double stall_above(const struct cvt_model *m, const struct cvt_slots *s, struct cvt_event_at *at)
{
	double t = at->t;
	const double *y = at->y;
	(void)s;
	double above, below;
	cvt_flywheel_stall_balance(m, t, y, &above, &below);
	return above;
}

static double stall_below(const struct cvt_model *m, const struct cvt_slots *s, struct cvt_event_at *at)
{
	double t = at->t;
	const double *y = at->y;
	(void)s;
	double above, below;
	cvt_flywheel_stall_balance(m, t, y, &above, &below);
	return below;
}

enum { STALL_ABOVE, STALL_BELOW, NEVENTS };
static const struct cvt_event_decl events[] = {
	[STALL_ABOVE] = { "stall: engine wins", stall_above },
	[STALL_BELOW] = { "stall: load wins", stall_below },
};
_Static_assert(CVT_COUNT(events) == NEVENTS, "one declaration per event");

void cvt_flywheel_stall_if_held(struct cvt_model *m, double t, double *y)
{
	double T_s = cvt_shaft_torque(&m->p, y[CVT_Z_TWIST], y[CVT_Z_TWIST_RATE]);
	if (!(fabs(y[CVT_Z_WF]) < STALL_SPEED) || T_s == 0)
		return;
	double above, below;
	cvt_flywheel_stall_balance(m, t, y, &above, &below);
	if (above < 0 && below > 0) {
		m->modes.stalled = 1;
		/* wf becomes exactly 0, the wheel speed i wf - u stays */
		y[CVT_Z_TWIST_RATE] -= cvt_secondary_speed(cvt_model_ratio(m, t, y), y[CVT_Z_WF]) / m->p.final_drive;
		y[CVT_Z_WF] = 0;
	}
}

static void init(struct cvt_model *m, const struct cvt_slots *s, double *y)
{
	(void)s;
	y[CVT_Z_WF] = m->p.start == CVT_START_STANDSTILL ? m->p.w_idle : m->p.w0;
}

static void lock(struct cvt_model *m, const struct cvt_slots *s, double t, const double *y)
{
	(void)s;
	if (y[CVT_Z_WF] == 0) {
		double above, below;
		cvt_flywheel_stall_balance(m, t, y, &above, &below);
		m->modes.stalled = above < 0 && below > 0;
	} else {
		m->modes.stalled = 0;
	}
}

static void begin_segment(struct cvt_model *m, const struct cvt_slots *s, double t, const double *y,
			  int *dir)
{
	(void)s;
	(void)t;
	(void)y;
	if (m->modes.stalled) {
		/* held at wf = 0 until one side's balance lets it go */
		dir[STALL_ABOVE] = 1;
		dir[STALL_BELOW] = -1;
	}
}

static void act(struct cvt_model *m, const struct cvt_slots *s, int k, int found, double t, double *y)
{
	(void)s;
	(void)found;
	double T_s = cvt_shaft_torque(&m->p, y[CVT_Z_TWIST], y[CVT_Z_TWIST_RATE]);
	/* A root of the solver's interpolant over a long stalled step need not
	 * be one of the balance (eta = 1e-6 scales it by 1e6): where the
	 * balance still holds the flywheel, it stays held. */
	double above, below;
	cvt_flywheel_stall_balance(m, t, y, &above, &below);
	double slack = 1e-6 * (fabs(cvt_engine_torque(&m->p, 0, 1, 1)) +
			       fabs(cvt_model_ratio(m, t, y) * T_s / m->p.eta));
	if (k == STALL_ABOVE ? above < -slack : below > slack)
		return;
	m->modes.stalled = 0;
	if (k == STALL_ABOVE) /* the engine wins: turns forward */
		m->modes.power_back = T_s < 0;
	else /* the load wins: turns backward */
		m->modes.power_back = T_s >= 0;
}

/* T_bf is a function of wf alone: known before the dynamics */
static void kinematics(const struct cvt_model *m, const struct cvt_slots *s, double t,
		       const double *y, struct cvt_quantities *q)
{
	(void)s;
	(void)t;
	(void)y;
	q->T_bf = cvt_flywheel_loss_torque(&m->p, q->wf);
}

static void dynamics(const struct cvt_model *m, const struct cvt_slots *s, struct cvt_quantities *q)
{
	(void)s;
	if (m->modes.stalled) { /* held: the CVT passes what holds the flywheel */
		q->T_p = q->T_e - q->T_bf;
		q->dwf = 0;
	} else {
		q->dwf = (q->T_e - q->T_bf - q->T_p) * m->inv_Jf;
	}
}

static void derivs(const struct cvt_model *m, const struct cvt_slots *s,
		   const struct cvt_quantities *q, double *dy, double *dl)
{
	(void)m;
	dy[CVT_Z_WF] = q->dwf;
	dl[s->ledger + LOSS] = q->T_bf * q->wf;
}

static double stored(const struct cvt_model *m, const struct cvt_slots *s, const struct cvt_quantities *q)
{
	(void)s;
	return 0.5 * m->p.Jf * q->wf * q->wf;
}

static const char *mode_text(const struct cvt_model *m, const struct cvt_slots *s)
{
	(void)s;
	return m->modes.stalled ? "flywheel stalled" : NULL;
}

const struct cvt_component cvt_comp_flywheel = {
	.name = "flywheel",
	.states = states,
	.nstates = NSTATES,
	.ledger = ledger,
	.nledger = NLEDGER,
	.events = events,
	.nevents = NEVENTS,
	.init = init,
	.lock = lock,
	.begin_segment = begin_segment,
	.act = act,
	.kinematics = kinematics,
	.dynamics = dynamics,
	.derivs = derivs,
	.stored = stored,
	.mode_text = mode_text,
};
