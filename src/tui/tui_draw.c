/*
 * Composes the workbench screen into t->grid (no curses here):
 *
 *   row 0         header: scenario, time, speed, real-time factor, state
 *   rows 1..k     status: parameters, then the current values
 *   rows k+1..    charts of the current layout
 *   row h-2       message line (errors in the language's words)
 *   row h-1       the prompt, or a reminder of the main keys
 *
 * The help overlay and the "terminal too small" notice draw over it.
 */
#include "tui_impl.h"
#include "cvtbench/process/logscore.h"
#include "cvtbench/core/components.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

static int utf8_len(const char *s)
{
	int n = 0;
	for (; *s; s++)
		n += ((unsigned char)*s & 0xc0) != 0x80;
	return n;
}

static void centered(struct cvt_grid *g, int y, const char *text, int color, unsigned attr)
{
	int len = utf8_len(text);
	int x = (g->w - len) / 2;
	cvt_grid_text(g, x < 0 ? 0 : x, y, g->w, text, color, attr);
}

/* The bottom line's reminder: the commands with a place there (their
 * rows' hint, commands.def) in that order, each after its keys; only
 * whole items, as many as width columns hold (? lists them all). */
static void hint_line(const struct cvt_tui *t, int width, char *buf, size_t size)
{
	size_t n, used = 0;
	const struct cvt_command_info *tab = cvt_command_table(&n);
	int last = 0;
	for (size_t k = 0; k < n; k++)
		last = tab[k].hint > last ? tab[k].hint : last;
	buf[0] = '\0';
	for (int place = 1; place <= last; place++) {
		for (size_t k = 0; k < n && used < size; k++) {
			char keys[256];
			if (tab[k].hint != place)
				continue;
			tui_keys_text(t, tab[k].kind, keys, sizeof keys);
			int need = (used ? 2 : 0) + utf8_len(keys) + 1 + (int)strlen(tab[k].name);
			if (keys[0] && utf8_len(buf) + need <= width)
				used += (size_t)snprintf(buf + used, size - used, "%s%s %s", used ? "  " : "",
							 keys, tab[k].name);
		}
	}
}

static void too_small(struct cvt_tui *t)
{
	struct cvt_grid *g = &t->grid;
	char line[128];
	int y = g->h / 2 - 1;
	snprintf(line, sizeof line, "terminal too small: %dx%d", g->w, g->h);
	centered(g, y < 0 ? 0 : y, line, CVT_COLOR_ERROR, CVT_ATTR_BOLD);
	snprintf(line, sizeof line, "the workbench needs %dx%d", TUI_MIN_W, TUI_MIN_H);
	centered(g, y + 1, line, CVT_COLOR_DEFAULT, 0);
	char keys[100];
	tui_keys_text(t, CVT_CMD_QUIT, keys, sizeof keys);
	if (keys[0]) {
		snprintf(line, sizeof line, "%s quits", keys);
		centered(g, y + 2, line, CVT_COLOR_DEFAULT, 0);
	}
}

/* ---- header and status ---- */

static void header(struct cvt_tui *t)
{
	struct cvt_grid *g = &t->grid;
	cvt_grid_fill(g, 0, 0, g->w, 1, ' ', CVT_COLOR_DEFAULT, CVT_ATTR_REVERSE);
	char buf[512];
	char state[160], keys[100];
	if (t->failed)
		snprintf(state, sizeof state, "FAILED");
	else if (t->paused)
		snprintf(state, sizeof state, "PAUSED (%s: %.4g s)",
			 tui_key_or_command(t, CVT_CMD_STEP, "", keys, sizeof keys), tui_frame_step(t));
	else
		snprintf(state, sizeof state, "RUNNING");
	snprintf(buf, sizeof buf, " cvtbench  %s%s  t %.2f s  speed %gx  rtf %.2f  %s%s",
		 t->scenario_label, t->scenario_dropped ? " (rest dropped)" : "",
		 cvt_sim_time(t->sim), t->speed, t->rtf, state, t->recording ? "  REC" : "");
	int used = cvt_grid_text(g, 0, 0, g->w, buf, CVT_COLOR_DEFAULT, CVT_ATTR_REVERSE | CVT_ATTR_BOLD);
	char hint[300];
	tui_keys_text(t, CVT_CMD_HELP, keys, sizeof keys);
	snprintf(hint, sizeof hint, "%s help ", keys);
	int hl = utf8_len(hint);
	if (keys[0] && used + 2 + hl <= g->w)
		cvt_grid_text(g, g->w - hl, 0, hl, hint, CVT_COLOR_DEFAULT, CVT_ATTR_REVERSE);
}

struct flow {
	struct cvt_grid *g;
	int x, y;
	int gap;    /* blanks between items (0: three) */
};

/* Where the next item of need columns goes: after the last, or a new row. */
static void flow_place(struct flow *f, int need)
{
	int gap = f->gap ? f->gap : 3;
	if (f->x > 1 && f->x + gap + need > f->g->w) {
		f->y++;
		f->x = 1;
	} else if (f->x > 1) {
		f->x += gap;
	}
}

/* "label value" items flowed over rows, three blanks apart (a value
 * alone without a label). */
