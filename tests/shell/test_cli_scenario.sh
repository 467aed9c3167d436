# Scenario playback: `cvtbench run SCENARIO` and `cvtbench check`.
. tests/shell/lib.sh

B=$CVTBENCH

# column VALUE of CSV FILE at time T (exact text of the t column)
col_at() { # file t name
	awk -F, -v t="$2" -v name="$3" 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == name) c = i; next }
		$1 == t { print $c; exit }' "$1"
}

# --- the default case spelled out is the default case, byte for byte ---
$B run --csv "$TMP/plain.csv" 2>"$TMP/err"
$B run scenarios/default.scn --csv "$TMP/default.csv" 2>"$TMP/err"
expect_same "default.scn gives the CSV of a plain run" "$TMP/plain.csv" "$TMP/default.csv"

: >"$TMP/empty.scn"
$B run "$TMP/empty.scn" --csv "$TMP/empty.csv"
expect_same "an empty scenario runs the defaults" "$TMP/plain.csv" "$TMP/empty.csv"

$B run - --csv "$TMP/stdin.csv" <scenarios/default.scn
expect_same "'-' reads the scenario from stdin" "$TMP/plain.csv" "$TMP/stdin.csv"

sed 's/$/\r/' scenarios/default.scn >"$TMP/crlf.scn"
$B run "$TMP/crlf.scn" --csv "$TMP/crlf.csv"
expect_same "CRLF line ends are accepted" "$TMP/plain.csv" "$TMP/crlf.csv"

# --- at 5 set ct 20 ---
printf 'at 5 set ct 20\n' >"$TMP/at5.scn"
printf 'at 5 set ct 5\n' >"$TMP/at5same.scn"
$B run "$TMP/at5.scn" --csv "$TMP/at5.csv"
$B run "$TMP/at5same.scn" --csv "$TMP/at5same.csv"
awk -F, 'NR > 1 && $1 < 5' "$TMP/at5.csv" >"$TMP/a"
awk -F, 'NR > 1 && $1 < 5' "$TMP/at5same.csv" >"$TMP/b"
expect_same "at 5: identical before t = 5 to a run stopping at 5 without a change" "$TMP/a" "$TMP/b"
if [ "$(wc -l <"$TMP/a")" -eq 500 ]; then ok "at 5: 500 samples before t = 5"; else not_ok "at 5: $(wc -l <"$TMP/a") samples before 5"; fi
# against the plain run (which does not stop at 5): equal to solver accuracy
if paste -d, "$TMP/a" "$(awk -F, 'NR > 1 && $1 < 5' "$TMP/plain.csv" >"$TMP/c"; echo "$TMP/c")" | awk -F, '
	{ n = NF / 2; for (i = 1; i <= n; i++) { x = $i; y = $(i + n); d = x - y; if (d < 0) d = -d
	  s = (x < 0 ? -x : x) + 1e-6; if (d / s > 1e-6) { print "row " NR " col " i ": " x " vs " y; bad = 1; exit } } }
	END { exit bad || NR == 0 }'; then ok "at 5: equal to the default run before t = 5 (rel 1e-6)"; else not_ok "at 5: differs from the default before 5"; fi
tw=$(col_at "$TMP/at5.csv" 5 twist)
tw0=$(col_at "$TMP/at5same.csv" 5 twist)
twr=$(col_at "$TMP/at5.csv" 5 twist_rate)
tq=$(col_at "$TMP/at5.csv" 5 torque)
tq0=$(col_at "$TMP/at5same.csv" 5 torque)
if [ -n "$tw" ]; then ok "at 5: a sample at exactly t = 5 exists"; else not_ok "at 5: no sample at t = 5"; fi
for name in twist n_p_rpm v_kmh dist ratio; do
	x=$(col_at "$TMP/at5.csv" 5 $name); y=$(col_at "$TMP/at5same.csv" 5 $name)
	if [ -n "$x" ] && [ "$x" = "$y" ]; then ok "at 5: state continuous across the command ($name)"; else not_ok "at 5: $name jumps: $x vs $y"; fi
done
if num "$tw" "$twr" "$tq" && awk -v tw="$tw" -v twr="$twr" -v tq="$tq" 'BEGIN { e = tq - (320 * tw + 20 * twr); exit !(e < 1e-6 && e > -1e-6) }'; then
	ok "at 5: the sample at 5 shows the torque with ct = 20 (kt eps + 20 eps')"
