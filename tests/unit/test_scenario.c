/* Scenarios: loading order, includes and file errors, validation before
 * anything runs, and the player (headless and frame by frame). */
#include "cmocka_all.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <dirent.h>
#include <fcntl.h>

#include "cvtbench/lang/scenario.h"
#include "cvtbench/core/sim.h"

static char empty_dir[64];

/* the fuzz harness, replayed over its corpus below */
#include "../fuzz/fuzz_scenario.c"

static int load(struct cvt_scenario *sc, struct cvt_diags *d, const char *text)
{
	memset(d, 0, sizeof *d);
	/* includes of a string resolve in the working folder: load in a
	 * private empty one, so a user's x.scn in the checkout changes nothing */
	int here = open(".", O_RDONLY | O_DIRECTORY);
	assert_true(here >= 0);
	assert_int_equal(chdir(empty_dir), 0);
	int rc = cvt_scenario_load_string(sc, "t.scn", text, strlen(text), NULL, 0, d);
	assert_int_equal(fchdir(here), 0);
	close(here);
	return rc;
}

/* All diagnostics, one formatted line each, into buf. */
static const char *diag_text(struct cvt_diags *d)
{
	static char buf[8192];
	size_t used = 0;
	buf[0] = '\0';
	cvt_diags_sort(d);
	for (size_t k = 0; k < d->n && used < sizeof buf; k++) {
		used += cvt_diag_format(&d->v[k], buf + used, sizeof buf - used);
		if (used < sizeof buf - 1)
			buf[used++] = '\n', buf[used] = '\0';
	}
	return buf;
}

/* Loads and validates text; returns the diagnostics as text ("" if none). */
static const char *check(const char *text, const char *const *sets, size_t nsets)
{
	struct cvt_scenario sc;
	struct cvt_diags d;
	load(&sc, &d, text);
	cvt_scenario_validate(&sc, NULL, sets, nsets, NULL, &d);
	const char *out = diag_text(&d);
	cvt_scenario_free(&sc);
	cvt_diags_free(&d);
	return out;
}

static void test_order(void **state)
{
	(void)state;
	struct cvt_scenario sc;
	struct cvt_diags d;
	assert_int_equal(load(&sc, &d, "at 9 hold\nset ct 7\nat 2 set ct 8\nat 0 load rough\n"
				       "accelerate\nat 2 set ct 9\nat 1 decelerate\r\n\n# end\nend 12"), 0);
	assert_int_equal(sc.n, 8);
	assert_int_equal(sc.n_start, 4);
	static const int lines[] = { 2, 5, 10, 4, 7, 3, 6, 1 };
	for (size_t k = 0; k < sc.n; k++) {
		assert_int_equal(sc.cmds[k].line, lines[k]);
		assert_string_equal(sc.cmds[k].file, "t.scn");
	}
	assert_close(sc.cmds[5].value, 8, 0); /* same time: file order */
	assert_close(sc.cmds[6].value, 9, 0);
	cvt_scenario_free(&sc);
	cvt_diags_free(&d);

	assert_int_equal(load(&sc, &d, ""), 0);
	assert_int_equal(sc.n, 0);
	cvt_scenario_free(&sc);
	cvt_diags_free(&d);
}

