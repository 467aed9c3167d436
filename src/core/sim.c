/*
 * The simulator drives the integrator (integrator.h) over the model. One
 * segment runs between two restarts; inside a segment the right-hand side
 * is analytic (the model's locked modes). The simulator knows no component:
 * it asks the model for the state size, the tolerance floors, the events of
 * the segment with their directions, the next hard stop and the stiffness,
 * and tells it where an event or a stop was reached. Segments end at
 *   - stops: the model's next hard stop (a ratio kink) and, with
 *     stop_exactly, the advance target (a command's time) — reached by
 *     stepping past and restarting from a step ending exactly there (see
 *     cvt_sim_advance);
 *   - events located by the integrator (the model's components own them);
 *   - commands: any set/ratio at the current time.
 * Each event has a direction, so only the crossing that leaves the current
 * mode fires: an event sitting at the restart point cannot re-fire.
 *
 * Method: ERK8 (an explicit 8th-order pair). The drive line is not stiff
 * at the study's parameters (fastest mode ~ 22 rad/s, damping ratio
 * ~ 0.05). Where the model's stiffness rate (the shaft's damping rate
 * ct/J_eff) exceeds STIFF_RATE (a tiny flywheel or vehicle, a huge damper)
 * the segment runs with BDF and Newton iteration instead; the choice is
 * made at each restart.
 */
#include "sim_impl.h"
#include "cvtbench/core/channels.h"
#include "cvtbench/core/integrator.h"
#include "cvtbench/core/numfmt.h"

#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Steps allowed per call of cvt_sim_advance before it gives up: generous for
 * a day-long run, small enough that a runaway corner fails in seconds. */
#define STEP_BUDGET_BASE 200000L
#define STEP_BUDGET_PER_SECOND 50000.0
#define STIFF_RATE 2000.0  /* 1/s: above it, BDF (the default case: ~10) */

static int rhs_cb(double t, const double *y, double *dy, void *user)
{
	struct cvt_sim *sim = user;
	int bad;
	/* the solver's steps start the locked solve from its last root; the
	 * integrator's own evaluations, which depend on what is read (and so
	 * on a run's samplers), from the load, and leave the warm start be */
	struct cvt_clutch_warm *warm = cvt_integrator_own_eval(sim->it) ? NULL : sim->warm;
	if (sim->events_read_q) {
		/* the quantities made where the events will ask for them too:
		 * the solver evaluates the step's end before the events */
		sim->event_point.ok = 1;
		sim->event_point.t = t;
		memcpy(sim->event_point.y, y, (size_t)sim->model.nmotion * sizeof *y);
		cvt_model_quantities_warm(&sim->model, t, y, &sim->event_point.q, warm);
		sim->event_point.q.warm = NULL;
		bad = cvt_model_rhs_from(&sim->model, &sim->event_point.q, dy);
	} else {
		struct cvt_quantities q;
		cvt_model_quantities_warm(&sim->model, t, y, &q, warm);
		bad = cvt_model_rhs_from(&sim->model, &q, dy);
	}
	if (bad && !sim->bad_rhs) {
		/* kept for the message: which equation, and why (the solver only
		 * knows that the evaluation failed) */
		sim->bad_rhs = 1;
		sim->bad_t = t;
		memcpy(sim->bad_y, y, (size_t)sim->ny * sizeof *y);
	}
	return bad;
}

