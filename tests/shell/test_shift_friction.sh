# Shift friction (doc/MODEL.md "Shift friction and hysteresis") from the
# command line: zero friction is the frictionless law's run byte for byte
# (no friction columns, the same CSV and keys); friction adds its columns,
# moves the shift up, keeps the ledger closed; a self-locking cam is refused.
. tests/shell/lib.sh


preset="$CVT_TOP/scenarios/vehicles/scooter-125.scn"
$CVTBENCH run "$preset" --set t_end=12 --csv "$TMP/plain.csv" --every 0.001 >/dev/null 2>"$TMP/plain.sum"
$CVTBENCH run "$preset" --set t_end=12 --set F_fric_p=0 --set F_fric_s=0 --set mu_cam=0 \
	--csv "$TMP/zero.csv" --every 0.001 >/dev/null 2>"$TMP/zero.sum"
expect_same "friction 0 given explicitly: the same CSV" "$TMP/plain.csv" "$TMP/zero.csv"
check "no friction columns without friction" sh -c "! head -1 '$TMP/plain.csv' | grep -Eq '(^|,)(F_fric|shift_mode)(,|$)'"
$CVTBENCH run "$preset" --set t_end=12 --summary=all >"$TMP/plain.sum"
check "loss_shift_friction is 0 without friction" test "$(val loss_shift_friction "$TMP/plain.sum")" = 0

$CVTBENCH run "$preset" --set t_end=12 --set F_fric_p=40 --set F_fric_s=30 --set mu_cam=0.1 \
	--csv "$TMP/fric.csv" --every 0.01 --summary=all >"$TMP/fric.sum" 2>&1
check "friction adds F_fric and shift_mode" sh -c "head -1 '$TMP/fric.csv' | grep -q ',F_fric,shift_mode'"
check "shift_mode takes 1 (sliding up) and 0 (held)" sh -c \
	"awk -F, 'NR == 1 { for (k = 1; k <= NF; k++) c[\$k] = k; next } { m[\$c[\"shift_mode\"]] = 1 } END { exit !(m[1] && m[0]) }' '$TMP/fric.csv'"
lf=$(val loss_shift_friction "$TMP/fric.sum")
check "loss_shift_friction > 0 and a part of loss_cvt ($lf J)" within "$lf" 1e-3 "$(val loss_cvt "$TMP/fric.sum")"
check "energy residual <= 1e-8 with friction ($(val energy_residual "$TMP/fric.sum"))" \
	within "$(val energy_residual "$TMP/fric.sum")" 0 1e-8
check "friction shifts higher (shift_rpm_mean $(val shift_rpm_mean "$TMP/fric.sum") > $(val shift_rpm_mean "$TMP/plain.sum"))" \
	awk -v a="$(val shift_rpm_mean "$TMP/fric.sum")" -v b="$(val shift_rpm_mean "$TMP/plain.sum")" 'BEGIN { exit !(a > b + 50) }'

# theta_cam 35 deg in the preset: tan = 0.7002
expect_status "mu_cam >= tan(theta_cam) is refused (exit 2)" 2 $CVTBENCH run "$preset" --set mu_cam=0.75
expect_text "the refusal names the value and the allowed range" "$TMP/err" "mu_cam = 0.75 is out of range: allowed [0, tan(theta_cam)) = [0, 0.7002"
