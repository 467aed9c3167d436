#include "cvtbench/core/params.h"
#include "cvtbench/core/components.h"
#include "cvtbench/core/geometry.h"
#include "cvtbench/core/numfmt.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define PI 3.14159265358979323846
#define RPM (2.0 * PI / 60.0)
#define DEG (PI / 180.0)

static const char *const eta_mode_words[] = { "dissipative", "paper", NULL };
static const char *const bf_law_words[] = { "linear", "quadratic", NULL };
static const char *const engine_words[] = { "power", "torque", "off", "curve", NULL };
static const char *const ratio_law_words[] = { "schedule", "forces", NULL };
static const char *const start_words[] = { "rolling", "standstill", NULL };
static const char *const load_words[] = { "smooth", "rough", "irregular", NULL };
static const char *const off_on_words[] = { "off", "on", NULL };

#define REAL CVT_PARAM_REAL_ROW
#define WORD(n, field, words, d, nw, h) CVT_PARAM_WORD_ROW(n, field, words, d, nw, CVT_PARAM_LIVE, 0, h)
#define FIXED_WORD CVT_PARAM_WORD_ROW

/*
 * Ranges are what the model and the solver can take, not what is typical:
 * the inertias span the analytic limit (Jf = 1e9), the run length a day and
 * more. The ratio range keeps both pulley radii well away from zero.
 */
static const struct cvt_param_info head[] = {
	REAL("Jf", Jf, "kg*m^2", 1, 0.7, 1e-4, 1e9, 0, "flywheel + primary pulley inertia"),
	REAL("Jv", Jv, "kg*m^2", 1, 7.5, 1e-3, 1e6, 0, "vehicle inertia reflected to the wheel"),
	REAL("kt", kt, "N*m/rad", 1, 320, 1, 1e6, 0, "torsional stiffness, secondary pulley to wheel"),
	REAL("ct", ct, "N*m*s/rad", 1, 5, 0, 1e4, 0, "torsional damping (study: 5..20)"),
	REAL("eta", eta, "-", 1, 0.75, 1e-6, 1, 0, "CVT efficiency"),
	WORD("eta_mode", eta_mode, eta_mode_words, CVT_ETA_DISSIPATIVE, 2,
	     "dissipative: the CVT always loses (1-eta) of the power; paper: eq. [8] literally"),
	REAL("bf", bf, "N*m*s/rad", 1, 0.001, 0, 10, 0, "flywheel loss coefficient"),
	WORD("bf_law", bf_law, bf_law_words, CVT_BF_LINEAR, 2,
	     "flywheel loss law: linear bf*wf [1] or quadratic bf*wf*|wf| [9]"),
	FIXED_WORD("engine", engine, engine_words, CVT_ENGINE_POWER, 4, CVT_PARAM_PARTS, 1u << CVT_ENGINE_CURVE,
	     "engine: constant power, constant torque, off, or the full-load curve of engine_curve with a throttle"),
	REAL("Pmax", Pmax, "W", 1, 2200, 0, 1e6, 0, "engine power (engine=power)"),
	REAL("Tmax", Tmax, "N*m", 1, 11, 0, 1e4, 0, "engine torque (engine=torque)"),
	REAL("n_idle", w_idle, "rpm", RPM, 500, 10, 20000, 0, "speed below which the power engine's torque stops rising; the curve engine's governed idle"),
	REAL("n0", w0, "rpm", RPM, 2000, 0, 20000, 0, "initial primary speed"),
	REAL("mass", mass, "kg", 1, 225, 1, 1e5, 0, "scooter + rider mass"),
	CVT_PARAM_REAL_FIXED_ROW("rw", rw, "m", 1, 0.175, 0.01, 2, 0, "wheel radius"),
	REAL("cd", cd, "-", 1, 0.26, 0, 5, 0, "drag coefficient"),
	REAL("rho", rho, "kg/m^3", 1, 1.2, 0, 10, 0, "air density"),
	REAL("area", area, "m^2", 1, 0.6, 0, 20, 0, "frontal area"),
	REAL("crr", crr, "-", 1, 0.015, 0, 1, 0, "rolling resistance coefficient"),
	REAL("grade", grade, "%", 0.01, 0, -50, 50, 0, "road grade, rise over run (positive uphill)"),
	WORD("load", load, load_words, CVT_LOAD_SMOOTH, 3,
	     "road load case: smooth (1), rough (2), irregular (3)"),
	REAL("rough_amp", rough_amp, "-", 1, 0.5, 0, 5, 0, "rough road: amplitude of the rolling-resistance modulation"),
	/* 1 + rough_amp n(x) (doc/MODEL.md "Engine, flywheel and road") dips below zero (n reaches -3.9): the
	 * road would push the scooter. on floors it at zero, off is literal. */
	WORD("rough_clip", rough_clip, off_on_words, 1, 2,
	     "rough road: on floors the multiplier at 0 (rolling resistance never pushes); off follows the study literally"),
	REAL("bump_height", bump_height, "-", 1, 8, 0, 100, 0, "irregular road: bump peak as a multiple of rolling resistance"),
	REAL("seed", seed, "-", 1, 0, 0, 1e9, CVT_PARAM_INTEGER, "road seed: same seed, same road"),
	CVT_PARAM_REAL_FIXED_ROW("a", a, "m", 1, 0.275, 0.01, 10, CVT_PARAM_CROSS, "pulley centre distance"),
	CVT_PARAM_REAL_FIXED_ROW("L", L, "m", 1, 0.8954, 0.02, 50, CVT_PARAM_CROSS, "belt pitch length"),
	CVT_PARAM_REAL_FIXED_ROW("alpha", alpha, "deg", DEG, 11, 1, 45, 0, "half angle of the pulley groove"),
	REAL("rate", rate, "1/s", 1, 0.05625, 1e-6, 100, 0, "rate of speed ratio: |di/dt| while the ratio moves"),
	REAL("ratio0", ratio0, "-", 1, 0.1, 0.05, 2, CVT_PARAM_CROSS, "initial speed ratio i = rp/rs"),
	REAL("ratio_min", ratio_min, "-", 1, 0.1, 0.05, 2, CVT_PARAM_CROSS, "target of decelerate"),
	REAL("ratio_max", ratio_max, "-", 1, 1.0, 0.05, 2, CVT_PARAM_CROSS, "target of accelerate"),
	REAL("t_end", t_end, "s", 1, 21, 1e-6, 1e7, 0, "run length (headless runs)"),
	REAL("rtol", rtol, "-", 1, 1e-8, 1e-12, 1e-3, 0, "integrator relative tolerance"),
	/* the mechanical CVT (doc/MODEL.md "Mechanical CVT parameters",
	 * doc/VARIATOR-calibration.md) */
	FIXED_WORD("ratio_law", ratio_law, ratio_law_words, CVT_LAW_SCHEDULE, 2, CVT_PARAM_PARTS, 0,
	     "schedule: the ratio follows commands at the rate; forces: rollers, contra spring and torque cam move it"),
	REAL("final_drive", final_drive, "-", 1, 1, 0.1, 100, 0, "reduction from the secondary (clutch bell) to the wheel"),
	FIXED_WORD("start", start, start_words, CVT_START_ROLLING, 2, CVT_PARAM_START_ONLY, 0,
	     "rolling: drive line moving at n0, the clutch locked where it can carry the torque; standstill: at rest, engine at idle, clutch open (needs a clutch: shoe or primary)"),
};