static int roots_cb(double t, const double *y, double *g, void *user)
{
	struct cvt_sim *sim = user;
	struct cvt_event_at at;
	cvt_event_at_init(&at, t, y);
	/* the quantities read the motion states only (the ledger's are the
	 * solver's quadratures, which its own vector does not carry) */
	if (sim->event_point.ok && sim->event_point.t == t &&
	    !memcmp(sim->event_point.y, y, (size_t)sim->model.nmotion * sizeof *y)) {
		at.q = sim->event_point.q;
		at.have_q = 1;
	}
	cvt_model_event_values_at(&sim->model, &at, g);
	/* events that read the quantities (the forces law's): worth keeping
	 * the right-hand side's (the study's read none: no copies there) */
	sim->events_read_q |= at.have_q;
	/* BDF steps on across the smooth points (its error test sees the jump
	 * of a second derivative in the solution's own differences; a restart
	 * there renews the whole history: doc/MODEL.md "Knots of a table") */
	if (sim->smooth_off)
		for (int k = 0; k < sim->nroots; k++)
			if (cvt_model_event_smooth(&sim->model, k))
				g[k] = 1;
	return 0;
}

/* The modes may change: the last right-hand side's quantities are no
 * longer the model's there. */
static void forget_event_point(struct cvt_sim *sim)
{
	sim->event_point.ok = 0;
	for (int k = 0; k < CVT_MAX_COUPLINGS; k++)
		sim->warm[k].ok = 0;
}

/* The integrator's message, starting with the words the front ends and
 * their tests know. */
static int solver_error(struct cvt_sim *sim, struct cvt_error *err)
{
	if (err && sim->bad_rhs && strstr(err->msg, "equations could not be evaluated")) {
		char why[CVT_ERROR_MAX / 2];
		cvt_model_rhs_explain(&sim->model, sim->bad_t, sim->bad_y, why, sizeof why);
		size_t n = strlen(err->msg);
		snprintf(err->msg + n, sizeof err->msg - n, ": at t = %.9g s %s", sim->bad_t, why);
	}
	if (err && strncmp(err->msg, "solver failed at t = ", 21))
		cvt_error_prefix(err, "solver failed at t = %.9g s", sim->tn);
	return -1;
}

/*
 * A segment this many steps long without an event: the run is crawling
 * (a stiff corner, a mode the step has to follow); the note names what
 * limits the step so the user can see which part it is (doc/MODEL.md
 * "Stiff corners").
 */
#define LONG_SEGMENT 10000L

static void long_segment_note(struct cvt_sim *sim, const double *y)
{
	char what[CVT_ERROR_MAX - 160];
	cvt_model_step_limit_text(&sim->model, sim->tn, y, what, sizeof what);
	snprintf(sim->note, sizeof sim->note,
		 "t = %.9g s: %ld steps since the last event or restart (t = %.9g s, mean step %.3g s): %s",
		 sim->tn, LONG_SEGMENT, sim->t_seg, (sim->tn - sim->t_seg) / LONG_SEGMENT, what);
	sim->note_ready = 1;
}

const char *cvt_sim_note(struct cvt_sim *sim)
{
	if (!sim->note_ready)
		return NULL;
	sim->note_ready = 0;
	return sim->note;
}

/* Starts a new segment at sim->t from sim->ycur. */
static int restart(struct cvt_sim *sim, struct cvt_error *err)
{
	struct cvt_model *m = &sim->model;
	forget_event_point(sim);
	if (m->fault[0])
		return cvt_error_set(err, "solver failed at t = %.9g s: %s", sim->t, m->fault);
	sim->nroots = cvt_model_begin_segment(m, sim->t, sim->ycur);
	enum cvt_method method = cvt_model_stiffness(m, sim->t, sim->ycur) > STIFF_RATE ?
				 CVT_METHOD_BDF : CVT_METHOD_ERK8;
	sim->smooth_off = method == CVT_METHOD_BDF;
	if (cvt_integrator_start(sim->it, method, sim->t, sim->ycur, m->p.rtol, m->abs_floor,
				 sim->nroots, roots_cb, m->event_dir, err))
		return solver_error(sim, err);
	sim->t_seg = sim->tn = sim->t;
	sim->restart_pending = 0;
	sim->segments++;
	sim->seg_steps = 0;
	sim->bad_rhs = 0;
	cvt_sim_gates_at_restart(sim);
	return 0;
}

/* The extras' rows with their places in this model (the model gives an
 * extra the same places whatever else it has, so a rebuild keeps them). */
