/* The command language: every command parses to the right struct, every
 * error has its exact message and column, the executor applies commands to
 * a params set and to front-end callbacks, and formatting round-trips. */
#include "cmocka_all.h"

#include <stdio.h>
#include <string.h>

#include "cvtbench/lang/command.h"

static struct cvt_command parse_ok(const char *line, enum cvt_origin origin)
{
	struct cvt_command c;
	struct cvt_error err = { "" };
	int col = 0;
	int rc = cvt_command_parse(line, origin, &c, &col, &err);
	if (rc != 0)
		fail_msg("'%s' failed at column %d: %s", line, col, err.msg);
	return c;
}

static void test_set_forms(void **state)
{
	(void)state;
	struct cvt_command c = parse_ok("set ct 20", CVT_ORIGIN_FILE);
	assert_int_equal(c.kind, CVT_CMD_SET);
	assert_string_equal(c.param->name, "ct");
	assert_int_equal(c.op, CVT_OP_ABS);
	assert_close(c.value, 20, 0);
	assert_int_equal(c.timed, 0);
	assert_int_equal(c.col, 1);
	assert_int_equal(c.arg_col, 8);
	cvt_command_clear(&c);

	static const struct { const char *line; enum cvt_set_op op; double v; } forms[] = {
		{ "set rate *1.25", CVT_OP_MUL, 1.25 }, { "set rate /1.25", CVT_OP_DIV, 1.25 },
		{ "set ct +1", CVT_OP_ADD, 1 }, { "set ct -1", CVT_OP_SUB, 1 },
		{ "set grade =-3", CVT_OP_ABS, -3 }, { "set kt 2e3", CVT_OP_ABS, 2000 },
		{ "  set\tct  0.25  # comment", CVT_OP_ABS, 0.25 }, { "set grade *-1", CVT_OP_MUL, -1 },
	};
	for (size_t k = 0; k < sizeof forms / sizeof forms[0]; k++) {
		c = parse_ok(forms[k].line, CVT_ORIGIN_FILE);
		assert_int_equal(c.op, forms[k].op);
		assert_close(c.value, forms[k].v, 0);
		cvt_command_clear(&c);
	}
	c = parse_ok("set engine off", CVT_ORIGIN_FILE);
	assert_close(c.value, 2, 0);
	cvt_command_clear(&c);
	c = parse_ok("set eta_mode paper", CVT_ORIGIN_PROMPT);
	assert_close(c.value, 1, 0);
	cvt_command_clear(&c);
	c = parse_ok("set load =rough", CVT_ORIGIN_FILE);
	assert_close(c.value, 1, 0);
	cvt_command_clear(&c);
}

static void test_model_commands(void **state)
{
	(void)state;
	static const struct { const char *line; enum cvt_command_kind kind; } rows[] = {
		{ "accelerate", CVT_CMD_ACCELERATE }, { "decelerate", CVT_CMD_DECELERATE },
		{ "hold", CVT_CMD_HOLD }, { "ratio 0.5", CVT_CMD_RATIO },
		{ "load irregular", CVT_CMD_LOAD }, { "end 30", CVT_CMD_END },
		{ "include other.scn", CVT_CMD_INCLUDE },
	};
	for (size_t k = 0; k < sizeof rows / sizeof rows[0]; k++) {
		struct cvt_command c = parse_ok(rows[k].line, CVT_ORIGIN_FILE);
		assert_int_equal(c.kind, rows[k].kind);
		cvt_command_clear(&c);
	}
	struct cvt_command c = parse_ok("load irregular", CVT_ORIGIN_FILE);
	assert_string_equal(c.param->name, "load");
	assert_close(c.value, 2, 0);
	cvt_command_clear(&c);
	c = parse_ok("end 30", CVT_ORIGIN_FILE);
	assert_string_equal(c.param->name, "t_end");
	assert_close(c.value, 30, 0);
	cvt_command_clear(&c);
	c = parse_ok("include \"my dir/x \\\"1\\\".scn\"", CVT_ORIGIN_FILE);
	assert_int_equal(c.argc, 1);
	assert_string_equal(c.argv[0], "my dir/x \"1\".scn");
	cvt_command_clear(&c);
	c = parse_ok("at 5.5 set ct 20", CVT_ORIGIN_FILE);
	assert_int_equal(c.timed, 1);
	assert_close(c.at, 5.5, 0);
	assert_int_equal(c.col, 1);
	assert_int_equal(c.time_col, 4);
	assert_int_equal(c.arg_col, 15);
	cvt_command_clear(&c);
	/* blank and comment lines */
	struct cvt_error err;
	assert_int_equal(cvt_command_parse("", CVT_ORIGIN_FILE, &c, NULL, &err), 1);
	assert_int_equal(cvt_command_parse("   \t\r", CVT_ORIGIN_FILE, &c, NULL, &err), 1);
	assert_int_equal(cvt_command_parse("# set ct 5", CVT_ORIGIN_FILE, &c, NULL, &err), 1);
	/* a line ends at its newline */
	c = parse_ok("hold\nnonsense", CVT_ORIGIN_FILE);
	assert_int_equal(c.kind, CVT_CMD_HOLD);
	cvt_command_clear(&c);
}

