# compare: setups side by side; its numbers are the separate runs'
# summaries exactly, --with's relative values those of --set, bad input
# writes nothing.
. tests/shell/lib.sh

sc="$CVT_TOP/scenarios/vehicles/scooter-125.scn"
moped="$CVT_TOP/scenarios/vehicles/moped-50.scn"
col() { awk -F, -v c="$1" 'NR > 1 { print $1 "=" $c }' "$2"; }

# two scenarios: each column is that scenario's `run` summary
$CVTBENCH compare "$sc" "$moped" --csv "$TMP/two.csv" >"$TMP/two.txt"
$CVTBENCH run "$sc" >"$TMP/run-sc"
$CVTBENCH run "$moped" >"$TMP/run-moped"
col 3 "$TMP/two.csv" >"$TMP/c1"
col 4 "$TMP/two.csv" >"$TMP/c2"
expect_same "compare: the first column is run's summary exactly" "$TMP/c1" "$TMP/run-sc"
expect_same "compare: the second column is run's summary exactly" "$TMP/c2" "$TMP/run-moped"
check "compare --csv: header key,unit,scooter-125,moped-50,moped-50 diff,moped-50 %" \
	sh -c "head -1 '$TMP/two.csv' | grep -qx 'key,unit,scooter-125,moped-50,moped-50 diff,moped-50 %'"
check "compare: the table has a row per key with its unit" grep -q '^t_0_50  *s  ' "$TMP/two.txt"
check "compare: the difference is second minus first" \
	awk -F, '$1 == "distance" { f = 1; d = $4 - $3; e = $5 - d; if (e < 0) e = -e; exit !(d != 0 && e <= 1e-5 * (d < 0 ? -d : d)) } END { if (!f) exit 1 }' "$TMP/two.csv"
pct=$(awk -F, '$1 == "distance" { printf "%.3g", 100 * ($4 - $3) / ($3 < 0 ? -$3 : $3) }' "$TMP/two.csv")
check "compare: the % is of the first ($pct)" sh -c "awk -F, '\$1 == \"distance\" { f = 1; exit !(\$6 == \"$pct\") } END { if (!f) exit 1 }' '$TMP/two.csv'"

# variants of one base: --with k_s=*1.1 is --set k_s=16.5 bit for bit
$CVTBENCH compare "$sc" --with 'k_s=*1.1' --with 'm_roller=11,k_s=*1.1' --csv - >"$TMP/with.csv"
$CVTBENCH run "$sc" --set k_s=16.5 >"$TMP/run-ks"
$CVTBENCH run "$sc" --set m_roller=11 --set k_s=16.5 >"$TMP/run-both"
col 4 "$TMP/with.csv" >"$TMP/w1"
col 7 "$TMP/with.csv" >"$TMP/w2"
expect_same "compare --with k_s=*1.1 equals run --set k_s=16.5 bit for bit" "$TMP/w1" "$TMP/run-ks"
expect_same "compare --with m_roller=11,k_s=*1.1 equals run --set m_roller=11 --set k_s=16.5" "$TMP/w2" "$TMP/run-both"
$CVTBENCH compare "$sc" "$sc" --set k_s=16.5 --csv - >"$TMP/set.csv"
col 4 "$TMP/set.csv" >"$TMP/s1"
expect_same "compare --set k_s=16.5 equals --with k_s=*1.1" "$TMP/s1" "$TMP/w1"
check "compare --csv -: the table is not printed" sh -c "! grep -q '^key  ' '$TMP/with.csv'"

# --metric: those keys, in order
$CVTBENCH compare "$sc" --with m_roller=8 --metric t_0_50,shift_rpm_mean --csv - >"$TMP/m.csv"
check "compare --metric: two rows" test "$(awk 'END { print NR }' "$TMP/m.csv")" = 3
check "compare --metric: lighter rollers shift higher" \
	sh -c "awk -F, '\$1 == \"shift_rpm_mean\" { f = 1; exit !(\$5 ~ /^[-+]?[0-9.]/ && \$5 > 0) } END { if (!f) exit 1 }' '$TMP/m.csv'"

