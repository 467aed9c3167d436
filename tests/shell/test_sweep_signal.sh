# cvtbench sweep and SIGINT: the workers stop, the rows already complete
# are kept (whole lines), exit 130, no worker left behind.
. tests/shell/lib.sh

# More points than run before the signal, yet a bounded run should the
# signal be lost (20000 one-second runs).
: >"$TMP/out"
$CVTBENCH sweep --vary seed=0:19999:1 --set t_end=1 --metric peak_twist --jobs 2 >"$TMP/out" 2>"$TMP/err" &
pid=$!
# wait until rows arrive (the handler is installed, the workers run), ~20 s at most
n=0
while [ "$(wc -l < "$TMP/out")" -lt 3 ] && [ $n -lt 200 ] && kill -0 "$pid" 2>/dev/null; do
	sleep 0.1
	n=$((n + 1))
done
workers=$(ps -o pid= --ppid "$pid" 2>/dev/null | tr -d ' ')
kill -INT "$pid"
wait "$pid"
st=$?
check "SIGINT: exit status 130" test "$st" -eq 130
expect_text "SIGINT: says it was interrupted" "$TMP/err" "sweep: interrupted after"
check "SIGINT: two workers were running" test "$(echo "$workers" | grep -c .)" -eq 2
left=0
for w in $workers; do
	kill -0 "$w" 2>/dev/null && left=$((left + 1))
done
check "SIGINT: no worker left running" test "$left" -eq 0
rows=$(($(wc -l < "$TMP/out") - 1))
check "SIGINT: some rows, not all" test "$rows" -ge 2 -a "$rows" -lt 20000
check "SIGINT: every row is whole" awk -F, 'NR > 1 && (NF != 3 || $3 != "") { bad = 1 } END { exit bad || NR < 2 }' "$TMP/out"
check "SIGINT: rows in order from the first point" \
	awk -F, 'NR > 1 && $1 != NR - 2 { bad = 1 } END { exit bad || NR < 2 }' "$TMP/out"
