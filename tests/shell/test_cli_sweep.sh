# cvtbench sweep: the study's example, identical rows for any --jobs, rows
# equal to `run --summary` of each point, shards, failing points, bad input.
. tests/shell/lib.sh

# The study's damping figure: 4 x 45 points.
expect_status "example sweep runs" 0 $CVTBENCH sweep --vary ct=5,10,15,20 \
	--vary rate=0.06:0.5:0.01 --metric peak_twist --set t_end=6
cp "$TMP/out" "$TMP/example.csv"
check "example sweep has a header and 180 rows" \
	test "$(head -n 1 "$TMP/example.csv"),$(wc -l < "$TMP/example.csv")" = "ct,rate,peak_twist,error,181"
check "example rows in point order (ct outer, rate inner)" \
	test "$(sed -n '2p;3p;47p;181p' "$TMP/example.csv" | cut -d, -f1,2 | tr '\n' ' ')" = "5,0.06 5,0.07 10,0.06 20,0.5 "
# more damping, smaller peak twist at every rate (the figure's message)
check "peak twist falls with damping at each rate" awk -F, '
	NR > 1 { v[$1, $2] = $3; rates[$2] = 1 }
	END { for (r in rates) { n++; if (!(v[5, r] > v[10, r] && v[10, r] > v[15, r] && v[15, r] > v[20, r])) exit 1 }
		exit !n }
	' "$TMP/example.csv"

# Same rows for 1, 2 and 4 jobs, with every metric (the spectral ones too).
small="--vary ct=5,20 --vary rate=0.1:0.5:0.2 --set t_end=2"
$CVTBENCH sweep $small --jobs 1 >"$TMP/j1.csv" 2>"$TMP/err"; s1=$?
$CVTBENCH sweep $small --jobs 2 >"$TMP/j2.csv" 2>>"$TMP/err"; s2=$?
$CVTBENCH sweep $small --jobs 4 >"$TMP/j4.csv" 2>>"$TMP/err"; s4=$?
check "jobs 1, 2, 4 all succeed" test "$s1$s2$s4" = "000"
expect_same "jobs 2 gives the rows of jobs 1" "$TMP/j1.csv" "$TMP/j2.csv"
expect_same "jobs 4 gives the rows of jobs 1" "$TMP/j1.csv" "$TMP/j4.csv"
check "default metrics are the summary keys in order" \
	test "$(head -n 1 "$TMP/j1.csv")" = "ct,rate,$($CVTBENCH run --set t_end=0.1 --summary=all | cut -d= -f1 | paste -sd,),error"

# Each row equals `cvtbench run --summary` of that point.
: >"$TMP/expect.csv"
head -n 1 "$TMP/j1.csv" >"$TMP/expect.csv"
for ct in 5 20; do
	for rate in 0.1 0.3 0.5; do
		vals=$($CVTBENCH run --set t_end=2 --set ct=$ct --set rate=$rate --summary=all | cut -d= -f2 | paste -sd,)
		echo "$ct,$rate,$vals," >>"$TMP/expect.csv"
	done
done
expect_same "sweep rows equal run --summary per point" "$TMP/expect.csv" "$TMP/j1.csv"

# Shards: interleaved slices; together exactly the whole.
for k in 1 2 3; do
	$CVTBENCH sweep --vary ct=5,10,15,20 --vary rate=0.1:0.5:0.1 --metric peak_twist \
		--set t_end=1 --shard $k/3 >"$TMP/shard$k.csv"
done
$CVTBENCH sweep --vary ct=5,10,15,20 --vary rate=0.1:0.5:0.1 --metric peak_twist --set t_end=1 >"$TMP/whole.csv"
tail -q -n +6 "$TMP/shard1.csv" "$TMP/shard2.csv" "$TMP/shard3.csv" | cut -d, -f2- | sort >"$TMP/shards.sorted"
tail -n +2 "$TMP/whole.csv" | sort >"$TMP/whole.sorted"
expect_same "shards 1/3 2/3 3/3 together are the whole sweep" "$TMP/whole.sorted" "$TMP/shards.sorted"
check "shard 2/3 holds points 1, 4, 7, ... in order" \
	test "$(tail -n +6 "$TMP/shard2.csv" | cut -d, -f1-3 | head -n 3 | tr '\n' ' ')" = "1,5,0.2 4,5,0.5 7,10,0.3 "
