/*
 * Termination signals, handled one way everywhere (run and plot writing a
 * file, sweep, the workbench): SIGINT and SIGTERM are caught even when they
 * came ignored (a script's background job must still clean up when
 * killed), SIGHUP only when it did not come ignored (`nohup` keeps it
 * ignored), SIGQUIT when asked (the workbench: Ctrl-\ must not leave the
 * terminal raw). A command that stops on such a signal ends by the same
 * signal (cvt_signals_die), so the shell sees 128 + N and a shell loop
 * around cvtbench stops too.
 */
#ifndef CVTBENCH_SIGNALS_H
#define CVTBENCH_SIGNALS_H

#include <signal.h>

#define CVT_SIGNALS_QUIT 1u      /* SIGQUIT too */
#define CVT_SIGNALS_ONCE 2u      /* SA_RESETHAND: a second signal ends the process at once */
#define CVT_SIGNALS_BLOCK 4u     /* the four blocked while the handler runs */

struct cvt_signals {
	struct sigaction old[4];   /* INT, TERM, HUP, QUIT as they were */
	unsigned flags;
};

/* Installs handler as above; saved (may be NULL) receives the old actions. */
void cvt_signals_catch(struct cvt_signals *saved, void (*handler)(int), unsigned flags);
/* Puts back what cvt_signals_catch found. */
void cvt_signals_restore(const struct cvt_signals *saved);
/* Flushes stdio and ends the process by sig (its default action). */
void cvt_signals_die(int sig);
/* "SIGINT", "SIGTERM", "SIGHUP", "SIGQUIT", else "signal". */
const char *cvt_signal_name(int sig);

#endif
