/*
 * The model as a list of components: layout, the three passes of the
 * right-hand side, events, stops, the ledger. Knows the study's components
 * only to list them first (their slots are model.h's constants).
 */
#include "cvtbench/core/model.h"
#include "cvtbench/core/components.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

/* ---- one formula per quantity ---- */

double cvt_road_load(const struct cvt_model *m, double m_road, double wv)
{
	return m->T_roll * m_road * tanh(m->road_gain * wv) + m->T_grade;
}

double cvt_drag_torque(const struct cvt_model *m, double wv)
{
	return m->b_v * wv * fabs(wv);
}

/* ---- building ---- */

void cvt_model_refresh(struct cvt_model *m)
{
	const struct cvt_params *p = &m->p;
	m->b_v = 0.5 * p->rho * p->cd * p->area * p->rw * p->rw * p->rw;
	m->T_roll = p->crr * p->mass * CVT_GRAVITY * p->rw;
	m->T_grade = p->mass * CVT_GRAVITY * sin(atan(p->grade)) * p->rw;
	m->inv_final_drive = 1 / p->final_drive;
	m->inv_eta = 1 / p->eta;
	m->inv_Jf = 1 / p->Jf;
	m->inv_Jv = 1 / p->Jv;
	m->road_gain = p->rw / CVT_V_EPS;
	m->p.curve.w_band = p->w_cut_band;
	if (cvt_params_variator(p)) {
		struct cvt_variator_spec vs;
		cvt_params_variator_spec(p, &vs);
		/* validated parameters always give a variator */
		(void)cvt_variator_init(&m->var, &vs, NULL);
	}
}

/*
 * The component list: every shipped component, in model order after the
 * ratio law (which comes first whichever it is: the others read i). The
 * study's first: the spring before the CVT (T_p needs T_s), the flywheel
 * after the CVT and the engine (its balance needs both); then the
 * mechanical CVT's, each present where a configuration uses it. The
 * parameter and channel tables list the components' rows in this order.
 */
static const struct cvt_component *const shipped[] = {
	&cvt_comp_schedule,
	&cvt_comp_spring, &cvt_comp_cvt, &cvt_comp_engine,
	&cvt_comp_flywheel, &cvt_comp_vehicle,
	&cvt_comp_engine_corners, &cvt_comp_governor, &cvt_comp_forces, &cvt_comp_clutch,
	&cvt_comp_belt_check, &cvt_comp_belt_slip,
};

const struct cvt_component *const *cvt_components_shipped(int *n)
{
	*n = CVT_COUNT(shipped);
	return shipped;
}

int cvt_component_own_params(const struct cvt_component *c)
{
	int n = 0;
	for (int k = 0; k < c->nparams; k++)
		n += (c->params[k].flags & CVT_PARAM_OWN) != 0;
	return n;
}

int cvt_component_out_base(const struct cvt_component *c)
{
	int out = 0;
	for (int k = 0; k < CVT_COUNT(shipped); k++) {
		if (shipped[k] == c)
			return out;
		out += shipped[k]->nout;
	}
	return -1;
}

int cvt_component_param_base(const struct cvt_component *c)
{
	int param = 0;
	for (int k = 0; k < CVT_COUNT(shipped); k++) {
		if (shipped[k] == c)
			return param;
		param += cvt_component_own_params(shipped[k]);
	}
	return -1;
}

/* The places of c's own parameters and outputs: fixed for a shipped
 * component (the list's order, as the tables have them), after every
 * shipped one's for the others (*extra_param, *extra_out: the next free). */
static void own_places(const struct cvt_component *c, struct cvt_slots *s, int *extra_param, int *extra_out)
{
	int param = 0, out = 0;
	for (int k = 0; k < CVT_COUNT(shipped); k++) {
		if (shipped[k] == c) {
			s->param = param;
			s->out = out;
			return;
		}
		param += cvt_component_own_params(shipped[k]);
		out += shipped[k]->nout;
	}
	s->param = *extra_param;
	s->out = *extra_out;
	*extra_param += cvt_component_own_params(c);
	*extra_out += c->nout;
}

static int is_law(const struct cvt_component *c)
{
	return c == cvt_ratio_schedule.component || c == cvt_ratio_forces.component;
}

