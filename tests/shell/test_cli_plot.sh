# cvtbench plot: PNG and SVG through gnuplot, text plots, CSV inputs,
# hostile names (quotes, backticks, system(), $(), newlines) harmless,
# gnuplot missing or failing leaves no file, bad input exits 2.
. tests/shell/lib.sh

png_ok() { # FILE: PNG signature and a non-trivial size
	[ "$(od -An -tx1 -N8 "$1" | tr -d ' \n')" = 89504e470d0a1a0a ] && [ "$(wc -c < "$1")" -gt 5000 ]
}

expect_status "png of two channels" 0 $CVTBENCH plot --channel rp,rs --set t_end=4 -o "$TMP/r.png"
check "png signature and size" png_ok "$TMP/r.png"
expect_status "svg of two scenarios" 0 $CVTBENCH plot scenarios/loads/smooth.scn scenarios/loads/rough.scn \
	--channel torque_load --set t_end=3 -o "$TMP/l.svg"
check "svg is an svg" grep -q '<svg' "$TMP/l.svg"
check "svg legend names the scenarios" grep -q '>rough<' "$TMP/l.svg"
check "svg axis has the display unit" grep -q 'torque_load (N\*m)' "$TMP/l.svg"
expect_status "text plot without -o" 0 $CVTBENCH plot --channel v_kmh --set t_end=3 --size 70x20
check "text plot is 20 lines" test "$(wc -l < "$TMP/out")" -ge 19
expect_text "text plot has the legend" "$TMP/out" "default"

# CSV inputs: a sweep's columns by name
$CVTBENCH sweep --vary rate=0.1:0.5:0.1 --metric peak_twist --set t_end=2 >"$TMP/s.csv"
expect_status "plot a sweep CSV" 0 $CVTBENCH plot "$TMP/s.csv" --channel peak_twist --vs rate -o "$TMP/s.png"
check "sweep png" png_ok "$TMP/s.png"
CVTBENCH_PLOT_SCRIPT=1 $CVTBENCH plot "$TMP/s.csv" --channel peak_twist --vs rate >"$TMP/script" 2>"$TMP/err"
check "the sweep's 5 points are the data" test "$(sed -n '/^plot /,$p' "$TMP/script" | grep -c '^0\.[1-5] ')" -eq 5
expect_text "the legend is the file name" "$TMP/script" "title 's' noenhanced"
expect_text "the x label has the parameter's unit" "$TMP/script" "set xlabel 'rate (1/s)'"

# hostile names: a scenario whose file name tries every way into gnuplot or
# a shell (run from $TMP, where the commands would leave their files)
bad_name="it's \`touch pwned1\` system(\"touch pwned2\") \$(touch pwned3) @x
set output 'pwned4'"
mkdir -p "$TMP/d"
cp scenarios/default.scn "$TMP/d/$bad_name.scn"
(cd "$TMP" && "$CVTBENCH" plot "d/$bad_name.scn" --channel twist --set t_end=2 \
	--title "t\`touch pwned5\`'; system('touch pwned6')
set output 'pwned7'" -o h.png) >"$TMP/out" 2>"$TMP/err"
check "hostile names: plot succeeds" test $? -eq 0
check "hostile names: the figure is made" png_ok "$TMP/h.png"
none_made() {
	for k in 1 2 3 4 5 6 7; do
		[ -e "$TMP/pwned$k" ] || [ -e "$TMP/d/pwned$k" ] || [ -e "pwned$k" ] && return 1
	done
	return 0
}
check "hostile names: nothing ran, nothing extra written" none_made
(cd "$TMP" && CVTBENCH_PLOT_SCRIPT=1 "$CVTBENCH" plot "d/$bad_name.scn" --channel twist --set t_end=0.1) >"$TMP/script"
expect_text "hostile names: quote doubled, newline replaced" "$TMP/script" \
	"title 'it''s \`touch pwned1\` system(\"touch pwned2\") \$(touch pwned3) @x?set output ''pwned4''' noenhanced"
check "hostile names: no 'set output' line in the script" test -z "$(grep -n '^set output' "$TMP/script")"

# no gnuplot on PATH: clear message, exit 1, nothing written
mkdir -p "$TMP/nobin"
expect_status "without gnuplot: exit 1" 1 env PATH="$TMP/nobin" "$CVTBENCH" plot --channel twist -o "$TMP/no.png"
expect_text "without gnuplot: says so" "$TMP/err" "gnuplot not found on PATH"
check "without gnuplot: no file" test ! -e "$TMP/no.png"

# a gnuplot that fails half-way: no partial file
mkdir -p "$TMP/fakebin"
printf '#!/bin/sh\nprintf "partial"\nexit 3\n' >"$TMP/fakebin/gnuplot"
chmod +x "$TMP/fakebin/gnuplot"
expect_status "failing gnuplot: exit 1" 1 env PATH="$TMP/fakebin:$PATH" "$CVTBENCH" plot --channel twist \
	--set t_end=1 -o "$TMP/part.png"
expect_text "failing gnuplot: says so" "$TMP/err" "gnuplot failed (exit status 3)"
check "failing gnuplot: no file, no temporary" test -z "$(ls -A "$TMP" | grep part)"

# bad input: exit 2
for args in "--set t_end=1" "--channel twst" "--channel twist -o x.pdf" "--channel twist --vs tt" \
	"--channel twist --xrange 1" "--channel twist --xrange 2:1" "--channel twist --size 5" \
	"--channel twist --frobnicate" "scenarios/nonexistent.scn --channel twist" \
	"$TMP/s.csv --channel nope --vs rate" "--channel twist --set ct=-1"; do
	# shellcheck disable=SC2086
	$CVTBENCH plot $args >"$TMP/out" 2>"$TMP/err"
	st=$?
	if [ $st -eq 2 ] && [ -s "$TMP/err" ]; then ok "plot: bad input '$args' exits 2"; else
		not_ok "plot: bad input '$args' (exit $st)"; head -3 "$TMP/err" | sed 's/^/#   /'
	fi
done
$CVTBENCH plot --channel twst 2>"$TMP/err"
expect_text "unknown channel suggests" "$TMP/err" "(did you mean 'twist'?)"

# a missing CSV column: the full path, and the closest name or the list
$CVTBENCH sweep --vary rate=0.1,0.2 --metric peak_twist --set t_end=2 --jobs 1 >"$TMP/sw1.csv"
expect_status "missing column refused" 2 $CVTBENCH plot "$TMP/sw1.csv" --channel peak_twist --vs ratee -o "$TMP/nc.png"
expect_text "missing column suggests" "$TMP/err" "'$TMP/sw1.csv' has no column 'ratee' (did you mean 'rate'?)"
expect_status "unknown column refused" 2 $CVTBENCH plot "$TMP/sw1.csv" --channel zzz --vs rate -o "$TMP/nc.png"
expect_text "unknown column lists the columns" "$TMP/err" "has no column 'zzz' (it has: rate, peak_twist, error)"
check "no figure written" test ! -e "$TMP/nc.png"