static void item(struct flow *f, const char *label, const char *value)
{
	int need = (int)strlen(label) + (*label ? 1 : 0) + utf8_len(value);
	flow_place(f, need);
	f->x += cvt_grid_text(f->g, f->x, f->y, -1, label, CVT_COLOR_LABEL, 0);
	f->x += *label ? 1 : 0;
	f->x += cvt_grid_text(f->g, f->x, f->y, -1, value, CVT_COLOR_VALUE, CVT_ATTR_BOLD);
}

/* The value of column ch at the sample nearest time tv (NAN when none). */
static double value_at(const struct cvt_series *s, size_t ch, double tv)
{
	size_t n = cvt_series_count(s);
	if (!n)
		return NAN;
	size_t k = cvt_series_lower_bound(s, tv);
	if (k >= n)
		k = n - 1;
	if (k > 0 && fabs(cvt_series_row(s, k - 1)[0] - tv) < fabs(cvt_series_row(s, k)[0] - tv))
		k--;
	return cvt_series_row(s, k)[ch];
}

/* The cursor readout: every charted channel at the cursor, with its min and
 * max over the window, in display units. */
static void readout(struct cvt_tui *t, struct flow *f)
{
	const struct tui_layout *l = &t->layouts[t->layout];
	struct cvt_chart c = { .window = t->window, .t_end = cvt_sim_time(t->sim) };
	double lo, hi;
	cvt_chart_t_range(&c, &lo, &hi);
	char v[160];
	f->y++;
	f->x = 1;
	snprintf(v, sizeof v, "t = %.3f s", t->cursor_t);
	item(f, "cursor", v);
	int seen[64] = { 0 };
	for (int k = 0; k < l->ncharts; k++) {
		/* an X-Y chart's x first (the shift curve's v_kmh), then its lines */
		for (int j = l->charts[k].x_ch > 0 ? -1 : 0; j < l->charts[k].nlines; j++) {
			int ch = j < 0 ? l->charts[k].x_ch : l->charts[k].ch[j];
			if (ch < 0 || ch >= 64 || seen[ch])
				continue;
			seen[ch] = 1;
			const struct cvt_channel_info *ci = &t->chans[ch];
			double mn = INFINITY, mx = -INFINITY;
			size_t n = cvt_series_count(&t->hist);
			for (size_t r = cvt_series_lower_bound(&t->hist, lo); r < n; r++) {
				const double *row = cvt_series_row(&t->hist, r);
				if (row[0] > hi)
					break;
				double x = row[ch];
				if (isfinite(x)) {
					mn = fmin(mn, x);
					mx = fmax(mx, x);
				}
			}
			double sc = ci->display_scale, at = value_at(&t->hist, (size_t)ch, t->cursor_t);
			const char *unit = strcmp(ci->display_unit, "-") ? ci->display_unit : "";
			if (mn <= mx)
				snprintf(v, sizeof v, "%.4g%s%s [%.4g, %.4g]", at * sc, *unit ? " " : "", unit,
					 mn * sc, mx * sc);
			else
				snprintf(v, sizeof v, "-");
			item(f, ci->name, v);
			/* the measured value there and the model's difference to it */
			int m = tui_meas_index(t, ch);
			if (m >= 0) {
				const struct cvt_log_channel *lc = &t->meas.ch[m];
				double meas = cvt_log_value_at(&t->meas, lc, t->cursor_t, cvt_log_near(&t->meas, lc));
				char name[48];
				snprintf(name, sizeof name, "log.%s", ci->name);
				if (isfinite(meas) && isfinite(at))
					snprintf(v, sizeof v, "%.4g%s%s (model-log %+.4g)", meas * sc, *unit ? " " : "", unit,
						 (at - meas) * sc);
				else
					snprintf(v, sizeof v, "-");
				item(f, name, v);
			}
			/* each ghost's value there, oldest first */
			for (int k2 = 0; k2 < t->nghosts; k2++) {
				char name[48];
				double gv = value_at(&t->ghosts[k2].hist, (size_t)ch, t->cursor_t);
				snprintf(name, sizeof name, "ghost%d", t->ghosts[k2].id);
				if (isfinite(gv) && t->cursor_t <= t->ghosts[k2].t + TUI_SAMPLE_DT)
					snprintf(v, sizeof v, "%.4g%s%s", gv * sc, *unit ? " " : "", unit);
				else
					snprintf(v, sizeof v, "-");
				item(f, name, v);
			}
		}
	}
}

/* The belt's use, in the warning's colours while it would slip. */
static void belt_item(struct flow *f, const char *label, double use)
{
	char v[48];
	int over = cvt_belt_use_over(use);
	snprintf(v, sizeof v, "%.2f%s", use, over ? " BELT SLIPS" : "");
	flow_place(f, (int)strlen(label) + 1 + (int)strlen(v));
	f->x += cvt_grid_text(f->g, f->x, f->y, -1, label, CVT_COLOR_LABEL, 0) + 1;
	/* a visible warning while the belt would slip */
	f->x += cvt_grid_text(f->g, f->x, f->y, -1, v, over ? CVT_COLOR_ERROR : CVT_COLOR_VALUE,
			      CVT_ATTR_BOLD | (over ? CVT_ATTR_REVERSE : 0));
}

/* The clutch's state in words; with clutch primary the belt on the
 * primary is the clutch (doc/MODEL.md "Belt slip and primary engagement"). */
