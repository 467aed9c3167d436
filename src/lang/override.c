/*
 * --set overrides with relative values (override.h).
 */
#include "cvtbench/lang/override.h"
#include "cvtbench/lang/command.h"

#include <stdio.h>
#include <string.h>

int cvt_override_apply(struct cvt_params *p, const char *assignment, struct cvt_error *err)
{
	const char *eq = strchr(assignment, '=');
	if (!eq || eq == assignment)
		return cvt_param_assign(p, assignment, err);
	char op = 0;
	size_t len = (size_t)(eq - assignment);
	if (eq[1] == '*' || eq[1] == '/') {
		op = eq[1];
		eq++;
	} else if (len > 1 && (eq[-1] == '+' || eq[-1] == '-')) {
		op = eq[-1];
		len--;
	}
	if (!op)
		return cvt_param_assign(p, assignment, err);
	/* the scenario language's `set NAME OPX`: one path for relative values */
	char line[512];
	if (snprintf(line, sizeof line, "set %.*s %c%s", (int)len, assignment, op, eq + 1) >= (int)sizeof line)
		return cvt_error_set(err, "overlong value");
	struct cvt_command c;
	int rc = cvt_command_parse(line, CVT_ORIGIN_FILE, &c, NULL, err);
	if (rc)
		return rc > 0 ? cvt_error_set(err, "expected NAME=VALUE, got '%s'", assignment) : -1;
	struct cvt_exec ex = { .params = p, .params_partial = 1 };
	rc = c.kind == CVT_CMD_SET ? cvt_command_exec(&ex, &c, err)
				   : cvt_error_set(err, "expected NAME=VALUE, got '%s'", assignment);
	cvt_command_clear(&c);
	return rc;
}
