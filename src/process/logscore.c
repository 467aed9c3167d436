/*
 * Scoring a run against a measured log (logscore.h), doc/MODEL.md
 * "Scoring against a measured log".
 */
#include "cvtbench/process/logscore.h"
#include "cvtbench/core/channels.h"
#include "cvtbench/process/case.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const struct cvt_log_key_family families[] = {
	{ "log_rms_CH", "CH's", "rms of model minus measured channel CH (run --log)" },
	{ "log_max_CH", "CH's", "largest |model - measured| of channel CH (run --log)" },
	{ "log_shift_rms_rpm", "rpm", "rms of model minus measured rpm at the measured speed" },
	{ "log_shift_bias_rpm", "rpm", "mean of the same (< 0: the model shifts lower)" },
	{ "log_shift_from_kmh", "km/h", "lowest measured speed of the shift-curve rows" },
	{ "log_shift_to_kmh", "km/h", "highest measured speed of the shift-curve rows" },
};

const struct cvt_log_key_family *cvt_log_key_families(size_t *n)
{
	*n = sizeof families / sizeof families[0];
	return families;
}

double cvt_log_near(const struct cvt_log *log, const struct cvt_log_channel *ch)
{
	double first = NAN, last = NAN;
	for (size_t k = 0; k < log->n; k++)
		if (!isnan(ch->v[k])) {
			if (isnan(first))
				first = log->t[k];
			last = log->t[k];
		}
	if (ch->count < 2 || !(last > first))
		return 0;
	return 1.5 * (last - first) / (double)(ch->count - 1);
}

static void sample(void *ctx, const struct cvt_point *pt)
{
	struct cvt_log_score *s = ctx;
	if (s->got >= s->n)
		return;
	const struct cvt_log *log = s->log;
	double *row = s->model + s->got * (log->nch ? log->nch : 1);
	for (size_t k = 0; k < log->nch; k++)
		row[k] = s->has[k] ? cvt_channel_value(s->row[k], pt) : NAN;
	/* the shift curve's: the log's own columns where it has them */
	s->model_n[s->got] = s->col_n >= 0 ? row[s->col_n] : s->get_n(pt);
	s->model_v[s->got] = s->col_v >= 0 ? row[s->col_v] : s->get_v(pt);
	s->locked[s->got] = !s->clutch || cvt_channel_value(s->clutch, pt) == 2;
	s->got++;
}

int cvt_log_score_attach(struct cvt_log_score *s, const struct cvt_log *log, struct cvt_sim *sim,
			 double t_end, struct cvt_error *err)
{
	memset(s, 0, sizeof *s);
	s->log = log;
	s->shift_rms = s->shift_bias = s->shift_from = s->shift_to = NAN;
	const struct cvt_channel_info *table = cvt_channel_table(NULL);
	const struct cvt_params *p = cvt_sim_params(sim);
	for (size_t k = 0; k < log->nch; k++) {
		const struct cvt_channel_info *ci = &table[log->ch[k].channel];
		s->has[k] = !ci->applies || ci->applies(p);
		s->row[k] = ci;
		s->rms[k] = s->max[k] = NAN;
	}
	s->col_n = s->col_v = -1;
	for (size_t k = 0; k < log->nch; k++) {
		if (!strcmp(log->ch[k].name, "n_p_rpm"))
			s->col_n = (int)k;
		if (!strcmp(log->ch[k].name, "v_kmh"))
			s->col_v = (int)k;
	}
	s->get_n = table[cvt_channel_find("n_p_rpm")].get;
	s->get_v = table[cvt_channel_find("v_kmh")].get;
	const struct cvt_channel_info *cs = &table[cvt_channel_find("clutch_state")];
	s->clutch = !cs->applies || cs->applies(p) ? cs : NULL;
	size_t a = 0;
	while (a < log->n && log->t[a] - log->offset < 0)
		a++;
	size_t b = a;
	while (b < log->n && log->t[b] - log->offset <= t_end)
		b++;
	s->first = a;
	s->n = b - a;
	size_t m = s->n ? s->n : 1;
	s->times = malloc(m * sizeof *s->times);
	s->model = malloc(m * (log->nch ? log->nch : 1) * sizeof *s->model);
	s->model_n = malloc(m * sizeof *s->model_n);
	s->model_v = malloc(m * sizeof *s->model_v);
	s->locked = malloc(m);
	if (!s->times || !s->model || !s->model_n || !s->model_v || !s->locked) {
		cvt_log_score_free(s);
		return cvt_error_set(err, "--log: out of memory");
	}
	for (size_t k = 0; k < s->n; k++)
		s->times[k] = log->t[a + k] - log->offset;
	if (!s->n)
		return 0;
	/* speeds and modes come from the motion point bit for bit, at a
	 * fraction of a full point's cost */
	static const char *const motion[] = { "n_p_rpm", "n_s_rpm", "v_kmh", "n_bell_rpm", "throttle",
					      "clutch_state", "ratio", "twist_rate", "torque", NULL };
	unsigned flags = CVT_SAMPLE_MOTION | CVT_SAMPLE_CUBIC;
	for (size_t k = 0; k < log->nch; k++) {
		size_t j = 0;
		while (motion[j] && strcmp(motion[j], log->ch[k].name))
			j++;
		if (!motion[j])
			flags = CVT_SAMPLE_LIGHT;
	}
	return cvt_sim_add_times(sim, s->times, s->n, flags, sample, s, err);
}

