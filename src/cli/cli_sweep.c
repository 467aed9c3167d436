/*
 * cvtbench sweep: the Cartesian product of --vary axes, one full run per
 * point, CSV on stdout (one column per axis, one per metric, then `error`),
 * rows in point order whatever --jobs is.
 *
 * Bad input (unknown parameter or metric, malformed value, bad --jobs or
 * --shard, a scenario or --set with errors) exits 2 before any point runs.
 * A point that fails gets a row with its message in `error` and empty
 * metrics; the sweep goes on and exits 1. SIGINT, SIGTERM or SIGHUP stop
 * the workers; the rows already complete are kept and the sweep ends by
 * that signal (130, 143, 129 to the shell).
 */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>

#include "cvtbench/analysis/summary.h"
#include "cvtbench/analysis/sweep.h"
#include "cvtbench/analysis/sweep_merge.h"
#include "cvtbench/cli/cli.h"
#include "cvtbench/cli/options.h"
#include "cvtbench/cli/summary_keys.h"
#include "cvtbench/core/components.h"
#include "cvtbench/lang/command.h"
#include "cvtbench/process/case.h"
#include "cvtbench/process/csv.h"
#include "cvtbench/process/pool.h"
#include "cvtbench/process/signals.h"

struct sweep {
	struct cvt_sets sets;
	struct cvt_case cs;
	const char *point_sets[CVT_MAX_SETS + CVT_SWEEP_MAX_AXES];
	struct cvt_sweep_axis axes[CVT_SWEEP_MAX_AXES];
	size_t naxes;
	const char *relative[CVT_SWEEP_MAX_AXES]; /* a list with *X or /X items, read after prepare */
	struct cvt_key_list metrics;
	int jobs;
	long count;                /* points in the whole sweep */
	int header_done;
	long shard_k, shard_n;
	int sharded;                /* --shard given: the CSV says which points it holds */
	long rows;
	int write_errno;            /* of a failed row, 0 if none */
	int strict;                 /* --strict: a point whose belt_use exceeds 1 fails */
	int units;                  /* --units: each metric column's header names its unit */
	char case_id[17];           /* of a shard: which case it is of (case_id) */
};

/* The signal that stops the sweep (SIGINT, SIGTERM, SIGHUP), 0 if none. */
static volatile sig_atomic_t interrupted;

static void on_signal(int sig)
{
	interrupted = sig;
}

/* A list with an item *X or /X: relative to the case's value, so read
 * once the case is prepared (resolve_relative); +X and -X are numbers. */
static int is_relative_list(const char *text)
{
	const char *list = strchr(text, '=');
	if (!list)
		return 0;
	for (const char *c = list; c; c = strchr(c + 1, ','))
		if (c[1] == '*' || c[1] == '/')
			return 1;
	return 0;
}

static int add_axis(void *ctx, const char *text, struct cvt_error *err)
{
	struct sweep *x = ctx;
	if (x->naxes == CVT_SWEEP_MAX_AXES)
		return cvt_error_set(err, "sweep: more than %d --vary axes", CVT_SWEEP_MAX_AXES);
	struct cvt_sweep_axis *ax = &x->axes[x->naxes];
	if (is_relative_list(text)) {
		/* the name now (its flags, a second --vary of it); the values later */
		char name[64];
		size_t len = (size_t)(strchr(text, '=') - text);
		snprintf(name, sizeof name, "%.*s", (int)(len < sizeof name ? len : sizeof name - 1), text);
		char probe[96];
		snprintf(probe, sizeof probe, "%s=0", name);
		struct cvt_sweep_axis tmp;
		if (cvt_sweep_axis_parse(&tmp, probe, err) && !cvt_param_find(name))
			return -1;
		cvt_sweep_axis_free(&tmp);
		const struct cvt_param_info *pi = cvt_param_find(name);
		if (pi->kind != CVT_PARAM_REAL)
			return cvt_error_set(err, "--vary %s: relative values (*X, /X) need a number parameter", name);
		memset(ax, 0, sizeof *ax);
		ax->param = pi;
		ax->n = 1;
		for (const char *c = text; (c = strchr(c, ',')); c++)
			ax->n++;
		x->relative[x->naxes] = text;
	} else if (cvt_sweep_axis_parse(ax, text, err)) {
		return -1;
	}
	x->naxes++;
	for (size_t a = 0; a + 1 < x->naxes; a++)
		if (x->axes[a].param == ax->param)
			return cvt_error_set(err, "--vary %s: the parameter is varied twice", ax->param->name);
	return 0;
}

