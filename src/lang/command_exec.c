/*
 * The command language's executor (command.h): a parsed command applied to
 * the parameters, a running sim or the front end's callbacks.
 */
#include "cvtbench/lang/command.h"
#include "cvtbench/core/sim.h"

#include <string.h>

/* ---- executor ---- */

/* A relative change of a control with end stops (the throttle). */
static int saturates(const struct cvt_command *c)
{
	return c->kind == CVT_CMD_SET && c->param && c->param->kind == CVT_PARAM_REAL &&
	       (c->param->flags & CVT_PARAM_SATURATES) && c->op != CVT_OP_ABS;
}

/* The end a saturating change reaches, or v inside the range. Landing
 * within rounding of an end is that end: ten presses of +0.1 from 0 give
 * 0.9999999999999999, which is full throttle. */
static double saturate(const struct cvt_param_info *pi, double v, int *at_end)
{
	double snap = 1e-9 * (pi->max - pi->min);
	*at_end = 1;
	if (v >= pi->max - snap)
		return pi->max;
	if (v <= pi->min + snap)
		return pi->min;
	*at_end = 0;
	return v;
}

int cvt_command_resolve(const struct cvt_command *c, const struct cvt_params *p, double *value,
			struct cvt_error *err)
{
	const struct cvt_param_info *pi = c->param;
	double v = c->value;
	if (pi->kind == CVT_PARAM_REAL && c->op != CVT_OP_ABS &&
	    cvt_set_op_result(c->op, cvt_param_get(p, pi), c->value, pi->name, &v, err))
		return -1;
	int at_end;
	if (saturates(c))
		v = saturate(pi, v, &at_end);
	if (cvt_param_check(pi, v, err))
		return -1;
	*value = v;
	return 0;
}

int cvt_command_at_limit(const struct cvt_command *c, const struct cvt_params *p)
{
	if (!saturates(c))
		return 0;
	double v;
	int at_end;
	struct cvt_error ignored;
	if (cvt_set_op_result(c->op, cvt_param_get(p, c->param), c->value, c->param->name, &v, &ignored))
		return 0;
	saturate(c->param, v, &at_end);
	return at_end;
}

int cvt_command_changes_nothing(const struct cvt_command *c, const struct cvt_params *p)
{
	double v;
	struct cvt_error ignored;
	return cvt_command_at_limit(c, p) && !cvt_command_resolve(c, p, &v, &ignored) &&
	       v == cvt_param_get(p, c->param);
}

int cvt_command_is_noop(const struct cvt_command *c, const struct cvt_params *p)
{
	if ((c->kind != CVT_CMD_SET && c->kind != CVT_CMD_LOAD && c->kind != CVT_CMD_END) || !c->param)
		return 0;
	double v;
	struct cvt_error ignored;
	return !cvt_command_resolve(c, p, &v, &ignored) && v == cvt_param_get(p, c->param);
}

static int not_here(const struct cvt_command *c, struct cvt_error *err)
{
	const struct cvt_command_info *info = cvt_command_info_of(c->kind);
	return cvt_error_set(err, "'%s' is not available here", info ? info->name : "?");
}

int cvt_command_ratio_kind(const struct cvt_command *c)
{
	switch (c->kind) {
	case CVT_CMD_ACCELERATE: return CVT_ACCELERATE;
	case CVT_CMD_DECELERATE: return CVT_DECELERATE;
	case CVT_CMD_HOLD: return CVT_HOLD;
	case CVT_CMD_RATIO: return CVT_RATIO;
	default: return -1;
	}
}

/* the table a points command gives */
static enum cvt_points_kind points_kind(const struct cvt_command *c)
{
	const struct cvt_command_info *info = cvt_command_info_of(c->kind);
	int k = info ? cvt_points_kind_of(info->name) : -1;
	return k < 0 ? CVT_POINTS_CURVE : (enum cvt_points_kind)k;
}

int cvt_command_curve_points(const struct cvt_command *c, double *rpm, double *nm,
			     struct cvt_error *err)
{
	/* the values as written (what `save` writes back) */
	for (int k = 0; k < c->argc; k++)
		if (cvt_points_parse(points_kind(c), c->argv[k], &rpm[k], &nm[k], err))
			return -1;
	return 0;
}

int cvt_command_set_points(const struct cvt_command *c, struct cvt_params *p, const double *rpm,
			   const double *nm, struct cvt_error *err)
{
	return cvt_params_set_points(p, points_kind(c), rpm, nm, c->argc, err);
}

