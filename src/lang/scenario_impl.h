/*
 * What the scenario rooms share (src/lang: diagnostics.c, scenario.c
 * loading, scenario_check.c validation, player.c): not an interface for
 * other layers (those use cvtbench/lang/scenario.h).
 */
#ifndef CVTBENCH_SCENARIO_IMPL_H
#define CVTBENCH_SCENARIO_IMPL_H

#include "cvtbench/lang/scenario.h"

/* Appends one diagnostic (file:line:col and the formatted message, its
 * control bytes escaped); past CVT_DIAGS_MAX, or out of memory, the list
 * is marked truncated instead. */
void cvt_diag_add(struct cvt_diags *d, const char *file, int line, int col,
		  const char *fmt, ...) CVT_PRINTF(5, 6);

/* The commands that change parameters (set, load, end, the curve tables):
 * what validation replays and what the player applies before the start. */
int cvt_scenario_is_param_command(const struct cvt_command *c);

/* The commands of the front ends' scope (the workbench's): skipped by a
 * headless player. */
int cvt_scenario_is_front(const struct cvt_command *c);

#endif
