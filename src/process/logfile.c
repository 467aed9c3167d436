/*
 * The measured-log reader (logfile.h). libcsv splits the cells; this file
 * knows headers, units and what a bad log looks like. The text is fed to
 * libcsv one physical line at a time, so every row knows the line it
 * started on and a bad cell's column is found by scanning that line again
 * (only on the error path).
 */
#include "cvtbench/process/logfile.h"
#include "cvtbench/core/channels.h"
#include "cvtbench/core/params.h"
#include "cvtbench/core/grow.h"
#include "cvtbench/lang/names.h"

#include <csv.h>
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define PI 3.14159265358979323846

enum kind { K_TIME, K_ROT, K_SPEED, K_THROTTLE, K_OTHER };

struct unit_row {
	const char *name;
	enum kind kind;
	double scale;   /* to s, rpm, km/h, 0-1 */
};

static const struct unit_row units[] = {
	{ "s", K_TIME, 1 }, { "sec", K_TIME, 1 }, { "ms", K_TIME, 1e-3 }, { "us", K_TIME, 1e-6 },
	{ "\xc2\xb5s", K_TIME, 1e-6 },
	{ "rpm", K_ROT, 1 }, { "1/min", K_ROT, 1 }, { "r/min", K_ROT, 1 }, { "min-1", K_ROT, 1 },
	{ "rad/s", K_ROT, 60 / (2 * PI) }, { "hz", K_ROT, 60 },
	{ "km/h", K_SPEED, 1 }, { "kmh", K_SPEED, 1 }, { "kph", K_SPEED, 1 },
	{ "mph", K_SPEED, 1.609344 }, { "m/s", K_SPEED, 3.6 },
	{ "%", K_THROTTLE, 0.01 }, { "0-100", K_THROTTLE, 0.01 }, { "0-1", K_THROTTLE, 1 },
	{ "-", K_THROTTLE, 1 },
};
#define NUNITS (sizeof units / sizeof units[0])

static const char *unit_list(enum kind k)
{
	switch (k) {
	case K_TIME: return "s, ms, us";
	case K_ROT: return "rpm, rad/s, Hz";
	case K_SPEED: return "km/h, mph, m/s";
	case K_THROTTLE: return "0-1 or %";
	default: return "the channel's own";
	}
}

/* Recognised headers (normalised: lower case, '_' and '-' as spaces). */
struct header_row {
	const char *header;
	const char *channel;  /* "t": the time */
	int wheel;            /* a wheel rpm: v_kmh through rw */
};

static const struct header_row headers[] = {
	{ "time", "t", 0 }, { "interval", "t", 0 }, { "elapsed time", "t", 0 }, { "timestamp", "t", 0 },
	{ "utc", "t", 0 },
	{ "rpm", "n_p_rpm", 0 }, { "engine rpm", "n_p_rpm", 0 }, { "engine speed", "n_p_rpm", 0 },
	{ "speed", "v_kmh", 0 }, { "gps speed", "v_kmh", 0 }, { "vehicle speed", "v_kmh", 0 },
	{ "secondary rpm", "n_s_rpm", 0 }, { "clutch rpm", "n_bell_rpm", 0 }, { "bell rpm", "n_bell_rpm", 0 },
	{ "wheel rpm", "v_kmh", 1 },
	{ "throttle", "throttle", 0 }, { "tps", "throttle", 0 }, { "throttle position", "throttle", 0 },
};
#define NHEADERS (sizeof headers / sizeof headers[0])

static enum kind kind_of(const char *channel)
{
	if (!strcmp(channel, "t"))
		return K_TIME;
	if (!strcmp(channel, "n_p_rpm") || !strcmp(channel, "n_s_rpm") || !strcmp(channel, "n_bell_rpm"))
		return K_ROT;
	if (!strcmp(channel, "v_kmh"))
		return K_SPEED;
	if (!strcmp(channel, "throttle"))
		return K_THROTTLE;
	return K_OTHER;
}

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

