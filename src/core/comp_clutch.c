/*
 * The final drive and the centrifugal clutch (doc/MODEL.md "Final drive and
 * clutch", clutch.h). The clutch's state is the bell's speed wb; its modes are
 * slipping forward, slipping back and locked (the slip direction is a
 * mode, frozen between events), and while locked the power's direction
 * through the CVT (the sign of J_f B + J_b i A, an event). Its events:
 * the shoes' engagement corner (restart only), lock (the slip falls
 * through zero; the clutch locks if the torque that keeps it locked fits
 * the capacity, else the slip reverses), unlock (that torque leaves the
 * capacity). The ledger gains the slip loss T_c (w_2 - wb); the bell's
 * kinetic energy is stored.
 *
 * It is the model's coupling (model.h): it owns the final drive's input
 * (w_out, its acceleration, T_2) and the power's direction through the
 * CVT. Its modes and its spec are private, its capacity and the locked
 * power's direction its own quantities; the others read what it publishes.
 *
 * The same machinery is the belt slipping on the primary (`clutch
 * primary`, cvt_comp_belt_slip below; doc/MODEL.md "Belt slip and primary
 * engagement"): the same locked and slipping equations with the belt's
 * capacity from the primary's clamp force in place of the shoes', and the
 * secondary side's inertia J_secondary in place of the bell's. Its state
 * is then the secondary's speed, its ledger term the belt's slip loss.
 *
 * With `belt_slip on` and a shoe clutch both are present, two couplings in
 * series (model.h struct cvt_coupling): the belt first, between the
 * primary and the secondary (J_secondary with the shoes' carrier), the
 * shoes next, between the secondary and the bell. The belt's torque then
 * asks the shoes' load (their friction torque while they slip, the bell's
 * inertia and the spring's load while they are locked), and each keeps its
 * input and output speeds, accelerations and torque in its own quantities
 * (doc/MODEL.md "Belt slip and primary engagement").
 */
#include "cvtbench/core/components.h"
#include "cvtbench/core/channels.h"

#include <math.h>
#include <string.h>

enum { WB, NSTATES };
static const struct cvt_state_decl states[] = {
	[WB] = { "wb", "rad/s", 1, 0 },
};
_Static_assert(CVT_COUNT(states) == NSTATES, "one declaration per state");

/* the belt's: the secondary side's speed */
static const struct cvt_state_decl belt_states[] = {
	[WB] = { "w_secondary", "rad/s", 1, 0 },
};
_Static_assert(CVT_COUNT(belt_states) == NSTATES, "one declaration per state");

enum { SLIP, NLEDGER };
static const struct cvt_ledger_decl ledger[] = {
	[SLIP] = { "clutch slip loss", CVT_LEDGER_LOSS },
};
_Static_assert(CVT_COUNT(ledger) == NLEDGER, "one declaration per ledger term");
static const struct cvt_ledger_decl belt_ledger[] = {
	[SLIP] = { "belt slip loss", CVT_LEDGER_LOSS },
};
_Static_assert(CVT_COUNT(belt_ledger) == NLEDGER, "one declaration per ledger term");

/* its private block */
struct clutch {
	/* the belt's: J_bell is the secondary side's inertia, the shoes unused */
	struct cvt_clutch_spec spec;
	int mode;   /* enum cvt_clutch_mode */
	int sides;  /* the engagement event's side (restart only) */
	int belt;   /* the belt on the primary (clutch = primary, belt_slip = on), not shoes */
	/* the belt with a shoe clutch behind it (belt_slip = on): its clamp is
	 * the one "Belt use" gives, F_p* on a stop, which the torque moves */
	int held;
	int place;  /* its place in the chain of couplings (0: the first) */
	/* locked on the fold at the cam's corner, in its sliding mode
	 * (doc/MODEL.md "The fold's sliding mode"); 0 in every other mode */
	int fold;
	/* locked on the near root, the stable one above the cam's corner,
	 * which it keeps while it exists (c_q > 0: doc/MODEL.md "The fold's
	 * sliding mode") */
	int near;
	/* locked off the fold, the side of the cam's corner its torque is on,
	 * which the fold's event watches it leave (-1: not known yet) */
	int below;
	/* a restart's question to torque(): measure the corner (FOLD_Q) */
	int probe;
	/* where the power direction's event last fired: a segment starting
	 * there takes the direction it gave, one starting elsewhere the one
	 * the locked torque has (begin_segment) */
	double direction_t;
};

/* its own quantities: the capacity in the current direction, the locked
 * power's direction, the capacities of both directions (on its torque);
 * its input's and output's speeds and accelerations, its torque, and the
 * load the next coupling (or the final drive) puts on its output */
enum { T_CC, LOCK_DIRECTION, CAP_FWD, CAP_BACK, W_IN, W_OUT, DW_IN, DW_OUT, T_OWN, LOAD_J, LOAD_T,
       /* the fold (doc/MODEL.md "The fold's sliding mode"): at a probe,
        * where the corner is a kink maximum of h, sigma / |h'(0+)| (the
        * near root's height above the corner), else NAN; in the mode, its
        * exit event's value. One slot: two couplings' own quantities fill
        * CVT_MAX_OWN */
       FOLD_Q, NOWN };

static struct clutch *priv(struct cvt_model *m, const struct cvt_slots *s)
{
	return cvt_private(m, s);
}

static const struct clutch *cpriv(const struct cvt_model *m, const struct cvt_slots *s)
{
	return cvt_private_c(m, s);
}

static int present(const struct cvt_params *p)
{
	return p->clutch == CVT_CLUTCH_SHOE;
}

static int belt_present(const struct cvt_params *p)
{
	return p->clutch == CVT_CLUTCH_PRIMARY || p->belt_slip;
}

/* ---- its rows of the parameter and channel tables ---- */

static const char *const clutch_words[] = { "off", "shoe", "primary", NULL };
/* the word before the belt's engagement existed */
static const char *const clutch_aliases[] = { "on", "shoe", NULL };

/* its own parameters (struct cvt_params.own), in the order of its rows */
enum { N_SHOES, M_SHOE, R_SHOE, F_SHOE, MU_CLUTCH, R_DRUM, J_BELL, SELF_ENERGISE };

static const struct cvt_param_info params[] = {
	CVT_PARAM_WORD_ALIAS_ROW("clutch", clutch, clutch_words, clutch_aliases, 0, 3, CVT_PARAM_PARTS, 0, "how the drive engages: off (no clutch), shoe (centrifugal clutch between the secondary and the final drive), primary (the belt carries nothing until the primary's sheaves clamp it, and slips past its capacity)"),
	CVT_PARAM_OWN_ROW("n_shoes", N_SHOES, "-", 1, 3, 1, 12, CVT_PARAM_INTEGER, "clutch shoes"),
	CVT_PARAM_OWN_ROW("m_shoe", M_SHOE, "g", 1e-3, 90, 0, 5000, CVT_PARAM_OPEN_MIN, "mass of each shoe"),
	CVT_PARAM_OWN_ROW("r_shoe", R_SHOE, "mm", 1e-3, 45, 0, 500, CVT_PARAM_OPEN_MIN, "radius of a shoe's centre of gravity (inside R_drum)"),
	CVT_PARAM_OWN_ROW("F_shoe", F_SHOE, "N", 1, 80.5, 0, 1e5, 0, "shoe spring force per shoe: first torque at sqrt(F_shoe/(m_shoe r_shoe))"),
	CVT_PARAM_OWN_ROW("mu_clutch", MU_CLUTCH, "-", 1, 0.4, 0, 2, CVT_PARAM_OPEN_MIN, "clutch lining friction"),
	CVT_PARAM_OWN_ROW("R_drum", R_DRUM, "mm", 1e-3, 62.5, 0, 500, CVT_PARAM_OPEN_MIN, "clutch drum radius"),
	CVT_PARAM_OWN_ROW("J_bell", J_BELL, "kg*m^2", 1, 0.004, 1e-6, 10, 0, "clutch bell inertia"),
	CVT_PARAM_OWN_ROW("self_energise", SELF_ENERGISE, "-", 1, 1.3, 1, 2, 0, "leading-shoe factor in drive; 1/(1 + (1 - 1/s)) on overrun (1: floating shoes)"),
};

/* The clutch's spec (clutch.h) from its own parameters at first. */
static void spec_of(const struct cvt_params *p, int first, struct cvt_clutch_spec *c)
{
	const double *v = p->own + first;
	c->n_shoes = (int)v[N_SHOES];
	c->m_shoe = v[M_SHOE];
	c->r_shoe = v[R_SHOE];
	c->F_shoe = v[F_SHOE];
	c->mu = v[MU_CLUTCH];
	c->R_drum = v[R_DRUM];
	c->J_bell = v[J_BELL];
	c->self_energise = v[SELF_ENERGISE];
}

