#include "cvtbench/core/channels.h"
#include "cvtbench/core/components.h"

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

/* Order is doc/MODEL.md "Outputs"'s: it is the CSV column order. */
static const struct cvt_channel_info head[] = {
	{ "t", "s", "s", 1, 0, "simulation time", ch_t, NULL, 0 },
	{ "ratio", "-", "-", 1, 0, "speed ratio i = ws/wp = rp/rs", ch_ratio, NULL, 0 },
	{ "ratio_rate", "1/s", "1/s", 1, 0, "di/dt", ch_ratio_rate, NULL, 0 },
	{ "delta_deg", "deg", "deg", 1, 1, "belt inclination to the centre line", ch_delta, NULL, 0 },
	{ "rp", "m", "mm", 1e3, 1, "primary pulley pitch radius", ch_rp, NULL, 0 },
	{ "rs", "m", "mm", 1e3, 1, "secondary pulley pitch radius", ch_rs, NULL, 0 },
	{ "rp_dot", "m/s", "mm/s", 1e3, 1, "primary radius rate [36]", ch_rp_dot, NULL, 0 },
	{ "rs_dot", "m/s", "mm/s", 1e3, 1, "secondary radius rate [34]", ch_rs_dot, NULL, 0 },
	{ "vax_p", "m/s", "mm/s", 1e3, 1, "primary axial sheave speed 2 rp_dot tan(alpha)", ch_vax_p, NULL, 0 },
	{ "vax_s", "m/s", "mm/s", 1e3, 1, "secondary axial sheave speed 2 rs_dot tan(alpha)", ch_vax_s, NULL, 0 },
	{ "n_p_rpm", "rpm", "rpm", 1, 0, "primary (flywheel) speed", ch_n_p, NULL, 0 },
	{ "n_s_rpm", "rpm", "rpm", 1, 0, "secondary pulley speed i*wp", ch_n_s, NULL, 0 },
	{ "v_kmh", "km/h", "km/h", 1, 0, "vehicle velocity rw*wv", ch_v, NULL, 0 },
	{ "dist", "m", "m", 1, 0, "distance travelled", ch_dist, NULL, 0 },
	{ "twist", "rad", "rad", 1, 0, "torsion spring twist eps", ch_twist, NULL, 0 },
	{ "twist_rate", "rad/s", "rad/s", 1, 0, "twist rate eps' = w_b / N_fd - wv (w_b = i wf but slipping)", ch_twist_rate, NULL, 0 },
	{ "torque", "N*m", "N*m", 1, 0, "wheel-shaft torque T_s = kt eps + ct eps'", ch_torque, NULL, 0 },
	{ "torque_p", "N*m", "N*m", 1, 0, "torque on the primary pulley T_p", ch_torque_p, NULL, 0 },
	{ "torque_e", "N*m", "N*m", 1, 0, "engine torque T_e", ch_torque_e, NULL, 0 },
	{ "torque_load", "N*m", "N*m", 1, 0, "road load torque on the wheel T_ex", ch_torque_load, NULL, 0 },
	{ "power_e", "W", "kW", 1e-3, 0, "engine power T_e wf", ch_power_e, NULL, 0 },
	{ "power_wheel", "W", "kW", 1e-3, 0, "power into the wheel T_s wv", ch_power_wheel, NULL, 0 },
};

#define MAX_CHANNELS 96

/* The one table, made once from its parts (cvt_channel_table). */
static struct cvt_channel_info table[MAX_CHANNELS];
static size_t nchannels;

/* rows of one part; first: the place of its outputs (model.c gives each
 * shipped component the same) */
static void add_rows(const struct cvt_channel_info *rows, size_t n, int first)
{
	/* a unit test checks that every row made it (MAX_CHANNELS is ample) */
	for (size_t k = 0; k < n && nchannels < MAX_CHANNELS; k++) {
		table[nchannels] = rows[k];
		if (!rows[k].get)
			table[nchannels].out = first + rows[k].out;
		nchannels++;
	}
}

static void assemble(void)
{
	if (nchannels)
		return;
	int ncomp, out = 0;
	const struct cvt_component *const *comp = cvt_components_shipped(&ncomp);
	add_rows(head, sizeof head / sizeof head[0], 0);
	for (int k = 0; k < ncomp; k++) {
		add_rows(comp[k]->channels, (size_t)comp[k]->nchannels, out);
		out += comp[k]->nout;
	}
}

const struct cvt_channel_info *cvt_channel_table(size_t *n)
{
	assemble();
	if (n)
		*n = nchannels;
	return table;
}

int cvt_channel_first_row(const struct cvt_component *c)
{
	int ncomp, first = (int)(sizeof head / sizeof head[0]);
	const struct cvt_component *const *comp = cvt_components_shipped(&ncomp);
	for (int k = 0; k < ncomp; k++) {
		if (comp[k] == c)
			return first;
		first += comp[k]->nchannels;
	}
	return -1;
}

int cvt_channel_find(const char *name)
{
	assemble();
	for (size_t k = 0; k < nchannels; k++)
		if (!strcmp(table[k].name, name))
			return (int)k;
	return -1;
}

size_t cvt_channels_for(const struct cvt_params *p, const struct cvt_channel_info **out, size_t max)
{
	assemble();
	size_t n = 0;
	for (size_t k = 0; k < nchannels && n < max; k++)
		if (!table[k].applies || table[k].applies(p))
			out[n++] = &table[k];
	return n;
}

int cvt_channel_check(int ch, const struct cvt_params *p, struct cvt_error *err)
{
	assemble();
	if (ch < 0 || (size_t)ch >= nchannels)
		return cvt_error_set(err, "no channel %d", ch);
	const struct cvt_channel_info *c = &table[ch];
	if (!c->applies || c->applies(p))
		return 0;
	/* the part whose row it is: the words of why */
	int ncomp;
	const struct cvt_component *const *comp = cvt_components_shipped(&ncomp);
	size_t first = sizeof head / sizeof head[0];
	for (int k = 0; k < ncomp; k++) {
		size_t n = (size_t)comp[k]->nchannels;
		if ((size_t)ch >= first && (size_t)ch < first + n)
			return cvt_error_set(err, "channel '%s' (%s) belongs to the %s, and this run has no %s",
					     c->name, c->help, comp[k]->name, comp[k]->name);
		first += n;
	}
	return cvt_error_set(err, "channel '%s' (%s) does not apply to this run's parameters", c->name,
			     c->help);
}

const char *const *cvt_channel_names(void)
{
	static const char *names[MAX_CHANNELS + 1];
	if (!names[0]) {
		assemble();
		for (size_t k = 0; k < nchannels; k++)
			names[k] = table[k].name;
	}
	return names;
}
