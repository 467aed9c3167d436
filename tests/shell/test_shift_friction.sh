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

# The slide's root (doc/MODEL.md "The slide's root"): the moped with c_q
# 2.77, k_shift 68.8 and F_fric_s 75.8 locked, where the root from the load
# moves the ratio against the sheaves' slide and the slide's own root moves
# it the slide's way (the soak's seed 101). Before, its edges chattered and
# the implicit step failed at its smallest size at 19.6225 s (exit 1).
preset_case "$TMP/slid.scn" moped-50 'set belt_gap *0.2685\nat 9.602 set throttle 0.217\nat 8.340 set k_gov *0.9216\nat 7.799 set mu_belt *4.269\nset c_q 2.77\nset k_shift 68.8\nset F_fric_s 75.8\n'
expect_status "moped, c_q 2.77, k_shift 68.8, F_fric_s 75.8: runs to the end" 0 \
	$CVTBENCH run "$TMP/slid.scn" --summary=all
check "... the ledger closes, the CVT loss >= 0" ledger_closes "$TMP/out" 1e-8
v8=$(val final_speed_kmh "$TMP/out")
v9=$($CVTBENCH run "$TMP/slid.scn" --set rtol=1e-9 --metric final_speed_kmh 2>/dev/null | sed -n 's/^final_speed_kmh=//p')
check "... its final speed converges with rtol ($v8 km/h at 1e-8, $v9 at 1e-9)" \
	nums "$v8" "$v9" -- awk -v a="$v8" -v b="$v9" 'BEGIN { d = a - b; exit !(d < 1e-3 * b && -d < 1e-3 * b) }'
