# The workbench's `logfile FILE offset T|align launch`: the command line's
# --log-offset and --align, the same points drawn, the same offset found.
. tests/shell/lib.sh

# wide enough that the log's message takes one line, as the command line's
# (a two-line message takes a row from the charts)
tui() { "$CVTBENCH" tui --headless --size 320x32 "$@"; }
sc="$CVT_TOP/scenarios/vehicles/scooter-125.scn"
# the scooter's own run, logged from 2 s on a clock that starts at 0, with
# 2 s of standstill before it (the launch at the model's own launch + 2 s)
$CVTBENCH run "$sc" --every 0.01 --csv - 2>/dev/null |
	awk -F, 'NR == 1 { for (k = 1; k <= NF; k++) c[$k] = k; print "time,engine rpm,speed"
		for (k = 0; k < 40; k++) printf "%.4f,1800,0\n", k * 0.05; next }
	{ printf "%.4f,%.6f,%.6f\n", $c["t"] + 2, $c["n_p_rpm"], $c["v_kmh"] }' >"$TMP/m.csv"

# offset T: the screen `tui --log F --log-offset T` draws (the message aside)
tui "$sc" --keys "<Wait:3>:logfile $TMP/m.csv offset 2<Enter>" --dump "$TMP/a" 2>/dev/null
tui "$sc" --log "$TMP/m.csv" --log-offset 2 --keys '<Wait:3>' --dump "$TMP/b" 2>/dev/null
sed 31d "$TMP/a" >"$TMP/a.rest"; sed 31d "$TMP/b" >"$TMP/b.rest"
expect_same "logfile F offset 2: the points --log-offset 2 draws" "$TMP/a.rest" "$TMP/b.rest"
expect_text "logfile F offset 2: says the offset" "$TMP/a" "rows, offset 2 s (as given)"
check "logfile F offset 2: points drawn" test "$(grep -o '•' "$TMP/a" | wc -l)" -ge 10
tui "$sc" --keys "<Wait:3>:logfile $TMP/m.csv<Enter>" --dump "$TMP/z" 2>/dev/null
check "logfile F (the first time) differs from offset 2" sh -c "test -s '$TMP/z' && test -s '$TMP/a' && ! cmp -s '$TMP/z' '$TMP/a'"

# align launch: the speed leaves 0.5 km/h 2 s later in the log than in the model
tui "$sc" --keys "<Wait:3>:logfile $TMP/m.csv align launch<Enter>" --dump "$TMP/c" 2>/dev/null
off=$(sed -n 31p "$TMP/c" | sed -n 's/.*rows, offset \([^ ]*\) s (--align launch: speed.*/\1/p')
check "logfile F align launch: the offset is the 2 s put in ($off)" \
	awk -v o="$off" 'BEGIN { d = o - 2; exit !(o != "" && d < 1e-3 && d > -1e-3) }'
tui "$sc" --log "$TMP/m.csv" --align launch --keys '<Wait:3>' --dump "$TMP/d" 2>"$TMP/d.err"
sed 31d "$TMP/c" >"$TMP/c.rest"; sed 31d "$TMP/d" >"$TMP/d.rest"
expect_same "logfile F align launch: the screen of tui --align launch" "$TMP/c.rest" "$TMP/d.rest"
expect_text "logfile F align launch: the offset --align launch found" "$TMP/d.err" "offset $off s (--align launch"
# the light run is the workbench's start: --set moves the model's launch
tui "$sc" --set m_roller=20 --keys "<Wait:3>:logfile $TMP/m.csv align launch<Enter>" --dump "$TMP/e" 2>/dev/null
off20=$(sed -n 31p "$TMP/e" | sed -n 's/.*rows, offset \([^ ]*\) s (--align.*/\1/p')
tui "$sc" --set m_roller=20 --log "$TMP/m.csv" --align launch --dump "$TMP/f" 2>"$TMP/f.err"
expect_text "logfile align launch under --set: tui --align launch's offset ($off20)" "$TMP/f.err" "offset $off20 s (--align launch"

# bad forms: refused at their column, nothing loaded
for bad in "offset|'offset' needs a time in s" "offset x|offset 'x' is not a number of seconds" \
	"align|'align' needs 'launch' after it" "align lunch|align 'lunch': the only value is 'launch'" \
	"shift 2|'shift': after the file comes 'offset T' or 'align launch'" "offset 2 3|unexpected argument '3'"; do
	words=${bad%%|*} want=${bad#*|}
	tui "$sc" --keys "<Wait:1>:logfile $TMP/m.csv $words<Enter>" --dump "$TMP/bad" 2>/dev/null
	expect_text "logfile F $words: refused ($want)" "$TMP/bad" "$want"
	check "logfile F $words: nothing drawn" test "$(grep -c '•' "$TMP/bad")" -eq 0
done
# a log with no launch: align says so and keeps what was loaded
printf 'time,speed\n0,0\n1,0\n2,0\n' >"$TMP/still.csv"
tui "$sc" --keys "<Wait:1>:logfile $TMP/still.csv align launch<Enter>" --dump "$TMP/still" 2>/dev/null
expect_text "logfile align launch without a launch: says so" "$TMP/still" "has no launch"
