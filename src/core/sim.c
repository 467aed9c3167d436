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
#include "cvtbench/core/sim.h"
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

/* A peak tracker's screen of the current step (see screen_step). */
struct screen {
	double ta, tb;        /* the step it belongs to */
	long segment;         /* and its segment (sim->segments) */
	double gb, db;        /* value and rate at tb, for the next step's ta */
	int usable;           /* a step with a usable bound */
	double h, c[4];       /* cubic in s = (t - ta) / h */
	double hi;            /* the cubic's maximum on the step */
	double crude;         /* margin before the midpoint check */
	double margin;        /* after it (NAN: not checked yet) */
};

struct sampler {
	double every;
	long k;              /* index of the next sample */
	unsigned flags;
	cvt_sample_fn fn;    /* a sampler, or */
	void *ctx;
	cvt_peak_fn get;     /* a peak tracker */
	struct cvt_peak *peak;
	struct screen scr;
	int reach;           /* a peak tracker off the grid (cvt_sim_add_reach) */
	cvt_gate_fn gate;    /* asked once a step whether its samples are wanted */
	double gate_tn;      /* the step end it was last asked at */
	int gate_open;       /* and its answer */
	const double *times; /* cvt_sim_add_times: these instead of the grid */
	long ntimes;
};

struct cvt_sim {
	struct cvt_integrator *it;
	struct cvt_model model;
	/* the extra components it was created with (a rebuild keeps them) */
	const struct cvt_component *extra[CVT_MAX_COMPONENTS];
	int nextra;
	/* their rows, made absolute (cvt_sim_extra_params, cvt_sim_channels) */
	struct cvt_param_info extra_params[CVT_MAX_COMPONENTS * 4];
	size_t nextra_params;
	struct cvt_channel_info extra_channels[CVT_MAX_COMPONENTS * 4];
	size_t nextra_channels;
	int ny;               /* the model's state size */
	double t;             /* complete up to here */
	double t_seg;         /* start of the current segment */
	double tn;            /* integrator time, >= t unless a restart is pending */
	double next_stop;     /* from the player */
	int restart_pending;  /* restart at t from ycur before the next step */
	int switch_pending;   /* the integrator stopped at an event or a model
			       * stop at tn that a later advance has not reached */
	int switch_events[CVT_MAX_EVENTS];
	int started;          /* a step has been taken: initial state is fixed */
	int nroots;
	long segments;        /* segments started so far */
	long step_limit;      /* cvt_sim_set_step_limit (0: none) */
	long seg_steps;       /* steps of the current segment */
	int bad_rhs;          /* a right-hand side failed at (bad_t, bad_y) */
	double bad_t, bad_y[CVT_MAX_STATES];
	char note[CVT_ERROR_MAX]; /* for the front ends (cvt_sim_note) */
	int note_ready;
	/* the points peak_value made during this emit_samples: the trackers of
	 * one step ask for the same ones (both ends, and the points of their
	 * slopes), as motion points first */
	struct point_memo {
		double t, y[CVT_MAX_MOTION];
		int motion;       /* cvt_model_motion_point's, else cvt_model_point's */
		struct cvt_point pt;
	} memo[8];
	int nmemo;
	/* the last step's cubic (hermite_state), its coefficients made once
	 * for all the times read in the step */
	struct {
		double ta, tb, h;
		long segment;
		double c[4][CVT_MAX_MOTION];
	} cubic;
	double ycur[CVT_MAX_STATES];

	double stored0;       /* stored energy at t = 0 */
	double param_work;    /* stored-energy jumps from parameter changes */

	struct sampler samplers[CVT_SIM_MAX_SAMPLERS];
	int nsamplers;
};

static double time_tol(double t)
{
	return 1e-12 * (fabs(t) > 1 ? fabs(t) : 1);
}

