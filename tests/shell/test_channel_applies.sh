# A channel the run does not have (the clutch's on the study case, which
# has no clutch; issue 24 item 14) is refused by every front end that names
# one, with the channel and why, exit 2 and nothing written; where the run
# has it, it is drawn.
. tests/shell/lib.sh

sc="$CVT_TOP/scenarios/vehicles/scooter-125.scn"
why="channel 'T_clutch' (torque through the clutch T_2) belongs to the clutch, and this run has no clutch"
expect_status "run --chart T_clutch, study case: exit 2" 2 $CVTBENCH run --chart T_clutch
expect_text "run --chart T_clutch: the channel and why" "$TMP/err" "$why"
check "run --chart T_clutch: no chart printed" test ! -s "$TMP/out"
expect_status "run --chart T_clutch, scooter: exit 0" 0 $CVTBENCH run "$sc" --chart T_clutch --size 40x5
check "run --chart T_clutch, scooter: its chart" grep -q "T_clutch (N\*m)" "$TMP/out"
expect_status "plot --channel T_clutch, study case: exit 2" 2 $CVTBENCH plot --channel T_clutch -o "$TMP/p.png"
expect_text "plot --channel T_clutch: the channel and why" "$TMP/err" "$why"
check "plot --channel T_clutch: nothing written" test ! -e "$TMP/p.png"
expect_status "plot --channel n_p_rpm --vs n_bell_rpm, study case: exit 2" 2 \
	$CVTBENCH plot --channel n_p_rpm --vs n_bell_rpm
expect_text "plot --vs n_bell_rpm: the channel and why" "$TMP/err" "channel 'n_bell_rpm' (clutch bell speed) belongs to the clutch"
expect_status "spectrum --channel T_clutch, study case: exit 2" 2 $CVTBENCH spectrum --channel T_clutch
expect_text "spectrum --channel T_clutch: the channel and why" "$TMP/err" "$why"
expect_status "compare -o --channel T_clutch, study case: exit 2" 2 \
	$CVTBENCH compare --with ct=3 -o "$TMP/c.png" --channel T_clutch
expect_text "compare --channel T_clutch: the run, the channel and why" "$TMP/err" "compare: default: $why"
check "compare refused: nothing written" test ! -e "$TMP/c.png"
# a channel of the study's table that needs a part: throttle without an engine curve
expect_status "plot --channel throttle with engine power: exit 2" 2 $CVTBENCH plot --channel throttle
expect_text "plot --channel throttle: its part, and when it applies" "$TMP/err" \
	"channel 'throttle' (throttle command (engine = curve)) belongs to the engine corners, and this run has no engine corners"

# the workbench: refused on its message line, the layout unchanged
tui() { "$CVTBENCH" tui --headless --size 160x32 "$@"; }
tui --keys '<Wait:1>:chart T_clutch<Enter>' --dump "$TMP/t1" 2>/dev/null
expect_text "tui chart T_clutch, study case: the channel and why" "$TMP/t1" "$why"
tui --keys '<Wait:1>' --dump "$TMP/t0" 2>/dev/null
sed 31d "$TMP/t1" >"$TMP/t1.rest"; sed 31d "$TMP/t0" >"$TMP/t0.rest"
expect_same "tui chart T_clutch refused: the charts as they were" "$TMP/t0.rest" "$TMP/t1.rest"
tui --keys '<Wait:1>:chart n_p_rpm vs n_bell_rpm<Enter>' --dump "$TMP/t2" 2>/dev/null
expect_text "tui chart ... vs n_bell_rpm, study case: the x channel and why" "$TMP/t2" \
	"channel 'n_bell_rpm' (clutch bell speed) belongs to the clutch"
tui "$sc" --keys '<Wait:1>:chart T_clutch<Enter>' --dump "$TMP/t3" 2>/dev/null
expect_text "tui chart T_clutch, scooter: drawn" "$TMP/t3" "layout 5: T_clutch"
