/*
 * The prompt: GNU readline through its callback interface, in the curses
 * workbench and in headless mode alike (one line editor, one code path).
 *
 * Readline never touches the terminal or the screen here: it reads bytes
 * from our queue (rl_getc_function, rl_input_available_hook), its terminal
 * preparation is a no-op, its output stream is /dev/null, and its redisplay
 * function only marks the screen dirty; tui_draw.c draws rl_line_buffer on
 * the bottom row. Signals stay ours (rl_catch_signals = rl_catch_sigwinch =
 * 0) and readline leaves LINES/COLUMNS alone (rl_change_environment = 0).
 *
 * Keys arrive as the workbench's key codes and are turned into the bytes a
 * terminal would send (<Up> is ESC [ A), so readline's own bindings do the
 * editing and the history. Esc closes the prompt.
 *
 * History: $XDG_STATE_HOME/cvtbench/history (default ~/.local/state/...),
 * mode 0600, one line appended per command; see the history file section.
 */
#include "tui_impl.h"
#include "cvtbench/process/regfile.h"

#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <readline/readline.h>
#include <readline/history.h>

#define HISTORY_MAX 1000

static struct cvt_tui *g_tui;
static unsigned char inq[256];
static size_t inq_head, inq_len;
static FILE *null_out, *null_in;
static char history_path[4096];
static int history_ok;
static int closing;   /* tui_prompt_close is ending the line: run nothing */

static int q_getc(FILE *fp)
{
	(void)fp;
	if (!inq_len)
		return EOF;   /* never asked for more than was queued */
	int c = inq[inq_head];
	inq_head = (inq_head + 1) % sizeof inq;
	inq_len--;
	return c;
}

static int q_available(void)
{
	return inq_len > 0;
}

static void q_push(const char *bytes, size_t n)
{
	for (size_t k = 0; k < n && inq_len < sizeof inq; k++) {
		inq[(inq_head + inq_len) % sizeof inq] = (unsigned char)bytes[k];
		inq_len++;
	}
}

static void redisplay(void)
{
	if (g_tui)
		g_tui->dirty = 1;
}

static void prep_term(int meta)
{
	(void)meta;
}

static void deprep_term(void)
{
}

/* ---- history file ---- */

/*
 * The file is ours to read and append (readline's read_history would block
 * on a FIFO, and its truncation renamed a 0600 temporary over a link's
 * target): regular files only (cvt_regfile_open), one line per command
 * appended, and when it reaches 2 * HISTORY_MAX lines it is rewritten with
 * the last HISTORY_MAX through cvt_outfile (atomically, through a link onto
 * its target, keeping the target's mode). A history file of our own is
 * kept mode 0600; one reached through a symbolic link keeps its mode (the
 * link's owner chose where it points).
 */

static int history_lines;   /* lines in the file as far as we know */

/* Creates the folders of PATH (a file path) mode 0700. */
static int mkdirs(char *path)
{
	for (char *p = path + 1; *p; p++) {
		if (*p != '/')
			continue;
		*p = '\0';
		struct stat st;
		int rc = mkdir(path, 0700);
		if (rc && errno == EEXIST && stat(path, &st) == 0 && !S_ISDIR(st.st_mode)) {
			rc = -1;
			errno = ENOTDIR;
		} else if (rc && errno == EEXIST) {
			rc = 0;
		}
		*p = '/';
		if (rc)
			return -1;
	}
	return 0;
}

/* Fills history_path; returns NULL or why there is no history location.
 * A relative XDG_STATE_HOME is invalid (XDG base directory spec): ignored. */
static const char *history_location(char *note, size_t size)
{
	const char *x = getenv("XDG_STATE_HOME"), *home = getenv("HOME");
	const char *sep = "";
	note[0] = '\0';
	if (x && *x && *x != '/') {
		snprintf(note, size, "XDG_STATE_HOME '%s' is not an absolute path: ignored", x);
		sep = "; ";
	} else if (x && *x) {
		snprintf(history_path, sizeof history_path, "%s/cvtbench/history", x);
		return NULL;
	}
	if (home && *home == '/') {
		snprintf(history_path, sizeof history_path, "%s/.local/state/cvtbench/history", home);
		return NULL;
	}
	size_t used = strlen(note);
	snprintf(note + used, size - used, "%sno history kept: %s", sep,
		 home && *home ? "HOME is not an absolute path" :
		 *sep ? "HOME is not set" : "neither XDG_STATE_HOME nor HOME is set");
	return note;
}

