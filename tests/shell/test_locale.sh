# Numbers in and out are C-locale whatever the user's locale (issue 13,
# item 6). Under a decimal-comma locale (de_DE.UTF-8: built with localedef
# into a private LOCPATH when the machine has none) the workbench and every
# command read "0.7" and write "0.05625", refuse "7,5", and give the same
# bytes as under C.UTF-8; only the character type follows the locale (UTF-8,
# braille).
. tests/shell/lib.sh

export XDG_STATE_HOME="$TMP/state" XDG_CONFIG_HOME="$TMP/config"

comma_locale() { # prints a UTF-8 locale whose decimal point is ',' (LOCPATH set if built)
	for l in $(locale -a 2>/dev/null); do
		case $l in *.utf8 | *.UTF-8) ;; *) continue ;; esac
		if [ "$(LC_ALL=$l locale decimal_point 2>/dev/null)" = "," ]; then
			echo "$l"
			return 0
		fi
	done
	command -v localedef >/dev/null 2>&1 || return 1
	mkdir -p "$TMP/loc"
	localedef -i de_DE -f UTF-8 "$TMP/loc/de_DE.UTF-8" >/dev/null 2>&1
	[ "$(LOCPATH="$TMP/loc" LC_ALL=de_DE.UTF-8 locale decimal_point 2>/dev/null)" = "," ] || return 1
	echo "LOCPATH=$TMP/loc de_DE.UTF-8"
}

found=$(comma_locale)
if [ -z "$found" ]; then
	ok "decimal-comma locale # skip: none installed and localedef cannot build de_DE.UTF-8"
	exit 0
fi
case $found in
LOCPATH=*) export LOCPATH="${found%% *}"; export LOCPATH="${LOCPATH#LOCPATH=}"; COMMA=${found##* } ;;
*) COMMA=$found ;;
esac
echo "# decimal-comma locale: $COMMA${LOCPATH:+ (LOCPATH=$LOCPATH)}"

# both LOCPATH and the C.UTF-8 fallback: C.UTF-8 is built into glibc
in_comma() { LC_ALL=$COMMA "$@"; }
in_c() { LC_ALL=C.UTF-8 "$@"; }
tui() { "$CVTBENCH" tui --headless --no-init --size 120x32 "$@"; }

# ---- the workbench ----
expect_status "tui --headless plays scenarios/default.scn" 0 in_comma "$CVTBENCH" tui --headless --no-init \
	scenarios/default.scn --keys '<Wait:0.3>' --dump "$TMP/plain.dump"
keys='<Wait:0.3><Up><Up><Down>}}{<Wait:0.2>'
in_comma tui scenarios/default.scn --keys "$keys" --dump "$TMP/keys.comma" 2>"$TMP/err"
in_c tui scenarios/default.scn --keys "$keys" --dump "$TMP/keys.c"
expect_same "Up, Down, { and } give the screen they give under C.UTF-8" "$TMP/keys.comma" "$TMP/keys.c"
check "} and { took effect (kt 320 * 1.1 * 1.1 / 1.1)" grep -q 'kt 352 ' "$TMP/keys.comma"
check "braille charts under the decimal-comma UTF-8 locale" grep -q "$(printf '\342\243')" "$TMP/keys.comma"

in_comma tui --keys ':set ct 7,5<Enter>' --dump "$TMP/comma.dump"
expect_text ":set ct 7,5 is refused" "$TMP/comma.dump" "invalid value '7,5' for ct: not a number"
check ":set ct 7,5 leaves ct alone" grep -q 'ct 5 ' "$TMP/comma.dump"
in_comma tui --keys ':set ct 7.5<Enter><Wait:0.1>' --dump "$TMP/point.dump"
check ":set ct 7.5 is taken" grep -q 'ct 7.5 ' "$TMP/point.dump"

