# Issue 24, items 1 and 7: a locked clutch carries at most the capacity of
# the direction it carries in (doc/MODEL.md "Clutch unlock"). It unlocks
# when the carried torque crosses that capacity inside a segment, when a
# command (mu_clutch, F_shoe, kt, the throttle) or the initial state puts it
# past it, and it does not chatter at the crossing (ct = 0 .. 1). Checked on
# every 1 ms row of both presets under both ratio laws: no locked row with
# |T_clutch| above T_clutch_cap (the capacity in T_clutch's direction).
. tests/shell/lib.sh

B=$CVTBENCH
SC=scenarios/vehicles/scooter-125.scn
MO=scenarios/vehicles/moped-50.scn
# the columns the checks below read (a 30 s run's every channel at 1 ms is
# most of this test's CPU)
COLS=--columns=clutch_state,T_clutch,T_clutch_cap,n_s_rpm,n_bell_rpm

# locked_over FILE: how many locked rows carry more than their capacity
# (relative slack 1e-6: the event is located to the tolerance, not closer)
locked_over() {
	awk -F, 'NR == 1 { for (k = 1; k <= NF; k++) c[$k] = k; next }
		$c["clutch_state"] == 2 {
			T = $c["T_clutch"]; if (T < 0) T = -T
			if (T > $c["T_clutch_cap"] * (1 + 1e-6) + 1e-9) n++
		}
		END { print ((NR > 1 && ("clutch_state" in c)) ? n + 0 : "none") }' "$1"
}
# slip_against FILE: slipping rows whose friction torque drives the
# faster side (the slip direction of the mode against the speeds: the slip
# loss T_clutch (w_2 - w_b) < 0, energy from nowhere); 0.01 rpm of slack
slip_against() {
	awk -F, 'NR == 1 { for (k = 1; k <= NF; k++) c[$k] = k; next }
		$c["clutch_state"] == 1 && $c["T_clutch"] * ($c["n_s_rpm"] - $c["n_bell_rpm"]) < 0 &&
		($c["n_s_rpm"] - $c["n_bell_rpm"])^2 > 1e-4 { n++ }
		END { print ((NR > 1 && ("clutch_state" in c)) ? n + 0 : "none") }' "$1"
}
# state_at FILE T: clutch_state in the row at time T (nothing: no such
# row; the checks ask nums of it)
state_at() {
	awk -F, -v t="$2" 'NR == 1 { for (k = 1; k <= NF; k++) c[$k] = k; next }
		$1 + 0 == t + 0 { print $c["clutch_state"]; exit }' "$1"
}

cat >"$TMP/hill.scn" <<EOS
include $CVT_TOP/$SC
set grade 27.23
at 12.45 set throttle -0.3
at 23.73 set throttle -0.3
EOS
expect_status "hill climb at part throttle: runs" 0 $B run "$TMP/hill.scn" --csv "$TMP/hill.csv" --every 0.001 $COLS
check "hill climb: never locked above the capacity (the engine falls below engagement)" \
	test "$(locked_over "$TMP/hill.csv")" = 0
check "hill climb: the clutch has let go at the end (capacity 0 at 1394 rpm before)" \
	nums "$(state_at "$TMP/hill.csv" 30)" -- test "$(state_at "$TMP/hill.csv" 30)" != 2

