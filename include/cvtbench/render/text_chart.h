#ifndef CVTBENCH_TEXT_CHART_H
#define CVTBENCH_TEXT_CHART_H

#include "cvtbench/core/error.h"
#include "cvtbench/core/series.h"
#include "cvtbench/core/sim.h"
#include "cvtbench/render/chart.h"

/*
 * Headless text charts (`run --chart CH[,CH...] [--size WxH]`): the
 * workbench's chart renderer (chart.h) over the whole run, one chart per
 * channel stacked top to bottom, each W x H cells, ASCII, as text. The
 * history holds every channel (column = channel index, as the workbench's)
 * sampled every max(0.01 s, t_end / 20000): bounded whatever t_end is.
 */
#define CVT_TEXT_CHART_MAX 8

/* A measured channel ("log.NAME" in the list): its value at a time from
 * the front end that knows the log (NAN: no sample near). */
typedef double (*cvt_text_chart_value_fn)(void *ctx, double t);

struct cvt_text_chart_extra {
	char name[64];             /* "log.n_p_rpm" */
	int chart;                 /* the chart it is drawn in, a second line */
	int channel;               /* the channel it measures (its unit, scale) */
	cvt_text_chart_value_fn fn;
	void *ctx;
};

struct cvt_text_chart {
	int ch[CVT_TEXT_CHART_MAX];
	int n;
	struct cvt_text_chart_extra extra[CVT_TEXT_CHART_MAX];
	int nextra;
	int width, height;         /* of each chart; default 100 x 20 */
	struct cvt_series hist;
	size_t nch;                /* channels in the table */
	double *row;               /* one sample of every channel */
};

/*
 * Parses the channel list and "WxH" (size NULL: the default) into tc.
 * Fails (tc empty) on an unknown channel (suggesting the closest), `t`,
 * more than CVT_TEXT_CHART_MAX channels or a bad size. "log.NAME" is a
 * measured channel: a second line in NAME's chart when NAME is listed,
 * else a chart of its own; the front end binds its fn before attaching
 * (cvt_text_chart_bind).
 */
int cvt_text_chart_init(struct cvt_text_chart *tc, const char *channels,
			const char *size, struct cvt_error *err);
/* Binds measured channel `name` ("log.NAME") to fn; -1: not in the list. */
int cvt_text_chart_bind(struct cvt_text_chart *tc, const char *name, cvt_text_chart_value_fn fn,
			void *ctx);
/* The history's sample interval for a run of t_end s. */
double cvt_text_chart_every(double t_end);
/* Allocates the history for a run of t_end s and registers its sampler. */
int cvt_text_chart_attach(struct cvt_text_chart *tc, struct cvt_sim *sim,
			  double t_end, struct cvt_error *err);
/* The charts of [0, t_end] as UTF-8 text, malloc'ed; NULL when out of memory. */
char *cvt_text_chart_render(const struct cvt_text_chart *tc, double t_end,
			    struct cvt_error *err);
void cvt_text_chart_free(struct cvt_text_chart *tc);

#endif
