/*
 * The workbench answers: every key binding and every prompt command that
 * changes something leaves a message on the message line and an entry in
 * the event log; the ones that only look (help, show, log, prompt, quit)
 * open their view. Both lists come from the tables (the default bindings
 * and cvt_command_table), so a new binding or command is covered by
 * adding it; a command whose argument kind has no sample here fails.
 */
#include "cmocka_all.h"

#include <math.h>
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
	case CVT_ARGS_LOGFILE: snprintf(buf, size, "logfile off"); return; /* it reads a file: its word instead */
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
		if (!(tui_mode(t) != TUI_MODE_CHARTS || t->quit || t->message[0]))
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

/* ---- completion, help and hint from the tables ---- */

/* The completions of `line` (the word after its last blank), as one
 * string " a b c " (matches[0], the common start, left out). */
static void completions(const struct cvt_tui *t, const char *line, char *buf, size_t size)
{
	const char *word = strrchr(line, ' ');
	int start = word ? (int)(word - line) + 1 : 0;
	char **m = tui_complete(t, line, start, (int)strlen(line));
	size_t used = (size_t)snprintf(buf, size, " ");
	for (int k = m && m[1] ? 1 : 0; m && m[k]; k++) {
		used += (size_t)snprintf(buf + used, used < size ? size - used : 0, "%s ", m[k]);
		free(m[k]);
	}
	if (m && m[1])
		free(m[0]); /* the common start, which the loop skips */
	free(m);
}

static void assert_offers(const struct cvt_tui *t, const char *line, const char *word)
{
	char got[16384], want[128];
	completions(t, line, got, sizeof got);
	snprintf(want, sizeof want, " %s ", word);
	if (!strstr(got, want))
		fail_msg("'%s' + Tab does not offer '%s' (offers:%s)", line, word, got);
}

static void assert_offers_list(const struct cvt_tui *t, const char *line, const char *const *words)
{
	for (; words && *words; words++)
		assert_offers(t, line, *words);
}

/* Every argument word of every command completes, the command words too;
 * a row with words but no completion fails here. */
