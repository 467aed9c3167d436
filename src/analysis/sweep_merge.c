/* Joining a sweep's shards (sweep_merge.h). */
#include "cvtbench/analysis/sweep_merge.h"
#include "cvtbench/analysis/sweep.h"
#include "cvtbench/core/grow.h"
#include "cvtbench/process/regfile.h"

#include <errno.h>
#include <stdlib.h>
#include <string.h>

#define SHARD_FORMAT "# cvtbench sweep shard %ld/%ld of %ld points"
#define CASE_PREFIX "# case "
#define VARY_PREFIX "# vary "
#define POINT_COLUMN "point"

int cvt_sweep_shard_head(FILE *out, long k, long n, long total, const char *case_id,
			 const struct cvt_sweep_axis *axes, size_t naxes)
{
	fprintf(out, SHARD_FORMAT "\n" CASE_PREFIX "%s\n", k, n, total, case_id);
	for (size_t a = 0; a < naxes; a++) {
		fprintf(out, VARY_PREFIX "%s=", axes[a].param->name);
		for (size_t v = 0; v < axes[a].n; v++) {
			char buf[64];
			cvt_sweep_format_value(axes[a].param, axes[a].values[v], buf, sizeof buf);
			fprintf(out, "%s%s", v ? "," : "", buf);
		}
		fputc('\n', out);
	}
	return fputs(POINT_COLUMN ",", out) < 0 ? -1 : 0;
}

/* A line of a shard: its text without the line end ("\n" or "\r\n"). */
struct line {
	const char *s;
	size_t len;
};

/* One --vary line: the name and its values' text, as the rows print them. */
struct axis {
	struct line name;
	struct line *values;
	size_t n;
	struct line whole;   /* NAME=V1,V2,... */
};

struct shard {
	const char *path;
	char *text;
	size_t len;
	long k, n, total;
	struct line case_id;
	struct axis axes[CVT_SWEEP_MAX_AXES];
	size_t naxes;
	struct line header;  /* without the leading "point," */
	long header_line;
	long rows;
};

