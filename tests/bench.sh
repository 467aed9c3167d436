#!/bin/sh
# make bench: prints the speed figures; asserts nothing (shared, noisy machines).
BUILD=${BUILD:-build}
"$BUILD/bench_run" "$BUILD/cvtbench" || exit 1
for extra in tests/bench-*.sh; do
	[ -f "$extra" ] && BUILD=$BUILD sh "$extra"
done
exit 0
