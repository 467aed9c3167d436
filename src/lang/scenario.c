/*
 * Scenario files: loading (with includes), validation and playing
 * (scenario.h). The only I/O here is reading scenario files; nothing prints.
 */
#include "cvtbench/lang/scenario.h"
#include "cvtbench/lang/override.h"
#include "cvtbench/lang/searchpath.h"
#include "cvtbench/core/sim.h"
#include "cvtbench/core/grow.h"
#include "cvtbench/core/strbuf.h"
#include "cvtbench/core/model.h"
#include "cvtbench/core/components.h"
#include "cvtbench/core/numfmt.h"

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

/* ---- diagnostics ---- */

void cvt_diags_free(struct cvt_diags *d)
{
	free(d->v);
	memset(d, 0, sizeof *d);
}

/* The length of the valid UTF-8 sequence at s (1 to 4), or 0. */
static int utf8_len(const unsigned char *s)
{
	unsigned c = s[0];
	int n = c < 0x80 ? 1 : c >= 0xC2 && c <= 0xDF ? 2 : c >= 0xE0 && c <= 0xEF ? 3 :
		c >= 0xF0 && c <= 0xF4 ? 4 : 0;
	/* the second byte's range excludes overlong forms, surrogates and
	 * code points above U+10FFFF */
	unsigned lo = c == 0xE0 ? 0xA0 : c == 0xF0 ? 0x90 : 0x80;
	unsigned hi = c == 0xED ? 0x9F : c == 0xF4 ? 0x8F : 0xBF;
	for (int k = 1; k < n; k++) {
		unsigned b = s[k];
		if (k == 1 ? b < lo || b > hi : (b & 0xC0) != 0x80)
			return 0;
	}
	return n;
}

/*
 * A message quotes the file's own text (an unknown name, a bad value): bytes
 * that are not UTF-8, and control characters, are written \xHH so that a
 * terminal shows what the file holds and nothing else.
 */
static void escape_text(char *msg, size_t size)
{
	char out[CVT_ERROR_MAX];
	size_t o = 0;
	const unsigned char *p = (const unsigned char *)msg;
	while (*p && o + 5 < sizeof out) {
		int n = *p < 0x20 || *p == 0x7F ? 0 : utf8_len(p);
		if (n) {
			memcpy(out + o, p, (size_t)n);
			o += (size_t)n;
			p += n;
		} else {
			o += (size_t)snprintf(out + o, sizeof out - o, "\\x%02X", *p++);
		}
	}
	out[o] = '\0';
	snprintf(msg, size, "%s", out);
}

static void diag_add(struct cvt_diags *d, const char *file, int line, int col,
		     const char *fmt, ...) CVT_PRINTF(5, 6);
static void diag_add(struct cvt_diags *d, const char *file, int line, int col,
		     const char *fmt, ...)
{
	if (d->n >= CVT_DIAGS_MAX) {
		d->truncated = 1;
		return;
	}
	if (CVT_GROW(&d->v, &d->cap, d->n + 1)) {
		d->truncated = 1;
		return;
	}
	struct cvt_diag *g = &d->v[d->n++];
	g->file = file;
	g->line = line;
	g->col = col;
	va_list ap;
	va_start(ap, fmt);
	vsnprintf(g->msg, sizeof g->msg, fmt, ap);
	va_end(ap);
	escape_text(g->msg, sizeof g->msg);
}

size_t cvt_diag_format(const struct cvt_diag *g, char *buf, size_t size)
{
	int n;
	if (!g->file)
		n = snprintf(buf, size, "%s", g->msg);
	else if (g->line <= 0)
		n = snprintf(buf, size, "%s: error: %s", g->file, g->msg);
	else if (g->col <= 0)
		n = snprintf(buf, size, "%s:%d: error: %s", g->file, g->line, g->msg);
	else
		n = snprintf(buf, size, "%s:%d:%d: error: %s", g->file, g->line, g->col, g->msg);
	return n < 0 ? 0 : (size_t)n;
}

struct diag_key {
	size_t file_rank, seq;
	int line, col;
};

static int diag_key_cmp(const void *a, const void *b)
{
	const struct diag_key *x = a, *y = b;
	if (x->file_rank != y->file_rank)
		return x->file_rank < y->file_rank ? -1 : 1;
	if (x->line != y->line)
		return x->line < y->line ? -1 : 1;
	if (x->col != y->col)
		return x->col < y->col ? -1 : 1;
	return x->seq < y->seq ? -1 : x->seq > y->seq;
}

void cvt_diags_sort(struct cvt_diags *d)
{
	if (d->n < 2)
		return;
	struct diag_key *keys = malloc(d->n * sizeof *keys);
	struct cvt_diag *sorted = malloc(d->n * sizeof *sorted);
	if (!keys || !sorted) {
		free(keys);
		free(sorted);
		return;
	}
	for (size_t k = 0; k < d->n; k++) {
		size_t rank = k;
		for (size_t j = 0; j < k; j++) {
			if (d->v[j].file == d->v[k].file) {
				rank = keys[j].file_rank;
				break;
			}
		}
		keys[k] = (struct diag_key){ rank, k, d->v[k].line, d->v[k].col };
	}
	qsort(keys, d->n, sizeof *keys, diag_key_cmp);
	for (size_t k = 0; k < d->n; k++)
		sorted[k] = d->v[keys[k].seq];
	memcpy(d->v, sorted, d->n * sizeof *sorted);
	free(keys);
	free(sorted);
}

