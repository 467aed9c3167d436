# At an idle the governor holds (throttle 0, the engine's drag against it),
# the step resolves the engine's own torque slope (doc/MODEL.md "Steps at a
# governed idle"; issue 24 item 18): the energy ledger closes far below
# the suite's 1e-8, rtol is the accuracy knob again, and the idle speed no
# longer wanders between the steps.
. tests/shell/lib.sh

for sc in scooter-125 moped-50; do
	f="$CVT_TOP/scenarios/vehicles/$sc.scn"
	prev=""
	for r in 1e-6 1e-8 1e-10; do
		$CVTBENCH run "$f" --set throttle=0 --set rtol=$r --metric energy_residual,final_primary_rpm >"$TMP/$r" 2>/dev/null
		res=$(sed -n 's/^energy_residual=//p' "$TMP/$r")
		# the ledger's error within 100 rtol of the energy that flowed
		check "$sc idle, rtol $r: energy_residual $res <= 100 rtol" \
			awk -v e="$res" -v r="$r" 'BEGIN { exit !(e != "" && e <= 100 * r) }'
	done
	check "$sc idle, rtol 1e-8: energy_residual below the suite's 1e-8 by 100" \
		nums "$(val energy_residual "$TMP/1e-8")" -- awk -v e="$(val energy_residual "$TMP/1e-8")" 'BEGIN { exit !(e <= 1e-10) }'
	# the idle speed at the end: the same equilibrium whatever rtol
	spread=$(sed -n 's/^final_primary_rpm=//p' "$TMP/1e-6" "$TMP/1e-8" "$TMP/1e-10" |
		awk 'NR == 1 { lo = hi = $1 } { lo = $1 < lo ? $1 : lo; hi = $1 > hi ? $1 : hi } END { if (NR == 3) printf "%.3g", hi - lo; else print "none" }')
	check "$sc idle: final rpm over rtol 1e-6..1e-10 within 1e-4 rpm ($spread)" \
		nums "$spread" -- awk -v s="$spread" 'BEGIN { exit !(s < 1e-4) }'
	# between the steps: the speed read every 0.05 s once settled holds still
	wander=$($CVTBENCH run "$f" --set throttle=0 --set t_end=15 --every 0.05 --csv - 2>/dev/null |
		awk -F, 'NR == 1 { for (k = 1; k <= NF; k++) c[$k] = k; next } $1 >= 5 { v = $c["n_p_rpm"];
			if (!n++) lo = hi = v; lo = v < lo ? v : lo; hi = v > hi ? v : hi } END { if (n) printf "%.3g", hi - lo; else print "none" }')
	check "$sc idle: n_p_rpm from 5 s to 15 s within 1e-3 rpm ($wander)" \
		nums "$wander" -- awk -v w="$wander" 'BEGIN { exit !(w < 1e-3) }'
done
# free on the limiter (shoes that never engage: the engine revs to the
# band and stays there, driving nothing): the same step limit, the same
# checks (the ledger was 2.0e-5, 4.5e-8, 3.3e-10 at rtol 1e-6, 1e-8, 1e-10)
for sc in scooter-125 moped-50; do
	f="$CVT_TOP/scenarios/vehicles/$sc.scn"
	for r in 1e-6 1e-8 1e-10; do
		$CVTBENCH run "$f" --set F_shoe=10000 --set rtol=$r --metric energy_residual,final_primary_rpm >"$TMP/lim-$sc-$r" 2>/dev/null
		res=$(val energy_residual "$TMP/lim-$sc-$r")
		check "$sc free on the limiter, rtol $r: energy_residual $res <= 100 rtol" \
			nums "$res" -- awk -v e="$res" -v r="$r" 'BEGIN { exit !(e <= 100 * r) }'
	done
	spread=$(sed -n 's/^final_primary_rpm=//p' "$TMP/lim-$sc-1e-6" "$TMP/lim-$sc-1e-8" "$TMP/lim-$sc-1e-10" |
		awk 'NR == 1 { lo = hi = $1 } { lo = $1 < lo ? $1 : lo; hi = $1 > hi ? $1 : hi } END { if (NR == 3) printf "%.3g", hi - lo; else print "none" }')
	check "$sc free on the limiter: final rpm over rtol 1e-6..1e-10 within 1e-4 rpm ($spread)" \
		nums "$spread" -- awk -v s="$spread" 'BEGIN { exit !(s < 1e-4) }'
done
# the scooter's below the suite's 1e-8 by 100 (4.5e-8 without the limit);
# the moped's run-up crosses its curve's knots in long steps, which leave
# 3e-8 of their own
check "scooter-125 free on the limiter, rtol 1e-8: energy_residual below the suite's 1e-8 by 100" \
	nums "$(val energy_residual "$TMP/lim-scooter-125-1e-8")" -- awk -v e="$(val energy_residual "$TMP/lim-scooter-125-1e-8")" 'BEGIN { exit !(e <= 1e-10) }'
# on the limiter with the drive line taking the torque (the scooter at a
# long final drive, at top speed on the band): the states' error test
# limits the step, the cap is not in force (651 steps, as without it)
check "scooter on the limiter at final_drive x1.5: 651 steps, as without the cap" \
	test "$($CVTBENCH run "$CVT_TOP/scenarios/vehicles/scooter-125.scn" --set final_drive=*1.5 --set t_end=60 --metric steps)" = "steps=651"
# full throttle: the cap is not in force (the scooter's steps as they were)
check "scooter full throttle: 569 steps, as without the cap" \
	test "$($CVTBENCH run "$CVT_TOP/scenarios/vehicles/scooter-125.scn" --metric steps)" = "steps=569"
