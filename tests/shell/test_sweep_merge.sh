# Sweeps across machines: shards run apart (here through GNU parallel, as on
# many hosts), then `sweep --merge` joins them; the merge is the
# single-process sweep byte for byte, and a missing or doubled point is an
# error (exit 2) that names the file and the point.
. tests/shell/lib.sh

B=$CVTBENCH
SWEEP="--vary ct=5,10,20 --vary rate=0.1:0.4:0.1 --metric peak_twist,steps --set t_end=1 --jobs 1"
# shellcheck disable=SC2086
$B sweep $SWEEP >"$TMP/whole.csv"
check "the single-process sweep has 12 rows" test "$(wc -l <"$TMP/whole.csv")" = 13

mkdir -p "$TMP/home" "$TMP/parts"
if command -v parallel >/dev/null 2>&1; then
	# parallel writes ~/.parallel: HOME in the temporary folder
	# shellcheck disable=SC2086
	(cd "$TMP/parts" && HOME="$TMP/home" parallel --will-cite -j 2 \
		"'$B' sweep $SWEEP --shard {}/5 > part{}.csv" ::: 1 2 3 4 5) 2>"$TMP/par-err"
	check "parallel ran the 5 shards" test "$(ls "$TMP/parts" | wc -l)" = 5
	check "parallel kept out of the real HOME" test -d "$TMP/home/.parallel"
else
	echo "# GNU parallel not installed: running the shards in a shell loop"
	for k in 1 2 3 4 5; do
		# shellcheck disable=SC2086
		$B sweep $SWEEP --shard $k/5 >"$TMP/parts/part$k.csv"
	done
fi
check "a shard opens with the line saying which points it holds" \
	test "$(head -n 1 "$TMP/parts/part2.csv")" = "# cvtbench sweep shard 2/5 of 12 points"
(cd "$TMP/parts" && $B sweep --merge part*.csv) >"$TMP/merged.csv" 2>"$TMP/err"
check "merge: exit 0" test $? -eq 0
expect_same "merge of the parallel shards = the single-process sweep, byte for byte" "$TMP/whole.csv" "$TMP/merged.csv"
(cd "$TMP/parts" && $B sweep --merge part5.csv part3.csv part1.csv part4.csv part2.csv) >"$TMP/merged2.csv"
expect_same "the order of the files does not matter" "$TMP/whole.csv" "$TMP/merged2.csv"

# shards of different N mix, as long as every point is there once
for k in 1 2; do
	# shellcheck disable=SC2086
	$B sweep $SWEEP --shard $k/2 >"$TMP/half$k.csv"
done
# shellcheck disable=SC2086
$B sweep $SWEEP --shard 1/4 >"$TMP/quarter1.csv"
# shellcheck disable=SC2086
$B sweep $SWEEP --shard 3/4 >"$TMP/quarter3.csv"
$B sweep --merge "$TMP/half2.csv" "$TMP/quarter1.csv" "$TMP/quarter3.csv" >"$TMP/mixed.csv"
expect_same "shards 2/2 + 1/4 + 3/4 are the whole sweep" "$TMP/whole.csv" "$TMP/mixed.csv"

# --- a missing point ---
expect_status "a missing shard: exit 2" 2 $B sweep --merge "$TMP/parts/part1.csv" "$TMP/parts/part2.csv" \
	"$TMP/parts/part4.csv" "$TMP/parts/part5.csv"
expect_text "... names the point and the shard nobody holds" "$TMP/err" "point 2 is missing: no file holds shard 3/5"
check "... and writes nothing" test ! -s "$TMP/out"
head -n -1 "$TMP/parts/part3.csv" >"$TMP/cut.csv"
expect_status "a shard cut short (an interrupted part): exit 2" 2 $B sweep --merge "$TMP/parts/part1.csv" \
	"$TMP/parts/part2.csv" "$TMP/cut.csv" "$TMP/parts/part4.csv" "$TMP/parts/part5.csv"
expect_text "... names the file and the point" "$TMP/err" \
	"point 7 is missing: '$TMP/cut.csv' (shard 3/5) ends after 1 of its 2 rows"
check "... and writes nothing" test ! -s "$TMP/out"
printf '5,0.1,0.5' >>"$TMP/cut.csv"
expect_status "a row without its line end: exit 2" 2 $B sweep --merge "$TMP/cut.csv"
expect_text "... names file and line" "$TMP/err" "'$TMP/cut.csv':7: the last row is cut short (no line end)"

