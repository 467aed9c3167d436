#!/bin/sh
# Writes the reference summary of every shipped scenario (issue 9), made once
# with the CVODE core of 533bc06 at rtol 1e-11:
#   sh tests/reference/make-summary-reference.sh build/cvtbench > tests/reference/summary-rtol1e-11.txt
# tests/shell/test_reference.sh compares today's run at the default rtol with it.
BIN=${1:-build/cvtbench}
export LC_ALL=C
find scenarios -name '*.scn' | sort | while read -r scn; do
	"$BIN" run "$scn" --set rtol=1e-11 --summary | sed "s|^|$scn |" || exit 1
done
