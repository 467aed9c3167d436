#include "cvtbench/analysis/sweep.h"
#include "cvtbench/core/channels.h"
#include "cvtbench/core/params.h" /* cvt_parse_range: the one FROM:TO:STEP grid */

#include <errno.h>
#include <math.h>
#include <poll.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

/* ---- axes ---------------------------------------------------------- */

void cvt_sweep_axis_free(struct cvt_sweep_axis *ax)
{
	free(ax->values);
	ax->values = NULL;
	ax->n = 0;
}

int cvt_sweep_format_value(const struct cvt_param_info *pi, double value,
			   char *buf, size_t size)
{
	if (pi->kind == CVT_PARAM_WORD) {
		long k = (long)value;
		const char *w = "?";
		for (long j = 0; pi->words[j]; j++)
			if (j == k)
				w = pi->words[j];
		return snprintf(buf, size, "%s", w);
	}
	int n = snprintf(buf, size, "%.15g", value);
	if (n > 0 && (size_t)n < size && strtod(buf, NULL) == value)
		return n;
	return snprintf(buf, size, "%.17g", value);
}

/* from + k step, rounded to 12 significant digits (a tidy decimal). */
static double grid_value(double from, double step, long k)
{
	char buf[64];
	snprintf(buf, sizeof buf, "%.12g", from + (double)k * step);
	return strtod(buf, NULL);
}

int cvt_sweep_axis_parse(struct cvt_sweep_axis *ax, const char *text,
			 struct cvt_error *err)
{
	memset(ax, 0, sizeof *ax);
	const char *eq = strchr(text, '=');
	if (!eq)
		return cvt_error_set(err, "--vary '%s' must be NAME=LIST or NAME=FROM:TO:STEP", text);
	char name[64];
	size_t len = (size_t)(eq - text);
	if (len == 0 || len >= sizeof name)
		return cvt_error_set(err, "--vary '%s' must be NAME=LIST or NAME=FROM:TO:STEP", text);
	memcpy(name, text, len);
	name[len] = '\0';
	const struct cvt_param_info *pi = cvt_param_find(name);
	if (!pi) {
		const char *close = cvt_param_suggest(name);
		if (close)
			return cvt_error_set(err, "--vary: unknown parameter '%s' (did you mean '%s'?)", name, close);
		return cvt_error_set(err, "--vary: unknown parameter '%s' (see 'cvtbench params')", name);
	}
	const char *list = eq + 1;
	if (!*list)
		return cvt_error_set(err, "--vary %s: no values", name);
	ax->param = pi;

	int is_range = pi->kind == CVT_PARAM_REAL && strchr(list, ':') && !strchr(list, ',');
	if (is_range) {
		double from, to, step;
		long count;
		struct cvt_error e;
		if (cvt_parse_range(list, &from, &to, &step, &count, &e))
			return cvt_error_set(err, "--vary %s: %s", name, e.msg);
		ax->values = malloc((size_t)count * sizeof *ax->values);
		if (!ax->values)
			return cvt_error_set(err, "--vary %s: out of memory for %ld values", name, count);
		for (long k = 0; k < count; k++)
			ax->values[k] = grid_value(from, step, k);
		ax->n = (size_t)count;
	} else {
		size_t items = 1;
		for (const char *c = list; *c; c++)
			items += *c == ',';
		ax->values = malloc(items * sizeof *ax->values);
		if (!ax->values)
			return cvt_error_set(err, "--vary %s: out of memory", name);
		const char *item = list;
		for (size_t k = 0; k < items; k++) {
			const char *end = strchr(item, ',');
			size_t ilen = end ? (size_t)(end - item) : strlen(item);
			char buf[128];
			if (ilen == 0 || ilen >= sizeof buf) {
				cvt_sweep_axis_free(ax);
				return cvt_error_set(err, "--vary %s: empty or overlong value in '%s'", name, list);
			}
			memcpy(buf, item, ilen);
			buf[ilen] = '\0';
			struct cvt_error e;
			if (cvt_param_parse(pi, buf, &ax->values[k], &e)) {
				cvt_sweep_axis_free(ax);
				return cvt_error_set(err, "--vary %s: %s", name, e.msg);
			}
			item = end ? end + 1 : item + ilen;
		}
		ax->n = items;
	}
	for (size_t k = 0; k < ax->n; k++) {
		struct cvt_error e;
		if (cvt_param_check(pi, ax->values[k], &e)) {
			cvt_sweep_axis_free(ax);
			return cvt_error_set(err, "--vary %s: %s", name, e.msg);
		}
	}
	return 0;
}

