/*
 * The measured log and the ghosts (see tui_impl.h): what the workbench
 * holds the live run against. A measured log (--log, `logfile FILE`) is
 * drawn as points beside the channels it has; a ghost (`ghost pin`, key g)
 * is the history of the run as it was drawn when pinned, drawn under the
 * live lines, with the summary it had then (`ghost compare`).
 */
#include "tui_impl.h"
#include "cvtbench/process/case.h"
#include "cvtbench/process/logscore.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---- the measured log ---- */

void tui_meas_drop(struct cvt_tui *t)
{
	if (!t->has_meas)
		return;
	cvt_series_free(&t->meas_series);
	cvt_log_free(&t->meas);
	t->has_meas = 0;
}

int tui_meas_set(struct cvt_tui *t, struct cvt_log *log, struct cvt_error *err)
{
	size_t nch = log->nch, ncol = 1 + 2 * nch;
	struct cvt_series s;
	if (cvt_series_init(&s, log->n ? log->n : 1, ncol, err)) {
		cvt_log_free(log);
		return -1;
	}
	double *row = malloc(ncol * sizeof *row);
	if (!row) {
		cvt_series_free(&s);
		cvt_log_free(log);
		return cvt_error_set(err, "out of memory");
	}
	double near[CVT_LOG_MAX_CHANNELS];
	for (size_t j = 0; j < nch; j++)
		near[j] = cvt_log_near(log, &log->ch[j]);
	for (size_t r = 0; r < log->n; r++) {
		double tm = log->t[r] - log->offset;
		row[0] = tm;
		for (size_t j = 0; j < nch; j++) {
			double v = log->ch[j].v[r];
			row[1 + j] = v;
			row[1 + nch + j] = !isnan(v) ? v : cvt_log_value_at(log, &log->ch[j], tm, near[j]);
		}
		cvt_series_push(&s, row);
	}
	free(row);
	tui_meas_drop(t);
	t->meas = *log;
	memset(log, 0, sizeof *log);
	t->meas_series = s;
	t->has_meas = 1;
	t->dirty = 1;
	return 0;
}

int tui_meas_index(const struct cvt_tui *t, int ch)
{
	if (!t->has_meas || ch < 0)
		return -1;
	for (size_t j = 0; j < t->meas.nch; j++)
		if (t->meas.ch[j].channel == ch)
			return (int)j;
	return -1;
}

/* The notes of a load, on one line: "log: a -> b; c -> d". */
static void one_line(const char *notes, char *buf, size_t size)
{
	size_t used = 0;
	buf[0] = '\0';
	for (const char *s = notes; *s && used + 1 < size;) {
		const char *e = strchr(s, '\n');
		size_t len = e ? (size_t)(e - s) : strlen(s);
		const char *body = s;
		/* the CLI's notes start "cvtbench: log: " */
		if (len > 15 && !strncmp(body, "cvtbench: log: ", 15)) {
			body += 15;
			len -= 15;
		}
		used += (size_t)snprintf(buf + used, size - used, "%s%.*s", used ? "; " : "", (int)len, body);
		s = e ? e + 1 : s + strlen(s);
	}
}

int tui_cmd_logfile(void *ctx, const struct cvt_command *c, struct cvt_error *err)
{
	struct cvt_tui *t = ctx;
	const char *path = c->argv[0];
	if (!strcmp(path, "off")) {
		if (!t->has_meas) {
			tui_message(t, 0, "no measured log is loaded");
			return 0;
		}
		char was[sizeof t->meas.path];
		snprintf(was, sizeof was, "%s", t->meas.path);
		tui_meas_drop(t);
		tui_message(t, 0, "measured log %s dropped", was);
		return 0;
	}
	struct cvt_log log;
	struct cvt_log_options o = { t->meas_map[0] ? t->meas_map : NULL, cvt_sim_params(t->sim)->rw };
	if (cvt_log_read(&log, path, &o, err)) {
		cvt_log_free(&log);
		return -1;
	}
	/* offset T, align launch: the command line's --log-offset, --align */
	char how[256] = "its first time";
	if (c->argc == 3 && !strcmp(c->argv[1], "offset")) {
		log.offset = c->value;
		snprintf(how, sizeof how, "offset %.6g s (as given)", c->value);
	} else if (c->argc == 3) {
		/* the model's launch from a light run of the scenario as the
		 * workbench started it, as `tui --align launch` finds it */
		struct cvt_case cs = { .sc = t->orig, .is_default = !t->has_scenario, .start = t->initial };
		int failed;
		if (cvt_log_align_launch(&log, &cs, t->meas_sets, t->meas_nsets, how, sizeof how, &failed, err)) {
			cvt_log_free(&log);
			return -1;
		}
	} else {
		snprintf(how, sizeof how, "offset %.6g s (its first time)", log.offset);
	}
	char notes[sizeof log.notes];
	one_line(log.notes, notes, sizeof notes);
	size_t n = log.n;
	if (tui_meas_set(t, &log, err))
		return -1;
	tui_message(t, 0, "measured log %s: %zu rows, %s; %s", path, n, how, notes);
	return 0;
}

