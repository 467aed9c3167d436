/*
 * Opening a file the program reads (init.scn, --script, the history file):
 * only a regular file, or a link to one. A FIFO, device, socket or folder is
 * refused before it is opened, so it cannot block the program (a FIFO with
 * no writer blocks a plain open forever) or be read from half-way. The path
 * is checked with stat, opened with O_NONBLOCK (a FIFO swapped in after the
 * check cannot block either), and the descriptor checked again with fstat:
 * still regular, the same file; then O_NONBLOCK is cleared.
 *
 * This is the rule `include` and the scenario argument follow
 * (src/lang/scenario.c, load_path_inner, which keeps its own copy today
 * because it reports with file:line:col; it could call cvt_regfile_open).
 */
#ifndef CVTBENCH_REGFILE_H
#define CVTBENCH_REGFILE_H

#include <stdio.h>
#include <sys/stat.h>
#include "cvtbench/core/error.h"

/* The reason cvt_regfile_open gives for anything but a regular file. */
#define CVT_REGFILE_NOT_REGULAR "not a regular file"

/*
 * Opens PATH with FLAGS (O_RDONLY, or O_WRONLY | O_APPEND for a log; with
 * O_CREAT a missing file is created with MODE). Returns the descriptor
 * (blocking, close-on-exec) and fills *st (may be NULL), or -1 with *why
 * set to strerror's words or CVT_REGFILE_NOT_REGULAR; errno is ENOENT
 * when the file does not exist (and O_CREAT was not given).
 */
int cvt_regfile_open(const char *path, int flags, mode_t mode, struct stat *st, const char **why);

/* cvt_regfile_open for reading as a stream, or NULL with
 * "cannot read 'PATH': REASON" in err (errno ENOENT for a missing file). */
FILE *cvt_regfile_fopen(const char *path, struct cvt_error *err);

#endif
