# The scenario search path (man cvtbench-scenario(5), SEARCH PATH): a name
# that is not a file is looked up in $CVTBENCH_PATH, $XDG_DATA_HOME (or
# ~/.local/share), $XDG_DATA_DIRS, then the install prefix's folder; the first
# folder holding it wins; errors list every folder; `cvtbench scenarios`.
. tests/shell/lib.sh

B=$CVTBENCH
H=$TMP/home
mkdir -p "$H" "$TMP/work"
# every place, each with its own folder under $TMP
P1=$TMP/p1 P2=$TMP/p2 XH=$TMP/xdghome S1=$TMP/sys1 S2=$TMP/sys2
for d in "$P1" "$P2" "$XH/cvtbench/scenarios" "$S1/cvtbench/scenarios" "$S2/cvtbench/scenarios" \
	"$H/.local/share/cvtbench/scenarios"; do mkdir -p "$d"; done

# A scenario whose only line is an error names the file read: the place it came from.
bad() { # folder name
	mkdir -p "$(dirname "$1/$2")"
	printf '# %s in %s\nset ct abc\n' "$2" "$1" >"$1/$2"
}
env_all() { # command...: the search path with every place set
	env HOME="$H" CVTBENCH_PATH="$P1:$P2" XDG_DATA_HOME="$XH" XDG_DATA_DIRS="$S1:$S2" "$@"
}
# which NAME [env...]: the file `check NAME` read, from its error line
which_file() {
	name=$1; shift
	(cd "$TMP/work" && env "$@" "$B" check "$name" 2>&1 | sed -n 's/:2:8: error: .*//p' | head -n 1)
}

bad "$P1" only-p1.scn
bad "$P2" only-p2.scn
bad "$XH/cvtbench/scenarios" only-xh.scn
bad "$S1/cvtbench/scenarios" only-s1.scn
bad "$S2/cvtbench/scenarios" sub/only-s2.scn
bad "$H/.local/share/cvtbench/scenarios" only-home.scn
E="HOME=$H CVTBENCH_PATH=$P1:$P2 XDG_DATA_HOME=$XH XDG_DATA_DIRS=$S1:$S2"
# shellcheck disable=SC2086
{
	check "found in the first CVTBENCH_PATH folder" test "$(which_file only-p1.scn $E)" = "$P1/only-p1.scn"
	check "found in the second CVTBENCH_PATH folder" test "$(which_file only-p2.scn $E)" = "$P2/only-p2.scn"
	check "found in XDG_DATA_HOME/cvtbench/scenarios" test "$(which_file only-xh.scn $E)" = "$XH/cvtbench/scenarios/only-xh.scn"
	check "found in the first XDG_DATA_DIRS entry" test "$(which_file only-s1.scn $E)" = "$S1/cvtbench/scenarios/only-s1.scn"
	check "found in a sub-folder of the second XDG_DATA_DIRS entry" \
		test "$(which_file sub/only-s2.scn $E)" = "$S2/cvtbench/scenarios/sub/only-s2.scn"
	check "XDG_DATA_HOME set: ~/.local/share is not searched" test -z "$(which_file only-home.scn $E)"
	check "XDG_DATA_HOME unset: ~/.local/share/cvtbench/scenarios" \
		test "$(which_file only-home.scn HOME="$H" XDG_DATA_DIRS="$S1")" = "$H/.local/share/cvtbench/scenarios/only-home.scn"
	check "a relative XDG_DATA_HOME is ignored (~/.local/share instead)" \
		test "$(which_file only-home.scn HOME="$H" XDG_DATA_HOME=xdghome XDG_DATA_DIRS="$S1")" = "$H/.local/share/cvtbench/scenarios/only-home.scn"
	(cd "$TMP" && env HOME="$H" XDG_DATA_HOME=xdghome "$B" scenarios --path) >"$TMP/path-rel"
	check "a relative XDG_DATA_HOME is not on the path" sh -c "test -s '$TMP/path-rel' && ! grep -q '^xdghome' '$TMP/path-rel'"
	(cd "$TMP" && env HOME="$H" XDG_DATA_DIRS=sys1:"$S2" "$B" scenarios --path) >"$TMP/path-rel2"
	check "a relative XDG_DATA_DIRS entry is ignored" sh -c "test -s '$TMP/path-rel2' && ! grep -qv '^/' '$TMP/path-rel2'"
}

