/*
 * The message line and the workbench's two logs (see tui_impl.h): the event
 * log (what took effect, when and from where; marks on the charts) and the
 * log `save` writes (each command as it took effect).
 */
#include "tui_impl.h"
#include "cvtbench/core/grow.h"
#include "cvtbench/core/numfmt.h"

#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---- messages and the event log ---- */

static void post_v(struct cvt_tui *t, enum tui_severity sev, const char *fmt, va_list ap)
{
	vsnprintf(t->message, sizeof t->message, fmt, ap);
	/* one line: a newline or escape in a file name shows as '?' */
	for (char *p = t->message; *p; p++)
		if ((unsigned char)*p < 0x20 || *p == 0x7f)
			*p = '?';
	t->message_sev = sev;
	t->message_error = sev == TUI_ERROR;
	t->message_t = t->sim ? cvt_sim_time(t->sim) : 0;
	t->dirty = 1;
	/* a refusal or error goes into the log whole (the message line may be
	 * too short for it); the same one posted again is logged once */
	if (sev == TUI_ERROR) {
		const struct tui_event *last = t->nevents ? &t->events[t->nevents - 1] : NULL;
		if (!last || strcmp(last->text, t->message) || strcmp(last->source, "refused"))
			tui_event_add(t, t->message_t, "refused", 0, t->message);
	}
}

void tui_post(struct cvt_tui *t, enum tui_severity sev, const char *fmt, ...)
{
	va_list ap;
	va_start(ap, fmt);
	post_v(t, sev, fmt, ap);
	va_end(ap);
}

void tui_message(struct cvt_tui *t, int error, const char *fmt, ...)
{
	va_list ap;
	va_start(ap, fmt);
	post_v(t, error ? TUI_ERROR : TUI_INFO, fmt, ap);
	va_end(ap);
}

void tui_events_clear(struct cvt_tui *t)
{
	for (size_t k = 0; k < t->nevents; k++)
		free(t->events[k].text);
	t->nevents = 0;
	t->nmarks = t->mark_next = 0;
	t->log_scroll = 0;
}

void tui_event_add(struct cvt_tui *t, double when, const char *source, int mark, const char *text)
{
	if (t->nevents == TUI_EVENTS_MAX) {
		free(t->events[0].text);
		memmove(t->events, t->events + 1, (t->nevents - 1) * sizeof *t->events);
		t->nevents--;
	}
	if (CVT_GROW(&t->events, &t->capevents, t->nevents + 1))
		return;
	char *copy = strdup(text);
	if (!copy)
		return;
	/* in time order: a model event located between samples may come after
	 * one logged at a later step end */
	size_t at = t->nevents++;
	while (at > 0 && t->events[at - 1].t > when) {
		t->events[at] = t->events[at - 1];
		at--;
	}
	struct tui_event *e = &t->events[at];
	e->t = when;
	snprintf(e->source, sizeof e->source, "%s", source);
	e->text = copy;
	e->mark = mark;
	if (mark) {
		t->mark_t[t->mark_next] = when;
		t->mark_next = (t->mark_next + 1) % TUI_MARKS_MAX;
		if (t->nmarks < TUI_MARKS_MAX)
			t->nmarks++;
	}
}

void tui_event(struct cvt_tui *t, const char *source, int mark, const char *fmt, ...)
{
	va_list ap;
	va_start(ap, fmt);
	post_v(t, TUI_INFO, fmt, ap);
	va_end(ap);
	tui_event_add(t, t->message_t, source, mark, t->message);
}

/* ---- the log `save` writes ---- */

void tui_log_clear(struct cvt_tui *t)
{
	for (size_t k = 0; k < t->nlog; k++)
		free(t->log[k].text);
	t->nlog = 0;
}

void tui_log_add(struct cvt_tui *t, double when, const char *text)
{
	if (CVT_GROW(&t->log, &t->caplog, t->nlog + 1))
		return;
	char *copy = strdup(text);
	if (!copy)
		return;
	t->log[t->nlog++] = (struct tui_logged){ when, copy };
}

/* The command as it took effect: parameters with their absolute new value. */
void tui_format_applied(const struct cvt_tui *t, const struct cvt_command *c,
			   char *buf, size_t size)
{
	if ((c->kind == CVT_CMD_SET || c->kind == CVT_CMD_LOAD || c->kind == CVT_CMD_END) && c->param) {
		const struct cvt_params *p = cvt_sim_params(t->sim);
		double v = cvt_param_get(p, c->param);
		if (c->param->kind == CVT_PARAM_WORD)
			snprintf(buf, size, "set %s %s", c->param->name, cvt_param_word(p, c->param));
		else
			snprintf(buf, size, "set %s =%s", c->param->name, cvt_num(v).s);
		return;
	}
	struct cvt_command plain = *c;
	plain.timed = 0;
	plain.at = 0;
	cvt_command_format(&plain, buf, size);
}
