/*
 * The drive-line model (doc/MODEL.md "State and equations" and the sections
 * after it) as a list of components (component.h): right-hand side,
 * initial state, events, stops, derived quantities and the energy ledger. No I/O, no solver.
 *
 *   eps'  = i wf - wv                                   [11]
 *   T_s   = kt eps + ct eps'                            [5]
 *   T_p   = i T_s / eta   (T_s wf >= 0: power to the wheel)     [8]
 *         = i T_s * eta   (T_s wf <  0, eta_mode dissipative: doc/MODEL.md
 *                          "The CVT's efficiency and its direction"; the
 *                          study tests T_s alone, the same while wf > 0)
 *   Jf wf' = T_e(wf) - T_bf(wf) - T_p                   [1] [9]
 *   Jv wv' = T_s - b_v wv |wv| - T_ex                   [10]
 *   x'    = rw wv
 *
 * Components, in model order: the ratio law (schedule), the torsion
 * spring/damper, the CVT (T_p and its efficiency direction), the engine,
 * the flywheel (with its stall mode) and the vehicle with the road. Extra
 * components (cvt_model_init_with) follow them.
 *
 * Every place where the right-hand side is not smooth (efficiency switch at
 * T_s = 0, engine idle governor, bump edges, the rough road's floor at zero,
 * ratio kinks) is a *mode* of the component it belongs to: the right-hand
 * side uses the mode locked at the start of a solver segment and extends
 * smoothly past the switch, and the simulator finds the switch as an event
 * or a stop time and restarts there ("discontinuity locking"). That keeps
 * each segment analytic, so the integrator never steps over a switch.
 *
 * Solver coordinates: the spring's states are the twist eps and the twist
 * rate u = eps' = i wf - wv (the wheel speed is derived: wv = i wf - u). The
 * twist is the integral of u, a small difference of two large speeds;
 * controlling u's error directly keeps the twist accurate without
 * tightening the speeds. struct cvt_point shows the physical state.
 */
#ifndef CVTBENCH_MODEL_H
#define CVTBENCH_MODEL_H

#include <stddef.h>

#include "cvtbench/core/component.h"
#include "cvtbench/core/params.h"
#include "cvtbench/core/schedule.h"
#include "cvtbench/core/road.h"
#include "cvtbench/core/geometry.h"

#define CVT_MAX_COMPONENTS 16
#define CVT_MAX_MOTION 10  /* states of one model, ledger terms excluded */
#define CVT_MAX_LEDGER 12
#define CVT_MAX_STATES (CVT_MAX_MOTION + CVT_MAX_LEDGER)
#define CVT_MAX_EVENTS 48  /* declared by one model's components */
#define CVT_MAX_PRIVATE 640 /* bytes of one model's private blocks */
#define CVT_MAX_OWN 24     /* own quantities of one model's components */
#define CVT_MAX_COUPLINGS 2 /* couplings in series between the CVT and the final drive */
#define CVT_MAX_OUT 48     /* outputs of one model's components in a point */

/* The physical state in struct cvt_point (the study's components, always
 * present; extra components' states follow, in model order). */
enum cvt_state_index {
	CVT_Y_TWIST,      /* eps, rad */
	CVT_Y_WF,         /* flywheel = primary speed, rad/s */
	CVT_Y_WV,         /* wheel speed, rad/s */
	CVT_Y_X,          /* distance, m */
	CVT_NY_STUDY
};

/* The study's ledger terms, in model order (struct cvt_point.ledger). */
enum cvt_ledger_index {
	CVT_L_DAMPER,     /* int ct eps'^2, J */
	CVT_L_CVT,        /* int wf (T_p - i T_s), J */
	CVT_L_RECOVERED,  /* int max(0, -T_p wf), J: a tally, not in the balance */
	CVT_L_ENGINE,     /* int T_e wf, J */
	CVT_L_FLYWHEEL,   /* int T_bf wf, J */
	CVT_L_DRAG,       /* int b_v |wv|^3, J */
	CVT_L_ROAD,       /* int T_ex wv, J */
	CVT_NL_STUDY
};

