# cvtbench sweep without --metric reports what `run --summary=all` lists:
# the study's and the analysis keys, and the mechanical CVT's when some
# point has a part of it (a clutch, the forces law, the engine curve,
# belt_check). One header serves every point (and every shard), so a point
# without the parts reads nan in those columns. The values are the run's.
. tests/shell/lib.sh

header() { sed -n '/^[^#]/{p;q}' "$1"; }
keys_of_run() { cut -d= -f1 "$1" | paste -sd,; }
col() { # NAME FILE [ROW]: the named column of a data row (default: the first)
	awk -F, -v name="$1" -v row="${3:-1}" '/^#/ { next }
		!h { for (k = 1; k <= NF; k++) c[$k] = k; h = 1; next }
		++n == row { print $c[name] }' "$2"
}
mech="engage_rpm t_lockup launch_rpm shift_rpm_mean top_speed_kmh t_0_50 t_100m belt_use_max"

# the study: no part of the mechanical CVT, no mechanical column
$CVTBENCH run --summary=all --set t_end=2 >"$TMP/study.sum"
$CVTBENCH sweep --vary ct=5 --set t_end=2 --jobs 1 >"$TMP/study.csv"
check "study: the default columns are run --summary=all's keys" \
	test "$(header "$TMP/study.csv")" = "ct,$(keys_of_run "$TMP/study.sum"),error"
check "study: no mechanical column" test -z "$(header "$TMP/study.csv" | grep -E 'engage_rpm|t_0_50|belt_use_max')"

# the 125 cc preset: the mechanical keys too, in the summary's order
preset="$CVT_TOP/scenarios/vehicles/scooter-125.scn"
$CVTBENCH run "$preset" --summary=all >"$TMP/scooter.sum"
$CVTBENCH sweep "$preset" --vary m_roller=10 --jobs 1 >"$TMP/scooter.csv"
check "scooter-125: the default columns are run --summary=all's keys" \
	test "$(header "$TMP/scooter.csv")" = "m_roller,$(keys_of_run "$TMP/scooter.sum"),error"
for k in $mech; do
	check "scooter-125: $k is a default column, with the run's value ($(col "$k" "$TMP/scooter.csv"))" \
		equal "$(col "$k" "$TMP/scooter.csv")" "$(val "$k" "$TMP/scooter.sum")"
done
check "scooter-125: engage_rpm in 3000-4000 ($(col engage_rpm "$TMP/scooter.csv"))" \
	within "$(col engage_rpm "$TMP/scooter.csv")" 3000 4000
check "scooter-125: t_0_50 in 3-6 s ($(col t_0_50 "$TMP/scooter.csv"))" within "$(col t_0_50 "$TMP/scooter.csv")" 3 6
check "scooter-125: top_speed_kmh in 90-110 ($(col top_speed_kmh "$TMP/scooter.csv"))" \
	within "$(col top_speed_kmh "$TMP/scooter.csv")" 90 110
check "scooter-125: the clutch locks before 50 km/h (t_lockup < t_0_50)" \
	awk -v a="$(col t_lockup "$TMP/scooter.csv")" -v b="$(col t_0_50 "$TMP/scooter.csv")" 'BEGIN { exit !(a > 0 && a < b) }'
check "scooter-125: the shift between engagement and the limiter (shift_rpm_mean $(col shift_rpm_mean "$TMP/scooter.csv"))" \
	within "$(col shift_rpm_mean "$TMP/scooter.csv")" 5500 9500
check "scooter-125: belt_use_max in (0, 1): the belt holds" within "$(col belt_use_max "$TMP/scooter.csv")" 0.01 0.99
check "scooter-125: top speed at least the final speed" \
	awk -v a="$(col top_speed_kmh "$TMP/scooter.csv")" -v b="$(col final_speed_kmh "$TMP/scooter.csv")" 'BEGIN { exit !(a >= b && b > 0) }'

# a swept part: belt_check off for one point, on for the other. The columns
# are the union; the point without the part reads nan, the other the run's
$CVTBENCH sweep --vary belt_check=off,on --set t_end=2 --jobs 1 >"$TMP/mixed.csv"
$CVTBENCH run --set belt_check=on --set t_end=2 --summary=all >"$TMP/on.sum"
check "belt_check=off,on: the mechanical columns are there" \
	test "$(header "$TMP/mixed.csv")" = "belt_check,$(keys_of_run "$TMP/on.sum"),error"
nans=0
for k in $mech; do [ "$(col "$k" "$TMP/mixed.csv" 1)" = nan ] && nans=$((nans + 1)); done
check "belt_check=off: every mechanical column is nan ($nans of 8)" test "$nans" -eq 8
for k in $mech; do
	check "belt_check=on: $k is the run's ($(col "$k" "$TMP/mixed.csv" 2))" \
		equal "$(col "$k" "$TMP/mixed.csv" 2)" "$(val "$k" "$TMP/on.sum")"
done
check "belt_check=on: the study's belt would slip somewhere in the run (belt_use_max > 1)" \
	within "$(col belt_use_max "$TMP/mixed.csv" 2)" 1 100
# the off point's study keys are the same as without the axis
$CVTBENCH run --set t_end=2 --summary >"$TMP/off.sum"
check "belt_check=off: peak_torque is the study's" \
	equal "$(col peak_torque "$TMP/mixed.csv" 1)" "$(val peak_torque "$TMP/off.sum")"

# each shard of that sweep has the whole sweep's header, so --merge joins them
$CVTBENCH sweep --vary belt_check=off,on --set t_end=2 --jobs 1 --shard 1/2 >"$TMP/s1.csv"
$CVTBENCH sweep --vary belt_check=off,on --set t_end=2 --jobs 1 --shard 2/2 >"$TMP/s2.csv"
check "shard 1/2 (belt_check off only) has the mechanical columns" \
	test "$(header "$TMP/s1.csv")" = "point,$(header "$TMP/mixed.csv")"
$CVTBENCH sweep --merge "$TMP/s1.csv" "$TMP/s2.csv" >"$TMP/merged.csv"
expect_same "the shards merge into the whole sweep" "$TMP/mixed.csv" "$TMP/merged.csv"

# --metric still chooses
$CVTBENCH sweep "$preset" --vary m_roller=10 --metric t_0_50 --set t_end=8 --jobs 1 >"$TMP/one.csv"
check "--metric t_0_50 gives that column alone" test "$(header "$TMP/one.csv")" = "m_roller,t_0_50,error"
