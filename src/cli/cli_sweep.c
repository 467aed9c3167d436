/*
 * cvtbench sweep: the Cartesian product of --vary axes, one full run per
 * point, CSV on stdout (one column per axis, one per metric, then `error`),
 * rows in point order whatever --jobs is.
 *
 * Bad input (unknown parameter or metric, malformed value, bad --jobs or
 * --shard, a scenario with errors) exits 2 before any point runs. A point
 * that fails gets a row with its message in `error` and empty metrics; the
 * sweep goes on and exits 1. SIGINT, SIGTERM or SIGHUP stop the workers;
 * the rows already complete are kept and the sweep ends by that signal
 * (130, 143, 129 to the shell).
 */
#include <errno.h>
#include <getopt.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cvtbench/cli/cli.h"
#include "cvtbench/analysis/summary.h"
#include "cvtbench/analysis/sweep.h"
#include "cvtbench/analysis/sweep_merge.h"

#define MAX_SETS 256

struct sweep_ctx {
	struct cvt_case cs;
	const char *sets[MAX_SETS + CVT_SWEEP_MAX_AXES];
	size_t nsets;
	struct cvt_sweep_axis axes[CVT_SWEEP_MAX_AXES];
	size_t naxes;
	const struct cvt_summary_key *metrics[CVT_SWEEP_MAX_METRICS];
	size_t nmetrics;
	int need_history;
	long rows;
	int write_failed;
	int write_errno;
};

/* The signal that stops the sweep (SIGINT, SIGTERM, SIGHUP), 0 if none. */
static volatile sig_atomic_t interrupted;

static void on_signal(int sig)
{
	interrupted = sig;
}

static void usage(FILE *out)
{
	fprintf(out,
		"usage: cvtbench sweep [SCENARIO] --vary NAME=LIST|FROM:TO:STEP [--vary ...]\n"
		"                      [--metric KEY]... [--set NAME=VALUE]... [--jobs N] [--shard K/N]\n"
		"Runs SCENARIO (default: the study's default case) once per point of the\n"
		"product of the --vary axes; prints CSV: the varied parameters, the metrics, error.\n"
		"  --vary NAME=V1,V2,...      values of a parameter (words for word parameters)\n"
		"  --vary NAME=FROM:TO:STEP   a grid, TO included when on it\n"
		"  --metric KEY[,KEY...]      summary keys to report (default: all of them)\n"
		"  --set NAME=VALUE           a parameter for every point; repeatable\n"
		"  --jobs N                   worker processes (default: the number of cores)\n"
		"  --shard K/N                only points p with p mod N = K-1 (1 <= K <= N);\n"
		"                             the CSV opens with '# cvtbench sweep shard K/N of T points'\n"
		"       cvtbench sweep --merge FILE...\n"
		"                             join the shards' CSV into the whole sweep, point order\n"
		"Exit status: 0, 1 when some points failed, 2 for bad input; SIGINT, SIGTERM\n"
		"or SIGHUP stop the workers, keep the rows complete, and end the sweep by\n"
		"that signal (130, 143, 129).\n");
}

/* "KEY[,KEY...]" into ctx->metrics; unknown keys are bad input. */
static int add_metrics(struct sweep_ctx *x, const char *text)
{
	size_t nkeys;
	const struct cvt_summary_key *keys = cvt_summary_keys(&nkeys);
	const char *item = text;
	for (;;) {
		const char *end = strchr(item, ',');
		size_t len = end ? (size_t)(end - item) : strlen(item);
		char name[64];
		if (len == 0 || len >= sizeof name)
			return cvt_cli_failf(2, "--metric '%s': empty or overlong key", text);
		memcpy(name, item, len);
		name[len] = '\0';
		const struct cvt_summary_key *k = cvt_summary_find(name);
		if (!k) {
			const char *names[CVT_SWEEP_MAX_METRICS + 1];
			size_t m = nkeys < CVT_SWEEP_MAX_METRICS ? nkeys : CVT_SWEEP_MAX_METRICS;
			for (size_t j = 0; j < m; j++)
				names[j] = keys[j].name;
			names[m] = NULL;
			const char *close = cvt_suggest(name, names);
			if (close)
				return cvt_cli_failf(2, "--metric: unknown key '%s' (did you mean '%s'?)", name, close);
			return cvt_cli_failf(2, "--metric: unknown key '%s' (the keys are those of 'cvtbench run --summary')", name);
		}
		if (x->nmetrics == CVT_SWEEP_MAX_METRICS)
			return cvt_cli_failf(2, "--metric: more than %d keys", CVT_SWEEP_MAX_METRICS);
		x->metrics[x->nmetrics++] = k;
		if (!end)
			return 0;
		item = end + 1;
	}
}

