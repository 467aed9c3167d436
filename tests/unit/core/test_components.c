/*
 * The component interface: the study's layout, the limits, and toy
 * components added to the study's model through the sim's extras, without
 * any change to src/: the first (one state, one event) is integrated, its
 * event located and acted on, and the study's physics carries on as
 * before; the second has what a belt-slip component would (a state, an
 * event, a ledger term, two channels and a parameter, and its private
 * block), all of it reached through the interface (component.h).
 */
#include "cmocka_all.h"
#include "simtest.h"
#include "cvtbench/core/components.h"
#include "cvtbench/core/channels.h"

#include <string.h>

#include <math.h>

static void study_layout(void **state)
{
	(void)state;
	struct cvt_params p;
	cvt_params_default(&p);
	struct cvt_model m;
	cvt_model_init(&m, &p);
	assert_int_equal(m.nmotion, CVT_NZ_STUDY);
	assert_int_equal(m.nledger, CVT_NL_STUDY);
	assert_int_equal(m.ny, CVT_NZ_STUDY + CVT_NL_STUDY);
	/* the solver coordinates model.h names, in the components' order */
	static const char *const names[] = { [CVT_Z_TWIST] = "twist", [CVT_Z_TWIST_RATE] = "twist_rate",
					     [CVT_Z_WF] = "wf", [CVT_Z_X] = "x" };
	static const char *const terms[] = { [CVT_L_DAMPER] = "damper loss", [CVT_L_CVT] = "CVT loss",
					     [CVT_L_RECOVERED] = "energy recovered",
					     [CVT_L_ENGINE] = "engine work", [CVT_L_FLYWHEEL] = "flywheel loss",
					     [CVT_L_DRAG] = "drag loss", [CVT_L_ROAD] = "road work" };
	int seen = 0, seen_ledger = 0;
	for (int k = 0; k < m.ncomp; k++) {
		const struct cvt_component *c = m.comp[k];
		for (int j = 0; j < c->nstates; j++, seen++) {
			assert_int_equal(m.slots[k].y + j, seen);
			assert_string_equal(c->states[j].name, names[seen]);
			assert_true(m.abs_floor[seen] > 0);
		}
		for (int j = 0; j < c->nledger; j++, seen_ledger++) {
			assert_int_equal(m.slots[k].ledger + j, seen_ledger);
			assert_string_equal(c->ledger[j].name, terms[seen_ledger]);
		}
	}
	assert_int_equal(seen, CVT_NZ_STUDY);
	assert_int_equal(seen_ledger, CVT_NL_STUDY);
	assert_ptr_equal(m.comp[0], cvt_ratio_schedule.component);
}

/* ---- the toy: z' = +1 until z reaches 1/2 (an event), then z' = -1 ---- */

static int toy_falling;   /* the toy's mode */
static int toy_crossings;

static double toy_half(const struct cvt_model *m, const struct cvt_slots *s, struct cvt_event_at *at)
{
	double t = at->t;
	const double *y = at->y;
	(void)m;
	(void)t;
	return y[s->y] - 0.5;
}

static const struct cvt_state_decl toy_states[] = { { .name = "z", .unit = "-", .abs_floor = 1 } };
static const struct cvt_event_decl toy_events[] = { { "z = 1/2", toy_half, 0 } };

static void toy_init(struct cvt_model *m, const struct cvt_slots *s, double *y)
{
	(void)m;
	y[s->y] = 0;
	toy_falling = 0;
	toy_crossings = 0;
}

static void toy_begin(struct cvt_model *m, const struct cvt_slots *s, double t, const double *y, int *dir)
{
	(void)m;
	(void)s;
	(void)t;
	(void)y;
	if (!toy_falling)
		dir[0] = 1;
}

static void toy_act(struct cvt_model *m, const struct cvt_slots *s, int k, int found, double t, double *y)
{
	(void)m;
	(void)s;
	(void)k;
	(void)y;
	assert_int_equal(found, 1);
	assert_true(fabs(t - 0.5) < 1e-9);
	toy_falling = 1;
	toy_crossings++;
}

