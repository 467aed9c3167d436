/*
 * Ratio law: the forces (doc/MODEL.md "The variator's forces law"). The ratio is a state moved
 * by Ide's shift law from the rollers' thrust F_p and the thrust F_p* that
 * the contra spring and the torque cam ask (variator.h). Its modes: the
 * stop it sits on (reaching and leaving a stop are events; i is clamped
 * onto a stop it reached) and the side of the torque cam's corner
 * max(T_2, 0) (a restart-only event). There are no ratio targets: the
 * throttle drives the shift, so ratio commands and `rate` are refused.
 */
#include "cvtbench/core/components.h"
#include "cvtbench/core/channels.h"
#include "cvtbench/core/numfmt.h"

#include <math.h>
#include <string.h>

enum { RATIO, SHIFT_TIME, SHIFT_ANGLE, NSTATES };
/* Besides the ratio, the time spent off both stops and the flywheel's
 * angle over it (shift_rpm_mean = their ratio, summary.c): integrated with
 * the motion, they take every stop, event and restart exactly. Their
 * floors keep them out of the step-size control. */
static const struct cvt_state_decl states[] = {
	[RATIO] = { "ratio", "-", 1e-2, CVT_Q(i) },
	[SHIFT_TIME] = { "shift_time", "s", 1e6, 0 },
	[SHIFT_ANGLE] = { "shift_angle", "rad", 1e9, 0 },
};
_Static_assert(CVT_COUNT(states) == NSTATES, "one declaration per state");

/* The shift friction's loss F_band |x_p'|: a share of the CVT loss (its
 * power is drawn from the primary's torque, T_p carries it), counted apart
 * (doc/MODEL.md "Shift friction and hysteresis") */
enum { FRICTION, NLEDGER };
static const struct cvt_ledger_decl ledger[] = {
	[FRICTION] = { "shift friction loss", CVT_LEDGER_TALLY },
};
_Static_assert(CVT_COUNT(ledger) == NLEDGER, "one declaration per ledger term");

/* its private block: its modes */
/* the events, in the order of events[]; RAMP_END .. HELIX_HI are the kinks
 * (restart only) */
enum { STOP_MIN, STOP_MAX, CAM, RAMP_END, PROFILE_LO, PROFILE_HI, HELIX_LO, HELIX_HI, SLIDE_UP, SLIDE_DOWN,
       NEVENTS };
enum { NKINKS = HELIX_HI - RAMP_END + 1 };

struct forces {
	int stop;     /* enum cvt_ratio_stop */
	int cam_side; /* the torque cam's corner: T_2 > 0 (restart only) */
	/* with shift friction (doc/MODEL.md "Shift friction and hysteresis"):
	 * off the stops, +1 sliding up, -1 down, 0 stuck in the band; 0 on a
	 * stop. Unused without friction (the frictionless law slides by the
	 * imbalance's sign, as before) */
	int slide;
	/* held on its stop against its held balance (which pulls away, the
	 * free one running into the stop): the stop's event watches the free
	 * balance leaving (with shift friction it is not watched until the
	 * next restart decides again; begin_segment) */
	int against;
	/* the band's events' thresholds for this segment (N): 0, or twice
	 * the value a restart found on the wrong side of the root within
	 * STOP_MARGIN, so that a crossing from there is still seen (a stick
	 * at a tangency, the launch's slipping clutch holding the imbalance at
	 * the edge: its rising root lay at the restart, never seen again) */
	double edge_up, edge_down;
	/* the kinks' events (the ramp's and the tables' ends, restart only):
	 * the side the last crossing entered and where it was, so that the
	 * segment starting at that crossing watches only the crossing back
	 * (the root lies within the locator's tolerance on either side; both
	 * directions watched there found the same crossing again at the
	 * restart, without end) */
	signed char kink_side[NKINKS];
	double kink_t[NKINKS];
};

static struct forces *priv(struct cvt_model *m)
{
	return cvt_law_private(m);
}

static enum cvt_ratio_stop stop_of(const struct cvt_model *m)
{
	return (enum cvt_ratio_stop)((const struct forces *)cvt_law_private_c(m))->stop;
}

static int present(const struct cvt_params *p)
{
	return p->ratio_law == CVT_LAW_FORCES;
}

/* The law has the friction's modes (read live: `set F_fric_p` mid-run
 * switches them at the restart) */
static int friction(const struct cvt_model *m)
{
	return m->var.friction; /* cvt_variator_has_friction at the variator's init */
}

static int slide_of(const struct cvt_model *m)
{
	return ((const struct forces *)cvt_law_private_c(m))->slide;
}

/* ---- its rows of the parameter and channel tables: the variator's,
 * which belt_check's diagnostics in the schedule law read too ---- */

#define DEG (3.14159265358979323846 / 180.0)

static const char *const primary_words[] = { "rollers", "flyweight", NULL };

/* its own parameters (CVT_PARAM_OWN: struct cvt_params.own), the rows'
 * order */
enum {
	P_N_ROLLERS, P_M_ROLLER, P_R_ROLLER0, P_PHI_0, P_PHI_1, P_RAMP_TRAVEL, P_F_P0, P_K_P,
	P_F_S0, P_K_S, P_R_CAM, P_THETA_CAM, P_KAPPA, P_C_Q, P_K_SHIFT, P_MU_BELT, P_N_FLY,
	P_M_FLY, P_FLY_PIVOT_R, P_FLY_ARM, P_FLY_ROLLER_R, P_FLY_PIVOT_Z, P_K_TORSION,
	P_TORSION_PRELOAD, P_F_FRIC_P, P_F_FRIC_S, P_MU_CAM, P_FRIC_STATIC, NPARAMS
};