#define MAX_PARAMS 128

/* The one table, made once from its parts (cvt_param_table). */
static struct cvt_param_info table[MAX_PARAMS];
static size_t nparams;

void cvt_param_relocate(struct cvt_param_info *pi, int first)
{
	if (!(pi->flags & CVT_PARAM_OWN))
		return;
	pi->offset = offsetof(struct cvt_params, own) + ((size_t)first + pi->offset) * sizeof(double);
	pi->flags &= ~CVT_PARAM_OWN;
}

/* rows of one part; first: the place of its own parameters (model.c
 * gives each shipped component the same) */
static void add_rows(const struct cvt_param_info *rows, size_t n, int first)
{
	/* a unit test checks that every row made it (MAX_PARAMS is ample) */
	for (size_t k = 0; k < n && nparams < MAX_PARAMS; k++) {
		table[nparams] = rows[k];
		cvt_param_relocate(&table[nparams++], first);
	}
}

static void assemble(void)
{
	if (nparams)
		return;
	int ncomp, own = 0;
	const struct cvt_component *const *comp = cvt_components_shipped(&ncomp);
	add_rows(head, sizeof head / sizeof head[0], 0);
	for (int k = 0; k < ncomp; k++) {
		add_rows(comp[k]->params, (size_t)comp[k]->nparams, own);
		own += cvt_component_own_params(comp[k]);
	}
}

/* the table's length, made first */
static size_t table_length(void)
{
	assemble();
	return nparams;
}

const struct cvt_param_info *cvt_param_table(size_t *n)
{
	assemble();
	if (n)
		*n = nparams;
	return table;
}

const struct cvt_param_info *cvt_param_find(const char *name)
{
	for (size_t k = 0, n = table_length(); k < n; k++)
		if (!strcmp(table[k].name, name))
			return &table[k];
	return NULL;
}