static void lower_copy(char *dst, size_t size, const char *src, size_t n)
{
	size_t k = 0;
	for (size_t j = 0; j < n && k + 1 < size; j++)
		dst[k++] = (char)tolower((unsigned char)src[j]);
	dst[k] = '\0';
}

static void trim(char *s)
{
	size_t n = strlen(s), a = 0;
	while (n && isspace((unsigned char)s[n - 1]))
		s[--n] = '\0';
	while (isspace((unsigned char)s[a]))
		a++;
	memmove(s, s + a, n - a + 1);
}

/* Lower case, '_' and '-' as one space, trimmed. */
static void normalise(char *dst, size_t size, const char *src)
{
	size_t k = 0;
	int space = 0;
	for (const char *c = src; *c && k + 1 < size; c++) {
		int ch = (unsigned char)*c;
		if (ch == '_' || ch == '-' || isspace(ch)) {
			space = k > 0;
			continue;
		}
		if (space && k + 2 < size)
			dst[k++] = ' ';
		space = 0;
		dst[k++] = (char)tolower(ch);
	}
	dst[k] = '\0';
}

static const struct unit_row *find_unit(const char *name)
{
	char low[24];
	lower_copy(low, sizeof low, name, strlen(name));
	trim(low);
	for (size_t k = 0; k < NUNITS; k++)
		if (!strcmp(units[k].name, low))
			return &units[k];
	return NULL;
}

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

static int fail_at(struct reader *r, size_t cellk, const char *fmt, const char *a, const char *b,
		   const char *c)
{
	if (r->failed)
		return -1;
	char what[CVT_ERROR_MAX / 2];
	snprintf(what, sizeof what, fmt, a, b, c);
	r->failed = 1;
	return cvt_error_set(r->err, "%s:%ld:%ld: %s", r->log->path, r->row_line, cell_col(r, cellk), what);
}

static void note(struct cvt_log *log, const char *fmt, const char *a, const char *b, const char *c)
{
	size_t used = strlen(log->notes);
	if (used + 1 < sizeof log->notes)
		snprintf(log->notes + used, sizeof log->notes - used, fmt, a, b, c);
}

/* "Speed [mph]", "RPM (1/min)": the unit in a trailing bracket. */
static void split_unit(const char *text, struct column *c)
{
	char tmp[96];
	snprintf(tmp, sizeof tmp, "%s", text);
	trim(tmp);
	size_t n = strlen(tmp);
	c->unit[0] = '\0';
	if (n > 2 && (tmp[n - 1] == ']' || tmp[n - 1] == ')')) {
		char open = tmp[n - 1] == ']' ? '[' : '(';
		char *o = strrchr(tmp, open);
		if (o && o > tmp) {
			snprintf(c->unit, sizeof c->unit, "%.*s", (int)(tmp + n - 1 - o - 1), o + 1);
			trim(c->unit);
			*o = '\0';
		}
	}
	normalise(c->base, sizeof c->base, tmp);
}

/* A RaceCapture header cell: "Name"|"unit"|min|max|rate. */
static void racecapture_cell(const char *cell, struct column *c)
{
	char name[96] = "", unit[24] = "";
	const char *bar = strchr(cell, '|');
	size_t n = bar ? (size_t)(bar - cell) : strlen(cell);
	snprintf(name, sizeof name, "%.*s", (int)n, cell);
	if (bar) {
		const char *bar2 = strchr(bar + 1, '|');
		size_t m = bar2 ? (size_t)(bar2 - bar - 1) : strlen(bar + 1);
		snprintf(unit, sizeof unit, "%.*s", (int)m, bar + 1);
	}
	for (char *s = name; (s = strchr(s, '"'));)
		memmove(s, s + 1, strlen(s));
	for (char *s = unit; (s = strchr(s, '"'));)
		memmove(s, s + 1, strlen(s));
	trim(name);
	trim(unit);
	snprintf(c->text, sizeof c->text, "%s", name);
	normalise(c->base, sizeof c->base, name);
	snprintf(c->unit, sizeof c->unit, "%s", unit);
}

