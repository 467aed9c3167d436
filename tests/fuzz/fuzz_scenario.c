/*
 * libFuzzer harness for the command language (`make fuzz`).
 *
 * Each input is a scenario file: it is loaded (includes refused, so the
 * fuzzer never reads the disk), validated, and every diagnostic formatted.
 * Then the invariants:
 *   - every command that parsed formats to text that parses again to a
 *     command with the same canonical text (cvt_command_format round trip);
 *   - every line also goes through the prompt's parser and the executor
 *     (against a params set, no front end) without crashing, and a failed
 *     command leaves the parameters unchanged.
 * A violated invariant aborts (a crash for libFuzzer).
 *
 * tests/unit/test_scenario.c includes this file and replays the corpus
 * (tests/fuzz/corpus/ and scenarios/) through it in every `make test`.
 */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cvtbench/lang/command.h"
#include "cvtbench/lang/scenario.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static void fuzz_fail(const char *what, const char *a, const char *b)
{
	fprintf(stderr, "fuzz invariant broken: %s\n  '%s'\n  '%s'\n", what, a, b ? b : "");
	abort();
}

static void fuzz_round_trip(const struct cvt_command *c)
{
	char one[CVT_LINE_MAX * 2 + 64], two[CVT_LINE_MAX * 2 + 64];
	size_t need = cvt_command_format(c, one, sizeof one);
	if (need >= sizeof one)
		return; /* bind with a huge command: not round-trippable in this buffer */
	struct cvt_command again;
	struct cvt_error err;
	int rc = cvt_command_parse(one, c->kind == CVT_CMD_INCLUDE ? CVT_ORIGIN_FILE : CVT_ORIGIN_PROMPT,
				   &again, NULL, &err);
	const struct cvt_command_info *info = cvt_command_info_of(c->kind);
	if (rc != 0) {
		/* file-only and file-refused commands parse with the file origin */
		rc = cvt_command_parse(one, CVT_ORIGIN_FILE, &again, NULL, &err);
		if (rc != 0 || !info)
			fuzz_fail(err.msg, one, NULL);
	}
	cvt_command_format(&again, two, sizeof two);
	if (strcmp(one, two))
		fuzz_fail("format is not canonical", one, two);
	if (again.kind != c->kind || again.timed != c->timed || again.value != c->value ||
	    again.at != c->at || again.op != c->op || again.argc != c->argc)
		fuzz_fail("round trip changed the command", one, two);
	cvt_command_clear(&again);
}

static void fuzz_prompt_lines(const char *text, size_t len)
{
	struct cvt_params p, before;
	cvt_params_default(&p);
	struct cvt_exec ex = { .params = &p };
	size_t pos = 0;
	while (pos < len) {
		const char *line = text + pos;
		const char *nl = memchr(line, '\n', len - pos);
		size_t llen = nl ? (size_t)(nl - line) : len - pos;
		pos += llen + 1;
		if (llen > CVT_LINE_MAX)
			continue;
		before = p;
		struct cvt_error err;
		if (cvt_command_run_line(&ex, line, &err) && memcmp(&before, &p, sizeof p))
			fuzz_fail("a failed command changed the parameters", line, err.msg);
	}
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	/* a NUL-terminated copy: the loader takes lengths, the prompt strings */
	char *text = malloc(size + 1);
	if (!text)
		return 0;
	memcpy(text, data, size);
	text[size] = '\0';

	struct cvt_scenario sc;
	struct cvt_diags d = { 0 };
	struct cvt_params initial;
	cvt_scenario_load_string(&sc, "fuzz.scn", text, size, NULL, CVT_SCENARIO_NO_INCLUDE, &d);
	cvt_scenario_validate(&sc, NULL, NULL, 0, &initial, &d);
	cvt_diags_sort(&d);
	for (size_t k = 0; k < d.n; k++) {
		char line[CVT_ERROR_MAX + 64];
		cvt_diag_format(&d.v[k], line, sizeof line);
		if (!d.v[k].msg[0])
			fuzz_fail("empty diagnostic", line, NULL);
	}
	for (size_t k = 1; k < sc.n; k++)
		if (sc.cmds[k].timed && sc.cmds[k - 1].timed && sc.cmds[k].at < sc.cmds[k - 1].at)
			fuzz_fail("timed commands out of order", "", NULL);
	for (size_t k = 0; k < sc.n; k++)
		fuzz_round_trip(&sc.cmds[k]);
	cvt_scenario_free(&sc);
	cvt_diags_free(&d);

	if (!memchr(text, '\0', size))
		fuzz_prompt_lines(text, size);
	free(text);
	return 0;
}
