# The 125 cc scooter preset (scenarios/vehicles/scooter-125.scn) against
# issue 11's behaviour targets at full throttle from standstill: ranges,
# not the calibration's exact numbers (doc/VARIATOR-calibration.md).
. tests/shell/lib.sh


preset="$CVT_TOP/scenarios/vehicles/scooter-125.scn"
$CVTBENCH run "$preset" >"$TMP/sum"
check "clutch engagement at 3000-4000 engine rpm ($(val engage_rpm "$TMP/sum"))" \
	within "$(val engage_rpm "$TMP/sum")" 3000 4000
check "top speed 90-110 km/h on the flat ($(val top_speed_kmh "$TMP/sum"))" \
	within "$(val top_speed_kmh "$TMP/sum")" 90 110
check "0-50 km/h in 3-6 s ($(val t_0_50 "$TMP/sum"))" within "$(val t_0_50 "$TMP/sum")" 3 6
check "the clutch locks during the launch ($(val t_lockup "$TMP/sum") s)" within "$(val t_lockup "$TMP/sum")" 0.1 10
check "the belt never slips (belt_use_max $(val belt_use_max "$TMP/sum"))" within "$(val belt_use_max "$TMP/sum")" 0 1
check "energy residual <= 1e-8 ($(val energy_residual "$TMP/sum"))" within "$(val energy_residual "$TMP/sum")" 0 1e-8

# Issue 24, item 15: the clutch's keys at its located events, not the 1 ms
# grid; launch_rpm (issue 23) the time average of the engine rpm between
# them. Checked against a 0.1 ms CSV: the first locked row follows t_lockup
# within 0.1 ms; the engine rpm there and the trapezoid average agree.
tl=$(val t_lockup "$TMP/sum") er=$(val engage_rpm "$TMP/sum") lr=$(val launch_rpm "$TMP/sum")
check "t_lockup is the located lock, off the 1 ms grid ($tl)" \
	awk -v t="$tl" 'BEGIN { ms = t * 1000; exit !(ms - int(ms) > 1e-3 && ms - int(ms) < 1 - 1e-3) }'
$CVTBENCH run "$preset" --set t_end=2 --csv "$TMP/fine.csv" --every 0.0001 --columns n_p_rpm,clutch_state >/dev/null
awk -F, -v tl="$tl" -v er="$er" -v lr="$lr" '
	NR == 1 { for (k = 1; k <= NF; k++) c[$k] = k; next }
	{ t = $c["t"]; r = $c["n_p_rpm"]; st = $c["clutch_state"] }
	st >= 1 && !e { e = t; er_csv = r; pt = t; pr = r }
	e && !l && t > pt { if (st == 2) { l = t; next } sum += 0.5 * (r + pr) * (t - pt); pt = t; pr = r }
	END { printf "%.9g %.9g %.9g %.9g\n", e, er_csv, l, sum / (pt - e) }' "$TMP/fine.csv" >"$TMP/fine"
read -r e_csv er_csv l_csv lr_csv <"$TMP/fine"
check "... the first locked 0.1 ms row ($l_csv) follows it within 0.1 ms" \
	nums "$tl" "$l_csv" -- awk -v a="$tl" -v b="$l_csv" 'BEGIN { exit !(b >= a && b - a <= 1.0001e-4) }'
check "engage_rpm ($er) is the rpm at the engagement: below the first engaged 0.1 ms row's ($er_csv), within 2 rpm" \
	nums "$er" "$er_csv" -- awk -v a="$er" -v b="$er_csv" 'BEGIN { exit !(a <= b && b - a < 2) }'
check "launch_rpm ($lr) is the engine's time average over the launch ($lr_csv from the 0.1 ms rows), within 0.5 rpm" \
	nums "$lr" "$lr_csv" -- awk -v a="$lr" -v b="$lr_csv" 'BEGIN { d = a - b; exit !(d < 0.5 && d > -0.5) }'
check "... between engage_rpm and the shift rpm" awk -v a="$lr" -v e="$er" 'BEGIN { exit !(a > e && a < 7000) }'

