/*
 * Reading a loaded measured log (logfile.h): a channel by name, values at
 * a model time, samples near it, crossings and the launch.
 */
#include "cvtbench/process/logfile.h"

#include <math.h>
#include <string.h>

const struct cvt_log_channel *cvt_log_find(const struct cvt_log *log, const char *name)
{
	if (!strncmp(name, "log.", 4))
		name += 4;
	for (size_t k = 0; k < log->nch; k++)
		if (!strcmp(log->ch[k].name, name))
			return &log->ch[k];
	return NULL;
}

/* The last row with time <= tl (-1: none). */
static long row_at(const struct cvt_log *log, double tl)
{
	long lo = -1, hi = (long)log->n;
	while (hi - lo > 1) {
		long mid = lo + (hi - lo) / 2;
		if (log->t[mid] <= tl)
			lo = mid;
		else
			hi = mid;
	}
	return lo;
}

double cvt_log_value_at(const struct cvt_log *log, const struct cvt_log_channel *ch, double t,
			double near)
{
	double tl = t + log->offset;
	long i = row_at(log, tl);
	long a = i, b = i + 1;
	while (a >= 0 && isnan(ch->v[a]) && tl - log->t[a] <= near)
		a--;
	if (a < 0 || isnan(ch->v[a]) || tl - log->t[a] > near)
		return NAN;
	if (log->t[a] == tl)
		return ch->v[a];
	while (b < (long)log->n && isnan(ch->v[b]) && log->t[b] - tl <= near)
		b++;
	if (b >= (long)log->n || isnan(ch->v[b]) || log->t[b] - tl > near)
		return NAN;
	double u = (tl - log->t[a]) / (log->t[b] - log->t[a]);
	return ch->v[a] + u * (ch->v[b] - ch->v[a]);
}

double cvt_log_sample_near(const struct cvt_log *log, const struct cvt_log_channel *ch, double t,
			   double tol)
{
	double tl = t + log->offset, best = NAN, dist = INFINITY;
	long i = row_at(log, tl - tol);
	for (long k = i < 0 ? 0 : i; k < (long)log->n && log->t[k] <= tl + tol; k++) {
		double d = fabs(log->t[k] - tl);
		if (!isnan(ch->v[k]) && d <= tol && d < dist) {
			best = ch->v[k];
			dist = d;
		}
	}
	return best;
}

double cvt_log_crossing(const struct cvt_log *log, const char *name, double level)
{
	const struct cvt_log_channel *ch = cvt_log_find(log, name);
	if (!ch)
		return NAN;
	long prev = -1;
	for (size_t k = 0; k < log->n; k++) {
		if (isnan(ch->v[k]))
			continue;
		if (ch->v[k] > level) {
			if (prev < 0)
				return log->t[k];
			double u = (level - ch->v[prev]) / (ch->v[k] - ch->v[prev]);
			return log->t[prev] + u * (log->t[k] - log->t[prev]);
		}
		prev = (long)k;
	}
	return NAN;
}

double cvt_log_launch(const struct cvt_log *log, const char **what)
{
	*what = cvt_log_find(log, "throttle") ? "throttle" : "v_kmh";
	return cvt_log_crossing(log, *what, CVT_LOG_LAUNCH_LEVEL(*what));
}
