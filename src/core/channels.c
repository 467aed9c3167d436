#include "cvtbench/core/channels.h"

#include <math.h>
#include <string.h>

#define PI 3.14159265358979323846
#define TO_RPM (60.0 / (2 * PI))

static double ch_t(const struct cvt_point *p) { return p->t; }
static double ch_ratio(const struct cvt_point *p) { return p->ratio; }
static double ch_ratio_rate(const struct cvt_point *p) { return p->ratio_rate; }
static double ch_delta(const struct cvt_point *p) { return p->geom.delta * 180 / PI; }
static double ch_rp(const struct cvt_point *p) { return p->geom.rp; }
static double ch_rs(const struct cvt_point *p) { return p->geom.rs; }
static double ch_rp_dot(const struct cvt_point *p) { return p->rp_dot; }
static double ch_rs_dot(const struct cvt_point *p) { return p->rs_dot; }
static double ch_vax_p(const struct cvt_point *p) { return p->vax_p; }
static double ch_vax_s(const struct cvt_point *p) { return p->vax_s; }
static double ch_n_p(const struct cvt_point *p) { return p->y[CVT_Y_WF] * TO_RPM; }
static double ch_n_s(const struct cvt_point *p) { return p->ratio * p->y[CVT_Y_WF] * TO_RPM; }
static double ch_v(const struct cvt_point *p) { return p->v * 3.6; }
static double ch_dist(const struct cvt_point *p) { return p->y[CVT_Y_X]; }
static double ch_twist(const struct cvt_point *p) { return p->y[CVT_Y_TWIST]; }
static double ch_twist_rate(const struct cvt_point *p) { return p->twist_rate; }
static double ch_torque(const struct cvt_point *p) { return p->T_s; }
static double ch_torque_p(const struct cvt_point *p) { return p->T_p; }
static double ch_torque_e(const struct cvt_point *p) { return p->T_e; }
static double ch_torque_load(const struct cvt_point *p) { return p->T_ex; }
static double ch_power_e(const struct cvt_point *p) { return p->T_e * p->y[CVT_Y_WF]; }
static double ch_power_wheel(const struct cvt_point *p) { return p->T_s * p->y[CVT_Y_WV]; }

static double var_or_nan(const struct cvt_point *p, double v) { return p->has_var ? v : NAN; }
static double ch_throttle(const struct cvt_point *p) { return p->throttle; }
static double ch_F_p(const struct cvt_point *p) { return var_or_nan(p, p->var.F_p); }
static double ch_F_p_target(const struct cvt_point *p) { return var_or_nan(p, p->var.F_p_target); }
static double ch_F_s(const struct cvt_point *p) { return var_or_nan(p, p->var.F_s); }
static double ch_x_p(const struct cvt_point *p) { return var_or_nan(p, p->var.x_p * 1e3); }
static double ch_x_s(const struct cvt_point *p) { return var_or_nan(p, p->var.x_s * 1e3); }
static double ch_r_roller(const struct cvt_point *p) { return var_or_nan(p, p->var.r_roller * 1e3); }
static double ch_belt_use(const struct cvt_point *p) { return var_or_nan(p, p->var.belt_use); }
static double ch_m_roller_eq(const struct cvt_point *p) { return var_or_nan(p, p->var.m_roller_eq * 1e3); }
static double ch_T_clutch(const struct cvt_point *p) { return p->T_2; }
static double ch_T_clutch_cap(const struct cvt_point *p) { return p->T_cc; }
static double ch_n_bell(const struct cvt_point *p) { return p->wb * TO_RPM; }
static double ch_clutch_state(const struct cvt_point *p) { return p->clutch_state; }

static int with_curve(const struct cvt_params *p) { return p->engine == CVT_ENGINE_CURVE; }
static int with_variator(const struct cvt_params *p) { return p->ratio_law == CVT_LAW_FORCES || p->belt_check; }
static int with_belt_check(const struct cvt_params *p) { return p->ratio_law == CVT_LAW_SCHEDULE && p->belt_check; }
static int with_clutch(const struct cvt_params *p) { return p->clutch; }