static int add_component(struct cvt_model *m, const struct cvt_component *c, struct cvt_error *err)
{
	if (c->present && !c->present(&m->p))
		return 0;
	if (m->ncomp == CVT_MAX_COMPONENTS)
		return cvt_error_set(err, "model: more than %d components", CVT_MAX_COMPONENTS);
	if (m->nmotion + c->nstates > CVT_MAX_MOTION)
		return cvt_error_set(err, "model: component %s needs more than %d states in all", c->name,
				     CVT_MAX_MOTION);
	if (m->nledger + c->nledger > CVT_MAX_LEDGER)
		return cvt_error_set(err, "model: component %s needs more than %d ledger terms in all",
				     c->name, CVT_MAX_LEDGER);
	if (m->nevents_declared + c->nevents > CVT_MAX_EVENTS)
		return cvt_error_set(err, "model: component %s needs more than %d events in all", c->name,
				     CVT_MAX_EVENTS);
	/* blocks start on 16 bytes, as the model's storage does */
	size_t priv = ((size_t)m->npriv + 15) & ~(size_t)15;
	if (c->private_size > CVT_MAX_PRIVATE || priv + c->private_size > CVT_MAX_PRIVATE)
		return cvt_error_set(err, "model: component %s needs more than %d bytes of private "
				     "blocks in all", c->name, CVT_MAX_PRIVATE);
	int own = 0;
	for (int k = 0; k < m->ncomp; k++)
		own += m->comp[k]->nown;
	if (own + c->nown > CVT_MAX_OWN)
		return cvt_error_set(err, "model: component %s needs more than %d own quantities in all",
				     c->name, CVT_MAX_OWN);
	if (c->coupling) {
		/* the chain in stage order (model.h struct cvt_coupling) */
		int at = m->ncouplings;
		if (at == CVT_MAX_COUPLINGS)
			return cvt_error_set(err, "model: component %s is a coupling past the %d the chain "
					     "before the final drive holds", c->name, CVT_MAX_COUPLINGS);
		for (int k = 0; k < m->ncouplings; k++) {
			const struct cvt_coupling *o = m->comp[m->chain[k]]->coupling;
			if (o->stage == c->coupling->stage)
				return cvt_error_set(err, "model: components %s and %s are couplings at the "
						     "same place before the final drive", m->comp[m->chain[k]]->name,
						     c->name);
			if (o->stage > c->coupling->stage && at == m->ncouplings)
				at = k;
		}
		memmove(m->chain + at + 1, m->chain + at, (size_t)(m->ncouplings - at));
		m->chain[at] = (unsigned char)m->ncomp;
		m->ncouplings++;
	}
	m->slots[m->ncomp].priv = (int)priv; /* the law's, first, at 0 (cvt_law_private) */
	m->slots[m->ncomp].own = own;
	m->npriv = (int)(priv + c->private_size);
	m->comp[m->ncomp++] = c;
	if (c->coupling) {
		m->coupling_comp = m->chain[0];
		m->coupling = m->comp[m->chain[0]]->coupling;
	}
	m->nmotion += c->nstates;
	m->nledger += c->nledger;
	m->nevents_declared += c->nevents;
	return 0;
}

