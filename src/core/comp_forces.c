/*
 * Ratio law: the forces (VARIATOR.md section 3). The ratio is a state moved
 * by Ide's shift law from the rollers' thrust F_p and the thrust F_p* that
 * the contra spring and the torque cam ask (variator.h). Its modes: the
 * stop it sits on (reaching and leaving a stop are events; i is clamped
 * onto a stop it reached) and the side of the torque cam's corner
 * max(T_2, 0) (a restart-only event). There are no ratio targets: the
 * throttle drives the shift, so ratio commands and `rate` are refused.
 */
#include "cvtbench/core/components.h"

#include <math.h>

enum { RATIO, SHIFT_TIME, SHIFT_ANGLE, NSTATES };
/* Besides the ratio, the time spent off both stops and the flywheel's
 * angle over it (shift_rpm_mean = their ratio, summary.c): integrated with
 * the motion, they take every stop, event and restart exactly. Their
 * floors keep them out of the step-size control. */
static const struct cvt_state_decl states[] = {
	[RATIO] = { "ratio", "-", 1e-2, CVT_Q(i) },
	[SHIFT_TIME] = { "shift_time", "s", 1e6, 0 },
	[SHIFT_ANGLE] = { "shift_angle", "rad", 1e9, 0 },
};
_Static_assert(CVT_COUNT(states) == NSTATES, "one declaration per state");

static int present(const struct cvt_params *p)
{
	return p->ratio_law == CVT_LAW_FORCES;
}

static double ratio(const struct cvt_model *m, double t, const double *y)
{
	(void)t;
	return y[m->slots[0].y + RATIO];
}

static double rate(const struct cvt_model *m, double t, const double *y)
{
	struct cvt_quantities q;
	cvt_model_quantities(m, t, y, &q);
	return q.di;
}

static void shift(const struct cvt_model *m, struct cvt_quantities *q)
{
	if (!q->has_var) {
		q->di = NAN; /* no geometry at this ratio: the solver backs off */
		return;
	}
	cvt_variator_target(&m->var, &q->var, q->T_2);
	q->di = cvt_shift_rate(&m->var, (enum cvt_ratio_stop)m->modes.ratio_stop, q->wf, q->var.F_p,
			       q->var.F_p_target);
}

static void kinematics(const struct cvt_model *m, const struct cvt_slots *s, double t,
		       const double *y, struct cvt_quantities *q)
{
	(void)s;
	(void)t;
	(void)y;
	/* the torque terms follow once T_2 is known (shift) */
	q->has_var = cvt_variator_primary(&m->var, q->i, q->wf, &q->var, NULL) == 0;
	q->di = 0;
}

static void derivs(const struct cvt_model *m, const struct cvt_slots *s,
		   const struct cvt_quantities *q, double *dy, double *dl)
{
	(void)dl;
	dy[s->y + RATIO] = q->di;
	int shifting = m->modes.ratio_stop == CVT_STOP_NONE;
	dy[s->y + SHIFT_TIME] = shifting;
	dy[s->y + SHIFT_ANGLE] = shifting ? q->wf : 0;
}

/* The variator's event values at the event point under the current modes. */
static void values(const struct cvt_model *m, struct cvt_event_at *at, double g[CVT_VARIATOR_EV_N])
{
	const struct cvt_quantities *q = cvt_event_quantities(m, at);
	cvt_variator_events(&m->var, (enum cvt_ratio_stop)m->modes.ratio_stop, q->i, q->var.F_p,
			    q->var.F_p_target, q->T_2, g);
}

static double stop_min(const struct cvt_model *m, const struct cvt_slots *s, struct cvt_event_at *at)
{
	if (m->modes.ratio_stop == CVT_STOP_NONE) /* cheap: the distance to the stop */
		return at->y[s->y + RATIO] - m->p.ratio_min;
	double g[CVT_VARIATOR_EV_N];
	values(m, at, g);
	return g[CVT_VARIATOR_EV_STOP_MIN];
}

static double stop_max(const struct cvt_model *m, const struct cvt_slots *s, struct cvt_event_at *at)
{
	if (m->modes.ratio_stop == CVT_STOP_NONE)
		return m->p.ratio_max - at->y[s->y + RATIO];
	double g[CVT_VARIATOR_EV_N];
	values(m, at, g);
	return g[CVT_VARIATOR_EV_STOP_MAX];
}

