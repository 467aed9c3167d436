/*
 * The workbench's runs (see tui_impl.h): a new run from t = 0 (restart,
 * replay), one frame at a time (step), and the commands `at` queues for
 * later in the run.
 */
#include "tui_impl.h"
#include "cvtbench/core/numfmt.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static void drop_played(struct cvt_tui *t);

/* One frame of simulated time, now; pauses first when running. */
int tui_cmd_step(void *ctx, const struct cvt_command *c, struct cvt_error *err)
{
	(void)c;
	struct cvt_tui *t = ctx;
	char how[128];
	if (t->failed)
		return cvt_error_set(err, "the solver failed: change a parameter and %s to restart",
				     tui_restart_hint(t, how, sizeof how));
	t->paused = 1;
	double before = cvt_sim_time(t->sim);
	const char *src = t->applying;
	t->applying = NULL;   /* scenario events in this frame are the scenario's */
	tui_advance(t, before + tui_frame_step(t), tui_queue_changes_something(t, before + tui_frame_step(t)));
	tui_run_queue(t);
	t->applying = src;
	if (!t->message_error)
		tui_message(t, 0, "one frame: %.4g s, t = %.3f s", cvt_sim_time(t->sim) - before,
			    cvt_sim_time(t->sim));
	return 0;
}

void tui_clear_queue(struct cvt_tui *t)
{
	for (size_t k = 0; k < t->nqueue; k++)
		cvt_command_clear(&t->queue[k]);
	t->nqueue = 0;
}

/* A copy of the loaded scenario's commands (their file names stay owned by
 * t->orig), for the player to consume. */
int tui_copy_scenario(struct cvt_scenario *dst, const struct cvt_scenario *src)
{
	memset(dst, 0, sizeof *dst);
	if (!src->n)
		return 0;
	dst->cmds = calloc(src->n, sizeof *dst->cmds);
	if (!dst->cmds)
		return -1;
	for (size_t k = 0; k < src->n; k++) {
		if (cvt_command_copy(&dst->cmds[k], &src->cmds[k])) {
			cvt_scenario_free(dst);
			return -1;
		}
		dst->n++;
	}
	dst->n_start = src->n_start;
	return 0;
}

/*
 * A new run from t = 0 with parameters p: the scenario `sc` plays (replay)
 * or, with sc NULL, nothing more does (restart). Returns the number of
 * scenario events dropped by a restart, or -1 with err filled.
 */
/* The throttle keys, where the engine has one (engine = curve, often set
 * by the scenario's first commands): bound once the run has it. */
void tui_throttle_keys(struct cvt_tui *t)
{
	static const struct {
		const char *key, *command;
	} throttle_bindings[] = {
		{ "+", "set throttle +0.1" }, { "-", "set throttle -0.1" },
		{ "0", "set throttle 0" },    { "9", "set throttle 1" },
	};
	if (!t->sim || cvt_sim_params(t->sim)->engine != CVT_ENGINE_CURVE)
		return;
	for (size_t k = 0; k < sizeof throttle_bindings / sizeof throttle_bindings[0]; k++) {
		int key;
		if (cvt_key_parse(throttle_bindings[k].key, &key, NULL) == 0 && !t->bind[key])
			tui_set_binding(t, key, throttle_bindings[k].command);
	}
}

static long start_run(struct cvt_tui *t, const struct cvt_params *p, int replay, struct cvt_error *err)
{
	struct cvt_sim *sim;
	struct cvt_summary *sum;
	struct cvt_scenario fresh = { 0 };
	if (replay && tui_copy_scenario(&fresh, &t->orig))
		return cvt_error_set(err, "out of memory");
	if (tui_make_sim(t, p, &sim, &sum, err)) {
		cvt_scenario_free(&fresh);
		return -1;
	}
	/* what the scenario (and `at` from the prompt) still had to play */
	long dropped = (long)(t->sc.n - (t->player.next < t->sc.n ? t->player.next : t->sc.n));
	cvt_sim_free(t->sim);
	t->sim = sim;
	free(t->sum);
	t->sum = sum;
	t->ex.sim = sim;
	tui_throttle_keys(t);

	t->failed = 0;
	cvt_series_clear(&t->hist);
	tui_curve_clear(t);
	tui_watch_reset(t);
	tui_clear_queue(t);
	tui_log_clear(t);
	/* the event log keeps the earlier runs (each starts with its restart
	 * entry); the marks belong to the run on the charts */
	t->nmarks = t->mark_next = 0;
	tui_reset_fixed(t);
	t->rtf_sim = t->rtf_wall = 0;
	t->start = *p;
	t->shown = *p;
	t->t_end_logged = 0;
	t->cursor = 0;
	if (replay) {
		cvt_scenario_free(&t->sc);
		t->sc = fresh;
		struct cvt_error perr;
		if (cvt_player_start(&t->player, &t->sc, t->sim, &t->ops, t, &perr))
			tui_message(t, 1, "%s", perr.msg);
		tui_throttle_keys(t);
	} else {
		t->player.ex.sim = sim;
		t->player.next = t->sc.n;
		drop_played(t);
		cvt_sim_set_next_stop(sim, INFINITY);
	}
	/* a recording is one run: the new run goes to a new file */
	if (t->recording) {
		if (tui_record_stop(t, err) || tui_record_start(t, err))
			return -1;
	}
	return dropped;
}

