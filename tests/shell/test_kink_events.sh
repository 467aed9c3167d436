# The variator's kinks inside the travel: a roller ramp that ends before the
# high stop, a ramp profile's first or last point, a helix table's ends
# (doc/MODEL.md "Stiff corners", "Ramp, flyweight and helix profiles"). Each
# is an event and a restart; the segment that starts at that crossing
# watches only the crossing back (both directions watched found the same
# crossing again at the restart, without end: `set ramp_travel 6` on the
# scooter ran into the step budget at 5.46 s after 36 s of CPU). Each case
# crosses its kink, ends with exit 0 in about the preset's steps (the
# scooter's 569, the moped's 487, the Baja's 298) and closes its ledger.
. tests/shell/lib.sh

# name | preset | lines | the kink's x_p in mm (- : not read)
while IFS='|' read -r name preset lines kink; do
	preset_case "$TMP/$name.scn" "$preset" "$lines"
	summary_or_fail "$name" "$TMP/$name.scn" "$TMP/$name.out" || continue
	steps=$(val steps "$TMP/$name.out")
	check "$name: $steps steps (fewer than 5000)" nums "$steps" -- test "$steps" -lt 5000
	check "$name: the ledger closes" ledger_closes "$TMP/$name.out" 1e-8
	[ "$kink" = - ] && continue
	x_max=$($CVTBENCH run "$TMP/$name.scn" --csv - --every 0.01 --columns x_p 2>/dev/null |
		awk -F, 'NR > 1 && $2 > m { m = $2 } END { if (NR > 1) print m; else print "none" }')
	check "$name: x_p reaches $x_max mm, past the kink at $kink mm" \
		nums "$x_max" -- awk -v x="$x_max" -v k="$kink" 'BEGIN { exit !(x > k) }'
done <<CASES
ramp end at 6 mm|scooter-125|set ramp_travel 6\n|6
ramp end at 4 mm|scooter-125|set ramp_travel 4\n|4
ramp shortened mid-run|scooter-125|set n_idle *3.807\nat 4.051 set ramp_travel *0.5658\n|6.077
a longer belt|scooter-125|set L *1.303\n|-
moped, a longer belt|moped-50|set fly_roller_r *0.4612\nset L *1.41\nset grade 10.5\n|-
ramp profile from 2 mm|scooter-125|ramp_profile 2:35 6:45 10:55\n|2
ramp profile to 6 mm|scooter-125|ramp_profile 0:35 3:45 6:55\n|6
helix inside the travel|baja-ch440|helix_profile 2:36 8:32 14:28\n|-
CASES