static double cam(const struct cvt_model *m, const struct cvt_slots *s, struct cvt_event_at *at)
{
	(void)s;
	double g[CVT_VARIATOR_EV_N];
	values(m, at, g);
	return g[CVT_VARIATOR_EV_CAM];
}

/* The roller ramp's end, x_p = ramp_travel: its angle stops changing there,
 * a kink of the thrust (doc/MODEL.md "Stiff corners"). */
static double ramp_end(const struct cvt_model *m, const struct cvt_slots *s, struct cvt_event_at *at)
{
	(void)s;
	const struct cvt_quantities *q = cvt_event_quantities(m, at);
	return q->has_var ? q->var.x_p - m->var.s.ramp_travel : 1;
}

/* The ramp ends inside the travel (before the high stop) with a kink: a
 * short curved ramp. */
static int ramp_end_inside(const struct cvt_model *m)
{
	return m->var.k_ramp != 0 && m->var.s.ramp_travel < m->var.xp_max;
}

enum { STOP_MIN, STOP_MAX, CAM, RAMP_END, NEVENTS };
static const struct cvt_event_decl events[] = {
	[STOP_MIN] = { "ratio: low stop", stop_min },
	[STOP_MAX] = { "ratio: high stop", stop_max },
	[CAM] = { "torque cam: T_2 = 0", cam },
	[RAMP_END] = { "roller ramp: its end", ramp_end },
};
_Static_assert(CVT_COUNT(events) == NEVENTS, "one declaration per event");

static void init(struct cvt_model *m, const struct cvt_slots *s, double *y)
{
	y[s->y + RATIO] = m->p.start == CVT_START_STANDSTILL ? m->p.ratio_min : m->p.ratio0;
	y[s->y + SHIFT_TIME] = y[s->y + SHIFT_ANGLE] = 0;
}

/* Free imbalance (F_p - F_p*)/F_p* at (t, y), and T_2. */
static double imbalance(struct cvt_model *m, double t, const double *y, double *T_2)
{
	int stop = m->modes.ratio_stop;
	m->modes.ratio_stop = CVT_STOP_NONE;
	struct cvt_quantities q;
	cvt_model_quantities(m, t, y, &q);
	m->modes.ratio_stop = stop;
	*T_2 = q.T_2;
	return q.has_var ? (q.var.F_p - q.var.F_p_target) / fmax(q.var.F_p_target, 1) : 0;
}

/* The stop of a state from scratch (a start, a parameter change). */
static void lock(struct cvt_model *m, const struct cvt_slots *s, double t, const double *y)
{
	double T_2, d = imbalance(m, t, y, &T_2), i = y[s->y + RATIO];
	m->modes.ratio_stop = i <= m->p.ratio_min && d <= 0 ? CVT_STOP_MIN :
			      i >= m->p.ratio_max && d >= 0 ? CVT_STOP_MAX : CVT_STOP_NONE;
	m->modes.cam_side = T_2 > 0;
}

/* Within this of zero the imbalance at a restart counts as the event's own
 * root (it decided the mode); beyond it, a jump elsewhere (the clutch
 * locking moves F_p*) lets the ratio off its stop. */
#define STOP_MARGIN 1e-9

/* The cam's corner matters only where T_2 can change sign: without a clutch
 * or with it locked (slipping, T_2 has the slip's sign). */
static int cam_watched(const struct cvt_model *m)
{
	return m->p.kappa > 0 && (!m->p.clutch || m->modes.clutch_mode == CVT_CLUTCH_LOCKED);
}

static void begin_segment(struct cvt_model *m, const struct cvt_slots *s, double t, const double *y,
			  int *dir)
{
	double T_2, d = imbalance(m, t, y, &T_2);
	if ((m->modes.ratio_stop == CVT_STOP_MIN && d > STOP_MARGIN) ||
	    (m->modes.ratio_stop == CVT_STOP_MAX && d < -STOP_MARGIN))
		m->modes.ratio_stop = CVT_STOP_NONE;
	(void)s;
	switch (m->modes.ratio_stop) {
	case CVT_STOP_MIN:
		dir[STOP_MIN] = 1;
		break;
	case CVT_STOP_MAX:
		dir[STOP_MAX] = 1;
		break;
	default:
		dir[STOP_MIN] = -1;
		dir[STOP_MAX] = -1;
		break;
	}
	if (cam_watched(m))
		dir[CAM] = m->modes.cam_side ? -1 : 1;
	/* a restart at the kink: no step straddles it (BDF's error control
	 * creeps across a kink of a stiff ramp; the presets' ramps end at or
	 * beyond the high stop, where it is never watched) */
	if (m->modes.ratio_stop == CVT_STOP_NONE && ramp_end_inside(m))
		dir[RAMP_END] = 0;
}