static int check_params(const struct cvt_params *p, int first, struct cvt_error *err)
{
	struct cvt_clutch_spec c;
	spec_of(p, first, &c);
	if (cvt_clutch_check(&c, err))
		return cvt_error_prefix(err, "clutch");
	return 0;
}

/* the belt's own parameters (its rows follow the clutch's) */
enum { BELT_GAP, J_SECONDARY };

static const char *const off_on_words[] = { "off", "on", NULL };

static const struct cvt_param_info belt_params[] = {
	CVT_PARAM_OWN_ROW("belt_gap", BELT_GAP, "mm", 1e-3, 0, 0, 100, 0, "clutch = primary: sheave travel from its rest to the belt; the rollers first clamp the belt past F_p0 + k_p belt_gap"),
	CVT_PARAM_OWN_ROW("J_secondary", J_SECONDARY, "kg*m^2", 1, 0.01, 1e-12, 10, 0, "clutch = primary or belt_slip = on: inertia of the secondary pulley and what turns with it (the shoes' carrier), on its own side of the belt"),
	CVT_PARAM_WORD_ROW("belt_slip", belt_slip, off_on_words, 0, 2, CVT_PARAM_PARTS, 0, "with clutch = shoe (ratio_law = forces): the belt slips on the primary too, past the capacity of its clamp; Jf is then the primary side alone"),
};

double cvt_belt_gap(const struct cvt_params *p)
{
	return p->own[cvt_component_param_base(&cvt_comp_belt_slip) + BELT_GAP];
}

/* the belt's spec: no shoes, the secondary side in the bell's place */
static void belt_spec_of(const struct cvt_params *p, int first, struct cvt_clutch_spec *c)
{
	memset(c, 0, sizeof *c);
	c->J_bell = p->own[first + J_SECONDARY];
}

static int belt_check_params(const struct cvt_params *p, int first, struct cvt_error *err)
{
	(void)first;
	if (p->belt_slip && p->clutch == CVT_CLUTCH_PRIMARY)
		return cvt_error_set(err, "belt_slip = on needs clutch = shoe: with clutch = primary the belt "
				     "already slips on the primary");
	if (p->belt_slip && p->clutch != CVT_CLUTCH_SHOE)
		return cvt_error_set(err, "belt_slip = on needs clutch = shoe: it is the belt's slip with a shoe "
				     "clutch behind it (clutch = primary: the belt slips without one)");
	if (p->belt_slip && p->ratio_law != CVT_LAW_FORCES)
		return cvt_error_set(err, "belt_slip = on needs ratio_law = forces: the belt's clamp is the "
				     "variator's force balance, which only the forces law has");
	if (p->ratio_law != CVT_LAW_FORCES)
		return cvt_error_set(err, "clutch = primary needs ratio_law = forces: the belt is clamped "
				     "by the primary's rollers, whose thrust only the forces law has");
	return 0;
}

#define TO_RPM (60.0 / (2 * 3.14159265358979323846))

/* its outputs in a point (struct cvt_point.out), each a channel row: the
 * shoes' torque, capacity, bell speed and state; the belt's state, slip
 * speed, torque, capacity and secondary speed */
enum { OUT_T_CLUTCH, OUT_T_CLUTCH_CAP, OUT_N_BELL, OUT_CLUTCH_STATE, NOUT_CLUTCH };
enum { OUT_STATE, OUT_SLIP_SPEED, OUT_T_BELT, OUT_T_BELT_CAP, OUT_N_SECONDARY, NOUT_BELT };

static int with_clutch(const struct cvt_params *p) { return p->clutch == CVT_CLUTCH_SHOE; }

/* its rows, in the order of the table (cvt_engagement_rows names three) */
enum { ROW_T_CLUTCH, ROW_T_CLUTCH_CAP, ROW_N_BELL, ROW_CLUTCH_STATE };
static const struct cvt_channel_info channels[] = {
	/* T_2 alone, the shoes' own torque behind a slipping belt */
	[ROW_T_CLUTCH] = { "T_clutch", "N*m", "N*m", 1, 0, "torque through the clutch T_2", NULL, with_clutch, OUT_T_CLUTCH },
	[ROW_T_CLUTCH_CAP] = { "T_clutch_cap", "N*m", "N*m", 1, 0, "capacity in its slip direction (locked: the carried torque's)", NULL, with_clutch, OUT_T_CLUTCH_CAP },
	[ROW_N_BELL] = { "n_bell_rpm", "rpm", "rpm", 1, 0, "clutch bell speed", NULL, with_clutch, OUT_N_BELL },
	[ROW_CLUTCH_STATE] = { "clutch_state", "-", "-", 1, 0, "clutch: 0 open, 1 slipping, 2 locked", NULL, with_clutch, OUT_CLUTCH_STATE },
};

static int with_belt(const struct cvt_params *p) { return p->clutch == CVT_CLUTCH_PRIMARY || p->belt_slip; }

enum { ROW_BELT_SLIP, ROW_BELT_SLIP_SPEED, ROW_T_BELT, ROW_T_BELT_CAP, ROW_N_SECONDARY };
static const struct cvt_channel_info belt_channels[] = {
	[ROW_BELT_SLIP] = { "belt_slip", "-", "-", 1, 0, "belt on the primary: 0 free (not clamped), 1 slipping, 2 gripping", NULL, with_belt, OUT_STATE },
	[ROW_BELT_SLIP_SPEED] = { "belt_slip_speed", "rad/s", "rad/s", 1, 0, "belt slip referred to the secondary, i w_f - w_secondary", NULL, with_belt, OUT_SLIP_SPEED },
	[ROW_T_BELT] = { "T_belt", "N*m", "N*m", 1, 0, "torque the belt delivers to the secondary T_2", NULL, with_belt, OUT_T_BELT },
	[ROW_T_BELT_CAP] = { "T_belt_cap", "N*m", "N*m", 1, 0, "belt capacity on the secondary, T_cap,1/(e i), in its slip direction (gripping: the carried torque's)", NULL, with_belt, OUT_T_BELT_CAP },
	[ROW_N_SECONDARY] = { "n_secondary_rpm", "rpm", "rpm", 1, 0, "secondary pulley speed", NULL, with_belt, OUT_N_SECONDARY },
};

void cvt_engagement_rows(const struct cvt_params *p, struct cvt_engagement_rows *r)
{
	int shoe = p->clutch == CVT_CLUTCH_SHOE;
	if (!shoe && p->clutch != CVT_CLUTCH_PRIMARY) {
		r->state = r->torque = r->capacity = -1;
		return;
	}
	/* the shoes are the last coupling wherever they are (stage 1) */
	int first = cvt_channel_first_row(shoe ? &cvt_comp_clutch : &cvt_comp_belt_slip);
	r->state = first + (shoe ? ROW_CLUTCH_STATE : ROW_BELT_SLIP);
	r->torque = first + (shoe ? ROW_T_CLUTCH : ROW_T_BELT);
	r->capacity = first + (shoe ? ROW_T_CLUTCH_CAP : ROW_T_BELT_CAP);
}

static void setup_as(struct cvt_model *m, const struct cvt_slots *s, int belt)
{
	struct clutch *c = priv(m, s);
	c->belt = belt;
	c->held = belt && m->p.clutch == CVT_CLUTCH_SHOE;
	c->place = cvt_coupling_place(m, s);
	c->direction_t = NAN;
	if (c->belt)
		belt_spec_of(&m->p, s->param, &c->spec);
	else
		spec_of(&m->p, s->param, &c->spec);
}

static void setup(struct cvt_model *m, const struct cvt_slots *s)
{
	setup_as(m, s, 0);
}

static void belt_setup(struct cvt_model *m, const struct cvt_slots *s)
{
	setup_as(m, s, 1);
}

static void params_changed(struct cvt_model *m, const struct cvt_slots *s, const struct cvt_params *prev,
			   double t, int at_start)
{
	(void)prev;
	(void)t;
	(void)at_start;
	setup_as(m, s, cpriv(m, s)->belt);
}

/* ---- T_2 (called by the CVT's dynamics) ---- */

struct shift_ctx {
	const struct cvt_model *m;
	struct cvt_quantities *q;
	struct cvt_clutch_line *line; /* its A less the shift friction's torque */
	double A;
};

