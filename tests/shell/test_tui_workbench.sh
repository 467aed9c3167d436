# The workbench of issue 23, headless (virtual time): golden screens at
# 80x24, 100x30 and 140x45 for the study and both presets in each layout,
# the model's events in the event log at the summary's located times, the
# shift curve over the whole run, and every binding in the help at 80x24.
# CVT_UPDATE_GOLDEN=1 rewrites the goldens (tests/golden/tui-wb-*.txt).
. tests/shell/lib.sh

export LC_ALL=C.UTF-8 XDG_STATE_HOME="$TMP/state" XDG_CONFIG_HOME="$TMP/config"
unset NO_COLOR
tui() { "$CVTBENCH" tui --headless --no-init "$@"; }
# characters (not bytes) of the widest line: UTF-8 continuation bytes dropped
widest() { LC_ALL=C awk '{ gsub(/[\200-\277]/, ""); if (length($0) > m) m = length($0) } END { print m + 0 }' "$1"; }
scooter=scenarios/vehicles/scooter-125.scn
moped=scenarios/vehicles/moped-50.scn
baja=scenarios/vehicles/baja-ch440.scn

# ---- golden screens: every layout of the study and the presets ----
for case in study scooter moped baja; do
	case $case in
	study) scn= ;;
	scooter) scn=$scooter ;;
	moped) scn=$moped ;;
	baja) scn=$baja ;;
	esac
	for size in 80x24 100x30 140x45; do
		for layout in 1 2 3 4; do
			keys= n=1 # layout - 1 c's (no process: 48 screens)
			while [ "$n" -lt "$layout" ]; do keys=${keys}c n=$((n + 1)); done
			# shellcheck disable=SC2086
			tui $scn --size "$size" --frame-step 0.1 --keys "$keys<Wait:8>" --dump "$TMP/$case-$layout-$size"
			golden "tui-wb-$case-l$layout-$size.txt" "$TMP/$case-$layout-$size"
			w=${size%x*}
			check "$case layout $layout at $size: no line wider than $w" \
				test "$(widest "$TMP/$case-$layout-$size")" -le "$w"
		done
	done
done
# the panel: one line for the mechanical CVT, the charts right below it
check "scooter at 80x24: the panel is one line" test "$(sed -n 3p "$TMP/scooter-1-80x24")" = "velocity v_kmh (km/h)"
check "moped at 80x24: the panel is one line" test "$(sed -n 3p "$TMP/moped-1-80x24")" = "velocity v_kmh (km/h)"
check "baja at 80x24: the panel is one line" test "$(sed -n 3p "$TMP/baja-1-80x24")" = "velocity v_kmh (km/h)"
for item in "belt gripping" "use 0." "ratio 1.111 held"; do
	check "the Baja's short panel names the belt's state and the shift's mode: '$item'" sh -c "sed -n 2p '$TMP/baja-1-80x24' | grep -qF -- '$item'"
done
# mid-shift the ratio slides up; the event log names the belt's engagement
# as the belt's, the friction's modes and the high stop
tui $baja --size 100x30 --frame-step 0.1 --keys "<Wait:3>" --dump "$TMP/baja-mid"
check "the Baja mid-shift: 'ratio 0.89. up' on the panel" sh -c "sed -n 2p '$TMP/baja-mid' | grep -q 'ratio 0.89[0-9] up'"
tui $baja --size 100x30 --frame-step 0.1 --keys "<Wait:6>l" --dump "$TMP/baja-log"
for entry in "belt clamped (first torque) at 2384 rpm" "belt gripping at" "shifting up at" "ratio on the high stop at"; do
	check "the Baja's event log: '$entry'" grep -qF -- "$entry" "$TMP/baja-log"
done
for item in "throttle 100 %" " rpm" " km/h" "ratio " "clutch locked" "belt 0."; do
	check "the short panel shows '$item'" sh -c "sed -n 2p '$TMP/scooter-1-80x24' | grep -qF -- '$item'"
