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
	# as a reader sees it at 80 columns: no "table wider than line width"
	# or any other warning from man's groff run
	env MANWIDTH=80 MANPAGER=cat PAGER=cat man -l "$page" >"$TMP/man.txt" 2>"$TMP/man.err"
	check "MANWIDTH=80 man -l $page: no warnings" test ! -s "$TMP/man.err"
	sed 's/^/#   /' "$TMP/man.err" | head -5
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
# the names the man page documents, read once (a grep a name was ~0.7 s)
documented=" $(sed -n 's/^\.BR \([^ ]*\) .*/\1/p' man/cvtbench.1 | tr '\n' ' ') "
for name in $($CVTBENCH params | tail -n +2 | cut -d' ' -f1); do
	case $documented in *" $name "*) ok "man page documents $name" ;; *) not_ok "man page documents $name" ;; esac
done

# README's worked examples print what the program prints
readme_block() { # the indented lines after "    $ COMMAND", up to a blank line
	awk -v cmd="    \$ $1" '$0 == cmd { on = 1; next } on && /^$/ { exit } on { sub(/^    /, ""); print }' README.md
}
for cmd in "cvtbench run --summary" "cvtbench run --csv - --every 5 --columns ratio,rp,rs,n_p_rpm,v_kmh,twist,torque"; do
	readme_block "$cmd" >"$TMP/readme-out"
	(cd "$TMP" && PATH="$(dirname "$CVTBENCH"):$PATH" sh -c "$cmd") >"$TMP/real-out"
	check "README example is current: $cmd" test -s "$TMP/readme-out"
	expect_same "README example output: $cmd" "$TMP/readme-out" "$TMP/real-out"
done
sweep_row=$($CVTBENCH sweep --vary ct=5 --vary rate=0.06 --metric peak_twist --set t_end=6 --jobs 1 | tail -1)
expect_text "README sweep example row is current" README.md "$sweep_row"
expect_text "man page sweep example row is current" man/cvtbench.1 "$sweep_row"

# ---- references to documents ----
# Every reference to a document in the project's files is doc/X.md, the
# file exists, and a quoted heading after it (doc/MODEL.md "Energy ledger")
# is one of that file's headings without its leading number. Bare names of
# the docs (VARIATOR.md, MODEL.md), ../shared and "section N" citations are
# refused: numbers move when a section is added, names do not.
doc_files() { # ROOT: the files whose references must resolve
	# text files only (grep -I), one grep for them all rather than one a file
	(cd "$1" && find src include scenarios man completion debian tests doc README.md \
		-type f ! -path 'tests/golden/*' ! -name test_docs.sh -print0 2>/dev/null |
		xargs -0 grep -Il . 2>/dev/null | LC_ALL=C sort)
}
doc_refs() { # ROOT [FILE]: prints one line per bad reference; fails if any
	# (FILE: that file only, if it is one of doc_files': a planted
	# reference needs the scan of its file, not of the whole tree)
	(cd "$1" && for d in doc/*.md; do
		sed -n 's/^#\{1,6\}[ 	]\{1,\}//p' "$d" | sed 's/^[0-9]\{1,\}\.[ 	]\{1,\}//; s/[ 	]*$//' |
			sed "s|^|H	$d	|"
	done
	doc_files . | while read -r f; do [ -z "$2" ] || [ "$f" = "$2" ] && echo "F	$f"; done) >"$TMP/doc-index"
	(cd "$1" && awk -F'	' '
		FNR == NR { if ($1 == "H") head[$2 "\t" $3] = 1; else if ($1 == "F") files[++nf] = $2
			    if ($1 == "H") doc[$2] = 1; next }
		END {
			for (k = 1; k <= nf; k++) scan(files[k])
			exit bad > 0
		}
		function report(f, pos, msg) { print f ":" line_of(pos) ": " msg; bad++ }
		function line_of(pos,   l) { for (l = nl; l > 1 && start[l] > pos; l--) ; return l }
		function scan(f,   s, line, rest, pos, ref, after, q, h, tok) {
			s = ""; nl = 0
			while ((getline line < f) > 0) {
				start[++nl] = length(s) + 1
				sub(/^[ \t]*(\/\*+|\*+\/?|\/\/+|#+|\.\\"|;+)?[ \t]*/, "", line)
				s = s line " "
			}
			close(f)
			# every NAME.md: doc/NAME.md of an existing doc, or README.md
			rest = s; pos = 0
			while (match(rest, /[A-Za-z0-9_.\/-]*\.md/)) {
				tok = substr(rest, RSTART, RLENGTH); pos += RSTART; after = substr(rest, RSTART + RLENGTH)
				rest = after; pos += RLENGTH - 1
				if (tok == "README.md" || tok ~ /\/README\.md$/) continue
				if (tok !~ /^doc\/[^\/]+$/) { report(f, pos, "bare or outside reference " tok " (cite doc/NAME.md \"Heading\")"); continue }
				if (!(tok in doc)) { report(f, pos, tok " does not exist"); continue }
				if (after !~ /^ *\(?"/) continue
				q = index(after, "\""); h = substr(after, q + 1); q = index(h, "\"")
				if (q == 0) { report(f, pos, tok ": unterminated heading"); continue }
				h = substr(h, 1, q - 1); gsub(/[ \t]+/, " ", h); sub(/^ /, "", h); sub(/ $/, "", h)
				if (!((tok "\t" h) in head)) report(f, pos, tok " has no heading \"" h "\"")
			}
			rest = s; pos = 0
			while (match(rest, /\.\.\/shared|[Ss]ections? [0-9]+|[Nn]ote A([^A-Za-z]|$)/)) {
				report(f, pos + RSTART, "\"" substr(rest, RSTART, RLENGTH) "\": cite a doc by path and heading name")
				pos += RSTART + RLENGTH - 1; rest = substr(rest, RSTART + RLENGTH)
			}
		}' "$TMP/doc-index")
}
doc_refs . >"$TMP/refs"
check "every doc reference resolves to a file and a heading" test ! -s "$TMP/refs"
sed 's/^/#   /' "$TMP/refs" | head -20

