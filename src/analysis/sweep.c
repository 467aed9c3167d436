/*
 * Sweep axes (sweep.h): --vary values, the product of the axes, shards.
 */
#include "cvtbench/analysis/sweep.h"
#include "cvtbench/lang/names.h"
#include "cvtbench/core/params.h" /* cvt_parse_range: the one FROM:TO:STEP grid */

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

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
		const char *names[2] = { close, NULL };
		return cvt_error_unknown(err, "--vary", "parameter", name, close ? names : NULL,
					 "see 'cvtbench params'");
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
		for (long k = 0; k < count; k++) {
			ax->values[k] = grid_value(from, step, k);
			/* the grid keeps 12 significant digits (grid_value): a step
			 * below them would run one point several times under one name */
			if (k && ax->values[k] == ax->values[k - 1]) {
				double v = ax->values[k];
				cvt_sweep_axis_free(ax);
				return cvt_error_set(err, "--vary %s: step %.6g is below the 12 significant digits a "
						     "grid keeps at %.12g: its points would repeat (use a larger step, "
						     "or list the values)", name, step, v);
			}
		}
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
