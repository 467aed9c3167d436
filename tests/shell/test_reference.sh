#!/bin/sh
# Accuracy against tests/reference/summary-rtol1e-11.txt (issue 9): the
# summary of every shipped scenario, made once with the old CVODE core at
# rtol 1e-11 (tests/reference/make-summary-reference.sh), against today's
# core at the default rtol.
#   - physical keys (peaks, final values, distance, energies): 1e-7 of
#     max(|reference|, the key's scale): peak_torque for torques, peak_twist
#     for twists, energy_engine for energies, the value itself otherwise
#     (final_torque can sit near zero while the run's torques are large);
#   - peak times and t_ramp_end exactly (they lie on the 1 ms grid or on a
#     command's time);
#   - settle_time to 1e-5 s (1 % of the grid step): it is interpolated
#     between 1 ms samples where |T_s - final_torque| leaves a 5 % band, so
#     it moves by the torque's error over its slope there, and there the
#     torque creeps: the band edge is crossed at ~5 % of |peak - final| times
#     the shaft mode's decay rate (~0.4/s for ct = 15), ~3 N*m/s; a torque
#     error of 1e-7 of the peak (1.6e-5 N*m) then moves it by ~6e-6 s
#     (measured: up to 1.8e-6 s; the old core at its default rtol: 6e-7 s);
#   - osc_freq_hz to 1e-6 relative: the peak of the twist rate's spectrum,
#     interpolated between bins, moves by the samples' relative error times
#     the spectrum's condition (~10), measured below 1e-8;
#   - energy_residual <= 1e-8 on every run;
#   - t_0_50 and t_100m (interpolated between 1 ms samples) to 1e-5 s;
#   - steps and rhs_evals are reported, not compared.
# The presets scenarios/vehicles/*.scn (issue 11) have no old-core run: their
# reference is today's core at rtol 1e-11 (--summary=all).
. "$CVT_TOP/tests/shell/lib.sh"

REF=tests/reference/summary-rtol1e-11.txt
scenarios=$(cut -d' ' -f1 "$REF" | sort -u)
check "reference table covers every shipped scenario" \
	test "$scenarios" = "$(find scenarios -name '*.scn' | LC_ALL=C sort)"

for scn in $scenarios; do
	if ! "$CVTBENCH" run "$scn" --summary=all >"$TMP/now" 2>"$TMP/err"; then
		not_ok "$scn runs"
		sed 's/^/#   /' "$TMP/err" | head -3
		continue
	fi
	grep "^$scn " "$REF" | cut -d' ' -f2 >"$TMP/ref"
	# key ref now -> one line a key, over the keys of both: a key the run
	# no longer prints (or prints new) is "missing" on its other side, so
	# an empty or cut summary fails instead of comparing nothing
	awk -F= 'NR == FNR { now[$1] = $2; order[++n] = $1; next }
		{ print $1, $2, ($1 in now) ? now[$1] : "missing"; seen[$1] = 1 }
		END { for (j = 1; j <= n; j++) if (!(order[j] in seen)) print order[j], "missing", now[order[j]] }' \
		"$TMP/now" "$TMP/ref" >"$TMP/pairs"
	# the forces law (its stops and clutch events located to the root
	# finder's tolerance) agrees to 1e-6, event times to 1e-6 s
	loose=0
	case $scn in scenarios/vehicles/*) loose=1 ;; esac
	result=$(awk -v loose=$loose '
		function abs(v) { return v < 0 ? -v : v }
		function scale(k) {
			if (k ~ /torque/ && k != "t_peak_torque") return abs(v["peak_torque"])
			if (k ~ /twist/ && k != "t_peak_twist") return abs(v["peak_twist"])
			if (k ~ /^(energy_engine|energy_recovered|loss_cvt|loss_damper)$/) return abs(v["energy_engine"])
			return 0
		}
		{ key[NR] = $1; v[$1] = $2; w[$1] = $3 }
		END {
			bad = ""; worst = 0; wkey = ""
			for (i = 1; i <= NR; i++) {
				k = key[i]; a = v[k]; b = w[k]
				# a key newer than the old core of the reference: the study has
				# no belt slip, so it must read 0 there
				if (a == "missing" && k == "loss_belt_slip" && !loose) { if (b + 0 != 0) bad = bad " " k "=" b; continue }
				if (a == "missing" || b == "missing") { bad = bad " " k "=" b "(ref " a ")"; continue }
				if (k == "steps" || k == "rhs_evals") continue
				if (k == "energy_residual") { if (!(b + 0 <= 1e-8)) bad = bad " " k "=" b; continue }
				if (a == "nan" || b == "nan" || a == "" || b == "") { if (a != b) bad = bad " " k "=" b "(ref " a ")"; continue }
				if (k == "t_0_50" || k == "t_100m") { if (abs(a - b) > 1e-5) bad = bad " " k "=" b "(ref " a ")"; continue }
				# the clutch events are located to the root finder
				# tolerance: their times to 1e-6 s, the engine rpm there
				# (rising ~2e4 rpm/s at the engagement) to 1e-5
				if (k == "t_lockup") { if (abs(a - b) > 1e-6) bad = bad " " k "=" b "(ref " a ")"; continue }
				if (k == "engage_rpm") { if (abs(a - b) > 1e-5 * abs(a)) bad = bad " " k "=" b "(ref " a ")"; continue }
				if (loose && k == "t_ramp_end") { if (abs(a - b) > 1e-6) bad = bad " " k "=" b "(ref " a ")"; continue }
				if (k ~ /^t_/) { if (a + 0 != b + 0) bad = bad " " k "=" b "(ref " a ")"; continue }
				d = abs(a - b)
				if (k == "settle_time") { if (d > 1e-5) bad = bad " " k "=" b "(ref " a ")"; continue }
				s = abs(a); if (scale(k) > s) s = scale(k)
				tol = k == "osc_freq_hz" ? 1e-6 : 1e-7
				if (loose) tol *= 10
				# the moped: its twist-rate spectrum peaks at 0.19 Hz, a few
				# cycles of the whole 20 s run, between the first bins, where
				# the interpolation magnifies the samples error ~1e4 times:
				# 1.5e-5 at the default rtol, 1.7e-8 at rtol 1e-9 (measured)
				if (loose && k == "osc_freq_hz") tol = 5e-5
				e = s > 0 ? d / s : d
				if (e > worst) { worst = e; wkey = k }
				if (e > tol) bad = bad " " k "=" b "(ref " a ", " e ")"
			}
			printf "%s|%.2g %s|%s %s|%s\n", bad, worst, wkey, w["steps"], w["rhs_evals"], w["energy_residual"]
		}' "$TMP/pairs")
	bad=${result%%|*}
	rest=${result#*|}
	worst=${rest%%|*}
	rest=${rest#*|}
	work=${rest%%|*}
	resid=${rest#*|}
	echo "# $scn: worst relative difference $worst; steps, rhs_evals $work; energy_residual $resid"
	if [ ! -s "$TMP/ref" ]; then
		not_ok "$scn has a reference line"
	elif [ -z "$bad" ]; then
		ok "$scn agrees with the rtol 1e-11 reference"
	else
		not_ok "$scn agrees with the rtol 1e-11 reference:$bad"
	fi
done