static void act(struct cvt_model *m, const struct cvt_slots *s, int k, int found, double t, double *y)
{
	(void)t;
	(void)found;
	if (k == CAM) {
		m->modes.cam_side = found > 0;
		return;
	}
	if (k == RAMP_END)
		return; /* a restart only */
	if (m->modes.ratio_stop != CVT_STOP_NONE) { /* the imbalance lets it go */
		m->modes.ratio_stop = CVT_STOP_NONE;
		return;
	}
	/* a stop reached: the ratio sits exactly on it */
	m->modes.ratio_stop = k == STOP_MIN ? CVT_STOP_MIN : CVT_STOP_MAX;
	y[s->y + RATIO] = k == STOP_MIN ? m->p.ratio_min : m->p.ratio_max;
}

/* Ide's law relaxes with the rate k_shift |wf| S, S = -d[(F_p - F_p*)/F_p*]/di
 * about 1 (doc/VARIATOR-calibration.md): twice that is a safe bound. The
 * ramp's curvature adds d ln(cot phi)/dx dx_p/di <= k_ramp / (sin phi cos
 * phi) 2 tan(alpha) r_s,max: ~2 on the presets' ramps, ~1e7 on a ramp of
 * a nanometre, whose corner is then a stiff equilibrium that ERK8 could
 * only creep along (doc/MODEL.md "Stiff corners"). */
static double stiffness(const struct cvt_model *m, double t, const double *y)
{
	(void)t;
	const struct cvt_variator *v = &m->var;
	double phi_lo = fmin(v->s.phi_0, v->s.phi_1), phi_hi = fmax(v->s.phi_0, v->s.phi_1);
	/* sin phi cos phi = sin(2 phi)/2 is smallest at an end of [phi_lo, phi_hi] */
	double sc = 0.5 * fmin(sin(2 * phi_lo), sin(2 * phi_hi));
	double ramp = sc > 0 ? fabs(v->k_ramp) / sc * 2 * v->tan_alpha * v->rs_max : 0;
	return 2 * m->p.k_shift * fabs(y[CVT_Z_WF]) * (1 + ramp);
}

static int command(struct cvt_model *m, double t, const double *y, enum cvt_ratio_command cmd,
		   double value, struct cvt_error *err)
{
	(void)m;
	(void)t;
	(void)y;
	(void)value;
	static const char *const names[] = { [CVT_ACCELERATE] = "accelerate", [CVT_DECELERATE] = "decelerate",
					     [CVT_HOLD] = "hold", [CVT_RATIO] = "ratio" };
	return cvt_error_set(err, "'%s' does not apply with ratio_law = forces: the rollers, the contra "
			     "spring and the torque cam set the ratio (change the throttle instead)",
			     names[cmd]);
}

static int check(const struct cvt_model *m, const struct cvt_params *next, double t, const double *y,
		 int at_start, const char *what, struct cvt_error *err)
{
	(void)t;
	(void)y;
	(void)at_start;
	if (next->rate != m->p.rate)
		return cvt_error_set(err, "%s: rate does not apply with ratio_law = forces: the rollers, the "
				     "contra spring and the torque cam set the ratio (change the throttle instead)",
				     what);
	return 0;
}

const struct cvt_component cvt_comp_forces = {
	.name = "forces",
	.states = states,
	.nstates = NSTATES,
	.events = events,
	.nevents = NEVENTS,
	.present = present,
	.init = init,
	.lock = lock,
	.begin_segment = begin_segment,
	.act = act,
	.kinematics = kinematics,
	.derivs = derivs,
	.stiffness = stiffness,
};

const struct cvt_ratio_law cvt_ratio_forces = {
	.component = &cvt_comp_forces,
	.ratio = ratio,
	.rate = rate,
	.command = command,
	.check = check,
	.shift = shift,
};