static double shift_at(double T_2, void *ctx)
{
	struct shift_ctx *c = ctx;
	c->q->T_2 = T_2;
	c->m->law->shift(c->m, c->q);
	/* the shift friction's torque on the primary (doc/MODEL.md "Shift
	 * friction and hysteresis") loads the flywheel beside e i T_2: the
	 * locked line's A = T_e - T_bf - T_fric, at this iterate's i' */
	c->line->A = c->q->T_fric != 0 ? c->A - c->q->T_fric : c->A;
	return c->q->di;
}

#define LOCK_TOL 1e-10 /* N*m, relative to 1 + |T_s / N|: the fixed point's tolerance */
/* The fold (doc/MODEL.md "The fold's sliding mode"): the corner's one-sided
 * slopes over FOLD_DELTA, the near root within FOLD_REACH of the corner (both
 * N*m relative to 1 + |T_s / N|), and the boundary layer's gain: the torque
 * settles within 1/FOLD_GAIN of the sliding torque at FOLD_GAIN times the
 * shift's own rate */
#define FOLD_DELTA 1e-6
#define FOLD_REACH 1e-6
#define FOLD_GAIN 1e3

/*
 * The capacities of both directions on T_2 (own[CAP_FWD], own[CAP_BACK]):
 * the shoes' at their input's speed, or the belt's from the primary's
 * clamp force, the rollers' thrust less the primary spring at belt
 * contact, F_1 = max(0, F_p) (doc/MODEL.md "Belt slip and primary
 * engagement"), referred to the secondary through i and the efficiency.
 */
static void shoe_capacities(const struct clutch *c, double *own)
{
	cvt_clutch_capacities(&c->spec, own[W_IN], &own[CAP_FWD], &own[CAP_BACK]);
}

static void belt_capacities(const struct cvt_model *m, struct cvt_quantities *q, double *own)
{
	double T_cap1 = q->has_var ? cvt_belt_capacity(&m->var, fmax(0, q->var.F_p), q->var.g.rp) : 0;
	cvt_belt_slip_capacities(T_cap1, q->i, m->p.eta, m->p.eta_mode == CVT_ETA_PAPER, &own[CAP_FWD],
				 &own[CAP_BACK]);
}

/*
 * The held belt's capacities (belt_slip on) at the torque q's variator and
 * shift rate were made for: the clamp "Belt use" gives, the rollers'
 * thrust F_p while they move the sheave (i' != 0), else the belt's own
 * reaction F_p* = Q F_s, which the torque moves through the cam and Q
 * (doc/MODEL.md "Belt slip and primary engagement"); held_capacities makes
 * them for T_2 = T first.
 */
static void held_capacities_here(const struct cvt_model *m, struct cvt_quantities *q, double *own)
{
	double T_cap1 = 0;
	if (q->has_var) {
		double F_1 = q->di != 0 && q->var.F_p > 0 ? q->var.F_p : q->var.F_p_target;
		T_cap1 = cvt_belt_capacity(&m->var, F_1, q->var.g.rp);
	}
	cvt_belt_slip_capacities(T_cap1, q->i, m->p.eta, m->p.eta_mode == CVT_ETA_PAPER, &own[CAP_FWD],
				 &own[CAP_BACK]);
}

static void held_capacities(const struct cvt_model *m, struct cvt_quantities *q, double T, double *own)
{
	q->T_2 = T;
	m->law->shift(m, q);
	held_capacities_here(m, q, own);
}

/*
 * The held belt slipping in direction dir: T_2 = dir C(T_2), C its
 * capacity in that direction, which is affine in |T_2| on that side of the
 * cam's corner (F_s and Q F_s are), C = C_0 + C_1 |T_2|: two evaluations
 * give the line, and |T_2| = C_0 / (1 - C_1). C_1 >= 1 (the clamp grows
 * faster than the torque) has no slip that way, and no unlock reaches it;
 * a slip started there takes C_0 (doc/MODEL.md "Belt slip and primary
 * engagement").
 */
static double held_slip_torque(const struct cvt_model *m, struct cvt_quantities *q, int dir, double *own)
{
	int k = dir > 0 ? CAP_FWD : CAP_BACK;
	held_capacities(m, q, 0, own);
	double C_0 = own[k], T_1 = fmax(C_0, 1);
	held_capacities(m, q, dir * T_1, own);
	double C_1 = (own[k] - C_0) / T_1;
	double T = dir * (C_1 < 1 ? C_0 / (1 - C_1) : C_0);
	held_capacities(m, q, T, own);
	return T;
}

/* T_2, the torque the secondary delivers: the slipping clutch's torque, or
 * the locked clutch's T_req, which in the forces law solves the loop with
 * the shift rate (q->di); the capacity in its own quantities. The first
 * coupling's (struct cvt_coupling): the load on its output is the next
 * one's, or the final drive's. */
static void torque(const struct cvt_model *m, const struct cvt_slots *s, struct cvt_quantities *q)
{
	const struct cvt_params *p = &m->p;
	const struct clutch *c = cpriv(m, s);
	double *own = q->own + s->own;
	own[LOCK_DIRECTION] = NAN;
	cvt_coupling_next_load(m, c->place, q, &own[LOAD_J], &own[LOAD_T]);
	/* the held belt's move with the torque (held_capacities); one call
	 * site each, inlined */
	if (!c->belt)
		shoe_capacities(c, own);
	else if (!c->held)
		belt_capacities(m, q, own);
	enum cvt_clutch_mode mode = (enum cvt_clutch_mode)c->mode;
	if (mode != CVT_CLUTCH_LOCKED) {
		int dir = cvt_clutch_mode_dir(mode);
		if (c->held) {
			q->T_2 = held_slip_torque(m, q, dir, own);
			own[T_CC] = own[dir > 0 ? CAP_FWD : CAP_BACK];
		} else {
			own[T_CC] = own[dir > 0 ? CAP_FWD : CAP_BACK];
			q->T_2 = dir * own[T_CC];
			if (m->law->shift)
				m->law->shift(m, q);
		}
		own[T_OWN] = q->T_2;
		return;
	}
	struct cvt_clutch_line l = {
		.J_f = p->Jf, .A = q->T_e - q->T_bf, .T_load = own[LOAD_T],
		.i = q->i, .w_f = q->wf, .eta = p->eta, .eta_paper = p->eta_mode == CVT_ETA_PAPER,
		.e_mode = m->modes.power_back ? -1 : 1,
	};
	/* what the next coupling holds locked to the output turns with it */
	struct cvt_clutch_spec joined;
	const struct cvt_clutch_spec *spec = &c->spec;
	if (own[LOAD_J] != 0) {
		joined = c->spec;
		joined.J_bell += own[LOAD_J];
		spec = &joined;
	}
	struct cvt_clutch_locked r;
	if (m->law->shift && c->probe) {
		/* the corner's kink and depth, for a restart's decision */
		struct shift_ctx ctx = { m, q, &l, l.A };
		struct cvt_clutch_fold f;
		(void)cvt_clutch_fold_at(spec, &l, shift_at, &ctx, FOLD_DELTA * (1 + fabs(l.T_load)), 0, &f);
		own[FOLD_Q] = f.d_minus > 0 && f.d_plus < 0 ? f.sigma / -f.d_plus : NAN;
	}
	if (m->law->shift && c->fold) {
		struct shift_ctx ctx = { m, q, &l, l.A };
		double u, leave;
		if (cvt_clutch_fold_layer(spec, &l, shift_at, &ctx, FOLD_GAIN, &r, &u, &leave) == 0) {
			/* the ratio moves at the sliding rate; the thrusts are
			 * those of the torque carried (the last trial) */
			q->di = u;
			if (!c->probe)
				own[FOLD_Q] = leave;
		} else { /* w_f <= 0: no layer; the mode ends at once */
			(void)shift_at(0, &ctx);
			cvt_clutch_locked_eval(spec, &l, q->di, &r);
			if (!c->probe)
				own[FOLD_Q] = -1;
		}
	} else if (m->law->shift && c->near) {
		/* the near root: h falls through it from h(0) = sigma > 0
		 * (h' = G - 1 < -1 above the corner); past the fold (sigma <= 0,
		 * inside a step) sigma itself, which meets the near root at the
		 * corner, so the fold's event finds T = 0 there */
		struct shift_ctx ctx = { m, q, &l, l.A };
		double tol = LOCK_TOL * (1 + fabs(l.T_load));
		if (cvt_clutch_locked_solve_within(spec, &l, shift_at, &ctx, 0, own[CAP_FWD], tol, &r) != 0) {
			struct cvt_clutch_locked r0;
			cvt_clutch_locked_eval(spec, &l, shift_at(0, &ctx), &r0);
			if (r0.T_req <= 0)
				r = r0;
			else /* the root lies past the capacity: the unlock's */
				(void)cvt_clutch_locked_solve(spec, &l, shift_at, &ctx, tol, &r);
		}
	} else if (m->law->shift) {
		struct shift_ctx ctx = { m, q, &l, l.A };
		/* converges in ~4 evaluations (doc/MODEL.md "Final drive and clutch"); a
		 * failure leaves the last iterate, whose error the ledger shows */
		double tol = LOCK_TOL * (1 + fabs(l.T_load));
		/* in the solver's steps from the last root where the fixed point
		 * has one root (i' falls with T_2 and T_req rises with i' at w_f
		 * >= 0: h' <= -1), elsewhere from the load (doc/MODEL.md "Locked
		 * solve's warm start") */
		struct cvt_clutch_warm *warm =
			q->warm && q->shift_falls && q->wf >= 0 && !c->held ? &q->warm[c->place] : NULL;
		int against = cvt_clutch_locked_solve_warm(spec, &l, shift_at, &ctx, tol, warm, &r) == 1;
		/* the shift's quantities (q->di, q->var, T_fric) are those of
		 * the last trial, the root's (clutch.h): a shift made again at
		 * T_req would move i' off the T_req the locked equations give,
		 * and the secondary off its balance */
		double T_trial = q->T_2;
		if (c->held)
			held_capacities_here(m, q, own);
		/* a root past the capacities, or one the torque does not flow
		 * to from the load, while a stable one lies inside them (a stiff
		 * shift law): the lock holds on the inside one that the torque
		 * reaches from the load (doc/MODEL.md "Clutch unlock") */
		if (against || r.T_req > own[CAP_FWD] || r.T_req < -own[CAP_BACK]) {
			struct cvt_clutch_locked in;
			if (cvt_clutch_locked_solve_within(spec, &l, shift_at, &ctx, -own[CAP_BACK],
							   own[CAP_FWD], tol, &in) == 0) {
				r = in;
				T_trial = q->T_2;
				if (warm) /* the next solve from the load again */
					warm->ok = 0;
			}
			/* without one, the root kept is the first solve's: its
			 * shift quantities again, not the search's last trial */
			if (q->T_2 != T_trial)
				(void)shift_at(T_trial, &ctx);
			if (c->held)
				held_capacities_here(m, q, own);
		}
	} else {
		cvt_clutch_locked_eval(spec, &l, q->di, &r);
	}
	q->T_2 = r.T_req;
	own[T_OWN] = r.T_req;
	own[LOCK_DIRECTION] = r.direction;
	own[T_CC] = own[r.T_req >= 0 ? CAP_FWD : CAP_BACK];
}

