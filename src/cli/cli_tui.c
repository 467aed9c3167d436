/*
 * cvtbench tui [SCENARIO]: the live workbench (tui.h), and `cvtbench` with
 * no arguments, which opens it on the study's default case.
 */
#include <getopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cvtbench/cli/cli.h"
#include "cvtbench/tui/tui.h"

#define MAX_SETS 256

static void usage(FILE *out)
{
	fprintf(out,
		"usage: cvtbench tui [SCENARIO] [--set NAME=VALUE]... [--no-color] [--ascii] [--no-init]\n"
		"                    [--record-dir DIR]\n"
		"       cvtbench tui --headless [SCENARIO] [--size WxH] [--keys KEYS] [--script FILE]\n"
		"                    [--dump FILE] [--dump-every N] [--frame-step DT] [--report FILE]\n"
		"Opens the live workbench on the default case (or plays SCENARIO).\n"
		"  --set NAME=VALUE  set a parameter (see 'cvtbench params'); repeatable\n"
		"  --no-color        no colours (also when NO_COLOR is set)\n"
		"  --ascii           ASCII charts even in a UTF-8 locale\n"
		"  --no-init         do not run $XDG_CONFIG_HOME/cvtbench/init.scn\n"
		"  --record-dir DIR  write recordings (key R) into DIR (default: here)\n"
		"  --headless        no terminal: virtual clock, scripted keys, screen dump\n"
		"  --size WxH        headless screen size (default 100x32)\n"
		"  --keys KEYS       keys to press: characters, <Up>, <Enter>, <Esc>, <lt>,\n"
		"                    <Wait:SECONDS>, <Resize:WxH>, <Mark>\n"
		"  --script FILE     more keys from FILE (line ends ignored, # comments)\n"
		"  --dump FILE       write the final screen as text to FILE (default -)\n"
		"  --dump-every N    also write the screen every N frames\n"
		"  --frame-step DT   virtual seconds per frame (default 1/30)\n"
		"  --report FILE     after the run write time, energy residual, solver work,\n"
		"                    non-finite samples and memory (at <Mark> and the end)\n"
		"Keys and commands: press ? in the workbench, or see man cvtbench.\n");
}

static int parse_size(const char *text, int *w, int *h)
{
	char junk;
	return sscanf(text, "%dx%d%c", w, h, &junk) == 2 && *w >= 1 && *h >= 1 &&
	       *w <= 1000 && *h <= 1000 ? 0 : -1;
}

int cvt_cli_tui(int argc, char **argv)
{
	static const struct option opts[] = {
		{ "set", required_argument, NULL, 's' },
		{ "no-color", no_argument, NULL, 'C' },
		{ "ascii", no_argument, NULL, 'A' },
		{ "no-init", no_argument, NULL, 'I' },
		{ "headless", no_argument, NULL, 'H' },
		{ "size", required_argument, NULL, 'z' },
		{ "keys", required_argument, NULL, 'k' },
		{ "script", required_argument, NULL, 'S' },
		{ "dump", required_argument, NULL, 'd' },
		{ "dump-every", required_argument, NULL, 'e' },
		{ "frame-step", required_argument, NULL, 'f' },
		{ "report", required_argument, NULL, 'P' },
		{ "record-dir", required_argument, NULL, 'D' },
		{ "help", no_argument, NULL, 'h' },
		{ NULL, 0, NULL, 0 },
	};
	static const char *sets[MAX_SETS];
	struct cvt_tui_options o = { 0 };
	const char *headless_opt = NULL;
	int c;
	opterr = 0;
	optind = 1;
	while ((c = getopt_long(argc, argv, "h", opts, NULL)) != -1) {
		double v;
		switch (c) {
		case 's':
			if (o.nsets == MAX_SETS)
				return cvt_cli_failf(2, "tui: more than %d --set options", MAX_SETS);
			sets[o.nsets++] = optarg;
			break;
		case 'C': o.no_color = 1; break;
		case 'A': o.ascii = 1; break;
		case 'I': o.no_init = 1; break;
		case 'H': o.headless = 1; break;
		case 'z':
			headless_opt = "--size";
			if (parse_size(optarg, &o.width, &o.height))
				return cvt_cli_failf(2, "--size '%s' must be WIDTHxHEIGHT, like 100x32", optarg);
			break;
		case 'k': headless_opt = "--keys"; o.keys = optarg; break;
		case 'P': headless_opt = "--report"; o.report = optarg; break;
		case 'D':
			if (!*optarg)
				return cvt_cli_failf(2, "--record-dir needs a folder");
			if (strlen(optarg) >= 4096)
				return cvt_cli_failf(2, "--record-dir is longer than 4095 bytes");
			o.record_dir = optarg;
			break;
		case 'S': headless_opt = "--script"; o.script = optarg; break;
		case 'd': headless_opt = "--dump"; o.dump = optarg; break;
		case 'e':
			headless_opt = "--dump-every";
			if (cvt_parse_number(optarg, &v) || v < 1 || v > 1e9 || v != (double)(long)v)
				return cvt_cli_failf(2, "--dump-every '%s' must be a whole number of frames >= 1", optarg);
			o.dump_every = (int)v;
			break;
		case 'f':
			headless_opt = "--frame-step";
			if (cvt_parse_number(optarg, &v) || !(v >= 1e-4 && v <= 10))
				return cvt_cli_failf(2, "--frame-step '%s' must be in [0.0001, 10] seconds", optarg);
			o.frame_dt = v;
			break;
		case 'h':
			usage(stdout);
			return 0;
		case ':':
			return cvt_cli_failf(2, "tui: option '%s' needs a value", argv[optind - 1]);
		default:
			return cvt_cli_failf(2, "tui: unknown option '%s' (see 'cvtbench tui --help')",
					     argv[optind - 1]);
		}
	}
	if (headless_opt && !o.headless)
		return cvt_cli_failf(2, "tui: '%s' works only with --headless", headless_opt);
	if (optind < argc)
		o.scenario = argv[optind++];
	if (optind < argc)
		return cvt_cli_failf(2, "tui: unexpected argument '%s' (one scenario at a time)", argv[optind]);
	o.sets = sets;
	return cvt_tui_main(&o);
}

int cvt_cli_default(int argc, char **argv)
{
	(void)argc;
	(void)argv;
	struct cvt_tui_options o = { 0 };
	return cvt_tui_main(&o);
}
