# The Debian package round trip, when dpkg-buildpackage is here: `make deb`
# (from a copy of the source, into $TMP; lintian is left to make deb-test),
# then tests/deb-test.sh extracts it and runs the extracted binary on an
# installed scenario.
. tests/shell/lib.sh

if ! command -v dpkg-buildpackage >/dev/null 2>&1 || ! command -v dh >/dev/null 2>&1; then
	ok "# skip: no dpkg-buildpackage/debhelper here (apt-get install debhelper devscripts fakeroot)"
	exit 0
fi
# a make of its own: not the suite's flags (asan) or jobserver; noopt
# (-O0, Debian's other flags kept): the test checks the packaging, not the
# package's speed, and the compile at -O2 was half the test's CPU
env -u MAKEFLAGS -u MFLAGS -u MAKELEVEL -u BUILD DEB_BUILD_OPTIONS="noautodbgsym noopt" \
	make -s deb DEB_DIR="$TMP/deb" LINTIAN= >"$TMP/deb.log" 2>&1
rc=$?
check "make deb builds the package" test "$rc" -eq 0
[ "$rc" -eq 0 ] || tail -n 20 "$TMP/deb.log" | sed 's/^/#   /'
grep -q '^smoke test: ok$' "$TMP/deb.log"
check "the package's own test step ran the smoke test" test $? -eq 0
deb=$(ls "$TMP/deb"/cvtbench_*.deb 2>/dev/null | head -n 1)
check "the .deb is named cvtbench_VERSION_ARCH.deb" \
	test "$(basename "$deb")" = "cvtbench_$(cat VERSION)_$(dpkg --print-architecture).deb"
check "make deb wrote nothing beside the source folder" test ! -e ../cvtbench_"$(cat VERSION)"_"$(dpkg --print-architecture)".changes
if [ -n "$deb" ]; then
	sh tests/deb-test.sh "$deb" "$CVTBENCH"
fi