struct row {
	long point;
	size_t shard;
	long line;
	const char *text;    /* without the point field */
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

/* The next line from *p (a "\r\n" end is a line end too: a shard that went
 * through a Windows editor or transfer); -1 at the end, 1 when the last
 * line has no line end. */
static int next_line(const char **p, const char *end, struct line *l)
{
	if (*p >= end)
		return -1;
	const char *nl = memchr(*p, '\n', (size_t)(end - *p));
	l->s = *p;
	l->len = (size_t)((nl ? nl : end) - *p);
	*p = nl ? nl + 1 : end;
	if (l->len && l->s[l->len - 1] == '\r')
		l->len--;
	return nl ? 0 : 1;
}

static int starts(struct line l, const char *prefix)
{
	size_t n = strlen(prefix);
	return l.len >= n && !memcmp(l.s, prefix, n);
}

static int same(struct line a, struct line b)
{
	return a.len == b.len && !memcmp(a.s, b.s, a.len);
}

/* Splits a CSV line into fields (quoted fields may hold commas): their
 * starts and lengths; returns the number of fields, -1 past max. */
static long split(struct line l, struct line *f, long max)
{
	long n = 0;
	int quoted = 0;
	const char *start = l.s;
	for (size_t k = 0; k <= l.len; k++) {
		if (k < l.len && l.s[k] == '"')
			quoted = !quoted;
		else if (k == l.len || (l.s[k] == ',' && !quoted)) {
			if (n == max)
				return -1;
			f[n++] = (struct line){ start, (size_t)(l.s + k - start) };
			start = l.s + k + 1;
		}
	}
	return n;
}

static long count_fields(struct line l)
{
	long fields = 1;
	int quoted = 0;
	for (size_t k = 0; k < l.len; k++) {
		if (l.s[k] == '"')
			quoted = !quoted;
		else if (l.s[k] == ',' && !quoted)
			fields++;
	}
	return fields;
}

/* A number as the sweep prints it (%.10g, a count, nan for a key that does
 * not apply): decimal syntax only, whatever the locale. */
static int is_number(struct line f)
{
	const char *s = f.s, *e = f.s + f.len;
	if (s < e && (*s == '-' || *s == '+'))
		s++;
	if ((e - s == 3 && (!memcmp(s, "nan", 3) || !memcmp(s, "inf", 3))))
		return 1;
	size_t digits = 0;
	while (s < e && *s >= '0' && *s <= '9')
		s++, digits++;
	if (s < e && *s == '.')
		for (s++; s < e && *s >= '0' && *s <= '9'; s++)
			digits++;
	if (!digits)
		return 0;
	if (s < e && (*s == 'e' || *s == 'E')) {
		s++;
		if (s < e && (*s == '-' || *s == '+'))
			s++;
		if (s == e || *s < '0' || *s > '9')
			return 0;
		while (s < e && *s >= '0' && *s <= '9')
			s++;
	}
	return s == e;
}

static int push_row(struct rows *r, struct row row)
{
	if (CVT_GROW(&r->v, &r->cap, r->n + 1))
		return -1;
	r->v[r->n++] = row;
	return 0;
}

static int parse_vary(struct shard *s, struct line l, long line, struct cvt_error *err)
{
	if (s->naxes == CVT_SWEEP_MAX_AXES)
		return cvt_error_set(err, "--merge: '%s':%ld: more than %d '# vary' lines", s->path, line,
				     CVT_SWEEP_MAX_AXES);
	struct axis *ax = &s->axes[s->naxes];
	ax->whole = (struct line){ l.s + strlen(VARY_PREFIX), l.len - strlen(VARY_PREFIX) };
	const char *eq = memchr(ax->whole.s, '=', ax->whole.len);
	if (!eq || eq == ax->whole.s)
		return cvt_error_set(err, "--merge: '%s':%ld: a '# vary' line must be '# vary NAME=V1,V2,...'",
				     s->path, line);
	ax->name = (struct line){ ax->whole.s, (size_t)(eq - ax->whole.s) };
	struct line list = { eq + 1, (size_t)(ax->whole.s + ax->whole.len - eq - 1) };
	long n = count_fields(list);
	ax->values = malloc((size_t)n * sizeof *ax->values);
	if (!ax->values)
		return cvt_error_set(err, "--merge: out of memory");
	s->naxes++;
	ax->n = (size_t)split(list, ax->values, n);
	for (size_t v = 0; v < ax->n; v++)
		if (!ax->values[v].len)
			return cvt_error_set(err, "--merge: '%s':%ld: an empty value in the '# vary' line",
					     s->path, line);
	return 0;
}

/* Checks one row against the shard's head: the point is the one due next
 * in the shard, its parameters are that point's, every metric is a number
 * (or empty in a failed row). */
static int check_row(const struct shard *s, struct line l, long line, long ncols, long *point,
		     struct cvt_error *err)
{
	struct line f[CVT_SWEEP_MAX_AXES + 256 + 2];
	long nf = ncols + 1 <= (long)(sizeof f / sizeof f[0]) ? split(l, f, ncols + 1) : -1;
	if (nf != ncols + 1)
		return cvt_error_set(err, "--merge: '%s':%ld: %ld fields, the header has %ld", s->path, line,
				     count_fields(l), ncols + 1);
#define COL(fld) ((long)((fld).s - l.s) + 1)
	long due = s->k - 1 + s->rows * s->n;
	char *end;
	char num[32];
	snprintf(num, sizeof num, "%.*s", (int)(f[0].len < 31 ? f[0].len : 31), f[0].s);
	long p = strtol(num, &end, 10);
	if (!f[0].len || *end || f[0].len > 30 || p != due)
		return cvt_error_set(err, "--merge: '%s':%ld:1: point '%.*s' where point %ld is due "
				     "(shard %ld/%ld holds the points %ld, %ld, ... in order)",
				     s->path, line, (int)(f[0].len > 40 ? 40 : f[0].len), f[0].s, due,
				     s->k, s->n, s->k - 1, s->k - 1 + s->n);
	long rest = p;
	for (size_t a = s->naxes; a-- > 0;) {
		const struct axis *ax = &s->axes[a];
		struct line want = ax->values[(size_t)(rest % (long)ax->n)];
		rest /= (long)ax->n;
		if (!same(f[1 + a], want))
			return cvt_error_set(err, "--merge: '%s':%ld:%ld: %.*s is '%.*s' where point %ld of "
					     "'# vary %.*s' has %.*s", s->path, line, COL(f[1 + a]),
					     (int)ax->name.len, ax->name.s,
					     (int)(f[1 + a].len > 40 ? 40 : f[1 + a].len), f[1 + a].s, p,
					     (int)(ax->whole.len > 200 ? 200 : ax->whole.len), ax->whole.s,
					     (int)want.len, want.s);
	}
	int failed = f[ncols].len > 0;
	for (long c = 1 + (long)s->naxes; c < ncols; c++) {
		struct line h[CVT_SWEEP_MAX_AXES + 256 + 2];
		if (failed ? f[c].len == 0 : is_number(f[c]))
			continue;
		split(s->header, h, ncols);
		if (failed)
			return cvt_error_set(err, "--merge: '%s':%ld:%ld: %.*s is '%.*s' in a failed row "
					     "(its error column is not empty): a failed point has no metrics",
					     s->path, line, COL(f[c]), (int)h[c - 1].len, h[c - 1].s,
					     (int)(f[c].len > 40 ? 40 : f[c].len), f[c].s);
		return cvt_error_set(err, "--merge: '%s':%ld:%ld: %.*s is '%.*s', not a number",
				     s->path, line, COL(f[c]), (int)h[c - 1].len, h[c - 1].s,
				     (int)(f[c].len > 40 ? 40 : f[c].len), f[c].s);
	}
#undef COL
	*point = p;
	return 0;
}

/* Splits one shard into its head (which points, which case, which axes),
 * header and rows, checking each row. */
static int parse_shard(struct shard *s, size_t index, struct rows *rows, struct cvt_error *err)
{
	const char *p = s->text, *end = s->text + s->len;
	if (s->len >= 3 && !memcmp(p, "\xEF\xBB\xBF", 3)) /* a byte-order mark, as some editors add */
		p += 3;
	struct line l;
	int cut = next_line(&p, end, &l);
	char first[256];
	int used = -1;
	snprintf(first, sizeof first, "%.*s", (int)(l.len < sizeof first ? l.len : sizeof first - 1), l.s);
	if (cut || sscanf(first, SHARD_FORMAT "%n", &s->k, &s->n, &s->total, &used) != 3 ||
	    used != (int)l.len)
		return cvt_error_set(err, "--merge: '%s' is not a shard of a sweep (its first line is not "
				     "'# cvtbench sweep shard K/N of TOTAL points': run each part with --shard K/N)",
				     s->path);
	if (s->n < 1 || s->k < 1 || s->k > s->n || s->total < 0 || s->total > CVT_SWEEP_MAX_POINTS)
		return cvt_error_set(err, "--merge: '%s':1: shard %ld/%ld of %ld points is impossible",
				     s->path, s->k, s->n, s->total);
	long line = 2;
	if (next_line(&p, end, &l) || !starts(l, CASE_PREFIX))
		return cvt_error_set(err, "--merge: '%s':2: no '# case ID' line (a shard of an older cvtbench, "
				     "or edited): run the part again", s->path);
	s->case_id = (struct line){ l.s + strlen(CASE_PREFIX), l.len - strlen(CASE_PREFIX) };
	for (;;) {
		line++;
		if (next_line(&p, end, &l))
			return cvt_error_set(err, "--merge: '%s':%ld: no header line", s->path, line);
		if (!starts(l, VARY_PREFIX))
			break;
		if (parse_vary(s, l, line, err))
			return -1;
	}
	double product = 1;
	for (size_t a = 0; a < s->naxes; a++)
		product *= (double)s->axes[a].n;
	if (product != (double)s->total)
		return cvt_error_set(err, "--merge: '%s':1: %ld points, but its '# vary' lines make %.0f",
				     s->path, s->total, product);
	if (!starts(l, POINT_COLUMN ","))
		return cvt_error_set(err, "--merge: '%s':%ld: the header does not open with the column '"
				     POINT_COLUMN "'", s->path, line);
	s->header = (struct line){ l.s + strlen(POINT_COLUMN ","), l.len - strlen(POINT_COLUMN ",") };
	s->header_line = line;
	long ncols = count_fields(s->header);
	struct line h[CVT_SWEEP_MAX_AXES + 256 + 2];
	if (ncols > (long)(sizeof h / sizeof h[0]) || ncols < (long)s->naxes + 1)
		return cvt_error_set(err, "--merge: '%s':%ld: %ld columns: not a sweep's header", s->path,
				     line, ncols);
	split(s->header, h, ncols);
	for (size_t a = 0; a < s->naxes; a++)
		if (!same(h[a], s->axes[a].name))
			return cvt_error_set(err, "--merge: '%s':%ld: column %zu is '%.*s' where the '# vary' "
					     "lines have '%.*s'", s->path, line, a + 2, (int)h[a].len, h[a].s,
					     (int)s->axes[a].name.len, s->axes[a].name.s);
	long expect = cvt_sweep_shard_size(s->total, s->k, s->n);
	while (p < end) {
		line++;
		if (next_line(&p, end, &l))
			return cvt_error_set(err, "--merge: '%s':%ld: the last row is cut short (no line end)",
					     s->path, line);
		if (s->rows == expect)
			return cvt_error_set(err, "--merge: '%s':%ld: more rows than shard %ld/%ld of %ld "
					     "points holds (%ld)", s->path, line, s->k, s->n, s->total, expect);
		long point = 0;
		if (check_row(s, l, line, ncols, &point, err))
			return -1;
		const char *comma = memchr(l.s, ',', l.len);
		struct row r = { point, index, line, comma + 1, (size_t)(l.s + l.len - comma - 1) };
		if (push_row(rows, r))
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

/* Whether a header has a unit in a column (sweep --units: "t_0_50 [s]"). */
static int has_units(struct line h)
{
	for (size_t k = 0; k + 1 < h.len; k++)
		if (h.s[k] == ' ' && h.s[k + 1] == '[')
			return 1;
	return 0;
}

/* Whether shard b is of a's sweep: the same case, axes, values, columns. */
static int same_sweep(const struct shard *a, const struct shard *b, struct cvt_error *err)
{
	if (b->total != a->total)
		return cvt_error_set(err, "--merge: '%s' is a shard of %ld points, '%s' of %ld: "
				     "not the same sweep", b->path, b->total, a->path, a->total);
	if (!same(a->case_id, b->case_id))
		return cvt_error_set(err, "--merge: '%s':2: case %.*s, '%s' has case %.*s: not the same sweep "
				     "(another scenario, --set or --strict)", b->path,
				     (int)(b->case_id.len > 64 ? 64 : b->case_id.len), b->case_id.s, a->path,
				     (int)(a->case_id.len > 64 ? 64 : a->case_id.len), a->case_id.s);
	if (b->naxes != a->naxes)
		return cvt_error_set(err, "--merge: '%s' varies %zu parameters, '%s' %zu: not the same sweep",
				     b->path, b->naxes, a->path, a->naxes);
	for (size_t x = 0; x < a->naxes; x++)
		if (!same(a->axes[x].whole, b->axes[x].whole))
			return cvt_error_set(err, "--merge: '%s':%zu: '# vary %.*s', '%s' has '# vary %.*s': "
					     "not the same sweep", b->path, x + 3,
					     (int)(b->axes[x].whole.len > 200 ? 200 : b->axes[x].whole.len),
					     b->axes[x].whole.s, a->path,
					     (int)(a->axes[x].whole.len > 200 ? 200 : a->axes[x].whole.len),
					     a->axes[x].whole.s);
	/* --units changes only the header, not the points: said apart, as the
	 * one thing to run again with or without */
	if (!same(a->header, b->header) && has_units(a->header) != has_units(b->header))
		return cvt_error_set(err, "--merge: '%s':%ld: its columns %s units and those of '%s' %s "
				     "(sweep --units): run every part with --units or every part without",
				     b->path, b->header_line, has_units(b->header) ? "have" : "have no",
				     a->path, has_units(a->header) ? "do" : "do not");
	if (!same(a->header, b->header))
		return cvt_error_set(err, "--merge: '%s':%ld: the columns differ from those of '%s': "
				     "not the same sweep", b->path, b->header_line, a->path);
	return 0;
}

static int check_and_write(struct shard *sh, size_t nsh, struct rows *rows, FILE *out,
			   long *failed, struct cvt_error *err)
{
	for (size_t k = 1; k < nsh; k++)
		if (same_sweep(&sh[0], &sh[k], err))
			return -1;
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
	long ncols = count_fields(sh[0].header), nfailed = 0;
	fwrite(sh[0].header.s, 1, sh[0].header.len, out);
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
	for (size_t k = 0; sh && k < npaths; k++) {
		free(sh[k].text);
		for (size_t a = 0; a < sh[k].naxes; a++)
			free(sh[k].axes[a].values);
	}
	free(sh);
	free(rows.v);
	return rc;
}