# :csv, :save and a recording: the same bytes as under C.UTF-8
files_keys() { # DIR
	printf '%s' "<Wait:0.3>R}<Wait:0.3>R:csv $1/w.csv<Enter>:save $1/w.scn<Enter>"
}
mkdir -p "$TMP/comma" "$TMP/c"
in_comma tui --record-dir "$TMP/comma" --keys "$(files_keys "$TMP/comma")" --dump /dev/null
in_c tui --record-dir "$TMP/c" --keys "$(files_keys "$TMP/c")" --dump /dev/null
expect_same ":csv writes C numbers" "$TMP/comma/w.csv" "$TMP/c/w.csv"
check ":csv rows have as many fields as the header" \
	awk -F, 'NR == 1 { n = NF } NF != n { bad = 1 } END { exit bad || NR < 2 }' "$TMP/comma/w.csv"
check ":csv has decimal points" grep -q '^0\.01,' "$TMP/comma/w.csv"
rec_comma=$(ls "$TMP/comma"/cvtbench-*.csv 2>/dev/null | head -1)
rec_c=$(ls "$TMP/c"/cvtbench-*.csv 2>/dev/null | head -1)
if [ -n "$rec_comma" ] && [ -n "$rec_c" ]; then
	expect_same "a recording writes C numbers" "$rec_comma" "$rec_c"
else
	not_ok "a recording writes C numbers (no recording in $TMP/comma or $TMP/c)"
fi
expect_same ":save writes C numbers" "$TMP/comma/w.scn" "$TMP/c/w.scn"
expect_status ":save reads back in the C locale (check)" 0 env LC_ALL=C "$CVTBENCH" check "$TMP/comma/w.scn"
expect_status ":save reads back under the decimal-comma locale (run)" 0 in_comma "$CVTBENCH" run "$TMP/comma/w.scn"

# ---- the command line ----
same_out() { # NAME COMMAND...: the same stdout and status in both locales
	_n=$1; shift
	in_comma "$@" >"$TMP/o.comma" 2>"$TMP/e.comma"; _rc1=$?
	in_c "$@" >"$TMP/o.c" 2>"$TMP/e.c"; _rc2=$?
	if [ "$_rc1" -eq "$_rc2" ] && cmp -s "$TMP/o.comma" "$TMP/o.c" && [ -s "$TMP/o.c" ]; then ok "$_n"; else
		not_ok "$_n (exit $_rc1 and $_rc2, or outputs differ)"; diff "$TMP/o.comma" "$TMP/o.c" | head -5 | sed 's/^/#   /'
		sed 's/^/#   /' "$TMP/e.comma" | head -3
	fi
}
same_out "run --csv under the decimal-comma locale" "$CVTBENCH" run scenarios/default.scn --set t_end=1 --csv - --every 0.05 --summary
same_out "sweep under the decimal-comma locale" "$CVTBENCH" sweep --vary ct=5,7.5 --set t_end=0.5
same_out "spectrum under the decimal-comma locale" "$CVTBENCH" spectrum --set t_end=2 --from 0.5
same_out "params under the decimal-comma locale" "$CVTBENCH" params
same_out "geometry under the decimal-comma locale" "$CVTBENCH" geometry
if command -v gnuplot >/dev/null 2>&1; then
	same_out "plot (text) under the decimal-comma locale" "$CVTBENCH" plot --set t_end=1 --channel v_kmh \
		--xrange 0.2:0.8 --size 60x15
	in_comma "$CVTBENCH" plot --set t_end=1 --channel v_kmh --xrange 0.2:0.8 -o "$TMP/comma.svg" 2>/dev/null
	in_c "$CVTBENCH" plot --set t_end=1 --channel v_kmh --xrange 0.2:0.8 -o "$TMP/c.svg"
	expect_same "plot -o FILE.svg under the decimal-comma locale" "$TMP/comma.svg" "$TMP/c.svg"
else
	ok "plot under the decimal-comma locale # skip gnuplot not installed"
fi
expect_status "run --set ct=7,5 is refused" 2 in_comma "$CVTBENCH" run --set ct=7,5
expect_text "run --set ct=7,5 names the value" "$TMP/err" "invalid value '7,5' for ct"
printf 'set ct 7,5\nend 1\n' >"$TMP/comma.scn"
expect_status "a scenario with 7,5 is refused" 2 in_comma "$CVTBENCH" check "$TMP/comma.scn"
