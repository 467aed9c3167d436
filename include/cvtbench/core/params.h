/*
 * The one parameter table (doc/MODEL.md "Parameters", "Mechanical CVT
 * parameters").
 *
 * Each row names a field of struct cvt_params, its unit at the edges, the
 * factor from that unit to SI, default, allowed range and help text. The
 * table drives validation, `set`, completion, `cvtbench params` and the man
 * page: adding a parameter is adding one row (and the field).
 *
 * Values cross the API in *user units* (rpm, deg, %) and are stored in SI.
 */
#ifndef CVTBENCH_PARAMS_H
#define CVTBENCH_PARAMS_H

#include <stddef.h>
#include "cvtbench/core/error.h"
#include "cvtbench/core/engine_curve.h"
#include "cvtbench/core/variator.h"
#include "cvtbench/core/clutch.h"

enum cvt_eta_mode { CVT_ETA_DISSIPATIVE, CVT_ETA_PAPER };
enum cvt_bf_law { CVT_BF_LINEAR, CVT_BF_QUADRATIC };
enum cvt_engine { CVT_ENGINE_POWER, CVT_ENGINE_TORQUE, CVT_ENGINE_OFF, CVT_ENGINE_CURVE };
enum cvt_ratio_law_kind { CVT_LAW_SCHEDULE, CVT_LAW_FORCES };
enum cvt_start { CVT_START_ROLLING, CVT_START_STANDSTILL };
enum cvt_load { CVT_LOAD_SMOOTH, CVT_LOAD_ROUGH, CVT_LOAD_IRREGULAR };

#define CVT_MAX_OWN_PARAMS 48

/* A table's points as a command gave them, in its user units. */
struct cvt_points {
	int n;
	double x[CVT_PCHIP_MAX], y[CVT_PCHIP_MAX];
};  /* own parameters of one model's components */

/* All SI. Word-valued parameters are ints holding the enum above. */
struct cvt_params {
	double Jf, Jv, kt, ct, eta;
	int eta_mode;
	double bf;
	int bf_law;
	int engine;
	double Pmax, Tmax, w_idle; /* w_idle in rad/s */
	double w0;                 /* initial primary speed, rad/s */
	double mass, rw, cd, rho, area, crr;
	double grade;              /* rise over run (0.05 for 5 %) */
	int load;
	double rough_amp;
	int rough_clip;            /* 1: rolling resistance never negative */
	double bump_height, seed;
	double a, L, alpha;        /* alpha in rad */
	double rate, ratio0, ratio_min, ratio_max;
	double t_end, rtol;
	/* the mechanical CVT (doc/MODEL.md "The mechanical CVT"); the defaults
	 * leave the study as it is */
	int ratio_law;             /* enum cvt_ratio_law_kind */
	double final_drive;
	int start;                 /* enum cvt_start */
	double throttle, w_cut_band, k_gov;
	/* the speed governor (doc/MODEL.md "Speed governor"): its set speed
	 * (rad/s; 0: none), droop (fraction) and lag (s) */
	double w_gov, gov_droop, gov_tau;
	/* the variator's other parameters are the forces component's own
	 * (comp_forces.c: cvt_params_variator_spec gathers them) */
	int clutch;                /* its other parameters are its own (comp_clutch.c) */
	int belt_slip;             /* clutch shoe: the belt slips on the primary too (comp_clutch.c) */
	int belt_check;
	/* `engine_curve RPM:NM ...` (n = 0: none given): the points as given
	 * (what `save` writes back), and the curve built from them in SI (its
	 * band is n_cut_band) */
	double curve_rpm[CVT_ENGINE_CURVE_MAX], curve_nm[CVT_ENGINE_CURVE_MAX];
	struct cvt_engine_curve curve;
	/* `engine_drag RPM:NM ...`, the motoring torque (doc/MODEL.md
	 * "Motoring torque and engine braking"; n = 0: none, T_mot = 0), kept
	 * the same way */
	double drag_rpm[CVT_ENGINE_CURVE_MAX], drag_nm[CVT_ENGINE_CURVE_MAX];
	struct cvt_engine_curve drag;
	/* the variator's profiles (doc/MODEL.md "Ramp, flyweight and helix
	 * profiles"): the primary's kind and the flyweight arm, the secondary's
	 * torsion spring; the tables `ramp_profile`, `fly_ramp` and
	 * `helix_profile` as given (user units, what `save` writes back) and
	 * built in SI (n = 0: none) */
	int primary;               /* enum cvt_primary_kind */
	struct cvt_points ramp_given, fly_ramp_given, helix_given;
	struct cvt_pchip ramp_profile, fly_ramp, helix;
	/* the components' own parameters (CVT_PARAM_OWN), at their slots */
	double own[CVT_MAX_OWN_PARAMS];
};

