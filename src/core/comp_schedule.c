/*
 * Ratio law: the schedule (doc/MODEL.md "Ratio schedule and belt geometry"). No state: i(t) is the
 * schedule's line; its kinks are hard stops, where the line is re-anchored
 * to hold the target exactly. Within a segment the rate is the slope locked
 * at the segment's start, so the segment stays analytic up to its end.
 */
#include "cvtbench/core/components.h"

#include <math.h>

/* its private block: the line, and the slope locked for the segment */
struct schedule {
	struct cvt_schedule sched;
	double slope; /* di/dt of the segment's line */
};

static struct schedule *priv(struct cvt_model *m)
{
	return cvt_law_private(m);
}

static const struct schedule *cpriv(const struct cvt_model *m)
{
	return cvt_law_private_c(m);
}

static void setup(struct cvt_model *m, const struct cvt_slots *s)
{
	(void)s;
	const struct cvt_params *p = &m->p;
	cvt_schedule_init(&priv(m)->sched, 0, p->ratio0, p->rate, CVT_TARGET_MAX, p->ratio_max);
}

/* The segment's line: past the kink too, so that a step that runs past it
 * (stops never shorten steps, sim.c) sees an analytic right-hand side; the
 * kink's stop re-anchors the schedule at the target. */
static double ratio(const struct cvt_model *m, double t, const double *y)
{
	(void)y;
	const struct cvt_schedule *sc = &cpriv(m)->sched;
	double slope = cpriv(m)->slope;
	return slope == 0 ? cvt_schedule_ratio(sc, t) : sc->i0 + slope * (t - sc->t0);
}

static double rate(const struct cvt_model *m, double t, const double *y)
{
	(void)t;
	(void)y;
	return cpriv(m)->slope;
}

static double next_kink(const struct cvt_model *m, double t)
{
	(void)t;
	return cvt_schedule_kink(&cpriv(m)->sched);
}

static double next_stop(const struct cvt_model *m, const struct cvt_slots *s, double t)
{
	(void)s;
	return next_kink(m, t);
}

static double target(const struct cvt_model *m, double t)
{
	(void)t;
	return cpriv(m)->sched.target;
}

static void lock_slope(struct cvt_model *m, double t)
{
	struct schedule *sp = priv(m);
	sp->slope = cvt_schedule_ratio_rate(&sp->sched, t);
}

static void lock(struct cvt_model *m, const struct cvt_slots *s, double t, const double *y)
{
	(void)s;
	(void)y;
	lock_slope(m, t);
}

static void begin_segment(struct cvt_model *m, const struct cvt_slots *s, double t, const double *y,
			  int *dir)
{
	(void)s;
	(void)y;
	(void)dir;
	lock_slope(m, t);
}

static void at_stop(struct cvt_model *m, const struct cvt_slots *s, double t, double *y)
{
	(void)s;
	(void)y;
	struct cvt_schedule *sc = &priv(m)->sched;
	/* the ratio has arrived: hold it exactly */
	cvt_schedule_init(sc, t, sc->target, sc->rate, sc->kind, sc->target);
	lock_slope(m, t);
}

static void kinematics(const struct cvt_model *m, const struct cvt_slots *s, double t,
		       const double *y, struct cvt_quantities *q)
{
	(void)s;
	q->i = ratio(m, t, y);
	q->di = cpriv(m)->slope;
	q->has_var = 0;
}

static void params_changed(struct cvt_model *m, const struct cvt_slots *s, const struct cvt_params *prev,
			   double t, int at_start)
{
	(void)s;
	const struct cvt_params *next = &m->p;
	struct cvt_schedule *sc = &priv(m)->sched;
	if (next->rate != prev->rate)
		cvt_schedule_set_rate(sc, t, next->rate);
	if ((sc->kind == CVT_TARGET_MAX && next->ratio_max != prev->ratio_max) ||
	    (sc->kind == CVT_TARGET_MIN && next->ratio_min != prev->ratio_min))
		cvt_schedule_retarget(sc, t, sc->kind,
				      sc->kind == CVT_TARGET_MAX ? next->ratio_max : next->ratio_min);
	if (at_start) {
		/* the schedule starts again from the new ratio0 */
		enum cvt_target kind = sc->kind;
		double tg = kind == CVT_TARGET_MAX ? next->ratio_max :
			    kind == CVT_TARGET_MIN ? next->ratio_min : sc->target;
		cvt_schedule_init(sc, 0, next->ratio0, next->rate, kind,
				  kind == CVT_TARGET_VALUE && tg == prev->ratio0 ? next->ratio0 : tg);
	}
	lock_slope(m, t);
}

static int command(struct cvt_model *m, double t, const double *y, enum cvt_ratio_command cmd,
		   double value, struct cvt_error *err)
{
	(void)y;
	enum cvt_target kind = CVT_TARGET_VALUE;
	double tg = value;
	switch (cmd) {
	case CVT_ACCELERATE:
		kind = CVT_TARGET_MAX;
		tg = m->p.ratio_max;
		break;
	case CVT_DECELERATE:
		kind = CVT_TARGET_MIN;
		tg = m->p.ratio_min;
		break;
	case CVT_HOLD:
		tg = cvt_schedule_ratio(&priv(m)->sched, t);
		break;
	case CVT_RATIO:
		if (cvt_params_check_ratio(&m->p, value, err))
			return -1;
		break;
	}
	cvt_schedule_retarget(&priv(m)->sched, t, kind, tg);
	lock_slope(m, t);
	return 0;
}

static int check(const struct cvt_model *m, const struct cvt_params *next, double t, const double *y,
		 int at_start, const char *what, struct cvt_error *err)
{
	if (!at_start && (next->a != m->p.a || next->L != m->p.L)) {
		/* the ratio may lie outside a range narrowed earlier */
		struct cvt_geometry g;
		if (cvt_geometry_solve(next->a, next->L, ratio(m, t, y), &g, err))
			return cvt_error_prefix(err, "%s", what);
	}
	const struct cvt_schedule *sc = &cpriv(m)->sched;
	if (sc->kind == CVT_TARGET_VALUE && cvt_params_check_ratio(next, sc->target, err))
		return cvt_error_prefix(err, "%s leaves the ratio target outside the range", what);
	return 0;
}

const struct cvt_component cvt_comp_schedule = {
	.name = "schedule",
	.private_size = sizeof(struct schedule),
	.setup = setup,
	.lock = lock,
	.begin_segment = begin_segment,
	.next_stop = next_stop,
	.at_stop = at_stop,
	.kinematics = kinematics,
	.params_changed = params_changed,
};

const struct cvt_ratio_law cvt_ratio_schedule = {
	.component = &cvt_comp_schedule,
	.ratio = ratio,
	.rate = rate,
	.next_kink = next_kink,
	.target = target,
	.command = command,
	.check = check,
};
