# The throttle keys at the grip's end stops, in the scripted workbench on
# the 125 cc preset (full throttle from the start): + at 1 and - at 0 say so
# once on the message line, log nothing, change nothing in the run (bit for
# bit), and relative throttle changes at the prompt and in files stop at 0
# and 1 the same way; absolute values outside [0, 1] are still refused.
. tests/shell/lib.sh

export LC_ALL=C.UTF-8 XDG_STATE_HOME="$TMP/state" XDG_CONFIG_HOME="$TMP/config"
preset="$CVT_TOP/scenarios/vehicles/scooter-125.scn"
tui() { "$CVTBENCH" tui --headless "$preset" "$@"; }
row() { sed -n "$1p" "$2"; }
status_throttle() { sed -n '1,8p' "$1" | grep -o 'throttle [0-9]* %'; }

tui --keys '<Wait:1>+<Wait:0.2>' --dump "$TMP/up"
check "+ at full throttle says it is at its limit ($(row 31 "$TMP/up"))" \
	test "$(row 31 "$TMP/up")" = "throttle is at its limit: 1 (allowed [0, 1])"
check "the throttle stays at 100 % ($(status_throttle "$TMP/up"))" test "$(status_throttle "$TMP/up")" = "throttle 100 %"

tui --keys '<Wait:1>0<Wait:0.1>-<Wait:0.2>' --dump "$TMP/down"
check "- at closed throttle says it is at its limit ($(row 31 "$TMP/down"))" \
	test "$(row 31 "$TMP/down")" = "throttle is at its limit: 0 (allowed [0, 1])"
check "the throttle stays at 0 % ($(status_throttle "$TMP/down"))" test "$(status_throttle "$TMP/down")" = "throttle 0 %"

# three presses at the limit: one message (the line holds it once), no event
tui --keys '<Wait:1>+++<Wait:0.2>l' --size 100x40 --dump "$TMP/log"
check "the event log has nothing for presses at the limit (the model's events only)" \
	sh -c "! grep -qF ' key +' '$TMP/log'"
expect_text "the model's events are there" "$TMP/log" "clutch engaged"
tui --keys '<Wait:1>+++<Wait:0.2>' --dump "$TMP/thrice"
check "three presses at the limit: one message" \
	test "$(grep -c 'at its limit' "$TMP/thrice")" -eq 1

# ten presses of + from closed throttle reach exactly 1 (not 0.9999999999999999)
tui --keys "<Wait:1>0<Wait:0.1>++++++++++<Wait:0.2>:save $TMP/ten.scn<Enter>" --dump "$TMP/ten"
check "ten presses of + from 0 end at exactly 1 in the saved run" \
	test "$(grep 'set throttle' "$TMP/ten.scn" | tail -1 | sed 's/.*set throttle =*//')" = 1
tui --keys "<Wait:1>0<Wait:0.1>+++++++++++<Wait:0.2>" --dump "$TMP/eleven"
check "the eleventh press is at the limit" \
	test "$(row 31 "$TMP/eleven")" = "throttle is at its limit: 1 (allowed [0, 1])"

# a press at the limit changes nothing: the run is the one without it, bit
# for bit, and the saved scenario replays it
tui --keys "<Wait:1>+<Wait:1>:save $TMP/at-limit.scn<Enter>:csv $TMP/pressed.csv<Enter>" --dump /dev/null
tui --keys "<Wait:1><Wait:1>:csv $TMP/plain.csv<Enter>" --dump /dev/null
check "the run has samples" test "$(wc -l <"$TMP/plain.csv")" -gt 100
expect_same "a press at the limit leaves the run bit for bit as it was" "$TMP/plain.csv" "$TMP/pressed.csv"
check "the saved scenario holds no throttle change" test -z "$(grep '^at .*throttle' "$TMP/at-limit.scn")"
"$CVTBENCH" run "$TMP/at-limit.scn" --csv "$TMP/replay.csv" --every 0.01 >/dev/null
head -n "$(wc -l <"$TMP/pressed.csv")" "$TMP/replay.csv" >"$TMP/replay-head.csv"
expect_same "the saved run replays bit for bit" "$TMP/pressed.csv" "$TMP/replay-head.csv"

