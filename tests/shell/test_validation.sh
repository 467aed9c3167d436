# Issue 13, item 5: `check` passed what `run` then refused. Validation now
# follows the ratio schedule's history, so every such conflict is an exit-2
# error at its line and column, in check and in every subcommand's case
# preparation, and nothing runs.
. tests/shell/lib.sh

printf 'ratio 0.5\nat 2 set ratio_max 0.4\nend 10\n' >"$TMP/max.scn"
printf 'ratio 0.5\nat 2 set ratio_min 0.6\nend 10\n' >"$TMP/min.scn"
# hold at t = 5 keeps the ratio of that moment: 0.1 + 5 x 0.05625 = 0.38125
printf 'at 5 hold\nat 6 set ratio_max 0.3\nend 10\n' >"$TMP/hold.scn"

for s in max min hold; do
	f=$TMP/$s.scn
	expect_status "check $s.scn: exit 2" 2 $CVTBENCH check "$f"
	expect_text "... at line 2, column 20" "$TMP/err" "$s.scn:2:20: error: "
	expect_text "... saying the target leaves the range" "$TMP/err" "leaves the ratio target outside the range"
	for cmd in "run" "run --summary" "sweep --vary ct=5,10" "spectrum" "plot --channel v_kmh"; do
		# shellcheck disable=SC2086
		expect_status "$cmd $s.scn: exit 2, nothing runs" 2 $CVTBENCH $cmd "$f"
		expect_text "... the same error" "$TMP/err" "$s.scn:2:20: error: "
		check "... and no output" test ! -s "$TMP/out"
	done
done
expect_text "hold: the ratio at the moment of the hold" "$TMP/err" "ratio 0.38125 is out of range"

# what the run takes, check takes: the target follows ratio_max after an
# accelerate, and a hold below the new maximum stays inside it
printf 'ratio 0.5\nat 2 accelerate\nat 3 set ratio_max 0.4\nend 10\n' >"$TMP/ok1.scn"
printf 'at 1 hold\nat 2 set ratio_max 0.2\nend 10\n' >"$TMP/ok2.scn"
printf 'at 3 set ratio_max 0.5\nat 17 set ratio_max 0.9\nend 20\n' >"$TMP/ok3.scn"
for s in ok1 ok2 ok3; do
	expect_status "check $s.scn: valid" 0 $CVTBENCH check "$TMP/$s.scn"
	expect_status "run $s.scn: runs" 0 $CVTBENCH run "$TMP/$s.scn" --summary