enum cvt_param_kind { CVT_PARAM_REAL, CVT_PARAM_WORD };

/* flags */
#define CVT_PARAM_OPEN_MIN 1u  /* range excludes min: (min, max] */
#define CVT_PARAM_INTEGER  2u  /* value must be a whole number */
#define CVT_PARAM_CROSS    4u  /* in cvt_params_validate's constraints between parameters */
#define CVT_PARAM_SATURATES 8u /* a control with end stops (the throttle): a relative change
				  stops at the range's ends instead of being refused */
#define CVT_PARAM_OWN     16u  /* a component's own (real) parameter: offset is its index
				  among the component's own, the value lives in
				  struct cvt_params.own (model.h: cvt_own_param) */

/* What a change of a parameter does to a run (struct cvt_param_info). */
enum cvt_param_structure {
	CVT_PARAM_LIVE,       /* may change at any time */
	CVT_PARAM_START_ONLY, /* fixed once the run has started (start, belt_check) */
	CVT_PARAM_PARTS       /* decides the model's components: fixed once the run
			       * has started; before, the model is rebuilt */
};

struct cvt_param_info {
	const char *name;
	enum cvt_param_kind kind;
	const char *unit;     /* user unit, ASCII ("N*m*s/rad", "rpm", "-") */
	double to_si;         /* SI value = user value * to_si (0 for words) */
	double def, min, max; /* user units; for words: default index, 0, nwords-1 */
	unsigned flags;
	const char *const *words; /* NULL-terminated, words only */
	size_t offset;        /* of the double or int in struct cvt_params */
	const char *help;
	enum cvt_param_structure structural;
	/* words: the values that decide it (bit k: word k); a change
	 * between two values outside the set is live (engine: only curve
	 * decides a component). 0: every value. Reals: 1 means only zero
	 * against non-zero decides (CVT_PARAM_REAL_PARTS_ROW). */
	unsigned structural_words;
	/* words: other spellings, NULL-terminated pairs (alias, the word it
	 * means), accepted on input and never printed (NULL: none) */
	const char *const *aliases;
};

/*
 * A row of the table, for the table's own lists and the components' (the
 * clutch's rows live in comp_clutch.c): a real in user units (si: to SI),
 * or a word among nwords words. Fixed words: struct cvt_param_info.
 */
#define CVT_PARAM_REAL_ROW(n, field, unit, si, d, lo, hi, fl, h) \
	{ n, CVT_PARAM_REAL, unit, si, d, lo, hi, fl, NULL, offsetof(struct cvt_params, field), h, CVT_PARAM_LIVE, 0, NULL }
#define CVT_PARAM_WORD_ROW(n, field, words, d, nw, structure, structural_words, h) \
	{ n, CVT_PARAM_WORD, "", 0, d, 0, (nw) - 1, CVT_PARAM_INTEGER, words, offsetof(struct cvt_params, field), h, \
	  structure, structural_words, NULL }
/* A word with aliases (pairs: alias, word; NULL-terminated). */
#define CVT_PARAM_WORD_ALIAS_ROW(n, field, words, aliases, d, nw, structure, structural_words, h) \
	{ n, CVT_PARAM_WORD, "", 0, d, 0, (nw) - 1, CVT_PARAM_INTEGER, words, offsetof(struct cvt_params, field), h, \
	  structure, structural_words, aliases }
/* A real whose zero against non-zero decides the model's parts (gov_rpm:
 * 0 is no speed governor); other changes are live. */
