/*
 * Numbers in messages: the shortest text that reads back as the same double.
 * A range message rounded to %g can contradict itself ("eta = 1 is out of
 * range: allowed (0, 1]" for 1.0000000000000002); the shortest round-trip
 * form says 1.0000000000000002 and still says 0.7 for 0.7.
 *
 * Pure: no I/O, no allocation. The text is C-locale (the program never
 * changes LC_NUMERIC from "C").
 */
#ifndef CVTBENCH_NUMFMT_H
#define CVTBENCH_NUMFMT_H

#include <stddef.h>

/* Enough for any double in %.17g ("-1.2345678901234567e-308"). */
#define CVT_NUM_MAX 32

/* Writes the shortest %.Ng, N = 1..17, that strtod reads back as exactly v;
 * a whole part below 1e15 is written in full (3600, 100000, not 3.6e+03).
 * NaN and infinities as %g writes them. Returns what snprintf returns. */
int cvt_num_format(double v, char *buf, size_t size);

/* The same in a value, for use inside one call:
 * printf("%s", cvt_num(v).s). */
struct cvt_num {
	char s[CVT_NUM_MAX];
};
struct cvt_num cvt_num(double v);

#endif
