/*
 * make bench: figures for the default 21 s run. Prints, never asserts.
 *   - CPU time per run, summary only, in process: median of RUNS runs
 *   - CPU time and peak RSS of the real binary (wait4 rusage):
 *     `run --summary` and `run --csv /dev/null --every 0.001`
 *   - CVODE steps and right-hand-side evaluations
 */
#include <stdio.h>
#include <stdlib.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "cvtbench/analysis/summary.h"

#define RUNS 41

static int cmp(const void *a, const void *b)
{
	double x = *(const double *)a, y = *(const double *)b;
	return (x > y) - (x < y);
}

static double cpu_ms(void)
{
	struct timespec ts;
	clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
	return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

static int child(char *const argv[], double *cpu, long *rss_kb)
{
	fflush(stdout); /* or the child's copy of the buffer prints it again */
	pid_t pid = fork();
	if (pid == 0) {
		freopen("/dev/null", "w", stdout);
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

/* Median CPU ms of RUNS default runs; with_metrics adds the analysis keys'
 * histories and spectrum (settle_time, osc_freq_hz) to the summary. */
static double median_run(const struct cvt_params *p, int with_metrics, struct cvt_summary *s)
{
	double t[RUNS];
	for (int r = 0; r < RUNS; r++) {
		double t0 = cpu_ms();
		struct cvt_sim *sim;
		if (cvt_sim_create(&sim, p, NULL))
			exit(1);
		cvt_summary_init(s);
		s->no_history = !with_metrics;
		cvt_summary_attach(s, sim, NULL);
		if (cvt_sim_advance(sim, p->t_end, 1, NULL))
			exit(1);
		cvt_sim_flush(sim);
		cvt_summary_finish(s, sim);
		cvt_sim_free(sim);
		t[r] = cpu_ms() - t0;
	}
	qsort(t, RUNS, sizeof t[0], cmp);
	return t[RUNS / 2];
}

int main(int argc, char **argv)
{
	const char *bin = argc > 1 ? argv[1] : "build/cvtbench";
	struct cvt_params p;
	struct cvt_summary s;
	cvt_params_default(&p);
	double keys8 = median_run(&p, 0, &s);
	double all = median_run(&p, 1, &s);
	printf("default run, doc/MODEL.md summary keys, in process: median %.3f ms CPU (%d runs; target <= 0.75 ms)\n",
	       keys8, RUNS);
	printf("default run, all summary keys (with the analysis metrics): median %.3f ms CPU\n", all);
	printf("CVODE steps %ld, rhs evaluations %ld, energy residual %.2g\n", s.steps, s.rhs_evals,
	       s.energy_residual);
	double cpu;
	long rss;
	char *summary[] = { (char *)bin, "run", "--summary", NULL };
	char *csv[] = { (char *)bin, "run", "--csv", "/dev/null", "--every", "0.001", NULL };
	if (child(summary, &cpu, &rss) == 0)
		printf("cvtbench run --summary: %.1f ms CPU, peak RSS %ld kB (target <= 4096 kB)\n", cpu, rss);
	if (child(csv, &cpu, &rss) == 0)
		printf("cvtbench run --csv /dev/null --every 0.001: %.1f ms CPU, peak RSS %ld kB\n", cpu, rss);
	return 0;
}
