# The workbench in scripted headless mode: golden screens, keys, the prompt,
# playback, save/csv/record, and the simulation against `cvtbench run`.
# Golden screens live in tests/golden/tui-*.txt; CVT_UPDATE_GOLDEN=1
# rewrites them (review the diff before committing).
. tests/shell/lib.sh

export LC_ALL=C.UTF-8 XDG_STATE_HOME="$TMP/state" XDG_CONFIG_HOME="$TMP/config"
unset NO_COLOR
tui() { "$CVTBENCH" tui --headless "$@"; }

# row N (1-based) of a dump
row() { sed -n "$1p" "$2"; }
# the status line that holds NAME
# (the shell's own read: a sed and a grep for each of 45 calls were ~0.5 s)
status_has() { # NAME FILE TEXT
	_n=0 _in=1
	while [ "$_n" -lt 4 ] && IFS= read -r _l; do
		_n=$((_n + 1))
		case $_l in *"$3"*) _in=0 && break ;; esac
	done <"$2"
	if [ "$_in" -eq 0 ]; then ok "$1"; else
		not_ok "$1 (no '$3' in the status)"; sed -n '1,4p' "$2" | sed 's/^/#   /'
	fi
}

# ---- golden screens ----
tui --keys '<Wait:2>' --dump "$TMP/default" 2>"$TMP/err"
golden tui-default-100x32.txt "$TMP/default"
check "default screen has 32 rows" test "$(wc -l <"$TMP/default")" -eq 32
status_has "status shows t = 2 s" "$TMP/default" "t 2.00 s"
for title in "velocity v_kmh (km/h)" "wheel torque T_s (N*m)" "pulley radii (mm)"; do
	expect_text "default layout shows '$title'" "$TMP/default" "$title"
done
expect_text "pulley chart has a legend" "$TMP/default" "rp  "
expect_text "time axis labelled" "$TMP/default" "20s"
check "braille dots in a UTF-8 locale" grep -q "$(printf '\342\240')" "$TMP/default"
for item in "speed 1x" "rtf 1.00" RUNNING "default case" "rate 0.05625 1/s" "load smooth" \
	"ct 5" "kt 320" "eta 0.75" "km/h" "rpm" "N*m" "twist"; do
	status_has "status shows '$item'" "$TMP/default" "$item"
done
# the short panel leaves the engine mode and the parameters to P (panel full)
check "the short panel leaves the engine mode out" sh -c "! sed -n 1,4p '$TMP/default' | grep -qF 'engine power'"
tui --keys 'P<Wait:2>' --dump "$TMP/full"
status_has "P (panel full) shows the engine mode" "$TMP/full" "engine power"

tui --ascii --keys '<Wait:2>' --dump "$TMP/ascii"
golden tui-ascii-100x32.txt "$TMP/ascii"
check "--ascii screen is pure ASCII" test "$(LC_ALL=C grep -c '[^ -~]' "$TMP/ascii")" -eq 0
tui --keys 'b<Wait:2>' --dump "$TMP/b"
expect_text "b says what it did" "$TMP/b" "ASCII charts"
sed 31d "$TMP/b" >"$TMP/b.charts"; sed 31d "$TMP/ascii" >"$TMP/ascii.charts"
expect_same "b toggles braille to ASCII" "$TMP/ascii.charts" "$TMP/b.charts"

tui --keys '<Wait:1><Up><Up>2]]<Wait:1>' --dump "$TMP/keys"
golden tui-keys-100x32.txt "$TMP/keys"
status_has "Up Up: rate *1.25 twice" "$TMP/keys" "rate 0.08789 1/s"
status_has "2: rough load" "$TMP/keys" "load rough"
status_has "] ]: ct 7" "$TMP/keys" "ct 7"
sed -n '/wheel torque/,/pulley/p' "$TMP/default" >"$TMP/torque.smooth"
sed -n '/wheel torque/,/pulley/p' "$TMP/keys" >"$TMP/torque.keys"
check "torque chart differs from the smooth run" test "$(cat "$TMP/torque.smooth")" != "$(cat "$TMP/torque.keys")"

tui --keys '<Wait:1>:set ct 12<Enter><Wait:1>' --dump "$TMP/prompt"
golden tui-prompt-100x32.txt "$TMP/prompt"
status_has ":set ct 12 takes effect" "$TMP/prompt" "ct 12"

tui --keys '<Wait:1>:set ct 1' --dump "$TMP/typing"
check "the prompt line shows what is typed" test "$(row 32 "$TMP/typing")" = ":set ct 1"

tui --keys '<Wait:1>:set ct =-1<Enter><Wait:1>' --dump "$TMP/perr"
golden tui-prompt-error-100x32.txt "$TMP/perr"
printf 'set ct =-1\n' >"$TMP/bad.scn"
$CVTBENCH run "$TMP/bad.scn" 2>"$TMP/bad.err" >/dev/null
want=$(sed 's/^.*: error: //' "$TMP/bad.err")
check "prompt error in the words of headless errors ($want)" equal "$(row 31 "$TMP/perr")" "$want"
status_has "nothing changes on an error" "$TMP/perr" "ct 5 "
tui --keys ':set ct -10<Enter><Wait:0.1>' --dump "$TMP/rel"
expect_text "relative value out of range is refused" "$TMP/rel" "ct = -5 is out of range"
tui --keys ':set rat 3<Enter>' --dump "$TMP/typo"
expect_text "unknown parameter suggests" "$TMP/typo" "unknown parameter 'rat' (did you mean 'rate'?)"

tui --keys '<Wait:1>?' --dump "$TMP/help"
golden tui-help-100x32.txt "$TMP/help"
expect_text "help lists the Up key" "$TMP/help" "<Up>      set rate *1.25"
expect_text "help lists q" "$TMP/help" "q         quit"
tui --keys '?x<Wait:0.1>' --dump "$TMP/help2"
check "any key closes help" test "$(grep -c 'any key closes' "$TMP/help2")" -eq 0
tui --keys ':help kt<Enter>' --dump "$TMP/helpkt"
expect_text "help TOPIC shows a parameter" "$TMP/helpkt" "kt = 320 N*m/rad"