static void toy_derivs(const struct cvt_model *m, const struct cvt_slots *s,
		       const struct cvt_quantities *q, double *dy, double *dl)
{
	(void)m;
	(void)q;
	(void)dl;
	dy[s->y] = toy_falling ? -1 : 1;
}

static const struct cvt_component toy = {
	.name = "toy",
	.states = toy_states,
	.nstates = CVT_COUNT(toy_states),
	.events = toy_events,
	.nevents = CVT_COUNT(toy_events),
	.init = toy_init,
	.begin_segment = toy_begin,
	.act = toy_act,
	.derivs = toy_derivs,
};

static void toy_component_needs_no_driver_change(void **state)
{
	(void)state;
	struct cvt_params p;
	cvt_params_default(&p);
	set_or_fail(&p, "t_end=2");
	const struct cvt_component *extra[] = { &toy };
	struct cvt_sim *sim = NULL;
	struct cvt_error err;
	if (cvt_sim_create_with(&sim, &p, extra, 1, &err))
		fail_msg("cvt_sim_create_with: %s", err.msg);
	assert_int_equal(cvt_sim_model(sim)->nmotion, CVT_NZ_STUDY + 1);
	struct recording with = { 0 }, without = { 0 };
	assert_int_equal(cvt_sim_add_sampler(sim, 1e-3, 0, record_point, &with, NULL), 0);
	advance_or_fail(sim, p.t_end);
	cvt_sim_flush(sim);
	assert_int_equal(toy_crossings, 1);
	record_run(&p, 1e-3, 0, &without);
	assert_int_equal(with.n, without.n);
	double worst = 0;
	for (size_t k = 0; k < with.n; k++) {
		double t = with.pts[k].t, want = t <= 0.5 ? t : 1 - t;
		/* the toy's state follows the study's in the point */
		double e = fabs(with.pts[k].y[CVT_NY_STUDY] - want);
		if (e > worst)
			worst = e;
		/* the study's physics does not notice the toy */
		assert_close(with.pts[k].T_s, without.pts[k].T_s, 1e-6 * (1 + fabs(without.pts[k].T_s)));
		assert_close(with.pts[k].y[CVT_Y_WF], without.pts[k].y[CVT_Y_WF], 1e-6 * without.pts[k].y[CVT_Y_WF]);
	}
	print_message("toy state: worst error %.3g against the closed form\n", worst);
	assert_true(worst < 1e-9);
	assert_true(cvt_sim_energy_residual(sim) < 1e-6);
	recording_free(&with);
	recording_free(&without);
	cvt_sim_free(sim);
}

/* A structural `set` at t = 0 rebuilds the model: the extra components the
 * sim was created with stay in it (they were dropped before). */
static void rebuild_keeps_extras(void **state)
{
	(void)state;
	struct cvt_params p;
	cvt_params_default(&p);
	set_or_fail(&p, "t_end=1");
	const struct cvt_component *extra[] = { &toy };
	struct cvt_sim *sim = NULL;
	struct cvt_error err;
	if (cvt_sim_create_with(&sim, &p, extra, 1, &err))
		fail_msg("cvt_sim_create_with: %s", err.msg);
	if (cvt_sim_set(sim, cvt_param_find("clutch"), 1, &err))
		fail_msg("set clutch on at t = 0: %s", err.msg);
	const struct cvt_model *m = cvt_sim_model(sim);
	assert_int_equal(m->p.clutch, 1);
	assert_true(cvt_model_find_state(m, "wb") >= 0); /* rebuilt: the clutch is in */
	int z = cvt_model_find_state(m, "z");
	assert_true(z >= 0);
	advance_or_fail(sim, p.t_end);
	/* the toy still runs: its event fired at 0.5 s, z is back at 0 */
	assert_int_equal(toy_crossings, 1);
	struct cvt_point pt;
	cvt_sim_point(sim, &pt);
	assert_close(pt.y[z], 0, 1e-9);
	cvt_sim_free(sim);
}

