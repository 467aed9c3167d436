#include "cvtbench/cli/cli.h"
#include "cvtbench/cli/options.h"
#include "cvtbench/process/case.h"
#include "cvtbench/process/diagnostics.h"

#include <errno.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

int cvt_cli_fail(int status, const struct cvt_error *err)
{
	fprintf(stderr, "cvtbench: %s\n", err->msg);
	return status;
}

int cvt_cli_failf(int status, const char *fmt, ...)
{
	va_list ap;
	fputs("cvtbench: ", stderr);
	va_start(ap, fmt);
	vfprintf(stderr, fmt, ap);
	va_end(ap);
	fputc('\n', stderr);
	return status;
}

int cvt_cli_flush_stdout(void)
{
	/* errno is left alone: an earlier write's failure (ENOSPC) is the reason
	 * when this last flush has nothing left to fail on */
	if (fflush(stdout) == 0 && !ferror(stdout))
		return CVT_EXIT_OK;
	return cvt_cli_failf(CVT_EXIT_RUNTIME, "cannot write standard output: %s",
			     strerror(errno ? errno : EIO));
}

int cvt_cli_prepare(struct cvt_case *c, const char *path, const struct cvt_params *base,
		    const struct cvt_sets *sets, unsigned flags)
{
	struct cvt_diags d = { 0 };
	int bad = cvt_case_prepare(c, path, base, sets->v, sets->n, flags, &d);
	cvt_diags_print(&d, stderr);
	cvt_diags_free(&d);
	return bad ? CVT_EXIT_USAGE : CVT_EXIT_OK;
}

int cvt_cli_case_status(int case_rc)
{
	return case_rc == CVT_CASE_OK ? CVT_EXIT_OK
	       : case_rc == CVT_CASE_INVALID ? CVT_EXIT_USAGE : CVT_EXIT_RUNTIME;
}
