/*
 * make bench: the issue-9 figures for the default 21 s run. Prints, never
 * asserts. Medians of RUNS runs, CPU time unless marked wall:
 *   - in process: the study's summary keys alone (keys_only: screened peak
 *     trackers, no 1 ms sampler), then with the analysis metrics; steps,
 *     right-hand-side evaluations, grid points evaluated exactly;
 *   - the binary (wait4 rusage): `run --summary` against /bin/true (the
 *     two in turn, so a drift of the shared machine's speed hits both;
 *     the median of the pairs' differences), its peak RSS, and `run --csv /dev/null --every 0.001` against formatting
 *     the same numbers alone (in process, %.10g as cli_run.c does).
 * `bench_run --once` makes one summary run in bench_once() (for callgrind's
 * --toggle-collect, tests/bench.sh). `bench_run --wall N FILE CMD ARG...`
 * prints the median wall seconds of N runs of CMD, its standard output to
 * FILE, from fork to wait4 (tests/bench-analysis.sh: a shell's `date`
 * before and after added ~5 ms of process start-up to every figure).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "cvtbench/analysis/summary.h"
#include "cvtbench/core/channels.h"

#define RUNS 41

static int cmp(const void *a, const void *b)
{
	double x = *(const double *)a, y = *(const double *)b;
	return (x > y) - (x < y);
}

static double median(double *t, int n)
{
	qsort(t, (size_t)n, sizeof t[0], cmp);
	return t[n / 2];
}

static double cpu_ms(void)
{
	struct timespec ts;
	clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
	return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

static double wall_s(void)
{
	struct timespec ts;
	clock_gettime(CLOCK_MONOTONIC, &ts);
	return (double)ts.tv_sec + ts.tv_nsec * 1e-9;
}

/* Runs argv with standard output to out; its CPU ms and peak RSS. */
static int child_to(char *const argv[], const char *out, double *cpu, long *rss_kb)
{
	fflush(stdout); /* or the child's copy of the buffer prints it again */
	pid_t pid = fork();
	if (pid == 0) {
		if (!freopen(out, "w", stdout))
			_exit(127);
		execv(argv[0], argv);
		_exit(127);
	}
	int status;
	struct rusage ru;
	if (pid < 0 || wait4(pid, &status, 0, &ru) < 0)
		return -1;
	*cpu = (ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) * 1e3 + (ru.ru_utime.tv_usec + ru.ru_stime.tv_usec) * 1e-3;
	*rss_kb = ru.ru_maxrss;
	return WIFEXITED(status) && WEXITSTATUS(status) == 0 ? 0 : -1;
}

static int child(char *const argv[], double *cpu, long *rss_kb)
{
	return child_to(argv, "/dev/null", cpu, rss_kb);
}

/* bench_run --wall N FILE CMD ARG...: the median wall seconds of N runs. */
static int median_wall(int argc, char **argv)
{
	int n = argc > 4 ? atoi(argv[2]) : 0;
	if (n < 1 || n > RUNS) {
		fprintf(stderr, "usage: bench_run --wall N(1-%d) FILE CMD [ARG...]\n", RUNS);
		return 2;
	}
	double t[RUNS], cpu;
	long rss;
	for (int r = 0; r < n; r++) {
		double t0 = wall_s();
		if (child_to(argv + 4, argv[3], &cpu, &rss)) {
			fprintf(stderr, "bench_run: %s failed\n", argv[4]);
			return 1;
		}
		t[r] = wall_s() - t0;
	}
	printf("%.6f\n", median(t, n));
	return 0;
}

/* Median CPU ms and the largest peak RSS of RUNS runs of argv (-1: failed). */
static double median_child(char *const argv[], long *rss_kb)
{
	double t[RUNS];
	*rss_kb = 0;
	for (int r = 0; r < RUNS; r++) {
		long rss;
		if (child(argv, &t[r], &rss))
			return -1;
		if (rss > *rss_kb)
			*rss_kb = rss;
	}
	return median(t, RUNS);
}

/* RUNS runs of a and of b in turn (a b a b ...): their median CPU ms, the
 * median of the differences a - b pair by pair (returned; NAN: failed),
 * and the largest peak RSS of a. */
static double paired_child(char *const a[], char *const b[], double *med_a, double *med_b, long *rss_a)
{
	double ta[RUNS], tb[RUNS], d[RUNS];
	long rss;
	*rss_a = 0;
	for (int r = 0; r < RUNS; r++) {
		if (child(a, &ta[r], &rss) || child(b, &tb[r], &(long){ 0 }))
			return NAN;
		if (rss > *rss_a)
			*rss_a = rss;
		d[r] = ta[r] - tb[r];
	}
	*med_a = median(ta, RUNS);
	*med_b = median(tb, RUNS);
	return median(d, RUNS);
}

/* One default run with the summary (metrics: the analysis keys too). */
void bench_once(const struct cvt_params *p, int metrics, struct cvt_summary *s);
void bench_once(const struct cvt_params *p, int metrics, struct cvt_summary *s)
{
	struct cvt_sim *sim;
	if (cvt_sim_create(&sim, p, NULL))
		exit(1);
	cvt_summary_init(s);
	s->analysis = metrics;
	if (cvt_summary_attach(s, sim, NULL) || cvt_sim_advance(sim, p->t_end, 1, NULL))
		exit(1);
	cvt_sim_flush(sim);
	cvt_summary_finish(s, sim);
	cvt_sim_free(sim);
}

