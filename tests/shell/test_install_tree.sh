# make install / uninstall into a staging root (DESTDIR): every file where
# the README says, and the installed binary finds the installed scenarios.
. tests/shell/lib.sh

root=$TMP/root
prefix=$(cat "$CVT_BUILD/prefix.stamp" 2>/dev/null || echo /usr/local)
# the build's own PREFIX and STATIC_LIBS, so nothing is rebuilt or
# relinked (the other tests run the binary meanwhile); a make of its own
static=$(cat "$CVT_BUILD/link.stamp" 2>/dev/null || echo yes)
mk() { env -u MAKEFLAGS -u MFLAGS -u MAKELEVEL make -s BUILD="$CVT_BUILD" PREFIX="$prefix" STATIC_LIBS="$static" \
	DESTDIR="$root" DEPS= "$@"; }
mk install >"$TMP/log" 2>&1
check "make install DESTDIR=... succeeds" test $? -eq 0
sed 's/^/#   /' "$TMP/log" | head -5
p=$root$prefix
for f in bin/cvtbench share/man/man1/cvtbench.1 share/man/man5/cvtbench-scenario.5 \
	share/bash-completion/completions/cvtbench share/cvtbench/scenarios/default.scn \
	share/cvtbench/scenarios/loads/rough.scn; do
	check "installs PREFIX/$f" test -f "$p/$f"
done
check "installs every scenario" \
	test "$(cd "$p/share/cvtbench/scenarios" && find . -name '*.scn' | sort)" = "$(cd scenarios && find . -name '*.scn' | sort)"
same_scenarios() {
	(cd scenarios && find . -name '*.scn' | sort) | while read -r f; do
		cmp -s "scenarios/$f" "$p/share/cvtbench/scenarios/$f" || { echo "differs: $f"; return 1; }
	done
}
check "the installed scenarios are the shipped ones" same_scenarios
check "the binary is executable, the data is not" \
	sh -c "test -x '$p/bin/cvtbench' && test ! -x '$p/share/cvtbench/scenarios/default.scn'"
expect_same "the installed completion is the build's" "$CVT_BUILD/completion/cvtbench" "$p/share/bash-completion/completions/cvtbench"
mkdir -p "$TMP/home" "$TMP/work"
(cd "$TMP/work" && env -u CVTBENCH_PATH -u XDG_DATA_HOME HOME="$TMP/home" XDG_DATA_DIRS="$p/share" \
	"$p/bin/cvtbench" run damping/ct-10.scn --summary) >"$TMP/summary" 2>"$TMP/err"
"$CVTBENCH" run scenarios/damping/ct-10.scn --summary >"$TMP/ref"
expect_same "the installed binary runs an installed scenario by name" "$TMP/ref" "$TMP/summary"
mk uninstall >"$TMP/log" 2>&1
check "make uninstall succeeds" test $? -eq 0
check "make uninstall leaves no file" test -z "$(find "$root" -type f)"

# make install for another prefix installs a copy linked for it and leaves
# build/cvtbench (which the other tests run meanwhile) and the build's prefix
# as they are; a fixed prefix, so that the copy's folder is reused
before=$(ls -li "$CVT_BUILD/cvtbench"; cksum <"$CVT_BUILD/cvtbench"; cat "$CVT_BUILD/prefix.stamp")
root2=$TMP/root2
env -u MAKEFLAGS -u MFLAGS -u MAKELEVEL make -s BUILD="$CVT_BUILD" PREFIX=/opt/cvtbench-test-prefix \
	STATIC_LIBS="$static" DESTDIR="$root2" DEPS= install >"$TMP/log2" 2>&1
check "make install PREFIX=another succeeds" test $? -eq 0
sed 's/^/#   /' "$TMP/log2" | head -5
after=$(ls -li "$CVT_BUILD/cvtbench"; cksum <"$CVT_BUILD/cvtbench"; cat "$CVT_BUILD/prefix.stamp")
check "... build/cvtbench is the same file, unchanged, and the build's prefix too" test "$before" = "$after"
(cd "$TMP" && env HOME="$TMP/home" XDG_DATA_DIRS="$TMP/none" \
	"$root2/opt/cvtbench-test-prefix/bin/cvtbench" scenarios --path) >"$TMP/path2"
check "... the installed copy searches that prefix's folder" \
	test "$(tail -n 1 "$TMP/path2")" = "/opt/cvtbench-test-prefix/share/cvtbench/scenarios	prefix"
check "make run SCENARIO=FILE opens FILE" \
	sh -c "env -u MAKEFLAGS -u MFLAGS -u MAKELEVEL make -n --no-print-directory BUILD='$CVT_BUILD' DEPS= run SCENARIO=vehicles/scooter-125.scn 2>/dev/null | grep -qx \"$CVT_BUILD/cvtbench tui 'vehicles/scooter-125.scn'\""
