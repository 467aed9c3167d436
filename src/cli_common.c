#include "cvtbench/cli.h"

#include <math.h>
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

int cvt_parse_range(const char *text, double *from, double *to, double *step, long *count,
		    struct cvt_error *err)
{
	char buf[256];
	if (strlen(text) >= sizeof buf)
		return cvt_error_set(err, "range '%.40s...' is too long", text);
	strcpy(buf, text);
	char *a = buf, *b = strchr(a, ':'), *c = b ? strchr(b + 1, ':') : NULL;
	if (!b || !c)
		return cvt_error_set(err, "range '%s' must be FROM:TO:STEP", text);
	*b++ = '\0';
	*c++ = '\0';
	if (cvt_parse_number(a, from) || cvt_parse_number(b, to) || cvt_parse_number(c, step))
		return cvt_error_set(err, "range '%s' must be FROM:TO:STEP with finite numbers", text);
	if (!(*step > 0))
		return cvt_error_set(err, "range '%s': STEP must be positive", text);
	if (*from > *to)
		return cvt_error_set(err, "range '%s': FROM must not exceed TO", text);
	double n = floor((*to - *from) / *step + 1e-9) + 1;
	if (n > 1e7)
		return cvt_error_set(err, "range '%s' has more than 10000000 points", text);
	*count = (long)n;
	return 0;
}