/* A next coupling's load on its input body (struct cvt_coupling.load):
 * slipping, its friction torque; locked, its output's inertia and the load
 * on that (doc/MODEL.md "Belt slip and primary engagement"). */
static void load(const struct cvt_model *m, const struct cvt_slots *s, struct cvt_quantities *q, double *J,
		 double *T)
{
	const struct clutch *c = cpriv(m, s);
	double *own = q->own + s->own;
	own[LOCK_DIRECTION] = NAN;
	shoe_capacities(c, own); /* the belt is always the first */
	cvt_coupling_next_load(m, c->place, q, &own[LOAD_J], &own[LOAD_T]);
	enum cvt_clutch_mode mode = (enum cvt_clutch_mode)c->mode;
	if (mode != CVT_CLUTCH_LOCKED) {
		int dir = cvt_clutch_mode_dir(mode);
		own[T_CC] = own[dir > 0 ? CAP_FWD : CAP_BACK];
		own[T_OWN] = dir * own[T_CC];
		*J = 0;
		*T = own[T_OWN];
		return;
	}
	*J = c->spec.J_bell + own[LOAD_J];
	*T = own[LOAD_T];
}

/* ---- modes and events ---- */

static enum cvt_clutch_mode mode_of(const struct cvt_model *m, const struct cvt_slots *s)
{
	return (enum cvt_clutch_mode)cpriv(m, s)->mode;
}

/* its input's speed from a state alone (the events that need no
 * quantities): the secondary's w_2 = i w_f for the first, the one before's
 * output for the next */
static double input_speed(const struct cvt_model *m, const struct cvt_slots *s, double t, const double *y)
{
	return cvt_coupling_input_speed(m, cpriv(m, s)->place, t, y);
}

static double output_speed(const struct cvt_model *m, const struct cvt_slots *s, double t, const double *y)
{
	return mode_of(m, s) == CVT_CLUTCH_LOCKED ? input_speed(m, s, t, y) : y[s->y + WB];
}

static double engage_speed(const struct cvt_model *m, const struct cvt_slots *s);

/* the shoes' engagement speed; the belt's: its clamp force F_p, whose
 * zero is the corner of max(0, F_p) (the belt first carries torque); the
 * held belt's clamp has no such corner (F_p* > 0 clamps it at rest) */
static double engage(const struct cvt_model *m, const struct cvt_slots *s, struct cvt_event_at *at)
{
	const struct clutch *c = cpriv(m, s);
	if (c->held)
		return 1;
	if (c->belt) {
		const struct cvt_quantities *q = cvt_event_quantities(m, at);
		return q->has_var ? q->var.F_p : -1;
	}
	return input_speed(m, s, at->t, at->y) - engage_speed(m, s);
}

static double lock_value(const struct cvt_model *m, const struct cvt_slots *s, struct cvt_event_at *at)
{
	double w_2 = input_speed(m, s, at->t, at->y);
	return cvt_clutch_mode_dir(mode_of(m, s)) * (w_2 - at->y[s->y + WB]);
}

static double unlock_value(const struct cvt_model *m, const struct cvt_slots *s, struct cvt_event_at *at)
{
	if (mode_of(m, s) != CVT_CLUTCH_LOCKED)
		return 1;
	const struct cvt_quantities *q = cvt_event_quantities(m, at);
	const double *own = q->own + s->own;
	return cvt_coupling_unlock_margin(own[CAP_FWD], own[CAP_BACK], own[T_OWN]);
}

static double direction_value(const struct cvt_model *m, const struct cvt_slots *s, struct cvt_event_at *at)
{
	return cvt_event_quantities(m, at)->own[s->own + LOCK_DIRECTION];
}

/*
 * Whether the lock can meet the fold at the cam's corner: the forces law
 * with a torque term c_q > 0 in the thrust ratio (the c_q |T_2| that makes
 * h rise below the corner), not the held belt (its clamp moves with the
 * torque), and the first coupling only (the one that solves the loop).
 * Without it the corner is no maximum of h and nothing changes.
 */
static int fold_possible(const struct cvt_model *m, const struct cvt_slots *s)
{
	const struct clutch *c = cpriv(m, s);
	return m->law->shift && m->var.s.c_q > 0 && !c->held && c->place == 0;
}

/* locked, the carried torque falling through the cam's corner (where the
 * fold can be); on the fold, its exit (cvt_clutch_fold_layer) */
static double fold_value(const struct cvt_model *m, const struct cvt_slots *s, struct cvt_event_at *at)
{
	const struct clutch *c = cpriv(m, s);
	if (c->mode != CVT_CLUTCH_LOCKED)
		return 1;
	const double *own = cvt_event_quantities(m, at)->own + s->own;
	return c->fold ? own[FOLD_Q] : own[T_OWN];
}

enum { ENGAGE, LOCK, UNLOCK, DIRECTION, FOLD, NEVENTS };
static const struct cvt_event_decl events[] = {
	[ENGAGE] = { "clutch: engagement", engage },
	[LOCK] = { "clutch: lock", lock_value },
	[UNLOCK] = { "clutch: unlock", unlock_value },
	[DIRECTION] = { "clutch locked: power direction", direction_value },
	[FOLD] = { "clutch locked: the cam's corner (fold)", fold_value },
};
_Static_assert(CVT_COUNT(events) == NEVENTS, "one declaration per event");
static const struct cvt_event_decl belt_events[] = {
	[ENGAGE] = { "belt: clamped", engage },
	[LOCK] = { "belt: grips", lock_value },
	[UNLOCK] = { "belt: slips", unlock_value },
	[DIRECTION] = { "belt gripping: power direction", direction_value },
	[FOLD] = { "belt gripping: the cam's corner (fold)", fold_value },
};
_Static_assert(CVT_COUNT(belt_events) == NEVENTS, "one declaration per event");

