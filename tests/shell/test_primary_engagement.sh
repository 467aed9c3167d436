# Issue 22, item 3: clutch = primary, the belt slipping on the primary
# (doc/MODEL.md "Belt slip and primary engagement"), on the 125 cc
# scooter's values with its primary made the clutch: a spring of 150 N and
# 20 N/mm that the rollers meet 3 mm before the belt. A standstill launch
# with no shoe clutch: the belt carries nothing until the rollers' thrust
# reaches the spring's force at belt contact, F_p0 + k_p belt_gap, then
# slips, grips, and the scooter moves off; the ledger closes with the slip
# and its loss key is the integral of the channels T_belt x belt_slip_speed.
# clutch on is clutch shoe, bit for bit; bad values are refused.
. tests/shell/lib.sh

B=$CVTBENCH
SC=$CVT_TOP/scenarios/vehicles/scooter-125.scn
printf 'include %s\nset clutch primary\nset F_p0 150\nset k_p 20\nset belt_gap 3\nend 2\n' "$SC" >"$TMP/p.scn"

# rel_close A B REL: |A - B| <= REL |B|

expect_status "clutch primary: a standstill launch runs" 0 \
	$B run "$TMP/p.scn" --csv "$TMP/p.csv" --every 0.0001 --columns T_belt,belt_slip,belt_slip_speed,dist,n_p_rpm,v_kmh \
	--metric engage_rpm,t_lockup,loss_belt_slip,energy_residual,final_speed_kmh,distance
cp "$TMP/out" "$TMP/keys"

# the rollers' thrust at contact, N_r m_r r_r0 cot(phi_0) w_f^2, equals the
# spring's F_p0 + k_p belt_gap = 150 + 20 x 3 N at this engine speed
n_e=$(awk 'BEGIN { pi = atan2(0, -1); a = 6 * 0.010 * 0.030 / (sin(35 * pi / 180) / cos(35 * pi / 180))
	printf "%.12g", sqrt(210 / a) * 60 / (2 * pi) }')
# engage_rpm is read at the first step's end after the located clamp
# event (a restart's first step, microseconds): 1e-5 of it
check "the belt first carries torque at F_p0 + k_p belt_gap: $(val engage_rpm "$TMP/keys") rpm, analytic $n_e" \
	rel_close "$(val engage_rpm "$TMP/keys")" "$n_e" 1e-5
# every row before it: the belt free, no torque, the scooter at rest
awk -F, -v ne="$n_e" 'NR == 1 { for (k = 1; k <= NF; k++) c[$k] = k; next }
	$c["belt_slip"] == 0 { free++; if ($c["T_belt"] != 0 || $c["v_kmh"] != 0 || $c["dist"] != 0) bad++
			       if ($c["n_p_rpm"] > ne) late++; next }
	!seen { seen = 1; first = $c["n_p_rpm"] }
	END { printf "%d %d %d %s\n", free, bad + 0, late + 0, first }' "$TMP/p.csv" >"$TMP/free"
read -r free bad late first <"$TMP/free"
check "... $free free rows (belt_slip 0) carry no torque and the scooter stands still" \
	test "$free" -gt 100 -a "$bad" -eq 0
check "... the belt is free at every row below that speed and clamped from the first above ($first rpm)" \
	sh -c "test $late -eq 0 && awk -v f=$first -v ne=$n_e 'BEGIN { exit !(f >= ne) }'"
check "... and the scooter moves off: $(val final_speed_kmh "$TMP/keys") km/h, $(val distance "$TMP/keys") m at 2 s" \
	awk -v v="$(val final_speed_kmh "$TMP/keys")" 'BEGIN { exit !(v > 15) }'
check "... the belt grips at $(val t_lockup "$TMP/keys") s" \
	awk -v t="$(val t_lockup "$TMP/keys")" 'BEGIN { exit !(t > 0.5 && t < 2) }'
check "the ledger closes with the slip: energy_residual $(val energy_residual "$TMP/keys") <= 1e-8" \
	nums "$(val energy_residual "$TMP/keys")" -- awk -v r="$(val energy_residual "$TMP/keys")" 'BEGIN { exit !(r <= 1e-8) }'

