# Issue 13, item 11 (the rest): numbers in messages read back as the value
# they show, an overflowing relative value says so, plot says when there is
# nothing to draw (no raw gnuplot errors), reads a CSV with a UTF-8 BOM and
# ends a scenario's curve at t_end, run --csv - --chart keeps the CSV alone
# on standard output, the spectrum page says one minimum, and bytes of a
# scenario that are not UTF-8 are escaped in messages.
. tests/shell/lib.sh

# shortest round-trip numbers against a limit
expect_status "eta just above 1 is refused" 2 $CVTBENCH run --set eta=1.0000000000000002
expect_text "... showing the value that is out of range" "$TMP/err" "eta = 1.0000000000000002 is out of range: allowed [1e-06, 1]"
printf 'at 21.000000000000004 accelerate\n' >"$TMP/t.scn"
expect_status "a time just after t_end is refused" 2 $CVTBENCH check "$TMP/t.scn"
expect_text "... showing both times exactly" "$TMP/err" "time 21.000000000000004 is after the end of the run (t_end = 21 s)"
printf 'window 3600.0000000000005\n' >"$TMP/w.scn"
expect_status "a window just above 3600 is refused" 2 $CVTBENCH check "$TMP/w.scn"
expect_text "... showing the value" "$TMP/err" "window 3600.0000000000005 is out of range: allowed (0, 3600] s"
expect_status "a denormal negative ct is refused" 2 $CVTBENCH run --set ct=-9.999888671826831e-321
expect_text "... as the number it reads as" "$TMP/err" "ct = -1e-320 is out of range"
expect_status "spectrum --to just after t_end" 2 $CVTBENCH spectrum --to 21.0000001
expect_text "... both times exactly" "$TMP/err" "--to '21.0000001' is after the end of the run (t_end = 21 s)"

# overflow of a relative value
printf 'set ct *1e308\nset ct /1e-308\n' >"$TMP/o.scn"
expect_status "ct *1e308 is refused" 2 $CVTBENCH check "$TMP/o.scn"
expect_text "... saying the result overflows" "$TMP/err" "o.scn:1:8: error: ct *1e+308: 5 * 1e+308 overflows"
expect_text "... and for /1e-308" "$TMP/err" "o.scn:2:8: error: ct /1e-308: 5 / 1e-308 overflows"
check "... never 'invalid value 'inf''" sh -c "! grep -q \"'inf'\" '$TMP/err'"

# plot: nothing to draw
if command -v gnuplot >/dev/null 2>&1; then
	printf 't,v_kmh\n' >"$TMP/head.csv"
	printf 't,v_kmh\n0,nan\n1,nan\n' >"$TMP/nan.csv"
	printf 't,v_kmh\n0,1\n1,2\n' >"$TMP/good.csv"
	for f in head nan; do
		expect_status "plot $f.csv: exit 2" 2 $CVTBENCH plot "$TMP/$f.csv" --channel v_kmh
		expect_text "... naming the file, nothing to draw" "$TMP/err" "plot: nothing to draw: '$TMP/$f.csv' has"
		check "... no gnuplot error" sh -c "! grep -q 'gnuplot' '$TMP/err'"
		expect_status "plot $f.csv -o f.svg: exit 2" 2 $CVTBENCH plot "$TMP/$f.csv" --channel v_kmh -o "$TMP/f.svg"
		check "... no figure" test ! -e "$TMP/f.svg"
		expect_status "plot $f.csv good.csv: draws the good one" 0 $CVTBENCH plot "$TMP/$f.csv" "$TMP/good.csv" --channel v_kmh
		expect_text "... saying which curve is left out" "$TMP/err" "'$TMP/$f.csv' has"
		check "... no raw gnuplot warning" sh -c "! grep -q 'Skipping' '$TMP/err'"
	done
	$CVTBENCH plot "$TMP/head.csv" --channel v_kmh 2>"$TMP/err"
	expect_text "the header-only file: no rows" "$TMP/err" "'$TMP/head.csv' has no rows"
	$CVTBENCH plot "$TMP/nan.csv" --channel v_kmh 2>"$TMP/err"
	expect_text "the all-NaN file: no finite value" "$TMP/err" "'$TMP/nan.csv' has no finite value of v_kmh against t"
	printf '\357\273\277t,v_kmh\n0,1\n1,2\n' >"$TMP/bom.csv"
	expect_status "plot reads a CSV with a UTF-8 byte-order mark" 0 $CVTBENCH plot "$TMP/bom.csv" --channel v_kmh
fi
CVTBENCH_PLOT_SCRIPT=1 $CVTBENCH plot --channel v_kmh --set t_end=2.005 >"$TMP/script" 2>"$TMP/err"
check "plot: a curve ends at t_end off the grid (2.005)" test "$(grep -E '^[0-9.e+-]+ [0-9.e+-]+$' "$TMP/script" | tail -1 | cut -d' ' -f1)" = 2.005
CVTBENCH_PLOT_SCRIPT=1 $CVTBENCH plot --channel v_kmh --set t_end=2 >"$TMP/script" 2>"$TMP/err"
check "... and once at t_end on the grid" test "$(grep -Ec '^2 ' "$TMP/script")" -eq 1

# run --csv - --chart: the CSV alone on stdout, the chart on stderr
$CVTBENCH run --csv - --chart v_kmh --set t_end=2 >"$TMP/out" 2>"$TMP/err"
check "run --csv - --chart: exit 0" test $? -eq 0
check "... every stdout line a 22-field CSV row" awk -F, 'NF != 22 { bad = 1 } END { exit bad || NR == 0 }' "$TMP/out"
check "... 202 lines" test "$(wc -l <"$TMP/out")" -eq 202
expect_text "... the chart on stderr" "$TMP/err" "v_kmh"

# the spectrum's minimum, one number in the man page
check "man: the spectrum needs 8 samples (no 'two samples')" sh -c \
	"grep -q 'must hold 8 samples or more' man/cvtbench.1 && ! grep -q 'two samples or more' man/cvtbench.1"
expect_status "spectrum over 7 samples is refused" 2 $CVTBENCH spectrum --from 0 --to 0.006 --every 0.001
expect_text "... saying 8" "$TMP/err" "it needs 8 or more"

# bytes that are not UTF-8, and control characters, are escaped
printf 'set \377\376 1\nacc\303lerate\nset \355\240\200 1\nset \342\202\254 1\n' >"$TMP/u.scn"
expect_status "check a file with bytes that are not UTF-8" 2 $CVTBENCH check "$TMP/u.scn"
expect_text "... escaped" "$TMP/err" "unknown parameter '\\xFF\\xFE'"
expect_text "... a lone lead byte escaped" "$TMP/err" "unknown command 'acc\\xC3lerate'"
expect_text "... a surrogate escaped" "$TMP/err" "'\\xED\\xA0\\x80'"
expect_text "... valid UTF-8 kept" "$TMP/err" "unknown parameter '€'"
check "... every message line is valid UTF-8" sh -c "test -s '$TMP/err' && ! LC_ALL=C.UTF-8 grep -naxv '.*' '$TMP/err'"
