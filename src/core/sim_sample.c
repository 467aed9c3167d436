/*
 * The simulator's samplers (sim.h): fixed-grid and given-time samplers,
 * peak trackers screened step by step, and reach trackers, all read from
 * the integrator's steps as the simulator advances (sim.c calls
 * cvt_sim_emit_samples once a step). Points are made only where a sampler
 * needs them, once per step (the memo).
 */
#include "sim_impl.h"
#include "cvtbench/core/numfmt.h"

#include <math.h>
#include <string.h>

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

void cvt_sim_state_at(struct cvt_sim *sim, double t, double *y)
{
	state_at_n(sim, t, y, sim->ny);
}

/* The state at t <= tn as a step from the last step's start ending exactly
 * at t (at tn: the step's end itself). */
void cvt_sim_exact_state(struct cvt_sim *sim, double t, double *y)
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
		cvt_sim_exact_state(sim, te, y);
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

/* A new segment's start, in its modes: the gates see that end again (a
 * located event's root, where the step before it ended in the modes
 * before: the clutch's engagement and lock are read there, not at the end
 * of the segment's first step, 1e-6 s on) */
void cvt_sim_gates_at_restart(struct cvt_sim *sim)
{
	struct cvt_point pt;
	int made = 0;
	for (int k = 0; k < sim->nsamplers; k++) {
		struct sampler *s = &sim->samplers[k];
		if (!s->gate)
			continue;
		if (!made++)
			cvt_model_motion_point(&sim->model, sim->t, sim->ycur, &pt);
		s->gate_tn = sim->t;
		s->gate_open = s->gate(s->ctx, &pt);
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
void cvt_sim_emit_samples(struct cvt_sim *sim, double limit, int inclusive)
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
