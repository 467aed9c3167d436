/* The scenario search path (searchpath.h). */
#include "cvtbench/lang/searchpath.h"
#include "cvtbench/core/grow.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <dirent.h>
#include <sys/stat.h>

#ifndef CVT_DATADIR
#define CVT_DATADIR "/usr/local/share/cvtbench/scenarios"
#endif

static int add_dir(struct cvt_search_path *sp, const char *path, size_t len,
		   const char *suffix, const char *origin)
{
	if (len == 0 || sp->n == CVT_SEARCH_MAX_DIRS)
		return 0;
	size_t total = len + strlen(suffix) + 1;
	char *full = malloc(total);
	if (!full)
		return -1;
	snprintf(full, total, "%.*s%s", (int)len, path, suffix);
	for (size_t k = 0; k < sp->n; k++) {
		if (!strcmp(sp->dirs[k].path, full)) {
			free(full);
			return 0;
		}
	}
	sp->dirs[sp->n++] = (struct cvt_search_dir){ full, origin };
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

int cvt_search_path_init(struct cvt_search_path *sp)
{
	memset(sp, 0, sizeof *sp);
	int rc = 0;
	const char *env = getenv("CVTBENCH_PATH");
	if (env)
		rc |= add_list(sp, env, "", "CVTBENCH_PATH", 0);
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

/* Appends ", text" (or "text" first) to buf, keeping it terminated. */
static void append(char *buf, size_t size, const char *text, size_t len)
{
	size_t used = strlen(buf);
	if (used + 1 >= size)
		return;
	snprintf(buf + used, size - used, "%s%.*s", used ? ", " : "", (int)len, text);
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
	for (size_t k = 0; k < sp.n && rc == 1; k++) {
		char path[4096];
		int n = snprintf(path, sizeof path, "%s/%s", sp.dirs[k].path, name);
		if (n < 0 || (size_t)n >= sizeof path)
			continue;
		if (exists(path)) {
			rc = (size_t)n < size ? 0 : -1;
			if (rc == 0)
				snprintf(out, size, "%s", path);
		} else if (searched && ssize) {
			append(searched, ssize, sp.dirs[k].path, strlen(sp.dirs[k].path));
		}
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

/* Walks root/rel; rel is "" at the top. Depth bounds symbolic-link loops. */
static void walk(struct entry_list *l, const char *root, const char *rel, size_t dir, int depth)
{
	char path[4096];
	if ((size_t)snprintf(path, sizeof path, "%s%s%s", root, *rel ? "/" : "", rel) >= sizeof path)
		return;
	DIR *dp = opendir(path);
	if (!dp)
		return;
	struct dirent *de;
	while ((de = readdir(dp))) {
		if (de->d_name[0] == '.')
			continue;
		char sub[4096], full[4096];
		if ((size_t)snprintf(sub, sizeof sub, "%s%s%s", rel, *rel ? "/" : "", de->d_name) >= sizeof sub ||
		    (size_t)snprintf(full, sizeof full, "%s/%s", root, sub) >= sizeof full)
			continue;
		struct stat st;
		if (stat(full, &st))
			continue;
		if (S_ISDIR(st.st_mode) && depth < 8)
			walk(l, root, sub, dir, depth + 1);
		else if (S_ISREG(st.st_mode) && has_scn_suffix(de->d_name))
			push_entry(l, sub, dir);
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
	for (size_t k = 0; k < sp->n; k++)
		walk(&l, sp->dirs[k].path, "", k, 0);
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
