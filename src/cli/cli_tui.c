/*
 * cvtbench tui [SCENARIO]: the live workbench (tui.h); and the bare
 * `cvtbench [OPTIONS] [SCENARIO]`, which takes the same options.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cvtbench/cli/cli.h"
#include "cvtbench/cli/options.h"
#include "cvtbench/cli/log_options.h"
#include "cvtbench/process/case.h"
#include "cvtbench/tui/tui.h"

static struct cvt_sets sets;
static struct cvt_tui_options o;
static struct cvt_cli_log mlog;

static int parse_size(void *ctx, const char *text, struct cvt_error *err)
{
	(void)ctx;
	char junk;
	if (sscanf(text, "%dx%d%c", &o.width, &o.height, &junk) == 2 && o.width >= 1 && o.height >= 1 &&
	    o.width <= 1000 && o.height <= 1000)
		return 0;
	return cvt_error_set(err, "--size '%s' must be WIDTHxHEIGHT, like 100x32", text);
}

static int parse_record_dir(void *ctx, const char *text, struct cvt_error *err)
{
	(void)ctx;
	if (!*text)
		return cvt_error_set(err, "--record-dir needs a folder");
	if (strlen(text) >= 4096)
		return cvt_error_set(err, "--record-dir is longer than 4095 bytes");
	o.record_dir = text;
	return 0;
}

static int parse_dump_every(void *ctx, const char *text, struct cvt_error *err)
{
	(void)ctx;
	double v;
	if (cvt_parse_number(text, &v) || v < 1 || v > 1e9 || v != (double)(long)v)
		return cvt_error_set(err, "--dump-every '%s' must be a whole number of frames >= 1", text);
	o.dump_every = (int)v;
	return 0;
}

static int parse_frame_step(void *ctx, const char *text, struct cvt_error *err)
{
	(void)ctx;
	double v;
	if (cvt_parse_number(text, &v) || !(v >= 1e-4 && v <= 10))
		return cvt_error_set(err, "--frame-step '%s' must be in [0.0001, 10] seconds", text);
	o.frame_dt = v;
	return 0;
}

static const struct cvt_opt opts[] = {
	{ "set", 0, CVT_OPT_SET, "NAME=VALUE", "set a parameter (see 'cvtbench params'); repeatable", &sets, NULL },
	{ "no-color", 0, CVT_OPT_FLAG, NULL, "no colours (also when NO_COLOR is set)", &o.no_color, NULL },
	{ "ascii", 0, CVT_OPT_FLAG, NULL, "ASCII charts even in a UTF-8 locale", &o.ascii, NULL },
	{ "no-init", 0, CVT_OPT_FLAG, NULL, "do not run $XDG_CONFIG_HOME/cvtbench/init.scn", &o.no_init, NULL },
	{ "record-dir", 0, CVT_OPT_CALL, "DIR", "write recordings (key R) into DIR (default: here)", NULL, parse_record_dir },
	{ "headless", 0, CVT_OPT_FLAG, NULL, "no terminal: virtual clock, scripted keys, screen dump", &o.headless, NULL },
	{ "size", 0, CVT_OPT_CALL, "WxH", "headless screen size (default 100x32)", NULL, parse_size },
	{ "keys", 0, CVT_OPT_STRING, "KEYS", "keys to press: characters, <Up>, <Enter>, <Esc>, <lt>,\n"
	  "<Wait:SECONDS>, <Resize:WxH>, <Mark>", &o.keys, NULL },
	{ "script", 0, CVT_OPT_STRING, "FILE", "more keys from FILE (line ends ignored, # comments)", &o.script, NULL },
	{ "dump", 0, CVT_OPT_STRING, "FILE", "write the final screen as text to FILE (default -)", &o.dump, NULL },
	{ "dump-every", 0, CVT_OPT_CALL, "N", "also write the screen every N frames", NULL, parse_dump_every },
	{ "frame-step", 0, CVT_OPT_CALL, "DT", "virtual seconds per frame (default 1/30)", NULL, parse_frame_step },
	{ "report", 0, CVT_OPT_STRING, "FILE", "after the run write time, energy residual, solver work,\n"
	  "non-finite samples and memory (at <Mark> and the end)", &o.report, NULL },
	{ "strict", 0, CVT_OPT_FLAG, NULL, "exit status 1 when belt_use exceeded 1 (the belt would slip)", &o.strict, NULL },
	CVT_CLI_LOG_OPTIONS(mlog),
	CVT_OPT_END,
};

static const struct cvt_command_spec tui_spec = {
	.name = "tui",
	.synopsis = "[SCENARIO] [--set NAME=VALUE]... [--no-color] [--ascii] [--no-init]\n"
		    "[--record-dir DIR] [--log FILE [--map CH=COLUMN[:UNIT],...]\n"
		    "[--log-offset T|--align launch]]\n"
		    "cvtbench tui --headless [SCENARIO] [--size WxH] [--keys KEYS] [--script FILE]\n"
		    "[--dump FILE] [--dump-every N] [--frame-step DT] [--report FILE] [--strict]",
	.about = "Opens the live workbench on the default case (or plays SCENARIO);\n"
		 "'cvtbench [OPTIONS] [SCENARIO]' does the same.",
	.notes = "Keys and commands: press ? in the workbench, or see man cvtbench.",
	.operand = "scenario",
	.max_operands = 1,
};

/* The headless options given without --headless: the first one, or NULL. */
static const char *headless_only(void)
{
	return o.width ? "--size" : o.keys ? "--keys" : o.script ? "--script" : o.dump ? "--dump"
	       : o.dump_every ? "--dump-every" : o.frame_dt > 0 ? "--frame-step" : o.report ? "--report"
	       : o.strict ? "--strict" : NULL;
}

int cvt_cli_tui(int argc, char **argv)
{
	memset(&o, 0, sizeof o);
	memset(&mlog, 0, sizeof mlog);
	sets.n = 0;
	struct cvt_operands args;
	int status = cvt_options_parse(&tui_spec, opts, argc, argv, &args);
	if (status != CVT_OPTIONS_GO)
		return status;
	const char *headless_opt = headless_only();
	if (headless_opt && !o.headless)
		return cvt_cli_failf(CVT_EXIT_USAGE, "tui: '%s' works only with --headless", headless_opt);
	o.scenario = args.n ? args.v[0] : NULL;
	o.sets = sets.v;
	o.nsets = (int)sets.n;
	if (mlog.path) {
		/* read as run and plot read it: the case's wheel radius and launch */
		struct cvt_case c;
		status = cvt_cli_prepare(&c, o.scenario, NULL, &sets, 0);
		if (!status)
			status = cvt_cli_log_load(&mlog, &c, &sets);
		cvt_case_free(&c);
		if (status) {
			cvt_cli_log_free(&mlog);
			return status;
		}
		o.log = &mlog.log;   /* the workbench takes it over */
		mlog.loaded = 0;
	} else if ((status = cvt_cli_log_load(&mlog, NULL, &sets))) {
		return status;       /* --map and the others without --log */
	}
	o.log_map = mlog.map;
	return cvt_tui_main(&o);
}

int cvt_cli_default(int argc, char **argv)
{
	/* the same as `cvtbench tui ARGS`: argv[0] stands for "tui" */
	return cvt_cli_tui(argc, argv);
}
