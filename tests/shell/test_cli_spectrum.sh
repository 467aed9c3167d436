# cvtbench spectrum on the analytic spring case, whose damped frequency is
# known in closed form, plus its output format and bad input.
. tests/shell/lib.sh

# Jf = 1e9, engine off, eta = 1, no losses, no load: the twist obeys
# Jv e'' + ct e' + kt e = Jv s wf0, oscillating at fd = sqrt(kt/Jv - (ct/2Jv)^2) / 2 pi.
spring="--set Jf=1e9 --set engine=off --set eta=1 --set bf=0 --set cd=0 --set crr=0"
fd() { awk -v kt="$1" -v jv="$2" -v ct="$3" 'BEGIN { printf "%.10f", sqrt(kt / jv - (ct / (2 * jv)) ^ 2) / (2 * 3.14159265358979) }'; }

# the largest bin is the one nearest fd (the ramp runs to 16 s: stop before)
for case in "320 7.5 1" "320 7.5 5" "1000 7.5 2" "320 3 1"; do
	set -- $case
	# shellcheck disable=SC2086
	$CVTBENCH spectrum $spring --set kt=$1 --set Jv=$2 --set ct=$3 --to 15 >"$TMP/sp.csv" 2>"$TMP/err"
	want=$(fd "$1" "$2" "$3")
	got=$(awk -F, -v f="$want" 'NR == 2 { df = -1 } NR > 2 && df < 0 { df = $1 }
		NR > 1 && $2 > best { best = $2; at = $1 }
		END { d = at - f; if (d < 0) d = -d; print (d <= df / 2 ? "nearest" : "off " at " vs " f " df " df) }' "$TMP/sp.csv")
	check "spring kt=$1 Jv=$2 ct=$3: peak bin nearest fd = $want Hz ($got)" test "$got" = nearest
done

# the summary's osc_freq_hz (interpolated peak) matches fd to 0.01 %
$CVTBENCH run $spring --set ct=5 --set t_end=15 --summary=all >"$TMP/sum"
got=$(sed -n 's/^osc_freq_hz=//p' "$TMP/sum")
want=$(fd 320 7.5 5)
check "osc_freq_hz $got matches fd $want to 0.01 %" \
	awk -v g="$got" -v w="$want" 'BEGIN { d = g / w - 1; exit !(d < 1e-4 && d > -1e-4) }'

# format: header, bins 0 .. n/2, spacing 1 / (n dt): 2001 samples on [0, 2]
expect_status "spectrum over [0, 2]" 0 $CVTBENCH spectrum --set t_end=2 --window none
check "header freq_hz,amplitude" test "$(head -n 1 "$TMP/out")" = "freq_hz,amplitude"
check "1001 bins for 2001 samples" test "$(($(wc -l < "$TMP/out") - 1))" -eq 1001
check "bin spacing 1/2.001 Hz" awk -F, 'NR == 3 { f = 1; d = $1 - 1 / 2.001; exit !(d < 1e-9 && d > -1e-9) } END { if (!f) exit 1 }' "$TMP/out"
check "0 Hz is zero (mean removed)" awk -F, 'NR == 2 { f = 1; exit !($1 == 0 && $2 < 1e-12) } END { if (!f) exit 1 }' "$TMP/out"
$CVTBENCH spectrum --set t_end=2 --window hann >"$TMP/hann.csv"
check "the window changes the spectrum" test "$(md5sum < "$TMP/out")" != "$(md5sum < "$TMP/hann.csv")"
expect_status "--from/--to and another channel" 0 $CVTBENCH spectrum --channel torque --from 1 --to 3 --every 0.002
check "1001 samples at 2 ms: 501 bins" test "$(($(wc -l < "$TMP/out") - 1))" -eq 501
expect_status "spectrum of a scenario" 0 $CVTBENCH spectrum scenarios/accel-decel.scn --to 4

# bad input: exit 2, nothing on stdout
for args in "--window hamming" "--channel twst" "--channel t" "--to 30" "--from 5 --to 5" \
	"--from -1" "--every 0" "--set ct=-1" "--frobnicate" "scenarios/nonexistent.scn" "--from 20.9995 --to 21"; do
	# shellcheck disable=SC2086
	$CVTBENCH spectrum $args >"$TMP/out" 2>"$TMP/err"
	st=$?
	if [ $st -eq 2 ] && [ ! -s "$TMP/out" ] && [ -s "$TMP/err" ]; then
		ok "spectrum: bad input '$args' exits 2"
	else
		not_ok "spectrum: bad input '$args' (exit $st)"; head -3 "$TMP/err" | sed 's/^/#   /'
	fi
done
$CVTBENCH spectrum --channel twst 2>"$TMP/err"
expect_text "unknown channel suggests" "$TMP/err" "(did you mean 'twist'?)"
$CVTBENCH spectrum --to 30 2>"$TMP/err"
expect_text "--to past the end names t_end" "$TMP/err" "t_end = 21 s"

# too few samples for a spectrum: refused, not a meaningless two-bin answer
expect_status "spectrum of 2 samples refused" 2 $CVTBENCH spectrum --from 1 --to 1.001
expect_text "spectrum message names the count" "$TMP/err" "holds 2 samples at --every 0.001; it needs 8 or more"
