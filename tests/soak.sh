#!/bin/sh
# make soak: the long checks that do not fit in `make test` (issue 6).
#   1. one simulated day headless (t_end = 86400 s, CSV every 10 s): energy
#      residual < 1e-6, no NaN or inf in the CSV or the summary, peak RSS
#      bounded and flat over the second half of the run;
#   2. the parameter corners at full scale (tests/shell/test_param_corners.sh
#      with CVT_CORNERS=full: default t_end, the t_end row at 1e7 s), and
#      every pair of corners (test_pair_corners.sh with CVT_PAIRS=all);
#   3. a long fuzz run of the command language under ASan + UBSan
#      (make fuzz FUZZ_RUNS=$SOAK_FUZZ_RUNS FUZZ_TIME=$SOAK_FUZZ_TIME);
#   4. every tests/soak-*.sh (the workbench's key storm, its day run, ...).
# Each part prints "ok"/"not ok" lines and "# ..." figures; the logs go to
# $BUILD/soak-logs/. One closing line "N passed, N failed"; exit 1 on any
# failure. Takes about half an hour on 2 cores (the fuzz run and the 1e7 s
# corner are most of it); SOAK_FUZZ_RUNS=0 skips the fuzz run, and
# SOAK_PARTS="day corners pairs fuzz scripts" (the default) picks parts.
BUILD=${BUILD:-build}
MAKE=${MAKE:-make}
SOAK_FUZZ_RUNS=${SOAK_FUZZ_RUNS:-1000000}
SOAK_FUZZ_TIME=${SOAK_FUZZ_TIME:-3600}
SOAK_PARTS=${SOAK_PARTS:-day corners pairs fuzz scripts}
want() { case " $SOAK_PARTS " in *" $1 "*) return 0 ;; esac; return 1; }
export CVTBENCH="$PWD/$BUILD/cvtbench" CVT_TOP="$PWD" CVT_BUILD="$PWD/$BUILD"
log_dir="$BUILD/soak-logs"
mkdir -p "$log_dir"
passed=0
failed=0

# part NAME COMMAND...: runs it, shows its ok/not ok and "# " lines, counts.
part() {
	name=$1
	shift
	log="$log_dir/$name.log"
	echo "== $name"
	start=$(date +%s)
	"$@" >"$log" 2>&1
	rc=$?
	grep -E '^(ok|not ok) |^# ' "$log" | grep -Ev '^ok ' | sed 's/^/   /'
	p=$(grep -c '^ok ' "$log")
	f=$(grep -c '^not ok ' "$log")
	if [ "$rc" -ne 0 ] && [ "$f" -eq 0 ]; then f=1; echo "   not ok - $name exited $rc (see $log)"; fi
	if [ "$p" -eq 0 ] && [ "$f" -eq 0 ]; then f=1; echo "   not ok - $name reported nothing"; fi
	echo "   $name: $p passed, $f failed, $(($(date +%s) - start)) s"
	passed=$((passed + p))
	failed=$((failed + f))
}