static int rhs_cb(double t, const double *y, double *dy, void *user)
{
	struct cvt_sim *sim = user;
	int bad = cvt_model_rhs(&sim->model, t, y, dy);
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
	const struct cvt_sim *sim = user;
	cvt_model_event_values(&sim->model, t, y, g);
	return 0;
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
	if (m->fault[0])
		return cvt_error_set(err, "solver failed at t = %.9g s: %s", sim->t, m->fault);
	sim->nroots = cvt_model_begin_segment(m, sim->t, sim->ycur);
	enum cvt_method method = cvt_model_stiffness(m, sim->t, sim->ycur) > STIFF_RATE ?
				 CVT_METHOD_BDF : CVT_METHOD_ERK8;
	if (cvt_integrator_start(sim->it, method, sim->t, sim->ycur, m->p.rtol, m->abs_floor,
				 sim->nroots, roots_cb, m->event_dir, err))
		return solver_error(sim, err);
	sim->t_seg = sim->tn = sim->t;
	sim->restart_pending = 0;
	sim->segments++;
	sim->seg_steps = 0;
	sim->bad_rhs = 0;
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

int cvt_sim_add_sampler(struct cvt_sim *sim, double every, unsigned flags,
			cvt_sample_fn fn, void *ctx, struct cvt_error *err)
{
	if (!(every > 0) || !isfinite(every))
		return cvt_error_set(err, "sample interval %s must be a positive number of seconds", cvt_num(every).s);
	if (sim->nsamplers == CVT_SIM_MAX_SAMPLERS)
		return cvt_error_set(err, "too many samplers");
	struct sampler *s = &sim->samplers[sim->nsamplers++];
	s->every = every;
	s->k = (long)ceil(sim->t / every - 1e-9);
	if (s->k < 0)
		s->k = 0;
	s->flags = flags;
	s->fn = fn;
	s->ctx = ctx;
	return 0;
}

int cvt_sim_add_times(struct cvt_sim *sim, const double *times, size_t n, unsigned flags,
		      cvt_sample_fn fn, void *ctx, struct cvt_error *err)
{
	for (size_t k = 1; k < n; k++)
		if (!(times[k] >= times[k - 1]))
			return cvt_error_set(err, "sample times must not decrease");
	if (cvt_sim_add_sampler(sim, 1, flags, fn, ctx, err))
		return -1;
	struct sampler *s = &sim->samplers[sim->nsamplers - 1];
	s->times = times;
	s->ntimes = (long)n;
	for (s->k = 0; s->k < s->ntimes && times[s->k] < sim->t - time_tol(sim->t); s->k++)
		;
	return 0;
}

/* A plain sampler's k-th time (past the last of a list: never). */
static double sample_time(const struct sampler *s, long k)
{
	if (s->times)
		return k < s->ntimes ? s->times[k] : INFINITY;
	return (double)k * s->every;
}

int cvt_sim_gate_sampler(struct cvt_sim *sim, cvt_gate_fn gate, struct cvt_error *err)
{
	if (sim->nsamplers == 0 || sim->samplers[sim->nsamplers - 1].peak)
		return cvt_error_set(err, "a gate needs a sampler to gate");
	struct sampler *s = &sim->samplers[sim->nsamplers - 1];
	s->gate = gate;
	s->gate_tn = NAN;
	return 0;
}

int cvt_sim_add_peak(struct cvt_sim *sim, double every, cvt_peak_fn get, struct cvt_peak *out,
		     struct cvt_error *err)
{
	if (cvt_sim_add_sampler(sim, every, CVT_SAMPLE_LIGHT, NULL, NULL, err))
		return -1;
	struct sampler *s = &sim->samplers[sim->nsamplers - 1];
	s->get = get;
	s->peak = out;
	s->scr.ta = s->scr.tb = NAN;
	out->value = -INFINITY;
	out->t = NAN;
	out->exact = out->screened = 0;
	return 0;
}

int cvt_sim_add_reach(struct cvt_sim *sim, cvt_peak_fn get, struct cvt_peak *out,
		      struct cvt_error *err)
{
	if (cvt_sim_add_peak(sim, 1, get, out, err))
		return -1;
	sim->samplers[sim->nsamplers - 1].reach = 1;
	return 0;
}

double cvt_sim_time(const struct cvt_sim *sim) { return sim->t; }
const struct cvt_params *cvt_sim_params(const struct cvt_sim *sim) { return &sim->model.p; }
const struct cvt_model *cvt_sim_model(const struct cvt_sim *sim) { return &sim->model; }
void cvt_sim_set_next_stop(struct cvt_sim *sim, double t) { sim->next_stop = t; }

/* The state at time t, which lies in the segment's last step (or is t);
 * the first n components (ny, or nmotion without the ledger; the others
 * are NAN). */
static void state_at_n(struct cvt_sim *sim, double t, double *y, int n)
{
	if (sim->restart_pending) {
		memcpy(y, sim->ycur, (size_t)sim->ny * sizeof *y);
		return;
	}
	if (t == sim->tn) {
		memcpy(y, cvt_integrator_state(sim->it), (size_t)sim->ny * sizeof *y);
		return;
	}
	cvt_integrator_state_at(sim->it, t, y, n);
	for (int j = n; j < sim->ny; j++)
		y[j] = NAN;
}

static void state_at(struct cvt_sim *sim, double t, double *y)
{
	state_at_n(sim, t, y, sim->ny);
}

/* The state at t <= tn as a step from the last step's start ending exactly
 * at t (at tn: the step's end itself). */
static void exact_state(struct cvt_sim *sim, double t, double *y)
{
	if (t == sim->tn)
		memcpy(y, cvt_integrator_state(sim->it), (size_t)sim->ny * sizeof *y);
	else
		cvt_integrator_state_exact(sim->it, t, y, sim->ny);
}

/* The point at (t, y) of the kind asked, made once per emit_samples. */
static const struct cvt_point *memo_point(struct cvt_sim *sim, double t, const double *y, int motion)
{
	enum { SLOTS = sizeof sim->memo / sizeof sim->memo[0] };
	size_t bytes = (size_t)sim->model.nmotion * sizeof *y; /* all a point without ledger reads */
	for (int k = 0; k < sim->nmemo; k++)
		if (sim->memo[k].t == t && sim->memo[k].motion == motion && !memcmp(sim->memo[k].y, y, bytes))
			return &sim->memo[k].pt;
	struct point_memo *mk = &sim->memo[sim->nmemo < SLOTS ? sim->nmemo++ : SLOTS - 1];
	mk->t = t;
	mk->motion = motion;
	memcpy(mk->y, y, bytes);
	if (motion)
		cvt_model_motion_point(&sim->model, t, y, &mk->pt);
	else
		cvt_model_point(&sim->model, t, y, 0, 0, &mk->pt);
	return &mk->pt;
}

/* The value of a peak tracker's quantity at (t, y): from the motion point
 * where it holds the quantity (a state, a speed, T_s: the same formulas as
 * the full point's, so the same value at a fraction of the cost), else
 * from the full point (the motion point leaves the rest NAN). */
static double peak_value(struct cvt_sim *sim, const struct sampler *s, double t, const double *y)
{
	double v = s->get(memo_point(sim, t, y, 1));
	return isnan(v) ? s->get(memo_point(sim, t, y, 0)) : v;
}

/* d/dt of the quantity g along the solution at (t, y), y' = f: a forward
 * difference along the flow (g smooth within a segment; a relative error
 * of ~1e-6 is plenty for a screen). */
static double peak_rate(struct cvt_sim *sim, const struct sampler *s, double t, const double *y,
			const double *f, double g, double h)
{
	double yp[CVT_MAX_STATES], d = 1e-6 * h;
	for (int k = 0; k < sim->model.nmotion; k++)
		yp[k] = y[k] + d * f[k];
	return (peak_value(sim, s, t + d, yp) - g) / d;
}

static double cubic(const double *c, double u)
{
	return ((c[3] * u + c[2]) * u + c[1]) * u + c[0];
}

/*
 * Prepares a tracker's screen of the last step [ta, tb]: the cubic H
 * through the quantity's values and rates at both ends, and its maximum
 * and range there. Its error on a smooth quantity is (w h)^4 / 384 of the
 * amplitude for a mode of frequency w, under 1/4 of H's range on the step
 * for w h < 3 (the integrator keeps w h well below that), so the crude
 * margin is a quarter of the range; where that does not rule the step out,
 * the error is measured at the midpoint against the integrator's own
 * continuous extension and the margin becomes 4 times it plus that
 * extension's error.
 */
static void screen_step(struct cvt_sim *sim, struct sampler *s)
{
	struct screen *sc = &s->scr;
	double prev_tb = sc->tb;
	sc->ta = cvt_integrator_step_start(sim->it);
	sc->tb = sim->tn;
	sc->h = sc->tb - sc->ta;
	sc->usable = sc->h > 0 && !sim->restart_pending;
	if (!sc->usable) {
		sc->segment = -1;
		return;
	}
	int ta_was_tb = prev_tb == sc->ta;
	const double *yb = cvt_integrator_state(sim->it);
	double ga, da;
	if (sc->segment == sim->segments && ta_was_tb) {
		/* the previous step's end, in the same segment */
		ga = sc->gb;
		da = sc->db;
	} else {
		const double *ya = cvt_integrator_start_state(sim->it);
		ga = peak_value(sim, s, sc->ta, ya);
		da = peak_rate(sim, s, sc->ta, ya, cvt_integrator_start_derivative(sim->it), ga, sc->h);
	}
	double gb = peak_value(sim, s, sc->tb, yb);
	double db = peak_rate(sim, s, sc->tb, yb, cvt_integrator_derivative(sim->it), gb, sc->h);
	sc->segment = sim->segments;
	sc->gb = gb;
	sc->db = db;
	da *= sc->h;
	db *= sc->h;
	double hi, lo;
	cvt_hermite_cubic(ga, da, gb, db, sc->c, &lo, &hi);
	if (!isfinite(hi) || !isfinite(lo)) {
		sc->usable = 0;
		return;
	}
	sc->hi = hi;
	sc->crude = 0.25 * (hi - lo) + 1e-9 * fmax(fabs(hi), fabs(lo));
	sc->margin = NAN;
}

/* The margin after the midpoint check (once per step). */
static double screen_margin(struct cvt_sim *sim, struct sampler *s)
{
	struct screen *sc = &s->scr;
	if (isnan(sc->margin)) {
		double y[CVT_MAX_STATES], tm = sc->ta + 0.5 * sc->h;
		cvt_integrator_state_fast(sim->it, tm, y, sim->model.nmotion);
		double g = peak_value(sim, s, tm, y), scale = fmax(fabs(g), fabs(sc->c[0]));
		/* the extension's own error: ~1e-5 of the floors at the default
		 * rtol (integrator.h); 1e-4 of the value covers it */
		sc->margin = 4 * fabs(cubic(sc->c, 0.5) - g) + 1e-4 * scale + 1e-12;
		if (!isfinite(sc->margin))
			sc->usable = 0;
	}
	return sc->margin;
}

/* The screen of the last step, made once per step. */
static struct screen *screen_of_step(struct cvt_sim *sim, struct sampler *s)
{
	struct screen *sc = &s->scr;
	if (sc->tb != sim->tn || sc->ta != cvt_integrator_step_start(sim->it) || sc->segment != sim->segments)
		screen_step(sim, s);
	return sc;
}

/* The time a grid time ts is read at: inside the segment's last step. */
static double read_time(const struct cvt_sim *sim, double ts)
{
	return ts < sim->t_seg ? sim->t_seg : ts > sim->tn ? sim->tn : ts;
}

/* The motion states at t inside the last step from the cubic through the
 * step's end values and rates, no evaluation (CVT_SAMPLE_CUBIC; doc/MODEL.md
 * "Scoring against a measured log"). */
static void hermite_state(struct cvt_sim *sim, double t, double *y)
{
	/* a log row every few ms reads ~5 times a step: the cubic's power
	 * form once a step, then 3 multiply-adds a state (the Hermite basis
	 * each time was ~4 % of what --log adds to a run, tests/bench-logs.sh) */
	double ta = cvt_integrator_step_start(sim->it);
	int n = sim->model.nmotion;
	if (sim->cubic.tb != sim->tn || sim->cubic.ta != ta || sim->cubic.segment != sim->segments) {
		double h = sim->tn - ta;
		const double *ya = cvt_integrator_start_state(sim->it), *yb = cvt_integrator_state(sim->it);
		const double *fa = cvt_integrator_start_derivative(sim->it), *fb = cvt_integrator_derivative(sim->it);
		for (int j = 0; j < n; j++) {
			double d = yb[j] - ya[j], ha = h * fa[j], hb = h * fb[j];
			sim->cubic.c[0][j] = ya[j];
			sim->cubic.c[1][j] = ha;
			sim->cubic.c[2][j] = 3 * d - 2 * ha - hb;
			sim->cubic.c[3][j] = ha + hb - 2 * d;
		}
		sim->cubic.ta = ta;
		sim->cubic.tb = sim->tn;
		sim->cubic.h = h;
		sim->cubic.segment = sim->segments;
	}
	double u = sim->cubic.h > 0 ? (t - ta) / sim->cubic.h : 1;
	/* the motion states only: a light point reads no others (as
	 * cvt_integrator_state_fast leaves them) */
	for (int j = 0; j < n; j++)
		y[j] = ((sim->cubic.c[3][j] * u + sim->cubic.c[2][j]) * u + sim->cubic.c[1][j]) * u + sim->cubic.c[0][j];
}

/* The point at grid time ts, as a sampler with flags gets it. */
static void sample_point(struct cvt_sim *sim, double ts, unsigned flags, double tol, struct cvt_point *pt)
{
	double y[CVT_MAX_STATES], te = read_time(sim, ts);
	int light = (flags & (CVT_SAMPLE_LIGHT | CVT_SAMPLE_MOTION | CVT_SAMPLE_CUBIC)) != 0;
	if (te != sim->tn && !sim->restart_pending && fabs(te - sim->model.p.t_end) <= tol)
		/* where a headless run ends: as it does, from a step ending
		 * there (the workbench runs on past it) */
		exact_state(sim, te, y);
	else if ((flags & CVT_SAMPLE_CUBIC) && !sim->restart_pending && te != sim->tn)
		hermite_state(sim, te, y);
	else if (light && !sim->restart_pending && te != sim->tn)
		/* light samplers (the summary's 1 ms grid) read the method's own
		 * 7th-order extension: 3 extra evaluations a step instead of the
		 * refined reading's ~40 (the scooter's launch: 35153 -> 8895 rhs
		 * evaluations); test_reference holds at its tolerances */
		cvt_integrator_state_fast(sim->it, te, y, sim->model.nmotion);
	else
		state_at_n(sim, te, y, light ? sim->model.nmotion : sim->ny);
	if (flags & CVT_SAMPLE_MOTION)
		cvt_model_motion_point(&sim->model, te, y, pt);
	else
		cvt_model_point(&sim->model, te, y, !light, (flags & CVT_SAMPLE_GEOMETRY) != 0, pt);
	pt->t = ts;
}

/* A tracker's exact value at grid point k; best, best_t: the largest so
 * far and its (first) time. */
static void peak_exact(struct cvt_sim *sim, struct sampler *s, long k, double tol, double *best,
		       double *best_t)
{
	struct cvt_point pt;
	double ts = (double)k * s->every;
	sample_point(sim, ts, s->flags, tol, &pt);
	double v = s->get(&pt);
	s->peak->exact++;
	if (v > *best || (v == *best && ts < *best_t)) {
		*best = v;
		*best_t = ts;
	}
}

/*
 * A tracker's grid points [first, end), all in the last step, once its
 * peak is known: only the largest value matters, so the candidate with the
 * largest bound goes first, and the others only where the bound reaches
 * what it found. The result is the sampler's: the largest value, at the
 * first time it is reached.
 */
static void track_batch(struct cvt_sim *sim, struct sampler *s, long first, long end, double tol)
{
	struct screen *sc = screen_of_step(sim, s);
	struct cvt_peak *pk = s->peak;
	double margin = sc->hi + sc->crude < pk->value ? INFINITY : screen_margin(sim, s);
	if (margin == INFINITY || !sc->usable) {
		if (sc->usable) {
			pk->screened += end - first;
			return;
		}
		double best = pk->value, best_t = pk->t;
		for (long k = first; k < end; k++)
			peak_exact(sim, s, k, tol, &best, &best_t);
		if (best > pk->value) {
			pk->value = best;
			pk->t = best_t;
		}
		return;
	}
	long top = -1;
	double top_bound = -INFINITY;
	for (long k = first; k < end; k++) {
		double b = cubic(sc->c, (read_time(sim, (double)k * s->every) - sc->ta) / sc->h) + margin;
		if (b >= pk->value && b > top_bound) {
			top = k;
			top_bound = b;
		}
	}
	if (top < 0) {
		pk->screened += end - first;
		return;
	}
	double best = -INFINITY, best_t = INFINITY;
	peak_exact(sim, s, top, tol, &best, &best_t);
	double bar = best > pk->value ? best : pk->value;
	for (long k = first; k < end; k++) {
		if (k == top)
			continue;
		double b = cubic(sc->c, (read_time(sim, (double)k * s->every) - sc->ta) / sc->h) + margin;
		if (b >= bar)
			peak_exact(sim, s, k, tol, &best, &best_t);
		else
			pk->screened++;
	}
	if (best > pk->value) {
		pk->value = best;
		pk->t = best_t;
	}
}

/* A reach tracker's share of the last step up to limit (where the run's
 * end or a stop cuts the step): the cubic's largest value there, or the
 * value at limit where the step has no usable cubic. */
static void track_reach(struct cvt_sim *sim, struct sampler *s, double limit)
{
	struct cvt_peak *pk = s->peak;
	double v = NAN;
	if (!sim->restart_pending && sim->tn > cvt_integrator_step_start(sim->it)) {
		struct screen *sc = screen_of_step(sim, s);
		if (sc->usable)
			v = cvt_cubic_max(sc->c, fmin(fmax((read_time(sim, limit) - sc->ta) / sc->h, 0), 1));
	}
	if (isnan(v)) {
		double y[CVT_MAX_STATES], te = sim->restart_pending ? sim->t : read_time(sim, limit);
		state_at_n(sim, te, y, sim->model.nmotion);
		v = peak_value(sim, s, te, y);
	}
	if (v > pk->value) {
		pk->value = v;
		pk->t = limit;
	}
}

/* A gated sampler's answer for the current step, asked once a step with
 * the motion point at the step's end (a copy of the state: no reading). */
static int gate_open(struct cvt_sim *sim, struct sampler *s, double tol)
{
	double end = sim->restart_pending ? sim->t : sim->tn;
	if (s->gate_tn != end) {
		struct cvt_point pt;
		sample_point(sim, end, CVT_SAMPLE_MOTION, tol, &pt);
		s->gate_tn = end;
		s->gate_open = s->gate(s->ctx, &pt);
	}
	return s->gate_open;
}

/* Delivers every sample before `limit` (or at it, when inclusive). */
static void emit_samples(struct cvt_sim *sim, double limit, int inclusive)
{
	double tol = time_tol(limit);
	sim->nmemo = 0;
	for (int k = 0; k < sim->nsamplers; k++) {
		struct sampler *s = &sim->samplers[k];
		if (s->reach) {
			track_reach(sim, s, limit);
			continue;
		}
		if (s->peak && !sim->restart_pending && s->peak->value > -INFINITY) {
			/* the grid points up to limit all lie in the last step */
			long first = s->k, end = (long)ceil((limit - tol) / s->every);
			if (inclusive) {
				while ((double)end * s->every <= limit + tol)
					end++;
				while (end > first && (double)(end - 1) * s->every > limit + tol)
					end--;
			} else {
				while ((double)end * s->every < limit - tol)
					end++;
				while (end > first && (double)(end - 1) * s->every >= limit - tol)
					end--;
			}
			if (end > first)
				track_batch(sim, s, first, end, tol);
			if (end > s->k)
				s->k = end;
			continue;
		}
		if (s->gate && !gate_open(sim, s, tol)) {
			/* not wanted: the grid moves on unread */
			while (inclusive ? sample_time(s, s->k) <= limit + tol
					 : sample_time(s, s->k) < limit - tol)
				s->k++;
			continue;
		}
		for (;;) {
			double ts = sample_time(s, s->k);
			if (inclusive ? ts > limit + tol : ts >= limit - tol)
				break;
			if (s->peak) {
				double best = s->peak->value, best_t = s->peak->t;
				peak_exact(sim, s, s->k, tol, &best, &best_t);
				if (best > s->peak->value) {
					s->peak->value = best;
					s->peak->t = best_t;
				}
			} else {
				struct cvt_point pt;
				/* a grid time that is the end in all but rounding
				 * (0.3 * 3 for t_end 0.9) is the end: one row there,
				 * at its exact time */
				if (inclusive && fabs(ts - limit) <= tol)
					ts = limit;
				sample_point(sim, ts, s->flags, tol, &pt);
				s->fn(s->ctx, &pt);
			}
			s->k++;
		}
	}
}

/* The segment ended at an event: the model switches its modes. */
static void apply_events(struct cvt_sim *sim)
{
	if (sim->nroots)
		cvt_model_apply_events(&sim->model, sim->t, sim->ycur, sim->switch_events);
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
		emit_samples(sim, model_stop < limit ? model_stop : limit, 0);
		if (model_stop <= sim->tn && model_stop <= target) {
			/* passed (or reached) a hard stop: the new segment starts
			 * there; an event found beyond it will be found again */
			int at_event = sim->switch_pending && sim->tn == model_stop;
			exact_state(sim, model_stop, sim->ycur);
			sim->t = model_stop;
			sim->switch_pending = 0;
			if (at_event)
				apply_events(sim);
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
				exact_state(sim, target, sim->ycur);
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
		sim->tn = cvt_integrator_time(sim->it);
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
	emit_samples(sim, sim->t, 1);
}

/* The state at the current time becomes the start of a new segment. */
static void begin_change(struct cvt_sim *sim)
{
	if (sim->switch_pending && sim->t == sim->tn && !sim->restart_pending) {
		/* a command exactly at a switch: take the switch's modes first */
		sim->switch_pending = 0;
		exact_state(sim, sim->t, sim->ycur);
		sim->restart_pending = 1;
		apply_events(sim);
	}
	sim->switch_pending = 0;
	if (!sim->restart_pending) {
		exact_state(sim, sim->t, sim->ycur);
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
	state_at(sim, sim->t, y);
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
	state_at(sim, sim->t, y);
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
	state_at(sim, sim->t, y);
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
		state_at(sim, sim->t, y);
	else
		exact_state(sim, sim->t, y);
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
