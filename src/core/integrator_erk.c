/*
 * The ERK8 method behind include/cvtbench/core/integrator.h (see
 * integrator_impl.h).
 *
 * ERK8: ARKODE ERKStep takes the steps with DOP853 (erk_dop853.h) given as
 * a user Butcher table of 13 stages: the 12 of the 8th-order step and a
 * 13th at c = 1 whose row is b, i.e. the new solution. SUNDIALS 6.4.1's
 * ERKStep takes the last stage's derivative as f at the end of the step
 * whenever that stage sits at c = 1, without checking that its row is b;
 * with a table where it is not (DOP853's 12 stages alone, Fehlberg 13_7_8)
 * the next step starts from a wrong derivative. The 13th stage makes the
 * assumption true and costs nothing: its derivative is the next step's
 * first stage.
 *
 * Measured on the study's default case (21 s, 10 states, rtol 1e-8, a
 * throwaway driver of model.c through this interface; error = worst
 * component at t_end relative to max(|y|, floor) against ERK8 at rtol
 * 1e-14; instructions by callgrind for the whole process, of which ~0.7M
 * are start-up):
 *   DOP853 + the 13th stage  228 steps  2902 rhs  4.5e-9   6.1M instructions
 *   DOP853, 12 stages        848 steps 10119 rhs  3.1e-6   (the bug above)
 *   Fehlberg 13_7_8 + stage  203 steps  2701 rhs  1.0e-6   (tol as mapped here;
 *                            290 steps  3806 rhs  9.7e-9   at rtol 1e-10)
 *   Fehlberg 13_7_8          478 steps  6586 rhs  1.2e-6
 *   CVODE BDF (for scale)   1986 steps  2604 rhs  1.5e-6
 * DOP853 is the cheapest for the accuracy and has a 7th-order continuous
 * extension of its own; Verner's 8(7) pair was not tried. ARKODE's other
 * step-size controllers took as many or more steps for the same error.
 * NVECTOR_SERIAL's linear combinations were 62% of a run's instructions
 * (12.6M in all); the small vector of erk_nvector.c brings the run to 6.1M.
 *
 * The step's stages: ERKStep does not expose them, but it evaluates them
 * through erk_rhs in order, so the last twelve evaluations of an accepted
 * step are its stages 1..12 (checked by their times: take_stages), and a
 * continuous extension costs only DOP853's three extra stages. Steps that
 * are not read pay nothing.
 *
 * Quadratures (the energy ledger: integrals f never reads) stay out of
 * ERKStep's vectors: each accepted step adds h sum_s b_s k_s of its own
 * stages (step_quadratures), which is what ERKStep would have computed for
 * them, and their errors stay out of the error test (cvt_integ_weights). On the
 * default case (4 states and 6 ledger terms) ERKStep's linear combinations
 * shrink from three blocks of four values to one, and the run takes 219
 * steps instead of 231 with the same accuracy against the reference table
 * (worst key 6.2e-10 against 5.6e-10; energy residual 4.1e-12).
 */
#include <math.h>
#include <string.h>

#include "erk_nvector.h"
#include "integrator_impl.h"

/* what state_at aims at, relative to max(|y|, floor): a quarter of the
 * contract's 1e-7, as the check is made at one point of the step */
#define DENSE_TARGET 2.5e-8

/* ERKStep's right-hand side: its vectors are erk_nvector.h's, of nsolve
 * values with room for all n. f reads no quadrature (whatever the room
 * past nsolve holds in y) and writes the whole derivative into dy, where
 * ERKStep sees its part and the ring keeps the rest (take_stages). */
static int erk_rhs(sunrealtype t, N_Vector yv, N_Vector dyv, void *user)
{
	struct cvt_integrator *it = user;
	double *dy = cvt_nvector_data(dyv);
	int bad = it->rhs(t, cvt_nvector_data(yv), dy, it->user);
	if (bad)
		it->rhs_fail_t = t;
	it->ring[it->ring_pos] = dy;
	it->ring_t[it->ring_pos] = t;
	it->ring_pos = (it->ring_pos + 1) % RING;
	return bad;
}