done
tui "$scooter" --size 80x24 --keys 'P<Wait:1>' --dump "$TMP/full"
expect_text "P shows the parameters away from default" "$TMP/full" "m_roller 10 g"
tui "$scooter" --size 80x24 --keys 'PP<Wait:1>' --dump "$TMP/short"
check "P again hides them" sh -c "! grep -qF 'm_roller 10 g' '$TMP/short'"
tui "$scooter" --size 80x24 --keys ':show<Enter>' --dump "$TMP/show"
expect_text ":show lists them on demand" "$TMP/show" "Jf = 0.005 kg*m^2 (default 0.7)"

# ---- the model's events in the log, at the summary's times ----
"$CVTBENCH" run "$scooter" --summary=all >"$TMP/sum" 2>/dev/null
key() { val "$1" "$TMP/sum"; }
ms() { awk -v v="$1" 'BEGIN { printf "%.3f", v }'; }
tui "$scooter" --size 140x45 --frame-step 0.25 --keys '<Wait:31>l' --dump "$TMP/log"
has_event() { # NAME TIME TEXT
	if grep -qE -- "\\b$2 s +model +$3" "$TMP/log"; then ok "$1"; else
		not_ok "$1 (no '$2 s  model  $3' in the log)"; grep model "$TMP/log" | sed 's/^/#   /'
	fi
}
engage=$(awk -v v="$(key engage_rpm)" 'BEGIN { printf "%.0f", v }')
check "the log has the clutch's engagement at engage_rpm ($engage rpm)" \
	grep -qE "model +clutch engaged \\(first torque\\) at $engage rpm" "$TMP/log"
has_event "clutch locked at t_lockup" "$(ms "$(key t_lockup)")" "clutch locked at [0-9]+ rpm, [0-9.]+ km/h"
has_event "50 km/h reached at t_0_50" "$(ms "$(key t_0_50)")" "50 km/h reached"
has_event "100 m reached at t_100m" "$(ms "$(key t_100m)")" "100 m reached"
has_event "the high stop reached at t_ramp_end" "$(ms "$(key t_ramp_end)")" "ratio on the high stop"
has_event "the low stop left" "[0-9.]+" "ratio off the stops"
expect_text "passing t_end is logged" "$TMP/log" "passed t_end = 30 s"
# in time order, the events also marked on the charts
sed -n 's/^[^│]*│ *\([0-9][0-9.]*\) s  .*/\1/p' "$TMP/log" >"$TMP/times"
check "the log is in time order" eval 'rows 2 "$TMP/times" && sort -n -c "$TMP/times"'
tui "$scooter" --size 100x30 --keys '<Wait:3>' --dump "$TMP/marks"
check "model events are marked on the charts" grep -qF "┊" "$TMP/marks"
tui "$scooter" --size 100x30 --keys '<Wait:3>m' --dump "$TMP/nomarks"
check "m hides the marks" sh -c "! grep -qF '┊' '$TMP/nomarks'"

# refusals whole: in the log, and over two lines with a pointer at 80 columns
tui "$scooter" --size 140x45 --keys '<Wait:1><Up>l' --dump "$TMP/refused"
expect_text "a refusal goes into the log" "$TMP/refused" "refused    rate = 0.0703125: rate does not apply"
expect_text "the log has it whole" "$TMP/refused" "(change the throttle instead)"
tui "$scooter" --size 60x24 --keys '<Wait:1><Up>' --dump "$TMP/long"
expect_text "a long message ends with a pointer to the log" "$TMP/long" "(l: the log has it whole)"
tui "$scooter" --size 80x24 --keys '<Wait:1><Up>' --dump "$TMP/two"
check "a message of two lines is shown whole" sh -c "sed -n 22,23p '$TMP/two' | tr '\n' ' ' | grep -qF 'the torque cam set the ratio (change the throttle instead)'"

# ---- the shift curve over the whole run ----
# after 120 s at full speed the launch (engine rpm rising at 0 km/h) is
# still drawn: the curve's first plot column has the line's glyph
launch_rows() { sed -n '/^shift curve/,/km\/h$/p' "$1" | grep -cE '^ *[0-9.]*[|+]\*'; }
tui --ascii "$scooter" --size 80x24 --frame-step 0.5 --keys 'ccc<Wait:120>' --dump "$TMP/curve"
check "the shift curve after 120 s still shows the launch ($(launch_rows "$TMP/curve") rows)" \
	test "$(launch_rows "$TMP/curve")" -ge 2
