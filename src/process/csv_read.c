/*
 * CSV files read whole (csv_read.h).
 */
#include "cvtbench/process/csv_read.h"
#include "cvtbench/core/grow.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int refuse(struct cvt_error *err, const char *fmt, ...) CVT_PRINTF(2, 3);
static int refuse(struct cvt_error *err, const char *fmt, ...)
{
	va_list ap;
	va_start(ap, fmt);
	if (err)
		vsnprintf(err->msg, sizeof err->msg, fmt, ap);
	va_end(ap);
	return CVT_CSV_READ_BAD;
}

static int no_memory(struct cvt_error *err, const char *path)
{
	cvt_error_set(err, "'%s': out of memory", path);
	return CVT_CSV_READ_FAILED;
}

/*
 * Splits one CSV line in place (quotes: "..." with "" inside) into at most
 * max fields; returns the number of fields. With fields NULL it only counts
 * and leaves the line as it is.
 */
static size_t split_csv(char *line, char **fields, size_t max)
{
	size_t n = 0;
	int write = fields != NULL;
	char *p = line;
	for (;;) {
		char *start = p, *out = p;
		if (*p == '"') {
			p++;
			while (*p) {
				if (*p == '"' && p[1] == '"') {
					if (write)
						*out++ = '"';
					p += 2;
				} else if (*p == '"') {
					p++;
					break;
				} else if (write) {
					*out++ = *p++;
				} else {
					p++;
				}
			}
			while (*p && *p != ',')
				p++;
		} else {
			while (*p && *p != ',')
				p++;
			out = p;
		}
		char sep = *p;
		if (write)
			*out = '\0';
		if (write && n < max)
			fields[n] = start;
		n++;
		if (sep != ',')
			return n;
		p++;
	}
}

int cvt_csv_read(struct cvt_csv_table *t, const char *path, struct cvt_error *err)
{
	memset(t, 0, sizeof *t);
	FILE *fp = fopen(path, "r");
	if (!fp)
		return refuse(err, "cannot read '%s': %s", path, strerror(errno));
	/* a file of CVT_CSV_READ_MAX_BYTES - 1 bytes or more is refused */
	const size_t most = (size_t)CVT_CSV_READ_MAX_BYTES;
	size_t cap = 0, len = 0;
	char *text = NULL;
	for (;;) {
		if (len + 1 >= most) {
			free(text);
			fclose(fp);
			return refuse(err, "'%s' is larger than %ld MB", path, CVT_CSV_READ_MAX_BYTES >> 20);
		}
		/* room for 64 KiB more and the NUL */
		if (CVT_GROW(&text, &cap, len + 65536 + 1)) {
			free(text);
			fclose(fp);
			return no_memory(err, path);
		}
		size_t room = cap - 1 - len;
		size_t got = fread(text + len, 1, room < most - 1 - len ? room : most - 1 - len, fp);
		len += got;
		if (got == 0)
			break;
	}
	int bad = ferror(fp);
	fclose(fp);
	if (bad) {
		free(text);
		return refuse(err, "cannot read '%s'", path);
	}
	text[len] = '\0';
	if (memchr(text, '\0', len)) {
		free(text);
		return refuse(err, "'%s' is not a text file", path);
	}
	t->text = text;
	/* a UTF-8 byte-order mark (spreadsheets write one) is not part of the
	 * first column's name */
	if (!strncmp(text, "\xEF\xBB\xBF", 3))
		text += 3;
	/* lines */
	char *save = NULL, *line = strtok_r(text, "\n", &save);
	if (!line)
		return refuse(err, "'%s' is empty (a CSV file needs a header line)", path);
	line[strcspn(line, "\r")] = '\0';
	size_t ncol = split_csv(line, NULL, 0);
	t->names = malloc(ncol * sizeof *t->names);
	if (!t->names)
		return no_memory(err, path);
	split_csv(line, t->names, ncol);
	t->ncol = ncol;
	/* rows of ncol values; t->v is a block even without a row */
	size_t rows_cap = 0;
	char **fields = malloc(ncol * sizeof *fields);
	if (!fields || cvt_grow(&t->v, &rows_cap, 1, ncol * sizeof *t->v)) {
		free(fields);
		return no_memory(err, path);
	}
	while ((line = strtok_r(NULL, "\n", &save))) {
		line[strcspn(line, "\r")] = '\0';
		if (!*line)
			continue;
		if (cvt_grow(&t->v, &rows_cap, t->n + 1, ncol * sizeof *t->v)) {
			free(fields);
			return no_memory(err, path);
		}
		size_t nf = split_csv(line, fields, ncol);
		double *row = t->v + t->n * ncol;
		for (size_t k = 0; k < ncol; k++) {
			row[k] = NAN;
			if (k < nf) {
				char *end;
				double x = strtod(fields[k], &end);
				if (end != fields[k] && !*end)
					row[k] = x;
			}
		}
		t->n++;
	}
	free(fields);
	return 0;
}

void cvt_csv_table_free(struct cvt_csv_table *t)
{
	free(t->v);
	free(t->text);
	free(t->names);
	memset(t, 0, sizeof *t);
}

long cvt_csv_table_col(const struct cvt_csv_table *t, const char *name)
{
	for (size_t k = 0; k < t->ncol; k++)
		if (!strcmp(t->names[k], name))
			return (long)k;
	return -1;
}