static void every_command_word_completes(void **state)
{
	(void)state;
	struct cvt_tui t;
	start(&t);
	size_t n, np;
	const struct cvt_command_info *tab = cvt_command_table(&n);
	const struct cvt_param_info *params = cvt_param_table(&np);
	for (size_t k = 0; k < n; k++) {
		const struct cvt_command_info *info = &tab[k];
		char line[128];
		assert_offers(&t, "", info->name);
		snprintf(line, sizeof line, "%.2s", info->name);
		assert_offers(&t, line, info->name);
		snprintf(line, sizeof line, "%s ", info->name);
		const char *const *words = info->param ? cvt_param_find(info->param)->words : info->words;
		if (words && info->complete != CVT_COMPLETE_WORDS && info->complete != CVT_COMPLETE_LAYOUT &&
		    info->complete != CVT_COMPLETE_FILE_WORDS)
			fail_msg("'%s' has words and no completion for them", info->name);
		switch (info->complete) {
		case CVT_COMPLETE_NONE:
			if (info->args != CVT_ARGS_NONE && info->args != CVT_ARGS_NUMBER &&
			    info->args != CVT_ARGS_SPEED && info->args != CVT_ARGS_POINTS)
				fail_msg("'%s' takes words and completes none", info->name);
			break;
		case CVT_COMPLETE_WORDS:
			assert_non_null(words);
			assert_offers_list(&t, line, words);
			/* at T COMMAND completes as COMMAND */
			snprintf(line, sizeof line, "at 3 %s ", info->name);
			assert_offers_list(&t, line, words);
			break;
		case CVT_COMPLETE_PARAM_VALUE:
			for (size_t j = 0; j < np; j++) {
				assert_offers(&t, line, params[j].name);
				if (params[j].kind == CVT_PARAM_WORD) {
					char value[128];
					snprintf(value, sizeof value, "%s %s ", info->name, params[j].name);
					assert_offers_list(&t, value, params[j].words);
				}
			}
			break;
		case CVT_COMPLETE_PARAMS:
			for (size_t j = 0; j < np; j++) {
				assert_offers(&t, line, params[j].name);
				snprintf(line, sizeof line, "%s ct ", info->name);
				assert_offers(&t, line, params[j].name);
				snprintf(line, sizeof line, "%s ", info->name);
			}
			break;
		case CVT_COMPLETE_CHANNELS:
			assert_offers_list(&t, line, cvt_channel_names());
			snprintf(line, sizeof line, "%s twist ", info->name);
			assert_offers_list(&t, line, cvt_channel_names());
			break;
		case CVT_COMPLETE_TOPIC:
			assert_offers_list(&t, line, cvt_command_names());
			for (size_t j = 0; j < np; j++)
				assert_offers(&t, line, params[j].name);
			break;
		case CVT_COMPLETE_LAYOUT:
			assert_offers_list(&t, line, info->words);
			for (int j = 1; j <= t.nlayouts; j++) {
				char num[16];
				snprintf(num, sizeof num, "%d", j);
				assert_offers(&t, line, num);
			}
			break;
		case CVT_COMPLETE_BIND:
			/* after the key, a command line */
			snprintf(line, sizeof line, "%s z ", info->name);
			assert_offers_list(&t, line, cvt_command_names());
			snprintf(line, sizeof line, "%s z marks ", info->name);
			assert_offers(&t, line, "toggle");
			break;
		case CVT_COMPLETE_FILE_WORDS:
			/* its words, beside readline's file names */
			assert_non_null(info->words);
			assert_offers_list(&t, line, info->words);
			/* after a file its options, after an option its words; after a
			 * word in place of the file (off), nothing */
			for (const struct cvt_command_option *o = info->options; o && o->name; o++) {
				snprintf(line, sizeof line, "%s run.csv ", info->name);
				assert_offers(&t, line, o->name);
				snprintf(line, sizeof line, "at 3 %s run.csv ", info->name);
				assert_offers(&t, line, o->name);
				snprintf(line, sizeof line, "%s run.csv %s ", info->name, o->name);
				assert_offers_list(&t, line, o->values);
				snprintf(line, sizeof line, "%s %s ", info->name, info->words[0]);
				char none[64];
				completions(&t, line, none, sizeof none);
				if (strcmp(none, " "))
					fail_msg("'%s' + Tab offers%s", line, none);
			}
			break;
		case CVT_COMPLETE_FILE:
			/* readline's file names: nothing of ours */
			assert_null(tui_complete(&t, line, (int)strlen(line), (int)strlen(line)));
			break;
		}
	}
	/* the ones the hand-made list missed */
	assert_offers(&t, "marks ", "toggle");
	assert_offers(&t, "cursor ", "right");
	assert_offers(&t, "layout ", "4");
	assert_int_equal(t.nlayouts, 4);
	/* logfile's options, by name (issue 23's prompt) */
	assert_offers(&t, "logfile run.csv ", "offset");
	assert_offers(&t, "logfile run.csv ", "align");
	assert_offers(&t, "logfile run.csv al", "align");
	assert_offers(&t, "logfile run.csv align ", "launch");
	stop(&t);
}

/* The hint line and the help overlay as the screen shows them. */
static void screen_row(struct cvt_tui *t, int y, char *buf)
{
	size_t n = cvt_grid_row_text(&t->grid, y, buf);
	while (n > 0 && (buf[n - 1] == '\n' || buf[n - 1] == ' '))
		n--;
	buf[n] = '\0';
}

static int help_shows(struct cvt_tui *t, const char *text)
{
	tui_run_line(t, "help");
	tui_draw(t);
	char row[4096];
	int found = 0;
	for (int y = 0; y < t->grid.h && !found; y++) {
		screen_row(t, y, row);
		found = strstr(row, text) != NULL;
	}
	tui_key(t, 'x');   /* closes it */
	return found;
}

static void hint_row(struct cvt_tui *t, char *buf)
{
	tui_draw(t);
	screen_row(t, t->grid.h - 1, buf);
}

/* Every binding is in the help overlay; the hint line names the keys
 * bound now to its commands, after `bind` too. */
