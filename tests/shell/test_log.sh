# run --log: a log made from the model itself scores at the rounding level
# in every form; noise of known sigma comes back as its sigma; lighter
# rollers give the bias a direct difference of the two shift curves gives;
# bad logs are exit 2 with nothing written (doc/MODEL.md "Scoring against
# a measured log").
. tests/shell/lib.sh

mklog() { "$CVT_TOP/scripts/make-log.sh" --cvtbench "$CVTBENCH" "$@"; }

sc="$CVT_TOP/scenarios/vehicles/scooter-125.scn"

# every form, with a time offset: units converted, headers renamed and
# quoted, RaceCapture's header with speed at half the rate, BOM, CRLF
for form in plain units semicolon tab racecapture; do
	mklog --form "$form" --offset 12.25 "$sc" >"$TMP/$form.csv"
	$CVTBENCH run "$sc" --log "$TMP/$form.csv" --metric steps >"$TMP/$form.out" 2>"$TMP/$form.err"
	check "$form: offset 12.25 s said" grep -q "offset 12.25 s (the log's first time)" "$TMP/$form.err"
	check "$form: log_rms_n_p_rpm at the rounding level ($(val log_rms_n_p_rpm "$TMP/$form.out"))" \
		within "$(val log_rms_n_p_rpm "$TMP/$form.out")" 0 0.002
	check "$form: log_max_n_p_rpm small ($(val log_max_n_p_rpm "$TMP/$form.out"))" \
		within "$(val log_max_n_p_rpm "$TMP/$form.out")" 0 0.02
	check "$form: log_rms_v_kmh at the rounding level ($(val log_rms_v_kmh "$TMP/$form.out"))" \
		within "$(val log_rms_v_kmh "$TMP/$form.out")" 0 1e-5
	check "$form: log_shift_rms_rpm at the rounding level ($(val log_shift_rms_rpm "$TMP/$form.out"))" \
		within "$(val log_shift_rms_rpm "$TMP/$form.out")" 0 0.01
	check "$form: the shift curve spans the locked launch ($(val log_shift_from_kmh "$TMP/$form.out")-$(val log_shift_to_kmh "$TMP/$form.out") km/h)" \
		sh -c "$(printf 'awk -v a=%s -v b=%s "BEGIN { exit !(a > 5 && a < 40 && b > 90) }"' \
			"$(val log_shift_from_kmh "$TMP/$form.out")" "$(val log_shift_to_kmh "$TMP/$form.out")")"
done
check "racecapture: the TPS column in % is the throttle" grep -q "'TPS' -> log.throttle (% converted)" "$TMP/racecapture.err"
check "racecapture: log_rms_throttle 0" test "$(val log_rms_throttle "$TMP/racecapture.out")" = 0
check "units: the mph column converted" grep -q "'GPS Speed \[mph\]' -> log.v_kmh (mph converted)" "$TMP/units.err"

# --log-offset and --align launch find the same alignment
$CVTBENCH run "$sc" --log "$TMP/plain.csv" --log-offset 12.25 --metric steps >"$TMP/off.out" 2>"$TMP/off.err"
expect_same "--log-offset 12.25 gives the default's scores" "$TMP/off.out" "$TMP/plain.out"
$CVTBENCH run "$sc" --log "$TMP/plain.csv" --align launch --metric steps >"$TMP/al.out" 2>"$TMP/al.err"
off=$(sed -n 's/.*offset \([^ ]*\) s (--align launch.*/\1/p' "$TMP/al.err")
check "--align launch finds the offset within 1 ms ($off)" within "$off" 12.249 12.251

# Gaussian rpm noise of sigma: the rms comes back within 10 %
mklog --noise-rpm 50 --seed 7 "$sc" >"$TMP/noisy.csv"
$CVTBENCH run "$sc" --log "$TMP/noisy.csv" --metric steps >"$TMP/noisy.out" 2>/dev/null
check "rpm noise 50: log_rms_n_p_rpm within 10 % ($(val log_rms_n_p_rpm "$TMP/noisy.out"))" \
	rel_close "$(val log_rms_n_p_rpm "$TMP/noisy.out")" 50 0.1
check "rpm noise 50: log_shift_rms_rpm within 10 % ($(val log_shift_rms_rpm "$TMP/noisy.out"))" \
	rel_close "$(val log_shift_rms_rpm "$TMP/noisy.out")" 50 0.1
check "rpm noise 50: log_rms_v_kmh still at the rounding level" within "$(val log_rms_v_kmh "$TMP/noisy.out")" 0 1e-5

