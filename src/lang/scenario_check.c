/*
 * Scenario validation (scenario.h): every command replayed on a shadow of
 * the parameters, without running the model, and a refusal blamed on the
 * line that set the value it names.
 */
#include "scenario_impl.h"
#include "cvtbench/lang/override.h"
#include "cvtbench/core/sim.h"
#include "cvtbench/core/model.h"
#include "cvtbench/core/components.h"
#include "cvtbench/core/numfmt.h"

#include <stdio.h>
#include <string.h>

/* a table's command is one of the points table's rows (params.h), so a new
 * table is a parameter command without a line here */
int cvt_scenario_is_param_command(const struct cvt_command *c)
{
	if (c->kind == CVT_CMD_SET || c->kind == CVT_CMD_LOAD || c->kind == CVT_CMD_END)
		return 1;
	const struct cvt_command_info *info = cvt_command_info_of(c->kind);
	return info && cvt_points_kind_of(info->name) >= 0;
}

int cvt_scenario_is_front(const struct cvt_command *c)
{
	const struct cvt_command_info *info = cvt_command_info_of(c->kind);
	return info && (info->scope & CVT_SCOPE_FRONT);
}

static void cmd_diag(struct cvt_diags *d, const struct cvt_command *c, int col, const char *msg)
{
	cvt_diag_add(d, c->file, c->line, col > 0 ? col : c->col, "%s", msg);
}

/*
 * The ratio law's history, followed without integrating: the schedule's
 * i(t) and target depend on the commands and parameters alone, so every
 * conflict a run would meet at a command (a target left outside a range
 * narrowed later, a geometry change the current ratio cannot take) is
 * found here, with the command's position. Other laws (whose ratio is a
 * state) are checked when they run.
 */
struct shadow {
	int on;
	struct cvt_model m;
	double y[CVT_MAX_STATES];
};

static void shadow_start(struct shadow *sh, const struct cvt_params *p)
{
	sh->on = 0;
	if (!p)
		return;
	cvt_model_init(&sh->m, p);
	if (sh->m.law != &cvt_ratio_schedule)
		return;
	cvt_model_initial_state(&sh->m, sh->y);
	sh->on = 1;
}

/* The schedule as it is at t (past a kink the ratio holds its target). */
static void shadow_at(struct shadow *sh, double t)
{
	cvt_model_lock_modes(&sh->m, t, sh->y);
}

static int shadow_ratio(struct shadow *sh, const struct cvt_command *c, double t, struct cvt_error *err)
{
	int kind = cvt_command_ratio_kind(c);
	if (!sh->on || kind < 0)
		return 0;
	shadow_at(sh, t);
	return cvt_model_ratio_command(&sh->m, t, sh->y, (enum cvt_ratio_command)kind, c->value, err);
}

/* A parameter change from prev to next at the command's time, as the sim
 * takes it (cvt_sim_set). */
static int shadow_set(struct shadow *sh, const struct cvt_command *c, const struct cvt_params *prev,
		      const struct cvt_params *next, struct cvt_error *err)
{
	if (!sh->on || !c->param)
		return 0;
	shadow_at(sh, c->at);
	double v;
	if (cvt_command_resolve(c, prev, &v, err))
		return -1;
	char what[96];
	snprintf(what, sizeof what, "%s = %s", c->param->name, cvt_num(v).s);
	if (cvt_model_check_params(&sh->m, next, c->at, sh->y, 0, what, err))
		return -1;
	cvt_model_set_params(&sh->m, next, c->at, sh->y, 0);
	return 0;
}

int cvt_scenario_validate(const struct cvt_scenario *sc, const struct cvt_params *base,
			  const char *const *overrides, size_t noverrides,
			  struct cvt_params *initial, struct cvt_diags *d)
{
	return cvt_scenario_validate_flags(sc, base, overrides, noverrides, 0, initial, d);
}

/*
 * Who made the start's constraints fail. The start is the parameters
 * before the scenario (and --set) with each parameter's last setting
 * applied in the order of those settings; the blame goes to the setting
 * from which on the error is the one of the whole start (the last command,
 * or --set, that made it fail). The message names the other parameters
 * set on the way that it depends on: a number whose slight change either
 * way changes what validation says, a word whose undoing makes it pass. The engine curve
 * counts as one setting.
 */
struct setter {
	const struct cvt_param_info *pi;   /* NULL: a table */
	int table;                         /* enum cvt_points_kind, -1: a parameter */
	const struct cvt_command *c;       /* or */
	const char *override;
};

struct setters {
	struct setter v[256];
	size_t n;
	int overflow;
};

