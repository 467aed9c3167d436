# Issue 13, item 10: --jobs in its documented range (1 to 1024) under a
# low descriptor limit. 510 jobs and more under `ulimit -n 1024` ended in
# "cannot create a pipe: Too many open files" after the CSV header was out.
# Now the sweep starts as many workers as the limit leaves room for, says
# so, and the rows are those of --jobs 1.
. tests/shell/lib.sh

sweep="--vary ct=1:60:1 --set t_end=0.2 --metric peak_torque,final_speed_kmh"
# shellcheck disable=SC2086
$CVTBENCH sweep $sweep --jobs 1 >"$TMP/one.csv"
for lim in 40 64; do
	# shellcheck disable=SC2086
	( ulimit -n $lim && exec $CVTBENCH sweep $sweep --jobs 50 ) >"$TMP/out" 2>"$TMP/err"
	check "ulimit -n $lim, --jobs 50: exit 0" test $? -eq 0
	expect_text "... says how many workers it started" "$TMP/err" "workers, not 50: the limit of $lim open files"
	expect_same "... the rows of --jobs 1" "$TMP/one.csv" "$TMP/out"
done
# the issue's case: 1024 jobs under 1024 descriptors (a short sweep, more
# points than workers)
if ( ulimit -n 1024 ) 2>/dev/null; then
	( ulimit -n 1024 && exec $CVTBENCH sweep --vary ct=1:600:1 --set t_end=0.01 --metric peak_torque --jobs 1024 ) \
		>"$TMP/out" 2>"$TMP/err"
	check "ulimit -n 1024, --jobs 1024: exit 0" test $? -eq 0
	expect_text "... capped, saying so" "$TMP/err" "not 1024: the limit of 1024 open files"
	check "... 600 rows" test "$(($(wc -l <"$TMP/out") - 1))" -eq 600
	check "... no row without its metric" awk -F, 'NR > 1 && $2 == "" { bad = 1 } END { exit bad || NR < 2 }' "$TMP/out"
else
	echo "# skipped: the hard limit does not allow ulimit -n 1024"
fi
# no note when the limit is not the reason
# shellcheck disable=SC2086
$CVTBENCH sweep $sweep --jobs 4 >"$TMP/out" 2>"$TMP/err"
check "--jobs 4 under the usual limit: no note" test ! -s "$TMP/err"
expect_same "... the rows of --jobs 1" "$TMP/one.csv" "$TMP/out"