static void test_file_errors(void **state)
{
	(void)state;
	assert_string_equal(check("set ct 5\nset rat 1\nhold 2\n\nacelerate\n", NULL, 0),
			    "t.scn:2:5: error: unknown parameter 'rat' (did you mean 'rate'?)\n"
			    "t.scn:3:6: error: unexpected argument '2' to 'hold' (usage: hold)\n"
			    "t.scn:5:1: error: unknown command 'acelerate' (did you mean 'accelerate'?)\n");
	static const char nul[] = "set ct 5\nset ct\0 6\nset rat 1\n";
	struct cvt_scenario sc;
	struct cvt_diags d = { 0 };
	assert_int_equal(cvt_scenario_load_string(&sc, "n.scn", nul, sizeof nul - 1, NULL, 0, &d), -1);
	assert_string_equal(diag_text(&d), "n.scn:2:7: error: not a text file (NUL byte)\n");
	cvt_scenario_free(&sc);
	cvt_diags_free(&d);

	char *longline = malloc(CVT_LINE_MAX + 64);
	memset(longline, ' ', CVT_LINE_MAX + 1);
	memcpy(longline, "hold", 4);
	strcpy(longline + CVT_LINE_MAX + 1, "\nhold\nset ct -\n");
	assert_string_equal(check(longline, NULL, 0),
			    "t.scn:1:4097: error: line is longer than 4096 bytes\n"
			    "t.scn:3:8: error: invalid value '-' for ct: not a number\n");
	/* exactly 4096 bytes, plus CR LF, is fine */
	memset(longline, ' ', CVT_LINE_MAX);
	memcpy(longline, "hold", 4);
	strcpy(longline + CVT_LINE_MAX, "\r\n");
	assert_string_equal(check(longline, NULL, 0), "");
	free(longline);

	/* the search path's folders follow (tests/shell/test_searchpath.sh) */
	static const char missing[] = "t.scn:1:9: error: cannot include 'x.scn': no such file or directory, nor on the search path (";
	assert_memory_equal(check("include x.scn\n", NULL, 0), missing, sizeof missing - 1);
	memset(&d, 0, sizeof d);
	assert_int_equal(cvt_scenario_load_string(&sc, "f", "include a\n", 10, NULL, CVT_SCENARIO_NO_INCLUDE, &d), -1);
	assert_string_equal(diag_text(&d), "f:1:1: error: 'include' is not allowed here\n");
	cvt_scenario_free(&sc);
	cvt_diags_free(&d);

	/* errors stop being collected at CVT_DIAGS_MAX */
	size_t n = 3 * CVT_DIAGS_MAX;
	char *many = malloc(n * 4 + 1);
	for (size_t k = 0; k < n; k++)
		memcpy(many + 4 * k, "xx \n", 4);
	many[4 * n] = '\0';
	load(&sc, &d, many);
	assert_int_equal(d.n, CVT_DIAGS_MAX);
	assert_true(d.truncated);
	cvt_scenario_free(&sc);
	cvt_diags_free(&d);
	free(many);
}

