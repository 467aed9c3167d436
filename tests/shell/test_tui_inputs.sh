# Files the workbench reads (issue 13, items 7 and 8): init.scn, --script
# and the history file are read only when they are regular files (or links
# to one), so a FIFO cannot hang the start and a folder is an error; what
# cannot be used is said once on the message line: commands the init file
# cannot use, an unusable history location, a relative XDG_STATE_HOME or
# XDG_CONFIG_HOME (invalid by the XDG spec: ignored, nothing created in the
# working folder). `timeout` only turns a hang into a failure; it is no
# speed limit.
. tests/shell/lib.sh

export LC_ALL=C.UTF-8 HOME="$TMP/home" XDG_STATE_HOME="$TMP/state" XDG_CONFIG_HOME="$TMP/config"
mkdir -p "$HOME" "$XDG_CONFIG_HOME/cvtbench"
init="$XDG_CONFIG_HOME/cvtbench/init.scn"
hist="$XDG_STATE_HOME/cvtbench/history"
HANG=60
# tui DUMP ARGS...: the workbench headless, wide enough for whole messages
tui() { _d=$1; shift; timeout $HANG "$CVTBENCH" tui --headless --size 300x32 "$@" --dump "$_d" 2>"$TMP/tui.err"; }
msg() { tail -2 "$1" | head -1; }
expect_msg() { # NAME DUMP TEXT
	if [ -f "$2" ] && msg "$2" | grep -qF -- "$3"; then ok "$1"; else
		not_ok "$1 (message line '$(msg "$2" 2>/dev/null)', wanted '$3')"; sed 's/^/#   /' "$TMP/tui.err" | head -3
	fi
}
status_has() { sed -n 2p "$2" | grep -qF -- "$3" && ok "$1" || not_ok "$1 (status: $(sed -n 2p "$2"))"; }

# ---- init.scn ----
mkfifo "$init"
tui "$TMP/fifo.dump" --keys ''
expect_status "a FIFO as init.scn does not hang the start" 0 test -s "$TMP/fifo.dump"
expect_msg "a FIFO as init.scn is named on the message line" "$TMP/fifo.dump" \
	"init file ignored: cannot read '$init': not a regular file"
rm -f "$init"
mkdir "$init"
tui "$TMP/dir.dump" --keys ''
expect_msg "a folder as init.scn is named on the message line" "$TMP/dir.dump" "'$init': not a regular file"
rmdir "$init"
printf 'set ct 9\n' >"$TMP/real-init.scn"
ln -s "$TMP/real-init.scn" "$init"
tui "$TMP/link.dump" --keys ''
status_has "a link to a regular init.scn is read" "$TMP/link.dump" "ct 9 "
rm -f "$init"

printf 'set ct 9\nat 1 set ct 12\n' >"$init"
tui "$TMP/timed.dump" --keys '<Wait:1.5>'
expect_msg "'at 1 set ct 12' in init.scn is named, with its place" "$TMP/timed.dump" \
	"$init:2:1: 'at 1 set ct 12' ignored: the init file only sets the start"
status_has "... and does not take effect (ct stays 9)" "$TMP/timed.dump" "ct 9 "
printf 'accelerate\nat 2 set kt 400\nbind x set ct 7\n' >"$init"
tui "$TMP/steer.dump" --keys ''
expect_msg "'accelerate' in init.scn is named, with the count" "$TMP/steer.dump" \
	"$init:1:1: 'accelerate' ignored (and 1 more)"
printf 'set ct 9\nat 0 set kt 400\nbind x set ct 7\n' >"$init"
tui "$TMP/fine.dump" --keys ''
check "an init file that sets only the start: no warning" sh -c "! tail -2 '$TMP/fine.dump' | head -1 | grep -q ignored"
status_has "'at 0 set kt 400' is part of the start" "$TMP/fine.dump" "kt 400 "
rm -f "$init"

# a relative XDG_CONFIG_HOME is ignored: $HOME/.config is used
mkdir -p "$HOME/.config/cvtbench" "$TMP/cwd"
printf 'set ct 8\n' >"$HOME/.config/cvtbench/init.scn"
(cd "$TMP/cwd" && mkdir -p rel/cvtbench && printf 'set ct 11\n' >rel/cvtbench/init.scn &&
	XDG_CONFIG_HOME=rel tui "$TMP/relcfg.dump" --keys '')
expect_msg "a relative XDG_CONFIG_HOME is said to be ignored" "$TMP/relcfg.dump" \
	"XDG_CONFIG_HOME is not an absolute path: ignored"
status_has "... and \$HOME/.config/cvtbench/init.scn is read instead" "$TMP/relcfg.dump" "ct 8 "
rm -rf "$HOME/.config" "$TMP/cwd"

# ---- --script ----
mkdir "$TMP/scriptdir"
expect_status "--script on a folder is an error (exit 2)" 2 timeout $HANG "$CVTBENCH" tui --headless --no-init \
	--script "$TMP/scriptdir" --dump /dev/null
expect_text "--script on a folder names the file" "$TMP/err" "cannot read '$TMP/scriptdir': not a regular file"
mkfifo "$TMP/script.fifo"
expect_status "--script on a FIFO is an error, not a hang" 2 timeout $HANG "$CVTBENCH" tui --headless --no-init \
	--script "$TMP/script.fifo" --dump /dev/null
