/*
 * Vehicle and road (doc/MODEL.md "State and equations", "Engine, flywheel
 * and road"): wheel inertia, drag and
 * road load. Modes of the road: the bump under x (irregular road; its edges
 * are events) and the rough road's floor at zero (rough_clip; its edges are
 * events).
 */
#include "cvtbench/core/components.h"

#include <math.h>

#define PI 3.14159265358979323846

enum { X, NSTATES };
static const struct cvt_state_decl states[] = {
	[X] = { "x", "m", 1, CVT_Q(x) },
};
_Static_assert(CVT_COUNT(states) == NSTATES, "one declaration per state");

enum { DRAG, ROAD, NLEDGER };
static const struct cvt_ledger_decl ledger[] = {
	[DRAG] = { "drag loss", CVT_LEDGER_LOSS },
	[ROAD] = { "road work", CVT_LEDGER_WORK },
};
_Static_assert(CVT_COUNT(ledger) == NLEDGER, "one declaration per ledger term");

/* its private block: the road's modes */
struct road {
	int in_bump;      /* irregular road: x inside bump `bump.j` */
	int road_floor;   /* rough road, rough_clip on: 1 + A n(x) < 0, m_road = 0 */
	struct cvt_bump_cursor bump; /* the last bump starting at or before x */
	double edge_below, edge_above; /* bump edges around x this segment */
};

static struct road *priv(struct cvt_model *m, const struct cvt_slots *s)
{
	return cvt_private(m, s);
}

static const struct road *cpriv(const struct cvt_model *m, const struct cvt_slots *s)
{
	return cvt_private_c(m, s);
}

static void setup(struct cvt_model *m, const struct cvt_slots *s)
{
	cvt_bump_cursor_init(&priv(m, s)->bump, m->p.seed);
}

/* 1 + rough_amp n(x): the rough road's multiplier before its floor (a root). */
static double rough_multiplier(const struct cvt_model *m, double x)
{
	return 1 + m->p.rough_amp * cvt_road_rough_noise(x, m->p.seed);
}

static double road_multiplier(const struct cvt_model *m, const struct cvt_slots *s, double x)
{
	const struct road *r = cpriv(m, s);
	switch (m->p.load) {
	case CVT_LOAD_ROUGH:
		return r->road_floor ? 0 : rough_multiplier(m, x);
	case CVT_LOAD_IRREGULAR:
		if (!r->in_bump)
			return 1;
		/* the raised cosine continued past the bump's edges: smooth within
		 * the segment, the edge itself is an event the simulator stops at */
		return 1 + m->p.bump_height * 0.5 *
			(1 - cos(2 * PI * (x - r->bump.xj) / CVT_BUMP_LENGTH));
	default:
		return 1;
	}
}

static double road_floor(const struct cvt_model *m, const struct cvt_slots *s, struct cvt_event_at *at)
{
	double t = at->t;
	const double *y = at->y;
	(void)s;
	(void)t;
	return rough_multiplier(m, y[CVT_Z_X]);
}

static double bump_below(const struct cvt_model *m, const struct cvt_slots *s, struct cvt_event_at *at)
{
	double t = at->t;
	const double *y = at->y;
	(void)t;
	return y[CVT_Z_X] - cpriv(m, s)->edge_below;
}

static double bump_above(const struct cvt_model *m, const struct cvt_slots *s, struct cvt_event_at *at)
{
	double t = at->t;
	const double *y = at->y;
	(void)t;
	return y[CVT_Z_X] - cpriv(m, s)->edge_above;
}

enum { ROAD_FLOOR, BUMP_BELOW, BUMP_ABOVE, NEVENTS };
static const struct cvt_event_decl events[] = {
	[ROAD_FLOOR] = { "rough road floor", road_floor },
	[BUMP_BELOW] = { "bump edge behind", bump_below },
	[BUMP_ABOVE] = { "bump edge ahead", bump_above },
};
_Static_assert(CVT_COUNT(events) == NEVENTS, "one declaration per event");

static void lock(struct cvt_model *m, const struct cvt_slots *s, double t, const double *y)
{
	(void)t;
	struct road *md = priv(m, s);
	if (m->p.load == CVT_LOAD_ROUGH && m->p.rough_clip) {
		double mr = rough_multiplier(m, y[CVT_Z_X]);
		if (mr != 0)
			md->road_floor = mr < 0;
	} else {
		md->road_floor = 0;
	}
	if (m->p.load == CVT_LOAD_IRREGULAR) {
		double x = y[CVT_Z_X];
		if (md->bump.seed != m->p.seed)
			cvt_bump_cursor_init(&md->bump, m->p.seed);
		cvt_bump_cursor_seek(&md->bump, x);
		md->in_bump = md->bump.j > 0 && x - md->bump.xj < CVT_BUMP_LENGTH;
	} else {
		md->in_bump = 0;
	}
}

