# The parameter corners, generated from `cvtbench params` (sourced by
# test_param_corners.sh and test_pair_corners.sh): one line per
# parameter, "NAME V1 V2 ...": a number row's minimum and maximum (just
# above an open minimum), a word row's words. Writes to standard output.
# The summary keys documented as nan when their event never happens (the
# ratio still moving at the end; a clutch that never engages or locks, a
# speed or distance never reached, a ratio never off its stops).
NAN_KEYS='t_ramp_end|engage_rpm|t_lockup|shift_rpm_mean|t_0_50|t_100m|belt_use_max'

corner_list() {
	$CVTBENCH params | tail -n +2 | while read -r name def unit range rest; do
		case "$range" in
		'['*|'('*)
			lo=$(echo "$range" | sed 's/^[[(]\([^,]*\),.*/\1/')
			hi=$(echo "$rest" | sed 's/^ *\([^]]*\)\].*/\1/')
			case "$range" in
			'('*) # just above an open minimum
				lo=$(awk -v v="$lo" -v h="$hi" 'BEGIN {
					if (v == 0) printf "%.10g", 1e-6 * (h < 1 ? h : 1)
					else printf "%.10g", v + 1e-6 * (v < 0 ? -v : v) }') ;;
			esac
			echo "$name $lo $hi"
			;;
		*) # words: "a, b, c" -- the range column and the rest up to the help text
			echo "$range $rest" | awk -v n="$name" '{ printf "%s", n
				for (i = 1; i <= NF; i++) { w = $i; last = (w !~ /,$/); sub(/,$/, "", w)
					printf " %s", w; if (last) break }
				printf "\n" }'
			;;
		esac
	done
}
