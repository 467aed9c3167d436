/*
 * The one CSV row writer, for `run --csv`, the workbench's `csv` command
 * and its recordings: numbers with %.10g in the C locale whatever the
 * process's locale, never "-0" (an exact zero is "0"), any number of
 * columns. The row is built in a buffer that grows as needed and is written
 * with one fwrite. The buffer belongs to the struct; it stays valid until
 * the next call or cvt_csv_free.
 */
#ifndef CVTBENCH_CSV_H
#define CVTBENCH_CSV_H

#include <stddef.h>
#include <stdio.h>
#include "cvtbench/core/channels.h"

struct cvt_csv {
	char *buf;
	size_t len, cap;
	double *values;      /* cvt_csv_write_point's row of values */
	size_t nvalues;
};

/* One number as a CSV field ("%.10g", C locale, "0" for -0) into buf,
 * which holds CVT_CSV_NUMBER_MAX bytes; returns its length. */
#define CVT_CSV_NUMBER_MAX 32
size_t cvt_csv_number(double v, char *buf);

/* Zero-initialise, or call this. */
void cvt_csv_init(struct cvt_csv *c);
void cvt_csv_free(struct cvt_csv *c);

/* Formats "v0,v1,...\n" into c->buf (c->len bytes). Returns 0, or -1 when
 * memory runs out (c->buf then holds the row so far). */
int cvt_csv_format(struct cvt_csv *c, const double *v, size_t n);

/*
 * Formats and writes one row. Returns 0, or the errno of a failed write
 * (EIO when the stream gave none, ENOMEM when the row could not be built).
 */
int cvt_csv_write(struct cvt_csv *c, FILE *fp, const double *v, size_t n);

/* The same for every channel of the table evaluated at pt (up to n). */
int cvt_csv_write_point(struct cvt_csv *c, FILE *fp, const struct cvt_point *pt,
			const struct cvt_channel_info *channels, size_t n);

/* The header: the channels' names. Returns as cvt_csv_write. */
int cvt_csv_write_header(FILE *fp, const struct cvt_channel_info *channels, size_t n);

#endif
