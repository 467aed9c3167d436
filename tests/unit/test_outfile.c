/*
 * Output files (outfile.h): a commit replaces the target whole and keeps its
 * mode, an abort leaves the old content and no temporary, a device is
 * written directly, and a folder that cannot take the file is refused with
 * the path and the reason. Everything happens in a private temporary
 * folder.
 */
#include "cmocka_all.h"

#include <dirent.h>
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "cvtbench/process/outfile.h"

static char dir[64];

static int setup(void **state)
{
	(void)state;
	snprintf(dir, sizeof dir, "/tmp/cvt-outfile-XXXXXX");
	return mkdtemp(dir) ? 0 : -1;
}

static int teardown(void **state)
{
	(void)state;
	DIR *d = opendir(dir);
	struct dirent *e;
	char path[sizeof dir + sizeof e->d_name + 2];
	while (d && (e = readdir(d)))
		if (strcmp(e->d_name, ".") && strcmp(e->d_name, "..")) {
			snprintf(path, sizeof path, "%s/%s", dir, e->d_name);
			unlink(path);
		}
	if (d)
		closedir(d);
	return rmdir(dir);
}

/* The file's content ("" when missing), in a static buffer. */
static const char *slurp(const char *path)
{
	static char buf[4096];
	buf[0] = '\0';
	FILE *fp = fopen(path, "r");
	if (!fp)
		return buf;
	size_t n = fread(buf, 1, sizeof buf - 1, fp);
	buf[n] = '\0';
	fclose(fp);
	return buf;
}

/* Entries of dir: the target and nothing else means no temporary left. */
static int entries(void)
{
	int n = 0;
	DIR *d = opendir(dir);
	struct dirent *e;
	while ((e = readdir(d)))
		n += strcmp(e->d_name, ".") && strcmp(e->d_name, "..");
	closedir(d);
	return n;
}

static void test_commit_replaces_whole(void **state)
{
	(void)state;
	char path[128];
	snprintf(path, sizeof path, "%s/out.csv", dir);
	struct cvt_outfile o;
	struct cvt_error err;
	assert_int_equal(cvt_outfile_open(&o, path, &err), 0);
	assert_non_null(o.tmp);
	fputs("a,b\n1,2\n", o.fp);
	/* not there until the commit */
	assert_int_equal(access(path, F_OK), -1);
	assert_int_equal(entries(), 1);
	assert_int_equal(cvt_outfile_commit(&o, &err), 0);
	assert_string_equal(slurp(path), "a,b\n1,2\n");
	assert_int_equal(entries(), 1);

	/* a replaced file keeps its mode */
	assert_int_equal(chmod(path, 0640), 0);
	assert_int_equal(cvt_outfile_open(&o, path, &err), 0);
	fputs("new\n", o.fp);
	assert_int_equal(cvt_outfile_commit(&o, &err), 0);
	assert_string_equal(slurp(path), "new\n");
	struct stat st;
	assert_int_equal(stat(path, &st), 0);
	assert_int_equal(st.st_mode & 0777, 0640);
}

static void test_abort_keeps_old(void **state)
{
	(void)state;
	char path[128];
	snprintf(path, sizeof path, "%s/keep.csv", dir);
	FILE *fp = fopen(path, "w");
	fputs("old\n", fp);
	fclose(fp);
	int before = entries();
	struct cvt_outfile o;
	struct cvt_error err;
	assert_int_equal(cvt_outfile_open(&o, path, &err), 0);
	fputs("half a row", o.fp);
	cvt_outfile_abort(&o);
	assert_string_equal(slurp(path), "old\n");
	assert_int_equal(entries(), before);
}

static void test_refusals(void **state)
{
	(void)state;
	char path[160], want[256];
	struct cvt_outfile o;
	struct cvt_error err;
	snprintf(path, sizeof path, "%s/missing/out.csv", dir);
	assert_int_equal(cvt_outfile_open(&o, path, &err), -1);
	snprintf(want, sizeof want, "cannot write '%s': %s", path, strerror(ENOENT));
	assert_string_equal(err.msg, want);
	assert_int_equal(cvt_outfile_open(&o, dir, &err), -1);
	snprintf(want, sizeof want, "cannot write '%s': %s", dir, strerror(EISDIR));
	assert_string_equal(err.msg, want);
	assert_int_equal(cvt_outfile_open(&o, "", &err), -1);
	assert_string_equal(err.msg, "cannot write '': No such file or directory");
}

static void test_devices_and_stdout(void **state)
{
	(void)state;
	struct cvt_outfile o;
	struct cvt_error err;
	assert_int_equal(cvt_outfile_open(&o, "/dev/null", &err), 0);
	assert_null(o.tmp); /* written directly: renaming would replace the device */
	fputs("x\n", o.fp);
	assert_int_equal(cvt_outfile_commit(&o, &err), 0);
	assert_int_equal(cvt_outfile_open(&o, "-", &err), 0);
	assert_ptr_equal(o.fp, stdout);
	assert_null(o.path);
	/* a full device: the commit reports it, with the reason */
	if (access("/dev/full", W_OK) == 0) {
		assert_int_equal(cvt_outfile_open(&o, "/dev/full", &err), 0);
		fputs("x\n", o.fp);
		assert_int_equal(cvt_outfile_commit(&o, &err), -1);
		assert_string_equal(err.msg, "cannot write '/dev/full': No space left on device");
	}
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_commit_replaces_whole),
		cmocka_unit_test(test_abort_keeps_old),
		cmocka_unit_test(test_refusals),
		cmocka_unit_test(test_devices_and_stdout),
	};
	return cmocka_run_group_tests(tests, setup, teardown);
}
