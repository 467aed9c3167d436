# log.CH where a channel is named: spectrum --channel log.CH (the measured
# channel resampled, its spectrum) and compare --channel/--vs log.CH.
. tests/shell/lib.sh

sc="$CVT_TOP/scenarios/vehicles/scooter-125.scn"
# a 100 Hz log whose rpm is 5000 + 120 sin(2 pi 4 t) from the log's 2 s
# (its first time: the model's t = 0) to 12 s, every 4th speed cell empty
awk 'BEGIN { print "time,engine rpm,speed"; pi = 3.14159265358979
	for (k = 0; k <= 1000; k++) { t = 2 + k / 100
		printf "%.2f,%.6f,%s\n", t, 5000 + 120 * sin(2 * pi * 4 * (t - 2)), (k % 4 ? 20 : "") } }' >"$TMP/sine.csv"

expect_status "spectrum --channel log.n_p_rpm: exit 0" 0 \
	$CVTBENCH spectrum "$sc" --log "$TMP/sine.csv" --channel log.n_p_rpm --window none --to 10
# 10 s at the log's own 0.01 s: bins 0.1 Hz apart, the sine's amplitude at 4 Hz
peak=$(awk -F, 'NR > 1 && $2 > best { best = $2; at = $1 } END { printf "%s %s", at, best }' "$TMP/out")
check "spectrum log.n_p_rpm: the peak at 4 Hz of amplitude 120 ($peak)" \
	awk -v p="$peak" 'BEGIN { split(p, a, " "); exit !(a[1] > 3.99 && a[1] < 4.01 && a[2] > 119.4 && a[2] < 120.6) }'
check "spectrum log.n_p_rpm: at the log's spacing (bins to 50 Hz)" \
	awk -F, 'END { exit !($1 > 49.9 && $1 <= 50.0001) }' "$TMP/out"
expect_text "spectrum --log: says which offset" "$TMP/err" "offset 2 s (the log's first time)"

# the interval ends where the log does (the model's 10 s), not at t_end
expect_status "spectrum log.CH past the log's end: exit 2" 2 \
	$CVTBENCH spectrum "$sc" --log "$TMP/sine.csv" --channel log.n_p_rpm --to 20
expect_text "spectrum log.CH past the log's end: names the end" "$TMP/err" "after the end of the run (t_end = 10 s)"
expect_status "spectrum log.CH without --log: exit 2" 2 $CVTBENCH spectrum "$sc" --channel log.n_p_rpm
expect_text "spectrum log.CH without --log: says so" "$TMP/err" "a measured channel needs --log FILE"
expect_status "spectrum log.CH the log lacks: exit 2" 2 \
	$CVTBENCH spectrum "$sc" --log "$TMP/sine.csv" --channel log.n_s_rpm
expect_text "spectrum log.CH the log lacks: did you mean" "$TMP/err" "has no channel 'log.n_s_rpm' (did you mean 'log.n_p_rpm'?)"
# a gap wider than the log's spacing: refused at its time, not bridged
awk 'NR != 302' "$TMP/sine.csv" | awk -F, 'NR < 300 || NR > 320 { print; next } { print $1 ",," $3 }' >"$TMP/gap.csv"
expect_status "spectrum log.CH over a gap: exit 2" 2 \
	$CVTBENCH spectrum "$sc" --log "$TMP/gap.csv" --channel log.n_p_rpm --to 10
expect_text "spectrum log.CH over a gap: names the time" "$TMP/err" "has no sample near t = "
# the model's spectrum is unchanged by --log
$CVTBENCH spectrum "$sc" --to 10 >"$TMP/plain.csv" 2>/dev/null
$CVTBENCH spectrum "$sc" --to 10 --log "$TMP/sine.csv" >"$TMP/with.csv" 2>/dev/null
expect_same "spectrum of a model channel: the same with --log" "$TMP/plain.csv" "$TMP/with.csv"

# compare -o --channel log.n_p_rpm: the runs' n_p_rpm lines and the log's points
export CVTBENCH_PLOT_SCRIPT=1
expect_status "compare --channel log.n_p_rpm --vs t: exit 0" 0 \
	$CVTBENCH compare "$sc" --with m_roller=11 --log "$TMP/sine.csv" -o "$TMP/c.png" --channel log.n_p_rpm --vs t
check "compare --channel log.n_p_rpm: two lines and the log's points" \
	sh -c "test \"\$(grep -c 'with lines' '$TMP/err')\" -ge 1 && grep -q 'with points.*log' '$TMP/err'"
expect_text "compare --channel log.n_p_rpm: the y axis is the model's n_p_rpm" "$TMP/err" "n_p_rpm [rpm]"
$CVTBENCH compare "$sc" --with m_roller=11 --log "$TMP/sine.csv" -o "$TMP/c.png" --channel n_p_rpm --vs t >/dev/null 2>"$TMP/plain.gp"
check "compare --channel log.n_p_rpm draws what --channel n_p_rpm does" \
	sh -c "grep -v 'offset\\|log:' '$TMP/err' >'$TMP/a'; grep -v 'offset\\|log:' '$TMP/plain.gp' >'$TMP/b'; test -s '$TMP/a' && cmp -s '$TMP/a' '$TMP/b'"
unset CVTBENCH_PLOT_SCRIPT
expect_status "compare --vs log.n_s_rpm the log lacks: exit 2" 2 \
	$CVTBENCH compare "$sc" --with m_roller=11 --log "$TMP/sine.csv" -o "$TMP/d.png" --vs log.n_s_rpm
expect_text "compare --vs log.CH the log lacks: did you mean" "$TMP/err" "compare: --vs: '$TMP/sine.csv' has no channel 'log.n_s_rpm'"
check "compare refused: nothing written" test ! -e "$TMP/d.png"
expect_status "compare --channel log.CH without --log: exit 2" 2 \
	$CVTBENCH compare "$sc" --with m_roller=11 -o "$TMP/d.png" --channel log.n_p_rpm
expect_text "compare --channel log.CH without --log: says so" "$TMP/err" "a measured channel needs --log FILE"
