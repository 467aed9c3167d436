/*
 * The discrete parts of `cvtbench fit` (cli_fit_impl.h; doc/MODEL.md
 * "Fitting"): after the fit, the roller sets of a catalogue (--rollers)
 * or the contra springs (--springs) ranked, each a real run at the fitted
 * values on the worker pool.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli_fit_impl.h"
#include "cvtbench/core/numfmt.h"
#include "cvtbench/process/pool.h"

#define MAX_SETS 4096
#define SHOW_SETS 5

struct candidate {
	char label[96];
	double v[2];            /* the values of the set's parameters */
	double score;
	double spread;          /* largest minus smallest roller: ties go to the closer sizes */
	long index;
};

struct parts_ctx {
	struct fit *f;
	const double *x;        /* the fitted values */
	struct candidate *c;
	size_t n;
};

static int part_point(void *ctx, long k, double *metrics, struct cvt_error *err)
{
	struct parts_ctx *pc = ctx;
	struct fit *f = pc->f;
	f->extra_v[0] = pc->c[k].v[0];
	f->extra_v[1] = pc->c[k].v[1];
	struct outcome o;
	int rc = cvt_cli_fit_run(f, pc->x, f->shared + 0, &o, err);
	metrics[0] = rc ? NAN : o.rms;
	cvt_cli_fit_outcome_free(&o);
	return rc;
}

static int part_row(void *ctx, const struct cvt_pool_result *r)
{
	struct parts_ctx *pc = ctx;
	pc->c[r->point].score = r->ok ? r->metrics[0] : NAN;
	return 0;
}

static int by_score(const void *a, const void *b)
{
	const struct candidate *x = a, *y = b;
	int nx = isnan(x->score), ny = isnan(y->score);
	if (nx != ny)
		return nx - ny;
	if (!nx && x->score != y->score)
		return x->score < y->score ? -1 : 1;
	if (x->spread != y->spread)
		return x->spread < y->spread ? -1 : 1;
	return (x->index > y->index) - (x->index < y->index);
}

/* Parses a list of numbers ("8,9,10") or of pairs ("600:15,700:18"). */
int cvt_cli_fit_parse_list(const char *opt, const char *text, int pairs, double *a, double *b, size_t *n,
			   struct cvt_error *err)
{
	char buf[1024];
	snprintf(buf, sizeof buf, "%s", text);
	*n = 0;
	for (char *save = NULL, *tok = strtok_r(buf, ",", &save); tok; tok = strtok_r(NULL, ",", &save)) {
		if (*n >= MAX_CATALOGUE)
			return cvt_error_set(err, "%s: at most %d entries", opt, MAX_CATALOGUE);
		char *colon = strchr(tok, ':');
		if (pairs != !!colon)
			return cvt_error_set(err, "%s '%s': expected %s", opt, tok, pairs ? "PRELOAD:RATE" : "a number");
		if (colon)
			*colon++ = 0;
		if (cvt_parse_number(tok, &a[*n]) || (colon && cvt_parse_number(colon, &b[*n])))
			return cvt_error_set(err, "%s: '%s' is not a number", opt, colon && !cvt_parse_number(tok, &a[*n]) ? colon : tok);
		(*n)++;
	}
	if (!*n)
		return cvt_error_set(err, "%s: an empty list", opt);
	return 0;
}

/* The sets of the catalogue with at most two sizes: n rollers of one size,
 * or k of size a and n - k of size b > a. */
static size_t roller_sets(const double *cat, size_t nc, int n, struct candidate *c)
{
	size_t m = 0;
	for (size_t i = 0; i < nc; i++) {
		snprintf(c[m].label, sizeof c[m].label, "%d x %s g", n, cvt_num(cat[i]).s);
		c[m].v[0] = cat[i];
		c[m].spread = 0;
		m++;
		for (size_t j = 0; j < nc; j++)
			for (int k = 1; cat[j] > cat[i] && k < n && m < MAX_SETS; k++, m++) {
				snprintf(c[m].label, sizeof c[m].label, "%d x %s g + %d x %s g", k, cvt_num(cat[i]).s,
					 n - k, cvt_num(cat[j]).s);
				/* the set acts as its mean mass (doc/MODEL.md "Fitting") */
				c[m].v[0] = (k * cat[i] + (n - k) * cat[j]) / n;
				c[m].spread = cat[j] - cat[i];
			}
	}
	return m;
}

int cvt_cli_fit_parts(struct fit *f, const double *x, const char *opt, struct cvt_error *err)
{
	int springs = !strcmp(opt, "--springs");
	double a[MAX_CATALOGUE], b[MAX_CATALOGUE];
	size_t na;
	if (cvt_cli_fit_parse_list(opt, springs ? f->springs_text : f->rollers_text, springs, a, b, &na, err))
		return -1;
	static struct candidate c[MAX_SETS];
	size_t n;
	if (springs) {
		f->extra_pi[0] = cvt_param_find("F_s0");
		f->extra_pi[1] = cvt_param_find("k_s");
		f->nextra = 2;
		for (n = 0; n < na; n++) {
			snprintf(c[n].label, sizeof c[n].label, "%s N, %s N/mm", cvt_num(a[n]).s, cvt_num(b[n]).s);
			c[n].v[0] = a[n];
			c[n].v[1] = b[n];
		}
	} else {
		f->extra_pi[0] = cvt_param_find("m_roller");
		f->nextra = 1;
		n = roller_sets(a, na, (int)cvt_param_get(&f->cs.start, cvt_param_find("n_rollers")), c);
	}
	for (size_t k = 0; k < n; k++)
		c[k].index = (long)k;
	struct parts_ctx pc = { f, x, c, n };
	/* each worker's runs write their residuals into slot 0, which nobody reads */
	struct cvt_pool run = {
		.count = (long)n, .shard_k = 1, .shard_n = 1, .nmetrics = 1, .jobs = f->jobs,
		.point = part_point, .point_ctx = &pc, .row = part_row, .row_ctx = &pc,
	};
	int rc = cvt_pool_run(&run, err);
	f->nextra = 0;
	if (rc == CVT_POOL_ERROR || rc == CVT_POOL_STOPPED)
		return -1;
	f->runs += (long)n;
	qsort(c, n, sizeof *c, by_score);
	printf("%s: %zu set%s, each a run at the fitted values, best by %s:\n",
	       springs ? "springs" : "rollers", n, n == 1 ? "" : "s", cvt_cli_fit_residual_name(f));
	for (size_t k = 0; k < n && k < SHOW_SETS; k++) {
		char mean[64] = "";
		if (!springs)
			snprintf(mean, sizeof mean, "mean %.4g g", c[k].v[0]);
		printf("  %-28s %-24s %.10g\n", c[k].label, mean, c[k].score);
	}
	return 0;
}
