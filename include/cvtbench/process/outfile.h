/*
 * Output files that never exist half-written: data goes to a temporary file
 * beside the target (same folder, so rename is atomic), which is fsync'ed and
 * renamed over the target on commit, and removed on abort. "-" means stdout.
 *
 * Open temporaries are registered so a signal handler can remove them
 * (cvt_outfile_remove_all_temps is async-signal-safe;
 * cvt_outfile_catch_signals installs such a handler).
 *
 * Errors name the path and the reason (strerror). Front ends exit 2 when
 * cvt_outfile_open fails (nothing was written: a missing or unwritable
 * folder) and 1 when writing or cvt_outfile_commit fails (a full disk,
 * /dev/full, a file-size limit); either way the target keeps its old
 * content, or does not appear.
 */
#ifndef CVTBENCH_OUTFILE_H
#define CVTBENCH_OUTFILE_H

#include <stdio.h>
#include "cvtbench/core/error.h"

struct cvt_outfile {
	FILE *fp;
	char *path;      /* the name given, for messages; NULL for stdout */
	char *dest;      /* what the temporary is renamed onto: path with its
	                  * symbolic links followed; NULL without a temporary */
	char *tmp;       /* temporary; NULL for stdout, a device or a FIFO */
	int slot;        /* registry slot, -1 if none */
};

/* Fails with "cannot write 'PATH': REASON" if the folder is missing or
 * unwritable, PATH is a folder or empty. A device or FIFO (/dev/null) is
 * written directly (no temporary); a FIFO that no process reads fails at
 * once ("no process is reading this FIFO") instead of blocking. A symbolic
 * link is written through: the temporary goes beside the link's final
 * target and is renamed onto it, so the link stays and its target gets the
 * new content (a dangling link's target is created). An existing target
 * keeps its mode. The temporary is ".NAME.XXXXXX", or ".cvtbench.XXXXXX"
 * when that would not fit the folder's name limit. */
int cvt_outfile_open(struct cvt_outfile *o, const char *path, struct cvt_error *err);
/* Flushes, fsyncs, closes, renames and fsyncs the folder; on any failure
 * removes the temporary. */
int cvt_outfile_commit(struct cvt_outfile *o, struct cvt_error *err);
/* Closes and removes the temporary; the target is untouched. */
void cvt_outfile_abort(struct cvt_outfile *o);
/* For signal handlers: unlinks every registered temporary. */
void cvt_outfile_remove_all_temps(void);

/*
 * For command-line front ends about to write a file: SIGINT, SIGTERM and
 * SIGHUP remove every registered temporary, print "cvtbench: WHAT:
 * interrupted (SIGINT); 'PATH' not written" (without the PATH part when
 * path is NULL or no temporary was left to remove: a device target, or
 * after the commit) and end the process by the same signal, so the shell
 * sees 128 + N (130, 143, 129) and a shell loop around cvtbench stops too.
 * SIGINT and SIGTERM are caught even when they came ignored (a script's
 * background job must still clean up when killed); an ignored SIGHUP stays
 * ignored (nohup). SIGXFSZ is ignored, so a file-size limit is a write
 * error with a message (EFBIG) instead of a death that leaves the
 * temporary. `what` and `path` must stay valid until exit (argv strings,
 * literals). Call it before cvt_outfile_open.
 */
void cvt_outfile_catch_signals(const char *what, const char *path);

#endif
