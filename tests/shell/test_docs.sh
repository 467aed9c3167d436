# Documentation: man pages lint clean, the parameter table in cvtbench(1)
# is the one the program has, README opens with the two commands.
. tests/shell/lib.sh

for page in man/*.[0-9]; do
	if command -v mandoc >/dev/null 2>&1; then
		mandoc -T lint "$page" >"$TMP/lint" 2>&1
		check "mandoc -T lint $page is clean" test ! -s "$TMP/lint"
		sed 's/^/#   /' "$TMP/lint" | head -5
	fi
	groff -man -t -ww -z "$page" >"$TMP/groff" 2>&1
	check "groff -ww $page is clean" test ! -s "$TMP/groff"
done

$CVTBENCH params --man >"$TMP/params.roff"
sed -n '/^\.\\" BEGIN params/,/^\.\\" END params/p' man/cvtbench.1 | sed '1d;$d' >"$TMP/params.man"
expect_same "man page parameter table equals 'cvtbench params --man'" "$TMP/params.roff" "$TMP/params.man"
# the CHANNELS and METRICS lists are the tables' too
for table in channels metrics; do
	$CVTBENCH params --$table --man >"$TMP/$table.roff"
	sed -n "/^\.\\\\\" BEGIN $table/,/^\.\\\\\" END $table/p" man/cvtbench.1 | sed '1d;$d' >"$TMP/$table.man"
	check "man page $table list is not empty" test -s "$TMP/$table.man"
	expect_same "man page $table list equals 'cvtbench params --$table --man'" "$TMP/$table.roff" "$TMP/$table.man"
done

check "README opens with make run" sh -c "head -20 README.md | grep -q 'make run'"
check "README opens with make test" sh -c "head -20 README.md | grep -q 'make test'"
for name in $($CVTBENCH params | tail -n +2 | cut -d' ' -f1); do
	check "man page documents $name" grep -q "^\.BR $name " man/cvtbench.1
done

# README's worked examples print what the program prints
readme_block() { # the indented lines after "    $ COMMAND", up to a blank line
	awk -v cmd="    \$ $1" '$0 == cmd { on = 1; next } on && /^$/ { exit } on { sub(/^    /, ""); print }' README.md
}
for cmd in "cvtbench run --summary" "cvtbench run --csv - --every 5 | cut -d, -f1,2,5,6,11,13,15,17"; do
	readme_block "$cmd" >"$TMP/readme-out"
	(cd "$TMP" && PATH="$(dirname "$CVTBENCH"):$PATH" sh -c "$cmd") >"$TMP/real-out"
	check "README example is current: $cmd" test -s "$TMP/readme-out"
	expect_same "README example output: $cmd" "$TMP/readme-out" "$TMP/real-out"
done
sweep_row=$($CVTBENCH sweep --vary ct=5 --vary rate=0.06 --metric peak_twist --set t_end=6 --jobs 1 | tail -1)
expect_text "README sweep example row is current" README.md "$sweep_row"
expect_text "man page sweep example row is current" man/cvtbench.1 "$sweep_row"