static void history_load(void)
{
	struct cvt_error err;
	FILE *fp = cvt_regfile_fopen(history_path, &err);
	if (!fp)
		return;
	char *line = NULL;
	size_t cap = 0;
	ssize_t n;
	history_lines = 0;
	while ((n = getline(&line, &cap, fp)) >= 0) {
		history_lines++;
		while (n > 0 && (line[n - 1] == '\n' || line[n - 1] == '\r'))
			line[--n] = '\0';
		if (n > 0)
			add_history(line);
	}
	free(line);
	fclose(fp);
}

/* Returns NULL, or the message saying why no history is kept. */
static const char *history_setup(char *note, size_t size)
{
	history_ok = 0;
	history_lines = 0;
	if (history_location(note, size))
		return note;
	size_t used = strlen(note);
	const char *sep = used ? "; " : "";
	const char *why = NULL;
	int fd = -1;
	if (mkdirs(history_path))
		why = strerror(errno);
	else
		fd = cvt_regfile_open(history_path, O_WRONLY | O_APPEND | O_CREAT, 0600, NULL, &why);
	if (fd < 0) {
		/* a long path is cut on the message line */
		if (snprintf(note + used, size - used, "%sno history kept: cannot use '%s': %s",
			     sep, history_path, why) < 0)
			note[used] = '\0';
		return note;
	}
	struct stat lst;
	if (lstat(history_path, &lst) == 0 && !S_ISLNK(lst.st_mode))
		fchmod(fd, 0600);
	close(fd);
	history_ok = 1;
	history_load();
	return note[0] ? note : NULL;
}

/* The last HISTORY_MAX lines of the history list, written over the file. */
static void history_trim(void)
{
	struct cvt_outfile o;
	struct cvt_error err;
	if (cvt_outfile_open(&o, history_path, &err)) {
		if (g_tui)
			tui_message(g_tui, 1, "history not trimmed: %s", err.msg);
		return;
	}
	int written = 0;
	for (int k = history_length > HISTORY_MAX ? history_length - HISTORY_MAX : 0; k < history_length; k++) {
		HIST_ENTRY *e = history_get(history_base + k);
		if (e) {
			fprintf(o.fp, "%s\n", e->line);
			written++;
		}
	}
	if (cvt_outfile_commit(&o, &err)) {
		if (g_tui)
			tui_message(g_tui, 1, "history not trimmed: %s", err.msg);
		return;
	}
	history_lines = written;
}

static void history_append(const char *line)
{
	const char *why;
	int fd = cvt_regfile_open(history_path, O_WRONLY | O_APPEND | O_CREAT, 0600, NULL, &why);
	if (fd < 0) {
		history_ok = 0;
		if (g_tui)
			tui_message(g_tui, 1, "history no longer kept: cannot use '%s': %s", history_path, why);
		return;
	}
	size_t len = strlen(line);
	char *buf = malloc(len + 1);
	if (buf) {
		memcpy(buf, line, len);
		buf[len] = '\n';
		/* one write: a line appended whole even with two workbenches open */
		if (write(fd, buf, len + 1) == (ssize_t)(len + 1))
			history_lines++;
		free(buf);
	}
	close(fd);
	if (history_lines >= 2 * HISTORY_MAX)
		history_trim();
}

static void history_remember(const char *line)
{
	HIST_ENTRY *last = history_length > 0 ? history_get(history_base + history_length - 1) : NULL;
	if (last && !strcmp(last->line, line))
		return;
	add_history(line);
	if (history_ok)
		history_append(line);
}

/* ---- completion ---- */

static const char *cand[512];
static int ncand;
static int files_wanted;

static void cand_add(const char *s)
{
	if (s && ncand < (int)(sizeof cand / sizeof cand[0]))
		cand[ncand++] = s;
}

static void cand_list(const char *const *v)
{
	for (; v && *v; v++)
		cand_add(*v);
}

static char *generator(const char *text, int state)
{
	static int idx;
	static size_t len;
	if (!state) {
		idx = 0;
		len = strlen(text);
	}
	while (idx < ncand) {
		const char *s = cand[idx++];
		if (!strncmp(s, text, len))
			return strdup(s);
	}
	return NULL;
}