tui --size 50x15 --keys '<Wait:1>' --dump "$TMP/small"
golden tui-small-50x15.txt "$TMP/small"
expect_text "too small says so" "$TMP/small" "terminal too small: 50x15"
tui --keys '<Resize:50x15><Wait:1><Resize:100x32>' --dump "$TMP/back"
expect_text "resizing back restores the layout" "$TMP/back" "pulley radii (mm)"
tui --keys '<Resize:80x24><Wait:1>' --dump "$TMP/r80"
check "resize to 80x24 relays out" test "$(wc -l <"$TMP/r80")" -eq 24
expect_text "80x24 still shows the torque chart" "$TMP/r80" "wheel torque"

tui --keys 'c<Wait:1>' --dump "$TMP/l2"
golden tui-layout2-100x32.txt "$TMP/l2"
for title in "spring twist (rad)" "speed ratio" "belt angle delta_deg (deg)" "primary speed n_p_rpm (rpm)"; do
	expect_text "layout 2 shows '$title'" "$TMP/l2" "$title"
done
tui --keys 'cc<Wait:1>' --dump "$TMP/l3"
for title in "power (kW)" "road load T_ex (N*m)" "axial sheave speeds (mm/s)"; do
	expect_text "layout 3 shows '$title'" "$TMP/l3" "$title"
done
tui --keys 'cccc<Wait:1>' --dump "$TMP/l4"
expect_text "c cycles back to the first layout" "$TMP/l4" "pulley radii (mm)"

# ---- the mechanical CVT (issue 11): shift curve, throttle, clutch, belt ----
scooter=scenarios/vehicles/scooter-125.scn
for size in 100x32 140x45; do
	tui --size "$size" "$scooter" --keys '<Wait:20>ccc' --dump "$TMP/shift-$size"
	golden "tui-shift-$size.txt" "$TMP/shift-$size"
done
expect_text "layout 4 is the shift curve" "$TMP/shift-100x32" "shift curve n_p_rpm vs v_kmh (rpm)"
expect_text "the shift curve's x axis is the speed" "$TMP/shift-100x32" "km/h"
tui "$scooter" --keys '<Wait:3>' --dump "$TMP/sc"
expect_text "status: throttle readout" "$TMP/sc" "throttle 100 %"
expect_text "status: the clutch's state and torques" "$TMP/sc" "clutch locked"
check "status: the mechanical CVT's panel is one line" test "$(sed -n 3p "$TMP/sc")" = "velocity v_kmh (km/h)"
for item in "rpm" "km/h" "ratio 0." "belt 0."; do
	expect_text "status: the short panel has '$item'" "$TMP/sc" "$item"
done
tui "$scooter" --keys 'P<Wait:3>' --dump "$TMP/scfull"
expect_text "status: P shows the forces" "$TMP/scfull" "F_p/F_p*"
expect_text "status: P shows the parameters away from default" "$TMP/scfull" "m_roller 10 g"
tui "$scooter" --keys '<Wait:1>--<Wait:1>' --dump "$TMP/thr"
expect_text "- lowers the throttle" "$TMP/thr" "throttle 80 %"
tui "$scooter" --keys '<Wait:1><Up>' --dump "$TMP/up"
expect_text "rate keys are refused in the forces law, with the reason" "$TMP/up" "does not apply with ratio_law = forces"
tui "$scooter" --keys '<Wait:1>:set mu_belt 0.05<Enter><Wait:1>' --dump "$TMP/belt"
expect_text "belt_use > 1 shows a warning" "$TMP/belt" "BELT SLIPS"
tui --keys '<Wait:2>:chart n_p_rpm vs v_kmh<Enter><Wait:1>' --dump "$TMP/xy"
expect_text "chart Y vs X draws an X-Y chart" "$TMP/xy" "km/h"
expect_text "chart Y vs X says what it shows" "$TMP/xy" "n_p_rpm vs v_kmh"
tui --keys ':chart twist power_wheel<Enter><Wait:1>' --dump "$TMP/chart"
expect_text "chart CHANNEL... shows those channels" "$TMP/chart" "power_wheel (kW)"
expect_text "chart CHANNEL... first chart" "$TMP/chart" "twist (rad)"
tui --keys ':layout 9<Enter>' --dump "$TMP/l9"
expect_text "layout N checks N" "$TMP/l9" "there is no layout 9"

# ---- the workbench says what it did (issue 12) ----
# stacked charts share one left margin, so their time axes line up
# golden screens of what this shows, at three terminal sizes
keys_show='<Wait:1>:set ct 12<Enter>:set grade =3<Enter>:show<Enter>'
keys_log='<Wait:1>>>>]<Wait:4>l'
keys_marks='<Wait:1>]<Wait:1>'
keys_cursor='<Wait:3><Left><Left><Left>'
for size in 80x24 140x45 200x60; do
	tui --size "$size" --keys '<Wait:2>' --dump "$TMP/axes-$size"
	golden "tui-axes-$size.txt" "$TMP/axes-$size"
	tui --size "$size" --no-color --keys '<Wait:2>' --dump "$TMP/nocolor-$size"
	golden "tui-nocolor-$size.txt" "$TMP/nocolor-$size"
	tui --size "$size" --keys "$keys_show" --dump "$TMP/show-$size"
	golden "tui-show-$size.txt" "$TMP/show-$size"
	tui --size "$size" scenarios/live-changes.scn --frame-step 0.1 --keys "$keys_log" --dump "$TMP/log-$size"
	golden "tui-log-$size.txt" "$TMP/log-$size"
	tui --size "$size" --keys "$keys_marks" --dump "$TMP/marks-$size"
	golden "tui-marks-$size.txt" "$TMP/marks-$size"
	tui --size "$size" --keys "$keys_cursor" --dump "$TMP/cursor-$size"
	golden "tui-cursor-$size.txt" "$TMP/cursor-$size"
	n=$(grep -c '0s ' "$TMP/axes-$size")
	cols=$(grep '^ *0s ' "$TMP/axes-$size" | awk '{ print index($0, "0s") }' | sort -u | wc -l)
	check "$size: $n time axes, all starting in one column" test "$n" -ge 3 -a "$cols" -eq 1
done
tui --size 140x45 --keys 'c<Wait:2>' --dump "$TMP/axes-l2"
check "layout 2 at 140x45: the two columns each align" test \
	"$(grep '0s ' "$TMP/axes-l2" | awk '{ print index($0, "0s") }' | sort -u | wc -l)" -eq 1
