# The clutch's modes at a restart that another part's mode change makes
# (doc/MODEL.md "Clutch unlock"): the ratio reaching or leaving a stop
# moves the locked torque's power direction and the slip's acceleration
# with it, and the clutch must decide in the modes the new segment runs in.
# Found by random scenarios near the presets; each failed before (a lock
# whose power direction was left from before the stop: "no mode fits" with
# the torque inside the capacities; a slip chosen against the ratio's
# stop release: the slip loss negative; with c_q > 0 the power direction's event firing again at
# the cam's corner at one instant, without end; with c_q > 0 and the
# sheaves' friction "no mode fits" where the trial's band sticks; the
# clutch's turn at a restart that the friction, decided before it, did
# not see: the slip loss negative). Each
# ends with exit 0 in under 20000 steps and its ledger closed.
. tests/shell/lib.sh

# name | preset | lines | the ledger's bound at the default rtol (- : the
# CVT's loss may be negative by the paper's eta mode, not checked; a
# looser bound is checked at rtol 1e-10 as well, where it must close to
# 1e-8)
while IFS='|' read -r name preset lines bound; do
	preset_case "$TMP/case.scn" "$preset" "$lines"
	summary_or_fail "$name" "$TMP/case.scn" "$TMP/out" || continue
	steps=$(val steps "$TMP/out")
	check "$name: $steps steps (fewer than 20000)" nums "$steps" -- test "$steps" -lt 20000
	[ "$bound" = - ] && continue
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
Baja, c_q 1.48, the power direction's event at the cam's corner (with the lock's torque sign rule it fired 74,631 times at 17.385 s)|baja-ch440|set F_p0 *1.033\nset bf *0.4469\nset k_torsion *1.127\nat 1.435 set n0 *0.9259\nat 4.664 set throttle 0.605\nat 9.027 set throttle 0.912\nat 13.239 set throttle 0.0779\nset grade 9.65\nset clutch primary\nset c_q 1.48\nset F_fric_s 5.64\n|1e-8
moped, c_q 1.38, eta_mode paper, part throttle (56,126 direction events at 7.214 s)|moped-50|set rough_amp *2.873\nset m_shoe *0.2959\nat 5.657 set throttle 0.0929\nat 8.287 set grade *1.456\nat 11.464 set c_q *0.4531\nset eta_mode paper\nset c_q 1.38\nset F_fric_p 6.13\n|-
Baja, c_q 1.96, engine braking (41,032 direction events at 3.646 s)|baja-ch440|set phi_0 *1.93\nset mu_cam *0.6619\nat 3.074 set throttle 0\nat 10.427 set Tmax *1.408\nset grade 2.73\nset c_q 1.96\n|1e-8
moped, c_q 1.94 and the secondary's friction, a lock in engine braking ('no mode fits' judged in the trial's friction band)|moped-50|set area *0.33\nset crr *0.3071\nat 8.350 set throttle 0\nat 13.587 set throttle 0.41\nset belt_check on\nset c_q 1.94\nset k_shift 0.209\nset F_fric_s 52\n|1e-8
scooter, c_q 2.49 and the secondary's friction, engine braking|scooter-125|set m_shoe *0.6989\nat 7.358 set throttle 0\nset fric_static 1.5\nset c_q 2.49\nset F_fric_s 75.6\n|1e-8
moped, c_q 1.56 and the secondary's friction, throttle steps|moped-50|set Pmax *1.247\nat 8.243 set throttle 0.452\nat 9.173 set throttle 0.45\nat 11.398 set throttle 0\nat 12.378 set throttle 0\nset fric_static 1.5\nset c_q 1.56\nset k_shift 0.0288\nset F_fric_s 58.9\n|1e-8
scooter, clutch primary with c_q 0.56, the belt's fold and power direction at one instant (150,054 events each at 9.496 s)|scooter-125|set R_drum *0.8619\nset clutch primary\nset c_q 0.56\nset k_shift 0.0253\nat 7.783 set throttle 0\nat 9.552 set r_shoe *0.5031\nat 10.404 set Jv *1.694\nat 11.577 set throttle 0.657\n|1e-8
scooter, c_q 2.96 and the secondary's friction, the throttle closed at 12.134 s (a friction edge decided before the clutch's turn: the slip loss -1183 J at 26.85 s)|scooter-125|set torsion_preload *2.972\nset rtol *0.244\nset n0 *0.833\nat 10.827 set F_s0 *0.2687\nat 12.134 set throttle 0\nset belt_check on\nset c_q 2.96\nset F_fric_s 63.7\n|1e-8
scooter, fric_static 1.5, k_shift 0.0387, F_fric_s 1.01: the lock at 1.861 s inside a step whose band edge hovered at 1e-10 N (its root's refinement walked to the step's end, past the lock, and the slip loss went to -190 J at 3.47 s)|scooter-125|set k_p *1.306\nat 5.785 set F_p0 *1.602\nset fric_static 1.5\nset k_shift 0.0387\nset F_fric_s 1.01\n|1e-8
Baja, fric_static 1.5, k_shift 3.55, the final drive cut at 4.156 s (the lock judged with the ratio still sliding up: the belt slipped forward and ran back at once, the slip loss -7.07 J at 4.30 s)|baja-ch440|set kt *0.7035\nat 4.156 set final_drive *0.7884\nat 4.632 set final_drive *1.668\nat 10.598 set throttle 0.697\nset fric_static 1.5\nset k_shift 3.55\n|1e-8
moped, belt slip with c_q 2.83, the shoes' unlock and the belt's slip at one instant (the shoes decided with the belt still gripping and slipped backward while they ran ahead: the slip loss -35.9 J at 12.11 s; to 12.15 s, where a ratio stop with the belt slipping still ends the run with exit 1)|moped-50|set Pmax *0.3469\nset rho *3.939\nat 0.919 set n0 *0.2294\nat 11.292 set throttle 0.384\nat 11.847 set throttle 0.0159\nset grade 3.59\nset belt_slip on\nset c_q 2.83\nset k_shift 2.26\nset t_end 12.15\n|1e-8
Baja, c_q 0.597, k_shift 10.3, the flyweights heavier at 0.729 s and the throttle closed at 1.824 s: the belt's lock slides on the fold with the sheaves' friction (the friction's torque taken at another rate than the sliding one: energy_residual 0.0021 at 6 s, 0.016 at 30 s)|baja-ch440|at 0.729 set m_fly *2.139\nat 1.824 set throttle 0\nset c_q 0.597\nset k_shift 10.3\nset t_end 6\n|1e-8
Baja, c_q 1.73, k_shift 0.897, an irregular road: the fold left at a band edge's restart (decided again in the second pass, the near root and the power's direction turned: 459,499 steps to 8.155 s, exit 1)|baja-ch440|set m_roller *1.998\nat 3.031 set throttle 0.102\nat 8.221 set throttle 0\nat 9.342 set k_s *4.404\nset load irregular\nset c_q 1.73\nset k_shift 0.897\n|1e-8
scooter, light shoes and belt slip, the throttle closed at 0.554 s: the ratio's high stop at 0.568 s turns the gripping belt's torque from +7.94 to -0.60 N*m with the shoes open (the forward efficiency kept: the CVT loss negative at 9.257 s)|scooter-125|set phi_1 *0.1861\nset m_shoe *0.1714\nset r_shoe *0.2656\nset belt_slip on\nat 0.554 set throttle 0\n|1e-6
scooter, light (mass x0.27) up a 12.7 % grade, c_q 0.465, k_shift 0.109, the throttle stepped: the lock below the cam's corner keeps its far root where the root from the load flips above the corner (doc/MODEL.md "The far root kept"; the steps crawled and the ledger closed to 1.24e-6)|scooter-125|set mass *0.2687\nset n0 *1.671\nat 8.174 set kt *1.996\nat 1.981 set throttle 0.892\nat 13.305 set throttle 0\nat 11.764 set throttle 0.0121\nset grade 12.7\nset c_q 0.465\nset k_shift 0.109\n|1e-7
scooter, belt slip, c_q 1.1, heavy shoes (m_shoe x1.77) and mass x3.2, m_roller x0.81 at 12.983 s: the belt and the shoes unlock at one command, and the shoes' slip is judged again in the belt's slip (the slip backward ran forward with its torque still backward: the slip loss -1233 J at 13.054 s)|scooter-125|set m_shoe *1.772\nset mass *3.225\nat 3.868 set throttle 0.214\nat 12.983 set m_roller *0.8112\nset belt_slip on\nset c_q 1.1\nset k_shift 0.23\n|1e-8
scooter, c_q 2.12, k_shift 0.126, on the fold as m_roller changes x1.271 at 14.612 s (the layer's torque at the command 22319 N*m against 123: 'no mode fits', exit 1)|scooter-125|set ramp_travel *3.266\nset crr *0.3205\nat 14.612 set m_roller *1.271\nat 10.019 set throttle 0.151\nat 10.890 set throttle 0\nat 11.046 set Jf *1.139\nset grade 3.06\nset c_q 2.12\nset k_shift 0.126\n|1e-8
CASES
# the light scooter's far root, found by a walk that steps over no pair of
# roots (doc/MODEL.md "The far root kept"): its run converges with rtol
# (the final speed was 4.89, 5.05 and 8.25 km/h at rtol 1e-8, 1e-9 and
# 1e-10 while the walk's doubled steps passed the far root and the
# unstable one together; now 5.4792 at each)
preset_case "$TMP/light.scn" scooter-125 'set mass *0.2687\nset n0 *1.671\nat 8.174 set kt *1.996\nat 1.981 set throttle 0.892\nat 13.305 set throttle 0\nat 11.764 set throttle 0.0121\nset grade 12.7\nset c_q 0.465\nset k_shift 0.109\n'
v8=$($CVTBENCH run "$TMP/light.scn" --metric final_speed_kmh 2>/dev/null | sed -n 's/^final_speed_kmh=//p')
v10=$($CVTBENCH run "$TMP/light.scn" --set rtol=1e-10 --metric final_speed_kmh 2>/dev/null | sed -n 's/^final_speed_kmh=//p')
check "light scooter, the far root kept: the final speed converges with rtol ($v8 km/h at 1e-8, $v10 at 1e-10)" \
	nums "$v8" "$v10" -- awk -v a="$v8" -v b="$v10" 'BEGIN { d = a - b; exit !(d < 1e-4 * b && -d < 1e-4 * b) }'
# that command's modes: the belt slips and the shoes behind it, which fit
# the torque it leaves them, stay locked (the slip loss was -1233 J)
preset_case "$TMP/command.scn" scooter-125 'set m_shoe *1.772\nset mass *3.225\nat 3.868 set throttle 0.214\nat 12.983 set m_roller *0.8112\nset belt_slip on\nset c_q 1.1\nset k_shift 0.23\nset t_end 13.1\n'
modes=$($CVTBENCH run "$TMP/command.scn" --csv - --every 0.01 --columns clutch_state,belt_slip 2>/dev/null | awk -F, '$1 == "13" || $1 == "13.1" { printf "%s%s:%s", n++ ? " " : "", $2, $3 }')
check "... the shoes locked with the belt slipping at 13 s, still locked at 13.1 s (clutch_state:belt_slip $modes)" \
	test "${modes%:*}" = "2:1 2"
