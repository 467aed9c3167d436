#include "cvtbench/process/csv.h"
#include "cvtbench/core/grow.h"

#include <errno.h>
#include <locale.h>
#include <stdlib.h>
#include <string.h>

/* A number in %.10g takes at most 17 bytes ("-1.234567891e-308"). */
#define FIELD_MAX CVT_CSV_NUMBER_MAX

void cvt_csv_init(struct cvt_csv *c)
{
	memset(c, 0, sizeof *c);
}

void cvt_csv_free(struct cvt_csv *c)
{
	free(c->buf);
	free(c->values);
	memset(c, 0, sizeof *c);
}

static int reserve(struct cvt_csv *c, size_t more)
{
	return CVT_GROW(&c->buf, &c->cap, c->len + more) ? -1 : 0;
}

/* The C locale for numbers, whatever setlocale(LC_ALL, "") chose (the
 * workbench sets it for UTF-8): a decimal comma would break the columns. */
static locale_t c_numeric(void)
{
	static locale_t loc;
	if (!loc)
		loc = newlocale(LC_NUMERIC_MASK, "C", (locale_t)0);
	return loc;
}

/* The field itself; the caller has chosen the locale. */
static size_t number(double v, char *buf)
{
	if (v == 0) { /* also -0: "-0" reads as a different number to some tools */
		buf[0] = '0';
		buf[1] = '\0';
		return 1;
	}
	return (size_t)snprintf(buf, FIELD_MAX, "%.10g", v);
}

size_t cvt_csv_number(double v, char *buf)
{
	locale_t loc = c_numeric(), old = loc ? uselocale(loc) : (locale_t)0;
	size_t n = number(v, buf);
	if (loc)
		uselocale(old);
	return n;
}

int cvt_csv_format(struct cvt_csv *c, const double *v, size_t n)
{
	c->len = 0;
	locale_t loc = c_numeric(), old = loc ? uselocale(loc) : (locale_t)0;
	int rc = 0;
	for (size_t k = 0; k < n; k++) {
		if (reserve(c, FIELD_MAX + 2)) {
			rc = -1;
			break;
		}
		if (k)
			c->buf[c->len++] = ',';
		c->len += number(v[k], c->buf + c->len);
	}
	if (loc)
		uselocale(old);
	if (rc == 0 && reserve(c, 1))
		rc = -1;
	if (rc == 0)
		c->buf[c->len++] = '\n';
	return rc;
}

static int put(const char *buf, size_t len, FILE *fp)
{
	errno = 0;
	if (fwrite(buf, 1, len, fp) != len || ferror(fp))
		return errno ? errno : EIO;
	return 0;
}

int cvt_csv_write(struct cvt_csv *c, FILE *fp, const double *v, size_t n)
{
	if (cvt_csv_format(c, v, n))
		return ENOMEM;
	return put(c->buf, c->len, fp);
}

int cvt_csv_write_point(struct cvt_csv *c, FILE *fp, const struct cvt_point *pt,
			const struct cvt_channel_info *channels, size_t n)
{
	if (CVT_GROW_EXACT(&c->values, &c->nvalues, n))
		return ENOMEM;
	for (size_t k = 0; k < n; k++)
		c->values[k] = cvt_channel_value(&channels[k], pt);
	return cvt_csv_write(c, fp, c->values, n);
}

int cvt_csv_write_header(FILE *fp, const struct cvt_channel_info *channels, size_t n)
{
	struct cvt_csv c = { 0 };
	int rc = 0;
	for (size_t k = 0; k < n && rc == 0; k++) {
		size_t len = strlen(channels[k].name);
		if (reserve(&c, len + 2)) {
			rc = ENOMEM;
			break;
		}
		if (k)
			c.buf[c.len++] = ',';
		memcpy(c.buf + c.len, channels[k].name, len);
		c.len += len;
	}
	if (rc == 0 && reserve(&c, 1) == 0)
		c.buf[c.len++] = '\n';
	else
		rc = ENOMEM;
	if (rc == 0)
		rc = put(c.buf, c.len, fp);
	cvt_csv_free(&c);
	return rc;
}
