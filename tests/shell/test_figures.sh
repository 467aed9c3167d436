# make figures: the study's whole figure set, each a real PNG. Written to a
# scratch folder (FIG_DIR) so the committed figures/ stay as they are.
. tests/shell/lib.sh

if ! command -v gnuplot >/dev/null 2>&1; then
	not_ok "make figures needs gnuplot (make deps installs gnuplot-nox)"
	exit 0
fi
build=${CVT_BUILD:-$CVT_TOP/build}
# the build's own PREFIX and STATIC_LIBS (their stamps): nothing is
# relinked while the other tests run the binary
make -s --no-print-directory figures BUILD="$build" FIG_DIR="$TMP/fig" \
	PREFIX="$(cat "$build/prefix.stamp" 2>/dev/null || echo /usr/local)" \
	STATIC_LIBS="$(cat "$build/link.stamp" 2>/dev/null || echo yes)" >"$TMP/out" 2>"$TMP/err"
st=$?
check "make figures succeeds" test $st -eq 0
[ $st -eq 0 ] || sed 's/^/#   /' "$TMP/err" | tail -5

for f in ratio delta-vs-ratio radii radius-rates axial-speeds primary-rpm velocity torque \
	peak-twist-vs-rate twist road-load wheel-torque-loads accel-decel-velocity twist-spectrum \
	shift-curve-rollers t-0-50-vs-roller shift-rpm-vs-roller; do
	p="$TMP/fig/$f.png"
	if [ -f "$p" ] && [ "$(od -An -tx1 -N8 "$p" | tr -d ' \n')" = 89504e470d0a1a0a ] &&
		[ "$(wc -c < "$p")" -gt 10000 ]; then
		ok "figure $f.png: PNG, $(wc -c < "$p") bytes"
	else
		not_ok "figure $f.png missing, not a PNG or too small"
	fi
done
check "exactly the 17 figures" test "$(ls "$TMP/fig" | wc -l)" -eq 17
# the damping sweep behind peak-twist-vs-rate: 45 rates for each damping
check "peak-twist sweep data: 45 rates per damping" \
	test "$(cat "$build"/figure-data/ct-*.csv | grep -vc '^ct,')" -eq 180
# the roller sweep behind the scooter's figures: 17 masses, 0-50 slower with heavier rollers
check "roller sweep: 17 masses, t_0_50 rises from 8 to 14 g" awk -F, '
	NR > 1 { m[$1] = $2; n++ } END { exit !(n == 17 && m[14] > m[8]) }' "$build/figure-data/rollers.csv"