# without colour, each line of a chart has its own style, in the legend too
tui --no-color --keys '<Wait:2>' --dump "$TMP/nocolor"
legend=$(grep 'pulley radii' "$TMP/nocolor")
rp=$(printf '%s\n' "$legend" | sed 's/.*  \(..\) rp .*/\1/'); rs=$(printf '%s\n' "$legend" | sed 's/.* \(..\) rs$/\1/')
check "--no-color: rp and rs have different legend glyphs ('$rp' '$rs')" test "$rp" != "$rs"
tui --no-color --ascii --keys '<Wait:2>' --dump "$TMP/nocolor-ascii"
expect_text "--no-color --ascii: rp and rs legends differ" "$TMP/nocolor-ascii" "* rp  + rs"
# show and help give the current value beside the default
tui --keys "$keys_show" --dump "$TMP/show"
expect_text "show lists changed parameters with their defaults" "$TMP/show" "grade = 3 % (default 0), allowed [-50, 50]"
tui --keys '<Wait:1>:set ct 12<Enter>:help ct<Enter>' --dump "$TMP/helpct"
expect_text "help NAME shows the current value" "$TMP/helpct" "ct = 12 N*m*s/rad (default 5)"
tui --keys ':set grade =3<Enter><Wait:0.1>P' --dump "$TMP/grade"
status_has "a parameter set away from its default is in the full panel" "$TMP/grade" "grade 3 %"
tui --keys ':set grade =3<Enter><Wait:0.1>' --dump "$TMP/grade-short"
check "the short panel leaves it out" sh -c "! sed -n 1,4p '$TMP/grade-short' | grep -qF 'grade 3 %'"
tui --keys ':set grade<Enter>' --dump "$TMP/setalone"
check "set NAME alone shows the value" test "$(row 31 "$TMP/setalone")" = "grade = 0 % (the default), allowed [-50, 50]"
tui --keys ':set ct 12<Enter><Wait:0.1>' --dump "$TMP/said"
check ":set answers with old -> new" test "$(row 31 "$TMP/said")" = "ct 5 -> 12 N*m*s/rad"
tui --keys '<Up><Wait:0.1>' --dump "$TMP/said"
check "Up answers" test "$(row 31 "$TMP/said")" = "rate 0.05625 -> 0.0703125 1/s"
tui --keys ':window 60<Enter>' --dump "$TMP/said"
check ":window answers" test "$(row 31 "$TMP/said")" = "window 20 -> 60 s"
tui --keys ':layout -1<Enter>' --dump "$TMP/lm"
tui --keys ':layout 99<Enter>' --dump "$TMP/l99"
check "layout -1 and 99 name the same range" equal "$(row 31 "$TMP/lm" | sed 's/.*(//')" "$(row 31 "$TMP/l99" | sed 's/.*(//')"
tui --keys '<Wait:1><Space>n' --dump "$TMP/frame"
check "n says the frame's length" test "$(row 31 "$TMP/frame")" = "one frame: 0.03333 s, t = 1.033 s"
status_has "paused: the frame step is in the status line" "$TMP/frame" "PAUSED (n: 0.03333 s)"
# the event log, with scenario events, keys and t_end
tui scenarios/live-changes.scn --frame-step 0.1 --keys "$keys_log" --dump "$TMP/log"
expect_text "log: a scenario event with its time" "$TMP/log" "5.000 s  scenario   load smooth -> rough"
expect_text "log: a key with its source" "$TMP/log" "key ]      ct 5 -> 6 N*m*s/rad"
expect_text "log: passing t_end" "$TMP/log" "passed t_end = 21 s"
tui scenarios/live-changes.scn --frame-step 0.1 --keys '<Wait:1>:log<Enter><PageUp>' --dump "$TMP/log2"
expect_text ":log opens the log" "$TMP/log2" "event log:"
tui scenarios/live-changes.scn --keys '<Wait:5.1>' --dump "$TMP/ev"
check "a scenario event shows on the message line" test "$(row 31 "$TMP/ev")" = "scenario at 5.000 s: load smooth -> rough"
# event marks where commands took effect; m hides them
tui --keys "$keys_marks" --dump "$TMP/marks"
check "a mark at t = 1 s in every chart" test "$(grep -c '┊' "$TMP/marks")" -ge 6
tui --keys '<Wait:1>]<Wait:1>m' --dump "$TMP/nomarks"
check "m hides the marks" test "$(grep -c '┊' "$TMP/nomarks")" -eq 0
# the cursor and its readout
tui --keys "$keys_cursor" --dump "$TMP/cursor"
expect_text "cursor readout: the time" "$TMP/cursor" "cursor t = 1.800 s"
$CVTBENCH run --csv "$TMP/cursor-run.csv"
v18=$(awk -F, '$1 == 1.8 { printf "%.4g km/h", $13 }' "$TMP/cursor-run.csv")
expect_text "cursor readout: v_kmh at 1.8 s is run's ($v18)" "$TMP/cursor" "v_kmh $v18 ["
tui --keys '<Wait:1>]<Wait:0.1><Left><Left>l' --dump "$TMP/cursorlog"
check "cursor moves only look: they stay out of the event log" sh -c "grep -q 'ct 5 -> 6' '$TMP/cursorlog' && ! grep -q 'cursor at' '$TMP/cursorlog'"
tui --keys '<Wait:3><Left>x' --dump "$TMP/nocursor"
check "x hides the cursor" test "$(grep -c 'cursor t =' "$TMP/nocursor")" -eq 0
# r says what it drops, p replays the scenario from the start
tui scenarios/live-changes.scn --keys '<Wait:1>r' --dump "$TMP/r"
expect_text "r says the scenario's events are dropped" "$TMP/r" "scenario events dropped (p replays it)"
status_has "after r the header says the scenario's rest is dropped" "$TMP/r" "live-changes.scn (rest dropped)"
tui scenarios/live-changes.scn --keys '<Wait:1>r<Wait:1>p<Wait:5.1>' --dump "$TMP/p"
status_has "p replays: the event at 5 s fires again" "$TMP/p" "load rough"
status_has "p replays from t = 0" "$TMP/p" "t 5.10 s"
tui scenarios/live-changes.scn --keys '<Wait:5.1>rl' --dump "$TMP/rlog"
expect_text "the log keeps the run before r" "$TMP/rlog" "scenario   load smooth -> rough"
expect_text "the log has the restart" "$TMP/rlog" "run        restarted at t = 0"
tui --keys 'p' --dump "$TMP/p0"
expect_text "p without a scenario says so" "$TMP/p0" "no scenario is loaded"
# completion lists say how many more; Esc leaves no stale list
tui --size 60x20 --keys ':chart <Tab><Tab>' --dump "$TMP/more"
expect_text "a long completion list says +N more" "$TMP/more" " more"
tui --keys ':chart <Tab><Tab><Esc>' --dump "$TMP/esc"
check "Esc clears the completion list" test "$(grep -c 'completions:' "$TMP/esc")" -eq 0
tui --size 60x20 --keys ':help rate<Enter>' --dump "$TMP/wrap"
check "help wraps at word boundaries" sh -c "! grep -q 'rat$' '$TMP/wrap' && grep -q 'rate = 0.05625' '$TMP/wrap'"

