#!/bin/sh
# make bench: prints the speed figures of issue 9; asserts nothing (shared,
# noisy machines). bench_run: the default run in process and the binary's
# process figures; callgrind (when valgrind is installed): instructions of
# one default summary run (bench_once only, start-up excluded) and of the
# ERKStep floor (bench_integrator --once: bench_floor_once); then every
# tests/bench-*.sh (the sweep, the scooter, the test suite's wall and CPU).
BUILD=${BUILD:-build}
"$BUILD/bench_run" "$BUILD/cvtbench" || exit 1
if command -v valgrind >/dev/null 2>&1; then
	out=$(mktemp "${TMPDIR:-/tmp}/cvtbench-callgrind.XXXXXX")
	if valgrind --tool=callgrind --callgrind-out-file="$out" --toggle-collect=bench_once \
		"$BUILD/bench_run" --once >/dev/null 2>&1; then
		awk '/^(summary|totals):/ { printf "default run, doc/MODEL.md summary keys: %.2fM instructions (callgrind)\n", $2 / 1e6; exit }' "$out"
	fi
	if valgrind --tool=callgrind --callgrind-out-file="$out" --toggle-collect=bench_floor_once \
		"$BUILD/bench_integrator" --once >/dev/null 2>&1; then
		awk '/^(summary|totals):/ { printf "ERKStep floor run: %.2fM instructions (callgrind)\n", $2 / 1e6; exit }' "$out"
	fi
	rm -f "$out"
fi
# what the integrator costs with a right-hand side of ~60 instructions and
# nothing else: the part of the 0.4 ms target that is ERKStep's own
"$BUILD/bench_integrator" --floor
for extra in tests/bench-*.sh; do
	[ -f "$extra" ] && BUILD=$BUILD sh "$extra"
done
exit 0
