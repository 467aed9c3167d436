# The workbench in a real terminal: tmux on a private socket (-L), so the
# user's tmux is never touched. Polls capture-pane with a bounded number of
# retries instead of trusting fixed sleeps. Skips only when tmux is missing.
. tests/shell/lib.sh

if ! command -v tmux >/dev/null 2>&1; then
	ok "workbench under tmux # skip: tmux not installed"
	exit 0
fi
export LC_ALL=C.UTF-8 XDG_STATE_HOME="$TMP/state" XDG_CONFIG_HOME="$TMP/config"
unset NO_COLOR
# one private server per session (a new server on a socket whose old server
# is still exiting can fail to start)
nsess=0
SOCK="cvtbench-test-$$-0"
tm() { tmux -L "$SOCK" -f /dev/null "$@"; }
cleanup() {
	k=0
	while [ $k -le $nsess ]; do
		tmux -L "cvtbench-test-$$-$k" kill-server >/dev/null 2>&1
		k=$((k + 1))
	done
	rm -rf "$TMP"
}
trap cleanup EXIT

# The pane runs this: the workbench, then its exit status and whether the
# terminal settings are what they were before.
cat >"$TMP/pane.sh" <<EOF
trap : INT   # like an interactive shell: Ctrl-C goes to the program, the shell stays
before=\$(stty -g)
"$CVTBENCH" "\$@"
echo "\$?" >"$TMP/exit.tmp"
after=\$(stty -g)
if [ "\$before" = "\$after" ]; then echo same; else echo changed; fi >"$TMP/stty"
mv "$TMP/exit.tmp" "$TMP/exit"
echo "PANE-DONE"
sleep 600
EOF

