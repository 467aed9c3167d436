/* The scenario search path (searchpath.h). */
#include "cvtbench/lang/searchpath.h"
#include "cvtbench/core/grow.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <dirent.h>
#include <unistd.h>
#include <sys/stat.h>

#ifndef CVT_DATADIR
#define CVT_DATADIR "/usr/local/share/cvtbench/scenarios"
#endif

/* ---- notes ---- */

static void (*note_hook)(const char *msg);

void cvt_search_set_note_hook(void (*hook)(const char *msg))
{
	note_hook = hook;
}

/* Each note once per process: a lookup runs per scenario and per include. */
static void note(const char *fmt, const char *path, const char *why)
{
	static unsigned long seen[64];
	static size_t nseen;
	if (!note_hook)
		return;
	unsigned long h = 5381;
	for (const char *s = path; *s; s++)
		h = h * 33 + (unsigned char)*s;
	for (size_t k = 0; k < nseen; k++)
		if (seen[k] == h)
			return;
	if (nseen < sizeof seen / sizeof seen[0])
		seen[nseen++] = h;
	char shown[160], msg[400];
	snprintf(msg, sizeof msg, fmt, cvt_search_shown(path, shown, sizeof shown), why);
	note_hook(msg);
}

const char *cvt_search_shown(const char *path, char *buf, size_t size)
{
	size_t len = strlen(path);
	if (len < size || size < 8) {
		snprintf(buf, size, "%s", path);
		return buf;
	}
	/* the tail names the file, so it gets the larger part */
	size_t head = (size - 4) / 3, tail = size - 4 - head;
	snprintf(buf, size, "%.*s...%s", (int)head, path, path + len - tail);
	return buf;
}

/* ---- building the path ---- */

/* "d1", "./d1", "d1/" and "d1//./" are one folder: runs of '/' become one,
 * "." components go, a trailing '/' goes (not the root's). ".." stays:
 * through a symbolic link it is not the textual parent. */
static char *normalise(const char *path, size_t len, const char *suffix)
{
	size_t slen = strlen(suffix), total = len + slen + 2;
	char *in = malloc(total), *out = malloc(total);
	if (!in || !out) {
		free(in);
		free(out);
		return NULL;
	}
	snprintf(in, total, "%.*s%s", (int)len, path, suffix);
	size_t o = 0;
	const char *s = in;
	if (*s == '/')
		out[o++] = '/';
	while (*s) {
		while (*s == '/')
			s++;
		size_t n = strcspn(s, "/");
		if (n == 0)
			break;
		if (!(n == 1 && s[0] == '.')) {
			if (o && out[o - 1] != '/')
				out[o++] = '/';
			memcpy(out + o, s, n);
			o += n;
		}
		s += n;
	}
	if (o == 0)
		out[o++] = '.';
	out[o] = '\0';
	free(in);
	return out;
}

static int add_dir(struct cvt_search_path *sp, const char *path, size_t len,
		   const char *suffix, const char *origin)
{
	if (len == 0 || sp->n == CVT_SEARCH_MAX_DIRS)
		return 0;
	char *full = normalise(path, len, suffix);
	if (!full)
		return -1;
	struct cvt_search_dir d = { full, origin, 0, 0, 0, 0 };
	struct stat st;
	if (stat(full, &st) == 0) {
		d.dev = st.st_dev;
		d.ino = st.st_ino;
		d.statted = 1;
		if (!S_ISDIR(st.st_mode))
			d.err = ENOTDIR;
		else if (access(full, R_OK | X_OK))
			d.err = errno;
	} else if (errno != ENOENT) {
		/* a missing folder is normal; a loop or a file in its place is not */
		d.err = errno;
	}
	/* the same folder by another name (a symbolic link, an absolute
	 * spelling) is searched once too */
	for (size_t k = 0; k < sp->n; k++) {
		const struct cvt_search_dir *o = &sp->dirs[k];
		if (!strcmp(o->path, full) || (d.statted && o->statted && o->dev == d.dev && o->ino == d.ino)) {
			free(full);
			return 0;
		}
	}
	sp->dirs[sp->n++] = d;
	return 0;
}

