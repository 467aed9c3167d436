# The workbench when output fails, when file names are hostile, and at the
# smallest and largest screens (headless). `save`, `csv` and recordings to
# /dev/full, a folder that cannot be written, a folder that is missing, and
# a disk that fills up mid-recording (a file size limit): the workbench keeps
# running and says which path failed and why (strerror's words); the target
# never holds part of a file and no temporary is left. File names with
# quotes, backticks, $( ) and ; are plain names; nothing runs.
. tests/shell/lib.sh

export LC_ALL=C.UTF-8 XDG_STATE_HOME="$TMP/state" XDG_CONFIG_HOME="$TMP/config"
tui() { "$CVTBENCH" tui --headless --no-init "$@"; }
# the message line (second to last row) of a dump
msg() { tail -2 "$1" | head -1; }
# expect_msg NAME DUMP TEXT: the message line holds TEXT
expect_msg() {
	if msg "$2" | grep -qF -- "$3"; then ok "$1"; else
		not_ok "$1 (message line '$(msg "$2")', wanted '$3')"
	fi
}
# the reason the system gives for writing PATH (strerror's words)
reason() { (: >"$1") 2>&1 | sed 's/.*: //'; }
no_temps() { # DIR: no ".NAME.XXXXXX" temporary in DIR
	test "$(ls -a "$1" 2>/dev/null | grep -c '^\..*\.[A-Za-z0-9]\{6\}$')" -eq 0
}
# the run goes on after the failure: a key pressed afterwards takes effect
goes_on() { sed -n '1,4p' "$1" | grep -qF "ct 6 "; }

# fault NAME EXPECTED KEYS [OPTIONS...]: runs KEYS, then the message line
# must hold EXPECTED; runs KEYS again followed by ] (ct +1): the workbench
# is still running and takes it (the new command clears the message).
fault() {
	_name=$1 _want=$2 _keys=$3
	shift 3
	"$CVTBENCH" tui --headless --no-init --size 250x32 "$@" --keys "$_keys" --dump "$TMP/fault.dump" 2>"$TMP/fault.err"
	expect_msg "$_name: the message names the path and the reason" "$TMP/fault.dump" "$_want"
	"$CVTBENCH" tui --headless --no-init "$@" --keys "$_keys]<Wait:0.1>" --dump "$TMP/fault2.dump" 2>"$TMP/fault.err"
	_rc=$?
	if [ "$_rc" -eq 0 ] && goes_on "$TMP/fault2.dump"; then ok "$_name: the workbench goes on"; else
		not_ok "$_name: the workbench goes on (exit $_rc)"; sed 's/^/#   /' "$TMP/fault.err" | head -5
	fi
}

# ---- /dev/full ----
for cmd in save csv; do
	fault "$cmd /dev/full" "cannot write '/dev/full': No space left on device" "<Wait:0.2>:$cmd /dev/full<Enter>"
done

# ---- a missing folder ----
for cmd in save csv; do
	fault "$cmd into a missing folder" "cannot write '$TMP/missing/x.out': No such file or directory" \
		"<Wait:0.2>:$cmd $TMP/missing/x.out<Enter>"
	check "$cmd into a missing folder: nothing created" test ! -e "$TMP/missing"
done
fault "recording into a missing folder" "cannot write '$TMP/missing/cvtbench-" "<Wait:0.2>R<Wait:0.2>" \
	--record-dir "$TMP/missing"
expect_msg "recording into a missing folder: strerror's words" "$TMP/fault.dump" "csv': No such file or directory"
check "recording into a missing folder: not recording" sh -c "! head -1 '$TMP/fault.dump' | grep -q REC"
fault "recording into a file that is not a folder" "Not a directory" "R<Wait:0.1>" --record-dir /dev/full

