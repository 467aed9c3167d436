#!/bin/sh
# make bench, issue 11: the 125 cc scooter's 30 s launch (forces law, clutch,
# engine curve), summary only, next to the default study run (target: no
# more than 3x its CPU). CPU time of 20 runs each, start-up included in both.
BUILD=${BUILD:-build}
bin="$BUILD/cvtbench"
[ -x /usr/bin/time ] || { echo "scooter launch: /usr/bin/time missing, skipped"; exit 0; }
cpu() { # SCENARIO: CPU ms per run over 20 runs
	out=$(mktemp "${TMPDIR:-/tmp}/cvtbench-bench.XXXXXX")
	/usr/bin/time -f '%U %S' -o "$out" sh -c 'for k in 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20; do
		"$0" run "$1" --summary >/dev/null || exit 1; done' "$bin" "$1"
	awk '{ printf "%.2f", ($1 + $2) * 1000 / 20 }' "$out"
	rm -f "$out"
}
study=$(cpu scenarios/default.scn)
scooter=$(cpu scenarios/vehicles/scooter-125.scn)
work=$("$bin" run scenarios/vehicles/scooter-125.scn --summary | awk -F= '$1 == "steps" || $1 == "rhs_evals" { printf "%s %s  ", $1, $2 }')
awk -v a="$study" -v b="$scooter" -v w="$work" 'BEGIN {
	printf "default study run --summary: %.2f ms CPU; scooter-125 30 s launch --summary: %.2f ms CPU (%.2fx; target <= 3x); %s\n", a, b, b / a, w }'
