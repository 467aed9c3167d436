/* cvtbench geometry: belt geometry against ratio, as CSV. */
#include <getopt.h>
#include <stdio.h>

#include "cvtbench/cli/cli.h"
#include "cvtbench/core/geometry.h"

#define PI 3.14159265358979323846

int cvt_cli_geometry(int argc, char **argv)
{
	static const struct option opts[] = {
		{ "ratio", required_argument, NULL, 'r' },
		{ "set", required_argument, NULL, 's' },
		{ "help", no_argument, NULL, 'h' },
		{ NULL, 0, NULL, 0 },
	};
	const char *range = "0.1:1:0.05";
	struct cvt_params p;
	struct cvt_error err;
	cvt_params_default(&p);
	int c;
	opterr = 0;
	optind = 1;
	while ((c = getopt_long(argc, argv, "h", opts, NULL)) != -1) {
		switch (c) {
		case 'r':
			range = optarg;
			break;
		case 's':
			if (cvt_param_assign(&p, optarg, &err))
				return cvt_cli_fail(2, &err);
			break;
		case 'h':
			printf("usage: cvtbench geometry [--ratio FROM:TO:STEP] [--set a=M] [--set L=M]\n"
			       "Prints CSV ratio,delta_deg,rp,rs,wrap_p_deg,wrap_s_deg,drp_dratio,drs_dratio\n"
			       "(radii in m). Default ratio range 0.1:1:0.05.\n");
			return 0;
		default:
			return cvt_cli_failf(2, "geometry: unknown option '%s' (see 'cvtbench geometry --help')",
					     argv[optind - 1]);
		}
	}
	if (optind < argc)
		return cvt_cli_failf(2, "geometry: unexpected argument '%s'", argv[optind]);
	double from, to, step;
	long n;
	if (cvt_parse_range(range, &from, &to, &step, &n, &err))
		return cvt_cli_fail(2, &err);
	/* check every point first: bad input writes nothing */
	for (long k = 0; k < n; k++) {
		struct cvt_geometry g;
		if (cvt_geometry_solve(p.a, p.L, cvt_range_value(from, step, k), &g, &err))
			return cvt_cli_fail(2, &err);
	}
	printf("ratio,delta_deg,rp,rs,wrap_p_deg,wrap_s_deg,drp_dratio,drs_dratio\n");
	for (long k = 0; k < n; k++) {
		struct cvt_geometry g;
		cvt_geometry_solve(p.a, p.L, cvt_range_value(from, step, k), &g, &err);
		printf("%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g\n", g.ratio, g.delta * 180 / PI,
		       g.rp, g.rs, g.wrap_p * 180 / PI, g.wrap_s * 180 / PI, g.drp_dratio, g.drs_dratio);
	}
	return cvt_cli_flush_stdout();
	return 0;
}
