#include "cvtbench/process/outfile.h"
#include "cvtbench/process/signals.h"

#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#define MAX_TEMPS 16
#define TEMP_PATH_MAX 4096

/* Written only with signals blocked, read by the handler. */
static char temp_paths[MAX_TEMPS][TEMP_PATH_MAX];
static volatile sig_atomic_t temp_used[MAX_TEMPS];

static int register_temp(const char *tmp)
{
	if (strlen(tmp) >= TEMP_PATH_MAX)
		return -1;
	for (int k = 0; k < MAX_TEMPS; k++) {
		if (!temp_used[k]) {
			strcpy(temp_paths[k], tmp);
			temp_used[k] = 1;
			return k;
		}
	}
	return -1;
}

/* Returns how many it removed. */
static int remove_all_temps(void)
{
	int n = 0;
	for (int k = 0; k < MAX_TEMPS; k++)
		if (temp_used[k] && unlink(temp_paths[k]) == 0)
			n++;
	return n;
}

void cvt_outfile_remove_all_temps(void)
{
	remove_all_temps();
}

static const char *volatile signal_what;
static const char *volatile signal_path;

static void say(const char *text)
{
	size_t n = 0;
	while (text[n])
		n++;
	if (write(STDERR_FILENO, text, n) < 0)
		return;
}

/* Async-signal-safe: unlink, write, then die of the signal (blocked while
 * the handler runs, delivered with the default action when it returns). */
static void on_fatal_signal(int sig)
{
	int removed = remove_all_temps();
	say("cvtbench: ");
	if (signal_what) {
		say(signal_what);
		say(": ");
	}
	say("interrupted (");
	say(cvt_signal_name(sig));
	say(")");
	if (signal_path && removed) { /* not after the commit */
		say("; '");
		say(signal_path);
		say("' not written");
	}
	say("\n");
	signal(sig, SIG_DFL);
	raise(sig);
}

void cvt_outfile_catch_signals(const char *what, const char *path)
{
	signal_what = what;
	signal_path = path;
	cvt_signals_catch(NULL, on_fatal_signal, CVT_SIGNALS_BLOCK);
	signal(SIGXFSZ, SIG_IGN);
}

static void release(struct cvt_outfile *o)
{
	if (o->slot >= 0)
		temp_used[o->slot] = 0;
	o->slot = -1;
	free(o->path);
	free(o->dest);
	free(o->tmp);
	o->path = o->dest = o->tmp = NULL;
	o->fp = NULL;
}

#define MAX_LINK_HOPS 40 /* the kernel's own limit (ELOOP) */

/*
 * Where a write through PATH lands: symbolic links followed (a relative
 * target is taken from the link's folder), so the new content replaces the
 * link's target and the link stays. A dangling link gives the path it
 * points to (the file is created there, as `>` in a shell does). Returns a
 * malloc'ed path, or NULL with errno.
 */
static char *follow_links(const char *path)
{
	char *cur = strdup(path);
	char buf[TEMP_PATH_MAX];
	for (int hops = 0; cur; hops++) {
		struct stat st;
		if (lstat(cur, &st) || !S_ISLNK(st.st_mode))
			return cur;
		ssize_t n = hops < MAX_LINK_HOPS ? readlink(cur, buf, sizeof buf - 1) : -1;
		int e = hops == MAX_LINK_HOPS ? ELOOP : n < 0 ? errno : ENAMETOOLONG;
		if (n < 0 || (size_t)n >= sizeof buf - 1) {
			free(cur);
			errno = e;
			return NULL;
		}
		buf[n] = '\0';
		const char *slash = strrchr(cur, '/');
		size_t dir_len = buf[0] == '/' || !slash ? 0 : (size_t)(slash - cur + 1);
		char *next = malloc(dir_len + (size_t)n + 1);
		if (next) {
			memcpy(next, cur, dir_len);
			memcpy(next + dir_len, buf, (size_t)n + 1);
		}
		free(cur);
		cur = next;
	}
	errno = ENOMEM;
	return NULL;
}

