/*
 * Engine (doc/MODEL.md "Engine, flywheel and road"; the curve's corners:
 * "Engine curve and throttle", "Motoring torque and engine braking"; its
 * work is negative while it brakes): constant power above the idle speed,
 * constant torque, or off. The power engine's idle governor is a mode; its
 * switch at wf = w_idle is an event.
 */
#include "cvtbench/core/components.h"
#include "cvtbench/core/channels.h"

enum { WORK, NLEDGER };
static const struct cvt_ledger_decl ledger[] = {
	[WORK] = { "engine work", CVT_LEDGER_SOURCE },
};
_Static_assert(CVT_COUNT(ledger) == NLEDGER, "one declaration per ledger term");

/* its private block: its mode, engine = power and wf < w_idle (the idle
 * governor) */
struct engine {
	int below_idle;
};

static struct engine *priv(struct cvt_model *m, const struct cvt_slots *s)
{
	return cvt_private(m, s);
}

static int below_idle(const struct cvt_model *m, const struct cvt_slots *s)
{
	return ((const struct engine *)cvt_private_c(m, s))->below_idle;
}

static double idle(const struct cvt_model *m, const struct cvt_slots *s, struct cvt_event_at *at)
{
	double t = at->t;
	const double *y = at->y;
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
	(void)t;
	if (m->p.engine == CVT_ENGINE_POWER && y[CVT_Z_WF] != m->p.w_idle)
		priv(m, s)->below_idle = y[CVT_Z_WF] < m->p.w_idle;
}

static void begin_segment(struct cvt_model *m, const struct cvt_slots *s, double t, const double *y,
			  int *dir)
{
	(void)t;
	(void)y;
	if (m->p.engine == CVT_ENGINE_POWER)
		dir[IDLE] = below_idle(m, s) ? 1 : -1;
}

static void act(struct cvt_model *m, const struct cvt_slots *s, int k, int found, double t, double *y)
{
	(void)k;
	(void)t;
	(void)y;
	priv(m, s)->below_idle = found < 0;
}

/* T_e is a function of wf (and the speed governor's plate, a published
 * state) alone: known before the dynamics (the locked clutch's torque
 * needs it) */
static void kinematics(const struct cvt_model *m, const struct cvt_slots *s, double t,
		       const double *y, struct cvt_quantities *q)
{
	(void)t;
	(void)y;
	q->T_e = cvt_engine_torque(&m->p, q->wf, below_idle(m, s),
				   cvt_speed_governed(&m->p) ? q->gov_plate : 1);
}

static void derivs(const struct cvt_model *m, const struct cvt_slots *s,
		   const struct cvt_quantities *q, double *dy, double *dl)
{
	(void)m;
	(void)dy;
	dl[s->ledger + WORK] = q->T_e * q->wf;
}

/*
 * engine = curve: the step that resolves the engine's own torque slope
 * where the engine sits on an equilibrium of its own (doc/MODEL.md "Steps
 * at a governed idle"): the idle governor holding the plate, or the rev
 * limiter's band with nothing taking torque from the flywheel. There the
 * primary's local rate |dT_e/dwf| / Jf (~35-150 1/s at the presets' idles,
 * ~200 1/s on the scooter's limiter) is far above what the states' error
 * test sees near the equilibrium: its steps grew to ~0.35 s, the stages
 * inside them were off the solution, and the energy ledger's quadratures
 * of those stages (kept out of the error test) no longer matched the
 * stored energy. A step of ENGINE_STEP_RATE / rate (about DOP853's
 * stability interval on the negative real axis) keeps the stages on it:
 * rtol is the accuracy knob again.
 */
#define ENGINE_STEP_RATE 6.0

/* In the limiter's band with the flywheel driving nothing (open shoes, an
 * unclamped belt): the engine's equation is then its own, at an
 * equilibrium. Where the drive line takes its torque the limiter's speed
 * moves with it and the states' error test limits the step: counting the
 * slope there too made the moped's 471 steps 868 and the scooter's at
 * final_drive x1.5 657 steps 1883, with their ledgers at 1e-13 either way;
 * free, the scooter's ledger was 2.5e-7 at rtol 1e-8 with 530 steps, and
 * 2.9e-12 with 1032. */
static int free_on_limiter(const struct cvt_model *m, double t, const double *y)
{
	const struct cvt_engine_curve *c = &m->p.curve;
	double w = y[CVT_Z_WF];
	if (!(w > c->w[c->n - 1] && w < c->w[c->n - 1] + c->w_band))
		return 0;
	struct cvt_quantities q;
	cvt_model_quantities(m, t, y, &q);
	return q.T_p == 0;
}