/* Parameters fixed at the start (belt_check, start) and those that decide
 * the parts (ratio_law, clutch, the engine curve) are refused once the run
 * has started, and the run is left as it was; before, they are taken. */
static void fixed_parameters_refused_after_start(void **state)
{
	(void)state;
	static const char *const rows[][2] = {
		{ "belt_check", "it is fixed at the start" }, { "start", "it is fixed at the start" },
		{ "ratio_law", "decides the model's parts" }, { "clutch", "decides the model's parts" },
	};
	for (size_t k = 0; k < sizeof rows / sizeof rows[0]; k++) {
		const struct cvt_param_info *pi = cvt_param_find(rows[k][0]);
		assert_non_null(pi);
		assert_int_not_equal(pi->structural, CVT_PARAM_LIVE);
		struct cvt_params p;
		cvt_params_default(&p);
		set_or_fail(&p, "t_end=1");
		if (!strcmp(rows[k][0], "start"))
			set_or_fail(&p, "clutch=on"); /* standstill needs it */
		struct cvt_sim *sim = NULL;
		struct cvt_error err;
		if (cvt_sim_create(&sim, &p, &err))
			fail_msg("cvt_sim_create: %s", err.msg);
		advance_or_fail(sim, 0.5);
		assert_int_equal(cvt_sim_set(sim, pi, 1, &err), -1);
		assert_non_null(strstr(err.msg, "after the run has started"));
		assert_non_null(strstr(err.msg, rows[k][1]));
		assert_non_null(strstr(err.msg, rows[k][0]));
		assert_int_equal((int)cvt_param_get(cvt_sim_params(sim), pi), 0);
		cvt_sim_free(sim);
		/* at t = 0 the same change is taken */
		if (cvt_sim_create(&sim, &p, &err))
			fail_msg("cvt_sim_create: %s", err.msg);
		if (cvt_sim_set(sim, pi, 1, &err))
			fail_msg("%s at t = 0: %s", rows[k][0], err.msg);
		assert_int_equal((int)cvt_param_get(cvt_sim_params(sim), pi), 1);
		cvt_sim_free(sim);
	}
	/* the engine: power <-> torque stays live, curve is a part */
	const struct cvt_param_info *engine = cvt_param_find("engine");
	struct cvt_params a, b;
	cvt_params_default(&a);
	b = a;
	b.engine = CVT_ENGINE_TORQUE;
	assert_int_equal(cvt_params_structure_change(&a, &b, NULL), CVT_PARAM_LIVE);
	b.engine = CVT_ENGINE_CURVE;
	const struct cvt_param_info *row;
	assert_int_equal(cvt_params_structure_change(&a, &b, &row), CVT_PARAM_PARTS);
	assert_ptr_equal(row, engine);
}

/* ---- the full toy: z' = +v until z reaches 1/2, then -v; v = toy_speed;
 * its ledger term is a source of z' (J/s), its stored energy z (J) ---- */

struct full_toy {
	int falling;
	int crossings;
};

enum { FT_Z, FT_DZ, FT_NOWN };       /* own quantities, and outputs */
enum { FT_SPEED };                   /* own parameters */

static const struct cvt_state_decl ft_states[] = { { .name = "toy_z", .unit = "-", .abs_floor = 1 } };
static const struct cvt_ledger_decl ft_ledger[] = { { "toy work", CVT_LEDGER_SOURCE } };
static const struct cvt_param_info ft_params[] = {
	CVT_PARAM_OWN_ROW("toy_speed", FT_SPEED, "1/s", 1, 1, 0, 10, 0, "the toy's |dz/dt|"),
};
static const struct cvt_channel_info ft_channels[] = {
	{ "toy_z", "-", "-", 1, 0, "the toy's state", NULL, NULL, FT_Z },
	{ "toy_dz", "1/s", "1/s", 1, 0, "the toy's rate", NULL, NULL, FT_DZ },
};

static double ft_half(const struct cvt_model *m, const struct cvt_slots *s, struct cvt_event_at *at)
{
	(void)m;
	return at->y[s->y] - 0.5;
}

static const struct cvt_event_decl ft_events[] = { { "toy_z = 1/2", ft_half, 0 } };