# ---- measured logs and ghosts (issue 20) ----
# a log of the default case with ct 12 (the model has 5), every 0.1 s,
# renamed columns with units the reader converts
$CVTBENCH run --set ct=12 --every 0.1 --csv - 2>/dev/null |
	awk -F, 'NR == 1 { for (k = 1; k <= NF; k++) c[$k] = k; print "Time [ms],Engine RPM,Speed [mph]"; next }
	{ printf "%.0f,%.6f,%.6f\n", 1000 * $c["t"], $c["n_p_rpm"], $c["v_kmh"] / 1.609344 }' >"$TMP/meas.csv"
keys_meas='<Wait:3><Left><Left><Left>'
tui --log "$TMP/meas.csv" --keys "$keys_meas" --dump "$TMP/meas" 2>"$TMP/meas.err"
golden tui-measured-100x32.txt "$TMP/meas"
tui --no-color --log "$TMP/meas.csv" --keys "$keys_meas" --dump "$TMP/meas-nc" 2>/dev/null
golden tui-measured-nocolor-100x32.txt "$TMP/meas-nc"
tui --no-color --ascii --log "$TMP/meas.csv" --keys '<Wait:3>' --dump "$TMP/meas-ascii" 2>/dev/null
expect_text "--log: the points' legend entry (ASCII, no colour)" "$TMP/meas-ascii" "* v_kmh  @ log.v_kmh"
expect_text "--log: the loader says what became what" "$TMP/meas.err" "column 'Speed [mph]' -> log.v_kmh"
expect_text "--log: points and their legend in the speed chart" "$TMP/meas" "• log.v_kmh"
check "--log: points drawn in the speed chart" test "$(sed -n '/velocity v_kmh/,/wheel torque/p' "$TMP/meas" | grep -o '•' | wc -l)" -ge 10
# the readout: model, measured, their difference, against the files themselves
m18=$(awk -F, '$1 == 1800 { printf "%.4g km/h", $3 * 1.609344 }' "$TMP/meas.csv")
expect_text "readout: the log's v_kmh at 1.8 s ($m18)" "$TMP/meas" "log.v_kmh $m18 (model-log "
v18=$(awk -F, '$1 == 1.8 { print $13 }' "$TMP/cursor-run.csv")
d18=$(awk -F, -v v="$v18" '$1 == 1800 { printf "%+.4g", v - $3 * 1.609344 }' "$TMP/meas.csv")
expect_text "readout: model minus log at 1.8 s ($d18)" "$TMP/meas" "(model-log $d18)"
# the shift curve: measured n_p_rpm against measured v_kmh
tui --size 100x32 --log "$TMP/meas.csv" --keys '<Wait:3>ccc' --dump "$TMP/meas-shift" 2>/dev/null
golden tui-measured-shift-100x32.txt "$TMP/meas-shift"
expect_text "shift curve: the log's points in the legend" "$TMP/meas-shift" "• log.n_p_rpm"
# logfile off drops the points: the screen is the one without a log
tui --log "$TMP/meas.csv" --keys '<Wait:3>:logfile off<Enter>' --dump "$TMP/off" 2>/dev/null
tui --keys '<Wait:3>' --dump "$TMP/nolog"
sed 31d "$TMP/off" >"$TMP/off.rest"; sed 31d "$TMP/nolog" >"$TMP/nolog.rest"
expect_same "logfile off: the screen without a log" "$TMP/nolog.rest" "$TMP/off.rest"
check "logfile off says so" test "$(row 31 "$TMP/off")" = "measured log $TMP/meas.csv dropped"
# logfile FILE loads one while running, and a bad one is refused with its place
tui --keys "<Wait:3>:logfile $TMP/meas.csv<Enter>" --dump "$TMP/on" 2>/dev/null
sed -n '/velocity v_kmh/,/wheel torque/p' "$TMP/on" | sed 1d >"$TMP/on.charts"
check "logfile FILE draws the points" test "$(grep -o '•' "$TMP/on.charts" | wc -l)" -ge 10
expect_text "logfile FILE says what it read" "$TMP/on" "measured log $TMP/meas.csv: 211 rows, offset 0 s"
printf 'time,rpm\n0,1000\n1,abc\n' >"$TMP/badlog.csv"
tui --keys ":logfile $TMP/badlog.csv<Enter>" --dump "$TMP/bad" 2>/dev/null
expect_text "logfile: a bad cell is named file:line:col" "$TMP/bad" "$TMP/badlog.csv:3:3"
tui --map n_p_rpm=x --dump "$TMP/nomap" 2>"$TMP/nomap.err"; st=$?
check "tui --map without --log: exit 2, said ($st)" sh -c "test $st -eq 2 && grep -q -- '--map goes with --log' '$TMP/nomap.err'"
tui --log "$TMP/badlog.csv" --dump "$TMP/badstart" 2>"$TMP/badstart.err"; st=$?
check "tui --log of a bad log: exit 2 with file:line:col, no screen ($st)" \
	sh -c "test $st -eq 2 && grep -q '$TMP/badlog.csv:3:3' '$TMP/badstart.err' && ! test -s '$TMP/badstart'"
tui --keys ':logfile o<Tab>' --dump "$TMP/lftab"
check "logfile completes 'off'" test "$(row 32 "$TMP/lftab")" = ":logfile off"

