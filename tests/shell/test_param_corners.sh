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

num='^-?([0-9]+\.?[0-9]*|\.[0-9]+)([eE][-+]?[0-9]+)?$'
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
		start=$(date +%s)
		( ulimit -t $cpu; exec $CVTBENCH run "$@" --set "$label" --csv "$TMP/c.csv" --every "$every" \
			--summary >"$TMP/sum" 2>"$TMP/err" )
		rc=$?
		secs=$(($(date +%s) - start))
		case $rc in
		0)
			bad=$(tail -n +2 "$TMP/c.csv" | tr ',' '\n' | grep -Evc "$num")
			badsum=$(grep -Ev "^($NAN_KEYS)=nan\$" "$TMP/sum" | cut -d= -f2 | grep -Evc "$num")
			rows=$(($(wc -l <"$TMP/c.csv") - 1))
			if [ "$bad" -eq 0 ] && [ "$badsum" -eq 0 ] && [ "$rows" -ge 1 ]; then
				ok "corner $label runs to the end, all finite"
			else
				not_ok "corner $label: $bad non-finite CSV fields, $badsum non-finite summary values, $rows rows"
				grep -Ev "=$num" "$TMP/sum" | head -3 | sed 's/^/#   /'
			fi
			# the energy balance closes at every corner: to 1e-6, or to
			# rtol itself where the corner is the loosest tolerance
			resid=$(sed -n 's/^energy_residual=//p' "$TMP/sum")
			limit=$(awk -v n="$name" -v v="$v" 'BEGIN { print (n == "rtol" && v > 1e-6 ? v : 1e-6) }')
			check "corner $label: energy residual $resid < $limit" \
				awk -v r="$resid" -v l="$limit" 'BEGIN { exit !(r != "" && r + 0 < l + 0) }'
			echo "# corner $label: ran, steps=$(sed -n 's/^steps=//p' "$TMP/sum")" \
				"energy_residual=$(sed -n 's/^energy_residual=//p' "$TMP/sum") ${secs}s"
			;;
		1)
			if grep -q '^cvtbench: solver failed at t = ' "$TMP/err" && [ ! -e "$TMP/c.csv" ]; then
				ok "corner $label fails with a solver message, no CSV"
			else
				not_ok "corner $label: exit 1 without a solver message"
				sed 's/^/#   /' "$TMP/err" | head -3
			fi
			echo "# corner $label: $(head -1 "$TMP/err") ${secs}s"
			;;
		2)
			if grep -q "$name = " "$TMP/err" && [ ! -e "$TMP/c.csv" ]; then
				ok "corner $label refused, naming $name"
			else
				not_ok "corner $label: exit 2 with a message not naming $name"
				sed 's/^/#   /' "$TMP/err" | head -3
			fi
			echo "# corner $label: $(head -1 "$TMP/err")"
			;;
		152)
			not_ok "corner $label: still running after $cpu s of CPU (a hang?)" ;;
		*)
			not_ok "corner $label: exit $rc (a crash?)"
			sed 's/^/#   /' "$TMP/err" | head -3
			;;
		esac
	done
done <"$TMP/corners"
check "no temporary files left" test -z "$(ls -A "$TMP" | grep '^\.')"