# loss_belt_slip against the trapezoid rule over the 0.1 ms rows of
# T_belt x belt_slip_speed (h^2 f''/12: ~1e-7 of it here)
trap=$(trapezoid_product "$TMP/p.csv" T_belt belt_slip_speed)
check "loss_belt_slip $(val loss_belt_slip "$TMP/keys") J = trapezoid of T_belt belt_slip_speed, $trap J, within 1e-6" \
	rel_close "$(val loss_belt_slip "$TMP/keys")" "$trap" 1e-6
check "... and it is a real loss (> 100 J)" awk -v l="$(val loss_belt_slip "$TMP/keys")" 'BEGIN { exit !(l > 100) }'
$B run "$SC" --metric loss_belt_slip >"$TMP/shoe-loss"
check "... 0 without clutch primary" test "$(cat "$TMP/shoe-loss")" = "loss_belt_slip=0"

# the workbench's full panel (P) names the belt as the clutch with its own
# torque and capacity (the belt's outputs, T_belt/T_belt_cap: at 1.5 s it
# slips at its capacity); the shoes' torque, which this run has not, was
# shown as nan
$B tui --headless --no-init "$TMP/p.scn" --size 140x45 --frame-step 0.25 --keys '<Wait:1.5>P' \
	--dump "$TMP/panel.txt" >/dev/null 2>&1
$B run "$TMP/p.scn" --csv - --every 0.25 | awk -F, 'NR == 1 { for (k = 1; k <= NF; k++) c[$k] = k; next }
	$c["t"] == 1.5 { printf "belt slipping %.1f/%.1f N*m\n", $c["T_belt"], $c["T_belt_cap"] }' >"$TMP/belt-item"
check "the full panel at 1.5 s: the belt's torque and capacity, $(cat "$TMP/belt-item")" \
	sh -c "test -s '$TMP/belt-item' && grep -qF \"\$(cat '$TMP/belt-item')\" '$TMP/panel.txt' && ! grep -q nan '$TMP/panel.txt'"

# clutch on is clutch shoe, bit for bit
$B run "$SC" --set t_end=4 --csv "$TMP/on.csv" --every 0.01 --summary=all >"$TMP/on.sum"
$B run "$SC" --set t_end=4 --set clutch=shoe --csv "$TMP/shoe.csv" --every 0.01 --summary=all >"$TMP/shoe.sum"
expect_same "clutch on and clutch shoe: the same CSV" "$TMP/on.csv" "$TMP/shoe.csv"
expect_same "... and the same summary" "$TMP/on.sum" "$TMP/shoe.sum"

# bad values, refused with the range or the rule
expect_status "clutch bogus is refused" 2 $B run "$TMP/p.scn" --set clutch=bogus
expect_text "... with the words allowed" "$TMP/err" "unknown clutch 'bogus' (expected off, shoe or primary (on = shoe))"
expect_status "belt_gap -1 is refused" 2 $B run "$TMP/p.scn" --set belt_gap=-1
expect_text "... with its range" "$TMP/err" "belt_gap = -1 is out of range: allowed [0, 100] mm"
expect_status "J_secondary 0 is refused" 2 $B run "$TMP/p.scn" --set J_secondary=0
expect_text "... with its range" "$TMP/err" "J_secondary = 0 is out of range: allowed [1e-12, 10] kg*m^2"
expect_status "belt_gap with the shoe clutch is refused" 2 $B run "$SC" --set belt_gap=2
expect_text "... it needs clutch primary" "$TMP/err" "belt_gap = 2 mm needs clutch = primary"
expect_status "clutch primary in the schedule law is refused" 2 $B run "$TMP/p.scn" --set ratio_law=schedule
expect_text "... it needs the forces law" "$TMP/err" "clutch = primary needs ratio_law = forces"
expect_status "a standstill start without a clutch is still refused" 2 $B run "$SC" --set clutch=off
expect_text "... naming both clutches" "$TMP/err" "start = standstill needs clutch = shoe (or on) or primary"
