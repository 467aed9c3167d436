# Key storm: the headless workbench fed seeded random keys (tui-storm.awk):
# bound keys, named and control keys, raw escape sequences, bytes that are
# not UTF-8, prompt lines with hostile arguments and random bytes, resizes
# between 1x1 and 300x100, short waits. Checks: no crash and no sanitizer
# report (exit 0, nothing on stderr from a sanitizer), no hang (a generous
# timeout, not a speed limit), every key handled, memory flat (private
# resident memory at the <Mark> after a tenth of the keys against the end),
# no NaN or inf in any sample, no temporary file left.
#
#   CVT_STORM_KEYS=N   keys (default 10000; tests/soak-tui.sh runs 100000)
#   CVT_STORM_SEED=S   first seed (default 1); CVT_STORM_RUNS=R seeds in a row
# A failing run leaves its key script in $CVT_BUILD/test-logs/ to replay with
#   LC_ALL=C.UTF-8 cvtbench tui --headless --frame-step 0.002 --dump-every 1 \
#       --script FILE --dump /dev/null
. tests/shell/lib.sh

keys=${CVT_STORM_KEYS:-10000}
seed=${CVT_STORM_SEED:-1}
runs=${CVT_STORM_RUNS:-1}
limit=${CVT_STORM_TIMEOUT:-600}
step=0.002   # virtual seconds per frame: at 1000x a frame is 2 s of simulated time
logs="${CVT_BUILD:-$CVT_TOP/build}/test-logs"
mkdir -p "$logs"

sanitized=no
case "${CVT_BUILD:-}" in *asan*) sanitized=yes ;; esac
if ldd "$CVTBENCH" 2>/dev/null | grep -q 'libasan\|libubsan'; then sanitized=yes; fi
# private memory may grow this much from the mark to the end (kB). ASan
# keeps freed blocks in a quarantine (256 MB by default) to catch late uses:
# capped at 16 MB here, so that a growing heap still shows
if [ "$sanitized" = yes ]; then
	grow=${CVT_STORM_GROW_KB:-131072}
	ASAN_OPTIONS="${ASAN_OPTIONS:+$ASAN_OPTIONS:}quarantine_size_mb=16"
	export ASAN_OPTIONS
else
	grow=${CVT_STORM_GROW_KB:-2048}
fi

params=$("$CVTBENCH" params | awk 'NR > 1 { print $1 }' | tr '\n' ' ')
chans=$("$CVTBENCH" run --set t_end=0.01 --csv - 2>/dev/null | head -1 | tr ',' ' ')
check "storm: the parameter and channel lists are there" test -n "$params" -a -n "$chans"

run_storm() { # SEED KEYS LOCALE
	s=$1 n=$2 loc=$3
	dir="$TMP/storm-$s"
	mkdir -p "$dir/cwd"
	LC_ALL=C awk -v seed="$s" -v n="$n" -v step="$step" -v params="$params" -v chans="$chans" \
		-f tests/shell/tui-storm.awk >"$dir/keys"
	(cd "$dir/cwd" && LC_ALL=$loc XDG_STATE_HOME="$dir/state" XDG_CONFIG_HOME="$dir/config" \
		timeout -k 10 "$limit" "$CVTBENCH" tui --headless --size 100x32 --frame-step "$step" \
		--dump-every 1 --script "$dir/keys" --report "$dir/report" --dump /dev/null \
		>"$dir/out" 2>"$dir/err")
	rc=$?
	name="storm seed $s, $n keys, LC_ALL=$loc"
	bad=0
	if [ "$rc" -eq 124 ] || [ "$rc" -eq 137 ]; then
		not_ok "$name: finished within ${limit}s (timed out)"; bad=1
	elif [ "$rc" -ne 0 ]; then
		not_ok "$name: exit 0 (got $rc)"; sed 's/^/#   /' "$dir/err" | head -20; bad=1
	else
		ok "$name: exit 0"
	fi
	if grep -q 'Sanitizer\|runtime error\|LeakSanitizer' "$dir/err"; then
		not_ok "$name: no sanitizer report"; sed 's/^/#   /' "$dir/err" | head -20; bad=1
	else
		ok "$name: no sanitizer report"
	fi
	get() { sed -n "s/^$1=//p" "$dir/report" 2>/dev/null; }
	total=$(get keys); done_=$(get keys_done)
	if [ -n "$total" ] && [ "$total" = "$done_" ]; then
		ok "$name: every key handled ($done_ tokens, $(get frames) frames)"
	else
		not_ok "$name: every key handled (${done_:-?} of ${total:-?})"; bad=1
	fi
	# private memory (RssAnon): resident memory also counts library code
	# pages, which grow as the storm reaches more of the code
	# less what the ghosts hold at the end (at most three copies of the
	# history by design: a bound, not a leak)
	m=$(get anon_kb_mark); e=$(get anon_kb_end)
	g=$(( $(get ghost_bytes) / 1024 ))
	[ -n "$e" ] && [ "$e" -ge 0 ] && e=$((e - g))
	rss="resident $(get rss_kb_mark) kB at a tenth, $(get rss_kb_end) kB at the end"
	if [ -z "$m" ] || [ "$m" -lt 0 ] || [ -z "$e" ] || [ "$e" -lt 0 ]; then
		ok "$name: memory flat # skip: no /proc/self/status"
	elif [ $((e - m)) -le "$grow" ]; then
		ok "$name: memory flat (private $m kB at a tenth, $e kB at the end besides $g kB of $(get ghosts) ghosts; $rss)"
	else
		not_ok "$name: memory flat (private $m kB at a tenth, $e kB at the end besides $g kB of $(get ghosts) ghosts: more than $grow kB)"; bad=1
	fi
	if [ "$(get nonfinite)" = 0 ]; then
		ok "$name: no NaN or inf in $(get samples) samples"
	else
		not_ok "$name: no NaN or inf ($(get nonfinite) in $(get samples) samples)"; bad=1
	fi
	check "$name: no temporary file left" test "$(ls -a "$dir/cwd" | grep -c '^\..*\.[A-Za-z0-9]\{6\}$')" -eq 0
	if [ "$bad" -ne 0 ]; then
		cp "$dir/keys" "$logs/tui-storm-$s-$n.keys"
		echo "# key script kept in $logs/tui-storm-$s-$n.keys (replay with LC_ALL=$loc)"
	fi
}

# each seed in a UTF-8 locale, and a tenth as many keys in the C locale
# (no braille, other readline defaults)
k=0
while [ "$k" -lt "$runs" ]; do
	run_storm $((seed + k)) "$keys" C.UTF-8
	run_storm $((seed + k + 1000)) $((keys / 10)) C
	k=$((k + 1))
done
