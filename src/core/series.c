#include "cvtbench/core/series.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

int cvt_series_init(struct cvt_series *s, size_t cap, size_t ncol,
		    struct cvt_error *err)
{
	memset(s, 0, sizeof *s);
	if (cap < 1 || ncol < 1)
		return cvt_error_set(err, "history needs at least one row and one column");
	if (cap > ((size_t)-1) / sizeof(double) / ncol)
		return cvt_error_set(err, "history of %zu rows is too large", cap);
	s->data = malloc(cap * ncol * sizeof(double));
	if (!s->data)
		return cvt_error_set(err, "out of memory for a history of %zu rows", cap);
	s->cap = cap;
	s->ncol = ncol;
	s->decim = 1;
	return 0;
}

void cvt_series_free(struct cvt_series *s)
{
	free(s->data);
	s->data = NULL;
	s->cap = s->count = s->head = 0;
}

void cvt_series_clear(struct cvt_series *s)
{
	s->head = s->count = 0;
	s->phase = 0;
}

static double *slot(const struct cvt_series *s, size_t k)
{
	return s->data + ((s->head + k) % s->cap) * s->ncol;
}

void cvt_series_push(struct cvt_series *s, const double *row)
{
	if (!s->data)
		return;
	s->pushed++;
	/* phase counts the rows offered since the last one stored */
	if (s->count > 0 && s->phase + 1 < s->decim) {
		s->phase++;
		return;
	}
	s->phase = 0;
	if (s->count < s->cap) {
		memcpy(slot(s, s->count), row, s->ncol * sizeof(double));
		s->count++;
	} else {
		memcpy(slot(s, 0), row, s->ncol * sizeof(double));
		s->head = (s->head + 1) % s->cap;
	}
}

size_t cvt_series_count(const struct cvt_series *s)
{
	return s->count;
}

const double *cvt_series_row(const struct cvt_series *s, size_t k)
{
	return k < s->count ? slot(s, k) : NULL;
}

double cvt_series_at(const struct cvt_series *s, size_t k, size_t col)
{
	if (k >= s->count || col >= s->ncol)
		return NAN;
	return slot(s, k)[col];
}

size_t cvt_series_lower_bound(const struct cvt_series *s, double t)
{
	size_t lo = 0, hi = s->count;
	while (lo < hi) {
		size_t mid = lo + (hi - lo) / 2;
		if (slot(s, mid)[0] < t)
			lo = mid + 1;
		else
			hi = mid;
	}
	return lo;
}

unsigned cvt_series_set_decimation(struct cvt_series *s, unsigned k)
{
	if (k < 1)
		k = 1;
	if (k == s->decim)
		return k;
	if (k % s->decim != 0 || s->count == 0) {
		cvt_series_clear(s);
		s->decim = k;
		return k;
	}
	/* keep rows at distance 0, m, 2m, ... from the oldest, in order: the
	 * history still starts where it did (thinning from the newest dropped
	 * up to m - 1 rows at the start, which a `csv` of the window then
	 * lacked); the newest rows after the last kept one count as pushes
	 * since it, so the next kept row is k pushes after it */
	size_t m = k / s->decim;
	size_t kept = 0, last = 0;
	for (size_t j = 0; j < s->count; j += m) {
		if (kept != j)
			memmove(slot(s, kept), slot(s, j), s->ncol * sizeof(double));
		kept++;
		last = j;
	}
	s->phase = (unsigned)((s->count - 1 - last) * s->decim) + s->phase;
	s->count = kept;
	s->decim = k;
	return k;
}

size_t cvt_series_bytes(const struct cvt_series *s)
{
	return s->cap * s->ncol * sizeof(double);
}
