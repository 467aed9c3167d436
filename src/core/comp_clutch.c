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
 *
 * Its modes' decisions (at its events and restarts, the fold's sliding
 * mode) are comp_clutch_modes.c; what both rooms share, comp_clutch_impl.h.
 */
#include "comp_clutch_impl.h"
#include "cvtbench/core/channels.h"

#include <math.h>
#include <string.h>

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
	c->below_t = NAN;
	c->command_slip_t = NAN;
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

/* The end in direction dir of the interval a locked root is sought in:
 * the capacity that way, or for the held belt, whose capacity moves with
 * its torque, the torque that meets it (held_slip_torque; q's shift
 * quantities and own's capacities are then that torque's) */
static double lock_bound(const struct cvt_model *m, const struct clutch *c, struct cvt_quantities *q, int dir,
			 double *own)
{
	if (c->held)
		return held_slip_torque(m, q, dir, own);
	return dir > 0 ? own[CAP_FWD] : -own[CAP_BACK];
}

/*
 * The slide's root (doc/MODEL.md "The slide's root"): with the sheaves
 * sliding, the root the torque reaches from the stuck torque T_req(0),
 * where it sat as the slide began; where there is none the root from the
 * load stands.
 */
static void slide_root(const struct cvt_model *m, const struct clutch *c, const struct cvt_clutch_spec *spec,
		       struct shift_ctx *ctx, double tol, struct cvt_clutch_locked *r, double *own)
{
	struct cvt_quantities *q = ctx->q;
	struct cvt_clutch_line *l = ctx->line;
	double T_kept = q->T_2;
	struct cvt_clutch_locked kept = *r, stuck, slid;
	l->A = ctx->A; /* at rest the band takes no power */
	cvt_clutch_locked_eval(spec, l, 0, &stuck);
	double lo = lock_bound(m, c, q, -1, own), hi = lock_bound(m, c, q, 1, own);
	if (cvt_clutch_locked_solve_from(spec, l, shift_at, ctx, stuck.T_req, lo, hi, tol, &slid) == 0) {
		*r = slid;
	} else {
		*r = kept;
		(void)shift_at(T_kept, ctx);
	}
	if (c->held)
		held_capacities_here(m, q, own);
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
			 * those of the torque carried (the last trial), and so is
			 * the shift friction's band, whose power F_band |x_p'| at
			 * the sliding rate loads the flywheel: its torque taken at
			 * the last trial's rate instead fed the locked line another
			 * one than the flywheel's, and the ledger leaked (the Baja
			 * with c_q 0.597, k_shift 10.3: energy_residual 0.016) */
			double T_fric = q->di != 0 ? q->T_fric * fabs(u / q->di) : 0;
			q->T_fric = T_fric;
			l.A = ctx.A - T_fric;
			cvt_clutch_locked_eval(spec, &l, u, &r);
			q->di = u;
			if (c->held) /* its clamp at the sliding rate */
				held_capacities_here(m, q, own);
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
		if (cvt_clutch_locked_solve_within(spec, &l, shift_at, &ctx, 0, lock_bound(m, c, q, 1, own), tol, &r) !=
		    0) {
			struct cvt_clutch_locked r0;
			cvt_clutch_locked_eval(spec, &l, shift_at(0, &ctx), &r0);
			if (r0.T_req <= 0)
				r = r0;
			else /* the root lies past the capacity: the unlock's */
				(void)cvt_clutch_locked_solve(spec, &l, shift_at, &ctx, tol, &r);
		}
		if (c->held)
			held_capacities_here(m, q, own);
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
		if (c->below == 1 && r.T_req > 0) {
			/* below the cam's corner the lock keeps its far root while
			 * that exists: the root from the load flips above the corner
			 * where the load crosses the unstable root between (doc/MODEL.md
			 * "The far root kept") */
			struct cvt_clutch_locked far;
			double lo = lock_bound(m, c, q, -1, own);
			if (cvt_clutch_locked_solve_from(spec, &l, shift_at, &ctx, lo, lo, 0, tol, &far) == 0) {
				r = far;
			} else if (q->T_2 != T_trial) {
				(void)shift_at(T_trial, &ctx);
			}
			if (c->held)
				held_capacities_here(m, q, own);
		}
		if (c->slid && q->var.shift_mode != 0)
			slide_root(m, c, spec, &ctx, tol, &r, own);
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

enum cvt_clutch_mode cvt_clutch_mode_of(const struct cvt_model *m, const struct cvt_slots *s)
{
	return (enum cvt_clutch_mode)cpriv(m, s)->mode;
}

/* its input's speed from a state alone (the events that need no
 * quantities): the secondary's w_2 = i w_f for the first, the one before's
 * output for the next */
double cvt_clutch_input_speed(const struct cvt_model *m, const struct cvt_slots *s, double t, const double *y)
{
	return cvt_coupling_input_speed(m, cpriv(m, s)->place, t, y);
}

