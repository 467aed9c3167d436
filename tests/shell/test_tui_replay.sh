# Issue 24, item 6: the workbench equals run. A command that changes nothing
# (a refused `a` under the forces law, `-` at throttle 0, `:set ct 30` at
# ct = 30) neither stops nor restarts the integrator, in the workbench and
# in a scenario file; a :save replays the live run bit for bit.
. tests/shell/lib.sh

B=$CVTBENCH
tui() { $B tui --headless --no-init "$@"; }
same_rows() { # A B: every row of A is the row of B at its t, byte for byte
	awk -F, 'NR == FNR { row[$1] = $0; next } FNR > 1 { n++; if (row[$1] != $0) bad++ }
		END { exit !(n > 100 && bad == 0) }' "$2" "$1"
}
toggling() { # PRESET: the preset, its throttle toggled every 0.1 s to 3 s
	echo "include $CVT_TOP/$1"
	k=1
	while [ $k -le 29 ]; do
		echo "at $(awk -v k=$k 'BEGIN { print k / 10 }') set throttle $((k % 2))"
		k=$((k + 1))
	done
	echo "end 3"
}
for preset in scenarios/vehicles/scooter-125.scn scenarios/vehicles/moped-50.scn; do
	name=$(basename "$preset" .scn)
	toggling "$preset" >"$TMP/tog.scn"
	ct=$(sed -n 's/^set ct \([0-9.]*\).*/\1/p' "$preset")
	$B run "$TMP/tog.scn" --csv "$TMP/run.csv"
	for keys in 'a' '-' ":set ct $ct<Enter>" ':set throttle 0<Enter>' ':set throttle *1<Enter>'; do
		tui "$TMP/tog.scn" --keys "<Wait:1.04>$keys<Wait:1.96>:csv $TMP/live.csv<Enter>" --dump /dev/null
		check "$name, throttle toggled, '$keys' at 1.04 s (changes nothing): the rows are run's" \
			same_rows "$TMP/live.csv" "$TMP/run.csv"
	done
	tui "$TMP/tog.scn" --keys "<Wait:1.04>:set ct $ct<Enter>" --dump "$TMP/screen.txt"
	expect_text "$name: ':set ct $ct' says it changes nothing" "$TMP/screen.txt" "ct is already $ct: nothing to change"
	tui "$TMP/tog.scn" --keys "<Wait:1.04>a" --dump "$TMP/screen.txt"
	expect_text "$name: a refused 'a' says why" "$TMP/screen.txt" "'accelerate' does not apply"
	# a scenario's own command that changes nothing: no restart either
	{ cat "$TMP/tog.scn"; echo "at 1.05 set ct $ct"; echo "at 1.15 set throttle 1"; } >"$TMP/tog2.scn"
	$B run "$TMP/tog2.scn" --csv "$TMP/run2.csv"
	expect_same "$name: 'at 1.05 set ct $ct' and a throttle already 1 leave run's CSV as it was" \
		"$TMP/run.csv" "$TMP/run2.csv"
	# commands typed live, no-ops among them, replayed from :save: bit for bit
	tui "$TMP/tog.scn" --keys "<Wait:0.52>a<Wait:0.3>:set ct $ct<Enter><Wait:0.31>:set ct 15<Enter><Wait:0.2>-<Wait:0.33>+<Wait:0.4>:set kt *1.5<Enter><Wait:0.5>:save $TMP/sv.scn<Enter>:csv $TMP/sv-live.csv<Enter>" --dump /dev/null
	$B run "$TMP/sv.scn" --csv "$TMP/sv-run.csv"
	check "$name: the replay of :save equals the live run, every row bit for bit" \
		same_rows "$TMP/sv-live.csv" "$TMP/sv-run.csv"
done
# the study's schedule law: a value already in force changes nothing there too
$B run --csv "$TMP/run.csv" --set t_end=3
tui --keys "<Wait:1.04>:set ct 5<Enter><Wait:1.96>:csv $TMP/live.csv<Enter>" --dump /dev/null
check "study case, ':set ct 5' at ct = 5: the rows are run's" same_rows "$TMP/live.csv" "$TMP/run.csv"
tui --keys "<Wait:1.04>:set ct 6<Enter><Wait:1.96>:save $TMP/s.scn<Enter>:csv $TMP/live.csv<Enter>" --dump /dev/null
$B run "$TMP/s.scn" --csv "$TMP/srun.csv"
check "study case, a real change: the replay of :save equals the live run" same_rows "$TMP/live.csv" "$TMP/srun.csv"
