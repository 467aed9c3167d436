# A ratio let go from its stop whose free motion runs back into it
# (doc/MODEL.md "The variator's forces law", the stops): the stop's event
# fires on the held balance, and with c_q > 0 the released ratio's rate
# moves the locked torque and F_p* with it, so that free the ratio ran down
# past ratio_min, where no event watched it (the crossing starts at its
# root), to i = 0.001 and "no progress" (the scooter with belt slip, c_q
# 1.8, Jv *0.5672, the throttle closed at 8.599 s: exit 1 at 19.487 s).
# The stop holds; held so, against its own event, it watches its free
# balance leaving, not that event (watched, it fired again at the same
# instant without end: the scooter with c_q 2.98 up a 9.31 % grade, 1.06
# million steps at 16.024 s). Each case runs, its ratio never goes below
# ratio_min, and its ledger closes. (doc/MODEL.md "Stops with two
# balances")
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

# A stop lets go when its free balance leaves it, not at whichever restart
# comes next: the moped with k_shift 1 and c_q 0.4213 reaches the high stop
# in engine braking at 12.185 s with its held balance at zero and pulling
# away. Held against it until a restart came, it let go there (at the
# engine curve's first point at 25.75 s, or at a command that changed
# nothing measurable: bf *1.000000001 at 12.6 s made belt_use_max 2.58
# against 0.46). Now the same with or without such a command.
printf 'include %s\nat 10 set throttle 0\n' "$CVT_TOP/scenarios/vehicles/moped-50.scn" >"$TMP/brake.scn"
keys=loss_cvt,belt_use_max,final_speed_kmh
$CVTBENCH run "$TMP/brake.scn" --set k_shift=1 --set c_q=0.4213 --metric $keys >"$TMP/brake0" 2>/dev/null
for at in 12.4 12.6 20; do
	printf 'include %s\nat %s set bf *1.000000001\n' "$TMP/brake.scn" "$at" >"$TMP/brake_at.scn"
	$CVTBENCH run "$TMP/brake_at.scn" --set k_shift=1 --set c_q=0.4213 --metric $keys >"$TMP/brake1" 2>/dev/null
	for k in loss_cvt belt_use_max final_speed_kmh; do
		a=$(val $k "$TMP/brake0") b=$(val $k "$TMP/brake1")
		check "moped braking at the high stop, a restart at $at s: $k $b as without it ($a, within 1e-5)" \
			nums "$a" "$b" -- awk -v a="$a" -v b="$b" 'BEGIN { d = a - b; if (d < 0) d = -d; exit !(d <= 1e-5 * (1 + (a < 0 ? -a : a))) }'
	done
done
# and it lets go while the ratio runs down: off the stop before the first
# restart's 12.4 s
left=$($CVTBENCH run "$TMP/brake.scn" --set k_shift=1 --set c_q=0.4213 --set t_end=12.5 --csv - --every 0.001 --columns ratio 2>/dev/null |
	awk -F, 'NR > 1 && $1 > 12.19 && $2 < 0.85 - 1e-6 { print $1; exit }')
check "... it leaves the high stop at $left s, between 12.19 and 12.4 s" nums "$left" -- within "$left" 12.19 12.4
