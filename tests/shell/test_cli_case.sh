# One bad case through every front end: each prepares it the same way
# (src/process/case.c) and prints it with the same printer, so the messages
# and their order are the same from run, check, sweep, spectrum, plot and the
# workbench. Also the option layer's shared messages.
. tests/shell/lib.sh

printf 'set rate 0.1\nset ct =-1\n' >"$TMP/bad.scn"
cat >"$TMP/want" <<EOF2
$TMP/bad.scn:2:8: error: ct = -1 is out of range: allowed [0, 10000] N*m*s/rad
cvtbench: --set xx=1: unknown parameter 'xx' (see 'cvtbench params')
EOF2
for cmd in "run" "check" "sweep --vary kt=300" "spectrum" "plot --channel twist" "tui --headless"; do
	# shellcheck disable=SC2086
	expect_status "$cmd: bad case exits 2" 2 $CVTBENCH $cmd "$TMP/bad.scn" --set xx=1
	expect_same "$cmd: the same messages in the same order" "$TMP/want" "$TMP/err"
	check "$cmd: nothing on stdout" test ! -s "$TMP/out"
done

# the default case: errors of --set alone, every one of them
cat >"$TMP/want2" <<EOF2
cvtbench: --set xx=1: unknown parameter 'xx' (see 'cvtbench params')
cvtbench: --set ct=-1: ct = -1 is out of range: allowed [0, 10000] N*m*s/rad
EOF2
for cmd in "run" "sweep --vary kt=300" "spectrum" "plot --channel twist" "tui --headless"; do
	# shellcheck disable=SC2086
	expect_status "$cmd: bad --set exits 2" 2 $CVTBENCH $cmd --set xx=1 --set ct=-1
	expect_same "$cmd: every --set error" "$TMP/want2" "$TMP/err"
done

# a missing value is named as such, in every command
for cmd in "run --every" "run --csv" "sweep --vary" "spectrum --channel" "plot --title" "check --set" "tui --set"; do
	# shellcheck disable=SC2086
	expect_status "$cmd at the end: exit 2" 2 $CVTBENCH $cmd
	opt=${cmd#* }
	expect_text "$cmd at the end: needs a value" "$TMP/err" "option '$opt' needs a value"
done
expect_status "--every range" 2 $CVTBENCH spectrum --every 0
expect_text "--every range message" "$TMP/err" "--every '0' must be a number of seconds in [1e-06, 1e+06]"
expect_status "a unique prefix works" 0 $CVTBENCH run --sum --set t_end=0.1
expect_status "a flag takes no value" 2 $CVTBENCH run --chart=twist --size
expect_status "an unknown option" 2 $CVTBENCH plot --frobnicate
expect_text "an unknown option names the help" "$TMP/err" "plot: unknown option '--frobnicate' (see 'cvtbench plot --help')"

# --summary: the study's keys; =all and --metric add the analysis metrics
$CVTBENCH run --set t_end=1 --summary >"$TMP/s11"
check "--summary prints the study's 11 keys" test "$(wc -l <"$TMP/s11")" -eq 11
$CVTBENCH run --set t_end=1 --summary=all >"$TMP/sall"
check "--summary=all prints 21 keys" test "$(wc -l <"$TMP/sall")" -eq 21
# the same trajectory (steps) and values; rhs_evals counts the extra
# evaluations of the dense output the 1 ms analysis sampler reads
head -11 "$TMP/sall" | grep -v '^rhs_evals=' >"$TMP/s11b"
grep -v '^rhs_evals=' "$TMP/s11" >"$TMP/s11c"
expect_same "--summary=all starts with --summary's keys (rhs_evals aside)" "$TMP/s11c" "$TMP/s11b"
$CVTBENCH run --set t_end=1 --metric loss_cvt,peak_twist >"$TMP/sm"
check "--metric prints the keys named, in order" test "$(cut -d= -f1 "$TMP/sm" | paste -sd,)" = "loss_cvt,peak_twist"
check "--metric values are those of --summary=all" \
	equal "$(grep '^loss_cvt=' "$TMP/sm")" "$(grep '^loss_cvt=' "$TMP/sall")"
expect_status "--summary=bogus" 2 $CVTBENCH run --summary=bogus
expect_status "--metric bogus" 2 $CVTBENCH run --metric peak_twst
expect_text "--metric suggests" "$TMP/err" "(did you mean 'peak_twist'?)"

# check is quiet into a pipe
expect_status "check a good file" 0 $CVTBENCH check scenarios/default.scn
check "check prints nothing into a pipe" test ! -s "$TMP/out"
if command -v script >/dev/null 2>&1; then
	script -qec "$CVTBENCH check scenarios/default.scn scenarios/accel-decel.scn" /dev/null >"$TMP/tty" 2>&1
	expect_text "check says ok on a terminal" "$TMP/tty" "ok: 2 files, "
fi

# the bare command takes the workbench's words
expect_status "cvtbench FILE.scn is the workbench" 2 $CVTBENCH "$TMP/bad.scn" --headless --set xx=1
expect_same "cvtbench FILE.scn: the same messages" "$TMP/want" "$TMP/err"
expect_status "cvtbench --frobnicate" 2 $CVTBENCH --frobnicate
expect_text "cvtbench --frobnicate: the workbench's options" "$TMP/err" "unknown option '--frobnicate'"

# no CSV holds -0 (the ratio's rates are -0 at the end of a ramp)
$CVTBENCH run --csv "$TMP/z.csv" --every 0.5 >/dev/null
check "run --csv writes no -0" sh -c "test -s '$TMP/z.csv' && ! grep -qE '(^|,)-0(,|\$)' '$TMP/z.csv'"
check "run --csv writes 0 where the rate stops" grep -q '^21,1,0,0,' "$TMP/z.csv"
$CVTBENCH sweep --vary ct=5 --set t_end=1 --jobs 1 >"$TMP/z-sweep.csv"
check "sweep writes no -0" sh -c "test -s '$TMP/z-sweep.csv' && ! grep -qE '(^|,)-0(,|\$)' '$TMP/z-sweep.csv'"
