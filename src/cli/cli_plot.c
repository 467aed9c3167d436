/*
 * cvtbench plot: one figure through gnuplot, one curve per input and
 * channel. An input is a scenario (run headless, sampled every DT) or a
 * CSV file (a sweep's or a spectrum's output, `run --csv`), whose columns
 * are found by their header names. Axis labels carry the channel's display
 * unit (channels.h), a summary key's or a parameter's unit.
 *
 * With -o FILE.png|.svg gnuplot's output goes to a temporary file renamed
 * into place when gnuplot succeeded and its output ends as a whole PNG or
 * SVG does; without -o a text plot (gnuplot's dumb terminal) goes to
 * stdout. Without gnuplot on PATH: exit 1, nothing runs. Exit 2 when -o
 * cannot be created, 1 when writing it fails; SIGINT/SIGTERM/SIGHUP remove
 * the temporary (cvt_outfile_catch_signals).
 */
#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "cvtbench/core/channels.h"
#include "cvtbench/cli/cli.h"
#include "cvtbench/process/outfile.h"
#include "cvtbench/process/plot.h"
#include "cvtbench/analysis/summary.h"
#include "cvtbench/analysis/sweep.h"

#define MAX_SETS 256
#define MAX_INPUTS 32
#define MAX_CHANNELS 8
#define CSV_MAX_BYTES (256L << 20)

/* One input's data: ncol named columns, n rows, row-major. */
struct table {
	char label[128];
	char **names;
	size_t ncol, n;
	double *v;
	struct cvt_samples smp;   /* scenario inputs: the storage behind v */
	char *text;               /* CSV inputs: the file, names point into it */
};

static void table_free(struct table *t)
{
	if (t->text) {
		free(t->v);
		free(t->text);
	} else {
		cvt_samples_free(&t->smp);
	}
	free(t->names);
	memset(t, 0, sizeof *t);
}

static long table_col(const struct table *t, const char *name)
{
	for (size_t k = 0; k < t->ncol; k++)
		if (!strcmp(t->names[k], name))
			return (long)k;
	return -1;
}

/* "INPUT has no column 'X' (did you mean 'Y'?)" or with the column list. */
static int no_column(const struct table *t, const char *path, const char *name)
{
	const char *names[64 + 1];
	size_t n = t->ncol < 64 ? t->ncol : 64;
	char list[512] = "";
	size_t used = 0;
	for (size_t k = 0; k < n; k++) {
		names[k] = t->names[k];
		int w = snprintf(list + used, sizeof list - used, "%s%s", k ? ", " : "", t->names[k]);
		if (w > 0 && (size_t)w < sizeof list - used)
			used += (size_t)w;
	}
	names[n] = NULL;
	const char *close = cvt_suggest(name, names);
	if (close)
		return cvt_cli_failf(2, "'%s' has no column '%s' (did you mean '%s'?)", path, name, close);
	return cvt_cli_failf(2, "'%s' has no column '%s' (it has: %s)", path, name, list);
}

/* Unit and scale of a column by its name: channel, summary key, parameter. */
static const char *unit_of(const char *name, double *scale)
{
	*scale = 1;
	int ch = cvt_channel_find(name);
	if (ch >= 0) {
		const struct cvt_channel_info *info = &cvt_channel_table(NULL)[ch];
		*scale = info->display_scale;
		return info->display_unit;
	}
	const struct cvt_summary_key *key = cvt_summary_find(name);
	if (key)
		return key->unit;
	const struct cvt_param_info *pi = cvt_param_find(name);
	if (pi)
		return pi->kind == CVT_PARAM_REAL ? pi->unit : NULL;
	if (!strcmp(name, "freq_hz"))
		return "Hz";
	return NULL;
}

static void axis_label(char *buf, size_t size, const char *const *names, size_t n)
{
	size_t used = 0;
	double scale;
	const char *unit = unit_of(names[0], &scale);
	int same = 1;
	for (size_t k = 1; k < n; k++) {
		const char *u = unit_of(names[k], &scale);
		same &= (u == NULL && unit == NULL) || (u && unit && !strcmp(u, unit));
	}
	for (size_t k = 0; k < n; k++) {
		const char *u = unit_of(names[k], &scale);
		int w;
		if (!same && u && strcmp(u, "-"))
			w = snprintf(buf + used, size - used, "%s%s (%s)", k ? ", " : "", names[k], u);
		else
			w = snprintf(buf + used, size - used, "%s%s", k ? ", " : "", names[k]);
		if (w < 0 || (size_t)w >= size - used)
			return;
		used += (size_t)w;
	}
	if (same && unit && strcmp(unit, "-"))
		snprintf(buf + used, size - used, " (%s)", unit);
}

