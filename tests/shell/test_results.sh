# Issue 13, items 1 to 4 at the command line: tiny efficiencies lose
# energy, the paper mode says it creates some, the balance closes at Jf's
# top, denormal and tiny values are refused with their range (run and
# sweep), and a run ends with one row at t_end.
. tests/shell/lib.sh

num='^-?([0-9]+\.?[0-9]*|\.[0-9]+)([eE][-+]?[0-9]+)?$'

# 1. every loss >= 0 down to the smallest efficiency, with a stiff shaft too
for extra in "" "--set kt=1e6 --set ct=10000"; do
	for eta in 1e-6 1e-5 1e-3 0.01; do
		# shellcheck disable=SC2086
		$CVTBENCH run --set eta=$eta $extra --summary=all >"$TMP/s" 2>"$TMP/err"
		rc=$?
		l=$(val loss_cvt "$TMP/s")
		d=$(val loss_damper "$TMP/s")
		if [ $rc -eq 0 ] && num "$l" "$d" && awk -v l="$l" -v d="$d" 'BEGIN { exit !(l + 0 >= 0 && d + 0 >= 0) }'; then
			ok "eta=$eta $extra: losses >= 0 (loss_cvt $l)"
		else
			not_ok "eta=$eta $extra: exit $rc, loss_cvt '$l', loss_damper '$d'"
			sed 's/^/#   /' "$TMP/err" | head -3
		fi
	done
done
# from rest (n0 = 0) the power's first direction is the one the flywheel
# takes: downhill the wheel drives it, and the CVT lost nothing less than 0
for extra in "--set grade=-50" "--set grade=-50 --set engine=off" "--set grade=50"; do
	# shellcheck disable=SC2086
	$CVTBENCH run --set n0=0 $extra --summary=all >"$TMP/s" 2>"$TMP/err"
	rc=$?
	l=$(val loss_cvt "$TMP/s")
	check "n0=0 $extra: exit 0, loss_cvt $l >= 0" awk -v rc=$rc -v l="$l" 'BEGIN { exit !(rc == 0 && l != "" && l + 0 >= 0) }'
done
# the pairs that all-pairs found: a spurious release of the stall at
# eta = 1e-6 without damping, and a rounding-sized negative CVT loss of a
# 1e9 flywheel at rest (a loss within its rounding of zero reads 0)
for extra in "--set ct=0 --set eta=1e-6 --set t_end=2" "--set Jf=1e9 --set n0=0 --set t_end=2"; do
	# shellcheck disable=SC2086
	$CVTBENCH run $extra --summary=all >"$TMP/s" 2>"$TMP/err"
	rc=$?
	l=$(val loss_cvt "$TMP/s")
	check "$extra: exit 0, loss_cvt $l >= 0" awk -v rc=$rc -v l="$l" 'BEGIN { exit !(rc == 0 && l != "" && l + 0 >= 0) }'
done
# without damping the flywheel comes to rest and leaves it again many times
# at eta = 1e-5: a switch taken where both factors were near zero at once
# once left the direction wrong for seconds (loss_cvt fell by 18 kJ)
$CVTBENCH run --set ct=0 --set eta=1e-5 --summary=all >"$TMP/s" 2>"$TMP/err"
rc=$?
l=$(val loss_cvt "$TMP/s")
check "ct=0 eta=1e-5 to t_end: exit 0, loss_cvt $l >= 0" awk -v rc=$rc -v l="$l" 'BEGIN { exit !(rc == 0 && l != "" && l + 0 >= 0) }'
$CVTBENCH run --set ct=0 --set eta=1e-6 --summary=all >"$TMP/s" 2>"$TMP/err"
rc=$?
check "ct=0 eta=1e-6 to t_end: runs, or fails in the solver, never creating energy" \
	sh -c "[ $rc -eq 0 ] || { [ $rc -eq 1 ] && grep -q '^cvtbench: solver failed at t = ' '$TMP/err'; }"
