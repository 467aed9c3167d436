/*
 * Headless text charts (text_chart.h): the workbench's renderer over a
 * whole run.
 */
#include "cvtbench/render/text_chart.h"
#include "cvtbench/core/channels.h"
#include "cvtbench/lang/names.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>


int cvt_text_chart_init(struct cvt_text_chart *tc, const char *channels,
			const char *size, struct cvt_error *err)
{
	memset(tc, 0, sizeof *tc);
	tc->width = 100;
	tc->height = 20;
	cvt_channel_table(&tc->nch);
	const char *item = channels;
	for (;;) {
		const char *end = strchr(item, ',');
		size_t len = end ? (size_t)(end - item) : strlen(item);
		char name[64];
		if (len == 0 || len >= sizeof name)
			return cvt_error_set(err, "--chart '%s' must be CHANNEL[,CHANNEL...]", channels);
		memcpy(name, item, len);
		name[len] = '\0';
		int measured = !strncmp(name, "log.", 4);
		int ch = cvt_channel_find(measured ? name + 4 : name);
		if (ch < 0)
			return cvt_error_unknown(err, "--chart", "channel", measured ? name + 4 : name,
						 cvt_channel_names(), NULL);
		if (measured && ch > 0) {
			struct cvt_text_chart_extra *e = &tc->extra[tc->nextra];
			if (tc->nextra == CVT_TEXT_CHART_MAX)
				return cvt_error_set(err, "--chart: more than %d measured channels", CVT_TEXT_CHART_MAX);
			snprintf(e->name, sizeof e->name, "%s", name);
			e->channel = ch;
			e->chart = -1;
			tc->nextra++;
			if (!end)
				break;
			item = end + 1;
			continue;
		}
		if (ch == 0)
			return cvt_error_set(err, "--chart: 't' is the time axis, not a channel to draw");
		if (tc->n == CVT_TEXT_CHART_MAX)
			return cvt_error_set(err, "--chart: more than %d channels", CVT_TEXT_CHART_MAX);
		tc->ch[tc->n++] = ch;
		if (!end)
			break;
		item = end + 1;
	}
	/* a measured channel in its channel's chart, else in one of its own */
	for (int x = 0; x < tc->nextra; x++) {
		for (int k = 0; k < tc->n && tc->extra[x].chart < 0; k++)
			if (tc->ch[k] == tc->extra[x].channel)
				tc->extra[x].chart = k;
		if (tc->extra[x].chart < 0) {
			if (tc->n == CVT_TEXT_CHART_MAX)
				return cvt_error_set(err, "--chart: more than %d channels", CVT_TEXT_CHART_MAX);
			tc->extra[x].chart = tc->n;
			tc->ch[tc->n++] = -1 - x; /* the measured line alone */
		}
	}
	if (size) {
		char *e;
		long w = strtol(size, &e, 10), h = -1;
		if (*e == 'x')
			h = strtol(e + 1, &e, 10);
		if (*e || w < CVT_CHART_MIN_W || w > 1000 || h < CVT_CHART_MIN_H || h > 1000)
			return cvt_error_set(err, "--size '%s' must be WxH with %d <= W <= 1000, %d <= H <= 1000",
					     size, CVT_CHART_MIN_W, CVT_CHART_MIN_H);
		tc->width = (int)w;
		tc->height = (int)h;
	}
	return 0;
}

int cvt_text_chart_bind(struct cvt_text_chart *tc, const char *name, cvt_text_chart_value_fn fn,
			void *ctx)
{
	for (int x = 0; x < tc->nextra; x++)
		if (!strcmp(tc->extra[x].name, name)) {
			tc->extra[x].fn = fn;
			tc->extra[x].ctx = ctx;
			return 0;
		}
	return -1;
}

static void text_chart_sample(void *ctx, const struct cvt_point *pt)
{
	struct cvt_text_chart *tc = ctx;
	const struct cvt_channel_info *tab = cvt_channel_table(NULL);
	for (size_t k = 0; k < tc->nch; k++)
		tc->row[k] = cvt_channel_value(&tab[k], pt);
	for (int x = 0; x < tc->nextra; x++)
		tc->row[tc->nch + (size_t)x] = tc->extra[x].fn ? tc->extra[x].fn(tc->extra[x].ctx, pt->t) : NAN;
	cvt_series_push(&tc->hist, tc->row);
}

double cvt_text_chart_every(double t_end)
{
	return t_end / 20000 > 0.01 ? t_end / 20000 : 0.01;
}

int cvt_text_chart_attach(struct cvt_text_chart *tc, struct cvt_sim *sim,
			  double t_end, struct cvt_error *err)
{
	double every = cvt_text_chart_every(t_end);
	size_t rows = (size_t)(t_end / every) + 2;
	size_t ncol = tc->nch + (size_t)tc->nextra;
	tc->row = malloc(ncol * sizeof *tc->row);
	if (!tc->row)
		return cvt_error_set(err, "out of memory for the chart");
	if (cvt_series_init(&tc->hist, rows, ncol, err))
		return -1;
	const struct cvt_channel_info *tab = cvt_channel_table(NULL);
	int geometry = 0;
	for (int k = 0; k < tc->n; k++)
		geometry |= tc->ch[k] >= 0 && tab[tc->ch[k]].needs_geometry;
	return cvt_sim_add_sampler(sim, every, geometry, text_chart_sample, tc, err);
}

char *cvt_text_chart_render(const struct cvt_text_chart *tc, double t_end,
			    struct cvt_error *err)
{
	struct cvt_grid g;
	if (cvt_grid_init(&g, tc->width, tc->height * tc->n, err))
		return NULL;
	const struct cvt_channel_info *tab = cvt_channel_table(NULL);
	for (int k = 0; k < tc->n; k++) {
		int alone = tc->ch[k] < 0 ? -1 - tc->ch[k] : -1;
		const struct cvt_channel_info *ci = &tab[alone >= 0 ? tc->extra[alone].channel : tc->ch[k]];
		struct cvt_chart c = {
			.title = alone >= 0 ? tc->extra[alone].name : ci->name,
			.unit = strcmp(ci->display_unit, "-") ? ci->display_unit : NULL,
			.src = &tc->hist,
			.nlines = 1,
			.t_end = t_end,
			.window = t_end > 0 ? t_end : 1,
			.scale = CVT_SCALE_AUTO,
		};
		if (alone >= 0)
			c.lines[0] = (struct cvt_chart_line){ .name = tc->extra[alone].name, .col = tc->nch + (size_t)alone, .scale = ci->display_scale };
		else
			c.lines[0] = (struct cvt_chart_line){ .name = ci->name, .col = (size_t)tc->ch[k], .scale = ci->display_scale };
		/* the measured line beside the model's, with its legend entry */
		for (int x = 0; x < tc->nextra && alone < 0; x++)
			if (tc->extra[x].chart == k && c.nlines < CVT_CHART_MAX_LINES)
				c.lines[c.nlines++] = (struct cvt_chart_line){ .name = tc->extra[x].name, .col = tc->nch + (size_t)x, .scale = ci->display_scale };
		for (int l = alone >= 0 ? 0 : 1; l < c.nlines; l++)
			c.points |= 1u << l;
		cvt_chart_render(&g, 0, k * tc->height, tc->width, tc->height, &c, NULL);
	}
	char *text = cvt_grid_to_text(&g);
	cvt_grid_free(&g);
	if (!text)
		cvt_error_set(err, "out of memory for the chart");
	return text;
}

void cvt_text_chart_free(struct cvt_text_chart *tc)
{
	cvt_series_free(&tc->hist);
	free(tc->row);
	tc->row = NULL;
}