static void help_and_hint_follow_the_bindings(void **state)
{
	(void)state;
	struct cvt_tui t;
	start(&t);
	assert_int_equal(tui_resize(&t, 200, 40), 0);
	char row[4096];
	hint_row(&t, row);
	assert_string_equal(row, "q quit  space pause  n step  r restart  <> speed  c layout  s scale  "
				 "b braille  R record  : prompt  ? help  gG ghost");
	/* every command with a place on the hint line is there with its key */
	size_t n;
	const struct cvt_command_info *tab = cvt_command_table(&n);
	for (size_t k = 0; k < n; k++) {
		if (!tab[k].hint)
			continue;
		char want[64];
		snprintf(want, sizeof want, " %s", tab[k].name);
		if (!strstr(row, want))
			fail_msg("the hint line has no '%s': %s", tab[k].name, row);
	}
	int keys[CVT_KEY_LIMIT];
	int nkeys = tui_help_keys(&t, keys, CVT_KEY_LIMIT);
	for (int round = 0; round < 2; round++) {
		for (int k = 0; k < nkeys; k++) {
			char name[32], want[256];
			cvt_key_name(keys[k], name, sizeof name);
			snprintf(want, sizeof want, "%-9s %s", name, tui_binding(&t, keys[k]));
			if (!help_shows(&t, want))
				fail_msg("help does not list '%s'", want);
		}
		/* new bindings: a key of its own and one taken from another command */
		tui_run_line(&t, "bind z quit");
		tui_run_line(&t, "bind c marks toggle");
		tui_run_line(&t, "bind <F2> pause on");
		nkeys = tui_help_keys(&t, keys, CVT_KEY_LIMIT);
	}
	hint_row(&t, row);
	assert_string_equal(row, "qz quit  space/<F2> pause  n step  r restart  <> speed  s scale  "
				 "b braille  R record  : prompt  ? help  gG ghost");
	assert_true(help_shows(&t, "z         quit"));
	assert_true(help_shows(&t, "c         marks toggle"));
	/* a command no key runs leaves the hint line */
	tui_run_line(&t, "bind q hold");
	tui_run_line(&t, "bind z hold");
	hint_row(&t, row);
	assert_null(strstr(row, "quit"));
	/* the header's reminder is help's key */
	tui_run_line(&t, "bind <F1> help");
	tui_draw(&t);
	screen_row(&t, 0, row);
	assert_non_null(strstr(row, "?/<F1> help"));
	stop(&t);
}

/* The keys go to the mode on top; a help that waited for the queue opens
 * over the log, and closing it shows the log again. */
static void keys_go_to_the_top_mode(void **state)
{
	(void)state;
	struct cvt_tui t;
	start(&t);
	assert_int_equal(tui_mode(&t), TUI_MODE_CHARTS);
	tui_run_line(&t, "set ct 12");   /* waits for the next frame */
	tui_run_line(&t, "help");        /* waits for it too */
	tui_key(&t, 'l');
	assert_int_equal(tui_mode(&t), TUI_MODE_LOG);
	tui_frame(&t, 1.0 / 30);
	assert_int_equal(tui_mode(&t), TUI_MODE_HELP);
	assert_true(tui_mode_open(&t, TUI_MODE_LOG));
	tui_key(&t, 'x');
	assert_int_equal(tui_mode(&t), TUI_MODE_LOG);
	tui_key(&t, CVT_KEY_UP);          /* scrolls, stays */
	assert_int_equal(tui_mode(&t), TUI_MODE_LOG);
	tui_key(&t, 'x');
	assert_int_equal(tui_mode(&t), TUI_MODE_CHARTS);
	tui_key(&t, ':');
	assert_int_equal(tui_mode(&t), TUI_MODE_PROMPT);
	tui_key(&t, 'q');                 /* text of the prompt, not quit */
	assert_false(t.quit);
	tui_key(&t, CVT_KEY_ESC);
	assert_int_equal(tui_mode(&t), TUI_MODE_CHARTS);
	tui_run_line(&t, "record on");
	tui_key(&t, 'q');
	assert_int_equal(tui_mode(&t), TUI_MODE_CONFIRM_QUIT);
	tui_key(&t, 'n');
	assert_int_equal(tui_mode(&t), TUI_MODE_CHARTS);
	assert_false(t.quit);
	tui_run_line(&t, "record off");
	stop(&t);
}