static void test_validation(void **state)
{
	(void)state;
	/* relative values resolve in time order against what they meet */
	assert_string_equal(check("set ct 4\nat 3 set ct -3\nat 1 set ct -2\n", NULL, 0),
			    "t.scn:2:13: error: ct = -1 is out of range: allowed [0, 10000] N*m*s/rad\n");
	assert_string_equal(check("set ct -1\nset ct -1\nset ct -1\nset ct -1\nset ct -1\nset ct -1\n", NULL, 0),
			    "t.scn:6:8: error: ct = -1 is out of range: allowed [0, 10000] N*m*s/rad\n");
	/* time-0 settings may pass through invalid combinations */
	assert_string_equal(check("set ratio_min 0.2\nset ratio0 0.2\n", NULL, 0), "");
	assert_string_equal(check("set ratio0 0.05\nset ratio_max 0.9\n", NULL, 0),
			    "t.scn:2:15: error: ratio0 = 0.05 is outside [ratio_min, ratio_max] = [0.1, 0.9]\n");
	/* mid-run, a change must keep the whole set valid */
	/* after t = 0, ratio0 no longer constrains the range */
	assert_string_equal(check("at 2 set ratio_min 0.3\n", NULL, 0), "");
	/* a ratio target must lie within the range at its time */
	assert_string_equal(check("at 2 set ratio_max 0.5\nat 3 ratio 0.7\n", NULL, 0),
			    "t.scn:2:12: error: ratio 0.7 is out of range: allowed [ratio_min, ratio_max] = [0.1, 0.5]\n");
	/* times against the end, wherever `end` is written */
	assert_string_equal(check("at 25 hold\nend 30\n", NULL, 0), "");
	assert_string_equal(check("at 25 hold\nat 21 hold\nend 20\n", NULL, 0),
			    "t.scn:1:4: error: time 25 is after the end of the run (t_end = 20 s)\n"
			    "t.scn:2:4: error: time 21 is after the end of the run (t_end = 20 s)\n");
	assert_string_equal(check("at 21 hold\n", NULL, 0), "");
	/* a broken end does not make every at an error */
	assert_string_equal(check("end 3O\nat 25 hold\n", NULL, 0),
			    "t.scn:1:5: error: invalid value '3O' for t_end: not a number\n");
	/* overrides apply after the time-0 block */
	static const char *const sets[] = { "t_end=40", "ct=7" };
	assert_string_equal(check("at 30 set ct *2\nset ct 1000\n", sets, 2), "");
	static const char *const bad[] = { "ct=-1" };
	assert_string_equal(check("hold\n", bad, 1),
			    "--set ct=-1: ct = -1 is out of range: allowed [0, 10000] N*m*s/rad\n");
	static const char *const cross[] = { "ratio_max=0.08" };
	/* a constraint's error is at the setting that made it fail, here the
	 * option, and names the others set on the way that it depends on */
	assert_string_equal(check("hold\n", cross, 1),
			    "--set ratio_max=0.08: ratio_min = 0.1 exceeds ratio_max = 0.08\n");
	assert_string_equal(check("set ratio_max 0.3\nset ratio0 0.2\nset ct 5\nset ratio_min 0.25\nset kt 900\n", NULL, 0),
			    "t.scn:4:15: error: ratio0 = 0.2 is outside [ratio_min, ratio_max] = [0.25, 0.3] "
			    "(with ratio_max (t.scn:1), ratio0 (t.scn:2))\n");
	/* a parameter set twice: its last setting; an unrelated --set: not named */
	static const char *const none[] = { "ct=5" };
	assert_string_equal(check("set ratio0 0.5\nset ratio_min 0.6\nset ratio_min 0.1\nset ratio_max 0.4\n", none, 1),
			    "t.scn:4:15: error: ratio0 = 0.5 is outside [ratio_min, ratio_max] = [0.1, 0.4] "
			    "(with ratio0 (t.scn:1), ratio_min (t.scn:3))\n");
	/* display commands are fine in files, live ones are not */
	assert_string_equal(check("chart torque\nbind x pause toggle\nwindow 5\nspeed 10\nstep\n", NULL, 0),
			    "t.scn:5:1: error: 'step' works only in the workbench\n");

	/* the initial parameters: time-0 block, then overrides */
	struct cvt_scenario sc;
	struct cvt_diags d;
	struct cvt_params p;
	load(&sc, &d, "set ct 9\nat 0 set kt *2\nat 1 set ct 20\nload irregular\n");
	static const char *const one[] = { "ct=11" };
	assert_int_equal(cvt_scenario_validate(&sc, NULL, one, 1, &p, &d), 0);
	assert_close(p.ct, 11, 0);
	assert_close(p.kt, 640, 0);
	assert_int_equal(p.load, CVT_LOAD_IRREGULAR);
	cvt_scenario_free(&sc);
	cvt_diags_free(&d);
}

/* ---- includes through real files ---- */

static char dir[64];

static void write_file(const char *name, const char *text)
{
	char path[256];
	snprintf(path, sizeof path, "%s/%s", dir, name);
	FILE *fp = fopen(path, "w");
	assert_non_null(fp);
	fputs(text, fp);
	fclose(fp);
}