#define CVT_PARAM_REAL_PARTS_ROW(n, field, unit, si, d, lo, hi, fl, h) \
	{ n, CVT_PARAM_REAL, unit, si, d, lo, hi, fl, NULL, offsetof(struct cvt_params, field), h, CVT_PARAM_PARTS, 1u, NULL }
/* A real fixed once the run has started: it enters a kinematic constraint
 * that no state change can keep continuous (doc/MODEL.md "Mid-run
 * changes"). */
#define CVT_PARAM_REAL_FIXED_ROW(n, field, unit, si, d, lo, hi, fl, h) \
	{ n, CVT_PARAM_REAL, unit, si, d, lo, hi, fl, NULL, offsetof(struct cvt_params, field), h, \
	  CVT_PARAM_START_ONLY, 0, NULL }
/* A component's own real parameter k (CVT_PARAM_OWN). */
#define CVT_PARAM_OWN_ROW(n, k, unit, si, d, lo, hi, fl, h) \
	{ n, CVT_PARAM_REAL, unit, si, d, lo, hi, (fl) | CVT_PARAM_OWN, NULL, k, h, CVT_PARAM_LIVE, 0, NULL }

/*
 * The one table (doc/MODEL.md "Parameters"): the study's rows, then the
 * rows of the shipped components (struct cvt_component.params) in the
 * list's order (components.h): the order of the man page and `params`; *n
 * receives its length. The shipped components' own parameters have their
 * places in struct cvt_params.own.
 */
const struct cvt_param_info *cvt_param_table(size_t *n);
/* The same row with its own offset made absolute: first, the place of the
 * component's own parameters in struct cvt_params.own. */
void cvt_param_relocate(struct cvt_param_info *pi, int first);

/* Exact, case-sensitive lookup; NULL when there is no such parameter. */
const struct cvt_param_info *cvt_param_find(const char *name);

/*
 * The closest known name by edit distance when it is close enough to be a
 * plausible typo, else NULL. Used for "did you mean" in every front end.
 * `names` is a NULL-terminated list; cvt_param_suggest uses the table.
 */
const char *cvt_suggest(const char *word, const char *const *names);
const char *cvt_param_suggest(const char *name);

/* Fills p with every row's default. */
void cvt_params_default(struct cvt_params *p);

/* Current value in user units (for words: the index). */
double cvt_param_get(const struct cvt_params *p, const struct cvt_param_info *pi);

/* The word of a word-valued parameter's current value. */
const char *cvt_param_word(const struct cvt_params *p, const struct cvt_param_info *pi);

/*
 * Parses text as a value for pi in user units: a number in C syntax for
 * reals, one of the words for words. Fails on malformed text, NaN/inf,
 * trailing junk, an unknown word. Does not check the range.
 */
int cvt_param_parse(const struct cvt_param_info *pi, const char *text,
		    double *value, struct cvt_error *err);

/* Checks a user-unit value against the row's range and integrality. */
int cvt_param_check(const struct cvt_param_info *pi, double value,
		    struct cvt_error *err);

/*
 * Checks then stores a user-unit value; p is unchanged on failure. Does not
 * check cross-parameter constraints (see cvt_params_validate).
 */
int cvt_param_set(struct cvt_params *p, const struct cvt_param_info *pi,
		  double value, struct cvt_error *err);

/* Parses "NAME=VALUE" and sets it (the --set option). */
int cvt_param_assign(struct cvt_params *p, const char *assignment,
		     struct cvt_error *err);

/*
 * Every row in range plus the constraints between parameters
 * (ratio_min <= ratio_max, ratio0 within them, belt geometry exists).
 */
int cvt_params_validate(const struct cvt_params *p, struct cvt_error *err);

void cvt_params_throttle_spec(const struct cvt_params *p, struct cvt_throttle_spec *t);

/*
 * The strongest structure (the rows' `structural`) among the parameters
 * that differ between now and next (CVT_PARAM_LIVE: none); *row, when not
 * NULL, receives that parameter's row.
 */
enum cvt_param_structure cvt_params_structure_change(const struct cvt_params *now,
						     const struct cvt_params *next,
						     const struct cvt_param_info **row);

