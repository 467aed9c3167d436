# cvtbench run / geometry / params from the command line: output format,
# bad input (exit 2, clear message, nothing written), runtime failure.
. tests/shell/lib.sh

# the header and field count come from the channel table (cvtbench params --channels):
# its rows before the mechanical CVT's, which only runs with those parts have (issue 11)
$CVTBENCH params --channels | tail -n +2 | sed '/^throttle /,$d' | cut -d' ' -f1 >"$TMP/study-channels"
want_header=$(paste -sd, "$TMP/study-channels")
nfields=$(wc -l <"$TMP/study-channels")
check "the study's channels are the ones doc/MODEL.md lists" test "$want_header" = \
	"t,ratio,ratio_rate,delta_deg,rp,rs,rp_dot,rs_dot,vax_p,vax_s,n_p_rpm,n_s_rpm,v_kmh,dist,twist,twist_rate,torque,torque_p,torque_e,torque_load,power_e,power_wheel"
$CVTBENCH run --csv "$TMP/run.csv" >/dev/null
check "csv header is exactly the channel table" equal "$(head -1 "$TMP/run.csv")" "$want_header"
check "csv has one row per 0.01 s from 0 to 21 inclusive" test "$(wc -l <"$TMP/run.csv")" -eq 2102
check "csv last row is t=21" test "$(tail -1 "$TMP/run.csv" | cut -d, -f1)" = 21
check "csv rows have one field per channel ($nfields)" awk -F, -v n="$nfields" 'NF != n { bad = 1 } END { exit bad || NR < 2 }' "$TMP/run.csv"

$CVTBENCH run --summary >"$TMP/sum"
keys=$(cut -d= -f1 "$TMP/sum" | head -11 | tr '\n' ' ')
check "summary keys in doc/MODEL.md order" test "$keys" = "peak_torque t_peak_torque peak_twist t_peak_twist final_speed_kmh final_primary_rpm final_torque distance energy_residual steps rhs_evals "
resid=$(val energy_residual "$TMP/sum")
check "default energy residual below 1e-6 ($resid)" nums "$resid" -- awk -v r="$resid" 'BEGIN { exit !(r < 1e-6) }'

# the summary never depends on --every
$CVTBENCH run --summary --csv /dev/null --every 0.05 | head -9 >"$TMP/sum05"
$CVTBENCH run --summary --csv /dev/null --every 0.001 | head -9 >"$TMP/sum001"
expect_same "summary independent of --every" "$TMP/sum05" "$TMP/sum001"

# common sample times agree between --every 0.001 and 0.05
$CVTBENCH run --csv "$TMP/a.csv" --every 0.001
$CVTBENCH run --csv "$TMP/b.csv" --every 0.05
awk -F, 'NR == FNR { if (FNR > 1 && (FNR - 2) % 50 == 0) row[(FNR - 2) / 50] = $0; next }
	FNR > 1 { m++; n = split(row[FNR - 2], a, ","); for (k = 1; k <= NF; k++) {
		d = a[k] - $k; if (d < 0) d = -d; s = ($k < 0 ? -$k : $k); if (d > 1e-9 * (1 + s)) bad++ } }
	END { exit bad > 0 || m == 0 }' "$TMP/a.csv" "$TMP/b.csv"
check "--every 0.001 and 0.05 agree at common times" test $? -eq 0

$CVTBENCH run --set load=rough --csv "$TMP/r1.csv"
$CVTBENCH run --set load=rough --csv "$TMP/r2.csv"
expect_same "same parameters, byte-identical csv" "$TMP/r1.csv" "$TMP/r2.csv"

$CVTBENCH run --csv - --every 1 --set t_end=2 >"$TMP/stdout.csv"
check "csv to stdout" test "$(wc -l <"$TMP/stdout.csv")" -eq 4

# every parameter: default inside its range, and every kind of bad value refused
$CVTBENCH params >"$TMP/params"
# the rows: the table's own (params.c) and the shipped components' (comp_*.c)
nrows=$(cat src/core/params.c src/core/comp_*.c |
	grep -c '^	\(REAL\|WORD\|FIXED_WORD\|CVT_PARAM_REAL_ROW\|CVT_PARAM_REAL_PARTS_ROW\|CVT_PARAM_REAL_FIXED_ROW\|CVT_PARAM_WORD_ROW\|CVT_PARAM_WORD_ALIAS_ROW\|CVT_PARAM_OWN_ROW\)(')