long cvt_sweep_count(const struct cvt_sweep_axis *axes, size_t naxes)
{
	long n = 1;
	for (size_t a = 0; a < naxes; a++) {
		if (axes[a].n == 0 || (double)n * (double)axes[a].n > (double)CVT_SWEEP_MAX_POINTS)
			return 0;
		n *= (long)axes[a].n;
	}
	return n;
}

void cvt_sweep_point(const struct cvt_sweep_axis *axes, size_t naxes, long p,
		     size_t *index)
{
	for (size_t a = naxes; a-- > 0;) {
		index[a] = (size_t)(p % (long)axes[a].n);
		p /= (long)axes[a].n;
	}
}

int cvt_sweep_shard_parse(const char *text, long *k, long *n, struct cvt_error *err)
{
	char *end;
	errno = 0;
	long a = strtol(text, &end, 10);
	if (end == text || *end != '/' || errno)
		goto bad;
	const char *second = end + 1;
	long b = strtol(second, &end, 10);
	if (end == second || *end || errno)
		goto bad;
	if (b < 1 || a < 1 || a > b)
		goto bad;
	*k = a;
	*n = b;
	return 0;
bad:
	return cvt_error_set(err, "--shard '%s' must be K/N with 1 <= K <= N", text);
}

long cvt_sweep_shard_size(long count, long k, long n)
{
	return count >= k ? (count - k) / n + 1 : 0;
}

int cvt_sweep_default_jobs(void)
{
	long n = sysconf(_SC_NPROCESSORS_ONLN);
	return n < 1 ? 1 : (n > 1024 ? 1024 : (int)n);
}

/* ---- running -------------------------------------------------------- */

static void run_point(const struct cvt_sweep_run *run, long p, struct cvt_sweep_result *r)
{
	struct cvt_error e;
	memset(r, 0, sizeof *r);
	r->point = p;
	e.msg[0] = '\0';
	if (run->point(run->point_ctx, p, r->metrics, &e) == 0) {
		r->ok = 1;
	} else {
		r->ok = 0;
		snprintf(r->error, sizeof r->error, "%s", e.msg[0] ? e.msg : "failed");
	}
}

static int is_stopped(const struct cvt_sweep_run *run)
{
	return run->stop && *run->stop;
}

static int serial(const struct cvt_sweep_run *run)
{
	int failed = 0;
	for (long p = run->shard_k - 1; p < run->count; p += run->shard_n) {
		if (is_stopped(run))
			return CVT_SWEEP_STOPPED;
		struct cvt_sweep_result r;
		run_point(run, p, &r);
		failed |= !r.ok;
		if (run->row(run->row_ctx, &r))
			return CVT_SWEEP_STOPPED;
	}
	return is_stopped(run) ? CVT_SWEEP_STOPPED : failed ? CVT_SWEEP_FAILED_POINTS : CVT_SWEEP_OK;
}

/* What a worker sends back: the point's shard position and its result. */
struct record {
	int64_t q;
	struct cvt_sweep_result r;
};

struct worker {
	pid_t pid;
	int cmd, res;       /* parent's ends: write points, read records */
	long busy;          /* shard position in flight, -1 when idle */
	size_t got;         /* bytes of the record read so far */
	struct record rec;
};

static int write_all(int fd, const void *buf, size_t n)
{
	const char *p = buf;
	while (n > 0) {
		ssize_t w = write(fd, p, n);
		if (w < 0) {
			if (errno == EINTR)
				continue;
			return -1;
		}
		p += w;
		n -= (size_t)w;
	}
	return 0;
}

static int read_all(int fd, void *buf, size_t n)
{
	char *p = buf;
	while (n > 0) {
		ssize_t r = read(fd, p, n);
		if (r < 0 && errno == EINTR)
			continue;
		if (r <= 0)
			return -1;
		p += r;
		n -= (size_t)r;
	}
	return 0;
}

/* The worker's life: point numbers in, records out, until EOF. */
static void worker_main(const struct cvt_sweep_run *run, int cmd, int res)
{
	signal(SIGINT, SIG_DFL);
	signal(SIGTERM, SIG_DFL);
	signal(SIGPIPE, SIG_DFL);
	int64_t q;
	while (read_all(cmd, &q, sizeof q) == 0) {
		struct record rec;
		memset(&rec, 0, sizeof rec);
		rec.q = q;
		run_point(run, run->shard_k - 1 + (long)q * run->shard_n, &rec.r);
		if (write_all(res, &rec, sizeof rec))
			break;
	}
	_exit(0);
}