# no doc has two sections of one name: a citation names exactly one
for d in doc/*.md; do
	sed -n 's/^#\{1,6\}[ 	]\{1,\}//p' "$d" | sed 's/^[0-9]\{1,\}\.[ 	]\{1,\}//' | sort | uniq -d >"$TMP/dup"
	check "$d: every heading is unique" test ! -s "$TMP/dup"
	sed 's/^/#   /' "$TMP/dup"
done

# The checker itself, on a copy of the tree: clean as the tree is, and
# each planted bad reference is caught on its line. A heading split over
# comment lines still resolves; one cited with its number does not.
mkdir "$TMP/tree"
cp -R src include scenarios man completion debian tests doc README.md "$TMP/tree/"
check "doc reference check: a copy of the tree is clean" doc_refs "$TMP/tree"
printf '/* doc/MODEL.md "Energy\n * ledger" and doc/ARCHITECTURE.md "Components" */\n' >>"$TMP/tree/src/core/road.c"
check "doc reference check: a heading split over comment lines resolves" doc_refs "$TMP/tree"
plant() { # NAME FILE TEXT EXPECT: TEXT appended to FILE is reported as EXPECT
	cp "$TMP/tree/$2" "$TMP/plant-saved"
	n=$(($(wc -l <"$TMP/tree/$2") + 1))
	printf '%s\n' "$3" >>"$TMP/tree/$2"
	if doc_refs "$TMP/tree" "$2" >"$TMP/plant-out"; then
		not_ok "doc reference check catches $1 (it passed)"
	else
		expect_text "doc reference check catches $1 on its line" "$TMP/plant-out" "$2:$n: $4"
	fi
	cp "$TMP/plant-saved" "$TMP/tree/$2"
}
plant "a missing heading" src/core/road.c '/* doc/MODEL.md "Energy budget" */' 'doc/MODEL.md has no heading "Energy budget"'
plant "a heading cited with its number" include/cvtbench/core/road.h '/* doc/MODEL.md "6. Energy ledger" */' 'doc/MODEL.md has no heading "6. Energy ledger"'
plant "a missing doc" scenarios/default.scn '# doc/VARIATOR.md' 'doc/VARIATOR.md does not exist'
plant "a bare doc name" include/cvtbench/core/sim.h '/* VARIATOR.md section 3 */' 'bare or outside reference VARIATOR.md'
plant "a reference outside the repository" README.md 'see ../shared/ARCHITECTURE.md' '"../shared"'
plant "a section number" man/cvtbench.1 'the ledger (doc/MODEL.md section 6)' '"section 6"'
plant "a missing heading in a test" tests/shell/test_cli_run.sh '# doc/VARIATOR-calibration.md "The 50 cc scooter"' 'doc/VARIATOR-calibration.md has no heading "The 50 cc scooter"'