static void cand_params(void)
{
	size_t n;
	const struct cvt_param_info *tab = cvt_param_table(&n);
	for (size_t k = 0; k < n; k++)
		cand_add(tab[k].name);
}

/*
 * Fills cand for the word after `nw` complete words, from the command's
 * row (commands.def's complete column); -1: complete file names.
 */
static int candidates(const struct cvt_tui *t, char words[][64], int nw)
{
	static char layout_numbers[TUI_MAX_LAYOUTS][12];
	ncand = 0;
	if (nw >= 2 && !strcmp(words[0], "at")) {
		for (int k = 2; k < nw; k++)
			memcpy(words[k - 2], words[k], 64);
		nw -= 2;
	}
	if (nw == 0) {
		cand_list(cvt_command_names());
		return 0;
	}
	const struct cvt_command_info *info = cvt_command_find(words[0]);
	if (!info)
		return 0;
	int arg = nw - 1;   /* the argument being completed, 0 the first */
	switch (info->complete) {
	case CVT_COMPLETE_NONE:
		break;
	case CVT_COMPLETE_WORDS:
		if (arg == 0)
			cand_list(info->param ? cvt_param_find(info->param)->words : info->words);
		break;
	case CVT_COMPLETE_PARAM_VALUE:
		if (arg == 0) {
			cand_params();
		} else if (arg == 1) {
			const struct cvt_param_info *pi = cvt_param_find(words[1]);
			if (pi && pi->kind == CVT_PARAM_WORD)
				cand_list(pi->words);
		}
		break;
	case CVT_COMPLETE_PARAMS:
		cand_params();
		break;
	case CVT_COMPLETE_CHANNELS:
		cand_list(cvt_channel_names());
		break;
	case CVT_COMPLETE_TOPIC:
		if (arg == 0) {
			cand_list(cvt_command_names());
			cand_params();
		}
		break;
	case CVT_COMPLETE_LAYOUT:
		if (arg != 0)
			break;
		cand_list(info->words);
		for (int k = 0; k < t->nlayouts && k < TUI_MAX_LAYOUTS; k++) {
			snprintf(layout_numbers[k], sizeof layout_numbers[k], "%d", k + 1);
			cand_add(layout_numbers[k]);
		}
		break;
	case CVT_COMPLETE_BIND:
		if (arg >= 1)
			return candidates(t, words + 2, nw - 2);
		break;
	case CVT_COMPLETE_FILE:
		return -1;
	case CVT_COMPLETE_FILE_WORDS:
		if (arg == 0) {
			cand_list(info->words);
			return -2;
		}
		/* a word in place of the file (off) takes nothing after it */
		for (const char *const *v = info->words; v && *v; v++)
			if (!strcmp(*v, words[1]))
				return 0;
		/* after the file its row's options, then the option's words */
		if (arg == 1) {
			for (const struct cvt_command_option *o = info->options; o && o->name; o++)
				cand_add(o->name);
		} else if (arg == 2) {
			const struct cvt_command_option *o = cvt_command_option_find(info, words[2]);
			if (o)
				cand_list(o->values);
		}
		break;
	}
	return 0;
}

/* The words that match, then readline's file names. */
static char *generator_and_files(const char *text, int state)
{
	static int files;
	if (!state)
		files = 0;
	if (!files) {
		char *w = generator(text, state);
		if (w)
			return w;
		files = 1;
		return rl_filename_completion_function(text, 0);
	}
	return rl_filename_completion_function(text, 1);
}

char **tui_complete(const struct cvt_tui *t, const char *line, int start, int end)
{
	char words[16][64];
	int nw = 0;
	const char *s = line, *stop = line + start;
	while (s < stop && nw < 16) {
		while (s < stop && (*s == ' ' || *s == '\t'))
			s++;
		if (s >= stop)
			break;
		const char *w = s;
		while (s < stop && *s != ' ' && *s != '\t')
			s++;
		snprintf(words[nw++], sizeof words[0], "%.*s", (int)(s - w), w);
	}
	char text[256];
	snprintf(text, sizeof text, "%.*s", end - start, line + start);
	int got = candidates(t, words, nw);
	files_wanted = got == -1;
	if (files_wanted)
		return NULL;
	if (got == -2)
		return rl_completion_matches(text, generator_and_files);
	return rl_completion_matches(text, generator);
}

