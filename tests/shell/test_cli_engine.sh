# The motoring torque and the speed governor from the command language
# (doc/MODEL.md "Motoring torque and engine braking", "Speed governor"):
# engine_drag's bad input names the file, line and column and the command;
# on the 125 cc preset a closed throttle at 42 km/h brakes (about 20 N*m at
# the wheel, issue 22's figure; the wheel torque goes
# negative, the engine's work falls, the ledger still closes); save writes
# the drag back so the saved run replays bit for bit; gov_rpm's checks.
. tests/shell/lib.sh

preset="$CVT_TOP/scenarios/vehicles/scooter-125.scn"

printf 'set engine curve\nengine_curve 1000:5 6000:9\nengine_drag 1000:1 800:2\n' >"$TMP/bad.scn"
expect_status "a drag curve out of order is bad input" 2 "$CVTBENCH" run "$TMP/bad.scn"
expect_text "the message names the file, line and the command" "$TMP/err" "bad.scn:3:"
expect_text "the message names engine_drag's rule" "$TMP/err" "engine_drag point 2"

printf 'engine_drag 1000:1 6000:2\nend 1\n' >"$TMP/nocurve.scn"
expect_status "engine_drag without the curve engine is bad input" 2 "$CVTBENCH" run "$TMP/nocurve.scn"
expect_text "it says what is missing" "$TMP/err" "set engine curve"

printf 'set gov_rpm 3000\nend 1\n' >"$TMP/nogov.scn"
expect_status "gov_rpm without the curve engine is bad input" 2 "$CVTBENCH" run "$TMP/nogov.scn"

# closed throttle at 42 km/h (3.7 s into the launch), with the preset's
# drag and without it (issue 22: about 20 N*m at the wheel, -3 without)
{ grep -v '^end\|^engine_drag' "$preset"; echo "at 3.7 set throttle 0"; echo "end 4.5"; } >"$TMP/coast.scn"
{ grep -v '^end' "$preset"; echo "at 3.7 set throttle 0"; echo "end 4.5"; } >"$TMP/drag.scn"
"$CVTBENCH" run "$TMP/coast.scn" --summary >"$TMP/coast.sum"
"$CVTBENCH" run "$TMP/drag.scn" --summary >"$TMP/drag.sum"
t0=$(val final_torque "$TMP/coast.sum"); t1=$(val final_torque "$TMP/drag.sum")
check "the drag brakes at the wheel ($t1 N*m against $t0 without)" \
	awk -v a="$t0" -v b="$t1" 'BEGIN { exit !(a > -5 && b < -15 && b > -25) }'
r=$(val energy_residual "$TMP/drag.sum")
check "the ledger closes with engine braking ($r)" nums "$r" -- awk -v r="$r" 'BEGIN { exit !(r <= 1e-8) }'

# save in the workbench writes engine_drag back: the replay is the same run
{ grep -v '^end\|^engine_drag' "$preset"; echo "engine_drag 1500:0.8 5000:1.5 9500:3"; echo "end 30"; } >"$TMP/dragged.scn"
LC_ALL=C.UTF-8 XDG_STATE_HOME="$TMP/state" XDG_CONFIG_HOME="$TMP/config" "$CVTBENCH" tui --headless "$TMP/dragged.scn" \
	--keys "<Wait:2>0<Wait:1>:save $TMP/saved.scn<Enter>:csv $TMP/live.csv<Enter>" --dump /dev/null
expect_text "the saved scenario holds the drag curve" "$TMP/saved.scn" "engine_drag 1500:0.8 5000:1.5 9500:3"
"$CVTBENCH" run "$TMP/saved.scn" --csv "$TMP/replay.csv" --every 0.01 >/dev/null
head -n "$(wc -l <"$TMP/live.csv")" "$TMP/replay.csv" >"$TMP/replay-head.csv"
expect_same "the saved coast (throttle closed live) replays bit for bit" "$TMP/live.csv" "$TMP/replay-head.csv"