done
# every shipped scenario still checks clean
for f in scenarios/*.scn; do
	expect_status "check $f" 0 $CVTBENCH check "$f"
done

# Issue 19: the parameters fixed at the start (belt_check, start) and those
# that decide the model's parts (ratio_law, clutch, engine curve) are bad
# input after t = 0, at their line and column, before anything runs (the
# sim refused ratio_law during the run, exit 1; belt_check was taken and
# did nothing); at 0 and unchanged values they are taken.
printf 'at 1 set belt_check on\nend 3\n' >"$TMP/belt.scn"
printf 'at 1 set ratio_law forces\nend 3\n' >"$TMP/law.scn"
printf 'set clutch on\nat 1 set start standstill\nend 3\n' >"$TMP/start.scn"
for s in belt:1:21:"it is fixed at the start" law:1:20:"it decides the model's parts" start:2:16:"it is fixed at the start"; do
	name=${s%%:*} rest=${s#*:}
	pos=${rest%:*} why=${rest##*:}
	f=$TMP/$name.scn
	expect_status "check $name.scn: exit 2" 2 $CVTBENCH check "$f"
	expect_text "... at $pos, saying why" "$TMP/err" "$name.scn:$pos: error: "
	expect_text "... $why" "$TMP/err" "cannot change after the run has started ($why)"
	expect_status "run --csv $name.scn: exit 2" 2 $CVTBENCH run "$f" --csv "$TMP/$name.csv"
	check "... and no CSV" test ! -e "$TMP/$name.csv"
done
printf 'at 0 set belt_check on\nat 1 set belt_check on\nat 2 set engine torque\nend 3\n' >"$TMP/fine.scn"
expect_status "belt_check at 0, the same value later, engine power -> torque: runs" 0 \
	$CVTBENCH run "$TMP/fine.scn" --summary

# Issue 24, item 11: under the forces law the ratio commands and rate do
# not apply; `check` passed them and `run` refused them (exit 1), or took
# them silently (`set rate` at t = 0, --set rate). One rule
# (cvt_forces_refuses), applied at validation: exit 2 with file:line:col
# in check, run, sweep and the workbench, before anything runs.
preset=scenarios/vehicles/scooter-125.scn
n=0
for cmd in "accelerate:2:1" "at 3 ratio 0.5:2:12" "at 3 set rate *2:2:15" "at 0 hold:2:1" \
	"set rate 0.1:2:10" "at 4 decelerate:2:1"; do
	n=$((n + 1))
	text=${cmd%:*:*} pos=${cmd#"$text"}
	printf 'include %s\n%s\nend 6\n' "$CVT_TOP/$preset" "$text" >"$TMP/forces$n.scn"
	for front in check run "tui --headless --dump /dev/null" "sweep --vary throttle=1 --metric t_0_50 --jobs 1"; do
		# shellcheck disable=SC2086
		expect_status "forces law, '$text': $front exits 2" 2 $CVTBENCH $front "$TMP/forces$n.scn"
		expect_text "... at its line and column, with the reason" "$TMP/err" \
			"forces$n.scn$pos: error: "
		expect_text "... the reason" "$TMP/err" "does not apply with ratio_law = forces"
	done
done
expect_status "forces law, --set rate=0.1: exit 2" 2 $CVTBENCH run "$preset" --set rate=0.1
expect_text "... names the option" "$TMP/err" "--set rate=0.1: rate does not apply with ratio_law = forces"
expect_status "forces law, check --set rate=0.1: exit 2 as well" 2 $CVTBENCH check "$preset" --set rate=0.1
expect_status "forces law, sweep --vary rate=0.1,0.2: exit 2, no point runs" 2 \
	$CVTBENCH sweep "$preset" --vary rate=0.1,0.2 --jobs 1
check "... and no CSV" test ! -s "$TMP/out"
expect_status "--set ratio_law=forces with --set rate: exit 2" 2 $CVTBENCH run --set ratio_law=forces --set rate=0.2
# the neighbours: the schedule law takes them; a sweep that varies the law
# refuses rate only at its forces points (their error column)
printf 'set rate 0.2\nat 1 accelerate\nat 2 set rate *2\nend 3\n' >"$TMP/schedule-rate.scn"
expect_status "the schedule law takes set rate and accelerate" 0 $CVTBENCH check "$TMP/schedule-rate.scn"
expect_status "a sweep over both laws with rate runs (exit 1: the forces points fail)" 1 \
	$CVTBENCH sweep "$preset" --vary ratio_law=schedule,forces --vary rate=0.1 --set t_end=0.5 --metric top_speed_kmh --jobs 1
check "... the schedule point has its value" grep -q "^schedule,0.1,[0-9.]*,$" "$TMP/out"
check "... the forces point its reason" grep -q "^forces,0.1,,.*rate does not apply" "$TMP/out"

# Issue 24, item 12: a constraint's error at the line that made it fail
# (the last command, or --set, that set one of its parameters), naming the
# others involved; the shortest round-trip numbers; an idle above the
# engine curve's cut-off refused.
printf 'include %s\nset r_shoe 100\nend 6\n' "$CVT_TOP/$preset" >"$TMP/shoe.scn"
expect_status "r_shoe outside the drum after an include: exit 2" 2 $CVTBENCH check "$TMP/shoe.scn"
expect_text "... at the set r_shoe line (not the include's)" "$TMP/err" \
	"shoe.scn:2:12: error: clutch: shoe radius 100 mm must lie inside the drum (62.5 mm) (with R_drum ("
printf 'set clutch on\nset r_shoe 100\nend 6\n' >"$TMP/shoe2.scn"
expect_status "... and without an include" 2 $CVTBENCH run "$TMP/shoe2.scn"
expect_text "... has its line too, and the clutch that brings the constraint" "$TMP/err" \
	"shoe2.scn:2:12: error: clutch: shoe radius 100 mm must lie inside the drum (62.5 mm) (with clutch (${TMP}/shoe2.scn:1))"
expect_status "the sweep's points: the error column names the setting" 1 \
	$CVTBENCH sweep --set clutch=on --set start=rolling --vary r_shoe=50,70 --set t_end=0.2 --metric peak_twist --jobs 1
check "... the point's r_shoe, with the clutch from --set" grep -qxF -- '70,,--set r_shoe=70: clutch: shoe radius 70 mm must lie inside the drum (62.5 mm) (with clutch (--set clutch=on))' "$TMP/out"
printf 'include %s\nset ratio_max 0.3846154\nend 2\n' "$CVT_TOP/$preset" >"$TMP/range.scn"
expect_status "an empty ratio range: exit 2" 2 $CVTBENCH check "$TMP/range.scn"
expect_text "... its numbers in the shortest round-trip form (not 0.384615 .. 0.384615)" "$TMP/err" \
	"range.scn:2:15: error: variator: ratio range 0.3846154 .. 0.3846154 must be positive and increasing"
printf 'engine_curve 100:6 200:7\nset engine curve\nset clutch on\nset n_idle 20000\nend 2\n' >"$TMP/idle.scn"
expect_status "an idle above the curve's cut-off: exit 2" 2 $CVTBENCH check "$TMP/idle.scn"
expect_text "... at the n_idle line, with the cut-off" "$TMP/err" \
	"idle.scn:4:12: error: n_idle = 20000 rpm is at or above the engine curve's cut-off, 400 rpm (its last point, 200 rpm, + n_cut_band, 200 rpm)"
printf 'engine_curve 1000:6 2000:7\nset engine curve\nset clutch on\nset n_idle 2100\nend 1\n' >"$TMP/idle-ok.scn"
expect_status "an idle inside the limiter's band is taken" 0 $CVTBENCH check "$TMP/idle-ok.scn"
