# The variator's profiles from the command language (doc/MODEL.md "Ramp,
# flyweight and helix profiles"): a bad point names the file, line and the
# column of that point and the rule; a profile for the other primary and a
# flyweight primary without its ramp are bad input that says which needs
# which; save in the workbench writes every table back, and the saved run
# replays bit for bit; a flyweight primary with a helix launches the
# scooter and its ledger closes.
. tests/shell/lib.sh

preset="$CVT_TOP/scenarios/vehicles/scooter-125.scn"

printf 'set ratio_law forces\nramp_profile 0:30 5:33 4:35\nend 1\n' >"$TMP/order.scn"
expect_status "a ramp table out of order is bad input" 2 "$CVTBENCH" run "$TMP/order.scn"
expect_text "the message names the line and the third point's column" "$TMP/err" "order.scn:2:24:"
expect_text "... and the rule" "$TMP/err" "ramp_profile point 3: travel 4 mm must be above the previous point's 5 mm"

printf 'set ratio_law forces\nhelix_profile 0:40 6:x\nend 1\n' >"$TMP/nan.scn"
expect_status "a helix angle that is no number is bad input" 2 "$CVTBENCH" run "$TMP/nan.scn"
expect_text "the message names the point and the half" "$TMP/err" "nan.scn:2:20: error: point 2 '6:x': helix angle 'x' is not a number"

printf 'set ratio_law forces\nhelix_profile 0:40 6:95\nend 1\n' >"$TMP/steep.scn"
expect_status "a helix angle of 95 deg is bad input" 2 "$CVTBENCH" run "$TMP/steep.scn"
expect_text "it gives the range" "$TMP/err" "helix angle 95 deg must lie in (0, 90)"

printf 'set ratio_law forces\nset primary flyweight\nend 1\n' >"$TMP/noramp.scn"
expect_status "a flyweight primary without fly_ramp is bad input" 2 "$CVTBENCH" run "$TMP/noramp.scn"
expect_text "it names the command it needs" "$TMP/err" "fly_ramp R_MM:H_MM"

printf 'set ratio_law forces\nset primary flyweight\nfly_ramp 30:0 75:6\nramp_profile 0:30 10:40\nend 1\n' >"$TMP/both.scn"
expect_status "a roller ramp with a flyweight primary is bad input" 2 "$CVTBENCH" run "$TMP/both.scn"
expect_text "it says which needs which" "$TMP/err" "ramp_profile is given but primary = flyweight"

printf 'set ratio_law forces\nset primary flyweight\nfly_ramp 30:40 75:46\nend 1\n' >"$TMP/reach.scn"
expect_status "a flyweight that cannot reach its ramp over the travel is bad input" 2 "$CVTBENCH" run "$TMP/reach.scn"
expect_text "the message names the ramp's line and the travel it reaches" "$TMP/err" \
	"reach.scn:3:1: error: variator: flyweight: with the arm on its ramp the sheave travels only 16.0193 .. 49.3097 mm"

# a flyweight primary and a progressive helix with a torsion spring
baja="set primary flyweight
set m_fly 20
set fly_pivot_z 26
fly_ramp 30:0 45:3 60:5 75:6
helix_profile 0:40 6:36 12:32
set F_s0 400
set k_torsion 0.3
set torsion_preload 60"
{ grep -v '^end' "$preset"; echo "$baja"; echo "end 12"; } >"$TMP/fly.scn"
"$CVTBENCH" run "$TMP/fly.scn" --summary >"$TMP/fly.sum" 2>"$TMP/fly.err"
check "the flyweight launch runs" test -s "$TMP/fly.sum"
r=$(val energy_residual "$TMP/fly.sum"); top=$(val top_speed_kmh "$TMP/fly.sum")
check "its ledger closes ($r)" nums "$r" -- awk -v r="$r" 'BEGIN { exit !(r <= 1e-8) }'
check "it shifts and reaches speed ($top km/h in 12 s)" awk -v v="$top" 'BEGIN { exit !(v > 70) }'

# save writes the tables back as given: the replay is the same run
LC_ALL=C.UTF-8 XDG_STATE_HOME="$TMP/state" XDG_CONFIG_HOME="$TMP/config" "$CVTBENCH" tui --headless "$TMP/fly.scn" \
	--keys "<Wait:2>:save $TMP/saved.scn<Enter>:csv $TMP/live.csv<Enter>" --dump /dev/null
expect_text "the saved scenario holds fly_ramp" "$TMP/saved.scn" "fly_ramp 30:0 45:3 60:5 75:6"
expect_text "... and helix_profile" "$TMP/saved.scn" "helix_profile 0:40 6:36 12:32"
expect_text "... and the primary's kind" "$TMP/saved.scn" "set primary flyweight"
"$CVTBENCH" run "$TMP/saved.scn" --csv "$TMP/replay.csv" --every 0.01 >/dev/null
head -n "$(wc -l <"$TMP/live.csv")" "$TMP/replay.csv" >"$TMP/replay-head.csv"
expect_same "the saved flyweight run replays bit for bit" "$TMP/live.csv" "$TMP/replay-head.csv"

{ grep -v '^end' "$preset"; echo "ramp_profile 0:30 5.37:36.439415 10.74:40.964995"; echo "end 2"; } >"$TMP/ramp.scn"
LC_ALL=C.UTF-8 XDG_STATE_HOME="$TMP/state" XDG_CONFIG_HOME="$TMP/config" "$CVTBENCH" tui --headless "$TMP/ramp.scn" \
	--keys "<Wait:1>:save $TMP/ramp-saved.scn<Enter>" --dump /dev/null
expect_text "the saved scenario holds ramp_profile" "$TMP/ramp-saved.scn" "ramp_profile 0:30 5.37:36.439415 10.74:40.964995"