# a name present in every place: the first place wins, in the documented order
for d in "$P1" "$P2" "$XH/cvtbench/scenarios" "$S1/cvtbench/scenarios" "$S2/cvtbench/scenarios"; do
	bad "$d" everywhere.scn
done
# shellcheck disable=SC2086
{
	check "in two places: CVTBENCH_PATH's first folder wins" test "$(which_file everywhere.scn $E)" = "$P1/everywhere.scn"
	rm "$P1/everywhere.scn"
	check "then its second folder" test "$(which_file everywhere.scn $E)" = "$P2/everywhere.scn"
	rm "$P2/everywhere.scn"
	check "then XDG_DATA_HOME" test "$(which_file everywhere.scn $E)" = "$XH/cvtbench/scenarios/everywhere.scn"
	rm "$XH/cvtbench/scenarios/everywhere.scn"
	check "then the XDG_DATA_DIRS entries in order" test "$(which_file everywhere.scn $E)" = "$S1/cvtbench/scenarios/everywhere.scn"
	bad "$TMP/work" everywhere.scn
	check "a file of that name where it stands comes before the search path" \
		test "$(which_file everywhere.scn $E)" = "everywhere.scn"
	check "./NAME is a path only: not searched" test -z "$(which_file ./only-p1.scn $E)"
}

# the install prefix's folder comes last: a binary built with a prefix in $TMP
pfx=$TMP/prefix
mkdir -p "$pfx/share/cvtbench/scenarios"
bad "$pfx/share/cvtbench/scenarios" only-prefix.scn
bad "$pfx/share/cvtbench/scenarios" everywhere.scn
# the suite's make flags (asan's SAN) come through MAKEFLAGS
san=$(make -s --no-print-directory BUILD="$CVT_BUILD" --eval '_print_san: ; @echo $(SAN)' _print_san 2>/dev/null | grep -v '^make')
ldlibs=$(make -s --no-print-directory BUILD="$CVT_BUILD" --eval '_print_ldlibs: ; @echo $(LDFLAGS) $(LDLIBS)' _print_ldlibs 2>/dev/null | grep -v '^make')
# shellcheck disable=SC2086
if cc -std=c11 -D_POSIX_C_SOURCE=200809L -Iinclude $san -DCVT_DATADIR="\"$pfx/share/cvtbench/scenarios\"" \
	-c -o "$TMP/searchpath.o" src/lang/searchpath.c 2>"$TMP/link-err" &&
	cc $san -o "$TMP/cvtbench-prefix" "$CVT_BUILD/obj/cli/main.o" "$TMP/searchpath.o" \
		"$CVT_BUILD/libcvtbench.a" "$CVT_BUILD/libcvtcore.a" $ldlibs 2>"$TMP/link-err"; then
	BP=$TMP/cvtbench-prefix
	got=$(cd "$TMP/work" && env HOME="$H" XDG_DATA_DIRS="$S2" "$BP" check only-prefix.scn 2>&1 | sed -n 's/:2:8: error: .*//p')
	check "found in the install prefix's folder" test "$got" = "$pfx/share/cvtbench/scenarios/only-prefix.scn"
	got=$(cd "$TMP" && env HOME="$H" XDG_DATA_DIRS="$S1" "$BP" check everywhere.scn 2>&1 | sed -n 's/:2:8: error: .*//p')
	check "XDG_DATA_DIRS comes before the install prefix" test "$got" = "$S1/cvtbench/scenarios/everywhere.scn"
	(cd "$TMP" && env HOME="$H" XDG_DATA_DIRS="$S1" "$BP" scenarios --path) >"$TMP/path-pfx"
	check "--path ends with the prefix's folder" test "$(tail -n 1 "$TMP/path-pfx")" = "$pfx/share/cvtbench/scenarios	prefix"
else
	not_ok "relink with a prefix in \$TMP"; sed 's/^/#   /' "$TMP/link-err" | head -5
fi
check "the build's prefix folder is PREFIX/share/cvtbench/scenarios" \
	sh -c "cd '$TMP' && env HOME='$H' XDG_DATA_DIRS='$S1' '$B' scenarios --path | tail -n 1 | grep -qx \"\$(cat '$CVT_BUILD/prefix.stamp')/share/cvtbench/scenarios.prefix\""

