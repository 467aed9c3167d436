#include "cvtbench/cli/cli.h"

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
		return 0;
	return cvt_cli_failf(1, "cannot write standard output: %s", strerror(errno ? errno : EIO));
}