/* ---- loading ---- */

struct frame {
	dev_t dev;
	ino_t ino;
	const char *name;
};

struct loader {
	struct cvt_scenario *sc;
	struct cvt_diags *d;
	unsigned flags;
	struct frame stack[CVT_INCLUDE_DEPTH + 2];
	int depth;
	struct cvt_command *v;     /* expanded file order */
	size_t n, cap;
	size_t errors;             /* diags this load added */
};

static void lerr(struct loader *ld, const char *file, int line, int col,
		 const char *fmt, ...) CVT_PRINTF(5, 6);
static void lerr(struct loader *ld, const char *file, int line, int col, const char *fmt, ...)
{
	char msg[CVT_ERROR_MAX];
	va_list ap;
	va_start(ap, fmt);
	vsnprintf(msg, sizeof msg, fmt, ap);
	va_end(ap);
	diag_add(ld->d, file, line, col, "%s", msg);
	ld->errors++;
}

static const char *intern(struct cvt_scenario *sc, const char *name)
{
	for (size_t k = 0; k < sc->nfiles; k++)
		if (!strcmp(sc->files[k], name))
			return sc->files[k];
	char **files = realloc(sc->files, (sc->nfiles + 1) * sizeof *files);
	if (!files)
		return "?";
	sc->files = files;
	char *copy = strdup(name);
	if (!copy)
		return "?";
	sc->files[sc->nfiles++] = copy;
	return copy;
}

/* strerror, first letter lowercase (messages are lowercase). */
static const char *reason(int errnum, char *buf, size_t size)
{
	snprintf(buf, size, "%s", strerror(errnum));
	if (buf[0] >= 'A' && buf[0] <= 'Z' && !(buf[1] >= 'A' && buf[1] <= 'Z'))
		buf[0] = (char)(buf[0] - 'A' + 'a');
	return buf;
}

/* Folder part of a path ("" when none), into buf. */
static void dir_of(const char *path, char *buf, size_t size)
{
	const char *slash = strrchr(path, '/');
	if (!slash) {
		snprintf(buf, size, "%s", "");
		return;
	}
	size_t len = (size_t)(slash - path);
	if (len == 0)
		len = 1;  /* "/x" -> "/" */
	snprintf(buf, size, "%.*s", (int)len, path);
}

static int push_command(struct loader *ld, const struct cvt_command *c)
{
	if (CVT_GROW(&ld->v, &ld->cap, ld->n + 1))
		return -1;
	ld->v[ld->n++] = *c;
	return 0;
}

static void load_path(struct loader *ld, const char *path, const char *from_file,
		      int from_line, int from_col);
static void load_named(struct loader *ld, const char *name, const char *first,
		       const char *from_file, int from_line, int from_col);

static void load_text(struct loader *ld, const char *file, const char *dir,
		      const char *text, size_t len)
{
	int line = 0;
	size_t pos = 0;
	/* a UTF-8 byte-order mark (some editors write one) is not text; columns
	 * count from after it, as the editor shows them */
	if (len >= 3 && !memcmp(text, "\xEF\xBB\xBF", 3))
		pos = 3;
	while (pos < len) {
		line++;
		const char *start = text + pos;
		const char *nl = memchr(start, '\n', len - pos);
		size_t llen = nl ? (size_t)(nl - start) : len - pos;
		pos += llen + (nl != NULL);
		const char *nul = memchr(start, '\0', llen);
		if (nul) {
			lerr(ld, file, line, (int)(nul - start) + 1, "not a text file (NUL byte)");
			return;
		}
		size_t content = llen;
		if (content && start[content - 1] == '\r')
			content--;
		if (content > CVT_LINE_MAX) {
			lerr(ld, file, line, CVT_LINE_MAX + 1, "line is longer than %d bytes", CVT_LINE_MAX);
			continue;
		}
		struct cvt_command c;
		struct cvt_error err;
		int col = 1;
		int rc = cvt_command_parse(start, CVT_ORIGIN_FILE, &c, &col, &err);
		if (rc > 0)
			continue;
		if (rc < 0) {
			/* a failed end/t_end makes "beyond the end" checks meaningless */
			if (!strncmp(err.msg, "invalid value", 13) && strstr(err.msg, "for t_end"))
				ld->sc->end_broken = 1;
			if (strstr(err.msg, "t_end ="))
				ld->sc->end_broken = 1;
			lerr(ld, file, line, col, "%s", err.msg);
			if (ld->d->truncated)
				return;
			continue;
		}
		c.file = file;
		c.line = line;
		if (c.kind == CVT_CMD_INCLUDE) {
			char resolved[4096 + 1024];
			const char *p = c.argv[0];
			if (ld->flags & CVT_SCENARIO_NO_INCLUDE)
				lerr(ld, file, line, c.col, "'include' is not allowed here");
			else if (p[0] == '/' || !*dir)
				load_named(ld, p, p, file, line, c.arg_col);
			else if ((size_t)snprintf(resolved, sizeof resolved, "%s/%s", dir, p) >= sizeof resolved)
				lerr(ld, file, line, c.arg_col, "include path '%s' is too long", p);
			else
				load_named(ld, p, resolved, file, line, c.arg_col);
			cvt_command_clear(&c);
			continue;
		}
		if (push_command(ld, &c)) {
			lerr(ld, file, line, c.col, "out of memory");
			cvt_command_clear(&c);
			return;
		}
	}
}

