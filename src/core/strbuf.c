#include "cvtbench/core/strbuf.h"
#include "cvtbench/core/grow.h"

#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void cvt_strbuf_init_fixed(struct cvt_strbuf *sb, char *buf, size_t size)
{
	sb->buf = buf;
	sb->len = 0;
	sb->alloc = size;
	sb->fixed = 1;
	sb->failed = 0;
	if (size)
		buf[0] = '\0';
}

/* Room for more bytes and the NUL; a fixed builder never has to grow. */
static int room(struct cvt_strbuf *sb, size_t more)
{
	if (sb->fixed)
		return 0;
	if (sb->failed)
		return -1;
	if (more > SIZE_MAX - 1 - sb->len || CVT_GROW(&sb->buf, &sb->alloc, sb->len + more + 1)) {
		sb->failed = 1;
		return -1;
	}
	sb->buf[sb->len] = '\0';  /* a first block is not a string yet */
	return 0;
}

void cvt_strbuf_add(struct cvt_strbuf *sb, const char *s, size_t n)
{
	if (room(sb, n))
		return;
	if (sb->len < sb->alloc) {
		size_t fits = sb->alloc - 1 - sb->len;
		size_t put = n < fits ? n : fits;
		memcpy(sb->buf + sb->len, s, put);
		sb->buf[sb->len + put] = '\0';
	}
	sb->len += n;
}

void cvt_strbuf_adds(struct cvt_strbuf *sb, const char *s)
{
	cvt_strbuf_add(sb, s, strlen(s));
}

void cvt_strbuf_addch(struct cvt_strbuf *sb, char c)
{
	cvt_strbuf_add(sb, &c, 1);
}

void cvt_strbuf_vaddf(struct cvt_strbuf *sb, const char *fmt, va_list ap)
{
	if (!sb->fixed && sb->failed)
		return;
	/* first into the room there is; grown and again only when it did not fit */
	va_list again;
	va_copy(again, ap);
	size_t have = sb->len < sb->alloc ? sb->alloc - sb->len : 0;
	int n = vsnprintf(have ? sb->buf + sb->len : NULL, have, fmt, ap);
	if (n < 0) {
		/* an encoding error: nothing added */
		if (have)
			sb->buf[sb->len] = '\0';
		if (!sb->fixed)
			sb->failed = 1;
	} else if ((size_t)n < have || sb->fixed) {
		sb->len += (size_t)n;
	} else if (!room(sb, (size_t)n)) {
		vsnprintf(sb->buf + sb->len, sb->alloc - sb->len, fmt, again);
		sb->len += (size_t)n;
	} else if (have) {
		sb->buf[sb->len] = '\0';
	}
	va_end(again);
}

void cvt_strbuf_addf(struct cvt_strbuf *sb, const char *fmt, ...)
{
	va_list ap;
	va_start(ap, fmt);
	cvt_strbuf_vaddf(sb, fmt, ap);
	va_end(ap);
}

void cvt_strbuf_reset(struct cvt_strbuf *sb)
{
	sb->len = 0;
	sb->failed = 0;
	if (sb->alloc)
		sb->buf[0] = '\0';
}

void cvt_strbuf_release(struct cvt_strbuf *sb)
{
	if (sb->fixed) {
		cvt_strbuf_reset(sb);
		return;
	}
	free(sb->buf);
	*sb = (struct cvt_strbuf)CVT_STRBUF_INIT;
}

char *cvt_strbuf_detach(struct cvt_strbuf *sb, size_t *len)
{
	room(sb, 0);
	char *s = sb->failed ? NULL : sb->buf;
	if (len)
		*len = s ? sb->len : 0;
	if (!s)
		free(sb->buf);
	*sb = (struct cvt_strbuf)CVT_STRBUF_INIT;
	return s;
}
