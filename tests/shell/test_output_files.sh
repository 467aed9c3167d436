# One rule for every output file (issue 13, item 9): a symbolic link is
# written through (the link stays; its final target gets the new content,
# atomically: the temporary goes beside the target and is renamed onto it;
# the target keeps its mode); names of 248 to 255 bytes work (the temporary
# falls back to ".cvtbench.XXXXXX" when ".NAME.XXXXXX" would not fit); a FIFO
# that no process reads is refused at once instead of blocking, and one that
# is read gets the data. Covers run --csv, plot -o, the workbench's save,
# csv and recordings (the history file is in test_tui_inputs.sh).
# `timeout` only turns a hang into a failure.
. tests/shell/lib.sh

export LC_ALL=C.UTF-8 HOME="$TMP/home" XDG_STATE_HOME="$TMP/state" XDG_CONFIG_HOME="$TMP/config"
HANG=60
run() { timeout $HANG "$CVTBENCH" run --set t_end=0.2 --every 0.05 "$@"; }
tui() { timeout $HANG "$CVTBENCH" tui --headless --no-init --size 300x32 "$@"; }
msg() { tail -2 "$1" | head -1; }
expect_msg() { # NAME DUMP TEXT
	if msg "$2" | grep -qF -- "$3"; then ok "$1"; else not_ok "$1 (message line '$(msg "$2")', wanted '$3')"; fi
}
no_temps() { test -z "$(ls -A "$@" | grep '^\.')"; }
have_gnuplot=0
command -v gnuplot >/dev/null 2>&1 && have_gnuplot=1
run --csv "$TMP/want.csv"

# writers: WRITE TARGET writes a known file to TARGET; its reference is $TMP/ref.NAME
w_run() { run --csv "$1"; }
w_plot() { "$CVTBENCH" plot --set t_end=0.2 --channel v_kmh -o "$1"; }
w_save() { tui --keys ":save $1<Enter>" --dump /dev/null; }
w_csv() { tui --keys "<Wait:0.2>:csv $1<Enter>" --dump /dev/null; }
writers="run save csv"
[ $have_gnuplot = 1 ] && writers="$writers plot"
for w in $writers; do
	case $w in plot) ext=svg ;; save) ext=scn ;; *) ext=csv ;; esac
	d="$TMP/$w"
	mkdir -p "$d/links" "$d/data"
	w_$w "$d/ref.$ext"

	# a relative link in another folder, to a file with another mode
	echo old >"$d/data/target.$ext"
	chmod 640 "$d/data/target.$ext"
	ln -s ../data/target.$ext "$d/links/out.$ext"
	w_$w "$d/links/out.$ext"
	check "$w through a link: the link stays a link" test -L "$d/links/out.$ext"
	expect_same "$w through a link: the target gets the new content" "$d/data/target.$ext" "$d/ref.$ext"
	check "$w through a link: the target keeps its mode (640)" test "$(stat -c %a "$d/data/target.$ext")" = 640
	check "$w through a link: no temporary in either folder" no_temps "$d/links" "$d/data"

	# a chain of two links, one absolute
	echo old >"$d/data/chain.$ext"
	ln -s "$d/data/chain.$ext" "$d/data/hop.$ext"
	ln -s ../data/hop.$ext "$d/links/chain.$ext"
	w_$w "$d/links/chain.$ext"
	check "$w through two links: both stay links" sh -c "test -L '$d/links/chain.$ext' && test -L '$d/data/hop.$ext'"
	expect_same "$w through two links: the final target gets it" "$d/data/chain.$ext" "$d/ref.$ext"

	# a dangling link: its target is created
	ln -s ../data/new.$ext "$d/links/dangling.$ext"
	w_$w "$d/links/dangling.$ext"
	expect_same "$w through a dangling link creates its target" "$d/data/new.$ext" "$d/ref.$ext"

	# names of 248 and 255 bytes
	for n in 248 255; do
		name=$(awk -v n=$((n - 4)) 'BEGIN { while (length(s) < n) s = s "x"; print s }').$ext
		w_$w "$d/$name"
		if [ -f "$d/$name" ] && cmp -s "$d/$name" "$d/ref.$ext"; then ok "$w to a $n-byte name"; else
			not_ok "$w to a $n-byte name"
		fi
		check "$w to a $n-byte name: no temporary" no_temps "$d"
		rm -f "$d/$name"
	done
