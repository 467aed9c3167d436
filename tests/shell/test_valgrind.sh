# Memory (issue 6): valgrind --leak-check=full on the command-line paths --
# run (summary), run --csv FILE, run from a scenario, a CSV write failure,
# refused input, sweep (two worker processes), spectrum, check on a bad file:
# no memory error and no byte definitely lost (both count as valgrind errors
# here: exit status 99, the report in the log). Skipped when valgrind is
# missing (CI installs it) or $CVTBENCH is a sanitizer build (its path
# holds "asan", as build-asan, or it links a sanitizer runtime: ASan and
# valgrind do not mix).
. tests/shell/lib.sh
# no inlined frames in the reports' stacks: a seventh of each run's CPU,
# most of it start-up (the errors and leaks found are the same)
VG_FAST=--read-inline-info=no
# memcheck replaces malloc in a shared libc: the program linked shared
CVTBENCH=${CVTBENCH_SHARED:-$CVTBENCH}

sanitized=0
case "$CVTBENCH" in *asan*) sanitized=1 ;; esac
ldd "$CVTBENCH" 2>/dev/null | grep -Eq 'lib(a|ub|t)san' && sanitized=1
if [ "$sanitized" -eq 1 ]; then
	ok "valgrind # skip sanitizer build"
	exit 0
fi
if ! command -v valgrind >/dev/null 2>&1; then
	ok "valgrind # skip valgrind not installed"
	exit 0
fi

# vg NAME STATUS ARGS...: runs cvtbench under valgrind in the background,
# expecting STATUS; vg_report waits for every vg and prints the results.
# Two at a time (valgrind is slow to start; the machine has two cores).
nvg=0
vg() {
	nvg=$((nvg + 1))
	echo "$1" >"$TMP/vg$nvg.name"
	echo "$2" >"$TMP/vg$nvg.want"
	shift 2
	( valgrind -q --error-exitcode=99 --leak-check=full --errors-for-leak-kinds=definite $VG_FAST \
		--log-file="$TMP/vg$nvg.log" $CVTBENCH "$@" >"$TMP/vg$nvg.out" 2>"$TMP/vg$nvg.err"
	  echo $? >"$TMP/vg$nvg.rc" ) &
	if [ $((nvg % 2)) -eq 0 ]; then wait; fi
}
vg_report() {
	wait
	k=1
	while [ $k -le $nvg ]; do
		name=$(cat "$TMP/vg$k.name")
		want=$(cat "$TMP/vg$k.want")
		got=$(cat "$TMP/vg$k.rc")
		if [ "$got" -eq "$want" ] && [ ! -s "$TMP/vg$k.log" ]; then
			ok "valgrind: $name"
		else
			not_ok "valgrind: $name (exit $got, expected $want)"
			sed 's/^/#   /' "$TMP/vg$k.log" "$TMP/vg$k.err" | head -30
		fi
		k=$((k + 1))
	done
}

printf 'set load rough\nat 0.5 set rate 0.2\nat 1 decelerate\n' >"$TMP/ok.scn"
printf 'set bogus 3\nfrobnicate\nat x ratio 0.5\nat 1 set kt -1\ninclude missing.scn\n' >"$TMP/bad.scn"

vg "run --summary" 0 run --set t_end=1.5
vg "run --csv FILE" 0 run --set t_end=1.5 --csv "$TMP/run.csv"
vg "run SCENARIO --csv FILE --summary" 0 run "$TMP/ok.scn" --set t_end=1 --csv "$TMP/scn.csv" --summary
vg "run --chart" 0 run --set t_end=1 --chart torque,twist --size 60x10
vg "run --csv /dev/full (write failure)" 1 run --set t_end=1 --csv /dev/full
vg "run with a refused parameter" 2 run --set kt=-1
vg "run with a bad scenario" 2 run "$TMP/bad.scn"
vg "sweep, two workers" 0 sweep --vary rate=0.1,0.2,0.3 --set t_end=1 --jobs 2
vg "spectrum" 0 spectrum --set t_end=1
vg "check on a bad file" 2 check "$TMP/bad.scn"
vg_report
check "valgrind runs wrote their CSV" test -s "$TMP/run.csv" -a -s "$TMP/scn.csv"
