/*
 * "Unknown name" messages, worded in one place for every front end and
 * table: "unknown channel 'twst' (did you mean 'twist'?)", or with a hint
 * when no name is close: "unknown channel 'q' (see 'cvtbench run --help')".
 */
#ifndef CVTBENCH_NAMES_H
#define CVTBENCH_NAMES_H

#include "cvtbench/core/error.h"

/*
 * Fills err with "[PREFIX: ]unknown WHAT 'NAME' (did you mean 'X'?)", X the
 * closest of the NULL-terminated names (cvt_suggest), else with "(HINT)"
 * (hint NULL: nothing). prefix may be NULL. Returns -1.
 */
int cvt_error_unknown(struct cvt_error *err, const char *prefix, const char *what,
		      const char *name, const char *const *names, const char *hint);
/* The same with the words before the name given whole ("'x.csv' has no
 * column"): "LEAD 'NAME' (did you mean 'X'?)". */
int cvt_error_unknown_as(struct cvt_error *err, const char *lead, const char *name,
			 const char *const *names, const char *hint);

#endif