static const char *clutch_word(const struct cvt_params *p, int state)
{
	static const char *const word[] = { "open", "slipping", "locked" };
	static const char *const belt[] = { "free", "slipping", "gripping" };
	if (!(state >= 0 && state <= 2))
		return "?";
	return p->clutch == CVT_CLUTCH_PRIMARY ? belt[state] : word[state];
}

/* Its label: the belt's, with clutch primary. */
static const char *clutch_label(const struct cvt_params *p)
{
	return p->clutch == CVT_CLUTCH_PRIMARY ? "belt" : "clutch";
}

/* The belt's state with a shoe clutch behind it (belt_slip on: the clutch's
 * item is the shoes'), read through its row; -1 where the run has none. */
static int belt_state(const struct cvt_tui *t, const struct cvt_params *p, const struct cvt_point *pt)
{
	const struct cvt_channel_info *ch = &t->chans[t->ch_belt_slip];
	if (!p->belt_slip || !(ch->applies && ch->applies(p)))
		return -1;
	double v = cvt_channel_value(ch, pt);
	return v >= 0 && v <= 2 ? (int)v : -1;
}

static const char *belt_word(int state)
{
	static const char *const word[] = { "free", "slipping", "gripping" };
	return word[state];
}

/* The ratio and where the law takes it (the forces law: none, they move it). */
static void ratio_item(struct cvt_tui *t, struct flow *f, const struct cvt_point *pt, int with_rate)
{
	const struct cvt_params *p = cvt_sim_params(t->sim);
	char v[96];
	if (p->ratio_law == CVT_LAW_FORCES) {
		snprintf(v, sizeof v, "%.3f (forces)", pt->ratio);
		item(f, "ratio", v);
		return;
	}
	if (with_rate) {
		snprintf(v, sizeof v, "%.4g 1/s", p->rate);
		item(f, "rate", v);
	}
	snprintf(v, sizeof v, "%.3f %s %.3f", pt->ratio, t->braille ? "\xe2\x86\x92" : "->",
		 cvt_sim_ratio_target(t->sim));
	item(f, "ratio", v);
}

/* The parameters set away from their defaults (but those in `skip`). */
static void changed_params(struct flow *f, const struct cvt_params *p, const char *const *skip)
{
	size_t np;
	char v[96];
	const struct cvt_param_info *tab = cvt_param_table(&np);
	for (size_t k = 0; k < np; k++) {
		const struct cvt_param_info *pi = &tab[k];
		int skipped = 0;
		for (int j = 0; skip[j]; j++)
			skipped |= !strcmp(pi->name, skip[j]);
		double val = cvt_param_get(p, pi);
		if (skipped || val == pi->def)
			continue;
		if (pi->kind == CVT_PARAM_WORD)
			snprintf(v, sizeof v, "%s", cvt_param_word(p, pi));
		else
			snprintf(v, sizeof v, "%g%s%s", val, strcmp(pi->unit, "-") ? " " : "",
				 strcmp(pi->unit, "-") ? pi->unit : "");
		item(f, pi->name, v);
	}
}

/*
 * The mechanical CVT's short panel: one line of what a tuner watches,
 * throttle, engine rpm, speed, ratio, clutch and belt; `panel full` (P)
 * adds the parameters away from default and the forces.
 */
static void mechanical_line(struct cvt_tui *t, struct flow *f, const struct cvt_point *pt)
{
	const struct cvt_params *p = cvt_sim_params(t->sim);
	const struct cvt_channel_info *ch = t->chans;
	char v[96];
	/* two blanks apart and the speeds by their units alone: one line at 80
	 * columns ("throttle 100 %  7405 rpm  77.7 km/h  ratio 1.149  clutch
	 * slipping  belt 0.27") */
	f->gap = 2;
	if (p->engine == CVT_ENGINE_CURVE) {
		snprintf(v, sizeof v, "%.0f %%", 100 * p->throttle);
		item(f, "throttle", v);
	}
	snprintf(v, sizeof v, "%.0f rpm", cvt_channel_value(&ch[t->ch_np], pt));
	item(f, "", v);
	snprintf(v, sizeof v, "%.1f km/h", cvt_channel_value(&ch[t->ch_v], pt));
	item(f, "", v);
	/* with shift friction the ratio's mode beside it: "ratio 0.893 up",
	 * "down" or "held" (in the band or on a stop; doc/MODEL.md "Shift
	 * friction and hysteresis"), read through its channel */
	int mode = t->ch_shift_mode;
	const char *way = "";
	if (mode >= 0 && ch[mode].applies && ch[mode].applies(p)) {
		double m = cvt_channel_value(&ch[mode], pt);
		way = m > 0 ? " up" : m < 0 ? " down" : m == 0 ? " held" : "";
	}
	snprintf(v, sizeof v, "%.3f%s", pt->ratio, way);
	item(f, "ratio", v);
	double clutch = cvt_channel_value(&ch[t->ch_clutch], pt), use = cvt_channel_value(&ch[t->ch_belt], pt);
	if (clutch >= 0)
		item(f, clutch_label(p), clutch_word(p, (int)clutch));
	int belt = belt_state(t, p, pt);
	if (belt >= 0)
		item(f, "belt", belt_word(belt));
	if (!isnan(use)) /* the point has the variator's forces */
		belt_item(f, p->clutch == CVT_CLUTCH_PRIMARY || belt >= 0 ? "use" : "belt", use);
}