static void setter_add(struct setters *ss, const struct cvt_param_info *pi, int table,
		       const struct cvt_command *c, const char *override)
{
	for (size_t k = 0; k < ss->n; k++)
		if (ss->v[k].pi == pi && ss->v[k].table == table) { /* the last setter of each, in setting order */
			memmove(&ss->v[k], &ss->v[k + 1], (ss->n - k - 1) * sizeof ss->v[0]);
			ss->n--;
			break;
		}
	if (ss->n == sizeof ss->v / sizeof ss->v[0]) {
		ss->overflow = 1;
		return;
	}
	ss->v[ss->n++] = (struct setter){ pi, table, c, override };
}

/* q's value of a setter's parameter or table from src */
static void copy_param(struct cvt_params *q, const struct cvt_params *src, const struct setter *s)
{
	if (!s->pi) {
		cvt_params_copy_points(q, src, (enum cvt_points_kind)s->table);
		return;
	}
	struct cvt_error ignored;
	(void)cvt_param_set(q, s->pi, cvt_param_get(src, s->pi), &ignored);
}

/* Whether validation of q says msg. */
static int says(const struct cvt_params *q, const char *msg)
{
	struct cvt_error why;
	return cvt_params_validate(q, &why) && !strcmp(why.msg, msg);
}

static int depends(const struct cvt_params *p, const struct cvt_params *prior, const struct setter *s,
		   const char *msg)
{
	struct cvt_params q = *p;
	struct cvt_error why, ignored;
	if (!s->pi)
		return 0;
	if (s->pi->kind == CVT_PARAM_WORD) {
		copy_param(&q, prior, s);
		return !cvt_params_validate(&q, &why);
	}
	/* a change either way: a parameter that only crosses into another
	 * constraint on one side (ratio_min at ratio0) is not this one's */
	double v = cvt_param_get(p, s->pi);
	for (int side = -1; side <= 1; side += 2) {
		q = *p;
		if (cvt_param_set(&q, s->pi, v == 0 ? side * 1e-9 : v * (1 + side * 1e-5), &ignored) ||
		    says(&q, msg))
			return 0;
	}
	return 1;
}

static void where(const struct setter *s, char *buf, size_t size)
{
	const char *name = s->pi ? s->pi->name : cvt_points_info((enum cvt_points_kind)s->table)->command;
	if (s->override)
		snprintf(buf, size, "%s (--set %s)", name, s->override);
	else
		snprintf(buf, size, "%s (%s:%d)", name, s->c->file ? s->c->file : "?", s->c->line);
}

/* Adds the start's constraint error msg to d at its culprit; 0 when no
 * setting made it (the caller falls back). */
static int blame(struct cvt_diags *d, const struct setters *ss, const struct cvt_params *p,
		 const struct cvt_params *prior, const char *msg)
{
	if (ss->overflow || !ss->n)
		return 0;
	/* from the end back: the earliest setting after which it always fails so */
	size_t culprit = ss->n;
	for (size_t k = ss->n; k-- > 0;) {
		struct cvt_params q = *prior;
		for (size_t j = 0; j <= k; j++)
			copy_param(&q, p, &ss->v[j]);
		if (!says(&q, msg))
			break;
		culprit = k;
	}
	if (culprit == ss->n)
		return 0;
	/* the prefix before the culprit did not say msg: the culprit did it */
	{
		struct cvt_params q = *prior;
		for (size_t j = 0; j < culprit; j++)
			copy_param(&q, p, &ss->v[j]);
		if (says(&q, msg))
			return 0; /* it held before any setting */
	}
	char text[CVT_ERROR_MAX];
	size_t used = (size_t)snprintf(text, sizeof text, "%s", msg);
	int first = 1;
	for (size_t k = 0; k < ss->n && used < sizeof text; k++) {
		if (k == culprit || !depends(p, prior, &ss->v[k], msg))
			continue;
		char w[256];
		where(&ss->v[k], w, sizeof w);
		used += (size_t)snprintf(text + used, sizeof text - used, "%s%s", first ? " (with " : ", ", w);
		first = 0;
	}
	if (!first && used < sizeof text)
		snprintf(text + used, sizeof text - used, ")");
	const struct setter *b = &ss->v[culprit];
	if (b->override)
		cvt_diag_add(d, NULL, 0, 0, "--set %s: %s", b->override, text);
	else
		cmd_diag(d, b->c, b->c->arg_col, text);
	return 1;
}

