/* The one string builder (include/cvtbench/core/strbuf.h): growing text
 * with printf and bytes, reset and release, detach's ownership, and the
 * fixed kind's snprintf-like cut, which cvt_command_format and
 * cvt_plot_quote rely on. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>

#include <stdlib.h>
#include <string.h>

#include "cvtbench/core/strbuf.h"

static void test_growing_appends(void **state)
{
	(void)state;
	struct cvt_strbuf sb = CVT_STRBUF_INIT;
	cvt_strbuf_adds(&sb, "ratio");
	cvt_strbuf_addch(&sb, '=');
	cvt_strbuf_addf(&sb, "%.3f %s", 2.5, "x");
	cvt_strbuf_add(&sb, "abcdef", 3);
	assert_string_equal(sb.buf, "ratio=2.500 xabc");
	assert_int_equal(sb.len, strlen("ratio=2.500 xabc"));
	assert_false(sb.failed);
	/* a long printf after short ones: grown and written once, whole */
	char big[5000];
	memset(big, 'q', sizeof big - 1);
	big[sizeof big - 1] = '\0';
	cvt_strbuf_addf(&sb, "<%s>", big);
	assert_int_equal(sb.len, 16 + 2 + 4999);
	assert_int_equal(strlen(sb.buf), sb.len);
	assert_memory_equal(sb.buf, "ratio=2.500 xabc<qqq", 20);
	assert_int_equal(sb.buf[sb.len - 1], '>');
	assert_true(sb.alloc > sb.len);
	cvt_strbuf_release(&sb);
	assert_null(sb.buf);
	assert_int_equal(sb.len, 0);
	assert_int_equal(sb.alloc, 0);
}

static void test_many_small_appends(void **state)
{
	(void)state;
	struct cvt_strbuf sb = CVT_STRBUF_INIT;
	for (int k = 0; k < 10000; k++)
		cvt_strbuf_addf(&sb, "%d,", k % 10);
	assert_int_equal(sb.len, 20000);
	for (size_t k = 0; k < sb.len; k += 2) {
		assert_int_equal(sb.buf[k], '0' + (int)(k / 2 % 10));
		assert_int_equal(sb.buf[k + 1], ',');
	}
	assert_int_equal(sb.buf[sb.len], '\0');
	cvt_strbuf_release(&sb);
}

static void test_reset_keeps_memory(void **state)
{
	(void)state;
	struct cvt_strbuf sb = CVT_STRBUF_INIT;
	cvt_strbuf_adds(&sb, "first text");
	char *mem = sb.buf;
	size_t alloc = sb.alloc;
	cvt_strbuf_reset(&sb);
	assert_int_equal(sb.len, 0);
	assert_string_equal(sb.buf, "");
	cvt_strbuf_adds(&sb, "2nd");
	assert_ptr_equal(sb.buf, mem);
	assert_int_equal(sb.alloc, alloc);
	assert_string_equal(sb.buf, "2nd");
	cvt_strbuf_release(&sb);
}

static void test_detach_gives_the_text_away(void **state)
{
	(void)state;
	struct cvt_strbuf sb = CVT_STRBUF_INIT;
	size_t len = 99;
	/* nothing added: still a string the caller frees */
	char *s = cvt_strbuf_detach(&sb, &len);
	assert_non_null(s);
	assert_string_equal(s, "");
	assert_int_equal(len, 0);
	free(s);
	cvt_strbuf_addf(&sb, "e\n%d", 7);
	s = cvt_strbuf_detach(&sb, &len);
	assert_string_equal(s, "e\n7");
	assert_int_equal(len, 3);
	/* the builder starts over and no longer points at s */
	assert_null(sb.buf);
	assert_int_equal(sb.len, 0);
	cvt_strbuf_adds(&sb, "other");
	assert_string_equal(s, "e\n7");
	free(s);
	cvt_strbuf_release(&sb);
}

static void test_failure_sticks(void **state)
{
	(void)state;
	struct cvt_strbuf sb = CVT_STRBUF_INIT;
	cvt_strbuf_adds(&sb, "kept");
	/* a length no block can hold: refused before any copy */
	cvt_strbuf_add(&sb, "x", SIZE_MAX - 2);
	assert_true(sb.failed);
	assert_string_equal(sb.buf, "kept");
	assert_int_equal(sb.len, 4);
	cvt_strbuf_addf(&sb, "%d", 5);
	cvt_strbuf_addch(&sb, 'y');
	assert_string_equal(sb.buf, "kept");
	size_t len = 1;
	assert_null(cvt_strbuf_detach(&sb, &len));
	assert_int_equal(len, 0);
	assert_null(sb.buf);
	assert_false(sb.failed);
}

static void test_fixed_cuts_as_snprintf(void **state)
{
	(void)state;
	char buf[8];
	struct cvt_strbuf sb;
	cvt_strbuf_init_fixed(&sb, buf, sizeof buf);
	assert_string_equal(buf, "");
	cvt_strbuf_adds(&sb, "at ");
	cvt_strbuf_addf(&sb, "%d set", 12);
	cvt_strbuf_addch(&sb, 'x');
	cvt_strbuf_adds(&sb, " more");
	/* snprintf(buf, 8, "at %d setx more", 12) */
	assert_int_equal(sb.len, strlen("at 12 setx more"));
	assert_string_equal(buf, "at 12 s");
	assert_ptr_equal(sb.buf, buf);
	/* release never frees the caller's buffer */
	cvt_strbuf_release(&sb);
	assert_ptr_equal(sb.buf, buf);
	assert_string_equal(buf, "");
	/* size 0: nothing written (buf may be NULL), the length still counted */
	cvt_strbuf_init_fixed(&sb, NULL, 0);
	cvt_strbuf_addf(&sb, "%s", "abc");
	cvt_strbuf_addch(&sb, 'd');
	assert_int_equal(sb.len, 4);
	/* exactly fitting text is whole */
	char four[4];
	cvt_strbuf_init_fixed(&sb, four, sizeof four);
	cvt_strbuf_adds(&sb, "ab");
	cvt_strbuf_addch(&sb, 'c');
	assert_string_equal(four, "abc");
	cvt_strbuf_addch(&sb, 'd');
	assert_string_equal(four, "abc");
	assert_int_equal(sb.len, 4);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_growing_appends),
		cmocka_unit_test(test_many_small_appends),
		cmocka_unit_test(test_reset_keeps_memory),
		cmocka_unit_test(test_detach_gives_the_text_away),
		cmocka_unit_test(test_failure_sticks),
		cmocka_unit_test(test_fixed_cuts_as_snprintf),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
