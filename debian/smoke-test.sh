#!/bin/sh
# The package's build-time smoke test (debian/rules): a few seconds, not the
# whole suite. BIN is the built binary.
set -eu
bin=${1:?usage: smoke-test.sh BIN}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$bin" --version
"$bin" check scenarios/*.scn scenarios/*/*.scn
# by name through $CVTBENCH_PATH, as installed scenarios are found
env HOME="$tmp" CVTBENCH_PATH="$PWD/scenarios" XDG_DATA_DIRS="$tmp" \
	"$bin" run ratio-rates/rate-0.25.scn --set t_end=2 --summary >"$tmp/summary"
grep -q '^final_speed_kmh=' "$tmp/summary"
"$bin" sweep --vary ct=5,10 --metric peak_twist --set t_end=1 --jobs 2 >"$tmp/sweep.csv"
test "$(wc -l <"$tmp/sweep.csv")" -eq 3
echo "smoke test: ok"