# ghosts: g pins the run, drawn under the live one after a change and a restart
keys_ghost='<Wait:3>g:set ct 12<Enter>r<Wait:3><Left><Left><Left>'
tui --keys "$keys_ghost" --dump "$TMP/ghost"
golden tui-ghost-100x32.txt "$TMP/ghost"
tui --no-color --keys "$keys_ghost" --dump "$TMP/ghost-nc"
golden tui-ghost-nocolor-100x32.txt "$TMP/ghost-nc"
status_has "the status counts the ghosts" "$TMP/ghost" "ghosts 1 (dim)"
# in the shift curve: the 10 g run pinned, the 8 g run shifts higher over it
for nc in "" --no-color; do
	tui $nc "$scooter" --keys '<Wait:6>g:set m_roller 8<Enter>r<Wait:6>ccc' --dump "$TMP/gshift$nc"
	golden "tui-ghost-shift${nc:+-nocolor}-100x32.txt" "$TMP/gshift$nc"
done
tui --no-color --ascii --keys "$keys_ghost" --dump "$TMP/ghost-ascii"
tui --no-color --ascii --keys '<Wait:3>:set ct 12<Enter>r<Wait:3><Left><Left><Left>' --dump "$TMP/noghost-ascii"
dots() { sed -n '/wheel torque/,/pulley/p' "$1" | sed 1d | grep -o '\.' | wc -l; }
check "without colour an ASCII ghost is dotted ($(dots "$TMP/ghost-ascii") dots, none without it)" \
	test "$(dots "$TMP/ghost-ascii")" -ge 3 -a "$(dots "$TMP/noghost-ascii")" -eq 0
g18=$(awk -F, '$1 == 1.8 { printf "%.4g km/h", $13 }' "$TMP/cursor-run.csv")
expect_text "readout: the ghost's v_kmh at 1.8 s is the first run's ($g18)" "$TMP/ghost" "ghost1 $g18"
tui --keys '<Wait:1>g<Wait:1>g<Wait:1>g<Wait:1>g' --dump "$TMP/g4"
check "a fourth ghost replaces the oldest and says so" test "$(row 31 "$TMP/g4")" = \
	"ghost 4 pinned at t = 4.00 s (3 of 3); ghost 1 (pinned at t = 1.00 s), the oldest, replaced"
tui --keys '<Wait:1>g<Wait:1>gG' --dump "$TMP/gclear"
check "G clears the ghosts" test "$(row 31 "$TMP/gclear")" = "2 ghosts cleared"
tui --keys '<Wait:1>g<Wait:1>g:ghost list<Enter>' --dump "$TMP/glist"
check "ghost list" test "$(row 31 "$TMP/glist")" = "2 ghosts: ghost 1 (t = 1.00 s), ghost 2 (t = 2.00 s)"
# ghost compare: each number is the summary's, as `run` prints it
tui --size 120x40 --keys '<Wait:3>g:set ct 12<Enter>r<Wait:3>:ghost compare<Enter>' --dump "$TMP/gcmp"
golden tui-ghost-compare-120x40.txt "$TMP/gcmp"
$CVTBENCH run --set t_end=3 --summary >"$TMP/sum5" 2>/dev/null
$CVTBENCH run --set t_end=3 --set ct=12 --summary >"$TMP/sum12" 2>/dev/null
# peaks and their times are exact; a final value is the workbench's at its
# frame (the interpolant's), `run`'s exactly at t_end: the same to 1e-8
for key in peak_torque t_peak_torque peak_twist t_peak_twist distance final_speed_kmh final_primary_rpm final_torque; do
	line=$(grep "│ $key (" "$TMP/gcmp" | sed 's/^.*│ \('"$key"' (\)/\1/; s/ *│.*$//')
	live=$(printf '%s\n' "$line" | awk '{ print $(NF-1) }'); ghost=$(printf '%s\n' "$line" | awk '{ print $NF }')
	want5=$(val "$key" "$TMP/sum5"); want12=$(val "$key" "$TMP/sum12")
	case $key in
	peak_*|t_peak_*)
		check "ghost compare: $key of the ghost is run's ($ghost = $want5)" equal "$ghost" "$want5"
		check "ghost compare: $key of the live run is run's ($live = $want12)" equal "$live" "$want12" ;;
	*)
		check "ghost compare: $key of the ghost is run's ($ghost ~ $want5)" \
			nums "$ghost" "$want5" -- awk -v a="$ghost" -v b="$want5" 'BEGIN { d = a - b; if (d < 0) d = -d; exit !(d <= 1e-8 * (b < 0 ? -b : b) + 1e-12) }'
		check "ghost compare: $key of the live run is run's ($live ~ $want12)" \
			nums "$live" "$want12" -- awk -v a="$live" -v b="$want12" 'BEGIN { d = a - b; if (d < 0) d = -d; exit !(d <= 1e-8 * (b < 0 ? -b : b) + 1e-12) }' ;;
	esac
done
tui --keys ':ghost c<Tab>' --dump "$TMP/gtab"
expect_text "ghost completes its words" "$TMP/gtab" "completions: clear compare"

# ---- time ----
tui --keys '>><Wait:1>' --dump "$TMP/fast"
status_has "> > doubles the speed twice" "$TMP/fast" "speed 4x"
status_has "4x speed: 1 s of wall time is 4 s" "$TMP/fast" "t 4.00 s"
tui --keys '<lt><lt><lt><lt><Wait:0.1>' --dump "$TMP/slow"
expect_text "speed below 0.1 is refused" "$TMP/slow" "speed"
status_has "slowest speed kept at 0.125" "$TMP/slow" "speed 0.125x"
tui --keys '<Wait:1><Space><Wait:2>' --dump "$TMP/pause"
status_has "space pauses" "$TMP/pause" "PAUSED"
status_has "paused time stands still" "$TMP/pause" "t 1.00 s"
tui --keys '<Wait:1><Space>nnn' --dump "$TMP/step"
status_has "n steps one frame" "$TMP/step" "t 1.10 s"
tui --keys '<Wait:1>]r<Wait:0.5>' --dump "$TMP/restart"
status_has "r restarts from t = 0" "$TMP/restart" "t 0.50 s"
status_has "restart keeps the current parameters" "$TMP/restart" "ct 6"
tui --keys ':at 1 set ct 20<Enter><Wait:0.9>' --dump "$TMP/at1"
tui --keys ':at 1 set ct 20<Enter><Wait:1.1>' --dump "$TMP/at2"
status_has "at T COMMAND waits for T" "$TMP/at1" "ct 5"
expect_text "at T COMMAND says what it queued" "$TMP/at1" "at 1 s: set ct 20"
status_has "at T COMMAND runs at T" "$TMP/at2" "ct 20"

