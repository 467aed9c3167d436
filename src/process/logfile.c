/*
 * The measured-log reader (logfile.h). libcsv splits the cells; the
 * header (logfile_header.c) and the data rows (logfile_rows.c) say what
 * they mean and what a bad log looks like. The text is fed to
 * libcsv one physical line at a time, so every row knows the line it
 * started on and a bad cell's column is found by scanning that line again
 * (only on the error path).
 */
#include "logfile_impl.h"
#include "cvtbench/core/grow.h"

#include <csv.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* The column of a 0-based cell k on a row's line (1-based; past the end:
 * one past the line). */
static long cell_col(const struct reader *r, size_t k)
{
	size_t field = 0;
	int quoted = 0;
	for (size_t j = 0; j < r->row_len; j++) {
		if (field == k)
			return (long)j + 1;
		char c = r->row_text[j];
		if (c == '"')
			quoted = !quoted;
		else if (c == r->delim && !quoted)
			field++;
	}
	return (long)r->row_len + 1;
}

int cvt_log_fail_at(struct reader *r, size_t cellk, const char *fmt, const char *a, const char *b,
		    const char *c)
{
	if (r->failed)
		return -1;
	char what[CVT_ERROR_MAX / 2];
	snprintf(what, sizeof what, fmt, a, b, c);
	r->failed = 1;
	return cvt_error_set(r->err, "%s:%ld:%ld: %s", r->log->path, r->row_line, cell_col(r, cellk), what);
}

void cvt_log_note(struct cvt_log *log, const char *fmt, const char *a, const char *b, const char *c)
{
	size_t used = strlen(log->notes);
	if (used + 1 < sizeof log->notes)
		snprintf(log->notes + used, sizeof log->notes - used, fmt, a, b, c);
}

static void on_cell(void *s, size_t n, void *data)
{
	struct reader *r = data;
	if (r->failed)
		return;
	if (r->ncell == 0) {
		r->row_line = r->line;
		r->row_text = r->line_text;
		r->row_len = r->line_len;
	}
	if (CVT_GROW(&r->cell, &r->capcell, r->ncell + 1) || CVT_GROW(&r->buf, &r->cap, r->len + n + 1)) {
		r->failed = 1;
		cvt_error_set(r->err, "out of memory");
		return;
	}
	r->cell[r->ncell++] = r->len;
	if (n)
		memcpy(r->buf + r->len, s, n);
	r->len += n;
	r->buf[r->len++] = '\0';
}

static void on_row(int c, void *data)
{
	(void)c;
	struct reader *r = data;
	if (!r->failed && r->ncell) {
		const char *first = r->buf + r->cell[0];
		if (first[0] == '#')
			; /* a comment line */
		else if (!r->header_done)
			cvt_log_header(r, 0);
		else if (r->ncell == 1 && !first[0])
			; /* a blank line */
		else
			cvt_log_data_row(r);
	}
	r->ncell = 0;
	r->len = 0;
}

static int is_space_tab(unsigned char c) { return c == ' ' || c == '\t'; }
static int is_space_only(unsigned char c) { return c == ' '; }

/* The header line's separator: the most frequent of , ; TAB outside quotes. */
static char detect_delim(const char *line, size_t n)
{
	size_t comma = 0, semi = 0, tab = 0;
	int quoted = 0;
	for (size_t k = 0; k < n; k++) {
		if (line[k] == '"')
			quoted = !quoted;
		else if (!quoted)
			comma += line[k] == ',', semi += line[k] == ';', tab += line[k] == '\t';
	}
	if (tab > comma && tab >= semi)
		return '\t';
	if (semi > comma)
		return ';';
	return ',';
}

/* A short row: the columns after k it lacks have no value (every one
 * up to k has been written, an empty cell as NAN; filling the whole row
 * with NAN first was 1.4 % of a run with a 3000-row log). */
static void no_values_after(struct reader *r, size_t k, size_t row)
{
	for (size_t j = k + 1; j < r->ncols; j++)
		if (r->cols[j].target >= 0)
			r->log->ch[r->cols[j].target].v[row] = NAN;
}

/*
 * A data line without quotes read in place: its cells plain numbers or
 * empty, no more of them than columns. 1: not such a line (the caller
 * reads it the general way, which finds what is wrong with it). The line
 * is one that a CR or LF ends, so line[n] is readable and stops every scan
 * of digits, points and spaces without a test of the length (the loops'
 * bound was a third of their instructions).
 */