# the overlay: shift curves (or --channel --vs) through the plot module
if command -v gnuplot >/dev/null 2>&1; then
	$CVTBENCH compare "$sc" --with m_roller=8 -o "$TMP/cmp.svg" >/dev/null
	check "compare -o FILE.svg writes an SVG" grep -q '</svg>' "$TMP/cmp.svg"
	check "compare -o: a curve per run" sh -c "grep -c 'm_roller=8' '$TMP/cmp.svg' | grep -qv '^0$'"
fi
CVTBENCH_PLOT_SCRIPT=1 $CVTBENCH compare "$sc" --with m_roller=8 -o "$TMP/x.svg" --channel ratio --vs t \
	>/dev/null 2>"$TMP/script"
check "compare --channel ratio --vs t: the axes" sh -c "grep -q \"ratio \\[-\\]\" '$TMP/script' && grep -q \"t \\[s\\]\" '$TMP/script'"

# --log: each setup scored against the log, as run --log scores it; the
# setup that made the log scores at the noise
"$CVT_TOP/scripts/make-log.sh" --cvtbench "$CVTBENCH" --set m_roller=8 --noise-rpm 40 --seed 5 "$sc" >"$TMP/log8.csv"
$CVTBENCH compare "$sc" --with m_roller=8 --log "$TMP/log8.csv" --metric t_0_50 --csv - >"$TMP/log.csv" 2>/dev/null
$CVTBENCH run "$sc" --set m_roller=8 --log "$TMP/log8.csv" --metric t_0_50 >"$TMP/run8" 2>/dev/null
col 4 "$TMP/log.csv" >"$TMP/l8"
expect_same "compare --log: the --with column is run --log's, log keys included" "$TMP/l8" "$TMP/run8"
check "compare --log: the setup that made the log scores at its noise" \
	awk -F, '$1 == "log_rms_n_p_rpm" { f = 1; exit !($4 > 36 && $4 < 44 && $3 > 400) } END { if (!f) exit 1 }' "$TMP/log.csv"

CVTBENCH_PLOT_SCRIPT=1 $CVTBENCH compare "$sc" --with m_roller=8 --log "$TMP/log8.csv" -o "$TMP/x.svg" \
	>/dev/null 2>"$TMP/script-log"
check "compare -o --log: the log's points beside the lines" grep -q "with points.*'log'" "$TMP/script-log"

# bad input: exit 2, nothing written
expect_status "compare with one run: exit 2" 2 $CVTBENCH compare "$sc" --csv "$TMP/never.csv"
expect_text "compare with one run: says so" "$TMP/err" "compare: two runs at least"
expect_status "compare --with a bad value: exit 2" 2 $CVTBENCH compare "$sc" --with 'k_s=*-1' --csv "$TMP/never.csv"
expect_text "compare --with a bad value: the range message" "$TMP/err" "--set k_s=*-1: k_s = -15 is out of range"
expect_status "compare --with an unknown name: exit 2" 2 $CVTBENCH compare "$sc" --with m_rollr=8
expect_text "compare --with an unknown name: did you mean" "$TMP/err" "(did you mean 'm_roller'?)"
expect_status "compare -o x.pdf: exit 2" 2 $CVTBENCH compare "$sc" --with m_roller=8 -o "$TMP/x.pdf" --csv "$TMP/never.csv"
expect_status "compare --channel twst: exit 2" 2 $CVTBENCH compare "$sc" --with m_roller=8 -o "$TMP/x.svg" --channel twst
expect_text "compare --channel twst: did you mean" "$TMP/err" "unknown channel 'twst' (did you mean 'twist'?)"
expect_status "compare --metric bad: exit 2" 2 $CVTBENCH compare "$sc" --with m_roller=8 --metric t_0_5
check "compare: nothing written on bad input" test ! -e "$TMP/never.csv"
