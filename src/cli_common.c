#include "cvtbench/cli.h"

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