/* An evaluation of f made here (not by a solver). */
static int own_rhs(struct cvt_integrator *it, double t, const double *y, double *dy)
{
	it->own_evals++;
	it->in_own = 1;
	int bad = it->rhs(t, y, dy, it->user);
	it->in_own = 0;
	if (bad)
		it->rhs_fail_t = t;
	if (bad && !it->deferred) {
		it->deferred = 1;
		it->deferred_t = t;
	}
	return bad;
}

static int make_table(struct cvt_integrator *it, struct cvt_error *err)
{
	it->table = cvt_dop853_table();
	if (!it->table)
		return cvt_error_set(err, "solver failed: out of memory");
	return 0;
}

int cvt_integ_start_erk(struct cvt_integrator *it, double t0, struct cvt_error *err)
{
	if (!it->erk) {
		if (!it->table && make_table(it, err))
			return -1;
		it->erk = ERKStepCreate(erk_rhs, t0, it->ev, it->sunctx);
		if (!it->erk)
			return cvt_error_set(err, "solver failed: out of memory");
		CHECK(it, ERKStepSetErrHandlerFn(it->erk, cvt_integ_error_handler, it), err);
		CHECK(it, ERKStepSetUserData(it->erk, it), err);
		CHECK(it, ERKStepSetTable(it->erk, it->table), err);
		CHECK(it, ERKStepSetMaxNumSteps(it->erk, -1), err);
	} else {
		cvt_integ_count_erk(it);
		CHECK(it, ERKStepReInit(it->erk, erk_rhs, t0, it->ev), err);
	}
	CHECK(it, ERKStepWFtolerances(it->erk, cvt_integ_weights), err);
	CHECK(it, ERKStepSetInitStep(it->erk, INITIAL_STEP), err);
	return 0;
}

/* --------------------------------------------------------- ERK helpers */

/* f at the start and at the end of the last step, computed on demand. */
const double *cvt_integ_f_start(struct cvt_integrator *it)
{
	if (!it->f_prev_ok) {
		own_rhs(it, it->t_prev, it->y_prev, it->f_prev);
		it->f_prev_ok = 1;
	}
	return it->f_prev;
}

const double *cvt_integ_f_end(struct cvt_integrator *it)
{
	if (!it->f_ok) {
		own_rhs(it, it->t, it->y, it->f);
		it->f_ok = 1;
	}
	return it->f;
}

/* z = y0 + h sum_{j < s} a[s][j] k_j */
static void stage_state(const struct cvt_integrator *it, int s, const double *y0, double h,
			double *const *k, double *z)
{
	const double *a = cvt_dop853_a[s];
	int n = it->n;
	for (int m = 0; m < n; m++)
		z[m] = 0;
	for (int j = 0; j < s; j++) {
		if (a[j] == 0) /* DOP853 is a third zeros */
			continue;
		const double *restrict kj = k[j];
		double *restrict zz = z, aj = a[j];
		for (int m = 0; m < n; m++)
			zz[m] += aj * kj[m];
	}
	for (int m = 0; m < n; m++)
		z[m] = y0[m] + h * z[m];
}

/* Stages 1..11 of a step of length h from (t0, y0), k[0] = f there; the
 * new solution into ynew (if not NULL). */
static void stages_from(struct cvt_integrator *it, double t0, const double *y0, double h,
			double *const *k, double *ynew)
{
	for (int s = 1; s < NS; s++) {
		stage_state(it, s, y0, h, k, it->ywork);
		own_rhs(it, t0 + cvt_dop853_c[s] * h, it->ywork, k[s]);
	}
	if (ynew)
		stage_state(it, NS, y0, h, k, ynew); /* row 12 is b */
}

/*
 * ERKStep evaluates stages 1..12 of a step in order, the accepted attempt's
 * last, each into its own vector F[s] (whose room past nsolve holds the
 * quadratures' rates: erk_rhs), which it leaves alone until its next step;
 * so the ring's last 12 entries are the step's stages if their times are
 * t_prev + c_s h, and stage[1..12] point at them (no copy): then the
 * quadratures need no evaluation and the continuous extension only its
 * three own stages.
 * Anything else (a future ERKStep that orders its work differently) finds
 * the times wrong and the stages are computed again into stage_own.
 */