tui --keys 's<Wait:2>' --dump "$TMP/fixed"
expect_text "s: fixed scale" "$TMP/fixed" "fixed scale (keeps zero)"
check "fixed scale shows zero on the velocity axis" sh -c "sed -n '/velocity/,/0s/p' '$TMP/fixed' | grep -q '^ *0┤'"

tui --keys ':window 5<Enter><Wait:8>' --dump "$TMP/win"
check "window 5 slides the time axis to 3..8 s" sh -c "grep -q '^ *3s .* 8s\$' '$TMP/win'"
tui --frame-step 0.5 --keys ':window 100<Enter>:speed 50<Enter><Wait:3>' --dump "$TMP/win100"
check "window 100 keeps 100 s of history in the same ring buffer" sh -c "grep -q ' 60s .* 140s\$' '$TMP/win100'"
tui --frame-step 0.5 --keys ':window 100<Enter>:speed 50<Enter><Wait:3>:csv '"$TMP"'/w100.csv<Enter>' --dump /dev/null
check "csv of a 100 s window spans it (50 to 150 s)" awk -F, 'NR == 2 { a = $1 } END { exit !(a >= 50 && a < 50.05 && $1 > 149.9) }' "$TMP/w100.csv"

# every default key does what the help says
tui --keys '<Wait:1>h<Wait:0.5>' --dump "$TMP/hold"
check "h holds the ratio (target = current)" sh -c "sed -n 2p '$TMP/hold' | grep -q 'ratio \([0-9.]*\) → \1 '"
tui --keys '<Wait:1>d<Wait:0.1>' --dump "$TMP/dec"
status_has "d: decelerate (target ratio_min)" "$TMP/dec" "→ 0.100"
tui --keys '<Wait:1>da<Wait:0.1>' --dump "$TMP/acc"
status_has "a: accelerate (target ratio_max)" "$TMP/acc" "→ 1.000"
tui --keys '3<Wait:0.1>' --dump "$TMP/k3"
status_has "3: irregular load" "$TMP/k3" "load irregular"
tui --keys '31<Wait:0.1>' --dump "$TMP/k1"
status_has "1: smooth load" "$TMP/k1" "load smooth"
tui --keys '[<Wait:0.1>' --dump "$TMP/kb"
status_has "[: ct 4" "$TMP/kb" "ct 4 "
tui --keys '}}<Wait:0.1>' --dump "$TMP/kt"
status_has "} }: kt *1.1 twice" "$TMP/kt" "kt 387.2 "
tui --keys '{<Wait:0.1>' --dump "$TMP/kt2"
status_has "{: kt /1.1" "$TMP/kt2" "kt 290.909 "
tui --keys '<Down><Wait:0.1>' --dump "$TMP/down"
status_has "Down: rate /1.25" "$TMP/down" "rate 0.045 1/s"

printf '# a key script\n<Wait:1>2\n]]\n# comment lines are skipped\n<Wait:1>\n' >"$TMP/script"
tui --script "$TMP/script" --dump "$TMP/scripted"
tui --keys '<Wait:1>2]]<Wait:1>' --dump "$TMP/inline"
expect_same "--script FILE is the same as --keys" "$TMP/inline" "$TMP/scripted"

# ---- keys, bindings, init file, completion, history ----
tui --keys ':bind x set ct 15<Enter>x<Wait:0.1>' --dump "$TMP/bind"
status_has "bind KEY COMMAND rebinds" "$TMP/bind" "ct 15"
tui --keys 'Z' --dump "$TMP/unbound"
expect_text "unbound key says so" "$TMP/unbound" "key Z is not bound"
mkdir -p "$TMP/config/cvtbench"
printf '# my keys\nbind x set kt 400\nset ct 9\n' >"$TMP/config/cvtbench/init.scn"
tui --keys 'x<Wait:0.1>' --dump "$TMP/init"
status_has "init.scn binds keys" "$TMP/init" "kt 400"
status_has "init.scn sets parameters" "$TMP/init" "ct 9"
tui --no-init --keys 'x<Wait:0.1>' --dump "$TMP/noinit"
status_has "--no-init skips it" "$TMP/noinit" "ct 5 "
printf 'bind x set bogus 1\n' >"$TMP/config/cvtbench/init.scn"
tui --keys '' --dump "$TMP/badinit"
expect_text "a bad init file is reported, not fatal" "$TMP/badinit" "init file ignored"
rm -f "$TMP/config/cvtbench/init.scn"

tui --keys ':set c<Tab>' --dump "$TMP/tab"
expect_text "Tab lists parameter completions" "$TMP/tab" "completions: c_q cd clutch crr ct"
tui --keys ':set engi<Tab>o<Tab>' --dump "$TMP/tab2"
check "Tab completes parameter and word" test "$(row 32 "$TMP/tab2")" = ":set engine off"
tui --keys ':acc<Tab>' --dump "$TMP/tab3"
check "Tab completes commands" test "$(row 32 "$TMP/tab3")" = ":accelerate"
tui --keys ':chart v_<Tab>' --dump "$TMP/tab4"
check "Tab completes channels" test "$(row 32 "$TMP/tab4")" = ":chart v_kmh"

rm -rf "$TMP/state"
tui --keys ':set ct 11<Enter>' --dump /dev/null
tui --keys ':<Up>' --dump "$TMP/hist"
check "history across sessions (Up recalls)" test "$(row 32 "$TMP/hist")" = ":set ct 11"
check "history file is mode 600" test "$(stat -c %a "$TMP/state/cvtbench/history")" = 600
# readline 8.2's callback interface crashed when a prefix key (C-x) ended an
# incremental search (found by the key storm): now C-x just ends the search
expect_status "C-r search ended by C-x does not crash" 0 "$CVTBENCH" tui --headless \
	--keys ':abc<C-r><C-x>a<C-s><C-x>u<Enter>' --dump /dev/null