static int header_matches(const struct column *c, const char *want)
{
	char low[96], wn[96];
	lower_copy(low, sizeof low, c->text, strlen(c->text));
	trim(low);
	lower_copy(wn, sizeof wn, want, strlen(want));
	trim(wn);
	char norm[96];
	normalise(norm, sizeof norm, want);
	return !strcmp(low, wn) || !strcmp(c->base, norm);
}

static void column_list(const struct reader *r, char *buf, size_t size)
{
	size_t used = 0;
	buf[0] = '\0';
	for (size_t k = 0; k < r->ncols && used + 1 < size; k++)
		used += (size_t)snprintf(buf + used, size - used, "%s%s", k ? ", " : "", r->cols[k].text);
}

/* Column c becomes channel name (kind's unit conversion; wheel: through rw). */
static int bind(struct reader *r, size_t ci, const char *name, const char *unit, int wheel)
{
	struct cvt_log *log = r->log;
	struct column *c = &r->cols[ci];
	enum kind kind = wheel ? K_ROT : kind_of(name);
	const char *shown = unit && *unit ? unit : NULL;
	double scale = 1;
	if (kind == K_OTHER) {
		const struct cvt_channel_info *t = cvt_channel_table(NULL) + cvt_channel_find(name);
		if (shown && strcmp(shown, t->unit))
			return fail_at(r, ci, "unit '%s' of column '%s' is not %s (the channel's)", shown, c->text,
				       t->unit);
	} else if (shown) {
		const struct unit_row *u = find_unit(shown);
		if (!u || u->kind != kind)
			return fail_at(r, ci, "unit '%s' of column '%s' is not one of %s", shown, c->text,
				       unit_list(kind));
		scale = u->scale;
	}
	if (wheel) {
		if (!(r->o && r->o->rw > 0))
			return fail_at(r, ci, "column '%s' is a wheel speed, and no wheel radius is known%s%s",
				       c->text, "", "");
		scale *= 2 * PI / 60 * r->o->rw * 3.6;
	}
	c->scale = scale;
	if (kind == K_TIME) {
		c->target = -2;
		r->time_col = (int)ci;
		note(log, "cvtbench: log: column '%s' is the time (%s)\n", c->text, shown ? shown : "s", "");
		return 0;
	}
	if (log->nch == CVT_LOG_MAX_CHANNELS)
		return fail_at(r, ci, "more than 16 channels%s%s%s", "", "", "");
	struct cvt_log_channel *ch = &log->ch[log->nch];
	c->target = (int)log->nch++;
	snprintf(ch->name, sizeof ch->name, "%s", name);
	ch->channel = cvt_channel_find(name);
	snprintf(ch->column, sizeof ch->column, "%s", c->text);
	snprintf(ch->unit, sizeof ch->unit, "%s", shown ? shown : "");
	if (kind == K_THROTTLE && !shown)
		r->throttle_auto = 1;
	char how[128];
	if (wheel)
		snprintf(how, sizeof how, " (wheel %s through rw = %g m)", shown ? shown : "rpm", r->o->rw);
	else if (shown && scale != 1)
		snprintf(how, sizeof how, " (%s converted)", shown);
	else
		how[0] = '\0';
	note(log, "cvtbench: log: column '%s' -> log.%s%s\n", c->text, name, how);
	return 0;
}

static int channel_bound(const struct cvt_log *log, const char *name)
{
	for (size_t k = 0; k < log->nch; k++)
		if (!strcmp(log->ch[k].name, name))
			return 1;
	return 0;
}