/* Reads a whole stream; NULL with *why set on failure. */
static char *slurp(FILE *fp, size_t *len, const char **why, char *buf, size_t size)
{
	const size_t most = (size_t)CVT_SCENARIO_MAX_BYTES;
	size_t cap = 0, n = 0;
	char *text = NULL;
	for (;;) {
		if (n == most) {
			free(text);
			*why = "larger than 16 MiB";
			return NULL;
		}
		/* room for 4 KiB more and the terminating NUL */
		if (CVT_GROW(&text, &cap, n + 4096 + 1)) {
			free(text);
			*why = "out of memory";
			return NULL;
		}
		size_t room = cap - 1 - n;
		size_t got = fread(text + n, 1, room < most - n ? room : most - n, fp);
		n += got;
		if (got == 0) {
			if (ferror(fp)) {
				*why = reason(errno ? errno : EIO, buf, size);
				free(text);
				return NULL;
			}
			break;
		}
	}
	text[n] = '\0';
	*len = n;
	return text;
}

static int load_path_inner(struct loader *ld, const char *path, const char *from_file,
		      int from_line, int from_col)
{
	const char *verb = from_file ? "include" : "read";
	char rbuf[256], sbuf[CVT_ERROR_MAX / 2];
	const char *name = intern(ld->sc, path);
	if (ld->depth >= CVT_INCLUDE_DEPTH) {
		lerr(ld, from_file, from_line, from_col, "includes nested more than %d deep",
		     CVT_INCLUDE_DEPTH);
		return -1;
	}
	int is_stdin = !from_file && !strcmp(path, "-");
	FILE *fp;
	struct stat st;
	if (is_stdin) {
		name = intern(ld->sc, "<stdin>");
		fp = stdin;
		if (fstat(fileno(stdin), &st))
			memset(&st, 0, sizeof st);
	} else {
		if (stat(path, &st)) {
			lerr(ld, from_file, from_line, from_col, "cannot %s '%s': %s", verb,
			     cvt_search_shown(path, sbuf, sizeof sbuf), reason(errno, rbuf, sizeof rbuf));
			return -1;
		}
		if (!S_ISREG(st.st_mode)) {
			lerr(ld, from_file, from_line, from_col, "cannot %s '%s': not a regular file", verb,
			     cvt_search_shown(path, sbuf, sizeof sbuf));
			return -1;
		}
		for (int k = 0; k < ld->depth; k++) {
			if (ld->stack[k].dev == st.st_dev && ld->stack[k].ino == st.st_ino) {
				char chain[CVT_ERROR_MAX];
				struct cvt_strbuf b;
				cvt_strbuf_init_fixed(&b, chain, sizeof chain);
				for (int j = k; j < ld->depth; j++)
					cvt_strbuf_addf(&b, "'%s' -> ", ld->stack[j].name);
				lerr(ld, from_file, from_line, from_col, "include cycle: %s'%s'", chain, path);
				return -1;
			}
		}
		/* open without blocking (a FIFO swapped in after the stat would
		 * block a plain open forever), then check that what was opened is
		 * the regular file that was checked */
		int fd = open(path, O_RDONLY | O_NONBLOCK | O_NOCTTY | O_CLOEXEC);
		if (fd < 0) {
			lerr(ld, from_file, from_line, from_col, "cannot %s '%s': %s", verb,
			     cvt_search_shown(path, sbuf, sizeof sbuf), reason(errno, rbuf, sizeof rbuf));
			return -1;
		}
		struct stat fst;
		if (fstat(fd, &fst) || !S_ISREG(fst.st_mode) || fst.st_dev != st.st_dev ||
		    fst.st_ino != st.st_ino) {
			close(fd);
			lerr(ld, from_file, from_line, from_col, "cannot %s '%s': not a regular file", verb,
			     cvt_search_shown(path, sbuf, sizeof sbuf));
			return -1;
		}
		int fl = fcntl(fd, F_GETFL);
		if (fl < 0 || fcntl(fd, F_SETFL, fl & ~O_NONBLOCK) < 0 || !(fp = fdopen(fd, "rb"))) {
			int e = errno;
			close(fd);
			lerr(ld, from_file, from_line, from_col, "cannot %s '%s': %s", verb, path,
			     reason(e, rbuf, sizeof rbuf));
			return -1;
		}
	}
	size_t len = 0;
	const char *why = NULL;
	char *text = slurp(fp, &len, &why, rbuf, sizeof rbuf);
	if (!is_stdin)
		fclose(fp);
	if (!text) {
		lerr(ld, from_file, from_line, from_col, "cannot %s '%s': %s", verb,
		     is_stdin ? "-" : path, why);
		return -1;
	}
	char dir[4096];
	dir_of(is_stdin ? "" : path, dir, sizeof dir);
	ld->stack[ld->depth].dev = st.st_dev;
	ld->stack[ld->depth].ino = is_stdin ? 0 : st.st_ino;
	ld->stack[ld->depth].name = name;
	if (is_stdin)
		ld->stack[ld->depth].dev = (dev_t)-1;
	ld->depth++;
	load_text(ld, name, dir, text, len);
	ld->depth--;
	free(text);
	return 0;
}