tui --keys ':set ct 11<Enter>]<Wait:0.1>:<C-r>ct 1<C-x><Enter><Wait:0.1>' --dump "$TMP/isearch"
status_has "C-r finds the last command, C-x ends the search, Enter runs it" "$TMP/isearch" "ct 11"
# in the C locale too, characters beyond ASCII are text at the prompt, not
# Meta keys (U+010A is the bytes c4 8a: Meta-D, then Meta-C-j, which would
# switch readline to vi mode)
LC_ALL=C tui --keys "$(printf ':abc\304\212x')" --dump "$TMP/meta"
check "C locale: U+010A is typed as text at the prompt" test "$(row 32 "$TMP/meta")" = "$(printf ':abc\304\212x')"
tui --keys ':set ct 1<Left><Left><BackSpace>k<End>3<Esc>' --dump "$TMP/edit"
check "Esc closes the prompt" eval 'rows 32 "$TMP/edit" && test "$(row 32 "$TMP/edit" | cut -c1)" != ":"'
tui --keys ':set ct 1<Left><Left><BackSpace>k<End>3' --dump "$TMP/edit2"
check "readline editing: Left, Backspace, End" test "$(row 32 "$TMP/edit2")" = ":set ck 13"

# ---- simulation against cvtbench run ----
tui --keys '<Wait:3>:csv '"$TMP"'/tui.csv<Enter>' --dump /dev/null
$CVTBENCH run --csv "$TMP/run.csv"
check "csv FILE writes the window (300 samples)" test "$(wc -l <"$TMP/tui.csv")" -eq 301
check "csv header is run's" equal "$(head -1 "$TMP/tui.csv")" "$(head -1 "$TMP/run.csv")"
same_rows() { # A B: every row of A is a row of B (same t, same values)
	awk -F, 'NR == FNR { row[$1] = $0; next } FNR > 1 { n++; if (row[$1] != $0) bad++ }
		END { exit !(n > 0 && bad == 0) }' "$2" "$1"
}
check "TUI history equals cvtbench run at the same times" same_rows "$TMP/tui.csv" "$TMP/run.csv"
# the status numbers at t = 2 against the CSV row at t = 2
v=$(awk -F, '$1 == 2 { printf "%.1f km/h", $13 }' "$TMP/run.csv")
np=$(awk -F, '$1 == 2 { printf "%.0f rpm", $11 }' "$TMP/run.csv")
ts=$(awk -F, '$1 == 2 { printf "%.1f N*m", $17 }' "$TMP/run.csv")
status_has "status velocity equals run's ($v)" "$TMP/default" "v $v"
status_has "status primary speed equals run's ($np)" "$TMP/default" "n_p $np"
status_has "status torque equals run's ($ts)" "$TMP/default" "T_s $ts"

cat >"$TMP/play.scn" <<'EOF'
# playback: these fire at their times in the workbench too
at 0.5 set ct 20
at 1 load irregular
at 1.5 ratio 0.4
at 2.2 set rate *2
EOF
tui "$TMP/play.scn" --keys '<Wait:3>:csv '"$TMP"'/play.csv<Enter>' --dump "$TMP/play"
$CVTBENCH run "$TMP/play.scn" --csv "$TMP/play-run.csv"
check "scenario playback equals cvtbench run" same_rows "$TMP/play.csv" "$TMP/play-run.csv"
status_has "scenario name in the status" "$TMP/play" "play.scn"
status_has "played commands took effect" "$TMP/play" "load irregular"
tui scenarios/live-changes.scn --frame-step 0.05 --keys '>><Wait:3>:csv '"$TMP"'/live.csv<Enter>' --dump /dev/null
$CVTBENCH run scenarios/live-changes.scn --csv "$TMP/live-run.csv"
check "live-changes.scn at 4x with 20 frames/s equals cvtbench run" same_rows "$TMP/live.csv" "$TMP/live-run.csv"

# save FILE: commands given while running replay exactly
tui --keys '<Wait:0.5><Up>2<Wait:0.5>]]<Wait:0.4>3:set kt *1.5<Enter><Wait:0.6>:save '"$TMP"'/saved.scn<Enter>:csv '"$TMP"'/saved-tui.csv<Enter>' --dump /dev/null
$CVTBENCH check "$TMP/saved.scn" >/dev/null 2>&1
check "save FILE writes a valid scenario" test $? -eq 0 -a -s "$TMP/saved.scn"
check "saved scenario uses %.17g times" grep -q '^at 0\.5[0-9]* set rate =0.0703125$' "$TMP/saved.scn"
$CVTBENCH run "$TMP/saved.scn" --csv "$TMP/saved-run.csv"
close_rows() { # A B TOL: rows of A match B's at the same t within TOL relative
	awk -F, -v tol="$3" 'NR == FNR { row[$1] = $0; next }
		FNR > 1 { n++; if (!($1 in row)) { bad++; next } m = split(row[$1], a, ",")
			for (k = 1; k <= NF; k++) { d = a[k] - $k; if (d < 0) d = -d; s = $k < 0 ? -$k : $k
				if (d > tol * (1 + s)) bad++ } }
		END { exit !(n > 0 && bad == 0) }' "$2" "$1"
}
# commands typed while running apply at the next frame time, exactly where the
# replay stops: bit for bit
check "saved scenario reproduces the run exactly" close_rows "$TMP/saved-tui.csv" "$TMP/saved-run.csv" 0
# a command typed while paused applies at the pause time, which the solver had
# already stepped past: it starts from the interpolated state there, the
# replay from a stop, so the two agree to solver accuracy
tui --keys '<Wait:0.5><Space>:set ct 15<Enter>]<Space><Wait:0.5>:save '"$TMP"'/saved2.scn<Enter>:csv '"$TMP"'/saved2-tui.csv<Enter>' --dump /dev/null
$CVTBENCH run "$TMP/saved2.scn" --csv "$TMP/saved2-run.csv"
check "commands while paused replay too (1e-5 relative)" close_rows "$TMP/saved2-tui.csv" "$TMP/saved2-run.csv" 1e-5
check "paused commands saved at the pause time" test "$(awk '$1 == "at" && $2 > 0.4999 && $2 < 0.5001 && /set ct =1[56]$/' "$TMP/saved2.scn" | wc -l)" -eq 2
check "saved run ends where the workbench was" test "$(tail -1 "$TMP/saved-run.csv" | cut -d, -f1)" = 2

