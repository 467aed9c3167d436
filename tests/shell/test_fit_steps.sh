# fit's per-run step limit (issue 21): a run past it is a failed evaluation
# with the limit in words, which the trust region steps around; the fit
# ends (exit 1 where it cannot converge, its best point printed), never
# waits on a run. The default limit is 20 times the start's steps.
. tests/shell/lib.sh

sc="$CVT_TOP/scenarios/vehicles/scooter-125.scn"
"$CVT_TOP/scripts/make-log.sh" --cvtbench "$CVTBENCH" --set m_roller=11.3 --noise-rpm 50 --every 0.05 --seed 1 "$sc" >"$TMP/log.csv"
steps=$($CVTBENCH run "$sc" --metric steps | sed 's/steps=//')

expect_status "fit: the default limit, converges" 0 $CVTBENCH fit "$sc" --log "$TMP/log.csv" --free "m_roller:*0.7:*1.3"
expect_text "fit: says the start's steps and the limit (20 x $steps)" "$TMP/err" \
	"the start's run took $steps steps; each run is limited to $((20 * steps)) (20 times the start's, 10000 at least)"
check "fit: no run failed under the default limit" grep -q "(0 failed)" "$TMP/out"

# a limit at the start's steps: the runs around it need more
expect_status "fit --run-steps $steps: exit 1 (cannot converge)" 1 \
	$CVTBENCH fit "$sc" --log "$TMP/log.csv" --free "m_roller:*0.7:*1.3" --run-steps $steps
expect_text "... a failed run names its point and the limit" "$TMP/err" \
	"steps in the run (its step limit) (the fit steps around it)"
expect_text "... at the values that failed" "$TMP/err" "a run failed at m_roller = "
check "... counted as failed evaluations" grep -q "^runs [0-9]* ([1-9][0-9]* failed)" "$TMP/out"
check "... the best point still printed" grep -q "^m_roller  *g  *10 " "$TMP/out"
expect_text "... the limit said as given" "$TMP/err" "limited to $steps (--run-steps)"
# where the runs on both sides of a point fail, its slope is not known: the
# fit says so and stops, neither converged nor "not identifiable" (a column
# of zeros in the Jacobian claimed both, exit 0)
expect_text "... a slope it could not estimate, in words" "$TMP/err" \
	"the residual's slope in m_roller cannot be estimated at m_roller = "
check "... not called identifiable or not" sh -c '! grep -q "identifiable" "$1"' sh "$TMP/out"
check "... not called converged" grep -q "not converged" "$TMP/out"
# a limit the start's run itself passes: the fit cannot start
expect_status "fit --run-steps 200: the start fails, exit 1" 1 \
	$CVTBENCH fit "$sc" --log "$TMP/log.csv" --free m_roller --run-steps 200
expect_text "... says why" "$TMP/err" "the start's run failed at m_roller = 10 g: stopped at t = "
expect_text "... and the limit" "$TMP/err" "more than 200 steps in the run (its step limit)"
for bad in 0 -3 1.5 x; do
	expect_status "fit --run-steps $bad: exit 2" 2 $CVTBENCH fit "$sc" --log "$TMP/log.csv" --free m_roller --run-steps "$bad"
	expect_text "fit --run-steps $bad: the message" "$TMP/err" "--run-steps '$bad' must be a whole number of steps, 1 or more"
done
