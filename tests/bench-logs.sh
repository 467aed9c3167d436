#!/bin/sh
# make bench, issue 20: what scoring against a measured log and comparing
# setups cost. The scooter's 30 s launch against a 100 Hz log of it (3000
# rows: time in 10 ms, rpm whole, km/h to 0.01, as loggers write them;
# target: run --log adds <= 10 % to the run), and `compare` of two setups
# against the two runs (target <= their sum + 5 %). callgrind instruction
# counts of whole processes when valgrind is installed (start-up included,
# the one figure a shared machine does not blur), else CPU time of 20 runs
# each.
BUILD=${BUILD:-build}
bin="$BUILD/cvtbench"
sc=scenarios/vehicles/scooter-125.scn
tmp=$(mktemp -d "${TMPDIR:-/tmp}/cvtbench-bench.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
"$bin" run "$sc" --csv "$tmp/run.csv" --every 0.01 >/dev/null || exit 1
awk -F, 'NR == 1 { for (k = 1; k <= NF; k++) c[$k] = k; print "Time,RPM,Speed"; next }
	{ printf "%.2f,%.0f,%.2f\n", $c["t"], $c["n_p_rpm"], $c["v_kmh"] }' "$tmp/run.csv" >"$tmp/log.csv"
if command -v valgrind >/dev/null 2>&1; then
	ir() {
		valgrind --tool=callgrind --callgrind-out-file="$tmp/cg" "$@" >/dev/null 2>&1 || return 1
		awk '/^(summary|totals):/ { print $2; exit }' "$tmp/cg"
	}
	how="M instructions (callgrind)"
	scale=1e-6
else
	[ -x /usr/bin/time ] || { echo "logs: neither valgrind nor /usr/bin/time, skipped"; exit 0; }
	ir() {
		/usr/bin/time -f '%U %S' -o "$tmp/t" sh -c 'for k in 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20; do
			"$@" >/dev/null 2>&1 || exit 1; done' sh "$@" || return 1
		awk '{ printf "%.0f", ($1 + $2) * 1e6 / 20 }' "$tmp/t"
	}
	how="ms CPU a run (20 runs)"
	scale=1e-3
fi
run=$(ir "$bin" run "$sc") || exit 1
logged=$(ir "$bin" run "$sc" --log "$tmp/log.csv") || exit 1
light=$(ir "$bin" run "$sc" --set m_roller=8) || exit 1
both=$(ir "$bin" compare "$sc" --with m_roller=8) || exit 1
awk -v a="$run" -v b="$logged" -v c="$light" -v d="$both" -v s="$scale" -v how="$how" 'BEGIN {
	printf "scooter-125 run: %.2f, with --log (100 Hz, 3000 rows): %.2f %s: +%.1f %% (target <= 10 %%)\n", a * s, b * s, how, 100 * (b - a) / a
	printf "compare scooter-125 --with m_roller=8: %.2f against the two runs %.2f %s: %+.1f %% (target <= +5 %%)\n", d * s, (a + c) * s, how, 100 * (d - a - c) / (a + c) }'