static void test_workbench_commands(void **state)
{
	(void)state;
	struct cvt_command c = parse_ok("bind <Up> set rate *1.25", CVT_ORIGIN_FILE);
	assert_int_equal(c.kind, CVT_CMD_BIND);
	assert_int_equal(c.key, CVT_KEY_UP);
	assert_string_equal(c.argv[0], "<Up>");
	assert_string_equal(c.argv[1], "set rate *1.25");
	cvt_command_clear(&c);
	c = parse_ok("bind <Space> pause toggle   # the space bar", CVT_ORIGIN_PROMPT);
	assert_int_equal(c.key, ' ');
	assert_string_equal(c.argv[1], "pause toggle");
	cvt_command_clear(&c);
	c = parse_ok("bind <c-x> quit", CVT_ORIGIN_FILE);
	assert_int_equal(c.key, 24);
	assert_string_equal(c.argv[0], "<C-x>");
	cvt_command_clear(&c);
	c = parse_ok("bind ] set ct +1", CVT_ORIGIN_FILE);
	assert_int_equal(c.key, ']');
	cvt_command_clear(&c);
	c = parse_ok("chart torque twist v_kmh", CVT_ORIGIN_FILE);
	assert_int_equal(c.argc, 3);
	assert_string_equal(c.argv[2], "v_kmh");
	cvt_command_clear(&c);
	c = parse_ok("window 20", CVT_ORIGIN_FILE);
	assert_close(c.value, 20, 0);
	cvt_command_clear(&c);
	c = parse_ok("layout next", CVT_ORIGIN_FILE);
	assert_int_equal(c.sw, CVT_SWITCH_TOGGLE);
	cvt_command_clear(&c);
	c = parse_ok("layout 3", CVT_ORIGIN_FILE);
	assert_close(c.value, 3, 0);
	assert_int_equal(c.sw, CVT_SWITCH_ON);
	cvt_command_clear(&c);
	/* which layouts exist is the workbench's to say: -1 and 99 parse */
	c = parse_ok("layout -1", CVT_ORIGIN_PROMPT);
	assert_close(c.value, -1, 0);
	cvt_command_clear(&c);
	/* `set NAME` alone at the prompt asks for the value */
	c = parse_ok("set grade", CVT_ORIGIN_PROMPT);
	assert_int_equal(c.kind, CVT_CMD_SHOW);
	assert_int_equal(c.argc, 1);
	assert_string_equal(c.argv[0], "grade");
	cvt_command_clear(&c);
	c = parse_ok("show", CVT_ORIGIN_PROMPT);
	assert_int_equal(c.argc, 0);
	cvt_command_clear(&c);
	c = parse_ok("marks off", CVT_ORIGIN_FILE);
	assert_int_equal(c.sw, CVT_SWITCH_OFF);
	cvt_command_clear(&c);
	c = parse_ok("scale fixed", CVT_ORIGIN_FILE);
	assert_int_equal(c.sw, CVT_SWITCH_OFF);
	cvt_command_clear(&c);
	c = parse_ok("braille toggle", CVT_ORIGIN_FILE);
	assert_int_equal(c.sw, CVT_SWITCH_TOGGLE);
	cvt_command_clear(&c);
	c = parse_ok("speed *2", CVT_ORIGIN_FILE);
	assert_int_equal(c.op, CVT_OP_MUL);
	assert_close(c.value, 2, 0);
	cvt_command_clear(&c);
	c = parse_ok("speed /2", CVT_ORIGIN_PROMPT);
	assert_int_equal(c.op, CVT_OP_DIV);
	cvt_command_clear(&c);
	c = parse_ok("speed 10", CVT_ORIGIN_PROMPT);
	assert_int_equal(c.op, CVT_OP_ABS);
	cvt_command_clear(&c);
	c = parse_ok("pause", CVT_ORIGIN_PROMPT);
	assert_int_equal(c.sw, CVT_SWITCH_ON);
	cvt_command_clear(&c);
	c = parse_ok("resume", CVT_ORIGIN_PROMPT);
	assert_int_equal(c.kind, CVT_CMD_RESUME);
	assert_int_equal(c.sw, CVT_SWITCH_OFF);
	cvt_command_clear(&c);
	c = parse_ok("record toggle", CVT_ORIGIN_PROMPT);
	assert_int_equal(c.sw, CVT_SWITCH_TOGGLE);
	cvt_command_clear(&c);
	c = parse_ok("help set", CVT_ORIGIN_PROMPT);
	assert_int_equal(c.argc, 1);
	cvt_command_clear(&c);
	c = parse_ok("help", CVT_ORIGIN_PROMPT);
	assert_int_equal(c.argc, 0);
	cvt_command_clear(&c);
	c = parse_ok("save run.scn", CVT_ORIGIN_PROMPT);
	assert_string_equal(c.argv[0], "run.scn");
	cvt_command_clear(&c);
	c = parse_ok("csv \"out put.csv\"", CVT_ORIGIN_PROMPT);
	assert_string_equal(c.argv[0], "out put.csv");
	cvt_command_clear(&c);
	static const char *const bare[] = { "step", "restart", "prompt", "quit" };
	for (size_t k = 0; k < 4; k++) {
		c = parse_ok(bare[k], CVT_ORIGIN_PROMPT);
		assert_string_equal(cvt_command_info_of(c.kind)->name, bare[k]);
		cvt_command_clear(&c);
	}
	/* the workbench's default key bindings are all valid commands */
	static const char *const keys[] = {
		"set rate *1.25", "set rate /1.25", "accelerate", "decelerate", "hold",
		"load smooth", "load rough", "load irregular", "set ct -1", "set ct +1",
		"set kt /1.1", "set kt *1.1", "pause toggle", "step", "restart", "speed /2",
		"speed *2", "layout next", "scale toggle", "braille toggle", "record toggle",
		"prompt", "help", "quit",
	};
	for (size_t k = 0; k < sizeof keys / sizeof keys[0]; k++) {
		c = parse_ok(keys[k], CVT_ORIGIN_PROMPT);
		cvt_command_clear(&c);
	}
}