static int spawn(const struct cvt_sweep_run *run, struct worker *w,
		 struct worker *all, int nall, struct cvt_error *err)
{
	int to[2], from[2];
	if (pipe(to))
		return cvt_error_set(err, "sweep: cannot create a pipe: %s", strerror(errno));
	if (pipe(from)) {
		close(to[0]);
		close(to[1]);
		return cvt_error_set(err, "sweep: cannot create a pipe: %s", strerror(errno));
	}
	fflush(NULL);
	pid_t pid = fork();
	if (pid < 0) {
		int e = errno;
		close(to[0]);
		close(to[1]);
		close(from[0]);
		close(from[1]);
		return cvt_error_set(err, "sweep: cannot start a worker: %s", strerror(e));
	}
	if (pid == 0) {
		close(to[1]);
		close(from[0]);
		for (int k = 0; k < nall; k++) /* other workers' pipes: not ours */
			if (all[k].pid > 0) {
				close(all[k].cmd);
				close(all[k].res);
			}
		worker_main(run, to[0], from[1]);
	}
	close(to[0]);
	close(from[1]);
	w->pid = pid;
	w->cmd = to[1];
	w->res = from[0];
	w->busy = -1;
	w->got = 0;
	return 0;
}

/* Closes a worker's pipes and reaps it; describes how it ended. Returns
 * the signal that killed it, or 0. */
static int reap(struct worker *w, char *why, size_t size)
{
	close(w->cmd);
	close(w->res);
	int st = 0;
	while (waitpid(w->pid, &st, 0) < 0 && errno == EINTR)
		;
	if (why) {
		if (WIFSIGNALED(st))
			snprintf(why, size, "worker died: signal %d (%s)", WTERMSIG(st), strsignal(WTERMSIG(st)));
		else
			snprintf(why, size, "worker died: exit status %d", WEXITSTATUS(st));
	}
	w->pid = -1;
	return WIFSIGNALED(st) ? WTERMSIG(st) : 0;
}

static void stop_all(struct worker *ws, int n)
{
	for (int k = 0; k < n; k++)
		if (ws[k].pid > 0)
			kill(ws[k].pid, SIGTERM);
	for (int k = 0; k < n; k++)
		if (ws[k].pid > 0)
			reap(&ws[k], NULL, 0);
}

struct ring {
	struct cvt_sweep_result *slot;
	unsigned char *full;
	long size;
};

