/*
 * The workbench under curses: starts the terminal, copies the composed grid
 * to it (only the cells that changed), turns curses keys into the
 * language's key codes, paces frames, and restores the terminal on every
 * way out:
 *   - q / quit, and errors after curses started: endwin in the normal path;
 *   - exit() from anywhere: an atexit handler;
 *   - SIGINT, SIGTERM, SIGHUP, SIGQUIT: the handler only sets a flag; the
 *     main loop, which never blocks longer than 200 ms, sees it and leaves
 *     through the normal path (recording committed, history written);
 *   - a terminal that hung up with no SIGHUP for the program (its reads
 *     fail, poll says POLLHUP): the same way as SIGHUP.
 * ncurses keeps its own SIGWINCH handler and reports resizes as KEY_RESIZE.
 *
 * CPU: the loop blocks in wget_wch's timeout between frames (<= 30 frames/s
 * while running, nothing but input while paused), and a frame touches
 * curses only for cells that differ from what is on the screen.
 */
#include "tui_impl.h"
#include "cvtbench/process/signals.h"

#include <curses.h>
#include <errno.h>
#include <langinfo.h>
#include <locale.h>
#include <poll.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

static volatile sig_atomic_t got_signal;
static int curses_on;
static SCREEN *screen;

static void on_signal(int sig)
{
	got_signal = sig;
}

/* The terminal hung up without a SIGHUP reaching the program: the kernel
 * signals the session's controlling process, and where that is not the
 * program and does not pass it on (`make run` in a tmux session that is
 * killed) every read then fails at once, and the loop spun at full CPU
 * on a terminal that was gone. */
static int terminal_gone(void)
{
	struct pollfd p = { .fd = STDIN_FILENO, .events = POLLIN };
	return poll(&p, 1, 0) > 0 && (p.revents & (POLLHUP | POLLERR | POLLNVAL));
}

static void restore_terminal(void)
{
	if (curses_on) {
		curses_on = 0;
		endwin();
		fflush(stdout);
	}
}

