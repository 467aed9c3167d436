/*
 * Scripted headless mode: the workbench's logic with a virtual clock (each
 * frame is frame_dt seconds of wall time), keys from a string and a script
 * file, and the screen written as text. No terminal, no curses; the grid is
 * the one the curses path copies to the screen.
 *
 * Each frame first takes every key up to the next <Wait:T> (keys arriving
 * together, as a terminal delivers them), then runs the frame. A wait runs
 * round(T / frame_dt) frames. At the end one more frame runs when commands
 * are still waiting for a frame, then the screen is dumped.
 */
#include "tui_impl.h"
#include "cvtbench/core/grow.h"
#include "cvtbench/cli/cli.h"
#include "cvtbench/process/regfile.h"
#include "cvtbench/analysis/summary.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

enum tok_kind { TOK_KEY, TOK_WAIT, TOK_RESIZE, TOK_MARK };

struct tok {
	enum tok_kind kind;
	int key;
	long frames;
	int w, h;
};

struct toks {
	struct tok *v;
	size_t n, cap;
};

static int push(struct toks *ts, struct tok t)
{
	if (CVT_GROW(&ts->v, &ts->cap, ts->n + 1))
		return -1;
	ts->v[ts->n++] = t;
	return 0;
}

static int decode(const char *s, uint32_t *cp)
{
	const unsigned char *u = (const unsigned char *)s;
	if (u[0] < 0x80) {
		*cp = u[0];
		return 1;
	}
	int n = (u[0] & 0xe0) == 0xc0 ? 2 : (u[0] & 0xf0) == 0xe0 ? 3 : (u[0] & 0xf8) == 0xf0 ? 4 : 0;
	if (!n) {
		*cp = '?';
		return 1;
	}
	uint32_t v = u[0] & (0x7f >> n);
	for (int k = 1; k < n; k++) {
		if ((u[k] & 0xc0) != 0x80) {
			*cp = '?';
			return 1;
		}
		v = (v << 6) | (u[k] & 0x3f);
	}
	*cp = v;
	return n;
}

/* Parses the key notation of tui.h. */
static int parse_keys(const char *s, double frame_dt, struct toks *ts, struct cvt_error *err)
{
	while (*s) {
		if (*s == '<') {
			const char *e = strchr(s, '>');
			if (e && e > s + 1) {
				size_t len = (size_t)(e - s) + 1;
				char name[64];
				if (len >= sizeof name)
					return cvt_error_set(err, "key '%.20s...' is too long", s);
				memcpy(name, s, len);
				name[len] = '\0';
				struct tok t = { TOK_KEY, 0, 0, 0, 0 };
				double secs;
				char junk;
				if (!strcmp(name, "<lt>")) {
					t.key = '<';
				} else if (!strncmp(name, "<Wait:", 6)) {
					char num[48];
					snprintf(num, sizeof num, "%.*s", (int)(len - 7), name + 6);
					if (cvt_parse_number(num, &secs) || !(secs >= 0 && secs <= 1e7))
						return cvt_error_set(err, "bad wait '%s' (seconds, like <Wait:2>)", name);
					t.kind = TOK_WAIT;
					t.frames = (long)floor(secs / frame_dt + 0.5);
				} else if (!strcmp(name, "<Mark>")) {
					t.kind = TOK_MARK;
				} else if (!strncmp(name, "<Resize:", 8)) {
					if (sscanf(name + 8, "%dx%d%c", &t.w, &t.h, &junk) != 3 || junk != '>' ||
					    t.w < 1 || t.h < 1 || t.w > 1000 || t.h > 1000)
						return cvt_error_set(err, "bad resize '%s' (like <Resize:80x24>)", name);
					t.kind = TOK_RESIZE;
				} else if (cvt_key_parse(name, &t.key, err)) {
					return -1;
				}
				if (push(ts, t))
					return cvt_error_set(err, "out of memory");
				s = e + 1;
				continue;
			}
		}
		uint32_t cp;
		s += decode(s, &cp);
		if (cp == '\n' || cp == '\r')
			continue;
		struct tok t = { TOK_KEY, 0, 0, 0, 0 };
		if (cp == '\t')
			t.key = CVT_KEY_TAB;
		else if (cp == 27)
			t.key = CVT_KEY_ESC;
		else if (cp < 0x80)
			t.key = (int)cp;
		else
			t.key = TUI_KEY_CHAR | (int)cp;
		if (push(ts, t))
			return cvt_error_set(err, "out of memory");
	}
	return 0;
}

/* A script file: key notation, line ends ignored, lines starting with # skipped.
 * Only a regular file (a FIFO would block, a folder read as empty). */
