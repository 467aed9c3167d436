/*
 * Metrics on sampled signals (the summary's extra keys, the sweep's
 * metrics). Pure: memory only, no I/O, no simulator. Each function states
 * its definition; man/cvtbench.1 (METRICS) says the same in user terms.
 */
#ifndef CVTBENCH_ANALYSIS_H
#define CVTBENCH_ANALYSIS_H

#include <stddef.h>
#include "cvtbench/core/error.h"

/*
 * A signal on a uniform grid whose memory stays bounded: once `max` samples
 * are held, neighbouring pairs are averaged (the grid step doubles) and from
 * then on every `factor` incoming samples are averaged into one. Sample i
 * stands for time t0 + (factor - 1) h / 2 + i factor h, where h is the input
 * step. Short runs (fewer than `max` input samples) are kept exactly.
 */
struct cvt_history {
	double *v;
	size_t n, cap, max;   /* held, allocated, limit (even, >= 2) */
	double t0, h;         /* time of the first input sample, input step */
	size_t factor;        /* input samples per held sample (a power of 2) */
	double acc;           /* partial average of the next held sample */
	size_t nacc;
	int failed;           /* an allocation failed: the history is incomplete */
};

#define CVT_HISTORY_MAX ((size_t)1 << 19)

/* max 0 means CVT_HISTORY_MAX. Allocates nothing until the first push. */
void cvt_history_init(struct cvt_history *hs, double t0, double h, size_t max);
/* Appends one input sample (sets `failed` and drops it if memory runs out). */
void cvt_history_push(struct cvt_history *hs, double value);
/* Time of held sample i, and the held grid step. */
double cvt_history_time(const struct cvt_history *hs, size_t i);
double cvt_history_step(const struct cvt_history *hs);
void cvt_history_free(struct cvt_history *hs);

/*
 * Settling time of y (n samples, y[i] at t0 + i dt) toward `final`: the last
 * time |y - final| exceeds frac * |peak - final|. The crossing after the last
 * sample that exceeds the band is located by linear interpolation; t0 when
 * no sample exceeds it; the time of the last sample if that one does.
 */
double cvt_settle_time(const double *y, size_t n, double t0, double dt,
		       double peak, double final, double frac);

/*
 * Index of the first local maximum: the first i in [1, n-2] with
 * y[i] > y[i-1] and y[i] >= y[i+1]; n when there is none.
 */
size_t cvt_first_peak(const double *y, size_t n);

/*
 * Dominant frequency (Hz) of y (n samples at interval dt): the peak of the
 * Hann-windowed amplitude spectrum with the mean removed, zero-padded to a
 * power of two, refined by log-parabolic interpolation (cvt_spectrum_peak).
 * 0 when y has fewer than 8 samples or no spectral peak. Fails only when
 * the transform cannot be computed (memory, non-finite samples).
 */
int cvt_dominant_frequency(const double *y, size_t n, double dt, double *freq,
			   struct cvt_error *err);

/*
 * Oscillation frequency (Hz) of y after its first peak: the dominant
 * frequency (above) of the first differences y[i+1] - y[i] from the first
 * local maximum on. Differencing weights the spectrum by 2 sin(pi f dt),
 * about 2 pi f dt, so the slow drift of a signal's mean (the twist follows
 * the load) does not pass for an oscillation; the peak of a lightly damped
 * oscillation stays where it is. 0 when y has no peak or too few samples
 * after it. Overwrites y from the first peak on.
 */
int cvt_oscillation_frequency(double *y, size_t n, double dt, double *freq,
			      struct cvt_error *err);

/*
 * Integral of max(f, 0) dt over samples (t_k, f_k) given in time order, by
 * the trapezoidal rule on the positive part of the piecewise-linear
 * interpolant: an interval where f changes sign contributes its positive
 * triangle exactly. Feed it sample by sample, or use cvt_positive_integral.
 */
struct cvt_pos_integral {
	double t, f, sum;
	int started;
};

void cvt_pos_integral_init(struct cvt_pos_integral *a);
void cvt_pos_integral_add(struct cvt_pos_integral *a, double t, double f);
double cvt_positive_integral(const double *t, const double *f, size_t n);

/*
 * End of the last ratio ramp, from samples (t, ratio, ratio_rate) in time
 * order, ratio_rate being the right derivative di/dt. When a sample that
 * moves (rate != 0) is followed by one that does not, the ramp ended at
 * t_prev + |ratio - ratio_prev| / |rate_prev| (exact for a linear ramp,
 * clamped to the interval). cvt_ramp_end gives: that time for the last ramp;
 * 0 when the ratio never moved; NaN when it still moves at the last sample.
 */
struct cvt_ramp_tracker {
	double t, ratio, rate;
	double end;
	int started;
};

void cvt_ramp_tracker_init(struct cvt_ramp_tracker *r);
void cvt_ramp_tracker_add(struct cvt_ramp_tracker *r, double t, double ratio,
			  double rate);
double cvt_ramp_end(const struct cvt_ramp_tracker *r);

#endif
