#!/bin/sh
# One test for tests/run.sh (started by xargs, several at once):
#   sh tests/run-one.sh LOG_DIR NAME KIND PATH
# Runs it with a TMUX_TMPDIR of its own (so the tmux servers of two tests,
# even on the same -L name, never meet; TMPDIR stays, as the paths in
# messages a test compares are as long as they were), output in LOG_DIR/NAME.log;
# then writes LOG_DIR/NAME.res, "PASSED FAILED EXIT WALL CPU" (seconds; CPU
# is user + system of every process the test waited for), by a rename, so
# the runner never reads half a line.
log_dir=$1 name=$2 kind=$3 path=$4
log="$log_dir/$name.log"
tmp=$(mktemp -d "${TMPDIR:-/tmp}/cvtbench-tmux.XXXXXX") || exit 1
start=$(date +%s.%N)
if [ "$kind" = unit ]; then
	TMUX_TMPDIR=$tmp "$path" >"$log" 2>&1
else
	TMUX_TMPDIR=$tmp sh "$path" >"$log" 2>&1
fi
rc=$?
# times: the shell's own line, then its children's ("0m1.230000s 0m0.140000s")
times >"$log_dir/$name.times" # not in $(...): a subshell's times are its own
cpu=$(awk 'NR == 2 {
	s = 0
	for (i = 1; i <= 2; i++) { split($i, a, "m"); sub("s", "", a[2]); s += a[1] * 60 + a[2] }
	printf "%.2f", s }' "$log_dir/$name.times")
rm -f "$log_dir/$name.times"
end=$(date +%s.%N)
rm -rf "$tmp"
if [ "$kind" = unit ]; then
	p=$(sed -n 's/^\[  PASSED  \] \([0-9]*\) test.*/\1/p' "$log" | tail -n 1)
	f=$(sed -n 's/^\[  FAILED  \] \([0-9]*\) test.*/\1/p' "$log" | tail -n 1)
else
	p=$(grep -c '^ok ' "$log")
	f=$(grep -c '^not ok ' "$log")
fi
p=${p:-0} f=${f:-0}
# a test that dies without saying why, or says nothing, is one failure
if [ "$rc" -ne 0 ] && [ "$f" -eq 0 ]; then f=1; fi
if [ "$p" -eq 0 ] && [ "$f" -eq 0 ]; then f=1; fi
printf '%s %s %s %.2f %s\n' "$p" "$f" "$rc" "$(echo "$start $end" | awk '{ print $2 - $1 }')" "$cpu" \
	>"$log_dir/$name.res.tmp"
mv "$log_dir/$name.res.tmp" "$log_dir/$name.res"
# tells the runner's printer (tests/run.sh) this one is done
[ -n "${CVT_RUN_FIFO:-}" ] && echo "$name" >"$CVT_RUN_FIFO"
exit 0