int cvt_model_init_with(struct cvt_model *m, const struct cvt_params *p,
			const struct cvt_component *const *extra, int nextra, struct cvt_error *err)
{
	memset(m, 0, sizeof *m);
	m->p = *p;
	cvt_model_refresh(m);
	m->law = p->ratio_law == CVT_LAW_FORCES ? &cvt_ratio_forces : &cvt_ratio_schedule;
	if (add_component(m, m->law->component, err))
		return -1;
	for (int k = 0; k < CVT_COUNT(shipped); k++)
		if (!is_law(shipped[k]) && add_component(m, shipped[k], err))
			return -1;
	for (int k = 0; k < nextra; k++)
		if (add_component(m, extra[k], err))
			return -1;
	/* a chain needs each next coupling's load and each one before's
	 * output speed (model.h struct cvt_coupling) */
	for (int k = 0; k < m->ncouplings; k++) {
		const struct cvt_component *c = m->comp[m->chain[k]];
		if ((k > 0 && !c->coupling->load) || (k + 1 < m->ncouplings && !c->coupling->output_speed))
			return cvt_error_set(err, "model: coupling %s cannot sit in a chain of %d: it lacks %s",
					     c->name, m->ncouplings, k > 0 && !c->coupling->load ? "load" : "output_speed");
	}
	/* own parameters and outputs: the shipped components' places first */
	int extra_param = 0, extra_out = 0;
	for (int k = 0; k < CVT_COUNT(shipped); k++) {
		extra_param += cvt_component_own_params(shipped[k]);
		extra_out += shipped[k]->nout;
	}
	for (int k = 0; k < m->ncomp; k++) {
		own_places(m->comp[k], &m->slots[k], &extra_param, &extra_out);
		if (extra_param > CVT_MAX_OWN_PARAMS || extra_out > CVT_MAX_OUT)
			return cvt_error_set(err, "model: component %s needs more than %d own parameters or "
					     "%d outputs in all", m->comp[k]->name, CVT_MAX_OWN_PARAMS, CVT_MAX_OUT);
	}
	m->nout = extra_out;
	/* Slots: the study's components first, so their entries are model.h's
	 * constants whatever else the run has; the ratio law (first in the
	 * passes: the others read i) lays out its entries after them. */
	int ny = 0, nl = 0, ne = 0;
	for (int n = 1; n <= m->ncomp; n++) {
		int k = n % m->ncomp;
		m->slots[k].y = ny;
		m->slots[k].ledger = nl;
		m->slots[k].event = ne;
		ny += m->comp[k]->nstates;
		nl += m->comp[k]->nledger;
		ne += m->comp[k]->nevents;
	}
	m->ny = m->nmotion + m->nledger;
	int chain_start = m->ncomp;
	for (int k = 0; k < m->ncouplings; k++)
		if (m->chain[k] < chain_start)
			chain_start = m->chain[k];
	for (int k = 0; k < m->ncomp; k++) {
		const struct cvt_component *c = m->comp[k];
		/* the couplings' passes in chain order, at the place of the
		 * earliest of them in model order: each reads its input from
		 * the one before (model.h struct cvt_coupling) */
		int from = k, to = k + 1;
		if (c->coupling) {
			from = 0;
			to = k == chain_start ? m->ncouplings : 0;
		}
		for (int j = from; j < to; j++) {
			int n = c->coupling ? m->chain[j] : j;
			const struct cvt_component *d = m->comp[n];
			if (d->kinematics) {
				m->kin_fn[m->nkin] = d->kinematics;
				m->kin[m->nkin++] = (unsigned char)n;
			}
			if (d->dynamics) {
				m->dyn_fn[m->ndyn] = d->dynamics;
				m->dyn[m->ndyn++] = (unsigned char)n;
			}
		}
		if (c->derivs) {
			m->der_fn[m->nder] = c->derivs;
			m->der[m->nder++] = (unsigned char)k;
		}
		if (c->point)
			m->point[m->npoint++] = (unsigned char)k;
		for (int j = 0; j < c->nstates; j++) {
			m->abs_floor[m->slots[k].y + j] = c->states[j].abs_floor;
			if (c->states[j].quantity) {
				m->pub_y[m->npub] = (unsigned char)(m->slots[k].y + j);
				m->pub_q[m->npub++] = (unsigned short)(c->states[j].quantity - 1);
			}
		}
		for (int j = 0; j < c->nledger; j++) {
			/* 1 J; a tally stays out of the error norm (integrator.c) */
			m->abs_floor[m->nmotion + m->slots[k].ledger + j] =
				c->ledger[j].kind == CVT_LEDGER_TALLY ? INFINITY : 1;
			m->ledger_term[m->slots[k].ledger + j] = &c->ledger[j];
		}
	}
	for (int k = 0; k < m->ncomp; k++)
		if (m->comp[k]->setup)
			m->comp[k]->setup(m, &m->slots[k]);
	return 0;
}

void cvt_model_init(struct cvt_model *m, const struct cvt_params *p)
{
	/* the study's components always fit the limits */
	(void)cvt_model_init_with(m, p, NULL, 0, NULL);
}

void cvt_model_lock_modes(struct cvt_model *m, double t, const double *y)
{
	for (int k = 0; k < m->ncomp; k++)
		if (m->comp[k]->lock)
			m->comp[k]->lock(m, &m->slots[k], t, y);
}

void cvt_model_initial_state(struct cvt_model *m, double *y)
{
	memset(y, 0, (size_t)m->ny * sizeof y[0]);
	for (int k = 0; k < m->ncomp; k++)
		if (m->comp[k]->init)
			m->comp[k]->init(m, &m->slots[k], y);
	cvt_model_lock_modes(m, 0, y);
	struct cvt_quantities q;
	cvt_model_quantities(m, 0, y, &q);
	for (int k = 0; k < m->ncomp; k++)
		if (m->comp[k]->preload)
			m->comp[k]->preload(m, &m->slots[k], &q, y);
	cvt_model_lock_modes(m, 0, y);
}

/* ---- the right-hand side ---- */

/* The states the components publish as quantities (q->eps, q->wf, ...). */
static void publish(const struct cvt_model *m, double t, const double *y, struct cvt_quantities *q)
{
	q->t = t;
	for (int k = 0; k < m->npub; k++)
		memcpy((char *)q + m->pub_q[k], &y[m->pub_y[k]], sizeof(double));
}

void cvt_model_quantities(const struct cvt_model *m, double t, const double *y,
			  struct cvt_quantities *q)
{
	cvt_model_quantities_warm(m, t, y, q, NULL);
}

void cvt_model_quantities_warm(const struct cvt_model *m, double t, const double *y,
			       struct cvt_quantities *q, struct cvt_clutch_warm *warm)
{
	publish(m, t, y, q);
	q->warm = warm;
	q->shift_falls = 0;
	for (int k = 0; k < m->nkin; k++)
		m->kin_fn[k](m, &m->slots[m->kin[k]], t, y, q);
	for (int k = 0; k < m->ndyn; k++)
		m->dyn_fn[k](m, &m->slots[m->dyn[k]], q);
}