# --- errors list every place searched ---
(cd "$TMP/work" && env_all "$B" run nowhere.scn) >"$TMP/out" 2>"$TMP/err"
check "a name found nowhere: exit 2" test $? -eq 2
expect_text "the error names the name and every folder searched" "$TMP/err" "cvtbench: cannot read 'nowhere.scn': no such file or directory, nor on the search path ($P1, $P2, $XH/cvtbench/scenarios, $S1/cvtbench/scenarios, $S2/cvtbench/scenarios,"
check "... and ends with the install prefix's folder" \
	grep -q "/share/cvtbench/scenarios)\$" "$TMP/err"
check "nothing on standard output" test ! -s "$TMP/out"
mkdir -p "$TMP/work/lib"
printf 'include missing.scn\n' >"$TMP/work/lib/top.scn"
(cd "$TMP/work" && env_all "$B" check lib/top.scn) >"$TMP/out" 2>"$TMP/err"
expect_text "a missing include names the path beside its file, then the name on the path" "$TMP/err" \
	"lib/top.scn:1:9: error: cannot include 'lib/missing.scn': no such file or directory, nor 'missing.scn' on the search path ($P1, $P2,"

# --- include: beside the including file first, then the search path ---
mkdir -p "$P1/vehicles"
printf '# a vehicle\ninclude base.scn\nset mass 300\n' >"$P1/vehicles/scooter.scn"
printf '# base of every vehicle\nset t_end 1\n' >"$P1/vehicles/base.scn"
printf '# decoy\nset ct abc\n' >"$P1/base.scn"
printf 'include vehicles/scooter.scn\nset ct 12\n' >"$TMP/work/mine.scn"
expect_status "include NAME from the search path, whose own includes resolve beside it" 0 \
	sh -c "cd '$TMP/work' && env HOME='$H' CVTBENCH_PATH='$P1' '$B' run mine.scn --summary"
printf 'set t_end 2\n' >"$TMP/work/base.scn"
printf 'include base.scn\n' >"$TMP/work/local.scn"
(cd "$TMP/work" && env HOME="$H" CVTBENCH_PATH="$P1" "$B" run local.scn --csv - --every 1) >"$TMP/local.csv" 2>"$TMP/err"
check "a relative include beside the file wins over the search path" test "$(tail -n 1 "$TMP/local.csv" | cut -d, -f1)" = 2
rm "$TMP/work/base.scn"
(cd "$TMP/work" && env HOME="$H" CVTBENCH_PATH="$P1/vehicles" "$B" run local.scn --csv - --every 1) >"$TMP/local.csv" 2>"$TMP/err"
check "... and the search path serves it when it is not beside" test "$(tail -n 1 "$TMP/local.csv" | cut -d, -f1)" = 1

# --- the include rules are unchanged on the search path ---
mkdir -p "$P2/adir.scn"
(cd "$TMP/work" && env HOME="$H" CVTBENCH_PATH="$P2" "$B" check adir.scn) >"$TMP/out" 2>"$TMP/err"
expect_text "a folder found on the path is not a regular file" "$TMP/err" "cannot read '$P2/adir.scn': not a regular file"
printf 'include cyc-b.scn\n' >"$P2/cyc-a.scn"
printf 'include cyc-a.scn\n' >"$P2/cyc-b.scn"
(cd "$TMP/work" && env HOME="$H" CVTBENCH_PATH="$P2" "$B" check cyc-a.scn) >"$TMP/out" 2>"$TMP/err"
expect_text "an include cycle through the search path is found" "$TMP/err" "include cycle: '$P2/cyc-a.scn' -> '$P2/cyc-b.scn' -> '$P2/cyc-a.scn'"

# --- cvtbench scenarios ---
bad "$P2" only-p1.scn
env_all "$B" scenarios >"$TMP/list" 2>"$TMP/err"
check "scenarios: exit 0" test $? -eq 0
pf=$(cat "$CVT_BUILD/prefix.stamp" 2>/dev/null)/share/cvtbench/scenarios
if [ -z "$(find "$pf" -name '*.scn' 2>/dev/null | head -n 1)" ]; then
	(cd "$TMP" && env HOME="$TMP/none" XDG_DATA_DIRS="$TMP/none" "$B" scenarios) >"$TMP/none.out" 2>"$TMP/none.err"
	expect_text "scenarios: none found says so" "$TMP/none.err" "no scenarios on the search path"
else
	ok "# skip: scenarios: none found ($pf is installed)"
fi
check "scenarios: a header line" grep -q '^name  *folder  *description$' "$TMP/list"
check "scenarios: name, folder, first comment line" \
	grep -q "^only-xh.scn  *$XH/cvtbench/scenarios  *only-xh.scn in $XH/cvtbench/scenarios\$" "$TMP/list"