static void take_stages(struct cvt_integrator *it, double h)
{
	double tol = 1e-13 * (fabs(it->t_prev) + fabs(h));
	it->stages_ok = 0;
	for (int s = 1; s <= NS; s++)
		it->stage[s] = it->stage_own[s];
	for (int s = NS; s >= 1; s--) {
		int idx = ((it->ring_pos - 1 - (NS - s)) % RING + RING) % RING;
		if (!(fabs(it->ring_t[idx] - (it->t_prev + cvt_dop853_c[s] * h)) <= tol))
			return;
	}
	for (int s = 1; s <= NS; s++)
		it->stage[s] = it->ring[((it->ring_pos - 1 - (NS - s)) % RING + RING) % RING];
	/* stage 12 is f at the new solution */
	memcpy(it->f, it->stage[NS], (size_t)it->n * sizeof(double));
	it->f_ok = 1;
	it->stages_ok = 1;
}

/*
 * DOP853's continuous extension of the step (t0, y0) -> (t0 + h, y1) with
 * k[0..12] known: its three own stages, then the coefficients d[7 m + r]
 * of component m.
 */
static void dense_coefficients(struct cvt_integrator *it, double t0, const double *y0, double h,
			       const double *y1, double *const *k, double *d)
{
	for (int s = NS_FSAL; s < NS_DENSE; s++) {
		stage_state(it, s, y0, h, k, it->ywork);
		own_rhs(it, t0 + cvt_dop853_c[s] * h, it->ywork, k[s]);
	}
	int n = it->n;
	for (int r = 0; r < CVT_DOP853_DENSE_ROWS; r++) {
		double *restrict acc = it->dense_rows[r];
		for (int m = 0; m < n; m++)
			acc[m] = 0;
		for (int s = 0; s < NS_DENSE; s++) {
			double c = cvt_dop853_d[r][s];
			if (c == 0)
				continue;
			const double *restrict ks = k[s];
			for (int m = 0; m < n; m++)
				acc[m] += c * ks[m];
		}
	}
	for (int m = 0; m < n; m++, d += 7) {
		double dy = y1[m] - y0[m];
		double f0 = k[0][m], f1 = k[NS][m];
		d[0] = dy;
		d[1] = h * f0 - dy;
		d[2] = 2 * dy - h * (f1 + f0);
		for (int r = 0; r < CVT_DOP853_DENSE_ROWS; r++)
			d[3 + r] = h * it->dense_rows[r][m];
	}
}

/* The continuous extension at x = (t - t0) / h in [0, 1]. */
static void dense_poly(const double *d, const double *y0, double x, double *y, int ncomp)
{
	double x1 = 1 - x;
	for (int m = 0; m < ncomp; m++, d += 7) {
		/* y0 + x (d0 + x1 (d1 + x (d2 + x1 (d3 + x (d4 + x1 (d5 + x d6)))))) */
		double v = d[5] + x * d[6];
		v = d[4] + x1 * v;
		v = d[3] + x * v;
		v = d[2] + x1 * v;
		v = d[1] + x * v;
		v = d[0] + x1 * v;
		y[m] = y0[m] + x * v;
	}
}

/* The last step's stages k[0..12] over h, k[0] = f at its start: the
 * ring's where take_stages found them, else computed again into stage_own. */
static double **step_stages(struct cvt_integrator *it, double h)
{
	double **k = it->stage;
	size_t bytes = (size_t)it->n * sizeof **k;
	memcpy(k[0], cvt_integ_f_start(it), bytes);
	if (!it->stages_ok) {
		for (int s = 1; s <= NS; s++)
			k[s] = it->stage_own[s];
		stages_from(it, it->t_prev, it->y_prev, h, k, NULL);
		memcpy(k[NS], cvt_integ_f_end(it), bytes);
	}
	return k;
}

/* The last step's own continuous extension. */
void cvt_integ_dense_eval(struct cvt_integrator *it, double t, double *y, int ncomp)
{
	double h = it->t - it->t_prev;
	if (!it->dense_ok) {
		double **k = step_stages(it, h);
		dense_coefficients(it, it->t_prev, it->y_prev, h, it->y, k, it->dense);
		it->dense_ok = 1;
	}
	dense_poly(it->dense, it->y_prev, h > 0 ? (t - it->t_prev) / h : 1, y, ncomp);
}

