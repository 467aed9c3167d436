# Issue 22, item 3's last part: the belt slipping on the primary with the
# shoe clutch behind it, belt_slip on (doc/MODEL.md "Belt slip and primary
# engagement"), on the 125 cc scooter with a weak clamp (mu_belt 0.1): the
# belt grips while the shoes take up, slips where the torque it carries
# reaches its capacity, and slips on with the shoes slipping too; the
# ledger closes, loss_belt_slip is the integral of T_belt x
# belt_slip_speed, the engine runs away from the gripping belt's speeds,
# and the workbench logs the belt's modes. Bad combinations are refused.
. tests/shell/lib.sh

B=$CVTBENCH
SC=$CVT_TOP/scenarios/vehicles/scooter-125.scn
# J_f the primary side alone: the preset lumps the secondary's ~0.002 at
# mid ratio (0.001 on J_f) into its 0.005
printf 'include %s\nset belt_slip on\nset Jf 0.004\nset J_secondary 0.002\nset mu_belt 0.1\nend 3\n' "$SC" >"$TMP/weak.scn"
printf 'include %s\nset belt_slip on\nset Jf 0.004\nset J_secondary 0.002\nend 3\n' "$SC" >"$TMP/grip.scn"

# rel_close A B REL: |A - B| <= REL |B|

expect_status "belt_slip on with clutch shoe: the weak clamp's launch runs" 0 \
	$B run "$TMP/weak.scn" --csv "$TMP/w.csv" --every 0.0001 \
	--metric loss_belt_slip,energy_residual,engage_rpm,t_lockup
cp "$TMP/out" "$TMP/keys"
head -1 "$TMP/w.csv" | tr ',' '\n' >"$TMP/cols"
for ch in belt_slip belt_slip_speed T_belt T_belt_cap n_secondary_rpm T_clutch T_clutch_cap clutch_state n_bell_rpm; do
	check "... its CSV has $ch" grep -qx "$ch" "$TMP/cols"
done

check "the ledger closes with both slipping: energy_residual $(val energy_residual "$TMP/keys") <= 1e-8" \
	nums "$(val energy_residual "$TMP/keys")" -- awk -v r="$(val energy_residual "$TMP/keys")" 'BEGIN { exit !(r <= 1e-8) }'

# the rows: the first grip -> slip, the margin T_belt_cap - T_belt of the
# last two gripping rows before it extrapolated to zero (the slip's event
# lies between those rows and the first slipping one); rows with both
# slipping, each at its capacity
awk -F, 'NR == 1 { for (k = 1; k <= NF; k++) c[$k] = k; next }
	{ s = $c["belt_slip"]; g = $c["T_belt_cap"] - $c["T_belt"] }
	s == 2 && !slip { if (g <= 0) neg++; t1 = t2; g1 = g2; t2 = $c["t"]; g2 = g }
	s == 1 && ls == 2 && !slip { slip = $c["t"]; zero = t2 + g2 * (t2 - t1) / (g1 - g2) }
	s == 1 && $c["clutch_state"] == 1 { both++
		d = $c["T_belt"] - $c["T_belt_cap"]; if (d < 0) d = -d; if (d > 1e-9 * (1 + $c["T_belt_cap"])) off++
		d = $c["T_clutch"] - $c["T_clutch_cap"]; if (d < 0) d = -d; if (d > 1e-9 * (1 + $c["T_clutch_cap"])) off++ }
	{ ls = s }
	END { printf "%s %.9f %.9f %d %d %d\n", slip ? slip : "none", t2, zero, neg + 0, both + 0, off + 0 }' \
	"$TMP/w.csv" >"$TMP/slip"
read -r slip last zero neg both off <"$TMP/slip"
check "the belt grips, then slips at $slip s" awk -v t="$slip" 'BEGIN { exit !(t != "none" && t > 0.1 && t < 1) }'
check "... with the margin T_belt_cap - T_belt > 0 at every gripping row before ($neg not)" test "$neg" -eq 0
check "... and its zero, extrapolated from the last gripping rows ($zero s), between the last gripping row ($last s) and the first slipping one" \
	awk -v z="$zero" -v a="$last" -v b="$slip" 'BEGIN { exit !(z >= a - 1e-9 && z <= b + 1e-9) }'