/* The derivatives from the quantities (inlined in both callers: the
 * study's right-hand side is ~170 instructions, a call is a share of it). */
static inline int rhs_of(const struct cvt_model *m, const struct cvt_quantities *q, double *dy)
{
	double *dl = dy + m->nmotion;
	for (int k = 0; k < m->nder; k++)
		m->der_fn[k](m, &m->slots[m->der[k]], q, dy, dl);
	/* one scalar test a value: a packed probe would read the derivatives
	 * just stored one at a time in pairs, and wait on each pair's stores */
	for (int k = 0; k < m->ny; k++)
		if (!isfinite(dy[k]))
			return 1;
	return 0;
}

int cvt_model_rhs(const struct cvt_model *m, double t, const double *y, double *dy)
{
	struct cvt_quantities q;
	cvt_model_quantities(m, t, y, &q);
	return rhs_of(m, &q, dy);
}

int cvt_model_rhs_from(const struct cvt_model *m, const struct cvt_quantities *q, double *dy)
{
	return rhs_of(m, q, dy);
}

/* ---- events and stops ---- */

void cvt_model_save_modes(const struct cvt_model *m, struct cvt_model_mode_state *to)
{
	to->modes = m->modes;
	memcpy(to->priv, m->priv, sizeof to->priv);
}

void cvt_model_restore_modes(struct cvt_model *m, const struct cvt_model_mode_state *from)
{
	m->modes = from->modes;
	memcpy(m->priv, from->priv, sizeof m->priv);
}

void cvt_model_segment_modes(struct cvt_model *m, const struct cvt_slots *self, double t, const double *y)
{
	if (m->in_trial)
		return;
	m->in_trial = 1;
	for (int k = 0; k < m->ncomp; k++) {
		int dir[CVT_MAX_EVENTS];
		if (m->comp[k]->begin_segment && &m->slots[k] != self)
			m->comp[k]->begin_segment(m, &m->slots[k], t, y, dir);
	}
	m->in_trial = 0;
}

/* Whether part k's modes differ from those saved: its private block, and
 * struct cvt_modes, which the CVT, the flywheel and the first coupling
 * write. */
static int part_modes_differ(const struct cvt_model *m, int k, const struct cvt_modes *modes,
			     const unsigned char *block)
{
	return m->modes.power_back != modes->power_back || m->modes.stalled != modes->stalled ||
	       memcmp(m->priv + m->slots[k].priv, block, m->comp[k]->private_size) != 0;
}

/* One pass of every part's restart decisions in model order, planning their
 * events; *reaches_back: a part changed its modes after an earlier part
 * had decided in the old ones. */
static int begin_segment_pass(struct cvt_model *m, double t, const double *y, int *reaches_back)
{
	int n = 0, decided = 0;
	*reaches_back = 0;
	for (int k = 0; k < m->ncomp; k++) {
		const struct cvt_component *c = m->comp[k];
		int dir[CVT_MAX_EVENTS];
		for (int j = 0; j < c->nevents; j++)
			dir[j] = CVT_EVENT_OFF;
		if (c->begin_segment) {
			/* the part's own modes only: a pass reads each once */
			struct cvt_modes modes = m->modes;
			_Alignas(16) unsigned char block[CVT_MAX_PRIVATE];
			memcpy(block, m->priv + m->slots[k].priv, c->private_size);
			c->begin_segment(m, &m->slots[k], t, y, dir);
			if (decided && part_modes_differ(m, k, &modes, block))
				*reaches_back = 1;
			decided = 1;
		}
		/* n never exceeds nevents_declared <= CVT_MAX_EVENTS (add_component) */
		for (int j = 0; j < c->nevents; j++) {
			if (dir[j] == CVT_EVENT_OFF)
				continue;
			m->event_id[n] = m->slots[k].event + j;
			m->event_dir[n] = dir[j];
			m->event_comp[n] = (unsigned char)k;
			m->event_local[n] = (unsigned char)j;
			n++;
		}
	}
	return n;
}

/* Passes of the decisions a restart may make before they must agree. */
#define SEGMENT_PASSES 4

/*
 * A part deciding later in the order can change what an earlier one decided
 * on: the locked clutch turning its power's direction at the restart moves
 * the shift friction's imbalance, and a decision made before the turn ran
 * on in the wrong one (doc/MODEL.md "Initial state, events and restarts").
 * The decisions are made again, each in the others' latest, while a later
 * part's change reaches back; where that never ends (two parts each turning
 * the other's mode) the first pass stands, and the events that follow
 * settle them.
 */