static char *read_script(const char *path, struct cvt_error *err)
{
	FILE *fp = cvt_regfile_fopen(path, err);
	if (!fp)
		return NULL;
	size_t cap = 0, n = 0;
	char *out = NULL;
	int no_memory = CVT_GROW(&out, &cap, 1) != 0;
	char line[8192];
	while (!no_memory && fgets(line, sizeof line, fp)) {
		if (line[0] == '#')
			continue;
		size_t len = strlen(line);
		while (len && (line[len - 1] == '\n' || line[len - 1] == '\r'))
			line[--len] = '\0';
		if (CVT_GROW(&out, &cap, n + len + 1)) {
			no_memory = 1;
			break;
		}
		memcpy(out + n, line, len);
		n += len;
	}
	int read_failed = ferror(fp), e = errno;
	fclose(fp);
	if (no_memory) {
		free(out);
		cvt_error_set(err, "out of memory");
		return NULL;
	}
	if (read_failed) {
		free(out);
		cvt_error_set(err, "cannot read '%s': %s", path, strerror(e ? e : EIO));
		return NULL;
	}
	out[n] = '\0';
	return out;
}

/* One row buffer for every dump (no allocation per frame). */
static char *row_buf;
static size_t row_cap;

static void dump(struct cvt_tui *t, FILE *fp, int with_header)
{
	tui_draw(t);
	t->dirty = 0;
	if (with_header)
		fprintf(fp, "--- frame %ld t=%.3f\n", t->frame, cvt_sim_time(t->sim));
	if (CVT_GROW_EXACT(&row_buf, &row_cap, CVT_GRID_ROW_BYTES(t->grid.w)))
		return;
	for (int y = 0; y < t->grid.h; y++) {
		size_t n = cvt_grid_row_text(&t->grid, y, row_buf);
		fwrite(row_buf, 1, n, fp);
	}
}

/*
 * A line "KEY: N kB" of /proc/self/status (Linux): VmRSS resident memory,
 * RssAnon the part that is the process's own data (heap, stacks; not the
 * code pages of libraries, which grow as more of them is used), VmHWM the
 * peak. -1 when unknown.
 */
static long status_kb(const char *key)
{
	FILE *fp = fopen("/proc/self/status", "r");
	if (!fp)
		return -1;
	char line[256];
	size_t len = strlen(key);
	long kb = -1;
	while (fgets(line, sizeof line, fp)) {
		if (!strncmp(line, key, len) && line[len] == ':') {
			if (sscanf(line + len + 1, "%ld", &kb) != 1)
				kb = -1;
			break;
		}
	}
	fclose(fp);
	return kb;
}

struct mark {
	long rss_kb;          /* -1: no <Mark> */
	long anon_kb;
	double t;
	long frame;
};

/*
 * --report FILE: how the run ended, one key=value a line (%.10g), for tests
 * and soak runs: time, work, energy balance, non-finite samples, memory.
 */
static int write_report(struct cvt_tui *t, const char *path, size_t nkeys, size_t done,
			const struct mark *m, struct cvt_error *err)
{
	struct cvt_outfile out = { 0 };
	if (cvt_outfile_open(&out, path, err))
		return -1;
	FILE *fp = out.fp;
	struct cvt_point pt;
	cvt_sim_point(t->sim, &pt);
	long long bad_now = 0;
	for (size_t k = 0; k < t->nch; k++)
		if (!t->chans[k].applies || t->chans[k].applies(cvt_sim_params(t->sim)))
			bad_now += !isfinite(cvt_channel_value(&t->chans[k], &pt));
	fprintf(fp, "t=%.10g\n", cvt_sim_time(t->sim));
	fprintf(fp, "frames=%ld\n", t->frame);
	fprintf(fp, "keys=%zu\n", nkeys);
	fprintf(fp, "keys_done=%zu\n", done);
	fprintf(fp, "speed=%.10g\n", t->speed);
	fprintf(fp, "failed=%d\n", t->failed);
	fprintf(fp, "energy_residual=%.10g\n", cvt_sim_energy_residual(t->sim));
	fprintf(fp, "steps=%ld\n", cvt_sim_steps(t->sim));
	fprintf(fp, "rhs_evals=%ld\n", cvt_sim_rhs_evals(t->sim));
	fprintf(fp, "samples=%lld\n", t->samples);
	fprintf(fp, "nonfinite=%lld\n", t->nonfinite + bad_now);
	fprintf(fp, "history_rows=%zu\n", cvt_series_count(&t->hist));
	fprintf(fp, "history_bytes=%zu\n", cvt_series_bytes(&t->hist));
	/* ghosts are copies of the history, at most TUI_MAX_GHOSTS by design:
	 * what they hold is memory a storm may pin, not a leak */
	size_t ghost_bytes = 0;
	for (int k = 0; k < t->nghosts; k++)
		ghost_bytes += cvt_series_bytes(&t->ghosts[k].hist) + cvt_series_bytes(&t->ghosts[k].curve);
	fprintf(fp, "ghosts=%d\n", t->nghosts);
	fprintf(fp, "ghost_bytes=%zu\n", ghost_bytes);
	fprintf(fp, "recording=%d\n", t->recording);
	fprintf(fp, "mark_t=%.10g\n", m->rss_kb >= 0 ? m->t : -1.0);
	fprintf(fp, "mark_frame=%ld\n", m->rss_kb >= 0 ? m->frame : -1L);
	fprintf(fp, "rss_kb_mark=%ld\n", m->rss_kb);
	fprintf(fp, "rss_kb_end=%ld\n", status_kb("VmRSS"));
	fprintf(fp, "rss_kb_peak=%ld\n", status_kb("VmHWM"));
	fprintf(fp, "anon_kb_mark=%ld\n", m->rss_kb >= 0 ? m->anon_kb : -1L);
	fprintf(fp, "anon_kb_end=%ld\n", status_kb("RssAnon"));
	return cvt_outfile_commit(&out, err);
}