static void test_includes(void **state)
{
	(void)state;
	snprintf(dir, sizeof dir, "/tmp/cvt-scn-XXXXXX");
	assert_non_null(mkdtemp(dir));
	char sub[128], path[256], expect[1024];
	snprintf(sub, sizeof sub, "%s/sub", dir);
	assert_int_equal(mkdir(sub, 0700), 0);
	write_file("top.scn", "set ct 7\ninclude sub/a.scn\nat 3 hold\n");
	write_file("sub/a.scn", "at 1 load rough\nset kt 300\ninclude b.scn\n");
	write_file("sub/b.scn", "end 9\n");
	struct cvt_scenario sc;
	struct cvt_diags d = { 0 };
	snprintf(path, sizeof path, "%s/top.scn", dir);
	assert_int_equal(cvt_scenario_load_file(&sc, path, &d), 0);
	assert_int_equal(sc.n, 5);
	assert_int_equal(sc.n_start, 3);
	assert_int_equal(sc.cmds[1].kind, CVT_CMD_SET);
	snprintf(expect, sizeof expect, "%s/sub/a.scn", dir);
	assert_string_equal(sc.cmds[1].file, expect);
	assert_int_equal(sc.cmds[2].kind, CVT_CMD_END);
	assert_int_equal(sc.cmds[3].kind, CVT_CMD_LOAD);
	assert_int_equal(sc.cmds[4].kind, CVT_CMD_HOLD);
	cvt_scenario_free(&sc);
	cvt_diags_free(&d);

	/* a cycle, reported where it closes */
	write_file("sub/b.scn", "include ../top.scn\n");
	assert_int_equal(cvt_scenario_load_file(&sc, path, &d), -1);
	snprintf(expect, sizeof expect,
		 "%s/sub/b.scn:1:9: error: include cycle: '%s/top.scn' -> '%s/sub/a.scn' -> "
		 "'%s/sub/b.scn' -> '%s/sub/../top.scn'\n", dir, dir, dir, dir, dir);
	assert_string_equal(diag_text(&d), expect);
	cvt_scenario_free(&sc);
	cvt_diags_free(&d);

	/* a file including itself */
	write_file("self.scn", "hold\ninclude self.scn\n");
	snprintf(path, sizeof path, "%s/self.scn", dir);
	assert_int_equal(cvt_scenario_load_file(&sc, path, &d), -1);
	snprintf(expect, sizeof expect, "%s/self.scn:2:9: error: include cycle: '%s/self.scn' -> '%s/self.scn'\n",
		 dir, dir, dir);
	assert_string_equal(diag_text(&d), expect);
	cvt_scenario_free(&sc);
	cvt_diags_free(&d);

	/* a folder is not a scenario; a deep chain stops at the limit */
	write_file("dir.scn", "include sub\n");
	snprintf(path, sizeof path, "%s/dir.scn", dir);
	assert_int_equal(cvt_scenario_load_file(&sc, path, &d), -1);
	snprintf(expect, sizeof expect, "%s/dir.scn:1:9: error: cannot include '%s/sub': not a regular file\n", dir, dir);
	assert_string_equal(diag_text(&d), expect);
	cvt_scenario_free(&sc);
	cvt_diags_free(&d);
	for (int k = 0; k <= CVT_INCLUDE_DEPTH + 1; k++) {
		char name[32], text[64];
		snprintf(name, sizeof name, "d%d.scn", k);
		snprintf(text, sizeof text, "include d%d.scn\n", k + 1);
		write_file(name, text);
	}
	snprintf(path, sizeof path, "%s/d0.scn", dir);
	assert_int_equal(cvt_scenario_load_file(&sc, path, &d), -1);
	assert_int_equal(d.n, 1);
	assert_string_equal(d.v[0].msg, "includes nested more than 32 deep");
	assert_int_equal(d.v[0].line, 1);
	cvt_scenario_free(&sc);
	cvt_diags_free(&d);

	char cmd[128];
	snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
	assert_int_equal(system(cmd), 0);
}

/* ---- the player ---- */

struct rec {
	size_t n, cap;
	struct cvt_point *pt;
};