int cvt_model_begin_segment(struct cvt_model *m, double t, const double *y)
{
	struct cvt_model_mode_state start;
	cvt_model_save_modes(m, &start);
	int reaches_back, n = begin_segment_pass(m, t, y, &reaches_back);
	for (int pass = 1; reaches_back; pass++) {
		if (pass == SEGMENT_PASSES) {
			cvt_model_restore_modes(m, &start);
			n = begin_segment_pass(m, t, y, &reaches_back);
			break;
		}
		m->segment_again = 1;
		n = begin_segment_pass(m, t, y, &reaches_back);
		m->segment_again = 0;
	}
	m->nevents = n;
	return n;
}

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

const struct cvt_quantities *cvt_event_quantities(const struct cvt_model *m, struct cvt_event_at *at)
{
	if (!at->have_q) {
		cvt_model_quantities(m, at->t, at->y, &at->q);
		at->have_q = 1;
	}
	return &at->q;
}

void cvt_model_event_values_at(const struct cvt_model *m, struct cvt_event_at *at, double *g)
{
	for (int k = 0; k < m->nevents; k++) {
		int c = m->event_comp[k];
		g[k] = m->comp[c]->events[m->event_local[k]].value(m, &m->slots[c], at);
	}
}

static int is_coupling(const struct cvt_model *m, int c)
{
	return m->comp[c]->coupling != NULL;
}

void cvt_model_apply_events(struct cvt_model *m, double t, double *y, const int *found)
{
	for (int k = 0; k < m->nevents; k++) {
		int c = m->event_comp[k];
		if (found[k] && m->comp[c]->act && !is_coupling(m, c))
			m->comp[c]->act(m, &m->slots[c], m->event_local[k], found[k], t, y);
	}
	for (int j = 0; j < m->ncouplings; j++)
		for (int k = 0; k < m->nevents; k++) {
			int c = m->event_comp[k];
			if (found[k] && c == m->chain[j] && m->comp[c]->act)
				m->comp[c]->act(m, &m->slots[c], m->event_local[k], found[k], t, y);
		}
}

int cvt_model_event_smooth(const struct cvt_model *m, int k)
{
	return m->comp[m->event_comp[k]]->events[m->event_local[k]].smooth;
}

int cvt_model_events_smooth(const struct cvt_model *m, const int *found)
{
	int any = 0;
	for (int k = 0; k < m->nevents; k++) {
		if (!found[k])
			continue;
		if (!cvt_model_event_smooth(m, k))
			return 0;
		any = 1;
	}
	return any;
}

double cvt_model_next_stop(const struct cvt_model *m, double t)
{
	double next = INFINITY;
	for (int k = 0; k < m->ncomp; k++) {
		if (!m->comp[k]->next_stop)
			continue;
		double s = m->comp[k]->next_stop(m, &m->slots[k], t);
		if (s > t && s < next)
			next = s;
	}
	return next;
}

int cvt_model_take_stops(struct cvt_model *m, double t, double tol, double *y)
{
	int taken = 0;
	for (int k = 0; k < m->ncomp; k++) {
		const struct cvt_component *c = m->comp[k];
		if (c->next_stop && c->at_stop && c->next_stop(m, &m->slots[k], t - tol) <= t + tol) {
			c->at_stop(m, &m->slots[k], t, y);
			taken++;
		}
	}
	return taken;
}

double cvt_model_max_step(const struct cvt_model *m, double t, const double *y)
{
	double h = INFINITY;
	for (int k = 0; k < m->ncomp; k++) {
		if (!m->comp[k]->max_step)
			continue;
		double hk = m->comp[k]->max_step(m, &m->slots[k], t, y);
		if (hk < h)
			h = hk;
	}
	return h;
}

double cvt_model_stiffness(const struct cvt_model *m, double t, const double *y)
{
	double rate = 0;
	for (int k = 0; k < m->ncomp; k++) {
		if (!m->comp[k]->stiffness)
			continue;
		double r = m->comp[k]->stiffness(m, &m->slots[k], t, y);
		if (r > rate)
			rate = r;
	}
	return rate;
}

/* ---- reading ---- */

/* every output NAN: a copy, not a loop (a point is made at every sample) */
#define NAN4 NAN, NAN, NAN, NAN
#define NAN16 NAN4, NAN4, NAN4, NAN4
static const double no_outputs[CVT_MAX_OUT] = { NAN16, NAN16, NAN16 };
_Static_assert(CVT_MAX_OUT == 48, "no_outputs lists every output");
static const double no_ledger[CVT_MAX_LEDGER] = { NAN4, NAN4, NAN4 };
_Static_assert(CVT_MAX_LEDGER == 12, "no_ledger lists every ledger term");

/* The fields of a point that need only the states and the speeds of q
 * (with_dynamics: and q's torques, for the components' outputs). */
