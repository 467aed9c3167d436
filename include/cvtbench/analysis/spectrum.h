/*
 * Amplitude spectra of uniformly sampled signals, computed with FFTW.
 *
 * For samples x_0 .. x_{n-1} at interval dt: the mean is removed, the window
 * w_j applied (Hann: w_j = (1 - cos(2 pi j / n)) / 2, periodic; none: w_j = 1),
 * the sequence zero-padded to nfft >= n, and
 *
 *     A_k = c_k |X_k| / sum_j w_j,   f_k = k / (nfft dt),   k = 0 .. nfft/2
 *
 * with c_k = 2 except at 0 Hz and at the Nyquist bin of an even nfft (c = 1).
 * A sine of unit amplitude whose frequency is a multiple of 1 / (n dt) gives
 * exactly 1 at its bin, with either window.
 *
 * Thread safety: FFTW's planner is not thread-safe; call these from one
 * thread at a time (the sweep runs its points in separate processes).
 * The FFTW plan (and its arrays) for the last transform length is kept for
 * the process, made on the first spectrum: a process plans once.
 */
#ifndef CVTBENCH_SPECTRUM_H
#define CVTBENCH_SPECTRUM_H

#include <stddef.h>
#include "cvtbench/core/error.h"

enum cvt_window { CVT_WINDOW_NONE, CVT_WINDOW_HANN };

/* "hann" or "none"; fails with the list of words. */
int cvt_window_parse(const char *text, enum cvt_window *w, struct cvt_error *err);
const char *cvt_window_name(enum cvt_window w);

struct cvt_spectrum {
	size_t nbins;   /* nfft / 2 + 1 */
	size_t nfft;    /* transform length (>= number of samples) */
	double df;      /* bin spacing, Hz: 1 / (nfft dt) */
	double *amp;    /* nbins amplitudes, in the signal's unit; owned */
	enum cvt_window window;
};

/*
 * Computes the spectrum of x[0..n-1] (n >= 2, dt > 0, all finite). nfft is
 * the transform length, 0 meaning n; a larger value zero-pads (finer bins,
 * same amplitudes at the signal's own bins). On failure *out is left empty
 * (amp NULL) and err says why. Free with cvt_spectrum_free.
 */
int cvt_spectrum_compute(const double *x, size_t n, double dt, enum cvt_window w,
			 size_t nfft, struct cvt_spectrum *out, struct cvt_error *err);

void cvt_spectrum_free(struct cvt_spectrum *s);

/*
 * The dominant peak: the largest local maximum of A_k over k >= 2 (bins 0 and
 * 1 hold the leakage of a mean or a slow trend, not an oscillation), its
 * frequency refined by a parabola through the peak and its two neighbours:
 * through log A for Hann (exact for a Gaussian-shaped main lobe, within
 * 1 % of a bin for a sine), through A without a window (no shift for a
 * sine on a bin, whose neighbours are zero). Returns the frequency in Hz and stores the peak bin's amplitude
 * in *amp (may be NULL); returns 0 when there is no such peak.
 */
double cvt_spectrum_peak(const struct cvt_spectrum *s, double *amp);

/* The smallest power of two >= n (n >= 1). */
size_t cvt_next_pow2(size_t n);

#endif