# ---- a folder that cannot be written ----
# /sys refuses new files even to root
if [ -d /sys ] && ! (: >/sys/cvtbench-test.csv) 2>/dev/null; then
	why=$(reason /sys/cvtbench-test.csv)
	for cmd in save csv; do
		fault "$cmd into an unwritable folder (/sys)" "cannot write '/sys/cvtbench-test.csv': $why" \
			"<Wait:0.2>:$cmd /sys/cvtbench-test.csv<Enter>"
	done
	fault "recording into an unwritable folder (/sys)" "csv': $why" "R<Wait:0.1>" --record-dir /sys
else
	ok "unwritable folder /sys # skip: /sys missing or writable"
fi
# a folder with mode 555, as a user permissions apply to (root runs the
# workbench as nobody for this)
mkdir -p "$TMP/ro"
chmod 555 "$TMP/ro"
as_user=""
if [ "$(id -u)" -eq 0 ]; then
	if command -v setpriv >/dev/null 2>&1 && id nobody >/dev/null 2>&1; then
		as_user="setpriv --reuid=$(id -u nobody) --regid=$(id -g nobody) --clear-groups"
		chmod 755 "$TMP"
	fi
fi
if [ "$(id -u)" -ne 0 ] || [ -n "$as_user" ]; then
	if $as_user "$CVTBENCH" params >/dev/null 2>&1; then
		perm() { # KEYS OUT [OPTION...]
			_k=$1 _o=$2
			shift 2
			$as_user env XDG_STATE_HOME="$TMP/ro/state" "$CVTBENCH" tui --headless --no-init "$@" \
				--keys "$_k" --dump - >"$_o" 2>/dev/null
		}
		for what in save csv record; do
			if [ "$what" = record ]; then
				perm "R<Wait:0.1>" "$TMP/perm1" --record-dir "$TMP/ro"
				perm "R<Wait:0.1>]<Wait:0.1>" "$TMP/perm2" --record-dir "$TMP/ro"
				want="csv': Permission denied"
			else
				perm "<Wait:0.2>:$what $TMP/ro/x.out<Enter>" "$TMP/perm1"
				perm "<Wait:0.2>:$what $TMP/ro/x.out<Enter>]<Wait:0.1>" "$TMP/perm2"
				want="cannot write '$TMP/ro/x.out': Permission denied"
			fi
			expect_msg "$what into a mode 555 folder: path and 'Permission denied'" "$TMP/perm1" "$want"
			check "$what into a mode 555 folder: the workbench goes on" goes_on "$TMP/perm2"
		done
		check "mode 555 folder: nothing written in it" test "$(ls -A "$TMP/ro" | wc -l)" -eq 0
	else
		ok "mode 555 folder # skip: nobody cannot run $CVTBENCH"
	fi
else
	ok "mode 555 folder # skip: root without setpriv"
fi
chmod 700 "$TMP/ro"

# ---- the disk fills up: a small file size limit (ulimit -f 40) ----
# (SIGXFSZ ignored, so a write past the limit fails with EFBIG like a full disk)
mkdir -p "$TMP/big"
(cd "$TMP/big" && trap '' XFSZ && ulimit -f 40 &&
	"$CVTBENCH" tui --headless --no-init --keys "R<Wait:3>" --dump ../big-rec)
check "a recording that hits the size limit: the workbench goes on (exit 0)" test $? -eq 0
expect_msg "a recording that cannot be written stops and says why" "$TMP/big-rec" \
	"recording stopped, nothing kept: cannot write 'cvtbench-"
expect_msg "the failed recording names strerror's reason" "$TMP/big-rec" "File too large"
check "the failed recording: not recording any more" sh -c "! head -1 '$TMP/big-rec' | grep -q REC"
check "the failed recording: no partial file" test "$(ls "$TMP/big" | grep -c '^cvtbench-')" -eq 0
check "the failed recording: no temporary left" no_temps "$TMP/big"
(cd "$TMP/big" && trap '' XFSZ && ulimit -f 40 &&
	"$CVTBENCH" tui --headless --no-init --keys "R<Wait:3>]<Wait:0.1>" --dump ../big-rec2)
