/*
 * The measured-log reader (logfile.h): every form a logger writes gives the
 * same channels in cvtbench's units, and every bad log its message with
 * file:line:col.
 */
#include "cmocka_all.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cvtbench/process/logfile.h"

static const struct cvt_log_options plain = { NULL, 0.2 };

static int parse(struct cvt_log *log, const char *text, const char *map, struct cvt_error *err)
{
	struct cvt_log_options o = { map, 0.2 };
	return cvt_log_parse(log, "x.csv", text, strlen(text), &o, err);
}

/* Two rows: t 10 s and 10.5 s, rpm 3000 and 4000, speed 20 and 30 km/h. */
static void expect_basic(const struct cvt_log *log)
{
	assert_int_equal(log->n, 2);
	assert_close(log->t[0], 10, 1e-12);
	assert_close(log->t[1], 10.5, 1e-12);
	assert_close(log->offset, 10, 1e-12);
	const struct cvt_log_channel *n = cvt_log_find(log, "log.n_p_rpm"), *v = cvt_log_find(log, "v_kmh");
	assert_non_null(n);
	assert_non_null(v);
	assert_close(n->v[0], 3000, 1e-9);
	assert_close(n->v[1], 4000, 1e-9);
	assert_close(v->v[0], 20, 1e-9);
	assert_close(v->v[1], 30, 1e-9);
}

static void test_forms(void **state)
{
	(void)state;
	static const char *const forms[] = {
		"time,rpm,speed\n10,3000,20\n10.5,4000,30\n",
		"Time [ms];Engine RPM;GPS Speed (km/h)\r\n10000;3000;20\r\n10500;4000;30\r\n",
		"\xef\xbb\xbf\"Time (s)\",\"Engine Speed [rad/s]\",\"Vehicle Speed [m/s]\"\n"
		"10,314.1592653589793,5.555555555555556\n10.5,418.8790204786391,8.333333333333334\n",
		"TIME\tRPM (1/min)\tSPEED [mph]\n10\t3000\t12.42742384474668\n10.5\t4000\t18.64113576712002\n",
		"\"Interval\"|\"ms\"|0|0|1,\"RPM\"|\"\"|0|10000|10,\"Speed\"|\"kph\"|0|200|10\n"
		"10000,3000,20\n10500,4000,30\n",
		"t;n_p_rpm;v_kmh\n10;3000;20\n10,5;4000;30\n",  /* a decimal comma */
		"# logger 1.2\ntime,rpm,speed\n\n10,3000,20\n10.5,4000,30",  /* no last newline */
		"timestamp [us],engine_rpm,speed\n10000000,50 ,20\n10500000,66.66666666666667,30\n",
		"time,rpm,speed\r10,3000,20\r10.5,4000,30\r",  /* CR alone */
		"time,\"rpm\",speed\n10,\"3000\",20\n10.5,\"4000\",30\n",  /* quoted cells */
	};
	for (size_t k = 0; k < sizeof forms / sizeof forms[0]; k++) {
		struct cvt_log log;
		struct cvt_error err = { "" };
		int rc = parse(&log, forms[k], k == 7 ? "n_p_rpm=engine_rpm:Hz" : NULL, &err);
		if (rc)
			fail_msg("form %zu: %s", k, err.msg);
		expect_basic(&log);
		assert_non_null(strstr(log.notes, "-> log.n_p_rpm"));
		cvt_log_free(&log);
	}
}

static void test_map(void **state)
{
	(void)state;
	struct cvt_log log;
	struct cvt_error err;
	const char *text = "Stamp,Engine RPM,GPS Speed,Junk\n10000,3000,12.42742384474668,x\n"
			   "10500,4000,18.64113576712002,y\n";
	assert_int_equal(parse(&log, text, "n_p_rpm='Engine RPM',v_kmh='GPS Speed':mph,t=Stamp:ms", &err), 0);
	expect_basic(&log);
	assert_non_null(strstr(log.notes, "'GPS Speed' -> log.v_kmh (mph converted)"));
	cvt_log_free(&log);
	/* the shell took the quotes */
	assert_int_equal(parse(&log, text, "log.n_p_rpm=engine rpm,v_kmh=GPS Speed:mph,time=Stamp:ms", &err), 0);
	expect_basic(&log);
	cvt_log_free(&log);
}

static void test_missing_cells(void **state)
{
	(void)state;
	struct cvt_log log;
	struct cvt_error err;
	/* speed at half the rate of rpm: a missing value is missing, not zero */
	const char *text = "time,rpm,speed\n0,1000,10\n0.1,2000,\n0.2,3000,30\n0.3,,\n0.4,5000,50\n";
	assert_int_equal(parse(&log, text, NULL, &err), 0);
	const struct cvt_log_channel *v = cvt_log_find(&log, "v_kmh"), *n = cvt_log_find(&log, "n_p_rpm");
	assert_int_equal(v->count, 3);
	assert_int_equal(n->count, 4);
	assert_true(isnan(v->v[1]));
	assert_close(cvt_log_value_at(&log, v, 0.1, 0.25), 20, 1e-9);
	assert_close(cvt_log_value_at(&log, n, 0.35, 0.25), 4500, 1e-9);
	assert_true(isnan(cvt_log_value_at(&log, n, 0.35, 0.04)));   /* no sample near */
	assert_true(isnan(cvt_log_value_at(&log, n, 0.5, 1)));       /* past the end */
	cvt_log_free(&log);
}

