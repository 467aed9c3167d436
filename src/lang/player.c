/*
 * The scenario player (scenario.h): applies a loaded scenario's commands to
 * a simulation at their times.
 */
#include "scenario_impl.h"
#include "cvtbench/core/sim.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

static int run_one(struct cvt_player *pl, const struct cvt_command *c, struct cvt_error *err)
{
	struct cvt_command now = *c;
	now.timed = 0;
	if (cvt_command_exec(&pl->ex, &now, err)) {
		if (c->file)
			cvt_error_prefix(err, "%s:%d:%d: error", c->file, c->line, c->col);
		return -1;
	}
	return 0;
}

int cvt_player_start(struct cvt_player *pl, const struct cvt_scenario *sc, struct cvt_sim *sim,
		     const struct cvt_command_ops *ops, void *ctx, struct cvt_error *err)
{
	memset(pl, 0, sizeof *pl);
	pl->sc = sc;
	pl->ex.sim = sim;
	pl->ex.ops = ops;
	pl->ex.ctx = ctx;
	int rc = 0;
	for (pl->next = 0; pl->next < sc->n_start; pl->next++) {
		const struct cvt_command *c = &sc->cmds[pl->next];
		if (cvt_scenario_is_param_command(c))
			continue;
		if (cvt_scenario_is_front(c) && !ops)
			continue;
		if (run_one(pl, c, err))
			rc = -1;
	}
	cvt_sim_set_next_stop(sim, cvt_player_next_time(pl));
	return rc;
}

double cvt_player_next_time(const struct cvt_player *pl)
{
	if (pl->next >= pl->sc->n)
		return INFINITY;
	return pl->sc->cmds[pl->next].at;
}

int cvt_player_apply_due(struct cvt_player *pl, struct cvt_error *err)
{
	int rc = 0;
	double now = cvt_sim_time(pl->ex.sim);
	while (pl->next < pl->sc->n && pl->sc->cmds[pl->next].at <= now) {
		const struct cvt_command *c = &pl->sc->cmds[pl->next++];
		if (cvt_scenario_is_front(c) && !pl->ex.ops)
			continue;
		if (run_one(pl, c, rc ? NULL : err))
			rc = -1;
	}
	cvt_sim_set_next_stop(pl->ex.sim, cvt_player_next_time(pl));
	return rc;
}

/* Whether every command due at tc changes nothing (each a parameter
 * command whose value is already in force, in turn): then the run need not
 * stop at tc for them, and a run with them takes the steps of one without. */
static int due_noop(const struct cvt_player *pl, double tc)
{
	struct cvt_params p = *cvt_sim_params(pl->ex.sim);
	for (size_t k = pl->next; k < pl->sc->n && pl->sc->cmds[k].at <= tc; k++) {
		const struct cvt_command *c = &pl->sc->cmds[k];
		if (cvt_scenario_is_front(c) && !pl->ex.ops)
			continue;
		if (!cvt_command_is_noop(c, &p))
			return 0;
	}
	return 1;
}

int cvt_player_params_at(const struct cvt_player *pl, double t, struct cvt_params *p)
{
	for (size_t k = pl->next; k < pl->sc->n && pl->sc->cmds[k].at <= t; k++) {
		const struct cvt_command *c = &pl->sc->cmds[k];
		if (cvt_scenario_is_front(c))
			continue;
		double v;
		struct cvt_error ignored;
		if (!cvt_scenario_is_param_command(c) || !c->param ||
		    cvt_command_resolve(c, p, &v, &ignored) || cvt_param_set(p, c->param, v, &ignored))
			return -1;
	}
	return 0;
}

int cvt_player_advance(struct cvt_player *pl, double t, int stop_exactly, struct cvt_error *err)
{
	struct cvt_sim *sim = pl->ex.sim;
	int rc = 0;
	while (cvt_player_next_time(pl) <= t) {
		double tc = cvt_player_next_time(pl);
		if (tc > cvt_sim_time(sim) && cvt_sim_advance(sim, tc, !due_noop(pl, tc), err))
			return -1;
		if (cvt_player_apply_due(pl, rc ? NULL : err))
			rc = -1;
	}
	if (t > cvt_sim_time(sim) && cvt_sim_advance(sim, t, stop_exactly, err))
		return -1;
	return rc;
}

int cvt_player_run(struct cvt_player *pl, struct cvt_error *err)
{
	if (cvt_player_advance(pl, cvt_sim_params(pl->ex.sim)->t_end, 1, err))
		return -1;
	cvt_sim_flush(pl->ex.sim);
	return 0;
}
