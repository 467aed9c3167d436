/* Joining a sweep's shards (sweep_merge.h). */
#include "cvtbench/analysis/sweep_merge.h"
#include "cvtbench/analysis/sweep.h"
#include "cvtbench/core/grow.h"
#include "cvtbench/process/regfile.h"

#include <errno.h>
#include <stdlib.h>
#include <string.h>

#define SHARD_FORMAT "# cvtbench sweep shard %ld/%ld of %ld points"

int cvt_sweep_shard_comment(char *buf, size_t size, long k, long n, long total)
{
	return snprintf(buf, size, SHARD_FORMAT "\n", k, n, total);
}

struct shard {
	const char *path;
	char *text;
	size_t len;
	long k, n, total;
	const char *header;
	size_t header_len;
	long rows;
};

struct row {
	long point;
	size_t shard;
	long line;
	const char *text;
	size_t len;
};

struct rows {
	struct row *v;
	size_t n, cap;
};

static int read_whole(const char *path, char **text, size_t *len, struct cvt_error *err)
{
	/* regular files only, as every other input: a FIFO with no writer
	 * would block the open (or the read) forever */
	struct cvt_error why;
	FILE *fp = cvt_regfile_fopen(path, &why);
	if (!fp)
		return cvt_error_set(err, "--merge: %s", why.msg);
	size_t cap = 0, n = 0;
	char *buf = NULL;
	int no_memory = 0;
	/* until a short read: 64 KiB more each time at least */
	for (;;) {
		if (CVT_GROW(&buf, &cap, n + (1 << 16))) {
			no_memory = 1;
			break;
		}
		n += fread(buf + n, 1, cap - n, fp);
		if (n < cap)
			break;
	}
	int bad = no_memory || ferror(fp);
	int e = errno;
	fclose(fp);
	if (bad) {
		free(buf);
		return cvt_error_set(err, "--merge: cannot read '%s': %s", path,
				     no_memory ? "out of memory" : strerror(e ? e : EIO));
	}
	*text = buf;
	*len = n;
	return 0;
}

/* Fields of a CSV line (quoted fields may hold commas). */
static long count_fields(const char *s, size_t len)
{
	long fields = 1;
	int quoted = 0;
	for (size_t k = 0; k < len; k++) {
		if (s[k] == '"')
			quoted = !quoted;
		else if (s[k] == ',' && !quoted)
			fields++;
	}
	return fields;
}

static int push_row(struct rows *r, struct row row)
{
	if (CVT_GROW(&r->v, &r->cap, r->n + 1))
		return -1;
	r->v[r->n++] = row;
	return 0;
}

/* Splits one shard into its comment, header and rows. */
static int parse_shard(struct shard *s, size_t index, struct rows *rows, struct cvt_error *err)
{
	const char *p = s->text, *end = s->text + s->len;
	const char *nl = memchr(p, '\n', (size_t)(end - p));
	char first[256];
	size_t flen = nl ? (size_t)(nl - p) : (size_t)(end - p);
	int used = -1;
	snprintf(first, sizeof first, "%.*s", (int)(flen < sizeof first ? flen : sizeof first - 1), p);
	if (!nl || sscanf(first, SHARD_FORMAT "%n", &s->k, &s->n, &s->total, &used) != 3 ||
	    used != (int)flen)
		return cvt_error_set(err, "--merge: '%s' is not a shard of a sweep (its first line is not "
				     "'# cvtbench sweep shard K/N of TOTAL points': run each part with --shard K/N)",
				     s->path);
	if (s->n < 1 || s->k < 1 || s->k > s->n || s->total < 0 || s->total > CVT_SWEEP_MAX_POINTS)
		return cvt_error_set(err, "--merge: '%s':1: shard %ld/%ld of %ld points is impossible",
				     s->path, s->k, s->n, s->total);
	p = nl + 1;
	nl = memchr(p, '\n', (size_t)(end - p));
	if (!nl)
		return cvt_error_set(err, "--merge: '%s':2: no header line", s->path);
	s->header = p;
	s->header_len = (size_t)(nl - p);
	long ncols = count_fields(s->header, s->header_len);
	long line = 2, expect = cvt_sweep_shard_size(s->total, s->k, s->n);
	for (p = nl + 1; p < end; p = nl + 1) {
		line++;
		nl = memchr(p, '\n', (size_t)(end - p));
		if (!nl)
			return cvt_error_set(err, "--merge: '%s':%ld: the last row is cut short (no line end)",
					     s->path, line);
		size_t len = (size_t)(nl - p);
		if (count_fields(p, len) != ncols)
			return cvt_error_set(err, "--merge: '%s':%ld: %ld fields, the header has %ld",
					     s->path, line, count_fields(p, len), ncols);
		if (s->rows == expect)
			return cvt_error_set(err, "--merge: '%s':%ld: more rows than shard %ld/%ld of %ld "
					     "points holds (%ld)", s->path, line, s->k, s->n, s->total, expect);
		long point = s->k - 1 + s->rows * s->n;
		if (push_row(rows, (struct row){ point, index, line, p, len }))
			return cvt_error_set(err, "--merge: out of memory");
		s->rows++;
	}
	return 0;
}

