#include "cvtbench/analysis/spectrum.h"
#include "cvtbench/core/constants.h"

#include <fftw3.h>
#include <limits.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>


int cvt_window_parse(const char *text, enum cvt_window *w, struct cvt_error *err)
{
	if (!strcmp(text, "hann")) {
		*w = CVT_WINDOW_HANN;
		return 0;
	}
	if (!strcmp(text, "none")) {
		*w = CVT_WINDOW_NONE;
		return 0;
	}
	return cvt_error_set(err, "unknown window '%s' (expected hann or none)", text);
}

const char *cvt_window_name(enum cvt_window w)
{
	return w == CVT_WINDOW_HANN ? "hann" : "none";
}

size_t cvt_next_pow2(size_t n)
{
	size_t p = 1;
	while (p < n)
		p <<= 1;
	return p;
}

void cvt_spectrum_free(struct cvt_spectrum *s)
{
	free(s->amp);
	s->amp = NULL;
	s->nbins = s->nfft = 0;
}

/*
 * Fills in[0..n-1] with (x - mean) * w and returns sum w. The Hann cosines
 * come from a rotation recurrence, resynchronised with cos() every 256
 * samples so the error stays at rounding level for any n.
 */
static double prepare(const double *x, size_t n, enum cvt_window w, double *in)
{
	double mean = 0;
	for (size_t j = 0; j < n; j++)
		mean += x[j];
	mean /= (double)n;
	if (w == CVT_WINDOW_NONE) {
		for (size_t j = 0; j < n; j++)
			in[j] = x[j] - mean;
		return (double)n;
	}
	double th = 2.0 * CVT_PI / (double)n, ct = cos(th), st = sin(th);
	double c = 1, s = 0, sum = 0;
	for (size_t j = 0; j < n; j++) {
		if ((j & 255) == 0) {
			c = cos(th * (double)j);
			s = sin(th * (double)j);
		}
		double wj = 0.5 * (1.0 - c);
		in[j] = (x[j] - mean) * wj;
		sum += wj;
		double c2 = c * ct - s * st;
		s = s * ct + c * st;
		c = c2;
	}
	return sum;
}

/*
 * The plan and its arrays for the last transform length, kept for the
 * process: planning is the costly part of a spectrum (~9 ms for 32768
 * points the first time), and a sweep's points or repeated spectra use one
 * length. Made on the first spectrum only, replaced when the length
 * changes.
 */
struct plan {
	size_t nfft;
	double *in;
	fftw_complex *X;
	fftw_plan plan;
};

static struct plan cached;

static void plan_drop(struct plan *p)
{
	if (p->plan)
		fftw_destroy_plan(p->plan);
	fftw_free(p->in);
	fftw_free(p->X);
	memset(p, 0, sizeof *p);
}

static struct plan *plan_for(size_t nfft)
{
	if (cached.plan && cached.nfft == nfft)
		return &cached;
	plan_drop(&cached);
	cached.in = fftw_alloc_real(nfft);
	cached.X = fftw_alloc_complex(nfft / 2 + 1);
	if (cached.in && cached.X)
		cached.plan = fftw_plan_dft_r2c_1d((int)nfft, cached.in, cached.X, FFTW_ESTIMATE);
	if (!cached.plan) {
		plan_drop(&cached);
		return NULL;
	}
	cached.nfft = nfft;
	return &cached;
}

int cvt_spectrum_compute(const double *x, size_t n, double dt, enum cvt_window w,
			 size_t nfft, struct cvt_spectrum *out, struct cvt_error *err)
{
	memset(out, 0, sizeof *out);
	if (n < 2)
		return cvt_error_set(err, "a spectrum needs at least 2 samples (got %zu)", n);
	if (!(dt > 0) || !isfinite(dt))
		return cvt_error_set(err, "sample interval '%g' must be positive", dt);
	if (nfft == 0)
		nfft = n;
	if (nfft < n || nfft > (size_t)INT_MAX)
		return cvt_error_set(err, "transform length %zu out of range", nfft);
	for (size_t j = 0; j < n; j++)
		if (!isfinite(x[j]))
			return cvt_error_set(err, "sample %zu is not finite", j);

	size_t nb = nfft / 2 + 1;
	double *amp = malloc(nb * sizeof *amp);
	struct plan *pl = amp ? plan_for(nfft) : NULL;
	if (!pl) {
		free(amp);
		return cvt_error_set(err, "out of memory for a %zu-point spectrum", nfft);
	}
	double sumw = prepare(x, n, w, pl->in);
	for (size_t j = n; j < nfft; j++)
		pl->in[j] = 0;
	fftw_execute(pl->plan);
	for (size_t k = 0; k < nb; k++) {
		double c = (k == 0 || (nfft % 2 == 0 && k == nfft / 2)) ? 1.0 : 2.0;
		amp[k] = c * hypot(pl->X[k][0], pl->X[k][1]) / sumw;
	}
	out->amp = amp;
	out->nbins = nb;
	out->nfft = nfft;
	out->df = 1.0 / ((double)nfft * dt);
	out->window = w;
	return 0;
}

double cvt_spectrum_peak(const struct cvt_spectrum *s, double *amp)
{
	size_t best = 0;
	for (size_t k = 2; k + 1 < s->nbins; k++) {
		const double *a = s->amp;
		if (a[k] > a[k - 1] && a[k] >= a[k + 1] && (best == 0 || a[k] > a[best]))
			best = k;
	}
	if (amp)
		*amp = best ? s->amp[best] : 0;
	if (best == 0)
		return 0;
	double l = s->amp[best - 1], c = s->amp[best], r = s->amp[best + 1];
	if (s->window == CVT_WINDOW_HANN) {
		double floor_ = c * 1e-12; /* keeps log finite; c > l >= 0 */
		l = log(fmax(l, floor_));
		r = log(fmax(r, floor_));
		c = log(c);
	}
	double shift = 0, den = l - 2 * c + r;
	if (den < 0)
		shift = 0.5 * (l - r) / den;
	if (shift > 0.5)
		shift = 0.5;
	if (shift < -0.5)
		shift = -0.5;
	return ((double)best + shift) * s->df;
}
