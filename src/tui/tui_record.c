/*
 * The history's sampler and recording (see tui_impl.h): every sample goes to
 * the history and, while recording, to the recording's CSV, with the
 * columns of `cvtbench run --csv`.
 */
#include "tui_impl.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

/* ---- history and recording ---- */

/* The columns of `cvtbench run --csv`: the channels the run has. */
static int csv_has(const struct cvt_channel_info *ch, const struct cvt_params *p)
{
	return !ch->applies || ch->applies(p);
}

/* The header of the run's columns (the one CSV writer, csv.h). */
int tui_csv_header(FILE *fp, const struct cvt_tui *t)
{
	struct cvt_channel_info *cols = malloc(t->nch * sizeof *cols);
	if (!cols)
		return ENOMEM;
	size_t n = 0;
	for (size_t k = 0; k < t->nch; k++)
		if (csv_has(&t->chans[k], cvt_sim_params(t->sim)))
			cols[n++] = t->chans[k];
	int e = cvt_csv_write_header(fp, cols, n);
	free(cols);
	return e;
}

/* One history row, the run's columns only, as `cvtbench run --csv` writes it. */
int tui_csv_row(struct cvt_tui *t, FILE *fp, const double *row)
{
	double *v = t->sample_row + t->nch;
	size_t n = 0;
	for (size_t k = 0; k < t->nch; k++)
		if (csv_has(&t->chans[k], cvt_sim_params(t->sim)))
			v[n++] = row[k];
	return cvt_csv_write(&t->csv, fp, v, n);
}

/*
 * A recording whose writes fail (disk full, file too large, I/O error) stops
 * at once: its temporary is removed, so the target never holds part of a
 * run, and the message line says where and why.
 */
static void record_failed(struct cvt_tui *t, int errnum)
{
	cvt_outfile_abort(&t->rec);
	t->recording = 0;
	tui_mode_set(t, TUI_MODE_CONFIRM_QUIT, 0);
	tui_message(t, 1, "recording stopped, nothing kept: cannot write '%s': %s",
		    t->rec_path, strerror(errnum ? errnum : EIO));
}

static void sample_cb(void *ctx, const struct cvt_point *pt)
{
	struct cvt_tui *t = ctx;
	double *row = t->sample_row;
	for (size_t k = 0; k < t->nch; k++) {
		row[k] = cvt_channel_value(&t->chans[k], pt);
		if (!isfinite(row[k]) && csv_has(&t->chans[k], cvt_sim_params(t->sim)))
			t->nonfinite++;
	}
	t->samples++;
	tui_watch_sample(t, pt);
	tui_curve_push(t, row);
	if (t->ch_belt >= 0 && row[t->ch_belt] > t->belt_max && csv_has(&t->chans[t->ch_belt], cvt_sim_params(t->sim))) {
		t->belt_max = row[t->ch_belt];
		t->belt_max_t = pt->t;
	}
	cvt_series_push(&t->hist, row);
	if (t->recording) {
		int e = tui_csv_row(t, t->rec.fp, row);
		if (e) {
			record_failed(t, e);
			return;
		}
		t->rec_rows++;
	}
}

/* The keys ghost compare prints: the study's (the solver's work left
 * out) and the mechanical CVT's, the summary's own table. */
static int compared_key(const struct cvt_summary_key *k)
{
	if (k->flags & CVT_KEY_ANALYSIS)
		return 0;
	return !k->is_count && strcmp(k->name, "energy_residual");
}

int tui_make_sim(struct cvt_tui *t, const struct cvt_params *p, struct cvt_sim **out,
		 struct cvt_summary **sum_out, struct cvt_error *err)
{
	struct cvt_sim *sim;
	if (cvt_sim_create(&sim, p, err))
		return -1;
	if (cvt_sim_add_sampler(sim, TUI_SAMPLE_DT, 1, sample_cb, t, err) || tui_watch_attach(t, sim, err)) {
		cvt_sim_free(sim);
		return -1;
	}
	/* the summary ghost compare reads, on the same 1 ms grid as `run`'s */
	struct cvt_summary *sum = malloc(sizeof *sum);
	size_t nk, nsel = 0;
	const struct cvt_summary_key *keys = cvt_summary_keys(&nk);
	const struct cvt_summary_key *sel[64];
	for (size_t k = 0; k < nk && nsel < 64; k++)
		if (compared_key(&keys[k]))
			sel[nsel++] = &keys[k];
	if (sum) {
		cvt_summary_init(sum);
		cvt_summary_select(sum, sel, nsel);
		sum->no_history = 1;
	}
	if (!sum || cvt_summary_attach(sum, sim, err)) {
		if (!sum)
			cvt_error_set(err, "out of memory");
		free(sum);
		cvt_sim_free(sim);
		return -1;
	}
	*out = sim;
	*sum_out = sum;
	return 0;
}