static const struct cvt_event_decl *events_of(const struct cvt_model *m, const struct cvt_slots *s)
{
	return cpriv(m, s)->belt ? belt_events : events;
}

/* The locked power's direction was decided at t (its event's crossing, or
 * a restart's look-ahead: begin_segment): a reading of its value there is
 * rounding and does not decide again. */
static int direction_decided(const struct clutch *c, double t)
{
	return t == c->direction_t;
}

/* The power's direction through the CVT in the clutch's mode at (t, y):
 * the first coupling's to decide (the one the CVT delivers T_2 to). */
static void lock_power_direction(struct cvt_model *m, const struct cvt_slots *s, double t, const double *y)
{
	if (cpriv(m, s)->place != 0)
		return;
	int dir = cvt_clutch_mode_dir(mode_of(m, s));
	if (dir) {
		m->modes.power_back = dir < 0;
		return;
	}
	if (direction_decided(cpriv(m, s), t))
		return;
	struct cvt_quantities q;
	cvt_model_quantities(m, t, y, &q);
	double direction = q.own[s->own + LOCK_DIRECTION];
	if (direction != 0)
		m->modes.power_back = direction < 0;
}

/*
 * The quantities of the clutch locked at (t, y), with the power's direction
 * that locking gives there: the sign of J_f B + J_b i A. The direction of
 * the mode left behind (a backward slip flows power back) would weigh the
 * bell's inertia with the other efficiency and misjudge whether T_req fits
 * (kt 1e6 on the moped: locked T_req 83.4 N*m > 77.5 with eta, a lock with
 * 1/eta, so the clutch slipped forward while the bell ran ahead and the
 * slip loss went negative: doc/MODEL.md "Clutch unlock"). A next coupling
 * leaves the direction to the first.
 */
static void locked_quantities(struct cvt_model *m, const struct cvt_slots *s, double t, const double *y,
			      struct cvt_quantities *q)
{
	priv(m, s)->mode = CVT_CLUTCH_LOCKED;
	cvt_model_quantities(m, t, y, q);
	if (cpriv(m, s)->place != 0)
		return;
	double direction = q->own[s->own + LOCK_DIRECTION];
	if (direction != 0 && (direction < 0) != m->modes.power_back && !direction_decided(cpriv(m, s), t)) {
		m->modes.power_back = direction < 0;
		cvt_model_quantities(m, t, y, q);
	}
}

/* d(w_in - w_out)/dt at (t, y) with the speeds equal, slipping in MODE, in
 * the modes the other parts would start the segment in with it: the ratio
 * leaves its stop when the slip takes the cam's torque away, and a slip
 * judged with the stop still held ran the other way (doc/MODEL.md "Clutch
 * unlock"). The other parts' modes are left as they were. */
static void set_slip_mode(struct cvt_model *m, const struct cvt_slots *s, enum cvt_clutch_mode mode)
{
	priv(m, s)->mode = mode;
	if (cpriv(m, s)->place == 0) /* the first decides the power's direction */
		m->modes.power_back = cvt_clutch_mode_dir(mode) < 0;
}

static double slip_accel(struct cvt_model *m, const struct cvt_slots *s, enum cvt_clutch_mode mode,
			 double t, const double *y, int in_segment_modes)
{
	struct cvt_model_mode_state saved;
	cvt_model_save_modes(m, &saved);
	set_slip_mode(m, s, mode);
	if (in_segment_modes)
		cvt_model_segment_modes(m, s, t, y);
	struct cvt_quantities q;
	cvt_model_quantities(m, t, y, &q);
	const double *own = q.own + s->own;
	double accel = (cpriv(m, s)->place == 0 ? q.di * q.wf + q.i * q.dwf : own[DW_IN]) - own[DW_OUT];
	cvt_model_restore_modes(m, &saved);
	set_slip_mode(m, s, mode); /* as before the trial: the callers read it */
	return accel;
}
/*
 * The slipping mode to leave a lock in (the speeds equal at (t, y)): one
 * whose friction torque lets the slip grow its own way, d(w_2 - w_b)/dt
 * of the mode's sign. With a fixed ratio rate that is the direction T_req
 * pushes past its capacity; under a stiff forces law (the cam's i' follows
 * T_2) the slip can run against it, and the friction of a slip that runs
 * the other way would feed energy in (k_shift 9.74: the slip loss went
 * negative). Where neither direction grows and the lock does not hold, no
 * mode fits: the fault says so (doc/MODEL.md "Clutch unlock").
 */
static enum cvt_clutch_mode slip_mode(struct cvt_model *m, const struct cvt_slots *s,
				      enum cvt_clutch_mode preferred, double t, const double *y, double T_req,
				      const double *own)
{
	enum cvt_clutch_mode other = preferred == CVT_CLUTCH_SLIP_FWD ? CVT_CLUTCH_SLIP_BACK : CVT_CLUTCH_SLIP_FWD;
	double a = 0, b = 0;
	/* first in the modes the other parts start the segment in; where
	 * neither slip grows there (the sheaves' friction band, which the
	 * slip's torque moves, sticking for one direction and sliding for the
	 * other), in the modes they are in now, whose events then follow the
	 * slip (how every such run went before the trial: ledgers closed) */
	for (int in_segment_modes = 1; in_segment_modes >= 0; in_segment_modes--) {
		a = slip_accel(m, s, preferred, t, y, in_segment_modes);
		b = slip_accel(m, s, other, t, y, in_segment_modes);
		/* at an unlock's root T_req = the capacity, so the preferred
		 * mode's slip starts with zero acceleration (to rounding; the slip
		 * grows as the torque goes on past the capacity): zero against the
		 * scale of the two modes' difference counts as growing */
		double zero = 1e-6 * (fabs(a) + fabs(b));
		if (cvt_clutch_mode_dir(preferred) * a >= -zero)
			return preferred;
		if (cvt_clutch_mode_dir(other) * b > zero)
			return other;
	}
	const char *what = cpriv(m, s)->belt ? "belt" : "clutch";
	cvt_model_fault(m, "%s: no mode fits at t = %.9g s: locked it would carry %.6g N*m "
			"against the capacities %.6g and -%.6g N*m, and slipping either way the slip "
			"would turn back at once (%.6g and %.6g rad/s^2): the shift law is too stiff "
			"for the %s (doc/MODEL.md \"Clutch unlock\")", what, t, T_req,
			own[CAP_FWD], own[CAP_BACK], a, b, what);
	return preferred;
}

/*
 * The mode a locked clutch is in at (t, y) (doc/MODEL.md "Clutch unlock"):
 * locked while both margins, capacity minus carried torque in each
 * direction, are >= 0 (always = 0: a located unlock, which slips whatever
 * side of its root the point lies on); else slipping, preferably the way
 * whose margin is the smaller.
 */
static enum cvt_clutch_mode unlock_mode(struct cvt_model *m, const struct cvt_slots *s, double t,
					const double *y, int always)
{
	struct cvt_quantities q;
	int power_back = m->modes.power_back;
	locked_quantities(m, s, t, y, &q);
	const double *own = q.own + s->own;
	double T = own[T_OWN];
	double fwd = own[CAP_FWD] - T;
	double back = own[CAP_BACK] + T;
	/* a located unlock measured with a power direction the lock no longer
	 * has (its margin's zero is not this torque's): the torque decides */
	if (always && m->modes.power_back != power_back)
		always = 0;
	if (!always && fwd >= 0 && back >= 0)
		return CVT_CLUTCH_LOCKED;
	double caps[NOWN];
	memcpy(caps, own, sizeof caps);
	return slip_mode(m, s, fwd <= back ? CVT_CLUTCH_SLIP_FWD : CVT_CLUTCH_SLIP_BACK, t, y, T, caps);
}

/* The clutch's own quantities locked at (t, y) (on the fold when it is in
 * that mode), own[FOLD_Q] the corner's measure where probe, else the fold's
 * exit value. A question only: the power's direction is left as it is. */
static void probe_fold(struct cvt_model *m, const struct cvt_slots *s, double t, const double *y, int probe,
		       double *own)
{
	struct clutch *c = priv(m, s);
	int power_back = m->modes.power_back;
	c->probe = probe;
	struct cvt_quantities q;
	locked_quantities(m, s, t, y, &q);
	c->probe = 0;
	m->modes.power_back = power_back;
	memcpy(own, q.own + s->own, NOWN * sizeof *own);
}

