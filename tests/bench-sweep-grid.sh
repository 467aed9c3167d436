#!/bin/sh
# make bench, issue 21: the scooter's 30 s launch swept over m_roller x F_s0
# x k_s with --metric engage_rpm,shift_rpm_mean,t_0_50,top_speed_kmh, CPU
# per point (target <= 2 ms). The grid is 10,000 points (25 x 20 x
# 20: m_roller 8:14:0.25, F_s0 500:975:25, k_s 10:19.5:0.5, ~40 s CPU);
# make bench runs a 500-point grid over the same box (5 x 10 x 10) with
# --jobs 1, so the figure is the work, not the machine's cores;
# BENCH_SWEEP_FULL=1 runs the whole 10,000. /usr/bin/time's user + system
# over the points (start-up included: 1/500 of a point's share).
BUILD=${BUILD:-build}
bin="$BUILD/cvtbench"
[ -x /usr/bin/time ] || { echo "sweep grid: /usr/bin/time missing, skipped"; exit 0; }
tmp=$(mktemp -d "${TMPDIR:-/tmp}/cvtbench-bench.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
if [ "${BENCH_SWEEP_FULL:-0}" = 1 ]; then
	axes="--vary m_roller=8:14:0.25 --vary F_s0=500:975:25 --vary k_s=10:19.5:0.5"
else
	axes="--vary m_roller=8:14:1.5 --vary F_s0=500:950:50 --vary k_s=10:19:1"
fi
# shellcheck disable=SC2086
/usr/bin/time -f '%U %S' -o "$tmp/cpu" "$bin" sweep scenarios/vehicles/scooter-125.scn $axes \
	--metric engage_rpm,shift_rpm_mean,t_0_50,top_speed_kmh --jobs 1 >"$tmp/rows" 2>"$tmp/err" ||
	{ echo "sweep grid: the sweep failed"; sed 's/^/#   /' "$tmp/err" | tail -3; exit 0; }
points=$(($(wc -l <"$tmp/rows") - 1))
awk -v n="$points" '{ s = $1 + $2 } END {
	printf "sweep grid: scooter-125 30 s launch, m_roller x F_s0 x k_s, 4 metrics, %d points, --jobs 1: %.2f ms CPU per point (target <= 2 ms; %.1f s for 10,000)\n", n, s * 1000 / n, s / n * 10000 }' "$tmp/cpu"
