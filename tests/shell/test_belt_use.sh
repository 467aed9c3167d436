# Issue 24, items 3 and 4: belt_use where the primary's thrust is <= 0 (the
# sheave held on a stop or pushed open by the belt: clamped by the belt's
# reaction F_p*, doc/MODEL.md "Belt use"), and belt_use > 1 said on stderr
# (time, value) and made an error by --strict.
. tests/shell/lib.sh

B=$CVTBENCH
SC=scenarios/vehicles/scooter-125.scn
MO=scenarios/vehicles/moped-50.scn

# bad_use FILE: rows whose belt_use is not a finite number >= 0
bad_use() {
	awk -F, 'NR == 1 { for (k = 1; k <= NF; k++) c[$k] = k; next }
		{ u = $c["belt_use"]; if (u !~ /^[0-9.e+-]+$/ || u + 0 < 0) n++ }
		END { print n + 0 }' "$1"
}
for preset in $SC $MO; do
	name=$(basename "$preset" .scn)
	for law in forces schedule; do
		for c in "F_p0=400" "F_p0=500 k_p=20" "start=rolling n0=0" "F_p0=3000"; do
			sets=""
			for kv in $c; do sets="$sets --set $kv"; done
			[ $law = schedule ] && sets="$sets --set belt_check=on"
			# shellcheck disable=SC2086
			expect_status "$name, $law, $c: runs" 0 $B run "$preset" --set ratio_law=$law $sets \
				--set t_end=8 --csv "$TMP/b.csv" --every 0.001
			check "... belt_use is a finite number >= 0 in every row (no inf, no nan)" test "$(bad_use "$TMP/b.csv")" = 0
			# shellcheck disable=SC2086
			$B run "$preset" --set ratio_law=$law $sets --set t_end=8 --metric belt_use_max >"$TMP/m.txt" 2>/dev/null
			check "... belt_use_max is a number" grep -Eq '^belt_use_max=[0-9]' "$TMP/m.txt"
		done
	done
done

# held at the low stop (a standstill launch), the belt is clamped by F_p*:
# belt_use = max(|T_p| / (2 mu F_p* r_p / cos alpha), |T_2| / (2 mu F_s r_s /
# cos alpha)) on those rows (the rollers' F_p is below F_p* there)
$B run $SC --set t_end=0.3 --csv "$TMP/l.csv" --every 0.001
check "scooter launch on the low stop: belt_use from the belt's reaction F_p*" awk -F, '
	NR == 1 { for (k = 1; k <= NF; k++) c[$k] = k; next }
	$c["ratio_rate"] == 0 && $c["torque_p"] != 0 {
		k = 2 * 0.4 / cos(14 * 3.14159265358979 / 180)
		u1 = $c["torque_p"] / (k * $c["F_p_target"] * $c["rp"]); if (u1 < 0) u1 = -u1
		u2 = $c["T_clutch"] / (k * $c["F_s"] * $c["rs"]); if (u2 < 0) u2 = -u2
		want = u1 > u2 ? u1 : u2; d = $c["belt_use"] - want
		if (u1 <= 0 || d * d > 1e-12 * want * want) bad++
		n++
	}
	END { exit !(n > 20 && bad == 0) }' "$TMP/l.csv"

# item 4: belt_use > 1 is said once on stderr (value, time); --strict makes
# it exit 1 in run (no CSV left), sweep (the point's error) and tui --headless
for preset in $SC $MO; do
	name=$(basename "$preset" .scn)
	for law in "ratio_law=forces" "ratio_law=schedule --set belt_check=on"; do
		# shellcheck disable=SC2086
		expect_status "$name, $law, mu_belt 1e-6: runs (exit 0)" 0 $B run "$preset" --set $law --set mu_belt=1e-6 \
			--metric belt_use_max
		check "... one note on stderr" test "$(grep -c 'cvtbench: note: belt_use reaches' "$TMP/err")" = 1
		v=$(sed -n 's/^belt_use_max=//p' "$TMP/out")
		check "... the note's value is belt_use_max ($v)" grep -q "belt_use reaches $(printf '%.6g' "$v") at t = " "$TMP/err"
		# shellcheck disable=SC2086
		expect_status "... --strict: exit 1" 1 $B run "$preset" --set $law --set mu_belt=1e-6 --strict \
			--csv "$TMP/strict.csv"
		expect_text "... says why" "$TMP/err" "(> 1: the belt would slip"
		check "... and leaves no CSV" test ! -e "$TMP/strict.csv"
		# shellcheck disable=SC2086
		expect_status "$name, $law: the preset gets no note" 0 $B run "$preset" --set $law --metric belt_use_max --strict
		check "... stderr empty" test ! -s "$TMP/err"
	done
