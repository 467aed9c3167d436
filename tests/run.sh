#!/bin/sh
# Runs every unit test binary and every shell test, JOBS at a time (default:
# one more than the cores, `nproc` + 1: the workbench's tmux tests mostly
# wait for their terminal, and a third test uses that time; 60.7 s against
# 64.6 s wall for the same 113 s of CPU on 2 cores), and prints one closing
# line "N passed, N failed".
# Unit tests count cmocka's cases; shell tests count their "ok"/"not ok"
# lines (tests/shell/lib.sh). A binary or script that dies without
# reporting counts as one failure. T=NAME runs only the test of that name
# (test_summary, test_cli_run), unit or shell.
#
# Each test runs through tests/run-one.sh with a TMUX_TMPDIR of its own, so
# no two share a tmux server (lib.sh gives each its temporary folder); the
# tests that run `make` only read the build (make test builds it first).
# The longest start first (the walls of the last run, kept in
# $BUILD/test-logs/durations), so the last to finish is a short one.
# Results print in a fixed order (unit tests, then shell tests, each by
# name) as soon as every test before them is done: two runs' outputs compare
# line by line whatever the machine's load, and a slow test early in the
# order holds back only the printing, never the running. Then the suite's
# wall and CPU time (user + system of every test process, the runner's own
# included), then the closing line.
BUILD=${BUILD:-build}
T=${T:-}
JOBS=${JOBS:-$(($(nproc 2>/dev/null || echo 2) + 1))}
export CVTBENCH="$PWD/$BUILD/cvtbench" CVT_TOP="$PWD" CVT_BUILD="$PWD/$BUILD"
# the program linked shared, for valgrind (the Makefile's SHARED_BIN)
CVTBENCH_SHARED="$PWD/$BUILD/cvtbench-shared"
[ -x "$CVTBENCH_SHARED" ] || CVTBENCH_SHARED=$CVTBENCH
export CVTBENCH_SHARED
log_dir="$BUILD/test-logs"
mkdir -p "$log_dir"
durations="$log_dir/durations"
# before any timing exists (a fresh clone): the slowest of the last measure
slow_first="test_install_deb test_pair_corners test_valgrind test_param_corners test_tui_tmux
test_tui_valgrind test_figures test_tui_storm test_cli_sweep test_reference"
suite_start=$(date +%s.%N)

# the tests, in the order their results print: "NAME KIND PATH"
list="$log_dir/.list"
: >"$list"
for bin in "$BUILD"/tests/test_*; do
	[ -x "$bin" ] || continue
	case "$bin" in *.d) continue ;; esac
	# a binary whose source is gone (a test renamed or removed since that
	# build) is not a test of this tree
	name=$(basename "$bin")
	if [ ! -f "tests/unit/$name.c" ] && [ ! -f "tests/unit/core/$name.c" ]; then
		echo "skipped $bin: no tests/unit/$name.c or tests/unit/core/$name.c (a stale build; make clean removes it)" >&2
		continue
	fi
	echo "$name unit $bin" >>"$list"
done
for sh in tests/shell/test_*.sh; do
	[ -f "$sh" ] || continue
	echo "$(basename "$sh" .sh) shell $sh" >>"$list"
done
# names are unique across the two kinds (T=NAME, one log and one result
# file per name): a second test of a name is a failure, not a second run
dups=$(awk '{ n[$1]++ } END { for (k in n) if (n[k] > 1) print k }' "$list")
if [ -n "$dups" ]; then
	echo "two tests share a name (unit and shell tests need different names): $dups"
	echo "0 passed, 1 failed"
	exit 1
fi
if [ -n "$T" ]; then
	awk -v t="$T" '$1 == t' "$list" >"$list.t" && mv "$list.t" "$list"
	if [ ! -s "$list" ]; then
		echo "no test named '$T' (unit tests: $BUILD/tests/test_*, shell tests: tests/shell/test_*.sh)"
		echo "0 passed, 1 failed"
		exit 1
	fi
fi
while read -r name kind path; do rm -f "$log_dir/$name.res"; done <"$list"

