#include "cvtbench/lang/names.h"
#include "cvtbench/core/params.h" /* cvt_suggest */

#include <stdio.h>

int cvt_error_unknown_as(struct cvt_error *err, const char *lead, const char *name,
			 const char *const *names, const char *hint)
{
	const char *close = names ? cvt_suggest(name, names) : NULL;
	if (close)
		return cvt_error_set(err, "%s '%s' (did you mean '%s'?)", lead, name, close);
	if (hint)
		return cvt_error_set(err, "%s '%s' (%s)", lead, name, hint);
	return cvt_error_set(err, "%s '%s'", lead, name);
}

int cvt_error_unknown(struct cvt_error *err, const char *prefix, const char *what,
		      const char *name, const char *const *names, const char *hint)
{
	char lead[CVT_ERROR_MAX / 2];
	snprintf(lead, sizeof lead, "%s%sunknown %s", prefix ? prefix : "", prefix ? ": " : "", what);
	return cvt_error_unknown_as(err, lead, name, names, hint);
}
