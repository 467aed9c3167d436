#!/bin/sh
# One test for tests/run.sh (started by xargs, several at once):
#   sh tests/run-one.sh LOG_DIR NAME KIND PATH
# Runs it with a TMUX_TMPDIR of its own (so the tmux servers of two tests,
# even on the same -L name, never meet; TMPDIR stays, as the paths in
# messages a test compares are as long as they were), output in
# LOG_DIR/NAME.log; then writes LOG_DIR/NAME.res, "PASSED FAILED EXIT WALL
# CPU" (seconds; CPU is user + system of every process the test waited
# for), by a rename, so the runner never reads half a line. Four processes
# besides the test's own (mktemp, awk, mv, rm): the suite runs this for
# every test.
log_dir=$1 name=$2 kind=$3 path=$4
log="$log_dir/$name.log"
tmp=$(mktemp -d "${TMPDIR:-/tmp}/cvtbench-tmux.XXXXXX") || exit 1
# the wall clock without a process: /proc/uptime (10 ms), else date
now() { if read -r up _ </proc/uptime 2>/dev/null; then echo "$up"; else date +%s.%N; fi; }
start=$(now)
if [ "$kind" = unit ]; then
	TMUX_TMPDIR=$tmp "$path" >"$log" 2>&1
else
	TMUX_TMPDIR=$tmp sh "$path" >"$log" 2>&1
fi
rc=$?
end=$(now)
# times: the shell's own line, then its children's ("0m1.230000s 0m0.140000s");
# not in $(...), where a subshell's times are its own
times >"$tmp/times"
# counts: cmocka's last PASSED/FAILED lines, or the ok/not ok lines; a test
# that dies without saying why, or says nothing, is one failure
awk -v kind="$kind" -v rc="$rc" -v start="$start" -v end="$end" '
	FILENAME ~ /\/times$/ {
		if (FNR == 2) for (i = 1; i <= 2; i++) { split($i, a, "m"); sub("s", "", a[2]); cpu += a[1] * 60 + a[2] }
		next
	}
	kind == "unit" && /^\[  PASSED  \] [0-9]+ test/ { p = $4 + 0 }
	kind == "unit" && /^\[  FAILED  \] [0-9]+ test/ { f = $4 + 0 }
	kind != "unit" && /^ok / { p++ }
	kind != "unit" && /^not ok / { f++ }
	END {
		if (rc != 0 && f == 0) f = 1
		if (p == 0 && f == 0) f = 1
		printf "%d %d %s %.2f %.2f\n", p, f, rc, end - start, cpu
	}' "$tmp/times" "$log" >"$log_dir/$name.res.tmp"
mv "$log_dir/$name.res.tmp" "$log_dir/$name.res"
rm -rf "$tmp"
# tells the runner's printer (tests/run.sh) this one is done
[ -n "${CVT_RUN_FIFO:-}" ] && echo "$name" >"$CVT_RUN_FIFO"
exit 0