/* Damerau-style distance (adjacent swaps cost 1), case-insensitive. */
static size_t edit_distance(const char *a, const char *b)
{
	size_t la = strlen(a), lb = strlen(b);
	if (la > 63 || lb > 63)
		return (size_t)-1;
	size_t d[64][64];
	for (size_t i = 0; i <= la; i++)
		d[i][0] = i;
	for (size_t j = 0; j <= lb; j++)
		d[0][j] = j;
	for (size_t i = 1; i <= la; i++) {
		for (size_t j = 1; j <= lb; j++) {
			int ca = a[i - 1] | 0x20, cb = b[j - 1] | 0x20;
			size_t best = d[i - 1][j - 1] + (ca != cb);
			if (d[i - 1][j] + 1 < best)
				best = d[i - 1][j] + 1;
			if (d[i][j - 1] + 1 < best)
				best = d[i][j - 1] + 1;
			if (i > 1 && j > 1 && ca == (b[j - 2] | 0x20) && (a[i - 2] | 0x20) == cb &&
			    d[i - 2][j - 2] + 1 < best)
				best = d[i - 2][j - 2] + 1;
			d[i][j] = best;
		}
	}
	return d[la][lb];
}

const char *cvt_suggest(const char *word, const char *const *names)
{
	const char *best = NULL;
	size_t best_d = (size_t)-1, len = strlen(word);
	for (; *names; names++) {
		size_t d = edit_distance(word, *names);
		/* a prefix of a longer name ("rat" for "ratio0") is a likely typo too */
		if (d > 0 && len >= 2 && !strncmp(*names, word, len) && d > 1)
			d = 1 + (d > 3);
		if (d < best_d) {
			best_d = d;
			best = *names;
		}
	}
	/* allow one edit for short words, up to a third of the word for long ones */
	size_t limit = len <= 4 ? 1 : (len + 2) / 3;
	return best_d <= limit ? best : NULL;
}

const char *cvt_param_suggest(const char *name)
{
	static const char *names[MAX_PARAMS + 1];
	if (!names[0])
		for (size_t k = 0, n = table_length(); k < n; k++)
			names[k] = table[k].name;
	return cvt_suggest(name, names);
}

static double *real_field(struct cvt_params *p, const struct cvt_param_info *pi)
{
	return (double *)((char *)p + pi->offset);
}

static int *word_field(struct cvt_params *p, const struct cvt_param_info *pi)
{
	return (int *)((char *)p + pi->offset);
}

void cvt_params_default(struct cvt_params *p)
{
	memset(p, 0, sizeof *p);
	for (size_t k = 0, n = table_length(); k < n; k++) {
		if (table[k].kind == CVT_PARAM_WORD)
			*word_field(p, &table[k]) = (int)table[k].def;
		else
			*real_field(p, &table[k]) = table[k].def * table[k].to_si;
	}
}

double cvt_param_get(const struct cvt_params *p, const struct cvt_param_info *pi)
{
	struct cvt_params *q = (struct cvt_params *)p;
	if (pi->kind == CVT_PARAM_WORD)
		return *word_field(q, pi);
	return *real_field(q, pi) / pi->to_si;
}

const char *cvt_param_word(const struct cvt_params *p, const struct cvt_param_info *pi)
{
	if (pi->kind != CVT_PARAM_WORD)
		return NULL;
	return pi->words[*word_field((struct cvt_params *)p, pi)];
}

int cvt_parse_number(const char *text, double *out)
{
	char *end;
	if (!*text || strchr(" \t\n\r\f\v", *text))
		return -1;
	errno = 0;
	double v = strtod(text, &end);
	if (end == text || *end || !isfinite(v))
		return -1;
	/* strtod takes "nan", "inf" and hex floats; only decimal C syntax is meant */
	for (const char *c = text; c < end; c++)
		if (*c == 'x' || *c == 'X' || *c == 'n' || *c == 'N' || *c == 'i' || *c == 'I')
			return -1;
	*out = v;
	return 0;
}

static void word_list(const struct cvt_param_info *pi, const char *sep_last,
		      char *buf, size_t size)
{
	size_t used = 0;
	buf[0] = '\0';
	for (size_t k = 0; pi->words[k] && used < size; k++) {
		const char *sep = k == 0 ? "" : pi->words[k + 1] ? ", " : sep_last;
		int n = snprintf(buf + used, size - used, "%s%s", sep, pi->words[k]);
		if (n < 0)
			break;
		used += (size_t)n;
	}
	for (size_t k = 0; pi->aliases && pi->aliases[k] && pi->aliases[k + 1] && used < size; k += 2) {
		int n = snprintf(buf + used, size - used, " (%s = %s)", pi->aliases[k], pi->aliases[k + 1]);
		if (n < 0)
			break;
		used += (size_t)n;
	}
}