static const struct cvt_param_info params[] = {
	CVT_PARAM_OWN_ROW("n_rollers", P_N_ROLLERS, "-", 1, 6, 1, 24, CVT_PARAM_INTEGER, "rollers in the primary"),
	CVT_PARAM_OWN_ROW("m_roller", P_M_ROLLER, "g", 1e-3, 13, 0, 1000, CVT_PARAM_OPEN_MIN, "mass of each roller"),
	CVT_PARAM_OWN_ROW("r_roller0", P_R_ROLLER0, "mm", 1e-3, 30, 0, 500, CVT_PARAM_OPEN_MIN, "roller radius with the primary sheaves wide apart (ratio_min)"),
	CVT_PARAM_OWN_ROW("phi_0", P_PHI_0, "deg", DEG, 35, 1, 89, 0, "ramp angle at the start of the ramp (to the radial plane)"),
	CVT_PARAM_OWN_ROW("phi_1", P_PHI_1, "deg", DEG, 55, 1, 89, 0, "ramp angle at the end of the ramp"),
	CVT_PARAM_OWN_ROW("ramp_travel", P_RAMP_TRAVEL, "mm", 1e-3, 0, 0, 500, 0, "length of the roller ramp in sheave travel; 0: the primary's full travel x_p(ratio_max)"),
	CVT_PARAM_OWN_ROW("F_p0", P_F_P0, "N", 1, 0, 0, 1e5, 0, "primary spring preload (kart/Baja; 0 on a scooter)"),
	CVT_PARAM_OWN_ROW("k_p", P_K_P, "N/mm", 1e3, 0, 0, 1e4, 0, "primary spring rate"),
	CVT_PARAM_OWN_ROW("F_s0", P_F_S0, "N", 1, 600, 0, 1e5, 0, "contra spring preload at ratio_min"),
	CVT_PARAM_OWN_ROW("k_s", P_K_S, "N/mm", 1e3, 15, 0, 1e4, 0, "contra spring rate"),
	/* at least 1 mm: the cam's and the torsion spring's thrust go as 1/r_cam,
	 * and below a micrometre they are giganewtons, which stopped the Baja at
	 * t = 0 (doc/MODEL.md "Stiff corners"); no cam is a millimetre */
	CVT_PARAM_OWN_ROW("r_cam", P_R_CAM, "mm", 1e-3, 30, 1, 500, 0, "torque cam radius"),
	CVT_PARAM_OWN_ROW("theta_cam", P_THETA_CAM, "deg", DEG, 40, 1, 89, 0, "torque cam helix angle"),
	CVT_PARAM_OWN_ROW("kappa", P_KAPPA, "-", 1, 0.5, 0, 1, 0, "share of the secondary torque on the cam's movable half (0: no cam)"),
	CVT_PARAM_OWN_ROW("c_q", P_C_Q, "-", 1, 0, 0, 10, 0, "torque term of the belt thrust ratio Q"),
	CVT_PARAM_OWN_ROW("k_shift", P_K_SHIFT, "1/rad", 1, 0.01, 0, 100, CVT_PARAM_OPEN_MIN, "shift-rate gain: di/dt = k_shift |w_f| (F_p - F_p*)/max(F_p*, 1 N)"),
	CVT_PARAM_OWN_ROW("mu_belt", P_MU_BELT, "-", 1, 0.4, 0, 2, CVT_PARAM_OPEN_MIN, "belt-sheave friction (belt torque capacity)"),
	/* the profiles (doc/MODEL.md "Ramp, flyweight and helix profiles") */
	CVT_PARAM_WORD_ROW("primary", primary, primary_words, CVT_PRIMARY_ROLLERS, 2, CVT_PARAM_START_ONLY, 0,
			   "the primary's weights: rollers on a ramp (phi_0, phi_1 or ramp_profile), or pivoted flyweight arms rolling on fly_ramp (the Baja kind)"),
	CVT_PARAM_OWN_ROW("n_fly", P_N_FLY, "-", 1, 3, 1, 24, CVT_PARAM_INTEGER, "flyweight arms in the primary (primary = flyweight)"),
	CVT_PARAM_OWN_ROW("m_fly", P_M_FLY, "g", 1e-3, 60, 0, 5000, CVT_PARAM_OPEN_MIN, "mass of each flyweight, its centre at the arm's roller"),
	CVT_PARAM_OWN_ROW("fly_pivot_r", P_FLY_PIVOT_R, "mm", 1e-3, 60, 0, 500, CVT_PARAM_OPEN_MIN, "radius of the flyweight arm's pivot on the movable sheave"),
	CVT_PARAM_OWN_ROW("fly_arm", P_FLY_ARM, "mm", 1e-3, 30, 0, 500, CVT_PARAM_OPEN_MIN, "flyweight arm: pivot to the roller's centre"),
	CVT_PARAM_OWN_ROW("fly_roller_r", P_FLY_ROLLER_R, "mm", 1e-3, 5, 0, 100, 0, "radius of the arm's roller on fly_ramp"),
	CVT_PARAM_OWN_ROW("fly_pivot_z", P_FLY_PIVOT_Z, "mm", 1e-3, 30, -500, 500, 0, "axial distance of the pivot from fly_ramp's datum (height 0) with the sheaves wide apart"),
	CVT_PARAM_OWN_ROW("k_torsion", P_K_TORSION, "N*m/deg", 1 / DEG, 0, 0, 100, 0, "secondary torsion spring's rate; its torque clamps through the helix (0: none)"),
	CVT_PARAM_OWN_ROW("torsion_preload", P_TORSION_PRELOAD, "deg", DEG, 0, 0, 1080, 0, "torsion spring's pretension angle at ratio_min (the hole it sits in)"),
	/* shift friction (doc/MODEL.md "Shift friction and hysteresis") */
	CVT_PARAM_OWN_ROW("F_fric_p", P_F_FRIC_P, "N", 1, 0, 0, 1e4, 0, "sliding friction of the primary's movable sheave on its shaft (shift hysteresis)"),
	CVT_PARAM_OWN_ROW("F_fric_s", P_F_FRIC_S, "N", 1, 0, 0, 1e4, 0, "sliding friction of the secondary's movable sheave on its shaft"),
	CVT_PARAM_OWN_ROW("mu_cam", P_MU_CAM, "-", 1, 0, 0, 1, 0, "friction of the torque cam's button on its helix; below tan(theta_cam)"),
	CVT_PARAM_OWN_ROW("fric_static", P_FRIC_STATIC, "-", 1, 1, 1, 10, 0, "static over kinetic shift friction: a ratio at rest leaves at this times the band"),
};

/* its own parameter k, from the parameters alone (the schedule law's
 * belt_check reads them without the component in the model); the model's
 * functions read them at the law's slots (own_m) */
static const double *own_params(const struct cvt_params *p)
{
	return p->own + cvt_component_param_base(&cvt_comp_forces);
}

static double own(const struct cvt_params *p, int k)
{
	return own_params(p)[k];
}

static double own_m(const struct cvt_model *m, int k)
{
	return cvt_own_param(m, &m->slots[0], k);
}