/* The model's engine rpm at speed v on its shift curve: the samples in
 * time order that are locked and faster than every one before (the rising
 * part), linear between them; NAN outside. *at: where the last search
 * ended (the measured speed mostly rises: a walk from there is short). */
static double curve_at(const double *cv, const double *cn, size_t n, double v, size_t *at)
{
	if (n < 2 || !(v >= cv[0] && v <= cv[n - 1]))
		return NAN;
	size_t lo = *at < n - 1 ? *at : n - 2;
	while (lo > 0 && cv[lo] > v)
		lo--;
	while (lo + 2 < n && cv[lo + 1] <= v)
		lo++;
	*at = lo;
	double u = (v - cv[lo]) / (cv[lo + 1] - cv[lo]);
	return cn[lo] + u * (cn[lo + 1] - cn[lo]);
}

/* The measured speed's peak time: of its mean over +-0.25 s. */
static double speed_peak_time(const struct cvt_log *log, const struct cvt_log_channel *v)
{
	double best = -INFINITY, t_best = NAN;
	size_t lo = 0, hi = 0, cnt = 0;
	double sum = 0;
	for (size_t k = 0; k < log->n; k++) {
		if (isnan(v->v[k]))
			continue;
		while (hi < log->n && log->t[hi] <= log->t[k] + 0.25) {
			if (!isnan(v->v[hi]))
				sum += v->v[hi], cnt++;
			hi++;
		}
		while (log->t[lo] < log->t[k] - 0.25) {
			if (!isnan(v->v[lo]))
				sum -= v->v[lo], cnt--;
			lo++;
		}
		double mean = sum / (double)cnt;
		if (mean > best) {
			best = mean;
			t_best = log->t[k];
		}
	}
	return t_best;
}

#define SHIFT_TAPER_KMH 2.0

static void shift_curve(struct cvt_log_score *s)
{
	const struct cvt_log *log = s->log;
	const struct cvt_log_channel *n = cvt_log_find(log, "n_p_rpm"), *v = cvt_log_find(log, "v_kmh");
	if (!n || !v || !s->got || !s->shift_d)
		return;
	double *cv = malloc(s->got * sizeof *cv), *cn = malloc(s->got * sizeof *cn);
	if (!cv || !cn) {
		free(cv);
		free(cn);
		return;
	}
	size_t m = 0;
	for (size_t k = 0; k < s->got; k++)
		if (s->locked[k] && (m == 0 || s->model_v[k] > cv[m - 1])) {
			cv[m] = s->model_v[k];
			cn[m] = s->model_n[k];
			m++;
		}
	double t_peak = speed_peak_time(log, v), near = cvt_log_near(log, v);
	double sum = 0, sum2 = 0, lo = INFINITY, hi = -INFINITY;
	size_t rows = 0, at = 0;
	for (size_t k = 0; k < s->got; k++) {
		size_t j = s->first + k;
		if (isnan(n->v[j]) || log->t[j] > t_peak)
			continue;
		double vm = isnan(v->v[j]) ? cvt_log_value_at(log, v, s->times[k], near) : v->v[j];
		double model = curve_at(cv, cn, m, vm, &at);
		if (isnan(model))
			continue;
		double d = model - n->v[j];
		/* the fit's residual tapers in over the curve's first and last
		 * SHIFT_TAPER_KMH: a row that enters the curve as a parameter
		 * moves its ends comes in from 0, not with a jump (doc/MODEL.md
		 * "Fitting") */
		double in = fmin(vm - cv[0], cv[m - 1] - vm) / SHIFT_TAPER_KMH;
		s->shift_d[k] = d * (in < 1 ? in : 1);
		sum += d;
		sum2 += d * d;
		lo = vm < lo ? vm : lo;
		hi = vm > hi ? vm : hi;
		rows++;
	}
	free(cv);
	free(cn);
	if (!rows)
		return;
	s->shift_rows = rows;
	s->shift_bias = sum / (double)rows;
	s->shift_rms = sqrt(sum2 / (double)rows);
	s->shift_from = lo;
	s->shift_to = hi;
}