# --- a doubled point ---
cp "$TMP/parts/part3.csv" "$TMP/again.csv"
expect_status "a shard given twice under two names: exit 2" 2 $B sweep --merge "$TMP/parts/"part*.csv "$TMP/again.csv"
expect_text "... names the point and both files" "$TMP/err" \
	"point 2 is doubled: '$TMP/parts/part3.csv':6 and '$TMP/again.csv':6"
check "... and writes nothing" test ! -s "$TMP/out"
expect_status "overlapping shards of different N: exit 2" 2 $B sweep --merge "$TMP/half1.csv" "$TMP/half2.csv" "$TMP/quarter1.csv"
expect_text "... point 0 is in both" "$TMP/err" "point 0 is doubled: '$TMP/half1.csv':6 and '$TMP/quarter1.csv':6"
expect_status "the same file twice: exit 2" 2 $B sweep --merge "$TMP/half1.csv" "$TMP/half2.csv" "$TMP/half1.csv"
expect_text "... says so" "$TMP/err" "'$TMP/half1.csv' is given twice"
{ cat "$TMP/parts/part1.csv"; tail -n 1 "$TMP/parts/part1.csv"; } >"$TMP/long.csv"
expect_status "more rows than the shard holds: exit 2" 2 $B sweep --merge "$TMP/long.csv"
expect_text "... names file and line" "$TMP/err" "'$TMP/long.csv':9: more rows than shard 1/5 of 12 points holds (3)"

# --- not one sweep ---
expect_status "a plain sweep is not a shard: exit 2" 2 $B sweep --merge "$TMP/whole.csv"
expect_text "... says how to make one" "$TMP/err" "is not a shard of a sweep"
$B sweep --vary ct=5,10,20 --vary rate=0.1:0.4:0.1 --metric peak_twist --set t_end=1 --jobs 1 --shard 2/2 >"$TMP/other.csv"
expect_status "shards with other columns: exit 2" 2 $B sweep --merge "$TMP/half1.csv" "$TMP/other.csv"
expect_text "... not the same sweep" "$TMP/err" "'$TMP/other.csv':5: the columns differ from those of '$TMP/half1.csv'"
$B sweep --vary ct=5,10 --vary rate=0.1:0.4:0.1 --metric peak_twist,steps --set t_end=1 --jobs 1 --shard 2/2 >"$TMP/fewer.csv"
expect_status "shards of sweeps of other sizes: exit 2" 2 $B sweep --merge "$TMP/half1.csv" "$TMP/fewer.csv"
expect_text "... names both sizes" "$TMP/err" "'$TMP/fewer.csv' is a shard of 8 points, '$TMP/half1.csv' of 12"
expect_status "a missing file: exit 2" 2 $B sweep --merge "$TMP/nowhere.csv"
expect_text "... names it" "$TMP/err" "cannot read '$TMP/nowhere.csv'"
# regular files only, as every other input: a FIFO with no writer (which
# would block the open forever), a folder or a device is refused up front;
# the guard's timeout only keeps a regression from hanging the suite
mkfifo "$TMP/fifo"
expect_status "a FIFO without a writer among the shards: exit 2, no hang" 2 \
	timeout 20 $B sweep --merge "$TMP/half1.csv" "$TMP/half2.csv" "$TMP/fifo"
expect_text "... names it and why" "$TMP/err" "--merge: cannot read '$TMP/fifo': not a regular file"
check "... and writes no rows" test ! -s "$TMP/out"
expect_status "a folder as a shard: exit 2" 2 $B sweep --merge "$TMP/half1.csv" "$TMP/parts"
expect_text "... not a regular file" "$TMP/err" "cannot read '$TMP/parts': not a regular file"
expect_status "a device as a shard: exit 2" 2 timeout 20 $B sweep --merge /dev/zero
expect_text "... not a regular file" "$TMP/err" "cannot read '/dev/zero': not a regular file"
ln -s "$TMP/half1.csv" "$TMP/link1.csv"
expect_status "a link to a regular shard is read" 0 $B sweep --merge "$TMP/link1.csv" "$TMP/half2.csv"
expect_status "sweep options do not go with --merge" 2 $B sweep --merge "$TMP/half1.csv" --jobs 2
expect_status "no files: exit 2" 2 $B sweep --merge

# --- a shard says of which sweep it is and which point each row is; the
# merge checks both and every number (file:line:col), before writing ---
check "a shard names its case and axes" sh -c "sed -n 2,4p '$TMP/parts/part2.csv' | tr '\\n' '|' |
	grep -Eqx '# case [0-9a-f]{16}\\|# vary ct=5,10,20\\|# vary rate=0.1,0.2,0.3,0.4\\|'"
