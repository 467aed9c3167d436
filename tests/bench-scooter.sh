#!/bin/sh
# make bench, issues 11 and 22: the 125 cc scooter's 30 s launch (forces
# law, clutch, engine curve) and the Baja car's 20 s launch (flyweights,
# helix, the belt slipping on the primary, shift friction, governor),
# summary only, next to the default study run (target: each no more than
# 3x its CPU). CPU time per run, start-up included in both: five
# blocks of 20 runs of each in turn (so both see the same drift of a shared
# machine), /usr/bin/time's centiseconds summed over the blocks.
BUILD=${BUILD:-build}
bin="$BUILD/cvtbench"
[ -x /usr/bin/time ] || { echo "scooter launch: /usr/bin/time missing, skipped"; exit 0; }
out=$(mktemp "${TMPDIR:-/tmp}/cvtbench-bench.XXXXXX")
trap 'rm -f "$out" "$out.s" "$out.v" "$out.b"' EXIT
block() { # SCENARIO FILE: appends the CPU seconds of 20 runs
	/usr/bin/time -f '%U %S' -a -o "$2" sh -c 'for k in 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20; do
		"$0" run "$1" --summary >/dev/null || exit 1; done' "$bin" "$1"
}
: >"$out.s"
: >"$out.v"
: >"$out.b"
for b in 1 2 3 4 5; do
	block scenarios/default.scn "$out.s" || exit 1
	block scenarios/vehicles/scooter-125.scn "$out.v" || exit 1
	block scenarios/vehicles/baja-ch440.scn "$out.b" || exit 1
done
ms() { awk '{ s += $1 + $2 } END { printf "%.2f", s * 1000 / 100 }' "$1"; }
study=$(ms "$out.s")
scooter=$(ms "$out.v")
baja=$(ms "$out.b")
work=$("$bin" run scenarios/vehicles/scooter-125.scn --summary | awk -F= '$1 == "steps" || $1 == "rhs_evals" { printf "%s %s  ", $1, $2 }')
awk -v a="$study" -v b="$scooter" -v w="$work" 'BEGIN {
	printf "default study run --summary: %.2f ms CPU; scooter-125 30 s launch --summary: %.2f ms CPU (%.2fx; target <= 3x; 100 runs each); %s\n", a, b, b / a, w }'
work=$("$bin" run scenarios/vehicles/baja-ch440.scn --summary | awk -F= '$1 == "steps" || $1 == "rhs_evals" { printf "%s %s  ", $1, $2 }')
awk -v a="$study" -v b="$baja" -v w="$work" 'BEGIN {
	printf "default study run --summary: %.2f ms CPU; baja-ch440 20 s launch --summary: %.2f ms CPU (%.2fx; target <= 3x; 100 runs each); %s\n", a, b, b / a, w }'