void cvt_log_score_finish(struct cvt_log_score *s)
{
	const struct cvt_log *log = s->log;
	free(s->shift_d);
	s->shift_d = malloc((s->got ? s->got : 1) * sizeof *s->shift_d);
	for (size_t k = 0; s->shift_d && k < s->got; k++)
		s->shift_d[k] = NAN;
	for (size_t c = 0; c < log->nch; c++) {
		if (!s->has[c])
			continue;
		double sum2 = 0, mx = 0;
		size_t cnt = 0;
		for (size_t k = 0; k < s->got; k++) {
			double meas = log->ch[c].v[s->first + k];
			if (isnan(meas))
				continue;
			double d = s->model[k * log->nch + c] - meas;
			sum2 += d * d;
			mx = fabs(d) > mx ? fabs(d) : mx;
			cnt++;
		}
		if (cnt) {
			s->rms[c] = sqrt(sum2 / (double)cnt);
			s->max[c] = mx;
		}
	}
	shift_curve(s);
}

size_t cvt_log_score_format(const struct cvt_log_score *s, char *buf, size_t size)
{
	size_t used = 0;
#define PUT(...) \
	do { \
		int w_ = snprintf(buf + used, used < size ? size - used : 0, __VA_ARGS__); \
		if (w_ > 0) \
			used += (size_t)w_; \
	} while (0)
	for (size_t c = 0; c < s->log->nch; c++) {
		PUT("log_rms_%s=%.10g\n", s->log->ch[c].name, s->rms[c]);
		PUT("log_max_%s=%.10g\n", s->log->ch[c].name, s->max[c]);
	}
	PUT("log_shift_rms_rpm=%.10g\n", s->shift_rms);
	PUT("log_shift_bias_rpm=%.10g\n", s->shift_bias);
	PUT("log_shift_from_kmh=%.10g\n", s->shift_from);
	PUT("log_shift_to_kmh=%.10g\n", s->shift_to);
#undef PUT
	return used;
}

int cvt_log_score_get(const struct cvt_log_score *s, const char *name, double *v)
{
	*v = NAN;
	for (size_t c = 0; c < s->log->nch; c++) {
		if (!strncmp(name, "log_rms_", 8) && !strcmp(name + 8, s->log->ch[c].name))
			return *v = s->rms[c], 0;
		if (!strncmp(name, "log_max_", 8) && !strcmp(name + 8, s->log->ch[c].name))
			return *v = s->max[c], 0;
	}
	if (!strcmp(name, "log_shift_rms_rpm"))
		return *v = s->shift_rms, 0;
	if (!strcmp(name, "log_shift_bias_rpm"))
		return *v = s->shift_bias, 0;
	if (!strcmp(name, "log_shift_from_kmh"))
		return *v = s->shift_from, 0;
	if (!strcmp(name, "log_shift_to_kmh"))
		return *v = s->shift_to, 0;
	return -1;
}

void cvt_log_score_free(struct cvt_log_score *s)
{
	free(s->times);
	free(s->model);
	free(s->model_n);
	free(s->model_v);
	free(s->locked);
	free(s->shift_d);
	s->shift_d = NULL;
	s->times = s->model = s->model_n = s->model_v = NULL;
	s->locked = NULL;
}

/* The measured spread (standard deviation) of channel c over the run's rows;
 * 0 when it has fewer than two values. */
static double spread(const struct cvt_log_score *s, size_t c)
{
	const struct cvt_log_channel *ch = &s->log->ch[c];
	double sum = 0, sum2 = 0;
	size_t cnt = 0;
	for (size_t k = 0; k < s->n; k++) {
		double v = ch->v[s->first + k];
		if (!isnan(v))
			sum += v, cnt++;
	}
	if (cnt < 2)
		return 0;
	double mean = sum / (double)cnt;
	for (size_t k = 0; k < s->n; k++) {
		double v = ch->v[s->first + k];
		if (!isnan(v))
			sum2 += (v - mean) * (v - mean);
	}
	return sqrt(sum2 / (double)(cnt - 1));
}

