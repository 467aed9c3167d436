#include "cvtbench/core/road.h"
#include "cvtbench/core/params.h"

#include <math.h>

#define PI 3.14159265358979323846
#define GOLDEN_FRAC 0.6180339887498949

static double frac(double v)
{
	return v - floor(v);
}

/* lambda_k = 10 m * 0.05^((k - 1)/(N - 1)), 10 m down to 0.5 m */
static double wavelength(int k)
{
	return 10.0 * pow(0.05, (double)(k - 1) / (CVT_ROUGH_WAVES - 1));
}

static double phase(int k, double seed)
{
	return 2 * PI * frac((k + seed) * GOLDEN_FRAC);
}

double cvt_road_rough_noise_slope(double x, double seed)
{
	double sum = 0;
	for (int k = 1; k <= CVT_ROUGH_WAVES; k++) {
		double w = 2 * PI / wavelength(k);
		sum += w * cos(w * x + phase(k, seed));
	}
	return sqrt(2.0 / CVT_ROUGH_WAVES) * sum;
}

double cvt_road_rough_curvature_bound(void)
{
	double sum = 0;
	for (int k = 1; k <= CVT_ROUGH_WAVES; k++) {
		double w = 2 * PI / wavelength(k);
		sum += w * w;
	}
	return sqrt(2.0 / CVT_ROUGH_WAVES) * sum;
}

double cvt_road_rough_noise(double x, double seed)
{
	double sum = 0;
	for (int k = 1; k <= CVT_ROUGH_WAVES; k++) {
		sum += sin(2 * PI * x / wavelength(k) + phase(k, seed));
	}
	return sqrt(2.0 / CVT_ROUGH_WAVES) * sum;
}

double cvt_road_bump_shape(double u)
{
	if (u < 0 || u > CVT_BUMP_LENGTH)
		return 0;
	return 0.5 * (1 - cos(2 * PI * u / CVT_BUMP_LENGTH));
}

/* Distance from bump j to bump j + 1. */
static double gap_after(long j, double seed)
{
	return CVT_BUMP_SPACING * (0.5 + frac((j + seed) * GOLDEN_FRAC));
}

void cvt_bump_cursor_init(struct cvt_bump_cursor *c, double seed)
{
	c->j = 0;
	c->xj = -INFINITY;
	c->seed = seed;
}

double cvt_bump_next_start(const struct cvt_bump_cursor *c)
{
	return c->j == 0 ? CVT_BUMP_FIRST : c->xj + gap_after(c->j, c->seed);
}

void cvt_bump_cursor_forward(struct cvt_bump_cursor *c)
{
	c->xj = cvt_bump_next_start(c);
	c->j++;
}

void cvt_bump_cursor_back(struct cvt_bump_cursor *c)
{
	if (c->j <= 1) {
		cvt_bump_cursor_init(c, c->seed);
		return;
	}
	c->j--;
	c->xj -= gap_after(c->j, c->seed);
}

void cvt_bump_cursor_seek(struct cvt_bump_cursor *c, double x)
{
	while (cvt_bump_next_start(c) <= x)
		cvt_bump_cursor_forward(c);
	while (c->j > 0 && c->xj > x)
		cvt_bump_cursor_back(c);
}

double cvt_road_multiplier(int load, double x, double rough_amp, double bump_height,
			   double seed)
{
	switch (load) {
	case CVT_LOAD_ROUGH:
		return 1 + rough_amp * cvt_road_rough_noise(x, seed);
	case CVT_LOAD_IRREGULAR: {
		struct cvt_bump_cursor c;
		cvt_bump_cursor_init(&c, seed);
		cvt_bump_cursor_seek(&c, x);
		return 1 + (c.j > 0 ? bump_height * cvt_road_bump_shape(x - c.xj) : 0);
	}
	default:
		return 1;
	}
}