int cvt_param_parse(const struct cvt_param_info *pi, const char *text,
		    double *value, struct cvt_error *err)
{
	if (pi->kind == CVT_PARAM_WORD) {
		for (size_t k = 0; pi->words[k]; k++) {
			if (!strcmp(pi->words[k], text)) {
				*value = (double)k;
				return 0;
			}
		}
		for (size_t k = 0; pi->aliases && pi->aliases[k] && pi->aliases[k + 1]; k += 2)
			if (!strcmp(pi->aliases[k], text))
				return cvt_param_parse(pi, pi->aliases[k + 1], value, err);
		char list[256];
		word_list(pi, " or ", list, sizeof list);
		return cvt_error_set(err, "unknown %s '%s' (expected %s)", pi->name, text, list);
	}
	double v;
	if (cvt_parse_number(text, &v) == 0) {
		*value = v;
		return 0;
	}
	char *end;
	double any = strtod(text, &end);
	if (end != text && !*end && !isfinite(any))
		return cvt_error_set(err, "invalid value '%s' for %s: not a finite number", text, pi->name);
	return cvt_error_set(err, "invalid value '%s' for %s: not a number", text, pi->name);
}

void cvt_param_format(const struct cvt_param_info *pi, double value, char *buf, size_t size)
{
	if (pi->kind == CVT_PARAM_WORD) {
		int k = (int)value;
		snprintf(buf, size, "%s", k >= 0 && k <= (int)pi->max ? pi->words[k] : "?");
	} else {
		snprintf(buf, size, "%.10g", value);
	}
}

void cvt_param_format_range(const struct cvt_param_info *pi, char *buf, size_t size)
{
	if (pi->kind == CVT_PARAM_WORD) {
		word_list(pi, ", ", buf, size);
		return;
	}
	snprintf(buf, size, "%c%g, %g]", pi->flags & CVT_PARAM_OPEN_MIN ? '(' : '[', pi->min, pi->max);
}

int cvt_param_check(const struct cvt_param_info *pi, double value, struct cvt_error *err)
{
	char range[256], shown[64];
	int below = (pi->flags & CVT_PARAM_OPEN_MIN) ? !(value > pi->min) : !(value >= pi->min);
	int good = isfinite(value) &&
		   (pi->kind == CVT_PARAM_WORD ? value == floor(value) && value >= 0 && value <= pi->max :
		    !below && value <= pi->max && (!(pi->flags & CVT_PARAM_INTEGER) || value == floor(value)));
	if (good) /* every run validates every parameter: the messages are made only for a failure */
		return 0;
	cvt_param_format_range(pi, range, sizeof range);
	cvt_num_format(value, shown, sizeof shown);
	if (!isfinite(value))
		return cvt_error_set(err, "invalid value '%s' for %s: not a finite number", shown, pi->name);
	if (pi->kind == CVT_PARAM_WORD) {
		if (value != floor(value) || value < 0 || value > pi->max)
			return cvt_error_set(err, "invalid %s index %s (expected one of %s)", pi->name, shown, range);
		return 0;
	}
	if (below || !(value <= pi->max)) {
		return cvt_error_set(err, "%s = %s is out of range: allowed %s%s%s", pi->name, shown, range,
				     strcmp(pi->unit, "-") ? " " : "", strcmp(pi->unit, "-") ? pi->unit : "");
	}
	if ((pi->flags & CVT_PARAM_INTEGER) && value != floor(value))
		return cvt_error_set(err, "%s = %s must be a whole number", pi->name, shown);
	return 0;
}

int cvt_param_set(struct cvt_params *p, const struct cvt_param_info *pi, double value,
		  struct cvt_error *err)
{
	if (cvt_param_check(pi, value, err))
		return -1;
	if (pi->kind == CVT_PARAM_WORD)
		*word_field(p, pi) = (int)value;
	else
		*real_field(p, pi) = value * pi->to_si;
	return 0;
}

int cvt_param_assign(struct cvt_params *p, const char *assignment, struct cvt_error *err)
{
	const char *eq = strchr(assignment, '=');
	char name[64];
	if (!eq || eq == assignment)
		return cvt_error_set(err, "expected NAME=VALUE, got '%s'", assignment);
	size_t len = (size_t)(eq - assignment);
	if (len >= sizeof name)
		return cvt_error_set(err, "unknown parameter '%.*s'", (int)len, assignment);
	memcpy(name, assignment, len);
	name[len] = '\0';
	const struct cvt_param_info *pi = cvt_param_find(name);
	if (!pi) {
		const char *s = cvt_param_suggest(name);
		if (s)
			return cvt_error_set(err, "unknown parameter '%s' (did you mean '%s'?)", name, s);
		return cvt_error_set(err, "unknown parameter '%s' (see 'cvtbench params')", name);
	}
	double v;
	if (cvt_param_parse(pi, eq + 1, &v, err) || cvt_param_set(p, pi, v, err))
		return -1;
	return 0;
}