# the start order: longest first by the last walls; a test without one
# (new, or no timing yet) before those with one, the seed list first
[ -f "$durations" ] || : >"$durations"
awk -v seed="$slow_first" '
	BEGIN { n = split(seed, s, /[ \n]+/); for (i = 1; i <= n; i++) rank[s[i]] = n - i + 1 }
	FILENAME == ARGV[1] { wall[$1] = $2; next }
	{ w = ($1 in wall) ? wall[$1] : 1e6 + rank[$1] + ($2 == "shell"); print w, $0 }' \
	"$durations" "$list" | sort -k1,1gr | cut -d' ' -f2- >"$list.start"

# The printer: a line on the FIFO for every finished test; prints each
# result once every result before it (in the list's order) has printed.
fifo="$log_dir/.done"
rm -f "$fifo"
mkfifo "$fifo" || exit 1
show() { # name: prints its result, adds to the totals (no process when it passed)
	name_=$1
	if ! read -r p_ f_ rc_ wall_ cpu_ <"$log_dir/$name_.res" 2>/dev/null; then
		p_=0 f_=1 rc_=- # no result: run-one.sh itself was stopped
	fi
	log="$log_dir/$name_.log"
	if [ "$f_" -gt 0 ]; then
		echo "FAIL $name_ ($p_ passed, $f_ failed, exit $rc_) — see $log"
		rel=$(grep -E '^not ok |\[  FAILED  \]|ERROR|error:|Sanitizer|runtime error|^#' "$log" 2>/dev/null | head -20)
		[ -n "$rel" ] || rel=$(tail -n 10 "$log" 2>/dev/null)
		[ -n "$rel" ] || rel="(the log is empty)"
		printf '%s\n' "$rel" | sed 's/^/    /'
		echo "$name_" >>"$log_dir/.failed"
	else
		LC_ALL=C printf 'ok   %-26s %5d %6.1f s, %6.1f s CPU\n' "$name_" "$p_" "$wall_" "$cpu_"
	fi
	echo "$p_ $f_" >>"$log_dir/.counts"
}
printer() {
	: >"$log_dir/.counts"
	: >"$log_dir/.failed"
	exec 4<"$list"
	all=0
	if read -r name kind path <&4; then
		while [ $all -eq 0 ]; do
			while [ -f "$log_dir/$name.res" ]; do
				show "$name"
				read -r name kind path <&4 || { all=1; break; }
			done
			[ $all -eq 1 ] || read -r done_name || break
		done
		# the FIFO closed with results missing: show them as failures
		while [ $all -eq 0 ]; do
			show "$name"
			read -r name kind path <&4 || all=1
		done
	fi
	# every result is out, but the last tests may still be saying so:
	# keep the FIFO open until its end, or they would wait for a reader
	while read -r done_name; do :; done
}
printer <"$fifo" &
printer_pid=$!
trap 'kill "$printer_pid" 2>/dev/null; rm -f "$fifo"; exit 130' INT TERM
exec 3>"$fifo"
# the tests do not inherit the FIFO's write end (a daemon they leave would
# keep the printer waiting); run-one.sh opens it by name
CVT_RUN_FIFO=$fifo xargs -P "$JOBS" -L 1 sh tests/run-one.sh "$log_dir" <"$list.start" 3>&-
exec 3>&-
wait "$printer_pid"
rm -f "$fifo" "$list.start"

# the walls of this run for the next one's start order (new before old;
# a whole run keeps only the tests that are still there)
old_durations=$durations
[ -n "$T" ] || old_durations=/dev/null
while read -r name kind path; do
	[ -f "$log_dir/$name.res" ] && echo "$name $(cut -d' ' -f4,5 "$log_dir/$name.res")"
done <"$list" | cat - "$old_durations" | awk '!seen[$1]++' | sort >"$durations.new"
mv "$durations.new" "$durations"

passed=$(awk '{ s += $1 } END { print s + 0 }' "$log_dir/.counts")
failed=$(awk '{ s += $2 } END { print s + 0 }' "$log_dir/.counts")
[ -s "$log_dir/.failed" ] && echo "failed: $(tr '\n' ' ' <"$log_dir/.failed")"
suite_end=$(date +%s.%N)
times >"$log_dir/.times" # not in a pipe: a subshell's times are its own
awk -v a="$suite_start" -v b="$suite_end" -v j="$JOBS" 'NR == 2 {
	s = 0
	for (i = 1; i <= 2; i++) { split($i, t, "m"); sub("s", "", t[2]); s += t[1] * 60 + t[2] }
	printf "suite: %.1f s wall, %.1f s CPU (user + system of every test process), %d at a time\n", b - a, s, j }' "$log_dir/.times"
echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
