# An engine curve's interior points end a step (doc/MODEL.md "Knots of a
# table"): the cubic's second derivative jumps there, and a step across one
# had an error its estimate did not see. The runs converge as rtol
# tightens, to within the tolerance, and a point ends a step without a
# restart.
. tests/shell/lib.sh

# rel A B: |A - B| / |B|
rel() { awk -v a="$1" -v b="$2" 'BEGIN { d = a - b; if (d < 0) d = -d; if (b < 0) b = -b; printf "%.3g", d / b }'; }

# the moped's run-up with its shoes held open: the engine speed at 0.25 s
# (was off by 1.4e-5 of itself at rtol 1e-8, 1.2e-6 at 5e-10)
mo="$CVT_TOP/scenarios/vehicles/moped-50.scn"
$CVTBENCH run "$mo" --set F_shoe=10000 --set t_end=0.25 --set rtol=1e-12 --metric final_primary_rpm >"$TMP/ref" 2>/dev/null
ref=$(val final_primary_rpm "$TMP/ref")
for r in 3e-7 1e-8 3e-9 5e-10; do
	$CVTBENCH run "$mo" --set F_shoe=10000 --set t_end=0.25 --set rtol=$r --metric final_primary_rpm >"$TMP/out" 2>/dev/null
	n=$(val final_primary_rpm "$TMP/out")
	e=$(nums "$n" "$ref" -- rel "$n" "$ref")
	check "moped run-up, rtol $r: engine rpm at 0.25 s $n, within 1e-8 of rtol 1e-12's ($e)" \
		nums "$e" -- awk -v e="$e" 'BEGIN { exit !(e <= 1e-8) }'
done

# the presets' keys at their default rtol against rtol 1e-11 (the
# scooter's launch_rpm was off by 2.4e-7 and the Baja's t_0_50 by 4.5e-8;
# its engage_rpm by 4.4e-6, from the summary reading the engagement 1e-6 s
# after its root at most rtols: test_summary's clutch_keys_at_their_events)
for case in "scooter-125 engage_rpm" "scooter-125 launch_rpm" "scooter-125 t_0_50" "moped-50 launch_rpm" \
	"baja-ch440 t_0_50" "baja-ch440 launch_rpm"; do
	# shellcheck disable=SC2086
	set -- $case
	f="$CVT_TOP/scenarios/vehicles/$1.scn"
	$CVTBENCH run "$f" --metric "$2" >"$TMP/a" 2>/dev/null
	$CVTBENCH run "$f" --set rtol=1e-11 --metric "$2" >"$TMP/b" 2>/dev/null
	a=$(val "$2" "$TMP/a") b=$(val "$2" "$TMP/b")
	e=$(nums "$a" "$b" -- rel "$a" "$b")
	check "$1: $2 $a at rtol 1e-8, within 1e-8 of rtol 1e-11's $b ($e)" \
		nums "$e" -- awk -v e="$e" 'BEGIN { exit !(e <= 1e-8) }'
done

# A point ends a step and starts no segment: nothing switches there, and
# deciding every mode again at such an instant failed these (soak-random,
# default seeds, with the points as restarts): the Baja chattering at a
# shift friction edge, and the Baja in a stiff (BDF) segment whose ratio
# ran through its low stop to -0.88 (a negative belt slip loss, exit 1).
while IFS='|' read -r name lines; do
	preset_case "$TMP/case.scn" baja-ch440 "$lines"
	summary_or_fail "$name" "$TMP/case.scn" "$TMP/case.out" || continue
	check "$name: runs to the end, its ledger closed" ledger_closes "$TMP/case.out" 1e-8
done <<CASES
Baja at a shift friction edge (c_q 1.05, eta paper, 11.3 % up)|set ramp_travel *0.2482\nset rw *0.2597\nat 4.704 set throttle 0.331\nat 7.659 set throttle 0\nat 15.329 set throttle 0.773\nat 8.292 set k_shift *1.327\nset grade 11.3\nset eta_mode paper\nset c_q 1.05\nset k_shift 0.356\n
Baja in a stiff segment (c_q 1.98, k_shift 5.46)|set k_p *0.6753\nat 9.839 set throttle 0.98\nat 2.157 set throttle 0\nat 11.126 set cd *0.8747\nset c_q 1.98\nset k_shift 5.46\n
CASES
