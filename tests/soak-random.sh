#!/bin/sh
# make soak, part of "scripts": random scenarios near the shipped presets
# (issue 24's adversarial pass, repeatable). Each case includes a preset
# and changes 1-3 of its numeric parameters by a factor e^U(-1.5, 1.5),
# adds up to 4 timed changes (a parameter by such a factor, or the
# throttle), sometimes a grade, one of the structural words (belt slip, a
# primary clutch, flyweights, the paper's eta, a rough road, ...), the
# torque cam's c_q, k_shift and the sheaves' friction. A case passes when
# the run ends with exit 0 (it ran) or 2 (the input is refused, with its
# message; or exit 1 with the scenario's file:line:col: a command refused
# when it comes, for the state the run is in) and its ledger closes
# (energy_residual below SOAK_RANDOM_LEDGER, default 1e-6: a run that ends
# with its ledger open is a wrong number);
# exit 1 (a runtime failure) and a run still going after 60 s
# (a hang: the step budget ends a crawl long before) fail, each with its
# scenario in "# " lines to reproduce it. SOAK_RANDOM_SEEDS (default
# "1 2 3 4") picks the seeds, 500 cases each (SOAK_RANDOM_CASES).
# Measured on 2026-12-22 once a lock takes the slide's root: seeds 1-4
# and 60-67 0 failures in 6000, seeds 100-107 1 in 4000 (the moped's band
# edge, below), seeds 200-207, new to it, 3 in 4000 (4 before it: two band
# edges chattering, a step at the machine's resolution).
# Measured on 2026-12-22 once a command asks the fold's mode before the
# capacity: seeds 1-4 and 60-67 0 failures in 6000 (3066 ran), seeds
# 100-107 2 in 4000 (2078 ran), both at the shift friction's band edge
# with c_q 2.37-2.77 (a chatter, and an implicit step that fails at its
# smallest size with k_shift 68.8).
# Measured on 2026-12-22 once the held belt in front of the shoes took
# the fold's modes: seeds 1-4 and 60-67 0 failures in 6000 (3066 ran),
# seeds 100-107 3 in 4000 (2077 ran: the implicit step and one "no mode
# fits" below, and a band edge chattering on the moped with belt slip,
# c_q 2.37 and F_fric_p 9.91).
# Measured on 2026-12-22 once the far root's walk stepped over no pair of
# roots: seeds 1-4 and 60-67 0 failures in 6000 (3066 ran), seeds 100-107
# 4 in 4000 (2076 ran: a ledger at 1.5e-6 on the moped with belt slip,
# an implicit step that fails at its smallest size on the moped with
# k_shift 68.8 and F_fric_s 75.8, two "no mode fits" of the clutch).
# Measured on 2026-12-22 at 80212b7 (events that jump end their steps on
# the far side): the default seeds 0 failures in 2000 (1029 ran, 971
# refused), seeds 60-67 2 in 4000 (2035 ran), both "the modes chatter" at
# the shift friction's band edge with c_q 2.62-2.73 and a closed throttle.
# Seeds 100-107, new to every fix: 8 in 4000 there, 6 once the far root is
# kept below the cam's corner and a command's slip is judged again (two
# ledgers at 1.3e-6 and 2.0e-6 with exit 0, two "no mode fits" of the
# clutch, the belt's slip chattering, a step at the machine's resolution).
# Measured on 2026-12-22 at bdbe335: the default seeds 1 failure in 2000
# (1028 ran, 971 refused; the moped chattering at its low stop with c_q
# 2.43), seeds 60-67 4 in 4000 (three chatters and a negative belt slip
# loss, all with c_q 2.1-2.7, the sheaves' friction and a closed throttle;
# each passed before the engine curve's points ended steps, and fails on
# both ways of ending them). At 3e2f297: the default seeds 0 failures in
# 2000 cases (1029 ran, 971 refused, 7 of them a stop moved past the ratio
# mid-run); seeds 60-67, new to the fixes, 1 in 4000 (the moped with belt
# slip, c_q 2.54 and F_fric_p 16: exit 1 "the modes chatter" in 0.13 s,
# where it ran on past 60 s before). At c1386d5 seeds 34-41 failed 2 in
# 4000, both ledgers just past the bound (1.5e-6 and 2.0e-6, belt slip with
# c_q 2.83 and 0.902). The program of that morning (243428d): 3, 12 and 7
# (negative slip losses, step budgets, ledgers open to 2.3e-5 and 0.016
# with exit 0, that case still going at 60 s), every one with c_q > 0, the
# sheaves' friction or a mid-run final drive (issue 24).
CVTBENCH=${CVTBENCH:-build/cvtbench}
CVT_TOP=${CVT_TOP:-$PWD}
SEEDS=${SOAK_RANDOM_SEEDS:-1 2 3 4}
CASES=${SOAK_RANDOM_CASES:-500}
BOUND=${SOAK_RANDOM_LEDGER:-1e-6}
tmp=$(mktemp -d "${TMPDIR:-/tmp}/cvtbench-soak-random.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
"$CVTBENCH" params | awk 'NR > 1 && $4 ~ /^[[(]/ { print $1 }' >"$tmp/names"
[ -s "$tmp/names" ] || { echo "not ok - soak-random: no parameter names from '$CVTBENCH params'"; exit 1; }
ran=0 refused=0 failed=0
for seed in $SEEDS; do
	dir="$tmp/$seed"
	mkdir -p "$dir"
	LC_ALL=C awk -v n="$CASES" -v seed="$seed" -v dir="$dir" -v top="$CVT_TOP" '
		function factor() { return exp((rand() * 2 - 1) * 1.5) }
		function pick() { return name[1 + int(rand() * np)] }
		BEGIN { srand(seed) }
		{ name[++np] = $1 }
		END {
			split("scooter-125 moped-50 baja-ch440", pre, " ")
			split("set belt_slip on|set clutch primary|set primary flyweight|set eta_mode paper|set load rough|set load irregular|set start standstill|set bf_law quadratic|set belt_check on|set engine torque|set fric_static 1.5|set mu_shift 0.05", word, "|")
			for (i = 1; i <= n; i++) {
				f = sprintf("%s/case%04d.scn", dir, i)
				printf "include %s/scenarios/vehicles/%s.scn\n", top, pre[1 + int(rand() * 3)] > f
				k = 1 + int(rand() * 3)
				for (j = 0; j < k; j++) printf "set %s *%.4g\n", pick(), factor() > f
				m = int(rand() * 5)
				for (j = 0; j < m; j++) {
					t = 0.5 + rand() * 15
					if (rand() < 0.4) printf "at %.3f set throttle %.3g\n", t, rand() < 0.3 ? 0 : rand() > f
					else printf "at %.3f set %s *%.4g\n", t, pick(), factor() > f
				}
				if (rand() < 0.3) printf "set grade %.3g\n", rand() * 20 > f
				if (rand() < 0.5) print word[1 + int(rand() * 12)] > f
				if (rand() < 0.4) printf "set c_q %.3g\n", rand() * 3 > f
				if (rand() < 0.3) printf "set k_shift %.3g\n", exp(log(0.003) + rand() * log(100 / 0.003)) > f
				if (rand() < 0.2) printf "set F_fric_s %.3g\n", rand() * 80 > f
				if (rand() < 0.2) printf "set F_fric_p %.3g\n", rand() * 80 > f
				close(f)
			}
		}' "$tmp/names"
	for f in "$dir"/case*.scn; do
		timeout 60 "$CVTBENCH" run "$f" --summary >"$tmp/out" 2>"$tmp/err"
		rc=$?
		residual=$(sed -n 's/^energy_residual=//p' "$tmp/out")
		# a run that ends but whose ledger misses is a wrong number
		if [ $rc = 0 ] && ! awk -v r="$residual" -v b="$BOUND" 'BEGIN { exit !(r != "" && r + 0 < b + 0) }'; then
			rc=3
		fi
		# a command refused when it comes, for the state the run is in
		# (a stop moved past the ratio), is a refusal with its line
		if [ $rc = 1 ] && head -n 1 "$tmp/err" | grep -q "^cvtbench: $f:[0-9]*:[0-9]*: error: "; then
			rc=2
		fi
		case $rc in
		0) ran=$((ran + 1)) ;;
		3)
			failed=$((failed + 1))
			echo "not ok - seed $seed $(basename "$f"): exit 0, but the ledger misses: energy_residual $residual (bound $BOUND)"
			sed 's/^/#   /' "$f" ;;
		2) refused=$((refused + 1)) ;;
		*)
			failed=$((failed + 1))
			why=$(grep -v '^cvtbench: note: \(belt_use\|eta_mode\)' "$tmp/err" | head -n 1)
			[ $rc = 124 ] && why="still running after 60 s"
			echo "not ok - seed $seed $(basename "$f"): exit $rc: $why"
			sed 's/^/#   /' "$f" ;;
		esac
	done
done
echo "# soak-random: seeds $SEEDS, $CASES cases each: $ran ran, $refused refused (exit 2), $failed failed"
[ "$ran" -gt 0 ] && echo "ok - soak-random: $ran runs ended with exit 0"
[ "$failed" -eq 0 ] && echo "ok - soak-random: no runtime failure and no hang"
[ "$failed" -eq 0 ]
