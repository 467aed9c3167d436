/*
 * A model component: the unit of physics (doc/ARCHITECTURE.md "Components").
 *
 * A component declares, in static tables checked at compile time,
 *   - its states: name, unit, absolute-tolerance floor (solver coordinates);
 *   - its terms of the energy ledger: name and kind (source, loss, work);
 *   - its events: name and value g(t, y), a function of solver coordinates;
 *   - its private block (private_size, setup) and its own quantities (nown);
 *   - its rows of the parameter table and of the channel table, and how
 *     many outputs of a point its channels read (nout);
 * and gives functions for its share of the model:
 *   - present: whether this configuration uses it at all;
 *   - init / lock: its part of the initial state, and its modes chosen from
 *     a state (a start, a parameter change);
 *   - begin_segment: what a solver segment keeps fixed, and the direction
 *     of each of its events in it (CVT_EVENT_OFF: not watched); act: what
 *     happens at a crossing;
 *   - next_stop / at_stop: its hard stop times and what happens there;
 *     max_step: how often its events must be looked at;
 *   - kinematics, dynamics, derivs: its share of the right-hand side, in
 *     three passes over all components in model order (see below);
 *   - stored: its stored energy; stiffness: a rate (1/s) that makes the
 *     segment stiff; params_changed: its response to `set`; point: its
 *     outputs in a point (all it writes there).
 * Any function may be NULL (nothing to do).
 *
 * The three passes fill one struct cvt_quantities (model.h): states that
 * name a quantity are copied into it first, then kinematics publishes
 * speeds and positions derived from the states (the ratio law first: the
 * others read i; the CVT then w_2 = i wf, once), dynamics computes torques
 * and accelerations (in model order, each reading what earlier components
 * wrote), derivs writes the component's entries of dy and its ledger
 * rates. The right-hand side, the samples, the summary and the events all
 * read quantities through these passes and the formula functions of
 * model.h, so each quantity has one formula.
 *
 * What a component may touch:
 *   - its own entries: y[s->y ..], dy[s->y ..], dl[s->ledger ..], its
 *     private block (cvt_private(m, s); its modes and whatever it keeps
 *     between calls, copied with the model), q->own[s->own ..], its own
 *     parameters (cvt_own_param(m, s, k), rows with CVT_PARAM_OWN) and its
 *     outputs pt->out[s->out ..] in its point hook, or in a function of
 *     its own that components.h offers another's point hook (the
 *     variator's outputs: whichever of forces and belt_check evaluates the
 *     variator at a point calls both components' fillers);
 *   - to read: m->p (every parameter), the published quantities of struct
 *     cvt_quantities that components earlier in the pass wrote, the
 *     published modes (struct cvt_modes), the study's solver coordinates
 *     (CVT_Z_*) and the model's interfaces: the ratio law (m->law,
 *     cvt_model_ratio), the coupling (m->coupling), cvt_event_quantities;
 *   - to write among the published: only the quantities it is named the
 *     writer of in model.h (the CVT: w_2, T_2; a coupling: w_out, dw_out,
 *     the chain's first T_2 and m->modes.power_back; ...), and y at an
 *     event or a stop (act, at_stop).
 * What it may not touch: another component's private block, own
 *   quantities, outputs or entries of y; the named fields of struct
 *   cvt_point, which are the study's (model.c fills them: every value a
 *   component shows is its output, read through its channel rows;
 *   doc/ARCHITECTURE.md "What a point holds"); the solver, the sim, any I/O.
 *   Another component's knowledge comes through what that one publishes
 *   or an interface of model.h (struct cvt_ratio_law, struct cvt_coupling)
 *   or components.h (what the shipped ones offer each other), never its
 *   parameters' meaning or its modes.
 *
 * Adding one: a shipped component is its own file (comp_NAME.c with a
 * `const struct cvt_component`) and one line in model.c's component list;
 * its rows join the one parameter and channel tables there, in the list's
 * order. A component a caller adds goes in cvt_sim_create_with's extras
 * (sim.h): its rows are the sim's (cvt_sim_param_find, cvt_sim_channels),
 * a structural `set` at t = 0 keeps it; test_components shows one.
 *
 * Layout: the model lays out the states of its present components in model
 * order, then their ledger terms in the same order; a component finds its
 * entries at its struct cvt_slots. Ledger terms are integrals only: no pass
 * reads them (the integrator keeps them out of ERKStep's vectors as
 * quadratures, integrator.h). A component that a configuration does
 * not use (present returns 0) is left out of that run's vector: no states,
 * no ledger terms, no events. The study's components are always present and
 * come first, so their slots are the constants of model.h.
 */
