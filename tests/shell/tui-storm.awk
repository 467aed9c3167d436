# Writes a key script (tui.h notation) of about `n` random keys for the
# headless workbench, from `seed`: bound keys, named and control keys, raw
# escape sequences, bytes that are not UTF-8, prompt lines built from the
# command language with hostile arguments and random bytes, resizes between
# 1x1 and 300x100, short waits, and one <Mark> after a tenth of the keys.
#
#   LC_ALL=C awk -v seed=S -v n=N -v step=DT -v params="kt ct ..." -v chans="t v_kmh ..." \
#       -f tests/shell/tui-storm.awk >KEYS
#
# Run with LC_ALL=C so that printf "%c" writes single bytes. The script never
# writes '/' into a prompt line (file names stay in the working folder) and
# never binds or types `quit`; q is rebound first, so the whole script runs.
BEGIN {
	srand(seed)
	np = split(params, P, " ")
	nc = split(chans, C, " ")
	nb = split("a d h 1 2 3 [ ] { } n r c s b R ? > > <lt> <Space> <Up> <Down> q y Y :", B, " ")
	nn = split("<Up> <Down> <Left> <Right> <Enter> <Tab> <Esc> <Backspace> <Home> <End> " \
		"<PageUp> <PageDown> <Insert> <Delete> <F1> <F2> <F3> <F4> <F5> <F6> <F7> <F8> " \
		"<F9> <F10> <F11> <F12> <Space> <Hash> <lt>", N, " ")
	ne = split("<C-a> <C-b> <C-d> <C-e> <C-f> <C-k> <C-u> <C-w> <C-y> <C-t> <Left> <Right> " \
		"<Backspace> <Delete> <Home> <End> <Tab> <Up> <Down> <C-r> <C-g> <C-x>", E, " ")
	nv = split("0 1 -1 =-1 =0 2.5 1e308 -1e308 1e-308 *1e9 /1e9 /0 *0 +inf nan inf abc *1.1 /1.1 " \
		"+1 -1 *2 /2 +0.5 =1e6 0x10 1,5 --1 ** 7e 3..4", V, " ")
	nw = split("smooth rough irregular on off toggle auto fixed next bogus power idle", W, " ")
	# file names for save/csv: quotes, backticks, $( ), ; * and spaces are
	# plain characters; a small set, so the files on disk stay few
	nf = split("plain.scn q\"uote.csv it's.scn `touch_pwned`.scn $(touch_pwned).csv " \
		"a;touch_pwned.csv *.scn -x.csv .. . \\\"sp_ace\\\".csv \\\\back.scn", F, " ")
	nk = split("x X <F5> <C-b> <Insert> Z 9 <PageUp>", K, " ")
	nr = split("set rate *1.1|set ct +1|load rough|layout next|speed *2|speed /2|" \
		"help|scale toggle|braille toggle|step|window 5|chart twist", R, "|")
	keys = 0
	linelen = 0
	emit(":bind q help<Enter>")
	while (keys < n) {
		if (!marked && keys >= n / 10) {
			emit("<Mark>")
			marked = 1
		}
		r = rand()
		if (r < 0.25) bound()
		else if (r < 0.37) emit(N[pick(nn)])
		else if (r < 0.43) control()
		else if (r < 0.48) escseq()
		else if (r < 0.53) highbytes()
		else if (r < 0.81) promptline()
		else if (r < 0.87) resize()
		else if (r < 0.885) { word(rand() < 0.5 ? ":resume" : ":speed " pick(1000)); emit("<Enter>") }
		else waitkey()
	}
	if (!marked)
		emit("<Mark>")
	printf "\n"
}

function pick(m) { return 1 + int(rand() * m) }

# one output token; lines are broken between tokens, never before a '#'
# (a line starting with '#' would be a comment)
function emit(tok) {
	if (linelen > 100 && substr(tok, 1, 1) != "#") {
		printf "\n"
		linelen = 0
	}
	printf "%s", tok
	linelen += length(tok)
	keys++
}

# a raw byte, '<' written as <lt>, CR and LF avoided (line ends are ignored)
function byte(c) {
	if (c == 60) emit("<lt>")
	else if (c == 10 || c == 13 || c == 0) emit("?")
	else emit(sprintf("%c", c))
}

function bound() { emit(B[pick(nb)]) }

function control() {
	c = int(rand() * 33)
	byte(c == 32 ? 127 : (c == 0 ? 1 : c))
}

