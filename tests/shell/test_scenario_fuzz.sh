# A short bounded libFuzzer run of the scenario parser, when `make fuzz` has
# built the harness (clang) and it is up to date; skipped otherwise. The
# corpus is replayed in every build by tests/unit/test_scenario.c anyway.
. tests/shell/lib.sh

F=build-fuzz/fuzz_scenario
if [ ! -x "$F" ] || [ src/lang/command.c -nt "$F" ] || [ src/lang/command_parse.c -nt "$F" ] ||
	[ src/lang/scenario.c -nt "$F" ] || [ tests/fuzz/fuzz_scenario.c -nt "$F" ]; then
	ok "fuzz # SKIP harness not built or stale (make fuzz)"
	exit 0
fi
mkdir -p "$TMP/corpus"
if "$F" -runs=3000 -max_len=8192 -print_final_stats=1 -artifact_prefix="$TMP/" \
	"$TMP/corpus" tests/fuzz/corpus scenarios >"$TMP/log" 2>&1; then
	runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$TMP/log")
	ok "fuzz: $runs executions, no crash"
else
	not_ok "fuzz: crash"; grep -E 'ERROR|invariant|SUMMARY' "$TMP/log" | head -5 | sed 's/^/#   /'
fi