static void ft_setup(struct cvt_model *m, const struct cvt_slots *s)
{
	struct full_toy *ft = cvt_private(m, s);
	assert_int_equal(ft->falling, 0); /* the block comes zeroed */
	assert_int_equal(ft->crossings, 0);
}

static void ft_begin(struct cvt_model *m, const struct cvt_slots *s, double t, const double *y, int *dir)
{
	(void)t;
	(void)y;
	if (!((const struct full_toy *)cvt_private_c(m, s))->falling)
		dir[0] = 1;
}

static void ft_act(struct cvt_model *m, const struct cvt_slots *s, int k, int found, double t, double *y)
{
	(void)k;
	(void)found;
	(void)t;
	(void)y;
	struct full_toy *ft = cvt_private(m, s);
	ft->falling = 1;
	ft->crossings++;
}

static void ft_kinematics(const struct cvt_model *m, const struct cvt_slots *s, double t, const double *y,
			  struct cvt_quantities *q)
{
	(void)t;
	double v = cvt_own_param(m, s, FT_SPEED);
	q->own[s->own + FT_Z] = y[s->y];
	q->own[s->own + FT_DZ] = ((const struct full_toy *)cvt_private_c(m, s))->falling ? -v : v;
}

static void ft_derivs(const struct cvt_model *m, const struct cvt_slots *s, const struct cvt_quantities *q,
		      double *dy, double *dl)
{
	(void)m;
	dy[s->y] = dl[s->ledger] = q->own[s->own + FT_DZ];
}

static double ft_stored(const struct cvt_model *m, const struct cvt_slots *s, const struct cvt_quantities *q)
{
	(void)m;
	return q->own[s->own + FT_Z];
}

static void ft_point(const struct cvt_model *m, const struct cvt_slots *s, const struct cvt_quantities *q,
		     int with_dynamics, struct cvt_point *pt)
{
	(void)m;
	(void)with_dynamics;
	pt->out[s->out + FT_Z] = q->own[s->own + FT_Z];
	pt->out[s->out + FT_DZ] = q->own[s->own + FT_DZ];
}

static const struct cvt_component full_toy = {
	.name = "full toy",
	.states = ft_states,
	.nstates = CVT_COUNT(ft_states),
	.ledger = ft_ledger,
	.nledger = CVT_COUNT(ft_ledger),
	.events = ft_events,
	.nevents = CVT_COUNT(ft_events),
	.private_size = sizeof(struct full_toy),
	.setup = ft_setup,
	.nown = FT_NOWN,
	.params = ft_params,
	.nparams = CVT_COUNT(ft_params),
	.channels = ft_channels,
	.nchannels = CVT_COUNT(ft_channels),
	.nout = FT_NOWN,
	.begin_segment = ft_begin,
	.act = ft_act,
	.kinematics = ft_kinematics,
	.derivs = ft_derivs,
	.stored = ft_stored,
	.point = ft_point,
};

/* ---- a restart's decisions that reach back (model.c cvt_model_begin_segment) ----
 * The reader decides on the writer's mode, the writer after it in the
 * order; passes_as_told says how the writer changes at each of its calls. */
struct decider {
	int mode;
};

static enum { WRITER_TURNS_ONCE, WRITER_ANSWERS_READER } writer_rule;
static int reader_calls, writer_calls, writer_again_calls;

static void reader_begin(struct cvt_model *m, const struct cvt_slots *s, double t, const double *y, int *dir)
{
	(void)t, (void)y, (void)dir;
	struct decider *r = cvt_private(m, s);
	const struct decider *w = cvt_private_c(m, s + 1); /* the writer is next */
	r->mode = w->mode;
	reader_calls++;
}

static void writer_begin(struct cvt_model *m, const struct cvt_slots *s, double t, const double *y, int *dir)
{
	(void)t, (void)y, (void)dir;
	struct decider *w = cvt_private(m, s);
	const struct decider *r = cvt_private_c(m, s - 1);
	w->mode = writer_rule == WRITER_TURNS_ONCE ? 1 : 1 - r->mode;
	writer_calls++;
	writer_again_calls += m->segment_again;
}

