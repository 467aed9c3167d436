# cvtbench run --chart: the workbench's chart renderer as text after a run.
. tests/shell/lib.sh

expect_status "two text charts" 0 $CVTBENCH run --chart v_kmh,twist --size 60x10
cp "$TMP/out" "$TMP/charts"
check "one chart per channel, 10 rows each" test "$(wc -l < "$TMP/charts")" -eq 20
check "the first chart's title and unit" test "$(sed -n 1p "$TMP/charts")" = "v_kmh (km/h)"
check "the second chart starts at row 11" test "$(sed -n 11p "$TMP/charts")" = "twist (rad)"
check "no line wider than 60 columns" awk 'length($0) > 60 { exit 1 }' "$TMP/charts"
# the default run ends near 58 km/h: a tick at 50 with the curve above it
check "velocity above the 50 tick" awk '/^ *50\+/ { found = 1 } !found && NR > 1 && /\*/ { above = 1 } END { exit !(found && above) }' "$TMP/charts"
check "the time axis spans the run" grep -q '20s' "$TMP/charts"
check "no summary unless asked" test -z "$(grep -c = "$TMP/charts" | grep -v '^0$')"
$CVTBENCH run --chart v_kmh,twist --size 60x10 >"$TMP/again"
expect_same "the same chart twice" "$TMP/charts" "$TMP/again"
expect_status "chart with the summary" 0 $CVTBENCH run --summary --chart torque --set t_end=3
expect_text "summary first" "$TMP/out" "peak_torque="
expect_text "then the chart" "$TMP/out" "torque (N*m)"
check "default size: 20 rows" test "$(grep -vc = "$TMP/out")" -eq 20
expect_status "chart of a scenario" 0 $CVTBENCH run scenarios/accel-decel.scn --chart ratio --size 40x8
check "scenario chart: 8 rows" test "$(wc -l < "$TMP/out")" -eq 8

for args in "--chart twst" "--chart t" "--chart v_kmh --size 5x5" "--chart v_kmh --size 80" \
	"--size 80x20" "--chart ," "--chart a,b,c,d,e,f,g,h,i"; do
	# shellcheck disable=SC2086
	$CVTBENCH run $args >"$TMP/out" 2>"$TMP/err"
	st=$?
	if [ $st -eq 2 ] && [ ! -s "$TMP/out" ] && [ -s "$TMP/err" ]; then ok "run: bad chart input '$args' exits 2"; else
		not_ok "run: bad chart input '$args' (exit $st)"; head -3 "$TMP/err" | sed 's/^/#   /'
	fi
done
$CVTBENCH run --chart twst 2>"$TMP/err"
expect_text "unknown chart channel suggests" "$TMP/err" "(did you mean 'twist'?)"
