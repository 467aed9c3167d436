# Shell completion (completion/): the generated bash script, driven in bash
# the way bash-completion calls it (COMP_WORDS, COMP_CWORD, then COMPREPLY).
. tests/shell/lib.sh

comp=$TMP/cvtbench.bash
if ! sh completion/gen-completion.sh "$CVTBENCH" >"$comp" 2>"$TMP/gen-err"; then
	not_ok "gen-completion.sh runs"; sed 's/^/#   /' "$TMP/gen-err"
fi
check "the generated script is valid bash" bash -n "$comp"
if [ -f "$CVT_BUILD/completion/cvtbench" ]; then
	expect_same "the build's completion is the generator's output" "$comp" "$CVT_BUILD/completion/cvtbench"
fi
mkdir -p "$TMP/scn/ratio-rates" "$TMP/home"
: >"$TMP/scn/ratio-rates/rate-9.scn"
: >"$TMP/scn/mine.scn"

# complete WORD...: the replies for the line whose last word is the cursor's,
# one a line, sorted; in $COMP_DIR when set (outside the checkout, whose
# scenarios/ is on the search path inside it)
complete_words() {
	(cd "${COMP_DIR:-.}" && env HOME="$TMP/home" CVTBENCH_PATH="$TMP/scn" XDG_DATA_DIRS="$TMP/none" \
		PATH="$(dirname "$CVTBENCH"):$PATH" bash -c '
		. "$1"; shift
		COMP_WORDS=("$@"); COMP_CWORD=$((${#COMP_WORDS[@]} - 1))
		COMP_LINE="$*"; COMP_POINT=${#COMP_LINE}
		_cvtbench
		printf "%s\n" "${COMPREPLY[@]}" | LC_ALL=C sort' sh "$comp" "$@")
}
# expect_comp NAME "REPLY REPLY ..." WORD...: exactly these replies
expect_comp() {
	_name=$1 _want=$2; shift 2
	_got=$(complete_words "$@" | tr '\n' ' ' | sed 's/ $//')
	if [ "$_got" = "$_want" ]; then ok "$_name"; else not_ok "$_name: got '$_got', want '$_want'"; fi
}
# expect_has NAME REPLY WORD...: REPLY among the replies
expect_has() {
	_name=$1 _want=$2; shift 2
	if complete_words "$@" | grep -qxF -- "$_want"; then ok "$_name"; else
		not_ok "$_name: no '$_want' in: $(complete_words "$@" | tr '\n' ' ')"; fi
}

expect_comp "run --set r<Tab>: every parameter starting with r, NAME=" \
	"r_cam= r_roller0= r_shoe= ramp_travel= rate= ratio0= ratio_law= ratio_max= ratio_min= rho= rough_amp= rough_clip= rtol= rw=" cvtbench run --set r
expect_comp "plot --channel tw<Tab>: twist, twist_rate" "twist twist_rate" cvtbench plot --channel tw
expect_comp "spectrum --channel tw<Tab>: twist, twist_rate" "twist twist_rate" cvtbench spectrum --channel tw
expect_comp "a channel list completes its last item" "v_kmh,twist v_kmh,twist_rate" cvtbench plot --channel v_kmh,tw
expect_comp "run --chart takes channels too" "torque torque_e torque_load torque_p" cvtbench run --chart torq
expect_comp "word values after NAME= (bash splits at =)" "paper" cvtbench run --set eta_mode = p
expect_comp "word values after NAME= (one word)" "paper" cvtbench run --set eta_mode=p
expect_comp "every word after NAME=" "irregular rough smooth" cvtbench sweep --vary load = ""
expect_comp "a --vary word list completes its last word" "smooth,rough" cvtbench sweep --vary load=smooth,r
expect_comp "a real parameter has no value words" "" cvtbench run --set rate=
expect_comp "subcommands" "scenarios spectrum sweep" cvtbench s
expect_comp "options of a subcommand" "--set --size --strict --summary" cvtbench run --s
expect_comp "literal words of an option" "hann none" cvtbench spectrum --window ""
expect_comp "metrics" "peak_torque peak_twist" cvtbench sweep --metric peak_t
expect_comp "a metric list" "steps,t_peak_torque steps,t_peak_twist" cvtbench sweep --metric steps,t_pe
expect_comp "a value that has no words: nothing" "" cvtbench sweep --jobs ""
COMP_DIR=$TMP
expect_comp "a flag's next word is an argument again" "ratio-rates/rate-9.scn" cvtbench run --summary ratio
expect_comp "scenario names come from the search path at completion time" "ratio-rates/rate-9.scn" cvtbench run ratio
COMP_DIR=
expect_has "... for check too" "mine.scn" cvtbench check m
expect_comp "params takes no scenario" "" cvtbench params m
expect_has "--csv FILE completes files" "tests" cvtbench run --csv test
expect_has "--opt=VALUE form" "twist_rate" cvtbench plot --channel=twist_
expect_has "the sweep's --merge takes files" "tests" cvtbench sweep --merge test
expect_comp "global options" "--help --version" cvtbench --
check "complete -F _cvtbench cvtbench is registered" \
	bash -c ". '$comp'; complete -p cvtbench | grep -q '_cvtbench cvtbench'"

# The same in a real interactive bash under tmux: readline's own word breaks
# at "=" and ":" (the probes above fake COMP_WORDS)
if command -v tmux >/dev/null 2>&1; then
	cat >"$TMP/rc" <<RC
PS1='$ '
PATH="$(dirname "$CVTBENCH"):\$PATH"
export CVTBENCH_PATH="$TMP/scn" XDG_DATA_DIRS="$TMP/none"
. "$comp"
RC
	sock=$TMP/tmux.sock
	tmux -S "$sock" new-session -d -s c -x 150 -y 20 \
		"cd '$TMP' && env -i HOME='$TMP/home' TERM=xterm bash --rcfile '$TMP/rc' --noprofile -i"
	# screen_has TEXT: waits (up to ~20 s) until the pane shows TEXT
	screen_has() {
		_k=0
		while [ $_k -lt 200 ]; do
			tmux -S "$sock" capture-pane -t c -p >"$TMP/screen"
			grep -qF -- "$1" "$TMP/screen" && return 0
			sleep 0.1
			_k=$((_k + 1))
		done
		return 1
	}
	screen_has '$' || not_ok "readline: bash did not start under tmux"
	# each line: type it, Tab, then comment it out and run it, so the
	# screen keeps what completion made of it (keys queue in order)
	for line in 'cvtbench run --set eta_mode=p' 'cvtbench plot --channel v_kmh,twist_r' \
		'cvtbench sweep --vary load=smooth,ir' 'cvtbench run --set=load=ro' 'cvtbench run ratio-rates/r'; do
		tmux -S "$sock" send-keys -t c "$line" Tab C-a '# ' Enter
	done
	tmux -S "$sock" send-keys -t c 'echo done-''probing' Enter
	screen_has 'done-probing'
	tmux -S "$sock" kill-server
	expect_text "readline: --set eta_mode=p<Tab>" "$TMP/screen" '$ # cvtbench run --set eta_mode=paper'
	expect_text "readline: a channel list item" "$TMP/screen" '$ # cvtbench plot --channel v_kmh,twist_rate'
	expect_text "readline: a word list item after NAME=" "$TMP/screen" '$ # cvtbench sweep --vary load=smooth,irregular'
	expect_text "readline: --set=NAME=word" "$TMP/screen" '$ # cvtbench run --set=load=rough'
	expect_text "readline: a scenario name" "$TMP/screen" '$ # cvtbench run ratio-rates/rate-9.scn'
else
	ok "# skip: no tmux for the interactive probes"
fi