void cvt_params_variator_spec(const struct cvt_params *p, struct cvt_variator_spec *s)
{
	const double *o = own_params(p);
	memset(s, 0, sizeof *s);
	s->a = p->a;
	s->L = p->L;
	s->alpha = p->alpha;
	s->ratio_min = p->ratio_min;
	s->ratio_max = p->ratio_max;
	s->n_rollers = (int)o[P_N_ROLLERS];
	s->m_roller = o[P_M_ROLLER];
	s->r_roller0 = o[P_R_ROLLER0];
	s->phi_0 = o[P_PHI_0];
	s->phi_1 = o[P_PHI_1];
	s->ramp_travel = o[P_RAMP_TRAVEL];
	if (!(s->ramp_travel > 0)) {
		struct cvt_geometry lo, hi;
		if (cvt_geometry_solve(p->a, p->L, p->ratio_min, &lo, NULL) == 0 &&
		    cvt_geometry_solve(p->a, p->L, p->ratio_max, &hi, NULL) == 0)
			s->ramp_travel = 2 * tan(p->alpha) * (hi.rp - lo.rp);
	}
	/* a primary that is the clutch travels belt_gap before it touches the
	 * belt: there its spring already holds F_p0 + k_p belt_gap, and x_p
	 * counts from belt contact (doc/MODEL.md "Belt slip and primary
	 * engagement") */
	s->F_p0 = p->clutch == CVT_CLUTCH_PRIMARY ? o[P_F_P0] + o[P_K_P] * cvt_belt_gap(p) : o[P_F_P0];
	s->k_p = o[P_K_P];
	s->F_s0 = o[P_F_S0];
	s->k_s = o[P_K_S];
	s->r_cam = o[P_R_CAM];
	s->theta_cam = o[P_THETA_CAM];
	s->kappa = o[P_KAPPA];
	s->c_q = o[P_C_Q];
	s->k_shift = o[P_K_SHIFT];
	s->mu_belt = o[P_MU_BELT];
	s->ramp_profile = p->ramp_profile;
	s->primary = p->primary;
	s->n_fly = (int)o[P_N_FLY];
	s->m_fly = o[P_M_FLY];
	s->fly_pivot_r = o[P_FLY_PIVOT_R];
	s->fly_arm = o[P_FLY_ARM];
	s->fly_roller_r = o[P_FLY_ROLLER_R];
	s->fly_pivot_z = o[P_FLY_PIVOT_Z];
	s->fly_ramp = p->fly_ramp;
	s->helix = p->helix;
	s->k_torsion = o[P_K_TORSION];
	s->torsion_preload = o[P_TORSION_PRELOAD];
	s->F_fric_p = o[P_F_FRIC_P];
	s->F_fric_s = o[P_F_FRIC_S];
	s->mu_cam = o[P_MU_CAM];
	s->fric_static = o[P_FRIC_STATIC];
}

/* its outputs, one a channel row (cvt_forces_outputs fills them) */
enum {
	OUT_F_P, OUT_F_P_TARGET, OUT_F_S, OUT_X_P, OUT_X_S, OUT_R_ROLLER,
	OUT_PSI_FLY, OUT_THETA_HELIX, OUT_F_TORSION, OUT_F_FRIC, OUT_SHIFT_MODE, NOUT
};

void cvt_forces_outputs(const struct cvt_variator_state *st, struct cvt_point *pt)
{
	/* its place, fixed by the shipped list: found once (comp_belt_check.c) */
	static int base = -1;
	if (base < 0)
		base = cvt_component_out_base(&cvt_comp_forces);
	double *o = pt->out + base;
	o[OUT_F_P] = st->F_p;
	o[OUT_F_P_TARGET] = st->F_p_target;
	o[OUT_F_S] = st->F_s;
	o[OUT_X_P] = st->x_p * 1e3;
	o[OUT_X_S] = st->x_s * 1e3;
	o[OUT_R_ROLLER] = st->r_roller * 1e3;
	o[OUT_PSI_FLY] = st->psi_fly / DEG;
	o[OUT_THETA_HELIX] = st->theta_helix / DEG;
	o[OUT_F_TORSION] = st->F_torsion;
	o[OUT_F_FRIC] = st->F_fric;
	o[OUT_SHIFT_MODE] = st->shift_mode;
}

static int with_variator(const struct cvt_params *p) { return cvt_params_variator(p); }
/* the profiles' channels: the forces law's points fill them */
static int with_flyweight(const struct cvt_params *p)
{
	return p->ratio_law == CVT_LAW_FORCES && p->primary == CVT_PRIMARY_FLYWEIGHT;
}
static int with_helix(const struct cvt_params *p) { return p->ratio_law == CVT_LAW_FORCES && p->helix.n > 0; }
static int with_torsion(const struct cvt_params *p) { return p->ratio_law == CVT_LAW_FORCES && own(p, P_K_TORSION) > 0; }
/* the friction's columns only in runs that start with it (as a part) */
static int with_friction(const struct cvt_params *p)
{
	return p->ratio_law == CVT_LAW_FORCES &&
	       (own(p, P_F_FRIC_P) > 0 || own(p, P_F_FRIC_S) > 0 || (own(p, P_MU_CAM) > 0 && (own(p, P_KAPPA) > 0 || own(p, P_K_TORSION) > 0)));
}

static const struct cvt_channel_info channels[] = {
	{ "F_p", "N", "N", 1, 0, "roller thrust on the primary minus its spring", NULL, with_variator, OUT_F_P },
	{ "F_p_target", "N", "N", 1, 0, "primary thrust F_p* = Q F_s that holds the ratio", NULL, with_variator, OUT_F_P_TARGET },
	{ "F_s", "N", "N", 1, 0, "contra spring plus torque cam on the secondary", NULL, with_variator, OUT_F_S },
	{ "x_p", "mm", "mm", 1, 0, "primary sheave travel from ratio_min", NULL, with_variator, OUT_X_P },
	{ "x_s", "mm", "mm", 1, 0, "secondary sheave travel from ratio_min", NULL, with_variator, OUT_X_S },
	{ "r_roller", "mm", "mm", 1, 0, "roller radius on its ramp", NULL, with_variator, OUT_R_ROLLER },
	/* the profiles (doc/MODEL.md "Ramp, flyweight and helix profiles"),
	 * where the run has them */
	{ "psi_fly", "deg", "deg", 1, 0, "flyweight arm's angle from the radial direction", NULL, with_flyweight, OUT_PSI_FLY },
	{ "theta_helix", "deg", "deg", 1, 0, "helix angle at the secondary's travel", NULL, with_helix, OUT_THETA_HELIX },
	{ "F_torsion", "N", "N", 1, 0, "torsion spring's axial force through the helix (a part of F_s)", NULL, with_torsion, OUT_F_TORSION },
	{ "F_fric", "N", "N", 1, 0, "shift friction against the rollers, on the primary's axis (+ up, - down, stuck: what it holds)", NULL, with_friction, OUT_F_FRIC },
	{ "shift_mode", "-", "-", 1, 0, "shift friction's mode: 1 sliding up, -1 sliding down, 0 held (in the band or on a stop)", NULL, with_friction, OUT_SHIFT_MODE },
};

