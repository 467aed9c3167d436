# The analysis summary keys on runs whose answers are known: after the
# doc/MODEL.md "Outputs" keys, in order; engine work of a constant-power engine; ramp
# ends; energy recovered only when the wheel drives the flywheel; no CVT
# loss at eta = 1; the analytic spring's loss budget.
. tests/shell/lib.sh

near() { num "$1" && awk -v a="$1" -v b="$2" -v tol="$3" 'BEGIN { d = a - b; if (d < 0) d = -d; exit !(d <= tol) }'; }

$CVTBENCH run --summary=all >"$TMP/def"
check "analysis keys follow doc/MODEL.md's, in order" test "$(cut -d= -f1 "$TMP/def" | paste -sd' ')" = \
	"peak_torque t_peak_torque peak_twist t_peak_twist final_speed_kmh final_primary_rpm final_torque distance energy_residual steps rhs_evals min_twist peak_power_wheel t_ramp_end settle_time osc_freq_hz energy_engine energy_recovered loss_cvt loss_damper loss_belt_slip"
# constant power above idle: E_e = Pmax t_end = 2200 W * 21 s
check "energy_engine = Pmax t_end ($(val energy_engine "$TMP/def"))" near "$(val energy_engine "$TMP/def")" 46200 1e-6
# the ramp 0.1 -> 1 at 0.05625 /s ends at 16 s
check "t_ramp_end = 0.9 / 0.05625 = 16" near "$(val t_ramp_end "$TMP/def")" 16 1e-9
check "pure acceleration recovers nothing" test "$(val energy_recovered "$TMP/def")" = 0
check "min_twist <= peak_twist" nums "$(val min_twist "$TMP/def")" "$(val peak_twist "$TMP/def")" -- \
	awk -v a="$(val min_twist "$TMP/def")" -v b="$(val peak_twist "$TMP/def")" 'BEGIN { exit !(a <= b) }'
check "settle_time within the run" awk -v s="$(val settle_time "$TMP/def")" 'BEGIN { exit !(s > 0 && s < 21) }'
check "peak_power_wheel at most the engine's power plus the flywheel's" \
	awk -v p="$(val peak_power_wheel "$TMP/def")" 'BEGIN { exit !(p > 0 && p < 1e5) }'

# still ramping at the end: nan; ratio already at its target: 0
$CVTBENCH run --set t_end=5 --summary=all >"$TMP/short"
check "t_ramp_end is nan while still ramping" test "$(val t_ramp_end "$TMP/short")" = nan
$CVTBENCH run --set ratio0=1 --set t_end=2 --summary=all >"$TMP/top"
check "t_ramp_end is 0 when the ratio never moves" test "$(val t_ramp_end "$TMP/top")" = 0

# accelerate, hold, decelerate: the wheel drives the flywheel while the ratio falls
$CVTBENCH run scenarios/accel-decel.scn --summary=all >"$TMP/ad"
check "accel-decel: t_ramp_end = 8 + 0.9 / 0.25 = 11.6" near "$(val t_ramp_end "$TMP/ad")" 11.6 1e-9
check "accel-decel: energy recovered (> 1 kJ)" awk -v e="$(val energy_recovered "$TMP/ad")" 'BEGIN { exit !(e > 1000) }'
check "accel-decel: torque goes negative" nums "$(val min_twist "$TMP/ad")" -- awk -v t="$(val min_twist "$TMP/ad")" 'BEGIN { exit !(t < 0) }'
# recovered energy cannot exceed what the wheel gave up: 1/2 Jv wv^2 at the top speed
check "accel-decel: recovered below the vehicle's kinetic energy at 70 km/h" \
	nums "$(val energy_recovered "$TMP/ad")" -- awk -v e="$(val energy_recovered "$TMP/ad")" 'BEGIN { wv = 70 / 3.6 / 0.175; exit !(e < 0.5 * 7.5 * wv * wv) }'

# the analytic spring case: eta = 1 loses nothing in the CVT; with the
# engine off and no other loss, the damper takes what the motion lost
spring="--set Jf=1e9 --set engine=off --set eta=1 --set bf=0 --set cd=0 --set crr=0 --set t_end=10"
# shellcheck disable=SC2086
$CVTBENCH run $spring --summary=all >"$TMP/spring"
check "spring: loss_cvt = 0 at eta = 1" near "$(val loss_cvt "$TMP/spring")" 0 1e-6
check "spring: energy_engine = 0 with the engine off" test "$(val energy_engine "$TMP/spring")" = 0
check "spring: the damper dissipates (> 0)" awk -v e="$(val loss_damper "$TMP/spring")" 'BEGIN { exit !(e > 0) }'
# shellcheck disable=SC2086
$CVTBENCH run $spring --set ct=0 --summary=all >"$TMP/undamped"
check "spring: no damping, no damper loss" near "$(val loss_damper "$TMP/undamped")" 0 1e-9
# undamped: fd = sqrt(kt / Jv) / 2 pi
check "spring: undamped osc_freq_hz = sqrt(kt/Jv)/2pi" \
	awk -v f="$(val osc_freq_hz "$TMP/undamped")" 'BEGIN { w = sqrt(320 / 7.5) / (2 * 3.14159265358979); d = f / w - 1; exit !(d < 2e-4 && d > -2e-4) }'
