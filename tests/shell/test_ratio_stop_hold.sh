# A ratio let go from its low stop whose free motion runs back into it
# (doc/MODEL.md "The variator's forces law", the stops): the stop's event
# fires on the held balance, and with c_q > 0 the released ratio's rate
# moves the locked torque and F_p* with it, so that free the ratio ran down
# past ratio_min, where no event watched it (the crossing starts at its
# root), to i = 0.001 and "no progress" (the scooter with belt slip, c_q
# 1.8, Jv *0.5672, the throttle closed at 8.599 s: exit 1 at 19.487 s).
# The stop holds; each case runs, its ratio never goes below ratio_min,
# and its ledger closes.
. tests/shell/lib.sh

ratio_min=0.3846154 # the scooter preset's
# name | lines
while IFS='|' read -r name lines; do
	preset_case "$TMP/case.scn" scooter-125 "set mu_cam *0.8944\nat 8.599 set throttle 0\nset belt_slip on\n$lines"
	summary_or_fail "$name" "$TMP/case.scn" "$TMP/out" || continue
	check "$name: the ledger closes within 1e-6" ledger_closes "$TMP/out" 1e-6
	low=$($CVTBENCH run "$TMP/case.scn" --csv - --every 0.001 --columns ratio 2>/dev/null |
		awk -F, 'NR > 1 && (m == "" || $2 < m) { m = $2 } END { print m == "" ? "none" : m }')
	check "$name: the ratio's lowest, $low, is ratio_min" \
		nums "$low" -- awk -v i="$low" -v lo="$ratio_min" 'BEGIN { exit !(i >= lo) }'
done <<CASES
c_q 1.8, Jv *0.5672|set Jv *0.5672\nset c_q 1.8\n
c_q 1.8|set c_q 1.8\n
c_q 1.5|set c_q 1.5\n
c_q 2.2, Jv *0.5672|set Jv *0.5672\nset c_q 2.2\n
CASES
