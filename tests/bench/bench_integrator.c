/*
 * Micro-benchmark of the integrator (by hand: `make build/bench_integrator
 * && build/bench_integrator`; not part of make test). Two problems that use
 * only the integrator:
 *   oscillator  y'' = -(10 rad/s)^2 y, 21 s;
 *   drive line  a two-inertia shaft with a spring-damper, a slowly rising
 *               drive torque and quadratic drag, plus six ledger integrals
 *               (10 states, the size of the study's model; the integrals
 *               are quadratures, as the model's ledger is), 21 s.
 * For each method: steps, right-hand-side evaluations, the error at the end
 * against a run at rtol 1e-13, and the median CPU time of 21 runs, without
 * reading the solution and with a reading every millisecond through
 * state_at and state_fast.
 */
#include "cvtbench/core/integrator.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#define T_END 21.0
#define RUNS 21
#define NMAX 10

static int oscillator(double t, const double *y, double *dy, void *user)
{
	(void)t;
	(void)user;
	dy[0] = y[1];
	dy[1] = -100 * y[0];
	return 0;
}

/* twist e, flywheel speed wf, twist rate u = wf - wv, wheel travel x, then
 * the integrals of the drive power, the damper loss, the drag loss and
 * three more quadratic forms */
static int drive_line(double t, const double *y, double *dy, void *user)
{
	(void)user;
	const double Jf = 0.7, Jv = 7.5, kt = 320, ct = 5, bv = 0.02;
	double wf = y[1], wv = y[1] - y[2];
	double Td = 20 * (1 - exp(-t)) / (1 + 0.01 * wf * wf);
	double Ts = kt * y[0] + ct * y[2];
	double dwf = (Td - Ts) / Jf, dwv = (Ts - bv * wv * fabs(wv)) / Jv;
	dy[0] = y[2];
	dy[1] = dwf;
	dy[2] = dwf - dwv;
	dy[3] = 0.175 * wv;
	dy[4] = Td * wf;
	dy[5] = ct * y[2] * y[2];
	dy[6] = bv * fabs(wv) * wv * wv;
	dy[7] = Ts * y[2];
	dy[8] = 0.5 * wf * wf;
	dy[9] = 0.5 * wv * wv;
	return 0;
}

struct problem {
	const char *name;
	int n, nquad;
	cvt_rhs_fn rhs;
	double y0[NMAX], floor[NMAX];
};

static const struct problem problems[] = {
	{ "oscillator", 2, 0, oscillator, { 1, 0 }, { 1e-3, 1e-2 } },
	{ "drive line", 10, 6, drive_line, { 0, 200, 0, 0, 0, 0, 0, 0, 0, 0 },
	  { 1e-2, 1, 1e-1, 1, 1, 1, 1, 1, 1, 1 } },
};

enum reading { NONE, ACCURATE, FAST };

struct result {
	long steps, evals;
	double y[NMAX], cpu_ms;
};

static double cpu_ms(void)
{
	struct timespec ts;
	clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
	return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

static void run(const struct problem *p, enum cvt_method m, double rtol, enum reading how, struct result *r)
{
	struct cvt_integrator *it;
	struct cvt_error err;
	double start = cpu_ms(), sink = 0;
	if (cvt_integrator_create(&it, p->n, p->nquad, p->rhs, NULL, &err) ||
	    cvt_integrator_start(it, m, 0, p->y0, rtol, p->floor, 0, NULL, NULL, &err)) {
		fprintf(stderr, "bench_integrator: %s\n", err.msg);
		exit(1);
	}
	long k = 1;
	while (cvt_integrator_time(it) < T_END) {
		if (cvt_integrator_step(it, T_END, NULL, &err) < 0) {
			fprintf(stderr, "bench_integrator: %s\n", err.msg);
			exit(1);
		}
		for (double y[NMAX]; how != NONE && k * 1e-3 <= cvt_integrator_time(it); k++) {
			if (how == ACCURATE)
				cvt_integrator_state_at(it, k * 1e-3, y, p->n);
			else
				cvt_integrator_state_fast(it, k * 1e-3, y, p->n);
			sink += y[0];
		}
	}
	r->steps = cvt_integrator_steps(it);
	r->evals = cvt_integrator_rhs_evals(it);
	memcpy(r->y, cvt_integrator_state(it), (size_t)p->n * sizeof *r->y);
	cvt_integrator_free(it);
	r->cpu_ms = cpu_ms() - start + 0 * sink;
}

static int by_value(const void *a, const void *b)
{
	double x = *(const double *)a, y = *(const double *)b;
	return (x > y) - (x < y);
}

/* One drive-line run, ERK8, no reading: the floor of ERKStep with a flat
 * right-hand side (callgrind's --toggle-collect, tests/bench.sh). */
void bench_floor_once(struct result *r);
void bench_floor_once(struct result *r)
{
	run(&problems[1], CVT_METHOD_ERK8, 1e-8, NONE, r);
}

int main(int argc, char **argv)
{
	static const char *method_names[] = { "ERK8", "BDF" };
	if (argc > 1 && (!strcmp(argv[1], "--once") || !strcmp(argv[1], "--floor"))) {
		/* --floor: the median CPU of the run above, for make bench */
		struct result r;
		double times[4 * RUNS];
		int runs = strcmp(argv[1], "--once") ? 4 * RUNS : 1;
		/* through a pointer, so that the call stays a call callgrind can see */
		void (*volatile once)(struct result *) = bench_floor_once;
		for (int i = 0; i < runs; i++) {
			once(&r);
			times[i] = r.cpu_ms;
		}
		qsort(times, (size_t)runs, sizeof *times, by_value);
		if (runs > 1)
			printf("ERKStep floor (bench_integrator's drive line: 4 states and 6 quadratures, flat right-hand side, no events, "
			       "no readings): %ld steps, %ld rhs, median %.3f ms CPU (%d runs)\n", r.steps, r.evals,
			       times[runs / 2], runs);
		return 0;
	}
	static const char *reading_names[] = { "no reading", "state_at every 1 ms", "state_fast every 1 ms" };
	printf("%-10s %-5s %-22s %6s %7s %10s %9s\n", "problem", "method", "reading", "steps", "rhs", "error", "cpu ms");
	for (size_t q = 0; q < sizeof problems / sizeof problems[0]; q++) {
		const struct problem *p = &problems[q];
		struct result ref;
		run(p, CVT_METHOD_ERK8, 1e-13, NONE, &ref);
		for (int m = 0; m < 2; m++) {
			for (int how = NONE; how <= FAST; how++) {
				struct result r;
				double times[RUNS];
				for (int i = 0; i < RUNS; i++) {
					run(p, (enum cvt_method)m, 1e-8, (enum reading)how, &r);
					times[i] = r.cpu_ms;
				}
				qsort(times, RUNS, sizeof *times, by_value);
				double worst = 0;
				for (int c = 0; c < p->n; c++)
					worst = fmax(worst, fabs(r.y[c] - ref.y[c]) / fmax(fabs(ref.y[c]), p->floor[c]));
				printf("%-10s %-5s %-22s %6ld %7ld %10.2e %9.3f\n", p->name, method_names[m],
				       reading_names[how], r.steps, r.evals, worst, times[RUNS / 2]);
			}
		}
	}
	return 0;
}
