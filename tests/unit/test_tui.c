/*
 * The workbench answers: every key binding and every prompt command that
 * changes something leaves a message on the message line and an entry in
 * the event log; the ones that only look (help, show, log, prompt, quit)
 * open their view. Both lists come from the tables (the default bindings
 * and cvt_command_table), so a new binding or command is covered by
 * adding it; a command whose argument kind has no sample here fails.
 */
#include "cmocka_all.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "../../src/tui/tui_impl.h"

static char dir[] = "/tmp/cvtbench-tui-XXXXXX";
static char scenario[4200];

static int setup(void **state)
{
	(void)state;
	if (!mkdtemp(dir))
		return -1;
	char env[4200];
	snprintf(env, sizeof env, "%s/state", dir);
	setenv("XDG_STATE_HOME", env, 1);
	setenv("XDG_CONFIG_HOME", env, 1);
	snprintf(scenario, sizeof scenario, "%s/play.scn", dir);
	FILE *fp = fopen(scenario, "w");
	if (!fp)
		return -1;
	fputs("at 0.5 set ct 9\nat 15 load rough\n", fp);
	return fclose(fp);
}

static int teardown(void **state)
{
	(void)state;
	char cmd[4300];
	snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
	return system(cmd) == 0 ? 0 : -1;
}

static void start(struct cvt_tui *t)
{
	struct cvt_tui_options o = {
		.scenario = scenario, .no_init = 1, .headless = 1, .record_dir = dir,
	};
	struct cvt_error err;
	assert_int_equal(tui_init(t, &o, 100, 32, &err), 0);
	assert_int_equal(tui_prompt_setup(t, &err), 0);
	for (int k = 0; k < 30; k++)
		tui_frame(t, 1.0 / 30);
	t->message[0] = '\0';
}

static void stop(struct cvt_tui *t)
{
	tui_prompt_teardown();
	tui_free(t);
}

/* A line that runs the command of `info` with valid arguments. */
static void sample_line(const struct cvt_command_info *info, char *buf, size_t size)
{
	switch (info->args) {
	case CVT_ARGS_NONE:
	case CVT_ARGS_OPT_WORD:
		snprintf(buf, size, "%s", info->name);
		return;
	case CVT_ARGS_SET: snprintf(buf, size, "set ct +1"); return;
	case CVT_ARGS_NUMBER: snprintf(buf, size, "%s 0.5", info->name); return;
	case CVT_ARGS_WORD:
		if (info->kind == CVT_CMD_LOAD)
			snprintf(buf, size, "load rough");
		else
			snprintf(buf, size, "%s %s", info->name, info->words[0]);
		return;
	case CVT_ARGS_LAYOUT: snprintf(buf, size, "layout 2"); return;
	case CVT_ARGS_SPEED: snprintf(buf, size, "speed *2"); return;
	case CVT_ARGS_PATH: snprintf(buf, size, "%s %s/out.%s", info->name, dir, info->name); return;
	case CVT_ARGS_CHANNELS: snprintf(buf, size, "chart twist"); return;
	case CVT_ARGS_TOPIC: snprintf(buf, size, "help ct"); return;
	case CVT_ARGS_BIND: snprintf(buf, size, "bind z hold"); return;
	case CVT_ARGS_PARAMS: snprintf(buf, size, "show ct grade"); return;
	case CVT_ARGS_POINTS: snprintf(buf, size, "%s 1000:5 6000:9", info->name); return;
	}
	fail_msg("no sample arguments for '%s': add its argument kind to sample_line", info->name);
}

/* What running `line` (or pressing key) must leave behind. */
static void check_answer(struct cvt_tui *t, const char *what, unsigned scope, size_t events_before)
{
	/* model commands take effect at the next frame */
	tui_frame(t, 1.0 / 30);
	if (scope & CVT_SCOPE_VIEW) {
		if (!(t->help || t->log_open || t->prompt || t->quit || t->message[0]))
			fail_msg("'%s' opened no view and said nothing", what);
		return;
	}
	if (!t->message[0])
		fail_msg("'%s' left no message", what);
	if (t->message_error)
		fail_msg("'%s' failed: %s", what, t->message);
	if (t->nevents <= events_before && !(t->nevents == 1 && t->events[0].mark))
		fail_msg("'%s' is not in the event log (message '%s')", what, t->message);
}