static int point_fn(void *ctx, long p, double *metrics, struct cvt_error *err)
{
	struct sweep_ctx *x = ctx;
	size_t idx[CVT_SWEEP_MAX_AXES];
	char assign[CVT_SWEEP_MAX_AXES][128];
	cvt_sweep_point(x->axes, x->naxes, p, idx);
	for (size_t a = 0; a < x->naxes; a++) {
		int n = snprintf(assign[a], sizeof assign[a], "%s=", x->axes[a].param->name);
		cvt_sweep_format_value(x->axes[a].param, x->axes[a].values[idx[a]],
				       assign[a] + n, sizeof assign[a] - (size_t)n);
		x->sets[x->nsets + a] = assign[a];
	}
	struct cvt_summary s;
	cvt_summary_init(&s);
	s.no_history = !x->need_history;
	if (cvt_case_run(&x->cs, x->sets, x->nsets + x->naxes, NULL, 0, &s, err))
		return -1;
	for (size_t m = 0; m < x->nmetrics; m++)
		metrics[m] = x->metrics[m]->get(&s);
	return 0;
}

/* CSV field: quoted when it holds a comma, quote or line break. */
static void put_field(FILE *out, const char *text)
{
	if (!strpbrk(text, ",\"\n\r")) {
		fputs(text, out);
		return;
	}
	fputc('"', out);
	for (const char *c = text; *c; c++) {
		if (*c == '"')
			fputc('"', out);
		fputc(*c == '\n' || *c == '\r' ? ' ' : *c, out);
	}
	fputc('"', out);
}

static int row_fn(void *ctx, const struct cvt_sweep_result *r)
{
	struct sweep_ctx *x = ctx;
	size_t idx[CVT_SWEEP_MAX_AXES];
	char buf[64];
	cvt_sweep_point(x->axes, x->naxes, r->point, idx);
	for (size_t a = 0; a < x->naxes; a++) {
		cvt_sweep_format_value(x->axes[a].param, x->axes[a].values[idx[a]], buf, sizeof buf);
		fprintf(stdout, "%s%s", a ? "," : "", buf);
	}
	for (size_t m = 0; m < x->nmetrics; m++) {
		if (x->naxes || m)
			fputc(',', stdout);
		if (!r->ok)
			continue;
		if (x->metrics[m]->is_count)
			fprintf(stdout, "%ld", (long)r->metrics[m]);
		else
			fprintf(stdout, "%.10g", r->metrics[m]);
	}
	if (x->naxes || x->nmetrics)
		fputc(',', stdout);
	if (!r->ok)
		put_field(stdout, r->error);
	fputc('\n', stdout);
	x->rows++;
	if (ferror(stdout)) {
		x->write_failed = 1;
		x->write_errno = errno;
		return 1;
	}
	return 0;
}