check "the failed recording: the workbench goes on" goes_on "$TMP/big-rec2"
(cd "$TMP/big" && trap '' XFSZ && ulimit -f 40 &&
	"$CVTBENCH" tui --headless --no-init --keys "<Wait:10>:csv win.csv<Enter>" --dump ../big-csv)
expect_msg "csv past the size limit: path and reason" "$TMP/big-csv" "cannot write 'win.csv': File too large"
check "csv past the size limit: no partial file" test ! -e "$TMP/big/win.csv"
check "csv past the size limit: no temporary left" no_temps "$TMP/big"
printf 'old contents\n' >"$TMP/big/keep.csv"
(cd "$TMP/big" && trap '' XFSZ && ulimit -f 40 &&
	"$CVTBENCH" tui --headless --no-init --keys "<Wait:10>:csv keep.csv<Enter>" --dump /dev/null)
check "csv that fails leaves the old file as it was" test "$(cat "$TMP/big/keep.csv")" = "old contents"

# recordings are synced before they are renamed into place
if command -v strace >/dev/null 2>&1 && strace -o /dev/null true 2>/dev/null; then
	mkdir -p "$TMP/sync"
	(cd "$TMP/sync" && strace -f -o ../trace -e trace=fsync,fdatasync,rename,renameat,renameat2 \
		"$CVTBENCH" tui --headless --no-init --keys "R<Wait:0.3>R" --dump /dev/null)
	check "a recording is fsync'ed, then renamed" sh -c \
		"grep -E 'fsync|fdatasync|rename' '$TMP/trace' | grep -v resumed | sed -n '1p;2p' | tr '\n' ' ' |
		 grep -Eq '(fsync|fdatasync).*rename.*cvtbench-'"
else
	ok "fsync before rename # skip: no strace"
fi

# ---- hostile file names are plain names ----
mkdir -p "$TMP/names"
cd "$TMP/names" || exit 1
# shellcheck disable=SC2016
for name in 'q\"uote.scn' "it's.scn" '`touch pwned`.scn' '$(touch pwned).csv' 'a;touch pwned|x&.csv' \
	'*.scn' '-rf.scn' 'sp ace.csv' 'back\\slash.scn' 'system(\"touch pwned\").csv'; do
	want=$(printf '%s' "$name" | sed 's/\\\(.\)/\1/g')
	case "$name" in *.csv) cmd=csv ;; *) cmd=save ;; esac
	"$CVTBENCH" tui --headless --no-init --keys "<Wait:0.2>:$cmd \"$name\"<Enter>" --dump "$TMP/name.dump"
	check "$cmd \"$want\" writes a file of exactly that name" test -s "$TMP/names/$want"
	expect_msg "$cmd \"$want\" reports the name as given" "$TMP/name.dump" "wrote $want"