static double output_speed(const struct cvt_model *m, const struct cvt_slots *s, double t, const double *y)
{
	return cvt_clutch_mode_of(m, s) == CVT_CLUTCH_LOCKED ? cvt_clutch_input_speed(m, s, t, y) : y[s->y + WB];
}

static double engage_speed(const struct cvt_model *m, const struct cvt_slots *s);

/* the shoes' engagement speed; the belt's: its clamp force F_p, whose
 * zero is the corner of max(0, F_p) (the belt first carries torque); the
 * held belt's clamp has no such corner (F_p* > 0 clamps it at rest) */
double cvt_clutch_engage_value(const struct cvt_model *m, const struct cvt_slots *s, struct cvt_event_at *at)
{
	const struct clutch *c = cpriv(m, s);
	if (c->held)
		return 1;
	if (c->belt) {
		const struct cvt_quantities *q = cvt_event_quantities(m, at);
		return q->has_var ? q->var.F_p : -1;
	}
	return cvt_clutch_input_speed(m, s, at->t, at->y) - engage_speed(m, s);
}

static double lock_value(const struct cvt_model *m, const struct cvt_slots *s, struct cvt_event_at *at)
{
	double w_2 = cvt_clutch_input_speed(m, s, at->t, at->y);
	return cvt_clutch_mode_dir(cvt_clutch_mode_of(m, s)) * (w_2 - at->y[s->y + WB]);
}

static double unlock_value(const struct cvt_model *m, const struct cvt_slots *s, struct cvt_event_at *at)
{
	if (cvt_clutch_mode_of(m, s) != CVT_CLUTCH_LOCKED)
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
 * h rise below the corner), and the first coupling only (the one that
 * solves the loop): the shoes, or the held belt in front of them, whose
 * clamp moves with the torque but whose loop has the same corner (without
 * the fold's modes its torque crossed the corner back and forth every
 * microsecond, the "T_2 = 0" of the torque cam, until the belt's slip
 * chattered: doc/MODEL.md "The fold's sliding mode"). Without it the
 * corner is no maximum of h and nothing changes.
 */
int cvt_clutch_fold_possible(const struct cvt_model *m, const struct cvt_slots *s)
{
	const struct clutch *c = cpriv(m, s);
	return m->law->shift && m->var.s.c_q > 0 && c->place == 0;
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

static const struct cvt_event_decl events[] = {
	[ENGAGE] = { "clutch: engagement", cvt_clutch_engage_value },
	[LOCK] = { "clutch: lock", lock_value },
	[UNLOCK] = { "clutch: unlock", unlock_value },
	[DIRECTION] = { "clutch locked: power direction", direction_value },
	[FOLD] = { "clutch locked: the cam's corner (fold)", fold_value },
};
_Static_assert(CVT_COUNT(events) == NEVENTS, "one declaration per event");
static const struct cvt_event_decl belt_events[] = {
	[ENGAGE] = { "belt: clamped", cvt_clutch_engage_value },
	[LOCK] = { "belt: grips", lock_value },
	[UNLOCK] = { "belt: slips", unlock_value },
	[DIRECTION] = { "belt gripping: power direction", direction_value },
	[FOLD] = { "belt gripping: the cam's corner (fold)", fold_value },
};
_Static_assert(CVT_COUNT(belt_events) == NEVENTS, "one declaration per event");

const struct cvt_event_decl *cvt_clutch_events_of(const struct cvt_model *m, const struct cvt_slots *s)
{
	return cpriv(m, s)->belt ? belt_events : events;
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
	if (cvt_clutch_mode_of(m, s) != CVT_CLUTCH_LOCKED)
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
	dl[s->ledger + SLIP] = cvt_clutch_mode_of(m, s) == CVT_CLUTCH_LOCKED ? 0 : own[T_OWN] * (own[W_IN] - own[W_OUT]);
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
		out[OUT_STATE] = cvt_clutch_state((enum cvt_clutch_mode)c->mode, c->sides & 1);
		out[OUT_SLIP_SPEED] = q->i * q->wf - own[W_OUT];
		out[OUT_N_SECONDARY] = own[W_OUT] * TO_RPM;
		if (with_dynamics) {
			out[OUT_T_BELT] = own[T_OWN];
			out[OUT_T_BELT_CAP] = own[T_CC];
		}
		return;
	}
	/* engaged from the engagement event's root on, as the belt's clamp
	 * above (the summary's engage_rpm reads it there, not 1e-6 s on) */
	out[OUT_CLUTCH_STATE] = cvt_clutch_state((enum cvt_clutch_mode)c->mode, c->sides & 1);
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
	return cvt_clutch_mode_of(m, s) == CVT_CLUTCH_LOCKED;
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
	double w_2 = fabs(cvt_clutch_input_speed(m, s, t, y));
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
	.init = cvt_clutch_init, .lock = cvt_clutch_lock, .begin_segment = cvt_clutch_begin_segment, .act = cvt_clutch_act, \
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
