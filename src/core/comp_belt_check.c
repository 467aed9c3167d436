/*
 * The belt's diagnostics (doc/VARIATOR-calibration.md): where the run
 * evaluates the variator (the forces law, or belt_check in the schedule
 * law), the belt's torque over its capacity; in the schedule law the
 * roller mass that would hold the scheduled ratio. No state, no event: its
 * point hook fills the point's variator where the forces law's did not.
 */
#include "cvtbench/core/components.h"
#include "cvtbench/core/channels.h"

static const char *const off_on_words[] = { "off", "on", NULL };

static const struct cvt_param_info params[] = {
	CVT_PARAM_WORD_ROW("belt_check", belt_check, off_on_words, 0, 2, CVT_PARAM_START_ONLY, 0,
			   "belt capacity and roller-mass diagnostics in the schedule law"),
};

static double ch_belt_use(const struct cvt_point *p) { return cvt_point_var(p, p->var.belt_use); }
static double ch_m_roller_eq(const struct cvt_point *p) { return cvt_point_var(p, p->var.m_roller_eq * 1e3); }
static int with_variator(const struct cvt_params *p) { return cvt_params_variator(p); }
static int with_belt_check(const struct cvt_params *p) { return p->ratio_law == CVT_LAW_SCHEDULE && p->belt_check; }

static const struct cvt_channel_info channels[] = {
	{ "belt_use", "-", "-", 1, 0, "belt torque over its capacity, the larger pulley's (> 1: slips)", ch_belt_use, with_variator, 0 },
	{ "m_roller_eq", "g", "g", 1, 0, "roller mass that would hold the scheduled ratio", ch_m_roller_eq, with_belt_check, 0 },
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
	pt->var = q->var;
	pt->has_var = cvt_variator_eval(&m->var, q->i, q->wf, q->T_2, q->T_p, 0, &pt->var, NULL) == 0;
}

const struct cvt_component cvt_comp_belt_check = {
	.name = "belt check",
	.params = params,
	.nparams = CVT_COUNT(params),
	.channels = channels,
	.nchannels = CVT_COUNT(channels),
	.present = present,
	.point = point,
};