/* A probe's answer: the corner is a kink maximum and the near root lies
 * within FOLD_REACH of it, or is gone (cvt_clutch_fold_at's test) */
static int on_fold(const double *own)
{
	return own[FOLD_Q] <= FOLD_REACH * (1 + fabs(own[LOAD_T]));
}

/*
 * Locked at (t, y): whether it is on the fold (doc/MODEL.md "The fold's
 * sliding mode"), and then in its sliding mode; the power flows back in
 * it (the sliding torque lies between the far root and 0). Whether the
 * torque fits the capacity is unlock_mode's, after.
 */
static void enter_fold(struct cvt_model *m, const struct cvt_slots *s, double t, const double *y)
{
	double own[NOWN];
	probe_fold(m, s, t, y, 1, own);
	struct clutch *c = priv(m, s);
	c->fold = on_fold(own);
	if (c->fold) {
		c->near = 0;
		m->modes.power_back = 1;
	}
}

/* On the fold at a restart: the mode holds while the corner is still a
 * kink maximum (a stop, a command can end it) and its exit value is > 0,
 * or the state is still where it entered (the layer has not settled: its
 * value starts at 0 to the entry's tolerance); else the plain lock, or the
 * slip that the capacity asks for. */
static void recheck_fold(struct cvt_model *m, const struct cvt_slots *s, double t, const double *y)
{
	double corner[NOWN], own[NOWN];
	probe_fold(m, s, t, y, 1, corner);
	probe_fold(m, s, t, y, 0, own);
	struct clutch *c = priv(m, s);
	if (!isnan(corner[FOLD_Q]) && (own[FOLD_Q] > 0 || on_fold(corner)))
		return;
	c->fold = c->near = 0, c->below = -1;
	c->mode = unlock_mode(m, s, t, y, 0);
	lock_power_direction(m, s, t, y);
}

/* Locked off the fold at a restart (c_q > 0): on the near root while h has
 * its kink maximum at the corner above zero (sigma > 0) and the lock carries
 * a torque >= 0 there (or already was on it): a torque with any lag stays on
 * the stable root it sits on until that root vanishes at the fold, where the
 * searches from the load jumped early to the far one (doc/MODEL.md "The
 * fold's sliding mode"). Then the power's direction and the capacity of the
 * torque carried, which a restart of another's can move. */
static void near_branch(struct cvt_model *m, const struct cvt_slots *s, double t, const double *y)
{
	struct clutch *c = priv(m, s);
	if (c->mode != CVT_CLUTCH_LOCKED || c->fold || !fold_possible(m, s)) {
		c->near = 0;
		return;
	}
	double own[NOWN];
	probe_fold(m, s, t, y, 1, own);
	c->near = own[FOLD_Q] > 0 && (c->near || own[T_OWN] >= 0); /* NAN: no kink */
	/* the power's direction that of the torque carried, where that is
	 * clearly off 0 (at the power direction's own root its act decides):
	 * a lock whose act took it with the power flowing back carried +6.7
	 * N*m, and its margin, made with e = eta, fell through 0 short of the
	 * capacity ("no mode fits" at 12.337 s on the moped, c_q 3, the
	 * throttle opened at 12 s) */
	double T = own[T_OWN], off = 1e-6 * (1 + fabs(own[LOAD_T]));
	if ((T > off || T < -off) && !direction_decided(c, t))
		m->modes.power_back = T < 0;
	/* another's event can put the torque past the capacity at once (the
	 * ratio leaving a stop brings the loop back, and the root then lies
	 * far below the corner: -146 N*m against 10 at 24.521 s on the
	 * scooter, k_shift 0.1, c_q 3): no crossing is left to find, so the
	 * restart decides, as at a command (doc/MODEL.md "Clutch unlock") */
	if (cvt_coupling_unlock_margin(own[CAP_FWD], own[CAP_BACK], T) < 0) {
		c->mode = unlock_mode(m, s, t, y, 0);
		if (c->mode != CVT_CLUTCH_LOCKED)
			c->near = 0, c->below = -1;
		lock_power_direction(m, s, t, y);
	}
}

/* Locked off the fold: the corner's side, kept from the fold's event (its
 * located root may lie on either side of T = 0, and the crossing must not
 * be found again there), else taken from the torque */
static void corner_side(struct cvt_model *m, const struct cvt_slots *s, double t, const double *y)
{
	struct clutch *c = priv(m, s);
	if (c->mode != CVT_CLUTCH_LOCKED || c->fold || !fold_possible(m, s)) {
		c->below = -1;
		return;
	}
	if (c->below >= 0)
		return;
	double own[NOWN];
	probe_fold(m, s, t, y, 0, own);
	c->below = own[T_OWN] < 0;
}

static void init(struct cvt_model *m, const struct cvt_slots *s, double *y)
{
	struct clutch *c = priv(m, s);
	if (m->p.start == CVT_START_STANDSTILL && !c->held) {
		/* at rest, the engine at idle: the open clutch slips forward
		 * with no capacity (the held belt grips, lock decides: the
		 * shoes behind it are open) */
		y[s->y + WB] = 0;
		c->mode = CVT_CLUTCH_SLIP_FWD;
		c->fold = c->near = 0, c->below = -1;
	} else {
		/* every coupling before it is locked too: its input is w_2 */
		y[s->y + WB] = cvt_coupling_input_speed(m, 0, 0, y);
		c->mode = CVT_CLUTCH_LOCKED;
		c->fold = c->near = 0, c->below = -1;
	}
}

static void lock(struct cvt_model *m, const struct cvt_slots *s, double t, const double *y)
{
	/* a command (mu_clutch, F_shoe, kt, the throttle) or a rolling start
	 * below engagement can put the carried torque past the capacity
	 * before the segment starts: no crossing is left to find, so the
	 * mode is decided here (doc/MODEL.md "Clutch unlock") */
	if (mode_of(m, s) == CVT_CLUTCH_LOCKED)
		priv(m, s)->mode = unlock_mode(m, s, t, y, 0);
	if (mode_of(m, s) != CVT_CLUTCH_LOCKED)
		priv(m, s)->fold = priv(m, s)->near = 0;
	priv(m, s)->below = -1; /* a command can move the torque across the corner */
	priv(m, s)->sides = cvt_event_sides(m, s, events_of(m, s), 1, t, y);
	lock_power_direction(m, s, t, y);
}

/* The locked power's direction just after (t, y), along the motion: at a
 * restart on its zero (another event at the same instant: the torque cam's
 * corner, where T_2 = 0) the value at t is rounding and says nothing, and
 * its side is the one the motion goes into. A step of 1e-9 s moves it by
 * far more than rounding and less than any mode's time scale. */
static double direction_ahead(struct cvt_model *m, const struct cvt_slots *s, double t, const double *y)
{
	struct cvt_quantities q;
	double dy[CVT_MAX_STATES], ahead[CVT_MAX_STATES], dt = 1e-9 * (1 + fabs(t));
	cvt_model_quantities(m, t, y, &q);
	if (cvt_model_rhs_from(m, &q, dy))
		return q.own[s->own + LOCK_DIRECTION];
	for (int k = 0; k < m->ny; k++)
		ahead[k] = y[k] + dt * dy[k];
	cvt_model_quantities(m, t + dt, ahead, &q);
	return q.own[s->own + LOCK_DIRECTION];
}

static void begin_segment(struct cvt_model *m, const struct cvt_slots *s, double t, const double *y,
			  int *dir)
{
	if (cpriv(m, s)->fold)
		recheck_fold(m, s, t, y);
	near_branch(m, s, t, y);
	corner_side(m, s, t, y);
	struct clutch *c = priv(m, s);
	if (mode_of(m, s) == CVT_CLUTCH_LOCKED && c->place == 0 && !c->held && !direction_decided(c, t)) {
		/* another part's mode change at this restart (the ratio reaching
		 * or leaving a stop, the governor taking over) can move the locked
		 * power's direction across zero, where no crossing is left to
		 * find: the direction is the lock's own, and with it the torque
		 * may no longer fit (doc/MODEL.md "Clutch unlock"). Not the belt
		 * held by the shoes behind it: where they slip its locked value
		 * is not the chain's power direction (it turned the scooter's
		 * forward at each unlock of the shoes, and their slip loss went
		 * negative) */
		double direction = direction_ahead(m, s, t, y);
		if (direction != 0 && (direction < 0) != m->modes.power_back) {
			/* decided here: the lock's readings at t (rounding where
			 * the restart sits on the direction's zero) keep it */
			m->modes.power_back = direction < 0;
			c->direction_t = t;
			c->mode = unlock_mode(m, s, t, y, 0);
			if (c->mode != CVT_CLUTCH_LOCKED)
				c->fold = c->near = 0, c->below = -1;
			lock_power_direction(m, s, t, y);
		}
	}
	if (mode_of(m, s) == CVT_CLUTCH_LOCKED) {
		dir[UNLOCK] = -1;
		if (c->place == 0) /* the first decides the power's direction */
			dir[DIRECTION] = m->modes.power_back ? 1 : -1;
		if (c->fold)
			dir[FOLD] = -1;
		else if (fold_possible(m, s))
			dir[FOLD] = c->below ? 1 : -1;
	} else {
		if (!c->held) /* the held belt's clamp has no corner */
			dir[ENGAGE] = c->sides ? -1 : 1;
		dir[LOCK] = -1;
	}
}