/*
 * The locked modes of the current segment that more than one component
 * reads (every other mode is in its component's private block).
 */
struct cvt_modes {
	/* the CVT's: T_s wf < 0, power flows from wheel to flywheel; set by
	 * the CVT's events, the flywheel's stall and, where there is one, the
	 * coupling (which then decides it alone) */
	int power_back;
	/* the flywheel's: held at 0, the CVT's losses hold it (dissipative
	 * mode; cvt_flywheel_stall_balance); the CVT watches no events then */
	int stalled;
};

/*
 * The quantities of one instant: the three component passes fill them.
 * Each published field has one writer (named) and is computed once; what
 * only its component reads is in own[] (struct cvt_component.nown).
 */
struct cvt_clutch_warm; /* clutch.h */

struct cvt_quantities {
	double t;
	double i, di;               /* ratio law */
	double eps, eps_dot, wv;    /* spring: twist, rate, wheel speed */
	double wf;                  /* flywheel */
	double x, v;                /* vehicle: distance, speed rw wv */
	double T_s, T_p, T_e, T_bf, T_drag, T_ex, m_road;
	double dwf, dwv;            /* accelerations */
	/* the CVT's kinematics: the secondary's speed w_2 = i wf (as the
	 * belt drives it where it grips), and the final drive's input speed
	 * w_out (w_2, or the couplings': the bell's while a clutch slips; the
	 * running output along the chain, struct cvt_coupling) */
	double w_2, w_out;
	/* the torque delivered to the secondary, T_2 (the CVT's dynamics:
	 * T_s / final_drive, or the first coupling's), and with a coupling the
	 * final drive input's acceleration (the couplings' dynamics) */
	double T_2, dw_out;
	/* the shift friction's torque on the primary, P_f / wf (doc/MODEL.md
	 * "Shift friction and hysteresis"): the CVT's dynamics zeroes it, the
	 * forces law's shift writes it, T_p carries it */
	double T_fric;
	/* the speed governor's plate g, its state (doc/MODEL.md "Speed
	 * governor"; only with gov_rpm > 0 and the curve engine: the engine
	 * reads it only then) */
	double gov_plate;
	int has_var;                /* var is filled (forces law, belt_check) */
	struct cvt_variator_state var;
	double own[CVT_MAX_OWN];    /* the components' own (struct cvt_slots.own) */
	/* the locked couplings' warm starts, one a place in the chain, in the
	 * integrator's evaluations only (cvt_model_quantities_warm); NULL in
	 * every other reading, which then solves from the load as before, so
	 * a point does not depend on what was read before it (doc/MODEL.md
	 * "Locked solve's warm start") */
	struct cvt_clutch_warm *warm;
	/* the ratio law's i'(T_2) does not rise with T_2 at this state (the
	 * forces law's kinematics, doc/MODEL.md "Locked solve's warm start"):
	 * the locked fixed point then has one root; 0 for the others */
	int shift_falls;
};

/* The study's solver coordinates (its components come first). */
enum cvt_solver_index {
	CVT_Z_TWIST,      /* spring: eps, rad */
	CVT_Z_TWIST_RATE, /* spring: u = eps' = i wf - wv, rad/s */
	CVT_Z_WF,         /* flywheel: wf, rad/s */
	CVT_Z_X,          /* vehicle: x, m */
	CVT_NZ_STUDY
};

/* A state's quantity (struct cvt_state_decl.quantity). */
#define CVT_Q(field) ((int)offsetof(struct cvt_quantities, field) + 1)

struct cvt_model;

enum cvt_ratio_command { CVT_ACCELERATE, CVT_DECELERATE, CVT_HOLD, CVT_RATIO };

/*
 * A ratio law: i, di/dt and the next kink as functions of (model, t, y).
 * It is a component too (its states, events, stops); the schedule has no
 * state, a forces law would own i as a state. target: the ratio the law is
 * heading for (NAN: none); command: accelerate, decelerate, hold, ratio X
 * (a law that has no targets refuses them with a message); check: whether
 * parameters `next` leave the law a valid state at (t, y) (at_start:
 * nothing has run yet; what names the change in the message).
 */
