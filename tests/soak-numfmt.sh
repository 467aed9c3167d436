#!/bin/sh
# The shortest round-trip formatting over 2,000,000 raw bit patterns (make
# soak runs every tests/soak-*.sh; or alone: `sh tests/soak-numfmt.sh`,
# BUILD=DIR for another build tree). make test's test_numfmt reads the
# first 20000 of the same sequence.
BUILD=${BUILD:-build}
bin="$BUILD/tests/test_numfmt"
[ -x "$bin" ] || { echo "not ok - soak-numfmt: no binary $bin (run make build-tests first)"; exit 1; }
if CVT_NUMFMT_SAMPLES=2000000 "$bin" >"${TMPDIR:-/tmp}/soak-numfmt.$$" 2>&1; then
	echo "ok - numfmt: 2000000 bit patterns read back exactly, none shorter would"
	rc=0
else
	echo "not ok - numfmt over 2000000 bit patterns"
	sed 's/^/#   /' "${TMPDIR:-/tmp}/soak-numfmt.$$" | tail -10
	rc=1
fi
rm -f "${TMPDIR:-/tmp}/soak-numfmt.$$"
exit $rc