static int plain_data(struct reader *r, const char *line, size_t n)
{
	struct cvt_log *log = r->log;
	if (log->n >= r->cap_rows && cvt_log_grow_rows(r))
		return -1;
	size_t row = log->n;
	static const double p10[] = { 1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11,
				      1e12, 1e13, 1e14, 1e15 };
	const char *end = line + n, *c = line;
	const char delim = r->delim;
	double t = NAN;
	/* one pass: each cell's digits read as they are passed (fast_number's
	 * rule: at most 15 digits, no exponent here; anything else goes the
	 * general way) */
	for (size_t k = 0;; k++) {
		if (k >= r->ncols)
			return 1;
		const struct column *col = &r->cols[k];
		if (col->target == -1) {
			const char *d = memchr(c, delim, (size_t)(end - c));
			if (!d) {
				no_values_after(r, k, row);
				break;
			}
			c = d + 1;
			continue;
		}
		while (*c != delim && (*c == ' ' || *c == '\t'))
			c++;
		double v = NAN;
		if (c < end && *c != delim) {
			int neg = *c == '-';
			c += *c == '-' || *c == '+';
			unsigned long long m = 0;
			const char *d0 = c;
			for (; (unsigned)(*c - '0') < 10; c++)
				m = m * 10 + (unsigned)(*c - '0');
			long digits = c - d0, frac = 0;
			if (*c == '.') {
				const char *f0 = ++c;
				for (; (unsigned)(*c - '0') < 10; c++)
					m = m * 10 + (unsigned)(*c - '0');
				frac = c - f0;
				digits += frac;
			}
			if (!digits || digits > 15)
				return 1;
			while (*c != delim && (*c == ' ' || *c == '\t'))
				c++;
			if (c < end && *c != delim)
				return 1;
			v = frac ? (double)m / p10[frac] : (double)m;
			if (neg)
				v = -v;
		}
		if (col->target == -2)
			t = v * col->scale;
		else
			log->ch[col->target].v[row] = v * col->scale;
		if (c >= end) {
			no_values_after(r, k, row);
			break;
		}
		c++;
	}
	if (isnan(t) || (row && t < log->t[row - 1]))
		return 1;
	log->t[row] = t;
	r->prev_line = r->line;
	log->n++;
	return 0;
}

/* A line without quotes, split as libcsv splits it. */
static void split_plain(struct reader *r, const char *line, size_t n)
{
	const char *end = line + n, *c = line;
	int (*space)(unsigned char) = r->delim == '\t' ? is_space_only : is_space_tab;
	for (;;) {
		const char *d = memchr(c, r->delim, (size_t)(end - c));
		const char *e = d ? d : end;
		while (c < e && space((unsigned char)*c))
			c++;
		const char *b = e;
		while (b > c && space((unsigned char)b[-1]))
			b--;
		on_cell((void *)c, (size_t)(b - c), r);
		if (!d)
			break;
		c = d + 1;
	}
	on_row('\n', r);
}

static int feed(struct reader *r, struct csv_parser *p, const char *text, size_t len, long first_line)
{
	r->line = first_line;
	/* a text without a quote (most loggers'): no line needs the look */
	int quotes = memchr(text, '"', len) != NULL;
	for (size_t at = 0; at < len && !r->failed;) {
		const char *nl = memchr(text + at, '\n', len - at);
		size_t n = nl ? (size_t)(nl - (text + at)) + 1 : len - at;
		r->line_text = text + at;
		r->line_len = n;
		/* one LF ends it (memchr's); CRs before it */
		r->line_len -= nl != NULL;
		while (r->line_len && r->line_text[r->line_len - 1] == '\r')
			r->line_len--;
		if (p->pstate == 0 && (!quotes || !memchr(text + at, '"', n))) {
			/* no quote and no field open from a line before: libcsv
			 * would split at each separator and trim the spaces; so
			 * does this at a sixth of its cost (callgrind, 3000 rows:
			 * 5.3M instructions in csv_parse, the run 36.7M) */
			if (r->line_len && !(nl && r->header_done && r->line_text[0] != '#' &&
					     !plain_data(r, r->line_text, r->line_len)))
				split_plain(r, r->line_text, r->line_len);
		} else if (csv_parse(p, text + at, n, on_cell, on_row, r) != n && !r->failed) {
			r->failed = 1;
			return cvt_error_set(r->err, "%s:%ld: %s", r->log->path, r->line, csv_strerror(csv_error(p)));
		}
		at += n;
		r->line++;
	}
	if (!r->failed)
		csv_fini(p, on_cell, on_row, r);
	return r->failed ? -1 : 0;
}

static void finish_channels(struct reader *r)
{
	struct cvt_log *log = r->log;
	for (size_t k = 0; k < log->nch; k++) {
		struct cvt_log_channel *ch = &log->ch[k];
		double hi = -INFINITY;
		ch->count = 0;
		for (size_t j = 0; j < log->n; j++)
			if (!isnan(ch->v[j])) {
				ch->count++;
				if (ch->v[j] > hi)
					hi = ch->v[j];
			}
		if (!strcmp(ch->name, "throttle") && r->throttle_auto && hi > 1.5) {
			for (size_t j = 0; j < log->n; j++)
				ch->v[j] *= 0.01;
			snprintf(ch->unit, sizeof ch->unit, "%%");
			cvt_log_note(log, "cvtbench: log: column '%s' goes above 1: read as %% (0-100)\n",
				     ch->column, "", "");
		}
	}
}

