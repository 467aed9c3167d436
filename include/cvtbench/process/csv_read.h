/*
 * Reading a CSV file of numbers with a header line (a sweep's, a
 * spectrum's or `run --csv` output) into memory: columns by name, cells
 * that are not numbers as NaN. Quoted fields ("..." with "" inside) are
 * read as CSV writes them; empty lines are skipped; CRLF is accepted.
 */
#ifndef CVTBENCH_CSV_READ_H
#define CVTBENCH_CSV_READ_H

#include <stddef.h>
#include "cvtbench/core/error.h"

#define CVT_CSV_READ_MAX_BYTES (256L << 20)

struct cvt_csv_table {
	char **names;       /* ncol header names, pointing into text */
	size_t ncol, n;     /* columns, rows */
	double *v;          /* n rows of ncol values, row-major */
	char *text;         /* the file (owned) */
};

/* cvt_csv_read's failures. */
enum { CVT_CSV_READ_FAILED = -1, CVT_CSV_READ_BAD = -2 };

/*
 * Reads path into t (zeroed first; free it with cvt_csv_table_free on every
 * path). Returns 0; CVT_CSV_READ_BAD when the file is bad input (missing,
 * unreadable, larger than CVT_CSV_READ_MAX_BYTES, not text, no header);
 * CVT_CSV_READ_FAILED when memory ran out. err names the path and why.
 */
int cvt_csv_read(struct cvt_csv_table *t, const char *path, struct cvt_error *err);
void cvt_csv_table_free(struct cvt_csv_table *t);

/* The index of the column named name, or -1. */
long cvt_csv_table_col(const struct cvt_csv_table *t, const char *name);

#endif
