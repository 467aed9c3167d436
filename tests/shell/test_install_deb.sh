# The Debian package round trip, when dpkg-buildpackage is here: `make deb`
# (from a copy of the source, into $TMP; lintian is left to make deb-test)
# from the suite's build (DEB_SEED, the Makefile's deb target: debian/rules
# compiles only searchpath.o for PREFIX=/usr and links the program shared),
# then tests/deb-test.sh checks the package's files and runs the extracted
# binary on an installed scenario. The compile of every file with Debian's
# flags is make deb-test's (CI): 20 s of CPU, against 8 s here.
. tests/shell/lib.sh

if ! command -v dpkg-buildpackage >/dev/null 2>&1 || ! command -v dh >/dev/null 2>&1; then
	ok "# skip: no dpkg-buildpackage/debhelper here (apt-get install debhelper devscripts fakeroot)"
	exit 0
fi
# make asan's objects are instrumented and the package links without a
# sanitizer: that build compiles the package's objects itself
seed=$CVT_BUILD
if nm "$CVT_BUILD/obj/core/model.o" 2>/dev/null | grep -q '__asan_\|__ubsan_'; then
	seed=
fi
# a make of its own: not the suite's flags or jobserver; noopt (-O0,
# Debian's other flags kept): the test checks the packaging, not the
# package's speed
env -u MAKEFLAGS -u MFLAGS -u MAKELEVEL -u BUILD DEB_BUILD_OPTIONS="noautodbgsym noopt" \
	make deb DEB_DIR="$TMP/deb" DEB_SEED="$seed" LINTIAN= >"$TMP/deb.log" 2>&1
rc=$?
check "make deb builds the package" test "$rc" -eq 0
[ "$rc" -eq 0 ] || tail -n 20 "$TMP/deb.log" | sed 's/^/#   /'
grep -q '^smoke test: ok$' "$TMP/deb.log"
check "the package's own test step ran the smoke test" test $? -eq 0
if [ -n "$seed" ]; then
	# debian/rules' make: searchpath.o again for /usr, the link again shared
	grep -q 'CVT_DATADIR=.*"/usr/share/cvtbench/scenarios".*-c -o build/obj/lang/searchpath.o' "$TMP/deb.log"
	check "debian/rules compiled searchpath.o for PREFIX=/usr" test $? -eq 0
	check "... and no other object of the suite's build again" \
		test "$(grep -c -- ' -c -o build/obj/' "$TMP/deb.log")" -eq 1
fi
deb=$(ls "$TMP/deb"/cvtbench_*.deb 2>/dev/null | head -n 1)
if [ -n "$deb" ]; then
	sh tests/deb-test.sh "$deb" "$CVTBENCH"
else
	not_ok "make deb wrote a .deb into DEB_DIR"
fi