struct cvt_ratio_law {
	const struct cvt_component *component;
	double (*ratio)(const struct cvt_model *m, double t, const double *y);
	double (*rate)(const struct cvt_model *m, double t, const double *y);
	double (*next_kink)(const struct cvt_model *m, double t);
	double (*target)(const struct cvt_model *m, double t);
	int (*command)(struct cvt_model *m, double t, const double *y,
		       enum cvt_ratio_command cmd, double value, struct cvt_error *err);
	int (*check)(const struct cvt_model *m, const struct cvt_params *next, double t,
		     const double *y, int at_start, const char *what, struct cvt_error *err);
	/* once T_2 is known (the CVT's dynamics): q->di where it depends on the
	 * torques (the forces law; NULL: di came with i) */
	void (*shift)(const struct cvt_model *m, struct cvt_quantities *q);
};

extern const struct cvt_ratio_law cvt_ratio_schedule;
extern const struct cvt_ratio_law cvt_ratio_forces;

/*
 * What sits between the primary's sheaves and the final drive, where a
 * component does (the belt slipping on the primary, the shoe clutch;
 * struct cvt_component.coupling): a chain of up to CVT_MAX_COUPLINGS in
 * series, ordered by stage (doc/MODEL.md "Belt slip and primary
 * engagement": the belt's slip and a shoe clutch, two couplings with the
 * secondary between them). Without one the final drive takes the
 * secondary: w_out = w_2, T_2 = T_s / final_drive, and the CVT's own events
 * decide the power's direction.
 *
 * Each coupling joins an input body to an output body. The first's input
 * is the secondary as the belt would drive it, w_2 = i w_f; each next
 * one's input is the output of the one before; the last's output is the
 * final drive's input. In the kinematics and dynamics passes the
 * couplings run in chain order, at the place of the first of them in
 * model order, and q->w_out, q->dw_out are the running output: each
 * coupling reads its input there and writes its output (the last's stays:
 * the final drive's input, which the spring reads). The first gives T_2,
 * the torque delivered to the secondary (the CVT's dynamics calls its
 * torque), and decides m->modes.power_back; a next one is asked by the
 * one before what it loads its input body with (load). Its own speeds,
 * accelerations and torque stay in its own quantities.
 */
struct cvt_coupling {
	/* its place in the chain: 0 at the primary (the belt), 1 between the
	 * secondary and the final drive (the shoes) */
	int stage;
	/* the first: T_2, and q->di where the ratio law's rate depends on it
	 * (the law's shift), from the torques the dynamics made so far (the
	 * CVT's dynamics calls it; it asks the next coupling's load) */
	void (*torque)(const struct cvt_model *m, const struct cvt_slots *s, struct cvt_quantities *q);
	/* a next one, asked by the one before in its torque: the torque T it
	 * takes from its input body and the inertia J it adds to that body
	 * (slipping: its friction torque, 0; locked: its output's inertia and
	 * load, with what the next adds). Its kinematics has run. */
	void (*load)(const struct cvt_model *m, const struct cvt_slots *s, struct cvt_quantities *q,
		     double *J, double *T);
	/* its output's speed from a state alone (the next one's events) */
	double (*output_speed)(const struct cvt_model *m, const struct cvt_slots *s, double t,
			       const double *y);
	/* whether T_2 follows the secondary in the current mode (locked): it
	 * can change sign, so the torque cam's corner matters */
	int (*rigid)(const struct cvt_model *m, const struct cvt_slots *s);
	/* the inertia of the final drive's input while it runs free (the
	 * bell: the last coupling's), for the spring's stiffness */
	double (*input_inertia)(const struct cvt_model *m);
	/* the secondary's speed w_2 at which it starts to carry torque (the
	 * shoes' engagement; NULL: at once) */
	double (*engage_speed)(const struct cvt_model *m, const struct cvt_slots *s);
};