static char **attempt(const char *text, int start, int end)
{
	(void)text;
	if (!g_tui)
		return NULL;
	char **m = tui_complete(g_tui, rl_line_buffer, start, end);
	/* readline's file-name completion only where a path goes */
	rl_attempted_completion_over = !files_wanted;
	return m;
}

static void show_matches(char **matches, int n, int maxlen)
{
	(void)maxlen;
	if (!g_tui)
		return;
	/* as many as the message line holds, then how many more there are */
	char buf[TUI_MSG_MAX];
	int width = g_tui->grid.w;
	size_t used = (size_t)snprintf(buf, sizeof buf, "completions:");
	int k = 1;
	for (; k <= n; k++) {
		size_t len = strlen(matches[k]);
		char more[32];
		int nmore = k < n ? snprintf(more, sizeof more, " +%d more", n - k) : 0;
		if (used + 1 + len + (size_t)nmore > (size_t)width || used + 1 + len >= sizeof buf - 32)
			break;
		used += (size_t)snprintf(buf + used, sizeof buf - used, " %s", matches[k]);
	}
	if (k <= n)
		snprintf(buf + used, sizeof buf - used, " +%d more", n - k + 1);
	tui_post(g_tui, TUI_HINT, "%s", buf);
}

/* ---- the line ---- */

static void on_line(char *line)
{
	struct cvt_tui *t = g_tui;
	rl_callback_handler_remove();
	if (t)
		tui_mode_set(t, TUI_MODE_PROMPT, 0);
	if (!line)
		return;
	if (t && !closing) {
		t->dirty = 1;
		const char *s = line;
		while (*s == ' ' || *s == '\t')
			s++;
		if (*s) {
			history_remember(line);
			tui_run_line(t, line);
		}
	}
	free(line);
}

int tui_prompt_setup(struct cvt_tui *t, struct cvt_error *err)
{
	g_tui = t;
	if (t->headless)
		setenv("INPUTRC", "/dev/null", 1); /* the same editor on every machine */
	null_out = fopen("/dev/null", "w");
	null_in = fopen("/dev/null", "r");
	if (!null_out || !null_in)
		return cvt_error_set(err, "cannot open /dev/null: %s", strerror(errno));
	rl_readline_name = "cvtbench";
	rl_instream = null_in;
	rl_outstream = null_out;
	rl_catch_signals = 0;
	rl_catch_sigwinch = 0;
	rl_change_environment = 0;
	rl_getc_function = q_getc;
	rl_input_available_hook = q_available;
	rl_redisplay_function = redisplay;
	rl_prep_term_function = prep_term;
	rl_deprep_term_function = deprep_term;
	rl_attempted_completion_function = attempt;
	rl_completion_display_matches_hook = show_matches;
	rl_completer_word_break_characters = " \t";
	rl_initialize();
	rl_variable_bind("bell-style", "none");
	rl_variable_bind("show-all-if-ambiguous", "on");
	rl_variable_bind("horizontal-scroll-mode", "on");
	/*
	 * In the callback interface, readline 8.2 crashes (a NULL key-sequence
	 * context) when a prefix key (C-x) ends an incremental search (C-r,
	 * C-s) and is then run as the start of a key sequence. Making C-x a
	 * search terminator ends the search without running it; ESC and C-j
	 * are readline's own defaults. Found by the key storm
	 * (tests/shell/test_tui_storm.sh), pinned in test_tui_headless.sh.
	 */
	rl_variable_bind("isearch-terminators", "\\C-x\\C-[\\C-j");
	/*
	 * Keys reach readline as UTF-8 (tui_prompt_key encodes them), in any
	 * locale: bytes >= 0x80 are text, never Meta. With convert-meta on (the
	 * C locale's default) they would be Meta keys, and Meta-C-j would switch
	 * to vi mode, where readline 8.2 leaks its kill-ring copies.
	 */
	rl_variable_bind("convert-meta", "off");
	/*
	 * A recalled history line that was edited keeps its undo list in the
	 * history entry; readline 8.2 drops (leaks) it when the stifled history
	 * discards that entry. Reverting the edits when a line ends frees them
	 * (tui_prompt_close ends lines that way too).
	 */
	rl_variable_bind("revert-all-at-newline", "on");
	rl_variable_bind("input-meta", "on");
	rl_variable_bind("output-meta", "on");
	if (t->headless)
		rl_variable_bind("editing-mode", "emacs");
	using_history();
	stifle_history(HISTORY_MAX);
	char note[TUI_MSG_MAX];
	if (history_setup(note, sizeof note))
		tui_startup_note(t, note);
	return 0;
}

