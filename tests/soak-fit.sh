#!/bin/sh
# The fit's train/test protocol over the 20 noise seeds (make soak
# runs every tests/soak-*.sh; or alone: `sh tests/soak-fit.sh`, BUILD=DIR
# for another build tree). tests/shell/test_fit.sh runs 5 of them in make
# test. Logs of the scooter preset with m_roller 11.3 g and F_s0 680 N plus
# 50 rpm of Gaussian noise, 30 s at 20 Hz; the fit starts at the preset's
# 10 g and 750 N within *0.7:*1.3. Passes when at least 17 of 20 fits put
# each parameter within 2 sigma of the truth (a Gaussian estimate does so
# in 95 % of seeds: 19 of 20 expected). Prints the seeds outside.
BUILD=${BUILD:-build}
CVT_TOP=${CVT_TOP:-$PWD}
CVT_BUILD=${CVT_BUILD:-$CVT_TOP/$BUILD}
CVTBENCH=${CVTBENCH:-$CVT_BUILD/cvtbench}
export BUILD CVT_TOP CVT_BUILD CVTBENCH
[ -x "$CVTBENCH" ] || { echo "not ok - soak-fit: no binary $CVTBENCH (run make first)"; exit 1; }
. "$CVT_TOP/tests/shell/lib.sh"
sc="$CVT_TOP/scenarios/vehicles/scooter-125.scn"
in_m=0 in_f=0 out=
for seed in $(seq 1 20); do
	"$CVT_TOP/scripts/make-log.sh" --cvtbench "$CVTBENCH" --set m_roller=11.3 --set F_s0=680 \
		--noise-rpm 50 --seed "$seed" --every 0.05 "$sc" >"$TMP/log.csv" || exit 1
	"$CVTBENCH" fit "$sc" --log "$TMP/log.csv" --free "m_roller:*0.7:*1.3,F_s0:*0.7:*1.3" \
		>"$TMP/fit.out" 2>"$TMP/fit.err" || { sed "s/^/#   /" "$TMP/fit.err" | tail -3; }
	line=$(awk '$1 == "m_roller" && !a++ { m = $4; sm = $5 } $1 == "F_s0" && !b++ { f = $4; sf = $5 }
		END { im = (m - 11.3) ^ 2 <= 4 * sm * sm; jf = (f - 680) ^ 2 <= 4 * sf * sf
		      printf "%d %d m_roller %s +- %s, F_s0 %s +- %s", im, jf, m, sm, f, sf }' "$TMP/fit.out")
	im=${line%% *} rest=${line#* } jf=${rest%% *} words=${rest#* }
	in_m=$((in_m + im)) in_f=$((in_f + jf))
	echo "# seed $seed: $words"
	[ "$im$jf" = 11 ] || out="$out $seed"
done
echo "# seeds with a parameter outside 2 sigma:${out:- none}"
check "soak-fit: m_roller within 2 sigma in at least 17 of 20 seeds ($in_m)" test "$in_m" -ge 17
check "soak-fit: F_s0 within 2 sigma in at least 17 of 20 seeds ($in_f)" test "$in_f" -ge 17