/* ---- ghosts ---- */

void tui_ghosts_clear(struct cvt_tui *t)
{
	for (int k = 0; k < t->nghosts; k++) {
		cvt_series_free(&t->ghosts[k].hist);
		cvt_series_free(&t->ghosts[k].curve);
	}
	t->nghosts = 0;
	t->dirty = 1;
}

void tui_summary_now(const struct cvt_tui *t, struct cvt_summary *out)
{
	/* a copy: the live one goes on summing; no histories to share
	 * (no_history), so finishing the copy frees nothing of the live one's */
	*out = *t->sum;
	cvt_summary_finish(out, t->sim);
}

static int ghost_pin(struct cvt_tui *t, struct cvt_error *err)
{
	size_t n = cvt_series_count(&t->hist);
	if (!n) {
		tui_message(t, 0, "nothing to pin yet: the run has no history");
		return 0;
	}
	struct tui_ghost g = { .t = cvt_sim_time(t->sim) };
	size_t nc = cvt_series_count(&t->curve);
	if (cvt_series_init(&g.hist, n, t->hist.ncol, err))
		return -1;
	/* and the shift curve's whole run, which its X-Y charts draw */
	if (cvt_series_init(&g.curve, nc ? nc : 1, t->curve.ncol, err)) {
		cvt_series_free(&g.hist);
		return -1;
	}
	for (size_t k = 0; k < n; k++)
		cvt_series_push(&g.hist, cvt_series_row(&t->hist, k));
	for (size_t k = 0; k < nc; k++)
		cvt_series_push(&g.curve, cvt_series_row(&t->curve, k));
	tui_summary_now(t, &g.sum);
	g.id = ++t->ghost_seq;
	char replaced[96] = "";
	if (t->nghosts == TUI_MAX_GHOSTS) {
		snprintf(replaced, sizeof replaced, "; ghost %d (pinned at t = %.2f s), the oldest, replaced",
			 t->ghosts[0].id, t->ghosts[0].t);
		cvt_series_free(&t->ghosts[0].hist);
		cvt_series_free(&t->ghosts[0].curve);
		memmove(&t->ghosts[0], &t->ghosts[1], (TUI_MAX_GHOSTS - 1) * sizeof t->ghosts[0]);
		t->nghosts--;
	}
	t->ghosts[t->nghosts++] = g;
	tui_message(t, 0, "ghost %d pinned at t = %.2f s (%d of %d)%s", g.id, g.t, t->nghosts, TUI_MAX_GHOSTS,
		    replaced);
	t->dirty = 1;
	return 0;
}

/* "ghost 1 (t = 4.00 s)" */
static void ghost_name(const struct tui_ghost *g, char *buf, size_t size)
{
	snprintf(buf, size, "ghost %d (t = %.2f s)", g->id, g->t);
}

/* A value of the compare table: the summary's form (what run prints), or,
 * with short set, 7 significant digits where that is longer (three ghosts
 * and the live run then fit 80 columns; the differences between setups
 * show long before the 7th digit). */
static void compare_cell(const struct cvt_summary_key *key, double value, int shorten, char *v, size_t size)
{
	cvt_summary_format_value(key, value, v, size);
	if (shorten && strlen(v) > 11)
		snprintf(v, size, "%.7g", value);
}

#define COMPARE_COLS (1 + TUI_MAX_GHOSTS)

/* The key metrics of the live run so far against each ghost's, as a table
 * whose columns are as wide as their widest cell: in the summary's digits
 * where that fits the screen (the box's inside, width), else shortened. */