static int extra_rows(struct cvt_sim *sim, struct cvt_error *err)
{
	const struct cvt_model *m = &sim->model;
	sim->nextra_params = sim->nextra_channels = 0;
	for (int k = 0; k < m->ncomp; k++) {
		const struct cvt_component *c = m->comp[k];
		int extra = 0;
		for (int j = 0; j < sim->nextra; j++)
			extra |= sim->extra[j] == c;
		if (!extra)
			continue;
		if (sim->nextra_params + (size_t)c->nparams > CVT_COUNT(sim->extra_params) ||
		    sim->nextra_channels + (size_t)c->nchannels > CVT_COUNT(sim->extra_channels))
			return cvt_error_set(err, "sim: component %s brings too many parameter or channel rows",
					     c->name);
		for (int j = 0; j < c->nparams; j++) {
			struct cvt_param_info *pi = &sim->extra_params[sim->nextra_params++];
			*pi = c->params[j];
			cvt_param_relocate(pi, m->slots[k].param);
		}
		for (int j = 0; j < c->nchannels; j++) {
			struct cvt_channel_info *ch = &sim->extra_channels[sim->nextra_channels++];
			*ch = c->channels[j];
			if (!ch->get)
				ch->out += m->slots[k].out;
		}
	}
	return 0;
}

const struct cvt_param_info *cvt_sim_extra_params(const struct cvt_sim *sim, size_t *n)
{
	*n = sim->nextra_params;
	return sim->extra_params;
}

const struct cvt_param_info *cvt_sim_param_find(const struct cvt_sim *sim, const char *name)
{
	const struct cvt_param_info *pi = cvt_param_find(name);
	for (size_t k = 0; !pi && k < sim->nextra_params; k++)
		if (!strcmp(sim->extra_params[k].name, name))
			pi = &sim->extra_params[k];
	return pi;
}

size_t cvt_sim_channels(const struct cvt_sim *sim, const struct cvt_channel_info **out, size_t max)
{
	size_t n = cvt_channels_for(&sim->model.p, out, max);
	for (size_t k = 0; k < sim->nextra_channels && n < max; k++) {
		const struct cvt_channel_info *ch = &sim->extra_channels[k];
		if (!ch->applies || ch->applies(&sim->model.p))
			out[n++] = ch;
	}
	return n;
}

int cvt_sim_create(struct cvt_sim **out, const struct cvt_params *p, struct cvt_error *err)
{
	return cvt_sim_create_with(out, p, NULL, 0, err);
}

int cvt_sim_create_with(struct cvt_sim **out, const struct cvt_params *p,
			const struct cvt_component *const *extra, int nextra, struct cvt_error *err)
{
	*out = NULL;
	if (cvt_params_validate(p, err))
		return -1;
	struct cvt_sim *sim = calloc(1, sizeof *sim);
	if (!sim)
		return cvt_error_set(err, "out of memory");
	if (cvt_model_init_with(&sim->model, p, extra, nextra, err)) {
		free(sim);
		return -1;
	}
	/* the model took them all, so they fit */
	for (int k = 0; k < nextra; k++)
		sim->extra[k] = extra[k];
	sim->nextra = nextra;
	if (extra_rows(sim, err)) {
		free(sim);
		return -1;
	}
	if (sim->nextra_params) {
		/* the extras' own parameters start at their defaults */
		struct cvt_params start = *p;
		for (size_t k = 0; k < sim->nextra_params; k++) {
			const struct cvt_param_info *pi = &sim->extra_params[k];
			if (pi->offset < offsetof(struct cvt_params, own))
				continue; /* a field of the study's: the caller's value */
			if (cvt_param_set(&start, pi, pi->def, err)) {
				free(sim);
				return -1;
			}
		}
		(void)cvt_model_init_with(&sim->model, &start, extra, nextra, err);
	}
	sim->ny = sim->model.ny;
	if (cvt_integrator_create(&sim->it, sim->ny, sim->model.nledger, rhs_cb, sim, err)) {
		free(sim);
		return -1;
	}
	cvt_model_initial_state(&sim->model, sim->ycur);
	sim->stored0 = cvt_model_stored_energy(&sim->model, 0, sim->ycur);
	sim->next_stop = INFINITY;
	sim->restart_pending = 1;
	*out = sim;
	return 0;
}