static void load_path(struct loader *ld, const char *path, const char *from_file,
		      int from_line, int from_col)
{
	/* an include that could not be read may have held the `end` */
	if (load_path_inner(ld, path, from_file, from_line, from_col) && from_file)
		ld->sc->end_broken = 1;
}

/* `first` (name beside the including file, or as given) when it exists,
 * else name on the search path (searchpath.h); the error lists every folder
 * looked in, then a "did you mean"; long names are shortened so that the
 * reason is never cut. */
static void load_named(struct loader *ld, const char *name, const char *first,
		       const char *from_file, int from_line, int from_col)
{
	char path[4096 + 1024], searched[CVT_ERROR_MAX];
	int rc = cvt_search_resolve(name, first, path, sizeof path, NULL, 0);
	if (rc == 1) {
		char head[CVT_ERROR_MAX / 2], shown[CVT_ERROR_MAX / 8], also[CVT_ERROR_MAX / 8 + 8] = "";
		char hint[CVT_ERROR_MAX / 4], tail[CVT_ERROR_MAX / 4 + 24] = "";
		if (strcmp(name, first))
			snprintf(also, sizeof also, "'%s' ", cvt_search_shown(name, shown, sizeof shown));
		snprintf(head, sizeof head, "cannot %s '%s': no such file or directory, nor %son the search path",
			 from_file ? "include" : "read", cvt_search_shown(first, path, CVT_ERROR_MAX / 8), also);
		if (cvt_search_suggest(name, hint, sizeof hint))
			snprintf(tail, sizeof tail, "; did you mean %s?", hint);
		/* the folder list gets what is left, so it alone gives way */
		size_t room = CVT_ERROR_MAX - strlen(head) - strlen(tail) - 4;
		cvt_search_resolve(name, first, path, sizeof path, searched, room);
		lerr(ld, from_file, from_line, from_col, "%s (%s)%s", head, searched, tail);
		if (from_file)
			ld->sc->end_broken = 1;
		return;
	}
	load_path(ld, rc ? first : path, from_file, from_line, from_col);
}

struct order {
	double at;
	size_t idx;
};

static int order_cmp(const void *a, const void *b)
{
	const struct order *x = a, *y = b;
	if (x->at != y->at)
		return x->at < y->at ? -1 : 1;
	return x->idx < y->idx ? -1 : x->idx > y->idx;
}

/* Moves the loader's commands into sc in playing order. */
static int finish(struct loader *ld)
{
	struct cvt_scenario *sc = ld->sc;
	struct order *ord = ld->n ? malloc(ld->n * sizeof *ord) : NULL;
	struct cvt_command *cmds = ld->n ? malloc(ld->n * sizeof *cmds) : NULL;
	if (ld->n && (!ord || !cmds)) {
		free(ord);
		free(cmds);
		for (size_t k = 0; k < ld->n; k++)
			cvt_command_clear(&ld->v[k]);
		free(ld->v);
		lerr(ld, sc->name, 0, 0, "out of memory");
		return -1;
	}
	size_t m = 0;
	for (size_t k = 0; k < ld->n; k++)
		if (!ld->v[k].timed)
			cmds[m++] = ld->v[k];
	size_t nt = 0;
	for (size_t k = 0; k < ld->n; k++)
		if (ld->v[k].timed)
			ord[nt++] = (struct order){ ld->v[k].at, k };
	if (nt)
		qsort(ord, nt, sizeof *ord, order_cmp);
	for (size_t k = 0; k < nt; k++)
		cmds[m++] = ld->v[ord[k].idx];
	free(ord);
	free(ld->v);
	sc->cmds = cmds;
	sc->n = m;
	sc->n_start = 0;
	while (sc->n_start < m && (!cmds[sc->n_start].timed || cmds[sc->n_start].at == 0))
		sc->n_start++;
	return 0;
}