void cvt_params_throttle_spec(const struct cvt_params *p, struct cvt_throttle_spec *t)
{
	t->throttle = p->throttle;
	t->w_idle = p->w_idle;
	t->k_gov = p->k_gov;
	t->drag = p->drag.n >= 2 ? &p->drag : NULL;
}

/* the points of one curve command, as given and built (drag: engine_drag) */
static int set_points(struct cvt_params *p, int drag, const double *rpm, const double *nm, int n,
		      struct cvt_error *err)
{
	double w[CVT_ENGINE_CURVE_MAX];
	struct cvt_engine_curve c;
	for (int k = 0; k < n && k < CVT_ENGINE_CURVE_MAX; k++)
		w[k] = rpm[k] * RPM;
	if (drag ? cvt_engine_drag_init(&c, w, nm, n, err) : cvt_engine_curve_init(&c, w, nm, n, p->w_cut_band, err))
		return -1;
	*(drag ? &p->drag : &p->curve) = c;
	memcpy(drag ? p->drag_rpm : p->curve_rpm, rpm, (size_t)n * sizeof *rpm);
	memcpy(drag ? p->drag_nm : p->curve_nm, nm, (size_t)n * sizeof *nm);
	return 0;
}

int cvt_params_set_curve(struct cvt_params *p, const double *rpm, const double *nm, int n,
			 struct cvt_error *err)
{
	return set_points(p, 0, rpm, nm, n, err);
}

int cvt_params_set_drag(struct cvt_params *p, const double *rpm, const double *nm, int n,
			struct cvt_error *err)
{
	return set_points(p, 1, rpm, nm, n, err);
}

static const struct cvt_points_info points_info[CVT_POINTS_N] = {
	[CVT_POINTS_CURVE] = { "engine_curve", "RPM:NM", "speed", "torque" },
	[CVT_POINTS_DRAG] = { "engine_drag", "RPM:NM", "speed", "torque" },
	[CVT_POINTS_RAMP] = { "ramp_profile", "XP_MM:RR_MM", "travel", "roller radius" },
	[CVT_POINTS_FLY_RAMP] = { "fly_ramp", "R_MM:H_MM", "radius", "height" },
	[CVT_POINTS_HELIX] = { "helix_profile", "XS_MM:DEG", "travel", "helix angle" },
};

const struct cvt_points_info *cvt_points_info(enum cvt_points_kind k)
{
	return k >= 0 && k < CVT_POINTS_N ? &points_info[k] : NULL;
}

int cvt_points_kind_of(const char *name)
{
	for (int k = 0; k < CVT_POINTS_N; k++)
		if (!strcmp(points_info[k].command, name))
			return k;
	return -1;
}

int cvt_points_parse(enum cvt_points_kind k, const char *token, double *x, double *y,
		     struct cvt_error *err)
{
	const struct cvt_points_info *pi = &points_info[k];
	if (cvt_pchip_parse_pair(token, pi->form, pi->xname, pi->yname, x, y, err))
		return -1;
	if (k == CVT_POINTS_CURVE || k == CVT_POINTS_DRAG) {
		/* cvt_engine_curve_parse_point's rules */
		if (*x < 0)
			return cvt_error_set(err, "speed %g rpm must not be negative", *x);
		if (*y < 0)
			return cvt_error_set(err, "torque %g N*m must not be negative", *y);
	}
	return 0;
}

/* a profile's table in SI (doc/MODEL.md "Ramp, flyweight and helix profiles") */
static int set_profile(struct cvt_params *p, enum cvt_points_kind k, const double *x, const double *y, int n,
		       struct cvt_error *err)
{
	const char *what = points_info[k].command;
	double xs[CVT_PCHIP_MAX], ys[CVT_PCHIP_MAX];
	double ysi = k == CVT_POINTS_HELIX ? DEG : 1e-3;
	for (int j = 0; j < n && j < CVT_PCHIP_MAX; j++) {
		xs[j] = x[j] * 1e-3;
		ys[j] = y[j] * ysi;
		if (j > 0 && !(x[j] > x[j - 1]))
			return cvt_error_set(err, "%s point %d: %s %g mm must be above the previous point's %g mm", what,
					     j + 1, points_info[k].xname, x[j], x[j - 1]);
		if (k == CVT_POINTS_RAMP && !(y[j] > 0))
			return cvt_error_set(err, "%s point %d: roller radius %g mm must be positive", what, j + 1, y[j]);
		if (k == CVT_POINTS_RAMP && j > 0 && !(y[j] > y[j - 1]))
			return cvt_error_set(err, "%s point %d: roller radius %g mm must be above the previous "
					     "point's %g mm (a roller moves out as the sheave closes)", what, j + 1,
					     y[j], y[j - 1]);
		if (k == CVT_POINTS_FLY_RAMP && !(x[j] >= 0))
			return cvt_error_set(err, "%s point %d: radius %g mm must not be negative", what, j + 1, x[j]);
		if (k == CVT_POINTS_HELIX && !(y[j] > 0 && y[j] < 90))
			return cvt_error_set(err, "%s point %d: helix angle %g deg must lie in (0, 90)", what, j + 1,
					     y[j]);
	}
	struct cvt_pchip t;
	if (cvt_pchip_init(&t, xs, ys, n, what, err))
		return -1;
	struct cvt_points *given = k == CVT_POINTS_RAMP ? &p->ramp_given :
				   k == CVT_POINTS_FLY_RAMP ? &p->fly_ramp_given : &p->helix_given;
	*(k == CVT_POINTS_RAMP ? &p->ramp_profile : k == CVT_POINTS_FLY_RAMP ? &p->fly_ramp : &p->helix) = t;
	given->n = n;
	memcpy(given->x, x, (size_t)n * sizeof *x);
	memcpy(given->y, y, (size_t)n * sizeof *y);
	return 0;
}

