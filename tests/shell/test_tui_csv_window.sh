# `csv FILE` after a long `window` (issue 24 item 10): the history kept is
# thinned to fit its ring, from its start, evenly; the file is what the
# charts draw, each row the one `run --csv` writes at that time, and the
# message says it is thinned and why.
. tests/shell/lib.sh

# in the temp folder: short file names keep the message on the screen's line
tui() { (cd "$TMP" && "$CVTBENCH" tui --headless --size 160x32 "$@"); }
$CVTBENCH run --set t_end=12 --every 0.01 --csv "$TMP/run.csv" >/dev/null 2>&1

for w in 3600 100 60; do
	tui --keys "<Wait:2>:window $w<Enter><Wait:8>:csv w$w.csv<Enter>" --dump "$TMP/d$w" 2>/dev/null
	# every: the thinning factor ceil(w / 40.32) samples of 0.01 s
	every=$(awk -v w="$w" 'BEGIN { k = int(w / 40.32); if (k * 40.32 < w) k++; printf "%.10g", k * 0.01 }')
	check "window $w: the file starts at the run's start (t = 0)" \
		test "$(sed -n 2p "$TMP/w$w.csv" | cut -d, -f1)" = 0
	check "window $w: rows every $every s, none missing" \
		awk -F, -v e="$every" 'NR > 2 { d = $1 - p - e; if (d > 1e-9 || d < -1e-9) bad++ } NR > 1 { p = $1; n++ }
			END { exit !(n >= 9 && !bad) }' "$TMP/w$w.csv"
	check "window $w: each row is run --csv's at its time" \
		awk -F, 'NR == FNR { if (FNR > 1) a[sprintf("%.2f", $1)] = $0; next }
			FNR > 1 { n++; if (a[sprintf("%.2f", $1)] != $0) bad++ } END { exit !(n > 0 && !bad) }' "$TMP/run.csv" "$TMP/w$w.csv"
	expect_text "window $w: the message says thinned and why" "$TMP/d$w" \
		"samples every $every s, t = 0 to"
	expect_text "window $w: ... for the window, full to 40.32 s" "$TMP/d$w" "thinned for the $w s window, full to 40.32 s)"
done
# a window the ring holds: every sample, and no word of thinning
tui --keys "<Wait:2>:window 30<Enter><Wait:8>:csv w30.csv<Enter>" --dump "$TMP/d30" 2>/dev/null
check "window 30: every 0.01 s sample of the window from 0" \
	awk -F, 'NR == 2 && $1 != 0 { bad++ } NR > 2 { d = $1 - p - 0.01; if (d > 1e-9 || d < -1e-9) bad++ } NR > 1 { p = $1; n++ }
		END { exit !(n >= 999 && !bad) }' "$TMP/w30.csv"
check "window 30: no word of thinning" sh -c "! grep -q thinned '$TMP/d30'"
# raised twice (60 -> 3600: factor 2 -> 90), still from the start, evenly
tui --keys "<Wait:2>:window 60<Enter><Wait:3>:window 3600<Enter><Wait:5>:csv w2.csv<Enter>" --dump "$TMP/d2" 2>/dev/null
check "window 60 then 3600: from t = 0, every 0.9 s" \
	awk -F, 'NR == 2 && $1 != 0 { bad++ } NR > 2 { d = $1 - p - 0.9; if (d > 1e-9 || d < -1e-9) bad++ } NR > 1 { p = $1; n++ }
		END { exit bad > 0 || n < 2 }' "$TMP/w2.csv"