static const struct cvt_component reader = {
	.name = "reader", .private_size = sizeof(struct decider), .begin_segment = reader_begin,
};
static const struct cvt_component writer = {
	.name = "writer", .private_size = sizeof(struct decider), .begin_segment = writer_begin,
};

static void restart_with(struct cvt_model *m, int rule, const struct decider **r, const struct decider **w)
{
	struct cvt_params p;
	cvt_params_default(&p);
	const struct cvt_component *extra[] = { &reader, &writer };
	struct cvt_error err;
	if (cvt_model_init_with(m, &p, extra, 2, &err))
		fail_msg("cvt_model_init_with: %s", err.msg);
	double y[CVT_MAX_STATES];
	writer_rule = WRITER_TURNS_ONCE;
	cvt_model_initial_state(m, y);
	struct decider *rd = cvt_private(m, &m->slots[m->ncomp - 2]);
	struct decider *wd = cvt_private(m, &m->slots[m->ncomp - 1]);
	rd->mode = wd->mode = 0; /* as a segment before left them */
	writer_rule = rule;
	reader_calls = writer_calls = writer_again_calls = 0;
	cvt_model_begin_segment(m, 0, y);
	*r = rd;
	*w = wd;
}

/* A later part's change reaches back: the earlier decides again in it, and
 * knows it is a pass again; a pass that changes nothing ends it. */
static void a_later_change_is_decided_on_again(void **state)
{
	(void)state;
	struct cvt_model m;
	const struct decider *r, *w;
	restart_with(&m, WRITER_TURNS_ONCE, &r, &w);
	assert_int_equal(w->mode, 1);
	assert_int_equal(r->mode, 1); /* one pass alone left it at 0 */
	/* the reader's own change in the second pass comes after the study's
	 * parts decided, so a third pass finds nothing to change */
	assert_int_equal(reader_calls, 3);
	assert_int_equal(writer_calls, 3);
	assert_int_equal(writer_again_calls, 2);
	assert_int_equal(m.segment_again, 0);
}

/* Two parts that each turn the other's mode never agree: the first pass
 * stands, as it did before the passes (and the events that follow settle
 * them), after the passes' bound. */
static void decisions_that_never_agree_keep_the_first_pass(void **state)
{
	(void)state;
	struct cvt_model m;
	const struct decider *r, *w;
	restart_with(&m, WRITER_ANSWERS_READER, &r, &w);
	assert_int_equal(r->mode, 0);
	assert_int_equal(w->mode, 1);
	assert_in_range(reader_calls, 3, 8); /* bounded */
	assert_int_equal(reader_calls, writer_calls);
	assert_int_equal(m.segment_again, 0);
}

static const struct cvt_channel_info *run_channel(const struct cvt_sim *sim, const char *name)
{
	const struct cvt_channel_info *ch[128];
	size_t n = cvt_sim_channels(sim, ch, 128);
	for (size_t k = 0; k < n; k++)
		if (!strcmp(ch[k]->name, name))
			return ch[k];
	return NULL;
}

