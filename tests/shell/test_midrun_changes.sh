# Issue 24, item 2: a parameter of a kinematic constraint changed mid-run
# (doc/MODEL.md "Mid-run changes"): final_drive keeps every inertia's speed
# (the vehicle's speed continuous, the ledger closes); rw, a, L and alpha
# are refused once the run has started (exit 2, file:line:col).
. tests/shell/lib.sh

B=$CVTBENCH
SC=scenarios/vehicles/scooter-125.scn
MO=scenarios/vehicles/moped-50.scn

# jump FILE T COL: |COL(T) - (2 COL(T - 1 ms) - COL(T - 2 ms))|: the row at T
# (after the command) against the line through the two rows before it;
# "none" where the CSV lacks the column or those rows (within refuses it)
jump() {
	awk -F, -v t="$2" -v col="$3" 'NR == 1 { for (k = 1; k <= NF; k++) c[$k] = k; next }
		!(col in c) { exit }
		$1 + 0 < t - 1e-9 { b2 = b1; b1 = $c[col]; before++ }
		$1 + 0 >= t - 1e-9 && !done { d = $c[col] - (2 * b1 - b2); done = 1 }
		END { if (done && before >= 2) print (d < 0 ? -d : d); else print "none" }' "$1"
}
residual_ok() { awk -F= '$1 == "energy_residual" { ok = $2 < 1e-6 } END { exit !ok }' "$1"; }

for base in "" "$SC" "$MO"; do
	name=${base:+$(basename "$base" .scn)}
	name=${name:-study}
	for law in forces schedule; do
		[ -z "$base" ] && [ $law = forces ] && continue
		for change in "5 set final_drive 2" "12 set final_drive 20" "3 set final_drive 0.5"; do
			{
				[ -n "$base" ] && echo "include $CVT_TOP/$base"
				echo "set ratio_law $law"
				echo "at $change"
				echo "end 15"
			} >"$TMP/fd.scn"
			t=${change%% *}
			what="$name, $law, at $change"
			expect_status "$what: runs" 0 $B run "$TMP/fd.scn" --csv "$TMP/fd.csv" --every 0.001 --columns v_kmh,n_p_rpm
			check "... the vehicle speed is continuous across the change (< 0.01 km/h off its line)" \
				within "$(jump "$TMP/fd.csv" "$t" v_kmh)" 0 0.01
			check "... the engine speed too (< 1 rpm off its line)" \
				within "$(jump "$TMP/fd.csv" "$t" n_p_rpm)" 0 1
			$B run "$TMP/fd.scn" --metric energy_residual >"$TMP/e.txt" 2>/dev/null
			check "... the ledger closes (energy_residual < 1e-6)" residual_ok "$TMP/e.txt"
		done
	done
done
printf 'include %s\nat 5 set final_drive 100\nat 10 set final_drive 0.1\n' "$CVT_TOP/$SC" >"$TMP/fd.scn"
$B run "$TMP/fd.scn" --metric top_speed_kmh,energy_residual >"$TMP/e.txt" 2>/dev/null
check "scooter, final_drive 100 then 0.1: a top speed a scooter can have (< 200 km/h, not 10915.8)" \
	within "$(val top_speed_kmh "$TMP/e.txt")" 0 200
check "... and the ledger closes" residual_ok "$TMP/e.txt"

for kv in "rw 0.3" "a 0.3" "L 0.9" "alpha 12"; do
	name=${kv%% *}
	printf 'at 5 set %s\n' "$kv" >"$TMP/k.scn"
	expect_status "at 5 set $kv: refused at validation (exit 2)" 2 $B run "$TMP/k.scn"
	col=$((11 + ${#name})) # the value's column
	expect_text "... names the line and the column" "$TMP/err" "k.scn:1:$col: error: $name = "
	expect_text "... and why" "$TMP/err" "it fixes a kinematic constraint"
	expect_status "... check says the same" 2 $B check "$TMP/k.scn"
	printf 'set %s\n' "$kv" >"$TMP/k0.scn"
	expect_status "set $kv before the run: taken" 0 $B run "$TMP/k0.scn" --set t_end=1
done
expect_status "the workbench refuses :set rw mid-run, the run goes on" 0 \
	$B tui --headless --keys '<Wait:0.5>:set rw 0.3<Enter><Wait:0.2>' --dump "$TMP/screen.txt"
expect_text "... and says why" "$TMP/screen.txt" "cannot change after the run has started"

# ratio_min and ratio_max are live, but under the forces law the ratio is a
# state: a stop moved past it mid-run left the sheaves outside their travel
# unwatched (the moped with c_q 2.44, ratio_min x2.188 at 4.591 s: the
# clutch's slip loss -382 J at 11.07 s). Refused there, with the ratio and
# the new range; a stop moved while the ratio is inside is taken.
for kv in "ratio_min *2.188|below" "ratio_max *0.6|above"; do
	set_what=${kv%%|*} side=${kv##*|}
	preset_case "$TMP/stop.scn" moped-50 "at 4.591 set $set_what\n"
	expect_status "moped, at 4.591 set $set_what past the ratio: refused (exit 1)" 1 $B run "$TMP/stop.scn" --csv "$TMP/stop.csv"
	expect_text "... at the command's line, with the ratio $side the new range" "$TMP/err" \
		"stop.scn:2:1: error: ${set_what%% *} = "
	expect_text "... and why" "$TMP/err" "$side the new range"
	check "... and no partial CSV" test ! -e "$TMP/stop.csv"
done
preset_case "$TMP/stop.scn" moped-50 'at 4.591 set ratio_max *1.01\nat 4.6 set ratio_min *0.99\n'
expect_status "moped, stops moved with the ratio inside: runs" 0 $B run "$TMP/stop.scn" --metric energy_residual
check "... the ledger closes" residual_ok "$TMP/out"