struct bad {
	const char *line;
	enum cvt_origin origin;
	int col;
	const char *msg;
};

static const struct bad bad_lines[] = {
	{ "acelerate", CVT_ORIGIN_FILE, 1, "unknown command 'acelerate' (did you mean 'accelerate'?)" },
	{ "frobnicate 3", CVT_ORIGIN_FILE, 1, "unknown command 'frobnicate'" },
	{ "ct 5", CVT_ORIGIN_FILE, 1, "unknown command 'ct' (did you mean 'set ct'?)" },
	{ "set rat 0.2", CVT_ORIGIN_FILE, 5, "unknown parameter 'rat' (did you mean 'rate'?)" },
	{ "set zzzzzz 1", CVT_ORIGIN_FILE, 5, "unknown parameter 'zzzzzz' (see 'cvtbench params')" },
	{ "set", CVT_ORIGIN_FILE, 1, "missing argument to 'set' (usage: set NAME VALUE)" },
	{ "set ct", CVT_ORIGIN_FILE, 1, "missing argument to 'set' (usage: set NAME VALUE)" },
	{ "set ct 5 6", CVT_ORIGIN_FILE, 10, "unexpected argument '6' to 'set' (usage: set NAME VALUE)" },
	{ "accelerate now", CVT_ORIGIN_FILE, 12, "unexpected argument 'now' to 'accelerate' (usage: accelerate)" },
	{ "hold 1", CVT_ORIGIN_FILE, 6, "unexpected argument '1' to 'hold' (usage: hold)" },
	{ "set ct 2x", CVT_ORIGIN_FILE, 8, "invalid value '2x' for ct: not a number" },
	{ "set ct 1e", CVT_ORIGIN_FILE, 8, "invalid value '1e' for ct: not a number" },
	{ "set ct 0x10", CVT_ORIGIN_FILE, 8, "invalid value '0x10' for ct: not a number" },
	{ "set ct nan", CVT_ORIGIN_FILE, 8, "invalid value 'nan' for ct: not a finite number" },
	{ "set ct inf", CVT_ORIGIN_FILE, 8, "invalid value 'inf' for ct: not a finite number" },
	{ "set ct +inf", CVT_ORIGIN_FILE, 8, "invalid value '+inf' for ct: not a finite number" },
	{ "set ct *", CVT_ORIGIN_FILE, 8, "invalid value '*' for ct: not a number" },
	{ "set rate /0", CVT_ORIGIN_FILE, 10, "invalid value '/0' for rate: division by zero" },
	{ "set ct -", CVT_ORIGIN_FILE, 8, "invalid value '-' for ct: not a number" },
	{ "set eta 2", CVT_ORIGIN_FILE, 9, "eta = 2 is out of range: allowed [1e-06, 1]" },
	{ "set eta 0", CVT_ORIGIN_FILE, 9, "eta = 0 is out of range: allowed [1e-06, 1]" },
	{ "set ct =-5", CVT_ORIGIN_FILE, 8, "ct = -5 is out of range: allowed [0, 10000] N*m*s/rad" },
	{ "set n0 30000", CVT_ORIGIN_FILE, 8, "n0 = 30000 is out of range: allowed [0, 20000] rpm" },
	{ "set seed 1.5", CVT_ORIGIN_FILE, 10, "seed = 1.5 must be a whole number" },
	{ "set engine diesel", CVT_ORIGIN_FILE, 12, "unknown engine 'diesel' (expected power, torque, off or curve)" },
	{ "set engine +1", CVT_ORIGIN_FILE, 12, "unknown engine '+1' (expected power, torque, off or curve)" },
	{ "load bumpy", CVT_ORIGIN_FILE, 6, "unknown load 'bumpy' (expected smooth, rough or irregular)" },
	{ "load", CVT_ORIGIN_FILE, 1, "missing argument to 'load' (usage: load smooth|rough|irregular)" },
	{ "load rough smooth", CVT_ORIGIN_FILE, 12, "unexpected argument 'smooth' to 'load' (usage: load smooth|rough|irregular)" },
	{ "ratio", CVT_ORIGIN_FILE, 1, "missing argument to 'ratio' (usage: ratio X)" },
	{ "ratio 3", CVT_ORIGIN_FILE, 7, "ratio 3 is out of range: allowed [0.05, 2]" },
	{ "ratio half", CVT_ORIGIN_FILE, 7, "invalid ratio 'half': not a number" },
	{ "ratio nan", CVT_ORIGIN_FILE, 7, "invalid ratio 'nan': not a finite number" },
	{ "end 0", CVT_ORIGIN_FILE, 5, "t_end = 0 is out of range: allowed [1e-06, 1e+07] s" },
	{ "end soon", CVT_ORIGIN_FILE, 5, "invalid value 'soon' for t_end: not a number" },
	{ "at", CVT_ORIGIN_FILE, 1, "missing time and command after 'at' (usage: at T COMMAND)" },
	{ "at 5", CVT_ORIGIN_FILE, 1, "missing command after 'at 5' (usage: at T COMMAND)" },
	{ "at -1 hold", CVT_ORIGIN_FILE, 4, "invalid time '-1': must not be negative" },
	{ "at nan hold", CVT_ORIGIN_FILE, 4, "invalid time 'nan': not a finite number" },
	{ "at inf hold", CVT_ORIGIN_FILE, 4, "invalid time 'inf': not a finite number" },
	{ "at 5s hold", CVT_ORIGIN_FILE, 4, "invalid time '5s': not a number" },
	{ "at 1 at 2 hold", CVT_ORIGIN_FILE, 6, "'at' cannot follow 'at'" },
	{ "at 5 end 30", CVT_ORIGIN_FILE, 6, "'end' cannot follow 'at': the run length is fixed when the run starts" },
	{ "at 5 set t_end 30", CVT_ORIGIN_FILE, 10, "'set t_end' cannot follow 'at': the run length is fixed when the run starts" },
	{ "at 5 include x.scn", CVT_ORIGIN_FILE, 6, "'include' cannot follow 'at'" },
	{ "at 5 chart torque", CVT_ORIGIN_FILE, 6, "'chart' cannot follow 'at'" },
	{ "at 5 set rat 1", CVT_ORIGIN_FILE, 10, "unknown parameter 'rat' (did you mean 'rate'?)" },
	{ "include", CVT_ORIGIN_FILE, 1, "missing argument to 'include' (usage: include FILE)" },
	{ "include \"\"", CVT_ORIGIN_FILE, 9, "empty file name" },
	{ "include \"x.scn", CVT_ORIGIN_FILE, 9, "unterminated quote" },
	{ "include \"x\"y", CVT_ORIGIN_FILE, 12, "expected a blank after the closing quote" },
	{ "include x\"y\"", CVT_ORIGIN_FILE, 10, "unexpected quote inside a word" },
	{ "set ct \0015", CVT_ORIGIN_FILE, 8, "invalid character 0x01" },
	{ "include x.scn", CVT_ORIGIN_PROMPT, 1, "'include' works only in scenario files" },
	{ "pause", CVT_ORIGIN_FILE, 1, "'pause' works only in the workbench" },
	{ "resume", CVT_ORIGIN_FILE, 1, "'resume' works only in the workbench" },
	{ "step", CVT_ORIGIN_FILE, 1, "'step' works only in the workbench" },
	{ "restart", CVT_ORIGIN_FILE, 1, "'restart' works only in the workbench" },
	{ "record on", CVT_ORIGIN_FILE, 1, "'record' works only in the workbench" },
	{ "prompt", CVT_ORIGIN_FILE, 1, "'prompt' works only in the workbench" },
	{ "help", CVT_ORIGIN_FILE, 1, "'help' works only in the workbench" },
	{ "quit", CVT_ORIGIN_FILE, 1, "'quit' works only in the workbench" },
	{ "save x.scn", CVT_ORIGIN_FILE, 1, "'save' works only in the workbench" },
	{ "csv x.csv", CVT_ORIGIN_FILE, 1, "'csv' works only in the workbench" },
	{ "at 3 pause", CVT_ORIGIN_FILE, 6, "'pause' works only in the workbench" },
	{ "bind", CVT_ORIGIN_FILE, 1, "missing argument to 'bind' (usage: bind KEY COMMAND...)" },
	{ "bind x", CVT_ORIGIN_FILE, 1, "missing argument to 'bind' (usage: bind KEY COMMAND...)" },
	{ "bind xy hold", CVT_ORIGIN_FILE, 6, "invalid key 'xy' (a single character or a name like <Up>)" },
	{ "bind <Upp> hold", CVT_ORIGIN_FILE, 6, "unknown key '<Upp>' (did you mean '<Up>'?)" },
	{ "bind x set rat 2", CVT_ORIGIN_FILE, 12, "unknown parameter 'rat' (did you mean 'rate'?)" },
	{ "bind x bind y hold", CVT_ORIGIN_FILE, 8, "'bind' cannot be bound to a key" },
	{ "bind x at 5 hold", CVT_ORIGIN_FILE, 8, "'at' cannot be bound to a key" },
	{ "bind x include a.scn", CVT_ORIGIN_FILE, 8, "'include' works only in scenario files" },
	{ "chart", CVT_ORIGIN_FILE, 1, "missing argument to 'chart' (usage: chart CHANNEL...)" },
	{ "chart torque torqe", CVT_ORIGIN_FILE, 14, "unknown channel 'torqe' (did you mean 'torque'?)" },
	{ "chart qqqqqqqq", CVT_ORIGIN_FILE, 7, "unknown channel 'qqqqqqqq' (see 'man cvtbench')" },
	{ "chart n_p_rpm vs", CVT_ORIGIN_FILE, 15, "'vs' needs a channel after it (chart Y... vs X)" },
	{ "chart vs v_kmh", CVT_ORIGIN_FILE, 7, "'vs' comes once, before the last channel (chart Y... vs X)" },
	{ "chart t t t t t t t t t t t t t t t t t", CVT_ORIGIN_FILE, 1, "too many channels for 'chart' (at most 16)" },
	{ "window 0", CVT_ORIGIN_FILE, 8, "window 0 is out of range: allowed (0, 3600] s" },
	{ "window 1e5", CVT_ORIGIN_FILE, 8, "window 100000 is out of range: allowed (0, 3600] s" },
	{ "window x", CVT_ORIGIN_FILE, 8, "invalid window 'x': not a number" },
	{ "layout 1.5", CVT_ORIGIN_FILE, 8, "invalid layout '1.5' (expected next or a layout number)" },
	{ "layout prev", CVT_ORIGIN_FILE, 8, "invalid layout 'prev' (expected next or a layout number)" },
	{ "set ct", CVT_ORIGIN_FILE, 1, "missing argument to 'set' (usage: set NAME VALUE)" },
	{ "show ctt", CVT_ORIGIN_PROMPT, 6, "unknown parameter 'ctt' (did you mean 'ct'?)" },
	{ "show ct", CVT_ORIGIN_FILE, 1, "'show' works only in the workbench" },
	{ "replay", CVT_ORIGIN_FILE, 1, "'replay' works only in the workbench" },
	{ "cursor up", CVT_ORIGIN_PROMPT, 8, "invalid argument 'up' to 'cursor' (expected left, right or off)" },
	{ "scale big", CVT_ORIGIN_FILE, 7, "invalid argument 'big' to 'scale' (expected auto, fixed or toggle)" },
	{ "braille yes", CVT_ORIGIN_PROMPT, 9, "invalid argument 'yes' to 'braille' (expected on, off or toggle)" },
	{ "record", CVT_ORIGIN_PROMPT, 1, "missing argument to 'record' (usage: record on|off|toggle)" },
	{ "pause maybe", CVT_ORIGIN_PROMPT, 7, "invalid argument 'maybe' to 'pause' (expected on, off or toggle)" },
	{ "speed 5000", CVT_ORIGIN_PROMPT, 7, "speed 5000 is out of range: allowed [0.1, 1000]" },
	{ "speed +2", CVT_ORIGIN_PROMPT, 7, "invalid speed '+2' (expected X, *X or /X)" },
	{ "speed *0", CVT_ORIGIN_PROMPT, 7, "invalid speed '*0': the factor must be positive" },
	{ "speed fast", CVT_ORIGIN_PROMPT, 7, "invalid speed 'fast': not a number" },
	{ "help sett", CVT_ORIGIN_PROMPT, 6, "no help on 'sett' (did you mean 'set'?)" },
	{ "help qqqqqqq", CVT_ORIGIN_PROMPT, 6, "no help on 'qqqqqqq' (not a command or parameter)" },
	{ "save", CVT_ORIGIN_PROMPT, 1, "missing argument to 'save' (usage: save FILE)" },
	{ "quit now", CVT_ORIGIN_PROMPT, 6, "unexpected argument 'now' to 'quit' (usage: quit)" },
};