static int load_common(struct cvt_scenario *sc, const char *name, struct cvt_diags *d,
		       struct loader *ld, unsigned flags)
{
	memset(sc, 0, sizeof *sc);
	memset(ld, 0, sizeof *ld);
	ld->sc = sc;
	ld->d = d;
	ld->flags = flags;
	sc->name = strdup(!strcmp(name, "-") ? "<stdin>" : name);
	return sc->name ? 0 : -1;
}

int cvt_scenario_load_file(struct cvt_scenario *sc, const char *path, struct cvt_diags *d)
{
	struct loader ld;
	if (load_common(sc, path, d, &ld, 0)) {
		diag_add(d, NULL, 0, 0, "out of memory");
		return -1;
	}
	load_named(&ld, path, path, NULL, 0, 0);
	finish(&ld);
	return ld.errors ? -1 : 0;
}

int cvt_scenario_load_string(struct cvt_scenario *sc, const char *name, const char *text,
			     size_t len, const char *dir, unsigned flags, struct cvt_diags *d)
{
	struct loader ld;
	if (load_common(sc, name, d, &ld, flags)) {
		diag_add(d, NULL, 0, 0, "out of memory");
		return -1;
	}
	ld.stack[0].dev = (dev_t)-1;
	ld.stack[0].name = intern(sc, name);
	ld.depth = 1;
	load_text(&ld, ld.stack[0].name, dir ? dir : "", text, len);
	finish(&ld);
	return ld.errors ? -1 : 0;
}

void cvt_scenario_free(struct cvt_scenario *sc)
{
	for (size_t k = 0; k < sc->n; k++)
		cvt_command_clear(&sc->cmds[k]);
	free(sc->cmds);
	for (size_t k = 0; k < sc->nfiles; k++)
		free(sc->files[k]);
	free(sc->files);
	free(sc->name);
	memset(sc, 0, sizeof *sc);
}

/* ---- validation ---- */

static int is_param_command(const struct cvt_command *c)
{
	return c->kind == CVT_CMD_SET || c->kind == CVT_CMD_LOAD || c->kind == CVT_CMD_END ||
	       c->kind == CVT_CMD_ENGINE_CURVE || c->kind == CVT_CMD_ENGINE_DRAG ||
	       c->kind == CVT_CMD_RAMP_PROFILE || c->kind == CVT_CMD_FLY_RAMP || c->kind == CVT_CMD_HELIX_PROFILE;
}

static int is_front(const struct cvt_command *c)
{
	const struct cvt_command_info *info = cvt_command_info_of(c->kind);
	return info && (info->scope & CVT_SCOPE_FRONT);
}

static void cmd_diag(struct cvt_diags *d, const struct cvt_command *c, int col, const char *msg)
{
	diag_add(d, c->file, c->line, col > 0 ? col : c->col, "%s", msg);
}

/*
 * The ratio law's history, followed without integrating: the schedule's
 * i(t) and target depend on the commands and parameters alone, so every
 * conflict a run would meet at a command (a target left outside a range
 * narrowed later, a geometry change the current ratio cannot take) is
 * found here, with the command's position. Other laws (whose ratio is a
 * state) are checked when they run.
 */
struct shadow {
	int on;
	struct cvt_model m;
	double y[CVT_MAX_STATES];
};

static void shadow_start(struct shadow *sh, const struct cvt_params *p)
{
	sh->on = 0;
	if (!p)
		return;
	cvt_model_init(&sh->m, p);
	if (sh->m.law != &cvt_ratio_schedule)
		return;
	cvt_model_initial_state(&sh->m, sh->y);
	sh->on = 1;
}

/* The schedule as it is at t (past a kink the ratio holds its target). */
static void shadow_at(struct shadow *sh, double t)
{
	cvt_model_lock_modes(&sh->m, t, sh->y);
}

static int shadow_ratio(struct shadow *sh, const struct cvt_command *c, double t, struct cvt_error *err)
{
	int kind = cvt_command_ratio_kind(c);
	if (!sh->on || kind < 0)
		return 0;
	shadow_at(sh, t);
	return cvt_model_ratio_command(&sh->m, t, sh->y, (enum cvt_ratio_command)kind, c->value, err);
}

/* A parameter change from prev to next at the command's time, as the sim
 * takes it (cvt_sim_set). */
static int shadow_set(struct shadow *sh, const struct cvt_command *c, const struct cvt_params *prev,
		      const struct cvt_params *next, struct cvt_error *err)
{
	if (!sh->on || !c->param)
		return 0;
	shadow_at(sh, c->at);
	double v;
	if (cvt_command_resolve(c, prev, &v, err))
		return -1;
	char what[96];
	snprintf(what, sizeof what, "%s = %s", c->param->name, cvt_num(v).s);
	if (cvt_model_check_params(&sh->m, next, c->at, sh->y, 0, what, err))
		return -1;
	cvt_model_set_params(&sh->m, next, c->at, sh->y, 0);
	return 0;
}

int cvt_scenario_validate(const struct cvt_scenario *sc, const struct cvt_params *base,
			  const char *const *overrides, size_t noverrides,
			  struct cvt_params *initial, struct cvt_diags *d)
{
	return cvt_scenario_validate_flags(sc, base, overrides, noverrides, 0, initial, d);
}