check "params lists every row of the table ($nrows)" test "$(tail -n +2 "$TMP/params" | wc -l)" -eq "$nrows"
# one awk gives each row its two bad numbers (below the minimum, above the
# maximum) or "words": a few processes, not four a row
awk 'NR > 1 {
	if ($4 ~ /^[[(]/) {
		lo = $4; sub(/^[[(]/, "", lo); sub(/,$/, "", lo); hi = $5; sub(/\].*$/, "", hi)
		printf "%s %.10g %.10g\n", $1, lo - (lo + 0 == 0 ? 1 : (lo + 0 < 0 ? -lo : lo)), hi * 2 + 1
	} else print $1, "words"
}' "$TMP/params" | while read -r name below above; do
	case "$below" in
	words)
		expect_status "$name=bogus refused" 2 $CVTBENCH run --set "$name=bogus" --csv "$TMP/never.csv"
		expect_text "$name=bogus message lists words" "$TMP/err" "unknown $name 'bogus' (expected"
		;;
	*)
		for bad in "$below" "$above"; do
			expect_status "$name=$bad refused" 2 $CVTBENCH run --set "$name=$bad" --csv "$TMP/never.csv"
			expect_text "$name=$bad message names range" "$TMP/err" "$name = $bad is out of range: allowed"
		done
		expect_status "$name=nan refused" 2 $CVTBENCH run --set "$name=nan" --csv "$TMP/never.csv"
		expect_text "$name=nan message" "$TMP/err" "invalid value 'nan' for $name: not a finite number"
		expect_status "$name=abc refused" 2 $CVTBENCH run --set "$name=abc" --csv "$TMP/never.csv"
		expect_text "$name=abc message" "$TMP/err" "invalid value 'abc' for $name: not a number"
		;;
	esac
done
check "no csv written by refused runs" test ! -e "$TMP/never.csv"

expect_status "unknown parameter refused" 2 $CVTBENCH run --set rat=0.2
expect_text "unknown parameter suggests" "$TMP/err" "unknown parameter 'rat' (did you mean 'rate'?)"
expect_status "inf refused" 2 $CVTBENCH run --set ct=inf
expect_text "inf message" "$TMP/err" "invalid value 'inf' for ct: not a finite number"
expect_status "cross-parameter constraint" 2 $CVTBENCH run --set ratio_min=0.5 --set ratio_max=0.4
expect_text "cross-parameter message" "$TMP/err" "ratio_min = 0.5 exceeds ratio_max = 0.4"
expect_status "unwritable csv path" 2 $CVTBENCH run --csv "$TMP/missing/dir/out.csv"
expect_text "unwritable path message" "$TMP/err" "cannot write '$TMP/missing/dir/out.csv': No such file or directory"
expect_status "bad --every" 2 $CVTBENCH run --every 0 --csv "$TMP/never.csv"
expect_status "unknown option" 2 $CVTBENCH run --frobnicate
expect_status "unknown command suggests" 2 $CVTBENCH rn
expect_text "unknown command message" "$TMP/err" "unknown command 'rn' (did you mean 'run'?)"
expect_status "write failure is a runtime error" 1 $CVTBENCH run --csv /dev/full
expect_text "write failure names path and reason" "$TMP/err" "cannot write '/dev/full': No space left on device"
check "no temporary files left" test -z "$(ls -A "$TMP" | grep '^\.')"

expect_status "--help" 0 $CVTBENCH --help
expect_text "--help lists run" "$TMP/out" "run"
expect_status "--version" 0 $CVTBENCH --version
expect_text "--version" "$TMP/out" "cvtbench $(cat VERSION)"

# geometry
$CVTBENCH geometry >"$TMP/geo"
check "geometry header" test "$(head -1 "$TMP/geo")" = "ratio,delta_deg,rp,rs,wrap_p_deg,wrap_s_deg,drp_dratio,drs_dratio"
check "geometry default 0.1:1:0.05 has 19 rows" test "$(tail -n +2 "$TMP/geo" | wc -l)" -eq 19
row=$(sed -n 2p "$TMP/geo")
check "geometry i=0.1 reference (delta 17.64 deg, rp 9.26 mm)" awk -F, -v r="$row" 'BEGIN { split(r, a, ","); exit !(a[2] > 17.635 && a[2] < 17.645 && a[3] > 0.009255 && a[3] < 0.009265) }'
check "geometry i=1 rp = rs = 54.97 mm" awk -F, 'END { exit !($3 == $4 && $3 > 0.054965 && $3 < 0.054975) }' "$TMP/geo"
expect_status "geometry bad range" 2 $CVTBENCH geometry --ratio 1:0.1:0.1
expect_status "geometry impossible ratio" 2 $CVTBENCH geometry --ratio 0:1:0.1

