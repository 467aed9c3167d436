#!/bin/sh
# make bench: the wall time of make test's tests (after the build, which
# make bench does first), the median of BENCH_SUITE_RUNS whole runs of
# tests/run.sh (default 3; 0 skips it) on every core (JOBS overrides), and
# the median CPU time (user + system of every test process), the figure a
# shared machine moves least. Wall figures mean something only on an idle
# machine: the load average at the start is printed with them.
BUILD=${BUILD:-build}
runs=${BENCH_SUITE_RUNS:-3}
if [ "$runs" -le 0 ]; then
	echo "test suite: skipped (BENCH_SUITE_RUNS=0)"
	exit 0
fi
out=$(mktemp "${TMPDIR:-/tmp}/cvtbench-bench.XXXXXX")
trap 'rm -f "$out" "$out.log"' EXIT
load=$(cut -d' ' -f1 /proc/loadavg 2>/dev/null || echo "?")
k=0
while [ $k -lt "$runs" ]; do
	BUILD=$BUILD ./tests/run.sh >"$out.log" 2>&1
	# "suite: W s wall, C s CPU ...", then the closing line
	grep '^suite: ' "$out.log" >>"$out"
	last=$(tail -n 1 "$out.log")
	k=$((k + 1))
done
sort -t' ' -k2,2g "$out" | awk -v n="$runs" -v load="$load" -v last="$last" '
	{ w[NR] = $2; c[NR] = $5; jobs = $(NF - 3) }
	END {
		# medians: the walls sorted by the sort above, the CPU times here
		for (i = 1; i <= NR; i++) for (j = i + 1; j <= NR; j++) if (c[j] < c[i]) { t = c[i]; c[i] = c[j]; c[j] = t }
		m = int((NR + 1) / 2)
		printf "make test (the tests, after the build): %.1f s wall median of %d runs (%.1f..%.1f; target <= 60 s on two idle cores), " \
			"%.1f s CPU median (user + system), %s at a time, load average %s at the start; last run: %s\n",
			w[m], NR, w[1], w[NR], c[m], jobs, load, last }'
