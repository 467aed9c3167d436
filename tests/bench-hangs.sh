#!/bin/sh
# make bench, issue 24 item 7: the cases that hung (lock/unlock chattering,
# a stiff ramp corner). Each should take <= 0.5 s CPU; printed, not
# asserted (shared, noisy machines): a regression to seconds shows here.
# CPU seconds of one run each, /usr/bin/time's user + system.
BUILD=${BUILD:-build}
bin="$BUILD/cvtbench"
[ -x /usr/bin/time ] || { echo "hang cases: /usr/bin/time missing, skipped"; exit 0; }
out=$(mktemp "${TMPDIR:-/tmp}/cvtbench-bench.XXXXXX")
trap 'rm -f "$out"' EXIT
SC=scenarios/vehicles/scooter-125.scn
MO=scenarios/vehicles/moped-50.scn
case_cpu() { # LABEL ARGS...: one run's CPU and how it ended
	label=$1; shift
	/usr/bin/time -f '%U %S' -o "$out" "$bin" run "$@" --metric steps >/dev/null 2>&1
	rc=$?
	awk -v l="$label" -v rc="$rc" 'END { printf "hang case %s: %.2f s CPU (exit %s; target <= 0.5 s)\n", l, $1 + $2, rc }' "$out"
}
for ct in 0 0.01 0.1 1; do
	case_cpu "scooter ct=$ct" $SC --set ct=$ct
done
case_cpu "moped ct=0" $MO --set ct=0
case_cpu "scooter ramp_travel=1e-6" $SC --set ramp_travel=1e-6
case_cpu "moped ramp_travel=1e-6" $MO --set ramp_travel=1e-6
case_cpu "scooter ramp_travel=2e-5" $SC --set ramp_travel=2e-5
exit 0
