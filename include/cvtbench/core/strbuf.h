/*
 * One string builder for every layer (after git's strbuf.h). Two kinds:
 *
 *  - growing (CVT_STRBUF_INIT, or zeroed): the builder owns buf, grows it
 *    with cvt_grow and keeps it NUL-terminated; cvt_strbuf_release frees
 *    it, cvt_strbuf_detach hands it to the caller (who then frees it). When
 *    memory runs out, `failed` is set, every later append does nothing, and
 *    the text is what it was before the failing append.
 *  - fixed (cvt_strbuf_init_fixed): buf is the caller's, never grown or
 *    freed; as snprintf does, the text is cut to what fits (always
 *    NUL-terminated when size > 0) while len counts all of it, so
 *    len >= size means it was cut.
 *
 * No I/O: the core may use it as any front end does.
 */
#ifndef CVTBENCH_STRBUF_H
#define CVTBENCH_STRBUF_H

#include <stdarg.h>
#include <stddef.h>

#include "cvtbench/core/error.h" /* CVT_PRINTF */

struct cvt_strbuf {
	char *buf;      /* the text; NULL in a growing builder until the first append */
	size_t len;     /* its length (fixed: the length it would have had uncut) */
	size_t alloc;   /* bytes at buf */
	int fixed;      /* buf is the caller's */
	int failed;     /* growing: an allocation failed */
};

#define CVT_STRBUF_INIT { NULL, 0, 0, 0, 0 }

/* A fixed builder over the caller's buf of size bytes (buf[0] = '\0'). */
void cvt_strbuf_init_fixed(struct cvt_strbuf *sb, char *buf, size_t size);

void cvt_strbuf_add(struct cvt_strbuf *sb, const char *s, size_t n);
void cvt_strbuf_adds(struct cvt_strbuf *sb, const char *s);
void cvt_strbuf_addch(struct cvt_strbuf *sb, char c);
void cvt_strbuf_addf(struct cvt_strbuf *sb, const char *fmt, ...) CVT_PRINTF(2, 3);
void cvt_strbuf_vaddf(struct cvt_strbuf *sb, const char *fmt, va_list ap) CVT_PRINTF(2, 0);

/* Empties the text, keeping the memory (and clearing `failed`). */
void cvt_strbuf_reset(struct cvt_strbuf *sb);

/* Frees a growing builder's memory and makes it CVT_STRBUF_INIT again; a
 * fixed one is only emptied (its buf is the caller's). */
void cvt_strbuf_release(struct cvt_strbuf *sb);

/* A growing builder's text, now the caller's to free (never NULL unless
 * `failed`: then NULL, and the memory is released); *len (when not NULL)
 * gets its length. The builder is CVT_STRBUF_INIT afterwards. */
char *cvt_strbuf_detach(struct cvt_strbuf *sb, size_t *len);

#endif