static int pool(const struct cvt_sweep_run *run, long m, int jobs, struct cvt_error *err)
{
	struct worker *ws = calloc((size_t)jobs, sizeof *ws);
	struct pollfd *pfd = calloc((size_t)jobs, sizeof *pfd);
	struct ring ring = { 0 };
	ring.size = (long)jobs * CVT_SWEEP_WINDOW;
	if (ring.size > m)
		ring.size = m;
	ring.slot = calloc((size_t)ring.size, sizeof *ring.slot);
	ring.full = calloc((size_t)ring.size, 1);
	int status = CVT_SWEEP_OK, failed = 0;
	if (!ws || !pfd || !ring.slot || !ring.full) {
		status = cvt_error_set(err, "sweep: out of memory");
		goto out;
	}
	for (int k = 0; k < jobs; k++)
		ws[k].pid = -1;
	void (*old_pipe)(int) = signal(SIGPIPE, SIG_IGN);
	for (int k = 0; k < jobs; k++) {
		if (spawn(run, &ws[k], ws, jobs, err)) {
			status = CVT_SWEEP_ERROR;
			goto stop;
		}
	}

	long next = 0, delivered = 0;
	while (delivered < m) {
		if (is_stopped(run)) {
			status = CVT_SWEEP_STOPPED;
			goto stop;
		}
		/* hand out points to idle workers, within the window */
		for (int k = 0; k < jobs; k++) {
			if (ws[k].busy >= 0 || next >= m || next >= delivered + ring.size)
				continue;
			int64_t q = next;
			if (write_all(ws[k].cmd, &q, sizeof q) == 0) {
				ws[k].busy = next++;
				ws[k].got = 0;
			}
			/* a failed write means the worker is gone: poll sees EOF */
		}
		int np = 0;
		for (int k = 0; k < jobs; k++) {
			pfd[k].fd = ws[k].busy >= 0 ? ws[k].res : -1;
			pfd[k].events = POLLIN;
			pfd[k].revents = 0;
			np += ws[k].busy >= 0;
		}
		if (np == 0) {
			status = cvt_error_set(err, "sweep: no worker is running");
			goto stop;
		}
		if (poll(pfd, (nfds_t)jobs, -1) < 0) {
			if (errno == EINTR)
				continue;
			status = cvt_error_set(err, "sweep: poll failed: %s", strerror(errno));
			goto stop;
		}
		for (int k = 0; k < jobs; k++) {
			struct worker *w = &ws[k];
			if (w->busy < 0 || !(pfd[k].revents & (POLLIN | POLLHUP | POLLERR)))
				continue;
			ssize_t r = read(w->res, (char *)&w->rec + w->got, sizeof w->rec - w->got);
			if (r < 0 && errno == EINTR)
				continue;
			long q = w->busy;
			struct cvt_sweep_result *slot = &ring.slot[q % ring.size];
			if (r <= 0) {
				/* died mid-point: record it, replace the worker */
				memset(slot, 0, sizeof *slot);
				slot->point = run->shard_k - 1 + q * run->shard_n;
				if (reap(w, slot->error, sizeof slot->error) == SIGINT) {
					/* Ctrl-C reached the workers first: the sweep
					 * is stopping, this point did not fail */
					status = CVT_SWEEP_STOPPED;
					goto stop;
				}
				ring.full[q % ring.size] = 1;
				if (!is_stopped(run) && spawn(run, w, ws, jobs, err)) {
					status = CVT_SWEEP_ERROR;
					goto stop;
				}
				continue;
			}
			w->got += (size_t)r;
			if (w->got < sizeof w->rec)
				continue;
			*slot = w->rec.r;
			ring.full[q % ring.size] = 1;
			w->busy = -1;
		}
		/* deliver what is complete, in order */
		while (delivered < m && ring.full[delivered % ring.size]) {
			struct cvt_sweep_result *r = &ring.slot[delivered % ring.size];
			failed |= !r->ok;
			ring.full[delivered % ring.size] = 0;
			delivered++;
			if (run->row(run->row_ctx, r)) {
				status = CVT_SWEEP_STOPPED;
				goto stop;
			}
		}
	}
	status = failed ? CVT_SWEEP_FAILED_POINTS : CVT_SWEEP_OK;
	/* normal end: closing the command pipes lets the workers exit */
	for (int k = 0; k < jobs; k++)
		if (ws[k].pid > 0)
			reap(&ws[k], NULL, 0);
stop:
	stop_all(ws, jobs);
	signal(SIGPIPE, old_pipe);
out:
	free(ws);
	free(pfd);
	free(ring.slot);
	free(ring.full);
	return status;
}

int cvt_sweep_execute(const struct cvt_sweep_run *run, struct cvt_error *err)
{
	if (run->nmetrics > CVT_SWEEP_MAX_METRICS)
		return cvt_error_set(err, "sweep: more than %d metrics", CVT_SWEEP_MAX_METRICS);
	if (run->shard_n < 1 || run->shard_k < 1 || run->shard_k > run->shard_n)
		return cvt_error_set(err, "sweep: bad shard %ld/%ld", run->shard_k, run->shard_n);
	long m = cvt_sweep_shard_size(run->count, run->shard_k, run->shard_n);
	int jobs = run->jobs;
	if (jobs > m)
		jobs = (int)m;
	if (jobs <= 1)
		return serial(run);
	return pool(run, m, jobs, err);
}

/* ---- cases ---------------------------------------------------------- */

int cvt_case_load(struct cvt_case *c, const char *path, struct cvt_diags *d)
{
	memset(c, 0, sizeof *c);
	if (!path) {
		c->is_default = 1;
		snprintf(c->label, sizeof c->label, "default");
		return cvt_scenario_load_string(&c->sc, "default", "", 0, NULL, 0, d);
	}
	const char *base = strrchr(path, '/');
	base = base ? base + 1 : path;
	size_t len = strlen(base);
	if (len > 4 && !strcmp(base + len - 4, ".scn"))
		len -= 4;
	if (!strcmp(path, "-"))
		snprintf(c->label, sizeof c->label, "stdin");
	else
		snprintf(c->label, sizeof c->label, "%.*s", (int)(len < 127 ? len : 127), base);
	return cvt_scenario_load_file(&c->sc, path, d);
}

