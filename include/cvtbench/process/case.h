/*
 * A case: what every subcommand runs. A scenario file (or the study's
 * default case) with its includes, the --set overrides, validated as a
 * whole before anything runs. run, check, sweep, spectrum, plot and the
 * workbench prepare their case here, so the same bad input gives the same
 * messages in the same order everywhere (print them with cvt_diags_print,
 * diagnostics.h).
 *
 * Life cycle:
 *   cvt_case_prepare(&c, path, NULL, sets, n, 0, &d)   every error into d
 *   cvt_case_make_sim(&c, &sim, &err); add samplers; cvt_player_start(...)
 *   or cvt_case_run / cvt_case_collect (a sweep point, a spectrum, a curve)
 *   cvt_case_free(&c)                                   on every path
 */
#ifndef CVTBENCH_CASE_H
#define CVTBENCH_CASE_H

#include <stddef.h>
#include "cvtbench/core/error.h"
#include "cvtbench/core/params.h"
#include "cvtbench/core/sim.h"
#include "cvtbench/lang/scenario.h"
#include "cvtbench/analysis/summary.h"

struct cvt_case {
	struct cvt_scenario sc;   /* empty for the default case */
	char label[128];          /* file name without folder and ".scn"; "default"; "stdin" */
	int is_default;
	struct cvt_params start;  /* the parameters at t = 0 (valid after a prepare that succeeded) */
};

/* prepare flags */
#define CVT_CASE_VARIED_CROSS 1u  /* a sweep varies a cross-constrained parameter:
				     its points check the constraints, not the start */

/*
 * Loads path (NULL: the default case; "-": standard input) with its
 * includes, then validates it with base (NULL: defaults) and the overrides
 * ("NAME=VALUE", applied after the time-0 commands), even when the load
 * failed, so every error of every source is in d (unsorted). Errors of the
 * default case carry no file. Returns 0, or -1 when d got errors. Free c
 * with cvt_case_free either way.
 */
int cvt_case_prepare(struct cvt_case *c, const char *path, const struct cvt_params *base,
		     const char *const *overrides, size_t n, unsigned flags,
		     struct cvt_diags *d);
void cvt_case_free(struct cvt_case *c);

/* A sim at t = 0 with the case's starting parameters. */
int cvt_case_make_sim(const struct cvt_case *c, struct cvt_sim **sim, struct cvt_error *err);

struct cvt_case_sampler {
	double every;
	int with_geometry;
	cvt_sample_fn fn;
	void *ctx;
};

/* cvt_case_run's results. */
enum { CVT_CASE_OK = 0, CVT_CASE_FAILED = -1, CVT_CASE_INVALID = -2 };

/*
 * Runs the case with more overrides (a sweep point's axes; after the
 * prepared ones: pass them all) to its t_end with the samplers and, when s
 * is not NULL, the summary (attached, finished; its histories released on
 * every path). Returns CVT_CASE_OK; CVT_CASE_INVALID when the case is
 * invalid with these overrides (err: the first error, "(and N more)");
 * CVT_CASE_FAILED when the run failed (err says why).
 */
int cvt_case_run(const struct cvt_case *c, const char *const *overrides, size_t n,
		 const struct cvt_case_sampler *samplers, size_t nsamplers,
		 struct cvt_summary *s, struct cvt_error *err);

/*
 * Samples of a run: row k is (t, channel values...) at t = k * every, in
 * the channels' CSV units. Grows as the run goes; `failed` is set (and rows
 * dropped) if memory runs out.
 */
struct cvt_samples {
	double *v;              /* n rows of 1 + nch values, row-major; owned */
	size_t n, cap, nch;
	const int *channels;    /* channel table indices (not owned) */
	int failed;
};

void cvt_samples_free(struct cvt_samples *s);

/*
 * cvt_case_run with one sampler collecting the given channels every
 * `every` seconds into out (initialised here; free it on every path).
 * Returns as cvt_case_run.
 */
int cvt_case_collect(const struct cvt_case *c, const char *const *overrides, size_t n,
		     double every, const int *channels, size_t nch,
		     struct cvt_samples *out, struct cvt_error *err);

#endif
