#include "cvtbench/process/regfile.h"

#include <errno.h>
#include <fcntl.h>
#include <string.h>
#include <unistd.h>

int cvt_regfile_open(const char *path, int flags, mode_t mode, struct stat *st, const char **why)
{
	struct stat before, after;
	int existed = stat(path, &before) == 0;
	if (!existed && (errno != ENOENT || !(flags & O_CREAT))) {
		*why = strerror(errno);
		return -1;
	}
	if (existed && !S_ISREG(before.st_mode)) {
		*why = CVT_REGFILE_NOT_REGULAR;
		errno = EINVAL;
		return -1;
	}
	int fd = open(path, flags | O_NONBLOCK | O_NOCTTY | O_CLOEXEC, mode);
	if (fd < 0) {
		/* a FIFO without a reader swapped in before a write-only open */
		*why = errno == ENXIO ? CVT_REGFILE_NOT_REGULAR : strerror(errno);
		return -1;
	}
	if (fstat(fd, &after) || !S_ISREG(after.st_mode) ||
	    (existed && (after.st_dev != before.st_dev || after.st_ino != before.st_ino))) {
		close(fd);
		*why = CVT_REGFILE_NOT_REGULAR;
		errno = EINVAL;
		return -1;
	}
	int fl = fcntl(fd, F_GETFL);
	if (fl < 0 || fcntl(fd, F_SETFL, fl & ~O_NONBLOCK) < 0) {
		*why = strerror(errno);
		close(fd);
		return -1;
	}
	if (st)
		*st = after;
	return fd;
}

FILE *cvt_regfile_fopen(const char *path, struct cvt_error *err)
{
	const char *why;
	int fd = cvt_regfile_open(path, O_RDONLY, 0, NULL, &why);
	if (fd < 0) {
		int e = errno;
		cvt_error_set(err, "cannot read '%s': %s", path, why);
		errno = e;
		return NULL;
	}
	FILE *fp = fdopen(fd, "r");
	if (!fp) {
		int e = errno;
		close(fd);
		cvt_error_set(err, "cannot read '%s': %s", path, strerror(e));
		errno = e;
	}
	return fp;
}
