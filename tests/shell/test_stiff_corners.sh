# Issue 24, item 7 (the ramp's side; the clutch's chatter is in
# test_clutch_unlock.sh): a roller ramp shorter than the solver resolves is a
# corner (straight at phi_1), a short curved ramp is stiff (BDF) and its end
# a restart (doc/MODEL.md "Stiff corners"); a segment of 10000 steps without
# an event says on stderr what limits the step. CPU times: make bench
# (tests/bench-hangs.sh), never a wall limit here.
. tests/shell/lib.sh

B=$CVTBENCH
SC=scenarios/vehicles/scooter-125.scn
MO=scenarios/vehicles/moped-50.scn

top() { awk -F= '$1 == "top_speed_kmh" { print $2 }' "$1"; }
for preset in $SC $MO; do
	name=$(basename "$preset" .scn)
	$B run "$preset" --set phi_0=55 --metric top_speed_kmh,energy_residual >"$TMP/straight.txt"
	for rt in 1e-7 1e-6; do
		expect_status "$name, ramp_travel $rt mm (a corner): runs to the end" 0 \
			$B run "$preset" --set ramp_travel=$rt --metric top_speed_kmh,energy_residual
		check "... as the straight ramp at phi_1 does (top speed within 1e-6)" awk -v a="$(top "$TMP/out")" \
			-v b="$(top "$TMP/straight.txt")" 'BEGIN { d = a - b; exit !(a > 0 && d * d < 1e-12 * b * b) }'
	done
	for rt in 2e-5 1e-4 0.01; do
		expect_status "$name, ramp_travel $rt mm (a short curved ramp): runs to the end" 0 \
			$B run "$preset" --set ramp_travel=$rt --metric top_speed_kmh,energy_residual,loss_cvt
		check "... the ledger closes, the CVT loss >= 0" ledger_closes "$TMP/out" 1e-6
	done
done

# a stiff drive line without a damper, no event for seconds: the note
expect_status "study case, kt 1e6 and ct 0, Jv 0.001: runs" 0 $B run --set kt=1e6 --set ct=0 --set Jv=0.001 --metric steps
expect_text "... a note names the crawling segment" "$TMP/err" "cvtbench: note: t = "
expect_text "... its length" "$TMP/err" "10000 steps since the last event or restart"
expect_text "... and what limits the step" "$TMP/err" "the fastest state is twist_rate (spring"
expect_status "the default case: no note" 0 $B run
check "... stderr empty" test ! -s "$TMP/err"

# issue 24 item 5's "equations could not be evaluated": an explicit step's
# trial stage far past a stop (no belt geometry at i <= 0) failed the run;
# the variator is read at its table's end there and the step is rejected
printf 'include %s\nset ct 7.2\nset c_q 2.55\nat 4.54 set throttle 0\n' "$CVT_TOP/$SC" >"$TMP/q.scn"
expect_status "scooter, ct 7.2, c_q 2.55, throttle 0 at 4.54 s: runs to the end" 0 $B run "$TMP/q.scn" \
	--metric energy_residual,loss_cvt
check "... the ledger closes" awk -F= '$1 == "energy_residual" { ok = $2 < 1e-6 } END { exit !ok }' "$TMP/out"
printf 'include %s\nset k_p 1.921\nset m_roller 32.84\n' "$CVT_TOP/$MO" >"$TMP/q.scn"
expect_status "moped, k_p 1.921, m_roller 32.84: runs past 0.074 s to the end" 0 $B run "$TMP/q.scn" \
	--metric energy_residual
check "... the ledger closes" awk -F= '$1 == "energy_residual" { ok = $2 < 1e-6 } END { exit !ok }' "$TMP/out"

# issue 24: heavy shoes (m_shoe 5 kg, F_shoe 1e5 N, in range) stopped at
# 0.49 s with "T_2 is not finite (the clutch's locked equations)" though the
# clutch was still open: an explicit step of 0.13 s over the engagement
# corner, whose trial stages past it met a capacity growing with w_2^2 that
# overflowed (ERKStep cannot retry an evaluation). The shoe force is held
# at 1e4 rad/s, past any clutch, so the stage stays finite and the step is
# rejected; a slipping clutch whose capacity slope makes the flywheel stiff
# (e i^2 dT_cc/dw_2 / J_f) selects BDF (doc/MODEL.md "Stiff corners")
for case in "$SC 5000 100000 45" "$SC 300 10000 45" "$SC 5000 10000 45" "$MO 5000 100000 38" "$MO 1000 10000 38"; do
	# shellcheck disable=SC2086
	set -- $case
	expect_status "$(basename "$1" .scn), m_shoe $2 g, F_shoe $3 N: runs to the end" 0 \
		$B run "$1" --set m_shoe=$2 --set F_shoe=$3 --csv "$TMP/shoe.csv" --every 0.001 --columns clutch_state,n_s_rpm
	# the first torque where the shoes' pull beats the springs: w_2,e =
	# sqrt(F_shoe / (m_shoe r_shoe)), r_shoe the preset's
	check "... first torque at w_2,e (n_s within 1 % of sqrt(F_shoe/(m_shoe r_shoe)))" awk -F, -v m="$2" -v f="$3" -v r="$4" '
		NR == 1 { for (k = 1; k <= NF; k++) c[$k] = k; next }
		$c["clutch_state"] >= 1 { n = $c["n_s_rpm"]; found = 1; exit }
		END { if (!found) exit 1; w = sqrt(f / (m * 1e-3 * r * 1e-3)) * 30 / 3.14159265358979
		      d = n - w; exit !(d * d < 1e-4 * w * w) }' "$TMP/shoe.csv"
	$B run "$1" --set m_shoe=$2 --set F_shoe=$3 --metric energy_residual,loss_cvt >"$TMP/e.txt"
	check "... the ledger closes, the CVT loss >= 0" ledger_closes "$TMP/e.txt" 1e-8
