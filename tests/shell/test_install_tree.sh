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
