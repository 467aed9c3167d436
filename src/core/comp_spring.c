/*
 * Torsion spring/damper between the secondary and the wheel (doc/MODEL.md
 * "State and equations", [5], [11]; "Final drive and clutch"). Its solver coordinates are the twist eps and the
 * twist rate u = eps' = i wf - wv; the wheel speed is derived from them
 * (model.h), so the spring publishes wv.
 */
#include "cvtbench/core/components.h"

enum { TWIST, TWIST_RATE, NSTATES };
/* Floors: the small-signal size of each, 0.01 rad of twist and 0.1 rad/s
 * of twist rate: with u controlled directly the analytic spring limit is
 * met to 7e-8 rad at the default rtol. */
static const struct cvt_state_decl states[] = {
	[TWIST] = { "twist", "rad", 1e-2, CVT_Q(eps) },
	[TWIST_RATE] = { "twist_rate", "rad/s", 1e-1, CVT_Q(eps_dot) },
};
_Static_assert(CVT_COUNT(states) == NSTATES, "one declaration per state");

enum { DAMPER, NLEDGER };
static const struct cvt_ledger_decl ledger[] = {
	[DAMPER] = { "damper loss", CVT_LEDGER_LOSS },
};
_Static_assert(CVT_COUNT(ledger) == NLEDGER, "one declaration per ledger term");

static void preload(struct cvt_model *m, const struct cvt_slots *s, const struct cvt_quantities *q,
		    double *y)
{
	(void)s;
	/* preloaded for the road load and drag at t = 0; a standstill start is
	 * at rest with the spring relaxed (doc/MODEL.md "Final drive and clutch") */
	if (m->p.start != CVT_START_STANDSTILL)
		y[CVT_Z_TWIST] = (q->T_ex + q->T_drag) / m->p.kt;
}

static void dynamics(const struct cvt_model *m, const struct cvt_slots *s, struct cvt_quantities *q)
{
	(void)s;
	/* the spring's input turns at the final drive's output */
	q->wv = cvt_wheel_speed(m, q);
	q->T_s = cvt_shaft_torque(&m->p, q->eps, q->eps_dot);
}

static void derivs(const struct cvt_model *m, const struct cvt_slots *s,
		   const struct cvt_quantities *q, double *dy, double *dl)
{
	(void)s;
	dy[CVT_Z_TWIST] = q->eps_dot;
	/* u' = (i' wf + i wf')/N - wv', with the segment's own slope i' (a
	 * coupling's input: the bell's acceleration while a clutch slips) */
	double dw_out = m->coupling ? q->dw_out : q->di * q->wf + q->i * q->dwf;
	dy[CVT_Z_TWIST_RATE] = dw_out * m->inv_final_drive - q->dwv;
	dl[CVT_L_DAMPER] = m->p.ct * q->eps_dot * q->eps_dot;
}

static double stored(const struct cvt_model *m, const struct cvt_slots *s, const struct cvt_quantities *q)
{
	(void)s;
	return 0.5 * m->p.kt * q->eps * q->eps;
}

/*
 * The damping rate ct / J_eff (1/s) of the shaft mode, J_eff the inertia
 * the spring sees between the wheel and the flywheel reflected through the
 * CVT (1/J_eff = 1/Jv + i^2 / (eta Jf)) at the largest ratio the run can
 * reach: a large value means a stiff system.
 */
static double damping_rate(const struct cvt_model *m, double ratio_now)
{
	const struct cvt_params *p = &m->p;
	double i = p->ratio_max > ratio_now ? p->ratio_max : ratio_now;
	/* the spring's input side: the flywheel through the CVT and the final
	 * drive, or a coupling's input alone while it runs free (the bell of
	 * a slipping clutch; the lighter one) */
	double input = i * i / (p->eta * p->Jf);
	if (m->coupling && 1 / m->coupling->input_inertia(m) > input)
		input = 1 / m->coupling->input_inertia(m);
	double inv_J = 1 / p->Jv + input / (p->final_drive * p->final_drive);
	return p->ct * inv_J;
}

static double stiffness(const struct cvt_model *m, const struct cvt_slots *s, double t, const double *y)
{
	(void)s;
	return damping_rate(m, cvt_model_ratio(m, t, y));
}

const struct cvt_component cvt_comp_spring = {
	.name = "spring",
	.states = states,
	.nstates = NSTATES,
	.ledger = ledger,
	.nledger = NLEDGER,
	.preload = preload,
	.dynamics = dynamics,
	.derivs = derivs,
	.stored = stored,
	.stiffness = stiffness,
};
