/* cvtbench geometry: belt geometry against ratio, as CSV. */
#include <stdio.h>

#include "cvtbench/cli/cli.h"
#include "cvtbench/lang/override.h"
#include "cvtbench/cli/options.h"
#include "cvtbench/core/constants.h"
#include "cvtbench/core/geometry.h"
#include "cvtbench/process/csv.h"

static int set_param(void *ctx, const char *text, struct cvt_error *err)
{
	return cvt_override_apply(ctx, text, err);
}

static int print(const struct cvt_params *p, const char *range)
{
	double from, to, step;
	long n;
	struct cvt_error err;
	if (cvt_parse_range(range, &from, &to, &step, &n, &err))
		return cvt_cli_fail(CVT_EXIT_USAGE, &err);
	/* check every point first: bad input writes nothing */
	for (long k = 0; k < n; k++) {
		struct cvt_geometry g;
		if (cvt_geometry_solve(p->a, p->L, cvt_range_value(from, step, k), &g, &err))
			return cvt_cli_fail(CVT_EXIT_USAGE, &err);
	}
	printf("ratio,delta_deg,rp,rs,wrap_p_deg,wrap_s_deg,drp_dratio,drs_dratio\n");
	struct cvt_csv row = { 0 };
	for (long k = 0; k < n; k++) {
		struct cvt_geometry g;
		cvt_geometry_solve(p->a, p->L, cvt_range_value(from, step, k), &g, &err);
		double v[8] = { g.ratio, g.delta * 180 / CVT_PI, g.rp, g.rs, g.wrap_p * 180 / CVT_PI,
				g.wrap_s * 180 / CVT_PI, g.drp_dratio, g.drs_dratio };
		if (cvt_csv_write(&row, stdout, v, 8))
			break; /* the flush below reports it */
	}
	cvt_csv_free(&row);
	return cvt_cli_flush_stdout();
}

int cvt_cli_geometry(int argc, char **argv)
{
	static struct cvt_params p;
	const char *range = "0.1:1:0.05";
	cvt_params_default(&p);
	const struct cvt_opt opts[] = {
		{ "ratio", 0, CVT_OPT_STRING, "FROM:TO:STEP", "the ratios (default 0.1:1:0.05)", &range, NULL },
		{ "set", 0, CVT_OPT_CALL, "NAME=VALUE", "a parameter (a and L shape the belt); repeatable", &p, set_param },
		CVT_OPT_END,
	};
	const struct cvt_command_spec spec = {
		.name = "geometry",
		.synopsis = "[--ratio FROM:TO:STEP] [--set a=M] [--set L=M]",
		.about = "Prints CSV ratio,delta_deg,rp,rs,wrap_p_deg,wrap_s_deg,drp_dratio,drs_dratio\n"
			 "(radii in m).",
		.max_operands = 0,
	};
	struct cvt_operands args;
	int status = cvt_options_parse(&spec, opts, argc, argv, &args);
	return status != CVT_OPTIONS_GO ? status : print(&p, range);
}