done

# issue 24: a torque cam of 1e-6 mm (the open minimum's corner) pushed the
# Baja's secondary with 2e9 N through its torsion spring and failed at
# t = 0; r_cam is refused below 1 mm with its range, every front end alike
for preset in scenarios/vehicles/baja-ch440.scn $SC $MO; do
	expect_status "$(basename "$preset" .scn), r_cam 1e-6 mm: refused" 2 $B run "$preset" --set r_cam=1e-6
	expect_text "... naming the parameter, the value and the range" "$TMP/err" \
		"r_cam = 1e-06 is out of range: allowed [1, 500] mm"
	check "... nothing on stdout" test ! -s "$TMP/out"
done
printf 'include %s\nset r_cam 0.5\n' "$CVT_TOP/scenarios/vehicles/baja-ch440.scn" >"$TMP/cam.scn"
expect_status "a scenario's set r_cam 0.5: check refuses it" 2 $B check "$TMP/cam.scn"
expect_text "... with its line" "$TMP/err" "cam.scn:2"
expect_status "sweep --vary r_cam=0.5,30: refused" 2 $B sweep scenarios/vehicles/baja-ch440.scn --vary r_cam=0.5,30
expect_status "the Baja at r_cam 1 mm: runs to the end" 0 $B run scenarios/vehicles/baja-ch440.scn --set r_cam=1 \
	--metric energy_residual,loss_cvt
check "... the ledger closes, the CVT loss >= 0" ledger_closes "$TMP/out" 1e-6

# The scooter with c_q 2.62, F_fric_s 31.1 and a rough road (the soak's
# seed 67) stopped with "the modes chatter" at the shift friction's upper
# band edge at 8.5235 s: the lock's far root below the cam's corner was
# lost where the walk that seeks it doubled its steps past it and the
# unstable root together (doc/MODEL.md "The far root kept"). It runs to
# the end.
preset_case "$TMP/chatter.scn" scooter-125 'set Pmax *4.06\nat 8.939 set gov_droop *1.597\nat 7.578 set throttle 0.103\nset load rough\nset c_q 2.62\nset F_fric_s 31.1\n'
expect_status "scooter, rough road, c_q 2.62, F_fric_s 31.1: runs past the band edge at 8.5235 s to the end" 0 \
	$B run "$TMP/chatter.scn" --summary=all
check "... the ledger closes, the CVT loss >= 0" ledger_closes "$TMP/out" 1e-8

# Two modes each of which ends at once in the other's motion: the shift
# friction's slide up and its stick, where the slide's torque moves the
# cam's share of F_p* (c_q > 2) back inside the band and the stick's
# pushes it out again: the moped with belt slip, c_q 2.37, F_fric_p 9.91
# and a soft drive line (kt x0.2233), coasting down a 17.3 % grade, at
# 7.8187 s (the soak's seed 105). No mode fits there: the motion would
# slide along the band's edge, a mode the model does not have. 1000 events
# in a row that each end a segment of no length stop the run with the
# event that chatters (doc/MODEL.md "Initial state, events and restarts").
preset_case "$TMP/band.scn" moped-50 'set kt *0.2233\nat 7.105 set throttle 0\nset grade 17.3\nset belt_slip on\nset c_q 2.37\nset F_fric_p 9.91\n'
expect_status "moped, belt slip, c_q 2.37, F_fric_p 9.91: the band edge chatters, exit 1" 1 \
	$B run "$TMP/band.scn" --csv "$TMP/band.csv"
expect_text "... the message names the instant and the event" "$TMP/err" \
	'the modes chatter at t = 7.8186826'
expect_text "... and the event that chatters" "$TMP/err" '"shift friction: upper band edge" (forces)'
check "... and leaves no partial CSV" test ! -e "$TMP/band.csv"