struct cvt_model {
	struct cvt_params p;        /* the model's own copy */
	struct cvt_modes modes;
	/* a mode switch that found no mode to switch to says why here (empty:
	 * none); the simulator stops with it at the next restart */
	char fault[CVT_ERROR_MAX];
	/* inside cvt_model_segment_modes: a part's restart decisions that try
	 * modes themselves do not start another trial */
	int in_trial;
	/* in cvt_model_begin_segment's passes after the first: a later part
	 * changed its modes after this one decided, and it decides again in
	 * them */
	int segment_again;
	/* derived constants, refreshed by cvt_model_refresh */
	double b_v;                 /* 1/2 rho cd A rw^3 */
	double T_roll;              /* crr m g rw */
	double T_grade;             /* m g sin(atan(grade)) rw */
	/* reciprocals: the right-hand side's chain from the state to the
	 * flywheel's and the twist's rates would otherwise be four dependent
	 * divisions long, each many times a multiplication's latency */
	double inv_final_drive, inv_eta, inv_Jf, inv_Jv;
	double road_gain;           /* rw / CVT_V_EPS: the road load's tanh argument per wv */

	/* the variator (refreshed with the parameters): the forces law's and
	 * belt_check's diagnostics */
	struct cvt_variator var;

	/* the components present in this run and their slots */
	const struct cvt_ratio_law *law;
	const struct cvt_coupling *coupling; /* the chain's first (NULL: none) */
	int coupling_comp;                   /* its index in comp[] */
	/* the chain, in stage order: its length and indices in comp[] */
	int ncouplings;
	unsigned char chain[CVT_MAX_COUPLINGS];
	int ncomp;
	const struct cvt_component *comp[CVT_MAX_COMPONENTS];
	struct cvt_slots slots[CVT_MAX_COMPONENTS];
	int ny, nmotion, nledger, nevents_declared;
	int nout;                   /* outputs in a point (struct cvt_point.out) */
	double abs_floor[CVT_MAX_STATES];
	/* the right-hand side's passes: the components that take part, in
	 * model order (indices into comp[]), and their functions (read in
	 * every evaluation: one load less a call) */
	int npub, nkin, ndyn, nder;
	unsigned char pub_y[CVT_MAX_MOTION];
	unsigned short pub_q[CVT_MAX_MOTION]; /* byte offsets in struct cvt_quantities */
	unsigned char kin[CVT_MAX_COMPONENTS], dyn[CVT_MAX_COMPONENTS], der[CVT_MAX_COMPONENTS];
	cvt_kinematics_fn kin_fn[CVT_MAX_COMPONENTS];
	cvt_dynamics_fn dyn_fn[CVT_MAX_COMPONENTS];
	cvt_derivs_fn der_fn[CVT_MAX_COMPONENTS];
	/* the components that fill outputs of a point (struct cvt_component.point) */
	int npoint;
	unsigned char point[CVT_MAX_COMPONENTS];
	/* the ledger block's terms in order (the per-step checks read them) */
	const struct cvt_ledger_decl *ledger_term[CVT_MAX_LEDGER];
	/* events watched in the current segment (cvt_model_begin_segment) */
	int nevents;
	int event_id[CVT_MAX_EVENTS];     /* declared index */
	int event_dir[CVT_MAX_EVENTS];
	unsigned char event_comp[CVT_MAX_EVENTS], event_local[CVT_MAX_EVENTS];
	/* the components' private blocks (struct cvt_slots.priv): each is read
	 * and written by its component alone, through its own type */
	int npriv;
	_Alignas(16) unsigned char priv[CVT_MAX_PRIVATE];
};

/* A component's private block (struct cvt_component.private_size). */
static inline void *cvt_private(struct cvt_model *m, const struct cvt_slots *s)
{
	return m->priv + s->priv;
}

static inline const void *cvt_private_c(const struct cvt_model *m, const struct cvt_slots *s)
{
	return m->priv + s->priv;
}

/* A component's own parameter k (struct cvt_params.own, CVT_PARAM_OWN). */
static inline double cvt_own_param(const struct cvt_model *m, const struct cvt_slots *s, int k)
{
	return m->p.own[s->param + k];
}