# ---- recording and quitting ----
mkdir "$TMP/rec"
(cd "$TMP/rec" && tui --keys '<Wait:0.5>R<Wait:1>R<Wait:0.2>' --dump ../rec.dump)
rec=$(ls "$TMP/rec"/cvtbench-*.csv 2>/dev/null | head -1)
check "R records to a timestamped CSV" test -n "$rec"
check "recording has run's header" equal "$(head -1 "$rec")" "$(head -1 "$TMP/run.csv")"
check "recording has every sample of 1 s" test "$(($(wc -l <"$rec") - 1))" -eq 100
check "recorded samples equal cvtbench run" same_rows "$rec" "$TMP/run.csv"
expect_text "stopping the recording reports it" "$TMP/rec.dump" "recorded 100 samples to cvtbench-"
check "no temporary files left" test "$(ls -a "$TMP/rec" | grep -c '^\.cvtbench\|tmp')" -eq 0
mkdir "$TMP/rec3"
(cd "$TMP/rec3" && tui --keys 'R<Wait:0.5>r<Wait:0.3>R' --dump ../rec3.dump)
check "restart while recording starts a second file" test "$(ls "$TMP/rec3"/cvtbench-*.csv | wc -l)" -eq 2
check "each recording is one run (t restarts in the second)" sh -c "for f in '$TMP/rec3'/cvtbench-*.csv; do sed -n 2p \$f | cut -d, -f1; done | sort -u | tr '\n' ' ' | grep -qx '0 '"
mkdir "$TMP/rec2"
(cd "$TMP/rec2" && tui --keys 'R<Wait:0.5>qn<Wait:0.1>' --dump ../q.dump)
status_has "q then n keeps running" "$TMP/q.dump" "REC"
(cd "$TMP/rec2" && rm -f cvtbench-*.csv && tui --keys 'R<Wait:0.5>q' --dump ../q2.dump)
expect_text "q asks while recording" "$TMP/q2.dump" "quit anyway? (y/n)"
(cd "$TMP/rec2" && rm -f cvtbench-*.csv && tui --keys 'R<Wait:0.5>qy<Wait:1>' --dump ../q3.dump)
check "q y quits (exit 0)" test $? -eq 0
status_has "q y quits at once" "$TMP/q3.dump" "t 0.50 s"
check "recording committed on quit" test "$(cat "$TMP/rec2"/cvtbench-*.csv | wc -l)" -eq 51

# ---- dumps, options, errors ----
tui --dump-every 30 --keys '<Wait:2>' --dump "$TMP/every"
check "--dump-every 30 over 60 frames: 2 + final" test "$(grep -c '^--- frame' "$TMP/every")" -eq 3
check "frames dumped at t = 1 and 2" test "$(grep '^--- frame' "$TMP/every" | head -2 | tr '\n' ' ')" = "--- frame 30 t=1.000 --- frame 60 t=2.000 "
LC_ALL=C tui --keys 'b<Wait:0.5>' --dump "$TMP/c"
expect_text "braille needs UTF-8" "$TMP/c" "braille needs a UTF-8 locale"
check "C locale draws ASCII" test "$(LC_ALL=C grep -c '[^ -~]' "$TMP/c")" -eq 0

expect_status "tui without a terminal exits 2" 2 "$CVTBENCH" tui </dev/null
expect_text "no terminal points to cvtbench run" "$TMP/err" "cvtbench run"
expect_status "cvtbench alone without a terminal exits 2" 2 "$CVTBENCH" </dev/null
expect_text "no-argument error points to cvtbench run" "$TMP/err" "cvtbench run"
expect_status "--keys needs --headless" 2 "$CVTBENCH" tui --keys x
expect_status "bad key name" 2 "$CVTBENCH" tui --headless --keys '<Upp>'
expect_text "bad key name suggests" "$TMP/err" "did you mean '<Up>'"
expect_status "bad --size" 2 "$CVTBENCH" tui --headless --size 10
expect_status "bad scenario exits 2" 2 "$CVTBENCH" tui --headless "$TMP/bad.scn"
expect_text "bad scenario error is gcc style" "$TMP/err" "bad.scn:1:8: error: ct = -1 is out of range"
expect_status "missing scenario exits 2" 2 "$CVTBENCH" tui --headless "$TMP/nope.scn"
expect_status "tui --help" 0 "$CVTBENCH" tui --help
expect_text "tui --help lists --headless" "$TMP/out" "--headless"

# ---- memory does not grow with run time ----
sanitized=no
case "${CVT_BUILD:-}" in *asan*) sanitized=yes ;; esac
if command -v ldd >/dev/null 2>&1 && ldd "$CVTBENCH" 2>/dev/null | grep -q 'libasan\|libtsan'; then sanitized=yes; fi
if [ "$sanitized" = yes ]; then
	ok "memory bound # skip: sanitizer build"
elif [ -x /usr/bin/time ]; then
	# each the smaller of two runs: a run's peak RSS varies by up to
	# ~150 kB from one run to the next (5580 and 5844 kB in one fresh
	# clone's suite, 5716 both in the runs after), and the bound is on
	# the growth
	for k in 1 2; do
		/usr/bin/time -f %M -o "$TMP/m1.$k" "$CVTBENCH" tui --headless --frame-step 1 --keys '>>>>>>>>>><Wait:2>' --dump /dev/null
		/usr/bin/time -f %M -o "$TMP/m2.$k" "$CVTBENCH" tui --headless --frame-step 1 --keys '>>>>>>>>>><Wait:40>' --dump /dev/null
	done
	m1=$(tail -qn 1 "$TMP/m1.1" "$TMP/m1.2" | sort -n | head -1)
	m2=$(tail -qn 1 "$TMP/m2.1" "$TMP/m2.2" | sort -n | head -1)
	check "peak RSS after 20480 s of simulated time <= 8 MB ($m2 kB)" test "$m2" -le 8192
	check "RSS does not grow with run time ($m1 kB at 1024 s, $m2 kB at 20480 s)" test $((m2 - m1)) -le 256
else
	ok "memory bound # skip: no /usr/bin/time"
fi