int tui_run_headless(const struct cvt_tui_options *o)
{
	struct cvt_error err;
	double frame_dt = o->frame_dt > 0 ? o->frame_dt : 1.0 / TUI_FPS;
	struct toks ts = { 0 };
	if (o->script) {
		char *text = read_script(o->script, &err);
		if (!text)
			return cvt_cli_fail(2, &err);
		int rc = parse_keys(text, frame_dt, &ts, &err);
		free(text);
		if (rc) {
			free(ts.v);
			return cvt_cli_failf(2, "%s: %s", o->script, err.msg);
		}
	}
	if (o->keys && parse_keys(o->keys, frame_dt, &ts, &err)) {
		free(ts.v);
		return cvt_cli_failf(2, "--keys: %s", err.msg);
	}
	struct cvt_tui t;
	int w = o->width > 0 ? o->width : 100, h = o->height > 0 ? o->height : 32;
	int rc = tui_init(&t, o, w, h, &err);
	if (rc) {
		if (err.msg[0])
			fprintf(stderr, "cvtbench: %s\n", err.msg);
		tui_free(&t);
		free(ts.v);
		return rc;
	}
	struct cvt_outfile out = { 0 };
	if (cvt_outfile_open(&out, o->dump ? o->dump : "-", &err)) {
		tui_free(&t);
		free(ts.v);
		return cvt_cli_fail(2, &err);
	}
	int status = 0;
	if (tui_prompt_setup(&t, &err)) {
		cvt_outfile_abort(&out);
		tui_free(&t);
		free(ts.v);
		return cvt_cli_fail(1, &err);
	}
	size_t pos = 0;
	long wait = 0;
	struct mark mark = { -1, -1, 0, 0 };
	for (;;) {
		if (wait == 0) {
			while (pos < ts.n && !t.quit) {
				struct tok *k = &ts.v[pos++];
				if (k->kind == TOK_WAIT) {
					wait = k->frames;
					break;
				}
				if (k->kind == TOK_MARK) {
					mark.rss_kb = status_kb("VmRSS");
					mark.anon_kb = status_kb("RssAnon");
					mark.t = cvt_sim_time(t.sim);
					mark.frame = t.frame;
				} else if (k->kind == TOK_RESIZE)
					tui_resize(&t, k->w, k->h);
				else
					tui_key(&t, k->key);
			}
		}
		if (t.quit)
			break;
		if (wait == 0) {
			if (pos < ts.n)
				continue;
			/* the keys are done: let waiting commands take effect */
			if (t.nqueue)
				tui_frame(&t, t.paused ? 0 : frame_dt);
			break;
		}
		tui_frame(&t, frame_dt);
		wait--;
		if (o->dump_every > 0 && t.frame % o->dump_every == 0)
			dump(&t, out.fp, 1);
	}
	dump(&t, out.fp, o->dump_every > 0);
	tui_prompt_teardown();
	if (o->report && write_report(&t, o->report, ts.n, pos, &mark, &err))
		status = cvt_cli_fail(1, &err);
	/* as run says it (the largest use of the workbench's samples) */
	char belt[CVT_ERROR_MAX - 32];
	if (cvt_belt_over_text(t.belt_max, t.belt_max_t, cvt_belt_note_kind(cvt_sim_params(t.sim)), belt, sizeof belt)) {
		if (o->strict)
			status = cvt_cli_failf(1, "%s (--strict)", belt);
		else
			fprintf(stderr, "cvtbench: note: %s\n", belt);
	}
	tui_finish_recording(&t);
	if (cvt_outfile_commit(&out, &err))
		status = cvt_cli_fail(1, &err);
	tui_free(&t);
	free(ts.v);
	free(row_buf);
	row_buf = NULL;
	row_cap = 0;
	return status;
}