int cvt_scenario_validate_flags(const struct cvt_scenario *sc, const struct cvt_params *base,
				const char *const *overrides, size_t noverrides, unsigned flags,
				struct cvt_params *initial, struct cvt_diags *d)
{
	size_t before = d->n + (size_t)d->truncated;
	struct cvt_params p;
	struct cvt_error err;
	if (base)
		p = *base;
	else
		cvt_params_default(&p);
	struct cvt_exec ex = { .params = &p, .params_partial = 1 };
	const struct cvt_command *last_cross = NULL;
	const struct cvt_params prior = p;
	struct setters ss;
	ss.n = 0;
	ss.overflow = 0;
	size_t k;
	/* the time-0 block: ranges as each applies, constraints at its end */
	for (k = 0; k < sc->n_start; k++) {
		const struct cvt_command *c = &sc->cmds[k];
		if (!cvt_scenario_is_param_command(c))
			continue;
		struct cvt_command now = *c;
		now.timed = 0;
		if (cvt_command_exec(&ex, &now, &err))
			cmd_diag(d, c, c->arg_col, err.msg);
		else {
			if (c->param && (c->param->flags & CVT_PARAM_CROSS))
				last_cross = c;
			int table = c->param ? -1 : cvt_points_kind_of(cvt_command_info_of(c->kind)->name);
			if (c->param || table >= 0)
				setter_add(&ss, c->param, table, c, NULL);
		}
	}
	for (size_t j = 0; j < noverrides; j++) {
		if (cvt_override_apply(&p, overrides[j], &err)) {
			cvt_diag_add(d, NULL, 0, 0, "--set %s: %s", overrides[j], err.msg);
			continue;
		}
		const char *eq = strchr(overrides[j], '=');
		char name[64];
		snprintf(name, sizeof name, "%.*s", eq ? (int)(eq - overrides[j]) : 0, overrides[j]);
		const struct cvt_param_info *pi = cvt_param_find(name);
		if (pi)
			setter_add(&ss, pi, -1, NULL, overrides[j]);
	}
	int start_ok = 1;
	if (cvt_params_validate(&p, &err)) {
		start_ok = 0;
		if (flags & CVT_VALIDATE_NO_START_CROSS)
			/* the sweep's points check them */;
		else if (blame(d, &ss, &p, &prior, err.msg))
			/* at the line that made it fail */;
		else if (last_cross)
			cmd_diag(d, last_cross, last_cross->arg_col, err.msg);
		else
			cvt_diag_add(d, sc->name, 0, 0, "%s", err.msg);
	}
	if (initial)
		*initial = p;
	struct shadow sh;
	shadow_start(&sh, start_ok ? &p : NULL);
	/* what the start's ratio law refuses, wherever it is asked for: here,
	 * as bad input before anything runs (a rate nothing would use is a
	 * mistake, not a no-op) */
	for (size_t j = 0; j < noverrides; j++) {
		const char *eq = strchr(overrides[j], '=');
		char name[64];
		snprintf(name, sizeof name, "%.*s", eq ? (int)(eq - overrides[j]) : 0, overrides[j]);
		if (cvt_forces_refuses(&p, -1, cvt_param_find(name), &err))
			cvt_diag_add(d, NULL, 0, 0, "--set %s: %s", overrides[j], err.msg);
	}
	for (k = 0; k < sc->n_start; k++) {
		const struct cvt_command *c = &sc->cmds[k];
		if (cvt_forces_refuses(&p, cvt_command_ratio_kind(c), cvt_scenario_is_param_command(c) ? c->param : NULL, &err)) {
			cmd_diag(d, c, cvt_command_ratio_kind(c) >= 0 ? c->col : c->arg_col, err.msg);
			continue;
		}
		if (c->kind == CVT_CMD_RATIO && start_ok &&
		    cvt_command_check_ratio(c->value, &p, &err))
			cmd_diag(d, c, c->arg_col, err.msg);
		else if (shadow_ratio(&sh, c, 0, &err))
			cmd_diag(d, c, c->arg_col, err.msg);
	}
	/* the timed commands, in time order, against what they will meet */
	ex.params_partial = !start_ok;
	ex.running = 1;
	for (; k < sc->n; k++) {
		const struct cvt_command *c = &sc->cmds[k];
		if (c->at > p.t_end && !sc->end_broken) {
			char msg[CVT_ERROR_MAX];
			snprintf(msg, sizeof msg, "time %s is after the end of the run (t_end = %s s)",
				 cvt_num(c->at).s, cvt_num(p.t_end).s);
			cmd_diag(d, c, c->time_col, msg);
			continue;
		}
		if (cvt_scenario_is_front(c))
			continue;
		struct cvt_command now = *c;
		now.timed = 0;
		struct cvt_params prev = p;
		/* the sim refuses these (cvt_sim_set_params): here they are bad
		 * input, with the command's position, before anything runs */
		if (cvt_forces_refuses(&p, cvt_command_ratio_kind(c), cvt_scenario_is_param_command(c) ? c->param : NULL, &err) ||
		    cvt_command_exec(&ex, &now, &err) ||
		    (c->at > 0 && cvt_params_check_started(&prev, &p, NULL, &err)) ||
		    (cvt_scenario_is_param_command(c) ? shadow_set(&sh, c, &prev, &p, &err) : shadow_ratio(&sh, c, c->at, &err))) {
			cmd_diag(d, c, c->arg_col, err.msg);
			p = prev; /* refused: the run goes on without it */
		}
	}
	return d->n + (size_t)d->truncated > before ? -1 : 0;
}