static void point_motion(const struct cvt_model *m, double t, const double *y,
			 const struct cvt_quantities *q, int with_dynamics, struct cvt_point *pt)
{
	memset(pt->y, 0, sizeof pt->y);
	pt->t = t;
	pt->y[CVT_Y_TWIST] = q->eps;
	pt->y[CVT_Y_WF] = q->wf;
	pt->y[CVT_Y_WV] = q->wv;
	pt->y[CVT_Y_X] = q->x;
	/* extra components' states follow the study's unchanged */
	if (m->nmotion > CVT_NZ_STUDY)
		memcpy(pt->y + CVT_NZ_STUDY, y + CVT_NZ_STUDY, (size_t)(m->nmotion - CVT_NZ_STUDY) * sizeof *y);
	pt->ratio = q->i;
	pt->twist_rate = q->eps_dot;
	pt->v = q->v;
	pt->has_geometry = 0;
	pt->geom.delta = pt->geom.rp = pt->geom.rs = pt->rp_dot = pt->rs_dot = pt->vax_p = pt->vax_s = NAN;
	/* the places past nout belong to no component: no channel reads them */
	memcpy(pt->out, no_outputs, (size_t)m->nout * sizeof *pt->out);
	for (int k = 0; k < m->npoint; k++)
		m->comp[m->point[k]]->point(m, &m->slots[m->point[k]], q, with_dynamics, pt);
}

void cvt_model_point(const struct cvt_model *m, double t, const double *y, int with_ledger,
		     int with_geometry, struct cvt_point *pt)
{
	struct cvt_quantities q;
	cvt_model_quantities(m, t, y, &q);
	point_motion(m, t, y, &q, 1, pt);
	for (int k = 0; k < CVT_MAX_LEDGER; k++)
		pt->ledger[k] = !with_ledger ? NAN : k < m->nledger ? y[m->nmotion + k] : 0;
	pt->ratio_rate = q.di;
	pt->T_s = q.T_s;
	pt->T_p = q.T_p;
	pt->T_e = q.T_e;
	pt->T_bf = q.T_bf;
	pt->T_ex = q.T_ex;
	pt->T_drag = q.T_drag;
	pt->m_road = q.m_road;
	if (with_geometry && cvt_geometry_solve(m->p.a, m->p.L, q.i, &pt->geom, NULL) == 0) {
		pt->has_geometry = 1;
		cvt_geometry_rates(&pt->geom, pt->ratio_rate, &pt->rp_dot, &pt->rs_dot);
		double tan_alpha = tan(m->p.alpha);
		pt->vax_p = 2 * pt->rp_dot * tan_alpha;
		pt->vax_s = 2 * pt->rs_dot * tan_alpha;
	}
}

void cvt_model_motion_point(const struct cvt_model *m, double t, const double *y, struct cvt_point *pt)
{
	/* the speeds as the kinematics and the spring's and vehicle's dynamics
	 * make them, with the same formulas */
	struct cvt_quantities q;
	publish(m, t, y, &q);
	q.i = cvt_model_ratio(m, t, y);
	q.w_2 = q.w_out = cvt_secondary_speed(q.i, q.wf);
	for (int k = 0; k < m->ncouplings; k++) /* their kinematics, in chain order: w_out */
		m->comp[m->chain[k]]->kinematics(m, &m->slots[m->chain[k]], t, y, &q);
	q.wv = cvt_wheel_speed(m, &q);
	q.v = cvt_vehicle_speed(&m->p, q.wv);
	point_motion(m, t, y, &q, 0, pt);
	memcpy(pt->ledger, no_ledger, sizeof pt->ledger);
	/* the spring's torque is a formula of the state alone */
	pt->T_s = cvt_shaft_torque(&m->p, q.eps, q.eps_dot);
	pt->ratio_rate = pt->T_p = pt->T_e = pt->T_bf = pt->T_ex = pt->T_drag = NAN;
	pt->m_road = NAN;
}

int cvt_model_find_state(const struct cvt_model *m, const char *name)
{
	for (int k = 0; k < m->ncomp; k++)
		for (int j = 0; j < m->comp[k]->nstates; j++)
			if (!strcmp(m->comp[k]->states[j].name, name))
				return m->slots[k].y + j;
	return -1;
}

int cvt_model_find_ledger(const struct cvt_model *m, const char *name)
{
	for (int k = 0; k < m->nledger; k++)
		if (!strcmp(m->ledger_term[k]->name, name))
			return k;
	return -1;
}

double cvt_model_engage_speed(const struct cvt_model *m)
{
	/* the one at the final drive: with a shoe clutch behind the belt, the
	 * shoes' (the belt is clamped from the start) */
	if (!m->ncouplings)
		return NAN;
	int last = m->chain[m->ncouplings - 1];
	const struct cvt_coupling *c = m->comp[last]->coupling;
	return c->engage_speed ? c->engage_speed(m, &m->slots[last]) : NAN;
}

