/*
 * The one printer of scenario and option diagnostics, for every front end:
 * sorted (cvt_diags_sort: by file, line, column; errors without a file
 * where they were found), one line each, gcc style for a file
 * ("x.scn:3:5: error: ...") and "cvtbench: " before the others
 * ("cvtbench: --set xx=1: unknown parameter 'xx'"), then
 * "cvtbench: too many errors: only the first 200 are shown" when some were
 * dropped.
 */
#ifndef CVTBENCH_DIAGNOSTICS_H
#define CVTBENCH_DIAGNOSTICS_H

#include <stdio.h>
#include "cvtbench/lang/scenario.h"

/* Sorts d and prints it to `to`; returns the number of lines printed. */
size_t cvt_diags_print(struct cvt_diags *d, FILE *to);

#endif
