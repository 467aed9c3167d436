# plot --log: the measured points beside the model's lines, in time and
# against --vs; log.CH alone; bad logs write nothing.
. tests/shell/lib.sh

sc="$CVT_TOP/scenarios/vehicles/scooter-125.scn"
"$CVT_TOP/scripts/make-log.sh" --cvtbench "$CVTBENCH" --form racecapture --offset 3 --every 0.1 "$sc" >"$TMP/log.csv"
export CVTBENCH_PLOT_SCRIPT=1

$CVTBENCH plot "$sc" --log "$TMP/log.csv" --channel n_p_rpm --vs v_kmh >"$TMP/shift.gp" 2>"$TMP/err"
check "plot --log --vs v_kmh: a line and the points" \
	sh -c "grep -q \"with lines.*'scooter-125'\" '$TMP/shift.gp' && grep -q \"with points.*'log.n_p_rpm'\" '$TMP/shift.gp'"
# the points: x the log's speed (the half-rate cells in between), y its rpm
rows=$(awk '/^e$/ { block++ } block == 1 && NF == 2 { n++ } END { print n }' "$TMP/shift.gp")
check "plot --log: one point per log row ($rows)" test "$rows" = "$(($(wc -l <"$TMP/log.csv") - 1))"
check "plot --log: the log's speed between its samples, not empty" \
	sh -c "awk '/^e\$/ { block++ } block == 1 && NF == 2 { n++ } block == 1 && NF == 2 && \$1 == \"NaN\" { bad++ } END { exit bad > 1 || n == 0 }' '$TMP/shift.gp'"

$CVTBENCH plot "$sc" --log "$TMP/log.csv" --channel v_kmh >"$TMP/time.gp" 2>/dev/null
# at the model's t = 10 s (the log's 13 s) the point's speed is the model's
check "plot --log in time: the points at the model's times" \
	sh -c "awk '/^e\$/ { block++; next } block == 0 && NF == 2 && \$1 == 10 { m = \$2 } block == 1 && NF == 2 && \$1 > 9.99 && \$1 < 10.01 && \$2 != \"NaN\" { l = \$2 } END { d = m - l; exit !(m > 0 && d < 0.001 && d > -0.001) }' '$TMP/time.gp'"

$CVTBENCH plot "$sc" --log "$TMP/log.csv" --channel log.n_p_rpm >"$TMP/only.gp" 2>/dev/null
check "plot --channel log.n_p_rpm: the points alone" \
	sh -c "! grep -q 'with lines' '$TMP/only.gp' && grep -q 'with points' '$TMP/only.gp'"
check "plot --channel log.n_p_rpm: the axis in rpm" grep -q "log.n_p_rpm (rpm)" "$TMP/only.gp"

unset CVTBENCH_PLOT_SCRIPT
expect_status "plot --channel log.x without --log: exit 2" 2 $CVTBENCH plot "$sc" --channel log.n_p_rpm
expect_text "plot --channel log.x without --log: says so" "$TMP/err" "a measured channel needs --log FILE"
expect_status "plot --channel log.n_s_rpm the log lacks: exit 2" 2 $CVTBENCH plot "$sc" --log "$TMP/log.csv" --channel log.n_s_rpm
expect_text "plot: the log's channels suggested" "$TMP/err" "has no channel 'log.n_s_rpm' (did you mean 'log.n_p_rpm'?)"
printf 'time,rpm\n0,1\n0,x\n' >"$TMP/bad.csv"
expect_status "plot with a bad log: exit 2" 2 $CVTBENCH plot "$sc" --log "$TMP/bad.csv" --channel n_p_rpm -o "$TMP/never.png"
check "plot with a bad log: nothing written" test ! -e "$TMP/never.png"
