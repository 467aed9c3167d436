# One pair of parameter corners (test_pair_corners.sh runs it through
# xargs): sh tests/shell/pair_run.sh NAME=V NAME=V. Prints one "ok - ..." or
# "not ok - ..." line and one "# pair ..." figure line. Needs CVTBENCH,
# PAIR_DIR (a private folder), PAIR_CPU (CPU seconds) and PAIR_SETS (the
# settings before the pair, e.g. "--set t_end=2").
. tests/shell/corner_list.sh
a=$1 b=$2
an=${a%%=*} bn=${b%%=*}
d=$PAIR_DIR/$$
mkdir -p "$d"
num='^-?([0-9]+\.?[0-9]*|\.[0-9]+)([eE][-+]?[0-9]+)?$'
start=$(date +%s)
# shellcheck disable=SC2086
( ulimit -t "$PAIR_CPU"; exec $CVTBENCH run $PAIR_SETS --set "$a" --set "$b" --csv "$d/c.csv" --every 0.01 \
	--summary=all >"$d/sum" 2>"$d/err" )
rc=$?
secs=$(($(date +%s) - start))
label="pair $a $b"
why=""
# no solver's internal names in any message
if grep -Eq '(^|[^A-Za-z])(CV|ARK|SUN)[A-Z]*_[A-Z_]+' "$d/err"; then why="a solver flag name in the message"; fi
case $rc in
0)
	bad=$(tail -n +2 "$d/c.csv" | tr ',' '\n' | grep -Evc "$num")
	badsum=$(grep -Ev "^($NAN_KEYS)=nan\$" "$d/sum" | cut -d= -f2 | grep -Evc "$num")
	rows=$(($(wc -l <"$d/c.csv") - 1))
	[ "$bad" -eq 0 ] && [ "$badsum" -eq 0 ] && [ "$rows" -ge 1 ] ||
		why="$bad non-finite CSV fields, $badsum non-finite summary values, $rows rows"
	# every loss >= 0, but the paper mode's CVT loss (it creates energy by design)
	neg=$(awk -F= -v paper="$(echo "$a $b" | grep -c 'eta_mode=paper')" '
		$1 == "loss_damper" && $2 + 0 < 0 { print $0 }
		$1 == "loss_cvt" && $2 + 0 < 0 && !paper { print $0 }' "$d/sum")
	[ -z "$neg" ] || why="negative loss: $neg"
	what="ran, steps=$(sed -n 's/^steps=//p' "$d/sum") energy_residual=$(sed -n 's/^energy_residual=//p' "$d/sum")"
	;;
1)
	grep -q '^cvtbench: solver failed at t = ' "$d/err" || why="exit 1 without a solver message: $(head -1 "$d/err")"
	[ ! -e "$d/c.csv" ] || why="exit 1 left a CSV"
	what=$(head -1 "$d/err")
	;;
2)
	grep -Eq "(^|[^A-Za-z_])($an|$bn)([^A-Za-z_]|\$)|no belt geometry" "$d/err" ||
		why="exit 2 naming neither $an nor $bn: $(head -1 "$d/err")"
	[ ! -e "$d/c.csv" ] || why="exit 2 left a CSV"
	what=$(head -1 "$d/err")
	;;
152)
	why="still running after $PAIR_CPU s of CPU (a hang?)" ;;
*)
	why="exit $rc (a crash?): $(head -1 "$d/err")" ;;
esac
if [ -z "$why" ]; then echo "ok - $label"; else echo "not ok - $label: $why"; fi
echo "# $label: rc=$rc ${secs}s ${what:-}"
rm -rf "$d"
