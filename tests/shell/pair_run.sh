# Pairs of parameter corners, one after another (test_pair_corners.sh runs
# two of these at once): sh tests/shell/pair_run.sh LIST, LIST a file of
# "NAME=V NAME=V" lines. Prints one "ok - ..." or "not ok - ..." line and
# one "# pair ..." figure line per pair. Needs CVTBENCH, PAIR_DIR (a private
# folder), PAIR_CPU (CPU seconds) and PAIR_SETS (the settings before the
# pair, e.g. "--set t_end=2").
#
# Per pair: the run; one awk for 50 pairs reads their CSVs, summaries and
# messages (a dozen small processes a pair were nine tenths of the test's
# CPU, an awk a pair a third).
. tests/shell/corner_list.sh
d=$PAIR_DIR/$$
mkdir -p "$d"
n=0
# judge: the checks of one pair, from its run's files
judge='
function csv_exists(csv,  line, r) { r = (getline line < csv); close(csv); return r >= 0 }
function judge(rc, a, b, csv, sum, err,  num, an, bn, label, why, what, first, flag, solver, named,
		line, bad, rows, nf, f, i, badsum, neg, paper, k, v, steps, resid) {
	num = "^-?([0-9]+\\.?[0-9]*|\\.[0-9]+)([eE][-+]?[0-9]+)?$"
	an = a; sub(/=.*/, "", an); bn = b; sub(/=.*/, "", bn)
	label = "pair " a " " b; why = ""; what = ""
	first = ""; flag = 0; solver = 0; named = 0
	while ((getline line < err) > 0) {
		if (first == "") first = line
		# no solver internal names in any message
		if (line ~ /(^|[^A-Za-z])(CV|ARK|SUN)[A-Z]*_[A-Z_]+/) flag = 1
		if (line ~ /^cvtbench: solver failed at t = /) solver = 1
		if (line ~ ("(^|[^A-Za-z_])(" an "|" bn ")([^A-Za-z_]|$)") || line ~ /no belt geometry/) named = 1
	}
	if (flag) why = "a solver flag name in the message"
	if (rc == 0) {
		bad = 0; rows = 0
		while ((getline line < csv) > 0) {
			if (rows++ == 0) continue
			nf = split(line, f, ",")
			if (nf == 0) bad++
			for (i = 1; i <= nf; i++) if (f[i] !~ num) bad++
		}
		rows--
		badsum = 0; neg = ""; paper = (a b) ~ /eta_mode=paper/
		while ((getline line < sum) > 0) {
			k = line; sub(/=.*/, "", k); v = line; sub(/^[^=]*=/, "", v)
			if (line !~ nan_keys && v !~ num) badsum++
			if (k == "loss_damper" && v + 0 < 0) neg = neg line
			if (k == "loss_cvt" && v + 0 < 0 && !paper) neg = neg line
			if (k == "steps") steps = v
			if (k == "energy_residual") resid = v
		}
		if (!(bad == 0 && badsum == 0 && rows >= 1))
			why = bad " non-finite CSV fields, " badsum " non-finite summary values, " rows " rows"
		# every loss >= 0, but the CVT loss in paper mode (it creates energy by design)
		if (neg != "") why = "negative loss: " neg
		what = "ran, steps=" steps " energy_residual=" resid
	} else if (rc == 1) {
		if (!solver) why = "exit 1 without a solver message: " first
		if (csv_exists(csv)) why = "exit 1 left a CSV"
		what = first
	} else if (rc == 2) {
		if (!named) why = "exit 2 naming neither " an " nor " bn ": " first
		if (csv_exists(csv)) why = "exit 2 left a CSV"
		what = first
	} else if (rc == 152) {
		why = "still running after " cpu " s of CPU (a hang?)"
	} else {
		why = "exit " rc " (a crash?): " first
	}
	if (why == "") print "ok - " label; else print "not ok - " label ": " why
	print "# " label ": rc=" rc " " what
	close(err); close(csv); close(sum)
}
# "N RC A B" a pair
{ judge($2, $3, $4, dir "/c" $1 ".csv", dir "/s" $1, dir "/e" $1) }'
# the pairs since the last batch, judged by one awk (one a pair was a
# third of the test's CPU, at ~5 ms a process)
judge_batch() {
	[ ! -s "$d/batch" ] || awk -v dir="$d" -v cpu="$PAIR_CPU" -v nan_keys="^($NAN_KEYS)=nan\$" "$judge" "$d/batch"
	for f in "$d"/.*; do
		case $f in "$d/." | "$d/..") continue ;; esac
		[ -e "$f" ] && echo "not ok - a temporary file left: $f"
	done
	rm -f "$d"/c*.csv "$d"/s* "$d"/e* "$d/batch"
}
while read -r a b; do
	n=$((n + 1))
	# a name of its own for each pair's CSV: "exit 1 or 2 leaves no CSV"
	# must not see an earlier pair's
	csv=$d/c$n.csv
	# shellcheck disable=SC2086
	( ulimit -t "$PAIR_CPU"; exec $CVTBENCH run $PAIR_SETS --set "$a" --set "$b" --csv "$csv" --every 0.01 \
		--summary=all >"$d/s$n" 2>"$d/e$n" )
	echo "$n $? $a $b" >>"$d/batch"
	# every 50 pairs: judged, the files go, and any temporary cvtbench left
	# with them is a failure (its temporaries are dot files beside the target)
	[ $((n % 50)) -ne 0 ] || judge_batch
done <"$1"
judge_batch
rm -rf "$d"
