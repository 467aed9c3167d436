/*
 * Output files that never exist half-written: data goes to a temporary file
 * beside the target (same folder, so rename is atomic), which is fsync'ed and
 * renamed over the target on commit, and removed on abort. "-" means stdout.
 *
 * Open temporaries are registered so a signal handler can remove them
 * (cvt_outfile_remove_all_temps is async-signal-safe).
 */
#ifndef CVTBENCH_OUTFILE_H
#define CVTBENCH_OUTFILE_H

#include <stdio.h>
#include "cvtbench/error.h"

struct cvt_outfile {
	FILE *fp;
	char *path;      /* target; NULL for stdout */
	char *tmp;       /* temporary; NULL for stdout */
	int slot;        /* registry slot, -1 if none */
};

/* Fails with "cannot write 'PATH': REASON" if the folder is missing or unwritable. */
int cvt_outfile_open(struct cvt_outfile *o, const char *path, struct cvt_error *err);
/* Flushes, fsyncs, closes and renames; on any failure removes the temporary. */
int cvt_outfile_commit(struct cvt_outfile *o, struct cvt_error *err);
/* Closes and removes the temporary; the target is untouched. */
void cvt_outfile_abort(struct cvt_outfile *o);
/* For signal handlers: unlinks every registered temporary. */
void cvt_outfile_remove_all_temps(void);

#endif
