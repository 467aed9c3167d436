#!/bin/sh
# make bench, issue 21: a 2-parameter calibration (m_roller, F_s0) of the
# scooter preset against a 30 s, 50 Hz log of known truth (11.3 g, 680 N,
# 50 rpm of noise): CPU time of the whole fit, its runs and iterations
# (target <= 2 s CPU). One job, so the figure is the work, not the machine.
BUILD=${BUILD:-build}
bin="$BUILD/cvtbench"
sc=scenarios/vehicles/scooter-125.scn
tmp=$(mktemp -d "${TMPDIR:-/tmp}/cvtbench-bench.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
scripts/make-log.sh --cvtbench "$bin" --set m_roller=11.3 --set F_s0=680 --noise-rpm 50 --seed 1 \
	--every 0.02 "$sc" >"$tmp/log.csv" || exit 1
"$bin" fit "$sc" --log "$tmp/log.csv" --free "m_roller:*0.7:*1.3,F_s0:*0.7:*1.3" --jobs 1 \
	>"$tmp/out" 2>"$tmp/err" || { echo "fit: the calibration failed"; exit 0; }
sed -n 's/^fit: \([0-9]*\) runs, \([0-9]*\) iterations, \([0-9.]*\) s CPU, \([0-9.]*\) s wall$/fit: 2-parameter calibration of scooter-125 against a 30 s 50 Hz log: \3 s CPU (target <= 2 s), \4 s wall, \1 runs, \2 iterations/p' "$tmp/err"
