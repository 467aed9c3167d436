/*
 * Spectrum on synthetic signals with known answers: amplitude scaling of a
 * unit sine (both windows), mean removal, two sines, the window's effect on
 * leakage, zero padding, the peak finder's interpolation and bad input.
 */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdlib.h>

#include "cvtbench/analysis/spectrum.h"

#include "cvtbench/core/constants.h"

static double *sines(size_t n, double dt, double offset, int m,
		     const double *amp, const double *freq, const double *phase)
{
	double *x = malloc(n * sizeof *x);
	assert_non_null(x);
	for (size_t j = 0; j < n; j++) {
		double t = (double)j * dt;
		x[j] = offset;
		for (int k = 0; k < m; k++)
			x[j] += amp[k] * sin(2 * CVT_PI * freq[k] * t + phase[k]);
	}
	return x;
}

/* Bin of frequency f in s (nearest). */
static size_t bin(const struct cvt_spectrum *s, double f)
{
	return (size_t)lround(f / s->df);
}

static void test_unit_sine_gives_one(void **state)
{
	(void)state;
	/* 1000 samples at 1 ms; 12 Hz is bin 12 (df = 1 Hz); offset 3 removed */
	double a = 1, f = 12, ph = 0.3;
	double *x = sines(1000, 1e-3, 3.0, 1, &a, &f, &ph);
	for (int w = 0; w < 2; w++) {
		struct cvt_spectrum s;
		assert_int_equal(cvt_spectrum_compute(x, 1000, 1e-3, (enum cvt_window)w, 0, &s, NULL), 0);
		assert_int_equal(s.nbins, 501);
		assert_true(fabs(s.df - 1.0) < 1e-12);
		assert_true(fabs(s.amp[12] - 1.0) < 1e-9);
		assert_true(s.amp[0] < 1e-9); /* mean removed */
		if (w == CVT_WINDOW_NONE) {
			/* on a bin, no leakage at all without a window */
			assert_true(s.amp[11] < 1e-9 && s.amp[13] < 1e-9 && s.amp[100] < 1e-9);
		} else {
			/* Hann spreads a bin-centred sine over its neighbours, half each */
			assert_true(fabs(s.amp[11] - 0.5) < 1e-9 && fabs(s.amp[13] - 0.5) < 1e-9);
			assert_true(s.amp[15] < 1e-9);
		}
		assert_true(fabs(cvt_spectrum_peak(&s, NULL) - 12.0) < 1e-9);
		cvt_spectrum_free(&s);
	}
	free(x);
}

static void test_two_sines(void **state)
{
	(void)state;
	double a[2] = { 0.7, 2.5 }, f[2] = { 5, 40 }, ph[2] = { 1.0, -0.4 };
	double *x = sines(2000, 5e-4, -1.0, 2, a, f, ph); /* 1 s, df = 1 Hz */
	struct cvt_spectrum s;
	assert_int_equal(cvt_spectrum_compute(x, 2000, 5e-4, CVT_WINDOW_HANN, 0, &s, NULL), 0);
	assert_true(fabs(s.amp[bin(&s, 5)] - 0.7) < 1e-9);
	assert_true(fabs(s.amp[bin(&s, 40)] - 2.5) < 1e-9);
	double amp;
	assert_true(fabs(cvt_spectrum_peak(&s, &amp) - 40.0) < 1e-9); /* the larger */
	assert_true(fabs(amp - 2.5) < 1e-9);
	assert_true(fabs(s.nbins * s.df - 1001.0) < 1e-9); /* Nyquist 1000 Hz is the last bin */
	cvt_spectrum_free(&s);
	free(x);
}

/*
 * Off-bin sine (10.5 cycles in the record). Scalloping at half a bin: the
 * rectangular window keeps sinc(1/2) = 2/pi = 0.637 of the amplitude at the
 * nearest bins, Hann sinc(1/2) / (1 - 1/4) = 0.849. Leakage 19.5 bins away:
 * rectangular about 1/(19.5 pi) = 1.6 % (less the image of -10.5 Hz), Hann
 * that divided by 19.5^2 - 1.
 */
static void test_window_effect(void **state)
{
	(void)state;
	double a = 1, f = 10.5, ph = 0;
	double *x = sines(1000, 1e-3, 0, 1, &a, &f, &ph);
	struct cvt_spectrum rect, hann;
	assert_int_equal(cvt_spectrum_compute(x, 1000, 1e-3, CVT_WINDOW_NONE, 0, &rect, NULL), 0);
	assert_int_equal(cvt_spectrum_compute(x, 1000, 1e-3, CVT_WINDOW_HANN, 0, &hann, NULL), 0);
	assert_true(rect.amp[30] > 0.005 && rect.amp[30] < 0.03);
	assert_true(hann.amp[30] < 1e-4);
	assert_true(fabs(rect.amp[10] - 2 / CVT_PI) < 0.03); /* the image adds 1.5 % */
	assert_true(fabs(hann.amp[10] - (2 / CVT_PI) / 0.75) < 0.01);
	/* the interpolated peak of the Hann spectrum lands near 10.5 Hz */
	assert_true(fabs(cvt_spectrum_peak(&hann, NULL) - 10.5) < 0.02);
	cvt_spectrum_free(&rect);
	cvt_spectrum_free(&hann);
	free(x);
}