# Issue 24, item 16: energy_recovered integrated in the ledger, not by the
# 1 ms trapezoid across the throttle's jumps (commands off the grid): it
# agrees with the rtol 1e-11 run, and with the 0.1 ms rows' trapezoid of
# max(0, -T_p wf) closer than the 1 ms rows' (see below).
printf 'include %s\nat 10.0004 set throttle 0\nat 14.0007 set throttle 1\nat 16.0003 set throttle 0\nend 20\n' "$preset" >"$TMP/rec.scn"
rec=$($CVTBENCH run "$TMP/rec.scn" --metric energy_recovered | sed -n 's/^energy_recovered=//p')
rec11=$($CVTBENCH run "$TMP/rec.scn" --set rtol=1e-11 --metric energy_recovered | sed -n 's/^energy_recovered=//p')
check "energy_recovered over throttle jumps ($rec J) = the rtol 1e-11 run's ($rec11) within 1e-4 J" \
	awk -v a="$rec" -v b="$rec11" 'BEGIN { d = a - b; exit !(a > 1000 && d < 1e-4 && d > -1e-4) }'
$CVTBENCH run "$TMP/rec.scn" --csv "$TMP/rec.csv" --every 0.0001 --columns torque_p,n_p_rpm >/dev/null
trap_sum() { # EVERY-NTH-ROW: the trapezoid of max(0, -T_p wf) over those rows
	awk -F, -v n="$1" 'NR == 1 { for (k = 1; k <= NF; k++) c[$k] = k; next }
		(NR - 2) % n == 0 { t = $c["t"]; p = -$c["torque_p"] * $c["n_p_rpm"] * 3.14159265358979 / 30
			if (p < 0) p = 0; if (m++) s += 0.5 * (p + pp) * (t - pt); pt = t; pp = p }
		END { printf "%.9g\n", s }' "$TMP/rec.csv"
}
fine=$(trap_sum 1) coarse=$(trap_sum 10)
# (the preset's engine drag makes the recovered power jump by about 1 kW
# where the throttle closes, and a grid's trapezoid straddles each jump:
# its error shrinks with the spacing, 0.23 J at 1 ms, 0.06 J at 0.1 ms)
check "... the 0.1 ms trapezoid ($fine) within 0.1 J, under half the 1 ms one's miss ($coarse)" \
	awk -v a="$rec" -v f="$fine" -v c="$coarse" 'BEGIN { df = a - f; dc = a - c; if (df < 0) df = -df; if (dc < 0) dc = -dc
		exit !(df < 0.1 && df < 0.5 * dc) }'

# the study's summary lists no mechanical key; one named with --metric shows (nan: no clutch)
$CVTBENCH run --summary=all >"$TMP/study"
check "the study's summary lists no mechanical key" eval '! has_key engage_rpm "$TMP/study"'
check "--metric engage_rpm on the study prints nan" test "$($CVTBENCH run --metric engage_rpm)" = "engage_rpm=nan"

