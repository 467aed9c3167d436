# Issue 13, item 5: `check` passed what `run` then refused. Validation now
# follows the ratio schedule's history, so every such conflict is an exit-2
# error at its line and column, in check and in every subcommand's case
# preparation, and nothing runs.
. tests/shell/lib.sh

printf 'ratio 0.5\nat 2 set ratio_max 0.4\nend 10\n' >"$TMP/max.scn"
printf 'ratio 0.5\nat 2 set ratio_min 0.6\nend 10\n' >"$TMP/min.scn"
# hold at t = 5 keeps the ratio of that moment: 0.1 + 5 x 0.05625 = 0.38125
printf 'at 5 hold\nat 6 set ratio_max 0.3\nend 10\n' >"$TMP/hold.scn"

for s in max min hold; do
	f=$TMP/$s.scn
	expect_status "check $s.scn: exit 2" 2 $CVTBENCH check "$f"
	expect_text "... at line 2, column 20" "$TMP/err" "$s.scn:2:20: error: "
	expect_text "... saying the target leaves the range" "$TMP/err" "leaves the ratio target outside the range"
	for cmd in "run" "run --summary" "sweep --vary ct=5,10" "spectrum" "plot --channel v_kmh"; do
		# shellcheck disable=SC2086
		expect_status "$cmd $s.scn: exit 2, nothing runs" 2 $CVTBENCH $cmd "$f"
		expect_text "... the same error" "$TMP/err" "$s.scn:2:20: error: "
		check "... and no output" test ! -s "$TMP/out"
	done
done
expect_text "hold: the ratio at the moment of the hold" "$TMP/err" "ratio 0.38125 is out of range"

# what the run takes, check takes: the target follows ratio_max after an
# accelerate, and a hold below the new maximum stays inside it
printf 'ratio 0.5\nat 2 accelerate\nat 3 set ratio_max 0.4\nend 10\n' >"$TMP/ok1.scn"
printf 'at 1 hold\nat 2 set ratio_max 0.2\nend 10\n' >"$TMP/ok2.scn"
printf 'at 3 set ratio_max 0.5\nat 17 set ratio_max 0.9\nend 20\n' >"$TMP/ok3.scn"
for s in ok1 ok2 ok3; do
	expect_status "check $s.scn: valid" 0 $CVTBENCH check "$TMP/$s.scn"
	expect_status "run $s.scn: runs" 0 $CVTBENCH run "$TMP/$s.scn" --summary
done
# every shipped scenario still checks clean
for f in scenarios/*.scn; do
	expect_status "check $f" 0 $CVTBENCH check "$f"
done