/* The ratio law's private block, for the law's functions (which get no
 * slots): the law is the model's first component, its block the first (at
 * offset 0, one load less in every evaluation of i). */
static inline void *cvt_law_private(struct cvt_model *m)
{
	return m->priv;
}

static inline const void *cvt_law_private_c(const struct cvt_model *m)
{
	return m->priv;
}

/* The coupling's slots (m->coupling non-NULL): the chain's first. */
static inline const struct cvt_slots *cvt_coupling_slots(const struct cvt_model *m)
{
	return &m->slots[m->coupling_comp];
}

/* The chain's place of the coupling at slots s (0: the first; -1: not in it). */
int cvt_coupling_place(const struct cvt_model *m, const struct cvt_slots *s);
/* The next coupling's load on the output body of the one at place k
 * (struct cvt_coupling.load), or the final drive's: J 0, T = T_s / N_fd
 * (inline: the shoe clutch's every evaluation asks it). */
static inline void cvt_coupling_next_load(const struct cvt_model *m, int k, struct cvt_quantities *q,
					  double *J, double *T)
{
	if (k + 1 < m->ncouplings) {
		int n = m->chain[k + 1];
		m->comp[n]->coupling->load(m, &m->slots[n], q, J, T);
		return;
	}
	*J = 0;
	*T = q->T_s / m->p.final_drive;
}
/* The input speed of the coupling at place k from a state alone: w_2 =
 * i w_f for the first, else the output of the one before. */
double cvt_coupling_input_speed(const struct cvt_model *m, int k, double t, const double *y);

/* Everything the channels, the summary and the tests read at one instant. */
/*
 * Where the events are evaluated: the state, and the quantities there,
 * made once for all the events that ask (cvt_event_quantities): a root
 * search evaluates every watched event at each of its points.
 */
struct cvt_event_at {
	double t;
	const double *y;
	int have_q;
	struct cvt_quantities q;
};

/* The event point at (t, y), its quantities not made yet. */
static inline void cvt_event_at_init(struct cvt_event_at *at, double t, const double *y)
{
	at->t = t;
	at->y = y;
	at->have_q = 0;
}

/* The quantities at the event point (made on the first call). */
struct cvt_model;
const struct cvt_quantities *cvt_event_quantities(const struct cvt_model *m, struct cvt_event_at *at);

struct cvt_point {
	double t;
	double y[CVT_MAX_MOTION];   /* physical state: CVT_Y_*, then extra components' */
	double ledger[CVT_MAX_LEDGER]; /* CVT_L_*, then extra components' */
	double ratio, ratio_rate;
	double twist_rate;          /* eps' */
	double v;                   /* vehicle speed rw wv, m/s */
	double T_s, T_p, T_e, T_bf, T_ex, T_drag;
	double m_road;
	int has_geometry;           /* the fields below are valid */
	struct cvt_geometry geom;
	double rp_dot, rs_dot, vax_p, vax_s;
	/* the components' outputs (struct cvt_component.nout; NAN where a
	 * component is absent or the point has no dynamics): the throttle
	 * (the engine corners'), the variator's (the forces law's and
	 * belt_check's), the couplings' (the shoe clutch's torque, capacity,
	 * bell speed and state; the belt's), ...; read through their channel
	 * rows. What stays above is the study's (doc/ARCHITECTURE.md "What a
	 * point holds"). Only the model's first nout are written: the places
	 * after them belong to no component. */
	double out[CVT_MAX_OUT];
};

#define CVT_GRAVITY 9.80665
#define CVT_V_EPS 0.1          /* m/s, rolling resistance smoothing */

/* ---- one formula per quantity (used by every component and event) ---- */

#include <math.h>

/* Wheel-shaft torque T_s = kt eps + ct eps' [5]. */
static inline double cvt_shaft_torque(const struct cvt_params *p, double eps, double eps_dot)
{
	return p->kt * eps + p->ct * eps_dot;
}

/* Torque on the primary T_p for shaft torque T_s at ratio i; power_back:
 * power flows from the wheel (doc/MODEL.md "The CVT's efficiency and its
 * direction"). */
