/*
 * The shipped components (src/core/comp_*.c), in the order model.c lists
 * them, and what they offer each other. A new component is a new file with
 * a `const struct cvt_component` and a line in model.c's list (its rows of
 * the parameter and channel tables come with it); one that only a caller
 * adds goes in cvt_sim_create_with's extras instead (component.h).
 */
#ifndef CVTBENCH_COMPONENTS_H
#define CVTBENCH_COMPONENTS_H

#include "cvtbench/core/model.h"

extern const struct cvt_component cvt_comp_schedule; /* ratio law: schedule */
extern const struct cvt_component cvt_comp_spring;   /* torsion spring/damper */
extern const struct cvt_component cvt_comp_cvt;      /* T_p, efficiency direction */
extern const struct cvt_component cvt_comp_engine;
extern const struct cvt_component cvt_comp_flywheel; /* and its stall mode */
extern const struct cvt_component cvt_comp_vehicle;  /* and the road */
/* the mechanical CVT (doc/MODEL.md "The mechanical CVT"), present only
 * where a configuration uses them */
extern const struct cvt_component cvt_comp_forces;   /* ratio law: forces */
/* The forces law's one rule on what does not apply to it: a ratio command
 * (ratio_cmd: an enum cvt_ratio_command, -1 for none) or setting `rate`
 * (pi, NULL for none), with ratio_law = forces in p. Fails with the reason;
 * the run (comp_forces's hooks) and validation (before anything runs, at
 * every time, for --set and --vary too) apply it alike. */
int cvt_forces_refuses(const struct cvt_params *p, int ratio_cmd, const struct cvt_param_info *pi,
		       struct cvt_error *err);
extern const struct cvt_component cvt_comp_engine_corners; /* engine = curve */
extern const struct cvt_component cvt_comp_governor; /* its speed governor (gov_rpm > 0) */
extern const struct cvt_component cvt_comp_clutch;   /* centrifugal clutch */
extern const struct cvt_component cvt_comp_belt_check; /* the belt's diagnostics */
extern const struct cvt_component cvt_comp_belt_slip; /* clutch = primary: the belt slips on the primary */
/* belt_gap in m (the sheave's travel to the belt, clutch = primary) */
double cvt_belt_gap(const struct cvt_params *p);

/* Every shipped component in the list's order (the tables list their rows
 * in it); *n receives how many. */
const struct cvt_component *const *cvt_components_shipped(int *n);

/* How many of a component's parameter rows are its own (CVT_PARAM_OWN). */
int cvt_component_own_params(const struct cvt_component *c);
/* The place of a shipped component's own parameters in struct
 * cvt_params.own (the list's order; -1: not shipped). */
int cvt_component_param_base(const struct cvt_component *c);
/* The place of a shipped component's outputs in struct cvt_point.out (the
 * list's order, whether the run has it or not; -1: not shipped). */
int cvt_component_out_base(const struct cvt_component *c);

/* The mechanical CVT's parts as the pure modules take them (SI): the
 * forces component's own parameters and the study's the variator reads;
 * the ramp's travel 0 becomes the primary's full travel x_p(ratio_max). */
void cvt_params_variator_spec(const struct cvt_params *p, struct cvt_variator_spec *s);

/* The variator's outputs of a point from its state st: the forces
 * component's rows (F_p, ..., shift_mode) and belt_check's (belt_use,
 * m_roller_eq). Whichever component evaluates the variator at a point
 * fills both: the forces law's point (with its torques) or, in the
 * schedule law, belt_check's. */
void cvt_forces_outputs(const struct cvt_variator_state *st, struct cvt_point *pt);
void cvt_belt_check_outputs(const struct cvt_variator_state *st, struct cvt_point *pt);

/*
 * The flywheel's torque balance T_e - T_bf - T_p at wf = 0, just above zero
 * speed (*above: the CVT in the mode that wf > 0 would put it in) and just
 * below (*below), for the state (t, y) with its wf taken as 0. In
 * dissipative mode T_p depends on the power's direction, so the two differ;
 * when *above < 0 < *below both push wf back to zero and the flywheel stalls
 * there (a sliding mode, like static friction). The CVT's lock reads it.
 */
void cvt_flywheel_stall_balance(const struct cvt_model *m, double t, const double *y,
				double *above, double *below);

/*
 * The flywheel's check after the CVT's power reversed: if wf (solver state
 * y at t) is within STALL_SPEED of zero and the balances on both sides push
 * it back, the flywheel stalls: wf becomes exactly 0 (the wheel speed kept).
 */
void cvt_flywheel_stall_if_held(struct cvt_model *m, double t, double *y);

#endif
