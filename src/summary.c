#include "cvtbench/summary.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#define PI 3.14159265358979323846

void cvt_summary_init(struct cvt_summary *s)
{
	memset(s, 0, sizeof *s);
	s->peak_torque = s->peak_twist = -INFINITY;
}

static void on_sample(void *ctx, const struct cvt_point *pt)
{
	struct cvt_summary *s = ctx;
	if (pt->T_s > s->peak_torque) {
		s->peak_torque = pt->T_s;
		s->t_peak_torque = pt->t;
	}
	if (pt->y[CVT_Y_TWIST] > s->peak_twist) {
		s->peak_twist = pt->y[CVT_Y_TWIST];
		s->t_peak_twist = pt->t;
	}
	s->samples++;
}

int cvt_summary_attach(struct cvt_summary *s, struct cvt_sim *sim, struct cvt_error *err)
{
	return cvt_sim_add_sampler(sim, CVT_SUMMARY_GRID, 0, on_sample, s, err);
}

void cvt_summary_finish(struct cvt_summary *s, struct cvt_sim *sim)
{
	struct cvt_point pt;
	cvt_sim_point(sim, &pt);
	s->final_speed_kmh = pt.v * 3.6;
	s->final_primary_rpm = pt.y[CVT_Y_WF] * 60 / (2 * PI);
	s->final_torque = pt.T_s;
	s->distance = pt.y[CVT_Y_X];
	s->energy_residual = cvt_sim_energy_residual(sim);
	s->steps = cvt_sim_steps(sim);
	s->rhs_evals = cvt_sim_rhs_evals(sim);
}

#define KEY(n, u, h, field) { #n, u, h, 0, get_##field }
#define GETTER(field) \
	static double get_##field(const struct cvt_summary *s) { return (double)s->field; }
GETTER(peak_torque)
GETTER(t_peak_torque)
GETTER(peak_twist)
GETTER(t_peak_twist)
GETTER(final_speed_kmh)
GETTER(final_primary_rpm)
GETTER(final_torque)
GETTER(distance)
GETTER(energy_residual)
GETTER(steps)
GETTER(rhs_evals)

/* MODEL.md section 8's keys, in its order. */
static const struct cvt_summary_key keys[] = {
	KEY(peak_torque, "N*m", "largest wheel-shaft torque T_s on the 1 ms grid", peak_torque),
	KEY(t_peak_torque, "s", "time of peak_torque (first, if repeated)", t_peak_torque),
	KEY(peak_twist, "rad", "largest twist on the 1 ms grid", peak_twist),
	KEY(t_peak_twist, "s", "time of peak_twist", t_peak_twist),
	KEY(final_speed_kmh, "km/h", "vehicle velocity at the end", final_speed_kmh),
	KEY(final_primary_rpm, "rpm", "primary speed at the end", final_primary_rpm),
	KEY(final_torque, "N*m", "T_s at the end", final_torque),
	KEY(distance, "m", "distance travelled", distance),
	KEY(energy_residual, "-", "relative error of the energy balance", energy_residual),
	{ "steps", "-", "CVODE steps over all restarts", 1, get_steps },
	{ "rhs_evals", "-", "right-hand-side evaluations", 1, get_rhs_evals },
};

#define NKEYS (sizeof keys / sizeof keys[0])

const struct cvt_summary_key *cvt_summary_keys(size_t *n)
{
	if (n)
		*n = NKEYS;
	return keys;
}

const struct cvt_summary_key *cvt_summary_find(const char *name)
{
	for (size_t k = 0; k < NKEYS; k++)
		if (!strcmp(keys[k].name, name))
			return &keys[k];
	return NULL;
}

size_t cvt_summary_format(const struct cvt_summary *s, char *buf, size_t size)
{
	size_t used = 0;
	for (size_t k = 0; k < NKEYS; k++) {
		double v = keys[k].get(s);
		int n = keys[k].is_count ? snprintf(buf + used, size > used ? size - used : 0,
						    "%s=%ld\n", keys[k].name, (long)v)
					 : snprintf(buf + used, size > used ? size - used : 0,
						    "%s=%.10g\n", keys[k].name, v);
		if (n > 0)
			used += (size_t)n;
	}
	return used;
}