static void full_toy_through_the_extras(void **state)
{
	(void)state;
	struct cvt_params p;
	cvt_params_default(&p);
	set_or_fail(&p, "t_end=1");
	const struct cvt_component *extra[] = { &full_toy };
	struct cvt_sim *sim = NULL;
	struct cvt_error err;
	if (cvt_sim_create_with(&sim, &p, extra, 1, &err))
		fail_msg("cvt_sim_create_with: %s", err.msg);
	/* its parameter: the sim's, not the global table's; at its default */
	assert_null(cvt_param_find("toy_speed"));
	const struct cvt_param_info *speed = cvt_sim_param_find(sim, "toy_speed");
	assert_non_null(speed);
	assert_true(cvt_param_get(cvt_sim_params(sim), speed) == 1);
	if (cvt_sim_set(sim, speed, 2, &err))
		fail_msg("toy_speed = 2: %s", err.msg);
	assert_int_equal(cvt_sim_set(sim, speed, 11, &err), -1); /* its range */
	/* a structural set at t = 0 rebuilds the model: the toy and its
	 * parameter stay */
	if (cvt_sim_set(sim, cvt_param_find("clutch"), 1, &err))
		fail_msg("clutch = on: %s", err.msg);
	assert_true(cvt_param_get(cvt_sim_params(sim), cvt_sim_param_find(sim, "toy_speed")) == 2);
	/* its channels: the run's, after the table's */
	const struct cvt_channel_info *z = run_channel(sim, "toy_z"), *dz = run_channel(sim, "toy_dz");
	assert_non_null(z);
	assert_non_null(dz);
	assert_int_equal(cvt_channel_find("toy_z"), -1);
	advance_or_fail(sim, p.t_end);
	cvt_sim_flush(sim);
	const struct cvt_model *m = cvt_sim_model(sim);
	int k = 0;
	while (k < m->ncomp && m->comp[k] != &full_toy)
		k++;
	assert_true(k < m->ncomp);
	const struct full_toy *ft = cvt_private_c(m, &m->slots[k]);
	assert_int_equal(ft->crossings, 1);
	assert_int_equal(ft->falling, 1);
	/* z = 2 t to the event at 0.25 s, then 1/2 - 2 (t - 0.25): -1 at 1 s */
	struct cvt_point pt;
	cvt_sim_point(sim, &pt);
	assert_close(cvt_channel_value(z, &pt), -1, 1e-9);
	assert_close(cvt_channel_value(dz, &pt), -2, 0);
	/* its ledger term: the source that paid for z */
	int term = m->slots[k].ledger;
	assert_string_equal(m->ledger_term[term]->name, "toy work");
	assert_close(pt.ledger[term], -1, 1e-9);
	assert_true(cvt_sim_energy_residual(sim) < 1e-6);
	cvt_sim_free(sim);
}

static void table_parts_are_all_there(void **state)
{
	(void)state;
	/* every shipped component's rows are in the one tables, in order */
	int ncomp;
	const struct cvt_component *const *comp = cvt_components_shipped(&ncomp);
	size_t nparams, nchannels;
	const struct cvt_param_info *params = cvt_param_table(&nparams);
	cvt_channel_table(&nchannels);
	int last_param = -1, last_channel = -1, rows = 0;
	for (int k = 0; k < ncomp; k++) {
		for (int j = 0; j < comp[k]->nparams; j++, rows++) {
			const struct cvt_param_info *pi = cvt_param_find(comp[k]->params[j].name);
			assert_non_null(pi);
			assert_true(pi - params > last_param);
			last_param = (int)(pi - params);
		}
		for (int j = 0; j < comp[k]->nchannels; j++, rows++) {
			int c = cvt_channel_find(comp[k]->channels[j].name);
			assert_true(c > last_channel);
			last_channel = c;
		}
	}
	assert_true(rows > 0);
	/* no name twice */
	for (size_t a = 0; a < nparams; a++)
		for (size_t b = a + 1; b < nparams; b++)
			assert_string_not_equal(params[a].name, params[b].name);
	assert_true(nchannels > 0);
}

static void limits_are_checked(void **state)
{
	(void)state;
	struct cvt_params p;
	cvt_params_default(&p);
	const struct cvt_component *extra[CVT_MAX_EVENTS];
	for (int k = 0; k < CVT_MAX_EVENTS; k++)
		extra[k] = &toy;
	struct cvt_model m;
	struct cvt_error err;
	assert_int_equal(cvt_model_init_with(&m, &p, extra, CVT_MAX_EVENTS, &err), -1);
	assert_non_null(strstr(err.msg, "component toy needs more than"));
	struct cvt_sim *sim;
	assert_int_equal(cvt_sim_create_with(&sim, &p, extra, CVT_MAX_EVENTS, &err), -1);
	assert_null(sim);
}

/* Every shipped component at once fits the model's fixed maxima (as many
 * as the largest configuration takes: the belt's slip with the shoe clutch
 * behind it, belt_slip on, has both couplings), so a component that
 * outgrows them fails here, not in a user's run ("needs more than 32
 * events in all" met the Baja class). */
