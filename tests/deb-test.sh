#!/bin/sh
# The .deb round trip (make deb-test, which CI runs, and make test's
# tests/shell/test_install_deb.sh, on a package built from the suite's
# objects): checks the package's name and that the build wrote nothing
# beside the source folder, extracts the package with dpkg -x into a
# temporary root and runs the extracted binary, with the search path
# pointed at the extracted share folder, on an installed scenario. Prints "ok - ..." / "not ok - ...";
# exits 1 when any check fails.
#   tests/deb-test.sh PACKAGE.deb [SOURCE-TREE-BINARY]
set -u
deb=${1:?usage: deb-test.sh PACKAGE.deb [BIN]}
ref=${2:-}
root=$(mktemp -d "${TMPDIR:-/tmp}/cvtbench-deb.XXXXXX")
trap 'rm -rf "$root"' EXIT
failed=0
ok() { echo "ok - $*"; }
not_ok() { echo "not ok - $*"; failed=1; }
check() { _n=$1; shift; if "$@"; then ok "$_n"; else not_ok "$_n"; fi; }

arch=$(dpkg --print-architecture)
version=$(cat VERSION)
check "the .deb is named cvtbench_VERSION_ARCH.deb" \
	test "$(basename "$deb")" = "cvtbench_${version}_$arch.deb"
check "make deb wrote nothing beside the source folder" test ! -e "../cvtbench_${version}_$arch.changes"
check "dpkg -x extracts the package" dpkg -x "$deb" "$root/x"
x=$root/x
bin=$x/usr/bin/cvtbench
mkdir -p "$root/home" "$root/work"
# only the extracted tree: no CVTBENCH_PATH, XDG data from the package
run() { (cd "$root/work" && env -u CVTBENCH_PATH -u XDG_DATA_HOME HOME="$root/home" \
	XDG_DATA_DIRS="$x/usr/share" "$bin" "$@"); }

for f in usr/bin/cvtbench usr/share/man/man1/cvtbench.1.gz usr/share/man/man5/cvtbench-scenario.5.gz \
	usr/share/bash-completion/completions/cvtbench usr/share/doc/cvtbench/copyright \
	usr/share/doc/cvtbench/changelog.gz usr/share/cvtbench/scenarios/default.scn \
	usr/share/cvtbench/scenarios/ratio-rates/rate-0.25.scn; do
	check "the package holds /$f" test -f "$x/$f"
done
check "the package holds README.md as documentation" \
	sh -c "ls '$x/usr/share/doc/cvtbench/' | grep -q '^README.md'"
check "every shipped scenario is installed" \
	test "$(find "$x/usr/share/cvtbench/scenarios" -name '*.scn' | wc -l)" = "$(find scenarios -name '*.scn' | wc -l)"
check "the extracted binary runs" sh -c "'$bin' --version >/dev/null"
run scenarios --path >"$root/path"
check "the search path has the extracted share folder" grep -q "^$x/usr/share/cvtbench/scenarios	XDG_DATA_DIRS" "$root/path"
check "the compiled-in prefix folder is /usr/share/cvtbench/scenarios" \
	sh -c "tail -n 1 '$root/path' | grep -q '^/usr/share/cvtbench/scenarios'"
run scenarios --names >"$root/names"
check "cvtbench scenarios lists the installed scenarios" grep -qx "ratio-rates/rate-0.25.scn" "$root/names"
run run ratio-rates/rate-0.25.scn --summary >"$root/summary" 2>"$root/err"
check "an installed scenario runs by name from another folder" grep -q '^final_speed_kmh=' "$root/summary"
sed 's/^/#   /' "$root/err" | head -3
if [ -n "$ref" ] && [ -x "$ref" ]; then
	"$ref" run scenarios/ratio-rates/rate-0.25.scn --summary >"$root/ref-summary"
	check "... with the summary of the source tree's build" cmp -s "$root/summary" "$root/ref-summary"
fi
printf 'include loads/rough.scn\nset ct 15\nend 3\n' >"$root/work/mine.scn"
run run mine.scn --summary >"$root/mine" 2>"$root/err"
check "include NAME finds the installed scenario" grep -q '^final_speed_kmh=' "$root/mine"
check "the installed completion is valid bash" bash -n "$x/usr/share/bash-completion/completions/cvtbench"
got=$(PATH="$x/usr/bin:$PATH" bash -c '. "$1"; COMP_WORDS=(cvtbench run --set rat); COMP_CWORD=3; _cvtbench; echo "${COMPREPLY[*]}"' sh \
	"$x/usr/share/bash-completion/completions/cvtbench")
check "the installed completion completes (--set rat: $got)" test "$got" = "rate= ratio0= ratio_min= ratio_max= ratio_law="
dpkg-deb -f "$deb" Depends >"$root/depends"
# every shared library the binary needs (ncurses, readline, FFTW and
# SUNDIALS are linked from their static archives) comes from a package the
# .deb depends on
deps_cover_needed() {
	objdump -p "$x/usr/bin/cvtbench" | awk '$1 == "NEEDED" { print $2 }' >"$root/needed"
	test -s "$root/needed" || return 1
	# merged /usr: dpkg knows a library under one of its names ("LIB PATH"
	# lines), all asked in one dpkg -S (each call reads dpkg's whole file
	# list, 0.2 s of CPU: one a name was 3.7 s)
	while read -r lib; do
		path=$(ldconfig -p | awk -v l="$lib" '$1 == l { print $NF; exit }')
		[ -n "$path" ] || { echo "#   $lib not in ldconfig's cache"; return 1; }
		for f in "$path" "$(readlink -f "$path")" "/usr$path" "${path#/usr}"; do echo "$lib $f"; done
	done <"$root/needed" >"$root/names"
	# shellcheck disable=SC2046 # one argument a path (no blanks in them)
	dpkg -S $(cut -d' ' -f2 "$root/names" | sort -u) >"$root/owners" 2>/dev/null
	# "PKG[:ARCH]: PATH" lines; a library's package is the first of its names'
	awk 'FILENAME == ARGV[1] { i = index($0, ": "); if (i) { p = substr($0, 1, i - 1); sub(/:.*/, "", p); own[substr($0, i + 2)] = p }; next }
		!($1 in pkg) { pkg[$1] = ""; order[++n] = $1 }
		pkg[$1] == "" && ($2 in own) { pkg[$1] = own[$2] }
		END { for (k = 1; k <= n; k++) print order[k], pkg[order[k]] }' "$root/owners" "$root/names" >"$root/pkgs"
	while read -r lib pkg; do
		[ -n "$pkg" ] && grep -q "$pkg" "$root/depends" || { echo "#   $lib ($pkg) not in Depends"; return 1; }
	done <"$root/pkgs"
}
check "the package depends on every shared library the binary needs" deps_cover_needed
exit $failed