/* The channels of the time objective: the run has them and they vary. */
static int time_channel(const struct cvt_log_score *s, size_t c)
{
	return s->has[c] && spread(s, c) > 0;
}

size_t cvt_log_score_residual_len(const struct cvt_log_score *s, unsigned objective)
{
	size_t len = 0;
	if (objective & CVT_LOG_OBJ_SHIFT)
		len += s->n;
	if (objective & CVT_LOG_OBJ_TIME)
		for (size_t c = 0; c < s->log->nch; c++)
			len += time_channel(s, c) ? s->n : 0;
	return len;
}

size_t cvt_log_score_residuals(const struct cvt_log_score *s, unsigned objective, double *r)
{
	size_t used = 0, at = 0;
	double scale = 1;
	if ((objective & CVT_LOG_OBJ_TIME) && s->col_n >= 0 && spread(s, (size_t)s->col_n) > 0)
		scale = 1 / spread(s, (size_t)s->col_n); /* both: the shift curve in the same units */
	if (!(objective & CVT_LOG_OBJ_TIME))
		scale = 1;
	if (objective & CVT_LOG_OBJ_SHIFT)
		for (size_t k = 0; k < s->n; k++, at++) {
			double d = s->shift_d && k < s->got ? s->shift_d[k] : NAN;
			r[at] = isnan(d) ? 0 : d * scale;
			used += !isnan(d);
		}
	if (objective & CVT_LOG_OBJ_TIME)
		for (size_t c = 0; c < s->log->nch; c++) {
			if (!time_channel(s, c))
				continue;
			double w = 1 / spread(s, c);
			for (size_t k = 0; k < s->n; k++, at++) {
				double meas = s->log->ch[c].v[s->first + k];
				double d = k < s->got ? s->model[k * s->log->nch + c] - meas : NAN;
				r[at] = isnan(d) ? 0 : d * w;
				used += !isnan(d);
			}
		}
	return used;
}

/* The model's time where channel name first goes above level (a light run
 * on a 1 ms grid, linear between its points); NAN: never. */
static double model_crossing(const struct cvt_case *c, const char *const *overrides, size_t n,
			     const char *name, double level, struct cvt_error *err, int *failed)
{
	int ch = cvt_channel_find(name);
	struct cvt_samples smp;
	*failed = 0;
	if (cvt_case_collect(c, overrides, n, 1e-3, CVT_COLLECT_END, &ch, 1, &smp, err)) {
		cvt_samples_free(&smp);
		*failed = 1;
		return NAN;
	}
	double t = NAN;
	for (size_t k = 0; k < smp.n; k++) {
		const double *row = smp.v + k * (1 + smp.nch), *prev = row - (1 + smp.nch);
		if (row[1] > level) {
			t = k == 0 ? row[0] : prev[0] + (level - prev[1]) / (row[1] - prev[1]) * (row[0] - prev[0]);
			break;
		}
	}
	cvt_samples_free(&smp);
	return t;
}

int cvt_log_align_launch(struct cvt_log *log, const struct cvt_case *c, const char *const *overrides,
			 size_t n, char *note, size_t size, int *failed, struct cvt_error *err)
{
	const char *what;
	double t_log = cvt_log_launch(log, &what);
	*failed = 0;
	/* the model's same event: its throttle only where it has one */
	const struct cvt_channel_info *th = cvt_channel_table(NULL) + cvt_channel_find("throttle");
	if (!strcmp(what, "throttle") && th->applies && !th->applies(&c->start)) {
		what = "v_kmh";
		t_log = cvt_log_crossing(log, what, CVT_LOG_LAUNCH_LEVEL(what));
	}
	if (isnan(t_log))
		return cvt_error_set(err, "align launch: '%s' has no launch (no throttle opening, no speed above "
				     "0.5 km/h)", log->path);
	double t_model = model_crossing(c, overrides, n, what, CVT_LOG_LAUNCH_LEVEL(what), err, failed);
	if (*failed)
		return -1;
	if (isnan(t_model))
		return cvt_error_set(err, "align launch: the model never launches (%s never above %g)", what,
				     CVT_LOG_LAUNCH_LEVEL(what));
	log->offset = t_log - t_model;
	snprintf(note, size, "offset %.6g s (--align launch: %s above %g at %.6g s in the log, %.6g s in the model)",
		 log->offset, !strcmp(what, "throttle") ? "throttle" : "speed", CVT_LOG_LAUNCH_LEVEL(what), t_log,
		 t_model);
	return 0;
}