static int row_cmp(const void *a, const void *b)
{
	const struct row *x = a, *y = b;
	if (x->point != y->point)
		return x->point < y->point ? -1 : 1;
	return x->shard < y->shard ? -1 : x->shard > y->shard;
}

/* Names the point that no file holds: whose shard it is, and where it ends. */
static int missing(const struct shard *sh, size_t nsh, long point, struct cvt_error *err)
{
	for (size_t k = 0; k < nsh; k++)
		if (point % sh[k].n == sh[k].k - 1)
			return cvt_error_set(err, "--merge: point %ld is missing: '%s' (shard %ld/%ld) "
					     "ends after %ld of its %ld rows", point, sh[k].path, sh[k].k,
					     sh[k].n, sh[k].rows,
					     cvt_sweep_shard_size(sh[k].total, sh[k].k, sh[k].n));
	return cvt_error_set(err, "--merge: point %ld is missing: no file holds shard %ld/%ld",
			     point, point % sh[0].n + 1, sh[0].n);
}

static int check_and_write(struct shard *sh, size_t nsh, struct rows *rows, FILE *out,
			   long *failed, struct cvt_error *err)
{
	for (size_t k = 1; k < nsh; k++) {
		if (sh[k].total != sh[0].total)
			return cvt_error_set(err, "--merge: '%s' is a shard of %ld points, '%s' of %ld: "
					     "not the same sweep", sh[k].path, sh[k].total, sh[0].path, sh[0].total);
		if (sh[k].header_len != sh[0].header_len || memcmp(sh[k].header, sh[0].header, sh[0].header_len))
			return cvt_error_set(err, "--merge: '%s':2: the columns differ from those of '%s': "
					     "not the same sweep", sh[k].path, sh[0].path);
	}
	if (rows->n)
		qsort(rows->v, rows->n, sizeof *rows->v, row_cmp);
	long expect = 0;
	for (size_t k = 0; k < rows->n; k++) {
		const struct row *r = &rows->v[k];
		if (k && r->point == rows->v[k - 1].point) {
			const struct row *q = &rows->v[k - 1];
			return cvt_error_set(err, "--merge: point %ld is doubled: '%s':%ld and '%s':%ld",
					     r->point, sh[q->shard].path, q->line, sh[r->shard].path, r->line);
		}
		if (r->point != expect)
			return missing(sh, nsh, expect, err);
		expect++;
	}
	if (expect < sh[0].total)
		return missing(sh, nsh, expect, err);
	long ncols = count_fields(sh[0].header, sh[0].header_len), nfailed = 0;
	fwrite(sh[0].header, 1, sh[0].header_len, out);
	fputc('\n', out);
	for (size_t k = 0; k < rows->n; k++) {
		const struct row *r = &rows->v[k];
		/* the error column is last: empty when the row ends with its comma */
		if (ncols > 1 ? r->text[r->len - 1] != ',' : r->len > 0)
			nfailed++;
		fwrite(r->text, 1, r->len, out);
		fputc('\n', out);
	}
	if (failed)
		*failed = nfailed;
	return 0;
}

int cvt_sweep_merge(const char *const *paths, size_t npaths, FILE *out, long *failed,
		    struct cvt_error *err)
{
	if (npaths == 0)
		return cvt_error_set(err, "--merge: no shard files given");
	struct shard *sh = calloc(npaths, sizeof *sh);
	struct rows rows = { 0 };
	int rc = sh ? 0 : cvt_error_set(err, "--merge: out of memory");
	for (size_t k = 0; k < npaths && !rc; k++) {
		sh[k].path = paths[k];
		for (size_t j = 0; j < k && !rc; j++)
			if (!strcmp(paths[j], paths[k]))
				rc = cvt_error_set(err, "--merge: '%s' is given twice", paths[k]);
		if (!rc)
			rc = read_whole(paths[k], &sh[k].text, &sh[k].len, err);
		if (!rc)
			rc = parse_shard(&sh[k], k, &rows, err);
	}
	if (!rc)
		rc = check_and_write(sh, npaths, &rows, out, failed, err);
	for (size_t k = 0; sh && k < npaths; k++)
		free(sh[k].text);
	free(sh);
	free(rows.v);
	return rc;
}
