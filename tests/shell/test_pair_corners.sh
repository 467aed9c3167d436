# Pairs of parameter corners (issue 13): two parameters at their corners
# (corner_list.sh: minimum, maximum, every word), the others at their
# defaults, t_end = 2 s. make test runs a seeded sample of 300 of the
# pairs, two at a time; make soak (CVT_PAIRS=all) runs every pair. Each
# pair either runs to the end -- every CSV field and summary value finite,
# every loss >= 0 (but the CVT's in eta_mode=paper) -- or fails cleanly:
# exit 1 with "solver failed at t = ...", or exit 2 naming one of the two
# parameters (or the belt geometry), and no CSV; no message shows a
# solver's flag names. CVT_PAIRS_SEED picks another sample. A CPU-time
# limit turns a hang into a failure.
#
# CVT_PAIRS_BASE=SCENARIO and CVT_PAIRS_OF="PART ..." pair only the rows
# those parts bring, on that scenario (make soak: the mechanical CVT's parts
# on the 125 cc scooter).
. tests/shell/lib.sh
. tests/shell/corner_list.sh

all=${CVT_PAIRS:-}
seed=${CVT_PAIRS_SEED:-1}
sample=300
base=${CVT_PAIRS_BASE:-}
# shellcheck disable=SC2086
corner_list ${CVT_PAIRS_OF:-} >"$TMP/corners"
# one "NAME=VALUE" per corner; the t_end maximum (1e7 s) is for the single
# corners in make soak
awk '{ for (i = 2; i <= NF; i++) if (!($1 == "t_end" && i > 2)) print $1 "=" $i }' "$TMP/corners" >"$TMP/items"
# every pair of corners of two different parameters; then the sample, by
# a MINSTD generator (exact in any awk's doubles, so the same everywhere)
awk -F= '{ n[NR] = $1; v[NR] = $0 } END {
	for (i = 1; i <= NR; i++) for (j = i + 1; j <= NR; j++) if (n[i] != n[j]) print v[i], v[j] }' \
	"$TMP/items" >"$TMP/pairs"
total=$(wc -l <"$TMP/pairs")
if [ -n "${CVT_PAIRS_OF:-}" ]; then
	check "the parts' rows give pairs ($total)" test "$total" -ge 100
else
	check "the parameter table gives pairs ($total)" test "$total" -ge 1000
fi
if [ "$all" = all ]; then
	cp "$TMP/pairs" "$TMP/run"
else
	awk -v seed="$seed" -v k="$sample" '{ p[NR] = $0 } END {
		s = seed % 2147483647; if (s <= 0) s += 2147483646
		for (i = 1; i <= k && i <= NR; i++) { # partial Fisher-Yates
			s = (s * 48271) % 2147483647
			j = i + s % (NR - i + 1)
			t = p[i]; p[i] = p[j]; p[j] = t; print p[i] } }' "$TMP/pairs" >"$TMP/run"
fi
echo "# $(wc -l <"$TMP/run") of $total pairs (seed $seed), t_end = ${CVT_PAIRS_T_END:-2} s, two at a time${base:+, on $base}"
mkdir "$TMP/runs"
start=$(date +%s)
# two workers, each a shell looping over half the pairs
awk 'NR % 2 == 1' "$TMP/run" >"$TMP/run.1"
awk 'NR % 2 == 0' "$TMP/run" >"$TMP/run.2"
export PAIR_DIR="$TMP/runs" PAIR_CPU="${CVT_PAIRS_CPU:-120}" PAIR_SETS="$base --set t_end=${CVT_PAIRS_T_END:-2}"
sh tests/shell/pair_run.sh "$TMP/run.1" >"$TMP/results.1" &
w1=$!
sh tests/shell/pair_run.sh "$TMP/run.2" >"$TMP/results.2"
wait "$w1"
cat "$TMP/results.1" "$TMP/results.2" >"$TMP/results"
grep -E '^(ok|not ok) ' "$TMP/results"
# the figures: how the pairs ended
ran=$(grep -c '^# pair .*: rc=0 ' "$TMP/results")
failed=$(grep -c '^# pair .*: rc=1 ' "$TMP/results")
refused=$(grep -c '^# pair .*: rc=2 ' "$TMP/results")
echo "# $ran ran, $failed failed cleanly (exit 1), $refused refused (exit 2), $(($(date +%s) - start)) s"
grep '^# pair .*: rc=1 ' "$TMP/results" | head -20
check "every pair reported" eval 'rows 1 "$TMP/run" && test "$(grep -Ec "^(ok|not ok) - pair " "$TMP/results")" -eq "$(wc -l <"$TMP/run")"'
check "no temporary files left" test -z "$(find "$TMP/runs" -mindepth 1 | head -1)"
