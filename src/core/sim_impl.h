/*
 * The simulator's own state, shared by its two rooms: sim.c (segments,
 * restarts, advancing, parameter changes) and sim_sample.c (the samplers,
 * peak trackers and reach trackers, read from the integrator's steps). Not
 * an interface: the other modules use cvtbench/core/sim.h.
 */
#ifndef CVTBENCH_SIM_IMPL_H
#define CVTBENCH_SIM_IMPL_H

#include "cvtbench/core/sim.h"
#include "cvtbench/core/integrator.h"
#include "cvtbench/core/clutch.h"
#include "cvtbench/core/channels.h"

#include <math.h>

/* A peak tracker's screen of the current step (see screen_step). */
struct screen {
	double ta, tb;        /* the step it belongs to */
	long segment;         /* and its segment (sim->segments) */
	double gb, db;        /* value and rate at tb, for the next step's ta */
	int usable;           /* a step with a usable bound */
	double h, c[4];       /* cubic in s = (t - ta) / h */
	double hi;            /* the cubic's maximum on the step */
	double crude;         /* margin before the midpoint check */
	double margin;        /* after it (NAN: not checked yet) */
};

struct sampler {
	double every;
	long k;              /* index of the next sample */
	unsigned flags;
	cvt_sample_fn fn;    /* a sampler, or */
	void *ctx;
	cvt_peak_fn get;     /* a peak tracker */
	struct cvt_peak *peak;
	struct screen scr;
	int reach;           /* a peak tracker off the grid (cvt_sim_add_reach) */
	cvt_gate_fn gate;    /* asked once a step whether its samples are wanted */
	double gate_tn;      /* the step end it was last asked at */
	int gate_open;       /* and its answer */
	const double *times; /* cvt_sim_add_times: these instead of the grid */
	long ntimes;
};

struct cvt_sim {
	struct cvt_integrator *it;
	int smooth_off;      /* the segment's smooth events are not watched (BDF) */
	struct cvt_model model;
	/* the extra components it was created with (a rebuild keeps them) */
	const struct cvt_component *extra[CVT_MAX_COMPONENTS];
	int nextra;
	/* their rows, made absolute (cvt_sim_extra_params, cvt_sim_channels) */
	struct cvt_param_info extra_params[CVT_MAX_COMPONENTS * 4];
	size_t nextra_params;
	struct cvt_channel_info extra_channels[CVT_MAX_COMPONENTS * 4];
	size_t nextra_channels;
	int ny;               /* the model's state size */
	double t;             /* complete up to here */
	double t_seg;         /* start of the current segment */
	double tn;            /* integrator time, >= t unless a restart is pending */
	double next_stop;     /* from the player */
	int restart_pending;  /* restart at t from ycur before the next step */
	int switch_pending;   /* the integrator stopped at an event or a model
			       * stop at tn that a later advance has not reached */
	int switch_events[CVT_MAX_EVENTS];
	int started;          /* a step has been taken: initial state is fixed */
	int nroots;
	long segments;        /* segments started so far */
	long step_limit;      /* cvt_sim_set_step_limit (0: none) */
	long seg_steps;       /* steps of the current segment */
	int chatter;          /* events in a row that ended segments of no length */
	int bad_rhs;          /* a right-hand side failed at (bad_t, bad_y) */
	double bad_t, bad_y[CVT_MAX_STATES];
	char note[CVT_ERROR_MAX]; /* for the front ends (cvt_sim_note) */
	int note_ready;
	/* the points peak_value made during this emit_samples: the trackers of
	 * one step ask for the same ones (both ends, and the points of their
	 * slopes), as motion points first */
	struct point_memo {
		double t, y[CVT_MAX_MOTION];
		int motion;       /* cvt_model_motion_point's, else cvt_model_point's */
		struct cvt_point pt;
	} memo[8];
	int nmemo;
	/* the last step's cubic (hermite_state), its coefficients made once
	 * for all the times read in the step */
	struct {
		double ta, tb, h;
		long segment;
		double c[4][CVT_MAX_MOTION];
	} cubic;
	/* the quantities of the last right-hand side (rhs_cb): the events at
	 * a step's end ask at the point the solver evaluated last, and take
	 * them (the forces law's events read the torques); forgotten whenever
	 * the modes may change (forget_event_point) */
	struct {
		int ok;
		double t, y[CVT_MAX_MOTION]; /* the motion states: all q reads */
		struct cvt_quantities q;
	} event_point;
	int events_read_q;    /* some event has read the quantities (roots_cb) */
	/* the locked couplings' warm starts in the solver's own steps
	 * (rhs_cb; doc/MODEL.md "Locked solve's warm start"): forgotten with
	 * the event point, at every restart and mode change */
	struct cvt_clutch_warm warm[CVT_MAX_COUPLINGS];
	double ycur[CVT_MAX_STATES];

	double stored0;       /* stored energy at t = 0 */
	double param_work;    /* stored-energy jumps from parameter changes */

	struct sampler samplers[CVT_SIM_MAX_SAMPLERS];
	int nsamplers;
};

/* Two times closer than this are one (a grid time that is the end but for
 * rounding). */
static inline double time_tol(double t)
{
	return 1e-12 * (fabs(t) > 1 ? fabs(t) : 1);
}

/* sim_sample.c: the state at t from a step ending exactly there (a clipped
 * step; sim.c's exact stops use it too), and the samplers' output of the
 * steps up to limit (inclusive: a sample at limit itself too). */
void cvt_sim_exact_state(struct cvt_sim *sim, double t, double *y);
/* The state at t inside the segment's last step (the dense output; t = tn:
 * the step's end). */
void cvt_sim_state_at(struct cvt_sim *sim, double t, double *y);
void cvt_sim_emit_samples(struct cvt_sim *sim, double limit, int inclusive);
void cvt_sim_gates_at_restart(struct cvt_sim *sim);

#endif
