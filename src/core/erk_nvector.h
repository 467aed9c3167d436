/*
 * A small N_Vector for ARKODE (SUNDIALS' documented extension point): one
 * allocation holding a fixed length and its values, and the operations
 * ERKStep uses written as plain loops. NVECTOR_SERIAL's fused linear
 * combination was most of an ERK run's instructions at these sizes (see
 * integrator.c for the measurements).
 */
#ifndef CVTBENCH_ERK_NVECTOR_H
#define CVTBENCH_ERK_NVECTOR_H

#include <sundials/sundials_nvector.h>

/* A vector of n values (zero), or NULL when out of memory. */
N_Vector cvt_nvector_new(int n, SUNContext sunctx);

#endif
