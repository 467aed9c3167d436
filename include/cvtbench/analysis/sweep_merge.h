/*
 * Joining the shards of a sweep run on many machines (`cvtbench sweep
 * --merge`). A shard's CSV (`sweep --shard K/N`) opens with comment lines
 * that say which points it holds and of which sweep,
 *
 *     # cvtbench sweep shard K/N of TOTAL points
 *     # case ID                 (a hash of the case: scenario, --set, --strict)
 *     # vary NAME=V1,V2,...     (one per axis, the values as the rows print them)
 *
 * then the plain sweep's header and rows with a first column `point`, the
 * point's index: its rows are the points K-1, K-1+N, K-1+2N, ... in that
 * order (sweep.h), as many as the sweep finished. A plain sweep (no
 * --shard) has none of this, so its CSV stays what `plot` and spreadsheets
 * read.
 *
 * The merge reads every shard whole and checks, before writing anything,
 * that the shards are of one sweep (same case, axes, values, columns and
 * TOTAL), that every row is whole, is the point due next in its shard,
 * carries that point's parameter values and a number in every metric (or
 * nothing, in a failed row), and that each point 0 .. TOTAL-1 is held
 * exactly once (shards of different N may be mixed). Lines may end in
 * CRLF and the file may open with a UTF-8 byte-order mark. Then it writes
 * the header and the rows in point order without the `point` column: the
 * single-process sweep's output, byte for byte.
 */
#ifndef CVTBENCH_SWEEP_MERGE_H
#define CVTBENCH_SWEEP_MERGE_H

#include <stddef.h>
#include <stdio.h>
#include "cvtbench/core/error.h"
#include "cvtbench/analysis/sweep.h"

/* Writes the comment lines that open shard k/n of `total` points of the
 * sweep over axes of the case case_id, then the header's first column
 * ("point,"); -1 on a write error. */
int cvt_sweep_shard_head(FILE *out, long k, long n, long total, const char *case_id,
			 const struct cvt_sweep_axis *axes, size_t naxes);

/*
 * Merges the shard files onto out. Returns 0; -1 with a message naming the
 * file (and line, or point) when the shards are not one whole sweep or a
 * file cannot be read: then nothing was written. *failed (may be NULL)
 * receives the number of rows with a message in their error column.
 */
int cvt_sweep_merge(const char *const *paths, size_t npaths, FILE *out, long *failed,
		    struct cvt_error *err);

#endif
