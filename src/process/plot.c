#include "cvtbench/process/plot.h"
#include "cvtbench/process/outfile.h"
#include "cvtbench/core/channels.h"
#include "cvtbench/core/strbuf.h"

#include <errno.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

int cvt_plot_format_for(const char *path, enum cvt_plot_format *f, struct cvt_error *err)
{
	size_t n = strlen(path);
	if (n > 4 && !strcasecmp(path + n - 4, ".png")) {
		*f = CVT_PLOT_PNG;
		return 0;
	}
	if (n > 4 && !strcasecmp(path + n - 4, ".svg")) {
		*f = CVT_PLOT_SVG;
		return 0;
	}
	return cvt_error_set(err, "output '%s' must end in .png or .svg", path);
}

static void add_quoted(struct cvt_strbuf *b, const char *text)
{
	cvt_strbuf_addch(b, '\'');
	size_t k = 0;
	for (const unsigned char *c = (const unsigned char *)text;
	     *c && (k < CVT_PLOT_TEXT_MAX || (*c & 0xc0) == 0x80); c++, k++) {
		/* (a cut never splits a UTF-8 sequence) */
		if (*c == '\'')
			cvt_strbuf_adds(b, "''");
		else if (*c < 0x20 || *c == 0x7f)
			cvt_strbuf_addch(b, '?');
		else
			cvt_strbuf_addch(b, (char)*c);
	}
	cvt_strbuf_addch(b, '\'');
}

size_t cvt_plot_quote(const char *text, char *buf, size_t size)
{
	struct cvt_strbuf b;
	cvt_strbuf_init_fixed(&b, buf, size);
	add_quoted(&b, text);
	return b.len;
}

static void add_number(struct cvt_strbuf *b, double v)
{
	if (isfinite(v))
		cvt_strbuf_addf(b, "%.10g", v);
	else
		cvt_strbuf_adds(b, "NaN");
}

static void terminal(struct cvt_strbuf *b, const struct cvt_plot *pl)
{
	int w = pl->width, h = pl->height;
	switch (pl->format) {
	case CVT_PLOT_DUMB:
		cvt_strbuf_addf(b, "set terminal dumb size %d,%d noenhanced\n", w ? w : 100, h ? h : 30);
		break;
	case CVT_PLOT_PNG:
		/* pngcairo draws anti-aliased lines; the plain png terminal is the fallback */
		cvt_strbuf_addf(b, "if (strstrt(GPVAL_TERMINALS, 'pngcairo') > 0) {\n"
				   "  set terminal pngcairo size %d,%d noenhanced font ',10'\n"
				   "} else {\n"
				   "  set terminal png size %d,%d noenhanced\n"
				   "}\n", w ? w : 900, h ? h : 560, w ? w : 900, h ? h : 560);
		break;
	case CVT_PLOT_SVG:
		cvt_strbuf_addf(b, "set terminal svg size %d,%d noenhanced font 'sans,12'\n",
				w ? w : 900, h ? h : 560);
		break;
	}
}

static void label(struct cvt_strbuf *b, const char *what, const char *text)
{
	if (!text)
		return;
	cvt_strbuf_addf(b, "set %s ", what);
	add_quoted(b, text);
	cvt_strbuf_adds(b, " noenhanced\n");
}

