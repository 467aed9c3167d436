/*
 * The command language's insides, shared by its sources in src/lang only
 * (the public face is include/cvtbench/lang/command.h):
 *
 *   command.c        the command table, formatting, help text
 *   command_keys.c   key names
 *   command_lex.c    the lexer
 *   command_parse.c  the parser
 *   command_exec.c   the executor
 */
#ifndef CVTBENCH_COMMAND_IMPL_H
#define CVTBENCH_COMMAND_IMPL_H

#include "cvtbench/lang/command.h"

/* command_lex.c */
#define MAX_TOKENS (CVT_COMMAND_MAX_ARGS + 4)

struct token {
	const char *text;   /* unquoted, NUL-terminated, in the lexer's buffer */
	int col;            /* 1-based */
	const char *raw, *raw_end; /* the word as written */
};

struct lexed {
	char *buf;
	int n;              /* tokens found (may exceed MAX_TOKENS: not stored) */
	struct token t[MAX_TOKENS];
};

/* A blank between words (not the line's end). */
int cvt_cmd_is_blank(int ch);
/* The end of a line: NUL or a newline. */
int cvt_cmd_is_end(int ch);
/* Splits line into lx's words (lx->buf to free, also after a failure);
 * -1 with err and *col (the offending column) filled. */
int cvt_cmd_lex(const char *line, struct lexed *lx, int *col, struct cvt_error *err);

#endif