# a solver failure: a clear message naming the time and the reason, exit 1,
# no csv (an undamped 160 kHz shaft mode on a tiny vehicle and flywheel
# behind a CVT that loses 99 %: the step budget runs out)
expect_status "solver failure is a runtime error" 1 $CVTBENCH run --set Jv=1e-3 --set kt=1e6 --set ct=0 \
	--set Jf=1e-4 --set eta=0.01 --set t_end=8 --csv "$TMP/stiff.csv"
expect_text "solver failure names the time" "$TMP/err" "cvtbench: solver failed at t = "
expect_text "solver failure names the reason" "$TMP/err" "steps to reach t = 8 s (a mode too fast to follow"
# stiff corners run: BDF takes over where the shaft's damping is fast
$CVTBENCH run --set ct=10000 >"$TMP/stiff-sum"
check "a huge damper runs (BDF)" grep -q '^steps=[0-9]\{1,4\}$' "$TMP/stiff-sum"
resid=$(val energy_residual "$TMP/stiff-sum")
check "a huge damper closes the energy balance ($resid)" nums "$resid" -- awk -v r="$resid" 'BEGIN { exit !(r < 1e-6) }'
check "solver failure leaves no csv" test ! -e "$TMP/stiff.csv"
check "solver failure leaves no temporary" test -z "$(ls -A "$TMP" | grep '^\.stiff')"

# t_end off the --every grid: the last row is still the end state
$CVTBENCH run --csv "$TMP/off.csv" --set t_end=1 --every 0.3
check "off-grid t_end: rows 0, 0.3, 0.6, 0.9, 1" test "$(tail -n +2 "$TMP/off.csv" | cut -d, -f1 | tr '\n' ' ')" = "0 0.3 0.6 0.9 1 "
$CVTBENCH run --set t_end=1 --summary >"$TMP/off.sum"
v_col=$(echo "$want_header" | tr , '\n' | grep -nx v_kmh | cut -d: -f1)
check "off-grid last row is the summary's end state" equal "$(tail -1 "$TMP/off.csv" | cut -d, -f"$v_col")" "$(val final_speed_kmh "$TMP/off.sum")"
# --csv - with --summary: the CSV stays parseable, the summary goes to stderr
$CVTBENCH run --csv - --every 10 --summary >"$TMP/mixed.csv" 2>"$TMP/mixed.err"
check "--csv - --summary: stdout is only CSV" awk -F, -v n="$nfields" 'NF != n { bad = 1 } END { exit bad || NR < 2 }' "$TMP/mixed.csv"
check "--csv - --summary: summary on stderr" grep -q '^peak_torque=' "$TMP/mixed.err"

# Issue 23, item 6: --units adds each key's unit to its key=value line (none
# for a dimensionless key or a count); params --metrics says where each key
# applies.
$CVTBENCH run scenarios/vehicles/scooter-125.scn --set t_end=6 >"$TMP/plain" 2>/dev/null
$CVTBENCH run scenarios/vehicles/scooter-125.scn --set t_end=6 --units >"$TMP/units" 2>/dev/null
check "--units: t_0_50 in s" grep -Eq '^t_0_50=[0-9.]+ s$' "$TMP/units"
check "--units: engage_rpm in rpm, peak_torque in N*m" sh -c "grep -Eq '^engage_rpm=[0-9.]+ rpm$' '$TMP/units' && grep -Eq '^peak_torque=[0-9.]+ N\*m$' '$TMP/units'"
check "--units: no unit for a count or a dimensionless key" sh -c "grep -Eq '^steps=[0-9]+$' '$TMP/units' && grep -Eq '^belt_use_max=[0-9.]+$' '$TMP/units'"
check "--units: the values are the plain summary's" equal "$(sed 's/ .*//' "$TMP/units")" "$(cat "$TMP/plain")"
$CVTBENCH run --metric t_ramp_end --units >"$TMP/units2"
check "--units with --metric" grep -Eq '^t_ramp_end=[0-9.]+ s$' "$TMP/units2"
$CVTBENCH params --metrics >"$TMP/metrics"
check "params --metrics has an 'applies to' column" grep -q '^name  *unit  *kind  *applies to  *meaning$' "$TMP/metrics"
check "... launch_rpm applies with the clutch" grep -Eq '^launch_rpm +rpm +mechanical +clutch shoe or primary +time average' "$TMP/metrics"
check "... settle_time to a torque step, not a launch" grep -Eq '^settle_time +s +history +a torque step \(the study\), not a launch' "$TMP/metrics"
check "... every key has one" sh -c "awk 'NR > 1 && NF < 5 { bad = 1 } END { exit bad || NR < 2 }' '$TMP/metrics'"

