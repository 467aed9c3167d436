
# ---- the functions (completion/cvtbench.bash); the tables are above ----

# The words of the line up to the cursor into _cvtbench_w, with the pieces
# bash splits off at "=" and ":" (COMP_WORDBREAKS) joined back, so
# "--set", "rate", "=", "0.2" reads "--set", "rate=0.2".
_cvtbench_words() {
	_cvtbench_w=()
	local k tok glue=0
	for ((k = 0; k <= COMP_CWORD; k++)); do
		tok=${COMP_WORDS[k]}
		if ((k > 0)) && { [[ $tok == [=:]* ]] || ((glue)); }; then
			_cvtbench_w[${#_cvtbench_w[@]} - 1]+=$tok
		else
			_cvtbench_w+=("$tok")
		fi
		if [[ $tok == *[=:] ]]; then glue=1; else glue=0; fi
	done
}

# _cvtbench_reply CUR CANDIDATE...: the candidates that extend CUR, less the
# part of CUR up to its last "=" or ":" when bash breaks words there
# (readline replaces only what follows).
_cvtbench_reply() {
	local cur=$1 keep="" c breaks=""
	shift
	[[ ${COMP_WORDBREAKS-=:} == *=* ]] && breaks+="="
	[[ ${COMP_WORDBREAKS-=:} == *:* ]] && breaks+=":"
	if [[ -n $breaks && $cur == *["$breaks"]* ]]; then
		keep=${cur%"${cur##*["$breaks"]}"}
	fi
	for c in "$@"; do
		[[ $c == "$cur"* ]] && COMPREPLY+=("${c#"$keep"}")
	done
}

# _cvtbench_list CUR WORDS: completes the last item of a comma list.
_cvtbench_list() {
	local cur=$1 head="" w
	[[ $cur == *,* ]] && head=${cur%,*},
	local -a c=()
	for w in $2; do c+=("$head$w"); done
	_cvtbench_reply "$cur" "${c[@]}"
}

# _cvtbench_value KIND CUR: the value of an option of that kind.
_cvtbench_value() {
	local kind=$1 cur=$2 w name
	case $kind in
	param)
		if [[ $cur == *=* ]]; then
			name=${cur%%=*}
			local words_var=_cvtbench_words_$name
			[[ $name =~ ^[A-Za-z_][A-Za-z0-9_]*$ && -n ${!words_var-} ]] || return 0
			local value=${cur#*=} head=$name=
			[[ $value == *,* ]] && head+=${value%,*},
			local -a c=()
			for w in ${!words_var}; do c+=("$head$w"); done
			_cvtbench_reply "$cur" "${c[@]}"
		else
			local -a c=()
			for w in $_cvtbench_params; do c+=("$w="); done
			_cvtbench_reply "$cur" "${c[@]}"
			compopt -o nospace 2>/dev/null
		fi
		;;
	channel) _cvtbench_list "$cur" "$_cvtbench_channels" ;;
	metric) _cvtbench_list "$cur" "$_cvtbench_metrics" ;;
	words:*) _cvtbench_reply "$cur" ${kind#words:} ;;
	file)
		compopt -o filenames 2>/dev/null
		mapfile -t -O "${#COMPREPLY[@]}" COMPREPLY < <(compgen -f -- "$cur")
		;;
	dir)
		compopt -o filenames 2>/dev/null
		mapfile -t -O "${#COMPREPLY[@]}" COMPREPLY < <(compgen -d -- "$cur")
		;;
	esac
	return 0
}

_cvtbench() {
	COMPREPLY=()
	local -a _cvtbench_w
	_cvtbench_words
	local n=${#_cvtbench_w[@]}
	local cur=${_cvtbench_w[n - 1]} bin=${_cvtbench_w[0]} sub="" k
	command -v -- "$bin" >/dev/null 2>&1 || bin=cvtbench
	for ((k = 1; k < n - 1; k++)); do
		case ${_cvtbench_w[k]} in -*) ;; *) sub=${_cvtbench_w[k]}; break ;; esac
	done
	if [[ -z $sub ]]; then
		_cvtbench_reply "$cur" $_cvtbench_subcommands --help --version
		return 0
	fi
	[[ " $_cvtbench_subcommands " == *" $sub "* ]] || return 0
	local prev=${_cvtbench_w[n - 2]} kind
	kind=$(_cvtbench_kind_"$sub" "$prev")
	if ((n - 2 > k)) && [[ $prev == -* && $kind != flag ]]; then
		_cvtbench_value "$kind" "$cur"
	elif [[ $cur == --*=* ]]; then
		kind=$(_cvtbench_kind_"$sub" "${cur%%=*}")
		[[ $kind == flag ]] && return 0
		local opt=${cur%%=*}=
		_cvtbench_value "$kind" "${cur#*=}"
		# the option stays in front of what readline does not replace
		if [[ ${COMP_WORDBREAKS-=} != *=* ]]; then
			for k in "${!COMPREPLY[@]}"; do COMPREPLY[k]=$opt${COMPREPLY[k]}; done
		fi
	elif [[ $cur == -* ]]; then
		local opts_var=_cvtbench_opts_$sub
		_cvtbench_reply "$cur" ${!opts_var}
	else
		local takes_var=_cvtbench_scenarios_$sub
		((${!takes_var-0})) || return 0
		_cvtbench_reply "$cur" $("$bin" scenarios --names 2>/dev/null)
		compopt -o filenames 2>/dev/null
		mapfile -t -O "${#COMPREPLY[@]}" COMPREPLY < <(compgen -f -- "$cur")
	fi
	return 0
}
complete -F _cvtbench cvtbench