static inline double cvt_primary_torque(const struct cvt_model *m, double i, double T_s, int power_back)
{
	if (m->p.eta_mode == CVT_ETA_DISSIPATIVE && power_back)
		return i * T_s * m->p.eta;
	return i * T_s * m->inv_eta;
}

/* Whether the curve engine has its speed governor (doc/MODEL.md "Speed
 * governor"): then its state is q->gov_plate. */
static inline int cvt_speed_governed(const struct cvt_params *p)
{
	return p->engine == CVT_ENGINE_CURVE && p->w_gov > 0;
}

/* Engine torque T_e at wf; below_idle: the power engine's idle governor;
 * gov_plate: the speed governor's plate (1: none, or fully open).
 * doc/MODEL.md "Speed governor": plate = min(max(driver, idle governor),
 * speed governor), T_e = plate T_wot - (1 - plate L) T_mot. */
static inline double cvt_engine_torque(const struct cvt_params *p, double wf, int below_idle,
				       double gov_plate)
{
	switch (p->engine) {
	case CVT_ENGINE_POWER:
		return p->Pmax / (below_idle ? p->w_idle : wf);
	case CVT_ENGINE_TORQUE:
		return p->Tmax;
	case CVT_ENGINE_CURVE: {
		struct cvt_throttle_spec th;
		cvt_params_throttle_spec(p, &th);
		if (!cvt_speed_governed(p))
			return cvt_engine_curve_output(&p->curve, &th, wf);
		double plate = fmin(cvt_throttle_effective(&th, wf), gov_plate);
		return cvt_engine_plate_torque(&p->curve, &th, plate, wf);
	}
	default:
		return 0;
	}
}

/* Flywheel loss torque T_bf(wf). */
static inline double cvt_flywheel_loss_torque(const struct cvt_params *p, double wf)
{
	return p->bf * wf * (p->bf_law == CVT_BF_QUADRATIC ? fabs(wf) : 1);
}

/* The secondary's speed w_2 = i wf (q->w_2 where the quantities are made;
 * this from a state alone). */
static inline double cvt_secondary_speed(double i, double wf)
{
	return i * wf;
}

/* The wheel speed: the final drive's output less the spring's twist rate. */
static inline double cvt_wheel_speed(const struct cvt_model *m, const struct cvt_quantities *q)
{
	return q->w_out * m->inv_final_drive - q->eps_dot;
}

/* The vehicle speed rw wv, m/s. */
static inline double cvt_vehicle_speed(const struct cvt_params *p, double wv)
{
	return p->rw * wv;
}

struct cvt_model;
/* Road load T_ex for multiplier m_road at wheel speed wv. */
double cvt_road_load(const struct cvt_model *m, double m_road, double wv);
/* Aerodynamic drag torque b_v wv |wv|. */
double cvt_drag_torque(const struct cvt_model *m, double wv);

/* ---- building ---- */

/* The study's model: copies p, refreshes constants, starts the schedule
 * (accelerate at t = 0). */
void cvt_model_init(struct cvt_model *m, const struct cvt_params *p);
/*
 * The study's model plus extra components after it (extra may be NULL when
 * nextra is 0). Fails when the components need more states, ledger terms,
 * events or components than the CVT_MAX_* limits.
 */
int cvt_model_init_with(struct cvt_model *m, const struct cvt_params *p,
			const struct cvt_component *const *extra, int nextra,
			struct cvt_error *err);

/* Recomputes the derived constants after m->p changed. */
void cvt_model_refresh(struct cvt_model *m);

/* Initial state of doc/MODEL.md "Initial state, events and restarts" (ledger
 * zero), m->ny entries; locks the modes. */
void cvt_model_initial_state(struct cvt_model *m, double *y);

/*
 * Chooses every mode from the state at time t (a start, or after a parameter
 * change). A quantity exactly at its switch keeps the current mode.
 */
void cvt_model_lock_modes(struct cvt_model *m, double t, const double *y);

/* ---- what the integrator driver asks ---- */

