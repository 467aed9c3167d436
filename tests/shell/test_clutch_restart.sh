# The clutch's modes at a restart that another part's mode change makes
# (doc/MODEL.md "Clutch unlock"): the ratio reaching or leaving a stop
# moves the locked torque's power direction and the slip's acceleration
# with it, and the clutch must decide in the modes the new segment runs in.
# Found by random scenarios near the presets; each failed before (a lock
# whose power direction was left from before the stop: "no mode fits" with
# the torque inside the capacities; a slip chosen against the ratio's
# stop release: the slip loss negative; the belt slip's CVT loss
# negative). Each ends with exit 0 and its ledger closed.
. tests/shell/lib.sh

# name | preset | lines | the ledger's bound at the default rtol (the
# belt slip behind light shoes: the launch's integration error, 4.5e-8 by
# 0.6 s before this change too, converging with rtol: its bound at rtol
# 1e-10 is checked as well)
while IFS='|' read -r name preset lines bound; do
	preset_case "$TMP/case.scn" "$preset" "$lines"
	summary_or_fail "$name" "$TMP/case.scn" "$TMP/out" || continue
	check "$name: the ledger closes within $bound" ledger_closes "$TMP/out" "$bound"
	if [ "$bound" != 1e-8 ]; then
		$CVTBENCH run "$TMP/case.scn" --set rtol=1e-10 --summary=all >"$TMP/fine" 2>/dev/null
		check "$name, rtol 1e-10: the ledger closes within 1e-8" ledger_closes "$TMP/fine" 1e-8
	fi
done <<CASES
scooter, part throttle up a 16.5 % grade|scooter-125|set grade 16.5\nat 8.838 set throttle 0.106\n|1e-8
moped, part throttle up a rising grade|moped-50|set grade 3.03\nat 7.533 set grade *1.685\nat 12.581 set throttle 0.212\n|1e-8
Baja, engine braking up a 14.9 % grade|baja-ch440|set F_s0 *1.778\nset grade 14.9\nat 2.706 set throttle 0\n|1e-8
scooter, a lock as the final drive changes|scooter-125|set eta *0.4837\nset grade 2.25\nat 1.672 set final_drive *3.631\n|1e-8
moped, k_shift 8, the throttle opened again at 12 s (a stop kept across a restart put the run at t = inf at 12.15 s)|moped-50|set k_shift 8\nat 4.54 set throttle 0\nat 12 set throttle 1\n|1e-8
scooter, belt slip behind light shoes, engine braking|scooter-125|set phi_1 *0.1861\nset m_shoe *0.1714\nset r_shoe *0.2656\nset belt_slip on\nat 0.554 set throttle 0\n|1e-6
CASES
