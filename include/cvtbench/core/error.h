/*
 * Errors as values. The core never prints: a failing function fills a
 * struct cvt_error and returns -1, so `return cvt_error_set(err, ...)` is one
 * line. Messages follow git's style: lowercase, values quoted as '%s', no
 * full stop. A NULL err is allowed everywhere and means "caller not
 * interested".
 */
#ifndef CVTBENCH_ERROR_H
#define CVTBENCH_ERROR_H

#include <stddef.h>

#define CVT_ERROR_MAX 512

struct cvt_error {
	char msg[CVT_ERROR_MAX];
};

#if defined(__GNUC__)
#define CVT_PRINTF(f, a) __attribute__((format(printf, f, a)))
#else
#define CVT_PRINTF(f, a)
#endif

/* Formats the message into err (truncating at CVT_ERROR_MAX) and returns -1. */
int cvt_error_set(struct cvt_error *err, const char *fmt, ...) CVT_PRINTF(2, 3);

/* Prepends "prefix: " to an existing message; returns -1. */
int cvt_error_prefix(struct cvt_error *err, const char *fmt, ...) CVT_PRINTF(2, 3);

#endif