/* Order is doc/MODEL.md "Outputs"'s: it is the CSV column order. */
static const struct cvt_channel_info table[] = {
	{ "t", "s", "s", 1, 0, "simulation time", ch_t, NULL },
	{ "ratio", "-", "-", 1, 0, "speed ratio i = ws/wp = rp/rs", ch_ratio, NULL },
	{ "ratio_rate", "1/s", "1/s", 1, 0, "di/dt", ch_ratio_rate, NULL },
	{ "delta_deg", "deg", "deg", 1, 1, "belt inclination to the centre line", ch_delta, NULL },
	{ "rp", "m", "mm", 1e3, 1, "primary pulley pitch radius", ch_rp, NULL },
	{ "rs", "m", "mm", 1e3, 1, "secondary pulley pitch radius", ch_rs, NULL },
	{ "rp_dot", "m/s", "mm/s", 1e3, 1, "primary radius rate [36]", ch_rp_dot, NULL },
	{ "rs_dot", "m/s", "mm/s", 1e3, 1, "secondary radius rate [34]", ch_rs_dot, NULL },
	{ "vax_p", "m/s", "mm/s", 1e3, 1, "primary axial sheave speed 2 rp_dot tan(alpha)", ch_vax_p, NULL },
	{ "vax_s", "m/s", "mm/s", 1e3, 1, "secondary axial sheave speed 2 rs_dot tan(alpha)", ch_vax_s, NULL },
	{ "n_p_rpm", "rpm", "rpm", 1, 0, "primary (flywheel) speed", ch_n_p, NULL },
	{ "n_s_rpm", "rpm", "rpm", 1, 0, "secondary pulley speed i*wp", ch_n_s, NULL },
	{ "v_kmh", "km/h", "km/h", 1, 0, "vehicle velocity rw*wv", ch_v, NULL },
	{ "dist", "m", "m", 1, 0, "distance travelled", ch_dist, NULL },
	{ "twist", "rad", "rad", 1, 0, "torsion spring twist eps", ch_twist, NULL },
	{ "twist_rate", "rad/s", "rad/s", 1, 0, "twist rate eps' = i wf - wv", ch_twist_rate, NULL },
	{ "torque", "N*m", "N*m", 1, 0, "wheel-shaft torque T_s = kt eps + ct eps'", ch_torque, NULL },
	{ "torque_p", "N*m", "N*m", 1, 0, "torque on the primary pulley T_p", ch_torque_p, NULL },
	{ "torque_e", "N*m", "N*m", 1, 0, "engine torque T_e", ch_torque_e, NULL },
	{ "torque_load", "N*m", "N*m", 1, 0, "road load torque on the wheel T_ex", ch_torque_load, NULL },
	{ "power_e", "W", "kW", 1e-3, 0, "engine power T_e wf", ch_power_e, NULL },
	{ "power_wheel", "W", "kW", 1e-3, 0, "power into the wheel T_s wv", ch_power_wheel, NULL },
	/* the mechanical CVT (doc/MODEL.md "Mechanical CVT channels and summary keys") */
	{ "throttle", "-", "-", 1, 0, "throttle command (engine = curve)", ch_throttle, with_curve },
	{ "F_p", "N", "N", 1, 0, "roller thrust on the primary minus its spring", ch_F_p, with_variator },
	{ "F_p_target", "N", "N", 1, 0, "primary thrust F_p* = Q F_s that holds the ratio", ch_F_p_target, with_variator },
	{ "F_s", "N", "N", 1, 0, "contra spring plus torque cam on the secondary", ch_F_s, with_variator },
	{ "x_p", "mm", "mm", 1, 0, "primary sheave travel from ratio_min", ch_x_p, with_variator },
	{ "x_s", "mm", "mm", 1, 0, "secondary sheave travel from ratio_min", ch_x_s, with_variator },
	{ "r_roller", "mm", "mm", 1, 0, "roller radius on its ramp", ch_r_roller, with_variator },
	{ "T_clutch", "N*m", "N*m", 1, 0, "torque through the clutch T_2", ch_T_clutch, with_clutch },
	{ "T_clutch_cap", "N*m", "N*m", 1, 0, "clutch capacity in its slip direction", ch_T_clutch_cap, with_clutch },
	{ "n_bell_rpm", "rpm", "rpm", 1, 0, "clutch bell speed", ch_n_bell, with_clutch },
	{ "clutch_state", "-", "-", 1, 0, "clutch: 0 open, 1 slipping, 2 locked", ch_clutch_state, with_clutch },
	{ "belt_use", "-", "-", 1, 0, "belt torque over its capacity, the larger pulley's (> 1: slips)", ch_belt_use, with_variator },
	{ "m_roller_eq", "g", "g", 1, 0, "roller mass that would hold the scheduled ratio", ch_m_roller_eq, with_belt_check },
};

#define NCHANNELS (sizeof table / sizeof table[0])

const struct cvt_channel_info *cvt_channel_table(size_t *n)
{
	if (n)
		*n = NCHANNELS;
	return table;
}

int cvt_channel_find(const char *name)
{
	for (size_t k = 0; k < NCHANNELS; k++)
		if (!strcmp(table[k].name, name))
			return (int)k;
	return -1;
}

size_t cvt_channels_for(const struct cvt_params *p, const struct cvt_channel_info **out, size_t max)
{
	size_t n = 0;
	for (size_t k = 0; k < NCHANNELS && n < max; k++)
		if (!table[k].applies || table[k].applies(p))
			out[n++] = &table[k];
	return n;
}

const char *const *cvt_channel_names(void)
{
	static const char *names[NCHANNELS + 1];
	if (!names[0])
		for (size_t k = 0; k < NCHANNELS; k++)
			names[k] = table[k].name;
	return names;
}