else not_ok "at 5: torque $tq at t = 5 is not 320*$tw + 20*$twr"; fi
if awk -v a="$tq" -v b="$tq0" 'BEGIN { exit !(a - b > 0.5) }'; then ok "at 5: torque differs from t = 5 on ($tq vs $tq0)"; else not_ok "at 5: torque $tq vs $tq0"; fi
later=$(awk -F, 'NR > 1 && $1 >= 6 && $1 <= 21' "$TMP/at5.csv" | md5sum)
later0=$(awk -F, 'NR > 1 && $1 >= 6 && $1 <= 21' "$TMP/plain.csv" | md5sum)
if [ "$later" != "$later0" ]; then ok "at 5: the run differs after t = 5"; else not_ok "at 5: no difference after 5"; fi

# --- at lines out of order run as the sorted file ---
printf 'end 12\nat 2 set rate *2\nat 4 set ct +5\nat 4 load rough\nat 6 set ct -2\nat 9 decelerate\n' >"$TMP/sorted.scn"
printf 'at 9 decelerate\nat 4 set ct +5\nat 6 set ct -2\nend 12\nat 2 set rate *2\nat 4 load rough\n' >"$TMP/shuffled.scn"
$B run "$TMP/sorted.scn" --csv "$TMP/sorted.csv"
$B run "$TMP/shuffled.scn" --csv "$TMP/shuffled.csv"
expect_same "out-of-order at lines give the sorted file's run" "$TMP/sorted.csv" "$TMP/shuffled.csv"

# --- --set overrides apply after the file's time-0 commands ---
$B run scenarios/damping/ct-20.scn --set ct=5 --set rate=0.05625 --csv "$TMP/over.csv"
expect_same "--set overrides the file's time-0 settings" "$TMP/plain.csv" "$TMP/over.csv"

# --- every shipped scenario: check passes, runs, energy closes ---
for f in $(find scenarios -name '*.scn' | sort); do
	expect_status "check $f" 0 $B check "$f"
	$B run "$f" --summary >"$TMP/sum" 2>"$TMP/err"
	res=$(sed -n 's/^energy_residual=//p' "$TMP/sum")
	if [ -n "$res" ] && awk -v r="$res" 'BEGIN { exit !(r < 1e-6) }'; then ok "run $f: energy residual $res < 1e-6"
	else not_ok "run $f: energy residual '$res'"; sed 's/^/#   /' "$TMP/err" | head -3; fi
done
for f in scenarios/damping/ct-*.scn; do
	res=$($B run "$f" --set rate=0.5 --summary | sed -n 's/^energy_residual=//p')
	if [ -n "$res" ] && awk -v r="$res" 'BEGIN { exit !(r < 1e-6) }'; then ok "run $f at rate 0.5: energy residual $res"
	else not_ok "run $f at rate 0.5: energy residual '$res'"; fi
done
expect_status "check takes several files" 0 $B check scenarios/default.scn scenarios/mountain.scn
# the shipped study cases show what they claim
peak() { $B run "$@" --summary | sed -n 's/^peak_torque=//p'; }
if awk -v a="$(peak scenarios/ratio-rates/rate-0.25.scn)" -v b="$(peak scenarios/ratio-rates/rate-0.056.scn)" 'BEGIN { exit !(a > 2 * b) }'; then
	ok "rate 0.25 peaks at more than twice the torque of rate 0.056"; else not_ok "rate peaks"; fi
rec=$($B run scenarios/accel-decel.scn --summary=all | sed -n 's/^energy_recovered=//p')
if [ -n "$rec" ] && awk -v r="$rec" 'BEGIN { exit !(r > 1000) }'; then ok "accel-decel regenerates into the flywheel ($rec J)"; else not_ok "accel-decel recovered '$rec'"; fi