# doc/MODEL.md's tables are the program's: every parameter row's default
# and unit, every channel's and summary key's unit; every parameter has a
# row, every channel and key is named
$CVTBENCH params | tail -n +2 | awk '{ print "P", $1, $2, $3 }' >"$TMP/prog"
$CVTBENCH params --channels | tail -n +2 | awk '{ print "C", $1, $2 }' >>"$TMP/prog"
$CVTBENCH params --metrics | tail -n +2 | awk '{ print "K", $1, $2 }' >>"$TMP/prog"
awk -F'|' '
	function trim(s) { gsub(/^[ \t`]+|[ \t`]+$/, "", s); return s }
	/^\|/ {
		a = trim($2); b = trim($3); c = trim($4)
		if (!hdr) { hdr = 1; kind = a == "name" && b == "default" ? "P" : a == "channel" ? "C" : a == "key" ? "K" : ""; next }
		if (a ~ /^-+$/ || kind == "") next
		if (kind == "P") print "P", a, b, c
		else print kind, a, b
		next
	}
	{ hdr = 0 }' doc/MODEL.md >"$TMP/doc-rows"
awk 'FNR == NR { prog[$1 " " $2] = $0; next }
	!(($1 " " $2) in prog) { print "doc/MODEL.md: no such " ($1 == "P" ? "parameter" : $1 == "C" ? "channel" : "summary key") " " $2; next }
	prog[$1 " " $2] != $0 { print "doc/MODEL.md: \"" $0 "\", the program: \"" prog[$1 " " $2] "\"" }' \
	"$TMP/prog" "$TMP/doc-rows" >"$TMP/table-diff"
check "doc/MODEL.md's parameter, channel and key rows are the program's" test ! -s "$TMP/table-diff"
sed 's/^/#   /' "$TMP/table-diff" | head -10
for p in $(awk '$1 == "P" { print $2 }' "$TMP/prog"); do
	awk -v p="$p" '$1 == "P" && $2 == p { f = 1 } END { exit !f }' "$TMP/doc-rows" ||
		echo "no row for parameter $p"
done >"$TMP/missing"
for w in $(awk '$1 != "P" { print $2 }' "$TMP/prog"); do
	grep -qw -- "$w" doc/MODEL.md || echo "$w is not named"
done >>"$TMP/missing"
check "doc/MODEL.md has a row for every parameter and names every channel and key" test ! -s "$TMP/missing"
sed 's/^/#   /' "$TMP/missing" | head -10

# --- doc slips of issue 23 ---
check "README, man pages and scenarios point at no folder outside the repository (../shared)" \
	sh -c "! grep -rn '\.\./shared' README.md man scenarios"
figs=$(grep -o 'FIG_DIR)/[A-Za-z0-9_-]*\.png' Makefile | sed 's|.*)/||' | sort -u)
check "make figures draws some figures" test -n "$figs"
for f in $figs; do
	check "figure $f is committed under figures/" test -s "figures/$f"
done
for f in shift-curve-rollers.png t-0-50-vs-roller.png shift-rpm-vs-roller.png; do
	check "README shows the mechanical figure $f" grep -q "](figures/$f)" README.md
done
# the worked example's claim is the number printed beside it
res=$($CVTBENCH run --summary | sed -n 's/^energy_residual=//p')
said=$(sed -n 's/.*energy balance$//; s/^closes to \([0-9.e+-]*\) .*/\1/p' README.md | head -n 1)
check "README's 'closes to $said' is the printed energy_residual $res to one digit" \
	test "$(LC_ALL=C printf '%.0e' "$res")" = "$said"
# the scooter preset's header states its shift_rpm_mean
m=$($CVTBENCH run scenarios/vehicles/scooter-125.scn --metric shift_rpm_mean | sed -n 's/^shift_rpm_mean=//p')
check "the scooter preset's header gives its shift_rpm_mean ($m)" \
	sh -c "sed -n '1,/^\$/p' scenarios/vehicles/scooter-125.scn | sed 's/^# *//' | tr '\n' ' ' |
		grep -q 'shift_rpm_mean[^.]* is $(LC_ALL=C printf '%.0f' "$m") rpm'"
check "the man page's screen section names layout 4" grep -q "layout 4: engine speed" man/cvtbench.1
