# Shared helpers for shell tests: source it, then call check/ok/not_ok.
# Each check prints "ok - NAME" or "not ok - NAME" (counted by tests/run.sh).
set -u
: "${CVTBENCH:?run through make test}"
TMP=$(mktemp -d "${TMPDIR:-/tmp}/cvtbench-test.XXXXXX")
trap 'rm -rf "$TMP"' EXIT
cd "$CVT_TOP" || exit 1

ok() { echo "ok - $*"; }
not_ok() { echo "not ok - $*"; }

# check NAME COMMAND...: passes when COMMAND exits 0.
check() {
	_lib_name=$1; shift
	if "$@"; then ok "$_lib_name"; else not_ok "$_lib_name"; fi
}

# expect_status NAME STATUS COMMAND...: runs COMMAND, output in $TMP/out, $TMP/err.
expect_status() {
	_lib_name=$1; _lib_want=$2; shift 2
	"$@" >"$TMP/out" 2>"$TMP/err"
	_lib_got=$?
	if [ "$_lib_got" -eq "$_lib_want" ]; then ok "$_lib_name"; else
		not_ok "$_lib_name (exit $_lib_got, expected $_lib_want)"; sed 's/^/#   /' "$TMP/err" | head -5
	fi
}

# has_text FILE TEXT: a line of FILE holds TEXT literally (grep -qF's
# answer). The first 20 lines by the shell's own read, a longer file by
# grep: a process costs ~5 ms of CPU here, and test_cli_run alone asks
# ~340 times, of one-line messages (3.7 -> 2.8 s CPU); dash reads a byte a
# call, so a long file is grep's.
has_text() {
	_lib_n=0
	while IFS= read -r _lib_line || [ -n "$_lib_line" ]; do
		case $_lib_line in *"$2"*) return 0 ;; esac
		_lib_n=$((_lib_n + 1))
		[ "$_lib_n" -lt 20 ] || { grep -qF -- "$2" "$1"; return; }
	done <"$1"
	return 1
}

# expect_text NAME FILE TEXT: FILE contains TEXT literally.
expect_text() {
	if has_text "$2" "$3"; then ok "$1"; else
		not_ok "$1 (no '$3' in $2)"; sed 's/^/#   /' "$2" | head -5
	fi
}

# expect_same NAME FILE1 FILE2: byte-identical, and not both empty (two
# runs that printed nothing agree, and prove nothing).
expect_same() {
	if [ ! -s "$2" ] && [ ! -s "$3" ]; then not_ok "$1 ($2 and $3 are both empty)"
	elif cmp -s "$2" "$3"; then ok "$1"; else not_ok "$1 ($2 and $3 differ)"; diff "$2" "$3" | head -10 | sed 's/^/#   /'; fi
}

# golden NAME FILE: FILE is tests/golden/NAME (CVT_UPDATE_GOLDEN=1 rewrites it).
golden() { # NAME FILE
	if [ "${CVT_UPDATE_GOLDEN:-}" = 1 ]; then
		cp "$2" "tests/golden/$1"
		ok "golden $1 (updated)"
	else
		expect_same "golden $1" "tests/golden/$1" "$2"
	fi
}

# The test's own output, for a failure found inside $(...) (val's).
exec 9>&1

# has_key KEY FILE: a `--summary` output has KEY.
has_key() { grep -q "^$1=" "$2" 2>/dev/null; }

# val KEY FILE: a key's value in a `--summary` output. A key that is not
# there is a failure of its own: an empty value would otherwise pass
# every comparison written as awk's (`"" <= 1e-8` is true).
val() {
	if has_key "$1" "$2"; then
		sed -n "s/^$1=//p" "$2"
	else
		echo "not ok - summary key $1 missing from $2" >&9
	fi
}

# equal A B: A is B, and not empty (two values that are both missing agree,
# and prove nothing).
equal() { [ -n "$1" ] && [ "$1" = "$2" ]; }

