/*
 * The measured log's header (logfile_impl.h): units, the recognised
 * headers, --map, and each column bound to a channel with its unit's
 * conversion.
 */
#include "logfile_impl.h"
#include "cvtbench/core/channels.h"
#include "cvtbench/lang/names.h"

#include <ctype.h>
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

static void lower_copy(char *dst, size_t size, const char *src, size_t n)
{
	size_t k = 0;
	for (size_t j = 0; j < n && k + 1 < size; j++)
		dst[k++] = (char)tolower((unsigned char)src[j]);
	dst[k] = '\0';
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
			return cvt_log_fail_at(r, ci, "unit '%s' of column '%s' is not %s (the channel's)", shown,
					       c->text, t->unit);
	} else if (shown) {
		const struct unit_row *u = find_unit(shown);
		if (!u || u->kind != kind)
			return cvt_log_fail_at(r, ci, "unit '%s' of column '%s' is not one of %s", shown, c->text,
					       unit_list(kind));
		scale = u->scale;
	}
	if (wheel) {
		if (!(r->o && r->o->rw > 0))
			return cvt_log_fail_at(r, ci, "column '%s' is a wheel speed, and no wheel radius is "
					       "known%s%s", c->text, "", "");
		scale *= 2 * PI / 60 * r->o->rw * 3.6;
	}
	c->scale = scale;
	if (kind == K_TIME) {
		c->target = -2;
		r->time_col = (int)ci;
		cvt_log_note(log, "cvtbench: log: column '%s' is the time (%s)\n", c->text, shown ? shown : "s",
			     "");
		return 0;
	}
	if (log->nch == CVT_LOG_MAX_CHANNELS)
		return cvt_log_fail_at(r, ci, "more than 16 channels%s%s%s", "", "", "");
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
	cvt_log_note(log, "cvtbench: log: column '%s' -> log.%s%s\n", c->text, name, how);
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
			cvt_log_note(r->log, "cvtbench: log: column '%s' not used (%s has a column already)\n",
				     c->text, !strcmp(channel, "t") ? "the time" : channel, "");
			continue;
		}
		if (bind(r, k, channel, c->unit, wheel))
			return -1;
	}
	return 0;
}

int cvt_log_header(struct reader *r, int racecapture)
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
