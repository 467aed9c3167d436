/*
 * What the measured-log reader's rooms share (src/process): logfile.c (the
 * reader: lines fed to libcsv or, plain, read in place; loading and
 * freeing), logfile_header.c (the header: units, recognised names, --map,
 * columns bound to channels), logfile_rows.c (the data rows read the
 * general way: numbers, the rows' storage), logfile_query.c (reading a
 * loaded log). Not an interface: the
 * other modules use cvtbench/process/logfile.h.
 */
#ifndef CVTBENCH_LOGFILE_IMPL_H
#define CVTBENCH_LOGFILE_IMPL_H

#include "cvtbench/process/logfile.h"

#include <ctype.h>
#include <string.h>

/* A column of the header. */
struct column {
	char text[96];     /* as written (RaceCapture: the name) */
	char base[96];     /* normalised, without its unit */
	char unit[24];     /* from [..], (..) or RaceCapture's field; "" none */
	int target;        /* index into log->ch, -2 the time, -1 unused */
	double scale;
};

struct reader {
	struct cvt_log *log;
	const struct cvt_log_options *o;
	struct cvt_error *err;
	char delim;
	int failed;
	int header_done;
	long line;               /* of the chunk being fed */
	const char *line_text;   /* its text */
	size_t line_len;
	long row_line;           /* the current row's first line */
	const char *row_text;
	size_t row_len;
	/* the current row's cells, NUL-separated in buf */
	char *buf;
	size_t len, cap;
	size_t *cell;            /* offsets into buf */
	size_t ncell, capcell;
	struct column *cols;
	size_t ncols;
	int time_col;
	size_t cap_rows;
	const char *text_end;    /* the text's end: the first capacity's guess */
	long prev_line;          /* of the last row's time */
	int throttle_auto;       /* throttle without a unit: % if above 1.5 */
};

static inline void trim(char *s)
{
	size_t n = strlen(s), a = 0;
	while (n && isspace((unsigned char)s[n - 1]))
		s[--n] = '\0';
	while (isspace((unsigned char)s[a]))
		a++;
	memmove(s, s + a, n - a + 1);
}

/* logfile.c: a bad cell's message, "FILE:LINE:COL: ..." at 0-based cell
 * cellk of the current row (once: a reader that failed stays failed); a
 * line of log->notes. */
int cvt_log_fail_at(struct reader *r, size_t cellk, const char *fmt, const char *a, const char *b,
		    const char *c);
void cvt_log_note(struct cvt_log *log, const char *fmt, const char *a, const char *b, const char *c);

/* logfile_header.c: the header row's cells (r->buf, r->cell) become
 * columns bound to channels (RaceCapture's header cells: racecapture). */
int cvt_log_header(struct reader *r, int racecapture);

/* logfile_rows.c: one data row from the current row's cells; room for
 * one more row (0, or -1 with the reader failed: out of memory). */
int cvt_log_data_row(struct reader *r);
int cvt_log_grow_rows(struct reader *r);

#endif
