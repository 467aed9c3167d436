/*
 * A --set override "NAME=VALUE" applied to parameters, with the scenario
 * language's relative values: NAME=*X and NAME=/X scale, NAME+=X and
 * NAME-=X add, through the `set NAME *X` command's own path (parse, resolve
 * against the current value, range rules and messages); NAME=+X and
 * NAME=-X stay plain numbers, so no script changes meaning.
 */
#ifndef CVTBENCH_OVERRIDE_H
#define CVTBENCH_OVERRIDE_H

#include "cvtbench/core/error.h"
#include "cvtbench/core/params.h"

/* Applies one override to p (ranges only: the caller validates the set). */
int cvt_override_apply(struct cvt_params *p, const char *assignment, struct cvt_error *err);

#endif