int cvt_cli_sweep(int argc, char **argv)
{
	static const struct option opts[] = {
		{ "vary", required_argument, NULL, 'v' },
		{ "metric", required_argument, NULL, 'm' },
		{ "set", required_argument, NULL, 's' },
		{ "jobs", required_argument, NULL, 'j' },
		{ "shard", required_argument, NULL, 'k' },
		{ "help", no_argument, NULL, 'h' },
		{ NULL, 0, NULL, 0 },
	};
	for (int k = 1; k < argc && strcmp(argv[k], "--"); k++)
		if (!strcmp(argv[k], "--merge"))
			return cvt_cli_sweep_merge(argc, argv);
	static struct sweep_ctx x;
	memset(&x, 0, sizeof x);
	struct cvt_error err;
	int jobs = cvt_sweep_default_jobs();
	long shard_k = 1, shard_n = 1;
	int sharded = 0;
	int status = 2, c;
	int loaded = 0;
	opterr = 0;
	optind = 1;
	while ((c = getopt_long(argc, argv, "hj:", opts, NULL)) != -1) {
		switch (c) {
		case 'v':
			if (x.naxes == CVT_SWEEP_MAX_AXES) {
				cvt_cli_failf(2, "sweep: more than %d --vary axes", CVT_SWEEP_MAX_AXES);
				goto out;
			}
			if (cvt_sweep_axis_parse(&x.axes[x.naxes], optarg, &err)) {
				cvt_cli_fail(2, &err);
				goto out;
			}
			for (size_t a = 0; a < x.naxes; a++)
				if (x.axes[a].param == x.axes[x.naxes].param) {
					cvt_cli_failf(2, "--vary %s: the parameter is varied twice",
						      x.axes[a].param->name);
					x.naxes++;
					goto out;
				}
			x.naxes++;
			break;
		case 'm':
			if (add_metrics(&x, optarg))
				goto out;
			break;
		case 's': {
			if (x.nsets == MAX_SETS) {
				cvt_cli_failf(2, "sweep: more than %d --set options", MAX_SETS);
				goto out;
			}
			struct cvt_params scratch;
			cvt_params_default(&scratch);
			if (cvt_param_assign(&scratch, optarg, &err)) {
				cvt_cli_failf(2, "--set %s: %s", optarg, err.msg);
				goto out;
			}
			x.sets[x.nsets++] = optarg;
			break;
		}
		case 'j': {
			double v;
			if (cvt_parse_number(optarg, &v) || v < 1 || v > 1024 || v != (double)(int)v) {
				cvt_cli_failf(2, "--jobs '%s' must be a whole number in [1, 1024]", optarg);
				goto out;
			}
			jobs = (int)v;
			break;
		}
		case 'k':
			if (cvt_sweep_shard_parse(optarg, &shard_k, &shard_n, &err)) {
				cvt_cli_fail(2, &err);
				goto out;
			}
			sharded = 1;
			break;
		case 'h':
			usage(stdout);
			status = 0;
			goto out;
		case ':':
			cvt_cli_failf(2, "sweep: option '%s' needs a value", argv[optind - 1]);
			goto out;
		default:
			cvt_cli_failf(2, "sweep: unknown option '%s' (see 'cvtbench sweep --help')",
				      argv[optind - 1]);
			goto out;
		}
	}
	if (argc - optind > 1) {
		cvt_cli_failf(2, "sweep: one scenario at most (got '%s' and '%s')", argv[optind],
			      argv[optind + 1]);
		goto out;
	}
	if (x.nmetrics == 0) {
		size_t nkeys;
		const struct cvt_summary_key *keys = cvt_summary_keys(&nkeys);
		/* the mechanical CVT's keys by name (--metric), like the summary
		 * lists them only for runs that have the parts */
		for (size_t k = 0; k < nkeys && x.nmetrics < CVT_SWEEP_MAX_METRICS; k++)
			if (!keys[k].mechanical)
				x.metrics[x.nmetrics++] = &keys[k];
	}
	for (size_t m = 0; m < x.nmetrics; m++)
		if (!strcmp(x.metrics[m]->name, "settle_time") || !strcmp(x.metrics[m]->name, "osc_freq_hz"))
			x.need_history = 1;
	long count = cvt_sweep_count(x.axes, x.naxes);
	if (count == 0) {
		cvt_cli_failf(2, "sweep: more than %ld points", CVT_SWEEP_MAX_POINTS);
		goto out;
	}

	struct cvt_diags d = { 0 };
	loaded = 1;
	if (cvt_case_load(&x.cs, optind < argc ? argv[optind] : NULL, &d)) {
		cvt_diags_sort(&d);
		cvt_cli_print_diags(&d);
		cvt_diags_free(&d);
		goto out;
	}
	cvt_diags_free(&d);

	/* the handler first: once anything is printed, SIGINT stops cleanly
	 * (also when started in the background, where SIGINT comes ignored) */
	struct sigaction sa, old_int, old_term, old_hup;
	memset(&sa, 0, sizeof sa);
	sa.sa_handler = on_signal;
	sa.sa_flags = SA_RESETHAND; /* a second signal ends the sweep at once */
	sigemptyset(&sa.sa_mask);
	interrupted = 0;
	sigaction(SIGINT, &sa, &old_int);
	sigaction(SIGTERM, &sa, &old_term);
	sigaction(SIGHUP, NULL, &old_hup);
	if (old_hup.sa_handler != SIG_IGN) /* nohup: stays ignored */
		sigaction(SIGHUP, &sa, NULL);
	if (sharded) { /* says which points this part holds, for --merge */
		char line[128];
		cvt_sweep_shard_comment(line, sizeof line, shard_k, shard_n, count);
		fputs(line, stdout);
	}
	for (size_t a = 0; a < x.naxes; a++)
		printf("%s,", x.axes[a].param->name);
	for (size_t m = 0; m < x.nmetrics; m++)
		printf("%s,", x.metrics[m]->name);
	printf("error\n");
	struct cvt_sweep_run run = {
		.count = count, .shard_k = shard_k, .shard_n = shard_n,
		.nmetrics = x.nmetrics, .jobs = jobs,
		.point = point_fn, .point_ctx = &x, .row = row_fn, .row_ctx = &x,
		.stop = &interrupted,
	};
	int rc = cvt_sweep_execute(&run, &err);
	sigaction(SIGINT, &old_int, NULL);
	sigaction(SIGTERM, &old_term, NULL);
	sigaction(SIGHUP, &old_hup, NULL);
	errno = 0;
	if (fflush(stdout) || ferror(stdout) || x.write_failed) {
		int e = x.write_errno ? x.write_errno : errno ? errno : EIO;
		status = cvt_cli_failf(1, "sweep: cannot write standard output: %s", strerror(e));
		goto out;
	}
	long total = cvt_sweep_shard_size(count, shard_k, shard_n);
	switch (rc) {
	case CVT_SWEEP_OK:
		status = 0;
		break;
	case CVT_SWEEP_FAILED_POINTS:
		status = cvt_cli_failf(1, "sweep: some points failed (see the error column)");
		break;
	case CVT_SWEEP_STOPPED:
		if (interrupted)
			status = cvt_cli_failf(128 + interrupted, "sweep: interrupted after %ld of %ld points (%s)",
					       x.rows, total, interrupted == SIGINT ? "SIGINT" :
					       interrupted == SIGTERM ? "SIGTERM" : "SIGHUP");
		else
			status = cvt_cli_failf(1, "sweep: stopped after %ld of %ld points", x.rows, total);
		break;
	default:
		status = cvt_cli_fail(1, &err);
		break;
	}
out:
	if (loaded)
		cvt_case_free(&x.cs);
	for (size_t a = 0; a < x.naxes; a++)
		cvt_sweep_axis_free(&x.axes[a]);
	if (status > 128 && interrupted) {
		/* end by the signal itself, so a calling shell loop stops too */
		fflush(NULL);
		signal(interrupted, SIG_DFL);
		raise(interrupted);
	}
	return status;
}