static double max_step(const struct cvt_model *m, const struct cvt_slots *s, double t, const double *y)
{
	(void)s;
	const struct cvt_params *p = &m->p;
	if (p->engine != CVT_ENGINE_CURVE)
		return INFINITY;
	double w = y[CVT_Z_WF], d = 1e-6 * (fabs(w) + 1);
	struct cvt_throttle_spec th;
	cvt_params_throttle_spec(p, &th);
	if (!(th.k_gov > 0 && cvt_governor_throttle(&th, w) > th.throttle) && !free_on_limiter(m, t, y))
		return INFINITY;
	/* with the speed governor's plate at 1: its own loop is its stiffness */
	double slope = (cvt_engine_torque(p, w + d, 0, 1) - cvt_engine_torque(p, w - d, 0, 1)) / (2 * d);
	double rate = fabs(slope) / p->Jf;
	return rate > 0 ? ENGINE_STEP_RATE / rate : INFINITY;
}

const struct cvt_component cvt_comp_engine = {
	.name = "engine",
	.max_step = max_step,
	.private_size = sizeof(struct engine),
	.ledger = ledger,
	.nledger = NLEDGER,
	.events = events,
	.nevents = NEVENTS,
	.lock = lock,
	.begin_segment = begin_segment,
	.act = act,
	.kinematics = kinematics,
	.derivs = derivs,
};

/* ---- engine = curve: the corners of T_e(wf) (engine_curve.h), restart
 * only: the formulas are continuous, their slopes are not ---- */

static int curve_present(const struct cvt_params *p)
{
	return p->engine == CVT_ENGINE_CURVE;
}

/* its rows of the parameter and channel tables */

#define RPM (2 * 3.14159265358979323846 / 60.0)

static const struct cvt_param_info curve_params[] = {
	CVT_PARAM_REAL_ROW("throttle", throttle, "-", 1, 1, 0, 1, CVT_PARAM_SATURATES, "throttle (engine=curve): plate = min(max(throttle, idle governor), speed governor); torque = plate * curve - (1 - plate) * engine_drag"),
	CVT_PARAM_REAL_ROW("n_cut_band", w_cut_band, "rpm", RPM, 200, 0, 5000, CVT_PARAM_OPEN_MIN, "rev limiter: torque falls to 0 over this band above the curve's last point"),
	CVT_PARAM_REAL_ROW("k_gov", k_gov, "-", 1, 5, 0, 100, 0, "idle governor gain: governor throttle k_gov (n_idle - n)/n_idle in [0, 1] (0: none)"),
	/* the speed governor (doc/MODEL.md "Speed governor"; its state is comp_governor.c's) */
	CVT_PARAM_REAL_PARTS_ROW("gov_rpm", w_gov, "rpm", RPM, 0, 0, 20000, 0, "speed governor's set speed: plate closed at gov_rpm, open at gov_rpm (1 - gov_droop) (0: none)"),
	CVT_PARAM_REAL_ROW("gov_droop", gov_droop, "-", 1, 0.05, 0, 0.5, CVT_PARAM_OPEN_MIN, "speed governor's droop: its plate g* = (gov_rpm - n)/(gov_droop gov_rpm) in [0, 1]"),
	CVT_PARAM_REAL_ROW("gov_tau", gov_tau, "s", 1, 0.1, 0, 10, CVT_PARAM_OPEN_MIN, "speed governor's lag: dg/dt = (g* - g)/gov_tau"),
};

static int with_curve(const struct cvt_params *p) { return curve_present(p); }

static const struct cvt_channel_info curve_channels[] = {
	{ "throttle", "-", "-", 1, 0, "throttle command (engine = curve)", NULL, with_curve, 0 },
};

/* its output: the throttle command, in every point (motion points too) */
static void curve_point(const struct cvt_model *m, const struct cvt_slots *s,
			const struct cvt_quantities *q, int with_dynamics, struct cvt_point *pt)
{
	(void)q;
	(void)with_dynamics;
	pt->out[s->out] = m->p.throttle;
}

static double corner(const struct cvt_model *m, const double *y, int k)
{
	const struct cvt_params *p = &m->p;
	struct cvt_throttle_spec th;
	cvt_params_throttle_spec(p, &th);
	return cvt_engine_event(&p->curve, &th, y[CVT_Z_WF], (enum cvt_engine_event)k);
}

#define CORNER(name, k) \
	static double name(const struct cvt_model *m, const struct cvt_slots *s, struct cvt_event_at *at) \
	{ \
		(void)s; \
		return corner(m, at->y, k); \
	}