static double ratio(const struct cvt_model *m, double t, const double *y)
{
	(void)t;
	return y[m->slots[0].y + RATIO];
}

static double rate(const struct cvt_model *m, double t, const double *y)
{
	struct cvt_quantities q;
	cvt_model_quantities(m, t, y, &q);
	return q.di;
}

static void shift(const struct cvt_model *m, struct cvt_quantities *q)
{
	if (!q->has_var) {
		q->di = NAN; /* no geometry at this ratio: the solver backs off */
		return;
	}
	cvt_variator_target(&m->var, &q->var, q->T_2);
	if (!friction(m)) {
		q->var.F_fric = q->var.shift_mode = 0;
		q->di = cvt_shift_rate(&m->var, stop_of(m), q->wf, q->var.F_p,
				       q->var.F_p_target);
		return;
	}
	/* the dead band (doc/MODEL.md "Shift friction and hysteresis"): the
	 * mode, frozen between the band's events, says which edge applies */
	struct cvt_variator_state *st = &q->var;
	int slide = slide_of(m);
	enum cvt_ratio_stop stop = stop_of(m);
	cvt_variator_band(&m->var, st, q->T_2);
	q->di = cvt_shift_rate_band(&m->var, stop, slide, q->wf, st);
	q->T_fric = cvt_shift_friction_torque(&m->var, st, slide, q->di, q->wf);
	int moving = stop == CVT_STOP_NONE && slide != 0;
	st->shift_mode = moving ? slide : 0;
	st->F_fric = !moving ? (stop == CVT_STOP_NONE ? st->F_p - st->F_p_target : 0) :
		     slide > 0 ? st->F_band_up : -st->F_band_down;
}

static void kinematics(const struct cvt_model *m, const struct cvt_slots *s, double t,
		       const double *y, struct cvt_quantities *q)
{
	(void)s;
	(void)t;
	(void)y;
	/* the torque terms follow once T_2 is known (shift) */
	q->has_var = cvt_variator_primary(&m->var, q->i, q->wf, &q->var, NULL) == 0;
	if (!q->has_var) {
		/* a trial stage far past a stop, where the belt has no geometry
		 * (i <= 0): ERKStep cannot retry an evaluation that fails, so the
		 * variator is read at the nearer end of its table instead; the
		 * stage stays finite, and the step's error test rejects the step
		 * or the stop's event ends it before (doc/MODEL.md "Stiff corners") */
		const struct cvt_geometry_table *g = &m->var.geometry;
		double i = q->i < g->lo || !(q->i == q->i) ? g->lo : g->hi;
		q->has_var = cvt_variator_primary(&m->var, i, q->wf, &q->var, NULL) == 0;
	}
	q->di = 0;
	/* i' = k |w_f| (F_p - F_p*)/max(F_p*, 1) falls as F_p* rises, F_p* =
	 * Q F_s rises with T_2 (the cam's share), and without friction, a
	 * helix table or a torsion spring, with Q free of T_2 (c_q = 0), F_p >= 0
	 * and F_p* >= 1 N at every T_2, nothing else moves with T_2
	 * (doc/MODEL.md "Locked solve's warm start") */
	const struct cvt_variator *v = &m->var;
	q->shift_falls = q->has_var && !friction(m) && !v->profiled_secondary && v->s.c_q == 0 &&
			 q->var.F_p >= 0 && q->var.wrap_ratio * q->var.sec_plain >= 1;
}

static void derivs(const struct cvt_model *m, const struct cvt_slots *s,
		   const struct cvt_quantities *q, double *dy, double *dl)
{
	dy[s->y + RATIO] = q->di;
	int shifting = stop_of(m) == CVT_STOP_NONE;
	dy[s->y + SHIFT_TIME] = shifting;
	dy[s->y + SHIFT_ANGLE] = shifting ? q->wf : 0;
	/* a share of the CVT loss, T_fric wf = F_band |x_p'| >= 0 */
	dl[s->ledger + FRICTION] = q->T_fric * q->wf;
}

/* The variator's event values at the event point under the current modes. */
static void values(const struct cvt_model *m, struct cvt_event_at *at, double g[CVT_VARIATOR_EV_N])
{
	const struct cvt_quantities *q = cvt_event_quantities(m, at);
	cvt_variator_events(&m->var, stop_of(m), q->i, q->var.F_p,
			    q->var.F_p_target, q->T_2, g);
}

/* The balance off the stops at (t, y): the imbalance (F_p - F_p*)/F_p*,
 * with friction the band's edges on the same scale, T_2, and the state. */
struct balance {
	double d, up, down, hold_up, hold_down, T_2;
	int has_var;
	struct cvt_variator_state var;
};

/* held on its stop against its held balance, watching the free one */
static int held_against(const struct cvt_model *m)
{
	return !friction(m) && ((const struct forces *)cvt_law_private_c(m))->against;
}

/* (F_p - F_p*)/max(F_p*, 1 N) of q's variator state, 0 without one */
static double relative_imbalance(const struct cvt_quantities *q)
{
	return q->has_var ? (q->var.F_p - q->var.F_p_target) / fmax(q->var.F_p_target, 1) : 0;
}

/* The imbalance with the ratio held where it is (the stop kept: the
 * stop's event function, with its locked torque). */
static double held_imbalance(const struct cvt_model *m, double t, const double *y)
{
	struct cvt_quantities q;
	cvt_model_quantities(m, t, y, &q);
	return relative_imbalance(&q);
}

static struct balance imbalance(const struct cvt_model *m, double t, const double *y)
{
	/* the stop set aside for this one evaluation and put back: the model
	 * is as it was (an event's value reads it too, on a const model) */
	struct forces *f = cvt_law_private((struct cvt_model *)m);
	int stop = f->stop;
	f->stop = CVT_STOP_NONE;
	struct cvt_quantities q;
	cvt_model_quantities(m, t, y, &q);
	f->stop = stop;
	struct balance b = { relative_imbalance(&q), 0, 0, 0, 0, q.T_2, q.has_var, q.var };
	if (q.has_var) {
		double scale = fmax(q.var.F_p_target, 1);
		if (friction(m)) {
			b.up = q.var.F_band_up / scale;
			b.down = q.var.F_band_down / scale;
			b.hold_up = q.var.F_hold_up / scale;
			b.hold_down = q.var.F_hold_down / scale;
		}
	}
	return b;
}