expect_text "--script on a FIFO names the file" "$TMP/err" "cannot read '$TMP/script.fifo': not a regular file"
expect_status "--script on a missing file: exit 2" 2 "$CVTBENCH" tui --headless --no-init \
	--script "$TMP/missing.keys" --dump /dev/null
expect_text "--script on a missing file: strerror's words" "$TMP/err" "'$TMP/missing.keys': No such file or directory"
printf '# keys\n]<Wait:0.1>\n' >"$TMP/real.keys"
ln -s "$TMP/real.keys" "$TMP/link.keys"
expect_status "--script through a link to a regular file" 0 "$CVTBENCH" tui --headless --no-init \
	--script "$TMP/link.keys" --dump "$TMP/script.dump"
status_has "--script's keys ran" "$TMP/script.dump" "ct 6 "

# ---- the history file ----
rm -rf "$XDG_STATE_HOME"
mkdir -p "$XDG_STATE_HOME/cvtbench"
mkfifo "$hist"
tui "$TMP/hfifo.dump" --no-init --keys ''
expect_status "a FIFO as the history file does not hang" 0 test -s "$TMP/hfifo.dump"
tui "$TMP/hfifo2.dump" --no-init --keys ':set ct 7<Enter>'
status_has "... nor does a command typed with it there" "$TMP/hfifo2.dump" "ct 7 "
expect_msg "a FIFO as the history file is said" "$TMP/hfifo.dump" \
	"no history kept: cannot use '$hist': not a regular file"
rm -f "$hist"
mkdir "$hist"
tui "$TMP/hdir.dump" --no-init --keys ''
expect_msg "a folder as the history file is said" "$TMP/hdir.dump" "no history kept: cannot use '$hist': not a regular file"
rm -rf "$XDG_STATE_HOME"
: >"$TMP/statefile"
XDG_STATE_HOME="$TMP/statefile" tui "$TMP/hfile.dump" --no-init --keys ''
expect_msg "XDG_STATE_HOME that is a file is said" "$TMP/hfile.dump" \
	"no history kept: cannot use '$TMP/statefile/cvtbench/history': Not a directory"
(unset HOME XDG_STATE_HOME; tui "$TMP/nohome.dump" --no-init --keys '')
expect_msg "no HOME and no XDG_STATE_HOME is said" "$TMP/nohome.dump" \
	"no history kept: neither XDG_STATE_HOME nor HOME is set"
mkdir -p "$TMP/cwd"
(cd "$TMP/cwd" && XDG_STATE_HOME=relstate tui "$TMP/relstate.dump" --no-init --keys '' &&
	XDG_STATE_HOME=relstate tui /dev/null --no-init --keys ':set ct 7<Enter>')
expect_msg "a relative XDG_STATE_HOME is said to be ignored" "$TMP/relstate.dump" \
	"XDG_STATE_HOME 'relstate' is not an absolute path: ignored"
check "... and creates nothing in the working folder" test -z "$(ls -A "$TMP/cwd")"
check "... and the history goes to \$HOME/.local/state" \
	test "$(tail -1 "$HOME/.local/state/cvtbench/history" 2>/dev/null)" = "set ct 7"
(cd "$TMP/cwd" && unset HOME && XDG_STATE_HOME=relstate tui "$TMP/relnohome.dump" --no-init --keys '')
expect_msg "a relative XDG_STATE_HOME and no HOME: both said" "$TMP/relnohome.dump" \
	"XDG_STATE_HOME 'relstate' is not an absolute path: ignored; no history kept: HOME is not set"
rm -rf "$TMP/cwd"
tui "$TMP/ok.dump" --no-init --keys ''
check "a usable history location: no message" test -z "$(msg "$TMP/ok.dump" | tr -d ' ')"

# through a link: the target gets the lines and keeps its mode; the link stays
rm -rf "$XDG_STATE_HOME"
mkdir -p "$XDG_STATE_HOME/cvtbench" "$TMP/elsewhere"
printf 'set ct 11\n' >"$TMP/elsewhere/hist"
chmod 644 "$TMP/elsewhere/hist"
ln -s ../../elsewhere/hist "$hist"
tui "$TMP/hl.dump" --no-init --keys ':<Up><Enter>:set ct 12<Enter>'
status_has "history read through a link (Up recalls set ct 11, then ct 12)" "$TMP/hl.dump" "ct 12 "
check "the link's target gets the new line" test "$(tail -1 "$TMP/elsewhere/hist")" = "set ct 12"
check "the history link stays a link" test -L "$hist"
check "the link's target keeps its mode (644)" test "$(stat -c %a "$TMP/elsewhere/hist")" = 644
# trimmed to the last 1000 lines when it reaches 2000, through the link, atomically
awk 'BEGIN { for (k = 1; k <= 1999; k++) printf "set ct %d\n", k % 50 }' >"$TMP/elsewhere/hist"
tui "$TMP/trim.dump" --no-init --keys ':set kt 401<Enter>'
check "a 2000-line history is trimmed to 1000 lines" test "$(wc -l <"$TMP/elsewhere/hist")" -eq 1000
check "... ending with the new command" test "$(tail -1 "$TMP/elsewhere/hist")" = "set kt 401"
check "... through the link (still a link, target mode 644)" \
	sh -c "test -L '$hist' && test \"\$(stat -c %a '$TMP/elsewhere/hist')\" = 644"
check "... and no temporary left" test -z "$(ls -A "$TMP/elsewhere" | grep '^\.')"
