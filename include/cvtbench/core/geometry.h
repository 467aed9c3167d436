/*
 * Belt and pulley geometry (doc/MODEL.md "Ratio schedule and belt
 * geometry"). Pure functions, outputs only: the dynamics never needs the
 * radii.
 *
 *   (pi - 2 delta) rp + (pi + 2 delta) rs + 2 a cos delta = L      [18]
 *   rs - rp = a sin delta,  rp = i rs                               [19] [20]
 */
#ifndef CVTBENCH_GEOMETRY_H
#define CVTBENCH_GEOMETRY_H

#include "cvtbench/core/error.h"

struct cvt_geometry {
	double ratio;
	double delta;            /* belt inclination, rad */
	double rp, rs;           /* pitch radii, m */
	double wrap_p, wrap_s;   /* wrap angles pi -/+ 2 delta, rad */
	double drs_dratio;       /* d rs / d i, m */
	double drp_dratio;       /* d rp / d i, m */
};

/*
 * Solves [18]-[20] for the given ratio with a safeguarded Newton iteration on
 * rs (the belt length is monotone in rs). Fails, leaving g untouched, when no
 * geometry exists (L <= 2a, ratio <= 0, or the belt cannot reach).
 */
int cvt_geometry_solve(double a, double L, double ratio,
		       struct cvt_geometry *g, struct cvt_error *err);

/*
 * rs(i) and d rs/d i on a uniform grid of a ratio range, for starting
 * guesses: a solve from the table's cubic interpolant (error ~1e-10 of rs)
 * takes one Newton step where the plain one takes about six (the forces
 * law solves the geometry in every right-hand side).
 */
#define CVT_GEOMETRY_TABLE_N 64
struct cvt_geometry_table {
	double a, L, lo, hi, step;
	double rs[CVT_GEOMETRY_TABLE_N + 1], drs[CVT_GEOMETRY_TABLE_N + 1];
};
/* Fails as cvt_geometry_solve where some ratio of [lo, hi] has no geometry. */
int cvt_geometry_table_init(struct cvt_geometry_table *t, double a, double L, double lo,
			    double hi, struct cvt_error *err);
/* cvt_geometry_solve at t's belt, started from t's guess inside its range
 * (outside it as cvt_geometry_solve); the root agrees to rounding. */
int cvt_geometry_solve_tabled(const struct cvt_geometry_table *t, double ratio,
			      struct cvt_geometry *g, struct cvt_error *err);

/* Left side of [18] for the given radii (delta from [19]): the belt length. */
double cvt_geometry_belt_length(double a, double rp, double rs);

/* Radius rates [34], [36] for a ratio rate di/dt. */
void cvt_geometry_rates(const struct cvt_geometry *g, double ratio_rate,
			double *rp_dot, double *rs_dot);

#endif
