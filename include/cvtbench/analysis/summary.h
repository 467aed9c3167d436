/*
 * Run summary (MODEL.md section 8): peaks on a fixed 1 ms grid of the
 * continuous solution (independent of the CSV interval), final values, energy
 * residual and solver work. One table of keys drives `--summary` output and
 * sweep metrics.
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
	 * Analysis keys (issue 5, man/cvtbench.1 METRICS), after MODEL.md's.
	 * settle_time and osc_freq_hz need the run's torque and twist on the
	 * 1 ms grid (a bounded cvt_history, about 16 bytes per ms up to 524 s);
	 * set no_history = 1 between init and attach to skip them (NaN).
	 */
	double min_twist, peak_power_wheel, t_ramp_end, settle_time, osc_freq_hz;
	double energy_engine, energy_recovered, loss_cvt, loss_damper;
	int no_history;
	/*
	 * The mechanical CVT's keys (VARIATOR.md section 5), from the 1 ms
	 * samples; NaN when never reached (as t_ramp_end). `mechanical` (set by
	 * attach: the run has a clutch, the forces law, an engine curve or
	 * belt_check) decides whether the formatted summary lists them.
	 */
	double engage_rpm, t_lockup, shift_rpm_mean, top_speed_kmh, t_0_50, t_100m, belt_use_max;
	int mechanical;
	double shift_rpm_sum;
	long shift_samples;
	double prev_t, prev_v, prev_x;
	int prev_state;
	double ratio_min, ratio_max;
	/* 1 between init and attach: only doc/MODEL.md's keys; no 1 ms sampler
	 * runs and the analysis keys are NaN (the peaks come from screened
	 * peak trackers, cvt_sim_add_peak, in either case) */
	int keys_only;
	struct cvt_peak torque_peak, twist_peak;
	struct cvt_pos_integral recovered;   /* of max(0, -T_p wf) */
	struct cvt_ramp_tracker ramp;
	struct cvt_history torque_hist, twist_hist;
};

struct cvt_summary_key {
	const char *name;
	const char *unit;
	const char *help;
	int is_count;        /* print as an integer */
	int mechanical;      /* listed only for runs with the mechanical CVT */
	double (*get)(const struct cvt_summary *s);
};

void cvt_summary_init(struct cvt_summary *s);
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

/* "key=value\n" for every key into buf (%.10g; counts as integers). */
size_t cvt_summary_format(const struct cvt_summary *s, char *buf, size_t size);

#endif