expect_text "the shift curve's guides have a legend" "$TMP/curve" ". low stop  : high stop  - engagement"
tui --no-color "$scooter" --size 80x24 --keys 'ccc<Wait:5>' --dump "$TMP/curve-nc"
expect_text "the legend without colour too" "$TMP/curve-nc" "· low stop  : high stop  - engagement"
tui --ascii "$scooter" --size 80x24 --frame-step 0.5 --keys 'ccc<Wait:60>C<Wait:60>' --dump "$TMP/cleared"
check "C clears the curve: no launch after it ($(launch_rows "$TMP/cleared") rows)" \
	test "$(launch_rows "$TMP/cleared")" -eq 0
tui "$scooter" --size 140x45 --keys 'ccc<Wait:5><Left>' --dump "$TMP/cursor"
expect_text "the cursor readout gives the shift curve's x, v_kmh" "$TMP/cursor" "v_kmh "
# (both branches of a hysteresis kept: test_tui curve_keeps_both_branches)

# ---- help: every binding at 80x24, never cut ----
# the bindings from their one list (default_bindings, the throttle keys)
grep -ho '{ "[^"]*", "[^"]*" }' src/tui/tui.c src/tui/tui_run.c |
	sed 's/{ "\([^"]*\)", "\([^"]*\)" }/\1	\2/' | sort -u >"$TMP/bindings"
check "the bindings were read ($(wc -l <"$TMP/bindings"))" test "$(wc -l <"$TMP/bindings")" -ge 35
for scn in "" "$scooter"; do
	: >"$TMP/help-all"
	for page in '' '<PageDown>' '<PageDown><PageDown>' '<PageDown><PageDown><PageDown>'; do
		# shellcheck disable=SC2086
		tui $scn --size 80x24 --keys "<Wait:0.5>?$page" --dump "$TMP/help"
		sed -n '3,22p' "$TMP/help" | sed 's/^[^│]*│//; s/│[^│]*$//' >>"$TMP/help-all"
	done
	tr -s ' \n' '  ' <"$TMP/help-all" >"$TMP/help-flat"
	name=${scn:-study}
	missing=0
	while IFS='	' read -r k cmd; do
		case $k in
		"<Space>") k="<Space>" ;;
		esac
		# throttle keys exist only with the engine curve
		if [ -z "$scn" ] && printf '%s' "$cmd" | grep -q throttle; then continue; fi
		grep -qF -- " $k $cmd" "$TMP/help-flat" || { missing=$((missing + 1)); echo "#   not in the help ($name): $k $cmd"; }
	done <"$TMP/bindings"
	check "help at 80x24 lists every binding (${name##*/})" test "$missing" -eq 0
	check "help at 80x24 cuts no entry (${name##*/}): no line ends at the box's edge mid-word" \
		sh -c "! grep -qE '[a-z]│$' '$TMP/help'"
done
tui "$scooter" --size 80x24 --keys '?' --dump "$TMP/help-forces"
expect_text "help names the keys the forces law refuses" "$TMP/help-forces" "Not with ratio_law = forces (refused): <Up> set rate"
tui --size 80x24 --keys '?' --dump "$TMP/help-study"
check "the study's help has no refused keys" sh -c "! grep -qF 'refused' '$TMP/help-study'"
tui --size 80x24 --keys '?<PageDown>' --dump "$TMP/help-scroll"
expect_text "help scrolls what the box cannot hold" "$TMP/help-scroll" "Esc closes it."

# the bottom line's reminder: whole items only, at any width
for w in 60 67 73 90; do
	tui --size "${w}x24" --dump "$TMP/hint-$w"
	last=$(tail -1 "$TMP/hint-$w")
	check "the reminder at $w columns ends with a whole item ('${last##*  }')" \
		sh -c "printf '%s\n' '$last' | grep -qE '(quit|pause|step|restart|speed|layout|scale|braille|record|prompt|help|ghost)\$'"
done