/* Each entry of a colon-separated list; XDG lists take absolute ones only. */
static int add_list(struct cvt_search_path *sp, const char *list, const char *suffix,
		    const char *origin, int absolute_only)
{
	int rc = 0;
	while (*list) {
		const char *colon = strchr(list, ':');
		size_t len = colon ? (size_t)(colon - list) : strlen(list);
		if (len && (!absolute_only || list[0] == '/'))
			rc |= add_dir(sp, list, len, suffix, origin);
		list += len + (colon != NULL);
	}
	return rc;
}

static int is_dir(const char *path)
{
	struct stat st;
	return stat(path, &st) == 0 && S_ISDIR(st.st_mode);
}

static int is_file(const char *path)
{
	struct stat st;
	return stat(path, &st) == 0 && S_ISREG(st.st_mode);
}

/* The checkout the working folder is in: the nearest folder, going up,
 * that holds scenarios/ and man/cvtbench-scenario.5 (a git clone or a
 * source tarball). */
static int add_checkout(struct cvt_search_path *sp)
{
	char dir[4096], probe[4096 + 64];
	if (!getcwd(dir, sizeof dir - 32))
		return 0;
	for (int up = 0; up < 64; up++) {
		snprintf(probe, sizeof probe, "%s/man/cvtbench-scenario.5", dir);
		if (is_file(probe)) {
			snprintf(probe, sizeof probe, "%s/scenarios", dir);
			if (is_dir(probe))
				return add_dir(sp, probe, strlen(probe), "", "checkout");
		}
		char *slash = strrchr(dir, '/');
		if (!slash || slash == dir)
			return 0;
		*slash = '\0';
	}
	return 0;
}

int cvt_search_path_init(struct cvt_search_path *sp)
{
	memset(sp, 0, sizeof *sp);
	int rc = 0;
	const char *env = getenv("CVTBENCH_PATH");
	if (env)
		rc |= add_list(sp, env, "", "CVTBENCH_PATH", 0);
	rc |= add_checkout(sp);
	env = getenv("XDG_DATA_HOME");
	if (env && env[0] == '/') {
		rc |= add_dir(sp, env, strlen(env), "/cvtbench/scenarios", "XDG_DATA_HOME");
	} else {
		const char *home = getenv("HOME");
		if (home && home[0] == '/')
			rc |= add_dir(sp, home, strlen(home), "/.local/share/cvtbench/scenarios",
				      "XDG_DATA_HOME");
	}
	env = getenv("XDG_DATA_DIRS");
	if (!env || !*env)
		env = "/usr/local/share:/usr/share";
	rc |= add_list(sp, env, "/cvtbench/scenarios", "XDG_DATA_DIRS", 1);
	rc |= add_dir(sp, CVT_DATADIR, strlen(CVT_DATADIR), "", "prefix");
	return rc ? -1 : 0;
}

void cvt_search_path_free(struct cvt_search_path *sp)
{
	for (size_t k = 0; k < sp->n; k++)
		free(sp->dirs[k].path);
	memset(sp, 0, sizeof *sp);
}

int cvt_search_name_searchable(const char *name)
{
	return name[0] && name[0] != '/' && strcmp(name, "-") && strncmp(name, "./", 2) &&
	       strncmp(name, "../", 3) && strcmp(name, ".") && strcmp(name, "..");
}

static int exists(const char *path)
{
	struct stat st;
	return stat(path, &st) == 0 || (errno != ENOENT && errno != ENOTDIR);
}

/* The folder cannot be searched: say so once, and go on to the next. */
static int usable(const struct cvt_search_dir *d)
{
	if (!d->err)
		return 1;
	char why[160];
	snprintf(why, sizeof why, "%s", d->err == ENOTDIR ? "not a folder" : strerror(d->err));
	if (why[0] >= 'A' && why[0] <= 'Z' && why[1] >= 'a' && why[1] <= 'z')
		why[0] = (char)(why[0] - 'A' + 'a');
	note("search path: skipped '%s': %s", d->path, why);
	return 0;
}

/* Appends "FOLDER" (", FOLDER" after the first) when the rest, with room for
 * ", ... N more", still fits; otherwise counts it in *more. */
static void append(char *buf, size_t size, const char *text, size_t *more)
{
	size_t used = strlen(buf), len = strlen(text);
	if (*more || used + 2 + len + 24 >= size) {
		(*more)++;
		return;
	}
	snprintf(buf + used, size - used, "%s%s", used ? ", " : "", text);
}