void cvt_sim_free(struct cvt_sim *sim)
{
	if (!sim)
		return;
	cvt_integrator_free(sim->it);
	free(sim);
}

double cvt_sim_time(const struct cvt_sim *sim) { return sim->t; }
const struct cvt_params *cvt_sim_params(const struct cvt_sim *sim) { return &sim->model.p; }
const struct cvt_model *cvt_sim_model(const struct cvt_sim *sim) { return &sim->model; }
void cvt_sim_set_next_stop(struct cvt_sim *sim, double t) { sim->next_stop = t; }

/*
 * Events this many in a row, each ending a segment no longer than
 * CHATTER_SPAN (relative to 1 + |t|): the modes switch back and forth at
 * one instant, two modes each of which ends at once in the motion of the
 * other, and the run would crawl on into its step budget (82,417 times
 * the shift friction's band edge within 3 ns on the moped with belt slip,
 * c_q 2.54 and F_fric_p 16, over 60 s of CPU): it stops with the event
 * that chatters (doc/MODEL.md "Initial state, events and restarts").
 */
#define CHATTER_EVENTS 1000
#define CHATTER_SPAN 1e-9

static void count_chatter(struct cvt_sim *sim)
{
	struct cvt_model *m = &sim->model;
	int tiny = sim->t - sim->t_seg <= CHATTER_SPAN * (1 + fabs(sim->t));
	sim->chatter = tiny ? sim->chatter + 1 : 0;
	if (sim->chatter < CHATTER_EVENTS || m->fault[0])
		return;
	for (int k = 0; k < sim->nroots; k++)
		if (sim->switch_events[k]) {
			const struct cvt_component *c = m->comp[m->event_comp[k]];
			cvt_model_fault(m, "the modes chatter at t = %.9g s: %d events in a row, each within %.3g s "
					"of the one before, the last \"%s\" (%s); no mode fits the switch there "
					"(doc/MODEL.md \"Initial state, events and restarts\")",
					sim->t, sim->chatter, CHATTER_SPAN * (1 + fabs(sim->t)),
					c->events[m->event_local[k]].name, c->name);
			return;
		}
}

/* The segment ended at an event: the model switches its modes. */
static void apply_events(struct cvt_sim *sim)
{
	forget_event_point(sim);
	if (sim->nroots) {
		count_chatter(sim);
		cvt_model_apply_events(&sim->model, sim->t, sim->ycur, sim->switch_events);
	}
}

/* Switches the modes at the pending event and starts a new segment there. */
static int take_switch(struct cvt_sim *sim, struct cvt_error *err)
{
	sim->switch_pending = 0;
	memcpy(sim->ycur, cvt_integrator_state(sim->it), (size_t)sim->ny * sizeof sim->ycur[0]);
	sim->t = sim->tn;
	apply_events(sim); /* may adjust ycur (a stall sets wf = 0 exactly) */
	return restart(sim, err);
}

/*
 * Stops never shorten a step. Where the integrator has passed a stop (the
 * model's hard stop, the advance target with stop_exactly), the run goes on
 * from a step ending exactly there, recomputed from the last step's start:
 * the steps before a stop are those of a run that knows nothing of it, so
 * a run advanced frame by frame, a replay of commands typed live and a
 * headless run take the same steps and reach the same states bit for bit.
 */
void cvt_sim_set_step_limit(struct cvt_sim *sim, long max_steps)
{
	sim->step_limit = max_steps > 0 ? max_steps : 0;
}