static double median_run(const struct cvt_params *p, int metrics, struct cvt_summary *s)
{
	double t[RUNS];
	for (int r = 0; r < RUNS; r++) {
		double t0 = cpu_ms();
		bench_once(p, metrics, s);
		t[r] = cpu_ms() - t0;
	}
	return median(t, RUNS);
}

/* The CSV's numbers: every channel of every 1 ms sample. */
struct table {
	double *v;
	size_t rows, cols, cap;
	const struct cvt_channel_info *ch[128]; /* the run's own CSV columns */
	size_t nch;
};

static void keep_row(void *ctx, const struct cvt_point *pt)
{
	struct table *tb = ctx;
	size_t n = tb->nch;
	if (tb->rows == tb->cap) {
		tb->cap = tb->cap ? 2 * tb->cap : 4096;
		tb->v = realloc(tb->v, tb->cap * n * sizeof *tb->v);
		if (!tb->v)
			exit(1);
	}
	for (size_t k = 0; k < n; k++)
		tb->v[tb->rows * n + k] = cvt_channel_value(tb->ch[k], pt); /* a row may be an output, without get */
	tb->cols = n;
	tb->rows++;
}

/* Median CPU ms of formatting the table as cli_run.c's rows into /dev/null. */
static double median_format(const struct table *tb)
{
	FILE *fp = fopen("/dev/null", "w");
	if (!fp)
		return -1;
	double t[RUNS];
	for (int r = 0; r < RUNS; r++) {
		double t0 = cpu_ms();
		for (size_t i = 0; i < tb->rows; i++) {
			char row[1024];
			size_t used = 0;
			for (size_t k = 0; k < tb->cols; k++) {
				int n = snprintf(row + used, sizeof row - used, "%s%.10g", k ? "," : "",
						 tb->v[i * tb->cols + k]);
				if (n > 0 && (size_t)n < sizeof row - used)
					used += (size_t)n;
			}
			row[used++] = '\n';
			fwrite(row, 1, used, fp);
		}
		fflush(fp);
		t[r] = cpu_ms() - t0;
	}
	fclose(fp);
	return median(t, RUNS);
}

int main(int argc, char **argv)
{
	struct cvt_params p;
	struct cvt_summary s;
	cvt_params_default(&p);
	if (argc > 1 && !strcmp(argv[1], "--once")) {
		bench_once(&p, 0, &s);
		return 0;
	}
	if (argc > 1 && !strcmp(argv[1], "--wall"))
		return median_wall(argc, argv);
	const char *bin = argc > 1 ? argv[1] : "build/cvtbench";
	double keys = median_run(&p, 0, &s);
	printf("default run, doc/MODEL.md summary keys, in process: median %.3f ms CPU (%d runs; target <= 0.4 ms)\n",
	       keys, RUNS);
	printf("  steps %ld, rhs evaluations %ld, energy residual %.2g; grid points evaluated exactly: "
	       "%ld + %ld of 2 x %ld\n", s.steps, s.rhs_evals, s.energy_residual, s.torque_peak.exact,
	       s.twist_peak.exact, s.torque_peak.exact + s.torque_peak.screened);
	double all = median_run(&p, 1, &s);
	printf("default run, all summary keys (with the analysis metrics): median %.3f ms CPU, %ld rhs evaluations\n",
	       all, s.rhs_evals);

	long rss;
	char *truth[] = { "/bin/true", NULL };
	char *summary[] = { (char *)bin, "run", "--summary", NULL };
	char *csv[] = { (char *)bin, "run", "--csv", "/dev/null", "--every", "0.001", NULL };
	double c_true = -1, c_summary;
	double more = paired_child(summary, truth, &c_summary, &c_true, &rss);
	if (!isnan(more))
		printf("cvtbench run --summary: %.2f ms CPU, /bin/true %.2f ms, in turn: %.2f ms more (median of "
		       "the pairs; target <= 1.5 ms); peak RSS %ld kB (target <= 4096 kB)\n", c_summary, c_true,
		       more, rss);

	struct table tb = { 0 };
	struct cvt_sim *sim;
	/* the columns `run --csv` writes for this run (the study's 22), not the
	 * whole channel table */
	tb.nch = cvt_channels_for(&p, tb.ch, sizeof tb.ch / sizeof tb.ch[0]);
	if (cvt_sim_create(&sim, &p, NULL) || cvt_sim_add_sampler(sim, 1e-3, 1, keep_row, &tb, NULL) ||
	    cvt_sim_advance(sim, p.t_end, 1, NULL))
		return 1;
	cvt_sim_flush(sim);
	cvt_sim_free(sim);
	double c_format = median_format(&tb);
	double c_csv = median_child(csv, &rss);
	if (c_csv >= 0 && c_format > 0 && c_true >= 0)
		printf("cvtbench run --csv /dev/null --every 0.001: %.2f ms CPU; formatting its %zu x %zu numbers "
		       "alone %.2f ms: %.2fx (target <= 1.3x; %.2fx without /bin/true's %.2f ms)\n", c_csv,
		       tb.rows, tb.cols, c_format, c_csv / c_format, (c_csv - c_true) / c_format, c_true);
	free(tb.v);
	return 0;
}