/* dy/dt under the locked modes. Returns 0, or 1 if a value is not finite. */
int cvt_model_rhs(const struct cvt_model *m, double t, const double *y, double *dy);
/* The same from the quantities cvt_model_quantities made at that (t, y)
 * under the same modes (an event point's: cvt_model_event_values_at). */
int cvt_model_rhs_from(const struct cvt_model *m, const struct cvt_quantities *q, double *dy);

/* Every part's modes (the components' private blocks and struct cvt_modes),
 * saved and put back around a trial of a mode (the clutch's slip at a
 * restart: which way its slip grows in the modes the segment starts in). */
struct cvt_model_mode_state {
	struct cvt_modes modes;
	_Alignas(16) unsigned char priv[CVT_MAX_PRIVATE];
};
void cvt_model_save_modes(const struct cvt_model *m, struct cvt_model_mode_state *to);
void cvt_model_restore_modes(struct cvt_model *m, const struct cvt_model_mode_state *from);
/* The modes a segment starting at (t, y) would start in: every other part's
 * begin_segment decisions (a stop left, a band's edge) than the one at
 * `self` (the part trying its own modes), their events' directions
 * discarded and the model's event table untouched. Not nested: inside a
 * trial it does nothing. */
void cvt_model_segment_modes(struct cvt_model *m, const struct cvt_slots *self, double t, const double *y);

/* A solver segment starts at (t, y): every component locks what the segment
 * keeps fixed and plans its events; returns how many are watched (their
 * directions in m->event_dir). */
int cvt_model_begin_segment(struct cvt_model *m, double t, const double *y);
/* Values of the watched events at an event point: its quantities, where
 * an event made them (at->have_q), are what the right-hand side there
 * would make. */
void cvt_model_event_values_at(const struct cvt_model *m, struct cvt_event_at *at, double *g);
/* The crossings found[k] (+1/-1/0 per watched event) happened at (t, y):
 * each owner acts (may change modes and y), the couplings last, in chain
 * order (each decides in the modes of those before it). */
void cvt_model_apply_events(struct cvt_model *m, double t, double *y, const int *found);
/* Whether watched event k is a smooth one (struct cvt_event_decl), and
 * whether every crossing found (at least one) is: the run steps past them
 * without a restart. */
int cvt_model_event_smooth(const struct cvt_model *m, int k);
int cvt_model_events_smooth(const struct cvt_model *m, const int *found);
/* The first hard stop later than t over all components (INFINITY: none). */
double cvt_model_next_stop(const struct cvt_model *m, double t);
/* Landed on time t: runs at_stop of every component whose stop is at t
 * (within tol); returns how many did. */
int cvt_model_take_stops(struct cvt_model *m, double t, double tol, double *y);
/* The shortest max_step of the components after (t, y) (INFINITY: none). */
double cvt_model_max_step(const struct cvt_model *m, double t, const double *y);
/* The largest stiffness rate (1/s) of the components at (t, y). */
double cvt_model_stiffness(const struct cvt_model *m, double t, const double *y);

/* ---- reading ---- */

/* Fills the quantities at (t, y) (the three passes, no derivatives). */
void cvt_model_quantities(const struct cvt_model *m, double t, const double *y,
			  struct cvt_quantities *q);
/* The same for the integrator's right-hand side: the locked couplings'
 * solves start from warm[place] and leave their roots there
 * (CVT_MAX_COUPLINGS of them, the simulator's, forgotten at each restart). */
void cvt_model_quantities_warm(const struct cvt_model *m, double t, const double *y,
			       struct cvt_quantities *q, struct cvt_clutch_warm *warm);
/*
 * Derived quantities; geometry (a root solve) only when with_geometry. y
 * may hold only the motion states (ledger NULL-like: with_ledger 0 fills
 * pt->ledger with NAN).
 */
void cvt_model_point(const struct cvt_model *m, double t, const double *y,
		     int with_ledger, int with_geometry, struct cvt_point *pt);