check "scenarios: a name hidden by an earlier folder says so" \
	grep -q "^only-p1.scn  *$P2  *(hidden) only-p1.scn in $P2\$" "$TMP/list"
check "scenarios: the first copy is listed plainly" grep -q "^only-p1.scn  *$P1  *only-p1.scn in $P1\$" "$TMP/list"
check "scenarios: sub-folders give NAME with its folder part" grep -q "^sub/only-s2.scn " "$TMP/list"
env_all "$B" scenarios --names >"$TMP/names"
check "--names: each name once, sorted" test "$(grep -c '^only-p1.scn$' "$TMP/names")" = 1
check "--names: sorted" sh -c "test -s '$TMP/names' && LC_ALL=C sort -c '$TMP/names'"
check "--names: nothing but names" sh -c "! grep -q ' ' '$TMP/names'"
(cd "$TMP" && env_all "$B" scenarios --path) >"$TMP/path"
check "--path: CVTBENCH_PATH, XDG_DATA_HOME, XDG_DATA_DIRS in order" \
	test "$(head -n 5 "$TMP/path" | cut -f 2 | tr '\n' ' ')" = "CVTBENCH_PATH CVTBENCH_PATH XDG_DATA_HOME XDG_DATA_DIRS XDG_DATA_DIRS "
expect_status "scenarios: an unknown option is bad input" 2 "$B" scenarios --frob

# --- a checkout: its scenarios/ is on the path, from anywhere inside it ---
co=$TMP/checkout
mkdir -p "$co/man" "$co/scenarios/vehicles" "$co/src/deep"
: >"$co/man/cvtbench-scenario.5"
bad "$co/scenarios/vehicles" scooter-125.scn
(cd "$co/src/deep" && env HOME="$H" XDG_DATA_DIRS="$S1" "$B" scenarios --path) >"$TMP/co-path"
check "in a checkout: --path names its scenarios/ after CVTBENCH_PATH" \
	test "$(head -n 1 "$TMP/co-path")" = "$co/scenarios	checkout"
(cd "$co/src/deep" && env HOME="$H" XDG_DATA_DIRS="$S1" "$B" scenarios) >"$TMP/co-list" 2>&1
check "in a checkout: scenarios lists the checkout's" grep -q "^vehicles/scooter-125.scn  *$co/scenarios " "$TMP/co-list"
(cd "$co/src" && env HOME="$H" XDG_DATA_DIRS="$S1" "$B" check vehicles/scooter-125.scn) >"$TMP/out" 2>"$TMP/err"
expect_text "... found there from a sub-folder" "$TMP/err" "$co/scenarios/vehicles/scooter-125.scn:2:8: error:"
rm "$co/man/cvtbench-scenario.5"
(cd "$co" && env HOME="$H" XDG_DATA_DIRS="$S1" "$B" scenarios --path) >"$TMP/co-path"
check "a folder with scenarios/ but no man page is no checkout" sh -c "! grep -q checkout '$TMP/co-path'"

# --- did you mean ---
(cd "$TMP/work" && env HOME="$H" CVTBENCH_PATH="$co/scenarios" "$B" run scooter-125.scn) >"$TMP/out" 2>"$TMP/err"
check "a name in a sub-folder of the path: exit 2" test $? -eq 2
expect_text "... did you mean names it with its folder" "$TMP/err" "on the search path ($co/scenarios, "
expect_text "... after the folders" "$TMP/err" "); did you mean 'vehicles/scooter-125.scn'?"
(cd "$TMP/work" && env HOME="$H" CVTBENCH_PATH="$co/scenarios" "$B" check vehicles/scoter-125.scn) >"$TMP/out" 2>"$TMP/err"
expect_text "a key slip gets did you mean" "$TMP/err" "did you mean 'vehicles/scooter-125.scn'?"
(cd "$TMP/work" && env HOME="$H" CVTBENCH_PATH="$co/scenarios" "$B" check vehicles/scooter-125) >"$TMP/out" 2>"$TMP/err"
expect_text "a name without .scn gets did you mean" "$TMP/err" "did you mean 'vehicles/scooter-125.scn'?"
(cd "$TMP/work" && env HOME="$H" CVTBENCH_PATH="$co/scenarios" "$B" check zzzzzz.scn) >"$TMP/out" 2>"$TMP/err"
check "nothing near: no did you mean" sh -c "! grep -q 'did you mean' '$TMP/err'"