# wait_screen TEXT: polls the pane (up to ~10 s) until it shows TEXT.
wait_screen() {
	n=0
	while [ $n -lt 100 ]; do
		tm capture-pane -p >"$TMP/screen" 2>/dev/null
		grep -qF -- "$1" "$TMP/screen" && return 0
		sleep 0.1
		n=$((n + 1))
	done
	sed 's/^/#   /' "$TMP/screen" | head -12
	return 1
}
# characters (not bytes) of the widest line
widest() {
	max=0
	while IFS= read -r line; do
		w=$(printf '%s' "$line" | wc -m)
		[ "$w" -gt "$max" ] && max=$w
	done <"$1"
	echo "$max"
}
# wait_width W: polls until no line of the pane is wider than W and the
# pane is W wide.
wait_width() {
	n=0
	while [ $n -lt 100 ]; do
		tm capture-pane -p >"$TMP/screen" 2>/dev/null
		if [ "$(tm display-message -p '#{pane_width}')" = "$1" ] &&
		   [ "$(widest "$TMP/screen")" -le "$1" ]; then
			return 0
		fi
		sleep 0.1
		n=$((n + 1))
	done
	return 1
}
# wait_file FILE: polls until FILE exists (up to ~10 s).
wait_file() {
	n=0
	while [ $n -lt 100 ] && [ ! -e "$1" ]; do
		sleep 0.1
		n=$((n + 1))
	done
	[ -e "$1" ]
}
# the cvtbench process in the pane (a child of the pane's shell)
tui_pid() {
	pane=$(tm list-panes -F '#{pane_pid}' 2>/dev/null | head -1)
	[ -n "$pane" ] && pgrep -P "$pane" | head -1
}
start() { # ARGS...
	start_env -- "$@"
}
# start_env [ENV-ARGUMENT...] -- ARGS...: the pane runs under env ENV-ARGUMENTS
# (TERM=dumb, -u TERM, ...)
start_env() {
	rm -f "$TMP/exit" "$TMP/stty"
	tm kill-server >/dev/null 2>&1
	nsess=$((nsess + 1))
	SOCK="cvtbench-test-$$-$nsess"
	_env=""
	while [ $# -gt 0 ] && [ "$1" != -- ]; do
		_env="$_env $1"
		shift
	done
	[ $# -gt 0 ] && shift
	# shellcheck disable=SC2086
	tm new-session -d -x 120 -y 40 -c "$TMP/cwd" env $_env sh "$TMP/pane.sh" "$@"
}

mkdir -p "$TMP/cwd"
start
check "starts with the three charts at 120x40" wait_screen "pulley radii (mm)"
for label in "velocity v_kmh (km/h)" "wheel torque T_s (N*m)" "20s" "RUNNING"; do
	check "screen shows '$label'" grep -qF -- "$label" "$TMP/screen"
done
check "status line is 120 wide" test "$(head -1 "$TMP/screen" | wc -c)" -ge 110

esc=$(printf '\033')
tm capture-pane -e -p >"$TMP/colors"
check "charts in colour when the terminal has them" grep -q "${esc}\[3[1-7]m" "$TMP/colors"

tm send-keys 2
check "2 switches to rough load" wait_screen "load rough"
tm send-keys ']'
check "] raises ct to 6" wait_screen "ct 6 "
tm send-keys ':set rate 0.25' Enter
check ":set rate 0.25 takes effect" wait_screen "rate 0.25 1/s"
tm send-keys ':set ct =-1' Enter
check "a bad command shows its error" wait_screen "ct = -1 is out of range"

tm resize-window -x 80 -y 24
check "resize to 80x24 relays out to the new width" wait_width 80
check "80x24 still shows the torque chart" wait_screen "wheel torque"
tm resize-window -x 50 -y 15
check "50x15 says the terminal is too small" wait_screen "terminal too small: 50x15"
tm resize-window -x 120 -y 40
check "back to 120x40 shows the charts again" wait_screen "pulley radii (mm)"

tm send-keys '?'
check "? shows the help overlay" wait_screen "set rate *1.25"
tm send-keys x
tm send-keys q
check "q quits" wait_file "$TMP/exit"
check "q exits with status 0" test "$(cat "$TMP/exit" 2>/dev/null)" = 0
check "terminal settings restored after q" test "$(cat "$TMP/stty" 2>/dev/null)" = same
check "the shell's screen is back after q" wait_screen "PANE-DONE"
check "no chart left on the screen after q" sh -c "! grep -q 'pulley radii' '$TMP/screen'"

for sig in TERM:15 INT:2 HUP:1 QUIT:3; do
	num=${sig#*:}
	sig=${sig%:*}
	start
	wait_screen "pulley radii (mm)" >/dev/null
	rm -f "$TMP/cwd"/cvtbench-*.csv
	tm send-keys R
	wait_screen "REC" >/dev/null
	pid=$(tui_pid)
	if [ -n "$pid" ]; then kill -s "$sig" "$pid"; fi
	check "SIG$sig: the workbench exits" wait_file "$TMP/exit"
	check "SIG$sig: exit status 128+$num" test "$(cat "$TMP/exit" 2>/dev/null)" = $((128 + num))
	check "SIG$sig: terminal settings restored" test "$(cat "$TMP/stty" 2>/dev/null)" = same
	check "SIG$sig: the shell's screen is back" wait_screen "PANE-DONE"
	rec=$(ls "$TMP/cwd"/cvtbench-*.csv 2>/dev/null | head -1)
	check "SIG$sig: the recording is committed" test -n "$rec" -a "$(wc -l <"${rec:-/dev/null}")" -gt 1
	check "SIG$sig: no temporary file left" test "$(ls -a "$TMP/cwd" | grep -c '^\.cvtbench')" -eq 0
done

# ---- replay and the cursor in a real terminal ----
cat >"$TMP/replay.scn" <<'EOF2'
# an event 1.5 s in: p must bring it back after r dropped it
at 1.5 set ct 17
EOF2
start tui "$TMP/replay.scn"
check "replay: the scenario's event fires" wait_screen "ct 17 "
tm send-keys r
check "r says the scenario's events are dropped or done" wait_screen "restarted at t = 0"
tm send-keys ':set ct 3' Enter
check "replay: a change after r" wait_screen "ct 3 "
tm send-keys p
check "p says it replays the scenario" wait_screen "replaying replay.scn from t = 0"
check "p starts again from the scenario's parameters" wait_screen "ct 5 "
check "p plays the event again at 1.5 s" wait_screen "ct 17 "
tm send-keys Space
check "paused: the frame step in the status line" wait_screen "PAUSED (n: "
tm send-keys Left Left
check "<Left> shows the cursor readout" wait_screen "cursor t = "
check "the readout names the charted channels" grep -qF "v_kmh " "$TMP/screen"
cur1=$(grep -o 'cursor t = [0-9.]*' "$TMP/screen")
tm send-keys Left
n=0
while [ $n -lt 50 ]; do
	tm capture-pane -p >"$TMP/screen"
	cur2=$(grep -o 'cursor t = [0-9.]*' "$TMP/screen")
	[ "$cur2" != "$cur1" ] && break
	sleep 0.1
	n=$((n + 1))
done
check "<Left> moves the cursor back in time ($cur1, then $cur2)" \
	awk -v a="${cur1##* }" -v b="${cur2##* }" 'BEGIN { exit !(b + 0 < a + 0) }'
tm send-keys x
check "x hides the cursor" wait_screen "cursor off"
tm send-keys q
check "q quits after replay" wait_file "$TMP/exit"

for how in "NO_COLOR=1" "--no-color"; do
	if [ "$how" = NO_COLOR=1 ]; then
		NO_COLOR=1 start tui --ascii
	else
		start tui --no-color --ascii
	fi
	check "tui --ascii ($how) runs" wait_screen "pulley radii (mm)"
	check "ASCII mode draws no braille ($how)" sh -c "! grep -q '$(printf '\342\240')' '$TMP/screen'"
	tm capture-pane -e -p >"$TMP/colors"
	check "$how: no colours" sh -c "! grep -q '${esc}\[3[1-7]m' '$TMP/colors'"
	tm send-keys q
	check "q quits ($how)" wait_file "$TMP/exit"
done

# ---- signals while the prompt is open, and Ctrl-C from the keyboard ----
start
wait_screen "pulley radii (mm)" >/dev/null
rm -f "$TMP/cwd"/cvtbench-*.csv
tm send-keys R
wait_screen "REC" >/dev/null
tm send-keys ':set ct 1'
wait_screen ":set ct 1" >/dev/null
pid=$(tui_pid)
if [ -n "$pid" ]; then kill -s TERM "$pid"; fi
check "SIGTERM with the prompt open: the workbench exits" wait_file "$TMP/exit"
check "SIGTERM with the prompt open: exit status 143" test "$(cat "$TMP/exit" 2>/dev/null)" = 143
check "SIGTERM with the prompt open: terminal settings restored" test "$(cat "$TMP/stty" 2>/dev/null)" = same
check "SIGTERM with the prompt open: the shell's screen is back" wait_screen "PANE-DONE"
rec=$(ls "$TMP/cwd"/cvtbench-*.csv 2>/dev/null | head -1)
check "SIGTERM with the prompt open: the recording is committed" test -n "$rec"
whole_rows() { # every row of a recording has every column and ends in a newline
	n=$(head -1 "$1" | awk -F, '{ print NF }')
	awk -F, -v n="$n" 'NF != n { bad = 1 } END { exit bad || NR < 2 }' "$1" &&
		test "$(tail -c 1 "$1" | od -An -c | tr -d ' ')" = '\n'
}
check "SIGTERM with the prompt open: the recording has whole rows only" whole_rows "${rec:-/dev/null}"

start
wait_screen "pulley radii (mm)" >/dev/null
tm send-keys C-c
check "Ctrl-C: the workbench exits" wait_file "$TMP/exit"
check "Ctrl-C: exit status 130 (SIGINT)" test "$(cat "$TMP/exit" 2>/dev/null)" = 130
check "Ctrl-C: terminal settings restored" test "$(cat "$TMP/stty" 2>/dev/null)" = same
check "Ctrl-C: the shell's screen is back" wait_screen "PANE-DONE"

# ---- terminals: dumb, unknown, none, no colours, 1x1 and 300x100 ----
start_env TERM=dumb -- tui
check "TERM=dumb: a clear message" wait_screen "terminal 'dumb' cannot move the cursor"
wait_file "$TMP/exit"
check "TERM=dumb: exit status 1" test "$(cat "$TMP/exit" 2>/dev/null)" = 1
check "TERM=dumb: terminal settings unchanged" test "$(cat "$TMP/stty" 2>/dev/null)" = same
check "TERM=dumb: points to cvtbench run" grep -qF "cvtbench run" "$TMP/screen"

start_env TERM=cvtbench-no-such-term -- tui
check "unknown TERM: a clear message" wait_screen "TERM 'cvtbench-no-such-term' is unknown"
wait_file "$TMP/exit"
check "unknown TERM: exit status 1" test "$(cat "$TMP/exit" 2>/dev/null)" = 1
check "unknown TERM: terminal settings unchanged" test "$(cat "$TMP/stty" 2>/dev/null)" = same

start_env -u TERM -- tui
check "TERM unset: a clear message" wait_screen "TERM is not set"
wait_file "$TMP/exit"
check "TERM unset: exit status 1" test "$(cat "$TMP/exit" 2>/dev/null)" = 1

if infocmp vt100 >/dev/null 2>&1; then
	start_env TERM=vt100 -- tui --ascii
	check "TERM=vt100 (no colours): a working screen" wait_screen "pulley radii (mm)"
	tm capture-pane -e -p >"$TMP/colors"
	check "TERM=vt100: no colour escapes" sh -c "! grep -q '${esc}\[3[1-7]m' '$TMP/colors'"
	tm send-keys ']'
	check "TERM=vt100: keys work" wait_screen "ct 6 "
	tm send-keys q
	check "TERM=vt100: q quits" wait_file "$TMP/exit"
	check "TERM=vt100: exit status 0" test "$(cat "$TMP/exit" 2>/dev/null)" = 0
	check "TERM=vt100: terminal settings restored" test "$(cat "$TMP/stty" 2>/dev/null)" = same
else
	ok "TERM=vt100 # skip: no vt100 terminfo entry"
fi

start
wait_screen "pulley radii (mm)" >/dev/null
tm resize-window -x 1 -y 1
n=0
while [ $n -lt 50 ] && [ "$(tm display-message -p '#{pane_width}x#{pane_height}')" != 1x1 ]; do
	sleep 0.1
	n=$((n + 1))
done
check "tmux window at 1x1" test "$(tm display-message -p '#{pane_width}x#{pane_height}')" = 1x1
sleep 0.5
tm send-keys ']'
sleep 0.3
check "1x1: the workbench is still running" test -n "$(tui_pid)"
tm resize-window -x 300 -y 100
check "300x100: relays out to the full width" wait_width 300
check "300x100: the charts are back" wait_screen "pulley radii (mm)"
check "300x100: the key pressed at 1x1 took effect" grep -qF "ct 6 " "$TMP/screen"
check "300x100: the status line spans the width" test "$(head -1 "$TMP/screen" | wc -m)" -ge 290
tm send-keys q
check "after 1x1 and 300x100: q quits" wait_file "$TMP/exit"
check "after 1x1 and 300x100: exit status 0" test "$(cat "$TMP/exit" 2>/dev/null)" = 0
check "after 1x1 and 300x100: terminal settings restored" test "$(cat "$TMP/stty" 2>/dev/null)" = same

# The terminal goes away and no SIGHUP reaches the workbench: the pane's
# shell (the session's controlling process, which the kernel signals)
# ignores it and passes nothing on, as make does under `make run` in a
# tmux session that is killed. The workbench sees its terminal hang up and
# leaves as on SIGHUP (it spun at full CPU on the dead terminal before).
cat >"$TMP/pane-nohup.sh" <<EOF2
trap '' HUP
"$CVTBENCH" "\$@"
echo "\$?" >"$TMP/exit.tmp"
mv "$TMP/exit.tmp" "$TMP/exit"
sleep 600
EOF2
rm -f "$TMP/exit"
tm kill-server >/dev/null 2>&1
nsess=$((nsess + 1))
SOCK="cvtbench-test-$$-$nsess"
tm new-session -d -x 120 -y 40 -c "$TMP/cwd" sh "$TMP/pane-nohup.sh" tui
check "hangup without SIGHUP: the workbench is running" wait_screen "pulley radii (mm)"
hung=$(tui_pid)
tm kill-server >/dev/null 2>&1
check "hangup without SIGHUP: the workbench leaves on its own" wait_file "$TMP/exit"
check "hangup without SIGHUP: exit status 129, as on SIGHUP ($(cat "$TMP/exit" 2>/dev/null))" \
	test "$(cat "$TMP/exit" 2>/dev/null)" = 129
# one left running would spin: not in a test's wake
if [ -n "$hung" ]; then kill "$hung" 2>/dev/null || :; fi