# speed noise sigma_v too: the shift curve's rms against
# sqrt(sigma^2 + <(dn/dv)^2> sigma_v^2), dn/dv from the model's own curve
mklog --noise-rpm 30 --noise-kmh 0.5 --seed 11 "$sc" >"$TMP/noisy2.csv"
$CVTBENCH run "$sc" --log "$TMP/noisy2.csv" --metric steps >"$TMP/noisy2.out" 2>/dev/null
$CVTBENCH run "$sc" --csv "$TMP/model.csv" --every 0.01 >/dev/null
want=$(awk -F, -v s=30 -v sv=0.5 'NR == 1 { for (k = 1; k <= NF; k++) c[$k] = k; next }
	{ n[NR] = $c["n_p_rpm"]; v[NR] = $c["v_kmh"]; lk[NR] = $c["clutch_state"] == 2; last = NR }
	END { for (k = 3; k < last; k++) if (lk[k - 1] && lk[k + 1] && v[k + 1] > v[k - 1] + 1e-9) {
		d = (n[k + 1] - n[k - 1]) / (v[k + 1] - v[k - 1]); sum += d * d; m++ }
	      printf "%.6g\n", sqrt(s * s + sum / m * sv * sv) }' "$TMP/model.csv")
check "speed noise 0.5 km/h: log_shift_rms_rpm $(val log_shift_rms_rpm "$TMP/noisy2.out") within 10 % of $want" \
	rel_close "$(val log_shift_rms_rpm "$TMP/noisy2.out")" "$want" 0.1

# lighter rollers shift higher: a negative bias, the size of a direct
# difference of the two runs' shift curves (the scenario's on a 1 ms grid)
mklog --set m_roller=8 "$sc" >"$TMP/light.csv"
$CVTBENCH run "$sc" --log "$TMP/light.csv" --metric steps >"$TMP/light.out" 2>/dev/null
$CVTBENCH run "$sc" --csv "$TMP/fine.csv" --every 0.001 >/dev/null
$CVTBENCH run "$sc" --set m_roller=8 --csv "$TMP/light-model.csv" --every 0.01 >/dev/null
direct=$(awk -F, 'FNR == 1 { file++; for (k = 1; k <= NF; k++) c[$k] = k; next }
	file == 1 { if ($c["clutch_state"] == 2 && (!m || $c["v_kmh"] > cv[m])) { m++; cv[m] = $c["v_kmh"]; cn[m] = $c["n_p_rpm"] } next }
	{ v = $c["v_kmh"]; if (v > vmax) { vmax = v } rows[++r] = v; rn[r] = $c["n_p_rpm"]; rt[r] = $c["t"] }
	END { for (j = 1; j <= r; j++) { v = rows[j]; if (v < cv[1] || v > cv[m]) continue
		lo = 1; hi = m; while (hi - lo > 1) { mid = int((lo + hi) / 2); if (cv[mid] <= v) lo = mid; else hi = mid }
		model = cn[lo] + (v - cv[lo]) / (cv[hi] - cv[lo]) * (cn[hi] - cn[lo]); sum += model - rn[j]; k++ }
	      printf "%.6g\n", sum / k }' "$TMP/fine.csv" "$TMP/light-model.csv")
bias=$(val log_shift_bias_rpm "$TMP/light.out")
check "lighter rollers: log_shift_bias_rpm negative ($bias)" within "$bias" -100000 -1
check "lighter rollers: log_shift_bias_rpm $bias within 2 % of the direct difference $direct" rel_close "$bias" "$direct" 0.02

# run --csv --log: the log's channels on the output grid, empty where the
# log has no sample near (the scenario's run is longer than a cut log)
head -1001 "$TMP/plain.csv" >"$TMP/cut.csv"
$CVTBENCH run "$sc" --log "$TMP/cut.csv" --csv "$TMP/out.csv" --every 0.5 >/dev/null 2>&1
check "--csv --log: header ends with log.n_p_rpm,log.v_kmh" sh -c "head -1 '$TMP/out.csv' | grep -q ',log.n_p_rpm,log.v_kmh\$'"
check "--csv --log: the log's rpm at t = 5 s equals the model's" \
	sh -c "awk -F, 'NR > 1 && \$1 == 5 { f = 1; d = \$11 - \$(NF - 1); exit !(d < 0.01 && d > -0.01) } END { if (!f) exit 1 }' '$TMP/out.csv'"
check "--csv --log: empty cells past the log's end" sh -c "awk -F, 'NR > 1 && \$1 == 20 { f = 1; exit !(\$NF == \"\" && \$(NF - 1) == \"\") } END { if (!f) exit 1 }' '$TMP/out.csv'"

# nan where the log lacks what a key needs: no speed, no shift curve
awk -F, '{ print $1 "," $2 }' "$TMP/plain.csv" >"$TMP/rpm-only.csv"
$CVTBENCH run "$sc" --log "$TMP/rpm-only.csv" --metric steps >"$TMP/rpm-only.out" 2>/dev/null
check "a log without speed: log_shift_bias_rpm nan" test "$(val log_shift_bias_rpm "$TMP/rpm-only.out")" = nan
check "a log without speed: log_rms_n_p_rpm still scored" within "$(val log_rms_n_p_rpm "$TMP/rpm-only.out")" 0 0.002
check "a log without speed: no log_rms_v_kmh key" eval '! has_key log_rms_v_kmh "$TMP/rpm-only.out"'
# a log entirely after the run: every key nan
$CVTBENCH run "$sc" --log "$TMP/plain.csv" --log-offset -100 --metric steps >"$TMP/late.out" 2>/dev/null
check "a log outside the run's time: log_rms_n_p_rpm nan" test "$(val log_rms_n_p_rpm "$TMP/late.out")" = nan

# --chart log.CH: the log's line beside the model's, with a legend entry
$CVTBENCH run "$sc" --log "$TMP/plain.csv" --chart n_p_rpm,log.n_p_rpm --size 60x12 >"$TMP/chart" 2>/dev/null
check "--chart n_p_rpm,log.n_p_rpm: one chart, both in the legend" \
	sh -c "grep -c '^n_p_rpm (rpm)' '$TMP/chart' | grep -qx 1 && grep -q 'log.n_p_rpm' '$TMP/chart'"
$CVTBENCH run "$sc" --log "$TMP/plain.csv" --chart log.v_kmh --size 60x12 >"$TMP/chart2" 2>/dev/null
check "--chart log.v_kmh alone: its own chart" grep -q '^log.v_kmh (km/h)' "$TMP/chart2"
# points, never joined: a log at 2 Hz leaves columns empty between its samples
"$CVT_TOP/scripts/make-log.sh" --cvtbench "$CVTBENCH" --every 0.5 "$sc" >"$TMP/sparse.csv"
$CVTBENCH run "$sc" --log "$TMP/sparse.csv" --chart log.v_kmh --size 120x12 >"$TMP/chart3" 2>/dev/null
cells=$(awk 'NR > 1 && NR < 12 { n += gsub(/\*/, "") } END { print n }' "$TMP/chart3")
check "--chart log.CH: the log's own points (61 at 2 Hz, $cells cells)" within "$cells" 30 70
expect_status "--chart log.x without --log: exit 2" 2 $CVTBENCH run "$sc" --chart log.n_p_rpm
expect_text "--chart log.x without --log: says so" "$TMP/err" "--chart log.n_p_rpm: a measured channel needs --log FILE"
expect_status "--chart log.n_s_rpm the log lacks: exit 2" 2 $CVTBENCH run "$sc" --log "$TMP/plain.csv" --chart log.n_s_rpm
expect_text "--chart log.n_s_rpm the log lacks: says so" "$TMP/err" "has no such channel"

# bad logs: exit 2, the message, nothing run or written
printf 'time,rpm\n0,100\n0.1,abc\n' >"$TMP/bad1.csv"
expect_status "bad cell: exit 2" 2 $CVTBENCH run "$sc" --log "$TMP/bad1.csv" --csv "$TMP/never.csv"
expect_text "bad cell: file:line:col" "$TMP/err" "bad1.csv:3:5: 'abc' in column 'rpm' is not a number"
check "bad cell: no CSV written" test ! -e "$TMP/never.csv"
printf 'time,rpm\n0,100\n0.2,100\n0.1,100\n' >"$TMP/bad2.csv"
expect_status "time backwards: exit 2" 2 $CVTBENCH run "$sc" --log "$TMP/bad2.csv"
expect_text "time backwards: names its line" "$TMP/err" "bad2.csv:4:1: time 0.1 s goes backwards (line 3 has 0.2 s)"
check "time backwards: no summary printed" test ! -s "$TMP/out"
printf 'time,engine_rpm,speed\n0,100,1\n' >"$TMP/cols.csv"
expect_status "unknown column: exit 2" 2 $CVTBENCH run "$sc" --log "$TMP/cols.csv" --map v_kmh=gps
expect_text "unknown column lists the columns" "$TMP/err" "has no column 'gps' (it has: time, engine_rpm, speed)"
expect_status "unknown channel: exit 2" 2 $CVTBENCH run "$sc" --log "$TMP/cols.csv" --map v_kmhh=speed
expect_text "unknown channel: did you mean" "$TMP/err" "--map: unknown channel 'v_kmhh' (did you mean 'v_kmh'?)"
printf 'time,rpm\n' >"$TMP/empty.csv"
expect_status "no rows: exit 2" 2 $CVTBENCH run "$sc" --log "$TMP/empty.csv"
expect_text "no rows: says so" "$TMP/err" "no usable rows"
expect_status "--map without --log: exit 2" 2 $CVTBENCH run "$sc" --map v_kmh=speed
expect_text "--map without --log: says so" "$TMP/err" "--map goes with --log"
expect_status "missing log: exit 2" 2 $CVTBENCH run "$sc" --log "$TMP/none.csv"
expect_text "missing log: cannot open" "$TMP/err" "cannot open '$TMP/none.csv'"
