# The SAE Baja preset (scenarios/vehicles/baja-ch440.scn) at full throttle
# from standstill, against the class's figures (the ranges below, and
# doc/VARIATOR-calibration.md "The Baja car" for where they come from):
# ranges, not the calibration's exact numbers; and the physics its parts
# must keep: the belt carries torque only once the flyweights clamp it, the
# ledger closes with slip and friction on, friction raises the shift.
. tests/shell/lib.sh


baja="$CVT_TOP/scenarios/vehicles/baja-ch440.scn"
$CVTBENCH run "$baja" --csv "$TMP/run.csv" --every 0.001 --columns F_p,T_belt,T_belt_cap,belt_slip,belt_use,n_p_rpm,ratio,v_kmh --set t_end=8 --summary=all >"$TMP/sum" 2>"$TMP/err"
check "baja: runs without a warning" test ! -s "$TMP/err"
sed 's/^/#   /' "$TMP/err" | head -3
# class: engagement (the belt clamped) at 2000-2700 engine rpm, above the
# 1750 idle
check "baja: the belt is clamped at 2000-2700 engine rpm ($(val engage_rpm "$TMP/sum"))" \
	within "$(val engage_rpm "$TMP/sum")" 2000 2700
# the belt carries no torque before the flyweights beat the primary spring
# at belt contact (F_p, the thrust minus F_p0 + k_p (belt_gap + x_p), falls
# through 0 there) and carries it right after
awk -F, 'NR == 1 { for (k = 1; k <= NF; k++) c[$k] = k; next }
	$c["F_p"] < 0 && ($c["T_belt"] > 1e-9 || $c["T_belt"] < -1e-9) { bad++ }
	$c["F_p"] > 0 && !first { first = $1 }
	END { print bad + 0, first }' "$TMP/run.csv" >"$TMP/clamp"
read -r before first <"$TMP/clamp"
check "baja: no belt torque while the flyweights have not beaten the spring at contact ($before rows)" test "$before" -eq 0
t_clamp=$(awk -F, 'NR == 1 { for (k = 1; k <= NF; k++) c[$k] = k; next }
	$c["F_p"] >= 0 && NR > 2 { printf "%.6f %.6f\n", pt + (0 - pv) / ($c["F_p"] - pv) * ($1 - pt),
		pn + (0 - pv) / ($c["F_p"] - pv) * ($c["n_p_rpm"] - pn); exit }
	{ pt = $1; pv = $c["F_p"]; pn = $c["n_p_rpm"] }' "$TMP/run.csv")
n_clamp=${t_clamp#* }
check "baja: the engagement is where the thrust meets the spring at contact ($n_clamp rpm at F_p = 0; engage_rpm $(val engage_rpm "$TMP/sum"))" \
	nums "$n_clamp" "$(val engage_rpm "$TMP/sum")" -- awk -v a="$n_clamp" -v b="$(val engage_rpm "$TMP/sum")" 'BEGIN { d = a - b; exit !(d < 2 && d > -2) }'
lock=$(val t_lockup "$TMP/sum")
check "baja: the belt grips within 0.3-1.5 s of full throttle ($lock s)" within "$lock" 0.3 1.5
# class: the shift near peak power, under the 3800 rpm governor
check "baja: shift_rpm_mean 3300-3650 rpm ($(val shift_rpm_mean "$TMP/sum"))" \
	within "$(val shift_rpm_mean "$TMP/sum")" 3300 3650
band=$(awk -F, 'NR == 1 { for (k = 1; k <= NF; k++) c[$k] = k; next }
	$c["ratio"] > 0.2564104 && $c["ratio"] < 1.1111109 && $c["belt_slip"] == 2 {
		n = $c["n_p_rpm"]; if (!s || n < a) a = n; if (!s || n > b) b = n; s = 1 }
	END { printf "%.0f %.0f\n", a, b }' "$TMP/run.csv")
lo=${band% *}
hi=${band#* }
check "baja: the engine stays in 3200-3750 rpm while the ratio shifts ($lo-$hi rpm)" \
	sh -c "within() { awk -v v=\"\$1\" -v lo=\"\$2\" -v hi=\"\$3\" 'BEGIN { exit !(v >= lo && v <= hi) }'; }; within $lo 3200 3750 && within $hi 3200 3750"
check "baja: a shift band of less than 400 rpm ($lo-$hi)" nums "$lo" "$hi" -- test $((hi - lo)) -lt 400
t30=$(reach v_kmh 30 "$TMP/run.csv")
check "baja: 0-30 km/h in 1.2-3.5 s ($t30)" within "$t30" 1.2 3.5
check "baja: the ledger closes with slip and friction on ($(val energy_residual "$TMP/sum"))" \
	awk -v r="$(val energy_residual "$TMP/sum")" 'BEGIN { exit !(r < 1e-8 && r > -1e-8) }'
check "baja: the belt's slip lost energy ($(val loss_belt_slip "$TMP/sum") J)" \
	awk -v l="$(val loss_belt_slip "$TMP/sum")" 'BEGIN { exit !(l > 0) }'

# class: the governed top speed, 50-64 km/h (30-40 mph)
$CVTBENCH run "$baja" --summary >"$TMP/top"
check "baja: top speed 50-64 km/h ($(val top_speed_kmh "$TMP/top"))" \
	within "$(val top_speed_kmh "$TMP/top")" 50 64
check "baja: the governor holds the top speed: the engine below 3800 rpm ($(val final_primary_rpm "$TMP/top"))" \
	within "$(val final_primary_rpm "$TMP/top")" 3500 3800

# friction raises the shift rpm (the helix's and the sheaves' friction
# stand against the flyweights on the way up)
$CVTBENCH run "$baja" --set F_fric_p=0 --set F_fric_s=0 --set mu_cam=0 --set t_end=8 --summary >"$TMP/nofric"
check "baja: without the shift friction the shift is lower ($(val shift_rpm_mean "$TMP/nofric") < $(val shift_rpm_mean "$TMP/sum") rpm)" \
	awk -v a="$(val shift_rpm_mean "$TMP/nofric")" -v b="$(val shift_rpm_mean "$TMP/sum")" 'BEGIN { exit !(a + 50 < b) }'
check "baja: and no friction loss then ($(val loss_shift_friction "$TMP/nofric"))" test "$(val loss_shift_friction "$TMP/nofric")" = 0

# belt_use takes the slip's clamp on the low stop: 1 while the belt slips
# at its capacity, below 1 once it grips
awk -F, 'NR == 1 { for (k = 1; k <= NF; k++) c[$k] = k; next }
	$c["belt_slip"] == 1 && $c["T_belt_cap"] > 1 { n++; d = $c["belt_use"] - 1; if (d < 0) d = -d; if (d > m) m = d }
	$c["belt_slip"] == 2 && $c["belt_use"] >= 1 { over++ }
	END { printf "%d %.3g %d\n", n, m, over + 0 }' "$TMP/run.csv" >"$TMP/use"
read -r n_slip dev over <"$TMP/use"
check "baja: belt_use is 1 while the belt slips ($n_slip rows, largest |belt_use - 1| $dev)" \
	awk -v n="$n_slip" -v d="$dev" 'BEGIN { exit !(n > 100 && d < 1e-9) }'
check "baja: and below 1 once it grips ($over rows at or above 1)" test "$over" -eq 0