# --- unusable folders are skipped with a note; the lookup goes on ---
ok_dir=$TMP/okdir
mkdir -p "$ok_dir"
printf '# fine\nset t_end 0.1\n' >"$ok_dir/fine.scn"
ln -s loop "$TMP/loop"
: >"$TMP/afile"
mkdir -p "$TMP/okdir/sub" && ln -s .. "$TMP/okdir/sub/up"
(cd "$TMP/work" && env HOME="$H" CVTBENCH_PATH="$TMP/loop:$TMP/afile:$ok_dir" "$B" check fine.scn) >"$TMP/out" 2>"$TMP/err"
check "a symlink loop and a file in place of a folder do not stop the lookup" test $? -eq 0
expect_text "... the loop is skipped with a note" "$TMP/err" "cvtbench: note: search path: skipped '$TMP/loop': too many levels of symbolic links"
expect_text "... the file with another" "$TMP/err" "cvtbench: note: search path: skipped '$TMP/afile': not a folder"
(cd "$TMP/work" && env HOME="$H" CVTBENCH_PATH="$TMP/loop:$ok_dir" "$B" scenarios) >"$TMP/out" 2>"$TMP/err"
check "scenarios: a loop on the path does not stop the listing" grep -q "^fine.scn  *$ok_dir " "$TMP/out"
check "scenarios: a sub-folder leading back up is listed once, with a note" \
	sh -c "test \$(grep -c 'fine.scn' '$TMP/out') = 1 && grep -q \"skipped '$ok_dir/sub/up': a folder loop\" '$TMP/err'"
mkdir -p "$TMP/noread"
cp "$ok_dir/fine.scn" "$TMP/noread/"
chmod 000 "$TMP/noread"
if [ -r "$TMP/noread" ]; then
	ok "# skip: an unreadable folder (running as root, who reads it anyway; the loop and the file above are the root-proof cases)"
else
	(cd "$TMP/work" && env HOME="$H" CVTBENCH_PATH="$TMP/noread:$ok_dir" "$B" check fine.scn) >"$TMP/out" 2>"$TMP/err"
	check "an unreadable folder is skipped" test $? -eq 0
	expect_text "... with a note" "$TMP/err" "skipped '$TMP/noread': permission denied"
fi
chmod 755 "$TMP/noread"

# --- one folder by several names is searched once ---
mkdir -p "$TMP/work/d1"
(cd "$TMP/work" && env HOME="$H" CVTBENCH_PATH="d1:./d1:d1/:d1//.:$TMP/work/d1" "$B" scenarios --path) >"$TMP/out"
check "d1, ./d1, d1/, d1//. and its absolute name are one folder" test "$(grep -c CVTBENCH_PATH "$TMP/out")" = 1
check "... shown as written first, normalised" test "$(head -n 1 "$TMP/out")" = "d1	CVTBENCH_PATH"
(cd "$TMP/work" && env HOME="$H" CVTBENCH_PATH="d1:./d1:d1/" "$B" check none.scn) >"$TMP/out" 2>"$TMP/err"
# the list's entries, one a line (the folders' names, not the temporary
# folder's: its random name may hold "d1" itself)
check "... and listed once in the error" test "$(sed -n 's/.*search path (\(.*\))$/\1/p' "$TMP/err" |
	awk -F', ' '{ for (k = 1; k <= NF; k++) n += $k == "d1" || $k == "./d1" || $k == "d1/" } END { print n + 0 }')" = 1

# --- long names keep their reason ---
part=$(printf 'n%.0s' $(seq 1 200))
long=$part/$part/$part/$part
(cd "$TMP/work" && env HOME="$H" CVTBENCH_PATH="$ok_dir" "$B" check "sub/$long.scn") >"$TMP/out" 2>"$TMP/err"
expect_text "an 800-byte name not found keeps its reason" "$TMP/err" "': no such file or directory, nor on the search path ("
check "... the name is shortened in the middle, the message ends whole" sh -c "grep -q 'nnn\.\.\.nnn' '$TMP/err' && grep -q ')\$' '$TMP/err'"
many=
for k in $(seq 1 40); do many="$many:$TMP/$part/$part-$k"; done
(cd "$TMP/work" && env HOME="$H" CVTBENCH_PATH="${many#:}:$co/scenarios" "$B" check scooter-125.scn) >"$TMP/out" 2>"$TMP/err"
expect_text "forty long folders: the list says how many more" "$TMP/err" "more (cvtbench scenarios --path)); did you mean 'vehicles/scooter-125.scn'?"