/* A device or FIFO: written directly (renaming over it would replace the
 * device). Opened without blocking: a FIFO nobody reads fails at once
 * (ENXIO) instead of hanging; writes then block as usual. */
static int open_special(struct cvt_outfile *o, const char *path, const char *dest,
			struct cvt_error *err)
{
	int fd = open(dest, O_WRONLY | O_NONBLOCK | O_NOCTTY | O_CLOEXEC);
	if (fd < 0) {
		if (errno == ENXIO)
			return cvt_error_set(err, "cannot write '%s': no process is reading this FIFO", path);
		return cvt_error_set(err, "cannot write '%s': %s", path, strerror(errno));
	}
	int fl = fcntl(fd, F_GETFL);
	if (fl < 0 || fcntl(fd, F_SETFL, fl & ~O_NONBLOCK) < 0 || !(o->fp = fdopen(fd, "w"))) {
		int e = errno;
		close(fd);
		return cvt_error_set(err, "cannot write '%s': %s", path, strerror(e));
	}
	o->path = strdup(path);
	if (!o->path) {
		fclose(o->fp);
		o->fp = NULL;
		return cvt_error_set(err, "cannot write '%s': out of memory", path);
	}
	return 0;
}

int cvt_outfile_open(struct cvt_outfile *o, const char *path, struct cvt_error *err)
{
	memset(o, 0, sizeof *o);
	o->slot = -1;
	if (!strcmp(path, "-")) {
		o->fp = stdout;
		return 0;
	}
	if (!*path)
		return cvt_error_set(err, "cannot write '': %s", strerror(ENOENT));
	char *dest = follow_links(path);
	if (!dest)
		return cvt_error_set(err, "cannot write '%s': %s", path, strerror(errno));
	struct stat st;
	int exists = stat(dest, &st) == 0;
	if (exists && !S_ISREG(st.st_mode)) {
		int rc = S_ISDIR(st.st_mode)
			? cvt_error_set(err, "cannot write '%s': %s", path, strerror(EISDIR))
			: open_special(o, path, dest, err);
		free(dest);
		return rc;
	}
	/* the temporary goes beside the target (rename is atomic only within
	 * one file system): ".NAME.XXXXXX", or ".cvtbench.XXXXXX" when that
	 * would not fit the folder's name limit (NAME is up to 255 bytes) */
	const char *slash = strrchr(dest, '/');
	size_t dir_len = slash ? (size_t)(slash - dest + 1) : 0;
	const char *name = dest + dir_len;
	long name_max = 255;
	if (dir_len) {
		char c = dest[dir_len];
		dest[dir_len] = '\0';
		long m = pathconf(dest, _PC_NAME_MAX);
		dest[dir_len] = c;
		if (m > 0)
			name_max = m;
	} else {
		long m = pathconf(".", _PC_NAME_MAX);
		if (m > 0)
			name_max = m;
	}
	size_t name_len = strlen(name);
	if (name_len > (size_t)name_max) {
		/* the rename would fail after the whole run: say it now */
		free(dest);
		return cvt_error_set(err, "cannot write '%s': %s", path, strerror(ENAMETOOLONG));
	}
	int short_name = name_len + 8 > (size_t)name_max;
	size_t tmp_size = dir_len + (short_name ? 0 : name_len) + 32;
	o->path = strdup(path);
	o->dest = dest;
	o->tmp = malloc(tmp_size);
	if (!o->path || !o->tmp) {
		release(o);
		return cvt_error_set(err, "cannot write '%s': out of memory", path);
	}
	memcpy(o->tmp, dest, dir_len);
	snprintf(o->tmp + dir_len, tmp_size - dir_len, ".%s.XXXXXX", short_name ? "cvtbench" : name);
	sigset_t all, old;
	sigfillset(&all);
	sigprocmask(SIG_BLOCK, &all, &old);
	int fd = mkstemp(o->tmp);
	int saved = errno;
	if (fd >= 0)
		o->slot = register_temp(o->tmp);
	sigprocmask(SIG_SETMASK, &old, NULL);
	if (fd < 0) {
		/* a folder that exists but takes no new file (/proc, /sys, a
		 * read-only mount) fails here, with a reason that is about the
		 * temporary rather than the target: say so */
		struct stat dst;
		int dir_ok = 0;
		if (dir_len) {
			o->tmp[dir_len] = '\0';
			dir_ok = stat(o->tmp, &dst) == 0 && S_ISDIR(dst.st_mode);
		}
		release(o);
		if (dir_ok && saved != EACCES && saved != EROFS && saved != ENOSPC)
			return cvt_error_set(err, "cannot write '%s': cannot create a file in its folder: %s",
					     path, strerror(saved));
		return cvt_error_set(err, "cannot write '%s': %s", path, strerror(saved));
	}
	/* mkstemp makes 0600: an existing target keeps its mode, a new one
	 * gets the usual umask mode */
	mode_t mask = umask(0);
	umask(mask);
	if (fchmod(fd, exists ? st.st_mode & 0777 : 0666 & ~mask)) {
		/* not fatal: the file is still written, with mode 0600 */
	}
	o->fp = fdopen(fd, "w");
	if (!o->fp) {
		saved = errno;
		close(fd);
		unlink(o->tmp);
		release(o);
		return cvt_error_set(err, "cannot write '%s': %s", path, strerror(saved));
	}
	return 0;
}

