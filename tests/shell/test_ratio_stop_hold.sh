# A ratio let go from its stop whose free motion runs back into it
# (doc/MODEL.md "The variator's forces law", the stops): the stop's event
# fires on the held balance, and with c_q > 0 the released ratio's rate
# moves the locked torque and F_p* with it, so that free the ratio ran down
# past ratio_min, where no event watched it (the crossing starts at its
# root), to i = 0.001 and "no progress" (the scooter with belt slip, c_q
# 1.8, Jv *0.5672, the throttle closed at 8.599 s: exit 1 at 19.487 s).
# The stop holds; held so, against its own event, it does not watch that
# event again until the next restart (watched, it fired again at the same
# instant without end: the scooter with c_q 2.98 up a 9.31 % grade, 1.06
# million steps at 16.024 s). Each case runs, its ratio never goes below
# ratio_min, and its ledger closes.
. tests/shell/lib.sh

# name | preset | lines
while IFS='|' read -r name preset lines; do
	preset_case "$TMP/case.scn" "$preset" "$lines"
	summary_or_fail "$name" "$TMP/case.scn" "$TMP/out" || continue
	check "$name: the ledger closes within 1e-6" ledger_closes "$TMP/out" 1e-6
	ratio_min=$(awk '$1 == "set" && $2 == "ratio_min" { print $3 }' "$CVT_TOP/scenarios/vehicles/$preset.scn")
	low=$($CVTBENCH run "$TMP/case.scn" --csv - --every 0.01 --columns ratio 2>/dev/null |
		awk -F, 'NR > 1 && (m == "" || $2 < m) { m = $2 } END { print m == "" ? "none" : m }')
	check "$name: the ratio's lowest, $low, is ratio_min ($ratio_min)" \
		nums "$low" "$ratio_min" -- awk -v i="$low" -v lo="$ratio_min" 'BEGIN { exit !(i >= lo) }'
done <<CASES
belt slip, c_q 1.8, Jv *0.5672|scooter-125|set mu_cam *0.8944\nat 8.599 set throttle 0\nset belt_slip on\nset Jv *0.5672\nset c_q 1.8\n
belt slip, c_q 1.5|scooter-125|set mu_cam *0.8944\nat 8.599 set throttle 0\nset belt_slip on\nset c_q 1.5\n
c_q 2.98 up a 9.31 % grade, held against the stop's event|scooter-125|set m_roller *0.7773\nat 4.362 set J_secondary *2.981\nat 6.448 set ct *0.5682\nat 12.702 set throttle 0\nset grade 9.31\nset c_q 2.98\n
Baja, c_q 2.7 on an irregular road, held against the stop's event|baja-ch440|set bf *2.436\nat 1.196 set throttle 0.0915\nat 9.027 set throttle 0.948\nat 14.254 set ramp_travel *0.6901\nset load irregular\nset c_q 2.7\nset k_shift 0.282\n
sliding up with the sheaves' friction while c_q turns the rate down (only the high stop watched: i = -9.6 with exit 0)|scooter-125|set rho *0.4257\nset fly_roller_r *0.6296\nat 0.624 set k_shift *1.232\nat 4.7 set throttle 0\nat 12.442 set rough_amp *0.6672\nat 15.203 set throttle 0.628\nset c_q 1.13\nset k_shift 0.0666\nset F_fric_s 0.28\n
CASES
