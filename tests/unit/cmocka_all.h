/* cmocka needs these before it; every unit test includes this instead. */
#ifndef CVT_TEST_CMOCKA_ALL_H
#define CVT_TEST_CMOCKA_ALL_H
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>
#include <math.h>

/* |got - want| <= tol, with the numbers in the failure message. */
#define assert_close(got, want, tol) \
	do { \
		double g_ = (got), w_ = (want), t_ = (tol); \
		if (!(fabs(g_ - w_) <= t_)) \
			fail_msg("%s = %.17g, expected %.17g within %.3g (off by %.3g)", #got, g_, w_, t_, \
				 fabs(g_ - w_)); \
	} while (0)
#endif