# a press that reaches the end is an ordinary change, logged with its value
tui --keys "<Wait:1>-<Wait:0.2>+<Wait:0.2>l" --size 100x40 --dump "$TMP/reach"
expect_text "- then + logs 'throttle 0.9 -> 1 (at its limit)'" "$TMP/reach" "throttle 0.9 -> 1 (at its limit)"
check "the event log has the two changes" test "$(grep -cE ' key [-+] ' "$TMP/reach")" -eq 2

# the prompt: the same command, the same answer; absolute out of range refused
tui --keys '<Wait:1>:set throttle +0.5<Enter><Wait:0.2>' --dump "$TMP/prompt"
check "prompt: set throttle +0.5 at 1 is at its limit" \
	test "$(row 31 "$TMP/prompt")" = "throttle is at its limit: 1 (allowed [0, 1])"
tui --keys '<Wait:1>:set throttle -5<Enter><Wait:0.2>' --dump "$TMP/prompt0"
check "prompt: set throttle -5 closes it ($(row 31 "$TMP/prompt0"))" \
	test "$(row 31 "$TMP/prompt0")" = "throttle 1 -> 0 (at its limit)"
check "prompt: the status shows 0 %" test "$(status_throttle "$TMP/prompt0")" = "throttle 0 %"
tui --keys '<Wait:1>:set throttle 1.5<Enter><Wait:0.2>' --dump "$TMP/abs"
check "prompt: an absolute throttle 1.5 is refused" \
	test "$(row 31 "$TMP/abs")" = "throttle = 1.5 is out of range: allowed [0, 1]"
tui --keys '<Wait:1>:set F_s0 -1000<Enter><Wait:0.2>' --dump "$TMP/other"
check "prompt: other relative changes are still refused out of range" \
	test "$(row 31 "$TMP/other")" = "F_s0 = -250 is out of range: allowed [0, 100000] N"

# files: relative throttle changes stop at the ends, exactly as the absolute ones
{ grep -v '^end' "$preset"; echo "at 1 set throttle +0.5"; echo "at 2 set throttle -3"; echo "end 4"; } >"$TMP/rel.scn"
{ grep -v '^end' "$preset"; echo "at 1 set throttle 1"; echo "at 2 set throttle 0"; echo "end 4"; } >"$TMP/abs.scn"
check "a file with relative throttle changes past the ends is valid" "$CVTBENCH" check "$TMP/rel.scn"
"$CVTBENCH" run "$TMP/rel.scn" --csv "$TMP/rel.csv" --every 0.01 >"$TMP/rel.sum"
"$CVTBENCH" run "$TMP/abs.scn" --csv "$TMP/abs.csv" --every 0.01 >/dev/null
expect_same "relative changes past the ends run as the ends" "$TMP/abs.csv" "$TMP/rel.csv"
# throttle closed at 2 s (the relative -3): the scooter slows, the engine with it
thr=$(awk -F, 'NR == 1 { for (k = 1; k <= NF; k++) col[$k] = k; next }
	$1 == 2 { v2 = $col["v_kmh"]; n2 = $col["n_p_rpm"] }
	$1 == 3 { printf "%s %s %s %s %s\n", $col["throttle"], v2, $col["v_kmh"], n2, $col["n_p_rpm"] }' "$TMP/rel.csv")
check "throttle 0 from 2 s: speed and engine rpm fall by 3 s (throttle v2 v3 n2 n3: $thr)" \
	awk -v s="$thr" 'BEGIN { split(s, a, " "); exit !(a[1] == 0 && a[3] < a[2] && a[5] < a[4]) }'
