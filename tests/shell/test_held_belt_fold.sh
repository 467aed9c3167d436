# The held belt's fold: belt_slip on with the shoes behind it and the torque
# cam's c_q > 0. The belt is the first coupling and solves the locked loop,
# whose h has the same kink at the cam's corner as the shoes' (doc/MODEL.md
# "The fold's sliding mode"); without the fold's modes its torque crossed
# the corner back and forth every microsecond until its slip chattered, or
# the steps crept across jumps no event located and the ledger stayed open
# (issue 24, the soak's seeds 103 and 101; each case fails on the binary
# before the change).
. tests/shell/lib.sh

# the moped with a stiff primary spring, c_q 2.37: before, 114,988 steps
# at rtol 1e-8 and "the modes chatter" at 4.300 s at rtol 1e-9 ("torque
# cam: T_2 = 0", 1000 times within 5 ns)
preset_case "$TMP/slip.scn" moped-50 'set Jf *1.2\nset F_p0 *2.503\nat 12.976 set throttle 0.16\nat 3.864 set throttle 0.172\nat 7.821 set theta_cam *1.574\nset belt_slip on\nset c_q 2.37\n'
for rtol in 1e-8 1e-9; do
	expect_status "moped, belt slip, c_q 2.37, rtol $rtol: runs to the end" 0 \
		$CVTBENCH run "$TMP/slip.scn" --set rtol=$rtol --summary=all
	steps=$(val steps "$TMP/out")
	check "... in $steps steps (fewer than 20000)" nums "$steps" -- test "$steps" -lt 20000
	check "... the ledger closes, the CVT loss >= 0" ledger_closes "$TMP/out" 1e-7
	check "... no loss below zero" awk -F= '/^loss_/ { if ($2 + 0 < 0) bad = 1 } END { exit bad }' "$TMP/out"
done

# the moped coasting at its high stop with c_q 1.29: the belt's torque
# cycles between the far root and the near one; before, its ledger closed
# to 1.5e-6 at rtol 1e-8 and 1.9e-7 at 1e-9 (the jumps unlocated), now to
# 1.3e-7 and 1.1e-9: the error the tolerance sets
preset_case "$TMP/coast.scn" moped-50 'set ratio_min *0.9887\nat 11.601 set throttle 0\nat 6.973 set mu_clutch *0.2583\nset belt_slip on\nset c_q 1.29\n'
expect_status "moped, belt slip, c_q 1.29, coasting at its high stop: runs to the end" 0 \
	$CVTBENCH run "$TMP/coast.scn" --summary=all
check "... the ledger closes to 5e-7 at rtol 1e-8" ledger_closes "$TMP/out" 5e-7
expect_status "... at rtol 1e-9" 0 $CVTBENCH run "$TMP/coast.scn" --set rtol=1e-9 --summary=all
check "... the ledger closes to 1e-8 there" ledger_closes "$TMP/out" 1e-8
$CVTBENCH run "$TMP/coast.scn" --csv - --every 0.001 --columns T_belt,T_belt_cap,belt_slip >"$TMP/coast.csv" 2>/dev/null
check "... gripping, the belt never carries past its capacity" \
	awk -F, 'NR > 1 && $4 == 2 { n++; T = $2 < 0 ? -$2 : $2; if (T > $3 * (1 + 1e-6)) bad++ } END { exit !(n > 1000 && !bad) }' "$TMP/coast.csv"