static void test_errors(void **state)
{
	(void)state;
	for (size_t k = 0; k < sizeof bad_lines / sizeof bad_lines[0]; k++) {
		const struct bad *b = &bad_lines[k];
		struct cvt_command c = { 0 };
		struct cvt_error err = { "" };
		int col = -7;
		int rc = cvt_command_parse(b->line, b->origin, &c, &col, &err);
		if (rc != -1)
			fail_msg("'%s' parsed (rc %d)", b->line, rc);
		if (strcmp(err.msg, b->msg) || col != b->col)
			fail_msg("'%s':\n  got      %d: %s\n  expected %d: %s", b->line, col, err.msg, b->col, b->msg);
		assert_null(c.strings);
	}
}

static void test_format_round_trip(void **state)
{
	(void)state;
	static const char *const lines[] = {
		"set ct 20", "set rate *1.25", "set ct -1", "set grade =-3", "set engine off",
		"set rate 0.05625", "at 5 set ct 20", "at 0.1 load rough", "accelerate",
		"at 14 decelerate", "hold", "ratio 0.55", "load irregular", "end 21",
		"include \"a b.scn\"", "bind <Up> set rate *1.25", "chart torque twist", "window 20",
		"layout next", "layout 2", "scale fixed", "braille on", "speed /2", "speed 10",
		"pause", "pause toggle", "resume", "step", "restart", "record off", "prompt", "help",
		"help rate", "quit", "save x.scn", "csv \"q\\\"uote.csv\"", "set kt 1000000", "set bf 0.001", "at 1e-05 hold",
		"replay", "marks toggle", "cursor left", "cursor off", "show", "show ct grade", "log",
	};
	for (size_t k = 0; k < sizeof lines / sizeof lines[0]; k++) {
		struct cvt_command a = parse_ok(lines[k], k == 14 ? CVT_ORIGIN_FILE : CVT_ORIGIN_PROMPT);
		char text[256];
		cvt_command_format(&a, text, sizeof text);
		if (strcmp(text, lines[k]))
			fail_msg("format of '%s' gave '%s'", lines[k], text);
		struct cvt_command b = parse_ok(text, k == 14 ? CVT_ORIGIN_FILE : CVT_ORIGIN_PROMPT);
		assert_int_equal(a.kind, b.kind);
		assert_int_equal(a.op, b.op);
		assert_int_equal(a.timed, b.timed);
		assert_true(a.value == b.value && a.at == b.at && a.sw == b.sw && a.key == b.key);
		assert_int_equal(a.argc, b.argc);
		for (int j = 0; j < a.argc; j++)
			assert_string_equal(a.argv[j], b.argv[j]);
		cvt_command_clear(&a);
		cvt_command_clear(&b);
	}
	/* a negative absolute value keeps its '=' */
	struct cvt_command c = parse_ok("set grade =-4", CVT_ORIGIN_FILE);
	char text[64];
	size_t need = cvt_command_format(&c, text, 4);
	assert_int_equal(need, strlen("set grade =-4"));
	assert_string_equal(text, "set");
	cvt_command_clear(&c);
}

