# The workbench's energy_residual (headless report) is run's number on the
# same trajectory (issue 24 item 14): a keys-free workbench takes run's
# steps, and at a frame inside a step it reads the ledger as a step ending
# there, as run ending at that time has it, not the interpolant's.
# (frames of 0.25 s: their times sum exactly, so the workbench is at T)
. tests/shell/lib.sh

for case in "default 5" "default 20" "scooter-125 12" "scooter-125 3.25" "moped-50 7.5"; do
	set -- $case
	sc=""
	[ "$1" = default ] || sc="$CVT_TOP/scenarios/vehicles/$1.scn"
	# shellcheck disable=SC2086
	$CVTBENCH run $sc --set t_end="$2" --metric energy_residual,steps >"$TMP/run" 2>/dev/null
	# shellcheck disable=SC2086
	$CVTBENCH tui $sc --headless --set t_end=100 --frame-step 0.25 --keys "<Wait:$2>" --report "$TMP/rep" >/dev/null 2>&1
	check "$1 at $2 s: the workbench at t = $2" grep -qx "t=$2" "$TMP/rep"
	check "$1 at $2 s: the same steps as run" sh -c "grep -x '$(grep '^steps=' "$TMP/run")' '$TMP/rep' >/dev/null"
	want=$(grep '^energy_residual=' "$TMP/run")
	check "$1 at $2 s: energy_residual as run prints it ($want)" grep -qx "$want" "$TMP/rep"
done
