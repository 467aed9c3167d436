# sweep --units (issue 23): each metric column's header with its unit from
# the summary's key table (params --metrics), the rows unchanged, the axes'
# columns bare; shards made with it merge, a mix is refused by name.
. tests/shell/lib.sh

B=$CVTBENCH
args="--vary ct=5,10,20 --metric peak_twist,t_peak_twist,energy_residual,steps,final_speed_kmh --set t_end=2 --jobs 1"
# shellcheck disable=SC2086
$B sweep $args >"$TMP/plain.csv"
# shellcheck disable=SC2086
expect_status "sweep --units runs" 0 $B sweep $args --units
cp "$TMP/out" "$TMP/units.csv"
check "without --units the header is the keys' names" \
	test "$(head -1 "$TMP/plain.csv")" = "ct,peak_twist,t_peak_twist,energy_residual,steps,final_speed_kmh,error"
# the units as params --metrics has them ("-": none)
want=ct
for k in peak_twist t_peak_twist energy_residual steps final_speed_kmh; do
	u=$($B params --metrics | awk -v k="$k" '$1 == k { print $2 }')
	if [ "$u" = - ]; then want="$want,$k"; else want="$want,$k [$u]"; fi
done
check "with --units each metric's header has its unit ($want)" test "$(head -1 "$TMP/units.csv")" = "$want,error"
check "... a time in s, a twist in rad, a speed in km/h" \
	sh -c "head -1 '$TMP/units.csv' | grep -qF 'peak_twist [rad],t_peak_twist [s],energy_residual,steps,final_speed_kmh [km/h]'"
tail -n +2 "$TMP/plain.csv" >"$TMP/plain.rows"
tail -n +2 "$TMP/units.csv" >"$TMP/units.rows"
expect_same "... and the rows are those without it" "$TMP/plain.rows" "$TMP/units.rows"

# shards with --units merge into what one process prints with it
for k in 1 2; do
	# shellcheck disable=SC2086
	$B sweep $args --units --shard $k/2 >"$TMP/u$k.csv"
	# shellcheck disable=SC2086
	$B sweep $args --shard $k/2 >"$TMP/p$k.csv"
done
expect_status "sweep --merge of --units shards: exit 0" 0 $B sweep --merge "$TMP/u1.csv" "$TMP/u2.csv"
expect_same "... the whole --units sweep, byte for byte" "$TMP/units.csv" "$TMP/out"
expect_status "a mix of shards with and without --units: exit 2" 2 $B sweep --merge "$TMP/u1.csv" "$TMP/p2.csv"
expect_text "... saying which has units" "$TMP/err" "p2.csv':4: its columns have no units and those of"
expect_text "... and what to do" "$TMP/err" "run every part with --units or every part without"
check "... nothing printed" test ! -s "$TMP/out"
expect_status "the other way round: exit 2" 2 $B sweep --merge "$TMP/p1.csv" "$TMP/u2.csv"
expect_text "... saying so" "$TMP/err" "u2.csv':4: its columns have units and those of"

# plot finds a --units column by its key's name: the same figure
mkdir -p "$TMP/a" "$TMP/b"
cp "$TMP/plain.csv" "$TMP/a/s.csv"
cp "$TMP/units.csv" "$TMP/b/s.csv"
(cd "$TMP/a" && CVTBENCH_PLOT_SCRIPT=1 $B plot s.csv --channel t_peak_twist --vs ct >../a.gp 2>&1)
(cd "$TMP/b" && CVTBENCH_PLOT_SCRIPT=1 $B plot s.csv --channel t_peak_twist --vs ct >../b.gp 2>&1)
check "plot draws a --units sweep's t_peak_twist by its name (3 points)" \
	test "$(sed -n '/^plot /,$p' "$TMP/b.gp" | grep -c '^[0-9]')" -eq 3
expect_same "... the same figure as from the sweep without --units" "$TMP/a.gp" "$TMP/b.gp"