/* One --map item "CHANNEL=COLUMN[:UNIT]". */
static int map_item(struct reader *r, const char *item, size_t len)
{
	char text[256];
	snprintf(text, sizeof text, "%.*s", (int)len, item);
	trim(text);
	char *eq = strchr(text, '=');
	if (!eq || eq == text)
		return r->failed = 1, cvt_error_set(r->err, "--map '%s': expected CHANNEL=COLUMN[:UNIT]", text);
	*eq = '\0';
	char *target = text, *col = eq + 1;
	trim(target);
	if (!strncmp(target, "log.", 4))
		target += 4;
	if (!strcmp(target, "time"))
		target = "t";
	if (strcmp(target, "t") && cvt_channel_find(target) < 0) {
		r->failed = 1;
		return cvt_error_unknown(r->err, "--map", "channel", target, cvt_channel_names(),
					 "see 'cvtbench params --channels'");
	}
	char *unit = NULL, *colon = strrchr(col, ':');
	if (colon && (find_unit(colon + 1) || kind_of(target) == K_OTHER)) {
		*colon = '\0';
		unit = colon + 1;
		trim(unit);
	}
	trim(col);
	size_t n = strlen(col);
	if (n >= 2 && (col[0] == '\'' || col[0] == '"') && col[n - 1] == col[0]) {
		col[n - 1] = '\0';
		col++;
	}
	for (size_t k = 0; k < r->ncols; k++)
		if (header_matches(&r->cols[k], col)) {
			if (r->cols[k].target != -1)
				return r->failed = 1, cvt_error_set(r->err, "--map: column '%s' is mapped twice", col);
			if ((!strcmp(target, "t") && r->time_col >= 0) || channel_bound(r->log, target))
				return r->failed = 1, cvt_error_set(r->err, "--map: channel '%s' is mapped twice", target);
			const char *u = unit ? unit : r->cols[k].unit;
			return bind(r, k, target, u, 0);
		}
	char list[1024];
	column_list(r, list, sizeof list);
	r->failed = 1;
	return cvt_error_set(r->err, "'%s' has no column '%s' (it has: %s)", r->log->path, col, list);
}

static int apply_map(struct reader *r, const char *map)
{
	const char *item = map;
	int quote = 0;
	for (const char *c = map;; c++) {
		if (*c == '\'' || *c == '"')
			quote = quote == *c ? 0 : quote ? quote : *c;
		if (!*c || (*c == ',' && !quote)) {
			if (c > item && map_item(r, item, (size_t)(c - item)))
				return -1;
			if (!*c)
				return 0;
			item = c + 1;
		}
	}
}

static int recognise(struct reader *r)
{
	for (size_t k = 0; k < r->ncols; k++) {
		struct column *c = &r->cols[k];
		if (c->target != -1)
			continue;
		const char *channel = NULL;
		int wheel = 0;
		for (size_t h = 0; h < NHEADERS && !channel; h++)
			if (!strcmp(c->base, headers[h].header)) {
				channel = headers[h].channel;
				wheel = headers[h].wheel;
			}
		if (!channel) {
			char low[96];
			lower_copy(low, sizeof low, c->text, strlen(c->text));
			trim(low);
			if (cvt_channel_find(low) >= 0 || !strcmp(low, "t")) {
				channel = cvt_channel_find(low) >= 0 ? cvt_channel_names()[cvt_channel_find(low)] : "t";
			} else {
				char under[96];
				snprintf(under, sizeof under, "%s", c->base);
				for (char *s = under; *s; s++)
					if (*s == ' ')
						*s = '_';
				if (cvt_channel_find(under) >= 0)
					channel = cvt_channel_names()[cvt_channel_find(under)];
			}
		}
		if (!channel)
			continue;
		if (!strcmp(channel, "t") ? r->time_col >= 0 : channel_bound(r->log, channel)) {
			note(r->log, "cvtbench: log: column '%s' not used (%s has a column already)\n", c->text,
			     !strcmp(channel, "t") ? "the time" : channel, "");
			continue;
		}
		if (bind(r, k, channel, c->unit, wheel))
			return -1;
	}
	return 0;
}