int cvt_sim_advance(struct cvt_sim *sim, double target, int stop_exactly, struct cvt_error *err)
{
	if (!(target >= sim->t - time_tol(sim->t)) || !isfinite(target))
		return cvt_error_set(err, "cannot advance from t = %s s to %s s", cvt_num(sim->t).s, cvt_num(target).s);
	if (sim->restart_pending && restart(sim, err))
		return -1;
	long budget = STEP_BUDGET_BASE + (long)(STEP_BUDGET_PER_SECOND * (target - sim->t));
	long steps = 0;
	for (;;) {
		double model_stop = cvt_model_next_stop(&sim->model, sim->t_seg + time_tol(sim->t_seg));
		double limit = sim->tn < target ? sim->tn : target;
		cvt_sim_emit_samples(sim, model_stop < limit ? model_stop : limit, 0);
		if (model_stop <= sim->tn && model_stop <= target) {
			/* passed (or reached) a hard stop: the new segment starts
			 * there; an event found beyond it will be found again */
			int at_event = sim->switch_pending && sim->tn == model_stop;
			cvt_sim_exact_state(sim, model_stop, sim->ycur);
			sim->t = model_stop;
			sim->switch_pending = 0;
			if (at_event)
				apply_events(sim);
			forget_event_point(sim);
			cvt_model_take_stops(&sim->model, sim->t, time_tol(sim->t), sim->ycur);
			if (restart(sim, err))
				return -1;
			continue;
		}
		if (sim->switch_pending && target >= sim->tn) {
			if (take_switch(sim, err))
				return -1;
			continue;
		}
		if (sim->tn >= target) {
			if (stop_exactly && sim->tn > target) {
				/* a switch beyond target will be found again */
				cvt_sim_exact_state(sim, target, sim->ycur);
				sim->t = target;
				sim->switch_pending = 0;
				sim->restart_pending = 1;
				return 0;
			}
			break;
		}
		/* where the model's events need it, a shorter step (deterministic:
		 * a function of the state, so frames and replays agree) */
		double h_max = cvt_model_max_step(&sim->model, sim->tn, cvt_integrator_state(sim->it));
		double tstop = sim->tn + h_max > sim->tn ? sim->tn + h_max : INFINITY;
		if (++steps > budget)
			return cvt_error_set(err, "solver failed at t = %.9g s: more than %ld steps "
					     "to reach t = %g s (a mode too fast to follow with these parameters)",
					     sim->tn, budget, target);
		if (sim->step_limit && cvt_integrator_steps(sim->it) >= sim->step_limit)
			return cvt_error_set(err, "stopped at t = %.9g s: more than %ld steps in the run (its step "
					     "limit)", sim->tn, sim->step_limit);
		int found[CVT_MAX_EVENTS];
		int r = cvt_integrator_step(sim->it, tstop, found, err);
		if (r < 0)
			return solver_error(sim, err);
		sim->started = 1;
		double t_before = sim->tn;
		sim->tn = cvt_integrator_time(sim->it);
		if (!(isfinite(sim->tn) && sim->tn >= t_before))
			return cvt_error_set(err, "solver failed at t = %.9g s: its step ended at t = %g s (an "
					     "internal error: please report it with the scenario)", t_before, sim->tn);
		const double *y = cvt_integrator_state(sim->it);
		if (++sim->seg_steps == LONG_SEGMENT && r != CVT_STEP_ROOT)
			long_segment_note(sim, y);
		for (int k = 0; k < sim->ny; k++)
			if (!isfinite(y[k]))
				return cvt_error_set(err, "solver failed at t = %.9g s: the state is not finite", sim->tn);
		double loss;
		const char *negative = cvt_model_negative_loss(&sim->model, y, &loss);
		if (negative)
			return cvt_error_set(err, "energy check failed at t = %.9g s: the %s is negative (%s J): "
					     "the model created energy", sim->tn, negative, cvt_num(loss).s);
		memset(sim->switch_events, 0, sizeof sim->switch_events);
		if (r == CVT_STEP_ROOT && cvt_model_events_smooth(&sim->model, found) &&
		    cvt_integrator_step_past(sim->it, found) == 0) {
			/* points the step must not straddle, where nothing switches:
			 * their owners note the side, and the steps go on (a restart
			 * would decide every mode again, at an instant that no mode
			 * change marks) */
			double yk[CVT_MAX_STATES];
			memcpy(yk, y, (size_t)sim->ny * sizeof yk[0]);
			cvt_model_apply_events(&sim->model, sim->tn, yk, found);
			sim->seg_steps = 0;
			r = CVT_STEP_OK;
		}
		if (r == CVT_STEP_ROOT)
			memcpy(sim->switch_events, found, (size_t)sim->nroots * sizeof found[0]);
		/* a switch of the right-hand side: a new segment starts there, once
		 * every sample before it has come from this segment's steps */
		sim->switch_pending = r == CVT_STEP_ROOT;
	}
	if (target > sim->t)
		sim->t = target;
	return 0;
}

