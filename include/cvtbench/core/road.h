/*
 * Road load (doc/MODEL.md "Engine, flywheel and road"): the multiplier
 * m_road(x) on rolling resistance for the rough and irregular cases, and the bump edges the
 * integrator must stop at. Deterministic: same seed, same road everywhere.
 */
#ifndef CVTBENCH_ROAD_H
#define CVTBENCH_ROAD_H

#define CVT_ROUGH_WAVES 8
#define CVT_BUMP_LENGTH 0.4      /* l, m */
#define CVT_BUMP_FIRST 5.0       /* x_1, m */
#define CVT_BUMP_SPACING 15.0    /* m */

/* n(x): the unit-RMS sum of sines of the rough road. */
double cvt_road_rough_noise(double x, double seed);

/* dn/dx (1/m), and a bound on |d2n/dx2|: sqrt(2/N) sum (2 pi / lambda_k)^2. */
double cvt_road_rough_noise_slope(double x, double seed);
double cvt_road_rough_curvature_bound(void);

/* b(u) = (1 - cos(2 pi u / l)) / 2 on [0, l], else 0. */
double cvt_road_bump_shape(double u);

/*
 * A position on the sequence of bumps: bump j (1-based) starts at x[j].
 * j == 0 means "before the first bump" (x = -inf).
 */
struct cvt_bump_cursor {
	long j;
	double xj;
	double seed;
};

void cvt_bump_cursor_init(struct cvt_bump_cursor *c, double seed);
/* Start of the bump after the cursor's (j + 1). */
double cvt_bump_next_start(const struct cvt_bump_cursor *c);
/* Moves the cursor to the last bump starting at or before x (j = 0 if none). */
void cvt_bump_cursor_seek(struct cvt_bump_cursor *c, double x);
/* Steps to the next / previous bump. */
void cvt_bump_cursor_forward(struct cvt_bump_cursor *c);
void cvt_bump_cursor_back(struct cvt_bump_cursor *c);

/* m_road(x) for a load case (enum cvt_load) by doc/MODEL.md's formulas, computed
 * from scratch; the model floors the rough case at zero (rough_clip). */
double cvt_road_multiplier(int load, double x, double rough_amp,
			   double bump_height, double seed);

#endif
