#include "cvtbench/analysis/analysis.h"
#include "cvtbench/analysis/spectrum.h"
#include "cvtbench/core/grow.h"

#include <math.h>
#include <stdlib.h>

void cvt_history_init(struct cvt_history *hs, double t0, double h, size_t max)
{
	hs->v = NULL;
	hs->n = hs->cap = 0;
	if (max == 0)
		max = CVT_HISTORY_MAX;
	if (max < 2)
		max = 2;
	hs->max = max & ~(size_t)1;
	hs->t0 = t0;
	hs->h = h;
	hs->factor = 1;
	hs->acc = 0;
	hs->nacc = 0;
	hs->failed = 0;
}

static void halve(struct cvt_history *hs)
{
	size_t m = hs->n / 2;
	for (size_t i = 0; i < m; i++)
		hs->v[i] = 0.5 * (hs->v[2 * i] + hs->v[2 * i + 1]);
	hs->n = m;
	hs->factor *= 2;
}

static void append(struct cvt_history *hs, double value)
{
	if (hs->n == hs->cap) {
		/* never more than max: cvt_history_push halves at max */
		size_t cap = cvt_grow_capacity(hs->cap, hs->n + 1, sizeof *hs->v);
		if (cap > hs->max)
			cap = hs->max;
		if (!cap || CVT_GROW_EXACT(&hs->v, &hs->cap, cap)) {
			hs->failed = 1;
			return;
		}
	}
	hs->v[hs->n++] = value;
}

void cvt_history_push(struct cvt_history *hs, double value)
{
	hs->acc += value;
	if (++hs->nacc < hs->factor)
		return;
	double mean = hs->factor == 1 ? hs->acc : hs->acc / (double)hs->factor;
	hs->acc = 0;
	hs->nacc = 0;
	if (hs->n == hs->max) {
		/* full: halve, and let this sample open the next, twice as long one */
		halve(hs);
		hs->acc = mean * (double)(hs->factor / 2);
		hs->nacc = hs->factor / 2;
		return;
	}
	append(hs, mean);
}

double cvt_history_step(const struct cvt_history *hs)
{
	return (double)hs->factor * hs->h;
}

double cvt_history_time(const struct cvt_history *hs, size_t i)
{
	double f = (double)hs->factor;
	return hs->t0 + 0.5 * (f - 1) * hs->h + (double)i * f * hs->h;
}

void cvt_history_free(struct cvt_history *hs)
{
	free(hs->v);
	hs->v = NULL;
	hs->n = hs->cap = 0;
}

double cvt_settle_time(const double *y, size_t n, double t0, double dt,
		       double peak, double final, double frac)
{
	double band = frac * fabs(peak - final);
	size_t i = n;
	while (i > 0 && !(fabs(y[i - 1] - final) > band))
		i--;
	if (i == 0)
		return t0;
	i--; /* last sample outside the band */
	if (i + 1 == n)
		return t0 + (double)i * dt;
	double level = y[i] > final ? final + band : final - band;
	double u = (y[i] - level) / (y[i] - y[i + 1]);
	if (!(u >= 0))
		u = 0;
	if (u > 1)
		u = 1;
	return t0 + ((double)i + u) * dt;
}

size_t cvt_first_peak(const double *y, size_t n)
{
	for (size_t i = 1; i + 1 < n; i++)
		if (y[i] > y[i - 1] && y[i] >= y[i + 1])
			return i;
	return n;
}

int cvt_dominant_frequency(const double *y, size_t n, double dt, double *freq,
			   struct cvt_error *err)
{
	*freq = 0;
	if (n < 8)
		return 0;
	struct cvt_spectrum s;
	if (cvt_spectrum_compute(y, n, dt, CVT_WINDOW_HANN, cvt_next_pow2(n), &s, err))
		return -1;
	*freq = cvt_spectrum_peak(&s, NULL);
	cvt_spectrum_free(&s);
	return 0;
}

int cvt_oscillation_frequency(double *y, size_t n, double dt, double *freq,
			      struct cvt_error *err)
{
	*freq = 0;
	size_t first = cvt_first_peak(y, n);
	if (first + 1 >= n)
		return 0;
	size_t m = n - first - 1;
	double *d = y + first;
	for (size_t i = 0; i < m; i++)
		d[i] = d[i + 1] - d[i];
	return cvt_dominant_frequency(d, m, dt, freq, err);
}

void cvt_pos_integral_init(struct cvt_pos_integral *a)
{
	a->t = a->f = a->sum = 0;
	a->started = 0;
}

void cvt_pos_integral_add(struct cvt_pos_integral *a, double t, double f)
{
	if (a->started) {
		double h = t - a->t, f0 = a->f;
		if (f0 >= 0 && f >= 0)
			a->sum += 0.5 * h * (f0 + f);
		else if (f0 > 0) /* falls through zero */
			a->sum += 0.5 * h * f0 * f0 / (f0 - f);
		else if (f > 0)  /* rises through zero */
			a->sum += 0.5 * h * f * f / (f - f0);
	}
	a->t = t;
	a->f = f;
	a->started = 1;
}

double cvt_positive_integral(const double *t, const double *f, size_t n)
{
	struct cvt_pos_integral a;
	cvt_pos_integral_init(&a);
	for (size_t k = 0; k < n; k++)
		cvt_pos_integral_add(&a, t[k], f[k]);
	return a.sum;
}

void cvt_ramp_tracker_init(struct cvt_ramp_tracker *r)
{
	r->t = r->ratio = r->rate = 0;
	r->end = 0;
	r->started = 0;
}

void cvt_ramp_tracker_add(struct cvt_ramp_tracker *r, double t, double ratio,
			  double rate)
{
	if (r->started && r->rate != 0 && rate == 0) {
		double end = r->t + fabs(ratio - r->ratio) / fabs(r->rate);
		if (end > t)
			end = t;
		if (end < r->t)
			end = r->t;
		r->end = end;
	}
	r->t = t;
	r->ratio = ratio;
	r->rate = rate;
	r->started = 1;
}

double cvt_ramp_end(const struct cvt_ramp_tracker *r)
{
	if (r->started && r->rate != 0)
		return NAN;
	return r->end;
}
