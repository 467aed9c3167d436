#include "cvtbench/core/schedule.h"

#include <math.h>

void cvt_schedule_init(struct cvt_schedule *s, double t0, double i0, double rate,
		       enum cvt_target kind, double target)
{
	s->t0 = t0;
	s->i0 = i0;
	s->rate = rate;
	s->kind = kind;
	s->target = target;
}

double cvt_schedule_kink(const struct cvt_schedule *s)
{
	if (s->target == s->i0)
		return INFINITY;
	return s->t0 + fabs(s->target - s->i0) / s->rate;
}

double cvt_schedule_ratio(const struct cvt_schedule *s, double t)
{
	if (s->target == s->i0 || t >= cvt_schedule_kink(s))
		return s->target;
	double dir = s->target > s->i0 ? 1 : -1;
	return s->i0 + dir * s->rate * (t - s->t0);
}

double cvt_schedule_ratio_rate(const struct cvt_schedule *s, double t)
{
	if (s->target == s->i0 || t >= cvt_schedule_kink(s))
		return 0;
	return s->target > s->i0 ? s->rate : -s->rate;
}

void cvt_schedule_retarget(struct cvt_schedule *s, double t, enum cvt_target kind,
			   double target)
{
	s->i0 = cvt_schedule_ratio(s, t);
	s->t0 = t;
	s->kind = kind;
	s->target = target;
}

void cvt_schedule_set_rate(struct cvt_schedule *s, double t, double rate)
{
	s->i0 = cvt_schedule_ratio(s, t);
	s->t0 = t;
	s->rate = rate;
}