/* Slip speeds closer than this at a lock or unlock count as equal. */
static double slip_tol(double w_2)
{
	return 1e-6 * (1 + fabs(w_2));
}

static void act(struct cvt_model *m, const struct cvt_slots *s, int k, int found, double t, double *y)
{
	struct clutch *c = priv(m, s);
	double w_2 = input_speed(m, s, t, y);
	switch (k) {
	case ENGAGE:
		c->sides = found > 0;
		return;
	case DIRECTION:
		m->modes.power_back = found < 0;
		c->direction_t = t;
		return;
	case FOLD:
		if (!c->fold) {
			/* the carried torque reached the cam's corner: from above,
			 * on the fold the lock slides along it; elsewhere (h falls
			 * through the corner on both sides) the root goes on below
			 * it, and from below on above it */
			c->below = found < 0;
			if (found > 0)
				return;
			enter_fold(m, s, t, y);
			if (!c->fold)
				return;
		} else {
			/* the sliding torque left the hull: back to the near root
			 * (T rose through 0) or on to the far one; the side from
			 * the torque at the restart */
			c->fold = c->near = 0, c->below = -1;
		}
		c->mode = unlock_mode(m, s, t, y, 0);
		if (c->mode != CVT_CLUTCH_LOCKED)
			c->fold = c->near = 0, c->below = -1;
		lock_power_direction(m, s, t, y);
		return;
	case LOCK:
	case UNLOCK: {
		enum cvt_clutch_mode next;
		if (k == UNLOCK) {
			/* the margin fell through zero: it slips, whatever side of
			 * the root the located point lies on (re-deciding by the
			 * torque there kept it locked at |T| = capacity to rounding,
			 * and the next segment, starting past the root, never saw
			 * the crossing again: doc/MODEL.md "Clutch unlock") */
			next = unlock_mode(m, s, t, y, 1);
			c->fold = c->near = 0, c->below = -1;
		} else {
			c->fold = c->near = 0, c->below = -1;
			/* the torque that would keep it locked here decides: in the
			 * other parts' modes as they are, and where it does not fit
			 * there, in those they would start the locked segment in
			 * (slip_accel says why: the ratio leaving its stop) */
			struct cvt_quantities q;
			locked_quantities(m, s, t, y, &q);
			double caps[NOWN];
			memcpy(caps, q.own + s->own, sizeof caps);
			next = cvt_coupling_mode_after(caps[CAP_FWD], caps[CAP_BACK], w_2, y[s->y + WB],
						       caps[T_OWN], slip_tol(w_2));
			if (next != CVT_CLUTCH_LOCKED && fabs(w_2 - y[s->y + WB]) <= slip_tol(w_2)) {
				struct cvt_model_mode_state saved;
				cvt_model_save_modes(m, &saved);
				cvt_model_segment_modes(m, s, t, y);
				locked_quantities(m, s, t, y, &q);
				cvt_model_restore_modes(m, &saved);
				const double *trial = q.own + s->own;
				if (cvt_coupling_unlock_margin(trial[CAP_FWD], trial[CAP_BACK], trial[T_OWN]) >= 0) {
					next = CVT_CLUTCH_LOCKED;
					memcpy(caps, q.own + s->own, sizeof caps);
				}
			}
			if (next != CVT_CLUTCH_LOCKED && fabs(w_2 - y[s->y + WB]) <= slip_tol(w_2)) {
				/* the slip reverses: the way it can grow */
				y[s->y + WB] = w_2;
				next = slip_mode(m, s, next, t, y, caps[T_OWN], caps);
			}
		}
		/* the speeds meet exactly where they meet: a lock's root located
		 * short of the meeting (a loose tolerance's step: 1.15 rad/s
		 * apart at rtol 1e-5) leaves the slip as it is, so the crossing
		 * is found again; snapping the bell onto the secondary there
		 * started a slip the wrong way that no event could end
		 * (doc/MODEL.md "Clutch unlock") */
		int met = k == UNLOCK || fabs(w_2 - y[s->y + WB]) <= slip_tol(w_2);
		c->mode = next;
		if (met)
			y[s->y + WB] = w_2;
		struct cvt_event_at here;
		cvt_event_at_init(&here, t, y);
		c->sides = engage(m, s, &here) > 0;
		lock_power_direction(m, s, t, y);
		return;
	}
	}
}

/* its output: the bell (the secondary behind the belt) while it slips,
 * else its input; q->w_out is the running output along the chain, its
 * input on entry (model.h struct cvt_coupling) */
static void kinematics(const struct cvt_model *m, const struct cvt_slots *s, double t,
		       const double *y, struct cvt_quantities *q)
{
	(void)t;
	double *own = q->own + s->own;
	own[W_IN] = q->w_out;
	if (mode_of(m, s) != CVT_CLUTCH_LOCKED)
		q->w_out = y[s->y + WB];
	own[W_OUT] = q->w_out;
}

/* its output's acceleration; a next coupling's input is the one before's
 * output (q->dw_out on entry), and locked it carries what keeps its output
 * on its input: T = T_load + (J_b + J_next) w_in' */
static void dynamics(const struct cvt_model *m, const struct cvt_slots *s, struct cvt_quantities *q)
{
	const struct clutch *c = cpriv(m, s);
	double *own = q->own + s->own;
	int locked = c->mode == CVT_CLUTCH_LOCKED;
	double dw;
	if (c->place == 0) {
		dw = locked ? q->di * q->wf + q->i * q->dwf
			    : (q->T_2 - own[LOAD_T]) / (c->spec.J_bell + own[LOAD_J]);
	} else {
		double dw_in = own[DW_IN] = q->dw_out;
		if (locked) {
			dw = dw_in;
			own[T_OWN] = own[LOAD_T] + (c->spec.J_bell + own[LOAD_J]) * dw_in;
			own[T_CC] = own[own[T_OWN] >= 0 ? CAP_FWD : CAP_BACK];
		} else {
			dw = (own[T_OWN] - own[LOAD_T]) / (c->spec.J_bell + own[LOAD_J]);
		}
	}
	q->dw_out = own[DW_OUT] = dw;
}

static void derivs(const struct cvt_model *m, const struct cvt_slots *s,
		   const struct cvt_quantities *q, double *dy, double *dl)
{
	const double *own = q->own + s->own;
	dy[s->y + WB] = own[DW_OUT];
	/* slipping, its output runs at its own speed */
	dl[s->ledger + SLIP] = mode_of(m, s) == CVT_CLUTCH_LOCKED ? 0 : own[T_OWN] * (own[W_IN] - own[W_OUT]);
}

static double stored(const struct cvt_model *m, const struct cvt_slots *s, const struct cvt_quantities *q)
{
	double w = q->own[s->own + W_OUT];
	return 0.5 * cpriv(m, s)->spec.J_bell * w * w;
}

/* its outputs (the front ends read them through its rows; the one at the
 * final drive's through cvt_engagement_rows) */
static void point(const struct cvt_model *m, const struct cvt_slots *s, const struct cvt_quantities *q,
		  int with_dynamics, struct cvt_point *pt)
{
	const struct clutch *c = cpriv(m, s);
	const double *own = q->own + s->own;
	double *out = pt->out + s->out;
	if (c->belt) {
		/* free while the rollers do not clamp it: the clamp's corner is
		 * an event, so its side is known (a motion point has no forces) */
		out[OUT_STATE] = c->mode == CVT_CLUTCH_LOCKED ? 2 : c->sides & 1;
		out[OUT_SLIP_SPEED] = q->i * q->wf - own[W_OUT];
		out[OUT_N_SECONDARY] = own[W_OUT] * TO_RPM;
		if (with_dynamics) {
			out[OUT_T_BELT] = own[T_OWN];
			out[OUT_T_BELT_CAP] = own[T_CC];
		}
		return;
	}
	out[OUT_CLUTCH_STATE] = cvt_clutch_state(&c->spec, (enum cvt_clutch_mode)c->mode, own[W_IN]);
	out[OUT_N_BELL] = own[W_OUT] * TO_RPM;
	if (with_dynamics) {
		out[OUT_T_CLUTCH] = own[T_OWN];
		out[OUT_T_CLUTCH_CAP] = own[T_CC];
	}
}