/* After a rename: fsync the folder so the new name survives a crash too.
 * Best effort (some file systems refuse to sync a folder). */
static void sync_folder(const char *path)
{
	char dir[TEMP_PATH_MAX];
	const char *slash = strrchr(path, '/');
	size_t n = slash ? (size_t)(slash - path) : 0;
	if (slash && n == 0)
		n = 1; /* "/name": the root */
	if (n >= sizeof dir)
		return;
	if (slash)
		memcpy(dir, path, n);
	else
		dir[n++] = '.';
	dir[n] = '\0';
	int fd = open(dir, O_RDONLY | O_DIRECTORY);
	if (fd < 0)
		return;
	fsync(fd);
	close(fd);
}

int cvt_outfile_commit(struct cvt_outfile *o, struct cvt_error *err)
{
	if (!o->path) {
		int bad = fflush(stdout) != 0 || ferror(stdout);
		int saved = errno;
		o->fp = NULL;
		if (bad)
			return cvt_error_set(err, "cannot write standard output: %s", strerror(saved));
		return 0;
	}
	int failed = 0, saved = 0;
	/* fsync before rename so a crash cannot leave a renamed empty file;
	 * devices and FIFOs (no temporary) cannot be synced */
	if (fflush(o->fp) || ferror(o->fp) || (o->tmp && fsync(fileno(o->fp)))) {
		failed = 1;
		saved = errno ? errno : EIO;
	}
	if (fclose(o->fp) && !failed) {
		failed = 1;
		saved = errno;
	}
	o->fp = NULL;
	if (!failed && o->tmp && rename(o->tmp, o->dest)) {
		failed = 1;
		saved = errno;
	}
	if (!failed && o->tmp)
		sync_folder(o->dest);
	if (failed) {
		if (o->tmp)
			unlink(o->tmp);
		cvt_error_set(err, "cannot write '%s': %s", o->path, strerror(saved));
		release(o);
		return -1;
	}
	release(o);
	return 0;
}

void cvt_outfile_abort(struct cvt_outfile *o)
{
	if (!o->path) {
		o->fp = NULL;
		return;
	}
	if (o->fp)
		fclose(o->fp);
	if (o->tmp)
		unlink(o->tmp);
	release(o);
}