function escseq() {
	r = pick(8)
	if (r == 1) s = "\033[A"
	else if (r == 2) s = "\033[1;5C"
	else if (r == 3) s = "\033OP"
	else if (r == 4) s = "\033[200~paste\033[201~"
	else if (r == 5) s = "\033[M" sprintf("%c%c%c", 32 + pick(90), 32 + pick(90), 32 + pick(90))
	else if (r == 6) s = "\033]0;title\007"
	else if (r == 7) s = "\033[99;99R"
	else s = "\033\033\033"
	for (i = 1; i <= length(s); i++) {
		ch = substr(s, i, 1)
		if (ch == "<") emit("<lt>")
		else emit(ch)
	}
}

function highbytes() {
	r = pick(10)
	if (r == 1) emit("\303\251")                  # U+00E9
	else if (r == 2) emit("\342\206\222")         # U+2192
	else if (r == 3) emit("\360\237\230\200")     # U+1F600
	else if (r == 4) emit("\300\200")             # overlong NUL
	else if (r == 5) emit("\342\206")             # truncated
	else if (r == 6) emit("\355\240\200")         # surrogate
	else if (r == 7) emit("\364\220\200\200")     # above U+10FFFF
	else if (r == 8) emit("\370\210\200\200\200") # 5-byte form
	else if (r == 9) emit("\357\277\277")         # U+FFFF
	else byte(128 + int(rand() * 128))
}

function resize() {
	r = pick(6)
	if (r == 1) s = "1x1"
	else if (r == 2) s = "300x100"
	else if (r == 3) s = (59 + pick(2)) "x" (19 + pick(2))
	else s = pick(300) "x" pick(100)
	emit("<Resize:" s ">")
	if (rand() < 0.7)
		waitkey()
}

# mostly a few frames of `step` seconds (--frame-step), now and then up to 100
function waitkey() {
	if (rand() < 0.08)
		emit("<Wait:" (step * (10 + pick(90))) ">")
	else
		emit("<Wait:" (step * pick(8)) ">")
}

# random printable text (no '/'), '<' as <lt>
function junk(m,   i, c) {
	for (i = 0; i < m; i++) {
		c = 32 + int(rand() * 95)
		if (c == 47) c = 95
		byte(c)
	}
}

function word(s,   i, ch) {
	for (i = 1; i <= length(s); i++) {
		ch = substr(s, i, 1)
		if (ch == "<") emit("<lt>")
		else emit(ch)
	}
}

function num() {
	if (rand() < 0.6) return V[pick(nv)]
	return sprintf("%.3g", (rand() - 0.3) * 10 ^ (pick(9) - 4))
}

function command(r) {
	r = pick(24)
	if (r <= 5) return "set " P[pick(np)] " " num()
	if (r == 6) return (rand() < 0.5 ? "accelerate" : rand() < 0.5 ? "decelerate" : "hold")
	if (r == 7) return "ratio " num()
	if (r == 8) return "load " W[pick(nw)]
	if (r == 9) return "at " num() " " (rand() < 0.7 ? "set " P[pick(np)] " " num() : "load rough")
	if (r == 10) {
		s = "chart"
		m = pick(9)
		for (i = 0; i < m; i++) s = s " " (rand() < 0.9 ? C[pick(nc)] : "nochannel")
		return s
	}
	if (r == 11) return "window " num()
	if (r == 12) return "layout " (rand() < 0.5 ? "next" : pick(6) - 1)
	if (r == 13) return (rand() < 0.5 ? "scale " : "braille ") W[pick(nw)]
	if (r == 14) return "speed " (rand() < 0.5 ? num() : (rand() < 0.5 ? "*" : "/") pick(4))
	if (r == 15) return (rand() < 0.5 ? "pause" : rand() < 0.5 ? "resume" : "step")
	if (r == 16) return "restart"
	if (r == 17) return "record " W[pick(nw)]
	if (r == 18) return "help " (rand() < 0.5 ? P[pick(np)] : "set")
	if (r == 19) return (rand() < 0.5 ? "save " : "csv ") F[pick(nf)]
	if (r == 20) return (rand() < 0.5 ? "save " : "csv ") "\"" F[pick(nf)] "\""
	if (r == 21) return "bind " K[pick(nk)] " " R[pick(nr)]
	if (r == 22) return "include x.scn"
	if (r == 23) return "end " num()
	return ""
}

function promptline(m, i) {
	emit(":")
	if (rand() < 0.75) {
		word(command())
		if (rand() < 0.2) junk(pick(6))
	} else {
		junk(pick(40))
	}
	m = rand() < 0.4 ? pick(4) : 0
	for (i = 0; i < m; i++) {
		if (rand() < 0.5) emit(E[pick(ne)])
		else byte(128 + int(rand() * 128))
	}
	r = rand()
	if (r < 0.75) emit("<Enter>")
	else if (r < 0.93) emit("<Esc>")
	# else the prompt stays open for the keys that follow
}