int cvt_coupling_place(const struct cvt_model *m, const struct cvt_slots *s)
{
	for (int k = 0; k < m->ncouplings; k++)
		if (&m->slots[m->chain[k]] == s)
			return k;
	return -1;
}

double cvt_coupling_input_speed(const struct cvt_model *m, int k, double t, const double *y)
{
	if (k <= 0)
		return cvt_secondary_speed(cvt_model_ratio(m, t, y), y[CVT_Z_WF]);
	int n = m->chain[k - 1];
	return m->comp[n]->coupling->output_speed(m, &m->slots[n], t, y);
}

double cvt_model_ratio(const struct cvt_model *m, double t, const double *y)
{
	return m->law->ratio(m, t, y);
}

double cvt_model_ratio_rate(const struct cvt_model *m, double t, const double *y)
{
	return m->law->rate(m, t, y);
}

double cvt_model_ratio_target(const struct cvt_model *m, double t)
{
	return m->law->target ? m->law->target(m, t) : NAN;
}

double cvt_model_stored_energy(const struct cvt_model *m, double t, const double *y)
{
	struct cvt_quantities q;
	cvt_model_quantities(m, t, y, &q);
	double e = 0;
	for (int k = 0; k < m->ncomp; k++)
		if (m->comp[k]->stored)
			e += m->comp[k]->stored(m, &m->slots[k], &q);
	return e;
}

double cvt_model_ledger_balance(const struct cvt_model *m, const double *y, double *sources)
{
	double balance = 0, in = 0;
	const double *ledger = y + m->nmotion;
	for (int j = 0; j < m->nledger; j++) {
		if (m->ledger_term[j]->kind == CVT_LEDGER_TALLY)
			continue;
		if (m->ledger_term[j]->kind == CVT_LEDGER_SOURCE) {
			balance += ledger[j];
			in += ledger[j];
		} else {
			balance -= ledger[j];
		}
	}
	if (sources)
		*sources = in;
	return balance;
}

const char *cvt_model_negative_loss(const struct cvt_model *m, const double *y, double *value)
{
	if (m->p.eta_mode != CVT_ETA_DISSIPATIVE)
		return NULL; /* paper: [8] makes the CVT create energy by design */
	double in;
	cvt_model_ledger_balance(m, y, &in);
	/* far beyond what the ledger's own error (rtol against 1 J + the
	 * work put in) can explain */
	double tol = 100 * m->p.rtol * (1 + fabs(in));
	const double *ledger = y + m->nmotion;
	for (int j = 0; j < m->nledger; j++) {
		if (m->ledger_term[j]->kind == CVT_LEDGER_LOSS && ledger[j] < -tol) {
			*value = ledger[j];
			return m->ledger_term[j]->name;
		}
	}
	return NULL;
}

void cvt_model_step_limit_text(const struct cvt_model *m, double t, const double *y, char *buf,
			       size_t size)
{
	double dy[CVT_MAX_STATES];
	const char *fast = "?", *fast_comp = "?", *stiff_comp = NULL;
	double fast_rate = 0, stiff_rate = 0;
	if (cvt_model_rhs(m, t, y, dy) == 0) {
		for (int k = 0; k < m->ncomp; k++) {
			const struct cvt_component *c = m->comp[k];
			for (int j = 0; j < c->nstates; j++) {
				int n = m->slots[k].y + j;
				double r = fabs(dy[n]) / (fabs(y[n]) + m->abs_floor[n]);
				if (n < m->nmotion && r > fast_rate) {
					fast_rate = r;
					fast = c->states[j].name;
					fast_comp = c->name;
				}
			}
			double st = c->stiffness ? c->stiffness(m, &m->slots[k], t, y) : 0;
			if (st > stiff_rate) {
				stiff_rate = st;
				stiff_comp = c->name;
			}
		}
	}
	size_t n = 0;
#define APPEND(...) (n += (size_t)snprintf(buf + (n < size ? n : size), n < size ? size - n : 0, __VA_ARGS__))
	APPEND("the fastest state is %s (%s, %.3g /s of its scale)", fast, fast_comp, fast_rate);
	if (stiff_comp)
		APPEND(", the stiffest part %s (%.3g /s)", stiff_comp, stiff_rate);
	APPEND("; modes: power %s", m->modes.power_back ? "back" : "forward");
	for (int k = 0; k < m->ncomp; k++) {
		const char *w = m->comp[k]->mode_text ? m->comp[k]->mode_text(m, &m->slots[k]) : NULL;
		if (w)
			APPEND(", %s", w);
	}
#undef APPEND
}

