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
	free(o->tmp);
	o->path = o->tmp = NULL;
	o->fp = NULL;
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
	struct stat st;
	int exists = stat(path, &st) == 0;
	if (exists && !S_ISREG(st.st_mode)) {
		/* a device or FIFO (/dev/null, /dev/full, a pipe): write it directly;
		 * renaming over it would replace the device */
		if (S_ISDIR(st.st_mode))
			return cvt_error_set(err, "cannot write '%s': %s", path, strerror(EISDIR));
		o->fp = fopen(path, "w");
		if (!o->fp)
			return cvt_error_set(err, "cannot write '%s': %s", path, strerror(errno));
		o->path = strdup(path);
		if (!o->path) {
			fclose(o->fp);
			o->fp = NULL;
			return cvt_error_set(err, "cannot write '%s': out of memory", path);
		}
		return 0;
	}
	size_t len = strlen(path);
	o->path = strdup(path);
	o->tmp = malloc(len + 16);
	if (!o->path || !o->tmp) {
		release(o);
		return cvt_error_set(err, "cannot write '%s': out of memory", path);
	}
	/* a hidden name in the same folder: ".NAME.tmpXXXXXX" */
	const char *slash = strrchr(path, '/');
	size_t dir_len = slash ? (size_t)(slash - path + 1) : 0;
	memcpy(o->tmp, path, dir_len);
	snprintf(o->tmp + dir_len, len + 16 - dir_len, ".%s.XXXXXX", path + dir_len);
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
	if (!failed && o->tmp && rename(o->tmp, o->path)) {
		failed = 1;
		saved = errno;
	}
	if (!failed && o->tmp)
		sync_folder(o->path);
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