void cvt_case_free(struct cvt_case *c)
{
	cvt_scenario_free(&c->sc);
}

int cvt_case_check(const struct cvt_case *c, const char *const *overrides,
		   size_t n, struct cvt_params *p, struct cvt_diags *d)
{
	size_t before = d->n;
	int rc = cvt_scenario_validate(&c->sc, NULL, overrides, n, p, d);
	if (c->is_default)
		for (size_t k = before; k < d->n; k++)
			d->v[k].file = NULL;
	return rc;
}

int cvt_case_run(const struct cvt_case *c, const char *const *overrides, size_t n,
		 const struct cvt_case_sampler *samplers, size_t nsamplers,
		 struct cvt_summary *s, struct cvt_error *err)
{
	struct cvt_diags d = { 0 };
	struct cvt_params p;
	if (cvt_case_check(c, overrides, n, &p, &d)) {
		char line[CVT_ERROR_MAX] = "invalid parameters";
		if (d.n)
			cvt_diag_format(&d.v[0], line, sizeof line);
		if (d.n > 1)
			cvt_error_set(err, "%s (and %zu more)", line, d.n - 1);
		else
			cvt_error_set(err, "%s", line);
		cvt_diags_free(&d);
		if (s)
			cvt_summary_release(s);
		return 2;
	}
	cvt_diags_free(&d);
	for (size_t k = 0; p.ratio_law == CVT_LAW_FORCES && k < n; k++)
		if (!strncmp(overrides[k], "rate=", 5)) {
			cvt_error_set(err, "rate does not apply with ratio_law = forces: the rollers, the contra "
				      "spring and the torque cam set the ratio (vary the throttle instead)");
			if (s)
				cvt_summary_release(s);
			return 2;
		}
	struct cvt_sim *sim;
	if (cvt_sim_create(&sim, &p, err)) {
		if (s)
			cvt_summary_release(s);
		return 2;
	}
	int rc = 0;
	for (size_t k = 0; k < nsamplers && rc == 0; k++)
		if (cvt_sim_add_sampler(sim, samplers[k].every, samplers[k].with_geometry,
					samplers[k].fn, samplers[k].ctx, err))
			rc = 2;
	if (rc == 0 && s && cvt_summary_attach(s, sim, err))
		rc = 1;
	struct cvt_player pl;
	if (rc == 0 && (cvt_player_start(&pl, &c->sc, sim, NULL, NULL, err) ||
			cvt_player_run(&pl, err)))
		rc = 1;
	if (s) {
		if (rc == 0)
			cvt_summary_finish(s, sim);
		else
			cvt_summary_release(s);
	}
	cvt_sim_free(sim);
	return rc;
}

void cvt_samples_free(struct cvt_samples *s)
{
	free(s->v);
	s->v = NULL;
	s->n = s->cap = 0;
}

static void collect_sample(void *ctx, const struct cvt_point *pt)
{
	struct cvt_samples *s = ctx;
	if (s->failed)
		return;
	size_t w = s->nch + 1;
	if (s->n == s->cap) {
		size_t cap = s->cap ? 2 * s->cap : 1024;
		double *v = realloc(s->v, cap * w * sizeof *v);
		if (!v) {
			s->failed = 1;
			return;
		}
		s->v = v;
		s->cap = cap;
	}
	size_t nt;
	const struct cvt_channel_info *tab = cvt_channel_table(&nt);
	double *row = s->v + s->n * w;
	row[0] = pt->t;
	for (size_t k = 0; k < s->nch; k++)
		row[k + 1] = tab[s->channels[k]].get(pt);
	s->n++;
}

int cvt_case_collect(const struct cvt_case *c, const char *const *overrides, size_t n,
		     double every, const int *channels, size_t nch,
		     struct cvt_samples *out, struct cvt_error *err)
{
	memset(out, 0, sizeof *out);
	out->channels = channels;
	out->nch = nch;
	size_t nt;
	const struct cvt_channel_info *tab = cvt_channel_table(&nt);
	int geom = 0;
	for (size_t k = 0; k < nch; k++)
		geom |= tab[channels[k]].needs_geometry;
	struct cvt_case_sampler sm = { every, geom, collect_sample, out };
	int rc = cvt_case_run(c, overrides, n, &sm, 1, NULL, err);
	if (rc == 0 && out->failed) {
		cvt_error_set(err, "out of memory for %zu samples", out->n);
		rc = 1;
	}
	return rc;
}
