#include "cvtbench/core/error.h"

#include <stdarg.h>
#include <stdio.h>
#include <string.h>

int cvt_error_set(struct cvt_error *err, const char *fmt, ...)
{
	if (err) {
		va_list ap;
		va_start(ap, fmt);
		vsnprintf(err->msg, sizeof err->msg, fmt, ap);
		va_end(ap);
	}
	return -1;
}

int cvt_error_prefix(struct cvt_error *err, const char *fmt, ...)
{
	if (err) {
		char prefix[CVT_ERROR_MAX];
		va_list ap;
		va_start(ap, fmt);
		int n = vsnprintf(prefix, sizeof prefix - 2, fmt, ap);
		va_end(ap);
		if (n < 0)
			return -1;
		size_t plen = strlen(prefix), mlen = strlen(err->msg);
		memcpy(prefix + plen, ": ", 3);
		plen += 2;
		if (plen + mlen >= sizeof err->msg)
			mlen = sizeof err->msg - plen - 1;
		memmove(err->msg + plen, err->msg, mlen);
		memcpy(err->msg, prefix, plen);
		err->msg[plen + mlen] = '\0';
	}
	return -1;
}
