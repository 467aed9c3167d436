/*
 * The summary keys a command reports: `run --summary[=all] --metric KEY,...`
 * and `sweep --metric KEY,...`, in the order asked, each once.
 */
#ifndef CVTBENCH_SUMMARY_KEYS_H
#define CVTBENCH_SUMMARY_KEYS_H

#include <stddef.h>
#include "cvtbench/analysis/summary.h"
#include "cvtbench/process/pool.h"

struct cvt_key_list {
	const struct cvt_summary_key *v[CVT_POOL_MAX_METRICS];
	/* 1: came with --summary only, so a mechanical CVT's key shows only for
	 * runs that have the part; a key named with --metric always shows */
	unsigned char implied[CVT_POOL_MAX_METRICS];
	size_t n;
};

/* An option callback (options.h): value NULL adds the study's keys and the
 * mechanical CVT's, "all" every key; anything else is refused. */
int cvt_key_list_summary(void *list, const char *value, struct cvt_error *err);
/* An option callback: adds "KEY[,KEY...]"; an unknown key is refused with
 * the closest one suggested. */
int cvt_key_list_add(void *list, const char *value, struct cvt_error *err);
/* The keys of l that a run with summary s prints, into out; returns how many. */
size_t cvt_key_list_shown(const struct cvt_key_list *l, const struct cvt_summary *s,
			  const struct cvt_summary_key **out);

#endif