#ifndef CVTBENCH_COMPONENT_H
#define CVTBENCH_COMPONENT_H

#include "cvtbench/core/error.h"

#include <stddef.h>

struct cvt_model;
struct cvt_params;
struct cvt_quantities;
struct cvt_point;
struct cvt_coupling;
struct cvt_param_info;
struct cvt_channel_info;

#define CVT_COUNT(a) ((int)(sizeof(a) / sizeof((a)[0])))

struct cvt_state_decl {
	const char *name;
	const char *unit;
	double abs_floor;   /* error weight 1 / (rtol (|y| + abs_floor)) */
	/* CVT_Q(field): the model copies the state into that field of struct
	 * cvt_quantities before the kinematics pass (0: it does not) */
	int quantity;
};

enum cvt_ledger_kind {
	CVT_LEDGER_SOURCE, /* work put in (engine) */
	CVT_LEDGER_LOSS,   /* dissipated; >= 0 in dissipative mode */
	CVT_LEDGER_WORK,   /* work done on the surroundings (road) */
	CVT_LEDGER_TALLY   /* a share of the others counted apart (energy
			    * recovered): integrated with them, not in the balance */
};

struct cvt_ledger_decl {
	const char *name;
	enum cvt_ledger_kind kind;
};

/* Where a component's entries lie in the model. */
struct cvt_slots {
	int y;       /* first state in the state vector */
	int ledger;  /* first ledger term (index into the ledger block) */
	int event;   /* first event in the model's event list */
	int priv;    /* its private block: byte offset in the model's (cvt_private) */
	int own;     /* its own quantities: first in struct cvt_quantities.own */
	int param;   /* its own parameters: first in struct cvt_params.own */
	int out;     /* its outputs: first in struct cvt_point.out */
};

/* Where an event is evaluated (model.h). */
struct cvt_event_at;

struct cvt_event_decl {
	const char *name;
	double (*value)(const struct cvt_model *m, const struct cvt_slots *s, struct cvt_event_at *at);
	/* a point the right-hand side is smooth enough to step on but not
	 * across (C1, its second derivative jumps: an engine curve's point):
	 * a step ends there and the integrator goes on, with no restart and
	 * no mode decided (the owner's act still runs) */
	int smooth;
};

/* The right-hand side's three passes (struct cvt_component). */
typedef void (*cvt_kinematics_fn)(const struct cvt_model *m, const struct cvt_slots *s, double t,
				  const double *y, struct cvt_quantities *q);
typedef void (*cvt_dynamics_fn)(const struct cvt_model *m, const struct cvt_slots *s,
				struct cvt_quantities *q);
typedef void (*cvt_derivs_fn)(const struct cvt_model *m, const struct cvt_slots *s,
			      const struct cvt_quantities *q, double *dy, double *dl);

/* begin_segment(): a direction, or not watched in this segment. */
#define CVT_EVENT_OFF 2

struct cvt_component {
	const char *name;
	const struct cvt_state_decl *states;
	int nstates;
	const struct cvt_ledger_decl *ledger;
	int nledger;
	const struct cvt_event_decl *events;
	int nevents;

