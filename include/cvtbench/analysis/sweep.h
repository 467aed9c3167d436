/*
 * Parameter sweeps: axes, the Cartesian product of their values, shards,
 * and a pool of worker processes that runs the points and hands back their
 * results in point order, whatever the number of workers.
 *
 * Points are numbered 0 .. N-1 in the order of nested loops over the axes
 * as given, the first axis outermost. Shard K/N (1 <= K <= N) holds the
 * points p with p mod N = K - 1, so the shards' rows, concatenated in any
 * order and sorted by point (or simply interleaved), are the whole sweep.
 *
 * The pool. With jobs <= 1 the points run in the calling process, one after
 * the other. With jobs > 1 it forks that many workers once (not one process
 * per point); each takes point numbers from a pipe, runs them with the
 * caller's point function and writes back a fixed-size record. The parent
 * hands out points in order, at most CVT_SWEEP_WINDOW per worker ahead of
 * the first row not yet delivered (memory stays bounded), and delivers each
 * result in point order through the caller's row function. A worker runs in
 * its own copy of the parent's memory, so the point function may keep state
 * (and call FFTW's planner) without locks, and the results are the same as
 * with one job bit for bit. A worker that dies mid-point gives that point an
 * error ("worker died: ...") and is replaced; the sweep goes on.
 *
 * Interruption: the run stops handing out points when *stop becomes
 * nonzero (a SIGINT handler sets it), stops its workers (SIGTERM, then
 * waits) and returns CVT_SWEEP_STOPPED. Rows already delivered stay valid.
 */
#ifndef CVTBENCH_SWEEP_H
#define CVTBENCH_SWEEP_H

#include <signal.h>
#include <stddef.h>
#include "cvtbench/core/error.h"
#include "cvtbench/core/params.h"
#include "cvtbench/lang/scenario.h"
#include "cvtbench/core/sim.h"
#include "cvtbench/analysis/summary.h"

#define CVT_SWEEP_MAX_AXES 16
#define CVT_SWEEP_MAX_METRICS 64
#define CVT_SWEEP_MAX_POINTS 100000000L
#define CVT_SWEEP_WINDOW 64          /* points in flight per worker, at most */

/* One --vary axis: a parameter and its values in user units. */
struct cvt_sweep_axis {
	const struct cvt_param_info *param;
	size_t n;
	double *values;      /* owned */
};

/*
 * Parses "NAME=V1,V2,..." or "NAME=FROM:TO:STEP" (cvt_parse_range's grid).
 * List items are numbers or, for word-valued parameters, words; grid values
 * are from + k step, rounded to 12 significant digits so 0.06:0.5:0.01
 * gives 0.13, not 0.13000000000000001. Every value is checked against the
 * parameter's range (cross-parameter constraints are the points' business).
 * Fails with a message naming the axis.
 */
int cvt_sweep_axis_parse(struct cvt_sweep_axis *ax, const char *text,
			 struct cvt_error *err);
void cvt_sweep_axis_free(struct cvt_sweep_axis *ax);

/*
 * A value as it appears in the CSV and in the NAME=VALUE override a point
 * runs with: the word for word-valued parameters, else the shortest of
 * %.15g / %.17g that reads back as the same double. Returns the length.
 */
int cvt_sweep_format_value(const struct cvt_param_info *pi, double value,
			   char *buf, size_t size);

/* Number of points of the product (0 when it overflows CVT_SWEEP_MAX_POINTS). */
long cvt_sweep_count(const struct cvt_sweep_axis *axes, size_t naxes);
/* Index of each axis's value at point p. */
void cvt_sweep_point(const struct cvt_sweep_axis *axes, size_t naxes, long p,
		     size_t *index);

/* Parses "K/N" (1 <= K <= N); fails with the rule. */
int cvt_sweep_shard_parse(const char *text, long *k, long *n, struct cvt_error *err);
/* Number of points of shard k/n among `count`. */
long cvt_sweep_shard_size(long count, long k, long n);

/* The result of one point. */
struct cvt_sweep_result {
	long point;                          /* index in the whole sweep */
	int ok;
	double metrics[CVT_SWEEP_MAX_METRICS];
	char error[CVT_ERROR_MAX];           /* when !ok */
};

/*
 * Runs point p: fills r->metrics (nmetrics values) and returns 0, or returns
 * -1 with err filled (the sweep records the error and goes on).
 */
typedef int (*cvt_sweep_point_fn)(void *ctx, long p, double *metrics,
				  struct cvt_error *err);
/* Receives each result in point order; returns nonzero to stop the sweep. */
typedef int (*cvt_sweep_row_fn)(void *ctx, const struct cvt_sweep_result *r);

struct cvt_sweep_run {
	long count;             /* points in the whole sweep */
	long shard_k, shard_n;  /* 1/1 for all of them */
	size_t nmetrics;        /* <= CVT_SWEEP_MAX_METRICS */
	int jobs;               /* workers; <= 1 runs in this process */
	cvt_sweep_point_fn point;
	void *point_ctx;
	cvt_sweep_row_fn row;
	void *row_ctx;
	volatile sig_atomic_t *stop;  /* may be NULL */
};

enum { CVT_SWEEP_OK = 0, CVT_SWEEP_FAILED_POINTS = 1, CVT_SWEEP_STOPPED = 2,
       CVT_SWEEP_ERROR = -1 };

/*
 * Runs the shard's points. Returns CVT_SWEEP_OK when every point succeeded,
 * CVT_SWEEP_FAILED_POINTS when some gave errors, CVT_SWEEP_STOPPED when
 * interrupted (by *stop or the row function), CVT_SWEEP_ERROR (err filled)
 * when the pool itself could not run (fork or pipe failed).
 */
int cvt_sweep_execute(const struct cvt_sweep_run *run, struct cvt_error *err);

/* The number of online processors (at least 1). */
int cvt_sweep_default_jobs(void);

/*
 * A case: one headless run of a scenario (or of the default case) with
 * overrides, as a sweep point, a spectrum and each curve of a plot run it.
 * The scenario is loaded once and played on a fresh sim for every run; the
 * overrides ("NAME=VALUE", as --set) apply after its time-0 commands.
 */
struct cvt_case {
	struct cvt_scenario sc;   /* empty for the default case */
	char label[128];          /* file name without folder and ".scn"; "default" */
	int is_default;
};

/* Loads path (NULL: the default case). On failure d holds the errors. */
int cvt_case_load(struct cvt_case *c, const char *path, struct cvt_diags *d);
void cvt_case_free(struct cvt_case *c);

/* Validates the case with the overrides (cvt_scenario_validate): 0, or -1
 * with every error added to d (the default case's have no file: they come
 * from the overrides). p (may be NULL) gets the starting parameters. */
int cvt_case_check(const struct cvt_case *c, const char *const *overrides,
		   size_t n, struct cvt_params *p, struct cvt_diags *d);

struct cvt_case_sampler {
	double every;
	int with_geometry;
	cvt_sample_fn fn;
	void *ctx;
};

/*
 * Runs the case to its t_end with the samplers and, when s is not NULL, the
 * summary (attached, finished; its histories released on every path).
 * Returns 0; 2 when the case is invalid with these overrides (err: the
 * first error, "(and N more)"); 1 when the run failed (err says why).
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