static void test_keys(void **state)
{
	(void)state;
	int key;
	char name[16];
	assert_int_equal(cvt_key_parse("<PageDown>", &key, NULL), 0);
	assert_int_equal(key, CVT_KEY_PAGEDOWN);
	assert_int_equal(cvt_key_parse("<f12>", &key, NULL), 0);
	assert_int_equal(key, CVT_KEY_F12);
	assert_int_equal(cvt_key_parse("<Hash>", &key, NULL), 0);
	assert_int_equal(key, '#');
	assert_int_equal(cvt_key_parse("<", &key, NULL), 0);
	assert_int_equal(key, '<');
	for (int k = 1; k < CVT_KEY_LIMIT; k++) {
		if (k > 26 && k < 0x20)
			continue;
		if (k >= 0x7f && k < CVT_KEY_NAMED)
			continue;
		cvt_key_name(k, name, sizeof name);
		assert_int_equal(cvt_key_parse(name, &key, NULL), 0);
		assert_int_equal(key, k);
	}
}

/* ---- executor ---- */

struct front {
	int calls, last_int;
	double last_value;
	enum cvt_set_op last_op;
	char last_text[256];
	int changed;
};

static int f_bind(void *ctx, const struct cvt_command *c, struct cvt_error *err)
{
	struct front *f = ctx;
	(void)err;
	f->calls++;
	f->last_int = c->key;
	snprintf(f->last_text, sizeof f->last_text, "%s", c->argv[1]);
	return 0;
}