char *cvt_plot_script(const struct cvt_plot *pl, size_t *len, struct cvt_error *err)
{
	if (pl->ncurves == 0) {
		cvt_error_set(err, "nothing to plot");
		return NULL;
	}
	struct cvt_strbuf b = CVT_STRBUF_INIT;
	cvt_strbuf_adds(&b, "# cvtbench plot\nset encoding utf8\n");
	terminal(&b, pl);
	label(&b, "title", pl->title);
	label(&b, "xlabel", pl->xlabel);
	label(&b, "ylabel", pl->ylabel);
	cvt_strbuf_adds(&b, "set grid\nset key outside right top noenhanced\nset datafile missing 'NaN'\nset autoscale xfix\n");
	if (pl->has_xrange) {
		cvt_strbuf_adds(&b, "set xrange [");
		add_number(&b, pl->xmin);
		cvt_strbuf_adds(&b, ":");
		add_number(&b, pl->xmax);
		cvt_strbuf_adds(&b, "]\n");
	}
	if (pl->has_yrange) {
		cvt_strbuf_adds(&b, "set yrange [");
		add_number(&b, pl->ymin);
		cvt_strbuf_adds(&b, ":");
		add_number(&b, pl->ymax);
		cvt_strbuf_adds(&b, "]\n");
	}
	cvt_strbuf_adds(&b, "plot ");
	for (size_t k = 0; k < pl->ncurves; k++) {
		if (pl->curves[k].points)
			/* measured points: their own glyph beside the lines */
			cvt_strbuf_addf(&b, "%s'-' using 1:2 with points pt %s ps %s", k ? ", \\\n     " : "",
					pl->format == CVT_PLOT_DUMB ? "'o'" : "7", pl->format == CVT_PLOT_DUMB ? "1" : "0.4");
		else
			cvt_strbuf_addf(&b, "%s'-' using 1:2 with lines lw %s", k ? ", \\\n     " : "",
					pl->format == CVT_PLOT_DUMB ? "1" : "1.5");
		if (pl->curves[k].title) {
			cvt_strbuf_adds(&b, " title ");
			add_quoted(&b, pl->curves[k].title);
			cvt_strbuf_adds(&b, " noenhanced");
		} else {
			cvt_strbuf_adds(&b, " notitle");
		}
	}
	cvt_strbuf_adds(&b, "\n");
	for (size_t k = 0; k < pl->ncurves; k++) {
		const struct cvt_plot_curve *c = &pl->curves[k];
		size_t st = c->stride ? c->stride : 1;
		for (size_t i = 0; i < c->n; i++) {
			add_number(&b, c->x[i * st]);
			cvt_strbuf_adds(&b, " ");
			add_number(&b, c->y[i * st]);
			cvt_strbuf_adds(&b, "\n");
		}
		cvt_strbuf_adds(&b, "e\n");
	}
	char *script = cvt_strbuf_detach(&b, len);
	if (!script)
		cvt_error_set(err, "out of memory for the gnuplot script");
	return script;
}

int cvt_plot_find_gnuplot(char *buf, size_t size)
{
	const char *path = getenv("PATH");
	if (!path || !*path)
		return -1;
	const char *dir = path;
	for (;;) {
		const char *end = strchr(dir, ':');
		size_t dlen = end ? (size_t)(end - dir) : strlen(dir);
		int n = dlen ? snprintf(buf, size, "%.*s/gnuplot", (int)dlen, dir)
			     : snprintf(buf, size, "./gnuplot");
		struct stat st;
		if (n > 0 && (size_t)n < size && stat(buf, &st) == 0 && S_ISREG(st.st_mode) &&
		    access(buf, X_OK) == 0)
			return 0;
		if (!end)
			return -1;
		dir = end + 1;
	}
}

int cvt_plot_run(const char *script, size_t len, int out_fd, struct cvt_error *err)
{
	char exe[4096];
	if (cvt_plot_find_gnuplot(exe, sizeof exe))
		return cvt_error_set(err, "gnuplot not found on PATH (install gnuplot, e.g. 'apt-get install gnuplot-nox')");
	int in[2];
	if (pipe(in))
		return cvt_error_set(err, "cannot start gnuplot: %s", strerror(errno));
	fflush(NULL);
	pid_t pid = fork();
	if (pid < 0) {
		int e = errno;
		close(in[0]);
		close(in[1]);
		return cvt_error_set(err, "cannot start gnuplot: %s", strerror(e));
	}
	if (pid == 0) {
		if (dup2(in[0], 0) < 0 || (out_fd != 1 && dup2(out_fd, 1) < 0))
			_exit(126);
		close(in[0]);
		close(in[1]);
		if (out_fd != 1)
			close(out_fd);
		char *args[] = { "gnuplot", NULL };
		execv(exe, args);
		_exit(127);
	}
	close(in[0]);
	void (*old)(int) = signal(SIGPIPE, SIG_IGN);
	const char *p = script;
	size_t left = len;
	int write_failed = 0;
	while (left > 0) {
		ssize_t w = write(in[1], p, left);
		if (w < 0) {
			if (errno == EINTR)
				continue;
			write_failed = 1; /* gnuplot stopped reading: its status says why */
			break;
		}
		p += w;
		left -= (size_t)w;
	}
	close(in[1]);
	signal(SIGPIPE, old);
	int st = 0;
	while (waitpid(pid, &st, 0) < 0) {
		if (errno != EINTR)
			return cvt_error_set(err, "gnuplot: cannot wait for it: %s", strerror(errno));
	}
	if (WIFSIGNALED(st))
		return cvt_error_set(err, "gnuplot died: signal %d", WTERMSIG(st));
	if (WEXITSTATUS(st) == 127)
		return cvt_error_set(err, "cannot run '%s'", exe);
	if (WEXITSTATUS(st) != 0)
		return cvt_error_set(err, "gnuplot failed (exit status %d)", WEXITSTATUS(st));
	if (write_failed)
		return cvt_error_set(err, "gnuplot stopped reading its script");
	return 0;
}