static int status(struct cvt_tui *t)
{
	const struct cvt_params *p = cvt_sim_params(t->sim);
	struct cvt_point pt;
	cvt_sim_point(t->sim, &pt);
	struct flow f = { &t->grid, 1, 1, 0 };
	char v[96];
	const struct cvt_channel_info *ch = t->chans;
	/* the clutch's and the variator's quantities through their rows: a
	 * state below 0 (or NAN) no clutch, a NAN use no variator's forces at
	 * this point */
	double clutch = cvt_channel_value(&ch[t->ch_clutch], &pt), use = cvt_channel_value(&ch[t->ch_belt], &pt);
	int mechanical = clutch >= 0 || !isnan(use) || p->engine == CVT_ENGINE_CURVE;
	if (mechanical && !t->panel_full) {
		mechanical_line(t, &f, &pt);
	} else {
		static const char *const always[] = { "rate", "load", "ct", "kt", "eta", "engine",
						      "throttle", NULL };
		ratio_item(t, &f, &pt, 1);
		item(&f, "load", cvt_param_word(p, cvt_param_find("load")));
		snprintf(v, sizeof v, "%g", p->ct);
		item(&f, "ct", v);
		snprintf(v, sizeof v, "%g", p->kt);
		item(&f, "kt", v);
		snprintf(v, sizeof v, "%g", p->eta);
		item(&f, "eta", v);
		if (t->panel_full) {
			item(&f, "engine", cvt_param_word(p, cvt_param_find("engine")));
			changed_params(&f, p, always);
		}
		f.y++;
		f.x = 1;
		snprintf(v, sizeof v, "%.1f km/h", cvt_channel_value(&ch[t->ch_v], &pt));
		item(&f, "v", v);
		snprintf(v, sizeof v, "%.0f rpm", cvt_channel_value(&ch[t->ch_np], &pt));
		item(&f, "n_p", v);
		snprintf(v, sizeof v, "%.1f N*m", cvt_channel_value(&ch[t->ch_torque], &pt));
		item(&f, "T_s", v);
		snprintf(v, sizeof v, "%.4f rad", cvt_channel_value(&ch[t->ch_twist], &pt));
		item(&f, "twist", v);
		/* the mechanical CVT's parts, where the run has them */
		if (p->engine == CVT_ENGINE_CURVE) {
			snprintf(v, sizeof v, "%.0f %%", 100 * p->throttle);
			item(&f, "throttle", v);
		}
		if (clutch >= 0) { /* the run has a clutch */
			snprintf(v, sizeof v, "%s %.1f/%.1f N*m", clutch_word(p, (int)clutch),
				 cvt_channel_value(&ch[t->ch_T_clutch], &pt),
				 cvt_channel_value(&ch[t->ch_T_clutch_cap], &pt));
			item(&f, clutch_label(p), v);
		}
		int belt = belt_state(t, p, &pt);
		if (belt >= 0) {
			snprintf(v, sizeof v, "%s %.1f/%.1f N*m", belt_word(belt),
				 cvt_channel_value(&ch[t->ch_T_belt], &pt),
				 cvt_channel_value(&ch[t->ch_T_belt_cap], &pt));
			item(&f, "belt", v);
		}
		if (!isnan(use)) {
			snprintf(v, sizeof v, "%.0f/%.0f N", cvt_channel_value(&ch[t->ch_F_p], &pt),
				 cvt_channel_value(&ch[t->ch_F_p_target], &pt));
			item(&f, "F_p/F_p*", v);
			snprintf(v, sizeof v, "%.0f N", cvt_channel_value(&ch[t->ch_F_s], &pt));
			item(&f, "F_s", v);
			belt_item(&f, "belt_use", use);
		}
	}
	if (t->nghosts) {
		snprintf(v, sizeof v, "%d (dim%s)", t->nghosts, t->color ? "" : ", dotted");
		item(&f, "ghosts", v);
	}
	if (t->has_meas) {
		const char *slash = strrchr(t->meas.path, '/');
		item(&f, "log", slash ? slash + 1 : t->meas.path);
	}
	if (t->cursor)
		readout(t, &f);
	return f.y + 1;
}

/* ---- charts ---- */

/*
 * The shift curve's guides, in its units (engine rpm against km/h): the
 * engine speed at the low and the high ratio for a vehicle speed,
 * n = v / (3.6 rw) * final_drive / i * 60 / (2 pi), and with a clutch the
 * engine speed of its engagement at the low ratio.
 */
static void shift_guides(const struct cvt_model *m, struct cvt_chart *c)
{
	const struct cvt_params *p = &m->p;
	double per_kmh = p->final_drive / (3.6 * p->rw) * 60 / (2 * 3.14159265358979323846);
	c->guides[0] = (struct cvt_chart_guide){ per_kmh / p->ratio_min, 0, "low stop" };
	c->guides[1] = (struct cvt_chart_guide){ per_kmh / p->ratio_max, 0, "high stop" };
	c->nguides = 2;
	double engage = cvt_model_engage_speed(m);
	if (!isnan(engage))
		c->guides[c->nguides++] = (struct cvt_chart_guide){
			0, engage / p->ratio_min * 60 / (2 * 3.14159265358979323846), "engagement" };
}

