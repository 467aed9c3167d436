/*
 * The one channel table (doc/MODEL.md "Outputs", "Mechanical CVT channels
 * and summary keys"). Each row: name, SI unit (CSV),
 * display unit and scale (charts, TUI), help, and how to compute it from a
 * struct cvt_point. It drives CSV columns, chart names, --channel and
 * completion: adding a channel is adding one row, in channels.c (the
 * study's) or in its component's file (struct cvt_component.channels).
 */
#ifndef CVTBENCH_CHANNELS_H
#define CVTBENCH_CHANNELS_H

#include <stddef.h>
#include "cvtbench/core/error.h"
#include "cvtbench/core/model.h"

#include <math.h>

struct cvt_channel_info {
	const char *name;
	const char *unit;          /* of the value get() returns (CSV) */
	const char *display_unit;  /* charts: value * display_scale */
	double display_scale;
	int needs_geometry;        /* point must have been made with geometry */
	const char *help;
	double (*get)(const struct cvt_point *pt);
	/* whether a run with these parameters has it (NULL: every run): the
	 * mechanical CVT's channels only where the run has that part */
	int (*applies)(const struct cvt_params *p);
	/* get NULL: the value is the component's output `out` (its k-th in
	 * the component's rows, struct cvt_point.out[] once relocated) */
	int out;
};

/* A row's value at a point. */
static inline double cvt_channel_value(const struct cvt_channel_info *c, const struct cvt_point *pt)
{
	return c->get ? c->get(pt) : pt->out[c->out];
}

/*
 * The table: the study's rows, then the shipped components' rows in the
 * component list's order (components.h): the CSV's column order.
 */
const struct cvt_channel_info *cvt_channel_table(size_t *n);
/* Index in the table or -1. */
int cvt_channel_find(const char *name);
/* The channels a run with parameters p has, in table order, into out (at
 * most max); returns how many. */
size_t cvt_channels_for(const struct cvt_params *p, const struct cvt_channel_info **out, size_t max);
/* Whether a run with parameters p has channel ch (a row of the table):
 * 0, or -1 with err saying why not ("channel 'T_clutch' (...) belongs to
 * the clutch, and this run has no clutch"), for every front end that names one. */
int cvt_channel_check(int ch, const struct cvt_params *p, struct cvt_error *err);
/* NULL-terminated list of channel names (for suggestions, completion). */
const char *const *cvt_channel_names(void);

#endif