/*
 * Who made the start's constraints fail. The start is the parameters
 * before the scenario (and --set) with each parameter's last setting
 * applied in the order of those settings; the blame goes to the setting
 * from which on the error is the one of the whole start (the last command,
 * or --set, that made it fail). The message names the other parameters
 * set on the way that it depends on: a number whose slight change either
 * way changes what validation says, a word whose undoing makes it pass. The engine curve
 * counts as one setting.
 */
struct setter {
	const struct cvt_param_info *pi;   /* NULL: a table */
	int table;                         /* enum cvt_points_kind, -1: a parameter */
	const struct cvt_command *c;       /* or */
	const char *override;
};

struct setters {
	struct setter v[256];
	size_t n;
	int overflow;
};

static void setter_add(struct setters *ss, const struct cvt_param_info *pi, int table,
		       const struct cvt_command *c, const char *override)
{
	for (size_t k = 0; k < ss->n; k++)
		if (ss->v[k].pi == pi && ss->v[k].table == table) { /* the last setter of each, in setting order */
			memmove(&ss->v[k], &ss->v[k + 1], (ss->n - k - 1) * sizeof ss->v[0]);
			ss->n--;
			break;
		}
	if (ss->n == sizeof ss->v / sizeof ss->v[0]) {
		ss->overflow = 1;
		return;
	}
	ss->v[ss->n++] = (struct setter){ pi, table, c, override };
}

/* q's value of a setter's parameter or table from src */
static void copy_param(struct cvt_params *q, const struct cvt_params *src, const struct setter *s)
{
	if (!s->pi) {
		cvt_params_copy_points(q, src, (enum cvt_points_kind)s->table);
		return;
	}
	struct cvt_error ignored;
	(void)cvt_param_set(q, s->pi, cvt_param_get(src, s->pi), &ignored);
}

/* Whether validation of q says msg. */
static int says(const struct cvt_params *q, const char *msg)
{
	struct cvt_error why;
	return cvt_params_validate(q, &why) && !strcmp(why.msg, msg);
}

static int depends(const struct cvt_params *p, const struct cvt_params *prior, const struct setter *s,
		   const char *msg)
{
	struct cvt_params q = *p;
	struct cvt_error why, ignored;
	if (!s->pi)
		return 0;
	if (s->pi->kind == CVT_PARAM_WORD) {
		copy_param(&q, prior, s);
		return !cvt_params_validate(&q, &why);
	}
	/* a change either way: a parameter that only crosses into another
	 * constraint on one side (ratio_min at ratio0) is not this one's */
	double v = cvt_param_get(p, s->pi);
	for (int side = -1; side <= 1; side += 2) {
		q = *p;
		if (cvt_param_set(&q, s->pi, v == 0 ? side * 1e-9 : v * (1 + side * 1e-5), &ignored) ||
		    says(&q, msg))
			return 0;
	}
	return 1;
}

static void where(const struct setter *s, char *buf, size_t size)
{
	const char *name = s->pi ? s->pi->name : cvt_points_info((enum cvt_points_kind)s->table)->command;
	if (s->override)
		snprintf(buf, size, "%s (--set %s)", name, s->override);
	else
		snprintf(buf, size, "%s (%s:%d)", name, s->c->file ? s->c->file : "?", s->c->line);
}

/* Adds the start's constraint error msg to d at its culprit; 0 when no
 * setting made it (the caller falls back). */
static int blame(struct cvt_diags *d, const struct setters *ss, const struct cvt_params *p,
		 const struct cvt_params *prior, const char *msg)
{
	if (ss->overflow || !ss->n)
		return 0;
	/* from the end back: the earliest setting after which it always fails so */
	size_t culprit = ss->n;
	for (size_t k = ss->n; k-- > 0;) {
		struct cvt_params q = *prior;
		for (size_t j = 0; j <= k; j++)
			copy_param(&q, p, &ss->v[j]);
		if (!says(&q, msg))
			break;
		culprit = k;
	}
	if (culprit == ss->n)
		return 0;
	/* the prefix before the culprit did not say msg: the culprit did it */
	{
		struct cvt_params q = *prior;
		for (size_t j = 0; j < culprit; j++)
			copy_param(&q, p, &ss->v[j]);
		if (says(&q, msg))
			return 0; /* it held before any setting */
	}
	char text[CVT_ERROR_MAX];
	size_t used = (size_t)snprintf(text, sizeof text, "%s", msg);
	int first = 1;
	for (size_t k = 0; k < ss->n && used < sizeof text; k++) {
		if (k == culprit || !depends(p, prior, &ss->v[k], msg))
			continue;
		char w[256];
		where(&ss->v[k], w, sizeof w);
		used += (size_t)snprintf(text + used, sizeof text - used, "%s%s", first ? " (with " : ", ", w);
		first = 0;
	}
	if (!first && used < sizeof text)
		snprintf(text + used, sizeof text - used, ")");
	const struct setter *b = &ss->v[culprit];
	if (b->override)
		diag_add(d, NULL, 0, 0, "--set %s: %s", b->override, text);
	else
		cmd_diag(d, b->c, b->c->arg_col, text);
	return 1;
}