# ---- the same under tmux at x32: the launch still drawn after 120 s ----
if ! command -v tmux >/dev/null 2>&1; then
	ok "shift curve under tmux # skip: tmux not installed"
	exit 0
fi
SOCK="cvtbench-wb-$$"
tm() { tmux -L "$SOCK" -f /dev/null "$@"; }
trap 'tm kill-server >/dev/null 2>&1; rm -rf "$TMP"' EXIT
# sim_time: the header's "t 123.45 s" as a whole number of seconds
sim_time() { tm capture-pane -p 2>/dev/null | head -1 | sed -n 's/.* t \([0-9]*\)\.[0-9]* s .*/\1/p'; }
mkdir -p "$TMP/cwd"
tm new-session -d -x 80 -y 24 -c "$TMP/cwd" "$CVTBENCH" tui --no-init "$CVT_TOP/$scooter"
n=0
until tm capture-pane -p 2>/dev/null | grep -qF "velocity v_kmh"; do
	n=$((n + 1)); [ $n -gt 100 ] && break; sleep 0.1
done
tm send-keys c c c b '>' '>' '>' '>' '>'
n=0
while [ "$(sim_time)" = "" ] || [ "$(sim_time)" -lt 121 ]; do
	n=$((n + 1)); [ $n -gt 900 ] && break; sleep 0.1
done
tm send-keys ' '
sleep 0.3
tm capture-pane -p >"$TMP/tmux-curve"
check "tmux: the run reached 120 s at x32 (t $(sim_time) s)" test "$(sim_time)" -ge 120
expect_text "tmux: speed 32x" "$TMP/tmux-curve" "speed 32x"
check "tmux: the shift curve after 120 s still shows the launch ($(launch_rows "$TMP/tmux-curve") rows)" \
	test "$(launch_rows "$TMP/tmux-curve")" -ge 2
tm send-keys q

# ghost compare with three ghosts at 80x24: one row a key, no value wrapped
# onto a line of its own (the table's columns as wide as their cells)
tui "$scooter" --size 80x24 --frame-step 0.1 --keys '<Wait:2>g<Wait:1>g<Wait:1>g<Wait:1>:ghost compare<Enter>' --dump "$TMP/gc80"
check "ghost compare at 80x24: the header names the live run and three ghosts" \
	grep -q 'key (unit) .* live .* ghost 1 .* ghost 2 .* ghost 3' "$TMP/gc80"
check "ghost compare at 80x24: no row wraps (no line of values alone)" \
	sh -c "! grep -Eq '│ +[-0-9.]+( +[-0-9.e+]+)* *│' '$TMP/gc80'"

# the workbench's summary shows only the keys that apply: the forces law's
# and the clutch's on the scooter, none of them on the study's case
tui --size 120x40 --frame-step 0.1 --keys '<Wait:2>g<Wait:1>:ghost compare<Enter>' --dump "$TMP/gc-study"
tui "$scooter" --size 120x40 --frame-step 0.1 --keys '<Wait:2>g<Wait:1>:ghost compare<Enter>' --dump "$TMP/gc-scooter"
for key in engage_rpm shift_rpm_mean belt_use_max loss_shift_friction; do
	check "ghost compare: the study's case has no $key" sh -c "! grep -q '│ $key ' '$TMP/gc-study'"
	check "ghost compare: the scooter has $key" grep -q "│ $key " "$TMP/gc-scooter"
done
check "ghost compare: both have the study's keys (peak_torque)" \
	sh -c "grep -q '│ peak_torque ' '$TMP/gc-study' && grep -q '│ peak_torque ' '$TMP/gc-scooter'"
# without the clutch the clutch's keys go, the forces law's stay
tui "$scooter" --set clutch=off --set start=rolling --size 120x40 --frame-step 0.1 \
	--keys '<Wait:2>g<Wait:1>:ghost compare<Enter>' --dump "$TMP/gc-noclutch"
for key in engage_rpm t_lockup launch_rpm; do
	check "ghost compare without a clutch: no $key" sh -c "! grep -q '│ $key ' '$TMP/gc-noclutch'"
done
check "ghost compare without a clutch: shift_rpm_mean stays" grep -q "│ shift_rpm_mean " "$TMP/gc-noclutch"