void cvt_model_rhs_explain(const struct cvt_model *m, double t, const double *y, char *buf,
			   size_t size)
{
	double dy[CVT_MAX_STATES];
	struct cvt_quantities q;
	cvt_model_quantities(m, t, y, &q);
	cvt_model_rhs(m, t, y, dy);
	const char *state = NULL, *comp = NULL;
	for (int k = 0; k < m->ncomp && !state; k++)
		for (int j = 0; j < m->comp[k]->nstates; j++) {
			int n = m->slots[k].y + j;
			if (!isfinite(y[n]) || !isfinite(dy[n])) {
				state = m->comp[k]->states[j].name;
				comp = m->comp[k]->name;
				break;
			}
		}
	size_t n = 0;
#define APPEND(...) (n += (size_t)snprintf(buf + (n < size ? n : size), n < size ? size - n : 0, __VA_ARGS__))
	if (state)
		APPEND("d%s/dt (%s) is not finite", state, comp);
	else
		APPEND("a ledger rate is not finite");
	/* the quantity behind it, in the order the passes compute them */
	if (m->p.ratio_law == CVT_LAW_FORCES && !q.has_var)
		APPEND(": the belt has no geometry at ratio i = %.6g (a = %g m, L = %g m; the variator "
		       "covers %g .. %g and a margin): the shift law drove the ratio past its stops",
		       q.i, m->p.a, m->p.L, m->p.ratio_min, m->p.ratio_max);
	else if (!isfinite(q.T_e))
		APPEND(": the engine torque T_e is %g at %.6g rpm", q.T_e, q.wf * 30 / 3.14159265358979);
	else if (!isfinite(q.T_s))
		APPEND(": the shaft torque T_s is not finite (the spring)");
	else if (!isfinite(q.T_2)) {
		/* the coupling whose equations made it, in the mode they were in */
		APPEND(": the secondary's torque T_2 is not finite (");
		for (int k = 0; k < m->ncouplings; k++) {
			const struct cvt_component *c = m->comp[m->chain[k]];
			const char *w = c->mode_text ? c->mode_text(m, &m->slots[m->chain[k]]) : NULL;
			APPEND("%sthe %s's equations%s%s", k ? ", " : "", c->name, w ? ", " : "", w ? w : "");
		}
		if (!m->ncouplings)
			APPEND("the CVT's dynamics, T_s = %g N*m", q.T_s);
		APPEND(")");
	}
	else if (!isfinite(q.T_p))
		APPEND(": the primary's torque T_p is not finite (the CVT's equations, T_2 = %g N*m)", q.T_2);
	else if (!isfinite(q.di))
		APPEND(": the ratio rate is not finite (the shift law, i = %.6g)", q.i);
	else
		APPEND(" (i = %.6g, wf = %.6g rad/s, T_2 = %.6g N*m)", q.i, q.wf, q.T_2);
#undef APPEND
}

void cvt_model_fault(struct cvt_model *m, const char *fmt, ...)
{
	if (m->fault[0])
		return;
	va_list ap;
	va_start(ap, fmt);
	vsnprintf(m->fault, sizeof m->fault, fmt, ap);
	va_end(ap);
}

/* ---- commands and parameters ---- */

int cvt_model_ratio_command(struct cvt_model *m, double t, const double *y,
			    enum cvt_ratio_command cmd, double value, struct cvt_error *err)
{
	return m->law->command(m, t, y, cmd, value, err);
}

int cvt_model_check_params(const struct cvt_model *m, const struct cvt_params *next, double t,
			   const double *y, int at_start, const char *what, struct cvt_error *err)
{
	return m->law->check ? m->law->check(m, next, t, y, at_start, what, err) : 0;
}

void cvt_model_set_params(struct cvt_model *m, const struct cvt_params *next, double t, double *y,
			  int at_start)
{
	struct cvt_params prev = m->p;
	/* a gear change: the inertias keep their speeds, the spring's massless
	 * input end takes the new w_out/N at once (doc/MODEL.md "Mid-run
	 * changes") */
	double wv_before = NAN;
	if (!at_start && next->final_drive != prev.final_drive) {
		struct cvt_quantities q;
		cvt_model_quantities(m, t, y, &q);
		wv_before = q.wv;
	}
	m->p = *next;
	cvt_model_refresh(m);
	for (int k = 0; k < m->ncomp; k++)
		if (m->comp[k]->params_changed)
			m->comp[k]->params_changed(m, &m->slots[k], &prev, t, at_start);
	if (!isnan(wv_before)) {
		/* wv = w_out/N - eps': eps' moves by what wv would have */
		struct cvt_quantities q;
		cvt_model_quantities(m, t, y, &q);
		y[CVT_Z_TWIST_RATE] += q.wv - wv_before;
	}
	if (at_start)
		cvt_model_initial_state(m, y);
	else
		cvt_model_lock_modes(m, t, y);
}