/* The messages that name a key name the one bound now. */
static void messages_name_the_bound_keys(void **state)
{
	(void)state;
	struct cvt_tui t;
	start(&t);
	char row[4096];
	tui_run_line(&t, "pause on");
	assert_non_null(strstr(t.message, "(n steps one frame"));
	tui_run_line(&t, "bind N step");
	tui_run_line(&t, "bind n hold");
	tui_run_line(&t, "pause on");
	assert_non_null(strstr(t.message, "(N steps one frame"));
	tui_draw(&t);
	screen_row(&t, 0, row);
	assert_non_null(strstr(row, "PAUSED (N: "));
	tui_run_line(&t, "bind N hold");
	tui_run_line(&t, "pause on");
	assert_non_null(strstr(t.message, "(:step steps one frame"));
	tui_key(&t, 'Z');
	assert_string_equal(t.message, "key Z is not bound (? lists the keys)");
	tui_run_line(&t, "bind ? hold");
	tui_key(&t, 'Z');
	assert_string_equal(t.message, "key Z is not bound (:help lists the keys)");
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

/*
 * The shift curve's history keeps the path, not a time window: a run up
 * the curve and back down a lower branch (hysteresis) keeps both branches,
 * in time order, through the thinning that keeps it within its rows; a
 * point that stays put adds nothing.
 */
static void curve_keeps_both_branches(void **state)
{
	(void)state;
	struct cvt_tui t;
	start(&t);
	int x = cvt_channel_find("v_kmh"), y = cvt_channel_find("n_p_rpm");
	assert_true(x > 0 && y > 0);
	double *row = calloc(t.nch, sizeof *row);
	assert_non_null(row);
	tui_curve_clear(&t);
	double time = 0;
	/* many cycles: up on y = 1000 + 50 x, down on y = 500 + 50 x */
	for (int cycle = 0; cycle < 12; cycle++)
		for (int k = 0; k <= 2000; k++) {
			int up = k <= 1000;
			double v = up ? k / 10.0 : (2000 - k) / 10.0;
			row[0] = time += 0.01;
			row[x] = v;
			row[y] = (up ? 1000 : 500) + 50 * v;
			tui_curve_push(&t, row);
		}
	size_t n = cvt_series_count(&t.curve);
	assert_true(n > 100 && n <= TUI_CURVE_ROWS);
	int upper = 0, lower = 0, back = 0;
	for (size_t k = 0; k < n; k++) {
		const double *r = cvt_series_row(&t.curve, k);
		if (k)
			assert_true(r[0] > cvt_series_row(&t.curve, k - 1)[0]);
		if (r[x] > 40 && r[x] < 60) {
			double dy = r[y] - 50 * r[x];
			upper += fabs(dy - 1000) < 1e-9;
			lower += fabs(dy - 500) < 1e-9;
		}
		back += k && r[x] < cvt_series_row(&t.curve, k - 1)[x];
	}
	assert_true(upper > 5);
	assert_true(lower > 5);
	assert_true(back > 5);
	/* a point that stays put: nothing more */
	for (int k = 0; k < 1000; k++) {
		row[0] = time += 0.01;
		tui_curve_push(&t, row);
	}
	assert_int_equal(cvt_series_count(&t.curve), n);
	free(row);
	stop(&t);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(every_prompt_command_answers),
		cmocka_unit_test(every_binding_answers),
		cmocka_unit_test(answers_say_old_and_new),
		cmocka_unit_test(keys_go_to_the_top_mode),
		cmocka_unit_test(messages_name_the_bound_keys),
		cmocka_unit_test(wrap_at_words),
		cmocka_unit_test(every_command_word_completes),
		cmocka_unit_test(help_and_hint_follow_the_bindings),
		cmocka_unit_test(curve_keeps_both_branches),
	};
	return cmocka_run_group_tests(tests, setup, teardown);
}