check "$both rows with both the belt and the shoes slipping" test "$both" -gt 1000
check "... each carrying its capacity (T_belt = T_belt_cap, T_clutch = T_clutch_cap; $off not)" test "$off" -eq 0

# loss_belt_slip against the trapezoid rule over the 0.1 ms rows of
# T_belt x belt_slip_speed
trap=$(trapezoid_product "$TMP/w.csv" T_belt belt_slip_speed)
check "loss_belt_slip $(val loss_belt_slip "$TMP/keys") J = trapezoid of T_belt belt_slip_speed, $trap J, within 1e-6" \
	rel_close "$(val loss_belt_slip "$TMP/keys")" "$trap" 1e-6
check "... and it is a real loss (> 1000 J)" awk -v l="$(val loss_belt_slip "$TMP/keys")" 'BEGIN { exit !(l > 1000) }'

# the engine against the gripping belt's (mu_belt 0.4: never slips)
$B run "$TMP/grip.scn" --csv "$TMP/g.csv" --every 0.001 --metric loss_belt_slip >"$TMP/gkeys"
check "the default clamp never slips: loss_belt_slip 0" test "$(cat "$TMP/gkeys")" = "loss_belt_slip=0"
nmax() { awk -F, 'NR == 1 { for (k = 1; k <= NF; k++) c[$k] = k; next } $c["n_p_rpm"] > m { m = $c["n_p_rpm"] } END { printf "%.0f", m }' "$1"; }
nw=$(nmax "$TMP/w.csv")
ng=$(nmax "$TMP/g.csv")
check "the slipping belt lets the engine over-rev: $nw rpm against $ng rpm gripping" test "$nw" -gt $((ng + 500))

# belt_slip off is the default, bit for bit
$B run "$SC" --set t_end=4 --csv "$TMP/d.csv" --every 0.01 --summary=all >"$TMP/d.sum"
$B run "$SC" --set t_end=4 --set belt_slip=off --csv "$TMP/o.csv" --every 0.01 --summary=all >"$TMP/o.sum"
expect_same "belt_slip off is the default: the same CSV" "$TMP/d.csv" "$TMP/o.csv"
expect_same "... and the same summary" "$TMP/d.sum" "$TMP/o.sum"

# the workbench logs the belt's slip where the CSV's rows change
export LC_ALL=C.UTF-8 XDG_STATE_HOME="$TMP/state" XDG_CONFIG_HOME="$TMP/config"
"$B" tui --headless --no-init "$TMP/weak.scn" --size 140x45 --frame-step 0.25 --keys '<Wait:4>l' --dump "$TMP/tui.log" >/dev/null 2>&1
got=$(grep -F -- "belt slipping" "$TMP/tui.log" | grep -F ' model ' | head -1 | sed -n 's/^[^│]*│ *\([0-9][0-9.]*\) s .*/\1/p')
check "the event log shows the belt slipping at $got s (CSV $slip s)" \
	awk -v a="$got" -v b="$slip" 'BEGIN { d = a - b; exit !(a != "" && d <= 0.0006 && d >= -0.0006) }'

# ... and its panel shows both couplings' states, the belt's use at 1
"$B" tui --headless --no-init "$TMP/weak.scn" --size 140x45 --frame-step 0.25 --keys '<Wait:2>' --dump "$TMP/panel.txt" >/dev/null 2>&1
expect_text "the panel at 2 s: the shoes and the belt slipping, the belt at its capacity" "$TMP/panel.txt" "clutch slipping  belt slipping  use 1.00"

# refused: belt_slip on needs the shoe clutch and the forces law
expect_status "belt_slip on with clutch primary is refused" 2 $B run "$SC" --set clutch=primary --set belt_slip=on
expect_text "... the belt already slips there" "$TMP/err" "belt_slip = on needs clutch = shoe: with clutch = primary the belt already slips on the primary"
expect_status "belt_slip on without a clutch is refused" 2 $B run "$SC" --set clutch=off --set start=rolling --set belt_slip=on
expect_text "... it needs the shoes" "$TMP/err" "belt_slip = on needs clutch = shoe"
expect_status "belt_slip on in the schedule law is refused" 2 $B run scenarios/default.scn --set clutch=shoe --set belt_slip=on
expect_text "... it needs the forces law" "$TMP/err" "belt_slip = on needs ratio_law = forces"
expect_status "belt_slip maybe is refused" 2 $B run "$SC" --set belt_slip=maybe
