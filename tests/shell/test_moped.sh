# The 50 cc two-stroke moped preset (scenarios/vehicles/moped-50.scn) at
# full throttle from standstill, against the targets of
# doc/VARIATOR-calibration.md ("The 50 cc moped"): ranges, not the
# calibration's exact numbers.
. tests/shell/lib.sh

# min and max of engine rpm while v_kmh is in [LO, HI]
band() { # LO HI FILE
	awk -F, -v lo="$1" -v hi="$2" 'NR == 1 { for (k = 1; k <= NF; k++) col[$k] = k; next }
		$col["v_kmh"] >= lo && $col["v_kmh"] <= hi {
			n = $col["n_p_rpm"]; if (!seen || n < a) a = n; if (!seen || n > b) b = n; seen = 1 }
		END { if (seen) printf "%.0f %.0f\n", a, b }' "$3"
}

moped="$CVT_TOP/scenarios/vehicles/moped-50.scn"
$CVTBENCH run "$moped" --csv "$TMP/run.csv" --every 0.01 --summary >"$TMP/sum"
check "moped: clutch engagement at 3500-4200 engine rpm ($(val engage_rpm "$TMP/sum"))" \
	within "$(val engage_rpm "$TMP/sum")" 3500 4200
# the shoes' spring sets it: sqrt(F_shoe / (m_shoe r_shoe)) / ratio_min
# (at the located engagement event, not the next 1 ms sample: within 0.05 rpm)
check "moped: engagement where the shoe spring says (3798.2 rpm, at the located event)" \
	awk -v e="$(val engage_rpm "$TMP/sum")" 'BEGIN { w = sqrt(40.8 / (0.050 * 0.038)) / 0.3684211 * 30 / 3.14159265358979
		exit !(e >= w - 0.05 && e <= w + 0.05) }'
lock_kmh=$(awk -F, 'NR == 1 { for (k = 1; k <= NF; k++) col[$k] = k; next } $col["clutch_state"] == 2 { print $col["v_kmh"]; exit }' "$TMP/run.csv")
check "moped: the clutch locks at 12-25 km/h ($lock_kmh)" within "$lock_kmh" 12 25
t30=$(reach v_kmh 30 "$TMP/run.csv")
check "moped: 0-30 km/h in 3-5.5 s ($t30)" within "$t30" 3 5.5
check "moped: top speed in the 45 km/h class, 42-50 km/h ($(val top_speed_kmh "$TMP/sum"))" \
	within "$(val top_speed_kmh "$TMP/sum")" 42 50