	/* its private block: private_size bytes in the model (its modes and
	 * whatever it keeps between calls), zeroed when the model is built,
	 * then setup() fills it from the parameters; only the component reads
	 * or writes it (cvt_private) */
	size_t private_size;
	void (*setup)(struct cvt_model *m, const struct cvt_slots *s);
	/* its own quantities of an instant: nown doubles of struct
	 * cvt_quantities.own at s->own, for its passes and events alone */
	int nown;
	/* non-NULL: it is a coupling between the primary's sheaves and the
	 * final drive (model.h struct cvt_coupling): up to CVT_MAX_COUPLINGS
	 * in series, at different stages, the chain in stage order (the belt
	 * slipping on the primary at 0, a shoe clutch at 1). Their kinematics
	 * and dynamics run in chain order at the first's place in model
	 * order; each reads its input from the one before (q->w_out,
	 * q->dw_out), and the first asks the next one's load. (Until the belt's
	 * slip with a shoe clutch, a model held one coupling, which took the
	 * secondary w_2 as its input: a second was refused.) */
	const struct cvt_coupling *coupling;
	/* its rows of the parameter table (params.h; CVT_PARAM_OWN rows keep
	 * their values in struct cvt_params.own) and of the channel table
	 * (channels.h; a row without get reads its output k, pt->out[s->out +
	 * k], which its point hook writes: nout outputs) */
	const struct cvt_param_info *params;
	int nparams;
	const struct cvt_channel_info *channels;
	int nchannels;
	int nout;

	int (*present)(const struct cvt_params *p);
	/* where present: its parameters' constraints (cvt_params_validate);
	 * first: the place of its own parameters in struct cvt_params.own */
	int (*check_params)(const struct cvt_params *p, int first, struct cvt_error *err);
	/* its entries of the initial state (y is zero on entry), then, once the
	 * modes are locked, a correction from the quantities there (the spring's
	 * preload) */
	void (*init)(struct cvt_model *m, const struct cvt_slots *s, double *y);
	void (*preload)(struct cvt_model *m, const struct cvt_slots *s,
			const struct cvt_quantities *q, double *y);
	void (*lock)(struct cvt_model *m, const struct cvt_slots *s, double t, const double *y);
	/* a solver segment starts at (t, y): lock what the segment keeps fixed
	 * and give dir[k] for each declared event k: +1 rising, -1 falling, 0
	 * both, or CVT_EVENT_OFF (dir[] is preset to it) */
	void (*begin_segment)(struct cvt_model *m, const struct cvt_slots *s, double t,
			      const double *y, int *dir);
	/* event k crossed (found = +1 rising, -1 falling) at (t, y); may set y */
	void (*act)(struct cvt_model *m, const struct cvt_slots *s, int k, int found, double t,
		    double *y);
	/* first hard stop later than t (INFINITY: none); at_stop runs when the
	 * integrator lands on it */
	double (*next_stop)(const struct cvt_model *m, const struct cvt_slots *s, double t);
	void (*at_stop)(struct cvt_model *m, const struct cvt_slots *s, double t, double *y);

	cvt_kinematics_fn kinematics;
	cvt_dynamics_fn dynamics;
	/* dy: the whole state vector's derivative; dl: the ledger block's */
	cvt_derivs_fn derivs;

	/* the longest step after (t, y) over which the integrator may look at
	 * its events only at the ends (INFINITY: any): an event function that
	 * the right-hand side does not see can cross zero twice in one step */
	double (*max_step)(const struct cvt_model *m, const struct cvt_slots *s, double t,
			   const double *y);
	double (*stored)(const struct cvt_model *m, const struct cvt_slots *s,
			 const struct cvt_quantities *q);
	double (*stiffness)(const struct cvt_model *m, const struct cvt_slots *s, double t,
			    const double *y);
	/* its current mode in a few words for a note ("clutch locked"; NULL:
	 * nothing to say) */
	const char *(*mode_text)(const struct cvt_model *m, const struct cvt_slots *s);
	/* m->p has just changed from prev at time t; at_start: nothing has run
	 * yet, so the initial state will follow the new parameters */
	void (*params_changed)(struct cvt_model *m, const struct cvt_slots *s,
			       const struct cvt_params *prev, double t, int at_start);
	/* its outputs in a point (struct cvt_point): with_dynamics 0 for a
	 * motion point (q has the states and the kinematics' speeds only) */
	void (*point)(const struct cvt_model *m, const struct cvt_slots *s,
		      const struct cvt_quantities *q, int with_dynamics, struct cvt_point *pt);
};

#endif