# (each shard: its '# cvtbench sweep shard K/N', '# case' and two '# vary'
# lines, the header, the rows)
check "shard sizes 7 7 6" test "$(wc -l < "$TMP/shard1.csv")$(wc -l < "$TMP/shard2.csv")$(wc -l < "$TMP/shard3.csv")" = "121211"

# A failing point gets an error row; the others run; exit 1.
expect_status "a failing point makes exit 1" 1 $CVTBENCH sweep --set ratio0=0.8 --set t_end=1 \
	--vary ratio_max=0.5,1 --metric peak_twist --jobs 2
check "the failing point's row has an error and no metric" \
	grep -q "^0.5,,.*ratio0" "$TMP/out"
check "the next point ran" grep -q "^1,[0-9.]*,$" "$TMP/out"
expect_text "stderr says points failed" "$TMP/err" "some points failed"

# A scenario as the base of a sweep: rows equal run SCENARIO --set.
$CVTBENCH sweep scenarios/accel-decel.scn --vary ct=5,20 --metric energy_recovered,t_ramp_end >"$TMP/scn.csv"
$CVTBENCH run scenarios/accel-decel.scn --set ct=20 --summary=all >"$TMP/scn.sum"
er=$(sed -n 's/^energy_recovered=//p' "$TMP/scn.sum")
tr=$(sed -n 's/^t_ramp_end=//p' "$TMP/scn.sum")
check "scenario sweep row equals run SCENARIO --set" test "$(sed -n 3p "$TMP/scn.csv")" = "20,$er,$tr,"

# Word-valued axes.
expect_status "load axis" 0 $CVTBENCH sweep --vary load=smooth,irregular --set t_end=8 --metric peak_torque
check "load axis rows" test "$(cut -d, -f1 "$TMP/out" | paste -sd' ')" = "load smooth irregular"

# Bad input: exit 2, nothing on stdout.
for args in "--vary rat=1,2" "--vary ct=-1" "--vary ct=1:0:1" "--vary ct" "--metric peak_twst" \
	"--jobs 0" "--jobs 1.5" "--shard 4/3" "--shard 0/2" "--set ct=abc" "--vary ct=1 --vary ct=2" \
	"--frobnicate" "a.scn b.scn" "scenarios/nonexistent.scn"; do
	# shellcheck disable=SC2086
	$CVTBENCH sweep $args >"$TMP/out" 2>"$TMP/err"
	st=$?
	if [ $st -eq 2 ] && [ ! -s "$TMP/out" ] && grep -q '^cvtbench: \|error' "$TMP/err"; then
		ok "bad input '$args' exits 2 with a message"
	else
		not_ok "bad input '$args' (exit $st)"; head -3 "$TMP/err" | sed 's/^/#   /'
	fi
done
$CVTBENCH sweep --vary rat=1 2>"$TMP/err"
expect_text "unknown parameter suggests" "$TMP/err" "(did you mean 'rate'?)"
$CVTBENCH sweep --metric peak_twst 2>"$TMP/err"
expect_text "unknown metric suggests" "$TMP/err" "(did you mean 'peak_twist'?)"

# Issue 24, item 14: a grid step below the 12 significant digits a grid
# keeps is refused (it printed five "8" and five "8.00000000001" rows)
expect_status "a grid step below the grid's digits: exit 2" 2 \
	$CVTBENCH sweep --vary m_roller=8:8.00000000001:1e-12 --set t_end=0.1 --metric steps
expect_text "... says why" "$TMP/err" "--vary m_roller: step 1e-12 is below the 12 significant digits a grid keeps at 8"
check "... and runs nothing" test ! -s "$TMP/out"
expect_status "a step at the digits' edge runs" 0 $CVTBENCH sweep --vary ct=8:8.00000001:1e-9 --set t_end=0.1 --metric steps --jobs 1
check "... with distinct values" test "$(tail -n +2 "$TMP/out" | cut -d, -f1 | sort -u | wc -l)" = 11