/* With shift friction: the stops' values (on a stop the imbalance must
 * beat the band to leave) and the band's edges (variator.h). */
static void friction_values(const struct cvt_model *m, struct cvt_event_at *at, double g_stop[2],
			    double g[CVT_FRICTION_EV_N])
{
	const struct cvt_quantities *q = cvt_event_quantities(m, at);
	if (!q->has_var) {
		g_stop[0] = g_stop[1] = g[0] = g[1] = 1;
		return;
	}
	cvt_friction_events(&m->var, stop_of(m), slide_of(m), q->i, &q->var, g_stop, g);
}

static double stop_min(const struct cvt_model *m, const struct cvt_slots *s, struct cvt_event_at *at)
{
	if (stop_of(m) == CVT_STOP_NONE) /* cheap: the distance to the stop */
		return at->y[s->y + RATIO] - m->p.ratio_min;
	if (held_against(m)) /* its free motion's balance: up leaves */
		return imbalance(m, at->t, at->y).d;
	if (friction(m)) {
		double g_stop[2], g[CVT_FRICTION_EV_N];
		friction_values(m, at, g_stop, g);
		return g_stop[0];
	}
	double g[CVT_VARIATOR_EV_N];
	values(m, at, g);
	return g[CVT_VARIATOR_EV_STOP_MIN];
}

static double stop_max(const struct cvt_model *m, const struct cvt_slots *s, struct cvt_event_at *at)
{
	if (stop_of(m) == CVT_STOP_NONE)
		return m->p.ratio_max - at->y[s->y + RATIO];
	if (held_against(m))
		return -imbalance(m, at->t, at->y).d;
	if (friction(m)) {
		double g_stop[2], g[CVT_FRICTION_EV_N];
		friction_values(m, at, g_stop, g);
		return g_stop[1];
	}
	double g[CVT_VARIATOR_EV_N];
	values(m, at, g);
	return g[CVT_VARIATOR_EV_STOP_MAX];
}

static double slide_up(const struct cvt_model *m, const struct cvt_slots *s, struct cvt_event_at *at)
{
	(void)s;
	double g_stop[2], g[CVT_FRICTION_EV_N];
	friction_values(m, at, g_stop, g);
	return g[CVT_FRICTION_EV_SLIDE_UP] - ((const struct forces *)cvt_law_private_c(m))->edge_up;
}

static double slide_down(const struct cvt_model *m, const struct cvt_slots *s, struct cvt_event_at *at)
{
	(void)s;
	double g_stop[2], g[CVT_FRICTION_EV_N];
	friction_values(m, at, g_stop, g);
	return g[CVT_FRICTION_EV_SLIDE_DOWN] - ((const struct forces *)cvt_law_private_c(m))->edge_down;
}

static double cam(const struct cvt_model *m, const struct cvt_slots *s, struct cvt_event_at *at)
{
	(void)s;
	double g[CVT_VARIATOR_EV_N];
	values(m, at, g);
	return g[CVT_VARIATOR_EV_CAM];
}

/* A kink's event value (k: RAMP_END .. HELIX_HI) from the variator's state */
static double kink_value(const struct cvt_model *m, const struct cvt_variator_state *var, int k)
{
	const struct cvt_variator *v = &m->var;
	switch (k) {
	case RAMP_END:
		return var->x_p - v->s.ramp_travel;
	case PROFILE_LO:
		return var->x_p - v->profile_lo;
	case PROFILE_HI:
		return var->x_p - v->profile_hi;
	case HELIX_LO:
		return var->x_s - v->s.helix.x[0];
	default:
		return var->x_s - v->s.helix.x[v->s.helix.n - 1];
	}
}

/* The roller ramp's end, x_p = ramp_travel: its angle stops changing there,
 * a kink of the thrust (doc/MODEL.md "Stiff corners"). */
static double ramp_end(const struct cvt_model *m, const struct cvt_slots *s, struct cvt_event_at *at)
{
	(void)s;
	const struct cvt_quantities *q = cvt_event_quantities(m, at);
	return q->has_var ? kink_value(m, &q->var, RAMP_END) : 1;
}

/* The ramp ends inside the travel (before the high stop) with a kink: a
 * short curved ramp. */
static int ramp_end_inside(const struct cvt_model *m)
{
	return m->var.k_ramp != 0 && m->var.s.ramp_travel < m->var.xp_max;
}

/* The profiles' table ends inside the travel (doc/MODEL.md "Ramp,
 * flyweight and helix profiles"): the primary's lever and the helix angle
 * go on straight (held) there, a kink of the thrust like the two-angle
 * ramp's end, and a restart in the same way. */
static double table_end(const struct cvt_model *m, struct cvt_event_at *at, int k)
{
	const struct cvt_quantities *q = cvt_event_quantities(m, at);
	return q->has_var ? kink_value(m, &q->var, k) : 1;
}

static double profile_lo(const struct cvt_model *m, const struct cvt_slots *s, struct cvt_event_at *at)
{
	(void)s;
	return table_end(m, at, PROFILE_LO);
}

static double profile_hi(const struct cvt_model *m, const struct cvt_slots *s, struct cvt_event_at *at)
{
	(void)s;
	return table_end(m, at, PROFILE_HI);
}

static double helix_lo(const struct cvt_model *m, const struct cvt_slots *s, struct cvt_event_at *at)
{
	(void)s;
	return table_end(m, at, HELIX_LO);
}

static double helix_hi(const struct cvt_model *m, const struct cvt_slots *s, struct cvt_event_at *at)
{
	(void)s;
	return table_end(m, at, HELIX_HI);
}

/* A table's end strictly inside the travel 0 .. x_max. */
static int end_inside(double x, double x_max)
{
	return x > 0 && x < x_max;
}