static void compare_text(const struct cvt_tui *t, char *buf, size_t size, int width)
{
	struct cvt_summary live;
	tui_summary_now(t, &live);
	/* only the keys that apply to this run's configuration */
	const struct cvt_params *p = cvt_sim_params(t->sim);
	size_t nk, used = 0;
	const struct cvt_summary_key *keys = cvt_summary_keys(&nk);
	const struct cvt_summary *sums[COMPARE_COLS] = { &live };
	int ncols = 1 + t->nghosts;
	for (int k = 0; k < t->nghosts; k++)
		sums[1 + k] = &t->ghosts[k].sum;
	char head[COMPARE_COLS][32];
	snprintf(head[0], sizeof head[0], "live");
	for (int k = 0; k < t->nghosts; k++)
		snprintf(head[1 + k], sizeof head[1 + k], "ghost %d", t->ghosts[k].id);
	/* the widths: a pass over the cells first, in full and shortened */
	int wkey = (int)strlen("key (unit)"), wcol[COMPARE_COLS], shorten = 0;
	for (int pass = 0; pass < 2; pass++) {
		shorten = pass;
		for (int c = 0; c < ncols; c++)
			wcol[c] = (int)strlen(head[c]);
		for (size_t j = 0; j < nk; j++) {
			const struct cvt_summary_key *key = &keys[j];
			if (!tui_compared_key(key) || (key->applies_to && !key->applies_to(p)))
				continue;
			char name[64], v[48];
			int n = snprintf(name, sizeof name, "%s (%s)", key->name, key->unit);
			wkey = n > wkey ? n : wkey;
			for (int c = 0; c < ncols; c++) {
				compare_cell(key, key->get(sums[c]), shorten, v, sizeof v);
				int w = (int)strlen(v);
				wcol[c] = w > wcol[c] ? w : wcol[c];
			}
		}
		int total = wkey;
		for (int c = 0; c < ncols; c++)
			total += 1 + wcol[c];
		if (total <= width)
			break;
	}
	used += (size_t)snprintf(buf + used, size - used, "%-*s", wkey, "key (unit)");
	for (int c = 0; c < ncols && used < size; c++)
		used += (size_t)snprintf(buf + used, size - used, " %*s", wcol[c], head[c]);
	for (size_t j = 0; j < nk && used < size; j++) {
		const struct cvt_summary_key *key = &keys[j];
		if (!tui_compared_key(key) || (key->applies_to && !key->applies_to(p)))
			continue;
		char name[64], v[48];
		snprintf(name, sizeof name, "%s (%s)", key->name, key->unit);
		used += (size_t)snprintf(buf + used, size - used, "\n%-*s", wkey, name);
		for (int c = 0; c < ncols && used < size; c++) {
			compare_cell(key, key->get(sums[c]), shorten, v, sizeof v);
			used += (size_t)snprintf(buf + used, size - used, " %*s", wcol[c], v);
		}
	}
	if (used < size)
		snprintf(buf + used, size - used, "\nlive: t = %.2f s so far; a ghost: as pinned", cvt_sim_time(t->sim));
}

int tui_cmd_ghost(void *ctx, const struct cvt_command *c, struct cvt_error *err)
{
	struct cvt_tui *t = ctx;
	switch ((int)c->sw) {
	case 0:
		return ghost_pin(t, err);
	case 1: {
		if (!t->nghosts) {
			tui_message(t, 0, "no ghosts (g pins the run as one)");
			return 0;
		}
		char buf[TUI_MSG_MAX], name[64];
		size_t used = (size_t)snprintf(buf, sizeof buf, "%d ghost%s:", t->nghosts, t->nghosts > 1 ? "s" : "");
		for (int k = 0; k < t->nghosts && used < sizeof buf; k++) {
			ghost_name(&t->ghosts[k], name, sizeof name);
			used += (size_t)snprintf(buf + used, sizeof buf - used, "%s %s", k ? "," : "", name);
		}
		tui_message(t, 0, "%s", buf);
		return 0;
	}
	case 2: {
		int n = t->nghosts;
		tui_ghosts_clear(t);
		if (n)
			tui_message(t, 0, "%d ghost%s cleared", n, n > 1 ? "s" : "");
		else
			tui_message(t, 0, "no ghosts to clear");
		return 0;
	}
	default:
		if (!t->nghosts) {
			tui_message(t, 0, "no ghosts to compare with (g pins the run as one)");
			return 0;
		}
		/* the show box: a border and a blank each side */
		compare_text(t, t->show_text, sizeof t->show_text, t->grid.w - 6);
		t->show_title = " ghost compare ";
		t->help_text[0] = '\0';
		tui_mode_set(t, TUI_MODE_HELP, 1);
		tui_message(t, 0, "the live run against %d ghost%s", t->nghosts, t->nghosts > 1 ? "s" : "");
		t->dirty = 1;
		return 0;
	}
}