static void charts(struct cvt_tui *t, int y0, int area_h)
{
	struct cvt_grid *g = &t->grid;
	const struct tui_layout *l = &t->layouts[t->layout];
	int n = l->ncharts;
	if (n < 1 || area_h < 1)
		return;
	int cols = (n >= 4 && g->w >= 100) ? 2 : 1;
	int rows = (n + cols - 1) / cols;
	int cw = (g->w - (cols - 1) * 2) / cols;
	int rh = area_h / rows;
	/* the charts of a column share one left margin: their time axes line up */
	int label_w[2] = { 0, 0 };
	double marks[TUI_MARKS_MAX];
	int nmarks = t->marks ? t->nmarks : 0;
	for (int k = 0; k < nmarks; k++)
		marks[k] = t->mark_t[k];
	for (int pass = 0; pass < 2; pass++)
	for (int k = 0; k < n; k++) {
		const struct tui_chart_spec *s = &l->charts[k];
		int r = k / cols, c = k % cols;
		int x = c * (cw + 2), y = y0 + r * rh;
		int h = r == rows - 1 ? area_h - r * rh : rh;
		int w = c == cols - 1 ? g->w - x : cw;
		struct cvt_chart chart = {
			.src = &t->hist, .t_end = cvt_sim_time(t->sim), .window = t->window,
			.braille = t->braille, .scale = CVT_SCALE_AUTO, .styled = !t->color,
			.label_w = label_w[c], .marks = marks, .nmarks = nmarks,
			.has_cursor = t->cursor, .cursor_t = t->cursor_t,
		};
		char title[128], meas_names[CVT_CHART_MAX_LINES][48];
		const struct cvt_channel_info *first = &t->chans[s->ch[0]];
		snprintf(title, sizeof title, "%s", s->title);
		chart.title = title;
		chart.unit = strcmp(first->display_unit, "-") ? first->display_unit : NULL;
		chart.nlines = s->nlines;
		for (int j = 0; j < s->nlines; j++) {
			const struct cvt_channel_info *ci = &t->chans[s->ch[j]];
			chart.lines[j] = (struct cvt_chart_line){ .name = ci->name, .col = (size_t)s->ch[j], .scale = ci->display_scale };
		}
		for (int k2 = 0; k2 < t->nghosts; k2++)
			chart.ghosts[chart.nghosts++] = &t->ghosts[k2].hist;
		/* the measured points of the channels the log has (against X:
		 * where it has X too), beside the model's lines */
		int mx = s->x_ch > 0 ? tui_meas_index(t, s->x_ch) : -1;
		for (int j = 0; j < s->nlines && chart.nlines < CVT_CHART_MAX_LINES; j++) {
			int m = tui_meas_index(t, s->ch[j]);
			if (m < 0 || (s->x_ch > 0 && mx < 0))
				continue;
			const struct cvt_channel_info *ci = &t->chans[s->ch[j]];
			snprintf(meas_names[j], sizeof meas_names[j], "log.%s", ci->name);
			chart.measured |= 1u << chart.nlines;
			chart.lines[chart.nlines++] = (struct cvt_chart_line){
				.name = meas_names[j], .col = 1 + (size_t)m, .scale = ci->display_scale,
				.src = &t->meas_series, .x_col = 1 + t->meas.nch + (size_t)(mx < 0 ? 0 : mx) };
		}
		if (s->x_ch > 0) {
			const struct cvt_channel_info *xi = &t->chans[s->x_ch];
			chart.xy = 1;
			chart.src = &t->curve; /* the whole run, not the window */
			for (int k2 = 0; k2 < chart.nghosts; k2++)
				chart.ghosts[k2] = &t->ghosts[k2].curve;
			chart.x = (struct cvt_chart_line){ .name = xi->name, .col = (size_t)s->x_ch, .scale = xi->display_scale };
			chart.x_unit = strcmp(xi->display_unit, "-") ? xi->display_unit : NULL;
			chart.has_cursor = 0;
			chart.nmarks = 0;
			if (s->shift_guides)
				shift_guides(cvt_sim_model(t->sim), &chart);
		}
		if (t->fixed) {
			/* sticky: the range grows to hold what was seen, never shrinks */
			double lo, hi, step;
			cvt_chart_y_range(&chart, h - 2 > 1 ? h - 2 : 1, &lo, &hi, &step);
			if (pass == 0) {
				if (isnan(t->fixed_lo[k]) || lo < t->fixed_lo[k])
					t->fixed_lo[k] = lo;
				if (isnan(t->fixed_hi[k]) || hi > t->fixed_hi[k])
					t->fixed_hi[k] = hi;
			}
			chart.scale = CVT_SCALE_FIXED;
			chart.y_min = t->fixed_lo[k];
			chart.y_max = t->fixed_hi[k];
		}
		if (pass == 0) {
			int lw = cvt_chart_label_width(&chart, h);
			if (lw > label_w[c])
				label_w[c] = lw;
			continue;
		}
		cvt_chart_render(g, x, y, w, h, &chart, NULL);
	}
}

/* ---- bottom rows ---- */

/*
 * The message line's text as drawn: one row, or two when it is wider than
 * the screen, the second ending with a pointer to the log when even two
 * are short (the log has every refusal whole). Returns the rows (0: none).
 */