int cvt_search_resolve(const char *name, const char *first, char *out, size_t size,
		       char *searched, size_t ssize)
{
	if (strlen(first) >= size)
		return -1;
	snprintf(out, size, "%s", first);
	if (!cvt_search_name_searchable(name) || exists(first))
		return 0;
	if (searched && ssize)
		searched[0] = '\0';
	struct cvt_search_path sp;
	cvt_search_path_init(&sp);
	int rc = 1;
	size_t more = 0;
	for (size_t k = 0; k < sp.n && rc == 1; k++) {
		if (!usable(&sp.dirs[k]))
			continue;
		char path[4096];
		int n = snprintf(path, sizeof path, "%s/%s", sp.dirs[k].path, name);
		if (n < 0 || (size_t)n >= sizeof path)
			continue;
		if (exists(path)) {
			rc = (size_t)n < size ? 0 : -1;
			if (rc == 0)
				snprintf(out, size, "%s", path);
		} else if (searched && ssize) {
			append(searched, ssize, sp.dirs[k].path, &more);
		}
	}
	if (rc == 1 && more && searched && ssize) {
		size_t used = strlen(searched);
		snprintf(searched + used, ssize - used, "%s... %zu more (cvtbench scenarios --path)",
			 used ? ", " : "", more);
	}
	cvt_search_path_free(&sp);
	return rc;
}

/* ---- listing ---- */

struct entry_list {
	struct cvt_search_entry *v;
	size_t n, cap;
	int failed;
};

static void push_entry(struct entry_list *l, const char *name, size_t dir)
{
	if (CVT_GROW(&l->v, &l->cap, l->n + 1)) {
		l->failed = 1;
		return;
	}
	char *copy = strdup(name);
	if (!copy) {
		l->failed = 1;
		return;
	}
	l->v[l->n++] = (struct cvt_search_entry){ copy, dir, 0 };
}

static int has_scn_suffix(const char *name)
{
	size_t len = strlen(name);
	return len > 4 && !strcmp(name + len - 4, ".scn");
}

#define WALK_DEPTH 8

struct walk_chain {
	dev_t dev[WALK_DEPTH + 1];
	ino_t ino[WALK_DEPTH + 1];
};

/* Walks root/rel; rel is "" at the top. A sub-folder that leads back to one
 * it is in (a symbolic-link loop) is skipped with a note; depth bounds the rest. */
static void walk(struct entry_list *l, const char *root, const char *rel, size_t dir, int depth,
		 struct walk_chain *chain)
{
	char path[4096];
	if ((size_t)snprintf(path, sizeof path, "%s%s%s", root, *rel ? "/" : "", rel) >= sizeof path)
		return;
	DIR *dp = opendir(path);
	if (!dp) {
		if (*rel) {
			char why[160];
			snprintf(why, sizeof why, "%s", strerror(errno));
			if (why[0] >= 'A' && why[0] <= 'Z' && why[1] >= 'a' && why[1] <= 'z')
				why[0] = (char)(why[0] - 'A' + 'a');
			note("search path: skipped '%s': %s", path, why);
		}
		return;
	}
	struct dirent *de;
	while ((de = readdir(dp))) {
		if (de->d_name[0] == '.')
			continue;
		char sub[4096], full[4096];
		if ((size_t)snprintf(sub, sizeof sub, "%s%s%s", rel, *rel ? "/" : "", de->d_name) >= sizeof sub ||
		    (size_t)snprintf(full, sizeof full, "%s/%s", root, sub) >= sizeof full)
			continue;
		struct stat st;
		if (stat(full, &st)) {
			if (errno == ELOOP)
				note("search path: skipped '%s': %s", full, "too many levels of symbolic links");
			continue;
		}
		if (S_ISDIR(st.st_mode) && depth < WALK_DEPTH) {
			int loop = 0;
			for (int k = 0; k <= depth; k++)
				loop |= chain->dev[k] == st.st_dev && chain->ino[k] == st.st_ino;
			if (loop) {
				note("search path: skipped '%s': %s", full, "a folder loop (it leads back to a folder it is in)");
				continue;
			}
			chain->dev[depth + 1] = st.st_dev;
			chain->ino[depth + 1] = st.st_ino;
			walk(l, root, sub, dir, depth + 1, chain);
		} else if (S_ISREG(st.st_mode) && has_scn_suffix(de->d_name)) {
			push_entry(l, sub, dir);
		}
	}
	closedir(dp);
}