static int set_jobs(void *ctx, const char *text, struct cvt_error *err)
{
	return cvt_parse_jobs(text, &((struct sweep *)ctx)->jobs, err);
}

static int set_shard(void *ctx, const char *text, struct cvt_error *err)
{
	struct sweep *x = ctx;
	x->sharded = 1;
	return cvt_sweep_shard_parse(text, &x->shard_k, &x->shard_n, err);
}

/* Whether some point of the sweep has a part of the mechanical CVT. The
 * parts are chosen by word-valued parameters (cvt_params_mechanical), so
 * the combinations of the word axes over the case decide; number axes
 * cannot switch a part on. */
static int some_point_mechanical(const struct sweep *x)
{
	const struct cvt_sweep_axis *words[CVT_SWEEP_MAX_AXES];
	size_t nw = 0, idx[CVT_SWEEP_MAX_AXES] = { 0 };
	for (size_t a = 0; a < x->naxes; a++)
		if (x->axes[a].param->kind == CVT_PARAM_WORD)
			words[nw++] = &x->axes[a];
	for (;;) {
		struct cvt_params p = x->cs.start;
		struct cvt_error ignored;
		for (size_t w = 0; w < nw; w++)
			(void)cvt_param_set(&p, words[w]->param, words[w]->values[idx[w]], &ignored);
		if (cvt_params_mechanical(&p))
			return 1;
		size_t w = 0;
		while (w < nw && ++idx[w] == words[w]->n)
			idx[w++] = 0;
		if (w == nw)
			return 0;
	}
}

/* Every key, as `run --summary=all` lists them; the mechanical CVT's only
 * when some point has its parts (the CSV has one header for all points:
 * those without the parts read nan there, as `run --metric` gives). */
static void default_metrics(struct sweep *x)
{
	size_t n;
	const struct cvt_summary_key *keys = cvt_summary_keys(&n);
	int mechanical = some_point_mechanical(x);
	struct cvt_key_list *l = &x->metrics;
	for (size_t k = 0; k < n && l->n < CVT_POOL_MAX_METRICS; k++)
		if (mechanical || !(keys[k].flags & CVT_KEY_MECHANICAL))
			l->v[l->n++] = &keys[k];
}

