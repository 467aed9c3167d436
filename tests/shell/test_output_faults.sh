# Output faults on the command line (issue 6): run --csv, sweep and spectrum
# (standard output) and plot -o, written to /dev/full, under a file-size
# limit, into an unwritable folder (one root cannot write either: /proc, a
# path under a regular file), into a missing folder. Each says
# "cannot write 'PATH': REASON"; exit 2 when the file cannot even be created
# (nothing ran), 1 when writing fails; the target never holds a partial
# file (a new one does not appear, an old one keeps its content) and no
# temporary is left.
. tests/shell/lib.sh

no_temps() { [ -z "$(ls -A "$TMP" | grep '^\.')" ]; }
: >"$TMP/file"

# ---- run --csv: cannot be created: exit 2, before anything runs
for pair in "$TMP/file/out.csv:Not a directory" "$TMP/missing/out.csv:No such file or directory" \
	"$TMP:Is a directory" "/proc/cvtbench-$$.csv:cannot write '/proc/cvtbench-$$.csv': "; do
	path=${pair%%:*}
	why=${pair#*:}
	expect_status "run --csv $path: exit 2" 2 $CVTBENCH run --set t_end=1 --csv "$path"
	expect_text "run --csv $path: path and reason" "$TMP/err" "cvtbench: cannot write '$path': ${why#cannot write*: }"
done
expect_status "run --csv '': exit 2" 2 $CVTBENCH run --set t_end=1 --csv ''
expect_text "run --csv '': says so" "$TMP/err" "cannot write '': No such file or directory"

# ---- run --csv: writing fails: exit 1
expect_status "run --csv /dev/full: exit 1" 1 $CVTBENCH run --set t_end=1 --csv /dev/full
expect_text "run --csv /dev/full: path and reason" "$TMP/err" "cannot write '/dev/full': No space left on device"
# a long run stops at the failure, not at t_end (1e7 s would take many
# minutes; the CPU-time limit only catches a regression)
( ulimit -t 120; exec $CVTBENCH run --set t_end=1e7 --csv /dev/full --every 1 ) 2>"$TMP/err"
check "run --csv /dev/full: a long run stops early (exit 1)" test $? -eq 1
( ulimit -f 64; exec $CVTBENCH run --set t_end=300 --csv "$TMP/big.csv" ) 2>"$TMP/err"
check "file-size limit: exit 1" test $? -eq 1
expect_text "file-size limit: path and reason" "$TMP/err" "cannot write '$TMP/big.csv': File too large"
check "file-size limit: no target, no temporary" test ! -e "$TMP/big.csv"
check "file-size limit: no temporary" no_temps
echo "old content" >"$TMP/old.csv"
chmod 640 "$TMP/old.csv"
( ulimit -f 64; exec $CVTBENCH run --set t_end=300 --csv "$TMP/old.csv" ) 2>"$TMP/err"
check "file-size limit: an old target keeps its content" test "$(cat "$TMP/old.csv")" = "old content"
$CVTBENCH run --set t_end=1 --csv "$TMP/old.csv"
check "a replaced target keeps its mode" test "$(stat -c %a "$TMP/old.csv")" = 640
check "a replaced target has the new content" test "$(head -c 2 "$TMP/old.csv")" = "t,"
expect_status "run --summary > /dev/full: exit 1" 1 sh -c "$CVTBENCH run --set t_end=1 >/dev/full"
expect_text "run --summary > /dev/full: reason" "$TMP/err" "cannot write standard output: No space left on device"
expect_status "run --csv - > /dev/full: exit 1" 1 sh -c "$CVTBENCH run --set t_end=1 --csv - >/dev/full"
expect_text "run --csv - > /dev/full: reason" "$TMP/err" "cannot write standard output: No space left on device"

# ---- sweep and spectrum write standard output
expect_status "sweep > /dev/full: exit 1" 1 sh -c "$CVTBENCH sweep --vary rate=0.1,0.2 --set t_end=1 --jobs 2 >/dev/full"
expect_text "sweep > /dev/full: reason" "$TMP/err" "sweep: cannot write standard output: No space left on device"
expect_status "spectrum > /dev/full: exit 1" 1 sh -c "$CVTBENCH spectrum --set t_end=1 >/dev/full"
expect_text "spectrum > /dev/full: reason" "$TMP/err" "spectrum: cannot write standard output: No space left on device"
check "no temporary left by run" no_temps

# ---- plot -o
if command -v gnuplot >/dev/null 2>&1; then
	for pair in "$TMP/file/x.png:Not a directory" "$TMP/missing/x.svg:No such file or directory"; do
		path=${pair%%:*}
		expect_status "plot -o $path: exit 2" 2 $CVTBENCH plot --channel twist --set t_end=1 -o "$path"
		expect_text "plot -o $path: path and reason" "$TMP/err" "cannot write '$path': ${pair#*:}"
	done
	expect_status "plot -o /proc/...: exit 2" 2 $CVTBENCH plot --channel twist --set t_end=1 -o "/proc/cvtbench-$$.png"
	expect_text "plot -o /proc/...: names the path" "$TMP/err" "cannot write '/proc/cvtbench-$$.png': "
	ln -s /dev/full "$TMP/full.png"
	expect_status "plot -o a link to /dev/full: exit 1" 1 $CVTBENCH plot --channel twist --set t_end=1 -o "$TMP/full.png"
	expect_text "plot -o /dev/full: path and reason" "$TMP/err" "cannot write '$TMP/full.png': No space left on device"
	for ext in png svg; do
		( ulimit -f 8; exec $CVTBENCH plot --channel twist --set t_end=1 -o "$TMP/lim.$ext" ) 2>"$TMP/err"
		check "plot -o .$ext, file-size limit: exit 1" test $? -eq 1
		expect_text "plot -o .$ext, file-size limit: says the figure is incomplete" "$TMP/err" \
			"cannot write '$TMP/lim.$ext': gnuplot's output is incomplete"
		check "plot -o .$ext, file-size limit: no file" test ! -e "$TMP/lim.$ext"
	done
	echo "old figure" >"$TMP/keep.png"
	( ulimit -f 8; exec $CVTBENCH plot --channel twist --set t_end=1 -o "$TMP/keep.png" ) 2>/dev/null
	check "plot -o: an old target keeps its content" test "$(cat "$TMP/keep.png")" = "old figure"
	check "no temporary left by plot" no_temps
else
	ok "plot -o faults # skip gnuplot not installed"
fi

# a gnuplot that exits 0 after half a PNG (its writes failed unseen)
mkdir -p "$TMP/fake"
printf '#!/bin/sh\ncat >/dev/null\nprintf "\\211PNG\\r\\n\\032\\nhalf"\nexit 0\n' >"$TMP/fake/gnuplot"
chmod +x "$TMP/fake/gnuplot"
expect_status "truncated figure from a gnuplot that exits 0: exit 1" 1 \
	env PATH="$TMP/fake:$PATH" $CVTBENCH plot --channel twist --set t_end=1 -o "$TMP/half.png"
expect_text "truncated figure: says so" "$TMP/err" "cannot write '$TMP/half.png': gnuplot's output is incomplete"
check "truncated figure: no file" test ! -e "$TMP/half.png"

# SIGTERM while gnuplot writes: the temporary goes, exit 143
mkdir -p "$TMP/slow"
printf '#!/bin/sh\necho $$ >"%s"\nprintf "\\211PNG partial"\nexec sleep 30\n' "$TMP/slow.pid" >"$TMP/slow/gnuplot"
chmod +x "$TMP/slow/gnuplot"
PATH="$TMP/slow:$PATH" $CVTBENCH plot --channel twist --set t_end=1 -o "$TMP/sig.png" 2>"$TMP/err" &
pid=$!
n=0
while [ ! -s "$TMP/slow.pid" ] && [ $n -lt 200 ]; do sleep 0.1; n=$((n + 1)); done
sleep 0.2
kill -TERM "$pid"
wait "$pid"
st=$?
[ -s "$TMP/slow.pid" ] && kill "$(cat "$TMP/slow.pid")" 2>/dev/null
check "plot, SIGTERM: exit status 143" test "$st" -eq 143
check "plot, SIGTERM: no target" test ! -e "$TMP/sig.png"
check "plot, SIGTERM: no temporary" no_temps
expect_text "plot, SIGTERM: says so" "$TMP/err" "cvtbench: plot: interrupted (SIGTERM); '$TMP/sig.png' not written"
