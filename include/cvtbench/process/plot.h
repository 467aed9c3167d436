/*
 * Figures through gnuplot. The script is built in memory from numbers we
 * format and strings we quote, then piped to a `gnuplot` found on PATH,
 * started without a shell (fork + execv). No file name ever reaches
 * gnuplot: the image goes to gnuplot's standard output, which the caller
 * connects to its output file (outfile.h: temp + rename) or to stdout.
 *
 * Quoting. Every caller string (title, axis labels, legend entries: often
 * file names) becomes a gnuplot single-quoted string: a quote is doubled,
 * control characters (newline, CR, tab, ...) and DEL become '?', and text
 * is cut at CVT_PLOT_TEXT_MAX bytes. Inside single quotes gnuplot does no
 * backquote substitution, no macro (@) expansion and no backslash escapes,
 * and every string is marked noenhanced, so names holding quotes,
 * backticks, `system(`, `$(`, `@var` or newlines print as written and run
 * nothing.
 */
#ifndef CVTBENCH_PLOT_H
#define CVTBENCH_PLOT_H

#include <stddef.h>
#include "cvtbench/core/error.h"

#define CVT_PLOT_TEXT_MAX 200

enum cvt_plot_format { CVT_PLOT_DUMB, CVT_PLOT_PNG, CVT_PLOT_SVG };

/* From a file name: ".png" or ".svg" (case-insensitive); else fails. */
int cvt_plot_format_for(const char *path, enum cvt_plot_format *f,
			struct cvt_error *err);

/*
 * One curve: n points (x[k * stride], y[k * stride]). Non-finite values
 * are written as NaN, which gnuplot leaves out (a gap in the line).
 */
struct cvt_plot_curve {
	const char *title;        /* legend; NULL: none */
	const double *x, *y;
	size_t n, stride;
	int points;               /* drawn as points (a measured log), not a line */
};

struct cvt_plot {
	enum cvt_plot_format format;
	int width, height;        /* pixels (png, svg) or characters (dumb); 0: default */
	const char *title, *xlabel, *ylabel;   /* may be NULL */
	int has_xrange, has_yrange;
	double xmin, xmax, ymin, ymax;
	const struct cvt_plot_curve *curves;
	size_t ncurves;
};

/*
 * Writes text as a quoted gnuplot string (with its quotes) into buf and
 * returns the length it needs, like snprintf.
 */
size_t cvt_plot_quote(const char *text, char *buf, size_t size);

/* The whole gnuplot script with its inline data; malloc'ed, *len its length.
 * NULL (err filled) when out of memory or with no curves. */
char *cvt_plot_script(const struct cvt_plot *pl, size_t *len, struct cvt_error *err);

/* Looks for an executable `gnuplot` in $PATH; 0 with its path in buf. */
int cvt_plot_find_gnuplot(char *buf, size_t size);

/*
 * Runs gnuplot with script on its standard input and out_fd as its standard
 * output (its stderr is ours). Fails with "gnuplot not found on PATH ..."
 * when there is none, or when it cannot be started or exits non-zero.
 */
int cvt_plot_run(const char *script, size_t len, int out_fd, struct cvt_error *err);

/*
 * Runs gnuplot with the script into the file at path (outfile.h: a
 * temporary renamed into place) and commits it only when gnuplot succeeded
 * and the figure ends as its format ends (PNG's IEND chunk, </svg>):
 * gnuplot exits 0 even when its own writes fail. A device or FIFO target
 * gets a checked scratch file's copy. Returns 0, or -1 with err filled and
 * *not_created set when the output could not even be created (nothing ran).
 */
int cvt_plot_write(const char *script, size_t len, enum cvt_plot_format format,
		   const char *path, int *not_created, struct cvt_error *err);

#endif
