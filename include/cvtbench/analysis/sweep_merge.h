/*
 * Joining the shards of a sweep run on many machines (`cvtbench sweep
 * --merge`). A shard's CSV (`sweep --shard K/N`) opens with one comment line
 * that says which points it holds,
 *
 *     # cvtbench sweep shard K/N of TOTAL points
 *
 * then the plain sweep's header and rows: its rows are the points
 * K-1, K-1+N, K-1+2N, ... in that order (sweep.h), as many as the sweep
 * finished. A plain sweep (no --shard) has no such line, so its CSV stays
 * what `plot` and spreadsheets read.
 *
 * The merge reads every shard whole and checks, before writing anything,
 * that the shards are of one sweep (same header, same TOTAL), that every
 * row is whole, and that each point 0 .. TOTAL-1 is held exactly once
 * (shards of different N may be mixed). Then it writes the header and the
 * rows in point order: the single-process sweep's output, byte for byte.
 */
#ifndef CVTBENCH_SWEEP_MERGE_H
#define CVTBENCH_SWEEP_MERGE_H

#include <stddef.h>
#include <stdio.h>
#include "cvtbench/core/error.h"

/* The comment line that opens shard k/n of `total` points (newline included). */
int cvt_sweep_shard_comment(char *buf, size_t size, long k, long n, long total);

/*
 * Merges the shard files onto out. Returns 0; -1 with a message naming the
 * file (and line, or point) when the shards are not one whole sweep or a
 * file cannot be read: then nothing was written. *failed (may be NULL)
 * receives the number of rows with a message in their error column.
 */
int cvt_sweep_merge(const char *const *paths, size_t npaths, FILE *out, long *failed,
		    struct cvt_error *err);

#endif
