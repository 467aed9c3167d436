/*
 * Scenario files: loading, with includes and the search path (scenario.h;
 * validation is scenario_check.c, playing player.c). The only I/O here is
 * reading scenario files; nothing prints.
 */
#include "scenario_impl.h"
#include "cvtbench/lang/searchpath.h"
#include "cvtbench/core/grow.h"
#include "cvtbench/core/strbuf.h"

#include <errno.h>
#include <fcntl.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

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
	cvt_diag_add(ld->d, file, line, col, "%s", msg);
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
		cvt_diag_add(d, NULL, 0, 0, "out of memory");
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
		cvt_diag_add(d, NULL, 0, 0, "out of memory");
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
