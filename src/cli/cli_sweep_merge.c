/*
 * cvtbench sweep --merge SHARD.csv...: the shards of a sweep run apart
 * (--shard K/N, on one machine or many) joined into the whole sweep, rows
 * in point order, after checking that no point is missing or doubled
 * (sweep_merge.h). Exit 0; 1 when some rows carry an error (as the sweep
 * itself); 2 when the files are not one whole sweep (nothing is written).
 */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cvtbench/cli/cli.h"
#include "cvtbench/analysis/sweep_merge.h"

int cvt_cli_sweep_merge(int argc, char **argv)
{
	const char **paths = malloc((size_t)argc * sizeof *paths);
	size_t n = 0;
	int dashdash = 0;
	if (!paths)
		return cvt_cli_failf(1, "sweep: out of memory");
	for (int k = 1; k < argc; k++) {
		if (!dashdash && !strcmp(argv[k], "--merge"))
			continue;
		if (!dashdash && !strcmp(argv[k], "--")) {
			dashdash = 1;
			continue;
		}
		if (!dashdash && argv[k][0] == '-' && argv[k][1]) {
			free(paths);
			return cvt_cli_failf(2, "--merge: '%s' does not go with --merge (it takes only the shards' CSV files)",
					     argv[k]);
		}
		paths[n++] = argv[k];
	}
	struct cvt_error err;
	long failed = 0;
	int rc = cvt_sweep_merge(paths, n, stdout, &failed, &err);
	free(paths);
	if (rc)
		return cvt_cli_fail(2, &err);
	if (cvt_cli_flush_stdout())
		return 1;
	if (failed)
		return cvt_cli_failf(1, "sweep: %ld point%s failed (see the error column)", failed,
				     failed == 1 ? "" : "s");
	return 0;
}