# params --of PART: the rows one part of the model brings, and no others
$CVTBENCH params --of clutch >"$TMP/of-clutch"
check "params --of clutch: the clutch's rows" sh -c "grep -q '^n_shoes ' '$TMP/of-clutch' && grep -q '^self_energise ' '$TMP/of-clutch'"
check "... and none of the table's own (Jf) or another part's (m_roller)" \
	sh -c "! grep -Eq '^(Jf|m_roller) ' '$TMP/of-clutch'"
check "... with the table's header" test "$(head -n 1 "$TMP/of-clutch" | awk '{ print $1, $2 }')" = "name default"
$CVTBENCH params --of engine-corners >"$TMP/of-engine"
check "params --of engine-corners: a blank written as a hyphen" grep -q '^throttle ' "$TMP/of-engine"
total=$($CVTBENCH params | awk 'NR > 1' | wc -l)
parts=$(for p in clutch forces engine-corners belt-check; do $CVTBENCH params --of $p | awk 'NR > 1'; done | wc -l)
check "the parts' rows are fewer than the whole table's ($parts of $total)" test "$parts" -lt "$total"
$CVTBENCH params --of rollers >"$TMP/of-bad" 2>"$TMP/of-err"
check "params --of an unknown part: exit 2" test $? -eq 2
check "... naming it and the parts that bring parameters" \
	grep -q "params: --of 'rollers': no part of that name brings parameters (the parts that do: .*clutch.*)" "$TMP/of-err"
check "... and nothing on standard output" test ! -s "$TMP/of-bad"
$CVTBENCH params --of clutch --man >/dev/null 2>"$TMP/of-err"
check "params --of with --man: exit 2" test $? -eq 2

# --columns: t and the channels named, the same cells as the full CSV's
# (doc: man cvtbench, run); every bad list refused before the run
"$CVTBENCH" run --csv "$TMP/all.csv" --every 0.5 2>/dev/null
"$CVTBENCH" run --csv "$TMP/cols.csv" --every 0.5 --columns v_kmh,ratio,torque 2>/dev/null
awk -F, 'NR == 1 { for (k = 1; k <= NF; k++) c[$k] = k }
	{ print $c["t"] "," $c["v_kmh"] "," $c["ratio"] "," $c["torque"] }' "$TMP/all.csv" >"$TMP/cut.csv"
check "--columns v_kmh,ratio,torque: those cells of the full CSV, in that order, after t" rows 40 "$TMP/cols.csv"
expect_same "... byte for byte" "$TMP/cut.csv" "$TMP/cols.csv"
for bad in "n_p_rpmm|unknown channel 'n_p_rpmm' (did you mean 'n_p_rpm'?)" \
	"T_clutch|channel 'T_clutch'" "v_kmh,v_kmh|names 'v_kmh' twice" "t,v_kmh|t is always the first column" \
	"v_kmh,|must be CHANNEL[,CHANNEL...]"; do
	expect_status "--columns ${bad%%|*}: refused" 2 "$CVTBENCH" run --csv "$TMP/bad.csv" --columns "${bad%%|*}"
	expect_text "... saying why" "$TMP/err" "${bad#*|}"
	check "... and no CSV" test ! -e "$TMP/bad.csv"
done
expect_status "--columns without --csv: refused" 2 "$CVTBENCH" run --columns v_kmh
expect_text "... saying it goes with --csv" "$TMP/err" "--columns goes with --csv"