/* A table's command (engine_curve, ramp_profile, ...: a row of the points
 * table, params.h): its points replace the table's. */
static int exec_points(const struct cvt_exec *ex, const struct cvt_command *c, struct cvt_error *err)
{
	double rpm[CVT_COMMAND_MAX_ARGS], nm[CVT_COMMAND_MAX_ARGS];
	if (cvt_command_curve_points(c, rpm, nm, err))
		return -1;
	struct cvt_params curved = ex->sim ? *cvt_sim_params(ex->sim) : *ex->params;
	if (cvt_command_set_points(c, &curved, rpm, nm, err))
		return -1;
	if (ex->sim)
		return cvt_sim_set_params(ex->sim, &curved, cvt_command_info_of(c->kind)->name, err);
	if (!ex->params_partial &&
	    (ex->running ? cvt_params_validate_running(&curved, err) : cvt_params_validate(&curved, err)))
		return -1;
	*ex->params = curved;
	return 0;
}

static int exec_model(const struct cvt_exec *ex, const struct cvt_command *c, struct cvt_error *err)
{
	double v;
	const struct cvt_command_info *info = cvt_command_info_of(c->kind);
	if (info && cvt_points_kind_of(info->name) >= 0)
		return exec_points(ex, c, err);
	switch (c->kind) {
	case CVT_CMD_SET:
	case CVT_CMD_LOAD:
	case CVT_CMD_END:
		if (ex->sim) {
			if (cvt_command_resolve(c, cvt_sim_params(ex->sim), &v, err))
				return -1;
			if (cvt_command_is_noop(c, cvt_sim_params(ex->sim)))
				return 0; /* no restart for it */
			return cvt_sim_set(ex->sim, c->param, v, err);
		}
		if (cvt_command_resolve(c, ex->params, &v, err))
			return -1;
		if (cvt_command_changes_nothing(c, ex->params))
			return 0;
		if (ex->params_partial)
			return cvt_param_set(ex->params, c->param, v, err);
		struct cvt_params next = *ex->params;
		if (cvt_param_set(&next, c->param, v, err) ||
		    (ex->running ? cvt_params_validate_running(&next, err) : cvt_params_validate(&next, err)))
			return -1;
		*ex->params = next;
		return 0;
	case CVT_CMD_ACCELERATE:
	case CVT_CMD_DECELERATE:
	case CVT_CMD_HOLD:
	case CVT_CMD_RATIO:
		if (ex->sim)
			return cvt_sim_ratio(ex->sim, (enum cvt_ratio_command)cvt_command_ratio_kind(c), c->value, err);
		if (c->kind == CVT_CMD_RATIO)
			return cvt_command_check_ratio(c->value, ex->params, err);
		return 0;
	default:
		return cvt_error_set(err, "internal error: not a model command");
	}
}

static int exec_front(const struct cvt_exec *ex, const struct cvt_command *c, struct cvt_error *err)
{
	cvt_command_fn *run = ex->ops ? ex->ops->run[c->kind] : NULL;
	if (!run)
		return not_here(c, err);
	return run(ex->ctx, c, err);
}

int cvt_command_exec(const struct cvt_exec *ex, const struct cvt_command *c, struct cvt_error *err)
{
	const struct cvt_command_info *info = cvt_command_info_of(c->kind);
	if (!info)
		return cvt_error_set(err, "internal error: unknown command kind %d", (int)c->kind);
	if (c->timed) {
		if (ex->ops && ex->ops->schedule)
			return ex->ops->schedule(ex->ctx, c, err);
		return cvt_error_set(err, "'at' works only in scenario files");
	}
	if (c->kind == CVT_CMD_INCLUDE)
		return cvt_error_set(err, "'include' works only in scenario files");
	if (info->scope & CVT_SCOPE_FRONT)
		return exec_front(ex, c, err);
	if (!ex->sim && !ex->params)
		return cvt_error_set(err, "no simulation to apply '%s' to", info->name);
	if (exec_model(ex, c, err))
		return -1;
	if (ex->ops && ex->ops->changed)
		ex->ops->changed(ex->ctx, c);
	return 0;
}

int cvt_command_run_line(const struct cvt_exec *ex, const char *line, struct cvt_error *err)
{
	struct cvt_command c;
	int rc = cvt_command_parse(line, CVT_ORIGIN_PROMPT, &c, NULL, err);
	if (rc)
		return rc > 0 ? 0 : -1;
	rc = cvt_command_exec(ex, &c, err);
	cvt_command_clear(&c);
	return rc;
}