int cvt_scenario_validate_flags(const struct cvt_scenario *sc, const struct cvt_params *base,
				const char *const *overrides, size_t noverrides, unsigned flags,
				struct cvt_params *initial, struct cvt_diags *d)
{
	size_t before = d->n + (size_t)d->truncated;
	struct cvt_params p;
	struct cvt_error err;
	if (base)
		p = *base;
	else
		cvt_params_default(&p);
	struct cvt_exec ex = { .params = &p, .params_partial = 1 };
	const struct cvt_command *last_cross = NULL;
	const struct cvt_params prior = p;
	struct setters ss;
	ss.n = 0;
	ss.overflow = 0;
	size_t k;
	/* the time-0 block: ranges as each applies, constraints at its end */
	for (k = 0; k < sc->n_start; k++) {
		const struct cvt_command *c = &sc->cmds[k];
		if (!is_param_command(c))
			continue;
		struct cvt_command now = *c;
		now.timed = 0;
		if (cvt_command_exec(&ex, &now, &err))
			cmd_diag(d, c, c->arg_col, err.msg);
		else {
			if (c->param && (c->param->flags & CVT_PARAM_CROSS))
				last_cross = c;
			int table = c->param ? -1 : cvt_points_kind_of(cvt_command_info_of(c->kind)->name);
			if (c->param || table >= 0)
				setter_add(&ss, c->param, table, c, NULL);
		}
	}
	for (size_t j = 0; j < noverrides; j++) {
		if (cvt_override_apply(&p, overrides[j], &err)) {
			diag_add(d, NULL, 0, 0, "--set %s: %s", overrides[j], err.msg);
			continue;
		}
		const char *eq = strchr(overrides[j], '=');
		char name[64];
		snprintf(name, sizeof name, "%.*s", eq ? (int)(eq - overrides[j]) : 0, overrides[j]);
		const struct cvt_param_info *pi = cvt_param_find(name);
		if (pi)
			setter_add(&ss, pi, -1, NULL, overrides[j]);
	}
	int start_ok = 1;
	if (cvt_params_validate(&p, &err)) {
		start_ok = 0;
		if (flags & CVT_VALIDATE_NO_START_CROSS)
			/* the sweep's points check them */;
		else if (blame(d, &ss, &p, &prior, err.msg))
			/* at the line that made it fail */;
		else if (last_cross)
			cmd_diag(d, last_cross, last_cross->arg_col, err.msg);
		else
			diag_add(d, sc->name, 0, 0, "%s", err.msg);
	}
	if (initial)
		*initial = p;
	struct shadow sh;
	shadow_start(&sh, start_ok ? &p : NULL);
	/* what the start's ratio law refuses, wherever it is asked for: here,
	 * as bad input before anything runs (a rate nothing would use is a
	 * mistake, not a no-op) */
	for (size_t j = 0; j < noverrides; j++) {
		const char *eq = strchr(overrides[j], '=');
		char name[64];
		snprintf(name, sizeof name, "%.*s", eq ? (int)(eq - overrides[j]) : 0, overrides[j]);
		if (cvt_forces_refuses(&p, -1, cvt_param_find(name), &err))
			diag_add(d, NULL, 0, 0, "--set %s: %s", overrides[j], err.msg);
	}
	for (k = 0; k < sc->n_start; k++) {
		const struct cvt_command *c = &sc->cmds[k];
		if (cvt_forces_refuses(&p, cvt_command_ratio_kind(c), is_param_command(c) ? c->param : NULL, &err)) {
			cmd_diag(d, c, cvt_command_ratio_kind(c) >= 0 ? c->col : c->arg_col, err.msg);
			continue;
		}
		if (c->kind == CVT_CMD_RATIO && start_ok &&
		    cvt_command_check_ratio(c->value, &p, &err))
			cmd_diag(d, c, c->arg_col, err.msg);
		else if (shadow_ratio(&sh, c, 0, &err))
			cmd_diag(d, c, c->arg_col, err.msg);
	}
	/* the timed commands, in time order, against what they will meet */
	ex.params_partial = !start_ok;
	ex.running = 1;
	for (; k < sc->n; k++) {
		const struct cvt_command *c = &sc->cmds[k];
		if (c->at > p.t_end && !sc->end_broken) {
			char msg[CVT_ERROR_MAX];
			snprintf(msg, sizeof msg, "time %s is after the end of the run (t_end = %s s)",
				 cvt_num(c->at).s, cvt_num(p.t_end).s);
			cmd_diag(d, c, c->time_col, msg);
			continue;
		}
		if (is_front(c))
			continue;
		struct cvt_command now = *c;
		now.timed = 0;
		struct cvt_params prev = p;
		/* the sim refuses these (cvt_sim_set_params): here they are bad
		 * input, with the command's position, before anything runs */
		if (cvt_forces_refuses(&p, cvt_command_ratio_kind(c), is_param_command(c) ? c->param : NULL, &err) ||
		    cvt_command_exec(&ex, &now, &err) ||
		    (c->at > 0 && cvt_params_check_started(&prev, &p, NULL, &err)) ||
		    (is_param_command(c) ? shadow_set(&sh, c, &prev, &p, &err) : shadow_ratio(&sh, c, c->at, &err))) {
			cmd_diag(d, c, c->arg_col, err.msg);
			p = prev; /* refused: the run goes on without it */
		}
	}
	return d->n + (size_t)d->truncated > before ? -1 : 0;
}