/*
 * Splits one CSV line in place (quotes: "..." with "" inside) into at most
 * max fields; returns the number of fields. With fields NULL it only counts
 * and leaves the line as it is.
 */
static size_t split_csv(char *line, char **fields, size_t max)
{
	size_t n = 0;
	int write = fields != NULL;
	char *p = line;
	for (;;) {
		char *start = p, *out = p;
		if (*p == '"') {
			p++;
			while (*p) {
				if (*p == '"' && p[1] == '"') {
					if (write)
						*out++ = '"';
					p += 2;
				} else if (*p == '"') {
					p++;
					break;
				} else if (write) {
					*out++ = *p++;
				} else {
					p++;
				}
			}
			while (*p && *p != ',')
				p++;
		} else {
			while (*p && *p != ',')
				p++;
			out = p;
		}
		char sep = *p;
		if (write)
			*out = '\0';
		if (write && n < max)
			fields[n] = start;
		n++;
		if (sep != ',')
			return n;
		p++;
	}
}

static int read_csv(struct table *t, const char *path)
{
	FILE *fp = fopen(path, "r");
	if (!fp)
		return cvt_cli_failf(2, "cannot read '%s': %s", path, strerror(errno));
	size_t cap = 65536, len = 0;
	char *text = malloc(cap);
	for (;;) {
		if (!text) {
			fclose(fp);
			return cvt_cli_failf(1, "'%s': out of memory", path);
		}
		if (len + 1 >= cap) {
			if (cap >= (size_t)CSV_MAX_BYTES) {
				free(text);
				fclose(fp);
				return cvt_cli_failf(2, "'%s' is larger than %ld MB", path, CSV_MAX_BYTES >> 20);
			}
			char *bigger = realloc(text, cap * 2);
			if (!bigger)
				free(text);
			text = bigger;
			cap *= 2;
			continue;
		}
		size_t got = fread(text + len, 1, cap - 1 - len, fp);
		len += got;
		if (got == 0)
			break;
	}
	int bad = ferror(fp);
	fclose(fp);
	if (bad) {
		free(text);
		return cvt_cli_failf(2, "cannot read '%s'", path);
	}
	text[len] = '\0';
	if (memchr(text, '\0', len)) {
		free(text);
		return cvt_cli_failf(2, "'%s' is not a text file", path);
	}
	t->text = text;
	/* lines */
	char *save = NULL, *line = strtok_r(text, "\n", &save);
	if (!line)
		return cvt_cli_failf(2, "'%s' is empty (a CSV file needs a header line)", path);
	line[strcspn(line, "\r")] = '\0';
	size_t ncol = split_csv(line, NULL, 0);
	t->names = malloc(ncol * sizeof *t->names);
	if (!t->names)
		return cvt_cli_failf(1, "'%s': out of memory", path);
	split_csv(line, t->names, ncol);
	t->ncol = ncol;
	size_t rows_cap = 1024;
	t->v = malloc(rows_cap * ncol * sizeof *t->v);
	char **fields = malloc(ncol * sizeof *fields);
	if (!t->v || !fields) {
		free(fields);
		return cvt_cli_failf(1, "'%s': out of memory", path);
	}
	while ((line = strtok_r(NULL, "\n", &save))) {
		line[strcspn(line, "\r")] = '\0';
		if (!*line)
			continue;
		if (t->n == rows_cap) {
			double *v = realloc(t->v, 2 * rows_cap * ncol * sizeof *v);
			if (!v) {
				free(fields);
				return cvt_cli_failf(1, "'%s': out of memory", path);
			}
			t->v = v;
			rows_cap *= 2;
		}
		size_t nf = split_csv(line, fields, ncol);
		double *row = t->v + t->n * ncol;
		for (size_t k = 0; k < ncol; k++) {
			row[k] = NAN;
			if (k < nf) {
				char *end;
				double x = strtod(fields[k], &end);
				if (end != fields[k] && !*end)
					row[k] = x;
			}
		}
		t->n++;
	}
	free(fields);
	return 0;
}

