/*
 * Run summary (doc/MODEL.md "Outputs"): peaks on a fixed 1 ms grid of the
 * continuous solution (independent of the CSV interval), final values of
 * channels (in the channel's own unit: channels.h converts, not this file),
 * energy residual and solver work. One table of keys drives `--summary`
 * output, sweep metrics, plot's axis units and the man page's METRICS.
 *
 * What is computed. The study's keys (the first CVT_SUMMARY_STUDY_KEYS)
 * cost a few comparisons a sample. The analysis keys (CVT_KEY_ANALYSIS)
 * are computed only when s->analysis is set, and settle_time and
 * osc_freq_hz (CVT_KEY_HISTORY: a 1 ms history and a spectrum) only when
 * s->no_history is 0 as well. cvt_summary_init sets both for everything;
 * cvt_summary_select narrows them to a list of keys. A key not computed
 * reads as NaN. The mechanical CVT's keys (CVT_KEY_MECHANICAL) are
 * computed for every run that has the part, and only listed for those.
 */
#ifndef CVTBENCH_SUMMARY_H
#define CVTBENCH_SUMMARY_H

#include <stddef.h>
#include "cvtbench/analysis/analysis.h"
#include "cvtbench/core/sim.h"

#define CVT_SUMMARY_GRID 1e-3

struct cvt_summary {
	double peak_torque, t_peak_torque;
	double peak_twist, t_peak_twist;
	double final_speed_kmh, final_primary_rpm, final_torque;
	double distance;
	double energy_residual;
	long steps, rhs_evals;
	long samples;
	/*
	 * Analysis keys (issue 5, man/cvtbench.1 METRICS), after doc/MODEL.md's eleven.
	 * settle_time and osc_freq_hz need the run's torque and twist on the
	 * 1 ms grid (a bounded cvt_history, about 16 bytes per ms up to 524 s);
	 * set no_history = 1 between init and attach to skip them (NaN).
	 */
	double min_twist, peak_power_wheel, t_ramp_end, settle_time, osc_freq_hz;
	double energy_engine, energy_recovered, loss_cvt, loss_damper;
	int no_history;
	int analysis;        /* compute the CVT_KEY_ANALYSIS keys (init: 1); without
			      * them the 1 ms sampler runs only for the mechanical
			      * keys: the peaks always come from screened peak
			      * trackers (cvt_sim_add_peak) */
	/*
	 * The mechanical CVT's keys (CVT_KEY_MECHANICAL, doc/MODEL.md "Mechanical
	 * CVT channels and summary keys"),
	 * from the 1 ms samples of speeds and modes, read only in the steps where
	 * a first-time key can be found (top_speed_kmh and belt_use_max from
	 * screened trackers on that grid, shift_rpm_mean the time average the
	 * forces law integrates); NaN when never reached (as t_ramp_end).
	 * `mechanical` (set by attach: the run has a clutch, the forces law, an
	 * engine curve or belt_check) runs the sampler for them whatever
	 * `analysis` says, and decides whether the formatted summary lists them.
	 */
	double engage_rpm, t_lockup, launch_rpm, shift_rpm_mean, top_speed_kmh, t_0_50, t_100m, belt_use_max;
	int mechanical;
	/* the launch, first clutch torque to lock-up: both are located events,
	 * so steps end there (the gate reads them exactly); between them the
	 * engine rpm's trapezoid sum over the 1 ms samples (launch_rpm) */
	int launch;                         /* 1: in it; 2: its end found (closed at the next step) */
	double launch_t0, launch_prev_t, launch_prev_rpm, launch_sum, lock_rpm;
	int shift_time_at, shift_angle_at;  /* the forces law's states (-1: none) */
	/* the forces law's shift friction loss (doc/MODEL.md "Shift friction and
	 * hysteresis"): its ledger term (-1: none), J at the end */
	int shift_friction_at;
	double loss_shift_friction;
	double shift_time, shift_angle;     /* off both stops: s, and wf's rad */
	double prev_t, prev_v, prev_x;      /* the last 1 ms sample */
	double gate_kmh, gate_x;            /* at the last step's end */
	int has_variator;    /* the forces law or belt_check: belt_use exists */
	int clutch;          /* what the belt note says: cvt_belt_note_kind */
	struct cvt_peak torque_peak, twist_peak, belt_peak, speed_peak;
	/* what attach watches (CVT_SUMMARY_PEAK_*, CVT_SUMMARY_LAUNCH): init
	 * all, select what its keys read (a tracker is a point or more a step:
	 * the three a sweep's engage_rpm, shift_rpm_mean, t_0_50,
	 * top_speed_kmh did not read were 13 % of its scooter point, the
	 * launch's samples 7 %); or them in before attach for a field read
	 * beside the keys (sweep --strict's belt) */
	unsigned reads;
	/* the belt's slip loss (clutch = primary; an analysis key, nan
	 * without it) and its ledger term's index (-1: none) */
	double loss_belt_slip;
	int belt_slip_at;
	double recovered_ledger;             /* the ledger's tally of max(0, -T_p wf) */
	struct cvt_ramp_tracker ramp;
	struct cvt_history torque_hist, twist_hist;
};