void tui_prompt_teardown(void)
{
	if (g_tui && tui_mode_open(g_tui, TUI_MODE_PROMPT))
		tui_prompt_close(g_tui);
	g_tui = NULL;
	if (null_out)
		fclose(null_out);
	if (null_in)
		fclose(null_in);
	null_out = null_in = NULL;
	rl_instream = rl_outstream = NULL;
}

void tui_prompt_open(struct cvt_tui *t)
{
	if (tui_mode_open(t, TUI_MODE_PROMPT))
		return;
	g_tui = t;
	inq_len = 0;
	tui_mode_set(t, TUI_MODE_PROMPT, 1);
	t->dirty = 1;
	rl_callback_handler_install("", on_line);
}

void tui_prompt_close(struct cvt_tui *t)
{
	if (!tui_mode_open(t, TUI_MODE_PROMPT))
		return;
	/*
	 * End the line the way Enter does, so readline reverts edited history
	 * lines and frees its undo lists, but run nothing. A pending key
	 * sequence, search or numeric argument may take a newline or two first.
	 */
	g_tui = t;
	closing = 1;
	for (int k = 0; k < 4 && tui_mode_open(t, TUI_MODE_PROMPT); k++) {
		inq_len = 0;
		q_push("\r", 1);
		while (inq_len && tui_mode_open(t, TUI_MODE_PROMPT))
			rl_callback_read_char();
	}
	closing = 0;
	if (tui_mode_open(t, TUI_MODE_PROMPT)) {
		rl_replace_line("", 0);
		rl_point = rl_end = 0;
		rl_callback_sigcleanup();
		rl_callback_handler_remove();
		tui_mode_set(t, TUI_MODE_PROMPT, 0);
	}
	inq_len = 0;
	t->dirty = 1;
}

/* The bytes a terminal sends for a key. */
static size_t key_bytes(int key, char *buf)
{
	if (key & TUI_KEY_CHAR)
		return (size_t)cvt_utf8_encode((uint32_t)(key & 0xffffff), buf);
	switch (key) {
	case CVT_KEY_UP: memcpy(buf, "\033[A", 3); return 3;
	case CVT_KEY_DOWN: memcpy(buf, "\033[B", 3); return 3;
	case CVT_KEY_RIGHT: memcpy(buf, "\033[C", 3); return 3;
	case CVT_KEY_LEFT: memcpy(buf, "\033[D", 3); return 3;
	case CVT_KEY_HOME: memcpy(buf, "\033[H", 3); return 3;
	case CVT_KEY_END: memcpy(buf, "\033[F", 3); return 3;
	case CVT_KEY_DELETE: memcpy(buf, "\033[3~", 4); return 4;
	case CVT_KEY_ENTER: buf[0] = '\r'; return 1;
	case CVT_KEY_TAB: buf[0] = '\t'; return 1;
	case CVT_KEY_BACKSPACE: buf[0] = 0x7f; return 1;
	default:
		if (key >= 1 && key < 0x7f) {
			buf[0] = (char)key;
			return 1;
		}
		return 0;
	}
}

void tui_prompt_key(struct cvt_tui *t, int key)
{
	if (key == CVT_KEY_ESC) {
		tui_prompt_close(t);
		if (t->message_sev == TUI_HINT)
			t->message[0] = '\0';   /* a completion list belongs to the prompt */
		return;
	}
	char buf[8];
	size_t n = key_bytes(key, buf);
	if (!n)
		return;
	g_tui = t;
	q_push(buf, n);
	while (inq_len && tui_mode_open(t, TUI_MODE_PROMPT))
		rl_callback_read_char();
	inq_len = 0;
	t->dirty = 1;
}

const char *tui_prompt_text(void)
{
	return rl_line_buffer ? rl_line_buffer : "";
}

int tui_prompt_cursor_chars(void)
{
	if (!rl_line_buffer)
		return 0;
	int n = 0;
	for (int k = 0; k < rl_point && rl_line_buffer[k]; k++)
		n += ((unsigned char)rl_line_buffer[k] & 0xc0) != 0x80;
	return n;
}