static void usage(FILE *out)
{
	fprintf(out,
		"usage: cvtbench plot [INPUT...] --channel CH[,CH...]... [--vs CH] [-o FILE.png|.svg]\n"
		"                     [--title TEXT] [--xrange LO:HI] [--yrange LO:HI] [--size WxH]\n"
		"                     [--set NAME=VALUE]... [--every DT]\n"
		"Draws one figure with gnuplot: one curve per INPUT and channel against --vs\n"
		"(default t). An INPUT is a scenario (run headless; none: the default case) or\n"
		"a FILE.csv (columns by header name: sweep, spectrum or run --csv output).\n"
		"Without -o, a text plot goes to standard output.\n"
		"  --every DT   sample interval of scenario runs in s (default 0.01)\n"
		"  --size WxH   pixels (default 900x560), characters without -o (100x30)\n");
}

static int parse_pair(const char *opt, const char *text, char sep, double *a, double *b)
{
	char buf[128];
	const char *mid = strchr(text, sep);
	if (!mid || (size_t)(mid - text) >= sizeof buf)
		goto bad;
	memcpy(buf, text, (size_t)(mid - text));
	buf[mid - text] = '\0';
	if (cvt_parse_number(buf, a) || cvt_parse_number(mid + 1, b) || !(*a < *b))
		goto bad;
	return 0;
bad:
	return cvt_cli_failf(2, "%s '%s' must be LO%cHI with LO < HI", opt, text, sep);
}

static int add_channels(const char **list, size_t *n, char *text)
{
	char *save = NULL;
	for (char *tok = strtok_r(text, ",", &save); tok; tok = strtok_r(NULL, ",", &save)) {
		if (*n == MAX_CHANNELS)
			return cvt_cli_failf(2, "--channel: more than %d channels", MAX_CHANNELS);
		list[(*n)++] = tok;
	}
	return 0;
}

static int is_csv(const char *path)
{
	size_t n = strlen(path);
	return n > 4 && !strcmp(path + n - 4, ".csv");
}

static int unknown_channel(const char *name, const char *input)
{
	const char *close = cvt_suggest(name, cvt_channel_names());
	if (close)
		return cvt_cli_failf(2, "%s: unknown channel '%s' (did you mean '%s'?)", input, name, close);
	return cvt_cli_failf(2, "%s: unknown channel '%s'", input, name);
}

