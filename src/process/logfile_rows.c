/*
 * The measured log's data rows read the general way (logfile_impl.h): the
 * cells libcsv split read as numbers, with the file:line:col of what is
 * wrong, and the rows' storage, grown once for the times and every channel
 * (logfile.c reads a plain line in place, beside the loop that feeds it).
 */
#include "logfile_impl.h"
#include "cvtbench/core/grow.h"
#include "cvtbench/core/params.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

/*
 * A plain decimal ("-123.456", "1e-3") without strtod when its digits
 * fit a double exactly and the power of ten is exact (<= 1e22): one
 * correctly rounded multiplication or division, so the value is strtod's
 * bit for bit at a tenth of its cost (glibc's strtod was half of reading
 * a 100 Hz log). -1: not such a number (the caller asks strtod).
 */
static int fast_number(const char *c, const char *end, double *v)
{
	static const double p10[] = { 1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11,
				      1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22 };
	if (c == end)
		return -1;
	int neg = *c == '-';
	if (*c == '-' || *c == '+')
		c++;
	unsigned long long m = 0;
	int digits = 0, exp10 = 0;
	for (; c < end && (unsigned)(*c - '0') < 10; c++, digits++)
		m = m * 10 + (unsigned)(*c - '0');
	if (c < end && *c == '.')
		for (c++; c < end && (unsigned)(*c - '0') < 10; c++, digits++, exp10--)
			m = m * 10 + (unsigned)(*c - '0');
	if (!digits || digits > 15)
		return -1;
	if (c < end && (*c == 'e' || *c == 'E')) {
		c++;
		int eneg = c < end && *c == '-', e = 0, ed = 0;
		if (c < end && (*c == '-' || *c == '+'))
			c++;
		for (; c < end && (unsigned)(*c - '0') < 10 && ed < 4; c++, ed++)
			e = e * 10 + (*c - '0');
		if (!ed)
			return -1;
		exp10 += eneg ? -e : e;
	}
	if (c != end || exp10 < -22 || exp10 > 22)
		return -1;
	double x = (double)m;
	x = exp10 < 0 ? x / p10[-exp10] : x * p10[exp10];
	*v = neg ? -x : x;
	return 0;
}

/* A cell as a number: NAN when empty; a decimal comma where cells are
 * separated by semicolons or tabs. */
static int number(const struct reader *r, char *cell, double *v)
{
	if (!*cell) {
		*v = NAN;
		return 0;
	}
	if (!fast_number(cell, cell + strlen(cell), v))
		return 0;
	trim(cell);
	if (!*cell) {
		*v = NAN;
		return 0;
	}
	if (!cvt_parse_number(cell, v))
		return 0;
	char *comma = strchr(cell, ',');
	if (r->delim != ',' && comma && !strchr(comma + 1, ',') && !strchr(cell, '.')) {
		*comma = '.';
		return cvt_parse_number(cell, v);
	}
	return -1;
}

int cvt_log_grow_rows(struct reader *r)
{
	struct cvt_log *log = r->log;
	if (log->n < r->cap_rows)
		return 0;
	/* the times and every channel's values share one capacity: it grows
	 * once all have */
	/* first sized for the rest of the text in lines as long as the first
	 * row's, and a quarter more (a logger's rows are alike): growing from
	 * nothing copied each column ~2x over, ~4 % of what --log adds to a
	 * run (tests/bench-logs.sh) */
	size_t cap = r->cap_rows, need = log->n + 1;
	if (!cap && r->text_end > r->line_text)
		need += (size_t)(r->text_end - r->line_text) / (r->line_len + 1) / 4 * 5 + 16;
	int failed = CVT_GROW(&log->t, &cap, need);
	for (size_t k = 0; !failed && k < log->nch; k++) {
		size_t had = r->cap_rows;
		failed = CVT_GROW_EXACT(&log->ch[k].v, &had, cap);
	}
	if (failed)
		return r->failed = 1, cvt_error_set(r->err, "out of memory");
	r->cap_rows = cap;
	return 0;
}

int cvt_log_data_row(struct reader *r)
{
	struct cvt_log *log = r->log;
	if (r->ncell > r->ncols) {
		char n[24];
		snprintf(n, sizeof n, "%zu", r->ncols);
		return cvt_log_fail_at(r, r->ncols, "a cell beyond the header's %s columns%s%s", n, "", "");
	}
	if (log->n >= r->cap_rows && cvt_log_grow_rows(r))
		return -1;
	size_t row = log->n;
	for (size_t k = 0; k < log->nch; k++)
		log->ch[k].v[row] = NAN;
	double t = NAN;
	for (size_t k = 0; k < r->ncell; k++) {
		struct column *c = &r->cols[k];
		if (c->target == -1)
			continue;
		double v;
		char *cell = r->buf + r->cell[k];
		if (number(r, cell, &v))
			return cvt_log_fail_at(r, k, "'%s' in column '%s' is not a number%s", cell, c->text, "");
		if (c->target == -2)
			t = v * c->scale;
		else
			log->ch[c->target].v[row] = v * c->scale;
	}
	if (isnan(t)) {
		size_t k = (size_t)r->time_col;
		return cvt_log_fail_at(r, k, "no time in column '%s'%s%s", r->cols[k].text, "", "");
	}
	if (row && t < log->t[row - 1]) {
		char now[32], before[32], line[24];
		snprintf(now, sizeof now, "%.10g", t);
		snprintf(before, sizeof before, "%.10g", log->t[row - 1]);
		snprintf(line, sizeof line, "%ld", r->prev_line);
		return cvt_log_fail_at(r, (size_t)r->time_col, "time %s s goes backwards (line %s has %s s)", now,
				       line, before);
	}
	log->t[row] = t;
	r->prev_line = r->row_line;
	log->n++;
	return 0;
}