for preset in $SC $MO; do
	name=$(basename "$preset" .scn)
	for law in forces schedule; do
		for cmd in "mu_clutch 0.001" "F_shoe 100000" "kt 1e6" "throttle 0"; do
			printf 'include %s\nset ratio_law %s\nat 10 set %s\nend 12\n' "$CVT_TOP/$preset" "$law" "$cmd" >"$TMP/c.scn"
			what="$name, $law, at 10 set $cmd"
			expect_status "$what: runs" 0 $B run "$TMP/c.scn" --csv "$TMP/c.csv" --every 0.001 $COLS
			check "$what: no locked row above the capacity" test "$(locked_over "$TMP/c.csv")" = 0
			check "$what: no forward slip while the bell runs ahead, nor back" \
				test "$(slip_against "$TMP/c.csv")" = 0
		done
		printf 'include %s\nset ratio_law %s\nat 10 set mu_clutch 0.001\nend 10.002\n' "$CVT_TOP/$preset" "$law" >"$TMP/c.scn"
		$B run "$TMP/c.scn" --csv "$TMP/c.csv" --every 0.001 $COLS 2>/dev/null
		check "$name, $law: mu_clutch 0.001 at 10 s unlocks at once (capacity 0.66 against 7.7 N*m)" \
			test "$(state_at "$TMP/c.csv" 10)" = 1
		for n0 in 0 1000 3000; do
			expect_status "$name, $law: rolling start at n0 $n0 (below engagement): runs" 0 \
				$B run "$preset" --set start=rolling --set n0=$n0 --set ratio_law=$law --set t_end=3 \
				--csv "$TMP/r.csv" --every 0.001 $COLS
			check "... does not start locked with capacity 0" nums "$(state_at "$TMP/r.csv" 0)" -- test "$(state_at "$TMP/r.csv" 0)" != 2
			check "... never locked above the capacity" test "$(locked_over "$TMP/r.csv")" = 0
		done
	done
done

# item 7: the crossing of the overrun capacity with an undamped drive line
# (the chatter that spent 36 s on one instant and failed at 8.05 s)
for ct in 0 0.01 0.3 1; do
	# one run for the CSV and the keys (the summary does not depend on --every)
	expect_status "scooter, ct = $ct: runs to the end" 0 $B run $SC --set ct=$ct --csv "$TMP/ct.csv" --every 0.001 $COLS \
		--metric energy_residual
	check "... never locked above the capacity" test "$(locked_over "$TMP/ct.csv")" = 0
	check "... the energy balances" within "$(val energy_residual "$TMP/out")" -1e-6 1e-6
done
expect_status "moped, ct = 0: runs to the end" 0 $B run $MO --set ct=0 --csv "$TMP/ct.csv" --every 0.001 $COLS
check "... never locked above the capacity" test "$(locked_over "$TMP/ct.csv")" = 0

# item 5's clutch cases: energy from a slip direction against the speeds
# (ramp_travel 0.01), a stiffness change past the capacity (kt 1 -> 3000)
for extra in "set ramp_travel 0.01" "set kt 1
at 10 set kt 3000"; do
	printf 'include %s\n%s\n' "$CVT_TOP/$SC" "$extra" >"$TMP/e.scn"
	what=$(echo "$extra" | tr '\n' ';')
	expect_status "scooter, $what: runs (no energy created)" 0 $B run "$TMP/e.scn" --metric loss_cvt,energy_residual
	check "... the CVT loss is >= 0 and the ledger closes" ledger_closes "$TMP/out" 1e-6
done
# item 5's stiff shift law (doc/MODEL.md "Clutch unlock"): |dT_req/dT| >> 1,
# so T = T_req(i'(T)) has roots far past the capacities beside the one
# inside them; the secant reached one at 1.638 s (-12327 N*m) and the run
# stopped with "no mode fits" (slipping either way would turn back). The
# lock holds on the inside root: the run ends, never locked past the
# capacity, the ledger closed, no slip against the speeds
printf 'include %s\nset k_shift 9.74\nset c_q 0.4213\nset mu_clutch 0.6465\n' "$CVT_TOP/$SC" >"$TMP/e.scn"
expect_status "scooter, the stiff shift law: runs to the end" 0 $B run "$TMP/e.scn" --csv "$TMP/stiff.csv" --every 0.001 $COLS \
	--metric energy_residual,loss_cvt
