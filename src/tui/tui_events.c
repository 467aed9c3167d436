/*
 * The model's events in the event log (marked on the charts): what the
 * model itself says, never a list kept here. Two sources:
 *   - each component's mode in words (struct cvt_component.mode_text): a
 *     new text between two step ends is a mode switch, logged with the
 *     time and values where it happened. A mode switches only where a
 *     step ends (an event's located root, a stop, a command), and the sim
 *     shows the new modes from the step after it, so the switch is at the
 *     step end seen before (the values there are those of the switch);
 *   - the run's located milestones the summary also reports: the clutch's
 *     first torque and its release (the engaging coupling's state row at
 *     a step end, as the summary's engage_rpm and t_lockup take them),
 *     50 km/h and 100 m reached (crossings between samples, as t_0_50 and
 *     t_100m).
 * So a component a helper adds with a mode_text shows here with no change.
 */
#include "tui_impl.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#define RPM_PER_RAD_S (60 / (2 * 3.14159265358979323846))

void tui_watch_reset(struct cvt_tui *t)
{
	memset(&t->watch, 0, sizeof t->watch);
	t->watch.clutch = -2;
	t->watch.sim = t->sim;
}

/* "at 6190 rpm, 23.4 km/h": the engine speed and the road speed there */
static void values_text(char *buf, size_t size, double rpm, double kmh)
{
	snprintf(buf, size, "at %.0f rpm, %.1f km/h", rpm, kmh);
}

static void model_event(struct cvt_tui *t, double when, const char *fmt, const char *what,
			double rpm, double kmh)
{
	char vals[64], text[256];
	values_text(vals, sizeof vals, rpm, kmh);
	snprintf(text, sizeof text, fmt, what, vals);
	/* the log and the marks only: the message line keeps the answer to
	 * what the user did (a key's answer would be gone a frame later) */
	tui_event_add(t, when, "model", 1, text);
	t->dirty = 1;
}

/* Asked at every step end (cvt_sim_gate_sampler); never wants samples. */
static int event_gate(void *ctx, const struct cvt_point *end)
{
	struct cvt_tui *t = ctx;
	struct tui_watch *w = &t->watch;
	if (w->sim != t->sim)
		return 0;
	const struct cvt_model *m = cvt_sim_model(t->sim);
	double rpm = end->y[CVT_Y_WF] * RPM_PER_RAD_S, kmh = end->v * 3.6;
	int n = m->ncomp < CVT_MAX_COMPONENTS ? m->ncomp : CVT_MAX_COMPONENTS;
	for (int k = 0; k < n; k++) {
		const char *now = m->comp[k]->mode_text ? m->comp[k]->mode_text(m, &m->slots[k]) : NULL;
		char cur[sizeof w->mode[0]];
		snprintf(cur, sizeof cur, "%s", now ? now : "");
		if (w->seen && strcmp(cur, w->mode[k])) {
			if (cur[0])
				model_event(t, w->t, "%s %s", cur, w->rpm, w->kmh);
			else
				model_event(t, w->t, "%s ended %s", w->mode[k], w->rpm, w->kmh);
		}
		memcpy(w->mode[k], cur, sizeof cur);
	}
	double clutch;
	tui_engagement(t, end, &clutch, NULL, NULL);
	if (clutch >= 0) { /* NAN: no clutch */
		/* with clutch primary the belt on the primary is the clutch
		 * (doc/MODEL.md "Belt slip and primary engagement") */
		int belt = cvt_sim_params(t->sim)->clutch == CVT_CLUTCH_PRIMARY;
		if (clutch >= 1 && w->clutch == 0)
			model_event(t, end->t, "%s %s", belt ? "belt clamped (first torque)" : "clutch engaged (first torque)",
				    rpm, kmh);
		else if (clutch == 0 && w->clutch >= 1)
			model_event(t, end->t, "%s %s", belt ? "belt free (no clamp)" : "clutch released (no torque)", rpm,
				    kmh);
		w->clutch = (int)clutch;
	}
	w->seen = 1;
	w->t = end->t;
	w->rpm = rpm;
	w->kmh = kmh;
	return 0;
}

/* The time a linear crossing of level between (t0, a) and (t1, b). */
static double crossing(double t0, double a, double t1, double b, double level)
{
	return b == a ? t1 : t0 + (level - a) / (b - a) * (t1 - t0);
}

void tui_watch_sample(struct cvt_tui *t, const struct cvt_point *pt)
{
	struct tui_watch *w = &t->watch;
	if (w->sim != t->sim)
		return;
	double kmh = pt->v * 3.6, x = pt->y[CVT_Y_X], rpm = pt->y[CVT_Y_WF] * RPM_PER_RAD_S;
	if (w->sampled && pt->t > w->st) {
		if (!w->v50 && w->skmh < 50 && kmh >= 50) {
			w->v50 = 1;
			double tc = crossing(w->st, w->skmh, pt->t, kmh, 50);
			model_event(t, tc, "%s %s", "50 km/h reached",
				    w->srpm + (rpm - w->srpm) * (tc - w->st) / (pt->t - w->st), 50);
		}
		if (!w->x100 && w->sx < 100 && x >= 100) {
			w->x100 = 1;
			double tc = crossing(w->st, w->sx, pt->t, x, 100);
			double u = (tc - w->st) / (pt->t - w->st);
			model_event(t, tc, "%s %s", "100 m reached", w->srpm + (rpm - w->srpm) * u,
				    w->skmh + (kmh - w->skmh) * u);
		}
	}
	w->sampled = 1;
	w->st = pt->t;
	w->skmh = kmh;
	w->sx = x;
	w->srpm = rpm;
}

int tui_watch_attach(struct cvt_tui *t, struct cvt_sim *sim, struct cvt_error *err)
{
	/* one grid point at t = 0, then none: only its gate matters */
	if (cvt_sim_add_sampler(sim, 1e9, CVT_SAMPLE_MOTION, NULL, t, err))
		return -1;
	return cvt_sim_gate_sampler(sim, event_gate, err);
}
