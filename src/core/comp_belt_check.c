/*
 * The belt's diagnostics (doc/VARIATOR-calibration.md): where the run
 * evaluates the variator (the forces law, or belt_check in the schedule
 * law), the belt's torque over its capacity; in the schedule law the
 * roller mass that would hold the scheduled ratio. No state, no event: its
 * point hook evaluates the variator where the forces law's did not, and
 * fills the variator's outputs (cvt_forces_outputs, its own).
 */
#include "cvtbench/core/components.h"
#include "cvtbench/core/channels.h"

static const char *const off_on_words[] = { "off", "on", NULL };

static const struct cvt_param_info params[] = {
	CVT_PARAM_WORD_ROW("belt_check", belt_check, off_on_words, 0, 2, CVT_PARAM_START_ONLY, 0,
			   "belt capacity and roller-mass diagnostics in the schedule law"),
};

/* its outputs, one a channel row */
enum { OUT_BELT_USE, OUT_M_ROLLER_EQ, NOUT };

/* their place in a point: fixed by the shipped list, so found once (the
 * belt_use channel reads it at every sample, where the search was 1.4 %
 * of a run with a log; the program has no threads, the sweep's pool
 * forks) */
static int out_base(void)
{
	static int base = -1;
	if (base < 0)
		base = cvt_component_out_base(&cvt_comp_belt_check);
	return base;
}

void cvt_belt_check_outputs(const struct cvt_variator_state *st, struct cvt_point *pt)
{
	double *o = pt->out + out_base();
	o[OUT_BELT_USE] = st->belt_use;
	o[OUT_M_ROLLER_EQ] = st->m_roller_eq * 1e3;
}

/* a get of its own, not the row's output: the summary's belt_use tracker
 * (cvt_sim_add_peak) takes a function of the point */
static double ch_belt_use(const struct cvt_point *p) { return p->out[out_base() + OUT_BELT_USE]; }
static int with_variator(const struct cvt_params *p) { return cvt_params_variator(p); }
static int with_belt_check(const struct cvt_params *p) { return p->ratio_law == CVT_LAW_SCHEDULE && p->belt_check; }

static const struct cvt_channel_info channels[] = {
	{ "belt_use", "-", "-", 1, 0, "belt torque over its capacity, the larger pulley's (> 1: slips)", ch_belt_use, with_variator, 0 },
	{ "m_roller_eq", "g", "g", 1, 0, "roller mass that would hold the scheduled ratio", NULL, with_belt_check, OUT_M_ROLLER_EQ },
};

static int present(const struct cvt_params *p)
{
	return p->belt_check != 0;
}

static void point(const struct cvt_model *m, const struct cvt_slots *s, const struct cvt_quantities *q,
		  int with_dynamics, struct cvt_point *pt)
{
	(void)s;
	if (!with_dynamics || q->has_var)
		return; /* the forces law's point has it */
	struct cvt_variator_state st = q->var;
	if (cvt_variator_eval(&m->var, q->i, q->wf, q->T_2, q->T_p, 0, &st, NULL) == 0) {
		cvt_forces_outputs(&st, pt);
		cvt_belt_check_outputs(&st, pt);
	}
}

const struct cvt_component cvt_comp_belt_check = {
	.name = "belt check",
	.params = params,
	.nparams = CVT_COUNT(params),
	.channels = channels,
	.nchannels = CVT_COUNT(channels),
	.nout = NOUT,
	.present = present,
	.point = point,
};
