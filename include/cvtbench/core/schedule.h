/*
 * Ratio schedule (doc/MODEL.md "Ratio schedule and belt geometry"): i
 * moves linearly at rate s toward a target and stays there. Every change re-anchors the line at the current
 * time, so i(t) is continuous; the kinks are where the integrator must stop.
 */
#ifndef CVTBENCH_SCHEDULE_H
#define CVTBENCH_SCHEDULE_H

enum cvt_target {
	CVT_TARGET_MAX,   /* accelerate: follows ratio_max */
	CVT_TARGET_MIN,   /* decelerate: follows ratio_min */
	CVT_TARGET_VALUE, /* ratio X, hold */
};

struct cvt_schedule {
	double t0, i0;    /* anchor: i(t0) = i0 */
	double rate;      /* s > 0, 1/s */
	double target;
	enum cvt_target kind;
};

void cvt_schedule_init(struct cvt_schedule *s, double t0, double i0,
		       double rate, enum cvt_target kind, double target);
double cvt_schedule_ratio(const struct cvt_schedule *s, double t);
/* di/dt on the open interval after t (right derivative). */
double cvt_schedule_ratio_rate(const struct cvt_schedule *s, double t);
/* Time the ratio reaches its target; +inf when it already has. */
double cvt_schedule_kink(const struct cvt_schedule *s);
/* New target from time t on (ratio continuous). */
void cvt_schedule_retarget(struct cvt_schedule *s, double t,
			   enum cvt_target kind, double target);
/* New rate from time t on (ratio continuous). */
void cvt_schedule_set_rate(struct cvt_schedule *s, double t, double rate);

#endif