static void record(void *ctx, const struct cvt_point *pt)
{
	struct rec *r = ctx;
	if (r->n == r->cap) {
		r->cap = r->cap ? 2 * r->cap : 256;
		r->pt = realloc(r->pt, r->cap * sizeof *r->pt);
	}
	r->pt[r->n++] = *pt;
}

/* Runs text headless (or in frames of `frame` s) and records 10 ms samples. */
static void play(const char *text, double frame, struct rec *r)
{
	struct cvt_scenario sc;
	struct cvt_diags d;
	struct cvt_params p;
	struct cvt_error err;
	struct cvt_sim *sim;
	struct cvt_player pl;
	memset(r, 0, sizeof *r);
	assert_int_equal(load(&sc, &d, text), 0);
	assert_int_equal(cvt_scenario_validate(&sc, NULL, NULL, 0, &p, &d), 0);
	assert_int_equal(cvt_sim_create(&sim, &p, &err), 0);
	assert_int_equal(cvt_sim_add_sampler(sim, 0.01, 0, record, r, &err), 0);
	assert_int_equal(cvt_player_start(&pl, &sc, sim, NULL, NULL, &err), 0);
	if (frame > 0) {
		double t = 0;
		while (t < p.t_end) {
			t = fmin(t + frame, p.t_end);
			if (cvt_player_advance(&pl, t, t == p.t_end, &err))
				fail_msg("%s", err.msg);
		}
		cvt_sim_flush(sim);
	} else if (cvt_player_run(&pl, &err)) {
		fail_msg("%s", err.msg);
	}
	assert_true(isinf(cvt_player_next_time(&pl)));
	cvt_sim_free(sim);
	cvt_scenario_free(&sc);
	cvt_diags_free(&d);
}

static void test_player(void **state)
{
	(void)state;
	const char *text = "end 3\nset rate 0.2\naccelerate\nat 1 set ct 20\nat 1.234 load rough\n"
			   "at 2 decelerate\nat 2.5 set kt *1.5\n";
	struct rec a, b;
	play(text, 0, &a);
	assert_int_equal(a.n, 301);
	/* the sample at exactly a command's time shows the values after it */
	const struct cvt_point *at1 = &a.pt[100];
	assert_close(at1->t, 1, 1e-12);
	assert_close(at1->T_s, 320 * at1->y[CVT_Y_TWIST] + 20 * at1->twist_rate, 1e-9);
	const struct cvt_point *before = &a.pt[99];
	assert_close(before->T_s, 320 * before->y[CVT_Y_TWIST] + 5 * before->twist_rate, 1e-9);
	/* the ratio turns at 2 s: rising before, falling after */
	assert_true(a.pt[199].ratio_rate > 0);
	assert_true(a.pt[201].ratio_rate < 0);
	/* kt *1.5 at 2.5 */
	assert_close(a.pt[250].T_s, 480 * a.pt[250].y[CVT_Y_TWIST] + 20 * a.pt[250].twist_rate, 1e-9);

	/* frame by frame (the workbench) takes the same steps: same samples,
	 * bit for bit */
	play(text, 1.0 / 30, &b);
	assert_int_equal(b.n, a.n);
	double worst = 0;
	for (size_t k = 0; k < a.n; k++) {
		assert_true(a.pt[k].t == b.pt[k].t);
		for (int j = 0; j < CVT_NY_STUDY; j++) {
			double e = fabs(a.pt[k].y[j] - b.pt[k].y[j]) / (fabs(a.pt[k].y[j]) + 1e-3);
			if (e > worst)
				worst = e;
		}
		if (memcmp(a.pt[k].y, b.pt[k].y, sizeof a.pt[k].y) ||
		    memcmp(a.pt[k].ledger, b.pt[k].ledger, sizeof a.pt[k].ledger))
			fail_msg("sample %zu (t = %g) differs: twist %.17g vs %.17g", k, a.pt[k].t,
				 a.pt[k].y[CVT_Y_TWIST], b.pt[k].y[CVT_Y_TWIST]);
	}
	if (worst > 1e-8)
		fail_msg("frame-by-frame run differs from the headless one by %.3g (relative)", worst);
	free(b.pt);

	/* shuffled at lines play as the sorted file */
	play("at 2.5 set kt *1.5\nat 2 decelerate\nend 3\nat 1.234 load rough\nset rate 0.2\n"
	     "at 1 set ct 20\naccelerate\n", 0, &b);
	assert_int_equal(b.n, a.n);
	for (size_t k = 0; k < a.n; k++) {
		assert_memory_equal(a.pt[k].y, b.pt[k].y, sizeof a.pt[k].y);
		assert_true(a.pt[k].T_s == b.pt[k].T_s && a.pt[k].ratio == b.pt[k].ratio);
	}
	free(a.pt);
	free(b.pt);
}

