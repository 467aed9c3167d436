/* Helpers for tests that run the simulator: record samples into arrays.
 * Inline, so a test that uses a few of them is not warned about the rest. */
#ifndef CVT_TEST_SIMTEST_H
#define CVT_TEST_SIMTEST_H
#include <stdlib.h>
#include <string.h>
#include "cvtbench/core/sim.h"

struct recording {
	struct cvt_point *pts;
	size_t n, cap;
};

static inline void record_point(void *ctx, const struct cvt_point *pt)
{
	struct recording *r = ctx;
	if (r->n == r->cap) {
		r->cap = r->cap ? 2 * r->cap : 1024;
		r->pts = realloc(r->pts, r->cap * sizeof *r->pts);
		assert_non_null(r->pts);
	}
	r->pts[r->n++] = *pt;
}

static inline void recording_free(struct recording *r)
{
	free(r->pts);
	memset(r, 0, sizeof *r);
}

static inline struct cvt_sim *sim_or_fail(const struct cvt_params *p)
{
	struct cvt_sim *sim = NULL;
	struct cvt_error err;
	if (cvt_sim_create(&sim, p, &err))
		fail_msg("cvt_sim_create: %s", err.msg);
	return sim;
}

static inline void advance_or_fail(struct cvt_sim *sim, double t)
{
	struct cvt_error err;
	if (cvt_sim_advance(sim, t, 1, &err))
		fail_msg("cvt_sim_advance(%g): %s", t, err.msg);
}

/* Runs p to t_end recording every `every` s (with geometry if asked). */
static inline void record_run(const struct cvt_params *p, double every, int geometry, struct recording *r)
{
	struct cvt_sim *sim = sim_or_fail(p);
	assert_int_equal(cvt_sim_add_sampler(sim, every, geometry, record_point, r, NULL), 0);
	advance_or_fail(sim, p->t_end);
	cvt_sim_flush(sim);
	cvt_sim_free(sim);
}

static inline void set_or_fail(struct cvt_params *p, const char *assignment)
{
	struct cvt_error err;
	if (cvt_param_assign(p, assignment, &err))
		fail_msg("%s: %s", assignment, err.msg);
}
#endif