check "moped: it never reaches 50 km/h (t_0_50 $(val t_0_50 "$TMP/sum"))" test "$(val t_0_50 "$TMP/sum")" = nan
b=$(band 20 35 "$TMP/run.csv")
lo=${b% *}
hi=${b#* }
check "moped: shift band 20-35 km/h $lo-$hi rpm lies in 6500-7800 (peak torque to past peak power)" \
	test "$lo" -ge 6500 -a "$hi" -le 7800
check "moped: shift band 20-35 km/h no wider than 800 rpm ($((hi - lo)))" eval 'num "$lo" "$hi" && test $((hi - lo)) -le 800'

# with shift friction of a 50's size (doc/VARIATOR-calibration.md "Shift
# friction on the presets": 10 N and 8 N on the sheaves, the cam's pins mu
# 0.08) the targets still hold, and the shift moves up
# shellcheck disable=SC2086
$CVTBENCH run "$moped" --set F_fric_p=10 --set F_fric_s=8 --set mu_cam=0.08 --csv "$TMP/fric.csv" --every 0.01 \
	--summary >"$TMP/fric" 2>/dev/null
fb=$(band 20 35 "$TMP/fric.csv")
check "moped with friction: shift band 20-35 km/h (${fb% *}-${fb#* } rpm) in 6500-7800, no wider than 800" \
	eval 'num "${fb% *}" "${fb#* }" && test "${fb% *}" -ge 6500 -a "${fb#* }" -le 7800 -a $((${fb#* } - ${fb% *})) -le 800'
ft30=$(reach v_kmh 30 "$TMP/fric.csv")
check "moped with friction: 0-30 km/h in 3-5.5 s ($ft30)" within "$ft30" 3 5.5
check "moped with friction: top speed 42-50 km/h ($(val top_speed_kmh "$TMP/fric"))" within "$(val top_speed_kmh "$TMP/fric")" 42 50
check "moped with friction: the shift moves up ($(val shift_rpm_mean "$TMP/fric") > $(val shift_rpm_mean "$TMP/sum") rpm)" \
	awk -v a="$(val shift_rpm_mean "$TMP/fric")" -v b="$(val shift_rpm_mean "$TMP/sum")" 'BEGIN { exit !(a > b + 100) }'
check "moped: the belt never slips (belt_use_max $(val belt_use_max "$TMP/sum"))" within "$(val belt_use_max "$TMP/sum")" 0 1
check "moped: energy residual <= 1e-8 ($(val energy_residual "$TMP/sum"))" within "$(val energy_residual "$TMP/sum")" 0 1e-8

# the 45 km/h comes from the restriction: at the end the ratio sits on its
# restricted top (0.85) and the engine in its limiter band (8000-8300 rpm),
# and the speed is what they give: n i / N * rw
end=$(tail -1 "$TMP/run.csv" | awk -F, -v h="$(head -1 "$TMP/run.csv")" 'BEGIN { n = split(h, names, ","); for (k = 1; k <= n; k++) c[names[k]] = k }
	{ print $c["ratio"], $c["n_p_rpm"], $c["v_kmh"] }')
# (three empty words where the CSV gave none: set -u would stop the script)
set -- $end "" "" ""
check "moped: at 30 s the ratio is on its restricted top stop ($1)" within "$1" 0.8499999 0.85
check "moped: at 30 s the engine is in the limiter band ($2 rpm)" within "$2" 8000 8300
check "moped: speed = n ratio / final_drive * rw ($3 km/h)" \
	nums "$1" "$2" "$3" -- awk -v n="$2" -v i="$1" -v v="$3" 'BEGIN { s = n * 3.14159265358979 / 30 * i / 12 * 0.205 * 3.6; d = s - v
		exit !(d < 0.01 && d > -0.01) }'
# without the restrictor (the ramp's full length, ratio 1.15) it is no moped
$CVTBENCH run "$moped" --set ratio_max=1.15 --set t_end=60 --summary >"$TMP/free"
check "moped: derestricted (ratio_max 1.15) it goes faster than 55 km/h ($(val top_speed_kmh "$TMP/free"))" \
	within "$(val top_speed_kmh "$TMP/free")" 55 80

# stick/slip: one lock, no unlock (no chattering)
locks=$(awk -F, 'NR == 1 { for (k = 1; k <= NF; k++) if ($k == "clutch_state") c = k; next }
	{ if (NR > 2 && $c == 2 && prev != 2) l++; if (NR > 2 && $c != 2 && prev == 2) u++; prev = $c }
	END { printf "%d %d\n", l, u }' "$TMP/run.csv")
check "moped: one lock and no unlock in the launch ($locks)" test "$locks" = "1 0"

# throttle closed at standstill: the engine idles at n_idle 1800, the moped stays
$CVTBENCH run "$moped" --set throttle=0 --set t_end=10 --summary >"$TMP/idle"
check "moped: throttle 0 keeps it still (distance $(val distance "$TMP/idle"))" test "$(val distance "$TMP/idle")" = 0
# the idle governor's offset against the drag (doc/MODEL.md "Motoring
# torque and engine braking"): below the curves' first points T_wot = 2.0,
# T_mot = 0.43, T_bf = 0.0003 * 181 = 0.054: theta_gov = 0.484/2.43 = 0.199,
# n = 1800 (1 - 0.199/5) = 1728
check "moped: throttle 0 idles at n_idle less the governor's offset, 1728 ($(val final_primary_rpm "$TMP/idle"))" \
	within "$(val final_primary_rpm "$TMP/idle")" 1723 1733

# the tuner's levers: lighter rollers and a stiffer contra spring shift
# higher, part throttle lower (the torque cam); each one change of the preset
$CVTBENCH sweep "$moped" --vary m_roller=4.5,5.5,6.5 --metric shift_rpm_mean --jobs 1 >"$TMP/rollers.csv"
check "moped: heavier rollers shift lower (4.5, 5.5, 6.5 g)" \
	awk -F, 'NR > 1 { n++; if (NR > 2 && !($2 < prev)) bad = 1; prev = $2 } END { exit !(n == 3 && !bad) }' "$TMP/rollers.csv"
$CVTBENCH sweep "$moped" --vary F_s0=300,400 --metric shift_rpm_mean --jobs 1 >"$TMP/spring.csv"
check "moped: more contra-spring preload shifts higher" \
	awk -F, 'NR == 2 { a = $2 } NR == 3 { b = $2 } END { exit !(b > a) }' "$TMP/spring.csv"
$CVTBENCH run "$moped" --set throttle=0.5 --csv "$TMP/half.csv" --every 0.01 >/dev/null
h=$(band 20 35 "$TMP/half.csv")
check "moped: half throttle shifts lower than full at 20-35 km/h (${h% *} < $lo)" test "${h% *}" -lt "$lo"

# the two-stroke moped revs higher than the 125 cc four-stroke scooter
$CVTBENCH run "$CVT_TOP/scenarios/vehicles/scooter-125.scn" --summary >"$TMP/scooter"
check "moped: it engages and shifts at higher engine rpm than scooter-125" \
	awk -v me="$(val engage_rpm "$TMP/sum")" -v se="$(val engage_rpm "$TMP/scooter")" \
		-v mb="$lo" 'BEGIN { exit !(me > se && mb > 6071) }'
