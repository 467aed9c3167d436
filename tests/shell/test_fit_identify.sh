# fit's identifiability warning (issue 21): two free parameters whose
# |correlation| passes 0.95 (a variance inflation of 10) are "not separately
# identifiable", with how much each sigma is inflated; a weaker correlation
# is carried by the printed sigmas and gets no warning (doc/MODEL.md
# "Fitting").
. tests/shell/lib.sh

sc="$CVT_TOP/scenarios/vehicles/scooter-125.scn"
mklog() { "$CVT_TOP/scripts/make-log.sh" --cvtbench "$CVTBENCH" --noise-rpm 50 --every 0.02 --seed 1 "$@" "$sc"; }
corr() { awk '$1 == "F_s0" && NF == 3 && $2 == "1.000" { print $3 }' "$1"; }
sigma() { awk -v p="$1" '$1 == p { print $5; exit }' "$2"; }
fitted() { awk -v p="$1" '$1 == p { print $4; exit }' "$2"; }

# 2.1 s: the shift has just begun, the secondary travels under 1 mm locked
mklog --set t_end=2.1 >"$TMP/short.csv"
$CVTBENCH run "$sc" --set t_end=2.1 --every 0.01 --csv - 2>/dev/null |
	awk -F, 'NR == 1 { for (k = 1; k <= NF; k++) c[$k] = k; next } $c["clutch_state"] == 2 { if (!n++) a = $c["x_s"]; b = $c["x_s"] }
		END { printf "%.3f\n", b - a }' >"$TMP/travel"
check "the short log: the locked secondary travels under 1 mm ($(cat "$TMP/travel") mm)" \
	awk -v d="$(cat "$TMP/travel")" 'BEGIN { exit !(d > 0 && d < 1) }'
$CVTBENCH fit "$sc" --set t_end=2.1 --log "$TMP/short.csv" --free F_s0,k_s >"$TMP/short.out" 2>/dev/null
rho=$(corr "$TMP/short.out")
check "under 1 mm: F_s0 and k_s correlate beyond 0.95 ($rho)" nums "$rho" -- awk -v r="$rho" 'BEGIN { exit !(r < -0.95) }'
expect_text "under 1 mm: warned" "$TMP/short.out" \
	"warning: F_s0 and k_s are not separately identifiable from this log (correlation $rho, each sigma "
# the inflation as printed: 1/sqrt(1 - rho^2) of the printed (rounded) rho, within 5 %
got=$(sed -n 's/.*each sigma \([0-9.e+]*\) times what it would be with the other known.*/\1/p' "$TMP/short.out")
check "under 1 mm: each sigma $got times inflated, 1/sqrt(1 - rho^2)" \
	awk -v g="$got" -v r="$rho" 'BEGIN { w = 1 / sqrt(1 - r * r); d = g / w - 1; exit !(g != "" && d < 0.05 && d > -0.05) }'

# 4 s: 4 mm of travel; the correlation is well below 0.95 and the data
# pins each: no warning, and k_s comes back within 2 sigma of its 15 N/mm
# with a sigma under 10 % of it
mklog --set t_end=4 >"$TMP/long.csv"
$CVTBENCH fit "$sc" --set t_end=4 --log "$TMP/long.csv" --free F_s0,k_s >"$TMP/long.out" 2>/dev/null
rho=$(corr "$TMP/long.out")
check "4 mm: |correlation| between 0.7 and 0.95 ($rho)" awk -v r="$rho" 'BEGIN { exit !(r < -0.7 && r > -0.95) }'
check "4 mm: no identifiability warning" sh -c "! grep -q 'not separately identifiable' '$TMP/long.out'"
k=$(fitted k_s "$TMP/long.out") sk=$(sigma k_s "$TMP/long.out")
check "4 mm: k_s $k +- $sk N/mm, within 2 sigma of 15 and sigma < 10 %" \
	awk -v k="$k" -v s="$sk" 'BEGIN { d = k - 15; if (d < 0) d = -d; exit !(s > 0 && d <= 2 * s && s < 1.5) }'