static void test_wheel_and_throttle(void **state)
{
	(void)state;
	struct cvt_log log;
	struct cvt_error err;
	const char *text = "time,wheel rpm,TPS\n0,0,0\n1,100,80\n";
	assert_int_equal(parse(&log, text, NULL, &err), 0);
	const struct cvt_log_channel *v = cvt_log_find(&log, "v_kmh"), *th = cvt_log_find(&log, "throttle");
	assert_close(v->v[1], 100 * 2 * M_PI / 60 * 0.2 * 3.6, 1e-9);
	assert_close(th->v[1], 0.8, 1e-12);
	assert_non_null(strstr(log.notes, "through rw = 0.2 m"));
	assert_non_null(strstr(log.notes, "read as %"));
	const char *what;
	assert_close(cvt_log_launch(&log, &what), 0.0625, 1e-12);
	assert_string_equal(what, "throttle");
	cvt_log_free(&log);
	/* without a throttle the speed leaving 0.5 km/h */
	assert_int_equal(parse(&log, "t,v_kmh\n5,0\n6,1\n", NULL, &err), 0);
	assert_close(cvt_log_launch(&log, &what), 5.5, 1e-12);
	assert_string_equal(what, "v_kmh");
	cvt_log_free(&log);
}

static void expect_error(const char *text, const char *map, const char *want)
{
	struct cvt_log log;
	struct cvt_error err = { "" };
	if (parse(&log, text, map, &err) == 0)
		fail_msg("no error for %s (want %s)", text, want);
	if (!strstr(err.msg, want))
		fail_msg("got '%s', want '%s'", err.msg, want);
	cvt_log_free(&log);
}

static void test_errors(void **state)
{
	(void)state;
	expect_error("time,rpm\n0,100\n0.1,abc\n", NULL, "x.csv:3:5: 'abc' in column 'rpm' is not a number");
	expect_error("time;rpm\r\n0;100\r\n0.2;100\r\n0.1;100\r\n", NULL,
		     "x.csv:4:1: time 0.1 s goes backwards (line 3 has 0.2 s)");
	expect_error("time,rpm\n0,100\n,100\n", NULL, "x.csv:3:1: no time in column 'time'");
	expect_error("time,rpm\n0,100,7\n", NULL, "x.csv:2:7: a cell beyond the header's 2 columns");
	expect_error("time,Engine\n0,100\n", "n_p_rpm='Engine RPM'",
		     "'x.csv' has no column 'Engine RPM' (it has: time, Engine)");
	expect_error("time,rpm\n0,100\n", "n_p_rmp=rpm", "--map: unknown channel 'n_p_rmp' (did you mean 'n_p_rpm'?)");
	expect_error("time,rpm\n0,100\n", "n_p_rpm", "--map 'n_p_rpm': expected CHANNEL=COLUMN[:UNIT]");
	expect_error("time,speed [furlong/h]\n0,100\n", NULL,
		     "x.csv:1:6: unit 'furlong/h' of column 'speed [furlong/h]' is not one of km/h, mph, m/s");
	expect_error("stamp,rpm\n0,100\n", NULL, "x.csv:1: no time column (it has: stamp, rpm)");
	expect_error("time,foo\n0,100\n", NULL, "x.csv:1: no column is a channel (it has: time, foo)");
	expect_error("time,rpm\n", NULL, "x.csv: no usable rows (a header and no data)");
	expect_error("", NULL, "x.csv: no header line");
	expect_error("time,rpm\n0,\n1,\n", NULL, "x.csv: no usable rows (every channel's cells are empty)");
	expect_error("time,rpm\n0,\"1\"00\"\n", NULL, "x.csv:2");
}

static void test_file(void **state)
{
	(void)state;
	char path[] = "/tmp/cvt-log-XXXXXX";
	int fd = mkstemp(path);
	assert_true(fd >= 0);
	FILE *fp = fdopen(fd, "w");
	fputs("time,rpm,speed\n10,3000,20\n10.5,4000,30\n", fp);
	fclose(fp);
	struct cvt_log log;
	struct cvt_error err;
	assert_int_equal(cvt_log_read(&log, path, &plain, &err), 0);
	expect_basic(&log);
	cvt_log_free(&log);
	remove(path);
	assert_int_equal(cvt_log_read(&log, path, &plain, &err), -1);
	assert_non_null(strstr(err.msg, "cannot open '/tmp/cvt-log-"));
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_forms),
		cmocka_unit_test(test_map),
		cmocka_unit_test(test_missing_cells),
		cmocka_unit_test(test_wheel_and_throttle),
		cmocka_unit_test(test_errors),
		cmocka_unit_test(test_file),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