static void shipped_components_fit_the_maxima(void **state)
{
	(void)state;
	int n, events = 0, states = 0, ledger = 0, own = 0;
	size_t priv = 0;
	const struct cvt_component *const *c = cvt_components_shipped(&n);
	assert_true(n <= CVT_MAX_COMPONENTS);
	for (int k = 0; k < n; k++) {
		events += c[k]->nevents;
		states += c[k]->nstates;
		ledger += c[k]->nledger;
		own += c[k]->nown;
		priv = ((priv + 15) & ~(size_t)15) + c[k]->private_size;
	}
	assert_true(events <= CVT_MAX_EVENTS);
	assert_true(states <= CVT_MAX_MOTION);
	assert_true(ledger <= CVT_MAX_LEDGER);
	assert_true(own <= CVT_MAX_OWN);
	assert_true(priv <= CVT_MAX_PRIVATE);
}

/* A coupling with its torque alone: at the primary (stage 0) before the
 * shoe clutch it would have to give the shoes their input speed. */
static void toy_torque(const struct cvt_model *m, const struct cvt_slots *s, struct cvt_quantities *q)
{
	(void)s;
	q->T_2 = q->T_s / m->p.final_drive;
}

static const struct cvt_coupling toy_link = { .stage = 0, .torque = toy_torque };
static const struct cvt_component toy_coupling = { .name = "toy coupling", .coupling = &toy_link };
static const struct cvt_coupling toy_link_1 = { .stage = 1, .torque = toy_torque };
static const struct cvt_component toy_coupling_1 = { .name = "toy coupling 1", .coupling = &toy_link_1 };

/* Couplings in series (model.h struct cvt_coupling): one alone needs only
 * its torque; a chain needs each one before to give its output's speed,
 * each next one its load, and one coupling a place. */
static void a_chain_needs_its_links(void **state)
{
	(void)state;
	struct cvt_params p;
	cvt_params_default(&p);
	struct cvt_model m;
	struct cvt_error err;
	const struct cvt_component *one[] = { &toy_coupling };
	assert_int_equal(cvt_model_init_with(&m, &p, one, 1, &err), 0);
	assert_int_equal(m.ncouplings, 1);
	assert_true(m.coupling == &toy_link);
	set_or_fail(&p, "clutch=shoe");
	assert_int_equal(cvt_model_init_with(&m, &p, one, 1, &err), -1);
	assert_non_null(strstr(err.msg, "coupling toy coupling cannot sit in a chain of 2: it lacks output_speed"));
	const struct cvt_component *same[] = { &toy_coupling_1 };
	assert_int_equal(cvt_model_init_with(&m, &p, same, 1, &err), -1);
	assert_non_null(strstr(err.msg, "couplings at the same place"));
	/* the shipped pair: the belt first, the shoes next */
	set_or_fail(&p, "ratio_law=forces");
	set_or_fail(&p, "belt_slip=on");
	assert_int_equal(cvt_model_init_with(&m, &p, NULL, 0, &err), 0);
	assert_int_equal(m.ncouplings, 2);
	assert_true(m.comp[m.chain[0]] == &cvt_comp_belt_slip && m.comp[m.chain[1]] == &cvt_comp_clutch);
	assert_true(m.coupling == cvt_comp_belt_slip.coupling);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(study_layout),
		cmocka_unit_test(toy_component_needs_no_driver_change),
		cmocka_unit_test(rebuild_keeps_extras),
		cmocka_unit_test(fixed_parameters_refused_after_start),
		cmocka_unit_test(full_toy_through_the_extras),
		cmocka_unit_test(table_parts_are_all_there),
		cmocka_unit_test(limits_are_checked),
		cmocka_unit_test(shipped_components_fit_the_maxima),
		cmocka_unit_test(a_chain_needs_its_links),
		cmocka_unit_test(a_later_change_is_decided_on_again),
		cmocka_unit_test(decisions_that_never_agree_keep_the_first_pass),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
