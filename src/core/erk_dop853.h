/*
 * Coefficients of DOP853: the explicit Runge-Kutta pair of order 8 with
 * embedded error estimators of orders 5 and 3 and a dense output of order
 * 7 (E. Hairer, S. P. Norsett, G. Wanner, "Solving Ordinary Differential
 * Equations I", 2nd ed., Springer 1993, section II.10; the coefficients of
 * Hairer's published code dop853). Published data, written out here as
 * tables.
 *
 * Stages 0..11 make the step; b_j = a[12][j] (stage 12, at c = 1, is the
 * new solution itself, so its derivative is f at the end of the step);
 * stages 13..15 are the extra stages of the dense output. The 5th-order
 * estimator is the error h sum_j e5_j k_j; the 3rd-order one is not used
 * (ARKODE takes a single linear embedding).
 */
#ifndef CVTBENCH_ERK_DOP853_H
#define CVTBENCH_ERK_DOP853_H

#include <stdio.h> /* SUNDIALS 6.4's arkode_butcher.h uses FILE without it */
#include <arkode/arkode_butcher.h>

#define CVT_DOP853_STAGES 12       /* the 8th-order step */
#define CVT_DOP853_STAGES_FSAL 13  /* and the stage at the new solution */
#define CVT_DOP853_STAGES_DENSE 16 /* and the three of the dense output */
#define CVT_DOP853_DENSE_ROWS 4    /* dense-output coefficient rows beyond the cubic Hermite part */

extern const double cvt_dop853_c[CVT_DOP853_STAGES_DENSE];
extern const double cvt_dop853_a[CVT_DOP853_STAGES_DENSE][CVT_DOP853_STAGES_DENSE];
extern const double cvt_dop853_e5[CVT_DOP853_STAGES];
extern const double cvt_dop853_d[CVT_DOP853_DENSE_ROWS][CVT_DOP853_STAGES_DENSE];

/* ERKStep's table: the 13 stages (the 12 of the step and the one at the new
 * solution: integrator_erk.c says why), b the new solution's row, the
 * embedding's weights b - e5. NULL when out of memory. */
ARKodeButcherTable cvt_dop853_table(void);

#endif