cp "$TMP/out" "$TMP/e.txt"
check "... never locked above the capacity" test "$(locked_over "$TMP/stiff.csv")" = 0
check "... no slip against the speeds" test "$(slip_against "$TMP/stiff.csv")" = 0
check "... still locked at 1.64 s, where the remote root stopped it" test "$(state_at "$TMP/stiff.csv" 1.64)" = 2
check "... the ledger closes (<= 1e-8) and the CVT loss is >= 0" ledger_closes "$TMP/e.txt" 1e-8
# its neighbours along k_shift, and the moped's (a stable root inside with
# h < 0 at both capacities near its high stop at 8.0 s: the torque reaches
# it from the load; before, its slip created energy at 8.209 s)
for case in "$SC 8" "$SC 15" "$MO 5" "$MO 9.74" "$MO 20"; do
	# shellcheck disable=SC2086
	set -- $case
	expect_status "$(basename "$1" .scn), k_shift $2, c_q 0.4213, mu_clutch 0.6465: runs to the end" 0 \
		$B run "$1" --set k_shift=$2 --set c_q=0.4213 --set mu_clutch=0.6465 --metric energy_residual
	check "... the ledger closes" awk -F= '$1 == "energy_residual" { ok = $2 < 1e-8 && $2 > -1e-8 } END { exit !ok }' "$TMP/out"
done
$B run $MO --set k_shift=5 --set c_q=0.4213 --set mu_clutch=0.6465 --csv "$TMP/mstiff.csv" --every 0.005 $COLS
check "moped, k_shift 5: never locked above the capacity" test "$(locked_over "$TMP/mstiff.csv")" = 0
check "... no slip against the speeds" test "$(slip_against "$TMP/mstiff.csv")" = 0

# the lock's root is the one the torque reaches from the load (doc/MODEL.md
# "Clutch unlock"): under a stiff shift law the secant's first trial lands
# far from the load, and the root it settled on was an unstable one or one
# past the stable root next to the load. The scooter at k_shift 20 .. 50
# then jumped from 18.9 to -60.2 N*m (the overrun capacity) at 2.79 s and
# the step fell below the machine's resolution (2.8 .. 9.4 s); the Baja's
# belt jumped from 30.1 to -73.9 N*m and the power's direction ran the
# wrong way (CVT loss < 0). Locked, T_clutch moves by less than 2 N*m
# between 1 ms rows (0.11 at the low stop's corner; the jump was 79).
locked_jump() {
	awk -F, 'NR == 1 { for (k = 1; k <= NF; k++) c[$k] = k; next }
		{ s = $c["clutch_state"]; T = $c["T_clutch"]
		  if (s == 2 && ps == 2) { d = T - pT; if (d < 0) d = -d; if (d > m) m = d }
		  ps = s; pT = T }
		END { print ((NR > 1 && ("clutch_state" in c)) ? m + 0 : "none") }' "$1"
}
for k in 20 30 40 50; do
	expect_status "scooter, k_shift $k, c_q 0.4213, mu_clutch 0.6465: runs to the end" 0 \
		$B run $SC --set k_shift=$k --set c_q=0.4213 --set mu_clutch=0.6465 --csv "$TMP/k.csv" --every 0.001 $COLS \
		--metric energy_residual,loss_cvt
	cp "$TMP/out" "$TMP/e.txt"
	check "... no jump of the locked torque ($(locked_jump "$TMP/k.csv") N*m)" \
		within "$(locked_jump "$TMP/k.csv")" 0 2
	check "... never locked above the capacity" test "$(locked_over "$TMP/k.csv")" = 0
	check "... no slip against the speeds" test "$(slip_against "$TMP/k.csv")" = 0
	check "... the ledger closes (<= 1e-7) and the CVT loss is >= 0" ledger_closes "$TMP/e.txt" 1e-7
done
# neighbours that failed the same way: the moped, the Baja's belt (clutch
# primary: the same locked equations), a larger torque term
for case in "$MO 35 0.4213" "$MO 5 3" "$MO 20 1" "scenarios/vehicles/baja-ch440.scn 5 1" \
	"scenarios/vehicles/baja-ch440.scn 20 3" "$SC 100 3"; do
	# shellcheck disable=SC2086
	set -- $case
	expect_status "$(basename "$1" .scn), k_shift $2, c_q $3: runs to the end" 0 \
		$B run "$1" --set k_shift=$2 --set c_q=$3 --metric energy_residual,loss_cvt
	check "... the ledger closes (<= 1e-7) and the CVT loss is >= 0" ledger_closes "$TMP/out" 1e-7
done

