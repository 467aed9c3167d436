# The headless workbench under valgrind (memcheck): a short key script that
# goes through the init file, the prompt, completion, history search, help,
# layouts, resizes down to 1x1 and up to 300x100, recordings, save, csv,
# failed saves, `at`, bind, restart and quitting while recording; then 1500
# keys of the key storm. Wants 0 errors and 0 bytes definitely lost. Skips
# when valgrind is missing or the binary is a sanitizer build (the two do
# not mix).
. tests/shell/lib.sh
# no inlined frames in the reports' stacks: a seventh of each run's CPU,
# most of it start-up (the errors and leaks found are the same)
VG_FAST=--read-inline-info=no
# memcheck replaces malloc in a shared libc: the program linked shared
CVTBENCH=${CVTBENCH_SHARED:-$CVTBENCH}

if ! command -v valgrind >/dev/null 2>&1; then
	ok "tui --headless under valgrind # skip: valgrind not installed"
	exit 0
fi
case "${CVT_BUILD:-}" in *asan*)
	ok "tui --headless under valgrind # skip: sanitizer build"
	exit 0 ;;
esac
if ldd "$CVTBENCH" 2>/dev/null | grep -q 'libasan\|libubsan\|libtsan'; then
	ok "tui --headless under valgrind # skip: sanitizer build"
	exit 0
fi

export LC_ALL=C.UTF-8 XDG_STATE_HOME="$TMP/state" XDG_CONFIG_HOME="$TMP/config"
mkdir -p "$TMP/cwd" "$TMP/config/cvtbench"
printf 'bind x set kt *1.1\nchart twist ratio\n' >"$TMP/config/cvtbench/init.scn"
vg() { # NAME ARGS...: runs cvtbench under memcheck, log in $TMP/vg.log
	_name=$1
	shift
	(cd "$TMP/cwd" && valgrind -q --error-exitcode=99 --leak-check=full --errors-for-leak-kinds=definite $VG_FAST \
		--log-file="$TMP/vg.log" "$CVTBENCH" "$@" >"$TMP/vg.out" 2>"$TMP/vg.err")
	_rc=$?
	_lost=$(sed -n 's/.* \([0-9,]*\) bytes in [0-9,]* blocks are definitely lost.*/\1/p' "$TMP/vg.log" |
		tr -d , | awk '{ n += $1 } END { print n + 0 }')
	_errs=$(grep -c 'Invalid\|uninitialised\|Mismatched\|overlap' "$TMP/vg.log")
	if [ "$_rc" -eq 0 ] && [ "${_lost:-0}" -eq 0 ] && [ "$_errs" -eq 0 ]; then
		ok "valgrind $_name: 0 errors, 0 bytes definitely lost"
	else
		not_ok "valgrind $_name (exit $_rc, ${_lost:-0} bytes definitely lost, $_errs error lines)"
		sed 's/^/#   /' "$TMP/vg.log" | head -40
	fi
}

keys='<Wait:0.3><Up>2]]{x:set ct 12<Enter>:set c<Tab><Esc>:help kt<Enter>q?x'
keys="$keys"'<Resize:1x1><Wait:0.05>:set rate *2<Enter><Resize:300x100><Wait:0.05>cc:chart v_kmh torque<Enter>'
keys="$keys"'R<Wait:0.3>:save "a b.scn"<Enter>:csv w.csv<Enter>:save /dev/full<Enter>:save nope/x<Enter>'
keys="$keys"'r<Wait:0.1>R:window 100<Enter>:speed 20<Enter><Wait:0.1>s<Space>n<Space>'
keys="$keys"':at 99 load rough<Enter>:set eta 0.1<Enter><Wait:0.1>:<C-r>ct<C-x><Enter>:bind <F5> restart<Enter><F5>'
keys="$keys"':set rtol 1e-3<Enter>:speed 100<Enter><Wait:0.05>r<Wait:0.1>Rqy'
vg "tui --headless with a key script" tui --headless --dump-every 5 --keys "$keys" --dump /dev/null

params=$("$CVTBENCH" params | awk 'NR > 1 { print $1 }' | tr '\n' ' ')
chans=$("$CVTBENCH" run --set t_end=0.01 --csv - 2>/dev/null | head -1 | tr ',' ' ')
LC_ALL=C awk -v seed=7 -v n=1500 -v step=0.002 -v params="$params" -v chans="$chans" \
	-f tests/shell/tui-storm.awk >"$TMP/storm.keys"
vg "tui --headless with 1500 storm keys" tui --headless --no-init --frame-step 0.002 --dump-every 1 \
	--script "$TMP/storm.keys" --dump /dev/null

# readline leak pinned: an edited history line dropped later by the
# 1000-line history (its undo list)
k=':set ct 1<Enter>:<Up>x<Down><Esc>'
i=0
while [ $i -lt 1003 ]; do
	k="$k:h$i<Enter>"
	i=$((i + 1))
done
printf '%s\n' "$k" >"$TMP/hist.keys"
rm -rf "$TMP/state"
vg "an edited history line dropped by the 1000-line history" tui --headless --no-init \
	--script "$TMP/hist.keys" --dump /dev/null