static int f_speed(void *ctx, const struct cvt_command *c, struct cvt_error *err)
{
	struct front *f = ctx;
	enum cvt_set_op op = c->op;
	double v = c->value;
	f->calls++;
	f->last_op = op;
	f->last_value = v;
	double speed = cvt_set_op_apply(op, 1000, v);
	return cvt_speed_check(speed, err);
}

static int f_pause(void *ctx, const struct cvt_command *c, struct cvt_error *err)
{
	struct front *f = ctx;
	(void)err;
	f->calls++;
	f->last_int = (int)c->sw;
	return 0;
}

static int f_help(void *ctx, const struct cvt_command *c, struct cvt_error *err)
{
	struct front *f = ctx;
	const char *topic = c->argc ? c->argv[0] : NULL;
	(void)err;
	f->calls++;
	snprintf(f->last_text, sizeof f->last_text, "%s", topic ? topic : "(none)");
	return 0;
}

static void f_changed(void *ctx, const struct cvt_command *c)
{
	(void)c;
	((struct front *)ctx)->changed++;
}

static void test_exec(void **state)
{
	(void)state;
	struct cvt_params p;
	cvt_params_default(&p);
	struct front f = { 0 };
	struct cvt_command_ops ops = { .run = { [CVT_CMD_BIND] = f_bind, [CVT_CMD_SPEED] = f_speed,
					       [CVT_CMD_PAUSE] = f_pause, [CVT_CMD_RESUME] = f_pause,
					       [CVT_CMD_HELP] = f_help },
				       .changed = f_changed };
	struct cvt_exec ex = { .params = &p, .ops = &ops, .ctx = &f };
	struct cvt_error err = { "" };

	assert_int_equal(cvt_command_run_line(&ex, "set rate *2", &err), 0);
	assert_close(p.rate, 0.1125, 1e-15);
	assert_int_equal(cvt_command_run_line(&ex, "set ct +1", &err), 0);
	assert_int_equal(cvt_command_run_line(&ex, "set ct -3", &err), 0);
	assert_close(p.ct, 3, 0);
	assert_int_equal(cvt_command_run_line(&ex, "set n0 /2", &err), 0);
	assert_close(p.w0, 1000 * 2 * 3.14159265358979323846 / 60, 1e-12);
	assert_int_equal(cvt_command_run_line(&ex, "load rough", &err), 0);
	assert_int_equal(p.load, CVT_LOAD_ROUGH);
	assert_int_equal(cvt_command_run_line(&ex, "end 30", &err), 0);
	assert_close(p.t_end, 30, 0);
	assert_int_equal(f.changed, 6);
	/* a relative result out of range changes nothing */
	struct cvt_params before = p;
	assert_int_equal(cvt_command_run_line(&ex, "set ct -10", &err), -1);
	assert_string_equal(err.msg, "ct = -7 is out of range: allowed [0, 10000] N*m*s/rad");
	assert_memory_equal(&before, &p, sizeof p);
	/* a cross-parameter violation changes nothing */
	assert_int_equal(cvt_command_run_line(&ex, "set ratio_min 0.5", &err), -1);
	assert_string_equal(err.msg, "ratio0 = 0.1 is outside [ratio_min, ratio_max] = [0.5, 1]");
	assert_memory_equal(&before, &p, sizeof p);
	assert_int_equal(cvt_command_run_line(&ex, "ratio 0.7", &err), 0);
	assert_int_equal(cvt_command_run_line(&ex, "", &err), 0);
	assert_int_equal(cvt_command_run_line(&ex, "  # nothing", &err), 0);
	assert_int_equal(f.changed, 7);

	/* front-end commands reach their callbacks */
	assert_int_equal(cvt_command_run_line(&ex, "bind a set ct 12", &err), 0);
	assert_int_equal(f.last_int, 'a');
	assert_string_equal(f.last_text, "set ct 12");
	assert_int_equal(cvt_command_run_line(&ex, "speed /4", &err), 0);
	assert_int_equal(f.last_op, CVT_OP_DIV);
	assert_int_equal(cvt_command_run_line(&ex, "speed *2", &err), -1);
	assert_string_equal(err.msg, "speed 2000 is out of range: allowed [0.1, 1000]");
	assert_int_equal(cvt_command_run_line(&ex, "pause toggle", &err), 0);
	assert_int_equal(f.last_int, CVT_SWITCH_TOGGLE);
	assert_int_equal(cvt_command_run_line(&ex, "resume", &err), 0);
	assert_int_equal(f.last_int, CVT_SWITCH_OFF);
	assert_int_equal(cvt_command_run_line(&ex, "help", &err), 0);
	assert_string_equal(f.last_text, "(none)");
	assert_int_equal(cvt_command_run_line(&ex, "help kt", &err), 0);
	assert_string_equal(f.last_text, "kt");
	/* NULL callbacks: not available */
	assert_int_equal(cvt_command_run_line(&ex, "quit", &err), -1);
	assert_string_equal(err.msg, "'quit' is not available here");
	assert_int_equal(cvt_command_run_line(&ex, "at 5 set ct 3", &err), -1);
	assert_string_equal(err.msg, "'at' works only in scenario files");
	ex.ops = NULL;
	assert_int_equal(cvt_command_run_line(&ex, "chart torque", &err), -1);
	assert_string_equal(err.msg, "'chart' is not available here");
	/* parse errors come back without a position */
	assert_int_equal(cvt_command_run_line(&ex, "set rat 1", &err), -1);
	assert_string_equal(err.msg, "unknown parameter 'rat' (did you mean 'rate'?)");
	/* a ratio target must lie in the current [ratio_min, ratio_max] */
	assert_int_equal(cvt_command_run_line(&ex, "set L 0.6", &err), 0);
	assert_int_equal(cvt_command_run_line(&ex, "ratio 2", &err), -1);
	assert_string_equal(err.msg, "ratio 2 is out of range: allowed [ratio_min, ratio_max] = [0.1, 1]");
	assert_int_equal(cvt_command_run_line(&ex, "ratio 0.7", &err), 0);
	struct cvt_exec none = { 0 };
	assert_int_equal(cvt_command_run_line(&none, "hold", &err), -1);
	assert_string_equal(err.msg, "no simulation to apply 'hold' to");
}