# a lock located short of the meeting at a loose tolerance (issue 24: the
# model created energy on in-range input): the slip goes on and locks a
# little later, the ledger closed
loose="--set rtol=1e-5 --set m_roller=14 --set F_s0=850 --set k_s=17"
# shellcheck disable=SC2086
$CVTBENCH run "$CVT_TOP/scenarios/vehicles/scooter-125.scn" $loose --summary >"$TMP/loose" 2>"$TMP/loose.err"
check "rtol 1e-5, m_roller 14, F_s0 850, k_s 17: runs to the end ($(head -c 120 "$TMP/loose.err"))" test ! -s "$TMP/loose.err"
$CVTBENCH run "$CVT_TOP/scenarios/vehicles/scooter-125.scn" --set m_roller=14 --set F_s0=850 --set k_s=17 --summary >"$TMP/tight"
a=$(val t_lockup "$TMP/loose") b=$(val t_lockup "$TMP/tight")
check "... locks within 1 ms of the default tolerance's lock ($a against $b)" \
	nums "$a" "$b" -- awk -v a="$a" -v b="$b" 'BEGIN { d = a - b; exit !(d < 1e-3 && d > -1e-3) }'
check "... its ledger closes to 1e-6 ($(val energy_residual "$TMP/loose"))" \
	within "$(val energy_residual "$TMP/loose")" -1e-6 1e-6

# the fold at the torque cam's corner (doc/MODEL.md "The fold's sliding
# mode"): in engine braking with c_q > 0 the lock's stable root and its
# unstable partner meet at T_2 = 0 and vanish; the root from the load then
# jumped to the far root (-1848 N*m at k_shift 1) and the runs crawled:
# k_shift 1 stopped at 11.86 s (step below resolution) or took 498,401
# steps, k_shift 5 stopped at 10.09 and 15.22 s, k_shift 50 .. 100 at 10.07
# to 11.88 s. The lock slides along the fold: each run ends in a few
# thousand steps (bounded here by 20000, not by time), the ledger closed, no
# locked row past the capacity, no jump of the locked torque between 1 ms
# rows but the fold's entry (1.5 N*m). The moped's k_shift 1 took 35 s CPU
# to fail; at the presets' own k_shift (0.01) the torque crosses the corner
# with no fold (h falls on both sides) and the crossing is found once (its
# event had fired 1.2 million times at one instant)
printf 'include %s\nat 10 set throttle 0\n' "$CVT_TOP/$SC" >"$TMP/fold.scn"
printf 'include %s\nat 10 set throttle 0\n' "$CVT_TOP/$MO" >"$TMP/mfold.scn"
# (the jump checked on the scooter's folds: at k_shift 0.01 the torque
# jumps at the throttle's command, on the moped where the ratio leaves its
# high stop, both restarts)
for case in "fold 1 0.4213 jump" "fold 1 1 jump" "fold 5 0.4213 jump" "fold 5 1 jump" "fold 50 0.4213 jump" \
	"fold 100 1 jump" "fold 100 3 jump" "fold 0.01 1" "mfold 1 0.4213" "mfold 0.01 0.42"; do
	# shellcheck disable=SC2086
	set -- $case
	expect_status "$([ $1 = fold ] && echo scooter || echo moped), k_shift $2, c_q $3, throttle closed at 10 s: runs to the end" 0 \
		$B run "$TMP/$1.scn" --set k_shift=$2 --set c_q=$3 --csv "$TMP/fold.csv" --every 0.001 $COLS \
		--metric steps,energy_residual,loss_cvt
	cp "$TMP/out" "$TMP/fold.txt"
	check "... no note of a long segment ($(head -c 100 "$TMP/err"))" \
		sh -c '! grep -q "steps since the last event or restart" "$1"' sh "$TMP/err"
	check "... in under 20000 steps ($(val steps "$TMP/fold.txt"))" \
		within "$(val steps "$TMP/fold.txt")" 1 19999
	check "... the ledger closes (<= 1e-7) and the CVT loss is >= 0" ledger_closes "$TMP/fold.txt" 1e-7
	check "... never locked above the capacity" test "$(locked_over "$TMP/fold.csv")" = 0
	check "... no slip against the speeds" test "$(slip_against "$TMP/fold.csv")" = 0
	[ "${4-}" = jump ] && check "... no jump of the locked torque ($(locked_jump "$TMP/fold.csv") N*m)" \
		within "$(locked_jump "$TMP/fold.csv")" 0 2
