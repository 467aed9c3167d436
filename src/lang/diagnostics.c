/*
 * Scenario diagnostics (scenario.h): the file:line:col messages that
 * loading and validation collect, their text escaped, formatted and sorted.
 */
#include "scenario_impl.h"
#include "cvtbench/core/grow.h"

#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void cvt_diags_free(struct cvt_diags *d)
{
	free(d->v);
	memset(d, 0, sizeof *d);
}

/* The length of the valid UTF-8 sequence at s (1 to 4), or 0. */
static int utf8_len(const unsigned char *s)
{
	unsigned c = s[0];
	int n = c < 0x80 ? 1 : c >= 0xC2 && c <= 0xDF ? 2 : c >= 0xE0 && c <= 0xEF ? 3 :
		c >= 0xF0 && c <= 0xF4 ? 4 : 0;
	/* the second byte's range excludes overlong forms, surrogates and
	 * code points above U+10FFFF */
	unsigned lo = c == 0xE0 ? 0xA0 : c == 0xF0 ? 0x90 : 0x80;
	unsigned hi = c == 0xED ? 0x9F : c == 0xF4 ? 0x8F : 0xBF;
	for (int k = 1; k < n; k++) {
		unsigned b = s[k];
		if (k == 1 ? b < lo || b > hi : (b & 0xC0) != 0x80)
			return 0;
	}
	return n;
}

/*
 * A message quotes the file's own text (an unknown name, a bad value): bytes
 * that are not UTF-8, and control characters, are written \xHH so that a
 * terminal shows what the file holds and nothing else.
 */
static void escape_text(char *msg, size_t size)
{
	char out[CVT_ERROR_MAX];
	size_t o = 0;
	const unsigned char *p = (const unsigned char *)msg;
	while (*p && o + 5 < sizeof out) {
		int n = *p < 0x20 || *p == 0x7F ? 0 : utf8_len(p);
		if (n) {
			memcpy(out + o, p, (size_t)n);
			o += (size_t)n;
			p += n;
		} else {
			o += (size_t)snprintf(out + o, sizeof out - o, "\\x%02X", *p++);
		}
	}
	out[o] = '\0';
	snprintf(msg, size, "%s", out);
}

void cvt_diag_add(struct cvt_diags *d, const char *file, int line, int col,
		  const char *fmt, ...)
{
	if (d->n >= CVT_DIAGS_MAX) {
		d->truncated = 1;
		return;
	}
	if (CVT_GROW(&d->v, &d->cap, d->n + 1)) {
		d->truncated = 1;
		return;
	}
	struct cvt_diag *g = &d->v[d->n++];
	g->file = file;
	g->line = line;
	g->col = col;
	va_list ap;
	va_start(ap, fmt);
	vsnprintf(g->msg, sizeof g->msg, fmt, ap);
	va_end(ap);
	escape_text(g->msg, sizeof g->msg);
}

size_t cvt_diag_format(const struct cvt_diag *g, char *buf, size_t size)
{
	int n;
	if (!g->file)
		n = snprintf(buf, size, "%s", g->msg);
	else if (g->line <= 0)
		n = snprintf(buf, size, "%s: error: %s", g->file, g->msg);
	else if (g->col <= 0)
		n = snprintf(buf, size, "%s:%d: error: %s", g->file, g->line, g->msg);
	else
		n = snprintf(buf, size, "%s:%d:%d: error: %s", g->file, g->line, g->col, g->msg);
	return n < 0 ? 0 : (size_t)n;
}

struct diag_key {
	size_t file_rank, seq;
	int line, col;
};

static int diag_key_cmp(const void *a, const void *b)
{
	const struct diag_key *x = a, *y = b;
	if (x->file_rank != y->file_rank)
		return x->file_rank < y->file_rank ? -1 : 1;
	if (x->line != y->line)
		return x->line < y->line ? -1 : 1;
	if (x->col != y->col)
		return x->col < y->col ? -1 : 1;
	return x->seq < y->seq ? -1 : x->seq > y->seq;
}

void cvt_diags_sort(struct cvt_diags *d)
{
	if (d->n < 2)
		return;
	struct diag_key *keys = malloc(d->n * sizeof *keys);
	struct cvt_diag *sorted = malloc(d->n * sizeof *sorted);
	if (!keys || !sorted) {
		free(keys);
		free(sorted);
		return;
	}
	for (size_t k = 0; k < d->n; k++) {
		size_t rank = k;
		for (size_t j = 0; j < k; j++) {
			if (d->v[j].file == d->v[k].file) {
				rank = keys[j].file_rank;
				break;
			}
		}
		keys[k] = (struct diag_key){ rank, k, d->v[k].line, d->v[k].col };
	}
	qsort(keys, d->n, sizeof *keys, diag_key_cmp);
	for (size_t k = 0; k < d->n; k++)
		sorted[k] = d->v[keys[k].seq];
	memcpy(d->v, sorted, d->n * sizeof *sorted);
	free(keys);
	free(sorted);
}