static const struct cvt_event_decl events[] = {
	[STOP_MIN] = { "ratio: low stop", stop_min },
	[STOP_MAX] = { "ratio: high stop", stop_max },
	[CAM] = { "torque cam: T_2 = 0", cam },
	[RAMP_END] = { "roller ramp: its end", ramp_end },
	[PROFILE_LO] = { "primary profile: its first point", profile_lo },
	[PROFILE_HI] = { "primary profile: its last point", profile_hi },
	[HELIX_LO] = { "helix_profile: its first point", helix_lo },
	[HELIX_HI] = { "helix_profile: its last point", helix_hi },
	[SLIDE_UP] = { "shift friction: upper band edge", slide_up },
	[SLIDE_DOWN] = { "shift friction: lower band edge", slide_down },
};
_Static_assert(CVT_COUNT(events) == NEVENTS, "one declaration per event");

static void init(struct cvt_model *m, const struct cvt_slots *s, double *y)
{
	y[s->y + RATIO] = m->p.start == CVT_START_STANDSTILL ? m->p.ratio_min : m->p.ratio0;
	y[s->y + SHIFT_TIME] = y[s->y + SHIFT_ANGLE] = 0;
}

/* The stop of a state from scratch (a start, a parameter change). */
static void lock(struct cvt_model *m, const struct cvt_slots *s, double t, const double *y)
{
	struct balance b = imbalance(m, t, y);
	double d = b.d, i = y[s->y + RATIO];
	struct forces *f = priv(m);
	f->slide = 0;
	if (friction(m) && b.has_var) {
		enum cvt_ratio_stop stop;
		cvt_friction_mode_of(&m->var, i, &b.var, &stop, &f->slide);
		f->stop = stop;
	} else {
		f->stop = i <= m->p.ratio_min && d <= 0 ? CVT_STOP_MIN :
			  i >= m->p.ratio_max && d >= 0 ? CVT_STOP_MAX : CVT_STOP_NONE;
	}
	f->cam_side = b.T_2 > 0;
}

/* Within this of zero the imbalance at a restart counts as the event's own
 * root (it decided the mode); beyond it, a jump elsewhere (the clutch
 * locking moves F_p*) lets the ratio off its stop. */
#define STOP_MARGIN 1e-9

/* The cam's corner matters only where T_2 can change sign: without a
 * coupling or with it rigid (a slipping clutch's T_2 has the slip's sign). */
/* its point: the variator with the torques of the point's T_2 */
static void point(const struct cvt_model *m, const struct cvt_slots *s, const struct cvt_quantities *q,
		  int with_dynamics, struct cvt_point *pt)
{
	(void)s;
	if (!with_dynamics || !q->has_var)
		return; /* no geometry at this ratio: belt_check's eval, if any */
	struct cvt_variator_state st = q->var;
	/* the sheave clamps with the rollers' thrust while it moves; held (on
	 * a stop, or no shift at w_f = 0: i' = 0) the stop takes the
	 * difference and the belt is clamped by its own reaction F_p*
	 * (doc/MODEL.md "Belt use"); with clutch primary nothing holds the
	 * sheave apart at ratio_min (the belt rides its bearing), so there
	 * the rollers' thrust is the clamp, as the slip's capacity has it
	 * (doc/MODEL.md "Belt slip and primary engagement") */
	int thrust_clamps = q->di != 0 || (m->p.clutch == CVT_CLUTCH_PRIMARY && stop_of(m) == CVT_STOP_MIN);
	cvt_variator_retorque(&m->var, &st, q->T_2, q->T_p, thrust_clamps);
	cvt_variator_rebalance(&m->var, &st, q->wf);
	cvt_variator_profile_state(&m->var, &st);
	cvt_forces_outputs(&st, pt);
	cvt_belt_check_outputs(&st, pt);
}

static int cam_watched(const struct cvt_model *m)
{
	return own_m(m, P_KAPPA) > 0 && (!m->coupling || m->coupling->rigid(m, cvt_coupling_slots(m)));
}

/*
 * The friction's modes at a restart (doc/MODEL.md "Shift friction and
 * hysteresis"): as at the stops, the mode an event gave stands while the
 * values lie within STOP_MARGIN of its root; beyond it (a command, the
 * clutch locking) the values decide.
 */
static void friction_modes(struct cvt_model *m, const struct balance *b, double i)
{
	struct forces *f = priv(m);
	/* beyond the kinetic edges (a slide goes on) and the static ones (one
	 * at rest leaves) */
	double up = b->d - b->up, down = -b->d - b->down;
	double leave_up = b->d - b->hold_up, leave_down = -b->d - b->hold_down;
	if (f->stop == CVT_STOP_MIN && leave_up > STOP_MARGIN) {
		f->stop = CVT_STOP_NONE;
		f->slide = 1;
	} else if (f->stop == CVT_STOP_MAX && leave_down > STOP_MARGIN) {
		f->stop = CVT_STOP_NONE;
		f->slide = -1;
	} else if (f->stop != CVT_STOP_NONE) {
		f->slide = 0;
	}
	if (f->stop == CVT_STOP_NONE) {
		if ((f->slide > 0 && up < -STOP_MARGIN) || (f->slide < 0 && down < -STOP_MARGIN))
			f->slide = 0;
		if (f->slide == 0)
			f->slide = leave_up > STOP_MARGIN ? 1 : leave_down > STOP_MARGIN ? -1 : 0;
		/* a slide from a stop into it: the stop holds (begin_segment) */
		if ((f->slide < 0 && i <= m->p.ratio_min) || (f->slide > 0 && i >= m->p.ratio_max)) {
			f->stop = f->slide < 0 ? CVT_STOP_MIN : CVT_STOP_MAX;
			f->slide = 0;
			f->against = 1;
		}
	}
	/* stuck watches both edges rising, a slide its own edge falling:
	 * a start within the margin on the far side moves the threshold past
	 * it (struct forces) */
	double scale = b->has_var ? fmax(b->var.F_p_target, 1) : 1;
	f->edge_up = f->edge_down = 0;
	if (f->stop == CVT_STOP_NONE && f->slide == 0) {
		f->edge_up = leave_up > 0 ? 2 * leave_up * scale : 0;
		f->edge_down = leave_down > 0 ? 2 * leave_down * scale : 0;
	} else if (f->stop == CVT_STOP_NONE) {
		double own = f->slide > 0 ? up : down;
		*(f->slide > 0 ? &f->edge_up : &f->edge_down) = own < 0 ? 2 * own * scale : 0;
	}
}

/* A kink's direction for a segment starting at t: the crossing out of the
 * side the state is on, or, where the segment starts at the kink's own
 * crossing, out of the side that crossing entered. */
