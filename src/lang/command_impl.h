/*
 * The command language's insides, shared by its sources in src/lang only
 * (the public face is include/cvtbench/lang/command.h):
 *
 *   command.c        the command table, formatting, help text
 *   command_keys.c   key names
 *   command_parse.c  the lexer and the parser
 *   command_exec.c   the executor
 */
#ifndef CVTBENCH_COMMAND_IMPL_H
#define CVTBENCH_COMMAND_IMPL_H

/* command_parse.c */
/* A blank between words (not the line's end). */
int cvt_cmd_is_blank(int ch);

#endif
