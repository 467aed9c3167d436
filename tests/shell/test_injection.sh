# Injection and special files (issue 6): nothing from a CSV column name, an
# output file name, a scenario file name or a title reaches a shell or
# gnuplot unquoted (test_cli_plot.sh covers scenario names and titles; here:
# CSV column names and -o names); `include` and the scenario argument refuse
# what is not a regular file (FIFOs, devices, folders) without opening it,
# so nothing blocks.
. tests/shell/lib.sh

png_ok() { # FILE: PNG signature and a non-trivial size
	[ "$(od -An -tx1 -N8 "$1" | tr -d ' \n')" = 89504e470d0a1a0a ] && [ "$(wc -c < "$1")" -gt 2000 ]
}
none_made() {
	[ -z "$(find "$TMP" . -maxdepth 2 -name 'pwned*' 2>/dev/null)" ]
}

if command -v gnuplot >/dev/null 2>&1; then
	mkdir -p "$TMP/w"
	col="it's\`touch pwned1\`;system(\"touch pwned2\")\$(touch pwned3)@x"
	printf 't,%s\n0,1\n1,2\n2,1.5\n' "$col" >"$TMP/w/data.csv"
	out="o\`touch pwned4\`'\$(touch pwned5)\";system('touch pwned6').png"
	(cd "$TMP/w" && "$CVTBENCH" plot data.csv --channel "$col" -o "$out") >"$TMP/out" 2>"$TMP/err"
	check "hostile CSV column and output name: plot succeeds" test $? -eq 0
	check "hostile output name: the figure has exactly that name" png_ok "$TMP/w/$out"
	(cd "$TMP/w" && "$CVTBENCH" plot data.csv --channel "$col" --size 60x15) >"$TMP/out" 2>"$TMP/err"
	check "hostile CSV column: text plot succeeds" test $? -eq 0
	check "hostile names: nothing ran" none_made
	(cd "$TMP/w" && CVTBENCH_PLOT_SCRIPT=1 "$CVTBENCH" plot data.csv --channel "$col" -o "$out") >"$TMP/script"
	expect_text "hostile CSV column: one quoted gnuplot string, quote doubled" "$TMP/script" \
		"set ylabel 'it''s\`touch pwned1\`;system(\"touch pwned2\")\$(touch pwned3)@x' noenhanced"
	check "hostile output name: never in the script" test -z "$(grep -F 'pwned4' "$TMP/script")"
else
	ok "plot injection # skip gnuplot not installed"
fi

# include and the scenario argument: only regular files
mkfifo "$TMP/fifo"
ln -s "$TMP/fifo" "$TMP/fifo-link"
mkdir -p "$TMP/dir"
for special in "$TMP/fifo" "$TMP/fifo-link" /dev/null /dev/zero "$TMP/dir"; do
	printf 'include %s\n' "$special" >"$TMP/inc.scn"
	expect_status "include $special refused" 2 $CVTBENCH check "$TMP/inc.scn"
	expect_text "include $special: says why" "$TMP/err" "$TMP/inc.scn:1:9: error: cannot include '$special': not a regular file"
	expect_status "run $special refused" 2 $CVTBENCH run "$special"
	expect_text "run $special: says why" "$TMP/err" "cannot read '$special': not a regular file"
done
printf 'include inc2.scn\n' >"$TMP/inc.scn"
printf 'set kt 400\n' >"$TMP/inc2.scn"
expect_status "include of a regular file still works" 0 $CVTBENCH check "$TMP/inc.scn"
# standard input as '-' is allowed (a pipe), /dev/stdin by name is not a regular file
expect_status "scenario '-' from a pipe" 0 sh -c "printf 'set t_end 0.5\n' | $CVTBENCH run - --summary"