static int kink_dir(const struct cvt_model *m, const struct forces *f, const struct balance *b, double t, int k)
{
	int side = f->kink_side[k - RAMP_END];
	if (!(side && t == f->kink_t[k - RAMP_END])) {
		double g = b->has_var ? kink_value(m, &b->var, k) : 1;
		side = g > 0 ? 1 : g < 0 ? -1 : 0;
	}
	return side > 0 ? -1 : side < 0 ? 1 : 0;
}

static void begin_segment(struct cvt_model *m, const struct cvt_slots *s, double t, const double *y,
			  int *dir)
{
	struct balance b = imbalance(m, t, y);
	double d = b.d;
	struct forces *f = priv(m);
	(void)s;
	f->against = 0;
	if (friction(m)) {
		friction_modes(m, &b, y[s->y + RATIO]);
	} else {
		double i = y[s->y + RATIO];
		/* With c_q > 0 (or a cam) the ratio's rate moves the locked
		 * torque and with it F_p*, so a stop has two balances: held
		 * (the stop's event) and free (the law's rate). The hold is
		 * consistent where the held balance pushes into the stop, the
		 * release where the free one leaves it; both can be, or
		 * neither (doc/MODEL.md "Stops with two balances"). */
		int at_stop = f->stop != CVT_STOP_NONE ||
			      (i <= m->p.ratio_min && d < -STOP_MARGIN) || (i >= m->p.ratio_max && d > STOP_MARGIN);
		if (at_stop) {
			int low = f->stop != CVT_STOP_NONE ? f->stop == CVT_STOP_MIN : i <= m->p.ratio_min;
			int kept = f->stop;
			f->stop = low ? CVT_STOP_MIN : CVT_STOP_MAX;
			double held = held_imbalance(m, t, y);
			int free_leaves = low ? d > STOP_MARGIN : d < -STOP_MARGIN;
			/* (a held balance within the margin of zero does not hold:
			 * the ratio that reached the high stop on the moped above
			 * had it at 1e-16, pulling away from then on) */
			int held_leaves = low ? held > -STOP_MARGIN : held < STOP_MARGIN;
			if (kept != CVT_STOP_NONE && free_leaves && held_leaves)
				f->stop = CVT_STOP_NONE; /* both leave: it goes */
			else
				/* held; where the held balance pulls away and the
				 * free ratio runs back in, it stays (it must not be
				 * passed) and the free balance's leaving is watched
				 * (the scooter with belt slip and c_q 1.8: held it
				 * pulled away, free it ran down past ratio_min,
				 * unwatched, to i = 0.001). A hold that pushes in
				 * stands whatever the free balance says, so that a
				 * restart (a command, an engine curve's point) does not
				 * choose: on the moped with k_shift 1 and c_q 0.4213 in
				 * engine braking at the high stop, any restart let the
				 * ratio fall to 0.60 within 1 ms and the clutch slip, at
				 * whatever instant it came */
				f->against = held_leaves;
		}
		f->slide = 0;
	}
	/* (held against with friction: not watched until the next restart
	 * decides again) */
	int stop_dir = f->against && friction(m) ? CVT_EVENT_OFF : 1;
	switch (f->stop) {
	case CVT_STOP_MIN:
		dir[STOP_MIN] = stop_dir;
		break;
	case CVT_STOP_MAX:
		dir[STOP_MAX] = stop_dir;
		break;
	default:
		if (!friction(m)) {
			dir[STOP_MIN] = -1;
			dir[STOP_MAX] = -1;
		} else if (f->slide != 0) {
			/* both stops: with c_q > 0 the rate can turn against the
			 * slide's sign before its edge's event (the locked torque
			 * moves F_p*), and a slide up watching only the high stop
			 * ran down through the low one to i = -9.6 with exit 0 (the
			 * scooter with c_q 1.13, F_fric_s 0.28, k_shift 0.0666) */
			dir[STOP_MIN] = -1;
			dir[STOP_MAX] = -1;
			dir[f->slide > 0 ? SLIDE_UP : SLIDE_DOWN] = -1;
		} else { /* stuck: the ratio does not move, the stops are not near */
			dir[SLIDE_UP] = 1;
			dir[SLIDE_DOWN] = 1;
		}
		break;
	}
	if (cam_watched(m))
		dir[CAM] = f->cam_side ? -1 : 1;
	/* a restart at the kink: no step straddles it (BDF's error control
	 * creeps across a kink of a stiff ramp; the presets' ramps end at or
	 * beyond the high stop, where it is never watched) */
	if (f->stop == CVT_STOP_NONE && ramp_end_inside(m))
		dir[RAMP_END] = kink_dir(m, f, &b, t, RAMP_END);
	if (f->stop == CVT_STOP_NONE) {
		const struct cvt_variator *v = &m->var;
		if (end_inside(v->profile_lo, v->xp_max))
			dir[PROFILE_LO] = kink_dir(m, f, &b, t, PROFILE_LO);
		if (end_inside(v->profile_hi, v->xp_max))
			dir[PROFILE_HI] = kink_dir(m, f, &b, t, PROFILE_HI);
		if (v->s.helix.n >= 2 && end_inside(v->s.helix.x[0], v->xs_max))
			dir[HELIX_LO] = kink_dir(m, f, &b, t, HELIX_LO);
		if (v->s.helix.n >= 2 && end_inside(v->s.helix.x[v->s.helix.n - 1], v->xs_max))
			dir[HELIX_HI] = kink_dir(m, f, &b, t, HELIX_HI);
	}
}

static void act(struct cvt_model *m, const struct cvt_slots *s, int k, int found, double t, double *y)
{
	(void)found;
	struct forces *f = priv(m);
	if (k == CAM) {
		f->cam_side = found > 0;
		return;
	}
	if (k >= RAMP_END && k <= HELIX_HI) { /* a restart only */
		f->kink_side[k - RAMP_END] = found > 0 ? 1 : -1;
		f->kink_t[k - RAMP_END] = t;
		return;
	}
	if (k == SLIDE_UP || k == SLIDE_DOWN) {
		int way = k == SLIDE_UP ? 1 : -1;
		if (f->slide == 0) { /* the imbalance beats the band: it slides */
			f->slide = way;
			return;
		}
		/* it sticks; where the band has no width (only the cam's friction,
		 * and no drive torque on it) the imbalance goes straight on to the
		 * other edge, whose rising root lies here and would not be seen */
		struct balance b = imbalance(m, t, y);
		f->slide = b.hold_up + b.hold_down <= STOP_MARGIN ? -way : 0;
		return;
	}
	if (f->stop != CVT_STOP_NONE) { /* the imbalance lets it go */
		f->slide = f->stop == CVT_STOP_MIN ? 1 : -1;
		f->stop = CVT_STOP_NONE;
		return;
	}
	/* a stop reached: the ratio sits exactly on it */
	f->stop = k == STOP_MIN ? CVT_STOP_MIN : CVT_STOP_MAX;
	f->slide = 0;
	y[s->y + RATIO] = k == STOP_MIN ? m->p.ratio_min : m->p.ratio_max;
}