int cvt_params_set_points(struct cvt_params *p, enum cvt_points_kind k, const double *x,
			  const double *y, int n, struct cvt_error *err)
{
	switch (k) {
	case CVT_POINTS_CURVE: return set_points(p, 0, x, y, n, err);
	case CVT_POINTS_DRAG: return set_points(p, 1, x, y, n, err);
	case CVT_POINTS_RAMP:
	case CVT_POINTS_FLY_RAMP:
	case CVT_POINTS_HELIX: return set_profile(p, k, x, y, n, err);
	default: return cvt_error_set(err, "internal error: no such table");
	}
}

int cvt_params_points(const struct cvt_params *p, enum cvt_points_kind k, const double **x,
		      const double **y)
{
	const struct cvt_points *g;
	switch (k) {
	case CVT_POINTS_CURVE: *x = p->curve_rpm; *y = p->curve_nm; return p->curve.n;
	case CVT_POINTS_DRAG: *x = p->drag_rpm; *y = p->drag_nm; return p->drag.n;
	case CVT_POINTS_RAMP: g = &p->ramp_given; break;
	case CVT_POINTS_FLY_RAMP: g = &p->fly_ramp_given; break;
	case CVT_POINTS_HELIX: g = &p->helix_given; break;
	default: return 0;
	}
	*x = g->x;
	*y = g->y;
	return g->n;
}

void cvt_params_copy_points(struct cvt_params *q, const struct cvt_params *src, enum cvt_points_kind k)
{
	switch (k) {
	case CVT_POINTS_CURVE:
		memcpy(q->curve_rpm, src->curve_rpm, sizeof q->curve_rpm);
		memcpy(q->curve_nm, src->curve_nm, sizeof q->curve_nm);
		q->curve = src->curve;
		break;
	case CVT_POINTS_DRAG:
		memcpy(q->drag_rpm, src->drag_rpm, sizeof q->drag_rpm);
		memcpy(q->drag_nm, src->drag_nm, sizeof q->drag_nm);
		q->drag = src->drag;
		break;
	case CVT_POINTS_RAMP:
		q->ramp_given = src->ramp_given;
		q->ramp_profile = src->ramp_profile;
		break;
	case CVT_POINTS_FLY_RAMP:
		q->fly_ramp_given = src->fly_ramp_given;
		q->fly_ramp = src->fly_ramp;
		break;
	case CVT_POINTS_HELIX:
		q->helix_given = src->helix_given;
		q->helix = src->helix;
		break;
	default:
		break;
	}
}

/* Whether the value a -> b of row pi is a change its structure sees. */
static int structural_differs(const struct cvt_param_info *pi, double a, double b)
{
	if (a == b)
		return 0;
	unsigned words = pi->structural_words;
	if (!words)
		return 1;
	if (pi->kind == CVT_PARAM_REAL)
		return (a == 0) != (b == 0);
	return ((words >> (int)a) & 1u) || ((words >> (int)b) & 1u);
}

enum cvt_param_structure cvt_params_structure_change(const struct cvt_params *now,
						     const struct cvt_params *next,
						     const struct cvt_param_info **row)
{
	enum cvt_param_structure worst = CVT_PARAM_LIVE;
	if (row)
		*row = NULL;
	for (size_t k = 0, n = table_length(); k < n; k++) {
		const struct cvt_param_info *pi = &table[k];
		if (pi->structural > worst &&
		    structural_differs(pi, cvt_param_get(now, pi), cvt_param_get(next, pi))) {
			worst = pi->structural;
			if (row)
				*row = pi;
		}
	}
	return worst;
}

