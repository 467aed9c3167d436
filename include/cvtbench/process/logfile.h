/*
 * A measured log: a data logger's CSV read into cvtbench's channels, for
 * every front end (run --log, plot --log, compare). One reader, parsing
 * with libcsv (RFC 4180 quoting, embedded separators and line ends).
 *
 * Forms: comma, semicolon or tab separated (the header line decides);
 * quoted headers; a UTF-8 BOM; CRLF; the RaceCapture export header
 * ("Name"|"unit"|min|max|rate per column); empty cells are missing values
 * (loggers write channels at different rates), never zero; the time need
 * not start at 0.
 *
 * Columns. `map` ("n_p_rpm='Engine RPM',v_kmh='GPS Speed':mph,t=Time:ms":
 * channel = column[:unit], the channel written NAME or log.NAME, t the
 * time) names columns for channels; the other columns are recognised by
 * their header, case-insensitive, its unit from a bracket or parenthesis
 * ("Speed [mph]", "RPM (1/min)"):
 *   t          time, interval, utc, timestamp          s, ms, us
 *   n_p_rpm    rpm, engine rpm, engine speed           rpm, rad/s, Hz
 *   v_kmh      speed, gps speed, vehicle speed         km/h, mph, m/s
 *   n_s_rpm    secondary rpm                           rpm, rad/s, Hz
 *   n_bell_rpm clutch rpm, bell rpm                    rpm, rad/s, Hz
 *   v_kmh      wheel rpm (through the wheel radius rw) rpm, rad/s, Hz
 *   throttle   throttle, tps                           0-1, or % (0-100)
 * and a header that is a channel's name is that channel (in its unit).
 *
 * Errors (err, exit 2 in the front ends): "FILE:LINE:COL: ..." for a bad
 * cell, a time that goes backwards (naming the line of the time before),
 * a mapped column the file does not have (listing those it has), a mapped
 * channel cvtbench does not have (did you mean), no usable rows.
 */
#ifndef CVTBENCH_LOGFILE_H
#define CVTBENCH_LOGFILE_H

#include <stddef.h>
#include <string.h>
#include "cvtbench/core/error.h"

#define CVT_LOG_MAX_CHANNELS 16

struct cvt_log_channel {
	char name[32];        /* the channel's name ("n_p_rpm"); shown as log.NAME */
	int channel;          /* its row in the channel table */
	char column[96];      /* the column's header as written */
	char unit[24];        /* the column's unit as understood ("mph") */
	double *v;            /* n values in the channel's unit; NAN: missing */
	size_t count;         /* values present */
};

struct cvt_log {
	char path[256];
	size_t n;             /* rows */
	double *t;            /* the log's own time, s */
	struct cvt_log_channel ch[CVT_LOG_MAX_CHANNELS];
	size_t nch;
	double offset;        /* the log's time that is the model's t = 0 */
	char notes[2048];     /* which column became which channel, one a line */
};

struct cvt_log_options {
	const char *map;      /* --map, or NULL */
	double rw;            /* wheel radius, m (for a wheel rpm column) */
};

/* Reads path into log (zeroed here; free with cvt_log_free on every path).
 * log->offset is the first time (the log's start is the model's t = 0). */
int cvt_log_read(struct cvt_log *log, const char *path, const struct cvt_log_options *o,
		 struct cvt_error *err);
/* The same from a buffer; path names it in messages. */
int cvt_log_parse(struct cvt_log *log, const char *path, const char *text, size_t len,
		  const struct cvt_log_options *o, struct cvt_error *err);
void cvt_log_free(struct cvt_log *log);

/* The log's channel NAME ("n_p_rpm" or "log.n_p_rpm"), or NULL. */
const struct cvt_log_channel *cvt_log_find(const struct cvt_log *log, const char *name);

/* The value of channel ch at model time t: linear between the two log
 * samples around it that have a value, NAN when there is none within
 * `near` seconds on either side (or t is outside them). */
double cvt_log_value_at(const struct cvt_log *log, const struct cvt_log_channel *ch, double t,
			double near);

/* The log's time (its own clock) where channel name first goes above
 * level, linear between the samples around it; NAN: never, or no such
 * channel. */
double cvt_log_crossing(const struct cvt_log *log, const char *name, double level);

/* The value of ch's sample nearest model time t within tol seconds (NAN:
 * none): the log's own points, for drawing them as points. */
double cvt_log_sample_near(const struct cvt_log *log, const struct cvt_log_channel *ch, double t,
			   double tol);

/*
 * The log's launch time (its own clock): the throttle's opening (first
 * value above 5 %) where the log has a throttle, else the measured speed
 * first leaving 0.5 km/h. NAN: neither. *what is the channel ("throttle"
 * or "v_kmh"); CVT_LOG_LAUNCH_LEVEL(what) its level.
 */
#define CVT_LOG_LAUNCH_LEVEL(what) (strcmp((what), "throttle") ? 0.5 : 0.05)
double cvt_log_launch(const struct cvt_log *log, const char **what);

#endif
