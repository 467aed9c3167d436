/*
 * The command language's lexer (command.h): a line into words. Blanks
 * separate words, `#` at a word's start begins a comment, "..." quotes
 * (with \" and \\ escapes); each word keeps its column and its text as
 * written.
 */
#include "cvtbench/lang/command.h"
#include "command_impl.h"

#include <stdlib.h>

/* ---- lexer ---- */

int cvt_cmd_is_blank(int ch)
{
	return ch == ' ' || ch == '\t' || ch == '\r' || ch == '\v' || ch == '\f';
}

int cvt_cmd_is_end(int ch)
{
	return ch == '\0' || ch == '\n';
}

static int bad_char(int ch)
{
	return (ch < 0x20 && !cvt_cmd_is_blank(ch)) || ch == 0x7f;
}

int cvt_cmd_lex(const char *line, struct lexed *lx, int *col, struct cvt_error *err)
{
	size_t len = 0;
	while (!cvt_cmd_is_end(line[len]))
		len++;
	lx->n = 0;
	lx->buf = malloc(len + 1);
	if (!lx->buf)
		return cvt_error_set(err, "out of memory");
	char *out = lx->buf;
	const char *p = line;
	for (;;) {
		while (cvt_cmd_is_blank((unsigned char)*p))
			p++;
		if (cvt_cmd_is_end(*p) || *p == '#')
			break;
		struct token tok = { out, (int)(p - line) + 1, p, NULL };
		if (*p == '"') {
			p++;
			for (;;) {
				unsigned char ch = (unsigned char)*p;
				if (cvt_cmd_is_end(ch)) {
					*col = tok.col;
					return cvt_error_set(err, "unterminated quote");
				}
				if (bad_char(ch)) {
					*col = (int)(p - line) + 1;
					return cvt_error_set(err, "invalid character 0x%02x", ch);
				}
				if (ch == '"') {
					p++;
					break;
				}
				if (ch == '\\' && (p[1] == '"' || p[1] == '\\'))
					p++;
				*out++ = *p++;
			}
			if (!cvt_cmd_is_end(*p) && !cvt_cmd_is_blank((unsigned char)*p)) {
				*col = (int)(p - line) + 1;
				return cvt_error_set(err, "expected a blank after the closing quote");
			}
		} else {
			while (!cvt_cmd_is_end(*p) && !cvt_cmd_is_blank((unsigned char)*p)) {
				if (bad_char((unsigned char)*p)) {
					*col = (int)(p - line) + 1;
					return cvt_error_set(err, "invalid character 0x%02x", (unsigned char)*p);
				}
				if (*p == '"') {
					*col = (int)(p - line) + 1;
					return cvt_error_set(err, "unexpected quote inside a word");
				}
				*out++ = *p++;
			}
		}
		*out++ = '\0';
		tok.raw_end = p;
		if (lx->n < MAX_TOKENS)
			lx->t[lx->n] = tok;
		lx->n++;
	}
	return 0;
}