/* Runs a scenario input, sampling the needed channels. */
static int load_scenario(struct table *t, const char *path, const char *const *sets,
			 size_t nsets, double every, const char *const *names, size_t nnames)
{
	static int idx[MAX_CHANNELS + 1];
	for (size_t k = 0; k < nnames; k++) {
		idx[k] = cvt_channel_find(names[k]);
		if (idx[k] < 0)
			return unknown_channel(names[k], path ? path : "plot");
	}
	struct cvt_case cs;
	struct cvt_diags d = { 0 };
	int bad = cvt_case_load(&cs, path, &d) || cvt_case_check(&cs, sets, nsets, NULL, &d);
	if (bad) {
		cvt_diags_sort(&d);
		cvt_cli_print_diags(&d);
		cvt_diags_free(&d);
		cvt_case_free(&cs);
		return 2;
	}
	cvt_diags_free(&d);
	snprintf(t->label, sizeof t->label, "%s", cs.label);
	struct cvt_error err;
	int rc = cvt_case_collect(&cs, sets, nsets, every, idx, nnames, &t->smp, &err);
	cvt_case_free(&cs);
	if (rc)
		return cvt_cli_fail(rc, &err);
	/* columns: t, then the names */
	t->ncol = nnames + 1;
	t->names = malloc(t->ncol * sizeof *t->names);
	if (!t->names)
		return cvt_cli_failf(1, "out of memory");
	t->names[0] = "t";
	for (size_t k = 0; k < nnames; k++)
		t->names[k + 1] = (char *)names[k];
	t->n = t->smp.n;
	t->v = t->smp.v;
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

int cvt_cli_plot(int argc, char **argv)
{
	static const struct option opts[] = {
		{ "channel", required_argument, NULL, 'c' },
		{ "vs", required_argument, NULL, 'x' },
		{ "output", required_argument, NULL, 'o' },
		{ "title", required_argument, NULL, 'T' },
		{ "xrange", required_argument, NULL, 'X' },
		{ "yrange", required_argument, NULL, 'Y' },
		{ "size", required_argument, NULL, 'S' },
		{ "set", required_argument, NULL, 's' },
		{ "every", required_argument, NULL, 'e' },
		{ "help", no_argument, NULL, 'h' },
		{ NULL, 0, NULL, 0 },
	};
	const char *channels[MAX_CHANNELS];
	size_t nch = 0;
	const char *sets[MAX_SETS];
	size_t nsets = 0;
	const char *vs = "t", *output = NULL;
	struct cvt_plot pl;
	memset(&pl, 0, sizeof pl);
	pl.format = CVT_PLOT_DUMB;
	double every = 0.01;
	struct cvt_error err;
	int c;
	opterr = 0;
	optind = 1;
	while ((c = getopt_long(argc, argv, "ho:", opts, NULL)) != -1) {
		switch (c) {
		case 'c':
			if (add_channels(channels, &nch, optarg))
				return 2;
			break;
		case 'x':
			vs = optarg;
			break;
		case 'o':
			output = optarg;
			break;
		case 'T':
			pl.title = optarg;
			break;
		case 'X':
			if (parse_pair("--xrange", optarg, ':', &pl.xmin, &pl.xmax))
				return 2;
			pl.has_xrange = 1;
			break;
		case 'Y':
			if (parse_pair("--yrange", optarg, ':', &pl.ymin, &pl.ymax))
				return 2;
			pl.has_yrange = 1;
			break;
		case 'S': {
			char *end;
			long lw = strtol(optarg, &end, 10), lh = 0;
			if (*end == 'x')
				lh = strtol(end + 1, &end, 10);
			if (*end || lw < 10 || lw > 10000 || lh < 5 || lh > 10000)
				return cvt_cli_failf(2, "--size '%s' must be WxH (10 <= W <= 10000, 5 <= H <= 10000)", optarg);
			pl.width = (int)lw;
			pl.height = (int)lh;
			break;
		}
		case 's':
			if (nsets == MAX_SETS)
				return cvt_cli_failf(2, "plot: more than %d --set options", MAX_SETS);
			sets[nsets++] = optarg;
			break;
		case 'e':
			if (cvt_parse_number(optarg, &every) || !(every >= 1e-6 && every <= 1e6))
				return cvt_cli_failf(2, "--every '%s' must be a number of seconds in [1e-06, 1e+06]", optarg);
			break;
		case 'h':
			usage(stdout);
			return 0;
		case ':':
			return cvt_cli_failf(2, "plot: option '%s' needs a value", argv[optind - 1]);
		default:
			return cvt_cli_failf(2, "plot: unknown option '%s' (see 'cvtbench plot --help')",
					     argv[optind - 1]);
		}
	}
	if (nch == 0)
		return cvt_cli_failf(2, "plot: say what to draw with --channel CH (see 'cvtbench plot --help')");
	if (output && cvt_plot_format_for(output, &pl.format, &err))
		return cvt_cli_fail(2, &err);
	int ninputs = argc - optind;
	if (ninputs > MAX_INPUTS)
		return cvt_cli_failf(2, "plot: more than %d inputs", MAX_INPUTS);
	char exe[4096];
	if (cvt_plot_find_gnuplot(exe, sizeof exe))
		return cvt_cli_failf(1, "plot: gnuplot not found on PATH (install gnuplot, e.g. 'apt-get install gnuplot-nox')");

	/* the columns a scenario run needs: --vs and the channels, once each */
	const char *need[MAX_CHANNELS + 1];
	size_t nneed = 0;
	if (strcmp(vs, "t"))
		need[nneed++] = vs;
	for (size_t k = 0; k < nch; k++) {
		int dup = !strcmp(channels[k], "t");
		for (size_t j = 0; j < nneed; j++)
			dup |= !strcmp(need[j], channels[k]);
		if (!dup)
			need[nneed++] = channels[k];
	}
	if (strcmp(vs, "t") && cvt_channel_find(vs) < 0 && ninputs == 0)
		return unknown_channel(vs, "--vs");

	static struct table tables[MAX_INPUTS];
	int nt = ninputs ? ninputs : 1;
	memset(tables, 0, sizeof tables);
	int status = 0;
	struct cvt_plot_curve *curves = NULL;
	double **owned = NULL;      /* scaled copies, one per curve (or NULL) */
	char (*titles)[256] = NULL;
	for (int i = 0; i < nt && !status; i++) {
		const char *path = ninputs ? argv[optind + i] : NULL;
		struct table *t = &tables[i];
		if (path && is_csv(path)) {
			status = read_csv(t, path);
			if (status)
				break;
			const char *base = strrchr(path, '/');
			base = base ? base + 1 : path;
			snprintf(t->label, sizeof t->label, "%.*s", (int)(strlen(base) - 4), base);
		} else {
			status = load_scenario(t, path, sets, nsets, every, need, nneed);
		}
	}
	if (status)
		goto out;

	size_t ncurves = (size_t)nt * nch;
	curves = calloc(ncurves, sizeof *curves);
	owned = calloc(ncurves, sizeof *owned);
	titles = calloc(ncurves, sizeof *titles);
	if (!curves || !owned || !titles) {
		status = cvt_cli_failf(1, "out of memory");
		goto out;
	}
	size_t kc = 0;
	for (int i = 0; i < nt; i++) {
		struct table *t = &tables[i];
		long xc = table_col(t, vs);
		if (xc < 0) {
			status = no_column(t, ninputs ? argv[optind + i] : t->label, vs);
			goto out;
		}
		double xs;
		unit_of(vs, &xs);
		for (size_t k = 0; k < nch; k++) {
			long yc = table_col(t, channels[k]);
			if (yc < 0) {
				status = no_column(t, ninputs ? argv[optind + i] : t->label, channels[k]);
				goto out;
			}
			double ys;
			unit_of(channels[k], &ys);
			struct cvt_plot_curve *cv = &curves[kc];
			if (ys != 1 || xs != 1) {
				/* display units (mm, kW): a scaled copy of the two columns */
				double *sc = malloc((2 * t->n + 1) * sizeof *sc);
				if (!sc) {
					status = cvt_cli_failf(1, "out of memory");
					goto out;
				}
				owned[kc] = sc;
				for (size_t r = 0; r < t->n; r++) {
					sc[2 * r] = t->v[r * t->ncol + (size_t)xc] * xs;
					sc[2 * r + 1] = t->v[r * t->ncol + (size_t)yc] * ys;
				}
				cv->x = sc;
				cv->y = sc + 1;
				cv->stride = 2;
			} else {
				cv->x = t->v + xc;
				cv->y = t->v + yc;
				cv->stride = t->ncol;
			}
			cv->n = t->n;
			if (nt > 1 && nch > 1)
				snprintf(titles[kc], sizeof titles[kc], "%.127s %.100s", t->label, channels[k]);
			else if (nt > 1 || nch == 1)
				snprintf(titles[kc], sizeof titles[kc], "%.127s", t->label);
			else
				snprintf(titles[kc], sizeof titles[kc], "%.200s", channels[k]);
			cv->title = titles[kc];
			kc++;
		}
	}
	pl.curves = curves;
	pl.ncurves = kc;
	char xlabel[256], ylabel[512];
	axis_label(xlabel, sizeof xlabel, &vs, 1);
	axis_label(ylabel, sizeof ylabel, channels, nch);
	pl.xlabel = xlabel;
	pl.ylabel = ylabel;

	size_t len;
	char *script = cvt_plot_script(&pl, &len, &err);
	if (!script) {
		status = cvt_cli_fail(1, &err);
		goto out;
	}
	if (getenv("CVTBENCH_PLOT_SCRIPT")) {
		/* for tests and debugging: the script instead of the figure */
		fwrite(script, 1, len, stdout);
		free(script);
		goto out;
	}
	if (output) {
		cvt_outfile_catch_signals("plot", output);
		struct cvt_outfile of;
		if (cvt_outfile_open(&of, output, &err)) {
			free(script);
			status = cvt_cli_fail(2, &err);
			goto out;
		}
		fflush(of.fp);
		/* gnuplot writes a regular file (our temporary; for a device or
		 * FIFO target a scratch file, copied over by us), so that its
		 * output can be checked whole and a write error is ours to see */
		FILE *stage = of.tmp ? of.fp : tmpfile();
		int own_stage = stage && stage != of.fp;
		if (!stage) {
			cvt_outfile_abort(&of);
			status = cvt_cli_failf(1, "cannot write '%s': no scratch file: %s", output, strerror(errno));
		} else if (cvt_plot_run(script, len, fileno(stage), &err)) {
			cvt_outfile_abort(&of);
			status = cvt_cli_fail(1, &err);
		} else if (figure_check(stage, pl.format, output, &err) ||
			   (own_stage && copy_stage(stage, of.fp, output, &err))) {
			cvt_outfile_abort(&of);
			status = cvt_cli_fail(1, &err);
		} else if (cvt_outfile_commit(&of, &err)) {
			status = cvt_cli_fail(1, &err);
		}
		if (own_stage)
			fclose(stage);
	} else if (cvt_plot_run(script, len, 1, &err)) {
		status = cvt_cli_fail(1, &err);
	}
	free(script);
out:
	if (owned)
		for (size_t k = 0; k < ncurves; k++)
			free(owned[k]);
	free(owned);
	free(curves);
	free(titles);
	for (int i = 0; i < nt; i++)
		table_free(&tables[i]);
	return status;
}
