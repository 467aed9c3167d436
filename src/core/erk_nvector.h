/*
 * A small N_Vector for ARKODE (SUNDIALS' documented extension point): one
 * allocation holding a fixed length and its values, and the operations
 * ERKStep uses written as plain loops. NVECTOR_SERIAL's fused linear
 * combination was most of an ERK run's instructions at these sizes (see
 * integrator_erk.c for the measurements).
 */
#ifndef CVTBENCH_ERK_NVECTOR_H
#define CVTBENCH_ERK_NVECTOR_H

#include <sundials/sundials_nvector.h>

/*
 * A vector of n values (zero) with room for capacity >= n (its clones
 * too), or NULL when out of memory. The operations see n values; the
 * room past them is the caller's (the integrator's quadratures: the
 * right-hand side writes whole derivatives into ERKStep's vectors). The
 * linear combinations may also write the values past n up to the next
 * multiple of four (content.padded).
 */
N_Vector cvt_nvector_new(int n, int capacity, SUNContext sunctx);

/* Its content; data holds max(padded, capacity) values, the first n meaningful. */
struct cvt_nvector_content {
	sunindextype n, padded, capacity;
	double *data;
};

/* The values of a vector made by cvt_nvector_new: what N_VGetArrayPointer
 * gives, without its two calls (the right-hand side's glue asks twice an
 * evaluation). */
static inline double *cvt_nvector_data(N_Vector v)
{
	return ((struct cvt_nvector_content *)v->content)->data;
}

#endif