done
printf 'include %s\nset c_q 2.55\nat 4.54 set throttle 0\n' "$CVT_TOP/$SC" >"$TMP/cq.scn"
expect_status "scooter, c_q 2.55, throttle 0 at 4.54 s: exit 0" 0 $B run "$TMP/cq.scn"
# (the preset's engine drag loads the belt harder after the throttle closes;
# doc/VARIATOR-calibration.md "Engine braking (issue 22)". The locked
# clutch's torque reaches the cam's corner at 4.788 s, a fold: the lock
# slides along it until its torque meets the far root, then carries that
# root down to the overrun capacity and slips back at 4.867 s (the root
# from the load had jumped from -21.7 to +5.6 N*m at 4.898 s, the note then
# 2.08878 at 5.26 s); doc/MODEL.md "The fold's sliding mode")
expect_text "... the note names the use past 1 and when" "$TMP/err" "belt_use reaches 2.20842 at t = 4.867 s"
expect_status "sweep --strict: a point past 1 fails, exit 1" 1 $B sweep $SC --vary mu_belt=1e-6,0.4 \
	--metric belt_use_max --strict --jobs 1
check "... that point's error column says why" grep -q '^1e-06,,"belt_use reaches .*(--strict)"$' "$TMP/out"
check "... the other point is whole" grep -q '^0.4,0.53[0-9]*,$' "$TMP/out"
expect_status "sweep without --strict: exit 0" 0 $B sweep $SC --vary mu_belt=1e-6,0.4 --metric belt_use_max --jobs 1
expect_status "tui --headless, mu_belt 1e-6: exit 0" 0 $B tui --headless $SC --set mu_belt=1e-6 --keys '<Wait:1>' --dump /dev/null
expect_text "... with the note" "$TMP/err" "cvtbench: note: belt_use reaches"
expect_status "tui --headless --strict: exit 1" 1 $B tui --headless $SC --set mu_belt=1e-6 --keys '<Wait:1>' \
	--dump /dev/null --strict
expect_status "tui --headless --strict on the preset: exit 0" 0 $B tui --headless $SC --keys '<Wait:1>' \
	--dump /dev/null --strict

# the note says where the slip is not modelled, per clutch (doc/MODEL.md
# "Belt slip and primary engagement"): off and shoe, the belt anywhere;
# primary, the secondary's use (the primary's own slip is modelled)
expect_status "clutch shoe, mu_belt 1e-6: exit 0" 0 $B run $SC --set mu_belt=1e-6 --metric belt_use_max
expect_text "... the note: not modelled with clutch shoe" "$TMP/err" "with clutch shoe belt slip is not modelled, the results assume it grips"
expect_status "clutch off (rolling), mu_belt 1e-6: exit 0" 0 $B run $SC --set clutch=off --set start=rolling --set n0=3000 --set mu_belt=1e-6 --metric belt_use_max
expect_text "... the note: not modelled with clutch off" "$TMP/err" "with clutch off belt slip is not modelled"
printf 'include %s\nset clutch primary\nset F_p0 150\nset k_p 20\nset belt_gap 3\nend 4\n' "$CVT_TOP/$SC" >"$TMP/prim.scn"
# mu_belt 0.2: the primary slips at its capacity for 0.5 s, its term of
# belt_use 1 within a few ulp: modelled, so no note and --strict passes
expect_status "clutch primary slipping at its capacity (mu_belt 0.2): --strict passes" 0 \
	$B run "$TMP/prim.scn" --set mu_belt=0.2 --metric belt_use_max,loss_belt_slip --strict
check "... it did slip (loss_belt_slip > 0) at a use of 1" sh -c "grep -q '^belt_use_max=1\$' '$TMP/out' && ! grep -q '^loss_belt_slip=0\$' '$TMP/out'"
check "... and stderr is empty" test ! -s "$TMP/err"
# a weak secondary (little contra spring, a steep cam) slips there
expect_status "clutch primary, a weak secondary: exit 0" 0 \
	$B run "$TMP/prim.scn" --set theta_cam=80 --set F_s0=50 --set k_s=1 --metric belt_use_max
expect_text "... the note names the secondary" "$TMP/err" "(> 1: the belt would slip on the secondary; clutch primary models the primary's slip, not the secondary's"
expect_status "... --strict: exit 1" 1 \
	$B run "$TMP/prim.scn" --set theta_cam=80 --set F_s0=50 --set k_s=1 --metric belt_use_max --strict