done
# k_shift 1, c_q 0.4213: on the fold from 10.07 s, the clutch carrying the
# sliding torque, small and negative (-1.5 .. -3.5 N*m), locked, until the
# ratio reaches its low stop at 27.89 s
$B run "$TMP/fold.scn" --set k_shift=1 --set c_q=0.4213 --set t_end=27.8 --csv "$TMP/fold.csv" --every 0.01 $COLS
slide=$(awk -F, 'NR == 1 { for (k = 1; k <= NF; k++) c[$k] = k; next }
	$1 >= 10.1 { n++; if ($c["clutch_state"] != 2 || $c["T_clutch"] > 0 || $c["T_clutch"] < -5) bad++ }
	END { print (n > 1000 ? bad + 0 : "none") }' "$TMP/fold.csv")
check "k_shift 1, c_q 0.4213: locked on the fold from 10.1 to 27.8 s with T_clutch in [-5, 0] ($slide rows off)" \
	test "$slide" = 0
# the preset's k_shift with c_q 2.55 (tests/shell/test_belt_use.sh): its
# locked torque jumped from -21.7 to +5.6 N*m at 4.898 s across the corner
printf 'include %s\nset c_q 2.55\nat 4.54 set throttle 0\n' "$CVT_TOP/$SC" >"$TMP/cq.scn"
expect_status "scooter, c_q 2.55, throttle 0 at 4.54 s: runs" 0 $B run "$TMP/cq.scn" --csv "$TMP/cq.csv" --every 0.001 $COLS \
	--metric energy_residual,loss_cvt
check "... the ledger closes (<= 1e-8)" ledger_closes "$TMP/out" 1e-8
awk -F, 'NR == 1 || ($1 >= 4.7 && $1 <= 5)' "$TMP/cq.csv" >"$TMP/cq-corner.csv"
check "... no jump of the locked torque across the corner, 4.7 .. 5 s ($(locked_jump "$TMP/cq-corner.csv") N*m)" \
	within "$(locked_jump "$TMP/cq-corner.csv")" 0 2
check "... never locked above the capacity" test "$(locked_over "$TMP/cq.csv")" = 0
# with c_q > 0 a restart of another's re-decides the lock: the power's
# direction of the torque carried (the moped at its own k_shift with c_q 3,
# the throttle opened again at 12 s: locked with the power flowing back and
# +6.7 N*m carried, "no mode fits" at 12.337 s) and the capacity (the
# scooter at k_shift 0.1 with c_q 3: the ratio leaving its low stop at
# 24.521 s put the root at -146 N*m against 10, locked past it)
printf 'include %s\nat 4.54 set throttle 0\nat 12 set throttle 1\nat 16 set throttle 0\n' "$CVT_TOP/$MO" >"$TMP/mo3.scn"
for case in "mo3 0.01 3" "mo3 0.1 3" "mo3 1 1" "fold 0.1 3"; do
	# shellcheck disable=SC2086
	set -- $case
	expect_status "$1, k_shift $2, c_q $3: runs to the end" 0 \
		$B run "$TMP/$1.scn" --set k_shift=$2 --set c_q=$3 --csv "$TMP/r3.csv" --every 0.001 $COLS \
		--metric steps,energy_residual,loss_cvt
	cp "$TMP/out" "$TMP/r3.txt"
	check "... in under 20000 steps ($(val steps "$TMP/r3.txt"))" within "$(val steps "$TMP/r3.txt")" 1 19999
	check "... the ledger closes (<= 1e-7) and the CVT loss is >= 0" ledger_closes "$TMP/r3.txt" 1e-7
	check "... never locked above the capacity" test "$(locked_over "$TMP/r3.csv")" = 0
	check "... no slip against the speeds" test "$(slip_against "$TMP/r3.csv")" = 0
done