/*
 * A change from now to next after the run has started: refused, with the
 * message, when a row that is not live differs. what names the change
 * ("ratio_law = forces"); NULL: the row and its new value.
 */
int cvt_params_check_started(const struct cvt_params *now, const struct cvt_params *next,
			     const char *what, struct cvt_error *err);

/* Whether a run with p has a part of the mechanical CVT (a clutch, the
 * forces law, the engine curve, or belt_check): the runs whose summary
 * lists the mechanical keys (the rule of cvt_summary_attach). Every part
 * is chosen by a word-valued parameter. */
int cvt_params_mechanical(const struct cvt_params *p);

/* Whether a run with p evaluates the variator (the forces law, or
 * belt_check's diagnostics in the schedule law). */
int cvt_params_variator(const struct cvt_params *p);

/* Installs the full-load curve from n points (rpm, N*m) as `engine_curve`
 * gives them; p is unchanged on failure (the message names the point). */
int cvt_params_set_curve(struct cvt_params *p, const double *rpm, const double *nm, int n,
			 struct cvt_error *err);

/* The same for the motoring torque's `engine_drag` points. */
int cvt_params_set_drag(struct cvt_params *p, const double *rpm, const double *nm, int n,
			struct cvt_error *err);

/*
 * The tables a command gives as X:Y points, one row each: the engine's two
 * curves and the variator's profiles. form is the points' form in the
 * messages ("RPM:NM"), xname, yname their halves.
 */
enum cvt_points_kind {
	CVT_POINTS_CURVE, CVT_POINTS_DRAG, CVT_POINTS_RAMP, CVT_POINTS_FLY_RAMP, CVT_POINTS_HELIX,
	CVT_POINTS_N
};
struct cvt_points_info {
	const char *command, *form, *xname, *yname;
};
const struct cvt_points_info *cvt_points_info(enum cvt_points_kind k);
/* The kind whose command is name; -1: none. */
int cvt_points_kind_of(const char *name);
/* One X:Y token in the table's user units (the engine's: no negative
 * speed or torque). */
int cvt_points_parse(enum cvt_points_kind k, const char *token, double *x, double *y,
		     struct cvt_error *err);
/* Installs the table from n points in user units; p unchanged on failure
 * (the message names the command and the point). */
int cvt_params_set_points(struct cvt_params *p, enum cvt_points_kind k, const double *x,
			  const double *y, int n, struct cvt_error *err);
/* q's table k (its points as given and as built) from src. */
void cvt_params_copy_points(struct cvt_params *q, const struct cvt_params *src, enum cvt_points_kind k);
/* The points as given (*x, *y) and their number (0: none). */
int cvt_params_points(const struct cvt_params *p, enum cvt_points_kind k, const double **x,
		      const double **y);

/* The same for a change after t = 0, where ratio0 no longer matters. */
int cvt_params_validate_running(const struct cvt_params *p, struct cvt_error *err);

/*
 * A ratio the schedule may be sent to (`ratio X`): within
 * [ratio_min, ratio_max], where cvt_params_validate guarantees a geometry.
 */
int cvt_params_check_ratio(const struct cvt_params *p, double ratio, struct cvt_error *err);

/* Formats a user-unit value as the table shows it ("%g", or the word). */
void cvt_param_format(const struct cvt_param_info *pi, double value,
		      char *buf, size_t size);

/* Range as text: "[0, 1e+05]" or "(0, 1]", or the word list "smooth|rough". */
void cvt_param_format_range(const struct cvt_param_info *pi, char *buf, size_t size);

/*
 * Parses "FROM:TO:STEP" (STEP > 0, FROM <= TO) into a count of points that
 * includes TO when it lies on the grid (within 1e-9 of a step).
 */
int cvt_parse_range(const char *text, double *from, double *to, double *step,
				    long *count, struct cvt_error *err);

/* Point k of such a range: from + k step rounded to 12 significant digits,
 * so 0.1:1:0.3 ends at exactly 1 rather than 1.0000000000000002. */
double cvt_range_value(double from, double step, long k);

/* Parses a whole number of C syntax ("0.25", "2e3") strictly: no junk, finite. */
int cvt_parse_number(const char *text, double *out);

#endif