int tui_compared_key(const struct cvt_summary_key *k)
{
	return compared_key(k);
}

int tui_record_start(struct cvt_tui *t, struct cvt_error *err)
{
	time_t now = time(NULL);
	struct tm tm;
	localtime_r(&now, &tm);
	char stamp[32];
	strftime(stamp, sizeof stamp, "%Y%m%d-%H%M%S", &tm);
	/* a second recording within the same second gets its own name */
	const char *dir = t->rec_dir, *sep = *dir && dir[strlen(dir) - 1] != '/' ? "/" : "";
	snprintf(t->rec_path, sizeof t->rec_path, "%s%scvtbench-%s.csv", dir, sep, stamp);
	for (int k = 2; k < 100 && access(t->rec_path, F_OK) == 0; k++)
		snprintf(t->rec_path, sizeof t->rec_path, "%s%scvtbench-%s-%d.csv", dir, sep, stamp, k);
	memset(&t->rec, 0, sizeof t->rec);
	if (cvt_outfile_open(&t->rec, t->rec_path, err))
		return -1;
	int e = tui_csv_header(t->rec.fp, t);
	if (e) {
		cvt_outfile_abort(&t->rec);
		return cvt_error_set(err, "cannot write '%s': %s", t->rec_path, strerror(e));
	}
	t->recording = 1;
	t->rec_rows = 0;
	return 0;
}

int tui_record_stop(struct cvt_tui *t, struct cvt_error *err)
{
	if (!t->recording)
		return 0;
	t->recording = 0;
	return cvt_outfile_commit(&t->rec, err);
}

void tui_finish_recording(struct cvt_tui *t)
{
	struct cvt_error err;
	if (t->recording && tui_record_stop(t, &err))
		fprintf(stderr, "cvtbench: %s\n", err.msg);
}

/* ---- the shift curve's history ---- */

void tui_curve_clear(struct cvt_tui *t)
{
	cvt_series_clear(&t->curve);
	cvt_series_set_decimation(&t->curve, 1);
	for (size_t k = 0; t->curve_lo && k < t->nch; k++) {
		t->curve_lo[k] = INFINITY;
		t->curve_hi[k] = -INFINITY;
	}
}

/* Whether the point of channels (x, y) moved a visible step from the last
 * kept row: 1/400 of either range seen (a braille chart 200 dots wide
 * draws two dots a step), or to or from a gap. */
static int moved(const struct cvt_tui *t, const double *last, const double *row, int x, int y)
{
	int ch[2] = { x, y };
	for (int k = 0; k < 2; k++) {
		double a = last[ch[k]], b = row[ch[k]];
		if (isfinite(a) != isfinite(b))
			return 1;
		double span = t->curve_hi[ch[k]] - t->curve_lo[ch[k]];
		if (isfinite(a) && fabs(b - a) > span / 400)
			return 1;
	}
	return 0;
}

void tui_curve_push(struct cvt_tui *t, const double *row)
{
	if (!t->curve_lo)
		return;
	for (size_t k = 0; k < t->nch; k++)
		if (isfinite(row[k])) {
			t->curve_lo[k] = fmin(t->curve_lo[k], row[k]);
			t->curve_hi[k] = fmax(t->curve_hi[k], row[k]);
		}
	size_t n = cvt_series_count(&t->curve);
	int keep = n == 0;
	const double *last = n ? cvt_series_row(&t->curve, n - 1) : NULL;
	/* every X-Y chart of every layout: the switch between them keeps its curve */
	for (int l = 0; l < t->nlayouts && !keep; l++)
		for (int c = 0; c < t->layouts[l].ncharts && !keep; c++) {
			const struct tui_chart_spec *s = &t->layouts[l].charts[c];
			for (int j = 0; s->x_ch > 0 && j < s->nlines && !keep; j++)
				keep = moved(t, last, row, s->x_ch, s->ch[j]);
		}
	if (!keep)
		return;
	if (n == t->curve.cap) /* full: every other row goes, and so on from now */
		cvt_series_set_decimation(&t->curve, t->curve.decim * 2);
	cvt_series_push(&t->curve, row);
}