static void begin_segment(struct cvt_model *m, const struct cvt_slots *s, double t, const double *y,
			  int *dir)
{
	(void)t;
	(void)y;
	struct road *md = priv(m, s);
	if (m->p.load == CVT_LOAD_ROUGH && m->p.rough_clip)
		dir[ROAD_FLOOR] = md->road_floor ? 1 : -1;
	if (m->p.load == CVT_LOAD_IRREGULAR) {
		const struct cvt_bump_cursor *b = &md->bump;
		if (md->in_bump) {
			md->edge_below = b->xj;
			md->edge_above = b->xj + CVT_BUMP_LENGTH;
		} else {
			md->edge_below = b->j > 0 ? b->xj + CVT_BUMP_LENGTH : -INFINITY;
			md->edge_above = cvt_bump_next_start(b);
		}
		if (isfinite(md->edge_below))
			dir[BUMP_BELOW] = -1;
		dir[BUMP_ABOVE] = 1;
	}
}

static void act(struct cvt_model *m, const struct cvt_slots *s, int k, int found, double t, double *y)
{
	(void)t;
	(void)y;
	struct road *md = priv(m, s);
	switch (k) {
	case ROAD_FLOOR:
		md->road_floor = found < 0;
		break;
	case BUMP_ABOVE:
		if (md->in_bump) {
			md->in_bump = 0;
		} else {
			cvt_bump_cursor_forward(&md->bump);
			md->in_bump = 1;
		}
		break;
	case BUMP_BELOW:
		if (md->in_bump) {
			md->in_bump = 0;
			cvt_bump_cursor_back(&md->bump);
		} else {
			md->in_bump = 1;
		}
		break;
	}
}

/*
 * The integrator looks at events where steps end, and the right-hand side
 * (which extends each mode smoothly past the floor) does not care whether
 * 1 + A n(x) crosses zero: a step could carry x over a hump that rises
 * above zero and falls back, or a dip below it. With g, g' the multiplier
 * and its slope at x and c >= |g''| (cvt_road_rough_curvature_bound), g
 * cannot reach zero before x has moved
 *     s* = (sign(g) g' + sqrt(g'^2 + 2 c |g|)) / c,
 * the step's limit (a safe-side Newton step: it closes in on a real
 * crossing in a few steps). Within FLOOR_MISS of zero the limit stays at
 * the travel that could hide a hump that high.
 */
#define FLOOR_MISS 1e-8
#define FLOOR_SAFETY 0.9 /* the speed changes a little within a step */

static double max_step(const struct cvt_model *m, const struct cvt_slots *s, double t, const double *y)
{
	(void)s;
	if (m->p.load != CVT_LOAD_ROUGH || !m->p.rough_clip || m->p.rough_amp == 0)
		return INFINITY;
	struct cvt_quantities q;
	cvt_model_quantities(m, t, y, &q);
	double wv = q.wv;
	double v = fabs(m->p.rw * wv);
	if (!(v > 0))
		return INFINITY;
	double x = y[CVT_Z_X], A = m->p.rough_amp;
	double g = rough_multiplier(m, x);
	double slope = (wv >= 0 ? 1 : -1) * A * cvt_road_rough_noise_slope(x, m->p.seed);
	double c = A * cvt_road_rough_curvature_bound();
	double mag = fmax(fabs(g), FLOOR_MISS);
	double reach = ((g >= 0 ? slope : -slope) + sqrt(slope * slope + 2 * c * mag)) / c;
	return FLOOR_SAFETY * reach / v;
}

static void dynamics(const struct cvt_model *m, const struct cvt_slots *s, struct cvt_quantities *q)
{
	q->v = cvt_vehicle_speed(&m->p, q->wv);
	q->T_drag = cvt_drag_torque(m, q->wv);
	q->m_road = road_multiplier(m, s, q->x);
	q->T_ex = cvt_road_load(m, q->m_road, q->wv);
	q->dwv = (q->T_s - q->T_drag - q->T_ex) * m->inv_Jv;
}

static void derivs(const struct cvt_model *m, const struct cvt_slots *s,
		   const struct cvt_quantities *q, double *dy, double *dl)
{
	(void)m;
	dy[CVT_Z_X] = q->v;
	dl[s->ledger + DRAG] = q->T_drag * q->wv;
	dl[s->ledger + ROAD] = q->T_ex * q->wv;
}

static double stored(const struct cvt_model *m, const struct cvt_slots *s, const struct cvt_quantities *q)
{
	(void)s;
	return 0.5 * m->p.Jv * q->wv * q->wv;
}

const struct cvt_component cvt_comp_vehicle = {
	.name = "vehicle",
	.private_size = sizeof(struct road),
	.setup = setup,
	.states = states,
	.nstates = NSTATES,
	.ledger = ledger,
	.nledger = NLEDGER,
	.events = events,
	.nevents = NEVENTS,
	.lock = lock,
	.begin_segment = begin_segment,
	.act = act,
	.dynamics = dynamics,
	.derivs = derivs,
	.max_step = max_step,
	.stored = stored,
};