int cvt_log_parse(struct cvt_log *log, const char *path, const char *text, size_t len,
		  const struct cvt_log_options *o, struct cvt_error *err)
{
	memset(log, 0, sizeof *log);
	snprintf(log->path, sizeof log->path, "%s", path);
	struct reader r = { .log = log, .o = o, .err = err, .time_col = -1 };
	if (len >= 3 && !memcmp(text, "\xef\xbb\xbf", 3)) {
		text += 3;
		len -= 3;
	}
	/* lines ended by CR alone (old Mac files): read as LF, libcsv's view */
	char *lf = NULL;
	if (!memchr(text, '\n', len) && memchr(text, '\r', len)) {
		lf = malloc(len ? len : 1);
		if (!lf)
			return cvt_error_set(err, "'%s': out of memory", path);
		for (size_t k = 0; k < len; k++)
			lf[k] = text[k] == '\r' ? '\n' : text[k];
		text = lf;
	}
	r.text_end = text + len;
	/* the header line: its separator, and whether it is RaceCapture's */
	const char *nl = memchr(text, '\n', len);
	size_t hl = nl ? (size_t)(nl - text) : len;
	r.delim = detect_delim(text, hl);
	int racecapture = 0;
	for (size_t k = 0; k + 2 < hl && !racecapture; k++)
		racecapture = text[k] == '"' && text[k + 1] == '|' && text[k + 2] == '"';
	struct csv_parser p;
	if (csv_init(&p, CSV_APPEND_NULL)) {
		free(lf);
		return cvt_error_set(err, "out of memory");
	}
	csv_set_delim(&p, (unsigned char)r.delim);
	csv_set_space_func(&p, r.delim == '\t' ? is_space_only : is_space_tab);
	long first_line = 1;
	int rc = 0;
	if (racecapture) {
		/* its cells quote parts of themselves: split without quotes */
		struct csv_parser hp;
		if (csv_init(&hp, CSV_APPEND_NULL)) {
			csv_free(&p);
			free(lf);
			return cvt_error_set(err, "out of memory");
		}
		csv_set_delim(&hp, (unsigned char)r.delim);
		csv_set_quote(&hp, '\0');
		r.header_done = 1; /* on_row: not as a plain header */
		struct reader *rp = &r;
		r.line = 1;
		r.line_text = text;
		r.line_len = hl;
		csv_parse(&hp, text, hl, on_cell, NULL, rp);
		csv_fini(&hp, on_cell, NULL, rp);
		csv_free(&hp);
		r.row_line = 1;
		r.header_done = 0;
		rc = cvt_log_header(&r, 1);
		r.ncell = r.len = 0;
		text += nl ? hl + 1 : hl;
		len -= nl ? hl + 1 : hl;
		first_line = 2;
	}
	if (!rc)
		rc = feed(&r, &p, text, len, first_line);
	csv_free(&p);
	if (!rc && !r.header_done)
		rc = cvt_error_set(err, "%s: no header line (the file is empty)", path);
	if (!rc && log->n == 0)
		rc = cvt_error_set(err, "%s: no usable rows (a header and no data)", path);
	if (!rc) {
		finish_channels(&r);
		size_t used = 0;
		for (size_t k = 0; k < log->nch; k++)
			used += log->ch[k].count;
		if (!used)
			rc = cvt_error_set(err, "%s: no usable rows (every channel's cells are empty)", path);
	}
	free(r.buf);
	free(r.cell);
	free(r.cols);
	free(lf);
	if (rc)
		return -1;
	log->offset = log->t[0];
	return 0;
}

int cvt_log_read(struct cvt_log *log, const char *path, const struct cvt_log_options *o,
		 struct cvt_error *err)
{
	memset(log, 0, sizeof *log);
	FILE *fp = fopen(path, "rb");
	if (!fp)
		return cvt_error_set(err, "cannot open '%s': %s", path, strerror(errno));
	char *text = NULL;
	size_t len = 0, cap = 0;
	for (;;) {
		/* 64 KiB more each read at least */
		if (CVT_GROW(&text, &cap, len + 65536)) {
			free(text);
			fclose(fp);
			return cvt_error_set(err, "'%s': out of memory", path);
		}
		size_t got = fread(text + len, 1, cap - len, fp);
		len += got;
		if (got == 0)
			break;
	}
	int bad = ferror(fp);
	int e = errno;
	fclose(fp);
	if (bad) {
		free(text);
		return cvt_error_set(err, "cannot read '%s': %s", path, strerror(e));
	}
	int rc = cvt_log_parse(log, path, text, len, o, err);
	free(text);
	return rc;
}

void cvt_log_free(struct cvt_log *log)
{
	free(log->t);
	for (size_t k = 0; k < log->nch; k++)
		free(log->ch[k].v);
	memset(log, 0, sizeof *log);
}