void cvt_sim_flush(struct cvt_sim *sim)
{
	cvt_sim_emit_samples(sim, sim->t, 1);
}

/* The state at the current time becomes the start of a new segment. */
static void begin_change(struct cvt_sim *sim)
{
	forget_event_point(sim);
	if (sim->switch_pending && sim->t == sim->tn && !sim->restart_pending) {
		/* a command exactly at a switch: take the switch's modes first */
		sim->switch_pending = 0;
		cvt_sim_exact_state(sim, sim->t, sim->ycur);
		sim->restart_pending = 1;
		apply_events(sim);
	}
	sim->switch_pending = 0;
	if (!sim->restart_pending) {
		cvt_sim_exact_state(sim, sim->t, sim->ycur);
		sim->restart_pending = 1;
	}
}

/* Before anything has run: a model with the components next needs. */
static int rebuild(struct cvt_sim *sim, const struct cvt_params *next, struct cvt_error *err)
{
	struct cvt_model m;
	if (cvt_model_init_with(&m, next, sim->extra, sim->nextra, err))
		return -1;
	struct cvt_integrator *it;
	if (cvt_integrator_create(&it, m.ny, m.nledger, rhs_cb, sim, err))
		return -1;
	cvt_integrator_free(sim->it);
	sim->it = it;
	forget_event_point(sim);
	sim->model = m;
	sim->ny = m.ny;
	cvt_model_initial_state(&sim->model, sim->ycur);
	sim->stored0 = cvt_model_stored_energy(&sim->model, 0, sim->ycur);
	sim->param_work = 0;
	sim->switch_pending = 0;
	sim->restart_pending = 1;
	return 0;
}

int cvt_sim_set_params(struct cvt_sim *sim, const struct cvt_params *next, const char *what,
		       struct cvt_error *err)
{
	int at_start = !sim->started && sim->t == 0;
	if (at_start ? cvt_params_validate(next, err) : cvt_params_validate_running(next, err))
		return -1;
	if (!at_start && cvt_params_check_started(&sim->model.p, next, what, err))
		return -1;
	if (at_start && cvt_params_structure_change(&sim->model.p, next, NULL) == CVT_PARAM_PARTS)
		return rebuild(sim, next, err);
	double y[CVT_MAX_STATES];
	cvt_sim_state_at(sim, sim->t, y);
	if (cvt_model_check_params(&sim->model, next, sim->t, y, at_start, what, err))
		return -1;
	begin_change(sim);
	struct cvt_model *m = &sim->model;
	double stored_before = cvt_model_stored_energy(m, sim->t, sim->ycur);
	cvt_model_set_params(m, next, sim->t, sim->ycur, at_start);
	if (at_start) {
		/* nothing has run yet: the initial state follows the parameters */
		sim->stored0 = cvt_model_stored_energy(m, 0, sim->ycur);
		sim->param_work = 0;
	} else {
		sim->param_work += cvt_model_stored_energy(m, sim->t, sim->ycur) - stored_before;
	}
	return 0;
}