check "... and opens its header with the point column" test "$(sed -n 5p "$TMP/parts/part2.csv")" = \
	"point,ct,rate,peak_twist,steps,error"
check "... its first row is point 1" test "$(sed -n 6p "$TMP/parts/part2.csv" | cut -d, -f1-3)" = "1,5,0.2"
{ head -n 5 "$TMP/half1.csv"; sed -n 7p "$TMP/half1.csv"; sed -n 6p "$TMP/half1.csv"; tail -n +8 "$TMP/half1.csv"; } >"$TMP/swapped.csv"
expect_status "rows reordered inside a shard: exit 2" 2 $B sweep --merge "$TMP/swapped.csv" "$TMP/half2.csv"
expect_text "... names file, line and column" "$TMP/err" \
	"'$TMP/swapped.csv':6:1: point '2' where point 0 is due (shard 1/2 holds the points 0, 2, ... in order)"
check "... and writes nothing" test ! -s "$TMP/out"
# another sweep with the same header and total: one value of an axis differs
# shellcheck disable=SC2086
$B sweep --vary ct=5,10,30 --vary rate=0.1:0.4:0.1 --metric peak_twist,steps --set t_end=1 --jobs 1 --shard 2/2 >"$TMP/ct30.csv"
expect_status "a shard of a sweep with other values mixed in: exit 2" 2 $B sweep --merge "$TMP/half1.csv" "$TMP/ct30.csv"
expect_text "... names both axes" "$TMP/err" \
	"'$TMP/ct30.csv':3: '# vary ct=5,10,30', '$TMP/half1.csv' has '# vary ct=5,10,20': not the same sweep"
# the same axes over another case (a --set; a scenario is the same)
# shellcheck disable=SC2086
$B sweep $SWEEP --set kappa=0.2 --shard 2/2 >"$TMP/kappa.csv"
expect_status "a shard of the same axes over another case: exit 2" 2 $B sweep --merge "$TMP/half1.csv" "$TMP/kappa.csv"
expect_text "... says the case differs" "$TMP/err" "'$TMP/kappa.csv':2: case "
expect_text "... and why it may" "$TMP/err" "not the same sweep (another scenario, --set or --strict)"
sed '7s/^2,5,0.3,/2,5,0.35,/' "$TMP/half1.csv" >"$TMP/altered.csv"
expect_status "an altered parameter value: exit 2" 2 $B sweep --merge "$TMP/altered.csv" "$TMP/half2.csv"
expect_text "... names the cell and the value due" "$TMP/err" \
	"'$TMP/altered.csv':7:5: rate is '0.35' where point 2 of '# vary rate=0.1,0.2,0.3,0.4' has 0.3"
awk -F, 'NR == 7 { sub(/\./, "X", $4) } { print }' OFS=, "$TMP/half1.csv" >"$TMP/corrupt.csv"
expect_status "a corrupted number: exit 2" 2 $B sweep --merge "$TMP/corrupt.csv" "$TMP/half2.csv"
expect_text "... names the cell" "$TMP/err" "'$TMP/corrupt.csv':7:9: peak_twist is '"
expect_text "... and says why" "$TMP/err" "', not a number"
sed '6s/,\([0-9]*\),$/,\1.5e,/' "$TMP/half1.csv" >"$TMP/corrupt2.csv"
expect_status "a cut exponent in a count: exit 2" 2 $B sweep --merge "$TMP/corrupt2.csv" "$TMP/half2.csv"
expect_text "... names the column" "$TMP/err" "steps is '"
sed '6s/,$/,some error/' "$TMP/half1.csv" >"$TMP/failedmetrics.csv"
expect_status "a failed row with metrics: exit 2" 2 $B sweep --merge "$TMP/failedmetrics.csv" "$TMP/half2.csv"
expect_text "... says a failed point has none" "$TMP/err" "in a failed row (its error column is not empty)"
sed 2d "$TMP/half1.csv" >"$TMP/nocase.csv"
expect_status "a shard without its case line (an older cvtbench): exit 2" 2 $B sweep --merge "$TMP/nocase.csv" "$TMP/half2.csv"
expect_text "... says so" "$TMP/err" "'$TMP/nocase.csv':2: no '# case ID' line"
sed 4d "$TMP/half1.csv" >"$TMP/novary.csv"
expect_status "a '# vary' line dropped: exit 2" 2 $B sweep --merge "$TMP/novary.csv" "$TMP/half2.csv"
expect_text "... the axes do not make its total" "$TMP/err" "'$TMP/novary.csv':1: 12 points, but its '# vary' lines make 3"
# line ends and a byte-order mark from another system are not a reason
sed 's/$/\r/' "$TMP/half1.csv" >"$TMP/crlf.csv"
printf '\357\273\277' | cat - "$TMP/half2.csv" >"$TMP/bom.csv"
expect_status "CRLF and BOM shards: exit 0" 0 $B sweep --merge "$TMP/crlf.csv" "$TMP/bom.csv"
expect_same "... the whole sweep, byte for byte" "$TMP/whole.csv" "$TMP/out"