static void test_player_errors(void **state)
{
	(void)state;
	/* an unvalidated scenario failing mid-run: positioned message, rest queued */
	struct cvt_scenario sc;
	struct cvt_diags d;
	struct cvt_params p;
	struct cvt_error err;
	struct cvt_sim *sim;
	struct cvt_player pl;
	assert_int_equal(load(&sc, &d, "end 1\nat 0.5 set ct -10\nat 0.6 set ct 8\n"), 0);
	cvt_params_default(&p);
	p.t_end = 1;
	assert_int_equal(cvt_sim_create(&sim, &p, &err), 0);
	assert_int_equal(cvt_player_start(&pl, &sc, sim, NULL, NULL, &err), 0);
	assert_close(cvt_player_next_time(&pl), 0.5, 0);
	assert_int_equal(cvt_player_advance(&pl, 0.55, 0, &err), -1);
	assert_string_equal(err.msg, "t.scn:2:1: error: ct = -5 is out of range: allowed [0, 10000] N*m*s/rad");
	assert_close(cvt_sim_params(sim)->ct, 5, 0);
	assert_int_equal(cvt_player_advance(&pl, 0.7, 0, &err), 0);
	assert_close(cvt_sim_params(sim)->ct, 8, 0);
	cvt_sim_free(sim);
	cvt_scenario_free(&sc);
	cvt_diags_free(&d);
}

/* Every file under path (recursively) through the fuzz harness. */
static size_t replay(const char *path)
{
	size_t n = 0;
	DIR *dp = opendir(path);
	if (!dp)
		return 0;
	struct dirent *e;
	while ((e = readdir(dp))) {
		if (e->d_name[0] == '.')
			continue;
		char sub[1024];
		snprintf(sub, sizeof sub, "%s/%s", path, e->d_name);
		struct stat st;
		if (stat(sub, &st))
			continue;
		if (S_ISDIR(st.st_mode)) {
			n += replay(sub);
			continue;
		}
		FILE *fp = fopen(sub, "rb");
		if (!fp)
			continue;
		static uint8_t buf[1 << 16];
		size_t len = fread(buf, 1, sizeof buf, fp);
		fclose(fp);
		LLVMFuzzerTestOneInput(buf, len);
		n++;
	}
	closedir(dp);
	return n;
}

static void test_fuzz_corpus(void **state)
{
	(void)state;
	size_t n = replay("tests/fuzz/corpus") + replay("scenarios");
	print_message("replayed %zu corpus files through the fuzz harness\n", n);
	assert_true(n >= 100);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_order),
		cmocka_unit_test(test_file_errors),
		cmocka_unit_test(test_validation),
		cmocka_unit_test(test_includes),
		cmocka_unit_test(test_player),
		cmocka_unit_test(test_player_errors),
		cmocka_unit_test(test_fuzz_corpus),
	};
	snprintf(empty_dir, sizeof empty_dir, "/tmp/cvt-scn-empty-XXXXXX");
	if (!mkdtemp(empty_dir))
		return 1;
	int failed = cmocka_run_group_tests(tests, NULL, NULL);
	rmdir(empty_dir);
	return failed;
}