static int point_fn(void *ctx, long p, double *metrics, struct cvt_error *err)
{
	struct sweep *x = ctx;
	size_t idx[CVT_SWEEP_MAX_AXES];
	char assign[CVT_SWEEP_MAX_AXES][128];
	cvt_sweep_point(x->axes, x->naxes, p, idx);
	for (size_t a = 0; a < x->naxes; a++) {
		int n = snprintf(assign[a], sizeof assign[a], "%s=", x->axes[a].param->name);
		cvt_sweep_format_value(x->axes[a].param, x->axes[a].values[idx[a]],
				       assign[a] + n, sizeof assign[a] - (size_t)n);
		x->point_sets[x->sets.n + a] = assign[a];
	}
	struct cvt_summary s;
	cvt_summary_init(&s);
	cvt_summary_select(&s, x->metrics.v, x->metrics.n);
	if (x->strict)
		s.reads |= CVT_SUMMARY_PEAK_BELT;
	if (cvt_case_run(&x->cs, x->point_sets, x->sets.n + x->naxes, NULL, 0, &s, err))
		return -1;
	char belt[CVT_ERROR_MAX - 32];
	if (x->strict && s.has_variator && cvt_belt_over_text(s.belt_peak.value, s.belt_peak.t, s.clutch, belt, sizeof belt))
		return cvt_error_set(err, "%s (--strict)", belt);
	for (size_t m = 0; m < x->metrics.n; m++)
		metrics[m] = x->metrics.v[m]->get(&s);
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

static int row_fn(void *ctx, const struct cvt_pool_result *r)
{
	struct sweep *x = ctx;
	size_t idx[CVT_SWEEP_MAX_AXES];
	char buf[64];
	cvt_sweep_point(x->axes, x->naxes, r->point, idx);
	if (x->sharded) /* the point's index, which --merge checks */
		fprintf(stdout, "%ld,", r->point);
	for (size_t a = 0; a < x->naxes; a++) {
		cvt_sweep_format_value(x->axes[a].param, x->axes[a].values[idx[a]], buf, sizeof buf);
		fprintf(stdout, "%s%s", a ? "," : "", buf);
	}
	for (size_t m = 0; m < x->metrics.n; m++) {
		if (x->naxes || m)
			fputc(',', stdout);
		if (!r->ok)
			continue;
		if (x->metrics.v[m]->is_count)
			cvt_summary_format_value(x->metrics.v[m], r->metrics[m], buf, sizeof buf);
		else
			cvt_csv_number(r->metrics[m], buf);
		fputs(buf, stdout);
	}
	if (x->naxes || x->metrics.n)
		fputc(',', stdout);
	if (!r->ok)
		put_field(stdout, r->error);
	fputc('\n', stdout);
	x->rows++;
	if (ferror(stdout)) {
		x->write_errno = errno ? errno : EIO;
		return 1;
	}
	return 0;
}

static void header(struct sweep *x, long count)
{
	if (x->header_done)
		return;
	if (x->sharded) /* which points this part holds, of which sweep, for --merge */
		cvt_sweep_shard_head(stdout, x->shard_k, x->shard_n, count, x->case_id, x->axes, x->naxes);
	for (size_t a = 0; a < x->naxes; a++)
		printf("%s,", x->axes[a].param->name);
	/* "t_0_50 [s]" with --units (as run --units: none for a dimensionless
	 * key); the axes' columns stay the parameters' names, which --merge
	 * checks against the '# vary' lines */
	for (size_t m = 0; m < x->metrics.n; m++) {
		const struct cvt_summary_key *k = x->metrics.v[m];
		if (x->units && strcmp(k->unit, "-"))
			printf("%s [%s],", k->name, k->unit);
		else
			printf("%s,", k->name);
	}
	printf("error\n");
	x->header_done = 1;
}

/* The pool is up: the CSV may start. */
static void on_ready(void *ctx)
{
	struct sweep *x = ctx;
	header(x, x->count);
}

/* Runs the points; the signal handler is in place before anything prints,
 * so SIGINT stops cleanly (also in the background, where it came ignored). */
static int execute(struct sweep *x, long count, struct cvt_error *err)
{
	struct cvt_signals saved;
	interrupted = 0;
	cvt_signals_catch(&saved, on_signal, CVT_SIGNALS_ONCE);
	x->count = count;
	int room = cvt_pool_fd_capacity();
	long points = cvt_sweep_shard_size(count, x->shard_k, x->shard_n);
	if (x->jobs > room && points > room) {
		struct rlimit rl;
		getrlimit(RLIMIT_NOFILE, &rl);
		fprintf(stderr, "cvtbench: sweep: %d worker%s, not %d: the limit of %llu open files "
			"(ulimit -n) leaves room for no more\n", room, room == 1 ? "" : "s", x->jobs,
			(unsigned long long)rl.rlim_cur);
		x->jobs = room;
	}
	struct cvt_pool run = {
		.count = count, .shard_k = x->shard_k, .shard_n = x->shard_n,
		.nmetrics = x->metrics.n, .jobs = x->jobs,
		.point = point_fn, .point_ctx = x, .row = row_fn, .row_ctx = x,
		.ready = on_ready, .stop = &interrupted,
	};
	int rc = cvt_pool_run(&run, err);
	cvt_signals_restore(&saved);
	return rc;
}

static int report(const struct sweep *x, int rc, long count, const struct cvt_error *err)
{
	errno = 0;
	if (fflush(stdout) || ferror(stdout) || x->write_errno) {
		int e = x->write_errno ? x->write_errno : errno ? errno : EIO;
		return cvt_cli_failf(CVT_EXIT_RUNTIME, "sweep: cannot write standard output: %s", strerror(e));
	}
	long total = cvt_sweep_shard_size(count, x->shard_k, x->shard_n);
	switch (rc) {
	case CVT_POOL_OK:
		return CVT_EXIT_OK;
	case CVT_POOL_FAILED_POINTS:
		return cvt_cli_failf(CVT_EXIT_RUNTIME, "sweep: some points failed (see the error column)");
	case CVT_POOL_STOPPED:
		if (interrupted)
			return cvt_cli_failf(128 + interrupted, "sweep: interrupted after %ld of %ld points (%s)",
					     x->rows, total, cvt_signal_name(interrupted));
		return cvt_cli_failf(CVT_EXIT_RUNTIME, "sweep: stopped after %ld of %ld points", x->rows, total);
	default:
		return cvt_cli_fail(CVT_EXIT_RUNTIME, err);
	}
}

/* The case with the --set options; a varied cross-constrained parameter
 * leaves the start's constraints to each point. */
/* The relative lists as absolute values: each *X or /X item applied to the
 * value after the scenario's t = 0 commands and --set (as --set k_s=*X
 * would), then read as any list (its range checks, its messages); the CSV
 * and the shards name points by these values. */
static int resolve_relative(struct sweep *x)
{
	for (size_t a = 0; a < x->naxes; a++) {
		if (!x->relative[a])
			continue;
		const struct cvt_param_info *pi = x->axes[a].param;
		double base = cvt_param_get(&x->cs.start, pi);
		char text[4096];
		int used = snprintf(text, sizeof text, "%s=", pi->name);
		const char *item = strchr(x->relative[a], '=') + 1;
		for (size_t k = 0; item; k++) {
			const char *end = strchr(item, ',');
			char buf[128];
			snprintf(buf, sizeof buf, "%.*s", (int)(end ? (size_t)(end - item) : strlen(item)), item);
			double v, f;
			struct cvt_error err;
			if (buf[0] == '*' || buf[0] == '/') {
				char what[160];
				snprintf(what, sizeof what, "%s %s", pi->name, buf);
				if (cvt_parse_number(buf + 1, &f))
					return cvt_cli_failf(CVT_EXIT_USAGE, "--vary %s: invalid value '%s': not a number",
							     pi->name, buf);
				if (cvt_set_op_result(buf[0] == '*' ? CVT_OP_MUL : CVT_OP_DIV, base, f, what, &v, &err))
					return cvt_cli_failf(CVT_EXIT_USAGE, "--vary %s", err.msg);
				char num[64];
				cvt_sweep_format_value(pi, v, num, sizeof num);
				used += snprintf(text + used, sizeof text - (size_t)used, "%s%s", k ? "," : "", num);
			} else {
				used += snprintf(text + used, sizeof text - (size_t)used, "%s%s", k ? "," : "", buf);
			}
			if (used >= (int)sizeof text)
				return cvt_cli_failf(CVT_EXIT_USAGE, "--vary %s: too long a list", pi->name);
			item = end ? end + 1 : NULL;
		}
		struct cvt_error err;
		if (cvt_sweep_axis_parse(&x->axes[a], text, &err))
			return cvt_cli_fail(CVT_EXIT_USAGE, &err);
	}
	return CVT_EXIT_OK;
}

static void hash_bytes(unsigned long long *h, const void *p, size_t n)
{
	const unsigned char *c = p;
	for (size_t k = 0; k < n; k++) /* FNV-1a */
		*h = (*h ^ c[k]) * 1099511628211ULL;
}

static void hash_text(unsigned long long *h, const char *text)
{
	hash_bytes(h, text, strlen(text) + 1);
}

static void hash_number(unsigned long long *h, double v)
{
	char buf[40];
	snprintf(buf, sizeof buf, "%.17g", v);
	hash_text(h, buf);
}

/* What makes two shards' points the same runs besides the axes: every
 * parameter at t = 0 (the scenario's and --set's), the timed commands and
 * --strict, hashed (the shard carries it for --merge to compare). */
static void case_id(struct sweep *x)
{
	unsigned long long h = 14695981039346656037ULL;
	size_t n;
	const struct cvt_param_info *table = cvt_param_table(&n);
	for (size_t k = 0; k < n; k++) {
		hash_text(&h, table[k].name);
		hash_number(&h, cvt_param_get(&x->cs.start, &table[k]));
	}
	const struct cvt_scenario *sc = &x->cs.sc;
	for (size_t k = sc->n_start; k < sc->n; k++) {
		const struct cvt_command *c = &sc->cmds[k];
		int kind[4] = { (int)c->kind, (int)c->op, (int)c->sw, c->key };
		hash_bytes(&h, kind, sizeof kind);
		hash_text(&h, c->param ? c->param->name : "");
		hash_number(&h, c->value);
		hash_number(&h, c->at);
		for (int a = 0; a < c->argc; a++)
			hash_text(&h, c->argv[a]);
	}
	hash_bytes(&h, &x->strict, sizeof x->strict);
	snprintf(x->case_id, sizeof x->case_id, "%016llx", h);
}

static int prepare(struct sweep *x, const char *path)
{
	unsigned flags = 0;
	for (size_t a = 0; a < x->naxes; a++)
		if (x->axes[a].param->flags & CVT_PARAM_CROSS)
			flags |= CVT_CASE_VARIED_CROSS;
	int status = cvt_cli_prepare(&x->cs, path, NULL, &x->sets, flags);
	memcpy(x->point_sets, x->sets.v, x->sets.n * sizeof *x->sets.v);
	if (!status)
		status = resolve_relative(x);
	/* an axis the ratio law refuses at every point is bad input, as
	 * --set is (the rule of validation: cvt_forces_refuses) */
	int law_varied = 0;
	for (size_t a = 0; a < x->naxes; a++)
		law_varied |= !strcmp(x->axes[a].param->name, "ratio_law");
	for (size_t a = 0; a < x->naxes && !status && !law_varied; a++) {
		struct cvt_error err;
		if (cvt_forces_refuses(&x->cs.start, -1, x->axes[a].param, &err))
			status = cvt_cli_failf(CVT_EXIT_USAGE, "--vary %s: %s", x->axes[a].param->name, err.msg);
	}
	if (!status)
		case_id(x);
	return status;
}

static const struct cvt_command_spec spec = {
	.name = "sweep",
	.synopsis = "[SCENARIO] --vary NAME=LIST|FROM:TO:STEP [--vary ...]\n"
		    "[--metric KEY]... [--set NAME=VALUE]... [--jobs N] [--shard K/N] [--strict] [--units]\n"
		    "--merge FILE...",
	.about = "Runs SCENARIO (default: the study's default case) once per point of the\n"
		 "product of the --vary axes; prints CSV: the varied parameters, the metrics, error.",
	.notes = "--merge FILE... joins the shards' CSV into the whole sweep, in point order.\n"
		 "Exit status: 0, 1 when some points failed, 2 for bad input; SIGINT, SIGTERM\n"
		 "or SIGHUP stop the workers, keep the rows complete, and end the sweep by\n"
		 "that signal (130, 143, 129).",
	.operand = "scenario",
	.max_operands = 1,
};

int cvt_cli_sweep(int argc, char **argv)
{
	for (int k = 1; k < argc && strcmp(argv[k], "--"); k++)
		if (!strcmp(argv[k], "--merge"))
			return cvt_cli_sweep_merge(argc, argv);
	static struct sweep x;
	memset(&x, 0, sizeof x);
	x.jobs = cvt_pool_default_jobs();
	x.shard_k = x.shard_n = 1;
	const struct cvt_opt opts[] = {
		{ "vary", 0, CVT_OPT_CALL, "NAME=V1,V2,...", "values of a parameter (words for word parameters;\n"
		  "*X, /X: the case's value scaled); NAME=FROM:TO:STEP:\n"
		  "a grid, TO included when on it", &x, add_axis },
		{ "metric", 0, CVT_OPT_CALL, "KEY[,KEY...]", "summary keys to report (default: all; the mechanical\n"
		  "CVT's only when some point has a clutch, the forces law,\n"
		  "the engine curve or belt_check: nan at points without)", &x.metrics, cvt_key_list_add },
		{ "set", 0, CVT_OPT_SET, "NAME=VALUE", "a parameter for every point; repeatable", &x.sets, NULL },
		{ "jobs", 'j', CVT_OPT_CALL, "N", "worker processes (default: the number of cores)", &x, set_jobs },
		{ "shard", 0, CVT_OPT_CALL, "K/N", "only points p with p mod N = K-1 (1 <= K <= N);\n"
		  "the CSV opens with '# cvtbench sweep shard K/N of T points',\n"
		  "'# case ID' and '# vary NAME=LIST' lines, and a\n"
		  "first column 'point' (what --merge checks)", &x, set_shard },
		{ "strict", 0, CVT_OPT_FLAG, NULL, "a point whose belt_use exceeds 1 (the belt would slip)\n"
		  "fails (its message in the error column)", &x.strict, NULL },
		{ "units", 0, CVT_OPT_FLAG, NULL, "each metric column's header with its unit ('t_0_50 [s]';\n"
		  "none for dimensionless keys)", &x.units, NULL },
		CVT_OPT_END,
	};
	struct cvt_operands args;
	struct cvt_error err;
	int status = cvt_options_parse(&spec, opts, argc, argv, &args);
	if (status == CVT_OPTIONS_GO) {
		long count = cvt_sweep_count(x.axes, x.naxes);
		status = count == 0 ? cvt_cli_failf(CVT_EXIT_USAGE, "sweep: more than %ld points", CVT_SWEEP_MAX_POINTS)
				    : prepare(&x, args.n ? args.v[0] : NULL);
		if (status == CVT_EXIT_OK && x.metrics.n == 0)
			default_metrics(&x);
		if (status == CVT_EXIT_OK)
			status = report(&x, execute(&x, count, &err), count, &err);
	}
	cvt_case_free(&x.cs);
	for (size_t a = 0; a < x.naxes; a++)
		cvt_sweep_axis_free(&x.axes[a]);
	if (status > 128 && interrupted)
		cvt_signals_die(interrupted);
	return status;
}