static int header(struct reader *r, int racecapture)
{
	r->cols = calloc(r->ncell ? r->ncell : 1, sizeof *r->cols);
	if (!r->cols)
		return r->failed = 1, cvt_error_set(r->err, "out of memory");
	r->ncols = r->ncell;
	for (size_t k = 0; k < r->ncell; k++) {
		struct column *c = &r->cols[k];
		const char *cell = r->buf + r->cell[k];
		c->target = -1;
		if (racecapture) {
			racecapture_cell(cell, c);
		} else {
			snprintf(c->text, sizeof c->text, "%s", cell);
			trim(c->text);
			split_unit(c->text, c);
		}
	}
	r->time_col = -1;
	if (r->o && r->o->map && apply_map(r, r->o->map))
		return -1;
	if (recognise(r))
		return -1;
	char list[1024];
	column_list(r, list, sizeof list);
	if (r->time_col < 0) {
		r->failed = 1;
		return cvt_error_set(r->err, "%s:%ld: no time column (it has: %s); name one with --map t=COLUMN[:UNIT]",
				     r->log->path, r->row_line, list);
	}
	if (!r->log->nch) {
		r->failed = 1;
		return cvt_error_set(r->err, "%s:%ld: no column is a channel (it has: %s); name them with "
				     "--map CHANNEL=COLUMN[:UNIT]", r->log->path, r->row_line, list);
	}
	r->header_done = 1;
	return 0;
}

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

static int grow_rows(struct reader *r)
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

/*
 * A data line without quotes read in place: its cells plain numbers or
 * empty, no more of them than columns. 1: not such a line (the caller
 * reads it the general way, which finds what is wrong with it).
 */
static int plain_data(struct reader *r, const char *line, size_t n)
{
	struct cvt_log *log = r->log;
	if (log->n >= r->cap_rows && grow_rows(r))
		return -1;
	size_t row = log->n;
	for (size_t k = 0; k < log->nch; k++)
		log->ch[k].v[row] = NAN;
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
			if (!d)
				break;
			c = d + 1;
			continue;
		}
		while (c < end && *c != delim && (*c == ' ' || *c == '\t'))
			c++;
		double v = NAN;
		if (c < end && *c != delim) {
			int neg = *c == '-';
			c += *c == '-' || *c == '+';
			unsigned long long m = 0;
			const char *d0 = c;
			for (; c < end && (unsigned)(*c - '0') < 10; c++)
				m = m * 10 + (unsigned)(*c - '0');
			long digits = c - d0, frac = 0;
			if (c < end && *c == '.') {
				const char *f0 = ++c;
				for (; c < end && (unsigned)(*c - '0') < 10; c++)
					m = m * 10 + (unsigned)(*c - '0');
				frac = c - f0;
				digits += frac;
			}
			if (!digits || digits > 15)
				return 1;
			while (c < end && *c != delim && (*c == ' ' || *c == '\t'))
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
		if (c >= end)
			break;
		c++;
	}
	if (isnan(t) || (row && t < log->t[row - 1]))
		return 1;
	log->t[row] = t;
	r->prev_line = r->line;
	log->n++;
	return 0;
}