/* The state at t from a step from (t_prev, y_prev) ending exactly at t. */
void cvt_integ_restep(struct cvt_integrator *it, double t, double *ynew)
{
	memcpy(it->restage[0], cvt_integ_f_start(it), (size_t)it->n * sizeof(double));
	stages_from(it, it->t_prev, it->y_prev, t - it->t_prev, it->restage, ynew);
}

/*
 * The accurate extension behind state_at. DOP853's own continuous
 * extension (order 7) misses the drive line's shaft mode by ~1e-5 of the
 * twist rate's floor at the default tolerance (the steps are ~2.8 rad of
 * that mode long: ERK8's accuracy on the solution does not need more), so
 * each step that is read is checked once: a step ending exactly at its
 * midpoint against the extension there. Where they differ by more than
 * DENSE_TARGET (relative to max(|y|, floor)), the step is cut into m equal
 * pieces whose ends are steps ending exactly there and whose own DOP853
 * extensions are m^8 times more accurate; m from the measured difference.
 */
static void refine(struct cvt_integrator *it)
{
	int n = it->n;
	double h = it->t - it->t_prev, tm = it->t_prev + 0.5 * h;
	double *ymid = it->sub_y0[MAX_SUB], *yd = it->ywork2;
	cvt_integ_restep(it, tm, ymid);
	cvt_integ_dense_eval(it, tm, yd, n);
	double worst = 0;
	for (int m = 0; m < n; m++) {
		double e = fabs(yd[m] - ymid[m]) / fmax(fabs(ymid[m]), it->abs_floor[m]);
		if (e > worst)
			worst = e;
	}
	int pieces = 1;
	if (worst > DENSE_TARGET) {
		pieces = (int)ceil(pow(worst / DENSE_TARGET, 1.0 / 8));
		pieces = pieces < 2 ? 2 : pieces > MAX_SUB ? MAX_SUB : pieces;
	}
	it->pieces = pieces;
	it->refined_ok = 1;
	if (pieces == 1)
		return;
	/* the pieces' ends: steps from (t_prev, y_prev) ending exactly there */
	memcpy(it->sub_y0[0], it->y_prev, (size_t)n * sizeof *ymid);
	for (int j = 1; j < pieces; j++) {
		double tj = it->t_prev + h * j / pieces;
		if (2 * j == pieces)
			memcpy(it->sub_y0[j], ymid, (size_t)n * sizeof *ymid);
		else
			cvt_integ_restep(it, tj, it->sub_y0[j]);
	}
	double **k = it->substage;
	for (int j = 0; j < pieces; j++) {
		double t0 = it->t_prev + h * j / pieces;
		double t1 = j + 1 < pieces ? it->t_prev + h * (j + 1) / pieces : it->t;
		const double *y0 = it->sub_y0[j], *y1 = j + 1 < pieces ? it->sub_y0[j + 1] : it->y;
		if (j == 0)
			memcpy(k[0], cvt_integ_f_start(it), (size_t)n * sizeof **k);
		else
			own_rhs(it, t0, y0, k[0]);
		stages_from(it, t0, y0, t1 - t0, k, it->ywork2);
		own_rhs(it, t1, it->ywork2, k[NS]);
		dense_coefficients(it, t0, y0, t1 - t0, y1, k, it->sub_dense[j]);
	}
}

void cvt_integ_refined_eval(struct cvt_integrator *it, double t, double *y, int ncomp)
{
	if (!it->refined_ok)
		refine(it);
	if (it->pieces == 1) {
		cvt_integ_dense_eval(it, t, y, ncomp);
		return;
	}
	double h = it->t - it->t_prev;
	int j = (int)floor((t - it->t_prev) / h * it->pieces);
	j = j < 0 ? 0 : j >= it->pieces ? it->pieces - 1 : j;
	double t0 = it->t_prev + h * j / it->pieces;
	double t1 = j + 1 < it->pieces ? it->t_prev + h * (j + 1) / it->pieces : it->t;
	dense_poly(it->sub_dense[j], it->sub_y0[j], (t - t0) / (t1 - t0), y, ncomp);
}