static int entry_cmp(const void *a, const void *b)
{
	const struct cvt_search_entry *x = a, *y = b;
	if (x->dir != y->dir)
		return x->dir < y->dir ? -1 : 1;
	return strcmp(x->name, y->name);
}

int cvt_search_path_list(const struct cvt_search_path *sp, struct cvt_search_entry **entries,
			 size_t *n)
{
	struct entry_list l = { 0 };
	for (size_t k = 0; k < sp->n; k++) {
		if (!usable(&sp->dirs[k]) || !sp->dirs[k].statted)
			continue;
		struct walk_chain chain;
		chain.dev[0] = sp->dirs[k].dev;
		chain.ino[0] = sp->dirs[k].ino;
		walk(&l, sp->dirs[k].path, "", k, 0, &chain);
	}
	if (l.n)
		qsort(l.v, l.n, sizeof *l.v, entry_cmp);
	for (size_t k = 0; k < l.n; k++)
		for (size_t j = 0; j < k && !l.v[k].hidden; j++)
			if (l.v[j].dir != l.v[k].dir && !strcmp(l.v[j].name, l.v[k].name))
				l.v[k].hidden = 1;
	*entries = l.v;
	*n = l.n;
	return l.failed ? -1 : 0;
}

void cvt_search_entries_free(struct cvt_search_entry *entries, size_t n)
{
	for (size_t k = 0; k < n; k++)
		free(entries[k].name);
	free(entries);
}

/* ---- did you mean ---- */

static const char *base_of(const char *name)
{
	const char *s = strrchr(name, '/');
	return s ? s + 1 : name;
}

/* Edit distance, bounded: anything over `limit` is limit + 1. */
static size_t distance(const char *a, const char *b, size_t limit)
{
	size_t la = strlen(a), lb = strlen(b);
	if (la > 128 || lb > 128 || (la > lb ? la - lb : lb - la) > limit)
		return limit + 1;
	size_t row[129];
	for (size_t j = 0; j <= lb; j++)
		row[j] = j;
	for (size_t i = 1; i <= la; i++) {
		size_t diag = row[0];
		row[0] = i;
		for (size_t j = 1; j <= lb; j++) {
			size_t up = row[j];
			size_t best = diag + (a[i - 1] != b[j - 1]);
			if (up + 1 < best)
				best = up + 1;
			if (row[j - 1] + 1 < best)
				best = row[j - 1] + 1;
			row[j] = best;
			diag = up;
		}
	}
	return row[lb] > limit ? limit + 1 : row[lb];
}

/* How near entry is to what was asked: 0 the same file name in another
 * sub-folder (or without its ".scn"), 1-2 a slip of the keys, 3 none. */
static size_t nearness(const char *want, const char *entry)
{
	char withscn[4096];
	snprintf(withscn, sizeof withscn, "%s%s", want, has_scn_suffix(want) ? "" : ".scn");
	if (!strcmp(base_of(withscn), base_of(entry)))
		return 0;
	size_t d = distance(withscn, entry, 2), e = distance(base_of(withscn), base_of(entry), 2);
	size_t m = d < e ? d : e;
	return m <= 2 ? m : 3;
}

int cvt_search_suggest(const char *name, char *buf, size_t size)
{
	buf[0] = '\0';
	if (!cvt_search_name_searchable(name))
		return 0;
	struct cvt_search_path sp;
	struct cvt_search_entry *e = NULL;
	size_t n = 0, found = 0;
	if (cvt_search_path_init(&sp) == 0 && cvt_search_path_list(&sp, &e, &n) == 0) {
		for (size_t want = 0; want < 3 && !found; want++) {
			for (size_t k = 0; k < n && found < 3; k++) {
				if (e[k].hidden || nearness(name, e[k].name) != want || !strcmp(e[k].name, name))
					continue;
				size_t used = strlen(buf), len = strlen(e[k].name);
				if (used + len + 8 >= size)
					break;
				snprintf(buf + used, size - used, "%s'%s'", found ? " or " : "", e[k].name);
				found++;
			}
		}
	}
	cvt_search_entries_free(e, n);
	cvt_search_path_free(&sp);
	return (int)found;
}
