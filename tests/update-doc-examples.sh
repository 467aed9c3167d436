#!/bin/sh
# Rewrites the example outputs in README.md and man/cvtbench.1 from the
# current build after an intended change of the numbers (test_docs checks
# them). Usage: tests/update-doc-examples.sh [BUILD]
set -eu
bin=${1:-build}/cvtbench
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
replace_block() { # FILE COMMAND OUTPUT: the indented block after "    $ COMMAND"
	awk -v cmd="    \$ $2" -v out="$3" '
		$0 == cmd { print; n = split(out, l, "\n"); for (k = 1; k <= n; k++) print "    " l[k]; skip = 1; next }
		skip && /^$/ { skip = 0 }
		!skip { print }' "$1" >"$tmp/new" && cat "$tmp/new" >"$1"
}
summary=$("$bin" run --summary)
replace_block README.md "cvtbench run --summary" "$summary"
replace_block README.md "cvtbench run --csv - --every 5 | cut -d, -f1,2,5,6,11,13,15,17" \
	"$("$bin" run --csv - --every 5 | cut -d, -f1,2,5,6,11,13,15,17)"
resid=$(echo "$summary" | sed -n 's/^energy_residual=//p' | awk '{ printf "%.0e", $1 }')
sed -i "s/closes to [0-9.e+-]* (the first/closes to $resid (the first/" README.md
peak=$(echo "$summary" | sed -n 's/^peak_torque=//p')
sed -i "s/^peak_torque=[0-9.]*$/peak_torque=$peak/" man/cvtbench.1
row=$("$bin" sweep --vary ct=5 --vary rate=0.06 --metric peak_twist --set t_end=6 --jobs 1 | tail -1)
row2=$("$bin" sweep --vary ct=5 --vary rate=0.07 --metric peak_twist --set t_end=6 --jobs 1 | tail -1)
sed -i "s/^5,0\.06,[0-9.]*,$/$row/; s/^5,0\.07,[0-9.]*,$/$row2/" README.md man/cvtbench.1
echo "updated README.md and man/cvtbench.1 from $bin"