#define MSG_ROW (TUI_MSG_MAX + 64)
static int message_rows(const struct cvt_tui *t, char (*rows)[MSG_ROW])
{
	if (!t->message[0])
		return 0;
	int w = t->grid.w;
	if (utf8_len(t->message) <= w) {
		snprintf(rows[0], MSG_ROW, "%s", t->message);
		return 1;
	}
	static char lines[16][256];
	int n = tui_wrap(t->message, w, lines, 16);
	snprintf(rows[0], MSG_ROW, "%s", lines[0]);
	if (n <= 2) {
		snprintf(rows[1], MSG_ROW, "%s", n > 1 ? lines[1] : "");
		return 2;
	}
	static const char more[] = " ... (l: the log has it whole)";
	int keep = w - (int)strlen(more);
	/* the second row's whole words that fit before the pointer */
	static char cut[1][256];
	tui_wrap(lines[1], keep > 1 ? keep : 1, cut, 1);
	snprintf(rows[1], MSG_ROW, "%s%s", cut[0], more);
	return 2;
}

static void bottom(struct cvt_tui *t)
{
	struct cvt_grid *g = &t->grid;
	static char rows[2][MSG_ROW];
	int n = message_rows(t, rows);
	if (n) {
		static const int color[] = {
			[TUI_INFO] = CVT_COLOR_OK, [TUI_WARN] = CVT_COLOR_HIGHLIGHT,
			[TUI_ERROR] = CVT_COLOR_ERROR, [TUI_HINT] = CVT_COLOR_LABEL,
		};
		enum tui_severity sev = t->message_sev;
		for (int k = 0; k < n; k++)
			cvt_grid_text(g, 0, g->h - 1 - n + k, g->w, rows[k], color[sev],
				      sev == TUI_ERROR || sev == TUI_WARN ? CVT_ATTR_BOLD : 0);
	}
	if (tui_mode_open(t, TUI_MODE_PROMPT)) {
		const char *text = tui_prompt_text();
		int cursor = tui_prompt_cursor_chars();
		int avail = g->w - 2;
		int start = cursor > avail ? cursor - avail : 0;
		cvt_grid_put(g, 0, g->h - 1, ':', CVT_COLOR_HIGHLIGHT, CVT_ATTR_BOLD);
		/* skip `start` characters */
		const char *s = text;
		for (int k = 0; k < start && *s; k++) {
			s++;
			while (((unsigned char)*s & 0xc0) == 0x80)
				s++;
		}
		cvt_grid_text(g, 1, g->h - 1, g->w - 1, s, CVT_COLOR_DEFAULT, 0);
		return;
	}
	char hint[1024];
	hint_line(t, g->w, hint, sizeof hint);
	cvt_grid_text(g, 0, g->h - 1, g->w, hint, CVT_COLOR_LABEL, CVT_ATTR_DIM);
}

int tui_cursor_x(const struct cvt_tui *t)
{
	if (!tui_mode_open(t, TUI_MODE_PROMPT))
		return -1;
	int cursor = tui_prompt_cursor_chars();
	int avail = t->grid.w - 2;
	int start = cursor > avail ? cursor - avail : 0;
	return 1 + cursor - start;
}

/* ---- help overlay ---- */

static void box(struct cvt_grid *g, int x, int y, int w, int h, int unicode)
{
	uint32_t hz = unicode ? 0x2500 : '-', vt = unicode ? 0x2502 : '|';
	uint32_t tl = unicode ? 0x250c : '+', tr = unicode ? 0x2510 : '+';
	uint32_t bl = unicode ? 0x2514 : '+', br = unicode ? 0x2518 : '+';
	cvt_grid_fill(g, x, y, w, h, ' ', CVT_COLOR_DEFAULT, 0);
	for (int c = x + 1; c < x + w - 1; c++) {
		cvt_grid_put(g, c, y, hz, CVT_COLOR_TITLE, 0);
		cvt_grid_put(g, c, y + h - 1, hz, CVT_COLOR_TITLE, 0);
	}
	for (int r = y + 1; r < y + h - 1; r++) {
		cvt_grid_put(g, x, r, vt, CVT_COLOR_TITLE, 0);
		cvt_grid_put(g, x + w - 1, r, vt, CVT_COLOR_TITLE, 0);
	}
	cvt_grid_put(g, x, y, tl, CVT_COLOR_TITLE, 0);
	cvt_grid_put(g, x + w - 1, y, tr, CVT_COLOR_TITLE, 0);
	cvt_grid_put(g, x, y + h - 1, bl, CVT_COLOR_TITLE, 0);
	cvt_grid_put(g, x + w - 1, y + h - 1, br, CVT_COLOR_TITLE, 0);
}

/* Below the keys: the commands the prompt runs, from the command table. */
static void help_commands(char *buf, size_t size)
{
	size_t n, used;
	const struct cvt_command_info *tab = cvt_command_table(&n);
	used = (size_t)snprintf(buf, size, "The prompt runs the commands of cvtbench-scenario(5) (help NAME "
				"tells more):");
	for (size_t k = 0; k < n && used < size; k++)
		if (tab[k].scope & CVT_SCOPE_PROMPT)
			used += (size_t)snprintf(buf + used, size - used, " %s,", tab[k].name);
	if (used < size)
		snprintf(buf + used, size - used, " at T COMMAND. Tab completes, Up/Down recall history,"
			 " Esc closes it.");
}

/* Whether the run refuses what a binding runs: the forces law's one rule
 * (cvt_forces_refuses: ratio commands and `set rate`), asked of the
 * binding's command as the run would ask it. */
