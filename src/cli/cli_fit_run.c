/*
 * One run of `cvtbench fit` (cli_fit_impl.h): the case at a point of the
 * free parameters, its residuals against the log or the targets.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "cli_fit_impl.h"
#include "cvtbench/core/numfmt.h"
#include "cvtbench/core/sim.h"

/* Writes the free parameters' values x (user units) into p. An integer
 * parameter (n_rollers) is moved as a real: the model takes it as one. */
static int put_values(const struct fit *f, const double *x, struct cvt_params *p, struct cvt_error *err)
{
	for (size_t j = 0; j < f->p; j++)
		if (cvt_param_set(p, f->fr[j].pi, x[j], err))
			return -1;
	for (size_t k = 0; k < f->nextra; k++)
		if (cvt_param_set(p, f->extra_pi[k], f->extra_v[k], err))
			return -1;
	return cvt_params_validate(p, err);
}

/* Runs the case at x, residuals into r (f->nres). 0, or -1 with err. */
int cvt_cli_fit_run(struct fit *f, const double *x, double *r, struct outcome *o, struct cvt_error *err)
{
	struct cvt_params p = f->cs.start;
	struct cvt_sim *sim = NULL;
	memset(o, 0, sizeof *o);
	o->rms = NAN;
	cvt_summary_init(&o->summary);
	int rc = put_values(f, x, &p, err) || cvt_sim_create(&sim, &p, err) ? -1 : 0;
	if (!rc)
		cvt_sim_set_step_limit(sim, f->step_limit);
	if (!rc && f->log.loaded) {
		rc = cvt_log_score_attach(&o->score, &f->log.log, sim, p.t_end, err);
		o->have_score = !rc;
	}
	if (!rc && f->ntargets) {
		const struct cvt_summary_key *keys[MAX_TARGETS];
		for (size_t k = 0; k < f->ntargets; k++)
			keys[k] = f->tg[k].key;
		cvt_summary_select(&o->summary, keys, f->ntargets);
		rc = cvt_summary_attach(&o->summary, sim, err);
	}
	struct cvt_player player;
	if (!rc)
		rc = cvt_player_start(&player, &f->cs.sc, sim, NULL, NULL, err) || cvt_player_run(&player, err) ? -1 : 0;
	if (!rc && f->log.loaded) {
		cvt_log_score_finish(&o->score);
		o->used = cvt_log_score_residuals(&o->score, f->objective, r);
		if (f->objective == CVT_LOG_OBJ_SHIFT) {
			o->rms = o->score.shift_rms;
		} else {
			double s2 = 0;
			for (size_t k = 0; k < f->nres; k++)
				s2 += r[k] * r[k];
			o->rms = o->used ? sqrt(s2 / (double)o->used) : NAN;
		}
	}
	if (!rc && f->ntargets) {
		cvt_summary_finish(&o->summary, sim);
		double s2 = 0;
		for (size_t k = 0; k < f->ntargets; k++) {
			double v = f->tg[k].key->get(&o->summary);
			f->tg[k].got = v;
			r[k] = isnan(v) ? f->fail_value : (v - f->tg[k].value) / f->tg[k].tol;
			s2 += r[k] * r[k];
		}
		o->used = f->ntargets;
		o->rms = sqrt(s2 / (double)f->ntargets);
	}
	cvt_summary_release(&o->summary);
	o->steps = sim ? cvt_sim_steps(sim) : 0;
	if (sim)
		cvt_sim_free(sim);
	o->empty = !rc && isnan(o->rms);
	if (o->empty)
		rc = cvt_error_set(err, f->ntargets ? "the run has no value for a target's key"
				   : "the run's model has no rows to set against the log's");
	return rc;
}

void cvt_cli_fit_outcome_free(struct outcome *o)
{
	if (o->have_score)
		cvt_log_score_free(&o->score);
	o->have_score = 0;
}

void cvt_cli_fit_say_values(const struct fit *f, const double *x, char *buf, size_t size)
{
	size_t used = 0;
	buf[0] = 0;
	for (size_t j = 0; j < f->p && used < size; j++) {
		int w = snprintf(buf + used, size - used, "%s%s = %s %s", j ? ", " : "", f->fr[j].pi->name,
				 cvt_num(x[j]).s, f->fr[j].pi->unit);
		used += w > 0 ? (size_t)w : 0;
	}
}