# the shift: engine rpm between 20 and 60 km/h in a band <= 1500 rpm inside 5500-7500
$CVTBENCH run "$preset" --csv "$TMP/run.csv" --every 0.01 >/dev/null
band=$(awk -F, 'NR == 1 { for (k = 1; k <= NF; k++) col[$k] = k; next }
	$col["v_kmh"] >= 20 && $col["v_kmh"] <= 60 {
		n = $col["n_p_rpm"]; if (!seen || n < lo) lo = n; if (!seen || n > hi) hi = n; seen = 1 }
	END { if (seen) printf "%.0f %.0f\n", lo, hi }' "$TMP/run.csv")
lo=${band% *}
hi=${band#* }
check "shift band 20-60 km/h $lo-$hi rpm lies in 5500-7500" test "$lo" -ge 5500 -a "$hi" -le 7500
check "shift band 20-60 km/h no wider than 1500 rpm ($((hi - lo)))" eval 'num "$lo" "$hi" && test $((hi - lo)) -le 1500'

# with shift friction of a scooter's size (doc/VARIATOR-calibration.md
# "Shift friction on the presets": the primary's sheave on its bushing 20 N,
# the secondary's 15 N, the torque cam's greased pins mu 0.08) the targets
# still hold, and the shift moves up
fric="--set F_fric_p=20 --set F_fric_s=15 --set mu_cam=0.08"
# shellcheck disable=SC2086
$CVTBENCH run "$preset" $fric --csv "$TMP/fric.csv" --every 0.01 --summary >"$TMP/fric" 2>/dev/null
check "with friction: engagement at 3000-4000 rpm ($(val engage_rpm "$TMP/fric"))" within "$(val engage_rpm "$TMP/fric")" 3000 4000
check "with friction: top speed 90-110 km/h ($(val top_speed_kmh "$TMP/fric"))" within "$(val top_speed_kmh "$TMP/fric")" 90 110
check "with friction: 0-50 km/h in 3-6 s ($(val t_0_50 "$TMP/fric"))" within "$(val t_0_50 "$TMP/fric")" 3 6
fband=$(awk -F, 'NR == 1 { for (k = 1; k <= NF; k++) col[$k] = k; next }
	$col["v_kmh"] >= 20 && $col["v_kmh"] <= 60 {
		n = $col["n_p_rpm"]; if (!seen || n < lo) lo = n; if (!seen || n > hi) hi = n; seen = 1 }
	END { printf "%.0f %.0f\n", lo, hi }' "$TMP/fric.csv")
check "with friction: the shift band 20-60 km/h (${fband% *}-${fband#* } rpm) lies in 5500-7500, no wider than 1500" \
	eval 'num "${fband% *}" "${fband#* }" && test "${fband% *}" -ge 5500 -a "${fband#* }" -le 7500 -a $((${fband#* } - ${fband% *})) -le 1500'
check "with friction: the shift moves up ($(val shift_rpm_mean "$TMP/fric") > $(val shift_rpm_mean "$TMP/sum") rpm)" \
	awk -v a="$(val shift_rpm_mean "$TMP/fric")" -v b="$(val shift_rpm_mean "$TMP/sum")" 'BEGIN { exit !(a > b + 100) }'
check "with friction: energy residual <= 1e-8 ($(val energy_residual "$TMP/fric"))" within "$(val energy_residual "$TMP/fric")" 0 1e-8

# shift_rpm_mean is the time average of the engine rpm while the ratio is off
# both stops: against the trapezoids of a 1 ms CSV, which place the stops'
# edges only to within 1 ms (measured: 7.6e-6 of it)
ratio_lo=$(sed -n 's/^set ratio_min \([0-9.]*\).*/\1/p' "$preset")
ratio_hi=$(sed -n 's/^set ratio_max \([0-9.]*\).*/\1/p' "$preset")
$CVTBENCH run "$preset" --csv "$TMP/fine.csv" --every 0.001 --columns n_p_rpm,ratio,v_kmh >/dev/null
mean=$(awk -F, -v lo="$ratio_lo" -v hi="$ratio_hi" 'NR == 1 { for (k = 1; k <= NF; k++) col[$k] = k; next }
	{ t = $col["t"]; n = $col["n_p_rpm"]; off = $col["ratio"] > lo && $col["ratio"] < hi
	  if (NR > 2 && (off || prev_off)) { s += (t - pt) * (n + pn) / 2; d += t - pt }
	  pt = t; pn = n; prev_off = off }
	END { printf "%.6f", s / d }' "$TMP/fine.csv")
check "shift_rpm_mean $(val shift_rpm_mean "$TMP/sum") is the time average off the stops ($mean)" \
	nums "$(val shift_rpm_mean "$TMP/sum")" "$mean" -- awk -v a="$(val shift_rpm_mean "$TMP/sum")" -v b="$mean" 'BEGIN { d = a - b; if (d < 0) d = -d; exit !(d <= 2e-5 * b) }'

# top_speed_kmh is the largest speed reached: the 1 ms CSV's largest lies
# within the speed's change over a grid step of it, never above it
vmax=$(awk -F, 'NR == 1 { for (k = 1; k <= NF; k++) col[$k] = k; next }
	{ if (NR == 2 || $col["v_kmh"] > m) m = $col["v_kmh"] } END { printf "%.9f", m }' "$TMP/fine.csv")
check "top_speed_kmh $(val top_speed_kmh "$TMP/sum") is the largest speed reached (1 ms CSV: $vmax)" \
	nums "$(val top_speed_kmh "$TMP/sum")" "$vmax" -- awk -v a="$(val top_speed_kmh "$TMP/sum")" -v b="$vmax" 'BEGIN { exit !(a >= b - 1e-7 * b && a - b <= 1e-6 * b) }'

# stick/slip: one lock, no unlock in the launch (no chattering)
locks=$(awk -F, 'NR == 1 { for (k = 1; k <= NF; k++) if ($k == "clutch_state") c = k; next }
	{ if (NR > 2 && $c == 2 && prev != 2) l++; if (NR > 2 && $c != 2 && prev == 2) u++; prev = $c }
	END { printf "%d %d\n", l, u }' "$TMP/run.csv")
check "one lock and no unlock in the launch ($locks)" test "$locks" = "1 0"

# throttle closed at standstill: the engine idles, the scooter stays
$CVTBENCH run "$preset" --set throttle=0 --set t_end=10 >"$TMP/idle"
check "throttle 0: the scooter stays (distance $(val distance "$TMP/idle"))" test "$(val distance "$TMP/idle")" = 0
# the idle governor's offset against the drag (doc/MODEL.md "Motoring
# torque and engine braking"): theta_gov = (T_mot + T_bf)/(T_wot + T_mot)
# = (0.505 + 0.087)/(6.21 + 0.505) = 0.088, n = 1700 (1 - 0.088/5) = 1670
check "throttle 0: the engine at n_idle less the governor's offset, 1670 ($(val final_primary_rpm "$TMP/idle"))" \
	within "$(val final_primary_rpm "$TMP/idle")" 1665 1675

# a sweep over roller mass answers "which rollers?" in one command
$CVTBENCH sweep "$preset" --vary m_roller=8,10,13 --metric t_0_50,shift_rpm_mean --jobs 1 >"$TMP/sweep.csv"
check "sweep over m_roller gives t_0_50 and shift_rpm_mean" \
	awk -F, 'NR == 1 { ok = ($1 == "m_roller" && $2 == "t_0_50" && $3 == "shift_rpm_mean") }
		NR > 1 { n++; if (NR > 2 && !($3 < prev)) ok = 0; prev = $3 } END { exit !(ok && n == 3) }' "$TMP/sweep.csv"

# refusals with a reason
$CVTBENCH run "$preset" --set t_end=1 --set clutch=off >/dev/null 2>"$TMP/err"
check "standstill without a clutch is refused" grep -q "needs clutch = shoe (or on) or primary" "$TMP/err"
printf 'engine_curve 1000:5 2000:6\nend 1\n' >"$TMP/nocurve.scn"
$CVTBENCH run "$TMP/nocurve.scn" >/dev/null 2>"$TMP/err2"
check "engine_curve without engine curve says so" grep -q "set engine curve" "$TMP/err2"
{ grep -v '^end' "$preset"; echo "at 1 accelerate"; echo "end 2"; } >"$TMP/acc.scn"
$CVTBENCH run "$TMP/acc.scn" >/dev/null 2>"$TMP/err3"
check "accelerate is refused in the forces law" grep -q "does not apply with ratio_law = forces" "$TMP/err3"

# save writes everything back (the engine curve too): the saved run replays bit for bit
LC_ALL=C.UTF-8 XDG_STATE_HOME="$TMP/state" XDG_CONFIG_HOME="$TMP/config" $CVTBENCH tui --headless "$preset" \
	--keys "<Wait:2>-<Wait:1>:save $TMP/saved.scn<Enter>:csv $TMP/live.csv<Enter>" --dump /dev/null
check "the saved scenario holds the engine curve" grep -q '^engine_curve 1500:6 2500:7.2' "$TMP/saved.scn"
$CVTBENCH run "$TMP/saved.scn" --csv "$TMP/replay.csv" --every 0.01 >/dev/null
head -n "$(wc -l <"$TMP/live.csv")" "$TMP/replay.csv" >"$TMP/replay-head.csv"
expect_same "the saved launch (throttle changed live) replays bit for bit" "$TMP/live.csv" "$TMP/replay-head.csv"
expect_status "--vary rate is bad input in the forces law (every point would refuse it)" 2 \
	$CVTBENCH sweep "$preset" --vary rate=0.1 --metric t_0_50 --jobs 1
check "... with the reason" grep -q "^cvtbench: --vary rate: rate does not apply with ratio_law = forces" "$TMP/err"
check "... before any point ran" test ! -s "$TMP/out"