/*
 * gnuplot exits 0 even when its writes failed (a full disk, a file-size
 * limit): the figure must end as its format ends -- PNG with the IEND
 * chunk, SVG with </svg> -- or it is not committed.
 */
static int figure_check(FILE *fp, enum cvt_plot_format f, const char *path, struct cvt_error *err)
{
	static const unsigned char iend[12] = { 0, 0, 0, 0, 'I', 'E', 'N', 'D', 0xae, 0x42, 0x60, 0x82 };
	struct stat st;
	unsigned char tail[64];
	int fd = fileno(fp);
	if (fstat(fd, &st))
		return cvt_error_set(err, "cannot write '%s': %s", path, strerror(errno));
	if (st.st_size == 0)
		return cvt_error_set(err, "gnuplot wrote nothing for '%s'", path);
	size_t n = st.st_size < (off_t)sizeof tail ? (size_t)st.st_size : sizeof tail;
	ssize_t got = pread(fd, tail, n, st.st_size - (off_t)n);
	if (got != (ssize_t)n)
		return cvt_error_set(err, "cannot write '%s': %s", path,
				     got < 0 ? strerror(errno) : "short read");
	int whole = 0;
	if (f == CVT_PLOT_PNG)
		whole = n >= sizeof iend && !memcmp(tail + n - sizeof iend, iend, sizeof iend);
	else if (f == CVT_PLOT_SVG)
		for (size_t k = 0; k + 6 <= n && !whole; k++)
			whole = !memcmp(tail + k, "</svg>", 6);
	else
		whole = 1;
	if (!whole)
		return cvt_error_set(err, "cannot write '%s': gnuplot's output is incomplete (%lld bytes; "
				     "a full disk or a file-size limit?)", path, (long long)st.st_size);
	return 0;
}

/* The scratch file into a device or FIFO target. */
static int copy_stage(FILE *from, FILE *to, const char *path, struct cvt_error *err)
{
	char buf[8192];
	size_t n;
	rewind(from);
	errno = 0;
	while ((n = fread(buf, 1, sizeof buf, from)) > 0)
		if (fwrite(buf, 1, n, to) != n)
			return cvt_error_set(err, "cannot write '%s': %s", path, strerror(errno ? errno : EIO));
	if (ferror(from))
		return cvt_error_set(err, "cannot write '%s': scratch file: %s", path, strerror(errno ? errno : EIO));
	if (fflush(to))
		return cvt_error_set(err, "cannot write '%s': %s", path, strerror(errno ? errno : EIO));
	return 0;
}

int cvt_plot_write(const char *script, size_t len, enum cvt_plot_format format,
		   const char *path, int *not_created, struct cvt_error *err)
{
	*not_created = 0;
	struct cvt_outfile of;
	if (cvt_outfile_open(&of, path, err)) {
		*not_created = 1;
		return -1;
	}
	fflush(of.fp);
	/* gnuplot writes a regular file (our temporary; for a device or FIFO
	 * target a scratch file, copied over by us), so that its output can be
	 * checked whole and a write error is ours to see */
	FILE *stage = of.tmp ? of.fp : tmpfile();
	int own_stage = stage && stage != of.fp;
	int rc = 0;
	if (!stage)
		rc = cvt_error_set(err, "cannot write '%s': no scratch file: %s", path, strerror(errno));
	else if (cvt_plot_run(script, len, fileno(stage), err) ||
		 figure_check(stage, format, path, err) ||
		 (own_stage && copy_stage(stage, of.fp, path, err)))
		rc = -1;
	if (rc)
		cvt_outfile_abort(&of);
	else
		rc = cvt_outfile_commit(&of, err);
	if (own_stage)
		fclose(stage);
	return rc;
}