static void test_table_and_help(void **state)
{
	(void)state;
	size_t n;
	const struct cvt_command_info *t = cvt_command_table(&n);
	assert_int_equal(n, CVT_CMD_COUNT);
	char buf[512];
	for (size_t k = 0; k < n; k++) {
		assert_ptr_equal(cvt_command_find(t[k].name), &t[k]);
		assert_ptr_equal(cvt_command_info_of(t[k].kind), &t[k]);
		assert_int_equal(cvt_command_help_text(t[k].name, NULL, buf, sizeof buf), 0);
		assert_non_null(strstr(buf, t[k].usage));
	}
	assert_int_equal(cvt_command_help_text("ct", NULL, buf, sizeof buf), 0);
	assert_string_equal(buf, "ct = 5 N*m*s/rad, allowed [0, 10000]: torsional damping (study: 5..20)");
	/* with parameters: the current value beside the default */
	struct cvt_params p;
	cvt_params_default(&p);
	assert_int_equal(cvt_command_help_text("ct", &p, buf, sizeof buf), 0);
	assert_string_equal(buf, "ct = 5 N*m*s/rad (the default), allowed [0, 10000]: torsional damping (study: 5..20)");
	p.ct = 12;
	assert_int_equal(cvt_command_help_text("ct", &p, buf, sizeof buf), 0);
	assert_string_equal(buf, "ct = 12 N*m*s/rad (default 5), allowed [0, 10000]: torsional damping (study: 5..20)");
	assert_int_equal(cvt_command_help_text("nonsense", &p, buf, sizeof buf), -1);
	const char *const *names = cvt_command_names();
	size_t count = 0;
	while (names[count])
		count++;
	assert_int_equal(count, n + 1);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_set_forms),
		cmocka_unit_test(test_model_commands),
		cmocka_unit_test(test_workbench_commands),
		cmocka_unit_test(test_errors),
		cmocka_unit_test(test_format_round_trip),
		cmocka_unit_test(test_keys),
		cmocka_unit_test(test_exec),
		cmocka_unit_test(test_table_and_help),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
