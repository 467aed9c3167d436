#include "cvtbench/process/signals.h"

#include <stdio.h>
#include <string.h>

static const int sigs[4] = { SIGINT, SIGTERM, SIGHUP, SIGQUIT };

void cvt_signals_catch(struct cvt_signals *saved, void (*handler)(int), unsigned flags)
{
	struct cvt_signals local;
	if (!saved)
		saved = &local;
	saved->flags = flags;
	struct sigaction sa;
	memset(&sa, 0, sizeof sa);
	sa.sa_handler = handler;
	sa.sa_flags = flags & CVT_SIGNALS_ONCE ? SA_RESETHAND : 0;
	sigemptyset(&sa.sa_mask);
	if (flags & CVT_SIGNALS_BLOCK)
		for (int k = 0; k < 4; k++)
			sigaddset(&sa.sa_mask, sigs[k]);
	for (int k = 0; k < 4; k++) {
		sigaction(sigs[k], NULL, &saved->old[k]);
		if (sigs[k] == SIGQUIT && !(flags & CVT_SIGNALS_QUIT))
			continue;
		if (sigs[k] == SIGHUP && saved->old[k].sa_handler == SIG_IGN)
			continue; /* nohup: stays ignored */
		sigaction(sigs[k], &sa, NULL);
	}
}

void cvt_signals_restore(const struct cvt_signals *saved)
{
	for (int k = 0; k < 4; k++)
		if (sigs[k] != SIGQUIT || (saved->flags & CVT_SIGNALS_QUIT))
			sigaction(sigs[k], &saved->old[k], NULL);
}

void cvt_signals_die(int sig)
{
	fflush(NULL);
	signal(sig, SIG_DFL);
	raise(sig);
}

const char *cvt_signal_name(int sig)
{
	return sig == SIGINT ? "SIGINT" : sig == SIGTERM ? "SIGTERM" : sig == SIGHUP ? "SIGHUP"
	       : sig == SIGQUIT ? "SIGQUIT" : "signal";
}
