/*
 * Parameter sweeps' axes: --vary values, the Cartesian product of the axes,
 * and shards. The pool of processes that runs the points is pool.h.
 *
 * Points are numbered 0 .. N-1 in the order of nested loops over the axes
 * as given, the first axis outermost. Shard K/N (1 <= K <= N) holds the
 * points p with p mod N = K - 1, so the shards' rows, concatenated in any
 * order and sorted by point (or simply interleaved), are the whole sweep.
 */
#ifndef CVTBENCH_SWEEP_H
#define CVTBENCH_SWEEP_H

#include <stddef.h>
#include "cvtbench/core/error.h"
#include "cvtbench/core/params.h"

#define CVT_SWEEP_MAX_AXES 16
#define CVT_SWEEP_MAX_POINTS 100000000L

/* One --vary axis: a parameter and its values in user units. */
struct cvt_sweep_axis {
	const struct cvt_param_info *param;
	size_t n;
	double *values;      /* owned */
};

/*
 * Parses "NAME=V1,V2,..." or "NAME=FROM:TO:STEP" (cvt_parse_range's grid).
 * List items are numbers or, for word-valued parameters, words; grid values
 * are from + k step, rounded to 12 significant digits so 0.06:0.5:0.01
 * gives 0.13, not 0.13000000000000001. Every value is checked against the
 * parameter's range (cross-parameter constraints are the points' business).
 * Fails with a message naming the axis.
 */
int cvt_sweep_axis_parse(struct cvt_sweep_axis *ax, const char *text,
			 struct cvt_error *err);
void cvt_sweep_axis_free(struct cvt_sweep_axis *ax);

/*
 * A value as it appears in the CSV and in the NAME=VALUE override a point
 * runs with: the word for word-valued parameters, else the shortest of
 * %.15g / %.17g that reads back as the same double. Returns the length.
 */
int cvt_sweep_format_value(const struct cvt_param_info *pi, double value,
			   char *buf, size_t size);

/* Number of points of the product (0 when it overflows CVT_SWEEP_MAX_POINTS). */
long cvt_sweep_count(const struct cvt_sweep_axis *axes, size_t naxes);
/* Index of each axis's value at point p. */
void cvt_sweep_point(const struct cvt_sweep_axis *axes, size_t naxes, long p,
		     size_t *index);

/* Parses "K/N" (1 <= K <= N); fails with the rule. */
int cvt_sweep_shard_parse(const char *text, long *k, long *n, struct cvt_error *err);
/* Number of points of shard k/n among `count`. */
long cvt_sweep_shard_size(long count, long k, long n);

#endif