$CVTBENCH run --set eta_mode=paper --summary >"$TMP/s" 2>"$TMP/err"
expect_text "paper mode: the summary says the CVT creates energy" "$TMP/err" "eta_mode = paper divides by eta"
$CVTBENCH run --summary >"$TMP/s" 2>"$TMP/err"
check "dissipative mode: no such note" test ! -s "$TMP/err"

# 2. the balance closes at the top of Jf's range, at every tolerance
for extra in "" "--set t_end=2" "--set rtol=1e-12" "--set Jv=1e-3 --set rtol=1e-12"; do
	# shellcheck disable=SC2086
	r=$($CVTBENCH run --set Jf=1e9 $extra --summary | sed -n 's/^energy_residual=//p')
	check "Jf=1e9 $extra: energy residual $r < 1e-6" awk -v r="$r" 'BEGIN { exit !(r != "" && r + 0 < 1e-6) }'
done
expect_status "Jf=1e12 is refused" 2 $CVTBENCH run --set Jf=1e12
expect_text "... with its range" "$TMP/err" "Jf = 1000000000000 is out of range: allowed [0.0001, 1e+09]"

# 3. denormal and tiny values: the range message, in run and in sweep
for v in 1e-310 5e-324 1e-7; do
	expect_status "t_end=$v is refused" 2 $CVTBENCH run --set t_end=$v --csv - --every 1
	expect_text "... naming t_end and its range" "$TMP/err" "is out of range: allowed [1e-06, 1e+07] s"
	check "... and writing no CSV" test ! -s "$TMP/out"
done
expect_status "eta=1e-310 is refused" 2 $CVTBENCH run --set eta=1e-310 --summary
expect_text "... with its range" "$TMP/err" "eta = 1e-310 is out of range: allowed [1e-06, 1]"
expect_status "sweep --vary t_end=1e-310 is refused" 2 $CVTBENCH sweep --vary t_end=1e-310
expect_text "... with the range" "$TMP/err" "t_end = 1e-310 is out of range"
# the smallest allowed values run, every field finite
$CVTBENCH run --set t_end=1e-6 --set eta=1e-6 --csv "$TMP/c.csv" --every 1e-6 --summary=all >"$TMP/s" 2>"$TMP/err"
check "t_end=1e-6 eta=1e-6 runs" test $? -eq 0
check "... every CSV field finite" eval 'rows 2 "$TMP/c.csv" && test "$(tail -n +2 "$TMP/c.csv" | tr , "\n" | grep -Evc "$num")" -eq 0'
check "... every summary value finite" eval 'test -s "$TMP/s" && test "$(grep -v "^t_ramp_end=nan\$" "$TMP/s" | cut -d= -f2 | grep -Evc "$num")" -eq 0'

# 4. one final row at t_end
$CVTBENCH run --every 0.3 --set t_end=0.9 --csv - | cut -d, -f1 >"$TMP/t"
check "--every 0.3, t_end 0.9: rows 0 0.3 0.6 0.9" test "$(tr '\n' ' ' <"$TMP/t")" = "t 0 0.3 0.6 0.9 "
$CVTBENCH run --every 0.0003 --csv - --columns ratio | cut -d, -f1 >"$TMP/t"
check "--every 0.0003: 70001 rows" test "$(($(wc -l <"$TMP/t") - 1))" -eq 70001
check "... t = 21 once" test "$(grep -c '^21$' "$TMP/t")" -eq 1
check "... times strictly increasing" awk 'NR > 2 && !($1 > p) { bad = 1 } { p = $1 } END { exit !(NR >= 3 && !bad) }' "$TMP/t"
$CVTBENCH run --every 0.7 --set t_end=2.2 --csv - | cut -d, -f1 >"$TMP/t"
check "t_end off the grid: the end state is the last row" test "$(tr '\n' ' ' <"$TMP/t")" = "t 0 0.7 1.4 2.1 2.2 "