static int binding_refused(const struct cvt_tui *t, const char *cmd)
{
	struct cvt_command c;
	struct cvt_error err;
	if (!cmd || cvt_command_parse(cmd, CVT_ORIGIN_PROMPT, &c, NULL, &err))
		return 0;
	int refused = cvt_forces_refuses(cvt_sim_params(t->sim), cvt_command_ratio_kind(&c),
					 c.kind == CVT_CMD_SET ? c.param : NULL, &err) != 0;
	cvt_command_clear(&c);
	return refused;
}

#define HELP_LINES 512

/* One line of the overlay (at most the box's width: it always fits). */
static void help_line(char *line, const char *fmt, ...) CVT_PRINTF(2, 3);
static void help_line(char *line, const char *fmt, ...)
{
	va_list ap;
	va_start(ap, fmt);
	vsnprintf(line, 256, fmt, ap);
	va_end(ap);
}

/* One column of key entries, each wrapped in width under its text. */
static int key_column(const struct cvt_tui *t, const int *keys, int n, int width,
		      char (*out)[256], int max)
{
	int used = 0;
	for (int k = 0; k < n && used < max; k++) {
		char name[32], line[512];
		static char wrapped[8][256];
		cvt_key_name(keys[k], name, sizeof name);
		snprintf(line, sizeof line, "%s", tui_binding(t, keys[k]));
		int m = tui_wrap(line, width - 10 > 8 ? width - 10 : 8, wrapped, 8);
		for (int j = 0; j < m && used < max; j++)
			help_line(out[used++], "%-9s %s", j ? "" : name, wrapped[j]);
	}
	return used;
}

/*
 * The keys in one or two columns (every binding, each wrapped, never cut),
 * those the ratio law refuses named on a line of their own, then the
 * prompt's commands; what the box cannot hold scrolls (Up, Down, PageUp,
 * PageDown, Home, End).
 */
static int help_lines(struct cvt_tui *t, int inner, char (*lines)[256], int max)
{
	int keys[CVT_KEY_LIMIT], ok[CVT_KEY_LIMIT], no[CVT_KEY_LIMIT];
	int nkeys = tui_help_keys(t, keys, CVT_KEY_LIMIT), nok = 0, nno = 0;
	for (int k = 0; k < nkeys; k++) {
		if (binding_refused(t, tui_binding(t, keys[k])))
			no[nno++] = keys[k];
		else
			ok[nok++] = keys[k];
	}
	int cols = inner >= 64 ? 2 : 1, colw = inner / cols;
	int half = (nok + cols - 1) / cols;
	static char col[2][HELP_LINES][256];
	int n0 = key_column(t, ok, half, colw, col[0], HELP_LINES);
	int n1 = cols > 1 ? key_column(t, ok + half, nok - half, colw, col[1], HELP_LINES) : 0;
	int n = 0;
	for (int r = 0; r < (n0 > n1 ? n0 : n1) && n < max; r++) {
		const char *left = r < n0 ? col[0][r] : "";
		if (cols > 1 && r < n1)
			help_line(lines[n++], "%-*.*s%s", colw, colw - 1, left, col[1][r]);
		else
			help_line(lines[n++], "%s", left);
	}
	char buf[2048];
	size_t used = 0;
	if (nno) {
		used = (size_t)snprintf(buf, sizeof buf, "Not with ratio_law = %s (refused):",
					cvt_param_word(cvt_sim_params(t->sim), cvt_param_find("ratio_law")));
		for (int k = 0; k < nno && used < sizeof buf; k++) {
			char name[32];
			cvt_key_name(no[k], name, sizeof name);
			used += (size_t)snprintf(buf + used, sizeof buf - used, " %s %s%s", name,
						 tui_binding(t, no[k]), k + 1 < nno ? "," : "");
		}
		if (n < max)
			lines[n++][0] = '\0';
		n += tui_wrap(buf, inner, lines + n, max - n);
	}
	help_commands(buf, sizeof buf);
	if (n < max)
		lines[n++][0] = '\0';
	n += tui_wrap(buf, inner, lines + n, max - n);
	return n;
}

static void help_overlay(struct cvt_tui *t)
{
	struct cvt_grid *g = &t->grid;
	int bw = g->w - 4 < 100 ? g->w - 4 : 100;
	int bh = g->h - 2;
	int x = (g->w - bw) / 2, y = 1;
	int unicode = t->braille;
	int inner = bw - 4;
	const char *topic = t->help_text[0] ? t->help_text : t->show_text[0] ? t->show_text : NULL;
	static char lines[HELP_LINES][256];
	int n;
	const char *title;
	if (topic) {
		/* one topic (or `show`): its text, wrapped at word boundaries */
		n = tui_wrap(topic, inner, lines, HELP_LINES);
		bh = n + 4 < bh ? n + 4 : bh;
		title = t->help_text[0] ? " help " : t->show_title ? t->show_title : " show ";
	} else {
		n = help_lines(t, inner, lines, HELP_LINES);
		bh = n + 2 < bh ? n + 2 : bh;
		title = " keys ";
	}
	box(g, x, y, bw, bh, unicode);
	cvt_grid_text(g, x + 2, y, inner, title, CVT_COLOR_TITLE, CVT_ATTR_BOLD);
	int rows = bh - 2 - (topic ? 1 : 0);
	int most = n - rows > 0 ? n - rows : 0;
	if (t->help_scroll > most)
		t->help_scroll = most;
	int first = t->help_scroll;
	for (int k = 0; k < rows && first + k < n; k++)
		cvt_grid_text(g, x + 2, y + 1 + (topic ? 1 : 0) + k, inner, lines[first + k],
			      CVT_COLOR_DEFAULT, 0);
	char foot[96];
	if (most)
		snprintf(foot, sizeof foot, " %d-%d of %d: Up/Down PgUp/PgDn, other keys close ",
			 first + 1, first + rows < n ? first + rows : n, n);
	else
		snprintf(foot, sizeof foot, " any key closes ");
	cvt_grid_text(g, x + 2, y + bh - 1, inner, foot, CVT_COLOR_TITLE, 0);
}