done
check "no hostile name ran a command (no 'pwned')" test ! -e "$TMP/names/pwned" -a ! -e "$CVT_TOP/pwned"
"$CVTBENCH" tui --headless --no-init --keys ':bind x save "$(touch pwned)"<Enter>x' --dump "$TMP/bind.dump"
check "a bound save with \$( ) writes a plain file" test -s "$TMP/names/\$(touch pwned)"
check "a bound save ran nothing" test ! -e "$TMP/names/pwned"
# a newline and an escape in a recording folder: a plain folder name, and
# the message line shows them as '?', never as raw control characters
nl_dir="$TMP/names/new
line$(printf '\033')[31m"
mkdir -p "$nl_dir"
"$CVTBENCH" tui --headless --no-init --size 250x32 --record-dir "$nl_dir" --keys 'R<Wait:0.2>' --dump "$TMP/nl.dump"
check "recording into a folder whose name has a newline" test "$(ls "$nl_dir" | grep -c '^cvtbench-.*\.csv$')" -eq 1
expect_msg "the message line shows the newline and escape as '?'" "$TMP/nl.dump" "new?line?[31m/cvtbench-"
check "no raw escape reaches the screen" sh -c "! grep -q \"$(printf '\033')\" '$TMP/nl.dump'"
cd "$CVT_TOP" || exit 1

# ---- the history file ----
rm -rf "$TMP/state"
(umask 000 && "$CVTBENCH" tui --headless --no-init --keys ':set ct 11<Enter>' --dump /dev/null)
check "history file created with mode 600 (even with umask 000)" \
	test "$(stat -c %a "$TMP/state/cvtbench/history")" = 600
check "history folder created with mode 700" test "$(stat -c %a "$TMP/state/cvtbench")" = 700
chmod 644 "$TMP/state/cvtbench/history"
"$CVTBENCH" tui --headless --no-init --keys ':set ct 12<Enter>' --dump /dev/null
check "an existing history file is made mode 600" test "$(stat -c %a "$TMP/state/cvtbench/history")" = 600
check "the history holds the commands" test "$(tail -1 "$TMP/state/cvtbench/history")" = "set ct 12"

# ---- the smallest and largest screens ----
tui --size 1x1 --keys '<Wait:0.2>?:set ct 7<Enter>x<Resize:1x1>c<Wait:0.1>' --dump "$TMP/1x1"
check "1x1: runs and dumps one row" test "$(wc -l <"$TMP/1x1")" -eq 1
tui --size 300x100 --keys '<Wait:1>c<Wait:0.5>:chart v_kmh torque rp rs twist ratio delta_deg n_p_rpm<Enter><Wait:0.5>' \
	--dump "$TMP/300x100"
check "300x100: 100 rows" test "$(wc -l <"$TMP/300x100")" -eq 100
check "300x100: no row wider than 300" test "$(awk '{ if (length($0) > m) m = length($0) } END { print m }' "$TMP/300x100")" -le 300
expect_text "300x100: eight charts shown" "$TMP/300x100" "n_p_rpm (rpm)"
tui --size 1000x1000 --keys '<Wait:0.1>' --dump "$TMP/big.dump"
check "1000x1000 (the largest size): 1000 rows" test "$(wc -l <"$TMP/big.dump")" -eq 1000
expect_status "--size 0x0 is refused" 2 "$CVTBENCH" tui --headless --size 0x0
expect_status "<Resize:0x5> is refused" 2 "$CVTBENCH" tui --headless --keys '<Resize:0x5>'
tui --keys '<Resize:60x20><Wait:0.1>' --dump "$TMP/60x20"
expect_text "60x20 (the minimum) shows the charts" "$TMP/60x20" "wheel torque"
tui --keys '<Resize:59x20><Wait:0.1>' --dump "$TMP/59x20"
expect_text "59x20 is too small and says so" "$TMP/59x20" "terminal too small: 59x20"

# ---- the report (--report) ----
tui --keys ':speed 100<Enter><Wait:1><Mark><Wait:1>' --report "$TMP/report" --dump /dev/null
check "--report: t after 2 s at 100x" grep -qx 't=200' "$TMP/report"
check "--report: energy residual < 1e-6" awk -F= '$1 == "energy_residual" { f = 1; exit !($2 < 1e-6) } END { if (!f) exit 1 }' "$TMP/report"
check "--report: no NaN" grep -qx 'nonfinite=0' "$TMP/report"
check "--report: the mark's time" grep -qx 'mark_t=100' "$TMP/report"
check "--report: every key handled" equal "$(val keys "$TMP/report")" "$(val keys_done "$TMP/report")"
expect_status "--report to a missing folder fails with exit 1" 1 \
	"$CVTBENCH" tui --headless --no-init --report "$TMP/missing/r" --dump /dev/null
expect_text "--report failure names the path" "$TMP/err" "cannot write '$TMP/missing/r': No such file or directory"