int tui_cmd_restart(void *ctx, const struct cvt_command *c, struct cvt_error *err)
{
	(void)c;
	struct cvt_tui *t = ctx;
	struct cvt_params p = *cvt_sim_params(t->sim);
	char old[sizeof t->rec_path];
	snprintf(old, sizeof old, "%s", t->rec_path);
	int was_recording = t->recording;
	long dropped = start_run(t, &p, 0, err);
	if (dropped < 0)
		return -1;
	char rec[sizeof t->rec_path * 2 + 64] = "";
	if (was_recording)
		snprintf(rec, sizeof rec, "; recorded %s, now recording to %s", old, t->rec_path);
	if (dropped > 0) {
		t->scenario_dropped = 1;
		tui_event(t, "run", 1, "restarted at t = 0, current parameters; %ld scenario events "
			  "dropped (p replays it)%s", dropped, rec);
	} else if (t->has_scenario) {
		t->scenario_dropped = 1;
		tui_event(t, "run", 1, "restarted at t = 0 with the current parameters, without the "
			  "scenario (p replays it)%s", rec);
	} else {
		tui_event(t, "run", 1, "restarted at t = 0 with the current parameters%s", rec);
	}
	return 0;
}

int tui_cmd_replay(void *ctx, const struct cvt_command *c, struct cvt_error *err)
{
	(void)c;
	struct cvt_tui *t = ctx;
	if (!t->has_scenario)
		return cvt_error_set(err, "no scenario is loaded (start with 'cvtbench tui FILE'); r restarts");
	char old[sizeof t->rec_path];
	snprintf(old, sizeof old, "%s", t->rec_path);
	int was_recording = t->recording;
	size_t events = t->orig.n - t->orig.n_start;
	if (start_run(t, &t->initial, 1, err) < 0)
		return -1;
	t->scenario_dropped = 0;
	char rec[sizeof t->rec_path * 2 + 64] = "";
	if (was_recording)
		snprintf(rec, sizeof rec, "; recorded %s, now recording to %s", old, t->rec_path);
	tui_event(t, "run", 1, "replaying %s from t = 0 (%zu timed events)%s", t->scenario_label,
		  events, rec);
	return 0;
}

/* Forgets the scenario commands already played: what stays queued is what
 * is still to come, so `at` commands typed for hours use no more memory. */
static void drop_played(struct cvt_tui *t)
{
	struct cvt_scenario *sc = &t->sc;
	size_t k = t->player.next;
	if (k == 0 || k > sc->n)
		return;
	for (size_t j = 0; j < k; j++)
		cvt_command_clear(&sc->cmds[j]);
	memmove(sc->cmds, sc->cmds + k, (sc->n - k) * sizeof *sc->cmds);
	sc->n -= k;
	sc->n_start = sc->n_start > k ? sc->n_start - k : 0;
	t->player.next = 0;
}

int tui_op_schedule(void *ctx, const struct cvt_command *c, struct cvt_error *err)
{
	struct cvt_tui *t = ctx;
	drop_played(t);
	double now = cvt_sim_time(t->sim);
	if (!(c->at >= now))
		return cvt_error_set(err, "'at %s' is in the past (t = %s s)", cvt_num(c->at).s, cvt_num(now).s);
	struct cvt_scenario *sc = &t->sc;
	struct cvt_command *v = realloc(sc->cmds, (sc->n + 1) * sizeof *v);
	if (!v)
		return cvt_error_set(err, "out of memory");
	sc->cmds = v;
	struct cvt_command copy;
	if (cvt_command_copy(&copy, c))
		return cvt_error_set(err, "out of memory");
	/* after every queued command at or before c->at: time order, then entry order */
	size_t pos = t->player.next;
	while (pos < sc->n && sc->cmds[pos].at <= c->at)
		pos++;
	memmove(&sc->cmds[pos + 1], &sc->cmds[pos], (sc->n - pos) * sizeof *v);
	sc->cmds[pos] = copy;
	sc->n++;
	cvt_sim_set_next_stop(t->sim, cvt_player_next_time(&t->player));
	char text[512];
	struct cvt_command plain = *c;
	plain.timed = 0;
	cvt_command_format(&plain, text, sizeof text);
	tui_message(t, 0, "at %g s: %s (queued)", c->at, text);
	return 0;
}