/* ---- event log overlay ---- */

/* Draws the log; clamps t->log_scroll to what can be scrolled. */
static void log_overlay(struct cvt_tui *t)
{
	struct cvt_grid *g = &t->grid;
	int bw = g->w - 4, bh = g->h - 2;
	int x = 2, y = 1, inner = bw - 4;
	box(g, x, y, bw, bh, t->braille);
	char title[96];
	snprintf(title, sizeof title, " event log: %zu entries ", t->nevents);
	cvt_grid_text(g, x + 2, y, inner, title, CVT_COLOR_TITLE, CVT_ATTR_BOLD);
	int rows = bh - 2;
	if (!t->nevents) {
		cvt_grid_text(g, x + 2, y + 1, inner, "nothing has happened yet", CVT_COLOR_LABEL, 0);
	} else {
		/* the newest at the bottom, long entries wrapped under their text;
		 * scrolling goes back in time one entry at a time */
		static char lines[8][256];
		long last = (long)t->nevents - 1 - t->log_scroll;
		long first = last;
		int used = 0;
		for (; first >= 0; first--) {
			int n = tui_wrap(t->events[first].text, inner - 25, lines, 8);
			if (used + n > rows)
				break;
			used += n;
		}
		first++;
		/* at the oldest entry: fill the box down to the newest that fits */
		while (first == 0 && last + 1 < (long)t->nevents) {
			int n = tui_wrap(t->events[last + 1].text, inner - 25, lines, 8);
			if (used + n > rows)
				break;
			used += n;
			last++;
		}
		t->log_scroll = (int)((long)t->nevents - 1 - last);
		if (t->log_scroll > 0) {
			char more[64];
			snprintf(more, sizeof more, " %d newer below ", t->log_scroll);
			cvt_grid_text(g, x + bw - 2 - (int)strlen(more), y, (int)strlen(more), more,
				      CVT_COLOR_TITLE, 0);
		}
		int row = y + 1;
		for (long k = first; k <= last; k++) {
			const struct tui_event *e = &t->events[k];
			char head[64];
			snprintf(head, sizeof head, "%10.3f s  %-10s ", e->t, e->source);
			cvt_grid_text(g, x + 2, row, inner, head, CVT_COLOR_LABEL, 0);
			int n = tui_wrap(e->text, inner - 25, lines, 8);
			for (int j = 0; j < n; j++)
				cvt_grid_text(g, x + 2 + 25, row++, inner - 25, lines[j],
					      e->mark ? CVT_COLOR_VALUE : CVT_COLOR_DEFAULT, 0);
		}
	}
	cvt_grid_text(g, x + 2, y + bh - 1, inner,
		      " Up/Down PgUp/PgDn Home/End scroll, any other key closes ", CVT_COLOR_TITLE, 0);
}

/* ---- word wrap ---- */

int tui_wrap(const char *text, int width, char (*lines)[256], int max)
{
	int n = 0;
	if (width < 1)
		width = 1;
	if (width > 255)
		width = 255;
	const char *s = text;
	while (*s && n < max) {
		/* one source line */
		const char *e = strchr(s, '\n');
		const char *end = e ? e : s + strlen(s);
		for (;;) {
			while (s < end && *s == ' ')
				s++;
			/* the longest run of whole words within width characters */
			const char *p = s, *cut = NULL;
			int cols = 0;
			while (p < end && cols < width) {
				p++;
				while (p < end && ((unsigned char)*p & 0xc0) == 0x80)
					p++;
				cols++;
				if (p == end || *p == ' ')
					cut = p;
			}
			if (p == end)
				cut = end;
			else if (!cut)
				cut = p;     /* a word longer than the line: break it */
			size_t len = (size_t)(cut - s);
			if (len > 255)
				len = 255;
			memcpy(lines[n], s, len);
			lines[n][len] = '\0';
			n++;
			s = cut;
			while (s < end && *s == ' ')
				s++;
			if (s >= end || n >= max)
				break;
		}
		s = e ? e + 1 : end;
		if (e && !*s && n < max)
			break;
	}
	return n;
}

void tui_draw(struct cvt_tui *t)
{
	struct cvt_grid *g = &t->grid;
	cvt_grid_clear(g);
	if (g->w < TUI_MIN_W || g->h < TUI_MIN_H) {
		too_small(t);
		return;
	}
	header(t);
	int y = status(t);
	static char rows[2][MSG_ROW];
	int extra = message_rows(t, rows) > 1; /* a long message takes a chart row */
	charts(t, y, g->h - 2 - extra - y);
	bottom(t);
	if (tui_mode_open(t, TUI_MODE_HELP))
		help_overlay(t);
	else if (tui_mode_open(t, TUI_MODE_LOG))
		log_overlay(t);
}