static double now_s(void)
{
	struct timespec ts;
	clock_gettime(CLOCK_MONOTONIC, &ts);
	return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

static void install_signals(void)
{
	/* Ctrl-\ must not leave the terminal raw: SIGQUIT too */
	cvt_signals_catch(NULL, on_signal, CVT_SIGNALS_QUIT);
	signal(SIGPIPE, SIG_IGN);
}

/* ---- colours ---- */

static void init_colors(void)
{
	static const short fg[CVT_COLOR_COUNT] = {
		[CVT_COLOR_LINE1] = COLOR_CYAN, [CVT_COLOR_LINE2] = COLOR_YELLOW,
		[CVT_COLOR_LINE3] = COLOR_MAGENTA, [CVT_COLOR_LINE4] = COLOR_GREEN,
		[CVT_COLOR_TITLE] = -1, [CVT_COLOR_AXIS] = COLOR_BLUE,
		[CVT_COLOR_LABEL] = -1, [CVT_COLOR_VALUE] = -1,
		[CVT_COLOR_ERROR] = COLOR_RED, [CVT_COLOR_OK] = COLOR_GREEN,
		[CVT_COLOR_HIGHLIGHT] = COLOR_YELLOW,
	};
	start_color();
	use_default_colors();
	for (int k = 1; k < CVT_COLOR_COUNT && k < COLOR_PAIRS; k++)
		init_pair((short)k, fg[k] < COLORS ? fg[k] : -1, -1);
}

/* ---- the screen ---- */

struct shown {
	struct cvt_grid g;   /* what the terminal shows; ch 0: unknown */
	int colors;
};

static void invalidate(struct shown *s, int w, int h)
{
	if (s->g.w != w || s->g.h != h)
		cvt_grid_resize(&s->g, w, h, NULL);
	for (long k = 0; k < (long)s->g.w * s->g.h; k++)
		s->g.cells[k].ch = 0;
}

static void blit(struct cvt_tui *t, struct shown *s)
{
	const struct cvt_grid *g = &t->grid;
	if (s->g.w != g->w || s->g.h != g->h) {
		invalidate(s, g->w, g->h);
		clearok(curscr, TRUE);
	}
	for (int y = 0; y < g->h; y++) {
		for (int x = 0; x < g->w; x++) {
			const struct cvt_cell *c = cvt_grid_cell_const(g, x, y);
			struct cvt_cell *o = cvt_grid_cell(&s->g, x, y);
			if (o->ch == c->ch && o->color == c->color && o->attr == c->attr)
				continue;
			*o = *c;
			attr_t a = A_NORMAL;
			if (c->attr & CVT_ATTR_BOLD)
				a |= A_BOLD;
			if (c->attr & CVT_ATTR_REVERSE)
				a |= A_REVERSE;
			if (c->attr & CVT_ATTR_DIM)
				a |= A_DIM;
			wchar_t wc[2] = { (wchar_t)c->ch, L'\0' };
			cchar_t cc;
			setcchar(&cc, wc, a, s->colors ? (short)c->color : 0, NULL);
			mvwadd_wch(stdscr, y, x, &cc);
		}
	}
	int cx = tui_cursor_x(t);
	if (cx >= 0 && g->w >= TUI_MIN_W && g->h >= TUI_MIN_H) {
		curs_set(1);
		wmove(stdscr, g->h - 1, cx < g->w ? cx : g->w - 1);
	} else {
		curs_set(0);
	}
	wnoutrefresh(stdscr);
	doupdate();
}

/* ---- keys ---- */

static int map_key(int r, wint_t wc)
{
	if (r == KEY_CODE_YES) {
		switch (wc) {
		case KEY_RESIZE: return TUI_KEY_RESIZE;
		case KEY_UP: return CVT_KEY_UP;
		case KEY_DOWN: return CVT_KEY_DOWN;
		case KEY_LEFT: return CVT_KEY_LEFT;
		case KEY_RIGHT: return CVT_KEY_RIGHT;
		case KEY_ENTER: return CVT_KEY_ENTER;
		case KEY_BACKSPACE: return CVT_KEY_BACKSPACE;
		case KEY_HOME: return CVT_KEY_HOME;
		case KEY_END: return CVT_KEY_END;
		case KEY_PPAGE: return CVT_KEY_PAGEUP;
		case KEY_NPAGE: return CVT_KEY_PAGEDOWN;
		case KEY_IC: return CVT_KEY_INSERT;
		case KEY_DC: return CVT_KEY_DELETE;
		default:
			if (wc >= KEY_F(1) && wc <= KEY_F(12))
				return CVT_KEY_F1 + (int)(wc - KEY_F(1));
			return -1;
		}
	}
	if (wc == '\r' || wc == '\n')
		return CVT_KEY_ENTER;
	if (wc == '\t')
		return CVT_KEY_TAB;
	if (wc == 27)
		return CVT_KEY_ESC;
	if (wc == 127 || wc == 8)
		return CVT_KEY_BACKSPACE;
	if (wc < 0x20)
		return (int)wc;
	if (wc < 0x7f)
		return (int)wc;
	return TUI_KEY_CHAR | (int)wc;
}

static void handle(struct cvt_tui *t, int key, struct shown *s)
{
	if (key < 0)
		return;
	if (key == TUI_KEY_RESIZE) {
		tui_resize(t, COLS, LINES);
		invalidate(s, COLS, LINES);
		clearok(curscr, TRUE);
		t->dirty = 1;
		return;
	}
	tui_key(t, key);
}

static int run_loop(struct cvt_tui *t)
{
	struct shown s = { .colors = t->color && has_colors() };
	if (s.colors)
		init_colors();
	if (cvt_grid_init(&s.g, COLS, LINES, NULL))
		return 1;
	invalidate(&s, COLS, LINES);
	tui_resize(t, COLS, LINES);
	double last = now_s(), next = last;
	while (!t->quit && !got_signal) {
		if (t->dirty) {
			t->dirty = 0;
			tui_draw(t);
			blit(t, &s);
		}
		int running = !t->paused && !t->failed;
		double n = now_s();
		int ms = running ? (int)((next - n) * 1000.0 + 0.5) : 200;
		if (ms < 0)
			ms = 0;
		if (ms > 200)
			ms = 200;
		wtimeout(stdscr, ms);
		wint_t wc;
		int r = wget_wch(stdscr, &wc);
		if (r == ERR && terminal_gone()) {
			got_signal = SIGHUP; /* leaves the way a hangup does */
			break;
		}
		if (r != ERR) {
			handle(t, map_key(r, wc), &s);
			wtimeout(stdscr, 0);
			for (int k = 0; k < 256 && !t->quit; k++) {
				r = wget_wch(stdscr, &wc);
				if (r == ERR)
					break;
				handle(t, map_key(r, wc), &s);
			}
		}
		n = now_s();
		running = !t->paused && !t->failed;
		if (running) {
			if (n >= next) {
				double dt = n - last;
				if (dt > 0.25)
					dt = 0.25; /* a stall slows the model, never jumps it */
				last = n;
				tui_frame(t, dt);
				next += t->frame_dt;
				if (next < n)
					next = n + t->frame_dt;
			}
		} else {
			last = next = n;
			if (t->nqueue)
				tui_frame(t, 0);
		}
	}
	cvt_grid_free(&s.g);
	return 0;
}

static int run_terminal(const struct cvt_tui_options *o)
{
	if (!isatty(STDIN_FILENO) || !isatty(STDOUT_FILENO)) {
		fprintf(stderr, "cvtbench: the workbench needs a terminal (standard %s is not one); "
				"for a run without one use 'cvtbench run [SCENARIO] --csv FILE'\n",
			isatty(STDIN_FILENO) ? "output" : "input");
		return 2;
	}
	struct cvt_tui t;
	struct cvt_error err;
	int rc = tui_init(&t, o, 80, 24, &err);
	if (rc) {
		if (err.msg[0])
			fprintf(stderr, "cvtbench: %s\n", err.msg);
		tui_free(&t);
		return rc;
	}
	const char *nc = getenv("NO_COLOR");
	t.color = !o->no_color && !(nc && *nc);
	install_signals();
	const char *term = getenv("TERM");
	screen = newterm(NULL, stdout, stdin);
	if (!screen) {
		tui_free(&t);
		if (!term || !*term)
			fprintf(stderr, "cvtbench: cannot use the terminal: TERM is not set; "
					"for a run without one use 'cvtbench run'\n");
		else
			fprintf(stderr, "cvtbench: cannot use the terminal: TERM '%s' is unknown "
					"(no terminfo entry); for a run without one use 'cvtbench run'\n", term);
		return 1;
	}
	curses_on = 1;
	char *cup = tigetstr("cup");
	if (!cup || cup == (char *)-1) {
		restore_terminal();
		delscreen(screen);
		screen = NULL;
		tui_free(&t);
		fprintf(stderr, "cvtbench: terminal '%s' cannot move the cursor; "
				"for a run without one use 'cvtbench run'\n", term ? term : "");
		return 1;
	}
	static int registered;
	if (!registered && atexit(restore_terminal) == 0)
		registered = 1;
	cbreak();
	noecho();
	nonl();
	keypad(stdscr, TRUE);
	set_escdelay(25);
	curs_set(0);
	int status = 0;
	if (tui_prompt_setup(&t, &err)) {
		restore_terminal();
		fprintf(stderr, "cvtbench: %s\n", err.msg);
		status = 1;
	} else {
		status = run_loop(&t);
		restore_terminal();
	}
	tui_prompt_teardown();
	tui_free(&t);
	delscreen(screen);
	screen = NULL;
	if (got_signal) {
		int sig = got_signal;
		fprintf(stderr, "cvtbench: stopped by signal %d; terminal restored\n", sig);
		return 128 + sig;
	}
	return status;
}

int cvt_tui_main(const struct cvt_tui_options *o)
{
	/*
	 * Only the character type follows the user (UTF-8 text, braille).
	 * Numbers in and out stay C-locale: LC_NUMERIC of a decimal-comma
	 * locale would make strtod refuse "0.7" in scenarios and keys, and
	 * printf write "0,05625" into CSV files and saved scenarios.
	 */
	setlocale(LC_CTYPE, "");
	if (o->headless)
		return tui_run_headless(o);
	return run_terminal(o);
}
