#include "cvtbench/process/diagnostics.h"

size_t cvt_diags_print(struct cvt_diags *d, FILE *to)
{
	cvt_diags_sort(d);
	for (size_t k = 0; k < d->n; k++) {
		char line[CVT_ERROR_MAX + 4200];
		cvt_diag_format(&d->v[k], line, sizeof line);
		fprintf(to, "%s%s\n", d->v[k].file ? "" : "cvtbench: ", line);
	}
	if (d->truncated)
		fprintf(to, "cvtbench: too many errors: only the first %d are shown\n", CVT_DIAGS_MAX);
	return d->n + (d->truncated != 0);
}
