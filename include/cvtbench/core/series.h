/*
 * History ring buffers: the last `cap` rows of a run, each row `ncol`
 * doubles (column 0 is time, increasing). Memory is allocated once by
 * cvt_series_init and never grows, whatever the run length: pushing onto a
 * full buffer overwrites the oldest row.
 *
 * Decimation keeps long windows within the same memory: with a factor k
 * only every k-th pushed row is stored. Raising the factor thins the rows
 * already stored the same way, so the history stays evenly spaced.
 *
 * Ownership: the buffer owns its storage; pointers returned by
 * cvt_series_row stay valid until the next push, clear, decimate or free.
 * No I/O; pure data structure (the TUI's charts and `csv FILE` read it).
 */
#ifndef CVTBENCH_SERIES_H
#define CVTBENCH_SERIES_H

#include <stddef.h>
#include "cvtbench/core/error.h"

struct cvt_series {
	double *data;      /* cap * ncol, row-major */
	size_t cap, ncol;
	size_t head;       /* index of the oldest row */
	size_t count;      /* rows stored, <= cap */
	unsigned decim;    /* keep every decim-th pushed row (>= 1) */
	unsigned phase;    /* pushes since the last kept row */
	unsigned long long pushed; /* rows offered so far (statistics) */
};

/* Allocates cap rows of ncol doubles (cap, ncol >= 1). Fails on no memory. */
int cvt_series_init(struct cvt_series *s, size_t cap, size_t ncol,
		    struct cvt_error *err);
/* Frees the storage; s may be zeroed or already freed. */
void cvt_series_free(struct cvt_series *s);
/* Forgets every row (keeps the storage and the decimation factor). */
void cvt_series_clear(struct cvt_series *s);

/* Offers a row of ncol doubles; stored when the decimation says so. */
void cvt_series_push(struct cvt_series *s, const double *row);

/* Rows stored. */
size_t cvt_series_count(const struct cvt_series *s);
/* Row k, k = 0 the oldest; NULL when k >= count. */
const double *cvt_series_row(const struct cvt_series *s, size_t k);
/* Value of column col of row k (NaN when out of range). */
double cvt_series_at(const struct cvt_series *s, size_t k, size_t col);

/* Index of the first row whose time (column 0) is >= t (count if none). */
size_t cvt_series_lower_bound(const struct cvt_series *s, double t);

/*
 * Sets the decimation factor k >= 1. When k is a multiple of the old factor
 * the stored rows are thinned to every (k / old)-th; otherwise the buffer is
 * cleared. Returns the factor in force.
 */
unsigned cvt_series_set_decimation(struct cvt_series *s, unsigned k);

/* Bytes of storage held (for the memory budget). */
size_t cvt_series_bytes(const struct cvt_series *s);

#endif
