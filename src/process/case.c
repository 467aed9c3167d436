/*
 * Cases (case.h): load + validate once, then run as often as asked.
 */
#include "cvtbench/process/case.h"
#include "cvtbench/core/channels.h"
#include "cvtbench/core/grow.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static void set_label(struct cvt_case *c, const char *path)
{
	if (!path) {
		snprintf(c->label, sizeof c->label, "default");
		return;
	}
	if (!strcmp(path, "-")) {
		snprintf(c->label, sizeof c->label, "stdin");
		return;
	}
	const char *base = strrchr(path, '/');
	base = base ? base + 1 : path;
	size_t len = strlen(base);
	if (len > 4 && !strcmp(base + len - 4, ".scn"))
		len -= 4;
	snprintf(c->label, sizeof c->label, "%.*s", (int)(len < 127 ? len : 127), base);
}

/* Validation of the default case: its errors come from the overrides and
 * the parameters, not from a file the user has. */
static int validate(const struct cvt_case *c, const struct cvt_params *base,
		    const char *const *overrides, size_t n, unsigned flags,
		    struct cvt_params *p, struct cvt_diags *d)
{
	size_t before = d->n;
	int rc = cvt_scenario_validate_flags(&c->sc, base, overrides, n, flags, p, d);
	if (c->is_default)
		for (size_t k = before; k < d->n; k++)
			d->v[k].file = NULL;
	return rc;
}

int cvt_case_prepare(struct cvt_case *c, const char *path, const struct cvt_params *base,
		     const char *const *overrides, size_t n, unsigned flags,
		     struct cvt_diags *d)
{
	memset(c, 0, sizeof *c);
	c->is_default = !path;
	set_label(c, path);
	int bad = path ? cvt_scenario_load_file(&c->sc, path, d)
		       : cvt_scenario_load_string(&c->sc, "default", "", 0, NULL, 0, d);
	/* validated even when the load failed: the overrides' errors are
	 * reported together with the file's */
	unsigned vflags = flags & CVT_CASE_VARIED_CROSS ? CVT_VALIDATE_NO_START_CROSS : 0;
	bad |= validate(c, base, overrides, n, vflags, &c->start, d);
	return bad || d->n || d->truncated ? -1 : 0;
}

void cvt_case_free(struct cvt_case *c)
{
	cvt_scenario_free(&c->sc);
}

int cvt_case_make_sim(const struct cvt_case *c, struct cvt_sim **sim, struct cvt_error *err)
{
	return cvt_sim_create(sim, &c->start, err);
}

int cvt_case_run(const struct cvt_case *c, const char *const *overrides, size_t n,
		 const struct cvt_case_sampler *samplers, size_t nsamplers,
		 struct cvt_summary *s, struct cvt_error *err)
{
	struct cvt_diags d = { 0 };
	struct cvt_params p;
	if (validate(c, NULL, overrides, n, 0, &p, &d)) {
		char line[CVT_ERROR_MAX] = "invalid parameters";
		cvt_diags_sort(&d);
		if (d.n)
			cvt_diag_format(&d.v[0], line, sizeof line);
		if (d.n > 1)
			cvt_error_set(err, "%s (and %zu more)", line, d.n - 1);
		else
			cvt_error_set(err, "%s", line);
		cvt_diags_free(&d);
		if (s)
			cvt_summary_release(s);
		return CVT_CASE_INVALID;
	}
	cvt_diags_free(&d);
	struct cvt_sim *sim;
	if (cvt_sim_create(&sim, &p, err)) {
		if (s)
			cvt_summary_release(s);
		return CVT_CASE_INVALID;
	}
	int rc = CVT_CASE_OK;
	for (size_t k = 0; k < nsamplers && rc == CVT_CASE_OK; k++)
		if (cvt_sim_add_sampler(sim, samplers[k].every, samplers[k].with_geometry,
					samplers[k].fn, samplers[k].ctx, err))
			rc = CVT_CASE_INVALID;
	if (rc == CVT_CASE_OK && s && cvt_summary_attach(s, sim, err))
		rc = CVT_CASE_FAILED;
	struct cvt_player pl;
	if (rc == CVT_CASE_OK && (cvt_player_start(&pl, &c->sc, sim, NULL, NULL, err) ||
				  cvt_player_run(&pl, err)))
		rc = CVT_CASE_FAILED;
	for (size_t k = 0; k < nsamplers && rc == CVT_CASE_OK; k++) {
		const struct cvt_case_sampler *sm = &samplers[k];
		double t_end = cvt_sim_time(sim), on_grid = round(t_end / sm->every) * sm->every;
		/* on the grid the sampler's last row is t_end itself (sim.c) */
		if (sm->end_row && fabs(on_grid - t_end) > 1e-12 * (t_end > 1 ? t_end : 1)) {
			struct cvt_point end;
			cvt_sim_point(sim, &end);
			sm->fn(sm->ctx, &end);
		}
	}
	if (s) {
		if (rc == CVT_CASE_OK)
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
	/* rows of w values */
	if (cvt_grow(&s->v, &s->cap, s->n + 1, w * sizeof *s->v)) {
		s->failed = 1;
		return;
	}
	const struct cvt_channel_info *tab = cvt_channel_table(NULL);
	double *row = s->v + s->n * w;
	row[0] = pt->t;
	for (size_t k = 0; k < s->nch; k++)
		row[k + 1] = cvt_channel_value(&tab[s->channels[k]], pt);
	s->n++;
}

int cvt_case_collect(const struct cvt_case *c, const char *const *overrides, size_t n,
		     double every, unsigned flags, const int *channels, size_t nch,
		     struct cvt_samples *out, struct cvt_error *err)
{
	memset(out, 0, sizeof *out);
	out->channels = channels;
	out->nch = nch;
	/* a channel the case does not have would be sampled as a curve of
	 * nothing (the clutch's torque without a clutch) */
	for (size_t k = 0; k < nch; k++)
		if (cvt_channel_check(channels[k], &c->start, err))
			return CVT_CASE_INVALID;
	const struct cvt_channel_info *tab = cvt_channel_table(NULL);
	int geom = 0;
	for (size_t k = 0; k < nch; k++)
		geom |= tab[channels[k]].needs_geometry;
	struct cvt_case_sampler sm = { every, geom, collect_sample, out, (flags & CVT_COLLECT_END) != 0 };
	int rc = cvt_case_run(c, overrides, n, &sm, 1, NULL, err);
	if (rc == CVT_CASE_OK && out->failed) {
		cvt_error_set(err, "out of memory for %zu samples", out->n);
		rc = CVT_CASE_FAILED;
	}
	return rc;
}