int cvt_sim_set(struct cvt_sim *sim, const struct cvt_param_info *pi, double value,
		struct cvt_error *err)
{
	struct cvt_params next = sim->model.p;
	if (cvt_param_set(&next, pi, value, err))
		return -1;
	char what[96];
	snprintf(what, sizeof what, "%s = %s", pi->name, cvt_num(value).s);
	if (pi->kind == CVT_PARAM_WORD)
		snprintf(what, sizeof what, "%s = %s", pi->name, cvt_param_word(&next, pi));
	return cvt_sim_set_params(sim, &next, what, err);
}

int cvt_sim_ratio_check(struct cvt_sim *sim, enum cvt_ratio_command cmd, double value,
			struct cvt_error *err)
{
	/* refused commands leave the run as it was: try on a copy */
	double y[CVT_MAX_STATES];
	cvt_sim_state_at(sim, sim->t, y);
	struct cvt_model trial = sim->model;
	return cvt_model_ratio_command(&trial, sim->t, y, cmd, value, err);
}

int cvt_sim_ratio(struct cvt_sim *sim, enum cvt_ratio_command cmd, double value,
		  struct cvt_error *err)
{
	if (cvt_sim_ratio_check(sim, cmd, value, err))
		return -1;
	begin_change(sim);
	return cvt_model_ratio_command(&sim->model, sim->t, sim->ycur, cmd, value, err);
}

double cvt_sim_ratio_target(const struct cvt_sim *sim)
{
	return cvt_model_ratio_target(&sim->model, sim->t);
}

void cvt_sim_point(struct cvt_sim *sim, struct cvt_point *pt)
{
	double y[CVT_MAX_STATES];
	cvt_sim_state_at(sim, sim->t, y);
	cvt_model_point(&sim->model, sim->t, y, 1, 1, pt);
}

long cvt_sim_steps(const struct cvt_sim *sim)
{
	return cvt_integrator_steps(sim->it);
}

long cvt_sim_rhs_evals(const struct cvt_sim *sim)
{
	return cvt_integrator_rhs_evals(sim->it);
}

double cvt_sim_energy_residual(struct cvt_sim *sim)
{
	double y[CVT_MAX_STATES], sources;
	/* inside the last step (the workbench's frame): the state a step
	 * ending there gives, as a headless run ending there has it, not the
	 * interpolant's, whose ledger differs from the run's in the 4th digit
	 * of the residual on the same trajectory */
	if (sim->restart_pending || !(sim->t < sim->tn))
		cvt_sim_state_at(sim, sim->t, y);
	else
		cvt_sim_exact_state(sim, sim->t, y);
	double balance = cvt_model_ledger_balance(&sim->model, y, &sources);
	double stored = cvt_model_stored_energy(&sim->model, sim->t, y);
	double d_stored = stored - sim->stored0 - sim->param_work;
	double scale = fabs(sources);
	if (fabs(d_stored) > scale)
		scale = fabs(d_stored);
	if (scale < 1)
		scale = 1;
	/* Each step rounds every state to the nearest double, which moves a
	 * stored energy E by up to DBL_EPSILON E: a 1e9 kg*m^2 flywheel holds
	 * 2e13 J, and its rounding alone reaches the energy that flows. What
	 * that bound (and the final subtraction) covers is not the
	 * integration's error (doc/MODEL.md "Energy ledger"). */
	double held = stored > sim->stored0 + fabs(sim->param_work) ? stored : sim->stored0 + fabs(sim->param_work);
	double rounding = DBL_EPSILON * (double)(cvt_integrator_steps(sim->it) + 2) * held;
	double excess = fabs(balance - d_stored) - rounding;
	return excess > 0 ? excess / scale : 0;
}
