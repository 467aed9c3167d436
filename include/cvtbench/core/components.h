/*
 * The study's components (src/core/comp_*.c), in the order model.c lists
 * them, and what they offer each other. A new component is a new file with
 * a `const struct cvt_component` and, if the study's model should carry it,
 * a line in model.c's list.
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
extern const struct cvt_component cvt_comp_engine_corners; /* engine = curve */
extern const struct cvt_component cvt_comp_clutch;   /* centrifugal clutch */

/*
 * T_2, the torque the secondary delivers (T_s / final_drive without a
 * clutch; the slipping clutch's torque; the locked clutch's T_req, which in
 * the forces law solves the loop with the shift rate), q->T_cc, and q->di
 * where the ratio law's rate depends on it. The CVT's dynamics calls it.
 */
void cvt_model_secondary_torque(const struct cvt_model *m, struct cvt_quantities *q);

/* Side of each event of a component (bit k: event k's value > 0), for
 * restart-only events: watched in the direction that leaves the side. */
int cvt_event_sides(const struct cvt_model *m, const struct cvt_slots *s,
		    const struct cvt_event_decl *events, int nevents, double t, const double *y);

/*
 * The flywheel's check after the CVT's power reversed: if wf (solver state
 * y at t) is within STALL_SPEED of zero and the balances on both sides push
 * it back, the flywheel stalls: wf becomes exactly 0 (the wheel speed kept).
 */
void cvt_flywheel_stall_if_held(struct cvt_model *m, double t, double *y);

#endif
