# The limiter and the speed governor in the workbench's event log (issue
# 23): their components' modes in words (mode_text), logged where a step
# ends at their located corners, headless (virtual time). Each time is
# checked against the crossing of its threshold in a 0.1 ms CSV of the same
# run to the log's printed 1 ms.
. tests/shell/lib.sh

export LC_ALL=C.UTF-8 XDG_STATE_HOME="$TMP/state" XDG_CONFIG_HOME="$TMP/config"
unset NO_COLOR
scooter=$CVT_TOP/scenarios/vehicles/scooter-125.scn

# the first time CH crosses LEVEL rising in a run's 0.1 ms CSV (linear
# between samples)
crossing() { # SCN CH LEVEL
	"$CVTBENCH" run "$1" --csv - --every 0.0001 --columns "$2" 2>/dev/null | awk -F, -v ch="$2" -v lv="$3" '
		NR == 1 { for (i = 1; i <= NF; i++) if ($i == ch) c = i; next }
		NR > 2 && p < lv && $c >= lv { printf "%.6f\n", pt + (lv - p) / ($c - p) * ($1 - pt); exit }
		{ p = $c; pt = $1 }'
}
# the log's time of the first model event TEXT ("" when none)
logged() { # DUMP TEXT
	grep -F -- "$2" "$1" | grep -F ' model ' | head -1 | sed -n 's/^[^│]*│ *\([0-9][0-9.]*\) s .*/\1/p'
}
# the event's printed time is the crossing rounded to 1 ms (0.1 ms of
# sampling around it)
near() { num "$1" "$2" && awk -v a="$1" -v b="$2" 'BEGIN { d = a - b; exit !(d <= 0.0006 && d >= -0.0006) }'; }
events() { # SCN DUMP
	"$CVTBENCH" tui --headless --no-init "$1" --size 140x45 --frame-step 0.25 --keys '<Wait:13>l' --dump "$2"
}

# ---- the rev limiter: the scooter geared down (final_drive 14) reaches
# its curve's last point, 9500 rpm, at full throttle ----
printf 'include %s\nset final_drive 14\nend 12\n' "$scooter" >"$TMP/limiter.scn"
events "$TMP/limiter.scn" "$TMP/limiter.log"
want=$(crossing "$TMP/limiter.scn" n_p_rpm 9500)
got=$(logged "$TMP/limiter.log" "engine on the rev limiter at 9500 rpm")
check "the limiter cutting in is logged at the 9500 rpm crossing (log $got s, CSV $want s)" near "$got" "$want"
printf 'include %s\n' "$scooter" >"$TMP/plain.scn"
events "$TMP/plain.scn" "$TMP/plain.log"
check "the preset as shipped never reaches its limiter: nothing logged" \
	sh -c "! grep -qF 'rev limiter' '$TMP/plain.log'"

# ---- the speed governor: gov_rpm 7500 with the default droop 0.05 cuts
# in where its ramp leaves fully open, 7125 rpm (doc/MODEL.md "Speed
# governor"); the throttle closed at 10 s takes the engine back below it ----
printf 'include %s\nset gov_rpm 7500\nat 10 set throttle 0\nend 12\n' "$scooter" >"$TMP/gov.scn"
events "$TMP/gov.scn" "$TMP/gov.log"
want=$(crossing "$TMP/gov.scn" n_p_rpm 7125)
got=$(logged "$TMP/gov.log" "speed governor closing the plate at 7125 rpm")
check "the governor cutting in is logged at the 7125 rpm crossing (log $got s, CSV $want s)" near "$got" "$want"
got=$(logged "$TMP/gov.log" "speed governor closing the plate ended at")
check "the governor letting go after the throttle closes is logged after 10 s ($got s)" \
	awk -v t="$got" 'BEGIN { exit !(t != "" && t > 10 && t < 12) }'
check "the ungoverned preset logs no governor" sh -c "! grep -qF 'speed governor' '$TMP/plain.log'"

# ---- the Baja's governor at full throttle: the plate's switch is not
# watched there (doc/MODEL.md "Speed governor"), so its cutting in at
# 3610 rpm (gov_rpm 3800, droop 0.05) is logged; before, that switch's
# degenerate root (g - 1 at g = 1) fired first and hid it ----
printf 'include %s\nend 3\n' "$CVT_TOP/scenarios/vehicles/baja-ch440.scn" >"$TMP/baja.scn"
events "$TMP/baja.scn" "$TMP/baja.log"
want=$(crossing "$TMP/baja.scn" n_p_rpm 3610)
got=$(logged "$TMP/baja.log" "speed governor closing the plate at 3610 rpm")
check "baja: the governor cutting in is logged at the 3610 rpm crossing (log $got s, CSV $want s)" near "$got" "$want"
