#include "cvtbench/cli/summary_keys.h"
#include "cvtbench/lang/names.h"

#include <string.h>

static int add(struct cvt_key_list *l, const struct cvt_summary_key *k, int implied,
	       struct cvt_error *err)
{
	for (size_t j = 0; j < l->n; j++)
		if (l->v[j] == k) {
			l->implied[j] &= (unsigned char)implied;
			return 0;
		}
	if (l->n == CVT_POOL_MAX_METRICS)
		return cvt_error_set(err, "--metric: more than %d keys", CVT_POOL_MAX_METRICS);
	l->implied[l->n] = (unsigned char)implied;
	l->v[l->n++] = k;
	return 0;
}

size_t cvt_key_list_shown(const struct cvt_key_list *l, const struct cvt_summary *s,
			  const struct cvt_summary_key **out)
{
	size_t n = 0;
	for (size_t j = 0; j < l->n; j++)
		if (!(l->implied[j] && (l->v[j]->flags & CVT_KEY_MECHANICAL) && !s->mechanical))
			out[n++] = l->v[j];
	return n;
}

int cvt_key_list_summary(void *list, const char *value, struct cvt_error *err)
{
	size_t n;
	const struct cvt_summary_key *keys = cvt_summary_keys(&n);
	if (value && strcmp(value, "all"))
		return cvt_error_set(err, "--summary='%s': the only value is 'all' (every key, the "
				     "analysis metrics too)", value);
	/* the study's keys, and the mechanical CVT's (listed for runs that have it) */
	for (size_t k = 0; k < n; k++)
		if ((value || k < CVT_SUMMARY_STUDY_KEYS || (keys[k].flags & CVT_KEY_MECHANICAL)) &&
		    add(list, &keys[k], 1, err))
			return -1;
	return 0;
}

int cvt_key_list_add(void *list, const char *text, struct cvt_error *err)
{
	size_t nkeys;
	const struct cvt_summary_key *keys = cvt_summary_keys(&nkeys);
	const char *names[CVT_POOL_MAX_METRICS + 1];
	size_t m = nkeys < CVT_POOL_MAX_METRICS ? nkeys : CVT_POOL_MAX_METRICS;
	for (size_t j = 0; j < m; j++)
		names[j] = keys[j].name;
	names[m] = NULL;
	const char *item = text;
	for (;;) {
		const char *end = strchr(item, ',');
		size_t len = end ? (size_t)(end - item) : strlen(item);
		char name[64];
		if (len == 0 || len >= sizeof name)
			return cvt_error_set(err, "--metric '%s': empty or overlong key", text);
		memcpy(name, item, len);
		name[len] = '\0';
		const struct cvt_summary_key *k = cvt_summary_find(name);
		if (!k)
			return cvt_error_unknown(err, "--metric", "key", name, names,
						 "the keys are those of 'cvtbench run --summary=all'");
		if (add(list, k, 0, err))
			return -1;
		if (!end)
			return 0;
		item = end + 1;
	}
}
