# Parameter corners (issue 6): every parameter that `cvtbench params` lists,
# at its minimum and at its maximum (an open minimum: just above it), one at
# a time, the others at their defaults; a word parameter at each of its
# words. Generated from the table, so a new parameter is covered with no
# change here.
#
# Each corner either runs to the end -- every CSV field and every summary
# value finite (t_ramp_end may be nan: the ratio is still moving at the end,
# man cvtbench METRICS), the energy residual below 1e-6 (below rtol at the
# rtol corner) -- or fails cleanly and writes no CSV: exit 1 with
# "solver failed at t = ..." (the solver's step budget bounds the work), or
# exit 2 with a message naming the parameter (a value the belt geometry or
# the ratio range refuses with the other parameters at their defaults).
# A CPU-time limit (not wall clock) turns a hang into a failure.
#
# make test caps every run at t_end = 2 s, and runs the t_end row at its
# minimum only. CVT_CORNERS=full (make soak) runs the default t_end and the
# t_end row at its maximum too (1e7 s, CSV every 1000 s), and prints the
# figures of each corner as "# ..." lines.
. tests/shell/lib.sh

full=${CVT_CORNERS:-}
if [ "$full" = full ]; then cpu=3600; else cpu=120; fi

. tests/shell/corner_list.sh
corner_list >"$TMP/corners"
check "the parameter table gives corners" test "$(wc -l <"$TMP/corners")" -ge 30

while read -r name values; do
	for v in $values; do
		label="$name=$v"
		every=0.01
		if [ "$name" = t_end ]; then
			if [ "$full" != full ] && [ "$v" != "$(echo "$values" | cut -d' ' -f1)" ]; then
				continue # the t_end maximum (1e7 s simulated) is for make soak
			fi
			every=$(awk -v t="$v" 'BEGIN { print (t > 1e5 ? 1000 : 0.01) }')
			set --
		elif [ "$full" = full ]; then
			set --
		else
			set -- --set t_end=2
		fi
		rm -f "$TMP/c.csv"
		secs=""
		[ "$full" = full ] && start=$(date +%s)
		( ulimit -t $cpu; exec $CVTBENCH run "$@" --set "$label" --csv "$TMP/c.csv" --every "$every" \
			--summary >"$TMP/sum" 2>"$TMP/err" )
		rc=$?
		[ "$full" = full ] && secs=" $(($(date +%s) - start))s"
		# one awk reads the CSV, the summary and the messages (a dozen
		# small processes a corner were most of the test's CPU)
		awk -v rc=$rc -v secs="$secs" -v name="$name" -v v="$v" -v label="$label" -v cpu="$cpu" -v dir="$TMP" \
			-v nan_keys="^($NAN_KEYS)=nan\$" '
		function exists(f,  line, r) { r = (getline line < f); close(f); return r >= 0 }
		function err_lines(  line, n) { # the first three messages, as "#   " lines
			while ((getline line < (dir "/err")) > 0) if (n++ < 3) print "#   " line
			close(dir "/err")
		}
		BEGIN {
			num = "^-?([0-9]+\\.?[0-9]*|\\.[0-9]+)([eE][-+]?[0-9]+)?$"
			first = ""; solver = 0; named = 0
			while ((getline line < (dir "/err")) > 0) {
				if (first == "") first = line
				if (line ~ /^cvtbench: solver failed at t = /) solver = 1
				if (index(line, name " = ")) named = 1
			}
			close(dir "/err")
			csv = exists(dir "/c.csv")
			if (rc == 0) {
				bad = 0; rows = 0
				while ((getline line < (dir "/c.csv")) > 0) {
					if (rows++ == 0) continue
					nf = split(line, f, ",")
					if (nf == 0) bad++
					for (i = 1; i <= nf; i++) if (f[i] !~ num) bad++
				}
				rows--
				badsum = 0; shown = 0; resid = ""; steps = ""
				while ((getline line < (dir "/sum")) > 0) {
					k = line; sub(/=.*/, "", k); x = line; sub(/^[^=]*=/, "", x)
					if (line !~ nan_keys && x !~ num) badsum++
					if (line !~ ("=" substr(num, 2)) && shown++ < 3) nonnum[shown] = line
					if (k == "energy_residual") resid = x
					if (k == "steps") steps = x
				}
				if (bad == 0 && badsum == 0 && rows >= 1) {
					print "ok - corner " label " runs to the end, all finite"
				} else {
					print "not ok - corner " label ": " bad " non-finite CSV fields, " badsum \
						" non-finite summary values, " rows " rows"
					for (i = 1; i <= shown && i <= 3; i++) print "#   " nonnum[i]
				}
				# the energy balance closes at every corner: to 1e-6, or to
				# rtol itself where the corner is the loosest tolerance
				limit = (name == "rtol" && v + 0 > 1e-6) ? v : 1e-6
				print ((resid != "" && resid + 0 < limit + 0) ? "ok" : "not ok") \
					" - corner " label ": energy residual " resid " < " limit
				print "# corner " label ": ran, steps=" steps " energy_residual=" resid secs
			} else if (rc == 1) {
				if (solver && !csv) {
					print "ok - corner " label " fails with a solver message, no CSV"
				} else {
					print "not ok - corner " label ": exit 1 without a solver message"
					err_lines()
				}
				print "# corner " label ": " first secs
			} else if (rc == 2) {
				if (named && !csv) {
					print "ok - corner " label " refused, naming " name
				} else {
					print "not ok - corner " label ": exit 2 with a message not naming " name
					err_lines()
				}
				print "# corner " label ": " first
			} else if (rc == 152) {
				print "not ok - corner " label ": still running after " cpu " s of CPU (a hang?)"
			} else {
				print "not ok - corner " label ": exit " rc " (a crash?)"
				err_lines()
			}
		}'
	done
done <"$TMP/corners"
check "no temporary files left" test -z "$(ls -A "$TMP" | grep '^\.')"