static const char *mode_text(const struct cvt_model *m, const struct cvt_slots *s)
{
	static const char *const words[] = { "clutch slipping forward", "clutch slipping back", "clutch locked" };
	static const char *const belt_words[] = { "belt slipping", "belt slipping back", "belt gripping" };
	const struct clutch *c = cpriv(m, s);
	int mode = c->mode;
	if (c->belt && mode != CVT_CLUTCH_LOCKED && !(c->sides & 1))
		return "belt free"; /* not clamped at the last restart */
	if (c->fold)
		return c->belt ? "belt gripping on the fold (the cam's corner)" : "clutch locked on the fold (the cam's corner)";
	return mode >= 0 && mode <= 2 ? (c->belt ? belt_words : words)[mode] : NULL;
}

static int rigid(const struct cvt_model *m, const struct cvt_slots *s)
{
	return mode_of(m, s) == CVT_CLUTCH_LOCKED;
}

/*
 * While the belt slips on the primary its torque, T_cap,1 = K F_1 r_p
 * referred through the CVT, grows with the rollers' thrust F_1 = F_p, which
 * grows as w_f^2, and holds the flywheel back: J_f w_f' = A - T_cap,1(w_f),
 * a rate (dT_cap,1/dw_f) / J_f (doc/MODEL.md "Stiff corners"), dF_p/dw_f a
 * difference quotient at the state's ratio (rollers, flyweights or a
 * table alike). With the shoes behind it, theirs is counted by them.
 */
static double belt_stiffness(const struct cvt_model *m, double t, const double *y)
{
	double w_f = fabs(y[CVT_Z_WF]), dw = 1e-6 * (1 + w_f), i = cvt_model_ratio(m, t, y);
	struct cvt_variator_state a, b;
	if (cvt_variator_primary(&m->var, i, w_f, &a, NULL) != 0 ||
	    cvt_variator_primary(&m->var, i, w_f + dw, &b, NULL) != 0 || !(b.F_p > 0))
		return 0; /* no clamp from the rollers: the belt's torque does not move with w_f */
	double slope = cvt_belt_capacity(&m->var, (b.F_p - fmax(a.F_p, 0)) / dw, a.g.rp);
	return fmax(0, slope) / m->p.Jf;
}

/*
 * While the shoes slip their torque grows with the secondary's speed, and
 * through the CVT it holds the flywheel back: J_f w_f' = A - e i T_cc(i w_f),
 * a rate e i^2 (dT_cc/dw_2) / J_f at the largest ratio the run can reach
 * (doc/MODEL.md "Stiff corners"). Heavy shoes make it thousands per second
 * (m_shoe 5 kg with F_shoe 1e5 N: about 3400 /s at engagement), where
 * ERK8's stages diverged; the presets' shoes stay far below 2000 /s. Behind a
 * slipping belt the slope holds the belt's secondary side back instead
 * (rate dT_cc/dw_2 / J_secondary): the larger of the two; behind a gripping
 * one the flywheel's.
 */
static double stiffness(const struct cvt_model *m, const struct cvt_slots *s, double t, const double *y)
{
	const struct clutch *c = cpriv(m, s);
	/* on the fold its layer relaxes FOLD_GAIN times faster than the shift
	 * (doc/MODEL.md "The fold's sliding mode"), whose rate the forces law
	 * counts as 2 k_shift |w_f| */
	if (c->fold)
		return FOLD_GAIN * 2 * m->var.s.k_shift * fabs(y[CVT_Z_WF]);
	if (c->mode == CVT_CLUTCH_LOCKED)
		return 0;
	if (c->belt)
		return belt_stiffness(m, t, y);
	const struct cvt_params *p = &m->p;
	double w_2 = fabs(input_speed(m, s, t, y));
	if (!(cvt_clutch_shoe_force(&c->spec, w_2) > 0))
		w_2 = cvt_clutch_engage_speed(&c->spec); /* the slope it meets at engagement */
	double i = fmax(p->ratio_max, cvt_model_ratio(m, t, y));
	double e = p->eta_mode == CVT_ETA_PAPER || cvt_clutch_mode_dir((enum cvt_clutch_mode)c->mode) > 0 ?
		   1 / p->eta : p->eta;
	double slope = c->spec.n_shoes * c->spec.mu * c->spec.R_drum * 2 * c->spec.m_shoe * c->spec.r_shoe *
		       w_2 * c->spec.self_energise;
	double rate = e * i * i * slope / p->Jf;
	const struct clutch *up = c->place > 0 ? cpriv(m, &m->slots[m->chain[c->place - 1]]) : NULL;
	if (up && up->mode != CVT_CLUTCH_LOCKED) /* gripping, the flywheel takes it */
		rate = fmax(rate, slope / up->spec.J_bell);
	return rate;
}

/* the last coupling's output body: the bell */
static double input_inertia(const struct cvt_model *m)
{
	return cpriv(m, &m->slots[m->chain[m->ncouplings - 1]])->spec.J_bell;
}

/* the belt: the secondary's speed at ratio_min where the rollers' thrust at
 * belt contact (x_p = 0) equals the primary spring's force there, F_p0 +
 * k_p belt_gap (the variator's F_p0 holds both): F_p = a w_f^2 - F_p0 */
static double belt_engage_speed(const struct cvt_model *m)
{
	double F0 = m->var.s.F_p0, a = cvt_primary_force(&m->var, 1, 0) + F0;
	return a > 0 ? m->p.ratio_min * sqrt(F0 / a) : NAN;
}

static double engage_speed(const struct cvt_model *m, const struct cvt_slots *s)
{
	if (cpriv(m, s)->belt)
		return belt_engage_speed(m);
	return cvt_clutch_engage_speed(&cpriv(m, s)->spec);
}

/* the belt at the primary first, the shoes after it: one code */
#define COUPLING_FUNCTIONS \
	.torque = torque, .load = load, .output_speed = output_speed, .rigid = rigid, \
	.input_inertia = input_inertia, .engage_speed = engage_speed
static const struct cvt_coupling coupling = { .stage = 1, COUPLING_FUNCTIONS };
static const struct cvt_coupling belt_coupling = { .stage = 0, COUPLING_FUNCTIONS };

/* the functions both share: the shoe clutch and the belt are one code */
#define SHARED_FUNCTIONS \
	.private_size = sizeof(struct clutch), .nown = NOWN, \
	.init = init, .lock = lock, .begin_segment = begin_segment, .act = act, \
	.kinematics = kinematics, .dynamics = dynamics, .derivs = derivs, .stored = stored, \
	.params_changed = params_changed, .point = point, .mode_text = mode_text

const struct cvt_component cvt_comp_clutch = {
	.name = "clutch",
	.states = states,
	.nstates = NSTATES,
	.ledger = ledger,
	.nledger = NLEDGER,
	.events = events,
	.nevents = NEVENTS,
	SHARED_FUNCTIONS,
	.setup = setup,
	.coupling = &coupling,
	.nout = NOUT_CLUTCH,
	.params = params,
	.nparams = CVT_COUNT(params),
	.stiffness = stiffness,
	.channels = channels,
	.nchannels = CVT_COUNT(channels),
	.present = present,
	.check_params = check_params,
};

/* The belt slipping on the primary, the primary's sheaves the clutch
 * (clutch = primary): the clutch's functions with the belt's capacity and
 * the secondary side's inertia (doc/MODEL.md "Belt slip and primary
 * engagement"). */
const struct cvt_component cvt_comp_belt_slip = {
	.name = "belt_slip",
	.states = belt_states,
	.nstates = NSTATES,
	.ledger = belt_ledger,
	.nledger = NLEDGER,
	.events = belt_events,
	.nevents = NEVENTS,
	SHARED_FUNCTIONS,
	.setup = belt_setup,
	.coupling = &belt_coupling,
	.nout = NOUT_BELT,
	.params = belt_params,
	.nparams = CVT_COUNT(belt_params),
	.stiffness = stiffness,
	.channels = belt_channels,
	.nchannels = CVT_COUNT(belt_channels),
	.present = belt_present,
	.check_params = belt_check_params,
};