int cvt_params_check_started(const struct cvt_params *now, const struct cvt_params *next,
			     const char *what, struct cvt_error *err)
{
	const struct cvt_param_info *pi;
	enum cvt_param_structure s = cvt_params_structure_change(now, next, &pi);
	if (s == CVT_PARAM_LIVE)
		return 0;
	char named[96];
	if (!what) {
		char value[48];
		cvt_param_format(pi, cvt_param_get(next, pi), value, sizeof value);
		snprintf(named, sizeof named, "%s = %s", pi->name, value);
		what = named;
	}
	return cvt_error_set(err, "%s: cannot change after the run has started (%s); set it before "
			     "the run, or restart", what,
			     s == CVT_PARAM_PARTS ? "it decides the model's parts" :
			     pi->kind == CVT_PARAM_REAL ? "it fixes a kinematic constraint: the wheel's speed or the "
			     "belt's radii would jump, doc/MODEL.md \"Mid-run changes\"" : "it is fixed at the start");
}

int cvt_params_mechanical(const struct cvt_params *p)
{
	return p->clutch || p->ratio_law == CVT_LAW_FORCES || p->engine == CVT_ENGINE_CURVE || p->belt_check;
}

int cvt_params_variator(const struct cvt_params *p)
{
	return p->ratio_law == CVT_LAW_FORCES || p->belt_check;
}

/* The mechanical CVT's cross-constraints (doc/MODEL.md "Mechanical CVT parameters"). */
static int validate_variator(const struct cvt_params *p, int at_start, struct cvt_error *err)
{
	if (p->start == CVT_START_STANDSTILL && !p->clutch)
		return cvt_error_set(err, "start = standstill needs clutch = shoe (or on) or primary (without a "
				     "clutch the drive line would take the engine's speed at once)");
	if (p->clutch != CVT_CLUTCH_PRIMARY && cvt_belt_gap(p) > 0)
		return cvt_error_set(err, "belt_gap = %s mm needs clutch = primary (without it the belt is "
				     "clamped from the start)", cvt_num(cvt_belt_gap(p) * 1e3).s);
	if (p->engine == CVT_ENGINE_CURVE && p->curve.n < 2)
		return cvt_error_set(err, "engine = curve needs a full-load curve: give it with "
				     "`engine_curve RPM:NM RPM:NM ...`");
	/* the curve gives no torque from its cut-off up (doc/MODEL.md "Engine
	 * curve and throttle"): an idle there could never be held */
	if (p->engine == CVT_ENGINE_CURVE && p->curve.n >= 2 &&
	    !(p->w_idle < p->curve.w[p->curve.n - 1] + p->w_cut_band)) {
		double last = p->curve.w[p->curve.n - 1] / RPM, band = p->w_cut_band / RPM;
		/* %g: the rpm values went through rad/s and back */
		return cvt_error_set(err, "n_idle = %g rpm is at or above the engine curve's cut-off, %g rpm "
				     "(its last point, %g rpm, + n_cut_band, %g rpm), where the engine gives no "
				     "torque: the idle could never be held", p->w_idle / RPM, last + band, last, band);
	}
	/* at the start, a curve nothing uses is a mistake worth naming; later
	 * (a curve typed at the prompt of a running workbench) it waits */
	if (at_start && p->engine != CVT_ENGINE_CURVE && p->curve.n > 0)
		return cvt_error_set(err, "engine_curve is given but engine = %s: the curve needs "
				     "`set engine curve`", cvt_param_word(p, cvt_param_find("engine")));
	if (at_start && p->engine != CVT_ENGINE_CURVE && p->drag.n > 0)
		return cvt_error_set(err, "engine_drag is given but engine = %s: the motoring torque "
				     "needs `set engine curve`", cvt_param_word(p, cvt_param_find("engine")));
	if (at_start && p->engine != CVT_ENGINE_CURVE && p->w_gov > 0)
		return cvt_error_set(err, "gov_rpm = %s but engine = %s: the speed governor needs "
				     "`set engine curve` (or gov_rpm = 0)", cvt_num(p->w_gov / RPM).s,
				     cvt_param_word(p, cvt_param_find("engine")));
	/* below n_idle the two governors would fight: the speed governor
	 * closes what the idle one opens */
	if (p->w_gov > 0 && !(p->w_gov * (1 - p->gov_droop) > p->w_idle))
		return cvt_error_set(err, "gov_rpm = %s with gov_droop = %s: the speed governor's "
				     "full-open speed gov_rpm (1 - gov_droop) must be above n_idle = %s rpm",
				     cvt_num(p->w_gov / RPM).s, cvt_num(p->gov_droop).s, cvt_num(p->w_idle / RPM).s);
	/* a profile for the other primary is a mistake worth naming
	 * (doc/MODEL.md "Ramp, flyweight and helix profiles") */
	if (at_start && p->primary == CVT_PRIMARY_FLYWEIGHT && p->ramp_profile.n > 0)
		return cvt_error_set(err, "ramp_profile is given but primary = flyweight: the rollers' ramp "
				     "needs `set primary rollers` (the flyweights roll on fly_ramp)");
	if (at_start && p->primary != CVT_PRIMARY_FLYWEIGHT && p->fly_ramp.n > 0)
		return cvt_error_set(err, "fly_ramp is given but primary = rollers: the flyweights' ramp "
				     "needs `set primary flyweight`");
	/* the components' own constraints (the clutch's), where present */
	int ncomp;
	const struct cvt_component *const *comp = cvt_components_shipped(&ncomp);
	for (int k = 0; k < ncomp; k++)
		if (comp[k]->check_params && (!comp[k]->present || comp[k]->present(p)) &&
		    comp[k]->check_params(p, cvt_component_param_base(comp[k]), err))
			return -1;
	if (cvt_params_variator(p)) {
		struct cvt_variator_spec vs;
		struct cvt_variator v;
		cvt_params_variator_spec(p, &vs);
		if (cvt_variator_init(&v, &vs, err))
			return cvt_error_prefix(err, "variator");
	}
	return 0;
}