static void test_zero_padding_keeps_amplitude(void **state)
{
	(void)state;
	double a = 0.25, f = 8, ph = 0.1;
	double *x = sines(1000, 1e-3, 0, 1, &a, &f, &ph);
	struct cvt_spectrum s;
	assert_int_equal(cvt_spectrum_compute(x, 1000, 1e-3, CVT_WINDOW_HANN, 4000, &s, NULL), 0);
	assert_int_equal(s.nfft, 4000);
	assert_true(fabs(s.df - 0.25) < 1e-12);
	assert_true(fabs(s.amp[32] - 0.25) < 1e-9); /* 8 Hz = bin 32 of the padded grid */
	assert_true(fabs(cvt_spectrum_peak(&s, NULL) - 8.0) < 1e-3);
	cvt_spectrum_free(&s);
	free(x);
}

static void test_peak_interpolation(void **state)
{
	(void)state;
	/* 7.3 Hz over 2 s (df 0.5 Hz): bins at 7.0 and 7.5, interpolation finds 7.3 */
	double a = 1, f = 7.3, ph = 0.7;
	double *x = sines(2000, 1e-3, 0, 1, &a, &f, &ph);
	struct cvt_spectrum s;
	assert_int_equal(cvt_spectrum_compute(x, 2000, 1e-3, CVT_WINDOW_HANN, 0, &s, NULL), 0);
	assert_true(fabs(cvt_spectrum_peak(&s, NULL) - 7.3) < 0.01);
	cvt_spectrum_free(&s);
	free(x);
}

static void test_no_peak(void **state)
{
	(void)state;
	double x[64];
	for (int j = 0; j < 64; j++)
		x[j] = 2.0 * j; /* a ramp: leakage falls monotonically from 0 Hz */
	struct cvt_spectrum s;
	assert_int_equal(cvt_spectrum_compute(x, 64, 0.01, CVT_WINDOW_NONE, 0, &s, NULL), 0);
	double amp = -1;
	assert_true(cvt_spectrum_peak(&s, &amp) == 0 && amp == 0);
	cvt_spectrum_free(&s);
	for (int j = 0; j < 64; j++)
		x[j] = 5.0; /* constant: all zero after the mean is removed */
	assert_int_equal(cvt_spectrum_compute(x, 64, 0.01, CVT_WINDOW_HANN, 0, &s, NULL), 0);
	assert_true(cvt_spectrum_peak(&s, &amp) == 0 && amp == 0);
	cvt_spectrum_free(&s);
}

static void test_bad_input(void **state)
{
	(void)state;
	struct cvt_error err;
	double x[4] = { 1, 2, NAN, 4 };
	struct cvt_spectrum s;
	assert_int_equal(cvt_spectrum_compute(x, 1, 0.1, CVT_WINDOW_HANN, 0, &s, &err), -1);
	assert_string_equal(err.msg, "a spectrum needs at least 2 samples (got 1)");
	assert_null(s.amp);
	assert_int_equal(cvt_spectrum_compute(x, 4, 0.1, CVT_WINDOW_HANN, 0, &s, &err), -1);
	assert_string_equal(err.msg, "sample 2 is not finite");
	assert_int_equal(cvt_spectrum_compute(x, 2, 0, CVT_WINDOW_HANN, 0, &s, &err), -1);
	assert_int_equal(cvt_spectrum_compute(x, 2, 0.1, CVT_WINDOW_HANN, 1, &s, &err), -1);
	enum cvt_window w;
	assert_int_equal(cvt_window_parse("hann", &w, &err), 0);
	assert_int_equal(w, CVT_WINDOW_HANN);
	assert_int_equal(cvt_window_parse("none", &w, &err), 0);
	assert_int_equal(w, CVT_WINDOW_NONE);
	assert_int_equal(cvt_window_parse("hamming", &w, &err), -1);
	assert_string_equal(err.msg, "unknown window 'hamming' (expected hann or none)");
	assert_int_equal(cvt_next_pow2(1), 1);
	assert_int_equal(cvt_next_pow2(1000), 1024);
	assert_int_equal(cvt_next_pow2(1024), 1024);
}

/* An odd length: no Nyquist bin; amplitude still exact on a bin. */
static void test_odd_length(void **state)
{
	(void)state;
	double a = 1.5, f = 3, ph = 0;
	double *x = sines(999, 1.0 / 999, 0, 1, &a, &f, &ph); /* 1 s, df 1 Hz */
	struct cvt_spectrum s;
	assert_int_equal(cvt_spectrum_compute(x, 999, 1.0 / 999, CVT_WINDOW_NONE, 0, &s, NULL), 0);
	assert_int_equal(s.nbins, 500);
	assert_true(fabs(s.amp[3] - 1.5) < 1e-9);
	cvt_spectrum_free(&s);
	free(x);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_unit_sine_gives_one),
		cmocka_unit_test(test_two_sines),
		cmocka_unit_test(test_window_effect),
		cmocka_unit_test(test_zero_padding_keeps_amplitude),
		cmocka_unit_test(test_peak_interpolation),
		cmocka_unit_test(test_no_peak),
		cmocka_unit_test(test_bad_input),
		cmocka_unit_test(test_odd_length),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