static int data_row(struct reader *r)
{
	struct cvt_log *log = r->log;
	if (r->ncell > r->ncols) {
		char n[24];
		snprintf(n, sizeof n, "%zu", r->ncols);
		return fail_at(r, r->ncols, "a cell beyond the header's %s columns%s%s", n, "", "");
	}
	if (log->n >= r->cap_rows && grow_rows(r))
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
			return fail_at(r, k, "'%s' in column '%s' is not a number%s", cell, c->text, "");
		if (c->target == -2)
			t = v * c->scale;
		else
			log->ch[c->target].v[row] = v * c->scale;
	}
	if (isnan(t)) {
		size_t k = (size_t)r->time_col;
		return fail_at(r, k, "no time in column '%s'%s%s", r->cols[k].text, "", "");
	}
	if (row && t < log->t[row - 1]) {
		char now[32], before[32], line[24];
		snprintf(now, sizeof now, "%.10g", t);
		snprintf(before, sizeof before, "%.10g", log->t[row - 1]);
		snprintf(line, sizeof line, "%ld", r->prev_line);
		return fail_at(r, (size_t)r->time_col, "time %s s goes backwards (line %s has %s s)", now, line, before);
	}
	log->t[row] = t;
	r->prev_line = r->row_line;
	log->n++;
	return 0;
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
			header(r, 0);
		else if (r->ncell == 1 && !first[0])
			; /* a blank line */
		else
			data_row(r);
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
	for (size_t at = 0; at < len && !r->failed;) {
		const char *nl = memchr(text + at, '\n', len - at);
		size_t n = nl ? (size_t)(nl - (text + at)) + 1 : len - at;
		r->line_text = text + at;
		r->line_len = n;
		/* one LF ends it (memchr's); CRs before it */
		r->line_len -= nl != NULL;
		while (r->line_len && r->line_text[r->line_len - 1] == '\r')
			r->line_len--;
		if (p->pstate == 0 && !memchr(text + at, '"', n)) {
			/* no quote and no field open from a line before: libcsv
			 * would split at each separator and trim the spaces; so
			 * does this at a sixth of its cost (callgrind, 3000 rows:
			 * 5.3M instructions in csv_parse, the run 36.7M) */
			if (r->line_len && !(r->header_done && r->line_text[0] != '#' &&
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
			note(log, "cvtbench: log: column '%s' goes above 1: read as %% (0-100)\n", ch->column, "", "");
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
		rc = header(&r, 1);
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

const struct cvt_log_channel *cvt_log_find(const struct cvt_log *log, const char *name)
{
	if (!strncmp(name, "log.", 4))
		name += 4;
	for (size_t k = 0; k < log->nch; k++)
		if (!strcmp(log->ch[k].name, name))
			return &log->ch[k];
	return NULL;
}

/* The last row with time <= tl (-1: none). */
static long row_at(const struct cvt_log *log, double tl)
{
	long lo = -1, hi = (long)log->n;
	while (hi - lo > 1) {
		long mid = lo + (hi - lo) / 2;
		if (log->t[mid] <= tl)
			lo = mid;
		else
			hi = mid;
	}
	return lo;
}

double cvt_log_value_at(const struct cvt_log *log, const struct cvt_log_channel *ch, double t,
			double near)
{
	double tl = t + log->offset;
	long i = row_at(log, tl);
	long a = i, b = i + 1;
	while (a >= 0 && isnan(ch->v[a]) && tl - log->t[a] <= near)
		a--;
	if (a < 0 || isnan(ch->v[a]) || tl - log->t[a] > near)
		return NAN;
	if (log->t[a] == tl)
		return ch->v[a];
	while (b < (long)log->n && isnan(ch->v[b]) && log->t[b] - tl <= near)
		b++;
	if (b >= (long)log->n || isnan(ch->v[b]) || log->t[b] - tl > near)
		return NAN;
	double u = (tl - log->t[a]) / (log->t[b] - log->t[a]);
	return ch->v[a] + u * (ch->v[b] - ch->v[a]);
}

double cvt_log_sample_near(const struct cvt_log *log, const struct cvt_log_channel *ch, double t,
			   double tol)
{
	double tl = t + log->offset, best = NAN, dist = INFINITY;
	long i = row_at(log, tl - tol);
	for (long k = i < 0 ? 0 : i; k < (long)log->n && log->t[k] <= tl + tol; k++) {
		double d = fabs(log->t[k] - tl);
		if (!isnan(ch->v[k]) && d <= tol && d < dist) {
			best = ch->v[k];
			dist = d;
		}
	}
	return best;
}

double cvt_log_crossing(const struct cvt_log *log, const char *name, double level)
{
	const struct cvt_log_channel *ch = cvt_log_find(log, name);
	if (!ch)
		return NAN;
	long prev = -1;
	for (size_t k = 0; k < log->n; k++) {
		if (isnan(ch->v[k]))
			continue;
		if (ch->v[k] > level) {
			if (prev < 0)
				return log->t[k];
			double u = (level - ch->v[prev]) / (ch->v[k] - ch->v[prev]);
			return log->t[prev] + u * (log->t[k] - log->t[prev]);
		}
		prev = (long)k;
	}
	return NAN;
}

double cvt_log_launch(const struct cvt_log *log, const char **what)
{
	*what = cvt_log_find(log, "throttle") ? "throttle" : "v_kmh";
	return cvt_log_crossing(log, *what, CVT_LOG_LAUNCH_LEVEL(*what));
}
