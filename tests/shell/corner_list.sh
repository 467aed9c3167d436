# The parameter corners, generated from `cvtbench params` (sourced by
# test_param_corners.sh and test_pair_corners.sh): one line per
# parameter, "NAME V1 V2 ...": a number row's minimum and maximum (just
# above an open minimum), a word row's words. Writes to standard output.
# The summary keys documented as nan when their event never happens (the
# ratio still moving at the end; a clutch that never engages or locks, a
# speed or distance never reached, a ratio never off its stops).
NAN_KEYS='t_ramp_end|engage_rpm|t_lockup|launch_rpm|shift_rpm_mean|t_0_50|t_100m|belt_use_max|loss_shift_friction'

# One awk over the table (a few processes, not a few per row: the corner
# tests run in every make test). corner_list PART ...: only the rows those
# parts bring (`cvtbench params --of PART`).
corner_list() {
	if [ $# -eq 0 ]; then
		$CVTBENCH params
	else
		for part in "$@"; do $CVTBENCH params --of "$part"; done
	fi | awk '$1 == "name" && $2 == "default" { next } {
		if ($4 ~ /^[[(]/) { # a number row: "[lo, hi]" or "(lo, hi]"
			lo = $4; sub(/^[[(]/, "", lo); sub(/,$/, "", lo)
			hi = $5; sub(/\].*$/, "", hi)
			if ($4 ~ /^\(/) { # just above an open minimum
				if (lo + 0 == 0) lo = sprintf("%.10g", 1e-6 * (hi + 0 < 1 ? hi + 0 : 1))
				else lo = sprintf("%.10g", lo + 1e-6 * (lo + 0 < 0 ? -lo : lo + 0))
			}
			print $1, lo, hi
		} else { # words: "a, b, c" up to the help text
			line = $1
			for (i = 4; i <= NF; i++) { w = $i; last = (w !~ /,$/); sub(/,$/, "", w)
				line = line " " w; if (last) break }
			print line
		}
	}'
}
