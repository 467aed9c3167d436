/*
 * Scoring a run against a measured log (logfile.h): the model read at the
 * log's own times (cvt_sim_add_times: the integrator's dense output, not a
 * grid), model minus measured per channel, and the shift curve (engine rpm
 * against vehicle speed). doc/MODEL.md "Scoring against a measured log".
 *
 * Keys (cvt_log_key_families, one row per family for `params --metrics`):
 *   log_rms_CH, log_max_CH   rms and largest |model - measured| of channel
 *                            CH over the rows in the run's time
 *   log_shift_rms_rpm,       rms and mean of model minus measured engine
 *   log_shift_bias_rpm       rpm at the measured speed, over the rows where
 *                            the measured speed rises (up to its smoothed
 *                            peak) and the model's shift curve is there
 *                            (its clutch locked, where it has one)
 *   log_shift_from_kmh, log_shift_to_kmh   the measured speeds they span
 * nan where the log lacks what a key needs.
 */
#ifndef CVTBENCH_LOGSCORE_H
#define CVTBENCH_LOGSCORE_H

#include <stddef.h>
#include "cvtbench/core/channels.h"
#include "cvtbench/core/sim.h"
#include "cvtbench/process/logfile.h"

struct cvt_log_score {
	const struct cvt_log *log;
	double *times;        /* model times of the rows in [0, t_end] */
	size_t first, n, got; /* rows first .. first + n - 1; samples got */
	double *model;        /* got x nch model values, row-major */
	double *model_n, *model_v;
	unsigned char *locked;
	/* the clutch's state row (clutch_state) where the run has a clutch,
	 * else NULL: every sample counts as locked */
	const struct cvt_channel_info *clutch;
	int has[CVT_LOG_MAX_CHANNELS]; /* the run has the channel */
	/* the model's rows of the log's channels (cvt_channel_value: a row
	 * may be a component's output, without get) */
	const struct cvt_channel_info *row[CVT_LOG_MAX_CHANNELS];
	double (*get_n)(const struct cvt_point *pt), (*get_v)(const struct cvt_point *pt);
	int col_n, col_v;     /* the log's n_p_rpm and v_kmh columns (-1: none) */
	double rms[CVT_LOG_MAX_CHANNELS], max[CVT_LOG_MAX_CHANNELS];
	double shift_rms, shift_bias, shift_from, shift_to;
	size_t shift_rows;
	double *shift_d;      /* per row got: the shift-curve residual, tapered in over the
			       * curve's first and last 2 km/h (NAN: not counted) */
};

struct cvt_log_key_family {
	const char *name, *unit, *help;
};
const struct cvt_log_key_family *cvt_log_key_families(size_t *n);

/* Reads the model at the log's rows in [0, t_end] (log->offset applied)
 * from sim, which has not run yet; s and log must outlive the run. */
int cvt_log_score_attach(struct cvt_log_score *s, const struct cvt_log *log, struct cvt_sim *sim,
			 double t_end, struct cvt_error *err);
/* The keys, after the run. */
void cvt_log_score_finish(struct cvt_log_score *s);
/* "key=value\n" for each key (%.10g; nan) into buf; returns the length. */
size_t cvt_log_score_format(const struct cvt_log_score *s, char *buf, size_t size);
/* The value of key NAME (nan: none such, or not computed); 0 if it exists. */
int cvt_log_score_get(const struct cvt_log_score *s, const char *name, double *v);
void cvt_log_score_free(struct cvt_log_score *s);

/*
 * The residual vectors the keys reduce, for a fit (doc/MODEL.md "Fitting"),
 * after finish. shift: per row in the run, model minus measured engine rpm
 * at the measured speed (the rows of log_shift_rms_rpm, tapered in over the
 * model curve's first and last 2 km/h; 0 elsewhere); time:
 * per channel the run has and the log varies, per row, model minus
 * measured over the channel's measured spread (standard deviation; 0 where
 * missing); both: the two, the shift rows over the engine rpm's spread.
 * The length depends on the log, t_end and the channels only, never on the
 * run's result. cvt_log_score_residuals writes it into r and returns how
 * many entries are counted (not a 0 for a missing value).
 */
enum { CVT_LOG_OBJ_SHIFT = 1, CVT_LOG_OBJ_TIME = 2, CVT_LOG_OBJ_BOTH = 3 };
size_t cvt_log_score_residual_len(const struct cvt_log_score *s, unsigned objective);
size_t cvt_log_score_residuals(const struct cvt_log_score *s, unsigned objective, double *r);

/* The channel-independent nearness for resampling ch (logfile.h's
 * cvt_log_value_at): 1.5 of its mean spacing. */
double cvt_log_near(const struct cvt_log *log, const struct cvt_log_channel *ch);

/*
 * --align launch (and the workbench's `logfile FILE align launch`): sets
 * log->offset so that the log's launch (cvt_log_launch) falls on the
 * model's same event, found by a light run of case c (with overrides) on
 * a 1 ms grid; the model's throttle only where it has one, else both use
 * the speed. note gets "offset ... (--align launch: ...)" without a line
 * end. Returns 0; -1 with err (no launch in the log or in the model, the
 * run failed: *failed set).
 */
struct cvt_case;
int cvt_log_align_launch(struct cvt_log *log, const struct cvt_case *c, const char *const *overrides,
			 size_t n, char *note, size_t size, int *failed, struct cvt_error *err);

#endif