/* key flags */
#define CVT_KEY_ANALYSIS 1u  /* not one of the study's keys: computed on request */
#define CVT_KEY_HISTORY  2u  /* needs the 1 ms histories (and a spectrum) */
#define CVT_KEY_MECHANICAL 4u /* the mechanical CVT's: listed only for runs that have it */

#define CVT_SUMMARY_STUDY_KEYS 11

/* struct cvt_summary.reads */
#define CVT_SUMMARY_PEAK_TORQUE 1u /* torque_peak: peak_torque, t_peak_torque, settle_time */
#define CVT_SUMMARY_PEAK_TWIST  2u /* twist_peak: peak_twist, t_peak_twist */
#define CVT_SUMMARY_PEAK_BELT   4u /* belt_peak: belt_use_max */
#define CVT_SUMMARY_PEAK_SPEED  8u /* speed_peak: top_speed_kmh */
#define CVT_SUMMARY_LAUNCH     16u /* the 1 ms samples of the launch: launch_rpm */
#define CVT_SUMMARY_READS_ALL  31u

struct cvt_summary_key {
	const char *name;
	const char *unit;
	const char *help;
	int is_count;        /* print as an integer */
	double (*get)(const struct cvt_summary *s);
	unsigned flags;
	const char *channel; /* the channel it reduces (its unit is the key's), or NULL */
	const char *applies; /* the configurations it means something for (params --metrics) */
	/* the same as a predicate (NULL: every run) */
	int (*applies_to)(const struct cvt_params *p);
};

void cvt_summary_init(struct cvt_summary *s);
/* Computes only what the n keys need (call between init and attach). */
void cvt_summary_select(struct cvt_summary *s, const struct cvt_summary_key *const *keys,
			size_t n);
/*
 * belt_use above 1 (the belt would slip where its slip is not modelled: on
 * either pulley with clutch off or shoe, on the secondary with clutch
 * primary, which models the primary's; the results assume it grips
 * there): the largest belt use of a run with a variator
 * (the forces law or belt_check) and its first time, on the summary's 1 ms
 * grid of the continuous solution, for the front ends' note and --strict
 * (doc/MODEL.md "Belt use"). attach does nothing on a run without one.
 */
struct cvt_belt_watch {
	struct cvt_peak peak;
	int on;
	int clutch; /* what the belt note says: cvt_belt_note_kind */
};
int cvt_belt_watch_attach(struct cvt_belt_watch *w, struct cvt_sim *sim, struct cvt_error *err);
/* 1 when the belt use exceeded 1, with the words in buf ("belt_use
 * reaches V at t = T s ..."); 0 otherwise. */
int cvt_belt_watch_text(const struct cvt_belt_watch *w, char *buf, size_t size);
/* 1 when a belt use is over 1 beyond rounding: a belt carrying exactly its
 * capacity (the slipping primary, whose torque goes through e i T_2 and
 * back) reads 1 within a few ulp */
int cvt_belt_use_over(double use);
/* The same from a largest use and its time (a sweep point's summary) in a
 * run with that clutch (enum cvt_clutch_kind, or CVT_BELT_NOTE_SHOE_SLIP:
 * cvt_belt_note_kind). */
int cvt_belt_over_text(double value, double t, int clutch, char *buf, size_t size);
/* What the belt note says of a run with p: its clutch (enum
 * cvt_clutch_kind), or clutch shoe with belt_slip on, where the primary's
 * slip is modelled as with clutch primary */
#define CVT_BELT_NOTE_SHOE_SLIP 3
int cvt_belt_note_kind(const struct cvt_params *p);

/* Registers the 1 ms sampler on sim; s must outlive the run. */
int cvt_summary_attach(struct cvt_summary *s, struct cvt_sim *sim,
		       struct cvt_error *err);
/*
 * Takes final values, residual and work counts from sim at its current time,
 * computes the analysis keys and releases the histories.
 */
void cvt_summary_finish(struct cvt_summary *s, struct cvt_sim *sim);
/* Frees the histories (idempotent): call it on paths that skip finish. */
void cvt_summary_release(struct cvt_summary *s);

const struct cvt_summary_key *cvt_summary_keys(size_t *n);
const struct cvt_summary_key *cvt_summary_find(const char *name);

/* "key=value\n" for every key into buf (%.10g; counts as integers); the
 * CVT_KEY_MECHANICAL keys only for runs with the mechanical CVT. */
size_t cvt_summary_format(const struct cvt_summary *s, char *buf, size_t size);
/* The same for the n keys given, each of them; with units, "key=value
 * unit\n" (none for a dimensionless key, "-"). */
size_t cvt_summary_format_keys(const struct cvt_summary *s, const struct cvt_summary_key *const *keys,
			       size_t n, int units, char *buf, size_t size);
/* One key's value as the summary prints it ("%ld" or "%.10g", C locale). */
int cvt_summary_format_value(const struct cvt_summary_key *key, double v, char *buf, size_t size);

#endif