# --- failed points survive the merge as the sweep has them ---
for k in 1 2; do
	$B sweep --set ratio0=0.8 --set t_end=1 --vary ratio_max=0.5,1,0.9 --metric peak_twist --jobs 1 \
		--shard $k/2 >"$TMP/fail$k.csv" 2>/dev/null
done
$B sweep --set ratio0=0.8 --set t_end=1 --vary ratio_max=0.5,1,0.9 --metric peak_twist --jobs 1 >"$TMP/fail.csv" 2>/dev/null
expect_status "a merge with failed points: exit 1 like the sweep" 1 $B sweep --merge "$TMP/fail1.csv" "$TMP/fail2.csv"
expect_same "... with the same rows" "$TMP/fail.csv" "$TMP/out"
expect_text "... and says how many failed" "$TMP/err" "sweep: 1 point failed (see the error column)"

# --- scripts/slurm-sweep.sh, against a stand-in sbatch that runs each job
# here, in order, with the environment and output file sbatch would give ---
mkdir -p "$TMP/bin" "$TMP/slurm"
cat >"$TMP/bin/sbatch" <<'STUB'
#!/bin/sh
# sbatch stand-in: runs the job now; --array=1-N as N tasks in turn
array="" export_vars="" output=/dev/null dep=""
while [ $# -gt 0 ]; do
	case $1 in
	--parsable) ;;
	--array=*) array=${1#--array=} ;;
	--export=ALL,*) export_vars=${1#--export=ALL,} ;;
	--output=*) output=${1#--output=} ;;
	--dependency=*) dep=${1#--dependency=} ;;
	--*) ;;
	*) break ;;
	esac
	shift
done
id=$(( $(cat "$STUB_DIR/next-id" 2>/dev/null || echo 100) + 1 ))
echo "$id" >"$STUB_DIR/next-id"
echo "$id dependency=$dep array=$array $export_vars" >>"$STUB_DIR/jobs"
if [ -n "$array" ]; then
	k=${array%-*}
	while [ "$k" -le "${array#*-}" ]; do
		env "$export_vars" SLURM_ARRAY_TASK_ID=$k SLURM_CPUS_PER_TASK=1 sh "$@" \
			>"$(echo "$output" | sed "s/%a/$k/")" 2>&1 || echo "task $k failed" >>"$STUB_DIR/jobs"
		k=$((k + 1))
	done
else
	env "$export_vars" sh "$@" >"$output" 2>&1 || echo "job $id failed" >>"$STUB_DIR/jobs"
fi
echo "$id;cluster"
STUB
chmod +x "$TMP/bin/sbatch"
# shellcheck disable=SC2086
(cd "$TMP/slurm" && env PATH="$TMP/bin:$PATH" STUB_DIR="$TMP/slurm" CVTBENCH="$B" \
	sh "$CVT_TOP/scripts/slurm-sweep.sh" 4 peak.csv $SWEEP) >"$TMP/out" 2>"$TMP/err"
check "slurm-sweep.sh: submits and exits 0" test $? -eq 0
expect_text "slurm-sweep.sh: says what it submitted" "$TMP/out" "submitted shards as job 101 (1-4), the merge as job 102: peak.csv"
expect_text "slurm-sweep.sh: the merge waits for every array task" "$TMP/slurm/jobs" "102 dependency=afterok:101"
check "slurm-sweep.sh: no task failed" sh -c "! grep -q failed '$TMP/slurm/jobs'"
check "slurm-sweep.sh: one part per array task" test "$(ls "$TMP/slurm/peak.parts"/part-*.csv | wc -l)" = 4
expect_same "slurm-sweep.sh: the merged sweep = the single-process sweep" "$TMP/whole.csv" "$TMP/slurm/peak.csv"
expect_status "slurm-sweep.sh: bad SHARDS is refused" 2 sh scripts/slurm-sweep.sh 0 x.csv --vary ct=5