# ---- 1. a day headless
day() ( # a subshell: its variables and trap stay its own
	tmp=$(mktemp -d "${TMPDIR:-/tmp}/cvtbench-soak.XXXXXX")
	trap 'rm -rf "$tmp"' EXIT
	# GNU time gives the true peak (ru_maxrss, the end of the run included);
	# the samples of VmHWM every 0.2 s show whether it stays flat
	timer=""
	[ -x /usr/bin/time ] && timer="/usr/bin/time -f %M -o $tmp/maxrss"
	$timer "$CVTBENCH" run --set t_end=86400 --csv "$tmp/day.csv" --every 10 --summary=all >"$tmp/sum" 2>"$tmp/err" &
	pid=$!
	sleep 0.1
	cpid=$pid
	[ -n "$timer" ] && cpid=$(pgrep -P "$pid" | head -n 1)
	t0=$(date +%s)
	while kill -0 "$pid" 2>/dev/null; do
		hwm=$(sed -n 's/^VmHWM:[[:space:]]*\([0-9]*\) kB/\1/p' "/proc/$cpid/status" 2>/dev/null)
		[ -n "$hwm" ] && echo "$(($(date +%s) - t0)) $hwm" >>"$tmp/rss"
		sleep 0.2
	done
	wait "$pid"
	rc=$?
	if [ "$rc" -eq 0 ]; then echo "ok - day run: exit 0"; else echo "not ok - day run: exit $rc"; sed 's/^/#   /' "$tmp/err"; fi
	resid=$(sed -n 's/^energy_residual=//p' "$tmp/sum")
	if awk -v r="$resid" 'BEGIN { exit !(r + 0 == r && r < 1e-6) }'; then
		echo "ok - day run: energy residual $resid < 1e-6"
	else
		echo "not ok - day run: energy residual '$resid'"
	fi
	num='^-?([0-9]+\.?[0-9]*|\.[0-9]+)([eE][-+]?[0-9]+)?$'
	bad=$(tail -n +2 "$tmp/day.csv" | tr ',' '\n' | grep -Evc "$num")
	rows=$(($(wc -l <"$tmp/day.csv") - 1))
	if [ "$bad" -eq 0 ] && [ "$rows" -eq 8641 ]; then
		echo "ok - day run: 8641 CSV rows (every 10 s), all finite"
	else
		echo "not ok - day run: $rows CSV rows, $bad non-finite fields"
	fi
	badsum=$(grep -v '^t_ramp_end=nan$' "$tmp/sum" | cut -d= -f2 | grep -Evc "$num")
	if [ "$badsum" -eq 0 ]; then echo "ok - day run: summary all finite"; else echo "not ok - day run: $badsum non-finite summary values"; fi
	cp "$tmp/rss" "$log_dir/day-rss.txt"
	# flat: from a quarter to three quarters of the run (the start fills
	# the 1 ms histories up to their bound; the end computes the summary)
	n=$(wc -l <"$tmp/rss")
	q1=$(sed -n "$((n / 4 + 1))p" "$tmp/rss" | cut -d' ' -f2)
	q3=$(sed -n "$((3 * n / 4 + 1))p" "$tmp/rss" | cut -d' ' -f2)
	peak=$(tail -n 1 "$tmp/rss" | cut -d' ' -f2)
	[ -s "$tmp/maxrss" ] && peak=$(tail -n 1 "$tmp/maxrss")
	if [ -n "$peak" ] && [ "$peak" -lt 102400 ]; then
		echo "ok - day run: peak RSS ${peak} kB < 100 MB"
	else
		echo "not ok - day run: peak RSS '${peak}' kB"
	fi
	if [ -n "$q1" ] && [ -n "$q3" ] && [ $((q3 - q1)) -lt 1024 ]; then
		echo "ok - day run: RSS flat (${q1} kB at a quarter of the run, ${q3} kB at three quarters)"
	else
		echo "not ok - day run: RSS grew from ${q1} kB at a quarter of the run to ${q3} kB at three quarters"
	fi
	echo "# day run: $(tail -n 1 "$tmp/rss" | cut -d' ' -f1) s wall, peak RSS ${peak} kB" \
		"(${q1} kB at a quarter, ${q3} kB at three quarters)," \
		"$(sed -n 's/^steps=//p' "$tmp/sum") steps, energy residual $resid," \
		"final $(sed -n 's/^final_speed_kmh=//p' "$tmp/sum") km/h"
)
want day && part day-run day

# ---- 2. parameter corners at full scale
want corners && part param-corners env CVT_CORNERS=full sh tests/shell/test_param_corners.sh
# every pair of corners, not make test's sample of 300
want pairs && part pair-corners env CVT_PAIRS=all sh tests/shell/test_pair_corners.sh
# every pair of the mechanical CVT's own parameters, on the 125 cc scooter
# through its launch (lock-up and the shift start within 6 s)
want pairs && part mech-pair-corners env CVT_PAIRS=all CVT_PAIRS_BASE=scenarios/vehicles/scooter-125.scn \
	CVT_PAIRS_OF="forces clutch belt_slip engine-corners" CVT_PAIRS_T_END=6 sh tests/shell/test_pair_corners.sh

# ---- 3. a long fuzz run
fuzz() (
	if ! command -v "${FUZZ_CC:-clang}" >/dev/null 2>&1; then
		echo "ok - fuzz # skip no clang"
		return 0
	fi
	$MAKE --no-print-directory fuzz FUZZ_RUNS="$SOAK_FUZZ_RUNS" FUZZ_TIME="$SOAK_FUZZ_TIME" >"$log_dir/fuzz-run.log" 2>&1
	rc=$?
	execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log_dir/fuzz-run.log" | tail -n 1)
	cov=$(grep -E '^#[0-9]+.*(DONE|cov:)' "$log_dir/fuzz-run.log" | tail -n 1 | sed 's/.*\(cov: [0-9]*\).*/\1/')
	if [ "$rc" -eq 0 ]; then
		echo "ok - fuzz: ${execs:-?} executions, no crash, no sanitizer report"
	else
		echo "not ok - fuzz: exit $rc after ${execs:-?} executions (see $log_dir/fuzz-run.log)"
		grep -E 'ERROR|SUMMARY|invariant|runtime error' "$log_dir/fuzz-run.log" | head -5 | sed 's/^/#   /'
	fi
	echo "# fuzz: ${execs:-?} executions, $cov, FUZZ_RUNS=$SOAK_FUZZ_RUNS FUZZ_TIME=$SOAK_FUZZ_TIME"
)
if want fuzz && [ "$SOAK_FUZZ_RUNS" -gt 0 ]; then part fuzz fuzz; fi

# ---- 4. the other soak scripts
for s in tests/soak-*.sh; do
	want scripts && [ -f "$s" ] || continue
	part "$(basename "$s" .sh)" sh "$s"
done

echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