static int validate(const struct cvt_params *p, int at_start, struct cvt_error *err)
{
	for (size_t k = 0, n = table_length(); k < n; k++)
		if (cvt_param_check(&table[k], cvt_param_get(p, &table[k]), err))
			return -1;
	if (p->ratio_min > p->ratio_max)
		return cvt_error_set(err, "ratio_min = %s exceeds ratio_max = %s", cvt_num(p->ratio_min).s,
				     cvt_num(p->ratio_max).s);
	if (at_start && (p->ratio0 < p->ratio_min || p->ratio0 > p->ratio_max))
		return cvt_error_set(err, "ratio0 = %s is outside [ratio_min, ratio_max] = [%s, %s]",
				     cvt_num(p->ratio0).s, cvt_num(p->ratio_min).s, cvt_num(p->ratio_max).s);
	if (!(p->L > 2 * p->a))
		return cvt_error_set(err, "belt length L = %s m must exceed twice the centre distance a = %s m",
				     cvt_num(p->L).s, cvt_num(p->a).s);
	/* the length is monotone in the ratio's reach: checking the ends suffices */
	struct cvt_geometry g;
	struct cvt_error why;
	if (cvt_geometry_solve(p->a, p->L, p->ratio_min, &g, &why) ||
	    cvt_geometry_solve(p->a, p->L, p->ratio_max, &g, &why))
		return cvt_error_set(err, "no belt geometry for ratios %s..%s with a = %s m, L = %s m: %s",
				     cvt_num(p->ratio_min).s, cvt_num(p->ratio_max).s, cvt_num(p->a).s,
				     cvt_num(p->L).s, why.msg);
	return validate_variator(p, at_start, err);
}

int cvt_params_validate(const struct cvt_params *p, struct cvt_error *err)
{
	return validate(p, 1, err);
}

int cvt_params_validate_running(const struct cvt_params *p, struct cvt_error *err)
{
	return validate(p, 0, err);
}

int cvt_params_check_ratio(const struct cvt_params *p, double ratio, struct cvt_error *err)
{
	if (!(ratio >= p->ratio_min && ratio <= p->ratio_max))
		return cvt_error_set(err, "ratio %s is out of range: allowed [ratio_min, ratio_max] = [%s, %s]",
				     cvt_num(ratio).s, cvt_num(p->ratio_min).s, cvt_num(p->ratio_max).s);
	return 0;
}

int cvt_parse_range(const char *text, double *from, double *to, double *step, long *count,
		    struct cvt_error *err)
{
	char buf[256];
	if (strlen(text) >= sizeof buf)
		return cvt_error_set(err, "range '%.40s...' is too long", text);
	strcpy(buf, text);
	char *a = buf, *b = strchr(a, ':'), *c = b ? strchr(b + 1, ':') : NULL;
	if (!b || !c)
		return cvt_error_set(err, "range '%s' must be FROM:TO:STEP", text);
	*b++ = '\0';
	*c++ = '\0';
	if (cvt_parse_number(a, from) || cvt_parse_number(b, to) || cvt_parse_number(c, step))
		return cvt_error_set(err, "range '%s' must be FROM:TO:STEP with finite numbers", text);
	if (!(*step > 0))
		return cvt_error_set(err, "range '%s': STEP must be positive", text);
	if (*from > *to)
		return cvt_error_set(err, "range '%s': FROM must not exceed TO", text);
	double n = floor((*to - *from) / *step + 1e-9) + 1;
	if (n > 1e7)
		return cvt_error_set(err, "range '%s' has more than 10000000 points", text);
	*count = (long)n;
	return 0;
}

double cvt_range_value(double from, double step, long k)
{
	char buf[64];
	snprintf(buf, sizeof buf, "%.12g", from + (double)k * step);
	return strtod(buf, NULL);
}
