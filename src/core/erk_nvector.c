/* The small N_Vector: see erk_nvector.h. */
#include "erk_nvector.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Values are stored padded to a multiple of LANES so that the linear
 * combinations (most of ERKStep's work) run as fixed-width blocks; the
 * padding holds whatever linear operations make of zeros and is never
 * read by a norm, a minimum or the caller. */
#define LANES 4

/* The vector, its operations and its values in one allocation: ERKStep
 * clones ~25 vectors a segment set-up, and N_VNewEmpty + N_VCopyOps cost
 * two allocations and ~150 stores each. Freed by destroy alone (nothing
 * here makes an empty clone that SUNDIALS would free with N_VFreeEmpty). */
struct block {
	struct _generic_N_Vector v;
	struct _generic_N_Vector_Ops ops;
	struct cvt_nvector_content c;
	/* the values follow */
};

static struct cvt_nvector_content *content_of(N_Vector v) { return v->content; }
/* the values right after the block of v (make), not through two loads:
 * ERKStep's linear combinations gather a dozen vectors a call */
static double *data_of(N_Vector v) { return (double *)((struct block *)v + 1); }
static sunindextype length_of(N_Vector v) { return content_of(v)->n; }
static sunindextype padded_of(N_Vector v) { return content_of(v)->padded; }

static N_Vector_ID get_id(N_Vector v)
{
	(void)v;
	return SUNDIALS_NVEC_CUSTOM;
}

static N_Vector make(sunindextype n, sunindextype capacity, SUNContext sunctx, N_Vector ops_from);

static N_Vector clone(N_Vector w) { return make(length_of(w), content_of(w)->capacity, w->sunctx, w); }

static void destroy(N_Vector v)
{
	free(v); /* the whole block (make): v is its first member */
}

static void space(N_Vector v, sunindextype *lrw, sunindextype *liw)
{
	*lrw = length_of(v);
	*liw = 1;
}

static realtype *get_array(N_Vector v) { return data_of(v); }
static sunindextype get_length(N_Vector v) { return length_of(v); }

static void linear_sum(realtype a, N_Vector x, realtype b, N_Vector y, N_Vector z)
{
	const double *xd = data_of(x), *yd = data_of(y);
	double *zd = data_of(z);
	for (sunindextype i = 0, n = length_of(z); i < n; i++)
		zd[i] = a * xd[i] + b * yd[i];
}

static void constant(realtype c, N_Vector z)
{
	double *zd = data_of(z);
	for (sunindextype i = 0, n = length_of(z); i < n; i++)
		zd[i] = c;
}

static void prod(N_Vector x, N_Vector y, N_Vector z)
{
	const double *xd = data_of(x), *yd = data_of(y);
	double *zd = data_of(z);
	for (sunindextype i = 0, n = length_of(z); i < n; i++)
		zd[i] = xd[i] * yd[i];
}

static void divide(N_Vector x, N_Vector y, N_Vector z)
{
	const double *xd = data_of(x), *yd = data_of(y);
	double *zd = data_of(z);
	for (sunindextype i = 0, n = length_of(z); i < n; i++)
		zd[i] = xd[i] / yd[i];
}

static void scale(realtype c, N_Vector x, N_Vector z)
{
	const double *xd = data_of(x);
	double *zd = data_of(z);
	for (sunindextype i = 0, n = length_of(z); i < n; i++)
		zd[i] = c * xd[i];
}

static void absolute(N_Vector x, N_Vector z)
{
	const double *xd = data_of(x);
	double *zd = data_of(z);
	for (sunindextype i = 0, n = length_of(z); i < n; i++)
		zd[i] = fabs(xd[i]);
}

static void inverse(N_Vector x, N_Vector z)
{
	const double *xd = data_of(x);
	double *zd = data_of(z);
	for (sunindextype i = 0, n = length_of(z); i < n; i++)
		zd[i] = 1 / xd[i];
}

static void add_const(N_Vector x, realtype b, N_Vector z)
{
	const double *xd = data_of(x);
	double *zd = data_of(z);
	for (sunindextype i = 0, n = length_of(z); i < n; i++)
		zd[i] = xd[i] + b;
}

static realtype dot(N_Vector x, N_Vector y)
{
	const double *xd = data_of(x), *yd = data_of(y);
	double s = 0;
	for (sunindextype i = 0, n = length_of(x); i < n; i++)
		s += xd[i] * yd[i];
	return s;
}

static realtype max_norm(N_Vector x)
{
	const double *xd = data_of(x);
	double m = 0;
	for (sunindextype i = 0, n = length_of(x); i < n; i++)
		if (fabs(xd[i]) > m)
			m = fabs(xd[i]);
	return m;
}

static realtype wsqrsum(N_Vector x, N_Vector w)
{
	const double *xd = data_of(x), *wd = data_of(w);
	double s = 0;
	for (sunindextype i = 0, n = length_of(x); i < n; i++)
		s += (xd[i] * wd[i]) * (xd[i] * wd[i]);
	return s;
}

static realtype wrms_norm(N_Vector x, N_Vector w)
{
	return sqrt(wsqrsum(x, w) / (double)length_of(x));
}

static realtype wrms_norm_mask(N_Vector x, N_Vector w, N_Vector id)
{
	const double *xd = data_of(x), *wd = data_of(w), *idd = data_of(id);
	double s = 0;
	for (sunindextype i = 0, n = length_of(x); i < n; i++)
		if (idd[i] > 0)
			s += (xd[i] * wd[i]) * (xd[i] * wd[i]);
	return sqrt(s / (double)length_of(x));
}

static realtype minimum(N_Vector x)
{
	const double *xd = data_of(x);
	double m = INFINITY;
	for (sunindextype i = 0, n = length_of(x); i < n; i++)
		if (xd[i] < m)
			m = xd[i];
	return m;
}

static void compare(realtype c, N_Vector x, N_Vector z)
{
	const double *xd = data_of(x);
	double *zd = data_of(z);
	for (sunindextype i = 0, n = length_of(z); i < n; i++)
		zd[i] = fabs(xd[i]) >= c ? 1 : 0;
}

static booleantype inv_test(N_Vector x, N_Vector z)
{
	const double *xd = data_of(x);
	double *zd = data_of(z);
	booleantype ok = SUNTRUE;
	for (sunindextype i = 0, n = length_of(z); i < n; i++) {
		if (xd[i] == 0)
			ok = SUNFALSE;
		else
			zd[i] = 1 / xd[i];
	}
	return ok;
}

/* z = sum_k c[k] X[k] (z may be one of the X), LANES components at a time
 * in registers. */
/* z = sum_k cx[k] x[k] over `width` values kept in registers: with width a
 * constant after inlining, each term is a few loads, multiplies and adds
 * with no loop overhead (the model's vectors are a few blocks long). */
static inline void combine_fixed(int width, int used, const double *cx, const double *const *x,
				 double *zd)
{
	double acc[4 * LANES];
#pragma GCC unroll 16
	for (int l = 0; l < width; l++)
		acc[l] = cx[0] * x[0][l];
	for (int k = 1; k < used; k++) {
		const double *xk = x[k];
		double ck = cx[k];
#pragma GCC unroll 16
		for (int l = 0; l < width; l++)
			acc[l] += ck * xk[l];
	}
#pragma GCC unroll 16
	for (int l = 0; l < width; l++)
		zd[l] = acc[l];
}

static int linear_combination(int nvec, realtype *c, N_Vector *X, N_Vector z)
{
	enum { MAX_GATHERED = 32 };
	if (nvec > MAX_GATHERED) {
		/* not from ERKStep with the tables here */
		linear_combination(MAX_GATHERED, c, X, z);
		for (int k = MAX_GATHERED; k < nvec; k++)
			linear_sum(1, z, c[k], X[k], z);
		return 0;
	}
	if (padded_of(z) == LANES) {
		/* one block: every term in two registers' worth of work, the
		 * zeros too (a test a term costs more than the term) */
		const double *x0 = data_of(X[0]);
		double a0 = c[0] * x0[0], a1 = c[0] * x0[1], a2 = c[0] * x0[2], a3 = c[0] * x0[3];
		for (int k = 1; k < nvec; k++) {
			const double *xk = data_of(X[k]);
			double ck = c[k];
			a0 += ck * xk[0];
			a1 += ck * xk[1];
			a2 += ck * xk[2];
			a3 += ck * xk[3];
		}
		double *zd = data_of(z);
		zd[0] = a0, zd[1] = a1, zd[2] = a2, zd[3] = a3;
		return 0;
	}
	/* ERKStep passes every coefficient of a row of the table, and a third
	 * of DOP853's are zero: only the others are gathered */
	const double *x[MAX_GATHERED];
	double cx[MAX_GATHERED];
	int used = 0;
	for (int k = 0; k < nvec; k++) {
		if (c[k] == 0)
			continue;
		cx[used] = c[k];
		x[used++] = data_of(X[k]);
	}
	double *zd = data_of(z);
	if (used == 0) {
		for (sunindextype i = 0, n = padded_of(z); i < n; i++)
			zd[i] = 0;
		return 0;
	}
	switch (padded_of(z)) {
	case LANES:
		combine_fixed(LANES, used, cx, x, zd);
		return 0;
	case 2 * LANES:
		combine_fixed(2 * LANES, used, cx, x, zd);
		return 0;
	case 3 * LANES:
		combine_fixed(3 * LANES, used, cx, x, zd);
		return 0;
	case 4 * LANES:
		combine_fixed(4 * LANES, used, cx, x, zd);
		return 0;
	default:
		break;
	}
	for (sunindextype i = 0, n = padded_of(z); i < n; i += LANES) {
		double acc[LANES];
		for (int l = 0; l < LANES; l++)
			acc[l] = cx[0] * x[0][i + l];
		for (int k = 1; k < used; k++)
			for (int l = 0; l < LANES; l++)
				acc[l] += cx[k] * x[k][i + l];
		for (int l = 0; l < LANES; l++)
			zd[i + l] = acc[l];
	}
	return 0;
}

/* Z[k] = a[k] x + Y[k] */
static int scale_add_multi(int nvec, realtype *a, N_Vector x, N_Vector *Y, N_Vector *Z)
{
	const double *xd = data_of(x);
	for (int k = 0; k < nvec; k++) {
		const double *yd = data_of(Y[k]);
		double *zd = data_of(Z[k]);
		for (sunindextype i = 0, n = length_of(x); i < n; i++)
			zd[i] = a[k] * xd[i] + yd[i];
	}
	return 0;
}

static void set_ops(struct _generic_N_Vector_Ops *o)
{
	memset(o, 0, sizeof *o);
	o->nvgetvectorid = get_id;
	o->nvclone = clone;
	o->nvdestroy = destroy;
	o->nvspace = space;
	o->nvgetarraypointer = get_array;
	o->nvgetlength = get_length;
	o->nvlinearsum = linear_sum;
	o->nvconst = constant;
	o->nvprod = prod;
	o->nvdiv = divide;
	o->nvscale = scale;
	o->nvabs = absolute;
	o->nvinv = inverse;
	o->nvaddconst = add_const;
	o->nvdotprod = dot;
	o->nvmaxnorm = max_norm;
	o->nvwrmsnorm = wrms_norm;
	o->nvwrmsnormmask = wrms_norm_mask;
	o->nvmin = minimum;
	o->nvcompare = compare;
	o->nvinvtest = inv_test;
	o->nvlinearcombination = linear_combination;
	o->nvscaleaddmulti = scale_add_multi;
	o->nvdotprodlocal = dot;
	o->nvmaxnormlocal = max_norm;
	o->nvminlocal = minimum;
	o->nvwsqrsumlocal = wsqrsum;
	o->nvinvtestlocal = inv_test;
}

static N_Vector make(sunindextype n, sunindextype capacity, SUNContext sunctx, N_Vector ops_from)
{
	sunindextype padded = (n + LANES - 1) / LANES * LANES;
	sunindextype room = capacity > padded ? capacity : padded;
	struct block *b = malloc(sizeof *b + (size_t)room * sizeof(double));
	if (!b)
		return NULL;
	if (ops_from)
		b->ops = *ops_from->ops;
	else
		set_ops(&b->ops);
	b->c.n = n;
	b->c.padded = padded;
	b->c.capacity = capacity;
	b->c.data = (double *)(b + 1);
	memset(b->c.data, 0, (size_t)room * sizeof(double));
	b->v.content = &b->c;
	b->v.ops = &b->ops;
	b->v.sunctx = sunctx;
	return &b->v;
}

N_Vector cvt_nvector_new(int n, int capacity, SUNContext sunctx)
{
	return make(n, capacity, sunctx, NULL);
}
