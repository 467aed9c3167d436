# --set's relative values: NAME=*X, NAME=/X, NAME+=X, NAME-=X act on the
# value after the scenario's own t = 0 commands, through the scenario
# language's path (same results bit for bit, same range rules and
# messages); NAME=+X and NAME=-X stay plain numbers.
. tests/shell/lib.sh

sc="$CVT_TOP/scenarios/vehicles/scooter-125.scn"   # k_s 15, m_roller 10
run() { $CVTBENCH run "$sc" --summary=all "$@"; }

run --set k_s=16.5 >"$TMP/abs"
for rel in 'k_s=*1.1' 'k_s+=1.5' 'k_s=/0.9090909090909091'; do
	run --set "$rel" >"$TMP/rel"
	expect_same "--set $rel equals --set k_s=16.5 bit for bit" "$TMP/rel" "$TMP/abs"
done
run --set k_s=13.5 >"$TMP/abs2"
run --set k_s-=1.5 >"$TMP/rel2"
expect_same "--set k_s-=1.5 equals --set k_s=13.5" "$TMP/rel2" "$TMP/abs2"
check "relative values change the run" sh -c "! cmp -s '$TMP/abs' '$TMP/abs2'"

# a scenario file's own relative command gives the same
printf 'include %s\nset k_s *1.1\n' "$sc" >"$TMP/scaled.scn"
$CVTBENCH run "$TMP/scaled.scn" --summary=all >"$TMP/file"
expect_same "scenario 'set k_s *1.1' equals --set k_s=*1.1" "$TMP/file" "$TMP/abs"

# applied after the scenario's commands: relative to its 15, not the default
run --set k_s=*2 >"$TMP/x2"
run --set k_s=30 >"$TMP/abs30"
expect_same "--set k_s=*2 scales the scenario's value (15 -> 30)" "$TMP/x2" "$TMP/abs30"
# in order: *2 then +=1 is 31
run --set k_s=*2 --set k_s+=1 >"$TMP/x2p1"
run --set k_s=31 >"$TMP/abs31"
expect_same "--set k_s=*2 --set k_s+=1 is 31" "$TMP/x2p1" "$TMP/abs31"

# NAME=+X and NAME=-X are numbers, as before
run --set k_s=+3 >"$TMP/plus"
run --set k_s=3 >"$TMP/three"
expect_same "--set k_s=+3 is the number 3" "$TMP/plus" "$TMP/three"
expect_status "--set k_s=-3 is the number -3: refused" 2 run --set k_s=-3
expect_text "--set k_s=-3: the range message" "$TMP/err" "k_s = -3 is out of range: allowed [0, 10000] N/mm"

# the scenario language's range rules and messages
expect_status "--set k_s=*-1: exit 2" 2 run --set 'k_s=*-1'
expect_text "--set k_s=*-1: out of range" "$TMP/err" "--set k_s=*-1: k_s = -15 is out of range"
expect_status "--set k_s=*x: exit 2" 2 run --set 'k_s=*x'
expect_text "--set k_s=*x: not a number" "$TMP/err" "--set k_s=*x: invalid value '*x' for k_s: not a number"
expect_status "--set k_ss=*2: exit 2" 2 run --set 'k_ss=*2'
expect_text "--set k_ss=*2: did you mean" "$TMP/err" "unknown parameter 'k_ss' (did you mean 'k_s'?)"
# a relative throttle stops at its range's end, as in scenario files
run --set throttle=0 >"$TMP/th0"
run --set throttle-=2 >"$TMP/thm"
expect_same "--set throttle-=2 stops at 0" "$TMP/thm" "$TMP/th0"

# the same path for sweep --set, check --set and geometry --set
$CVTBENCH sweep "$sc" --set 'k_s=*1.1' --vary m_roller=10 --metric t_0_50 >"$TMP/sw-rel"
$CVTBENCH sweep "$sc" --set k_s=16.5 --vary m_roller=10 --metric t_0_50 >"$TMP/sw-abs"
expect_same "sweep --set k_s=*1.1 equals --set k_s=16.5" "$TMP/sw-rel" "$TMP/sw-abs"
expect_status "check --set k_s=*-1: exit 2" 2 $CVTBENCH check --set 'k_s=*-1' "$sc"
# (a = 0.55 would not do: twice it is longer than the 0.8954 m belt, and
# both commands are refused with nothing on standard output)
$CVTBENCH geometry --set 'a=*1.2' >"$TMP/g-rel"
$CVTBENCH geometry --set a=0.33 >"$TMP/g-abs"
expect_same "geometry --set a=*1.2 equals a=0.33" "$TMP/g-rel" "$TMP/g-abs"

# sweep --vary lists take *X and /X, resolved against the case's value
$CVTBENCH sweep "$sc" --vary 'k_s=*0.9,15,*1.1' --metric t_0_50 -j1 >"$TMP/vr"
$CVTBENCH sweep "$sc" --vary k_s=13.5,15,16.5 --metric t_0_50 -j1 >"$TMP/va"
expect_same "sweep --vary k_s=*0.9,15,*1.1 is k_s=13.5,15,16.5" "$TMP/vr" "$TMP/va"
$CVTBENCH sweep "$sc" --set k_s=10 --vary 'k_s=*2,/2' --metric t_0_50 -j1 >"$TMP/vs"
check "sweep --vary k_s=*2,/2 after --set k_s=10: 20 and 5" \
	sh -c "cut -d, -f1 '$TMP/vs' | tr '\n' ' ' | grep -qx 'k_s 20 5 '"
expect_status "sweep --vary k_s=*-1: exit 2" 2 $CVTBENCH sweep "$sc" --vary 'k_s=*-1'
expect_text "sweep --vary k_s=*-1: the range message" "$TMP/err" "--vary k_s: k_s = -15 is out of range"
expect_status "sweep --vary eta_mode=*2: exit 2" 2 $CVTBENCH sweep "$sc" --vary 'eta_mode=*2'
expect_text "sweep --vary eta_mode=*2: a number parameter" "$TMP/err" "relative values (*X, /X) need a number parameter"