# --- a bad file runs nothing and writes nothing ---
printf 'set ct 10\nset rat 0.2\nacelerate\nat 30 set ct 5\n' >"$TMP/bad.scn"
expect_status "run of a bad scenario exits 2" 2 $B run "$TMP/bad.scn" --csv "$TMP/bad.csv"
if [ ! -e "$TMP/bad.csv" ] && [ ! -s "$TMP/out" ]; then ok "a bad scenario writes nothing"; else not_ok "a bad scenario wrote output"; fi
expect_text "all errors reported (1)" "$TMP/err" "bad.scn:2:5: error: unknown parameter 'rat' (did you mean 'rate'?)"
expect_text "all errors reported (2)" "$TMP/err" "bad.scn:3:1: error: unknown command 'acelerate' (did you mean 'accelerate'?)"
expect_text "all errors reported (3)" "$TMP/err" "bad.scn:4:4: error: time 30 is after the end of the run (t_end = 21 s)"
if [ "$(wc -l <"$TMP/err")" -eq 3 ]; then ok "one line per error"; else not_ok "expected 3 error lines, got $(wc -l <"$TMP/err")"; fi
expect_status "check of a bad scenario exits 2" 2 $B check "$TMP/bad.scn"
expect_text "check reports the same errors" "$TMP/err" "bad.scn:3:1: error:"
printf 'at 30 set ct 5\n' >"$TMP/late.scn"
expect_status "an override of t_end validates the at times" 0 $B run "$TMP/late.scn" --set t_end=31 --summary
expect_status "a bad override is reported" 2 $B run "$TMP/late.scn" --set ct=-1
expect_text "override message" "$TMP/err" "cvtbench: --set ct=-1: ct = -1 is out of range: allowed [0, 10000] N*m*s/rad"

# --- files: include, cycles, non-text, long lines, missing ---
mkdir -p "$TMP/lib"
printf 'set ct 20\nset rate 0.06\n' >"$TMP/lib/damp.scn"
printf 'include lib/damp.scn\naccelerate\nend 21\n' >"$TMP/inc.scn"
$B run "$TMP/inc.scn" --csv "$TMP/inc.csv"
$B run scenarios/damping/ct-20.scn --csv "$TMP/ct20.csv"
expect_same "include is relative to the including file" "$TMP/inc.csv" "$TMP/ct20.csv"
printf 'include ../inc.scn\n' >"$TMP/lib/loop.scn"
printf 'include loop.scn\n' >>"$TMP/lib/damp.scn"
expect_status "an include cycle is an error" 2 $B check "$TMP/inc.scn"
expect_text "cycle message" "$TMP/err" "loop.scn:1:9: error: include cycle: '$TMP/inc.scn' -> '$TMP/lib/damp.scn' -> '$TMP/lib/loop.scn' -> '$TMP/lib/../inc.scn'"
printf 'include nowhere.scn\n' >"$TMP/missing.scn"
expect_status "a missing include is an error" 2 $B check "$TMP/missing.scn"
expect_text "missing include message" "$TMP/err" "missing.scn:1:9: error: cannot include '$TMP/nowhere.scn': no such file or directory"
printf 'include lib\n' >"$TMP/dir.scn"
expect_status "including a folder is an error" 2 $B check "$TMP/dir.scn"
expect_text "folder include message" "$TMP/err" "dir.scn:1:9: error: cannot include '$TMP/lib': not a regular file"
expect_status "checking a missing file" 2 $B check "$TMP/none.scn"
expect_text "missing file message" "$TMP/err" "cvtbench: cannot read '$TMP/none.scn': no such file or directory"
printf 'set ct 10\nset\000ct 5\n' >"$TMP/nul.scn"
expect_status "a file with NUL bytes is refused" 2 $B check "$TMP/nul.scn"
expect_text "NUL message" "$TMP/err" "nul.scn:2:4: error: not a text file (NUL byte)"
{ printf 'set ct 10 #'; head -c 5000 /dev/zero | tr '\0' x; printf '\nset ct 11\n'; } >"$TMP/long.scn"
expect_status "a line over 4096 bytes is refused" 2 $B check "$TMP/long.scn"
expect_text "long line message" "$TMP/err" "long.scn:1:4097: error: line is longer than 4096 bytes"
if [ -r /dev/null ]; then
	expect_status "a device is not a scenario" 2 $B check /dev/null
	expect_text "device message" "$TMP/err" "cannot read '/dev/null': not a regular file"
fi
printf 'pause\n' | $B check - 2>"$TMP/err"
expect_text "check reads stdin" "$TMP/err" "<stdin>:1:1: error: 'pause' works only in the workbench"
expect_status "check without files is a usage error" 2 $B check

# a UTF-8 byte-order mark at the start is skipped, columns count after it
printf '\357\273\277set ct 6\n' >"$TMP/bom.scn"
expect_status "a BOM is accepted" 0 $CVTBENCH check "$TMP/bom.scn"
printf '\357\273\277set ctt 6\n' >"$TMP/bom2.scn"
expect_status "errors after a BOM still reported" 2 $CVTBENCH check "$TMP/bom2.scn"
expect_text "columns count after the BOM" "$TMP/err" "bom2.scn:1:5: error: unknown parameter 'ctt' (did you mean 'ct'?)"