CORNER(corner_idle, CVT_ENGINE_EV_IDLE)
CORNER(corner_gov_full, CVT_ENGINE_EV_GOV_FULL)
CORNER(corner_gov_cross, CVT_ENGINE_EV_GOV_CROSS)
CORNER(corner_curve_low, CVT_ENGINE_EV_CURVE_LOW)
CORNER(corner_limit_on, CVT_ENGINE_EV_LIMIT_ON)
CORNER(corner_limit_off, CVT_ENGINE_EV_LIMIT_OFF)
CORNER(corner_drag_low, CVT_ENGINE_EV_DRAG_LOW)
CORNER(corner_drag_high, CVT_ENGINE_EV_DRAG_HIGH)
CORNER(corner_curve_knots, CVT_ENGINE_EV_CURVE_KNOTS)
CORNER(corner_drag_knots, CVT_ENGINE_EV_DRAG_KNOTS)

static const struct cvt_event_decl corners[] = {
	[CVT_ENGINE_EV_IDLE] = { "governor: idle", corner_idle },
	[CVT_ENGINE_EV_GOV_FULL] = { "governor: full", corner_gov_full },
	[CVT_ENGINE_EV_GOV_CROSS] = { "governor: throttle", corner_gov_cross },
	[CVT_ENGINE_EV_CURVE_LOW] = { "curve: first point", corner_curve_low },
	[CVT_ENGINE_EV_LIMIT_ON] = { "limiter: on", corner_limit_on },
	[CVT_ENGINE_EV_LIMIT_OFF] = { "limiter: cut", corner_limit_off },
	[CVT_ENGINE_EV_DRAG_LOW] = { "drag: first point", corner_drag_low },
	[CVT_ENGINE_EV_DRAG_HIGH] = { "drag: last point", corner_drag_high },
	[CVT_ENGINE_EV_CURVE_KNOTS] = { "curve: a point", corner_curve_knots, .smooth = 1 },
	[CVT_ENGINE_EV_DRAG_KNOTS] = { "drag: a point", corner_drag_knots, .smooth = 1 },
};
_Static_assert(CVT_COUNT(corners) == CVT_ENGINE_EV_N, "one declaration per corner");

/* its private block: the corners' sides (bit k: corner k's value > 0) */
struct corners {
	int sides;
};

static struct corners *corners_priv(struct cvt_model *m, const struct cvt_slots *s)
{
	return cvt_private(m, s);
}

static void curve_lock(struct cvt_model *m, const struct cvt_slots *s, double t, const double *y)
{
	corners_priv(m, s)->sides = cvt_event_sides(m, s, corners, CVT_ENGINE_EV_N, t, y);
}

static void curve_begin(struct cvt_model *m, const struct cvt_slots *s, double t, const double *y,
			int *dir)
{
	(void)t;
	(void)y;
	cvt_event_sides_dirs(corners_priv(m, s)->sides, CVT_ENGINE_EV_N, dir);
	/* without a drag curve its corners are not there: the run's events as
	 * before motoring */
	if (m->p.drag.n < 2)
		dir[CVT_ENGINE_EV_DRAG_LOW] = dir[CVT_ENGINE_EV_DRAG_HIGH] = dir[CVT_ENGINE_EV_DRAG_KNOTS] =
			CVT_EVENT_OFF;
	/* the drag curve's points matter where the plate can close: a
	 * throttle below 1 or a speed governor (the idle governor only opens
	 * it); at full throttle they would only restart the run */
	if (m->p.throttle >= 1 && !(m->p.w_gov > 0))
		dir[CVT_ENGINE_EV_DRAG_KNOTS] = CVT_EVENT_OFF;
}

static void curve_act(struct cvt_model *m, const struct cvt_slots *s, int k, int found, double t,
		      double *y)
{
	(void)t;
	(void)y;
	struct corners *c = corners_priv(m, s);
	c->sides = cvt_event_sides_cross(c->sides, k, found);
}

/* the limiter in words, from its corners' sides (the event log shows it
 * cutting in and out at the located crossings): on its band, the torque
 * falls; past it, the curve gives none */
static const char *curve_mode_text(const struct cvt_model *m, const struct cvt_slots *s)
{
	int sides = ((const struct corners *)cvt_private_c(m, s))->sides;
	if (sides & 1 << CVT_ENGINE_EV_LIMIT_OFF)
		return "engine cut off by the rev limiter";
	return sides & 1 << CVT_ENGINE_EV_LIMIT_ON ? "engine on the rev limiter" : NULL;
}

const struct cvt_component cvt_comp_engine_corners = {
	.name = "engine corners",
	.params = curve_params,
	.nparams = CVT_COUNT(curve_params),
	.channels = curve_channels,
	.nchannels = CVT_COUNT(curve_channels),
	.nout = 1,
	.private_size = sizeof(struct corners),
	.events = corners,
	.nevents = CVT_ENGINE_EV_N,
	.present = curve_present,
	.lock = curve_lock,
	.begin_segment = curve_begin,
	.act = curve_act,
	.point = curve_point,
	.mode_text = curve_mode_text,
};