done

# ---- a link loop and a name that is too long: refused, nothing written ----
ln -s loop.csv "$TMP/loop.csv"
expect_status "run --csv onto a link loop: exit 2" 2 run --csv "$TMP/loop.csv"
expect_text "... says why" "$TMP/err" "cannot write '$TMP/loop.csv': Too many levels of symbolic links"
long=$(awk 'BEGIN { while (length(s) < 256) s = s "y"; print s }')
expect_status "run --csv to a 256-byte name: exit 2" 2 run --csv "$TMP/$long"
expect_text "... File name too long" "$TMP/err" "File name too long"
check "... no temporary" no_temps "$TMP"

# ---- FIFOs ----
mkfifo "$TMP/fifo"
expect_status "run --csv to a FIFO nobody reads: exit 2 at once" 2 run --csv "$TMP/fifo"
expect_text "... says so" "$TMP/err" "cannot write '$TMP/fifo': no process is reading this FIFO"
if [ $have_gnuplot = 1 ]; then
	mkfifo "$TMP/fifo.svg"
	expect_status "plot -o to a FIFO nobody reads: exit 2 at once" 2 timeout $HANG "$CVTBENCH" plot \
		--set t_end=0.2 --channel v_kmh -o "$TMP/fifo.svg"
	expect_text "... says so" "$TMP/err" "no process is reading this FIFO"
fi
tui --keys "<Wait:0.2>:csv $TMP/fifo<Enter>" --dump "$TMP/tfifo.dump"
expect_msg ":csv to a FIFO nobody reads: said on the message line" "$TMP/tfifo.dump" \
	"cannot write '$TMP/fifo': no process is reading this FIFO"
tui --keys "<Wait:0.2>:save $TMP/fifo<Enter>]<Wait:0.1>" --dump "$TMP/tfifo2.dump"
check ":save to a FIFO nobody reads: the workbench goes on" grep -q 'ct 6 ' "$TMP/tfifo2.dump"
# with a reader: the data arrives whole
cat "$TMP/fifo" >"$TMP/fifo.out" &
reader=$!
# the reader has the FIFO open once a writer can open it without blocking
tries=0
until run --csv "$TMP/fifo" 2>/dev/null || [ $tries -ge 200 ]; do tries=$((tries + 1)); sleep 0.05; done
wait $reader
expect_same "run --csv to a FIFO that is read: the reader gets the whole CSV" "$TMP/fifo.out" "$TMP/want.csv"

# ---- recordings into a folder that is a link ----
mkdir -p "$TMP/recs"
ln -s recs "$TMP/reclink"
tui --record-dir "$TMP/reclink" --keys 'R<Wait:0.2>R' --dump /dev/null
check "a recording into a linked folder lands in the folder" test "$(ls "$TMP/recs" | grep -c '^cvtbench-.*\.csv$')" -eq 1
check "... and the link stays" test -L "$TMP/reclink"

# ---- save writes each number in the shortest form that reads back exactly ----
tui --keys '<Wait:0.5><Up><Wait:0.5>:save '"$TMP"'/short.scn<Enter>:csv '"$TMP"'/short-tui.csv<Enter>' --dump /dev/null
check ":save writes 16/30 s as 0.5333333333333333 (not %.17g's 0.53333333333333333)" \
	grep -q '^at 0\.5333333333333333 set rate =0\.0703125$' "$TMP/short.scn"
"$CVTBENCH" run "$TMP/short.scn" --csv "$TMP/short-run.csv" --every 0.01
n=$(wc -l <"$TMP/short-tui.csv")
head -n "$n" "$TMP/short-run.csv" >"$TMP/short-run-head.csv"
expect_same "... and the saved scenario replays the run: the same rows" "$TMP/short-run-head.csv" "$TMP/short-tui.csv"
