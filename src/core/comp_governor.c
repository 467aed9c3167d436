/*
 * The speed governor of a small engine (doc/MODEL.md "Speed governor"): a
 * droop controller on the throttle plate with a first-order lag. Its
 * plate g is a state, published as q->gov_plate, which the engine reads
 * (cvt_engine_torque: plate = min(max(driver, idle governor), g)):
 *
 *   g*(w)  = clamp((w_g - w) / (delta w_g), 0, 1)
 *   dg/dt  = (g*(w) - g) / tau
 *
 * Present only with the curve engine and gov_rpm > 0, so without it the
 * state vector is the one before it. Its corners are events: the two ends
 * of g*'s ramp, and the plate's switch between the driver's side and g.
 */
#include "cvtbench/core/components.h"
#include "cvtbench/core/channels.h"

enum { PLATE, NSTATES };
static const struct cvt_state_decl states[] = {
	[PLATE] = { "gov_plate", "-", 1, CVT_Q(gov_plate) },
};
_Static_assert(CVT_COUNT(states) == NSTATES, "one declaration per state");

static double target(const struct cvt_params *p, double w)
{
	double g = (p->w_gov - w) / (p->gov_droop * p->w_gov);
	return g < 0 ? 0 : g > 1 ? 1 : g;
}

/* the driver's side of the plate, max(throttle, idle governor) */
static double driver_side(const struct cvt_params *p, double w)
{
	struct cvt_throttle_spec th;
	cvt_params_throttle_spec(p, &th);
	return cvt_throttle_effective(&th, w);
}

static double ev_closed(const struct cvt_model *m, const struct cvt_slots *s, struct cvt_event_at *at)
{
	(void)s;
	return at->y[CVT_Z_WF] - m->p.w_gov;
}

static double ev_open(const struct cvt_model *m, const struct cvt_slots *s, struct cvt_event_at *at)
{
	(void)s;
	return at->y[CVT_Z_WF] - m->p.w_gov * (1 - m->p.gov_droop);
}

/* the min switches where g meets the driver's side (both continuous in
 * the state, so the difference is too) */
static double ev_plate(const struct cvt_model *m, const struct cvt_slots *s, struct cvt_event_at *at)
{
	return at->y[s->y + PLATE] - driver_side(&m->p, at->y[CVT_Z_WF]);
}

enum { CLOSED, OPEN, SWITCH, NEVENTS };
static const struct cvt_event_decl events[] = {
	[CLOSED] = { "speed governor: closed", ev_closed },
	[OPEN] = { "speed governor: open", ev_open },
	[SWITCH] = { "speed governor: plate", ev_plate },
};
_Static_assert(CVT_COUNT(events) == NEVENTS, "one declaration per event");

/* its private block: the events' sides (bit k: event k's value > 0) */
struct governor {
	int sides;
};

static int present(const struct cvt_params *p)
{
	return cvt_speed_governed(p);
}

/* it starts settled: the plate its target at the initial speed */
static void init(struct cvt_model *m, const struct cvt_slots *s, double *y)
{
	y[s->y + PLATE] = target(&m->p, y[CVT_Z_WF]);
}

static void lock(struct cvt_model *m, const struct cvt_slots *s, double t, const double *y)
{
	((struct governor *)cvt_private(m, s))->sides = cvt_event_sides(m, s, events, NEVENTS, t, y);
}

static void begin_segment(struct cvt_model *m, const struct cvt_slots *s, double t, const double *y,
			  int *dir)
{
	(void)t;
	(void)y;
	cvt_event_sides_dirs(((const struct governor *)cvt_private_c(m, s))->sides, NEVENTS, dir);
	/* at full throttle the plate is g throughout (doc/MODEL.md "Speed
	 * governor"): its switch would only be roundoff meeting 1 */
	if (m->p.throttle >= 1)
		dir[SWITCH] = CVT_EVENT_OFF;
}

static void act(struct cvt_model *m, const struct cvt_slots *s, int k, int found, double t, double *y)
{
	(void)t;
	(void)y;
	struct governor *g = cvt_private(m, s);
	g->sides = cvt_event_sides_cross(g->sides, k, found);
}

/*
 * Cutting in, from its events' sides: its ramp's target is below fully
 * open (past OPEN) and g is the smaller side of the plate's min (not above
 * SWITCH). At full throttle g starts equal to the driver's side, so SWITCH
 * is not above and the OPEN crossing is where g leaves 1: there it cuts in.
 * Below OPEN again its target is open and it only lags back: not closing.
 */
static const char *mode_text(const struct cvt_model *m, const struct cvt_slots *s)
{
	int sides = ((const struct governor *)cvt_private_c(m, s))->sides;
	return (sides & 1 << OPEN) && !(sides & 1 << SWITCH) ? "speed governor closing the plate" : NULL;
}

static void derivs(const struct cvt_model *m, const struct cvt_slots *s,
		   const struct cvt_quantities *q, double *dy, double *dl)
{
	(void)dl;
	dy[s->y + PLATE] = (target(&m->p, q->wf) - q->gov_plate) / m->p.gov_tau;
}

/* The loop (w, g) linearised on the ramp: its eigenvalues are bounded by
 * the lag's rate 1/tau and the loop's sqrt(T_max / (J_f tau delta w_g))
 * (doc/MODEL.md "Speed governor"); twice the larger is a safe bound. */
static double stiffness(const struct cvt_model *m, const struct cvt_slots *s, double t, const double *y)
{
	(void)s;
	(void)t;
	(void)y;
	const struct cvt_params *p = &m->p;
	double T_max = 0;
	for (int k = 0; k < p->curve.n; k++)
		T_max = fmax(T_max, p->curve.T[k]);
	double lag = 1 / p->gov_tau;
	double loop = sqrt(T_max / (p->Jf * p->gov_tau * p->gov_droop * p->w_gov));
	return 2 * fmax(lag, loop);
}

static void point(const struct cvt_model *m, const struct cvt_slots *s,
		  const struct cvt_quantities *q, int with_dynamics, struct cvt_point *pt)
{
	(void)m;
	(void)with_dynamics;
	pt->out[s->out] = q->gov_plate;
}

static int with_governor(const struct cvt_params *p)
{
	return present(p);
}

static const struct cvt_channel_info channels[] = {
	{ "gov_throttle", "-", "-", 1, 0, "speed governor's plate g (gov_rpm > 0)", NULL, with_governor, 0 },
};

const struct cvt_component cvt_comp_governor = {
	.name = "speed governor",
	.states = states,
	.nstates = NSTATES,
	.events = events,
	.nevents = NEVENTS,
	.private_size = sizeof(struct governor),
	.channels = channels,
	.nchannels = CVT_COUNT(channels),
	.nout = 1,
	.present = present,
	.init = init,
	.lock = lock,
	.begin_segment = begin_segment,
	.act = act,
	.derivs = derivs,
	.stiffness = stiffness,
	.point = point,
	.mode_text = mode_text,
};