# num V...: every V is a finite number written in decimal; an empty value,
# nan or inf is not (awk compares those as text, and "" <= 1e-8 is true).
num() {
	for _lib_v in "$@"; do
		awk -v v="$_lib_v" 'BEGIN { exit !(v ~ /^[ ]*[-+]?([0-9]+[.]?[0-9]*|[.][0-9]+)([eE][-+]?[0-9]+)?[ ]*$/) }' || return 1
	done
}

# nums V... -- COMMAND...: COMMAND's status where every V is a number (num),
# a failure where one is not: for a comparison written as awk's.
nums() {
	while [ $# -gt 0 ] && [ "$1" != -- ]; do num "$1" || return 1; shift; done
	shift; "$@"
}

# rows N FILE: FILE has at least N lines (a check that reads rows reads some).
rows() { [ -f "$2" ] && [ "$(wc -l <"$2")" -ge "$1" ]; }

# rel_close A B REL: A and B are numbers and |A - B| <= REL |B|.
rel_close() {
	num "$1" "$2" && awk -v a="$1" -v b="$2" -v r="$3" 'BEGIN { d = a - b; if (d < 0) d = -d; if (b < 0) b = -b; exit !(d <= r * b) }'
}

# ledger_closes FILE TOL: a --metric/--summary output whose energy_residual
# lies within +-TOL and whose loss_cvt is >= 0 (both there, both numbers).
ledger_closes() {
	_lib_r=$(val energy_residual "$1"); _lib_l=$(val loss_cvt "$1")
	nums "$_lib_r" "$_lib_l" -- awk -v r="$_lib_r" -v l="$_lib_l" -v tol="$2" \
		'BEGIN { exit !(r < tol && r > -tol && l >= 0) }'
}

# trapezoid_product FILE A B: the trapezoid rule's integral over time of
# column A times column B of a CSV; "negative" where a row's product is
# below -1e-9 (a loss that would be a gain), "none" without two rows.
trapezoid_product() {
	awk -F, -v a="$2" -v b="$3" 'NR == 1 { for (k = 1; k <= NF; k++) c[$k] = k; next }
		{ t = $c["t"]; f = $c[a] * $c[b]; if (f < -1e-9) neg++
		  if (NR > 2) s += 0.5 * (f + fp) * (t - tp); tp = t; fp = f }
		END { if (NR < 3 || !(a in c) || !(b in c)) print "none"; else if (neg) print "negative"; else printf "%.12g", s }' "$1"
}

# within V LO HI: V is a number in [LO, HI] (nan and empty are not).
within() { awk -v v="$1" -v lo="$2" -v hi="$3" 'BEGIN { exit !(v + 0 == v && v >= lo && v <= hi) }'; }

# reach NAME X FILE: the first time column NAME of a CSV reaches X,
# interpolated between rows (nan: never).
reach() {
	awk -F, -v name="$1" -v x="$2" 'NR == 1 { for (k = 1; k <= NF; k++) if ($k == name) c = k; next }
		$c >= x && NR > 2 { printf "%.6f\n", pt + (x - pv) / ($c - pv) * ($1 - pt); found = 1; exit }
		{ pt = $1; pv = $c } END { if (!found) print "nan" }' "$3"
}

# preset_case FILE PRESET LINES: a scenario FILE that includes a shipped
# preset (scenarios/vehicles/PRESET.scn) and adds LINES (printf's %b: \n
# between them).
preset_case() {
	printf 'include %s/scenarios/vehicles/%s.scn\n%b' "$CVT_TOP" "$2" "$3" >"$1"
}

# summary_or_fail NAME SCN OUT: `run SCN --summary=all` into OUT; a run
# that fails is a failure named NAME, with its stderr.
summary_or_fail() {
	if $CVTBENCH run "$2" --summary=all >"$3" 2>"$3.err"; then
		return 0
	fi
	not_ok "$1 runs"
	sed 's/^/#   /' "$3.err" | head -3
	return 1
}
