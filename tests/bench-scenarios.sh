#!/bin/sh
# make bench, issue 24: the CPU time of every shipped scenario and of every
# scenario the tests keep in the tree (the fuzz corpus: most are refused at
# once, which is their test), one `run --summary` each. Printed, not
# asserted (shared, noisy machines): a run that regresses to seconds shows
# here, marked "SLOW" at 1 s and over.
BUILD=${BUILD:-build}
bin="$BUILD/cvtbench"
command -v bash >/dev/null 2>&1 || { echo "scenario CPU: bash missing, skipped"; exit 0; }
out=$(mktemp "${TMPDIR:-/tmp}/cvtbench-bench.XXXXXX")
all=$(mktemp "${TMPDIR:-/tmp}/cvtbench-bench.XXXXXX")
trap 'rm -f "$out" "$all"' EXIT
for scn in $(find scenarios tests/fuzz/corpus -name '*.scn' -type f | LC_ALL=C sort); do
	# bash's time: user and system CPU to the millisecond (getrusage), where
	# /usr/bin/time rounds a 10 ms run to 0.00
	bash -c 'TIMEFORMAT="%3U %3S"; { time "$0" run "$1" --summary >/dev/null 2>&1; } 2>"$2"' "$bin" "$scn" "$out"
	rc=$?
	awk -v s="$scn" -v rc="$rc" 'END { printf "%.3f %s %s\n", $1 + $2, s, rc }' "$out" >>"$all"
done
# the shipped ones each, the corpus as its total and its slowest
awk '$2 !~ /^tests\// { printf "scenario %s: %.3f s CPU (exit %s)%s\n", $2, $1, $3, ($1 >= 1 ? "  SLOW" : "") }' "$all"
awk '$2 ~ /^tests\// { n++; t += $1; if ($1 >= max) { max = $1; at = $2 } if ($1 >= 1) slow = slow " " $2 }
	END { if (n) printf "test scenarios (%d, tests/fuzz/corpus): %.3f s CPU in all, slowest %s %.3f s%s\n",
		n, t, at, max, (slow == "" ? "" : "  SLOW:" slow) }' "$all"
exit 0