/* Ide's law relaxes with the rate k_shift |wf| S, S = -d[(F_p - F_p*)/F_p*]/di
 * about 1 (doc/MODEL.md "The variator's forces law"): twice that is a safe bound. The
 * ramp's curvature adds d ln(cot phi)/dx dx_p/di <= k_ramp / (sin phi cos
 * phi) 2 tan(alpha) r_s,max: ~2 on the presets' ramps (a bound, twice
 * the share inside S ~ 1), ~1e7 on a ramp of a micrometre, whose corner is
 * then a stiff equilibrium that ERK8 could only creep along (doc/MODEL.md
 * "Stiff corners"). */
static double stiffness(const struct cvt_model *m, const struct cvt_slots *s, double t, const double *y)
{
	(void)t;
	const struct cvt_variator *v = &m->var;
	double phi_lo = fmin(v->s.phi_0, v->s.phi_1), phi_hi = fmax(v->s.phi_0, v->s.phi_1);
	/* sin phi cos phi = sin(2 phi)/2 is smallest at an end of [phi_lo, phi_hi] */
	double sc = 0.5 * fmin(sin(2 * phi_lo), sin(2 * phi_hi));
	double ramp = sc > 0 ? fabs(v->k_ramp) / sc * 2 * v->tan_alpha * v->rs_max : 0;
	/* a table's or the flyweight's lever, and a progressive helix: the
	 * same bound from their curvature (doc/MODEL.md "Ramp, flyweight and
	 * helix profiles") */
	if (v->profiled_primary)
		ramp = v->primary_curvature * 2 * v->tan_alpha * v->rs_max;
	ramp += v->helix_curvature * 2 * v->tan_alpha * v->rs_max;
	/* the bound is ~2x the curvature's share measured on the presets,
	 * where S ~ 1 already holds it: it counts where it exceeds that */
	return 2 * cvt_own_param(m, s, P_K_SHIFT) * fabs(y[CVT_Z_WF]) * fmax(1, 0.5 * ramp);
}

static const char *mode_text(const struct cvt_model *m, const struct cvt_slots *s)
{
	(void)s;
	static const char *const words[] = { "ratio off the stops", "ratio on the low stop", "ratio on the high stop" };
	enum cvt_ratio_stop stop = stop_of(m);
	if (stop == CVT_STOP_NONE && friction(m)) {
		int slide = slide_of(m);
		return slide > 0 ? "shifting up" : slide < 0 ? "shifting down" : "ratio stuck in the friction band";
	}
	return stop <= CVT_STOP_MAX ? words[stop] : NULL;
}

int cvt_forces_refuses(const struct cvt_params *p, int ratio_cmd, const struct cvt_param_info *pi,
		       struct cvt_error *err)
{
	static const char *const names[] = { [CVT_ACCELERATE] = "accelerate", [CVT_DECELERATE] = "decelerate",
					     [CVT_HOLD] = "hold", [CVT_RATIO] = "ratio" };
	static const char why[] = "does not apply with ratio_law = forces: the rollers, the contra "
				  "spring and the torque cam set the ratio (change the throttle instead)";
	if (p->ratio_law != CVT_LAW_FORCES)
		return 0;
	if (ratio_cmd >= 0 && ratio_cmd < (int)CVT_COUNT(names) && names[ratio_cmd])
		return cvt_error_set(err, "'%s' %s", names[ratio_cmd], why);
	if (pi && !strcmp(pi->name, "rate"))
		return cvt_error_set(err, "rate %s", why);
	return 0;
}

static int command(struct cvt_model *m, double t, const double *y, enum cvt_ratio_command cmd,
		   double value, struct cvt_error *err)
{
	(void)t;
	(void)y;
	(void)value;
	return cvt_forces_refuses(&m->p, (int)cmd, NULL, err);
}

static int check(const struct cvt_model *m, const struct cvt_params *next, double t, const double *y,
		 int at_start, const char *what, struct cvt_error *err)
{
	if (next->rate != m->p.rate && cvt_forces_refuses(&m->p, -1, cvt_param_find("rate"), err))
	{
		cvt_error_prefix(err, "%s", what);
		return -1;
	}
	/* the ratio is a state: a stop moved past it mid-run would leave the
	 * sheaves outside their travel, where no event watches them (ratio_min
	 * x2.188 at 4.591 s on the moped with c_q 2.44: the clutch's slip loss
	 * went to -382 J; doc/MODEL.md "Mid-run changes") */
	double i = ratio(m, t, y);
	int stops_move = next->ratio_min != m->p.ratio_min || next->ratio_max != m->p.ratio_max;
	if (!at_start && stops_move && (i < next->ratio_min || i > next->ratio_max))
		return cvt_error_set(err, "%s: the ratio is %s at t = %s s, %s the new range %s .. %s; a stop "
				     "cannot move past the sheaves mid-run (set it before the run, or "
				     "when the ratio is inside)", what, cvt_num(i).s, cvt_num(t).s,
				     i < next->ratio_min ? "below" : "above", cvt_num(next->ratio_min).s,
				     cvt_num(next->ratio_max).s);
	return 0;
}

const struct cvt_component cvt_comp_forces = {
	.name = "forces",
	.private_size = sizeof(struct forces),
	.params = params,
	.nparams = CVT_COUNT(params),
	.channels = channels,
	.nchannels = CVT_COUNT(channels),
	.nout = NOUT,
	.states = states,
	.nstates = NSTATES,
	.ledger = ledger,
	.nledger = NLEDGER,
	.events = events,
	.nevents = NEVENTS,
	.present = present,
	.init = init,
	.lock = lock,
	.begin_segment = begin_segment,
	.act = act,
	.kinematics = kinematics,
	.derivs = derivs,
	.stiffness = stiffness,
	.point = point,
	.mode_text = mode_text,
};

const struct cvt_ratio_law cvt_ratio_forces = {
	.component = &cvt_comp_forces,
	.ratio = ratio,
	.rate = rate,
	.command = command,
	.check = check,
	.shift = shift,
};
