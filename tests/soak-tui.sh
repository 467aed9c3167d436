#!/bin/sh
# Workbench soak (make soak runs every tests/soak-*.sh; or run it alone:
# `sh tests/soak-tui.sh`, BUILD=DIR for another build tree):
#
#  1. the key storm of tests/shell/test_tui_storm.sh with 100,000 keys (and
#     10,000 in the C locale), under ASan+UBSan when build-asan/cvtbench
#     exists (`make asan` builds it; CVT_SOAK_ASAN=DIR names another tree),
#     and on $BUILD's binary;
#  2. one simulated day in the headless workbench at 1000x (2 frames of
#     120 s each per accelerate/decelerate cycle, 60 cycles, rough load for
#     one of them): memory bounded (the history is a ring buffer), the energy
#     residual < 1e-6 and no NaN or inf in any sample.
#
# Prints "ok - ..."/"not ok - ..." lines, the figures, and exits 1 on any
# failure.
BUILD=${BUILD:-build}
CVT_TOP=${CVT_TOP:-$PWD}
CVT_BUILD=${CVT_BUILD:-$CVT_TOP/$BUILD}
CVTBENCH=${CVTBENCH:-$CVT_BUILD/cvtbench}
export BUILD CVT_TOP CVT_BUILD CVTBENCH
[ -x "$CVTBENCH" ] || { echo "not ok - soak-tui: no binary $CVTBENCH (run make first)"; exit 1; }
. "$CVT_TOP/tests/shell/lib.sh"
out=$TMP/soak.out
: >"$out"

# ---- 1. key storm, 100,000 keys ----
# CVT_SOAK_ASAN=DIR: the sanitizer build tree to use (default build-asan).
# Under ASan the storm looks for crashes and sanitizer reports; the plain
# build's run is the one whose memory figures mean something (ASan keeps
# freed blocks in a quarantine).
storm() { # BINARY BUILD-DIR
	echo "# key storm: ${CVT_SOAK_STORM_KEYS:-100000} keys with $1"
	_start=$(date +%s)
	CVTBENCH=$1 CVT_BUILD=$2 CVT_STORM_KEYS=${CVT_SOAK_STORM_KEYS:-100000} \
		CVT_STORM_SEED=${CVT_SOAK_STORM_SEED:-1} CVT_STORM_TIMEOUT=3000 \
		sh "$CVT_TOP/tests/shell/test_tui_storm.sh" | tee -a "$out"
	echo "# key storm took $(($(date +%s) - _start)) s"
}
asan_build=${CVT_SOAK_ASAN:-$CVT_TOP/build-asan}
if [ -x "$asan_build/cvtbench" ]; then
	storm "$asan_build/cvtbench" "$asan_build"
else
	echo "# no $asan_build/cvtbench (make asan builds it): the storm runs without sanitizers only"
fi
storm "$CVTBENCH" "$CVT_BUILD"

# ---- 2. one simulated day at 1000x ----
keys=':speed 1000<Enter>'
k=1
while [ $k -le 60 ]; do
	[ $k -eq 7 ] && keys="$keys<Mark>"    # after a tenth of the day
	if [ $k -eq 30 ]; then
		keys="${keys}2d<Wait:0.72>a<Wait:0.72>1"
	else
		keys="${keys}d<Wait:0.72>a<Wait:0.72>"
	fi
	k=$((k + 1))
done
start=$(date +%s)
(cd "$TMP" && timeout -k 10 1800 "$CVTBENCH" tui --headless --no-init --frame-step 0.12 \
	--keys "$keys" --report "$TMP/day" --dump "$TMP/day.screen" 2>"$TMP/day.err")
rc=$?
took=$(($(date +%s) - start))
get() { sed -n "s/^$1=//p" "$TMP/day"; }
{
	check "day: the workbench ran to the end (exit $rc)" test "$rc" -eq 0
	check "day: simulated time is one day ($(get t) s)" awk -v t="$(get t)" 'BEGIN { exit !(t == 86400) }'
	check "day: the solver never failed" test "$(get failed)" = 0
	check "day: energy residual < 1e-6 ($(get energy_residual))" \
		awk -v r="$(get energy_residual)" 'BEGIN { exit !(r + 0 == r && r >= 0 && r < 1e-6) }'
	check "day: no NaN or inf in $(get samples) samples" test "$(get nonfinite)" = 0
	check "day: every 0.01 s sampled ($(get samples) samples)" test "$(get samples)" -ge 8640000
	check "day: history stays in its ring buffer ($(get history_rows) rows, $(get history_bytes) bytes)" \
		test "$(get history_rows)" -le 4096
	m=$(get anon_kb_mark) e=$(get anon_kb_end)
	if [ "${m:--1}" -ge 0 ] && [ "${e:--1}" -ge 0 ]; then
		check "day: private memory flat ($m kB after 2.4 h, $e kB after 24 h)" test $((e - m)) -le 512
		check "day: peak resident memory <= 16 MB ($(get rss_kb_peak) kB)" test "$(get rss_kb_peak)" -le 16384
	else
		ok "day: memory flat # skip: no /proc/self/status"
	fi
	echo "# day: $(get steps) steps, $(get rhs_evals) rhs evaluations, $(get frames) frames, $took s wall"
} | tee -a "$out"

passed=$(grep -c '^ok ' "$out")
failed=$(grep -c '^not ok ' "$out")
echo "soak-tui: $passed passed, $failed failed"
[ "$failed" -eq 0 ]