/*
 * The quadratures over the last step, ERKStep's own formula for its
 * components applied to the rest: y_q(t_prev + h) = y_q(t_prev) +
 * h sum_s b_s k_s, from the step's stages (computed again where the ring
 * does not hold them). At a stop ERKStep's step ends a few roundoffs short
 * of it: the end's rate carries the quadratures there.
 */
static int step_quadratures(struct cvt_integrator *it, double h, struct cvt_error *err)
{
	int n = it->n;
	const double *k0 = NULL;
	if (!it->f_prev_ok && it->stages_ok) {
		/* after a restart: ERKStep's own evaluation at the step's start,
		 * the ring's entry before stage 1. Only its quadratures' part is
		 * that: at the step's end ERKStep copies the end's f over its own
		 * part (first same as last), so cvt_integ_f_start must not take it. */
		int idx = ((it->ring_pos - 1 - NS) % RING + RING) % RING;
		if (it->ring_t[idx] == it->t_prev)
			k0 = it->ring[idx];
	}
	double *const *k = it->stage;
	if (!k0) {
		k = step_stages(it, h);
		k0 = k[0];
	}
	const double *kend = k[NS];
	double beyond = it->t - (it->t_prev + h);
	/* the weighted stages and their weights once a step, not once a
	 * quadrature (the same terms in the same order) */
	const double *ks[NS + 1];
	double bs[NS + 1];
	int nw = it->nweighted;
	for (int j = 0; j < nw; j++) {
		int s = it->weighted[j];
		ks[j] = s == 0 ? k0 : k[s];
		bs[j] = cvt_dop853_a[NS][s];
	}
	for (int m = it->nsolve; m < n; m++) {
		double sum = 0;
		for (int j = 0; j < nw; j++)
			sum += bs[j] * ks[j][m];
		it->y[m] = it->y_prev[m] + h * sum + beyond * kend[m];
		if (!isfinite(it->y[m]))
			return cvt_integ_not_finite(it->t, err);
	}
	return 0;
}

int cvt_integ_erk_step(struct cvt_integrator *it, double tstop, int *found, struct cvt_error *err)
{
	if (it->resync) {
		memcpy(N_VGetArrayPointer(it->ev), it->y, (size_t)it->nsolve * sizeof *it->y);
		CHECK(it, ERKStepReset(it->erk, it->t, it->ev), err);
		it->tstop_set = TSTOP_UNKNOWN;
		it->resync = 0;
	}
	if (cvt_integ_set_stop(it, it->erk, ERKStepSetStopTime, tstop, err))
		return -1;
	double tret;
	it->stages_ok = 0; /* stage[] may point into the ring, which the step overwrites */
	int flag = ERKStepEvolve(it->erk, it->t + 1.0, it->ev, &tret, ARK_ONE_STEP);
	if (flag < 0)
		return cvt_integ_solver_failed(it, flag, it->t, err);
	if (cvt_integ_accept_step(it, it->ev, it->nsolve, tret, err))
		return -1;
	double h_last = it->t - it->t_prev;
	if (ERKStepGetLastStep(it->erk, &h_last) == 0)
		take_stages(it, h_last);
	else
		it->stages_ok = 0;
	int result = CVT_STEP_OK;
	if (flag == ARK_TSTOP_RETURN) {
		/* ARKODE ends the step a few roundoffs short of tstop and returns
		 * its interpolant there; continue from exactly (tstop, y) */
		it->t = isfinite(tstop) ? tstop : tret;
		it->tstop_set = TSTOP_UNKNOWN;
		it->resync = 1;
		result = CVT_STEP_TSTOP;
	}
	if (it->nsolve < it->n && step_quadratures(it, h_last, err))
		return -1;
	if (it->nroots) {
		if (it->roots(it->t, it->y, it->g, it->user) < 0)
			return cvt_error_set(err, "the event functions could not be evaluated at t = %.9g s", it->t);
		int crossings = cvt_integ_find_crossings(it, found, err);
		if (crossings < 0)
			return -1;
		if (crossings)
			return cvt_integ_end_at_root(it, found, err);
		cvt_integ_follow_signs(it, it->g);
		cvt_integ_keep_g_end(it);
	}
	return result;
}