/*
 * The part of a point that the states give without the dynamics: t, y,
 * ratio, v, twist_rate, T_s and the outputs that need no torque (the
 * throttle, the couplings' speeds and states; as cvt_model_point has them,
 * bit for bit); every other torque, the ledger, the geometry and the other
 * outputs (the variator's, the couplings' torques) are NAN. For 1 ms grids of
 * speeds and modes, and the peak trackers' screens.
 */
void cvt_model_motion_point(const struct cvt_model *m, double t, const double *y,
			    struct cvt_point *pt);

/* The index in y of the state a component declared under name (-1: none
 * in this model). */
int cvt_model_find_state(const struct cvt_model *m, const char *name);
/* The index of the ledger term named name in a point's ledger (-1: none). */
int cvt_model_find_ledger(const struct cvt_model *m, const char *name);

/* The secondary's speed w_2 at which the coupling starts to carry torque
 * (the front ends' shift-curve guide; NAN: no coupling, or at once). */
double cvt_model_engage_speed(const struct cvt_model *m);

/* The ratio law's i, di/dt and target (NAN: none) at (t, y). */
double cvt_model_ratio(const struct cvt_model *m, double t, const double *y);
double cvt_model_ratio_rate(const struct cvt_model *m, double t, const double *y);
double cvt_model_ratio_target(const struct cvt_model *m, double t);

/* Side of each event of a component (bit k: event k's value > 0) at (t, y),
 * for restart-only events: watched in the direction that leaves the side. */
int cvt_event_sides(const struct cvt_model *m, const struct cvt_slots *s,
		    const struct cvt_event_decl *events, int nevents, double t, const double *y);

/* Those events' directions in a segment (the way that leaves each side),
 * and the sides after event k crossed (found: +1 rising, -1 falling). */
static inline void cvt_event_sides_dirs(int sides, int nevents, int *dir)
{
	for (int k = 0; k < nevents; k++)
		dir[k] = (sides >> k) & 1 ? -1 : 1;
}

static inline int cvt_event_sides_cross(int sides, int k, int found)
{
	return found > 0 ? sides | 1 << k : sides & ~(1 << k);
}

/* Stored energy of every component (1/2 Jf wf^2 + 1/2 Jv wv^2 + 1/2 kt eps^2). */
double cvt_model_stored_energy(const struct cvt_model *m, double t, const double *y);
/* Sources minus losses minus work out of the ledger block of y, and the
 * largest magnitude among sources (for the residual's scale). */
double cvt_model_ledger_balance(const struct cvt_model *m, const double *y, double *sources);

/* In dissipative mode every loss is >= 0: the name of the first loss term
 * of y's ledger that is clearly negative (its value in *value), or NULL. */
const char *cvt_model_negative_loss(const struct cvt_model *m, const double *y, double *value);

/* What limits the step at (t, y), in words for a note: the state that
 * changes fastest against its scale (|y'| / (|y| + floor)), the component
 * with the largest stiffness rate, and the modes. */
void cvt_model_step_limit_text(const struct cvt_model *m, double t, const double *y, char *buf,
			       size_t size);

/* Why cvt_model_rhs fails at (t, y), in words: the first derivative that is
 * not finite (its state and component) and the quantity behind it. */
void cvt_model_rhs_explain(const struct cvt_model *m, double t, const double *y, char *buf,
			   size_t size);

/* Records why no mode fits (the first reason is kept); see struct cvt_model. */
void cvt_model_fault(struct cvt_model *m, const char *fmt, ...) CVT_PRINTF(2, 3);

/* A ratio command at (t, y), by the ratio law. */
int cvt_model_ratio_command(struct cvt_model *m, double t, const double *y,
			    enum cvt_ratio_command cmd, double value, struct cvt_error *err);
/* Whether parameters next are acceptable at (t, y) (the ratio law's check;
 * what, e.g. "ct = 5", starts the message). */
int cvt_model_check_params(const struct cvt_model *m, const struct cvt_params *next, double t,
			   const double *y, int at_start, const char *what, struct cvt_error *err);
/* Installs next at time t; every component responds. at_start: nothing has
 * run, so y becomes the new initial state. */
void cvt_model_set_params(struct cvt_model *m, const struct cvt_params *next, double t, double *y,
			  int at_start);

#endif