/* ---- player ---- */

static int run_one(struct cvt_player *pl, const struct cvt_command *c, struct cvt_error *err)
{
	struct cvt_command now = *c;
	now.timed = 0;
	if (cvt_command_exec(&pl->ex, &now, err)) {
		if (c->file)
			cvt_error_prefix(err, "%s:%d:%d: error", c->file, c->line, c->col);
		return -1;
	}
	return 0;
}

int cvt_player_start(struct cvt_player *pl, const struct cvt_scenario *sc, struct cvt_sim *sim,
		     const struct cvt_command_ops *ops, void *ctx, struct cvt_error *err)
{
	memset(pl, 0, sizeof *pl);
	pl->sc = sc;
	pl->ex.sim = sim;
	pl->ex.ops = ops;
	pl->ex.ctx = ctx;
	int rc = 0;
	for (pl->next = 0; pl->next < sc->n_start; pl->next++) {
		const struct cvt_command *c = &sc->cmds[pl->next];
		if (is_param_command(c))
			continue;
		if (is_front(c) && !ops)
			continue;
		if (run_one(pl, c, err))
			rc = -1;
	}
	cvt_sim_set_next_stop(sim, cvt_player_next_time(pl));
	return rc;
}

double cvt_player_next_time(const struct cvt_player *pl)
{
	if (pl->next >= pl->sc->n)
		return INFINITY;
	return pl->sc->cmds[pl->next].at;
}

int cvt_player_apply_due(struct cvt_player *pl, struct cvt_error *err)
{
	int rc = 0;
	double now = cvt_sim_time(pl->ex.sim);
	while (pl->next < pl->sc->n && pl->sc->cmds[pl->next].at <= now) {
		const struct cvt_command *c = &pl->sc->cmds[pl->next++];
		if (is_front(c) && !pl->ex.ops)
			continue;
		if (run_one(pl, c, rc ? NULL : err))
			rc = -1;
	}
	cvt_sim_set_next_stop(pl->ex.sim, cvt_player_next_time(pl));
	return rc;
}

/* Whether every command due at tc changes nothing (each a parameter
 * command whose value is already in force, in turn): then the run need not
 * stop at tc for them, and a run with them takes the steps of one without. */
static int due_noop(const struct cvt_player *pl, double tc)
{
	struct cvt_params p = *cvt_sim_params(pl->ex.sim);
	for (size_t k = pl->next; k < pl->sc->n && pl->sc->cmds[k].at <= tc; k++) {
		const struct cvt_command *c = &pl->sc->cmds[k];
		if (is_front(c) && !pl->ex.ops)
			continue;
		if (!cvt_command_is_noop(c, &p))
			return 0;
	}
	return 1;
}

int cvt_player_params_at(const struct cvt_player *pl, double t, struct cvt_params *p)
{
	for (size_t k = pl->next; k < pl->sc->n && pl->sc->cmds[k].at <= t; k++) {
		const struct cvt_command *c = &pl->sc->cmds[k];
		if (is_front(c))
			continue;
		double v;
		struct cvt_error ignored;
		if (c->kind == CVT_CMD_ENGINE_CURVE || !is_param_command(c) || !c->param ||
		    cvt_command_resolve(c, p, &v, &ignored) || cvt_param_set(p, c->param, v, &ignored))
			return -1;
	}
	return 0;
}

int cvt_player_advance(struct cvt_player *pl, double t, int stop_exactly, struct cvt_error *err)
{
	struct cvt_sim *sim = pl->ex.sim;
	int rc = 0;
	while (cvt_player_next_time(pl) <= t) {
		double tc = cvt_player_next_time(pl);
		if (tc > cvt_sim_time(sim) && cvt_sim_advance(sim, tc, !due_noop(pl, tc), err))
			return -1;
		if (cvt_player_apply_due(pl, rc ? NULL : err))
			rc = -1;
	}
	if (t > cvt_sim_time(sim) && cvt_sim_advance(sim, t, stop_exactly, err))
		return -1;
	return rc;
}

int cvt_player_run(struct cvt_player *pl, struct cvt_error *err)
{
	if (cvt_player_advance(pl, cvt_sim_params(pl->ex.sim)->t_end, 1, err))
		return -1;
	cvt_sim_flush(pl->ex.sim);
	return 0;
}