static void every_prompt_command_answers(void **state)
{
	(void)state;
	size_t n;
	const struct cvt_command_info *tab = cvt_command_table(&n);
	int tried = 0;
	for (size_t k = 0; k < n; k++) {
		if (!(tab[k].scope & CVT_SCOPE_PROMPT))
			continue;
		char line[4400];
		sample_line(&tab[k], line, sizeof line);
		struct cvt_tui t;
		start(&t);
		size_t before = t.nevents;
		tui_run_line(&t, line);
		check_answer(&t, line, tab[k].scope, before);
		stop(&t);
		tried++;
	}
	assert_true(tried > 20);
}

static void every_binding_answers(void **state)
{
	(void)state;
	struct cvt_tui t;
	start(&t);
	int keys[CVT_KEY_LIMIT];
	int nkeys = tui_help_keys(&t, keys, CVT_KEY_LIMIT);
	stop(&t);
	assert_true(nkeys > 20);
	for (int k = 0; k < nkeys; k++) {
		start(&t);
		char name[32], what[128];
		cvt_key_name(keys[k], name, sizeof name);
		struct cvt_command c;
		struct cvt_error err;
		assert_int_equal(cvt_command_parse(tui_binding(&t, keys[k]), CVT_ORIGIN_PROMPT, &c, NULL, &err), 0);
		const struct cvt_command_info *info = cvt_command_info_of(c.kind);
		cvt_command_clear(&c);
		snprintf(what, sizeof what, "key %s (%s)", name, tui_binding(&t, keys[k]));
		size_t before = t.nevents;
		tui_key(&t, keys[k]);
		check_answer(&t, what, info->scope, before);
		stop(&t);
	}
}

/* The values the answers give are the values in force. */
static void answers_say_old_and_new(void **state)
{
	(void)state;
	struct cvt_tui t;
	start(&t);
	tui_run_line(&t, "set ct 12");
	tui_frame(&t, 1.0 / 30);
	assert_string_equal(t.message, "ct 9 -> 12 N*m*s/rad");
	tui_key(&t, CVT_KEY_UP);
	tui_frame(&t, 1.0 / 30);
	assert_string_equal(t.message, "rate 0.05625 -> 0.0703125 1/s");
	tui_run_line(&t, "layout 2");
	assert_string_equal(t.message, "layout 2: spring and ratio");
	tui_run_line(&t, "layout 99");
	assert_string_equal(t.message, "there is no layout 99 (layouts 1 to 4)");
	tui_run_line(&t, "layout -1");
	assert_string_equal(t.message, "there is no layout -1 (layouts 1 to 4)");
	tui_run_line(&t, "window 60");
	assert_string_equal(t.message, "window 20 -> 60 s");
	/* the scenario event at 0.5 s is logged with its time and source */
	int found = 0;
	for (size_t k = 0; k < t.nevents; k++)
		if (!strcmp(t.events[k].source, "scenario") && t.events[k].t == 0.5 &&
		    !strcmp(t.events[k].text, "ct 5 -> 9 N*m*s/rad"))
			found = 1;
	assert_true(found);
	/* r drops the event at 30 s and says so; p plays it again */
	tui_key(&t, 'r');
	assert_non_null(strstr(t.message, "1 scenario events dropped"));
	assert_int_equal((int)t.sc.n, 0);
	tui_key(&t, 'p');
	assert_non_null(strstr(t.message, "replaying play.scn"));
	assert_close(cvt_sim_params(t.sim)->ct, 5, 0);
	for (int k = 0; k < 30; k++)
		tui_frame(&t, 1.0 / 30);
	assert_close(cvt_sim_params(t.sim)->ct, 9, 0);
	stop(&t);
}

static void wrap_at_words(void **state)
{
	(void)state;
	char lines[8][256];
	int n = tui_wrap("rate of speed ratio: |di/dt| while the ratio moves", 20, lines, 8);
	assert_int_equal(n, 3);
	assert_string_equal(lines[0], "rate of speed ratio:");
	assert_string_equal(lines[1], "|di/dt| while the");
	assert_string_equal(lines[2], "ratio moves");
	n = tui_wrap("a\nbb cc", 3, lines, 8);
	assert_int_equal(n, 3);
	assert_string_equal(lines[1], "bb");
	n = tui_wrap("abcdefgh", 3, lines, 8);
	assert_int_equal(n, 3);
	assert_string_equal(lines[2], "gh");
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(every_prompt_command_answers),
		cmocka_unit_test(every_binding_answers),
		cmocka_unit_test(answers_say_old_and_new),
		cmocka_unit_test(wrap_at_words),
	};
	return cmocka_run_group_tests(tests, setup, teardown);
}
