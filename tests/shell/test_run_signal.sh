# SIGINT/SIGTERM/SIGHUP during cvtbench run --csv FILE (issue 6): the
# temporary is removed, the target is not created (or keeps its old
# content), a message says so, and the process ends by the signal (exit
# status 130, 143, 129 to the shell). Then sweep and SIGTERM.
. tests/shell/lib.sh

# started_writing FILE PID: waits until the temporary beside FILE holds data
# (the handler is installed, the run is under way); ~20 s at most.
started_writing() {
	_n=0
	while [ $_n -lt 200 ] && kill -0 "$2" 2>/dev/null; do
		for _t in "$(dirname "$1")/.$(basename "$1")".*; do
			[ -s "$_t" ] && return 0
		done
		sleep 0.1
		_n=$((_n + 1))
	done
	return 1
}

for pair in INT:130 TERM:143 HUP:129; do
	sig=${pair%:*}
	want=${pair#*:}
	target="$TMP/day-$sig.csv"
	[ "$sig" = TERM ] && echo "old content" >"$target"
	# one simulated day, a row a second: it would take seconds to finish
	$CVTBENCH run --set t_end=86400 --csv "$target" --every 1 2>"$TMP/err-$sig" &
	pid=$!
	if started_writing "$target" "$pid"; then
		ok "SIG$sig: the run writes its temporary"
	else
		not_ok "SIG$sig: no temporary appeared"
	fi
	kill -"$sig" "$pid"
	wait "$pid"
	st=$?
	check "SIG$sig: exit status $want" test "$st" -eq "$want"
	check "SIG$sig: temporary removed" test -z "$(ls -A "$TMP" | grep "^\.day-$sig")"
	if [ "$sig" = TERM ]; then
		check "SIG$sig: the old target is untouched" test "$(cat "$target")" = "old content"
	else
		check "SIG$sig: no target written" test ! -e "$target"
	fi
	expect_text "SIG$sig: says what happened" "$TMP/err-$sig" "cvtbench: run: "
	expect_text "SIG$sig: names the file not written" "$TMP/err-$sig" "'$target' not written"
done

# an ignored SIGHUP (nohup) stays ignored: the run completes
(trap '' HUP; exec $CVTBENCH run --set t_end=3000 --csv "$TMP/nohup.csv" --every 1) &
pid=$!
started_writing "$TMP/nohup.csv" "$pid" || sleep 0.5
kill -HUP "$pid" 2>/dev/null
wait "$pid"
check "ignored SIGHUP: the run completes" test $? -eq 0 -a "$(wc -l <"$TMP/nohup.csv")" -eq 3002

# sweep and SIGTERM (SIGINT: test_sweep_signal.sh): the workers stop, the
# rows complete so far stay whole, exit status 143
# empty them first: the wait below must not see an older file before the
# (slow-starting, under ASan) sweep truncates it
: >"$TMP/sw.csv"
: >"$TMP/sw.err"
$CVTBENCH sweep --vary seed=0:19999:1 --set t_end=1 --metric peak_twist --jobs 2 >"$TMP/sw.csv" 2>"$TMP/sw.err" &
pid=$!
n=0
while [ "$(wc -l <"$TMP/sw.csv")" -lt 3 ] && [ $n -lt 200 ] && kill -0 "$pid" 2>/dev/null; do
	sleep 0.1
	n=$((n + 1))
done
workers=$(ps -o pid= --ppid "$pid" 2>/dev/null | tr -d ' ')
kill -TERM "$pid"
wait "$pid"
st=$?
check "sweep, SIGTERM: exit status 143" test "$st" -eq 143
expect_text "sweep, SIGTERM: says so" "$TMP/sw.err" "sweep: interrupted after"
expect_text "sweep, SIGTERM: names the signal" "$TMP/sw.err" "(SIGTERM)"
left=0
for w in $workers; do kill -0 "$w" 2>/dev/null && left=$((left + 1)); done
check "sweep, SIGTERM: two workers were running, none is left" test "$(echo "$workers" | grep -c .)" -eq 2 -a "$left" -eq 0
check "sweep, SIGTERM: every row is whole" awk -F, 'NR > 1 && (NF != 3 || $3 != "") { bad = 1 } END { exit bad || NR < 2 }' "$TMP/sw.csv"
